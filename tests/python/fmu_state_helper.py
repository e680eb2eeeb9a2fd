"""Subprocess half of the FMU-state serialization test (test_controller_fmu.py).

    python fmu_state_helper.py save    FMU INPUTS.npy STATE.bin TAU.npy SPLIT
    python fmu_state_helper.py restore FMU INPUTS.npy STATE.bin TAU.npy SPLIT

INPUTS.npy holds one row (q[1..5], qd[1..5]) per control period k = 0, 1, ...
save:    runs steps 0..SPLIT-1, then getFMUstate + serializeFMUstate -> STATE.bin, then runs steps
         SPLIT..end and writes their tau[1..5] (read before each doStep) to TAU.npy.
restore: instantiates and initializes a fresh instance, deSerializeFMUstate(STATE.bin) +
         setFMUstate, runs steps SPLIT..end with the same inputs and writes tau to TAU.npy.
Each process extracts the FMU into its own temporary folder.
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description

sys.path.insert(0, str(Path(__file__).resolve().parent))
from fmu_support import Driver, LogCapture, joint_names, new_slave, start  # noqa: E402


def main(argv: list[str]) -> int:
    mode, fmu, inputs_path, state_path, tau_path, split = argv
    split = int(split)
    inputs = np.load(inputs_path)
    md = read_model_description(fmu)
    unzipdir = extract(fmu)
    log = LogCapture()
    try:
        slave = new_slave(md, unzipdir, f"state_{mode}")
        start(slave, md, log)
        driver = Driver(slave, md, joint_names("tau"))
        if mode == "save":
            driver.run(0, inputs[:split])
            state = slave.getFMUstate()
            blob = slave.serializeFMUstate(state)
            slave.freeFMUstate(state)
            Path(state_path).write_bytes(bytes(blob))
            print(f"serialized FMU state: {len(blob)} bytes")
        elif mode == "restore":
            blob = Path(state_path).read_bytes()
            state = slave.deSerializeFMUstate(blob)
            slave.setFMUstate(state)
            slave.freeFMUstate(state)
        else:
            raise SystemExit(f"unknown mode {mode!r}")
        tau = driver.run(split, inputs[split:])
        np.save(tau_path, tau)
        slave.terminate()
        slave.freeInstance()
    finally:
        if log.messages:
            print("FMU log:\n" + log.text())
        shutil.rmtree(unzipdir, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
