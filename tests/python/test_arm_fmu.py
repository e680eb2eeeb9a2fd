"""The arm controller FMUs (`exofmu fmu arm`, built by `bash fmu/exo_arm_controller/build.sh`)
under fmpy: the planar 2-link (N = 2) and the Panda (N = 7), each in FMI 2.0 (ARM.fmu) and FMI
3.0 (ARM-fmi3.fmu).

- fmpy validates each archive (FMI 3.0: against fmpy's 3.0 schemas) and reads its
  modelDescription: the variables are sized to the arm's N (FMI 2.0: q[1]..q[N]; FMI 3.0: q a
  Float64 array with <Dimension start="N"/>), the documentation names the URDF robot, N and the
  joints;
- a native run replayed: each period's measured q, q̇ and reference x_d, ẋ_d, ẍ_d from
  `target/arm-fmu-replay/ARM.csv` (written by `cargo test -p cosim_master --test arm_fmu` from
  the native rigid-body loop of the example scenario, 1 s) go into the FMU, whose τ must equal
  the native τ bit for bit (the same Rust arithmetic in the same order; the CSV holds shortest
  round-trip decimals, so Python's float() reads the exact doubles);
  in FMI 3.0 the same rows go in as arrays (one fmi3SetFloat64 of the five input arrays, one
  fmi3GetFloat64 of tau) and τ must equal the native τ bit for bit too;
- an FMU whose resources/ hold an arm of another N is refused at fmi2Instantiate
  (fmi3InstantiateCoSimulation) with the message through the FMI logger.
"""

from __future__ import annotations

import pytest
from fmpy import extract, read_model_description

from arm_support import (ARMS, Log3, arm_archive, assert_another_n_is_refused, check_fmi2_variables,
                         check_fmi3_arrays, documentation, names, new_slave3, replay_rows, valid_description)
from fmu_support import CONTROL_PERIOD_S, LogCapture, new_slave, value_refs

INPUTS = ["q", "qd", "q_ref", "qd_ref", "qdd_ref"]


def arm_fmu(arm: str, suffix: str = ""):
    """target/fmu/exo_arm_controller-ARM.fmu (suffix "-fmi3": the FMI 3.0 archive)."""
    return arm_archive("exo_arm_controller", arm, suffix)


def controller_rows(arm: str) -> list[dict[str, float]]:
    return replay_rows("arm-fmu-replay", arm, "arm_fmu")


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_fmpy_validates_the_arm_fmu_and_its_variables_have_n_joints(arm):
    robot, n = ARMS[arm]
    path = arm_fmu(arm)
    md = valid_description(path, "exo_arm_controller")
    have = check_fmi2_variables(md, INPUTS + ["tau", "v_o", "w0", "tau_max"], n)
    assert "constant_set" not in have and "use_internal_reference" not in have
    doc = documentation(path)
    assert f"<code>{robot}</code>, {n} joints" in doc
    assert doc.count("joint <code>") == n


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_fmu_replays_the_native_torques_bit_for_bit(arm, tmp_path):
    _, n = ARMS[arm]
    path = arm_fmu(arm)
    md = read_model_description(str(path))
    rows = controller_rows(arm)
    assert len(rows) > 1000
    unzipdir = extract(str(path), unzipdir=str(tmp_path / "fmu"))
    log = LogCapture()
    slave = new_slave(md, unzipdir, f"replay-{arm}")
    inputs = [f"{b}[{i}]" for b in INPUTS for i in range(1, n + 1)]
    vr_in, vr_tau = value_refs(md, inputs), value_refs(md, names("tau", n))
    slave.instantiate(callbacks=log.callbacks)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        worst = 0.0
        for k, row in enumerate(rows):
            slave.setReal(vr_in, [row[name] for name in inputs])
            tau = slave.getReal(vr_tau)
            native = [row[name] for name in names("tau", n)]
            assert tau == native, f"{arm}: period {k} (t = {row['t_s']} s): {tau} != {native}"
            worst = max(worst, max(abs(a - b) for a, b in zip(tau, native)))
            slave.doStep(row["t_s"], CONTROL_PERIOD_S)
        assert worst == 0.0
    finally:
        slave.terminate()
        slave.freeInstance()


def test_an_arm_of_another_n_is_refused_through_the_logger(tmp_path):
    assert_another_n_is_refused(arm_fmu("planar-2link"), "exo_arm_controller.toml", tmp_path)


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_fmpy_validates_the_fmi3_arm_fmu_and_its_arrays_have_n_elements(arm):
    robot, n = ARMS[arm]
    path = arm_fmu(arm, "-fmi3")
    md = valid_description(path, "exo_arm_controller")
    check_fmi3_arrays(md, INPUTS + ["tau", "v_o", "s", "s_o", "e1", "e2", "w0", "z0", "tau_max"], n)
    doc = documentation(path)
    assert f"<code>{robot}</code>, {n} joints" in doc
    assert "An FMI 3.0 Co-Simulation FMU" in doc
    assert doc.count("joint <code>") == n


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_fmi3_fmu_replays_the_native_torques_bit_for_bit(arm, tmp_path):
    _, n = ARMS[arm]
    path = arm_fmu(arm, "-fmi3")
    md = read_model_description(str(path))
    rows = controller_rows(arm)
    assert len(rows) > 1000
    unzipdir = extract(str(path), unzipdir=str(tmp_path / "fmu"))
    by_name = {v.name: v.valueReference for v in md.modelVariables}
    vr_in, vr_tau = [by_name[b] for b in INPUTS], [by_name["tau"]]
    columns = [f"{b}[{i}]" for b in INPUTS for i in range(1, n + 1)]
    log = Log3()
    slave = new_slave3(md, unzipdir, f"replay3-{arm}")
    slave.instantiate(logMessage=log.callback)
    try:
        slave.enterInitializationMode(startTime=0.0)
        slave.exitInitializationMode()
        for k, row in enumerate(rows):
            slave.setFloat64(vr_in, [row[c] for c in columns])
            tau = slave.getFloat64(vr_tau, nValues=n)
            native = [row[c] for c in names("tau", n)]
            assert list(tau) == native, f"{arm}: period {k} (t = {row['t_s']} s): {tau} != {native}"
            slave.doStep(row["t_s"], CONTROL_PERIOD_S)
        assert any(x != 0.0 for x in tau), "the controller acted"
    finally:
        slave.terminate()
        slave.freeInstance()
    assert "Error" not in log.text(), log.text()


def test_an_arm_of_another_n_is_refused_through_the_fmi3_logger(tmp_path):
    assert_another_n_is_refused(arm_fmu("planar-2link", "-fmi3"), "exo_arm_controller.toml", tmp_path)
