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

import csv
import shutil
import zipfile
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback
from fmpy.validation import validate_fmu

from fmu_support import LogCapture, new_slave, value_refs

REPO_ROOT = Path(__file__).resolve().parents[2]
ARMS = {"planar-2link": ("planar_2link", 2), "panda": ("panda", 7)}
CONTROL_PERIOD_S = 1.25e-4


INPUTS = ["q", "qd", "q_ref", "qd_ref", "qdd_ref"]


def arm_fmu(arm: str, suffix: str = "") -> Path:
    """target/fmu/exo_arm_controller-ARM.fmu (suffix "-fmi3": the FMI 3.0 archive)."""
    path = REPO_ROOT / "target" / "fmu" / f"exo_arm_controller-{arm}{suffix}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `bash fmu/exo_arm_controller/build.sh`")
    return path


def names(base: str, n: int) -> list[str]:
    return [f"{base}[{i}]" for i in range(1, n + 1)]


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_fmpy_validates_the_arm_fmu_and_its_variables_have_n_joints(arm):
    robot, n = ARMS[arm]
    path = arm_fmu(arm)
    problems = validate_fmu(str(path))
    assert problems == [], "fmpy.validation.validate_fmu found:\n" + "\n".join(problems)
    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == "exo_arm_controller"
    have = {v.name for v in md.modelVariables}
    for base in ["q", "qd", "q_ref", "qd_ref", "qdd_ref", "tau", "v_o", "w0", "tau_max"]:
        assert set(names(base, n)) <= have, base
        assert f"{base}[{n + 1}]" not in have, base
    assert "constant_set" not in have and "use_internal_reference" not in have
    with zipfile.ZipFile(path) as z:
        doc = z.read("documentation/index.html").decode()
    assert f"<code>{robot}</code>, {n} joints" in doc
    assert doc.count("joint <code>") == n


def replay_rows(arm: str) -> list[dict[str, float]]:
    path = REPO_ROOT / "target" / "arm-fmu-replay" / f"{arm}.csv"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo test --release -p cosim_master --test arm_fmu`")
    with path.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_fmu_replays_the_native_torques_bit_for_bit(arm, tmp_path):
    _, n = ARMS[arm]
    path = arm_fmu(arm)
    md = read_model_description(str(path))
    rows = replay_rows(arm)
    assert len(rows) > 1000
    unzipdir = extract(str(path), unzipdir=str(tmp_path / "fmu"))
    log = LogCapture()
    slave = new_slave(md, unzipdir, f"replay-{arm}")
    inputs = [f"{b}[{i}]" for b in ["q", "qd", "q_ref", "qd_ref", "qdd_ref"] for i in range(1, n + 1)]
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


def with_the_panda_in_the_2link_fmu(tmp_path, suffix: str = ""):
    """The 2-link archive (suffix "-fmi3": FMI 3.0) unpacked, its manifest pointing at the
    Panda's arm file: its model description and folder."""
    path = arm_fmu("planar-2link", suffix)
    md = read_model_description(str(path))
    unzipdir = Path(extract(str(path), unzipdir=str(tmp_path / "fmu")))
    resources = unzipdir / "resources"
    for f in ["panda.toml", "panda.urdf"]:
        shutil.copy(REPO_ROOT / "models" / "arms" / f, resources / f)
    manifest = resources / "exo_arm_controller.toml"
    manifest.write_text(manifest.read_text().replace("planar-2link.toml", "panda.toml"))
    return md, unzipdir


def test_an_arm_of_another_n_is_refused_through_the_logger(tmp_path):
    md, unzipdir = with_the_panda_in_the_2link_fmu(tmp_path)
    log = LogCapture()
    slave = new_slave(md, unzipdir, "wrong-n")
    with pytest.raises(Exception):
        slave.instantiate(callbacks=log.callbacks)
    assert "has 7 movable joints, but the modelDescription declares 2" in log.text(), log.text()


class Log3:
    """An fmi3LogMessageCallback that records the FMU's messages (keep it alive with the
    instance)."""

    def __init__(self):
        self.messages: list[str] = []

        def log(_environment, status, category, message):
            self.messages.append(f"[{status}] {category.decode()}: {message.decode()}")

        self.callback = fmi3LogMessageCallback(log)

    def text(self) -> str:
        return "\n".join(self.messages)


def new_slave3(md, unzipdir, name: str) -> FMU3Slave:
    return FMU3Slave(guid=md.instantiationToken, unzipDirectory=str(unzipdir), instanceName=name,
                     modelIdentifier=md.coSimulation.modelIdentifier)


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_fmpy_validates_the_fmi3_arm_fmu_and_its_arrays_have_n_elements(arm):
    robot, n = ARMS[arm]
    path = arm_fmu(arm, "-fmi3")
    problems = validate_fmu(str(path))
    assert problems == [], "fmpy.validation.validate_fmu found:\n" + "\n".join(problems)
    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.modelIdentifier == "exo_arm_controller" and md.modelExchange is None
    by_name = {v.name: v for v in md.modelVariables}
    for base in INPUTS + ["tau", "v_o", "s", "s_o", "e1", "e2", "w0", "z0", "tau_max"]:
        assert [int(d.start) for d in by_name[base].dimensions] == [n], base
        assert by_name[base].type == "Float64", base
    assert by_name["time"].causality == "independent"
    assert "q[1]" not in by_name and "constant_set" not in by_name
    assert md.outputs and md.initialUnknowns, "ModelStructure"
    with zipfile.ZipFile(path) as z:
        doc = z.read("documentation/index.html").decode()
    assert f"<code>{robot}</code>, {n} joints" in doc
    assert "An FMI 3.0 Co-Simulation FMU" in doc
    assert doc.count("joint <code>") == n


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_fmi3_fmu_replays_the_native_torques_bit_for_bit(arm, tmp_path):
    _, n = ARMS[arm]
    path = arm_fmu(arm, "-fmi3")
    md = read_model_description(str(path))
    rows = replay_rows(arm)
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
    md, unzipdir = with_the_panda_in_the_2link_fmu(tmp_path, "-fmi3")
    log = Log3()
    slave = new_slave3(md, unzipdir, "wrong-n-fmi3")
    with pytest.raises(Exception):
        slave.instantiate(logMessage=log.callback)
    assert "has 7 movable joints, but the modelDescription declares 2" in log.text(), log.text()
    assert "fmi3InstantiateCoSimulation" in log.text(), log.text()
