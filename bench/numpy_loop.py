"""Scenario 4.1's closed loop in plain numpy: the baseline of bench/run.sh.

A straightforward reimplementation, read from the Rust sources, of
- the corrected paper model M(q), C(q, q̇) q̇, G(q) (crates/exo_model/src/paper.rs),
- the FTDO observer (crates/exo_control/src/observer.rs) and the NTSMC law with real odd-root
  powers (crates/exo_control/src/{controller,power}.rs),
- the RK4 plant loaded by τ_d and τ_h, zero-order hold on τ (crates/exo_sim/src/{plant,load,
  closed_loop}.rs),
with the scenario's control period and plant substeps. Per-joint quantities are numpy arrays;
the loop over control periods is a Python loop, as a numpy user would write it.

    python bench/numpy_loop.py [--duration S] [--runs N] [--trajectory OUT.npy]

prints one JSON line {"loop_s": [...], "steps": n, "duration_s": d, "q_final_rad": [...]}: the
wall time of each run's loop (setup excluded; the loop stores q of every sample into a
preallocated array), and q at the end. `--trajectory` saves the first run's q (steps+1 × 5).
"""

import argparse
import json
import math
import pathlib
import time
import tomllib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "models/scenarios/4.1-fixed-time-tracking.toml"


def load(scenario_path):
    with open(scenario_path, "rb") as f:
        sc = tomllib.load(f)
    constants_path = (scenario_path.parent / sc["model"]["plant_constants"]).resolve()
    assert sc["model"]["plant_constants"] == sc["model"]["nominal_constants"]
    assert sc["model"].get("plant_variant", "corrected") == "corrected"
    assert sc["model"].get("nominal_variant", "corrected") == "corrected"
    assert sc["observer"]["kind"] == "fixed_time"
    assert "actuator" not in sc and not sc.get("passive_observers")
    with open(constants_path, "rb") as f:
        k = tomllib.load(f)
    return sc, k


class PaperArm:
    """The corrected closed form (paper.rs): M, h = C q̇ and G from the same trigonometry."""

    def __init__(self, constants):
        i = constants["inertia_kg_m2"]
        self.k = {name.lower(): value for name, value in i.items()}
        self.g = constants["gravity_nm"]

    def terms(self, q, qd):
        k, g = self.k, self.g
        s2, c2 = math.sin(q[1]), math.cos(q[1])
        s3, c3 = math.sin(q[2]), math.cos(q[2])
        s23 = s2 * c3 + c2 * s3
        c23 = c2 * c3 - s2 * s3
        s223 = s2 * c23 + c2 * s23
        c223 = c2 * c23 - s2 * s23

        m11 = (k["i1"] + k["i2"] + k["i3"] * c2 * c2 + k["i4"] * s23 * s23
               + k["i5"] * s23 * c23 + k["i6"] * s2 * c2 + k["i7"] * s23 * s23
               + 2.0 * (k["i8"] * c2 * s23 + k["i9"] * c2 * c23 + k["i10"] * s23 * s23
                        + k["i11"] * c2 * s23 + k["i12"] * s23 * c23))
        m13 = k["i14"] * c23 + k["i16"] * s23 - k["i17"] * c23
        m12 = k["i13"] * s2 + k["i15"] * c2 + m13
        m22 = (k["i18"] + k["i19"] + k["i20"]
               + 2.0 * (k["i8"] * s3 + k["i9"] * c3 + k["i10"] + k["i11"] * s3))
        m23 = k["i20"] + k["i8"] * s3 + k["i9"] * c3 + 2.0 * k["i10"] + k["i11"] * s3
        m33 = k["im3"] + 2.0 * k["i10"] + k["i20"]
        m35 = k["i10"] + k["i21"]
        m44 = k["i22"] + k["i23"]
        m55 = k["i24"] + k["i21"]
        mass = np.array([
            [m11, m12, m13, 0.0, 0.0],
            [m12, m22, m23, 0.0, 0.0],
            [m13, m23, m33, 0.0, m35],
            [0.0, 0.0, 0.0, m44, 0.0],
            [0.0, 0.0, m35, 0.0, m55],
        ])

        # Partial derivatives of M (the Christoffel C, correction 6).
        sc23 = s23 * c23
        cos2_23 = 1.0 - 2.0 * s23 * s23
        c1 = (2.0 * (-k["i3"] * s2 * c2 + k["i8"] * c223 + k["i4"] * sc23 - k["i9"] * s223
                     + 2.0 * k["i10"] * sc23 + k["i11"] * c223 + k["i7"] * sc23
                     + k["i12"] * cos2_23)
              + k["i5"] * cos2_23 + k["i6"] * (1.0 - 2.0 * s2 * s2))
        c4 = (2.0 * (k["i8"] * c2 * c23 + k["i4"] * sc23 - k["i9"] * c2 * s23
                     + 2.0 * k["i10"] * sc23 + k["i11"] * c2 * c23 + k["i7"] * sc23
                     + k["i12"] * cos2_23)
              + k["i5"] * cos2_23)
        c5 = -k["i14"] * s23 + k["i16"] * c23 + k["i17"] * s23
        c3_ = k["i13"] * c2 - k["i15"] * s2 + c5
        c7 = 2.0 * (-k["i9"] * s3 + k["i8"] * c3 + k["i11"] * c3)
        qd1, qd2, qd3 = qd[0], qd[1], qd[2]
        h = np.array([
            c1 * qd1 * qd2 + c4 * qd1 * qd3 + 2.0 * c5 * qd2 * qd3 + c3_ * qd2 * qd2
            + c5 * qd3 * qd3,
            -0.5 * c1 * qd1 * qd1 + c7 * qd2 * qd3 + 0.5 * c7 * qd3 * qd3,
            -0.5 * c4 * qd1 * qd1 - 0.5 * c7 * qd2 * qd2,
            0.0,
            0.0,
        ])

        g3 = g["g2"] * s23 + g["g4"] * c23 + g["g5"] * s23
        g2 = g["g1"] * c2 + g["g3"] * s2 + g3
        grav = np.array([0.0, g2, g3, 0.0, g["g5"] * s23])
        return mass, h, grav


def odd_power(x, num, den):
    """x^(num/den), real, for odd den (power.rs): sign(x)^num |x|^(num/den)."""
    magnitude = np.abs(x) ** (num / den)
    if num % 2 == 1:
        return np.where(x < 0.0, -magnitude, magnitude)
    return magnitude


def phi_over_argument(x, eta):
    """φ(x)/x for x ≥ 0 (controller.rs), 0 at x = 0."""
    safe = np.where(x > 0.0, x, 1.0)
    smooth = np.sin(0.5 * math.pi * (safe / eta) ** 2) / safe
    return np.where(x > eta, 1.0 / safe, np.where(x > 0.0, smooth, 0.0))


def scaled_by_norm_power(s, norm, alpha):
    return s / norm ** alpha if norm > 0.0 else np.zeros_like(s)


class Loop:
    def __init__(self, sc, constants, duration_s=None):
        self.arm = PaperArm(constants)
        self.sc = sc
        ref = sc["reference"]
        self.amp = ref["amplitude_rad"]
        self.omega = ref["angular_frequency_rad_per_s"]
        self.phase_sin_cos = (math.sin(ref["phase_step_rad"]), math.cos(ref["phase_step_rad"]))
        self.offset = ref.get("offset_rad", 0.0)
        dist = sc["disturbance"]
        self.dist_amp = np.array(dist["amplitude_nm"])
        self.dist_omega = dist["angular_frequency_rad_per_s"]
        self.ks = sc["interaction"]["stiffness_nm_per_rad"]
        self.kd = sc["interaction"]["damping_nm_s_per_rad"]
        self.ctrl = sc["controller"]
        self.obs = sc["observer"]["fixed_time"]
        self.dt = sc["simulation"]["control_period_s"]
        self.substeps = max(1, sc["simulation"]["plant_substeps"])
        self.duration_s = sc["duration_s"] if duration_s is None else duration_s
        self.steps = round(self.duration_s / self.dt)

    def reference(self, t):
        # As reference.rs: sin and cos of ω t once, then a rotation by φ per joint. The rounding
        # matters: the observer starts on s_o = e2 − w = 0, where v_o ∝ s_o/‖s_o‖^½ turns a
        # 1e-16 difference in ẋ_d into a 1e-8 one in v_o (libm's sin/cos, as Rust calls them;
        # numpy's vectorized np.sin may round differently).
        a, w = self.amp, self.omega
        s, c = math.sin(w * t), math.cos(w * t)
        sp, cp = self.phase_sin_cos
        sines, cosines = [], []
        for _ in range(5):
            s, c = s * cp + c * sp, c * cp - s * sp
            sines.append(s)
            cosines.append(c)
        sines, cosines = np.array(sines), np.array(cosines)
        return self.offset + a * sines, a * w * cosines, -a * w * w * sines

    def load_torque(self, t, q, qd):
        q_int, qd_int, _ = self.reference(t)
        return (self.dist_amp * math.sin(self.dist_omega * t)
                + self.ks * (q - q_int) + self.kd * (qd - qd_int))

    def qdd(self, t, q, qd, tau):
        mass, h, grav = self.arm.terms(q, qd)
        return np.linalg.solve(mass, tau - self.load_torque(t, q, qd) - h - grav)

    def plant_step(self, t0, q, v, tau):
        h = self.dt / self.substeps
        for k in range(self.substeps):
            t = t0 + k * h
            a1 = self.qdd(t, q, v, tau)
            q2, v2 = q + v * (h / 2.0), v + a1 * (h / 2.0)
            a2 = self.qdd(t + h / 2.0, q2, v2, tau)
            q3, v3 = q + v2 * (h / 2.0), v + a2 * (h / 2.0)
            a3 = self.qdd(t + h / 2.0, q3, v3, tau)
            q4, v4 = q + v3 * h, v + a3 * h
            a4 = self.qdd(t + h, q4, v4, tau)
            q = q + (v + (v2 + v3) * 2.0 + v4) * (h / 6.0)
            v = v + (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0)
        return q, v

    def sliding_law(self, e1, e2):
        g = self.ctrl
        m1, n1, m2, n2, m3, n3 = g["m1"], g["n1"], g["m2"], g["n2"], g["m3"], g["n3"]
        a, b = g["a"], g["b"]
        s = odd_power(e2, m1, n1) + a * odd_power(e1, m2, n2) + b * odd_power(e1, m3, n3)
        surface_rate = (a * (m2 / n2) * odd_power(e1, m2 - n2, n2)
                        + b * (m3 / n3) * odd_power(e1, m3 - n3, n3))
        cancel = (n1 / m1) * surface_rate * odd_power(e2, 2 * n1 - m1, n1)
        bracket = a * odd_power(s, m2, n2) + b * odd_power(s, m3, n3)
        outer = odd_power(bracket, n1, m1)
        reach = (n1 / m1) * phi_over_argument(odd_power(e2, m1 - n1, n1), g["eta"]) * outer
        return s, -cancel - reach - g["k1"] * np.sign(s)

    def observer_output(self, w, z, e2):
        o = self.obs
        s_o = e2 - w
        norm = float(np.sqrt(s_o @ s_o))
        v_o = (scaled_by_norm_power(s_o, norm, 0.5) * o["lambda1"]
               + s_o * (o["lambda2"] * norm ** (o["p"] - 1.0)) + z)
        z_rate = scaled_by_norm_power(s_o, norm, 1.0) * o["g"]
        return v_o, z_rate

    def run(self):
        init = self.sc["initial_state"]
        q = np.array(init["q_rad"], dtype=float)
        qd = np.array(init["qd_rad_per_s"], dtype=float)
        w = np.array(init["observer_w"], dtype=float)
        z = np.array(init["observer_z"], dtype=float)
        dt, steps = self.dt, self.steps
        trajectory = np.empty((steps + 1, 5))
        start = time.perf_counter()
        for k in range(steps + 1):
            t = k * dt
            trajectory[k] = q
            x_d, xd_d, xdd_d = self.reference(t)
            # controller.evaluate
            mass, h, grav = self.arm.terms(q, qd)
            drift = np.linalg.solve(mass, h + grav)
            e1, e2 = q - x_d, qd - xd_d
            v_o, z_rate = self.observer_output(w, z, e2)
            _, feedback = self.sliding_law(e1, e2)
            u = drift + xdd_d - v_o + feedback
            tau = mass @ u
            e2_rate_model = u - drift - xdd_d
            # controller.advance: explicit Euler of the observer at the control rate
            w = w + (e2_rate_model + v_o) * dt
            z = z + z_rate * dt
            if k < steps:
                q, qd = self.plant_step(t, q, qd, tau)
        elapsed = time.perf_counter() - start
        return elapsed, trajectory, q


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", type=pathlib.Path, default=SCENARIO)
    p.add_argument("--duration", type=float, default=None, help="s (default: the scenario's)")
    p.add_argument("--runs", type=int, default=1)
    p.add_argument("--trajectory", type=pathlib.Path, default=None)
    args = p.parse_args()
    sc, constants = load(args.scenario)
    times, q_final = [], None
    for r in range(args.runs):
        loop = Loop(sc, constants, args.duration)
        elapsed, trajectory, q_final = loop.run()
        times.append(elapsed)
        if r == 0 and args.trajectory is not None:
            np.save(args.trajectory, trajectory)
    print(json.dumps({"loop_s": times, "steps": loop.steps, "duration_s": loop.duration_s,
                      "q_final_rad": [float(x) for x in q_final]}))


if __name__ == "__main__":
    main()
