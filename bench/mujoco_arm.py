"""The 5-DOF arm in MuJoCo: MJCF from the project's URDF + arm file, checked, then timed.

    python bench/mujoco_arm.py [--mjcf OUT.xml] [--steps N] [--repeats R]

1. Writes an MJCF of models/arms/puma560-5dof-paper.toml (+ the URDF it names): the URDF's joint
   origins (xyz, rpy) as body frames, hinge axes (joint 1 reversed: its axis negated), the arm
   file's armature, link inertials (mass, COM, principal inertia), link6 (welded by the fixed
   joint6) as a child body of link5 without a joint, which MuJoCo welds; Euler at dt = 1 ms,
   gravity from the arm file, contacts disabled, joint damping 0, one motor (gear 1) per joint.
2. Checks MuJoCo's M(q) (mj_fullM after mj_forward) against Pinocchio's in
   tests/golden/pinocchio-puma560-5dof.json (case puma560-5dof-paper with armature) at every
   stored state; the largest max|ΔM| / max|M| must be ≤ 1e-9 or the MJCF is wrong (exit 1).
3. Times µs per step in MuJoCo's C loop: mj_step(m, d, nstep=1000) from the state the Rapier
   bench uses (q = 0.1..0.5, q̇ = (0.3, -0.2, 0.1, 0.05, 0.4), gravity-holding torque at q),
   reset every 1000 steps as the Rapier bench does, and mujoco.rollout.rollout over the same
   1000-step chunks.

Prints one JSON line {"mujoco_version", "M_rel_err_max", "states", "mj_step_us": [...],
"rollout_us": [...] or null, "rollout_error": str or null}.
"""

import argparse
import json
import math
import pathlib
import time
import tomllib
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
ARM = ROOT / "models/arms/puma560-5dof-paper.toml"
GOLDEN = ROOT / "tests/golden/pinocchio-puma560-5dof.json"


def floats(text, n=3):
    values = [float(x) for x in (text or "").split()]
    return values if values else [0.0] * n


def rpy_to_quat(roll, pitch, yaw):
    """URDF rpy (fixed axes X, Y, Z: R = Rz(yaw) Ry(pitch) Rx(roll)) as MuJoCo's (w, x, y, z)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


def rpy_to_matrix(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def fmt(values):
    return " ".join(repr(float(v)) for v in values)


def mjcf(arm_path=ARM):
    with open(arm_path, "rb") as f:
        arm = tomllib.load(f)
    urdf = ET.parse(arm_path.parent / arm["urdf"]).getroot()
    links = {link.get("name"): link for link in urdf.findall("link")}
    joints = urdf.findall("joint")
    children = {}
    for j in joints:
        children.setdefault(j.find("parent").get("link"), []).append(j)
    root_links = set(links) - {j.find("child").get("link") for j in joints}
    assert len(root_links) == 1, root_links
    gravity = arm.get("gravity_m_s2", [0.0, 0.0, -9.81])
    joint_cfg = arm.get("joints", {})

    lines = [
        f'<mujoco model="{urdf.get("name")}">',
        '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
        f'  <option timestep="0.001" integrator="Euler" gravity="{fmt(gravity)}">',
        '    <flag contact="disable"/>',
        "  </option>",
        "  <worldbody>",
    ]
    actuated = []

    def inertial(link, indent):
        el = link.find("inertial")
        if el is None:
            return
        origin = el.find("origin")
        xyz = floats(origin.get("xyz")) if origin is not None else [0.0] * 3
        rpy = floats(origin.get("rpy")) if origin is not None else [0.0] * 3
        mass = float(el.find("mass").get("value"))
        i = {k: float(v) for k, v in el.find("inertia").attrib.items()}
        inertia = np.array([
            [i["ixx"], i["ixy"], i["ixz"]],
            [i["ixy"], i["iyy"], i["iyz"]],
            [i["ixz"], i["iyz"], i["izz"]],
        ])
        # MJCF takes either a frame or a full tensor: rotate the tensor into the body frame.
        rot = rpy_to_matrix(*rpy)
        inertia = rot @ inertia @ rot.T
        full = [inertia[0, 0], inertia[1, 1], inertia[2, 2],
                inertia[0, 1], inertia[0, 2], inertia[1, 2]]
        lines.append(
            f'{indent}<inertial pos="{fmt(xyz)}" mass="{mass!r}" fullinertia="{fmt(full)}"/>'
        )

    def body(joint, indent):
        child = joint.find("child").get("link")
        origin = joint.find("origin")
        xyz = floats(origin.get("xyz")) if origin is not None else [0.0] * 3
        rpy = floats(origin.get("rpy")) if origin is not None else [0.0] * 3
        lines.append(f'{indent}<body name="{child}" pos="{fmt(xyz)}" '
                     f'quat="{fmt(rpy_to_quat(*rpy))}">')
        kind = joint.get("type")
        name = joint.get("name")
        if kind in ("revolute", "continuous"):
            cfg = joint_cfg.get(name, {})
            axis = np.array(floats(joint.find("axis").get("xyz")))
            if cfg.get("reversed", False):
                axis = -axis
            axis = axis + 0.0  # no "-0.0" in the XML
            lines.append(
                f'{indent}  <joint name="{name}" type="hinge" axis="{fmt(axis)}" '
                f'armature="{cfg.get("armature_kg_m2", 0.0)!r}" damping="0" limited="false"/>'
            )
            actuated.append(name)
        else:
            # A fixed joint: a body without a joint, which MuJoCo welds to its parent.
            assert kind == "fixed", f"{name}: joint type {kind} not supported"
        inertial(links[child], indent + "  ")
        for j in children.get(child, []):
            body(j, indent + "  ")
        lines.append(f"{indent}</body>")

    (root,) = root_links
    assert links[root].find("inertial") is None, "the root link is the world"
    for j in children.get(root, []):
        body(j, "    ")
    lines.append("  </worldbody>")
    lines.append("  <actuator>")
    for name in actuated:
        lines.append(f'    <motor joint="{name}" gear="1"/>')
    lines.append("  </actuator>")
    lines.append("</mujoco>")
    return "\n".join(lines) + "\n", actuated


def mass_matrix(m, d, q):
    d.qpos[:] = q
    d.qvel[:] = 0.0
    mujoco.mj_forward(m, d)
    out = np.zeros((m.nv, m.nv))
    try:
        mujoco.mj_fullM(m, d, out)  # MuJoCo 4: mj_fullM(m, d, dst)
    except TypeError:
        mujoco.mj_fullM(m, out, d.qM)  # MuJoCo 3: mj_fullM(m, dst, qM)
    return out


def check_mass(m, d, actuated):
    with open(GOLDEN) as f:
        golden = json.load(f)
    assert golden["joint_names"] == actuated, (golden["joint_names"], actuated)
    (case,) = [c for c in golden["cases"] if c["arm"] == "puma560-5dof-paper" and c["armature"]]
    worst = 0.0
    for state in case["states"]:
        ours = np.array(state["M"])
        theirs = mass_matrix(m, d, np.array(state["q"]))
        worst = max(worst, float(np.abs(theirs - ours).max() / np.abs(ours).max()))
    return worst, len(case["states"])


def time_steps(m, d, steps, repeats):
    q0 = np.array([0.1, 0.2, 0.3, 0.4, 0.5])
    v0 = np.array([0.3, -0.2, 0.1, 0.05, 0.4])
    d.qpos[:], d.qvel[:] = q0, 0.0
    mujoco.mj_forward(m, d)
    tau = d.qfrc_bias.copy()  # at q̇ = 0: the gravity-holding torque G(q0)
    chunk = 1000
    chunks = max(1, steps // chunk)

    def reset():
        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:], d.ctrl[:] = q0, v0, tau

    results = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(chunks):
            reset()
            mujoco.mj_step(m, d, nstep=chunk)
        results.append((time.perf_counter() - start) / (chunks * chunk) * 1e6)

    rollout_us, rollout_error = None, None
    try:
        from mujoco import rollout

        reset()
        spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        state = np.zeros(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, state, spec)
        initial = np.tile(state, (chunks, 1))
        control = np.tile(tau, (chunks, chunk, 1))
        rollout.rollout(m, d, initial[:1], control[:1])  # warm-up
        rollout_us = []
        for _ in range(repeats):
            start = time.perf_counter()
            rollout.rollout(m, d, initial, control)
            rollout_us.append((time.perf_counter() - start) / (chunks * chunk) * 1e6)
    except Exception as e:  # noqa: BLE001 - reported, not hidden
        rollout_error = f"{type(e).__name__}: {e}"
    return results, rollout_us, rollout_error


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--mjcf", type=pathlib.Path, default=None)
    p.add_argument("--steps", type=int, default=200_000)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    xml, actuated = mjcf()
    if args.mjcf is not None:
        args.mjcf.write_text(xml)
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    assert m.nv == 5 and m.opt.timestep == 1e-3
    worst, n_states = check_mass(m, d, actuated)
    result = {"mujoco_version": mujoco.__version__, "M_rel_err_max": worst, "states": n_states}
    if worst > 1e-9:
        print(json.dumps(result))
        raise SystemExit(f"MuJoCo's M differs from Pinocchio's by {worst:.3e} relative: MJCF wrong")
    mj_us, rollout_us, rollout_error = time_steps(m, d, args.steps, args.repeats)
    result.update(mj_step_us=mj_us, rollout_us=rollout_us, rollout_error=rollout_error)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
