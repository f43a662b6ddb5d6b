"""Closed-loop metrics of one run: peak torques, control effort, settling time, final error, tips, pointing.

Shared by ``orbiflex control`` (:mod:`orbiflex.control.run`) and the co-design sweeps (:mod:`orbiflex.sweep`);
the columns are listed in :mod:`orbiflex.sweep.codesign`'s docstring.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import simpson

from ..errors import SimulationError
from ..simulation.plots import ATTITUDE_NAMES
from .designs import ATTITUDE_INPUTS

__all__ = ["POINTING_OUTPUT", "metric_columns", "point_metrics"]

POINTING_OUTPUT = "pointing.total"


def metric_columns(*, tips, pointing, torques=ATTITUDE_INPUTS):
    """The metric column names (units in brackets) for the given torque inputs, tip outputs and pointing output."""
    return ([f"peak |{name}| [N.m]" for name in torques] + ["peak |Q| [N.m]", "control effort [N.m.s]", "settling time [s]",
            "final error [deg]"] + [f"peak |{tip}| [m]" for tip in tips] + (["pointing error [m]"] if pointing else []))


def point_metrics(run, *, settling, tips=(), pointing_time=None, torques=ATTITUDE_INPUTS):
    """The metrics of one closed-loop run.

    Parameters
    ----------
    run : dict
        A result of :func:`orbiflex.control.closed_loop.simulate_closed_loop` that recorded ``tips``
        (and ``pointing.total`` when ``pointing_time`` is given).
    settling : tuple
        ``("relative", fraction)`` of the initial error, or ``("absolute_deg", band)`` [deg].
    tips : sequence of str
        Tip-deflection outputs [m].
    pointing_time : float, optional
        When the pointing error is taken [s].
    torques : sequence of str, optional
        The plant inputs the controller drives [N m]; default the generalized torques.

    Returns
    -------
    dict
        :func:`metric_columns` -> value (SI, the final error in deg).

    Raises
    ------
    SimulationError
        A relative band with a zero initial attitude error (the band would be empty).
    """
    t = run["time"]
    torque_names = torques
    torques = np.column_stack([run["inputs"][name] for name in torque_names])
    error = np.max(np.abs(np.column_stack([run["states"][name] for name in ATTITUDE_NAMES])), axis=1)
    kind, value = settling
    if kind == "relative" and error[0] == 0:
        raise SimulationError("metrics.settling.relative needs a non-zero initial attitude error; "
                              "use metrics.settling.absolute_deg")
    band = value * error[0] if kind == "relative" else math.radians(value)
    norm = np.linalg.norm(torques, axis=1)
    effort = float(simpson(norm, x=t)) if len(t) > 2 else float(np.trapezoid(norm, t))   # angular impulse, integral of |Q| dt
    values = [*np.max(np.abs(torques), axis=0), np.max(norm), effort, _settling_time(t, error, band),
              math.degrees(error[-1])]
    values += [np.max(np.abs(run["outputs"][tip])) for tip in tips]
    if pointing_time is not None:
        values.append(np.interp(pointing_time, t, run["outputs"][POINTING_OUTPUT]))
    columns = metric_columns(tips=tips, pointing=pointing_time is not None, torques=torque_names)
    return dict(zip(columns, map(float, values)))


def _settling_time(t, error, band):
    """The last time ``error`` leaves ``band``: 0 if never, NaN if still outside at the end.

    The crossing between the samples k (outside) and k + 1 (inside) is interpolated in
    log(error), exact for an exponential decay (linearly when the error reaches zero).
    """
    outside = np.flatnonzero(error > band)
    if outside.size == 0:
        return 0.0
    k = outside[-1]
    if k == len(t) - 1:
        return math.nan
    before, after = error[k], error[k + 1]
    fraction = math.log(before / band) / math.log(before / after) if after > 0 else (before - band) / before
    return float(t[k] + fraction * (t[k + 1] - t[k]))
