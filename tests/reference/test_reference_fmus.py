"""The Modelica Reference FMUs, FMI 2.0 and 3.0, through our master and through fmpy.

For each Reference FMU with Co-Simulation (BouncingBall, Dahlquist, Feedthrough, Stair,
VanDerPol; StateSpace, the array model, in FMI 3.0 only), our generic master
(`cosim_master` example `run_fmu`: one component, every output at start + k*h) must give
fmpy's `simulate_fmu(..., fmi_type='CoSimulation', output_interval=h)` result bit for bit on
the same grid: both call DoStep on the same points, and the FMUs are deterministic. h is the
model's DefaultExperiment stepSize, else its fixedInternalStepSize; the stop time is the
DefaultExperiment's.

Then both are compared with the reference result inside the archive
(`extra/org.fmi-standard.fmi-ls-ref/<model>_out.csv`, fmusim's output) at every time that the
reference has on our grid. That file is printed with a limited number of digits, so the check
is |ours - ref| <= REF_REL * max(1, |ref|) (see REF_REL); the worst deviation per model is
printed (`pytest -s`).

Clocks (Scheduled Execution only) must be refused with an error naming the model and the
reason.
"""

import csv
import io
import math
import os
import subprocess
import sys
import zipfile
from pathlib import Path
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy import simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
RUN_FMU = ROOT / "target" / "release" / "examples" / "run_fmu"
EXOFMU = ROOT / "target" / "release" / "exofmu"

MODELS = {
    "fmi2": ["BouncingBall", "Dahlquist", "Feedthrough", "Stair", "VanDerPol"],
    "fmi3": ["BouncingBall", "Dahlquist", "Feedthrough", "Stair", "VanDerPol", "StateSpace"],
}
# The reference CSVs print about 8 significant digits (e.g. 0.99955855).
REF_REL = 1e-7


def reference_folder() -> Path:
    candidates = [os.environ.get("EXO_REFERENCE_FMUS"), ROOT.parent / "shared" / "reference-fmus",
                  Path("/work/shared/reference-fmus")]
    for c in candidates:
        if c and (Path(c) / "fmi3").is_dir():
            return Path(c)
    raise RuntimeError("no Reference FMUs: set EXO_REFERENCE_FMUS to the folder with fmi2/ and fmi3/")


def description(fmu: Path):
    with zipfile.ZipFile(fmu) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


def experiment(fmu: Path):
    """(start, stop, step): the DefaultExperiment's; without a stepSize, the FMI 3.0 build's
    fixedInternalStepSize (FMI 2.0 has no such attribute; both builds share one C source)."""
    de = description(fmu).find("DefaultExperiment")
    step = de.get("stepSize")
    if step is None:
        cs = description(fmu.parents[1] / "fmi3" / fmu.name).find("CoSimulation")
        step = cs.get("fixedInternalStepSize")
    return float(de.get("startTime", "0")), float(de.get("stopTime")), float(step)


def aliases(fmu: Path, model: str):
    """{'<model>.<alias>': '<model>.<variable>'} of the FMI 3.0 <Alias> elements."""
    out = {}
    variables = description(fmu).find("ModelVariables")
    for v in variables if variables is not None else []:
        for a in v.findall("Alias"):
            out[f"{model}.{a.get('name')}"] = f"{model}.{v.get('name')}"
    return out


def ours(fmu: Path, step: float, stop: float, out: Path):
    if not RUN_FMU.is_file():
        raise RuntimeError(f"{RUN_FMU} missing: cargo build --release -p cosim_master --example run_fmu")
    subprocess.run([str(RUN_FMU), str(fmu), repr(step), repr(stop), str(out)], check=True,
                   capture_output=True, text=True)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    return header, data


def ours_cli(fmu: Path, start: float, step: float, stop: float, out: Path):
    if not EXOFMU.is_file():
        raise RuntimeError(f"{EXOFMU} missing: cargo build --release -p exo_cli")
    subprocess.run([str(EXOFMU), "simulate", str(fmu), "--start-time", repr(start), "--stop-time",
                    repr(stop), "--step", repr(step), "--output", str(out)],
                   check=True, capture_output=True, text=True)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    keep = [j for j, name in enumerate(header) if j == 0 or _numeric(rows[1][j])]
    data = np.array([[float(r[j]) for j in keep] for r in rows[1:]])
    return [header[j] for j in keep], data


def _numeric(cell: str) -> bool:
    try:
        float(cell)
        return True
    except ValueError:
        return False


def fmpy_columns(result, model: str):
    """fmpy's result as {'<model>.<name>' or '<model>.<name>[i]': float64 array}."""
    columns = {}
    for name in result.dtype.names:
        if name == "time":
            continue
        values = result[name]
        if values.dtype.kind in "SUO":  # String and Binary outputs are not recorded by ours
            continue
        values = values.astype(np.float64)
        if values.ndim == 1:
            columns[f"{model}.{name}"] = values
        else:
            flat = values.reshape(values.shape[0], -1)
            for i in range(flat.shape[1]):
                columns[f"{model}.{name}[{i + 1}]"] = flat[:, i]
    return columns


def reference_rows(fmu: Path, model: str):
    with zipfile.ZipFile(fmu) as z:
        text = z.read(f"extra/org.fmi-standard.fmi-ls-ref/{model}_out.csv").decode()
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    out = []
    for r in body:
        values = {}
        for name, cell in zip(header[1:], r[1:]):
            parts = cell.split()
            try:
                numbers = [float({"true": 1, "false": 0}.get(p, p)) for p in parts]
            except ValueError:
                continue  # String / Binary
            if len(numbers) == 1:
                values[f"{model}.{name}"] = numbers[0]
            else:
                for i, v in enumerate(numbers):
                    values[f"{model}.{name}[{i + 1}]"] = v
        out.append((float(r[0]), values))
    return out


CASES = [(v, m) for v, models in MODELS.items() for m in models]


@pytest.mark.parametrize("version,model", CASES, ids=[f"{v}-{m}" for v, m in CASES])
def test_master_equals_fmpy_and_the_reference(version, model, tmp_path):
    fmu = reference_folder() / version / f"{model}.fmu"
    start, stop, step = experiment(fmu)
    header, data = ours(fmu, step, stop, tmp_path / "ours.csv")
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", start_time=start, stop_time=stop,
                          output_interval=step)
    theirs = fmpy_columns(result, model)

    # Same grid, same rows.
    assert data.shape[0] == len(result), f"{len(result)} fmpy rows, {data.shape[0]} ours"
    assert np.array_equal(data[:, 0], result["time"]), "time grids differ"
    # fmpy also records FMI 3.0 <Alias> names (same value reference): ours records each
    # variable once; an alias column must be fmpy's primary column, bit for bit.
    for alias, primary in aliases(fmu, model).items():
        if alias in theirs:
            assert np.array_equal(theirs.pop(alias), theirs[primary]), alias
    assert set(header[1:]) == set(theirs), f"columns: ours {header[1:]}, fmpy {sorted(theirs)}"
    differing = [c for j, c in enumerate(header[1:], start=1)
                 if not np.array_equal(data[:, j].view(np.uint64), theirs[c].view(np.uint64))]
    assert not differing, f"not bit-identical to fmpy: {differing}"

    # `exofmu simulate` (its own fmpy-like loop over the same importer): the same numbers.
    header_cli, data_cli = ours_cli(fmu, start, step, stop, tmp_path / "cli.csv")
    assert np.array_equal(data_cli[:, 0], result["time"]), "exofmu simulate: time grids differ"
    for j, c in enumerate(header_cli[1:], start=1):
        assert np.array_equal(data_cli[:, j].view(np.uint64), theirs[f"{model}.{c}"].view(np.uint64)), \
            f"exofmu simulate: {c} not bit-identical to fmpy"
    assert len(header_cli) == len(header), "exofmu simulate records the same outputs"

    # The archive's reference result, where its times are on our grid.
    worst, compared = 0.0, 0
    for t, values in reference_rows(fmu, model):
        k = round((t - start) / step)
        if not (0 <= k < data.shape[0]) or not math.isclose(data[k, 0], t, rel_tol=1e-12, abs_tol=1e-12):
            continue
        for j, c in enumerate(header[1:], start=1):
            if c in values:
                dev = abs(data[k, j] - values[c]) / max(1.0, abs(values[c]))
                worst = max(worst, dev)
                compared += 1
    print(f"{version} {model}: {data.shape[0]} rows x {len(header) - 1} columns bit-identical to fmpy; "
          f"reference CSV: {compared} values compared, worst relative deviation {worst:.3g}")
    assert compared > 0, "no reference value on our grid"
    assert worst <= REF_REL, f"reference CSV deviation {worst:.3g} > {REF_REL}"


def test_clocks_is_refused_with_the_reason(tmp_path):
    fmu = reference_folder() / "fmi3" / "Clocks.fmu"
    run = subprocess.run([str(RUN_FMU), str(fmu), "0.1", "1", str(tmp_path / "c.csv")],
                         capture_output=True, text=True)
    assert run.returncode != 0
    assert "Clocks" in run.stderr and "Scheduled Execution" in run.stderr, run.stderr
