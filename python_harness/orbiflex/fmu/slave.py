"""An FMU instantiated for Co-Simulation: set inputs, step, read outputs.

A sampled closed loop (:func:`orbiflex.control.closed_loop.simulate_closed_loop` with
``interface="cs"``) steps the plant FMU with its own CVODE (fmu_src/cosimulation.hpp) and each
controller FMU over a sample period, exchanging values at the communication points.
"""
from __future__ import annotations

from fmpy.fmi2 import FMU2Slave

from ..errors import SimulationError
from .plant import FmuInstance


class Slave(FmuInstance):
    """One Co-Simulation instance, initialized at t = 0 with the parameter values (SI)
    ``parameters``, a dict, and the relative tolerance ``tolerance`` of its integrator
    (fmi2SetupExperiment; None: the FMU's own)."""

    def __init__(self, fmu_path, *, parameters=None, tolerance=None):
        super().__init__(fmu_path)
        try:
            if self.description.coSimulation is None:
                raise SimulationError(f"{self.path.name} does not provide Co-Simulation")
            self._instantiate(FMU2Slave, self.description.coSimulation)
            self._initialize(parameters, tolerance)
            self._do_step = self._c_function("fmi2DoStep")
        except BaseException:
            self.close()
            raise
        self.time = 0.0

    def step_to(self, t):
        """Advance from :attr:`time` to ``t`` [s] (one communication step); a step the FMU discards
        or fails is a SimulationError with its message."""
        self._do_step(self.time, t - self.time, 1)
        self.time = t
