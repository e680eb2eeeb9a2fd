"""fmi2Discard from fmi2DoStep: `exofmu simulate` (crates/fmi_import, Fmi2Error::Discard) against
fmpy 0.3.32, on tests/python/plants/Discarding.py built by pythonfmu 0.7.0 (like the plant of
test_foreign_fmu.py, whose build environment and helpers this module reuses).

The plant accepts the steps at t_k = 0, 0.1, ..., 0.4 and refuses (fmi2Discard, after logging
DISCARD_MESSAGE) the step at t_k = 0.5 and every later one. Observed:

- pythonfmu 0.7.0 maps do_step's result by truth value: falsy (False, None, Fmi2Status.ok = 0) ->
  fmi2Discard, truthy (True, Fmi2Status.discard = 2, Fmi2Status.error = 3) -> fmi2OK; an exception
  -> fmi2Fatal (logged as "Fatal py exception encountered: [doStep] PyObject_CallMethod\\nunknown
  error", the Python message is lost). No do_step outcome gives fmi2Error. After the Discard,
  fmi2GetBooleanStatus(fmi2Terminated) is true and fmi2LastSuccessfulTime is 0.5.
  self.log messages are forwarded only with debug logging on (loggingOn). In a Python host the
  exception path also damages the shared interpreter (a later GC segfaults), so the probe of
  test_pythonfmu_do_step_result_to_status runs in a child Python.
- `exofmu simulate` reads fmi2Terminated after the Discard, as FMI 2.0 asks a master to: true is
  the slave's request to end the simulation, so it ends there, like fmpy, with exit status 0, the
  same rows as fmpy's (t = 0 .. 0.5, then the sample at fmi2LastSuccessfulTime) and one note on
  stderr naming the time, the stop time and the plant's own message (it instantiates with debug
  logging on, so pythonfmu forwards it). A Discard with fmi2Terminated false is still an error
  (exit 1, the rows so far in `<output>.partial`).
- fmpy's FMU2Slave.doStep raises FMICallException(fmi2DoStep, status 2); simulate_fmu does not
  raise: it asks fmi2Terminated (true), records a last sample at fmi2LastSuccessfulTime and returns
  the rows up to 0.5 (0.5 twice), as if the run had ended normally.

Run with `bash tests/python/run.sh -k discard`.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from test_foreign_fmu import build_pythonfmu, pythonfmu_env, read_csv, run_exofmu

PLANT_SRC = Path(__file__).with_name("plants") / "Discarding.py"
STOP = 1.0
H = 0.1
DISCARD_TIME = 0.5  # the plant's default discard_time
DISCARD_STEP = 5  # the first refused step: t_5 = 5 * 0.1 == 0.5 exactly
# tests/python/plants/Discarding.py's DISCARD_MESSAGE, formatted for the step at DISCARD_TIME
DISCARD_MESSAGE = (
    f"step refused by Discarding: current_time = {DISCARD_TIME!r} >= discard_time = {DISCARD_TIME!r}"
)
FMI2_OK, FMI2_DISCARD, FMI2_FATAL = 0, 2, 4
# The plant's refuse_with (plants/Discarding.py REFUSALS) -> the fmi2DoStep status pythonfmu 0.7.0
# returns for the refused step.
REFUSAL_STATUS = {
    0: FMI2_DISCARD,  # return False
    1: FMI2_DISCARD,  # return None
    2: FMI2_DISCARD,  # return Fmi2Status.ok (0, falsy)
    3: FMI2_OK,  # return Fmi2Status.discard (2, truthy)
    4: FMI2_OK,  # return Fmi2Status.error (3, truthy)
    5: FMI2_FATAL,  # raise RuntimeError
}


@pytest.fixture(scope="session")
def discarding_fmu(tmp_path_factory) -> Path:
    """tests/python/plants/Discarding.py built by `pythonfmu build` into a temp dir."""
    return build_pythonfmu(PLANT_SRC, tmp_path_factory.mktemp("pythonfmu_discard"))


@pytest.fixture(scope="session")
def discard_run(discarding_fmu, tmp_path_factory):
    """`exofmu simulate Discarding.fmu --stop-time 1 --step 0.1 --output out.csv`."""
    return run_exofmu(discarding_fmu, tmp_path_factory.mktemp("discard_exofmu"), STOP, H, {},
                      env=pythonfmu_env())  # fmt: skip


def expected_rows() -> np.ndarray:
    """time, steps, t_end of the rows before the discard: exofmu records at t0 and at t_k + h."""
    times = [0.0] + [k * H + H for k in range(DISCARD_STEP)]
    return np.array([[t, k, t] for k, t in enumerate(times)], dtype=np.float64)


# ---------------------------------------------------------------------------------------------
# pythonfmu: do_step's result -> FMI status


# Runs in a child Python: pythonfmu 0.7.0's exception path (do_step raising -> fmi2Fatal) damages
# the host interpreter it shares, and a later garbage collection in the pytest process segfaults
# (seen in test_plant_fmus.py, 2 runs of 3, when this ran in-process).
PROBE = r"""
import json, sys
sys.path.insert(0, sys.argv[1])
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Terminated
from fmu_support import LogCapture, new_slave

fmu, unzipdir, refuse_with, logging_on = sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5] == "1"
n, h = int(sys.argv[6]), float(sys.argv[7])
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
log = LogCapture()
slave = new_slave(md, extract(fmu, unzipdir=unzipdir), f"refuse_with_{refuse_with}")
slave.instantiate(callbacks=log.callbacks, loggingOn=logging_on)
slave.setInteger([vr["refuse_with"]], [refuse_with])
slave.setupExperiment(startTime=0.0)
slave.enterInitializationMode()
slave.exitInitializationMode()
for k in range(n):
    slave.doStep(k * h, h)
out = {"logged_before": list(log.messages)}
try:
    slave.doStep(n * h, h)
    out["status"] = 0
except FMICallException as e:
    out["function"], out["status"] = e.function, e.status
if out["status"] == 2:
    out["terminated"] = slave.getBooleanStatus(fmi2Terminated)
    out["last_successful_time"] = slave.getRealStatus(fmi2LastSuccessfulTime)
out["messages"] = log.messages[len(out["logged_before"]):]
if out["status"] != 4:
    slave.terminate()
slave.freeInstance()
print(json.dumps(out))
"""


@pytest.mark.parametrize("logging_on", [False, True], ids=["loggingOff", "loggingOn"])
@pytest.mark.parametrize("refuse_with", sorted(REFUSAL_STATUS))
def test_pythonfmu_do_step_result_to_status(discarding_fmu, tmp_path, refuse_with, logging_on):
    """fmpy's FMU2Slave in a child Python: 5 accepted steps, then the refused one."""
    cmd = [sys.executable, "-c", PROBE, str(Path(__file__).parent), str(discarding_fmu),
           str(tmp_path / "unzipped"), str(refuse_with), "1" if logging_on else "0",
           str(DISCARD_STEP), repr(H)]  # fmt: skip
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
    p = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 0, f"probe failed ({p.returncode}):\n{p.stdout}\n{p.stderr}"
    got = json.loads(p.stdout.strip().splitlines()[-1])
    status = got["status"]
    assert got["logged_before"] == [], f"accepted steps logged: {got['logged_before']}"
    assert status == REFUSAL_STATUS[refuse_with], (
        f"refuse_with={refuse_with}: fmi2DoStep returned {status}, expected "
        f"{REFUSAL_STATUS[refuse_with]}; {got}"
    )
    if status != FMI2_OK:
        assert got["function"] == "fmi2DoStep", got
    if status == FMI2_DISCARD:
        assert got["terminated"] is True, got
        assert got["last_successful_time"] == DISCARD_TIME, got
    # The plant's message (status fmi2Discard) and, on an exception, pythonfmu's own fmi2Fatal
    # message, both only with debug logging on.
    name = f"refuse_with_{refuse_with}"
    want = []
    if logging_on:
        want.append([name, FMI2_DISCARD, "logStatusDiscard", DISCARD_MESSAGE])
        if status == FMI2_FATAL:
            want.append([name, FMI2_FATAL, "<NULL>",
                         "Fatal py exception encountered: [doStep] PyObject_CallMethod\n"
                         "unknown error"])  # fmt: skip
    assert got["messages"] == want, got["messages"]


# ---------------------------------------------------------------------------------------------
# exofmu simulate


def test_exofmu_ends_where_the_fmu_asks_and_says_so(discard_run):
    """After fmi2Discard the plant reports fmi2Terminated = true: FMI 2.0's way for a slave to ask
    the master to end the simulation (the Reference FMUs' Stair ends so). exofmu ends there, as
    fmpy's simulate_fmu does, with exit status 0, but never silently: one note on stderr names the
    time, the stop time and the plant's own message (debug logging is on, so pythonfmu forwards
    it)."""
    p, _, cmd = discard_run
    print(f"{cmd}\nexit {p.returncode}\nstderr:\n{p.stderr}")
    assert p.returncode == 0, f"{cmd}: exit {p.returncode}, expected 0\n{p.stderr}"
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("note: "), p.stderr
    assert f"at t = {DISCARD_TIME} s (stop time {STOP:g} s)" in lines[0], p.stderr
    assert f"FMU log: {DISCARD_MESSAGE}" in lines[0], p.stderr


def test_exofmu_rows_end_where_fmpy_ends_them(discard_run, discarding_fmu):
    """`<output>` holds exactly the rows of fmpy's simulate_fmu on the same grid: t = 0 .. 0.5, then
    the sample at fmi2LastSuccessfulTime (0.5 again); nothing after the refused step."""
    p, out, cmd = discard_run
    assert p.returncode == 0, cmd
    assert out.is_file(), f"{cmd}: no {out}"
    assert not out.with_name(out.name + ".partial").exists(), "the .partial file was left behind"
    header, values = read_csv(out)
    assert header == ["time", "steps", "t_end"], header
    result = simulate_fmu(str(discarding_fmu), stop_time=STOP, output_interval=H)
    fmpy_rows = np.column_stack([result["time"], result["steps"], result["t_end"]])
    want = expected_rows()
    want = np.vstack([want, want[-1:]])
    assert np.array_equal(fmpy_rows, want), f"fmpy:\n{fmpy_rows}"
    assert values.shape == want.shape, f"{out}:\n{out.read_text()}"
    assert np.array_equal(values, want), f"{out}:\n{out.read_text()}"
    assert out.read_text().endswith("\n"), "the last row is cut"


# ---------------------------------------------------------------------------------------------
# fmpy simulate_fmu, for comparison


@pytest.mark.parametrize("debug_logging", [False, True], ids=["loggingOff", "loggingOn"])
def test_fmpy_simulate_fmu_ends_quietly_on_discard(discarding_fmu, debug_logging):
    """simulate_fmu does not raise: on fmi2Discard it asks fmi2Terminated (true here), records a
    sample at fmi2LastSuccessfulTime and returns, so its result looks like a run to 0.5."""
    messages = []
    steps = []

    def step_finished(time, recorder):
        steps.append(time)
        return len(steps) < 100  # fmi2Terminated false would make simulate_fmu retry forever

    result = simulate_fmu(
        str(discarding_fmu),
        stop_time=STOP,
        output_interval=H,
        debug_logging=debug_logging,
        logger=lambda *args: messages.append(args),
        step_finished=step_finished,
    )
    assert len(steps) < 100, "simulate_fmu kept retrying the refused step"
    want = expected_rows()
    want = np.vstack([want, want[-1:]])  # the forced sample at fmi2LastSuccessfulTime
    got = np.column_stack([result["time"], result["steps"], result["t_end"]])
    assert got.shape == want.shape and np.allclose(got, want, rtol=0, atol=1e-12), (
        f"simulate_fmu result:\n{got}"
    )
    logged = [m[-1].decode() for m in messages]
    assert logged == ([DISCARD_MESSAGE] if debug_logging else []), logged
