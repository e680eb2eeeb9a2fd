"""The plant FMUs (target/fmu/exo_plant_paper.fmu, target/fmu/exo_plant_rapier.fmu) driven by
fmpy 0.3.32: (a) static validation and exported symbols, (b) simulate_fmu for 1 s with zero torque
(the arm falls: outputs finite, q moves), (c) two instances in one process give identical results,
(d) FMU state serialized and deserialized through fmpy, (e) error cases with status and log line.

Run with `bash tests/python/run.sh`. A missing FMU fails its tests with the build command.
"""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmu_support import (
    CONTROL_PERIOD_S,
    FMI2_ERROR,
    LogCapture,
    build_hint,
    fmu_path,
    joint_names,
    new_slave,
    value_refs,
)
from test_controller_fmu import EXPORTED_FUNCTIONS, assert_logged, dispose

PLANTS = ["exo_plant_paper", "exo_plant_rapier"]


class Plant:
    """One plant FMU, its description and an extracted copy."""

    def __init__(self, model_identifier: str, tmp_dir: Path):
        self.path = fmu_path(model_identifier)
        if not self.path.is_file():
            pytest.fail(f"FMU not found: {self.path}. {build_hint(model_identifier)}.", pytrace=False)
        self.md = read_model_description(str(self.path))
        self.unzipdir = extract(str(self.path), unzipdir=str(tmp_dir / model_identifier))


@pytest.fixture(scope="module", params=PLANTS)
def plant(request, tmp_path_factory) -> Plant:
    return Plant(request.param, tmp_path_factory.mktemp("plant"))


def start(plant: Plant, name: str, log: LogCapture | None = None):
    slave = new_slave(plant.md, plant.unzipdir, name)
    slave.instantiate(callbacks=None if log is None else log.callbacks)
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return slave


def run(plant: Plant, slave, k0: int, n: int) -> np.ndarray:
    """Steps k0..k0+n-1 with tau = 2 sin(0.01 k + i); q, qd after each step."""
    tau = value_refs(plant.md, joint_names("tau"))
    out = value_refs(plant.md, joint_names("q") + joint_names("qd"))
    rows = []
    for k in range(k0, k0 + n):
        slave.setReal(tau, [2.0 * math.sin(0.01 * k + i) for i in range(5)])
        slave.doStep(k * CONTROL_PERIOD_S, CONTROL_PERIOD_S)
        rows.append(slave.getReal(out))
    return np.array(rows, dtype=np.float64)


def test_validate_fmu_reports_no_problems(plant):
    problems = validate_fmu(str(plant.path))
    assert problems == [], "fmpy.validation.validate_fmu found:\n" + "\n".join(problems)


def test_binary_exports_exactly_the_fmi2_and_fmi3_functions(plant):
    binary = Path(plant.unzipdir) / "binaries" / "linux64" / f"{plant.md.coSimulation.modelIdentifier}.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(binary)], capture_output=True, text=True)
    assert nm.returncode == 0, nm.stderr
    assert sorted(line.split()[-1] for line in nm.stdout.splitlines() if line.strip()) == EXPORTED_FUNCTIONS


def test_simulate_fmu_one_second_with_zero_torque(plant):
    log = []
    result = simulate_fmu(
        str(plant.path),
        stop_time=1.0,
        output_interval=1e-3,
        logger=lambda _c, _n, status, _cat, msg: log.append((status, msg.decode(errors="replace"))),
    )
    t = result["time"]
    assert len(t) == 1001 and math.isclose(t[-1], 1.0, abs_tol=1e-9), (len(t), t[-1])
    q0 = [0.1, 0.2, 0.3, 0.4, 0.5]
    for i, name in enumerate(joint_names("q")):
        q = result[name]
        assert np.isfinite(q).all(), f"{name} not finite; log: {log[-5:]}"
        assert q[0] == q0[i], f"{name}(0) = {q[0]}, expected q0 = {q0[i]}"
        assert abs(q[-1] - q[0]) > 1e-3, f"{name} did not move: {q[0]} -> {q[-1]}"
    assert all(np.isfinite(result[n]).all() for n in joint_names("qd"))
    errors = [m for s, m in log if s >= FMI2_ERROR]
    assert not errors, f"FMU logged errors: {errors}"


def test_two_instances_in_one_process_give_identical_results(plant):
    a, b = start(plant, "A"), start(plant, "B")
    tau = value_refs(plant.md, joint_names("tau"))
    out = value_refs(plant.md, joint_names("q") + joint_names("qd"))
    ra, rb = [], []
    for k in range(200):  # interleaved, call by call
        for slave, rows in ((a, ra), (b, rb)):
            slave.setReal(tau, [2.0 * math.sin(0.01 * k + i) for i in range(5)])
            slave.doStep(k * CONTROL_PERIOD_S, CONTROL_PERIOD_S)
            rows.append(slave.getReal(out))
    for s in (a, b):
        s.terminate()
        s.freeInstance()
    ra, rb = np.array(ra), np.array(rb)
    assert ra.tobytes() == rb.tobytes(), "two instances with the same inputs differ"
    assert not np.array_equal(ra[0], ra[-1]), "the arm did not move"


def test_fmu_state_serialized_and_restored_through_fmpy(plant):
    """A mid-run state, serialized in one instance and restored in a fresh one, continues bit for bit."""
    split = 100
    a = start(plant, "saver")
    run(plant, a, 0, split)
    state = a.getFMUstate()
    blob = a.serializeFMUstate(state)
    a.freeFMUstate(state)
    want = run(plant, a, split, 100)
    a.terminate()
    a.freeInstance()

    b = start(plant, "restorer")
    restored = b.deSerializeFMUstate(blob)
    b.setFMUstate(restored)
    b.freeFMUstate(restored)
    got = run(plant, b, split, 100)
    assert got.tobytes() == want.tobytes(), "restored run differs from the original"
    dispose(b)


def test_nan_torque_is_rejected_when_set(plant):
    log = LogCapture()
    slave = start(plant, "nan", log)
    try:
        with pytest.raises(FMICallException) as e:
            slave.setReal(value_refs(plant.md, ["tau[3]"]), [float("nan")])
        assert e.value.status >= FMI2_ERROR
    finally:
        dispose(slave)
    assert_logged(log, r"`tau\[3\]` must be finite", "tau[3] = NaN")


def test_zero_substeps_is_rejected(plant):
    name = {"exo_plant_paper": "rk4_substeps", "exo_plant_rapier": "num_solver_iterations"}[
        plant.md.coSimulation.modelIdentifier
    ]
    log = LogCapture()
    slave = new_slave(plant.md, plant.unzipdir, "zero")
    slave.instantiate(callbacks=log.callbacks)
    try:
        with pytest.raises(FMICallException):
            slave.setInteger(value_refs(plant.md, [name]), [0])
    finally:
        dispose(slave)
    assert_logged(log, rf"`{name}` must be >= 1", f"{name} = 0")


def test_huge_torque_is_a_divergence_error(plant):
    log = LogCapture()
    slave = start(plant, "diverge", log)
    try:
        slave.setReal(value_refs(plant.md, joint_names("tau")), [1e12] * 5)
        with pytest.raises(FMICallException) as e:
            slave.doStep(0.0, CONTROL_PERIOD_S)
        assert e.value.status >= FMI2_ERROR
    finally:
        dispose(slave)
    assert_logged(log, r"diverged at t = 0\.000125 s: q", "huge torque")
