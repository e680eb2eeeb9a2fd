"""Scenario 4.1's closed loop (controller + plant FMU, internal reference, h = 1.25e-4 s) in fmpy,
through either FMI version of the same FMUs: FMI 2.0 with fmpy.fmi2.FMU2Slave (five scalars per
joint vector) or FMI 3.0 with fmpy.fmi3.FMU3Slave (one array of five per vector). The loop is
tests/platforms/fmpy_closed_loop.py's; each step records q, qd (plant) and tau (controller), so a
comparison covers the whole trajectory, not only the end.

Also the subprocess half of the cross-process FMU-state test (test_fmi3_fmus.py):

    python fmi3_loop.py save    FMU_DIR PLANT STEPS SPLIT STATE.bin OUT.npy
    python fmi3_loop.py restore FMU_DIR PLANT STEPS SPLIT STATE.bin OUT.npy

save runs steps 0..SPLIT-1 with FMI 3.0, serializes both FMUs' states to STATE.bin (length-
prefixed), runs on to STEPS and writes the records of steps SPLIT.. to OUT.npy; restore
instantiates both FMUs afresh in this process, deserializes STATE.bin and runs SPLIT..STEPS.
"""

from __future__ import annotations

import shutil
import struct
import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

H_S = 1.25e-4
N_JOINTS = 5


class Fmu:
    """One FMU instance of either version, with the vector access the loop needs."""

    def __init__(self, path: Path, name: str, version: int):
        self.md = read_model_description(str(path))
        self.version = version
        self.unzipdir = extract(str(path))
        cls = FMU3Slave if version == 3 else FMU2Slave
        token = self.md.instantiationToken if version == 3 else self.md.guid
        self.slave = cls(guid=token, unzipDirectory=self.unzipdir, instanceName=name,
                         modelIdentifier=self.md.coSimulation.modelIdentifier)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.slave.instantiate()

    def vector_refs(self, base: str) -> list[int]:
        if self.version == 3:
            return [self.vr[base]]
        return [self.vr[f"{base}[{i}]"] for i in range(1, N_JOINTS + 1)]

    def get(self, base: str) -> list[float]:
        if self.version == 3:
            return self.slave.getFloat64(self.vector_refs(base), nValues=N_JOINTS)
        return self.slave.getReal(self.vector_refs(base))

    def set(self, base: str, values: list[float]) -> None:
        if self.version == 3:
            self.slave.setFloat64(self.vector_refs(base), values)
        else:
            self.slave.setReal(self.vector_refs(base), values)

    def set_bool(self, name: str, value: bool) -> None:
        if self.version == 3:
            self.slave.setBoolean([self.vr[name]], [value])
        else:
            self.slave.setBoolean([self.vr[name]], [value])

    def enter_initialization(self, stop_s: float) -> None:
        if self.version == 3:
            self.slave.enterInitializationMode(startTime=0.0, stopTime=stop_s)
        else:
            self.slave.setupExperiment(startTime=0.0, stopTime=stop_s)
            self.slave.enterInitializationMode()

    def step(self, t: float) -> None:
        self.slave.doStep(currentCommunicationPoint=t, communicationStepSize=H_S)

    def save(self) -> bytes:
        if self.version == 3:
            state = self.slave.getFMUState()
            blob = self.slave.serializeFMUState(state)
            self.slave.freeFMUState(state)
        else:
            state = self.slave.getFMUstate()
            blob = bytes(self.slave.serializeFMUstate(state))
            self.slave.freeFMUstate(state)
        return bytes(blob)

    def restore(self, blob: bytes) -> None:
        if self.version == 3:
            state = self.slave.deserializeFMUState(blob)
            self.slave.setFMUState(state)
            self.slave.freeFMUState(state)
        else:
            state = self.slave.deSerializeFMUstate(blob)
            self.slave.setFMUstate(state)
            self.slave.freeFMUstate(state)

    def close(self) -> None:
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


def fmu_file(fmu_dir: Path, model: str, version: int) -> Path:
    return fmu_dir / (f"{model}-fmi3.fmu" if version == 3 else f"{model}.fmu")


class Loop:
    """Controller + plant, initialized like fmpy_closed_loop.py (inputs exchanged once in
    initialization mode)."""

    def __init__(self, fmu_dir: Path, plant: str, version: int, steps: int):
        self.ctrl = Fmu(fmu_file(fmu_dir, "exo_controller", version), "controller", version)
        self.plant = Fmu(fmu_file(fmu_dir, plant, version), "plant", version)
        self.ctrl.set_bool("use_internal_reference", True)
        for f in (self.ctrl, self.plant):
            f.enter_initialization(steps * H_S)
        self.exchange()
        for f in (self.ctrl, self.plant):
            f.slave.exitInitializationMode()

    def exchange(self) -> list[float]:
        q, qd = self.plant.get("q"), self.plant.get("qd")
        self.ctrl.set("q", q)
        self.ctrl.set("qd", qd)
        tau = self.ctrl.get("tau")
        self.plant.set("tau", tau)
        return q + qd + tau

    def run(self, k0: int, k1: int) -> np.ndarray:
        rows = []
        for k in range(k0, k1):
            rows.append(self.exchange())
            for f in (self.ctrl, self.plant):
                f.step(k * H_S)
        return np.array(rows, dtype=np.float64)

    def close(self) -> None:
        for f in (self.ctrl, self.plant):
            f.close()


def closed_loop(fmu_dir: Path, plant: str, version: int, steps: int) -> np.ndarray:
    """Records (q, qd, tau) of steps 0..steps-1."""
    loop = Loop(fmu_dir, plant, version, steps)
    try:
        return loop.run(0, steps)
    finally:
        loop.close()


def main(argv: list[str]) -> int:
    mode, fmu_dir, plant, steps, split, state_path, out_path = argv
    steps, split = int(steps), int(split)
    loop = Loop(Path(fmu_dir), plant, 3, steps)
    try:
        if mode == "save":
            loop.run(0, split)
            blobs = [loop.ctrl.save(), loop.plant.save()]
            Path(state_path).write_bytes(b"".join(struct.pack("<Q", len(b)) + b for b in blobs))
        elif mode == "restore":
            data = Path(state_path).read_bytes()
            n = struct.unpack_from("<Q", data)[0]
            ctrl_blob, rest = data[8:8 + n], data[8 + n:]
            plant_blob = rest[8:8 + struct.unpack_from("<Q", rest)[0]]
            loop.ctrl.restore(ctrl_blob)
            loop.plant.restore(plant_blob)
        else:
            raise SystemExit(f"unknown mode {mode!r}")
        np.save(out_path, loop.run(split, steps))
    finally:
        loop.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
