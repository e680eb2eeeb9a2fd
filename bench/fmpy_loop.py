"""Scenario 4.1 (10 s, T = 1.25e-4 s) with the controller FMU and the paper plant FMU, both run by
fmpy 0.3.32's FMU2Slave from a Python loop: the host-side cost of co-simulation in Python.

    python bench/fmpy_loop.py [--controller FMU] [--plant FMU] [--stop-time S] [--runs N]

Per step, the native loop's order (and `exofmu system run`'s ordered scheme): get the plant's q,
q̇; set them into the controller; get τ; set τ into the plant; doStep(t_k, T) on the controller,
then on the plant; t_k = k T. The controller uses its internal reference
(use_internal_reference = true, x_d,i = sin(t + iπ/5)), both FMUs keep their default parameters,
which are scenario 4.1's. Prints one JSON line {"loop_s": [...], "steps": n, "q_final_rad": [...]};
loop_s times the stepping loop of each run (instantiation, initialization and unzipping excluded).
"""

import argparse
import json
import pathlib
import shutil
import tempfile
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parent.parent
N_JOINTS = 5


def names(base):
    return [f"{base}[{i}]" for i in range(1, N_JOINTS + 1)]


def vrs(md, wanted):
    by_name = {v.name: v.valueReference for v in md.modelVariables}
    return [by_name[n] for n in wanted]


class Fmu:
    def __init__(self, path, tmp):
        self.md = read_model_description(str(path))
        self.unzipdir = extract(str(path), unzipdir=str(tmp / path.stem))

    def slave(self, name):
        return FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )


def run(controller, plant, step_s, steps):
    ctrl = controller.slave("controller")
    arm = plant.slave("plant")
    ctrl.instantiate()
    arm.instantiate()
    ctrl.setBoolean(vrs(controller.md, ["use_internal_reference"]), [True])
    for s in (ctrl, arm):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
    vr_ctrl_in = vrs(controller.md, names("q") + names("qd"))
    vr_ctrl_tau = vrs(controller.md, names("tau"))
    vr_plant_out = vrs(plant.md, names("q") + names("qd"))
    vr_plant_tau = vrs(plant.md, names("tau"))
    start = time.perf_counter()
    for k in range(steps):
        t = k * step_s
        ctrl.setReal(vr_ctrl_in, arm.getReal(vr_plant_out))
        arm.setReal(vr_plant_tau, ctrl.getReal(vr_ctrl_tau))
        ctrl.doStep(t, step_s)
        arm.doStep(t, step_s)
    elapsed = time.perf_counter() - start
    q_final = arm.getReal(vr_plant_out)[:N_JOINTS]
    for s in (ctrl, arm):
        s.terminate()
        s.freeInstance()
    return elapsed, q_final


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--controller", type=pathlib.Path, default=ROOT / "target/fmu/exo_controller.fmu")
    p.add_argument("--plant", type=pathlib.Path, default=ROOT / "target/fmu/exo_plant_paper.fmu")
    p.add_argument("--stop-time", type=float, default=10.0)
    p.add_argument("--step", type=float, default=1.25e-4)
    p.add_argument("--runs", type=int, default=1)
    args = p.parse_args()
    steps = round(args.stop_time / args.step)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="fmpy_loop_"))
    try:
        controller, plant = Fmu(args.controller, tmp), Fmu(args.plant, tmp)
        times, q_final = [], None
        for _ in range(args.runs):
            elapsed, q_final = run(controller, plant, args.step, steps)
            times.append(elapsed)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(json.dumps({"loop_s": times, "steps": steps, "q_final_rad": q_final}))


if __name__ == "__main__":
    main()
