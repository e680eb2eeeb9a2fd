"""fmi2Terminate after an fmi2Error, as OMSimulator's cleanup calls it, through fmpy 0.3.32.

OMSimulator, after a tunable gain set to an invalid value mid-run made the controller return
fmi2Error, calls fmi2Terminate on every FMU; when the FMU refused ("illegal call sequence: not
allowed in state Terminated"), OMSimulator's cleanup double-freed the other FMU and aborted. The
FMUs now take that call as a no-op: fmi2Warning and a log line saying so (fmu/README.md). A missing
FMU fails the test (build it with `bash fmu/exo_controller/build.sh`).
"""

from __future__ import annotations

from fmpy import extract, read_model_description

from fmu_support import (
    CONTROL_PERIOD_S,
    FMI2_ERROR,
    LogCapture,
    fmu_path,
    new_slave,
    start,
    value_refs,
)

FMI2_WARNING = 1


def test_terminate_after_a_bad_tunable_gain_is_a_warning_no_op(tmp_path):
    path = fmu_path("exo_controller")
    assert path.is_file(), f"{path} is missing: run `bash fmu/exo_controller/build.sh`"
    md = read_model_description(str(path))
    slave = new_slave(md, extract(str(path), unzipdir=str(tmp_path / "u")), "controller")
    log = LogCapture()
    start(slave, md, log)
    slave.setDebugLogging(True, [])  # warnings are logged with debug logging on (errors always)
    for k in range(10):
        slave.doStep(k * CONTROL_PERIOD_S, CONTROL_PERIOD_S)
    # k1 is tunable; k1 = -1 breaks k1 > 0: fmi2Error, and the instance is Terminated.
    status = raw(slave, "fmi2SetReal", *_array(value_refs(md, ["k1"]), [-1.0]))
    assert status == FMI2_ERROR
    assert any(s == FMI2_ERROR and "k1" in m for _, s, _, m in log.messages), log.text()
    for _ in range(2):  # the host's cleanup, even twice
        n = len(log.messages)
        assert raw(slave, "fmi2Terminate") == FMI2_WARNING, log.text()
        new = log.messages[n:]
        assert [
            (s, m) for _, s, _, m in new if "already in state Terminated" in m and "nothing to do" in m
        ] and all(s == FMI2_WARNING for _, s, _, _ in new), log.text()
    # Still Terminated: outputs readable, stepping refused.
    assert raw(slave, "fmi2DoStep", 10 * CONTROL_PERIOD_S, CONTROL_PERIOD_S, 1) == FMI2_ERROR
    slave.freeInstance()


def raw(slave, name: str, *args) -> int:
    """The FMI function itself (fmpy's wrappers raise on fmi2Error instead of returning it)."""
    return slave._functions[name](slave.component, *args)


def _array(vrs: list[int], values: list[float]):
    from ctypes import c_double, c_size_t, c_uint

    return (c_uint * len(vrs))(*vrs), c_size_t(len(vrs)), (c_double * len(values))(*values)
