"""The controller FMU + the paper plant FMU in libcosim (libcosimpy 0.0.6), from the system files
the project writes (crates/cosim_master: OspSystemStructure.xml, SystemStructure.ssd,
closed_loop.ssp), against the project's own master and the native closed loop of scenario 4.1.

What each host does (fmi.md section b):

* the native loop and the project's master (`Scheme::Ordered`): at t_k the plant's q(t_k), q̇(t_k)
  go to the controller, its τ_k (direct feedthrough) goes to the plant, then both step. The
  two agree bit for bit (also checked in crates/cosim_master/tests/generic_master.rs).
* libcosim's fixed-step algorithm is Jacobi-like: every slave steps on its worker thread with the
  inputs it holds, its outputs are read right after its step, and only then copied to the
  connected inputs. The controller's τ read after its step from t_k-1 was evaluated with
  q(t_k-1): the plant gets τ one measurement late. With this high-gain controller at
  T = 1.25e-4 s the lag shows as larger torque peaks in the first milliseconds (joint 2: 4.5e4
  N·m against 8.4e3 N·m in the native loop; joint 1: 3.1e4 against 1.7e4) and up to 9.5e-3 rad of
  joint-angle difference around t = 0.09 s, 1.5e-3 rad after 0.5 s.
* The project's master with `Scheme::Jacobi` performs libcosim's sequence (step, read outputs, then
  set inputs); it equals libcosim to ~3e-15 rad (q) and ~6e-14 relative (τ). What remains is
  libcosim's time grid: it counts integer nanoseconds and passes t_k = (k·125000)/1e9 to
  fmi2DoStep, which differs from k·1.25e-4 by one ulp at 1126 of the 8001 points, the first at k = 9,
  exactly where the first τ difference appears.

libcosimpy 0.0.6 quirks worked around here: `time_series_real_samples` trims its result by
counting step numbers equal to 0, so the step-0 sample costs the last one (see `series`); the
SSP loader reads the step size only from `<ssd:DefaultExperiment>/<ssd:Annotations>/<ssc:Annotation
type="com.opensimulationplatform">/<osp:Algorithm>/<osp:FixedStepAlgorithm baseStepSize>`, which
the project writes, so `from_ssp_file` works with and without an explicit step size (fmi.md's
segfault came from an annotation libcosim does not read; the no-step-size case runs in a
subprocess so a crash would fail one test, not the session).

Run with `bash tests/python/run.sh -k libcosim`. Needs target/fmu/exo_controller.fmu and
target/fmu/exo_plant_paper.fmu (`bash fmu/exo_controller/build.sh`, `bash
fmu/exo_plant_paper/build.sh`); the fixture writes target/system/ with the cosim_master example.
"""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from fmu_support import CONTROL_PERIOD_S, N_JOINTS, REPO_ROOT, joint_names

SYSTEM_DIR = REPO_ROOT / "target" / "system"
FMU_DIR = REPO_ROOT / "target" / "fmu"
FMUS = {"exo_controller.fmu": "exo_controller", "exo_plant_paper.fmu": "exo_plant_paper"}
STOP_S = 1.0
STEP_NS = 125_000  # T = 1.25e-4 s, exact in nanoseconds
N_STEPS = 8000
OBSERVED = (
    [("plant", n) for n in joint_names("q")]
    + [("plant", n) for n in joint_names("qd")]
    + [("controller", n) for n in joint_names("tau")]
)
# The 1e-2 rad tracking band of scenario 4.1 (its first metrics tolerance): libcosim's one-step
# lag must keep q within it of the native loop over the first second (measured 9.45e-3 rad on
# joint 1 at t = 0.090 s, the transient; see the module docstring).
TRACKING_BAND_RAD = 1e-2
# libcosim vs the project's master running libcosim's scheme: only the ulp-level time-grid
# difference remains (measured 3.2e-15 rad in q and q̇; 1.8e-9 N·m in τ, i.e. 4e-14 of the largest
# torque of the run, 4.5e4 N·m: τ = M(q) u couples the joints, so the small joints' τ carry the
# big joints' rounding, hence the common scale). 1e-12 leaves room for another libm without hiding
# a scheme difference, which shows at 1e-8 rad and 1e-2 of the torque scale within 3 steps.
SAME_SCHEME_Q_TOL_RAD = 1e-12
SAME_SCHEME_TAU_REL_TOL = 1e-12


def load_csv(path: Path) -> dict[str, np.ndarray]:
    with path.open() as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.float64)
    return {name: data[:, j] for j, name in enumerate(header)}


@pytest.fixture(scope="session")
def system() -> Path:
    """target/system/ written by the cosim_master example, with the master's CSVs (ordered and
    Jacobi) and the native 4.1 loop's first second."""
    for fmu, crate in FMUS.items():
        if not (FMU_DIR / fmu).is_file():
            pytest.fail(
                f"{FMU_DIR / fmu} not found: run `bash fmu/{crate}/build.sh` from the repository root",
                pytrace=False,
            )
    cmd = [
        "cargo", "run", "--release", "--locked", "-q", "-p", "cosim_master", "--example",
        "write_system", "--", str(SYSTEM_DIR), "--stop", str(STOP_S),
        "--run", str(SYSTEM_DIR / "master.csv"),
        "--run-jacobi", str(SYSTEM_DIR / "master_jacobi.csv"),
        "--native", str(SYSTEM_DIR / "native.csv"),
    ]  # fmt: skip
    p = subprocess.run(cmd, cwd=REPO_ROOT, capture_output=True, text=True)
    assert p.returncode == 0, f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}"
    return SYSTEM_DIR


@pytest.fixture(scope="session")
def csvs(system) -> dict[str, dict[str, np.ndarray]]:
    return {name: load_csv(system / f"{name}.csv") for name in ["master", "master_jacobi", "native"]}


def quiet_libcosim():
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.WARNING)


def series(observer, slave: int, vr: int, n_steps: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Samples of steps 0..n_steps (time in ns, step numbers, values).

    libcosimpy 0.0.6 trims the C result by counting zeros in the step-number array, so asking
    for steps 0..n returns 0..n-1 (step 0 is one of the "zeros"); the last one is asked for on
    its own."""
    t0, s0, v0 = observer.time_series_real_samples(slave, vr, from_step=0, sample_count=n_steps + 1)
    t1, s1, v1 = observer.time_series_real_samples(slave, vr, from_step=n_steps, sample_count=1)
    return np.array(t0 + t1), np.array(s0 + s1), np.array(v0 + v1)


def run_libcosim(execution) -> dict[str, np.ndarray]:
    """Simulates `execution` to STOP_S with a time-series observer on q, q̇, τ (every step) and a
    last-value observer; returns the series by `component.variable` plus `time`."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimObserver import CosimObserver

    slaves = {s.name.decode(): s.index for s in execution.slave_infos()}
    assert sorted(slaves) == ["controller", "plant"], slaves
    vrs = {
        name: {v.name.decode(): v.reference for v in execution.slave_variables(i)}
        for name, i in slaves.items()
    }
    ts = CosimObserver.create_time_series(buffer_size=2 * N_STEPS)
    last = CosimObserver.create_last_value()
    execution.add_observer(ts)
    execution.add_observer(last)
    for component, var in OBSERVED:
        assert ts.start_time_series(slaves[component], vrs[component][var], CosimVariableType.REAL)
    assert execution.simulate_until(target_time=int(STOP_S * 1e9)), execution.status()
    status = execution.status()
    assert status.current_time == N_STEPS * STEP_NS, status
    out: dict[str, np.ndarray] = {}
    for component, var in OBSERVED:
        t_ns, steps, values = series(ts, slaves[component], vrs[component][var], N_STEPS)
        assert list(steps) == list(range(N_STEPS + 1)), f"{component}.{var}: steps {steps[:3]}..{steps[-3:]}"
        assert np.array_equal(t_ns, steps * STEP_NS)
        out[f"{component}.{var}"] = values
        # The last-value observer sees the same final value.
        (final,) = last.last_real_values(slaves[component], [vrs[component][var]])
        assert final == values[-1], f"{component}.{var}: last value {final} vs series {values[-1]}"
    out["time"] = t_ns / 1e9
    return out


@pytest.fixture(scope="session")
def from_osp(system) -> dict[str, np.ndarray]:
    from libcosimpy.CosimExecution import CosimExecution

    quiet_libcosim()
    return run_libcosim(CosimExecution.from_osp_config_file(str(system / "OspSystemStructure.xml")))


@pytest.fixture(scope="session")
def from_ssp(system) -> dict[str, np.ndarray]:
    from libcosimpy.CosimExecution import CosimExecution

    quiet_libcosim()
    ex = CosimExecution.from_ssp_file(str(system / "closed_loop.ssp"), step_size=STEP_NS)
    return run_libcosim(ex)


def max_abs_diff(a: dict, b: dict, names) -> dict[str, float]:
    return {n: float(np.max(np.abs(a[n] - b[n]))) for n in names}


# ---------------------------------------------------------------------------------------------
# the files


def test_system_files_have_the_formats_libcosim_reads(system):
    osp = ET.parse(system / "OspSystemStructure.xml").getroot()
    ns = {"o": "http://opensimulationplatform.com/MSMI/OSPSystemStructure"}
    assert osp.get("version") == "0.1"
    assert float(osp.find("o:BaseStepSize", ns).text) == CONTROL_PERIOD_S
    conns = osp.findall("o:Connections/o:VariableConnection", ns)
    assert len(conns) == 3 * N_JOINTS
    ssd = ET.parse(system / "SystemStructure.ssd").getroot()
    sns = {
        "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
        "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
        "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
    }
    algo = ssd.find(
        "ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", sns
    )
    assert float(algo.get("baseStepSize")) == CONTROL_PERIOD_S
    assert len(ssd.findall("ssd:System/ssd:Connections/ssd:Connection", sns)) == 3 * N_JOINTS
    import zipfile

    with zipfile.ZipFile(system / "closed_loop.ssp") as z:
        assert sorted(z.namelist()) == [
            "SystemStructure.ssd", "resources/exo_controller.fmu", "resources/exo_plant_paper.fmu",
        ]  # fmt: skip


# ---------------------------------------------------------------------------------------------
# libcosim


def test_osp_and_ssp_runs_agree_bit_for_bit(from_osp, from_ssp):
    for name in from_osp:
        assert np.array_equal(from_osp[name], from_ssp[name]), name


def test_two_executions_in_sequence_give_identical_results(system, from_osp):
    """Instance isolation: a second execution in the same process (new instances of the same
    binaries, stepped on libcosim's worker threads) reproduces the first bit for bit."""
    from libcosimpy.CosimExecution import CosimExecution

    quiet_libcosim()
    again = run_libcosim(CosimExecution.from_osp_config_file(str(system / "OspSystemStructure.xml")))
    for name in from_osp:
        assert np.array_equal(from_osp[name], again[name]), name


def test_libcosim_equals_the_project_master_with_libcosims_scheme(from_osp, csvs, record_property):
    jac = csvs["master_jacobi"]
    # Both grids are t_k to an ulp (libcosim's is (k·125000 ns)/1e9, the master's k·h).
    assert np.max(np.abs(from_osp["time"] - jac["time"])) <= 2.3e-16
    q_names = [f"plant.{n}" for n in joint_names("q") + joint_names("qd")]
    tau_names = [f"controller.{n}" for n in joint_names("tau")]
    dq = max_abs_diff(from_osp, jac, q_names)
    tau_scale = max(float(np.max(np.abs(jac[n]))) for n in tau_names)
    dtau = {n: float(np.max(np.abs(from_osp[n] - jac[n]))) / tau_scale for n in tau_names}
    record_property("libcosim_vs_master_jacobi_q_qd_max_abs", dq)
    record_property("libcosim_vs_master_jacobi_tau_max_over_tau_scale", dtau)
    print("libcosim vs master (Jacobi): q/qd", dq, f"tau / {tau_scale:.4g} N.m", dtau)
    assert max(dq.values()) <= SAME_SCHEME_Q_TOL_RAD, dq
    assert max(dtau.values()) <= SAME_SCHEME_TAU_REL_TOL, dtau
    # The first difference is where libcosim's nanosecond time grid first rounds differently.
    k = np.arange(N_STEPS + 1)
    first_grid = int(np.nonzero((k * STEP_NS) / 1e9 != k * CONTROL_PERIOD_S)[0][0])
    first_tau = min(
        int(np.nonzero(from_osp[n] != jac[n])[0][0]) for n in tau_names if np.any(from_osp[n] != jac[n])
    )
    assert first_tau >= first_grid, (first_tau, first_grid)


def test_libcosim_lags_the_native_loop_by_one_step_within_the_tracking_band(from_osp, csvs, record_property):
    native, master = csvs["native"], csvs["master"]
    # The project's master (ordered) is the native loop, bit for bit.
    for name in native:
        assert np.array_equal(native[name], master[name]), name
    q_names = [f"plant.{n}" for n in joint_names("q")]
    tau_names = [f"controller.{n}" for n in joint_names("tau")]
    dq = max_abs_diff(from_osp, native, q_names)
    late = from_osp["time"] >= 0.5
    dq_late = {n: float(np.max(np.abs(from_osp[n][late] - native[n][late]))) for n in q_names}
    peaks = {n: (float(np.max(np.abs(from_osp[n]))), float(np.max(np.abs(native[n])))) for n in tau_names}
    record_property("libcosim_vs_native_q_max_abs", dq)
    record_property("libcosim_vs_native_q_max_abs_after_0.5s", dq_late)
    record_property("tau_peak_libcosim_vs_native", peaks)
    print("libcosim vs native: q", dq, "after 0.5 s", dq_late, "tau peaks (libcosim, native)", peaks)
    # Same start (initialization makes τ_0 consistent with q(0)), then the lag: τ differs from
    # the second sample on.
    for n in tau_names:
        assert from_osp[n][0] == native[n][0], n
        assert from_osp[n][1] != native[n][1], n
    assert max(dq.values()) < TRACKING_BAND_RAD, dq


def test_ssd_without_explicit_step_size_runs_from_the_annotation(system, from_osp):
    """`from_ssp_file(ssd)` without `step_size` takes the step from the OSP annotation; run in a
    subprocess so that a crash of libcosimpy fails this test only."""
    script = f"""
import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimLogging import log_output_level, CosimLogLevel
log_output_level(CosimLogLevel.WARNING)
ex = CosimExecution.from_ssp_file({str(system / "SystemStructure.ssd")!r})
obs = CosimObserver.create_last_value(); ex.add_observer(obs)
assert ex.simulate_until(target_time={int(STOP_S * 1e9)})
i = {{s.name.decode(): s.index for s in ex.slave_infos()}}["plant"]
vr = {{v.name.decode(): v.reference for v in ex.slave_variables(i)}}
print(ex.status().current_time, repr(obs.last_real_values(i, [vr["q[1]"]])[0]))
"""
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, f"exit {p.returncode}:\n{p.stdout}\n{p.stderr}"
    current_ns, q1 = p.stdout.split()[-2:]
    assert int(current_ns) == N_STEPS * STEP_NS
    assert float(q1) == from_osp["plant.q[1]"][-1]


# ---------------------------------------------------------------------------------------------
# the Rapier plant FMU: a physics engine inside a plant FMU, stepped by libcosim on worker threads


@pytest.fixture(scope="session")
def rapier_system(tmp_path_factory) -> Path:
    """`exofmu system export --plant rapier` into a temp dir, and the project's master on its
    `.ssp` with libcosim's scheme (`exofmu system run --jacobi`)."""
    from fmu_support import exofmu_bin

    if not (FMU_DIR / "exo_plant_rapier.fmu").is_file():
        pytest.fail(f"{FMU_DIR / 'exo_plant_rapier.fmu'} not found: run `bash fmu/exo_plant_rapier/build.sh`",
                    pytrace=False)  # fmt: skip
    out = tmp_path_factory.mktemp("rapier_system")
    exe = str(exofmu_bin())
    for cmd in (
        [exe, "system", "export", "--plant", "rapier", "--out", str(out), "--stop-time", str(STOP_S)],
        [exe, "system", "run", str(out / "closed_loop.ssp"), "--output", str(out / "master_jacobi.csv"),
         "--jacobi"],
    ):  # fmt: skip
        p = subprocess.run(cmd, cwd=REPO_ROOT, capture_output=True, text=True)
        assert p.returncode == 0, f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}"
    return out


def test_libcosim_runs_the_rapier_plant_like_the_master(rapier_system, record_property):
    """The Rapier plant FMU (a Rapier world per instance) in libcosim equals the project's master
    running libcosim's scheme to the same-scheme tolerance: nothing in the plant depends on the
    thread that steps it."""
    from libcosimpy.CosimExecution import CosimExecution

    quiet_libcosim()
    got = run_libcosim(CosimExecution.from_osp_config_file(str(rapier_system / "OspSystemStructure.xml")))
    jac = load_csv(rapier_system / "master_jacobi.csv")
    q_names = [f"plant.{n}" for n in joint_names("q") + joint_names("qd")]
    dq = max_abs_diff(got, jac, q_names)
    record_property("rapier_libcosim_vs_master_jacobi_q_qd_max_abs", dq)
    print("Rapier plant, libcosim vs master (Jacobi): q/qd", dq)
    assert max(dq.values()) <= SAME_SCHEME_Q_TOL_RAD, dq
    # And the arm tracks x_d,i = sin(t + i·π/5) (joints i = 1..5): the controller, on the paper
    # model, settles on the rigid arm as on the paper plant (below 1e-3 rad from 0.78 s).
    e1_end = max(
        abs(got[f"plant.q[{i}]"][-1] - np.sin(STOP_S + i * np.pi / 5)) for i in range(1, N_JOINTS + 1)
    )
    assert e1_end < 1e-3, e1_end
