"""The README's fmpy closed loop ("Use the FMUs"), runnable: controller + paper plant of scenario
4.1 in fmpy on this machine's binaries, printing q(10 s). With --expect CSV (a cosim_host run of
the same loop) it checks that fmpy's final q equals the C host's bit for bit.

Usage: python tests/platforms/fmpy_closed_loop.py FMU_DIR [--expect CSV] [--stop-time S]
"""

import argparse
import struct
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


def load(path, name):
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), instanceName=name,
                    modelIdentifier=md.coSimulation.modelIdentifier)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("fmu_dir")
    ap.add_argument("--expect", default=None)
    ap.add_argument("--stop-time", type=float, default=10.0)
    args = ap.parse_args()
    ctrl, cv = load(f"{args.fmu_dir}/exo_controller.fmu", "controller")
    plant, pv = load(f"{args.fmu_dir}/exo_plant_paper.fmu", "plant")
    joints = [f"[{i}]" for i in range(1, 6)]
    h = 1.25e-4
    n = round(args.stop_time / h)
    for fmu in (ctrl, plant):
        fmu.instantiate()
    ctrl.setBoolean([cv["use_internal_reference"]], [True])
    for fmu in (ctrl, plant):
        fmu.setupExperiment(startTime=0.0, stopTime=n * h)
        fmu.enterInitializationMode()

    def exchange():
        for base in ("q", "qd"):
            ctrl.setReal([cv[base + j] for j in joints], plant.getReal([pv[base + j] for j in joints]))
        plant.setReal([pv["tau" + j] for j in joints], ctrl.getReal([cv["tau" + j] for j in joints]))

    exchange()
    for fmu in (ctrl, plant):
        fmu.exitInitializationMode()
    for k in range(n):
        exchange()
        for fmu in (ctrl, plant):
            fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
    q = plant.getReal([pv["q" + j] for j in joints])
    for fmu in (ctrl, plant):
        fmu.terminate()
        fmu.freeInstance()
    print(f"fmpy closed loop, {n} steps: q({n * h:g} s) = {q}")
    if args.expect:
        with open(args.expect) as f:
            header = f.readline().strip().split(",")
            last = f.readlines()[-1].strip().split(",")
        want = [struct.unpack("<d", struct.pack("<Q", int(last[header.index(f"plant.q{j}")], 16)))[0]
                for j in joints]
        if want != q:
            print(f"FAIL: fmpy's q differs from the C host's {args.expect}: {want}")
            return 1
        print(f"fmpy's q(t_end) equals the C host's run ({args.expect}) bit for bit")
    return 0


if __name__ == "__main__":
    sys.exit(main())
