"""A plant FMU written with pythonfmu (not by this project's exporter), used by
test_foreign_fmu.py to check the project's FMU importer against fmpy on a foreign FMU.

m x'' + d x' + k x = force, with x(0) = x0 and v(0) = 0. Each doStep holds `force` constant
(zero-order hold) and integrates with N_SUBSTEPS classical RK4 sub-steps of step_size / N_SUBSTEPS:
a fixed explicit scheme, so the result depends only on (inputs, parameters, current_time,
step_size) and is deterministic to the bit. pythonfmu 0.7.0's Real has no `unit` attribute, so the
units are in the descriptions.
"""

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Real

N_SUBSTEPS = 10


class MassSpringDamper(Fmi2Slave):
    author = "exofmu tests"
    description = "Mass-spring-damper, RK4 with 10 fixed sub-steps per communication step"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.force = 0.0
        self.mass = 1.0
        self.stiffness = 4.0
        self.damping = 0.4
        self.x0 = 1.0
        self.x = self.x0
        self.v = 0.0
        self.register_variable(
            Real("force", causality=Fmi2Causality.input, description="applied force [N]")
        )
        for name, what in [
            ("mass", "mass [kg]"),
            ("stiffness", "spring stiffness [N/m]"),
            ("damping", "damping coefficient [N.s/m]"),
            ("x0", "initial position [m]"),
        ]:
            self.register_variable(
                Real(
                    name,
                    causality=Fmi2Causality.parameter,
                    variability=Fmi2Variability.fixed,
                    initial=Fmi2Initial.exact,
                    description=what,
                )
            )
        self.register_variable(Real("x", causality=Fmi2Causality.output, description="position [m]"))
        self.register_variable(
            Real("v", causality=Fmi2Causality.output, description="velocity [m/s]")
        )

    def exit_initialization_mode(self):
        # the parameters (and x0) may have been set since instantiation
        self.x = float(self.x0)
        self.v = 0.0

    def _accel(self, x: float, v: float, f: float) -> float:
        return (f - self.damping * v - self.stiffness * x) / self.mass

    def do_step(self, current_time: float, step_size: float) -> bool:
        f = float(self.force)
        dt = step_size / N_SUBSTEPS
        x, v = self.x, self.v
        for _ in range(N_SUBSTEPS):
            k1x, k1v = v, self._accel(x, v, f)
            k2x, k2v = v + 0.5 * dt * k1v, self._accel(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v, f)
            k3x, k3v = v + 0.5 * dt * k2v, self._accel(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v, f)
            k4x, k4v = v + dt * k3v, self._accel(x + dt * k3x, v + dt * k3v, f)
            x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
        self.x, self.v = x, v
        return True
