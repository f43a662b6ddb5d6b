"""Study ``mss-slew``: the Mobile Servicing System's 180 deg lower-link slews (thesis §4.4, Table 4-4, Figs. 4-22 to 4-29).

``configs/mss.yaml`` with its lower link slewed out of plane and in plane (:data:`SLEW_CASES`); the
pointing errors and link-tip deflections compared with Table 4-4.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..simulation.plots import ATTITUDE_NAMES
from .common import (_CENTIMETRES_PER_METRE, MSS_CONFIG, Comparison, Curve, Panel, _figure, _libration_panel,
                     _max_norm, _orbits, _series, _tail_mean, load_spacecraft, thesis_study, with_attach,
                     with_slew, with_stiffness_factor)

__all__ = ["LOWER_LINK", "SLEW_CASES", "TABLE_4_4", "UPPER_LINK", "SlewCase", "mss_slew", "slew_variant"]


# --------------------------------------------------------------------------
# mss-slew: thesis §4.4, Table 4-4, Figs. 4-22 to 4-29

UPPER_LINK = "upper_link"
LOWER_LINK = "lower_link"
#: Slew axis of the lower link for each maneuver (configs/mss.yaml explains the frame): about its
#: own Y the link sweeps through X_s, out of the orbital plane; about its own Z, in it (§4.4).
MANEUVER_AXES = {"out-of-plane": "y", "in-plane": "z"}
MANEUVER_ABBREVIATIONS = {"out-of-plane": "OP", "in-plane": "IP"}
#: Run length of every case: Table 4-4 gives the pointing error "at 0.25 orbit".
SLEW_ORBITS = 0.25
#: Fraction of the run averaged for the in-plane mean pointing error (Table 4-4, footnote *).
MEAN_POINTING_FRACTION = 0.05
#: Output interval [s]: >= 47 samples per period of the stiffest link (0.03 sqrt(2) Hz).
SLEW_OUTPUT_INTERVAL = 0.5

#: Table 4-4 (thesis §4.4), "System performance vs. type of the maneuver and its period":
#: maximum tip deflections of the upper and lower links [cm] and the pointing error at 0.25 orbit
#: [cm], for the in-plane cases the *mean* pointing error (the table's footnote *).
TABLE_4_4 = {
    "op_5min": (33.3, 9.5, 103.4),
    "ip_5min": (62.4, 17.0, 40.9),
    "op_7_5min": (11.4, 3.4, 94.4),
    "ip_7_5min": (19.2, 4.6, 14.7),
    "op_10min": (6.3, 1.8, 86.0),
    "ip_10min": (7.9, 1.9, 9.5),
    "op_10min_base_50m": (10.4, 3.1, 126.7),   # footnote **: manipulator located at 50 m from O_c
    "ip_10min_base_50m": (11.8, 3.1, 95.9),
    "op_5min_stiffness_x2": (5.9, 1.8, 101.4),  # footnote ***: stiffness of the links doubled
    "ip_5min_stiffness_x2": (8.0, 1.9, 9.5),
}


@dataclass(frozen=True)
class SlewCase:
    """One row of Table 4-4: a 180 deg slew of the lower link.

    Attributes
    ----------
    slug : str
        Case name (files, model name, :data:`TABLE_4_4` key).
    maneuver : str
        ``"out-of-plane"`` or ``"in-plane"``.
    duration_minutes : float
        Slewing period tau_sl of Eq. (4.4).
    figures : str
        The thesis's figures of the case.
    base_offset : float
        Position of the manipulator base along X_c [m] (Figs. 4-26, 4-27: 50 m).
    stiffness_factor : float
        Link bending stiffness relative to Table 4-3 (Figs. 4-28, 4-29: 2).
    """

    slug: str
    maneuver: str
    duration_minutes: float
    figures: str
    base_offset: float = 0.0
    stiffness_factor: float = 1.0

    @property
    def label(self):
        """The case as the table names it: ``"OP 10 min, base 50 m"``."""
        text = f"{MANEUVER_ABBREVIATIONS[self.maneuver]} {self.duration_minutes:g} min"
        if self.base_offset:
            text += f", base {self.base_offset:g} m"
        if self.stiffness_factor != 1:
            text += f", stiffness x{self.stiffness_factor:g}"
        return text


SLEW_CASES = (
    SlewCase("op_5min", "out-of-plane", 5.0, "Figs. 4-22a, 4-25a"),
    SlewCase("ip_5min", "in-plane", 5.0, "Figs. 4-22b, 4-25a"),
    SlewCase("op_7_5min", "out-of-plane", 7.5, "Figs. 4-23a, 4-25b"),
    SlewCase("ip_7_5min", "in-plane", 7.5, "Figs. 4-23b, 4-25b"),
    SlewCase("op_10min", "out-of-plane", 10.0, "Figs. 4-24a, 4-25c"),
    SlewCase("ip_10min", "in-plane", 10.0, "Figs. 4-24b, 4-25c"),
    SlewCase("op_10min_base_50m", "out-of-plane", 10.0, "Figs. 4-26a, 4-27", base_offset=50.0),
    SlewCase("ip_10min_base_50m", "in-plane", 10.0, "Figs. 4-26b, 4-27", base_offset=50.0),
    SlewCase("op_5min_stiffness_x2", "out-of-plane", 5.0, "Figs. 4-28a, 4-29", stiffness_factor=2.0),
    SlewCase("ip_5min_stiffness_x2", "in-plane", 5.0, "Figs. 4-28b, 4-29", stiffness_factor=2.0),
)

_POINTING_NAMES = ("pointing.x", "pointing.y", "pointing.z", "pointing.total")
_LINK_TIPS = {link: (f"{link}.tip_y", f"{link}.tip_z") for link in (UPPER_LINK, LOWER_LINK)}


def slew_variant(base, *, case):
    """The spacecraft of a Table 4-4 case, from ``configs/mss.yaml``'s, ``base``.

    Sets the lower link's slew axis (:data:`MANEUVER_AXES`) and period, the base position
    ``[0, base_offset, 0]`` on the station, and the links' stiffness factor. The thesis moves the
    manipulator "50 m in the X_c direction", its station's long axis (the smallest inertia, Table 4-3);
    here that axis is Y_c, the local vertical (configs/mss.yaml puts the station's 8e5 kg m^2 there).
    """
    data = with_slew(base, body=LOWER_LINK, axis=MANEUVER_AXES[case.maneuver],
                     duration=60.0 * case.duration_minutes)
    data = with_attach(data, body=UPPER_LINK, attach=[0.0, case.base_offset, 0.0])
    return with_stiffness_factor(data, bodies=(UPPER_LINK, LOWER_LINK), factor=case.stiffness_factor)


@thesis_study("mss-slew", "MSS 180 deg lower-link slews, out of plane and in plane (thesis §4.4, Table 4-4, "
                    "Figs. 4-22 to 4-29)")
def mss_slew(*, workspace, orbits):
    """Table 4-4: ten slews of the MSS lower link, maximum link deflections and pointing error."""
    run_orbits = SLEW_ORBITS if orbits is None else orbits
    base = load_spacecraft(MSS_CONFIG)
    outputs = ["orbit_count", *ATTITUDE_NAMES, *_LINK_TIPS[UPPER_LINK], *_LINK_TIPS[LOWER_LINK], *_POINTING_NAMES]
    comparisons = []
    for case in SLEW_CASES:
        result = workspace.run(slew_variant(base, case=case), case=case.slug, orbits=run_orbits, outputs=outputs,
                               output_interval=SLEW_OUTPUT_INTERVAL,
                               comment=f"mss-slew: {case.label} ({case.figures}), from configs/mss.yaml")
        upper, lower, pointing = TABLE_4_4[case.slug]
        source = f"Table 4-4 ({case.figures})"
        comparisons.append(Comparison(case.label, "max |tip deflection|, upper link [cm]",
                                      _CENTIMETRES_PER_METRE * _max_norm(result, _LINK_TIPS[UPPER_LINK]),
                                      upper, source))
        comparisons.append(Comparison(case.label, "max |tip deflection|, lower link [cm]",
                                      _CENTIMETRES_PER_METRE * _max_norm(result, _LINK_TIPS[LOWER_LINK]),
                                      lower, source))
        if case.maneuver == "in-plane":
            comparisons.append(Comparison(
                case.label, f"mean S_tot, last {100 * MEAN_POINTING_FRACTION:g} % of {run_orbits:g} orbit [cm]",
                _CENTIMETRES_PER_METRE * _tail_mean(result, "pointing.total", fraction=MEAN_POINTING_FRACTION),
                pointing, f"{source}, mean (footnote *)"))
        else:
            comparisons.append(Comparison(
                case.label, f"S_tot at {_orbits(result)[-1]:.4g} orbit [cm]",
                _CENTIMETRES_PER_METRE * _series(result, "pointing.total")[-1], pointing, source))
        _slew_figure(workspace, case=case, result=result, slew_end=60.0 * case.duration_minutes
                     + base.body(LOWER_LINK).slew.start)
    notes = [
        "Max |tip deflection| is max over the run of sqrt(tip_y^2 + tip_z^2) (Eq. 4.1 with unit-tip mode shapes).",
        "S_tot is pointing.total, |target - tip| in F_s relative to the system's centre of mass (Eq. 4.5), "
        "target (0, 7.5, 7.5) m.",
        f"For the in-plane cases Table 4-4 gives the MEAN pointing error (its footnote *): orbiflex's value is the "
        f"mean of pointing.total over the last {100 * MEAN_POINTING_FRACTION:g} % of the run. The out-of-plane value "
        "is pointing.total at the end of the run.",
        "Doubled stiffness: link frequencies x sqrt(2) (0.0424 Hz). Base 50 m: upper link attached at [0, 50, 0] m "
        "on the station, along its long axis (the thesis's X_c; here Y_c, see configs/mss.yaml).",
        "Slew: Eq. 4.4 (sine ramp, 180 deg) in time from t = 0; out of plane about the lower link's own Y, in plane "
        "about its own Z (configs/mss.yaml).",
    ]
    if orbits is not None and orbits != SLEW_ORBITS:
        notes.append(f"Runs shortened/lengthened to {orbits:g} orbit: Table 4-4 is at {SLEW_ORBITS:g} orbit, so the "
                     "deviations do not compare like with like.")
    return comparisons, notes


def _slew_figure(workspace, *, case, result, slew_end):
    """Libration, link tip deflections and pointing errors of one slew case (Figs. 4-22 to 4-29).

    The pointing errors are drawn over the whole run and, on a scale that shows their
    oscillation, from the end of the slew (``slew_end`` [s]) on.
    """
    orbits = _orbits(result)
    after = _series(result, "time") >= slew_end
    tips = tuple(Curve(f"{link}.{component}", orbits, _CENTIMETRES_PER_METRE * _series(result, f"{link}.{component}"))
                 for link in (UPPER_LINK, LOWER_LINK) for component in ("tip_y", "tip_z"))
    pointing = tuple(Curve(label, orbits, _CENTIMETRES_PER_METRE * _series(result, name))
                     for label, name in zip(("S_x", "S_y", "S_z", "S_tot"), _POINTING_NAMES))
    settled = tuple(Curve(curve.label, curve.orbits[after], curve.values[after]) for curve in pointing)
    panels = [_libration_panel({case.label: result}, styles=("-",)),
              Panel("link tip deflections", "deflection [cm]", tips),
              Panel("pointing error (Eq. 4.5)", "error [cm]", pointing),
              Panel(f"pointing error after the slew (t >= {slew_end:g} s)", "error [cm]", settled)]
    title = f"MSS, 180 deg lower-link slew: {case.label} ({case.figures})"
    workspace.save_figure(_figure(title=title, panels=panels), stem=case.slug)
