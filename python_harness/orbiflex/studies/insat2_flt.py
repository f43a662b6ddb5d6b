"""Study ``insat2-flt``: INSAT II under feedback linearization (thesis §5.2-5.4, Figs. 5-2 to 5-15, Table 5-2).

The loop is closed with the feedback linearization of §5.2-5.4 (Eqs. 5.2, 5.8, 5.9;
:func:`orbiflex.control.designs.flt_controller`), the quasi-closed loop scheme of §5.3.2 (M~ and F~
from the plant's actual flexible state), integrated by :func:`orbiflex.control.closed_loop.simulate_closed_loop`.
Besides the files every study writes (:mod:`orbiflex.studies.common`), each closed-loop case writes
``runs/<case>.csv`` with its time, states, control torques and recorded outputs.

INSAT II (``configs/insat2.yaml``) from psi_0 = phi_0 = lambda_0 = 1 deg (and, rigid, from unit
rates psi'_0 = phi'_0 = lambda'_0 = 1) under the three critically damped gain sets of §5.2:
rigid appendages (:func:`rigid_appendages`), flexible, flexible at 10 % rigidity, and at 10 %
rigidity with thermally deformed appendages (``configs/insat2_thermal.yaml``); the uncontrolled
responses of Figs. 5-2, 5-6, 5-9, 5-12 and 5-13 over half an orbit.
"""

from __future__ import annotations

import math
import sys
from contextlib import closing
from dataclasses import dataclass

import numpy as np

from ..fmu.build import REPO
from ..config import FLEXIBLE_KINDS, Spacecraft
from ..control.designs import ATTITUDE_INPUTS, flt_controller, gains_from_orbit_units, qolc_controller
from ..simulation.plots import ATTITUDE_NAMES
from ..simulation.simulate import result_to_csv, simulate
from .common import (_CENTIMETRES_PER_METRE, Comparison, Curve, Panel, StudyError, _closed_loop, _figure,
                     _libration_panel, _max_abs, _orbital_rate, _orbits, _series, _signed_peak,
                     _value_at_orbit, load_spacecraft, thesis_study, with_stiffness_factor)

__all__ = [
    "GAIN_SETS",
    "INSAT2_CONFIG",
    "INSAT2_THERMAL_CONFIG",
    "INSAT_CASES",
    "TABLE_5_2",
    "InsatCase",
    "insat2_flt",
    "rigid_appendages",
]

INSAT2_CONFIG = REPO / "configs" / "insat2.yaml"
INSAT2_THERMAL_CONFIG = REPO / "configs" / "insat2_thermal.yaml"
ARRAY, BOOM = "solar_array", "solar_boom"
#: Tip deflections epsilon_1^x (array), delta_2^y and delta_2^z (boom) of §5.4 (configs/insat2.yaml).
INSAT_TIPS = (f"{ARRAY}.tip", f"{BOOM}.tip_y", f"{BOOM}.tip_z")
INSAT_TIP_LABELS = ("epsilon_1^x (array)", "delta_2^y (boom)", "delta_2^z (boom)")
#: Their elastic parts alone (Eqs. 4.1, 4.2a): the tips above are elastic plus thermal.
INSAT_ELASTIC_TIPS = (f"{ARRAY}.tip_elastic", f"{BOOM}.tip_elastic_y", f"{BOOM}.tip_elastic_z")
#: The three critically damped gain sets of §5.2, (K_p, K_v) in orbit-rate units (Eq. 5.5: K_v^2 = 4 K_p).
GAIN_SETS = ((36e4, 1.2e3), (64e4, 1.6e3), (100e4, 2.0e3))
#: §5.2 quotes the controlled errors "at the end of 0.001 orbit".
ERROR_ORBIT = 0.001
#: Run length of the controlled INSAT II cases [orbit]: ~15 time constants at the lowest gain, by when
#: every torque has decayed to < 1e-5 of its peak (the thesis plots 0.001 orbit and beyond).
INSAT_CONTROL_ORBITS = 0.002
#: Run length of the uncontrolled INSAT II cases [orbit]: "At the end of 1/2 orbit" (Fig. 5-2a).
INSAT_OPEN_LOOP_ORBITS = 0.5
#: Output interval of the uncontrolled INSAT II runs [s]: 14 samples per period of the stiffest member.
INSAT_OUTPUT_INTERVAL = 0.25
#: CVode tolerance of the uncontrolled INSAT II runs: a 1 deg libration deflects the appendages by ~1e-10 m,
#: which the default 1e-8 (absolute 1e-8 m on the modal coordinates) buries in integration noise (~1e-7 m).
INSAT_OPEN_LOOP_RTOL = 1e-11
#: Stiffness factor of Figs. 5-9 to 5-15: "reduced to 10 % of the design value" (§5.4).
REDUCED_RIGIDITY = 0.1
#: Tumbling: Fig. 5-12's satellite "starts to tumble (the pitch angle reaches -90 deg)".
TUMBLING_DEG = 90.0
_ANGLE_RATES = tuple(f"{angle}_rate" for angle in ATTITUDE_NAMES)
#: The case also run with the quasi-open loop scheme (§5.3.1), which the thesis describes but does not run.
QUASI_OPEN_LOOP_CASE = "flexible"

#: Table 5-2, maximum (Q_psi, Q_phi, Q_lambda) [N m] for the three gain sets of :data:`GAIN_SETS`,
#: signed (+ counterclockwise); the 10 %-rigidity cases' Q_lambda is "+-" (equal magnitudes both ways).
#: The first 10 %-rigidity gain is printed 3.6 x 10^4, a misprint for 36 x 10^4 (DESIGN.md §4).
TABLE_5_2 = {
    "rigid": ((-0.023, -0.088, -0.089), (-0.040, -0.154, -0.155), (-0.061, -0.235, -0.236)),
    "rigid_rates": ((-0.005, -0.017, -0.018), (-0.006, -0.022, -0.023), (-0.007, -0.027, -0.028)),
    "flexible": ((-0.025, -0.061, +0.124), (-0.044, -0.102, +0.215), (-0.067, -0.151, +0.329)),
    "reduced_rigidity": ((-0.024, -0.075, 0.080), (-0.042, -0.130, 0.138), (-0.064, -0.198, 0.207)),
    "thermal": ((-0.025, -0.077, 0.117), (-0.044, -0.133, 0.173), (-0.067, -0.202, 0.237)),
}


@dataclass(frozen=True)
class InsatCase:
    """One INSAT II configuration of §5.2/§5.4 with its thesis data.

    Attributes
    ----------
    slug : str
        Case name (files, :data:`TABLE_5_2` key).
    label : str
        What the case is, as Table 5-2 heads it.
    figures : str
        The thesis's figures of the controlled case.
    unit_rates : bool
        Start from psi'_0 = phi'_0 = lambda'_0 = 1 (rates n, zero angles) instead of 1 deg angles.
    yaw_both_ways : bool
        Table 5-2's Q_lambda is "+-": compare max |Q_lambda|.
    tips_thesis : tuple
        Peak (epsilon_1^x, delta_2^y, delta_2^z) [cm] for K_p = 100 x 10^4, or ``()``.
    """

    slug: str
    label: str
    figures: str
    unit_rates: bool = False
    yaw_both_ways: bool = False
    tips_thesis: tuple = ()

    @property
    def rigid(self):
        return self.slug.startswith("rigid")


INSAT_CASES = (
    InsatCase("rigid", "rigid array & boom, 1 deg", "Figs. 5-3a, 5-4a"),
    InsatCase("rigid_rates", "rigid array & boom, unit rates", "Figs. 5-3b, 5-4b", unit_rates=True),
    InsatCase("flexible", "flexible array & boom, 1 deg", "Figs. 5-7, 5-8", tips_thesis=(0.054, 0.073, 0.071)),
    InsatCase("reduced_rigidity", "10 % rigidity, 1 deg", "Figs. 5-10, 5-11", yaw_both_ways=True,
              tips_thesis=(3.1, 4.5, 4.3)),
    InsatCase("thermal", "10 % rigidity, thermal, 1 deg", "Figs. 5-14, 5-15", yaw_both_ways=True),
)
#: §5.2: the errors at 0.001 orbit from 1 deg [deg]; from unit rates the peak and the value at 0.001 orbit.
ERRORS_AT_ERROR_ORBIT = {"rigid": (0.11, 0.04, 0.01), "rigid_rates": (0.009, 0.002, 0.001)}
RATE_CASE_PEAKS_DEG = (0.04, 0.03, 0.02)


def rigid_appendages(craft):
    """``craft`` with every beam and plate appendage made rigid (Table 5-2's "rigid array & boom").

    Each becomes a rigid body of the same mass, parent, attachment and orientation, with the
    uniform member's inertia about its own centre of mass at mid-length: for a plate of length l
    and width w, ``m diag(w^2, l^2, l^2 + w^2) / 12``; for a beam (no rotary inertia, as the
    Euler-Bernoulli model), ``m diag(0, l^2, l^2) / 12``. This is the undeformed limit of the
    flexible model, so the rigid and flexible cases differ by the flexibility alone.

    Raises
    ------
    StudyError
        A flexible body is the central body, or is deployed or slewed (nothing rigid stands for it).
    """
    bodies = []
    for index, body in enumerate(craft.bodies):
        if body.kind not in FLEXIBLE_KINDS:
            bodies.append(body.model_dump(exclude_unset=True))
            continue
        if index == 0 or body.deploy is not None or body.slew is not None:
            raise StudyError(f"{body.name}: only fixed flexible appendages can be made rigid")
        width = body.width if body.kind == "plate" else 0.0
        inertia = np.diag([width**2, body.length**2, body.length**2 + width**2]) * body.mass / 12.0
        bodies.append({"name": body.name, "kind": "rigid", "parent": body.parent, "mass": body.mass,
                       "inertia": inertia.tolist(), "cm": [body.length / 2.0, 0.0, 0.0], "attach": body.attach,
                       "orientation": body.orientation})
    data = craft.model_dump(exclude_unset=True, exclude={"thermal", "thermal_strain"})
    return Spacecraft.from_data({**data, "bodies": bodies}, source=f"{craft.name}, appendages rigid")


def _insat_variant(case, *, base, thermal_base):
    """The spacecraft of an INSAT II case."""
    if case.rigid:
        data = rigid_appendages(base)
    elif case.slug == "flexible":
        data = base
    elif case.slug == "reduced_rigidity":
        data = with_stiffness_factor(base, bodies=(ARRAY, BOOM), factor=REDUCED_RIGIDITY)
    else:
        data = thermal_base
    if case.unit_rates:
        data = _with_attitude(data, angles_deg=0.0, rates_deg_s=math.degrees(_orbital_rate(data)))
    return data


def _with_attitude(craft, *, angles_deg, rates_deg_s=0.0):
    """``craft`` starting from the same pitch, roll and yaw [deg] and rates [deg/s]."""
    return craft.with_changes(initial={**{angle: float(angles_deg) for angle in ATTITUDE_NAMES},
                                       **{rate: float(rates_deg_s) for rate in _ANGLE_RATES}})


# --------------------------------------------------------------------------
# insat2-flt: thesis §5.2-5.4, Figs. 5-2 to 5-15, Table 5-2


def _critically_damped(time, *, w, e0, e0_rate):
    """Eq. 5.4 with K_v = 2 w, K_p = w^2 (Eq. 5.5): e(t) = (e0 + (e0_rate + w e0) t) exp(-w t)."""
    return (e0 + (e0_rate + w * e0) * time) * np.exp(-w * time)


@thesis_study("insat2-flt", "INSAT II under feedback linearization (QCLC): rigid, flexible, 10 % rigidity and thermally "
                      "deformed appendages, three gain sets (thesis §5.2-5.4, Figs. 5-2 to 5-15, Table 5-2)")
def insat2_flt(*, workspace, orbits):
    """Table 5-2 and Figs. 5-2 to 5-15: INSAT II controlled by the FLT from 1 deg (and unit-rate) errors."""
    control_orbits = INSAT_CONTROL_ORBITS if orbits is None else orbits
    open_loop_orbits = INSAT_OPEN_LOOP_ORBITS if orbits is None else orbits
    base = load_spacecraft(INSAT2_CONFIG)
    thermal_base = load_spacecraft(INSAT2_THERMAL_CONFIG)
    n = _orbital_rate(base)
    period = base.orbit.period
    e0 = math.radians(base.initial.pitch)
    if any(getattr(base.initial, angle) != base.initial.pitch for angle in ATTITUDE_NAMES):
        raise StudyError(f"{INSAT2_CONFIG.name}: the study needs the same initial angle in pitch, roll and yaw")
    comparisons = _insat_open_loop(workspace, base=base, thermal_base=thermal_base, orbits=open_loop_orbits)
    quasi_open = {}
    for case in INSAT_CASES:
        data = _insat_variant(case, base=base, thermal_base=thermal_base)
        record = () if case.rigid else INSAT_TIPS
        runs = {}
        for (kp_bar, kv_bar), torques in zip(GAIN_SETS, TABLE_5_2[case.slug]):
            kp, kv = gains_from_orbit_units(kp_bar, kv_bar, n)
            slug = f"{case.slug}_kp{kp_bar:.0f}"
            fmu = workspace.build(data, case=slug, comment=f"insat2-flt: {case.label}, K_p = {kp_bar:g}, "
                                                           f"K_v = {kv_bar:g} (orbit-rate units)")
            run = _closed_loop(workspace, fmu, case=slug, period=period, controller=flt_controller(kp=kp, kv=kv),
                               orbits=control_orbits, record=record)
            runs[kp_bar] = run
            label = f"{case.label}, K_p = {kp_bar:.3g}"
            comparisons += _insat_rows(case, label=label, run=run, torques=torques, w=math.sqrt(kp), n=n, e0=e0,
                                       gain_index=GAIN_SETS.index((kp_bar, kv_bar)))
            if case.slug == QUASI_OPEN_LOOP_CASE:
                with closing(qolc_controller(fmu, kp=kp, kv=kv, t_end=control_orbits * period)) as controller:
                    quasi_open[kp_bar] = _closed_loop(workspace, fmu, case=f"{slug}_qolc", period=period,
                                                      controller=controller, orbits=control_orbits, record=record)
                comparisons += _qolc_rows(f"QOLC, {label}", run=quasi_open[kp_bar], closed=run, w=math.sqrt(kp),
                                          e0=e0)
        _insat_figure(workspace, case=case, runs=runs, n=n, e0=e0)
    _qolc_figure(workspace, runs=quasi_open, w_per_gain={kp_bar: math.sqrt(kp_bar) * n for kp_bar in quasi_open},
                 e0=e0)
    notes = [
        "Control: Q_r = M~ v + F~, v = -K_p q_r - K_v q_r_dot (Eqs. 5.2, 5.8, q_d = 0), M~ and F~ from the plant's "
        "actual "
        "state (quasi-closed loop, §5.3.2), evaluated continuously; gains K_p n^2 [s^-2], K_v n [s^-1] from §5.2's "
        "orbit-rate units (n = 2 pi / 86164.1 s).",
        f"Controlled runs {control_orbits:g} orbit, uncontrolled {open_loop_orbits:g} orbit; peak Q is the signed "
        "value "
        "of largest magnitude over the run (Table 5-2 signs: + counterclockwise); for the '+-' rows max |Q_lambda|.",
        "Rigid: the array and boom are rigid bodies with the uniform members' inertia (rigid_appendages), composite "
        "about the system c.m. ~ diag(768, 4454, 4354) kg m^2. Table 5-2's rigid torques (Q = M v at t = 0) imply "
        "~ (660, 2550, 2490): the thesis used Table 5-1's tabulated appendage inertias, which no uniform 60 kg, 9 m "
        "plate or 5 kg, 15 m beam has (configs/insat2.yaml). Pitch compares within ~15 %; roll and yaw are ~1.7x the "
        "thesis's by that inertia alone, and the flexible cases' roll and yaw torques inherit it.",
        "The librational response must be the critically damped closed form e0 (1 + w t) exp(-w t) (unit rates: "
        "e0' t exp(-w t)) in every axis and case, rigid or flexible (Eq. 5.9a): the 'max |q - closed form| / e0' "
        "rows are orbiflex's verification, no thesis value.",
        "Flexible: at t = 0 (no deformation, no rates) Q = M~ v + F~ with v = -K_p e0 in every axis and F~ ~ 1e-6 "
        "N m, so "
        "Q(0) has the sign of M~'s row sums; orbiflex's M~ is positive definite and diagonally dominant, and its "
        "Q_lambda(0) keeps the rigid sign, while Table 5-2 / §5.4 report a reversed +0.124 ... +0.329. Flexibility "
        "lowers orbiflex's yaw entry of M~ (array and boom bend along the local horizontal) more than its roll entry, "
        "the reverse of the thesis's Q_phi drop (0.235 -> 0.151); later the torques oscillate to hold the appendage "
        "vibration out of the libration (Eq. 5.9a), and the peak |Q_lambda| comes then, not at t = 0.",
        "Tips under control: the control excites the appendages quasi-statically (the closed loop, w = sqrt(K_p) n = "
        "0.073 rad/s at K_p = 100 x 10^4, is far below the modes, 1.8 and 0.58 rad/s at 100 and 10 % rigidity), so a "
        "tenth of the stiffness gives about ten times the deflection; §5.4's 10 %-rigidity tips are ~60 times its "
        "design-stiffness ones, which the stiffness alone does not explain.",
        "Quasi-open loop (QOLC, §5.3.1, which the thesis does not run; 'QOLC' rows, no thesis values): M~ and F~ "
        "from a "
        "second instance of the FMU whose librational coordinates are the desired ones (here 0) and whose flexible "
        "coordinates are integrated beforehand from Eq. 5.9b (qolc_controller). That model stays undeformed, so the "
        "control does not cancel the plant's appendages' elastic reaction (F~ of the actual state): the libration "
        "departs from the closed form (the 'max |angle - closed form|' rows; most in yaw, the axis both appendages "
        "bend in) smoothly, the slow loop filtering the vibration, and still decays, with less torque where QCLC "
        "chases the vibration.",
        "The errors §5.2 quotes at 0.001 orbit have one significant digit (0.01 for the closed form's 0.0136 deg).",
        "Uncontrolled (Figs. 5-2, 5-6, 5-9, 5-12, 5-13; CVode, rtol 1e-11): the rigid roll-yaw motion is unstable, so "
        "its angles at 1/2 orbit follow the roll and yaw inertias, ~1.7x the thesis's. The appendages' libration-"
        "driven deflections (1e-9 m) are the thesis's 'order of 1e-6 cm' within an order, and ten times larger at 10 % "
        "rigidity (the quasi-static scaling). Thermally deformed (Fig. 5-12) the satellite tumbles before 0.5 orbit "
        "as the thesis's does, but its array's total tip (elastic plus thermal, the tip outputs) peaks at 0.015 cm, "
        "not 1.7 cm, and its boom's at 0.97 cm (its thermal shape, 1 cm), not 3.6 cm; the elastic parts alone "
        "(tip_elastic, Eqs. 4.1, 4.2a; the thesis strain model loads them toward cancelling the thermal shape) peak "
        "at 0.12 cm and 1.74 cm: not explained.",
        "Issue 14 (the appendages now bow away from the sun, along u_hat, Eqs. 2.17-2.18; they bowed toward it): at "
        "rest (Fig. 5-12) the response is the mirror image, pitch and every |tip| the same to 1e-10 and roll, yaw "
        "at 1/2 orbit of opposite sign (-0.0984 -> +0.0984, +0.344 -> -0.344 deg); from 1 deg (Fig. 5-13) the "
        "angles at 1/2 orbit moved by 0.7 % (pitch), 0.5 % (roll), 5 % (yaw, -32.4 -> -34.0 deg), the first orbit "
        "beyond 90 deg 0.22798 -> 0.22793. Controlled, the thermal case's peak torques grew (K_p = 100 x 10^4: Q_psi "
        "-0.0715 -> -0.0747, Q_phi -0.322 -> -0.451, |Q_lambda| 0.391 -> 0.403 N m; 36 x 10^4: -0.0247 -> -0.0279, "
        "-0.192 -> -0.215, 0.162 -> 0.176; 64 x 10^4: -0.0452 -> -0.0484, -0.254 -> -0.318, 0.270 -> 0.282), "
        "further from Table 5-2's roll and yaw; the boom's total delta_2^y peak is now its thermal shape at t = 0 "
        "(0.975 cm; it was 1.15-1.46 cm), the array's rose 6-16 %.",
        "10 % rigidity: frequencies x sqrt(0.1) (with_stiffness_factor); thermal: configs/insat2_thermal.yaml "
        "(L*_1 = 0.22 %, L*_2 = 0.13 %, thermal strain model 'thesis' (Eq. 2.40), modal coordinates starting at 0). "
        "Table 5-2's first 10 %-rigidity gain reads 3.6 x 10^4, a misprint for 36 x 10^4.",
    ]
    if orbits is not None:
        notes.append(f"Every case run for {orbits:g} orbit instead of {INSAT_CONTROL_ORBITS:g} (controlled) and "
                     f"{INSAT_OPEN_LOOP_ORBITS:g} (uncontrolled): rows at 1/2 orbit have no thesis value.")
    return comparisons, notes


def _insat_rows(case, *, label, run, torques, w, n, e0, gain_index):
    """Table 5-2's torques, the closed-form check, §5.2's errors and §5.4's tip peaks of one controlled run."""
    rows = []
    time = _series(run, "time")
    e0_angle, e0_rate = (0.0, n) if case.unit_rates else (e0, 0.0)
    closed_form = _critically_damped(time, w=w, e0=e0_angle, e0_rate=e0_rate)
    scale = e0_rate / w if case.unit_rates else e0
    deviation = max(np.max(np.abs(_series(run, angle) - closed_form)) for angle in ATTITUDE_NAMES) / scale
    rows.append(Comparison(label, "max |q - closed form| / e0, pitch roll yaw [-]", float(deviation), None,
                           "Eq. 5.4 / 5.9a (critically damped, Eq. 5.5)"))
    source = f"Table 5-2 ({case.label})"
    for index, (name, symbol, thesis) in enumerate(zip(ATTITUDE_INPUTS, ("Q_psi", "Q_phi", "Q_lambda"), torques)):
        if case.yaw_both_ways and index == 2:
            rows.append(Comparison(label, f"max |{symbol}| [N m]", _max_abs(run, name), thesis, f"{source}: '+-'"))
        else:
            rows.append(Comparison(label, f"peak {symbol} [N m]", _signed_peak(run, name), thesis, source))
    if case.slug == "flexible" and gain_index == len(GAIN_SETS) - 1:
        # §5.4 calls the flexible K_p = 100 x 10^4 maxima "initial" torques (-0.067, -0.151 N m; 0.329 N m,
        # which its text gives for K_p = 36 x 10^4 and Table 5-2 for 100 x 10^4): Q(0) = M~ v(0) + F~
        for name, symbol, thesis in zip(ATTITUDE_INPUTS, ("Q_psi", "Q_phi", "Q_lambda"), torques):
            rows.append(Comparison(label, f"{symbol} at t = 0 [N m]", float(_series(run, name)[0]), thesis,
                                   "§5.4: 'an initial torque of'"))
    if case.slug in ERRORS_AT_ERROR_ORBIT:
        at = math.degrees(_value_at_orbit(run, "pitch", orbit=ERROR_ORBIT))
        rows.append(Comparison(label, f"error at {ERROR_ORBIT:g} orbit [deg]", at,
                               ERRORS_AT_ERROR_ORBIT[case.slug][gain_index], "§5.2 (Fig. 5-3)"))
    if case.unit_rates:
        rows.append(Comparison(label, "peak error [deg]", math.degrees(_max_abs(run, "pitch")),
                               RATE_CASE_PEAKS_DEG[gain_index], "§5.2 (Fig. 5-3b)"))
    if not case.rigid:
        for tip, tip_label, thesis in zip(INSAT_TIPS, INSAT_TIP_LABELS, case.tips_thesis or (None,) * 3):
            quoted = gain_index == len(GAIN_SETS) - 1 and thesis is not None
            rows.append(Comparison(label, f"max |{tip_label}| [cm]", _CENTIMETRES_PER_METRE * _max_abs(run, tip),
                                   thesis if quoted else None, f"§5.4 ({case.figures})" if quoted else ""))
    return rows


def _qolc_rows(label, *, run, closed, w, e0):
    """The quasi-open loop run against the closed form and the quasi-closed loop run of the same gains."""
    time = _series(run, "time")
    closed_form = _critically_damped(time, w=w, e0=e0, e0_rate=0.0)
    rows = [Comparison(label, f"max |{angle} - closed form| / e0 [-]",
                       float(np.max(np.abs(_series(run, angle) - closed_form))) / e0, None,
                       "§5.3.1: exact only while the model's flexible state is the plant's")
            for angle in ATTITUDE_NAMES]
    rows += [Comparison(label, f"max |{symbol}|, QOLC / QCLC [-]", _max_abs(run, name) / _max_abs(closed, name))
             for name, symbol in zip(ATTITUDE_INPUTS, ("Q_psi", "Q_phi", "Q_lambda"))]
    rows += [Comparison(label, f"max |{tip_label}|, QOLC / QCLC [-]", _max_abs(run, tip) / _max_abs(closed, tip))
             for tip, tip_label in zip(INSAT_TIPS, INSAT_TIP_LABELS)]
    return rows


def _qolc_figure(workspace, *, runs, w_per_gain, e0):
    """Quasi-open loop (§5.3.1): each angle's departure from the closed form, and the torques, for every gain."""
    if not runs:
        return
    styles = ("-", "--", ":")
    panels = [Panel(f"{angle} - closed form", "[deg]", tuple(
        Curve(f"K_p = {kp_bar:.3g}", _orbits(run), np.degrees(_series(run, angle) - _critically_damped(
            _series(run, "time"), w=w_per_gain[kp_bar], e0=e0, e0_rate=0.0)), style)
        for (kp_bar, run), style in zip(runs.items(), styles))) for angle in ATTITUDE_NAMES]
    panels += [Panel(symbol, "[N m]", tuple(Curve(f"K_p = {kp_bar:.3g}", _orbits(run), _series(run, name), style)
                                            for (kp_bar, run), style in zip(runs.items(), styles)))
               for name, symbol in zip(ATTITUDE_INPUTS, ("Q_psi", "Q_phi", "Q_lambda"))]
    workspace.save_figure(_figure(title="INSAT II, FLT with the quasi-open loop scheme (§5.3.1, Fig. 5-5a): "
                                        "flexible array & boom, 1 deg", panels=panels, columns=2),
                          stem=f"{QUASI_OPEN_LOOP_CASE}_qolc")


def _insat_open_loop(workspace, *, base, thermal_base, orbits):
    """Figs. 5-2, 5-6, 5-9, 5-12, 5-13: the uncontrolled responses, with the numbers §5.2/§5.4 quote."""
    at_thesis_length = orbits == INSAT_OPEN_LOOP_ORBITS
    rigid = rigid_appendages(base)
    thermal_at_rest = _with_attitude(thermal_base, angles_deg=0.0)
    cases = {
        "open_loop_rigid": (rigid, "rigid, 1 deg (Fig. 5-2a)"),
        "open_loop_rigid_rates": (_with_attitude(rigid, angles_deg=0.0, rates_deg_s=math.degrees(_orbital_rate(base))),
                                  "rigid, unit rates (Fig. 5-2b)"),
        "open_loop_flexible": (base, "flexible, 1 deg (Fig. 5-6)"),
        "open_loop_reduced_rigidity": (with_stiffness_factor(base, bodies=(ARRAY, BOOM), factor=REDUCED_RIGIDITY),
                                       "10 % rigidity, 1 deg (Fig. 5-9)"),
        "open_loop_thermal_at_rest": (thermal_at_rest, "10 % rigidity, thermal, at rest (Fig. 5-12)"),
        "open_loop_thermal": (thermal_base, "10 % rigidity, thermal, 1 deg (Fig. 5-13)"),
    }
    rows = []
    results = {}
    for slug, (data, label) in cases.items():
        flexible = any(body.kind in FLEXIBLE_KINDS for body in data.bodies)
        tips = INSAT_TIPS if flexible else ()
        elastic_tips = INSAT_ELASTIC_TIPS if data.thermal else ()
        fmu = workspace.build(data, case=slug, comment=f"insat2-flt: uncontrolled, {label}")
        print(f"{workspace.name}: {slug}: {orbits:g} orbit(s)", file=sys.stderr, flush=True)
        result = simulate(fmu, orbits=orbits, outputs=["orbit_count", *ATTITUDE_NAMES, *tips, *elastic_tips],
                          output_interval=INSAT_OUTPUT_INTERVAL, rtol=INSAT_OPEN_LOOP_RTOL, progress=True)
        result_to_csv(result, workspace.directory / "runs" / f"{slug}.csv")
        results[slug] = result
        end = _orbits(result)[-1]
        thesis_end = {"open_loop_rigid": (5.4, -1.9, 26.1)}.get(slug) if at_thesis_length else None
        for index, angle in enumerate(ATTITUDE_NAMES):
            rows.append(Comparison(label, f"{angle} at {end:.3g} orbit [deg]", math.degrees(_series(result, angle)[-1]),
                                   thesis_end[index] if thesis_end else None,
                                   "§5.2: 'At the end of 1/2 orbit'" if thesis_end else ""))
        tumbling = [np.flatnonzero(np.abs(np.degrees(_series(result, angle))) >= TUMBLING_DEG)
                    for angle in ATTITUDE_NAMES]
        first = min((float(_orbits(result)[hits[0]]) for hits in tumbling if hits.size), default=None)
        if first is not None:
            quoted = {"open_loop_rigid_rates": "§5.2: 'exceeding 90 deg in less than 1/2 orbit' (a bound)",
                      "open_loop_thermal_at_rest": "§5.4: tumbles 'in less than 0.5 orbit' (a bound)"}.get(slug)
            rows.append(Comparison(label, f"first orbit with an angle beyond {TUMBLING_DEG:g} deg", first,
                                   0.5 if quoted else None, quoted or ""))
        if tips:
            # §5.4 quotes one peak for the array and one for the boom: the boom's is the larger of its two directions
            thesis, source = {"open_loop_flexible": ((1e-6, 1e-6), "§5.4 (Fig. 5-6): 'of the order of 1e-6 cm'"),
                              "open_loop_reduced_rigidity": ((2e-6, 1e-5), "§5.4 (on Fig. 5-12): 'Without thermal "
                                                             "deformation ... 0.2e-5 and 0.1e-4 cm'"),
                              "open_loop_thermal_at_rest": ((1.7, 3.6), "§5.4 (Fig. 5-12): 1.7 and 3.6 cm")
                              }.get(slug, ((None, None), ""))
            rows.append(Comparison(label, f"max |{INSAT_TIP_LABELS[0]}| [cm]",
                                   _CENTIMETRES_PER_METRE * _max_abs(result, INSAT_TIPS[0]), thesis[0], source))
            rows.append(Comparison(label, "max |delta_2| (boom), larger of y, z [cm]",
                                   _CENTIMETRES_PER_METRE * max(_max_abs(result, tip) for tip in INSAT_TIPS[1:]),
                                   thesis[1], source))
        if elastic_tips:
            rows.append(Comparison(label, f"max |{INSAT_TIP_LABELS[0]}|, elastic part (Eq. 4.2a) [cm]",
                                   _CENTIMETRES_PER_METRE * _max_abs(result, elastic_tips[0])))
            rows.append(Comparison(label, "max |delta_2| (boom), elastic part (Eq. 4.1), larger of y, z [cm]",
                                   _CENTIMETRES_PER_METRE * max(_max_abs(result, tip) for tip in elastic_tips[1:])))
        panels = [_libration_panel({label: result}, styles=("-",))]
        if tips:
            panels.append(Panel("tip deflections", "[cm]", tuple(
                Curve(tip_label, _orbits(result), _CENTIMETRES_PER_METRE * _series(result, tip))
                for tip, tip_label in zip(tips, INSAT_TIP_LABELS))))
        workspace.save_figure(_figure(title=f"INSAT II, uncontrolled: {label}", panels=panels), stem=slug)
    return rows


def _insat_figure(workspace, *, case, runs, n, e0):
    """Figs. 5-3/5-4 (rigid) or 5-7/5-8, 5-10/5-11, 5-14/5-15: libration, tips, torques for the three gains."""
    styles = ("-", "--", ":")
    panels = [Panel("pitch (= roll = yaw) and its closed form (black)", "angle [deg]", tuple(
        curve for (kp_bar, run), style in zip(runs.items(), styles) for curve in (
            Curve(f"K_p = {kp_bar:.3g}", _orbits(run), np.degrees(_series(run, "pitch")), style),
            Curve(f"closed form {kp_bar:.3g}", _orbits(run), np.degrees(_critically_damped(
                _series(run, "time"), w=math.sqrt(kp_bar) * n, e0=0.0 if case.unit_rates else e0,
                e0_rate=n if case.unit_rates else 0.0)), "k" + style)))),
    ]
    if not case.rigid:
        panels += [Panel(tip_label, "[cm]", tuple(
            Curve(f"K_p = {kp_bar:.3g}", _orbits(run), _CENTIMETRES_PER_METRE * _series(run, tip), style)
            for (kp_bar, run), style in zip(runs.items(), styles))) for tip, tip_label in zip(INSAT_TIPS,
                                                                                                INSAT_TIP_LABELS)]
    panels += [Panel(symbol, "[N m]", tuple(Curve(f"K_p = {kp_bar:.3g}", _orbits(run), _series(run, name), style)
                                            for (kp_bar, run), style in zip(runs.items(), styles)))
               for name, symbol in zip(ATTITUDE_INPUTS, ("Q_psi", "Q_phi", "Q_lambda"))]
    workspace.save_figure(_figure(title=f"INSAT II, FLT (QCLC): {case.label} ({case.figures})", panels=panels,
                                  columns=2), stem=case.slug)


