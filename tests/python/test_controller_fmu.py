"""The controller FMU (target/fmu/exo_controller.fmu) driven by fmpy 0.3.32.

(a) fmpy's static validation, (b) simulate_fmu end to end, (c) bit-level agreement (1e-12) with the
native `exofmu reproduce` run of scenario 4.1 over its first second, (d) two instances in one
process, (e) FMU state serialized in one process and restored in another, (f) error cases: status
and log line, never a crash.

Run with `bash tests/python/run.sh`. A missing FMU fails every test (build it with
`bash fmu/exo_controller/build.sh`); nothing is skipped.
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmu_support import (
    BUILD_HINT,
    CONTROL_PERIOD_S,
    FMI2_ERROR,
    FMU_PATH,
    N_JOINTS,
    REPO_ROOT,
    Driver,
    LogCapture,
    exofmu_bin,
    joint_names,
    new_slave,
    start,
    value_refs,
)

SCENARIO = "models/scenarios/4.1-fixed-time-tracking.toml"
N_ROWS = 8001  # k = 0..8000: the first second at 1.25e-4 s
REL_TOL = 1e-12

# FMU output name -> column prefix in the native timeseries.csv
COMPARED = {
    "tau": "tau_nm",
    "v_o": "v_o_rad_per_s2",
    "s": "s",
    "s_o": "s_o_rad_per_s",
    "e1": "e1_rad",
    "e2": "e2_rad_per_s",
}
INPUT_COLUMNS = [f"q_rad_{i}" for i in range(1, N_JOINTS + 1)] + [
    f"qd_rad_per_s_{i}" for i in range(1, N_JOINTS + 1)
]


# ---------------------------------------------------------------------------------------------
# fixtures


class FmuUnderTest:
    """The FMU file, its model description and one extracted copy, loaded on first use.

    `require()` is called in each test body so that a missing FMU is a test FAILURE with the
    build hint, not a skip or a fixture error."""

    def __init__(self, tmp_dir: Path):
        self._tmp_dir = tmp_dir
        self.md = None
        self.unzipdir = None

    def require(self) -> "FmuUnderTest":
        if not FMU_PATH.is_file():
            pytest.fail(f"FMU not found: {FMU_PATH}. {BUILD_HINT}.", pytrace=False)
        if self.md is None:
            self.md = read_model_description(str(FMU_PATH))
            self.unzipdir = extract(str(FMU_PATH), unzipdir=str(self._tmp_dir / "unzipped"))
        return self

    @property
    def path(self) -> str:
        return str(FMU_PATH)


@pytest.fixture(scope="session")
def fmu(tmp_path_factory) -> FmuUnderTest:
    return FmuUnderTest(tmp_path_factory.mktemp("fmu"))


@pytest.fixture(scope="session")
def native(tmp_path_factory) -> dict[str, np.ndarray]:
    """The first N_ROWS rows of the native 4.1 run (one row per control period), by column."""
    native_bin = exofmu_bin()
    out = tmp_path_factory.mktemp("native")
    cmd = [
        str(native_bin), "reproduce", "--scenario", SCENARIO, "--csv-period-s", "0",
        "--skip-convergence", "--out", str(out),
    ]  # fmt: skip
    run = subprocess.run(cmd, cwd=REPO_ROOT, capture_output=True, text=True)
    assert run.returncode == 0, f"{' '.join(cmd)} failed ({run.returncode}):\n{run.stderr}"
    csv = out / "4.1" / "timeseries.csv"
    with csv.open() as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(csv, delimiter=",", skiprows=1, max_rows=N_ROWS, dtype=np.float64)
    assert data.shape == (N_ROWS, len(header)), f"{csv}: got {data.shape} values"
    cols = {name: data[:, j] for j, name in enumerate(header)}
    t = cols["t_s"]
    k = np.arange(N_ROWS)
    assert np.allclose(t, k * CONTROL_PERIOD_S, rtol=0, atol=1e-12), (
        "native CSV is not one row per control period of 1.25e-4 s"
    )
    return cols


def native_inputs(native, n: int = N_ROWS) -> np.ndarray:
    return np.column_stack([native[c][:n] for c in INPUT_COLUMNS])


# ---------------------------------------------------------------------------------------------
# (a) static validation


def test_validate_fmu_reports_no_problems(fmu):
    fmu.require()
    problems = validate_fmu(fmu.path)
    assert problems == [], "fmpy.validation.validate_fmu found:\n" + "\n".join(problems)


# The FMI 2.0 API: 10 common + 8 get/set + 6 FMU state + directional derivative, 10 Model
# Exchange and 9 Co-Simulation functions (fmi2Functions.h).
FMI2_FUNCTIONS = sorted("""
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean
fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
fmi2SerializeFMUstate fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative fmi2EnterEventMode
fmi2NewDiscreteStates fmi2EnterContinuousTimeMode fmi2CompletedIntegratorStep fmi2SetTime
fmi2SetContinuousStates fmi2GetDerivatives fmi2GetEventIndicators fmi2GetContinuousStates
fmi2GetNominalsOfContinuousStates fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split())


def fmi3_functions() -> list[str]:
    """The FMI 3.0 API from the header fmpy ships (`FMI3_Export fmi3XTYPE fmi3X;`): a list
    independent of the Rust table it checks."""
    import fmpy

    header = Path(fmpy.__file__).parent / "c-code" / "fmi3Functions.h"
    names = re.findall(r"^FMI3_Export\s+fmi3\w+TYPE\s+(fmi3\w+);", header.read_text(), re.M)
    assert len(names) == 75, f"{header}: {len(names)} functions"
    return sorted(names)


# One library carries both versions: the 44 fmi2* and the 75 fmi3* functions, nothing else.
EXPORTED_FUNCTIONS = sorted(FMI2_FUNCTIONS + fmi3_functions())


def test_binary_exports_exactly_the_fmi2_and_fmi3_functions(fmu):
    fmu.require()
    assert len(FMI2_FUNCTIONS) == 44
    binary = Path(fmu.unzipdir) / "binaries" / "linux64" / f"{fmu.md.coSimulation.modelIdentifier}.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(binary)], capture_output=True, text=True)
    assert nm.returncode == 0, nm.stderr
    symbols = sorted(line.split()[-1] for line in nm.stdout.splitlines() if line.strip())
    assert symbols == EXPORTED_FUNCTIONS


# ---------------------------------------------------------------------------------------------
# (b) simulate_fmu with no inputs connected


def test_simulate_fmu_runs_one_second_with_finite_torques(fmu):
    fmu.require()
    log = []
    result = simulate_fmu(
        fmu.path,
        stop_time=1.0,
        output_interval=1e-3,
        start_values={"use_internal_reference": True},
        logger=lambda _c, _n, status, _cat, msg: log.append((status, msg.decode(errors="replace"))),
    )
    names = result.dtype.names
    taus = joint_names("tau")
    assert set(taus) <= set(names), f"outputs recorded by simulate_fmu: {names}"
    t = result["time"]
    assert t[0] == 0.0 and math.isclose(t[-1], 1.0, rel_tol=0, abs_tol=1e-9), (t[0], t[-1])
    assert len(t) == 1001, f"{len(t)} output points, expected 1001"
    for name in taus:
        bad = np.flatnonzero(~np.isfinite(result[name]))
        assert bad.size == 0, f"{name} not finite at t = {t[bad[:5]]}; FMU log: {log[-5:]}"
    errors = [m for s, m in log if s >= FMI2_ERROR]
    assert not errors, f"FMU logged errors: {errors}"


# ---------------------------------------------------------------------------------------------
# (c) agreement with the native run to 1e-12


def test_matches_native_run_of_scenario_4_1(fmu, native):
    """The FMU on its internal reference (sampled at the FMU's own clock) against the native run."""
    fmu.require()
    assert_matches_native(fmu, native, use_internal_reference=True)


def test_matches_native_run_with_the_reference_as_inputs(fmu, native):
    """The same run with use_internal_reference = false and q_ref, qd_ref, qdd_ref fed from the
    native CSV: the control law and the observer alone, independent of the FMU's clock. The native
    reference is x_d = A sin(wt + i phi) with A = w = 1 and no offset, computed as q = 0 + 1*s,
    qd = 1*1*c, qdd = -1*1*1*s, so qdd_ref = -q_ref exactly."""
    fmu.require()
    assert_matches_native(fmu, native, use_internal_reference=False)


def assert_matches_native(fmu, native, use_internal_reference: bool):
    md = fmu.md
    outputs = [name for base in COMPARED for name in joint_names(base)]
    columns = [f"{prefix}_{i}" for prefix in COMPARED.values() for i in range(1, N_JOINTS + 1)]
    inputs = native_inputs(native)
    input_names = joint_names("q") + joint_names("qd")
    if not use_internal_reference:
        q_ref = np.column_stack([native[f"q_ref_rad_{i}"] for i in range(1, N_JOINTS + 1)])
        qd_ref = np.column_stack([native[f"qd_ref_rad_per_s_{i}"] for i in range(1, N_JOINTS + 1)])
        inputs = np.column_stack([inputs, q_ref, qd_ref, -q_ref])
        input_names += joint_names("q_ref") + joint_names("qd_ref") + joint_names("qdd_ref")
    log = LogCapture()
    slave = new_slave(md, fmu.unzipdir, "native_agreement")
    start(slave, md, log, use_internal_reference=use_internal_reference)
    got = Driver(slave, md, outputs, input_names).run(0, inputs)
    slave.terminate()
    slave.freeInstance()

    want = np.column_stack([native[c] for c in columns])
    err = np.abs(got - want)
    bound = REL_TOL * (1.0 + np.abs(want))
    bad = ~(err <= bound)  # NaN counts as bad
    if bad.any():
        report = []
        for j in np.flatnonzero(bad.any(axis=0)):
            k = int(np.flatnonzero(bad[:, j])[0])
            worst = int(np.nanargmax(err[:, j] / bound[:, j])) if np.isfinite(err[:, j]).any() else k
            report.append(
                f"{outputs[j]} vs {columns[j]}: first off at k={k} (t={k * CONTROL_PERIOD_S:.6f} s)"
                f" fmu={float(got[k, j])!r} native={float(want[k, j])!r}; worst at k={worst}:"
                f" |diff|={err[worst, j]:.3e} (bound {bound[worst, j]:.3e});"
                f" {int(bad[:, j].sum())} of {N_ROWS} rows off"
            )
        pytest.fail(
            f"FMU (use_internal_reference={use_internal_reference}) differs from the native 4.1"
            " run:\n" + "\n".join(report) + f"\nFMU log:\n{log.text()}",
            pytrace=False,
        )


# ---------------------------------------------------------------------------------------------
# (d) two instances in one process


def test_two_instances_in_one_process_are_independent(fmu, native):
    fmu.require()
    md = fmu.md
    n = 200
    inputs = native_inputs(native, n)
    zeros = np.zeros_like(inputs)
    taus = joint_names("tau")

    a = new_slave(md, fmu.unzipdir, "A")
    b = new_slave(md, fmu.unzipdir, "B")
    start(a, md)
    start(b, md)
    da, db = Driver(a, md, taus), Driver(b, md, taus)
    tau_a, tau_b = [], []
    for k in range(n):  # interleaved, call by call
        tau_a.append(da.step(k, inputs[k]))
        tau_b.append(db.step(k, zeros[k]))
    for s in (a, b):
        s.terminate()
        s.freeInstance()

    def alone(name, rows):
        c = new_slave(md, fmu.unzipdir, name)
        start(c, md)
        out = Driver(c, md, taus).run(0, rows)
        c.terminate()
        c.freeInstance()
        return out

    tau_a, tau_b = np.array(tau_a), np.array(tau_b)
    tau_c = alone("C", inputs)
    assert tau_a.tobytes() == tau_c.tobytes(), (
        f"instance A (beside B) differs from C alone: first row {first_diff(tau_a, tau_c)}"
    )
    tau_d = alone("D", zeros)
    assert tau_b.tobytes() == tau_d.tobytes(), (
        f"instance B (beside A) differs from D alone: first row {first_diff(tau_b, tau_d)}"
    )
    assert tau_a.tobytes() != tau_b.tobytes(), "A and B gave the same torques for different inputs"


def first_diff(x: np.ndarray, y: np.ndarray):
    rows = np.flatnonzero((x.view(np.uint64) != y.view(np.uint64)).any(axis=1))
    if rows.size == 0:
        return None
    k = int(rows[0])
    return k, x[k].tolist(), y[k].tolist()


# ---------------------------------------------------------------------------------------------
# (e) FMU state serialized in one process, restored in another


def test_serialized_state_restores_bit_identically_in_another_process(fmu, native, tmp_path):
    fmu.require()
    split, n = 400, 800
    inputs_path = tmp_path / "inputs.npy"
    np.save(inputs_path, native_inputs(native, n))
    state = tmp_path / "state.bin"
    helper = Path(__file__).with_name("fmu_state_helper.py")

    def run(mode, tau_path):
        cmd = [sys.executable, "-B", str(helper), mode, fmu.path, str(inputs_path), str(state),
               str(tau_path), str(split)]  # fmt: skip
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO_ROOT)
        assert p.returncode == 0, (
            f"{mode} subprocess exited with {p.returncode}:\n{p.stdout}\n{p.stderr}"
        )
        return np.load(tau_path)

    tau_saved = run("save", tmp_path / "tau_save.npy")
    assert state.is_file() and state.stat().st_size > 0, "no serialized FMU state written"
    tau_restored = run("restore", tmp_path / "tau_restore.npy")
    assert tau_saved.shape == tau_restored.shape == (n - split, N_JOINTS)
    assert tau_saved.tobytes() == tau_restored.tobytes(), (
        "restored run differs from the original: first row (from k=400) "
        f"{first_diff(tau_saved, tau_restored)}"
    )


# ---------------------------------------------------------------------------------------------
# (f) error cases: an error status and a log line, never a crash


def assert_logged(log: LogCapture, pattern: str, what: str):
    rx = re.compile(pattern, re.IGNORECASE)
    hits = [m for m in log.messages if rx.search(m[3])]
    assert hits, f"{what}: no FMU log line matching /{pattern}/i; the FMU logged:\n{log.text()}"
    assert any(s >= FMI2_ERROR for _, s, _, _ in hits), (
        f"{what}: the matching log line(s) are not at status Error:\n{log.text()}"
    )


def dispose(slave):
    """After an error the instance must still accept terminate (any status) and freeInstance."""
    try:
        slave.terminate()
    except FMICallException:
        pass
    slave.freeInstance()


def test_wrong_guid_fails_instantiate_with_log(fmu):
    fmu.require()
    log = LogCapture()
    slave = new_slave(fmu.md, fmu.unzipdir, "wrong_guid", guid="{00000000-0000-0000-0000-000000000000}")
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            slave.instantiate(callbacks=log.callbacks)
    finally:
        if slave.component is not None:
            slave.freeInstance()
        else:
            slave.freeLibrary()
    assert_logged(log, r"guid", "wrong GUID")


def test_do_step_before_initialization_is_illegal_call_sequence(fmu):
    fmu.require()
    log = LogCapture()
    slave = new_slave(fmu.md, fmu.unzipdir, "call_order")
    slave.instantiate(callbacks=log.callbacks)
    try:
        with pytest.raises(FMICallException) as e:
            slave.doStep(0.0, CONTROL_PERIOD_S)
        assert e.value.function == "fmi2DoStep" and e.value.status >= FMI2_ERROR
    finally:
        dispose(slave)
    assert_logged(log, r"illegal call", "doStep before initialization")


def first_call_error(slave, calls):
    """Makes the `calls` (functions of no argument) in order until one raises FMICallException,
    then disposes of `slave` whatever happened; returns that exception (None if every call
    returned) and the results of the calls that returned."""
    results = []
    try:
        for call in calls:
            try:
                results.append(call())
            except FMICallException as e:
                return e, results
    finally:
        dispose(slave)
    return None, results


def test_nan_input_is_an_error(fmu):
    fmu.require()
    md = fmu.md
    log = LogCapture()
    slave = new_slave(md, fmu.unzipdir, "nan_input")
    start(slave, md, log)
    raised, results = first_call_error(
        slave,
        [
            lambda: slave.setReal(value_refs(md, ["q[1]"]), [float("nan")]),
            lambda: slave.getReal(value_refs(md, joint_names("tau"))),
            lambda: slave.doStep(0.0, CONTROL_PERIOD_S),
        ],
    )
    if len(results) >= 2:
        print(f"fmi2GetReal after q[1] = NaN returned OK with tau = {results[1]}")
    assert raised is not None, f"no FMI call failed after q[1] = NaN; log:\n{log.text()}"
    assert raised.status >= FMI2_ERROR, f"{raised}"
    assert_logged(log, r"\bNaN\b|non-finite|not finite", "q[1] = NaN")


def test_out_of_range_gain_is_rejected(fmu):
    fmu.require()
    md = fmu.md
    log = LogCapture()
    slave = new_slave(md, fmu.unzipdir, "bad_gain")
    slave.instantiate(callbacks=log.callbacks)
    raised, _ = first_call_error(
        slave,
        [
            lambda: slave.setInteger(value_refs(md, ["m1"]), [4]),
            lambda: slave.setBoolean(value_refs(md, ["use_internal_reference"]), [True]),
            lambda: slave.setupExperiment(startTime=0.0),
            slave.enterInitializationMode,
            slave.exitInitializationMode,
        ],
    )
    assert raised is not None, f"m1 = 4 was accepted through initialization; log:\n{log.text()}"
    assert raised.function in ("fmi2SetInteger", "fmi2EnterInitializationMode",
                               "fmi2ExitInitializationMode"), f"{raised}"  # fmt: skip
    assert_logged(log, r"\bm1\b", "m1 = 4")
