"""Shared helpers for the controller FMU tests (used by test_controller_fmu.py and
fmu_state_helper.py): paths, value references, a capturing FMU logger, and a driver loop."""

from __future__ import annotations

import math
import os
import subprocess
from ctypes import byref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

REPO_ROOT = Path(__file__).resolve().parents[2]
# EXOFMU_TEST_FMU overrides the FMU under test (for trying the harness on another build).
FMU_PATH = Path(os.environ.get("EXOFMU_TEST_FMU", REPO_ROOT / "target" / "fmu" / "exo_controller.fmu"))
BUILD_HINT = "run `bash fmu/exo_controller/build.sh` from the repository root to build it"

NATIVE_BIN = REPO_ROOT / "target" / "release" / "exofmu"


def exofmu_bin() -> Path:
    """The release `exofmu` binary, built first if it is not there."""
    if not NATIVE_BIN.is_file():
        build = subprocess.run(
            ["cargo", "build", "--release", "-p", "exo_cli"],
            cwd=REPO_ROOT,
            capture_output=True,
            text=True,
        )
        assert build.returncode == 0, f"cargo build --release -p exo_cli failed:\n{build.stderr}"
    return NATIVE_BIN


def fmu_path(model_identifier: str) -> Path:
    """target/fmu/<model_identifier>.fmu, built by fmu/<model_identifier>/build.sh."""
    return REPO_ROOT / "target" / "fmu" / f"{model_identifier}.fmu"


def build_hint(model_identifier: str) -> str:
    return f"run `bash fmu/{model_identifier}/build.sh` from the repository root to build it"

N_JOINTS = 5
CONTROL_PERIOD_S = 1.25e-4
STATUS_LABELS = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]
FMI2_ERROR = 3


def joint_names(base: str) -> list[str]:
    return [f"{base}[{i}]" for i in range(1, N_JOINTS + 1)]


def value_refs(md, names: list[str]) -> list[int]:
    """Value references of the named variables, with a clear error naming the missing ones."""
    by_name = {v.name: v for v in md.modelVariables}
    missing = [n for n in names if n not in by_name]
    if missing:
        raise KeyError(
            f"modelDescription.xml has no variable(s) {missing}; it has {sorted(by_name)}"
        )
    return [by_name[n].valueReference for n in names]


@dataclass
class LogCapture:
    """An fmi2CallbackFunctions whose logger records (instance, status, category, message).

    fmpy's native proxy (fmpy.logging.addLoggerProxy) formats the FMU's variadic message first,
    exactly as fmpy's default callbacks and simulate_fmu(logger=...) do. Keep this object alive as
    long as the instance: the FMU may keep the callbacks pointer."""

    messages: list[tuple[str, int, str, str]] = field(default_factory=list)

    def __post_init__(self) -> None:
        def log(_env, instance_name, status, category, message):
            def dec(b):
                return b.decode("utf-8", "replace") if b is not None else "<NULL>"

            self.messages.append((dec(instance_name), int(status), dec(category), dec(message)))

        self._log = fmi2CallbackLoggerTYPE(log)
        self._calloc = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._free = fmi2CallbackFreeMemoryTYPE(free)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._log
        self.callbacks.allocateMemory = self._calloc
        self.callbacks.freeMemory = self._free
        addLoggerProxy(byref(self.callbacks))

    def text(self) -> str:
        return "\n".join(
            f"[{STATUS_LABELS[s] if 0 <= s < len(STATUS_LABELS) else s}] {inst} {cat}: {msg}"
            for inst, s, cat, msg in self.messages
        )


def new_slave(md, unzipdir: str | Path, instance_name: str, guid: str | None = None) -> FMU2Slave:
    return FMU2Slave(
        guid=md.guid if guid is None else guid,
        unzipDirectory=str(unzipdir),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=instance_name,
    )


def start(slave: FMU2Slave, md, log: LogCapture | None = None, use_internal_reference=True):
    """instantiate, set use_internal_reference, setupExperiment(0), enter/exit initialization."""
    slave.instantiate(callbacks=None if log is None else log.callbacks)
    slave.setBoolean(value_refs(md, ["use_internal_reference"]), [use_internal_reference])
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def step_time(k: int) -> float:
    return k * CONTROL_PERIOD_S


class Driver:
    """One control period at a time: set the inputs (q, qd by default); read outputs;
    doStep(t_k, h) with t_k = k * h and h = 1.25e-4 s."""

    def __init__(self, slave: FMU2Slave, md, outputs: list[str], inputs: list[str] | None = None):
        self.slave = slave
        self.vr_in = value_refs(md, inputs or joint_names("q") + joint_names("qd"))
        self.vr_out = value_refs(md, outputs)

    def step(self, k: int, q_qd) -> list[float]:
        self.slave.setReal(self.vr_in, [float(x) for x in q_qd])
        out = self.slave.getReal(self.vr_out)
        self.slave.doStep(step_time(k), CONTROL_PERIOD_S)
        return out

    def run(self, k0: int, inputs: np.ndarray) -> np.ndarray:
        """Steps k0 .. k0+len(inputs)-1; inputs[j] holds the input values of step k0+j."""
        return np.array([self.step(k0 + j, row) for j, row in enumerate(inputs)], dtype=np.float64)


def finite(values) -> bool:
    return all(math.isfinite(v) for v in values)
