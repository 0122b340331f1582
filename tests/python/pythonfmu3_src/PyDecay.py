"""A small FMI 3.0 co-simulation FMU built by pythonfmu3 (not by this project's export layer), so
that the `aerostat` master's FMI 3.0 importer meets an FMU from another tool: the first-order lag
x' = (u - x) / tau, advanced by one explicit Euler step per communication step (as the Modelica
Reference-FMUs' Dahlquist is), y = k * x."""
from pythonfmu3 import Fmi3Causality, Fmi3Slave, Fmi3Variability, Float64


class PyDecay(Fmi3Slave):
    author = "aerostat-fmi tests"
    description = "x' = (u - x) / tau by explicit Euler per step, y = k x"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.time = 0.0
        self.u = 0.0
        self.x = 1.0
        self.y = 1.0
        self.tau = 2.0
        self.k = 1.0
        self.register_variable(Float64("time", causality=Fmi3Causality.independent, variability=Fmi3Variability.continuous))
        self.register_variable(Float64("u", causality=Fmi3Causality.input, start=0.0))
        self.register_variable(Float64("x", causality=Fmi3Causality.output))
        self.register_variable(Float64("y", causality=Fmi3Causality.output))
        self.register_variable(Float64("tau", causality=Fmi3Causality.parameter, variability=Fmi3Variability.tunable, start=2.0))
        self.register_variable(Float64("k", causality=Fmi3Causality.parameter, variability=Fmi3Variability.tunable, start=1.0))

    def do_step(self, current_time, step_size):
        self.x = self.x + step_size * (self.u - self.x) / self.tau
        self.y = self.k * self.x
        return True
