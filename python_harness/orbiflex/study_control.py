"""Studies ``insat2-flt`` and ``mss-control``: the thesis's chapter-5 attitude control.

Both close the loop with the feedback linearization of §5.2-5.4 (Eqs. 5.2, 5.8, 5.9;
:func:`orbiflex.control_designs.flt_controller`), the quasi-closed loop scheme of §5.3.2 (M~ and F~
from the plant's actual flexible state), integrated by :func:`orbiflex.closed_loop.simulate_closed_loop`.
Besides the files every study writes (:mod:`orbiflex.studies`), each closed-loop case writes
``runs/<case>.csv`` with its time, states, control torques and recorded outputs.

``insat2-flt`` (§5.2, §5.4, Figs. 5-2 to 5-15, Table 5-2)
    INSAT II (``configs/insat2.yaml``) from psi_0 = phi_0 = lambda_0 = 1 deg (and, rigid, from unit
    rates psi'_0 = phi'_0 = lambda'_0 = 1) under the three critically damped gain sets of §5.2:
    rigid appendages (:func:`rigid_appendages`), flexible, flexible at 10 % rigidity, and at 10 %
    rigidity with thermally deformed appendages (``configs/insat2_thermal.yaml``); the uncontrolled
    responses of Figs. 5-2, 5-6, 5-9, 5-12 and 5-13 over half an orbit.
``mss-control`` (§5.5, Figs. 5-16 to 5-21, Table 5-3)
    The MSS (``configs/mss.yaml``) slewing its lower link 180 deg out of plane in 5 and 10 minutes,
    with and without the 50 m base offset, the controller (K_p = 1, K_v = 2 in orbit-rate units)
    turned on half-way through the slew or at its start; each against the same slew uncontrolled.

The studies register themselves in :data:`orbiflex.studies.STUDIES` when this module is imported
(``orbiflex.studies`` imports it at its end).
"""

from __future__ import annotations

import copy
import csv
import math
import sys
from contextlib import closing
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from .build import REPO
from .closed_loop import simulate_closed_loop
from .control_designs import ATTITUDE_INPUTS, flt_controller, gains_from_orbit_units, qolc_controller
from .plots import ATTITUDE_NAMES
from .simulate import result_to_csv, simulate
from .studies import (_CENTIMETRES_PER_METRE, _LINK_TIPS, _POINTING_NAMES, LOWER_LINK, MEAN_POINTING_FRACTION,
                      MSS_CONFIG, UPPER_LINK, Comparison, Curve, Panel, SlewCase, StudyError, _figure,
                      _libration_panel, _max_abs, _max_norm, _orbits, _series, _study, _value_at_orbit,
                      find_body, load_config_dict, slew_variant, with_stiffness_factor)

__all__ = [
    "GAIN_SETS",
    "INSAT2_CONFIG",
    "INSAT2_THERMAL_CONFIG",
    "INSAT_CASES",
    "MSS_CONTROL_CASES",
    "MSS_GAINS",
    "TABLE_5_2",
    "TABLE_5_3",
    "InsatCase",
    "MssControlCase",
    "insat2_flt",
    "mss_control",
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


def rigid_appendages(data):
    """A copy of configuration data with every beam and plate appendage made rigid (Table 5-2's "rigid array & boom").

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
    variant = copy.deepcopy(data)
    for index, body in enumerate(variant["bodies"]):
        if body["kind"] not in ("beam", "plate"):
            continue
        if index == 0 or "deploy" in body or "slew" in body:
            raise StudyError(f"{body['name']}: only fixed flexible appendages can be made rigid")
        mass, length = float(body["mass"]), float(body["length"])
        width = float(body["width"]) if body["kind"] == "plate" else 0.0
        inertia = np.diag([width**2, length**2, length**2 + width**2]) * mass / 12.0
        variant["bodies"][index] = {
            "name": body["name"], "kind": "rigid", "parent": body["parent"], "mass": mass,
            "inertia": inertia.tolist(), "cm": [length / 2.0, 0.0, 0.0],
            "attach": body.get("attach", [0.0, 0.0, 0.0]), "orientation": body.get("orientation", [0.0, 0.0, 0.0])}
    variant.pop("thermal", None)
    variant.pop("thermal_strain", None)
    return variant


def _insat_variant(case, *, base, thermal_base):
    """The configuration data of an INSAT II case."""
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


def _with_attitude(data, *, angles_deg, rates_deg_s=0.0):
    """A copy of ``data`` starting from the same pitch, roll and yaw [deg] and rates [deg/s]."""
    variant = copy.deepcopy(data)
    variant["initial"] = {**{angle: float(angles_deg) for angle in ATTITUDE_NAMES},
                          **{rate: float(rates_deg_s) for rate in _ANGLE_RATES}}
    return variant


def _orbital_rate(data):
    """Mean motion n = 2 pi / P [rad/s] of configuration data."""
    return 2.0 * math.pi / float(data["orbit"]["period"])


# --------------------------------------------------------------------------
# Closed-loop runs


def _closed_loop(workspace, fmu, *, case, period, controller, orbits, record, max_step=None):
    """Integrate ``fmu`` under ``controller`` for ``orbits`` (of ``period`` [s]) with a progress bar, and write
    ``runs/<case>.csv``.

    Returns
    -------
    dict
        Name -> array: ``time``, ``orbit_count``, the states, the inputs and the ``record``-ed
        outputs (what the figure and table helpers of :mod:`orbiflex.studies` read).
    """
    t_end = orbits * period
    print(f"{workspace.name}: {case}: {orbits:g} orbit(s), closed loop", file=sys.stderr, flush=True)
    with tqdm(total=t_end, unit="s", file=sys.stderr, desc="simulating", leave=False,
              bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} s simulated [{elapsed}<{remaining}]") as bar:
        def tracked(t, x, plant):
            bar.update(max(0.0, min(t, t_end) - bar.n))
            return controller(t, x, plant)

        run = simulate_closed_loop(fmu, tracked, t_end=t_end, rtol=1e-9, record=["orbit_count", *record],
                                   max_step=max_step)
    result = {"time": run["time"], **run["states"], **run["inputs"], **run["outputs"]}
    path = workspace.directory / "runs" / f"{case}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(result)
        writer.writerows(np.column_stack(list(result.values())).tolist())
    return result


def _uncontrolled(t, x, plant):
    """No control torque."""
    return {}


def _signed_peak(result, name):
    """The value of ``name`` of largest magnitude over the run (its sign kept)."""
    values = _series(result, name)
    return float(values[np.argmax(np.abs(values))])


# --------------------------------------------------------------------------
# insat2-flt: thesis §5.2-5.4, Figs. 5-2 to 5-15, Table 5-2


def _critically_damped(time, *, w, e0, e0_rate):
    """Eq. 5.4 with K_v = 2 w, K_p = w^2 (Eq. 5.5): e(t) = (e0 + (e0_rate + w e0) t) exp(-w t)."""
    return (e0 + (e0_rate + w * e0) * time) * np.exp(-w * time)


@_study("insat2-flt", "INSAT II under feedback linearization (QCLC): rigid, flexible, 10 % rigidity and thermally "
                      "deformed appendages, three gain sets (thesis §5.2-5.4, Figs. 5-2 to 5-15, Table 5-2)")
def insat2_flt(*, workspace, orbits):
    """Table 5-2 and Figs. 5-2 to 5-15: INSAT II controlled by the FLT from 1 deg (and unit-rate) errors."""
    control_orbits = INSAT_CONTROL_ORBITS if orbits is None else orbits
    open_loop_orbits = INSAT_OPEN_LOOP_ORBITS if orbits is None else orbits
    base = load_config_dict(INSAT2_CONFIG)
    thermal_base = load_config_dict(INSAT2_THERMAL_CONFIG)
    n = _orbital_rate(base)
    period = float(base["orbit"]["period"])
    e0 = math.radians(float(base["initial"]["pitch"]))
    if any(float(base["initial"][angle]) != base["initial"]["pitch"] for angle in ATTITUDE_NAMES):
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
        flexible = any(body["kind"] in ("beam", "plate") for body in data["bodies"])
        tips = INSAT_TIPS if flexible else ()
        elastic_tips = INSAT_ELASTIC_TIPS if data.get("thermal") else ()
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
    start = float(slew["start"])
    return start + (0.5 * float(slew["duration"]) if case.switch_on == "half-way" else 0.0)


@_study("mss-control", "MSS out-of-plane slews under feedback linearization, controller on half-way or at the start, "
                       "with and without the 50 m offset (thesis §5.5, Figs. 5-16 to 5-21, Table 5-3)")
def mss_control(*, workspace, orbits):
    """Table 5-3: peak torques, link deflections and pointing error of the controlled MSS slews."""
    run_orbits = MSS_ORBITS if orbits is None else orbits
    base = load_config_dict(MSS_CONFIG)
    period = float(base["orbit"]["period"])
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
        switch_on = _switch_on_time(case, find_body(data, LOWER_LINK)["slew"])
        run = _closed_loop(workspace, fmu, case=case.slug, period=period,
                           controller=flt_controller(kp=kp, kv=kv, switch_on_time=switch_on), orbits=run_orbits,
                           record=record, max_step=MSS_MAX_STEP)
        comparisons += _mss_rows(case, run=run, uncontrolled=uncontrolled, switch_on=switch_on,
                                 at_thesis_length=run_orbits == MSS_ORBITS)
        slew = find_body(data, LOWER_LINK)["slew"]
        _mss_figure(workspace, case=case, run=run, uncontrolled=uncontrolled,
                    slew_end=float(slew["start"]) + float(slew["duration"]))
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
