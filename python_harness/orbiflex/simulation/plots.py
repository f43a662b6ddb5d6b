"""Plots of a simulated response, as a spacecraft dynamicist reads them.

:func:`plot_response` draws, against orbits flown (the thesis plots against
the true anomaly / orbit number, Fig. 3-8 ff.):

(a) the librational angles pitch, roll and yaw [deg];
(b) the tip deflections of every flexible body (``*.tip_y``, ``*.tip_z``
    for beams, ``*.tip`` for plates) [mm];
(c) the relative variation of the Jacobi integral, (J - J0)/|J0|, the
    conservation check of a circular orbit.

Panels whose data the result does not hold are left out.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

from ..fmu.model_description import start_value  # noqa: E402

__all__ = ["ATTITUDE_NAMES", "TIP_SUFFIXES", "plot_response", "tip_names"]

ATTITUDE_NAMES = ("pitch", "roll", "yaw")
TIP_SUFFIXES = (".tip_y", ".tip_z", ".tip")
JACOBI_NAME = "energy.jacobi"
ORBIT_COUNT_NAME = "orbit_count"

_PANEL_HEIGHT = 2.6  # inch
_FIGURE_WIDTH = 8.0  # inch
_DPI = 120


def tip_names(result):
    """Names of the tip-deflection fields of a result, in field order."""
    return [name for name in result.dtype.names if name.endswith(TIP_SUFFIXES)]


def plot_response(result, path, *, title=None, period=None):
    """Plot attitude, tip deflections and Jacobi-integral drift to a PNG file.

    Parameters
    ----------
    result : numpy.ndarray
        A structured array from :func:`orbiflex.simulation.simulate.simulate`.
    path : str or os.PathLike
        The PNG file to write; missing parent directories are created.
    title : str, optional
        Figure title; default the model name (when the result carries its
        model description).
    period : float, optional
        Orbital period [s] that converts time to orbits when the result has
        no ``orbit_count`` field; default the FMU's ``orbit.period`` start
        value (pass it when the run overrode ``orbit.period``).

    Returns
    -------
    pathlib.Path
        The written file.

    Raises
    ------
    ValueError
        The result holds none of the plotted quantities, or it has neither
        ``orbit_count`` nor a way to know the period.
    """
    panels = [draw for draw, present in (
        (_draw_attitude, all(name in result.dtype.names for name in ATTITUDE_NAMES)),
        (_draw_tips, bool(tip_names(result))),
        (_draw_jacobi, JACOBI_NAME in result.dtype.names),
    ) if present]
    if not panels:
        raise ValueError(f"nothing to plot: the result has none of {', '.join(ATTITUDE_NAMES)}, "
                         f"*{', *'.join(TIP_SUFFIXES)}, {JACOBI_NAME} (fields: {', '.join(result.dtype.names)})")
    orbits = _orbits(result, period=period)
    model_description = getattr(result, "modelDescription", None)
    if title is None and model_description is not None:
        title = model_description.modelName

    figure, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                                figsize=(_FIGURE_WIDTH, _PANEL_HEIGHT * len(panels) + 0.6))
    axes = axes[:, 0]
    for letter, draw, axis in zip("abc", panels, axes):
        panel_title = draw(axis, orbits=orbits, result=result)
        axis.set_title(f"({letter}) {panel_title}", loc="left", fontsize="medium")
        axis.grid(True, alpha=0.3)
        axis.legend(loc="best", fontsize="small", ncol=3)
    axes[-1].set_xlabel("orbits flown")
    axes[-1].set_xlim(orbits[0], orbits[-1])
    if title:
        figure.suptitle(title)
    figure.tight_layout()
    destination = Path(path)
    destination.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(destination, dpi=_DPI)
    plt.close(figure)
    return destination


def _orbits(result, *, period):
    """The x axis: ``orbit_count`` if recorded, else time / period."""
    if ORBIT_COUNT_NAME in result.dtype.names:
        return np.asarray(result[ORBIT_COUNT_NAME], dtype=float)
    if period is None:
        model_description = getattr(result, "modelDescription", None)
        if model_description is None:
            raise ValueError(f"the result has no {ORBIT_COUNT_NAME!r} field and no model description: "
                             "pass period= to convert time to orbits")
        period = start_value(model_description, "orbit.period")
    return np.asarray(result["time"], dtype=float) / period


def _draw_attitude(axis, *, orbits, result):
    """(a) Librational angles in degrees; returns the panel title."""
    for name in ATTITUDE_NAMES:
        axis.plot(orbits, np.degrees(result[name]), label=name)
    axis.set_ylabel("angle [deg]")
    return "libration"


def _draw_tips(axis, *, orbits, result):
    """(b) Tip deflections of the flexible bodies in millimetres; returns the panel title."""
    for name in tip_names(result):
        axis.plot(orbits, 1e3 * np.asarray(result[name]), label=name)
    axis.set_ylabel("tip deflection [mm]")
    return "flexible members"


def _draw_jacobi(axis, *, orbits, result):
    """(c) Relative variation of the Jacobi integral (absolute if J0 is exactly 0); returns the panel title."""
    jacobi = np.asarray(result[JACOBI_NAME], dtype=float)
    initial = jacobi[0]
    if initial != 0:
        axis.plot(orbits, (jacobi - initial) / abs(initial), label="(J - J0)/|J0|", color="tab:purple")
        axis.set_ylabel("relative variation [-]")
    else:
        axis.plot(orbits, jacobi - initial, label="J - J0 (J0 = 0)", color="tab:purple")
        axis.set_ylabel("variation [J]")
    axis.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3), useMathText=True)
    return "Jacobi integral T2 - T0 + U (conserved in a circular orbit)"
