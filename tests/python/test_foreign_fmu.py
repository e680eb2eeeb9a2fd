"""`exofmu simulate` (the project's FMU importer, crates/fmi_import) against fmpy 0.3.32.

(a) a foreign FMU: tests/python/plants/MassSpringDamper.py built by pythonfmu 0.7.0 in the test
session; fmpy's validate_fmu problems for it are recorded, not failed on; (b) the same FMU run by
`exofmu simulate` and by fmpy's simulate_fmu with the same input (force = sin(3 t)) and start value;
(c) the controller FMU (target/fmu/exo_controller.fmu) run by both on its internal reference.

Why (b) and (c) are not bit-identical. simulate_fmu (fmpy/simulation.py, simulateCS) calls
fmi2DoStep(t_k, h_k) with t_k = start + k*dt and h_k = t_{k+1} - t_k, while `exofmu simulate` calls
fmi2DoStep(t_k, h) with the same t_k (t0 + k*h, the same float) but h itself. t_{k+1} - t_k is
exact (Sterbenz) but differs from h by the rounding of t_{k+1} and t_k: up to 2.1e-16 for h = 0.01
(198 of the 200 steps), and for h = 1.25e-4 on 792 of 800 steps. Both FMUs integrate with the step
they are given (the plant: 10 RK4 sub-steps of h/10; the controller: its observer over h), so their
states differ in the last bits. The inputs are applied identically (fmpy's linear interpolation at a
sample time returns that sample exactly, and exofmu's zero-order hold picks the same row), the times
t_k are the same floats, and the differences do not accumulate, because sum(h_k) telescopes to
t_N: after k steps the two runs' integrated times (t_k and k*h in exact arithmetic) differ by at
most half an ulp of t_k. The `*_differs_from_fmpy_only_by_the_step_sizes` tests prove this: a
third, in-process driver (fmpy's FMU2Slave in exofmu's calling sequence) reproduces exofmu's CSV bit
for bit with h, and simulate_fmu's result bit for bit with fmpy's h_k. Observed: max
|exofmu - fmpy| = 1.6e-15 for x, v (values O(1)), and 7.3e-11 for tau (|tau| up to 9.9e4, i.e.
9.8e-16 relative). Hence FMPY_TOL below.

Run with `bash tests/python/run.sh`.
"""

from __future__ import annotations

import csv
import math
import os
import shutil
import subprocess
import sysconfig
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from fmu_support import (
    BUILD_HINT,
    CONTROL_PERIOD_S,
    FMU_PATH,
    REPO_ROOT,
    exofmu_bin,
    joint_names,
    new_slave,
)

PYTHONFMU = REPO_ROOT / "target" / "py-venv" / "bin" / "pythonfmu"
PLANT_SRC = Path(__file__).with_name("plants") / "MassSpringDamper.py"

# The foreign-FMU run: force = sin(3 t) sampled at t_k = k*H, stiffness 9 instead of 4.
PLANT_H = 0.01
PLANT_STOP = 2.0
PLANT_STEPS = 200
PLANT_START = {"stiffness": 9.0}
# The controller run: 0.1 s on the internal reference, no inputs connected.
CTL_STOP = 0.1
CTL_STEPS = 800
CTL_START = {"use_internal_reference": True}
TAUS = joint_names("tau")

TIME_TOL = 1e-12  # exofmu writes t_k + h, fmpy t_{k+1}: they differ by <= 1 ulp (2.2e-16 at 2 s)
# exofmu vs simulate_fmu: |diff| <= FMPY_TOL * (1 + |fmpy value|). Not 0 because of the step-size
# rounding explained in the module docstring; 1e-14 is 6x the worst observed difference of the
# plant (1.6e-15, values O(1)) and 10x that of the controller (9.8e-16 relative), and 100x tighter
# than the 1e-12 (same form) of test_controller_fmu.py; step rounding alone cannot exceed it here.
FMPY_TOL = 1e-14


# ---------------------------------------------------------------------------------------------
# helpers




def libpython() -> Path:
    """The shared libpython of the interpreter running the tests (the one pythonfmu built with)."""
    libdir, name = sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("LDLIBRARY")
    lib = Path(libdir or "") / (name or "")
    if not (sysconfig.get_config_var("Py_ENABLE_SHARED") and lib.is_file()):
        pytest.fail(
            f"this Python ({sysconfig.get_config_var('VERSION')}) has no shared libpython ({lib}); "
            "pythonfmu FMUs cannot run outside a Python process without one",
            pytrace=False,
        )
    return lib


def pythonfmu_env() -> dict[str, str]:
    """The environment `exofmu` needs to load a pythonfmu 0.7.0 FMU.

    The FMU's binary (pythonfmu's prebuilt libpythonfmu-export.so) leaves every Py* symbol
    undefined, including the data symbol _Py_NoneStruct, and has no DT_NEEDED entry for libpython:
    it expects to be loaded into a process that already has the interpreter's symbols global (any
    Python host, e.g. fmpy). The Rust process has none, so its dlopen (RTLD_LAZY | RTLD_LOCAL) fails
    with "undefined symbol: _Py_NoneStruct" (test_pythonfmu_fmu_needs_libpython_preloaded).
    LD_PRELOAD puts libpython3.11.so in the global namespace before the FMU is opened, as
    pythonfmu's README prescribes for non-Python hosts. LD_LIBRARY_PATH would not help (nothing
    asks for libpython by name). PYTHONHOME is not needed: the embedded interpreter finds its
    standard library from libpython's compiled-in prefix (/root/.pyenv/versions/3.11.7 here), and
    the FMU ships the pythonfmu package and the model script in its resources/ folder."""
    env = dict(os.environ)
    env["LD_PRELOAD"] = " ".join(filter(None, [str(libpython()), env.get("LD_PRELOAD")]))
    return env


def run_exofmu(fmu: Path, out_dir: Path, stop: float, step: float, start: dict, *,
               input_csv: Path | None = None, outputs: list[str] | None = None,
               env: dict[str, str] | None = None):  # fmt: skip
    """`exofmu simulate ...`: (the finished process, the output CSV, the command line)."""
    out = out_dir / "out.csv"
    cmd = [str(exofmu_bin()), "simulate", str(fmu), "--stop-time", repr(stop), "--step", repr(step),
           "--output", str(out)]  # fmt: skip
    for name, value in start.items():
        text = str(value).lower() if isinstance(value, bool) else repr(value)
        cmd += ["--start", f"{name}={text}"]
    if input_csv is not None:
        cmd += ["--input", str(input_csv)]
    if outputs is not None:
        cmd += ["--outputs", ",".join(outputs)]
    p = subprocess.run(cmd, cwd=REPO_ROOT, capture_output=True, text=True, env=env)
    return p, out, " ".join(cmd)


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """Header and values; float() parses exofmu's shortest round-trip floats exactly."""
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]], dtype=np.float64)


def plant_force(t: float) -> float:
    return math.sin(3.0 * t)


def plant_times() -> list[float]:
    return [k * PLANT_H for k in range(PLANT_STEPS + 1)]


def drive_in_process(fmu_path: Path, unzipdir, name: str, start: dict, stop: float,
                     t: list[float], h: list[float], outputs: list[str],
                     inputs=None) -> np.ndarray:  # fmt: skip
    """exofmu simulate's calling sequence (crates/exo_cli/src/simulate.rs) through fmpy's
    FMU2Slave: instantiate, start values, setupExperiment(t0, stop), enter initialization, inputs
    at t0, exit; record; then for each k: inputs at t[k], doStep(t[k], h[k]), record.
    `inputs(k)` gives {name: value} for step k (the sample at t[k])."""
    md = read_model_description(str(fmu_path))
    by_name = {v.name: v for v in md.modelVariables}
    slave = new_slave(md, unzipdir, name)
    setters = {"Real": slave.setReal, "Integer": slave.setInteger, "Boolean": slave.setBoolean}

    def put(values: dict):
        for n, x in values.items():
            v = by_name[n]
            setters[v.type]([v.valueReference], [x])

    vr_out = [by_name[n].valueReference for n in outputs]
    slave.instantiate()
    try:
        put(start)
        slave.setupExperiment(startTime=t[0], stopTime=stop)
        slave.enterInitializationMode()
        if inputs:
            put(inputs(0))
        slave.exitInitializationMode()
        rows = [slave.getReal(vr_out)]
        for k, hk in enumerate(h):
            if inputs:
                put(inputs(k))
            slave.doStep(t[k], hk)
            rows.append(slave.getReal(vr_out))
        slave.terminate()
    finally:
        slave.freeInstance()
    return np.array(rows, dtype=np.float64)


def compare(what: str, names: list[str], got_t, got, want_t, want, tol: float | None):
    """Row by row; tol None = bit-identical. Reports the first and the worst row per column."""
    assert got.shape == want.shape, f"{what}: shapes {got.shape} vs {want.shape}"
    assert np.all(np.abs(got_t - want_t) <= TIME_TOL), (
        f"{what}: times differ by up to {np.max(np.abs(got_t - want_t)):.3e}"
    )
    err = np.abs(got - want)
    bad = (got != want) if tol is None else ~(err <= tol * (1.0 + np.abs(want)))
    if bad.any():
        lines = []
        for j in np.flatnonzero(bad.any(axis=0)):
            k = int(np.flatnonzero(bad[:, j])[0])
            w = int(np.nanargmax(err[:, j]))
            lines.append(
                f"{names[j]}: first off at row {k} (t={want_t[k]!r}) got={got[k, j]!r} "
                f"want={want[k, j]!r}; worst row {w}: |diff|={err[w, j]:.3e}; "
                f"{int(bad[:, j].sum())} of {len(want)} rows off"
            )
        kind = "not bit-identical" if tol is None else f"beyond {tol:g}*(1+|want|)"
        pytest.fail(f"{what}: {kind}:\n" + "\n".join(lines), pytrace=False)
    n_rows = int((got != want).any(axis=1).sum())
    print(f"{what}: max |diff| = {np.max(err):.3e}, {n_rows} of {len(want)} rows differ")


# ---------------------------------------------------------------------------------------------
# fixtures


def build_pythonfmu(script_src: Path, tmp: Path) -> Path:
    """`pythonfmu build` of `script_src` in `tmp` (the script is copied first, so importing it
    leaves no __pycache__ in the work tree); the path of the built FMU."""
    src = tmp / "src"
    src.mkdir()
    script = Path(shutil.copy(script_src, src))
    out = tmp / "out"
    cmd = [str(PYTHONFMU), "build", "-f", str(script), "-d", str(out)]
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, env=env)
    assert p.returncode == 0, f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
    fmu = out / f"{script_src.stem}.fmu"
    assert fmu.is_file(), f"pythonfmu build wrote no {fmu}:\n{p.stdout}"
    return fmu


@pytest.fixture(scope="session")
def plant_fmu(tmp_path_factory) -> Path:
    """tests/python/plants/MassSpringDamper.py built by `pythonfmu build` into a temp dir."""
    return build_pythonfmu(PLANT_SRC, tmp_path_factory.mktemp("pythonfmu"))


@pytest.fixture(scope="session")
def plant_input_csv(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("plant_input") / "input.csv"
    with path.open("w") as f:
        f.write("time,force\n")
        for t in plant_times():
            f.write(f"{t!r},{plant_force(t)!r}\n")
    return path


@pytest.fixture(scope="session")
def plant_exofmu(plant_fmu, plant_input_csv, tmp_path_factory) -> tuple[list[str], np.ndarray]:
    """`exofmu simulate` of the plant with default outputs (every output, model-description
    order)."""
    p, out, cmd = run_exofmu(plant_fmu, tmp_path_factory.mktemp("plant_exofmu"), PLANT_STOP,
                             PLANT_H, PLANT_START, input_csv=plant_input_csv,
                             env=pythonfmu_env())  # fmt: skip
    assert p.returncode == 0, f"{cmd} failed ({p.returncode}):\n{p.stderr}"
    return read_csv(out)


@pytest.fixture(scope="session")
def plant_fmpy(plant_fmu):
    t = plant_times()
    signals = np.array(
        [(tk, plant_force(tk)) for tk in t], dtype=[("time", np.float64), ("force", np.float64)]
    )
    return simulate_fmu(
        str(plant_fmu),
        start_time=0.0,
        stop_time=PLANT_STOP,
        output_interval=PLANT_H,
        input=signals,
        start_values=dict(PLANT_START),
        output=["x", "v"],
    )


def require_controller() -> Path:
    if not FMU_PATH.is_file():
        pytest.fail(f"FMU not found: {FMU_PATH}. {BUILD_HINT}.", pytrace=False)
    return FMU_PATH


@pytest.fixture(scope="session")
def controller_runs(tmp_path_factory):
    """(exofmu header, exofmu values, simulate_fmu result) of the controller on its internal
    reference, or None without the FMU (so that require_controller() fails each test with the
    build hint, not the fixture)."""
    if not FMU_PATH.is_file():
        return None
    p, out, cmd = run_exofmu(FMU_PATH, tmp_path_factory.mktemp("ctl_exofmu"), CTL_STOP,
                             CONTROL_PERIOD_S, CTL_START, outputs=TAUS)  # fmt: skip
    assert p.returncode == 0, f"{cmd} failed ({p.returncode}):\n{p.stderr}"
    header, values = read_csv(out)
    result = simulate_fmu(
        str(FMU_PATH),
        start_time=0.0,
        stop_time=CTL_STOP,
        output_interval=CONTROL_PERIOD_S,
        start_values=dict(CTL_START),
        output=TAUS,
    )
    return header, values, result


# ---------------------------------------------------------------------------------------------
# (a) the foreign FMU


def test_pythonfmu_fmu_is_accepted_and_validate_problems_are_recorded(
    plant_fmu, plant_exofmu, record_property
):
    md = read_model_description(str(plant_fmu))
    assert md.generationTool == "PythonFMU 0.7.0", md.generationTool
    assert md.coSimulation.needsExecutionTool, "pythonfmu FMUs need a Python (needsExecutionTool)"
    # fmpy flags pythonfmu 0.7.0's missing ModelStructure/InitialUnknowns (PythonFMU #193): known,
    # recorded here (junit property + stdout), not a failure of this project.
    problems = validate_fmu(str(plant_fmu))
    record_property("pythonfmu_validate_problems", problems)
    print("fmpy validate_fmu on the pythonfmu FMU:", problems)
    # ... while our importer accepted it and ran it to the end.
    header, values = plant_exofmu
    assert header == ["time", "x", "v"], f"default outputs: {header}"
    assert values.shape == (PLANT_STEPS + 1, 3), values.shape
    assert np.all(np.isfinite(values))


def test_pythonfmu_fmu_needs_libpython_preloaded(plant_fmu, tmp_path):
    """Without LD_PRELOAD the Rust process cannot even load the binary (see pythonfmu_env); the
    importer reports that as an error, not a crash: exit 2, an FMU that cannot be loaded is bad
    input (exit 1 is for a run that failed)."""
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    p, _, cmd = run_exofmu(plant_fmu, tmp_path, PLANT_STOP, PLANT_H, {}, env=env)
    assert p.returncode == 2, f"{cmd}: exit {p.returncode}\n{p.stderr}"
    assert "undefined symbol: _Py" in p.stderr, p.stderr


# ---------------------------------------------------------------------------------------------
# (b) the foreign FMU: exofmu against fmpy


def test_pythonfmu_plant_matches_fmpy_simulate_fmu(plant_exofmu, plant_fmpy):
    _, got = plant_exofmu
    want = np.column_stack([plant_fmpy["x"], plant_fmpy["v"]])
    assert want.shape == (PLANT_STEPS + 1, 2), want.shape
    assert got[0, 1:].tolist() == [1.0, 0.0], f"initial state {got[0, 1:]} (x0 = 1, v = 0)"
    compare("plant, exofmu vs simulate_fmu", ["x", "v"], got[:, 0], got[:, 1:],
            plant_fmpy["time"], want, FMPY_TOL)  # fmt: skip


def test_pythonfmu_plant_differs_from_fmpy_only_by_the_step_sizes(
    plant_fmu, plant_exofmu, plant_fmpy, tmp_path
):
    """The same FMU driven in-process in exofmu's calling sequence: bit-identical to exofmu with
    h, and bit-identical to simulate_fmu with fmpy's h_k = t_{k+1} - t_k."""
    t = plant_times()
    unzipdir = extract(str(plant_fmu), unzipdir=str(tmp_path / "unzipped"))

    def inputs(k):
        return {"force": plant_force(t[k])}

    fmpy_t = plant_fmpy["time"]
    h_fmpy = [float(b - a) for a, b in zip(fmpy_t[:-1], fmpy_t[1:])]
    assert fmpy_t.tolist() == t, "simulate_fmu's communication points are not k*0.01"
    n_jitter = sum(hk != PLANT_H for hk in h_fmpy)
    print(f"fmpy: {n_jitter} of {PLANT_STEPS} steps != {PLANT_H}, max |h_k - h| = "
          f"{max(abs(hk - PLANT_H) for hk in h_fmpy):.3e}")  # fmt: skip

    names = ["x", "v"]

    def drive(name, h):
        return drive_in_process(plant_fmu, unzipdir, name, PLANT_START, PLANT_STOP, t, h, names,
                                inputs)  # fmt: skip

    _, got = plant_exofmu
    same_h = drive("const_h", [PLANT_H] * PLANT_STEPS)
    compare("plant, exofmu vs in-process with h", names, got[:, 0], got[:, 1:], got[:, 0], same_h,
            None)  # fmt: skip
    fmpy_h = drive("fmpy_h", h_fmpy)
    want = np.column_stack([plant_fmpy[n] for n in names])
    compare("plant, simulate_fmu vs in-process with fmpy's h_k", names, fmpy_t, want, fmpy_t,
            fmpy_h, None)  # fmt: skip


# ---------------------------------------------------------------------------------------------
# (c) the controller FMU: exofmu against fmpy


def test_controller_matches_fmpy_simulate_fmu(controller_runs):
    require_controller()
    header, got, result = controller_runs
    assert header == ["time"] + TAUS, header
    want = np.column_stack([result[n] for n in TAUS])
    assert got.shape == (CTL_STEPS + 1, 1 + len(TAUS)) and want.shape == (CTL_STEPS + 1, len(TAUS))
    compare("controller, exofmu vs simulate_fmu", TAUS, got[:, 0], got[:, 1:], result["time"], want,
            FMPY_TOL)  # fmt: skip


def test_controller_differs_from_fmpy_only_by_the_step_sizes(controller_runs, tmp_path):
    fmu = require_controller()
    _, got, result = controller_runs
    unzipdir = extract(str(fmu), unzipdir=str(tmp_path / "unzipped"))
    t = [k * CONTROL_PERIOD_S for k in range(CTL_STEPS + 1)]
    fmpy_t = result["time"]
    assert fmpy_t.tolist() == t, "simulate_fmu's communication points are not k*1.25e-4"
    h_fmpy = [float(b - a) for a, b in zip(fmpy_t[:-1], fmpy_t[1:])]
    print(f"fmpy: {sum(hk != CONTROL_PERIOD_S for hk in h_fmpy)} of {CTL_STEPS} steps != "
          f"{CONTROL_PERIOD_S}")  # fmt: skip

    def drive(name, h):
        return drive_in_process(fmu, unzipdir, name, CTL_START, CTL_STOP, t, h, TAUS)

    same_h = drive("const_h", [CONTROL_PERIOD_S] * CTL_STEPS)
    compare("controller, exofmu vs in-process with h", TAUS, got[:, 0], got[:, 1:], got[:, 0],
            same_h, None)  # fmt: skip
    fmpy_h = drive("fmpy_h", h_fmpy)
    want = np.column_stack([result[n] for n in TAUS])
    compare("controller, simulate_fmu vs in-process with fmpy's h_k", TAUS, fmpy_t, want, fmpy_t,
            fmpy_h, None)  # fmt: skip
