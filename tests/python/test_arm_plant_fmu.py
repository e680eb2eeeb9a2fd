"""The arm plant FMUs (`exofmu fmu arm-plant`, built by `bash fmu/exo_arm_plant/build.sh`) under
fmpy: the planar 2-link (N = 2) and the Panda (N = 7), each packed with its example scenario's
plant, in FMI 2.0 (ARM.fmu) and FMI 3.0 (ARM-fmi3.fmu).

- fmpy validates each archive (FMI 3.0: against fmpy's 3.0 schemas) and reads its
  modelDescription: the variables are sized to the arm's N (FMI 2.0: q[1]..q[N], the loads per
  joint; FMI 3.0: Float64 arrays with <Dimension start="N"/>), the documentation names the URDF
  robot, N and the joints;
- a closed-loop run replayed: each period's torque from `target/arm-plant-replay/ARM.csv`
  (written by `cargo test -p cosim_master --test arm_plant_fmu` from the native rigid-body loop
  of the example scenario, 1 s) goes into the FMI 2.0 and the FMI 3.0 FMU side by side, whose q,
  q̇ before every step must equal the native ones bit for bit, and so each other (the same Rust
  arithmetic; the CSV holds shortest round-trip decimals, so Python's float() reads the exact
  doubles);
- an FMU whose resources/ hold an arm of another N is refused at fmi2Instantiate
  (fmi3InstantiateCoSimulation) with the message through the FMI logger.
"""

from __future__ import annotations

import pytest
from fmpy import extract, read_model_description

from arm_support import (ARMS, Log3, arm_archive, assert_another_n_is_refused, check_fmi2_variables,
                         check_fmi3_arrays, documentation, names, new_slave3, replay_rows, valid_description)
from fmu_support import CONTROL_PERIOD_S, LogCapture, new_slave, value_refs

JOINT_VECTORS = ["tau", "tau_d", "q", "qd", "qdd", "q0", "k_s", "k_d", "intent_offset"]


def plant_fmu(arm: str, suffix: str = ""):
    """target/fmu/exo_arm_plant-ARM.fmu (suffix "-fmi3": the FMI 3.0 archive)."""
    return arm_archive("exo_arm_plant", arm, suffix)


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_fmpy_validates_the_arm_plant_fmu_and_its_variables_have_n_joints(arm):
    robot, n = ARMS[arm]
    path = plant_fmu(arm)
    md = valid_description(path, "exo_arm_plant")
    have = check_fmi2_variables(md, JOINT_VECTORS, n)
    assert "rk4_substeps" in have and "constant_set" not in have
    doc = documentation(path)
    assert f"<code>{robot}</code>, {n} movable joints" in doc
    assert doc.count("joint <code>") == n


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_fmpy_validates_the_fmi3_arm_plant_fmu_and_its_arrays_have_n_elements(arm):
    robot, n = ARMS[arm]
    path = plant_fmu(arm, "-fmi3")
    md = valid_description(path, "exo_arm_plant")
    by_name = check_fmi3_arrays(md, JOINT_VECTORS, n)
    assert by_name["rk4_substeps"].type == "Int32"
    doc = documentation(path)
    assert f"<code>{robot}</code>, {n} movable joints" in doc
    assert "An FMI 3.0 Co-Simulation FMU" in doc
    assert doc.count("joint <code>") == n


class Plant2:
    """The FMI 2.0 archive under fmpy, stepped with a torque vector."""

    def __init__(self, arm: str, n: int, tmp_path):
        path = plant_fmu(arm)
        md = read_model_description(str(path))
        unzipdir = extract(str(path), unzipdir=str(tmp_path / "fmu2"))
        self.log = LogCapture()
        self.slave = new_slave(md, unzipdir, f"replay-{arm}")
        self.vr_state = value_refs(md, names("q", n) + names("qd", n))
        self.vr_tau = value_refs(md, names("tau", n))
        self.slave.instantiate(callbacks=self.log.callbacks)
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()
        self.slave.exitInitializationMode()

    def state(self) -> list[float]:
        return list(self.slave.getReal(self.vr_state))

    def step(self, t_s: float, tau: list[float]):
        self.slave.setReal(self.vr_tau, tau)
        self.slave.doStep(t_s, CONTROL_PERIOD_S)


class Plant3:
    """The FMI 3.0 archive under fmpy: q, q̇ read as one fmi3GetFloat64 of two arrays, τ set as
    one array."""

    def __init__(self, arm: str, n: int, tmp_path):
        path = plant_fmu(arm, "-fmi3")
        md = read_model_description(str(path))
        unzipdir = extract(str(path), unzipdir=str(tmp_path / "fmu3"))
        by_name = {v.name: v.valueReference for v in md.modelVariables}
        self.n = n
        self.vr_state, self.vr_tau = [by_name["q"], by_name["qd"]], [by_name["tau"]]
        self.log = Log3()
        self.slave = new_slave3(md, unzipdir, f"replay3-{arm}")
        self.slave.instantiate(logMessage=self.log.callback)
        self.slave.enterInitializationMode(startTime=0.0)
        self.slave.exitInitializationMode()

    def state(self) -> list[float]:
        return list(self.slave.getFloat64(self.vr_state, nValues=2 * self.n))

    def step(self, t_s: float, tau: list[float]):
        self.slave.setFloat64(self.vr_tau, tau)
        self.slave.doStep(t_s, CONTROL_PERIOD_S)


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_both_versions_replay_the_native_states_bit_for_bit(arm, tmp_path):
    _, n = ARMS[arm]
    rows = replay_rows("arm-plant-replay", arm, "arm_plant_fmu")
    assert len(rows) > 1000
    state = names("q", n) + names("qd", n)
    plants = {"FMI 2.0": Plant2(arm, n, tmp_path), "FMI 3.0": Plant3(arm, n, tmp_path)}
    try:
        moved = 0.0
        for k, row in enumerate(rows):
            native = [row[name] for name in state]
            tau = [row[name] for name in names("tau", n)]
            for version, plant in plants.items():
                got = plant.state()
                assert got == native, (
                    f"{arm} {version}: period {k} (t = {row['t_s']} s): {got} != {native}")
                plant.step(row["t_s"], tau)
            moved = max(moved, max(abs(a - b) for a, b in zip(native, [rows[0][s] for s in state])))
        # The arm moved (a resting arm would replay trivially).
        assert moved > 1e-3, moved
    finally:
        for plant in plants.values():
            plant.slave.terminate()
            plant.slave.freeInstance()
    assert "Error" not in plants["FMI 3.0"].log.text(), plants["FMI 3.0"].log.text()


def test_an_arm_of_another_n_is_refused_through_the_logger(tmp_path):
    assert_another_n_is_refused(plant_fmu("planar-2link"), "exo_arm_plant.toml", tmp_path)


def test_an_arm_of_another_n_is_refused_through_the_fmi3_logger(tmp_path):
    assert_another_n_is_refused(plant_fmu("planar-2link", "-fmi3"), "exo_arm_plant.toml", tmp_path)
