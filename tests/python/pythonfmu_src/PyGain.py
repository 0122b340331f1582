"""A small FMI 2.0 co-simulation FMU built by pythonfmu (not by this project's export layer),
used to check that the `aerostat` master drives FMUs from other tools: y = k * u, and the step
fails (returns False -> fmi2Error) once t >= fail_time."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class PyGain(Fmi2Slave):
    author = "aerostat-fmi tests"
    description = "y = k * u, fails at fail_time"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = 0.0
        self.y = 0.0
        self.k = 2.0
        self.fail_time = 1.0e9
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("y", causality=Fmi2Causality.output))
        self.register_variable(Real("k", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.register_variable(Real("fail_time", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))

    def do_step(self, current_time, step_size):
        if current_time >= self.fail_time:
            return False
        self.y = self.k * self.u
        return True
