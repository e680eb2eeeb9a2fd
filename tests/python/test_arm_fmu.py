"""The arm controller FMUs (`exofmu fmu arm`, built by `bash fmu/exo_arm_controller/build.sh`)
under fmpy: the planar 2-link (N = 2) and the Panda (N = 7).

- fmpy validates each archive and reads its modelDescription: the variables are sized to the
  arm's N (q[1]..q[N]), the documentation names the URDF robot, N and the joints;
- a native run replayed: each period's measured q, q̇ and reference x_d, ẋ_d, ẍ_d from
  `target/arm-fmu-replay/ARM.csv` (written by `cargo test -p cosim_master --test arm_fmu` from
  the native rigid-body loop of the example scenario, 1 s) go into the FMU, whose τ must equal
  the native τ bit for bit (the same Rust arithmetic in the same order; the CSV holds shortest
  round-trip decimals, so Python's float() reads the exact doubles);
- an FMU whose resources/ hold an arm of another N is refused at fmi2Instantiate with the
  message through the FMI logger.
"""

from __future__ import annotations

import csv
import shutil
import zipfile
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.validation import validate_fmu

from fmu_support import LogCapture, new_slave, value_refs

REPO_ROOT = Path(__file__).resolve().parents[2]
ARMS = {"planar-2link": ("planar_2link", 2), "panda": ("panda", 7)}
CONTROL_PERIOD_S = 1.25e-4


def arm_fmu(arm: str) -> Path:
    path = REPO_ROOT / "target" / "fmu" / f"exo_arm_controller-{arm}.fmu"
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


def test_an_arm_of_another_n_is_refused_through_the_logger(tmp_path):
    path = arm_fmu("planar-2link")
    md = read_model_description(str(path))
    unzipdir = Path(extract(str(path), unzipdir=str(tmp_path / "fmu")))
    resources = unzipdir / "resources"
    for f in ["panda.toml", "panda.urdf"]:
        shutil.copy(REPO_ROOT / "models" / "arms" / f, resources / f)
    manifest = resources / "exo_arm_controller.toml"
    manifest.write_text(manifest.read_text().replace("planar-2link.toml", "panda.toml"))
    log = LogCapture()
    slave = new_slave(md, unzipdir, "wrong-n")
    with pytest.raises(Exception):
        slave.instantiate(callbacks=log.callbacks)
    assert "has 7 movable joints, the modelDescription declares 2" in log.text(), log.text()
