"""Equilibrium attitude and deformation in the orbital frame of a circular orbit.

At rest in F_s (q_dot = q_ddot = 0) the gravity-gradient torque, the
centrifugal effect of the orbital rate and the strain energy balance; we
solve q_ddot(q, q_dot=0) = 0 for q with the plant's own equations.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import root

from ..errors import SimulationError
from ..fmu.plant import PlantFunction


def find_equilibrium(fmu_path, *, parameters=None, guess=None, tolerance=1e-12):
    """Attitude (deg) and modal coordinates (m) at rest in a circular orbit.

    Parameters
    ----------
    fmu_path : path-like
        The spacecraft FMU. Its orbit is made circular (same period).
    parameters : dict, optional
        Further parameter values (SI).
    guess : array-like, optional
        Starting generalized coordinates q (default: the design orientation, q = 0).
    tolerance : float
        Convergence tolerance on the scaled accelerations.

    Returns
    -------
    dict
        ``attitude_deg`` [pitch, roll, yaw], ``modal`` {name: m}, ``q`` (array),
        ``residual`` (max |q_ddot| in orbit-rate units).
    """
    params = {"orbit.eccentricity": 0.0, **(parameters or {})}
    with PlantFunction(fmu_path, parameters=params) as plant:
        if "quaternion.w" in plant.state_names:
            raise SimulationError(f"{fmu_path}: the equilibrium search solves for pitch, roll, yaw; build the "
                                  "spacecraft with attitude: euler")
        n = plant.nx // 2
        period = plant.get(["orbit.period"])[0]
        rate = 2 * np.pi / period
        nominal = np.array([float(plant.variables[name].nominal or 1.0) for name in plant.state_names[:n]])

        def scaled_acceleration(z):
            q = z * nominal
            x = np.concatenate([q, np.zeros(n)])
            return plant.derivatives(x)[n:] / (rate**2 * nominal)

        z0 = np.zeros(n) if guess is None else np.asarray(guess, dtype=float) / nominal
        sol = root(scaled_acceleration, z0, method="hybr", tol=tolerance)
        residual = float(np.max(np.abs(scaled_acceleration(sol.x))))
        if not np.isfinite(residual) or residual > 1e-6:
            raise SimulationError(f"no equilibrium found from the design orientation: {sol.message} "
                                  f"(residual {residual:.3g} in orbit-rate units)")
        q = sol.x * nominal
        return {
            "attitude_deg": list(np.degrees(q[:3])),
            "modal": dict(zip(plant.state_names[3:n], q[3:].tolist())),
            "q": q,
            "residual": residual,
        }
