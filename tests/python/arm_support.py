"""What the arm FMUs' fmpy tests (test_arm_fmu.py, test_arm_plant_fmu.py) share: the example
arms, the archives' paths, the replay CSVs the Rust tests write, the FMI 3.0 logger and slave,
the checks of a description sized to N, and an archive whose resources/ name another arm."""

from __future__ import annotations

import csv
import shutil
import zipfile
from pathlib import Path

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback
from fmpy.validation import validate_fmu

from fmu_support import REPO_ROOT, LogCapture, new_slave

# The example arms: URDF robot name and joint count.
ARMS = {"planar-2link": ("planar_2link", 2), "panda": ("panda", 7)}


def names(base: str, n: int) -> list[str]:
    return [f"{base}[{i}]" for i in range(1, n + 1)]


def arm_archive(model_identifier: str, arm: str, suffix: str = "") -> Path:
    """target/fmu/MODEL-ARM.fmu (suffix "-fmi3": the FMI 3.0 archive)."""
    path = REPO_ROOT / "target" / "fmu" / f"{model_identifier}-{arm}{suffix}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `bash fmu/{model_identifier}/build.sh`")
    return path


def replay_rows(folder: str, arm: str, test: str) -> list[dict[str, float]]:
    """target/FOLDER/ARM.csv, written by `cargo test -p cosim_master --test TEST`."""
    path = REPO_ROOT / "target" / folder / f"{arm}.csv"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `cargo test --release -p cosim_master --test {test}`")
    with path.open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def valid_description(path: Path, model_identifier: str):
    """fmpy validates the archive; its model description."""
    problems = validate_fmu(str(path))
    assert problems == [], "fmpy.validation.validate_fmu found:\n" + "\n".join(problems)
    md = read_model_description(str(path))
    assert md.coSimulation.modelIdentifier == model_identifier
    return md


def check_fmi2_variables(md, bases: list[str], n: int) -> set[str]:
    """Each base is q[1]..q[N] and no q[N+1]; the variables' names."""
    have = {v.name for v in md.modelVariables}
    for base in bases:
        assert set(names(base, n)) <= have, base
        assert f"{base}[{n + 1}]" not in have, base
    return have


def check_fmi3_arrays(md, bases: list[str], n: int) -> dict:
    """FMI 3.0: each base is one Float64 array of N, `time` the independent variable, no q[1];
    the variables by name."""
    assert md.fmiVersion == "3.0" and md.modelExchange is None
    by_name = {v.name: v for v in md.modelVariables}
    for base in bases:
        assert [int(d.start) for d in by_name[base].dimensions] == [n], base
        assert by_name[base].type == "Float64", base
    assert by_name["time"].causality == "independent"
    assert "q[1]" not in by_name and "constant_set" not in by_name
    assert md.outputs and md.initialUnknowns, "ModelStructure"
    return by_name


def documentation(path: Path) -> str:
    with zipfile.ZipFile(path) as z:
        return z.read("documentation/index.html").decode()


def with_the_panda_in_the_2link_fmu(path: Path, manifest: str, tmp_path):
    """The 2-link archive `path` unpacked, its manifest `resources/MANIFEST` pointing at the
    Panda's arm file: its model description and folder."""
    md = read_model_description(str(path))
    unzipdir = Path(extract(str(path), unzipdir=str(tmp_path / "fmu")))
    resources = unzipdir / "resources"
    for f in ["panda.toml", "panda.urdf"]:
        shutil.copy(REPO_ROOT / "models" / "arms" / f, resources / f)
    manifest_path = resources / manifest
    manifest_path.write_text(manifest_path.read_text().replace("planar-2link.toml", "panda.toml"))
    return md, unzipdir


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


# The message both FMUs log for an arm of another N than the modelDescription.
WRONG_N = "has 7 movable joints, but the modelDescription declares 2"


def assert_another_n_is_refused(path: Path, manifest: str, tmp_path):
    """The 2-link archive `path` (FMI 2.0, or 3.0 if its name ends in `-fmi3.fmu`) with the
    Panda's arm in its manifest `resources/MANIFEST`: instantiation fails, the FMU's logger naming
    the rule (and, in FMI 3.0, the function that refused)."""
    md, unzipdir = with_the_panda_in_the_2link_fmu(path, manifest, tmp_path)
    if path.name.endswith("-fmi3.fmu"):
        log = Log3()
        slave = new_slave3(md, unzipdir, "wrong-n-fmi3")
        with pytest.raises(Exception):
            slave.instantiate(logMessage=log.callback)
        assert "fmi3InstantiateCoSimulation" in log.text(), log.text()
    else:
        log = LogCapture()
        slave = new_slave(md, unzipdir, "wrong-n")
        with pytest.raises(Exception):
            slave.instantiate(callbacks=log.callbacks)
    assert WRONG_N in log.text(), log.text()
