"""The FMI 3.0 FMUs (target/fmu/<model>-fmi3.fmu) in fmpy: validation against fmpy's FMI 3.0
schemas, simulate_fmu on each, scenario 4.1's closed loop through FMU3Slave equal bit for bit to
the same loop through FMU2Slave (both plants), and FMU states serialized in one process and
restored in another. Build the FMUs first: `bash fmu/<model>/build.sh` writes both archives."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from fmi3_loop import N_JOINTS, closed_loop

REPO_ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = REPO_ROOT / "target" / "fmu"
MODELS = ["exo_controller", "exo_plant_paper", "exo_plant_rapier"]
PLANTS = ["exo_plant_paper", "exo_plant_rapier"]
# 0.5 s of scenario 4.1 (4000 control periods): long enough for the observer and the sliding
# surface to leave their initial transient; the whole 10 s is the Rust closed-loop tests' job.
STEPS = 4000


def fmu3(model: str) -> Path:
    path = FMU_DIR / f"{model}-fmi3.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `bash fmu/{model}/build.sh` from the repository root")
    return path


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_fmu_validates_and_declares_arrays(model):
    path = fmu3(model)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is None
    by_name = {v.name: v for v in md.modelVariables}
    vector = "tau" if model == "exo_controller" else "q"
    assert [int(d.start) for d in by_name[vector].dimensions] == [5]
    assert by_name["time"].causality == "independent"
    assert md.unitDefinitions, "UnitDefinitions"
    assert md.outputs and md.initialUnknowns, "ModelStructure"


@pytest.mark.parametrize("model", PLANTS)
def test_simulate_fmu_fmi3_equals_fmi2(model):
    """fmpy's own master on both archives of a plant: the q trajectories are the same bits."""
    kwargs = dict(stop_time=0.05, output_interval=1.25e-4)
    r3 = simulate_fmu(str(fmu3(model)), output=["q"], **kwargs)
    r2 = simulate_fmu(str(FMU_DIR / f"{model}.fmu"), output=[f"q[{i}]" for i in range(1, 6)],
                      **kwargs)
    assert len(r3) == len(r2) == 401
    q3 = np.array([list(row) for row in r3["q"]])
    q2 = np.column_stack([r2[f"q[{i}]"] for i in range(1, 6)])
    assert np.all(np.isfinite(q3))
    assert np.array_equal(q3.view(np.uint64), q2.view(np.uint64))


def test_simulate_fmu_fmi3_controller():
    res = simulate_fmu(str(fmu3("exo_controller")), stop_time=0.05, output_interval=1.25e-4,
                       start_values={"use_internal_reference": True}, output=["tau"])
    tau = np.array([list(row) for row in res["tau"]])
    assert tau.shape == (401, N_JOINTS) and np.all(np.isfinite(tau))
    assert np.any(tau != 0.0)


@pytest.mark.parametrize("plant", PLANTS)
def test_closed_loop_fmi3_equals_fmi2_bit_for_bit(plant):
    fmu3("exo_controller"), fmu3(plant)
    run3 = closed_loop(FMU_DIR, plant, 3, STEPS)
    run2 = closed_loop(FMU_DIR, plant, 2, STEPS)
    assert run3.shape == (STEPS, 3 * N_JOINTS)
    assert np.all(np.isfinite(run3))
    differing = np.flatnonzero(np.any(run3.view(np.uint64) != run2.view(np.uint64), axis=1))
    assert differing.size == 0, f"first differing step {differing[:1]}: {run3[differing[0]]} vs {run2[differing[0]]}"
    # The loop tracks: q moves away from q0 (a loop that never stepped would pass the equality).
    assert np.max(np.abs(run3[-1, :N_JOINTS] - run3[0, :N_JOINTS])) > 1e-3


@pytest.mark.parametrize("plant", PLANTS)
def test_fmu_states_fmi3_restore_in_another_process(plant, tmp_path):
    fmu3("exo_controller"), fmu3(plant)
    steps, split = 1200, 700
    helper = Path(__file__).resolve().parent / "fmi3_loop.py"
    state = tmp_path / "state.bin"
    outs = {}
    for mode in ("save", "restore"):
        out = tmp_path / f"{mode}.npy"
        done = subprocess.run([sys.executable, str(helper), mode, str(FMU_DIR), plant, str(steps),
                               str(split), str(state), str(out)], capture_output=True, text=True)
        assert done.returncode == 0, done.stdout + done.stderr
        outs[mode] = np.load(out)
    uninterrupted = closed_loop(FMU_DIR, plant, 3, steps)[split:]
    assert outs["save"].shape == (steps - split, 3 * N_JOINTS)
    for mode, run in outs.items():
        assert np.array_equal(run.view(np.uint64), uninterrupted.view(np.uint64)), mode
