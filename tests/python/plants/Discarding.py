"""A pythonfmu slave that refuses (fmi2Discard) every doStep from `discard_time` on, used by
test_discard.py to check how the project's importer reports fmi2Discard.

Until then each step counts itself (`steps`) and records its end time (`t_end`). At
current_time >= discard_time it logs DISCARD_MESSAGE (status fmi2Discard, category
logStatusDiscard) and returns False, or, with the parameter `refuse_with` != 0, ends do_step in
another way (REFUSALS), which test_discard.py uses to pin pythonfmu's result-to-status mapping.

pythonfmu 0.7.0 maps do_step's result by truth value (test_discard.py shows it): truthy -> fmi2OK,
falsy (False, None, 0) -> fmi2Discard. Returning a status does not work: Fmi2Status.discard (2)
and Fmi2Status.error (3) are truthy, so they give fmi2OK, and Fmi2Status.ok (0) gives fmi2Discard.
An exception raised by do_step gives fmi2Fatal, not fmi2Error. self.log messages reach the
importer's logger callback only if the instance has debug logging on (fmi2Instantiate's loggingOn
or fmi2SetDebugLogging); otherwise pythonfmu drops them, whatever their status.
"""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

# The log message; test_discard.py formats it the same way to look for it.
DISCARD_MESSAGE = "step refused by Discarding: current_time = {t!r} >= discard_time = {td!r}"

# refuse_with -> how do_step ends at or after discard_time (0, the default, is the real use).
REFUSALS = {
    0: "return False",
    1: "return None",
    2: "return Fmi2Status.ok",
    3: "return Fmi2Status.discard",
    4: "return Fmi2Status.error",
    5: "raise RuntimeError",
}

# The two kinds of variable: a fixed parameter set before initialization, and a discrete output.
PARAMETER = dict(
    causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed, initial=Fmi2Initial.exact
)
OUTPUT = dict(causality=Fmi2Causality.output, variability=Fmi2Variability.discrete)

# (type, name, role, description), in registration order (pythonfmu numbers the variables so).
VARIABLES = (
    (Real, "discard_time", PARAMETER, "first communication point whose step is refused [s]"),
    (Integer, "refuse_with", PARAMETER, "how do_step refuses, a key of REFUSALS (0: return False)"),
    (Integer, "steps", OUTPUT, "accepted steps"),
    (Real, "t_end", OUTPUT, "end of the last accepted step [s]"),
)


class Discarding(Fmi2Slave):
    author = "exofmu tests"
    description = "Returns fmi2Discard from every fmi2DoStep at or after discard_time"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.discard_time = 0.5
        self.refuse_with = 0
        self.steps = 0
        self.t_end = 0.0
        for kind, name, role, description in VARIABLES:
            self.register_variable(kind(name, description=description, **role))

    def do_step(self, current_time: float, step_size: float) -> bool:
        if current_time >= self.discard_time:
            self.log(
                DISCARD_MESSAGE.format(t=current_time, td=self.discard_time),
                status=Fmi2Status.discard,
            )
            how = self.refuse_with
            if how == 1:
                return None
            if how == 2:
                return Fmi2Status.ok
            if how == 3:
                return Fmi2Status.discard
            if how == 4:
                return Fmi2Status.error
            if how == 5:
                raise RuntimeError("Discarding: do_step raised")
            return False  # -> fmi2Discard (see the module docstring)
        self.steps += 1
        self.t_end = current_time + step_size
        return True
