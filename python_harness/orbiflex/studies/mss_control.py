"""Study ``mss-control``: the MSS's out-of-plane slews under feedback linearization (thesis §5.5,
Figs. 5-16 to 5-21, Table 5-3).

The MSS (``configs/mss.yaml``) slewing its lower link 180 deg out of plane in 5 and 10 minutes,
with and without the 50 m base offset, the controller (K_p = 1, K_v = 2 in orbit-rate units)
turned on half-way through the slew or at its start; each against the same slew uncontrolled.
Each closed-loop case writes ``runs/<case>.csv`` (:func:`orbiflex.studies.common._closed_loop`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..control.designs import ATTITUDE_INPUTS, flt_controller, gains_from_orbit_units
from ..simulation.plots import ATTITUDE_NAMES
from .common import (_CENTIMETRES_PER_METRE, MSS_CONFIG, Comparison, Curve, Panel, _closed_loop, _figure, _libration_panel, _max_abs,
                     _max_norm, _orbital_rate, _orbits, _series, _signed_peak,
                     load_spacecraft, thesis_study)
from .mss_slew import _LINK_TIPS, _POINTING_NAMES, LOWER_LINK, MEAN_POINTING_FRACTION, UPPER_LINK, SlewCase, slew_variant

__all__ = ["MSS_CONTROL_CASES", "MSS_GAINS", "TABLE_5_3", "MssControlCase", "mss_control"]


# --------------------------------------------------------------------------
# mss-control: thesis §5.5, Figs. 5-16 to 5-21, Table 5-3

#: §5.5: "The control gains selected in the present study are K_p = 1.0 and K_v = 2.0" (orbit-rate units).
MSS_GAINS = (1.0, 2.0)
#: Table 5-3 gives the pointing error "at 0.25 orbit".
MSS_ORBITS = 0.25
#: Largest integration step [s]: the switch-on and the slew's end are resolved, the links' 33 s period sampled.
MSS_MAX_STEP = 1.0


@dataclass(frozen=True)
class MssControlCase:
    """One row of Table 5-3: an out-of-plane slew of the MSS lower link under the FLT.

    Attributes
    ----------
    slug : str
        Case name (files, :data:`TABLE_5_3` key).
    duration_minutes : float
        Slewing period.
    base_offset : float
        Manipulator base offset [m] (``slew_variant``'s; the thesis's 50 m).
    switch_on : str
        ``"half-way"`` (the controller turned on half-way through the slew) or ``"start"``.
    figure : str
        The thesis's figure.
    attitude_thesis : tuple
        (pitch, roll, yaw) [deg] at 0.25 orbit quoted in §5.5, or ``()``.
    open_loop_tips_thesis : tuple
        Maximum (upper, lower) link deflections of the uncontrolled slew [cm] quoted by the thesis.
    """

    slug: str
    duration_minutes: float
    base_offset: float
    switch_on: str
    figure: str
    attitude_thesis: tuple
    open_loop_tips_thesis: tuple

    @property
    def slew(self):
        """The slew as :func:`orbiflex.studies.slew_variant` builds it."""
        offset = f"_base_{self.base_offset:g}m" if self.base_offset else ""
        return SlewCase(f"op_{self.duration_minutes:g}min{offset}", "out-of-plane", self.duration_minutes, self.figure,
                        base_offset=self.base_offset)

    @property
    def label(self):
        return f"{self.slew.label}, control from {self.switch_on}"


MSS_CONTROL_CASES = (
    MssControlCase("op_5min_halfway", 5.0, 0.0, "half-way", "Fig. 5-16", (0.103, -0.058, -1.05), (33.3, 9.5)),
    MssControlCase("op_10min_halfway", 10.0, 0.0, "half-way", "Fig. 5-17", (0.054, -0.027, -0.862), (6.3, 1.8)),
    MssControlCase("op_5min_base_50m_halfway", 5.0, 50.0, "half-way", "Fig. 5-18", (0.013, -0.016, -0.8), (33.4, 9.6)),
    MssControlCase("op_10min_base_50m_halfway", 10.0, 50.0, "half-way", "Fig. 5-19", (-0.085, 0.023, -1.43),
                   (10.4, 3.1)),
    MssControlCase("op_5min_start", 5.0, 0.0, "start", "Fig. 5-20", (), (33.3, 9.5)),
    MssControlCase("op_5min_base_50m_start", 5.0, 50.0, "start", "Fig. 5-21", (), (33.4, 9.6)),
)

#: Table 5-3: peak (Q_psi, Q_phi, Q_lambda) [N m], maximum (upper, lower) link deflections [cm], the pointing
#: error at 0.25 orbit as (mean, +-) [cm] and, in parentheses, the uncontrolled case's [cm].
TABLE_5_3 = {
    "op_5min_halfway": ((-34.5, 12.1, 25.5), (35.9, 9.4), (25.7, 4.9), 103.4),
    "op_10min_halfway": ((-7.0, 3.0, 5.7), (7.8, 2.0), (14.0, 1.6), 86.0),
    "op_5min_base_50m_halfway": ((-74.3, -175.8, 24.5), (37.1, 10.1), (82.6, 8.3), 139.7),
    "op_10min_base_50m_halfway": ((-22.6, -47.9, 7.5), (11.7, 2.6), (83.8, 1.2), 126.7),
    "op_5min_start": ((-31.8, 10.7, 32.1), (36.1, 9.5), (18.9, 11.3), 103.4),
    "op_5min_base_50m_start": ((-61.4, -213.0, 31.5), (37.3, 9.5), (81.7, 7.4), 139.7),
}


def _switch_on_time(case, slew):
    """When the controller is turned on [s]: the slew's start, or half its duration later (§5.5)."""
    return slew.start + (0.5 * slew.duration if case.switch_on == "half-way" else 0.0)


def _uncontrolled(t, x, plant):
    """No control torque."""
    return {}


@thesis_study("mss-control", "MSS out-of-plane slews under feedback linearization, controller on half-way or at the start, "
                       "with and without the 50 m offset (thesis §5.5, Figs. 5-16 to 5-21, Table 5-3)")
def mss_control(*, workspace, orbits):
    """Table 5-3: peak torques, link deflections and pointing error of the controlled MSS slews."""
    run_orbits = MSS_ORBITS if orbits is None else orbits
    base = load_spacecraft(MSS_CONFIG)
    period = base.orbit.period
    kp, kv = gains_from_orbit_units(*MSS_GAINS, _orbital_rate(base))
    record = (*_LINK_TIPS[UPPER_LINK], *_LINK_TIPS[LOWER_LINK], *_POINTING_NAMES)
    open_loop = {}
    comparisons = []
    for case in MSS_CONTROL_CASES:
        data = slew_variant(base, case=case.slew)
        if case.slew.slug not in open_loop:  # one FMU and one uncontrolled run per slew
            fmu = workspace.build(data, case=case.slew.slug, comment=f"mss-control: {case.slew.label}, from "
                                                                      "configs/mss.yaml")
            open_loop[case.slew.slug] = fmu, _closed_loop(
                workspace, fmu, case=f"{case.slew.slug}_uncontrolled", period=period, controller=_uncontrolled,
                orbits=run_orbits, record=record, max_step=MSS_MAX_STEP)
        fmu, uncontrolled = open_loop[case.slew.slug]
        slew = data.body(LOWER_LINK).slew
        switch_on = _switch_on_time(case, slew)
        run = _closed_loop(workspace, fmu, case=case.slug, period=period,
                           controller=flt_controller(kp=kp, kv=kv, switch_on_time=switch_on), orbits=run_orbits,
                           record=record, max_step=MSS_MAX_STEP)
        comparisons += _mss_rows(case, run=run, uncontrolled=uncontrolled, switch_on=switch_on,
                                 at_thesis_length=run_orbits == MSS_ORBITS)
        _mss_figure(workspace, case=case, run=run, uncontrolled=uncontrolled, slew_end=slew.start + slew.duration)
    notes = [
        f"Control: the FLT of Eqs. 5.2/5.8 with q_d = 0, K_p = {MSS_GAINS[0]:g}, K_v = {MSS_GAINS[1]:g} in orbit-rate "
        "units (K_p n^2, K_v n, n = 2 pi / 6000 s), M~ and F~ from the actual state (QCLC); zero torque before the "
        "switch-on, half-way through the slew (2.5 or 5 minutes) or at its start (§5.5). Each case is compared with "
        "the same slew uncontrolled (same integrator); its numbers equal mss-slew's.",
        "Peak torques: Table 5-3's magnitudes vs max |Q| over the run. In every case orbiflex's peak of each torque "
        "has "
        "the opposite sign of the thesis's (signed peaks in the 'peak Q (signed)' rows), while the attitude at 0.25 "
        "orbit has the thesis's sign and size and the INSAT II torques have the thesis's signs: consistent with Table "
        "5-3 quoting the reaction (the opposite convention); the motion itself agrees. The peak comes at the switch-on "
        "or during the rest of the slew, where F~ carries the arm's reaction (the primary controller, Eq. 5.10a).",
        "Peak Q_psi and, without the offset, Q_phi are 30-40 % below Table 5-3: the out-of-plane slew moves the arm "
        "across the pitch axis, a second-order coupling of the same arm motion whose link deflections orbiflex finds "
        "30-40 % below the thesis's (mss-slew, Table 4-4); Q_lambda, the first-order reaction, agrees within 15 %.",
        "Link deflections: max sqrt(tip_y^2 + tip_z^2). orbiflex's uncontrolled slews deflect the links ~30-40 % less "
        "than Table 4-4 (mss-slew); the controlled/uncontrolled ratio rows isolate what the control adds.",
        "Pointing error: mean and half the peak-to-peak of pointing.total over the last "
        f"{100 * MEAN_POINTING_FRACTION:g} "
        "% of the run (mss-slew's window). The thesis's '+-' is half the p-p for the 5-minute case ('25.7 cm with 9.8 "
        "cm p-p') but the whole p-p for the offset case ('82.6 cm with a p-p fluctuation of 8.3 cm'): it is compared "
        "with the half p-p.",
        "50 m offset: the thesis explains its ~82 cm controlled error by the shift of the c.m. in the local vertical; "
        "orbiflex measures the pointing error from the manipulator base (configs/mss.yaml, pointing.origin: base), "
        "which has no such shift, and the controlled offset error stays near the no-offset one. The uncontrolled "
        "offset errors are ~30 % below the thesis's for the same reason (mss-slew).",
        "Without the offset the controlled 5-minute errors are ~10 cm below the thesis's (10 minutes: equal); "
        "measuring from the system's c.m. instead (pointing.origin: centre_of_mass) adds only ~2-4 cm: not explained. "
        "Nor is the lower link's controlled/uncontrolled deflection ratio in the 5-minute slews (1.2-1.35, the "
        "thesis's ~1): it appears with the controller on from the start too, so it is not the step in torque at a "
        "half-way switch-on.",
    ]
    if orbits is not None and orbits != MSS_ORBITS:
        notes.append(f"Runs of {orbits:g} orbit: Table 5-3 is at {MSS_ORBITS:g} orbit; values 'at 0.25 orbit' are at "
                     "the "
                     "run's end and have no thesis value.")
    return comparisons, notes


def _pointing_window(result):
    """pointing.total [cm] over the last MEAN_POINTING_FRACTION of the run."""
    time = _series(result, "time")
    tail = time >= time[-1] - MEAN_POINTING_FRACTION * (time[-1] - time[0])
    return _CENTIMETRES_PER_METRE * _series(result, "pointing.total")[tail]


def _mss_rows(case, *, run, uncontrolled, switch_on, at_thesis_length):
    """Table 5-3's row of one case, the uncontrolled reference, and §5.5's attitudes at 0.25 orbit."""
    torques, tips, (mean, fluctuation), open_loop_pointing = TABLE_5_3[case.slug]
    source = f"Table 5-3 ({case.figure})"
    end = _orbits(run)[-1]
    before = _series(run, "time") < switch_on
    rows = [Comparison(case.label, "max |Q| before the switch-on [N m]",
                       max(float(np.max(np.abs(_series(run, name)[before]), initial=0.0)) for name in ATTITUDE_INPUTS),
                       None, "§5.5: no torque before the switch-on")]
    for name, symbol, thesis in zip(ATTITUDE_INPUTS, ("Q_psi", "Q_phi", "Q_lambda"), torques):
        rows.append(Comparison(case.label, f"max |{symbol}| [N m]", _max_abs(run, name), abs(thesis), source))
        rows.append(Comparison(case.label, f"peak {symbol} (signed) [N m]", _signed_peak(run, name), thesis, source))
    for link, thesis, thesis_open in zip((UPPER_LINK, LOWER_LINK), tips, case.open_loop_tips_thesis):
        controlled = _CENTIMETRES_PER_METRE * _max_norm(run, _LINK_TIPS[link])
        reference = _CENTIMETRES_PER_METRE * _max_norm(uncontrolled, _LINK_TIPS[link])
        rows.append(Comparison(case.label, f"max |tip deflection|, {link} [cm]", controlled, thesis, source))
        rows.append(Comparison(case.label, f"max |tip deflection|, {link}, controlled / uncontrolled [-]",
                               controlled / reference, thesis / thesis_open,
                               f"{source} / uncontrolled {thesis_open:g} cm (Table 4-4, §5.5)"))
    window = _pointing_window(run)
    quoted = at_thesis_length
    rows.append(Comparison(case.label, f"mean S_tot at {end:.3g} orbit [cm]", float(np.mean(window)),
                           mean if quoted else None, source if quoted else ""))
    rows.append(Comparison(case.label, f"S_tot half peak-to-peak at {end:.3g} orbit [cm]", 0.5 * float(np.ptp(window)),
                           fluctuation if quoted else None, f"{source}: '+-'" if quoted else ""))
    rows.append(Comparison(case.label, f"S_tot at {end:.3g} orbit, uncontrolled [cm]",
                           _CENTIMETRES_PER_METRE * _series(uncontrolled, "pointing.total")[-1],
                           open_loop_pointing if quoted else None, f"{source}, in parentheses" if quoted else ""))
    for angle, thesis in zip(ATTITUDE_NAMES, case.attitude_thesis or (None,) * 3):
        quoted_angle = quoted and thesis is not None
        rows.append(Comparison(case.label, f"{angle} at {end:.3g} orbit [deg]", math.degrees(_series(run, angle)[-1]),
                               thesis if quoted_angle else None, f"§5.5 ({case.figure})" if quoted_angle else ""))
    return rows


def _mss_figure(workspace, *, case, run, uncontrolled, slew_end):
    """Figs. 5-16 to 5-21: (a) libration, (b) link tip deflections, (c) control torques, (d) pointing error,
    and (e) the pointing error from the end of the slew (``slew_end`` [s]) on, on a scale that shows it."""
    orbits = _orbits(run)
    tips = tuple(Curve(f"{link}.{component}", orbits, _CENTIMETRES_PER_METRE * _series(run, f"{link}.{component}"))
                 for link in (UPPER_LINK, LOWER_LINK) for component in ("tip_y", "tip_z"))
    torques = tuple(Curve(symbol, orbits, _series(run, name))
                    for name, symbol in zip(ATTITUDE_INPUTS, ("Q_psi", "Q_phi", "Q_lambda")))

    def pointing(after):
        """S_x, S_y, S_z, S_tot [cm] and S_tot uncontrolled, from ``after`` [s] on."""
        kept = _series(run, "time") >= after
        curves = tuple(Curve(label, orbits[kept], _CENTIMETRES_PER_METRE * _series(run, name)[kept])
                       for label, name in zip(("S_x", "S_y", "S_z", "S_tot"), _POINTING_NAMES))
        kept = _series(uncontrolled, "time") >= after
        return curves + (Curve("S_tot uncontrolled", _orbits(uncontrolled)[kept],
                               _CENTIMETRES_PER_METRE * _series(uncontrolled, "pointing.total")[kept], "k--"),)

    panels = [_libration_panel({"controlled": run, "uncontrolled": uncontrolled}, styles=("-", "--")),
              Panel("link tip deflections", "deflection [cm]", tips),
              Panel("control effort", "torque [N m]", torques),
              Panel("pointing error (Eq. 4.5)", "error [cm]", pointing(0.0)),
              Panel(f"pointing error after the slew (t >= {slew_end:g} s)", "error [cm]", pointing(slew_end))]
    workspace.save_figure(_figure(title=f"MSS under FLT: {case.label} ({case.figure})", panels=panels),
                          stem=case.slug)
