"""Linearization of a plant FMU from its exact directional derivatives.

``x_dot = f(t, x, u)``, ``y = g(t, x, u)`` about ``(x0, u0)`` at time t:
A = df/dx, B = df/du, C = dg/dx, D = dg/du, each column one call of
fmi2GetDirectionalDerivative with a unit seed (FMI 2.0 §3.2.1) — the core's
forward-mode automatic differentiation, not differences. The result is a
``control.StateSpace`` in deviation variables whose operating point travels
with it (``operating_point``), so that a design on it can be put in the loop
directly (:func:`orbiflex.control.designs.state_feedback`).
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .designs import ATTITUDE_INPUTS
from .equilibrium import find_equilibrium
from ..errors import SimulationError
from ..fmu.plant import PlantFunction

__all__ = ["OperatingPoint", "linearize", "signal_label"]


@dataclass(frozen=True)
class OperatingPoint:
    """Where a linearization was taken: time [s], states, inputs and outputs (SI, by name)."""

    t: float
    x: dict
    u: dict
    y: dict


def signal_label(name):
    """A plant variable name as a python-control signal label (``.`` is not allowed there: ``__``)."""
    return name.replace(".", "__")


def linearize(fmu_path, at=None, *, inputs=ATTITUDE_INPUTS, outputs=None, t=0.0, parameters=None):
    """The linearization of a plant FMU as a ``control.StateSpace``.

    Parameters
    ----------
    fmu_path : path-like
        The plant FMU; it must provide directional derivatives.
    at : None, "equilibrium", dict or array_like, optional
        The state to linearize about: the FMU's initial state (None), its
        equilibrium (:func:`orbiflex.control.equilibrium.find_equilibrium`), the
        initial state with some states replaced (``{"yaw": 0.013}``), or a
        full state vector in the plant's state order.
    inputs : sequence of str, optional
        Plant inputs forming B's and D's columns (at zero); default the
        generalized torques on pitch, roll, yaw.
    outputs : sequence of str, optional
        Plant outputs forming C's and D's rows; default the states (C = I, D = 0).
    t : float, optional
        Time of the linearization [s] (the orbit position).
    parameters : dict, optional
        FMU parameter values (SI).

    Returns
    -------
    control.StateSpace
        Named after the plant's states, inputs and outputs (``.`` written
        ``__``), with an ``operating_point`` attribute (:class:`OperatingPoint`).
    """
    with PlantFunction(fmu_path, parameters=parameters) as plant:
        if plant.description.modelExchange.providesDirectionalDerivative is not True:
            raise SimulationError(f"{plant.path.name} does not provide directional derivatives")
        x0 = _state(plant, fmu_path, at, parameters)
        for name in inputs:
            plant.vr(name)   # an unknown name is a SimulationError with suggestions
            if plant.variables[name].causality != "input":
                raise SimulationError(f"{name} is not an input of {plant.path.name}")
        states_out = outputs is None   # y = x: C = I, D = 0
        outputs = list(plant.state_names if states_out else outputs)
        for name in outputs:
            plant.vr(name)
            if not states_out and plant.variables[name].causality != "output":
                raise SimulationError(f"{name} is not an output of {plant.path.name}")
        u0 = dict.fromkeys(inputs, 0.0)
        plant.set(u0)
        plant.set_state(x0, t=t)
        derivative_refs = [d.variable.valueReference for d in plant.description.derivatives]
        state_refs = [plant.vr(n) for n in plant.state_names]
        output_refs = [] if states_out else [plant.vr(n) for n in outputs]
        unknowns = derivative_refs + output_refs
        columns = []
        for known in state_refs + [plant.vr(n) for n in inputs]:
            columns.append(plant.directional_derivative(unknowns, [known], [1.0]))
        J = np.array(columns).T if columns else np.zeros((len(unknowns), 0))
        nx = plant.nx
        A, B = J[:nx, :nx], J[:nx, nx:]
        if states_out:
            C, D = np.eye(nx), np.zeros((nx, len(inputs)))
        else:
            C, D = J[nx:, :nx], J[nx:, nx:]
        y0 = dict(zip(outputs, plant.get(outputs)))
        system = control.ss(A, B, C, D, states=[signal_label(n) for n in plant.state_names],
                            inputs=[signal_label(n) for n in inputs], outputs=[signal_label(n) for n in outputs],
                            name=f"{plant.path.stem}_linearization")
        system.operating_point = OperatingPoint(t=float(t), x=dict(zip(plant.state_names, x0)), u=u0, y=y0)
        return system


def _state(plant, fmu_path, at, parameters):
    """The linearization state for ``at`` (see :func:`linearize`)."""
    if at is None:
        return plant.x0.copy()
    if isinstance(at, str):
        if at != "equilibrium":
            raise SimulationError(f"at must be None, 'equilibrium', a dict or a state vector (got {at!r})")
        q = find_equilibrium(fmu_path, parameters=parameters)["q"]
        return np.concatenate([q, np.zeros(len(q))])   # at rest in the orbital frame
    if isinstance(at, dict):
        x = plant.x0.copy()
        for name, value in at.items():
            if name not in plant.state_names:
                plant.vr(name)
                raise SimulationError(f"{name} is not a state of {plant.path.name}")
            x[plant.state_names.index(name)] = float(value)
        return x
    x = np.asarray(at, dtype=float)
    if x.shape != (plant.nx,):
        raise SimulationError(f"the linearization state must have {plant.nx} entries ({', '.join(plant.state_names)}), "
                              f"got shape {x.shape}")
    return x
