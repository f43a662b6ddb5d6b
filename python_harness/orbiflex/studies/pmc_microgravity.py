"""Study ``pmc-microgravity``: the PMC's angular velocities, angular accelerations and boom-centre accelerations
(thesis §4.3.3, Figs. 4-17 to 4-20).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .common import (PMC_CONFIG, PMC_ECCENTRICITY, PMC_OUTPUT_INTERVAL, PV_ARRAY_THERMAL_RATIO, Comparison, Curve,
                     Panel, StudyError, _figure, _max_abs, _orbits, _series, load_spacecraft, pmc_eccentric_variant,
                     pmc_thermal_variant, thesis_study, with_initial)

__all__ = ["MICROGRAVITY_CASES", "MicrogravityCase", "microgravity_variant", "pmc_microgravity"]


# --------------------------------------------------------------------------
# pmc-microgravity: thesis §4.3.3, Figs. 4-17 to 4-20

POWER_BOOM = "power_boom"
STINGER = "stinger"
#: Initial tip deflection of the disturbance cases [m] (Figs. 4-12, 4-13: 1 cm).
DISTURBANCE_TIP = 0.01
#: Run length of the disturbance cases: Fig. 4-12 shows "the system response over 0.02 orbit".
DISTURBANCE_ORBITS = 0.02
#: Run length of the undisturbed, thermal and eccentric cases. The thesis does not state it, but
#: Fig. 4-15's pitch is described "at 0.2 orbit ... still increasing" (the end of its plot), and the
#: omega_x maxima quoted for Figs. 4-17, 4-20a and 4-20b (1e-8, 0.02, 0.002 deg/s) are this model's
#: values over 0.2 orbit (7e-9, 0.024, 0.0021 deg/s), not over one orbit (7e-4, 0.064, 0.053).
LIBRATION_ORBITS = 0.2
_AXES = ("x", "y", "z")
_BOOM_DIRECTIONS = ("y", "z")


@dataclass(frozen=True)
class MicrogravityCase:
    """One case of Figs. 4-17 to 4-20.

    Attributes
    ----------
    slug : str
        Case name.
    label : str
        What the case is.
    figure : str
        The thesis's figure.
    orbits : float
        Run length.
    initial : tuple
        ``(body, coordinate)`` given :data:`DISTURBANCE_TIP` at t = 0, or ``()``.
    thermal, eccentric : bool
        The Fig. 4-15 / 4-16 variants.
    thesis : dict
        Quantity key (``omega_x``, ``alpha_y``, ``boom_z``, ``boom``: the larger of the two boom
        directions) -> ``(value, source)``, as quoted in §4.3.3.
    """

    slug: str
    label: str
    figure: str
    orbits: float
    thesis: dict
    initial: tuple = ()
    thermal: bool = False
    eccentric: bool = False


# Which modal coordinate is which direction (configs/pmc.yaml): the power boom lies along X_c with its own
# axes those of F_c, so P (own Y) is the local vertical and Q (own Z) the local horizontal; the stinger's own
# Y is +Y_c (P: local vertical) and its own Z is +X_c (Q: orbit normal).
MICROGRAVITY_CASES = (
    MicrogravityCase("design", "design configuration", "Fig. 4-17", LIBRATION_ORBITS, thesis={
        "omega_x": (1e-8, "§4.3.3 (on Fig. 4-20a): 'without the thermal deformation ... 1e-8 deg/s'"),
        "alpha_x": (3e-4, "§4.3.3 (on Fig. 4-20a): '... and 3e-4 ug/m'"),
    }),
    MicrogravityCase("boom_lv", "power boom tip 1 cm, local vertical", "Fig. 4-18a", DISTURBANCE_ORBITS,
                     initial=(POWER_BOOM, "P1"), thesis={
                         "omega_x": (0.004, "Fig. 4-18a: 'maximum omega_x ... 0.004 deg/s'"),
                         "alpha_x": (500.0, "Fig. 4-18a: 'alpha_x ... 500 ug/m'"),
                         "boom": (1000.0, "Fig. 4-18a: 'over 1,000 ug' near the boom centre"),
                     }),
    MicrogravityCase("boom_lh", "power boom tip 1 cm, local horizontal", "Fig. 4-18b", DISTURBANCE_ORBITS,
                     initial=(POWER_BOOM, "Q1"), thesis={
                         "omega_x": (2e-4, "Fig. 4-18b: '2e-4 deg/s' about X_c"),
                         "alpha_x": (10.0, "Fig. 4-18b: '10 ug/m' about X_c"),
                         "boom_z": (1000.0, "Fig. 4-18b: 'exceeding 1,000 ug in the local horizontal direction'"),
                     }),
    MicrogravityCase("stinger_lv", "stinger tip 1 cm, local vertical", "Fig. 4-18c", DISTURBANCE_ORBITS,
                     initial=(STINGER, "P1"), thesis={
                         "omega_x": (0.0025, "Fig. 4-18c: 'maximum drift rate is 0.0025 deg/s about X_c'"),
                         "alpha_y": (300.0, "Fig. 4-18c: '300 ug/m about Y_c'"),
                         "boom_y": (6.0, "Fig. 4-18c: '6 ug in the local vertical direction'"),
                     }),
    MicrogravityCase("stinger_on", "stinger tip 1 cm, orbit normal", "Fig. 4-18d", DISTURBANCE_ORBITS,
                     initial=(STINGER, "Q1"), thesis={
                         "omega_z": (0.3e-6, "Fig. 4-18d: '0.3e-6 deg/s' about Z_c"),
                         "alpha_z": (0.01, "Fig. 4-18d: '0.01 ug/m' about Z_c"),
                         "boom": (0.02, "Fig. 4-18d: '0.02 ug'"),
                     }),
    MicrogravityCase("thermal", f"PV arrays thermally deformed, L* = {PV_ARRAY_THERMAL_RATIO:g}", "Fig. 4-20a",
                     LIBRATION_ORBITS, thermal=True, thesis={
                         "omega_x": (0.02, "Fig. 4-20a: '0.02 deg/s'"),
                         "alpha_x": (10.0, "Fig. 4-20a: '10 ug/m'"),
                     }),
    MicrogravityCase("eccentric", f"eccentric orbit, e = {PMC_ECCENTRICITY:g}", "Fig. 4-20b", LIBRATION_ORBITS,
                     eccentric=True, thesis={
                         "omega_x": (0.002, "Fig. 4-20b: '0.002 deg/s'"),
                         "alpha_x": (0.3, "Fig. 4-20b: '0.3 ug/m'"),
                         "boom": (0.03, "Fig. 4-20b: 'a maximum value of 0.03 ug'"),
                     }),
)


def microgravity_variant(base, *, case):
    """The spacecraft of a microgravity case, from ``configs/pmc.yaml``'s, ``base``."""
    data = base
    if case.initial:
        body, coordinate = case.initial
        data = with_initial(data, body=body, values={coordinate: DISTURBANCE_TIP})
    if case.thermal:
        data = pmc_thermal_variant(data)
    if case.eccentric:
        data = pmc_eccentric_variant(data)
    return data


@thesis_study("pmc-microgravity", "PMC angular velocities, angular accelerations and boom-centre accelerations "
                            "(thesis §4.3.3, Figs. 4-17 to 4-20)")
def pmc_microgravity(*, workspace, orbits):
    """Figs. 4-17, 4-18a-d and 4-20a-b: peak angular rates and microgravity levels of the PMC."""
    base = load_spacecraft(PMC_CONFIG)
    boom = base.bodies[0].name
    omega = [f"angular_velocity.{axis}" for axis in _AXES]
    alpha = [f"angular_acceleration_ug.{axis}" for axis in _AXES]
    centre = [f"{boom}.centre_acceleration.{direction}" for direction in _BOOM_DIRECTIONS]
    outputs = ["orbit_count", *omega, *alpha, *centre]
    comparisons = []
    for case in MICROGRAVITY_CASES:
        run_orbits = case.orbits if orbits is None else orbits
        result = workspace.run(microgravity_variant(base, case=case), case=case.slug, orbits=run_orbits,
                               outputs=outputs, output_interval=PMC_OUTPUT_INTERVAL,
                               comment=f"pmc-microgravity: {case.label} ({case.figure}), from configs/pmc.yaml")
        label = f"{case.label} ({case.figure})"
        peaks = {f"omega_{axis}": (f"max |omega_{axis}| [deg/s]", math.degrees(_max_abs(result, name)))
                 for axis, name in zip(_AXES, omega)}
        peaks |= {f"alpha_{axis}": (f"max |alpha_{axis}| [ug/m]", _max_abs(result, name))
                  for axis, name in zip(_AXES, alpha)}
        peaks |= {f"boom_{direction}": (f"max |a_c^{direction}| boom centre [ug]", _max_abs(result, name))
                  for direction, name in zip(_BOOM_DIRECTIONS, centre)}
        peaks["boom"] = ("max |a_c| boom centre, larger of y, z [ug]",
                         max(peaks[f"boom_{direction}"][1] for direction in _BOOM_DIRECTIONS))
        unknown = set(case.thesis) - set(peaks)
        if unknown:
            raise StudyError(f"{case.slug}: thesis data for unknown quantities {sorted(unknown)}")
        for key, (quantity, value) in peaks.items():
            thesis, source = case.thesis.get(key, (None, ""))
            comparisons.append(Comparison(label, quantity, value, thesis, source))
        _microgravity_figure(workspace, case=case, result=result, omega=omega, alpha=alpha, centre=centre)
    notes = [
        "omega: angular_velocity (Eq. 3.11, the librational rate without the orbital rate), in F_c; alpha: "
        "angular_acceleration_ug, its rate in ug per metre from O_c; a_c: boom-centre elastic acceleration "
        "(Eq. 4.3) in ug. Maxima of |.| over the run.",
        "Thesis values are the peaks §4.3.3 quotes in its text, read off its figures to about one digit ('about', "
        "'over'): deviations of tens of percent are within that reading; orders of magnitude are what compares.",
        f"Run lengths: disturbance cases {DISTURBANCE_ORBITS:g} orbit (as Figs. 4-12, 4-13); design, thermal and "
        f"eccentric {LIBRATION_ORBITS:g} orbit. The thesis does not state the latter; Fig. 4-15 is described 'at "
        "0.2 orbit ... still increasing', and the omega_x it quotes for Figs. 4-17, 4-20a, 4-20b are this model's "
        "maxima over 0.2 orbit, not over one (the PMC diverges slowly from its design configuration).",
        "Initial deflections: 1 cm tip (modal coordinate 0.01 m, unit-tip shapes). Power boom P1 = local vertical, "
        "Q1 = local horizontal; stinger P1 = local vertical, Q1 = orbit normal (configs/pmc.yaml).",
        "The design configuration is 0.021 deg from this model's equilibrium (the I_xz of the fitted dyadic, "
        "configs/pmc.yaml) where the thesis has 0.002 deg: the design case's roll and yaw rates scale with that "
        "offset.",
        "Reading the thesis's alpha: its Fig. 4-18a pair (omega_x 0.004 deg/s, alpha_x 500 ug/m) implies an "
        "oscillation at alpha/omega = 70 rad/s (11 Hz), while the motion is the boom's (0.19 Hz, 1.2 rad/s, which "
        "orbiflex's pair shows); the ratio is 180/pi, as if the thesis's alpha were in deg/s^2 per g. orbiflex's "
        "alpha is rad/s^2 per g (1 ug/m = 9.81e-6 rad/s^2).",
    ]
    if orbits is not None:
        notes.append(f"Every case run for {orbits:g} orbit instead of the thesis's lengths: maxima do not compare "
                     "like with like.")
    return comparisons, notes


def _microgravity_figure(workspace, *, case, result, omega, alpha, centre):
    """The thesis's panels: omega_x,y,z [deg/s], alpha_x,y,z [ug/m], a_c^y, a_c^z [ug] against orbits."""
    orbits = _orbits(result)
    panels = [Panel(f"omega_{axis}", "[deg/s]", (Curve(f"omega_{axis}", orbits, np.degrees(_series(result, name))),))
              for axis, name in zip(_AXES, omega)]
    panels += [Panel(f"alpha_{axis}", "[ug/m]", (Curve(f"alpha_{axis}", orbits, _series(result, name)),))
               for axis, name in zip(_AXES, alpha)]
    panels += [Panel(f"a_c^{direction} (boom centre)", "[ug]", (Curve(f"a_c^{direction}", orbits,
                                                                      _series(result, name)),))
               for direction, name in zip(_BOOM_DIRECTIONS, centre)]
    title = f"PMC velocities and accelerations: {case.label} ({case.figure})"
    workspace.save_figure(_figure(title=title, panels=panels, columns=3), stem=case.slug)

