"""The arm plant FMUs (`exofmu fmu arm-plant`, built by `bash fmu/exo_arm_plant/build.sh`) under
fmpy: the planar 2-link (N = 2) and the Panda (N = 7), each packed with its example scenario's
plant.

- fmpy validates each archive and reads its modelDescription: the variables are sized to the
  arm's N (q[1]..q[N], the loads per joint), the documentation names the URDF robot, N and the
  joints;
- a closed-loop run replayed: each period's torque from `target/arm-plant-replay/ARM.csv`
  (written by `cargo test -p cosim_master --test arm_plant_fmu` from the native rigid-body loop
  of the example scenario, 1 s) goes into the FMU, whose q, q̇ before every step must equal the
  native ones bit for bit (the same Rust arithmetic; the CSV holds shortest round-trip decimals,
  so Python's float() reads the exact doubles);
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

from fmu_support import CONTROL_PERIOD_S, REPO_ROOT, LogCapture, new_slave, value_refs
from test_arm_fmu import ARMS, names


def plant_fmu(arm: str) -> Path:
    path = REPO_ROOT / "target" / "fmu" / f"exo_arm_plant-{arm}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `bash fmu/exo_arm_plant/build.sh`")
    return path


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_fmpy_validates_the_arm_plant_fmu_and_its_variables_have_n_joints(arm):
    robot, n = ARMS[arm]
    path = plant_fmu(arm)
    problems = validate_fmu(str(path))
    assert problems == [], "fmpy.validation.validate_fmu found:\n" + "\n".join(problems)
    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == "exo_arm_plant"
    have = {v.name for v in md.modelVariables}
    for base in ["tau", "tau_d", "q", "qd", "qdd", "q0", "k_s", "k_d", "intent_offset"]:
        assert set(names(base, n)) <= have, base
        assert f"{base}[{n + 1}]" not in have, base
    assert "rk4_substeps" in have and "constant_set" not in have
    with zipfile.ZipFile(path) as z:
        doc = z.read("documentation/index.html").decode()
    assert f"<code>{robot}</code>, {n} movable joints" in doc
    assert doc.count("joint <code>") == n


def replay_rows(arm: str) -> list[dict[str, float]]:
    path = REPO_ROOT / "target" / "arm-plant-replay" / f"{arm}.csv"
    if not path.is_file():
        pytest.fail(
            f"{path} is missing: run `cargo test --release -p cosim_master --test arm_plant_fmu`"
        )
    with path.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


@pytest.mark.parametrize("arm", sorted(ARMS))
def test_the_fmu_replays_the_native_states_bit_for_bit(arm, tmp_path):
    _, n = ARMS[arm]
    path = plant_fmu(arm)
    md = read_model_description(str(path))
    rows = replay_rows(arm)
    assert len(rows) > 1000
    unzipdir = extract(str(path), unzipdir=str(tmp_path / "fmu"))
    log = LogCapture()
    slave = new_slave(md, unzipdir, f"replay-{arm}")
    state = names("q", n) + names("qd", n)
    vr_state, vr_tau = value_refs(md, state), value_refs(md, names("tau", n))
    slave.instantiate(callbacks=log.callbacks)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        moved = 0.0
        for k, row in enumerate(rows):
            got = slave.getReal(vr_state)
            native = [row[name] for name in state]
            assert got == native, f"{arm}: period {k} (t = {row['t_s']} s): {got} != {native}"
            moved = max(moved, max(abs(a - b) for a, b in zip(got, [rows[0][s] for s in state])))
            slave.setReal(vr_tau, [row[name] for name in names("tau", n)])
            slave.doStep(row["t_s"], CONTROL_PERIOD_S)
        # The arm moved (a resting arm would replay trivially).
        assert moved > 1e-3, moved
    finally:
        slave.terminate()
        slave.freeInstance()


def test_an_arm_of_another_n_is_refused_through_the_logger(tmp_path):
    path = plant_fmu("planar-2link")
    md = read_model_description(str(path))
    unzipdir = Path(extract(str(path), unzipdir=str(tmp_path / "fmu")))
    resources = unzipdir / "resources"
    for f in ["panda.toml", "panda.urdf"]:
        shutil.copy(REPO_ROOT / "models" / "arms" / f, resources / f)
    manifest = resources / "exo_arm_plant.toml"
    manifest.write_text(manifest.read_text().replace("planar-2link.toml", "panda.toml"))
    log = LogCapture()
    slave = new_slave(md, unzipdir, "wrong-n")
    with pytest.raises(Exception):
        slave.instantiate(callbacks=log.callbacks)
    assert "has 7 movable joints, but the modelDescription declares 2" in log.text(), log.text()
