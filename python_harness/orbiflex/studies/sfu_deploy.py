"""Study ``sfu-deploy``: the Space Flyer Unit deploying and retrieving its solar array pedals.

Thesis §4.5, Table 4-6 and Figs. 4-31 to 4-35.  The sixteen rows of Table 4-6 (:data:`TABLE_4_6`)
are built from ``configs/sfu.yaml`` (:func:`sfu_variant`), each simulated for half an orbit and
classified stable or unstable (:data:`TUMBLING_ANGLE_DEG`); the thesis's numbers quoted in §4.5's
text (:data:`THESIS_QUOTES`) are compared in a second table.  ``orbiflex study sfu-deploy`` writes,
besides the files every study writes (``orbiflex.studies``)::

    OUT/sfu-deploy/table.md        both tables with their notes (stability first)
    OUT/sfu-deploy/table.csv       the quoted numbers, in the columns every study's table.csv has
    OUT/sfu-deploy/stability.csv   the stability table (:data:`STABILITY_COLUMNS`)

The cases.  Deployment: IP / OOP x both pedals / one pedal, 3 m -> 9.7 m in 10 minutes.
Retrieval: IP / OOP x both / one x 5, 10, 20 minutes, 9.7 m -> 3 m.  All at a constant rate from
t = 0 and from rest in the design attitude.

* IP (in plane): ``configs/sfu.yaml`` as written, the pedals along the local vertical.
* OOP (out of plane): the whole unit rotated by :data:`OOP_ROTATION_DEG` about Z_c, the roll
  axis (:func:`rotated_unit`), so that the pedals lie along the orbit normal: a design
  configuration starting at zero attitude, not an initial roll (which would be a disturbance, and
  roll = 90 deg is the singular point of the pitch-roll-yaw sequence).
* One pedal ("B_1 or B_2"): only B_2 (``sap_2``, pointing toward the Earth in IP) moves, as in
  Figs. 4-32 and 4-35.  The other pedal, B_1, stays at its stowed length of 3 m throughout, in the
  retrievals as well: "when only one of the SAPs is deployed, its retrieval is found to be a
  difficult task" (§4.5) -- the pedal that failed to deploy is the one that is not retrieved.

:data:`orbiflex.studies.STUDIES` lists it (and its variants ``-material``, ``-appendage``) by its ``name``.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..fmu.build import REPO
from ..config import Spacecraft
from ..errors import SimulationError
from ..simulation.plots import ATTITUDE_NAMES
from ..simulation.simulate import markdown_cell
from .common import (Comparison, Curve, Panel, StudyError, StudyReport, StudyWorkspace, _figure,
                      _libration_panel, _orbits, _series, _value_at_orbit, load_spacecraft,
                      with_block)

__all__ = [
    "LENGTH_OUTPUT",
    "OOP_MAIN_BODY",
    "OOP_ROTATION_DEG",
    "PEDALS",
    "RUN_ORBITS",
    "SFU_CONFIG",
    "STABILITY_COLUMNS",
    "STUDY_NAME",
    "TABLE_4_6",
    "THESIS_QUOTES",
    "TUMBLING_ANGLE_DEG",
    "SfuCase",
    "SfuReport",
    "StabilityRow",
    "ThesisQuote",
    "rotated_unit",
    "sfu_deploy",
    "sfu_variant",
    "with_deploy",
]

STUDY_NAME = "sfu-deploy"
SFU_CONFIG = REPO / "configs" / "sfu.yaml"
#: The solar array pedals B_1 (away from the Earth in IP) and B_2 (toward the Earth), configs/sfu.yaml.
PEDALS = ("sap_1", "sap_2")
#: The pedal that moves in the one-pedal cases ("only B_2 is assumed to deploy successfully", Fig. 4-32).
SINGLE_PEDAL = "sap_2"
#: Run length of every case [orbit]: Figs. 4-31 to 4-35 span half an orbit ("even after 0.5 orbit", §4.5).
RUN_ORBITS = 0.5
#: Stability criterion: a case is unstable when |pitch|, |roll| or |yaw| exceeds this within the run
#: (the unit tumbles), or when the integrator fails (the motion diverges).
TUMBLING_ANGLE_DEG = 90.0
#: Rotation of the whole unit about Z_c that turns the IP configuration into the OOP one [deg]: it takes
#: +Y_c (B_1, away from the Earth) to +X_c (the orbit normal), "a 90 deg roll so that the longitudinal axes
#: of the SAPs are aligned with the orbit normal" (§4.5, strategy ii).
OOP_ROTATION_DEG = -90.0
#: Output of a pedal's current length [m] (`<pedal>.length` is the parameter, the fully deployed length).
LENGTH_OUTPUT = "deployed_length"
#: Output interval [s]: >= 10 samples per period of the stiffest pedal (1.934 Hz at 3 m).
OUTPUT_INTERVAL = 0.05
#: A failed run is repeated up to this fraction of the time it failed at, to record the motion up to there.
_RERUN_FRACTION = 0.95
_MAX_RERUNS = 3
_FAILURE_TIME = re.compile(r"failed at t = ([-+0-9.eE]+) s")
_CENTIMETRES_PER_METRE = 100.0
_SECONDS_PER_MINUTE = 60.0

DIRECTIONS = ("IP", "OOP")
MANEUVERS = ("deployment", "retrieval")
PEDAL_SETS = {"both": "B_1 & B_2", "one": "B_2 (B_1 stays at 3 m)"}


# --------------------------------------------------------------------------
# The cases: Table 4-6


@dataclass(frozen=True)
class SfuCase:
    """One row of Table 4-6.

    Attributes
    ----------
    maneuver : str
        ``"deployment"`` (3 m -> 9.7 m) or ``"retrieval"`` (9.7 m -> 3 m).
    direction : str
        ``"IP"`` (pedals along the local vertical) or ``"OOP"`` (along the orbit normal).
    pedals : str
        ``"both"`` or ``"one"`` (:data:`SINGLE_PEDAL` only).
    minutes : float
        Deployment or retrieval period.
    thesis_stable : bool
        Table 4-6's "Stability".
    figure : str
        The thesis's figure of the case (``""`` where it shows none).
    """

    maneuver: str
    direction: str
    pedals: str
    minutes: float
    thesis_stable: bool
    figure: str = ""

    def __post_init__(self):
        for name, value, choices in (("maneuver", self.maneuver, MANEUVERS), ("direction", self.direction, DIRECTIONS),
                                     ("pedals", self.pedals, tuple(PEDAL_SETS))):
            if value not in choices:
                raise StudyError(f"SfuCase.{name} must be one of {', '.join(choices)} (got {value!r})")

    @property
    def slug(self):
        """Case name for files and the model name: ``"retrieval_oop_one_20min"``."""
        return f"{self.maneuver}_{self.direction.lower()}_{self.pedals}_{self.minutes:g}min"

    @property
    def label(self):
        """The case as the tables name it: ``"retrieval OOP B_1 & B_2 5 min"``."""
        pedals = "B_1 & B_2" if self.pedals == "both" else "B_2"
        return f"{self.maneuver} {self.direction} {pedals} {self.minutes:g} min"

    @property
    def duration(self):
        """Deployment or retrieval period [s]."""
        return _SECONDS_PER_MINUTE * self.minutes


def _rows(maneuver, rows):
    """Table 4-6 rows of one maneuver from (direction, pedals, minutes, stable, figure) tuples."""
    return tuple(SfuCase(maneuver, direction, pedals, minutes, stable, figure)
                 for direction, pedals, minutes, stable, figure in rows)


#: Table 4-6, "Summary of SFU stability with respect to deployment/retrieval period and orientation",
#: in the thesis's order, with the figure that shows each case.
TABLE_4_6 = _rows("deployment", (
    ("IP", "both", 10.0, True, "Fig. 4-31a"),
    ("OOP", "both", 10.0, True, "Fig. 4-31b"),
    ("IP", "one", 10.0, True, "Fig. 4-32a"),
    ("OOP", "one", 10.0, True, "Fig. 4-32b"),
)) + _rows("retrieval", (
    ("IP", "both", 5.0, False, "Fig. 4-34a"),
    ("OOP", "both", 5.0, True, "Fig. 4-33a"),
    ("IP", "both", 10.0, False, "Fig. 4-34b"),
    ("OOP", "both", 10.0, True, "Fig. 4-33b"),
    ("IP", "both", 20.0, False, "Fig. 4-34c"),
    ("OOP", "both", 20.0, True, "Fig. 4-33c"),
    ("IP", "one", 5.0, False, ""),
    ("OOP", "one", 5.0, False, "Fig. 4-35a"),
    ("IP", "one", 10.0, False, ""),
    ("OOP", "one", 10.0, False, "Fig. 4-35b"),
    ("IP", "one", 20.0, False, ""),
    ("OOP", "one", 20.0, False, "Fig. 4-35c"),
))


# --------------------------------------------------------------------------
# The thesis's numbers (§4.5 text)


@dataclass(frozen=True)
class ThesisQuote:
    """A number §4.5 quotes for one case.

    Attributes
    ----------
    case : str
        :attr:`SfuCase.slug`.
    metric : str
        A key of :data:`METRICS`.
    value : float
        The thesis's number, in the metric's unit.
    source : str
        Figure and the thesis's words.
    pedal : str, optional
        The pedal of a per-pedal metric (``None``: the larger over the pedals).
    orbit : float, optional
        The time of a metric taken at one instant [orbit].
    """

    case: str
    metric: str
    value: float
    source: str
    pedal: str | None = None
    orbit: float | None = None


def _quotes(case, *entries):
    """ThesisQuotes of one case from (metric, value, source[, {pedal, orbit}]) tuples."""
    return tuple(ThesisQuote(case, *entry[:3], **(entry[3] if len(entry) > 3 else {})) for entry in entries)


THESIS_QUOTES = (
    _quotes("deployment_ip_both_10min",
            ("pitch_min", -63.0, "Fig. 4-31a: 'a large amplitude pitch motion reaching a minimum of -63 deg'"),
            ("tip_pp_after", 0.0025, "Fig. 4-31a: 'the pedals start to vibrate with a peak-to-peak amplitude of "
                                     "about 0.0025 cm'"))
    + _quotes("deployment_oop_both_10min",
              ("pitch_min", -5.8, "Fig. 4-31b: 'a minimum of -5.8 deg'"),
              ("roll_max_abs", 1e-5, "Fig. 4-31b: roll and yaw 'of the order 1e-5 even after 0.5 orbit'"),
              ("yaw_max_abs", 1e-5, "Fig. 4-31b: roll and yaw 'of the order 1e-5 even after 0.5 orbit'"),
              ("tip_pp_after", 0.0025e-2, "Fig. 4-31b: 'amplitudes about two orders smaller' than Fig. 4-31a's "
                                          "0.0025 cm"))
    + _quotes("deployment_ip_one_10min",
              ("pitch_min", -63.0, "Fig. 4-32a: 'essentially the same as if both pedals were deployed' (-63 deg)"))
    + _quotes("deployment_oop_one_10min",
              ("pitch_min", -2.6, "Fig. 4-32b: 'reduced its minimum amplitude to -2.6 deg'"),
              ("roll_extreme", -12.9, "Fig. 4-32b: 'roll and yaw attain values of -12.9 deg and -2.7 deg'"),
              ("yaw_extreme", -2.7, "Fig. 4-32b: 'roll and yaw attain values of -12.9 deg and -2.7 deg'"),
              ("tip_pp_after", 0.0002, "Fig. 4-32b: 'the SAP oscillates with a peak-to-peak amplitude of 0.0002 cm'",
               {"pedal": SINGLE_PEDAL}))
    + _quotes("retrieval_oop_both_5min",
              ("pitch_max", 6.0, "Fig. 4-33a: 'a maximum pitch angle of 6 deg'"),
              ("roll_extreme", -0.0013, "Fig. 4-33a: 'at the end of 0.5 orbit, their amplitudes are -0.0013 deg'"),
              ("yaw_extreme", -0.0005, "Fig. 4-33a: '... and -0.0005 deg'"),
              ("tip_min_during", -0.5e-5, "Fig. 4-33a: 'lower deflection (-0.5e-5 cm) during retrieval'"),
              ("tip_pp_after", 1e-7, "Fig. 4-33a: 'a peak-to-peak amplitude of less than 1e-7 cm afterwards'"))
    + _quotes("retrieval_oop_both_10min",
              ("pitch_max", 6.0, "Fig. 4-33b: 'the libration response remains unchanged' (6 deg)"),
              ("tip_min_during", -0.64e-5, "Fig. 4-33b: 'about the same minimum deflection (-0.64e-5 cm)'"))
    + _quotes("retrieval_oop_both_20min",
              ("pitch_max", 6.0, "Fig. 4-33c: 'the pitch and SAP responses remain the same' (6 deg)"))
    + _quotes("retrieval_ip_both_5min",
              ("stable_orbits", 0.0004, "Fig. 4-34a: 'starts to tumble almost immediately (after 0.0004 orbit)'"),
              ("tip_max_abs", 50.0, "Fig. 4-34a: 'the tip deflections of the SAPs are over 50 cm'"))
    + _quotes("retrieval_ip_both_10min",
              ("stable_orbits", 0.008, "Fig. 4-34b: 'the onset of tumbling motion has been delayed to 0.008 orbit'"),
              ("tip_abs_at", 50.0, "Fig. 4-34b: 'B_1 ... has a tip deflection of over 50 cm at the end of 0.01 "
                                   "orbit'", {"pedal": "sap_1", "orbit": 0.01}),
              ("tip_abs_at", 10.0, "Fig. 4-34b: 'B_2 ... deflects only 10 cm at 0.01 orbit'",
               {"pedal": "sap_2", "orbit": 0.01}))
    + _quotes("retrieval_ip_both_20min",
              ("stable_orbits", 0.13, "Fig. 4-34c: 'the system remains stable until 0.13 orbit'"),
              ("tip_abs_at", 40.0, "Fig. 4-34c: 'at the end of 0.02 orbit, the tip deflections for B_1 and B_2 are "
                                   "40 cm and 6 cm'", {"pedal": "sap_1", "orbit": 0.02}),
              ("tip_abs_at", 6.0, "Fig. 4-34c: '... and 6 cm'", {"pedal": "sap_2", "orbit": 0.02}))
    + _quotes("retrieval_oop_one_5min",
              ("stable_orbits", 0.02, "Fig. 4-35a: 'in less than 0.02 orbit, the SFU becomes unstable'"))
    + _quotes("retrieval_oop_one_10min",
              ("stable_orbits", 0.03, "Fig. 4-35b: 'maintain its stability until about 0.03 orbit'"))
    + _quotes("retrieval_oop_one_20min",
              ("stable_orbits", 0.05, "Fig. 4-35c: 'the duration of stable motion further increases to 0.05 orbit'"))
)


# --------------------------------------------------------------------------
# Variant configurations


def with_deploy(craft, *, body, **changes):
    """``craft`` with keys of ``body``'s ``deploy`` block changed (``from_length=`` ..., as floats)."""
    return with_block(craft, body=body, block="deploy", **{key: float(value) for key, value in changes.items()})


def _rotation_z(angle_deg):
    """Rotation matrix about Z by ``angle_deg`` (child -> parent components, as the core's rotZ)."""
    angle = math.radians(angle_deg)
    return np.array([[math.cos(angle), -math.sin(angle), 0.0], [math.sin(angle), math.cos(angle), 0.0],
                     [0.0, 0.0, 1.0]])


def _orientation_matrix(angles_deg):
    """Eq. (2.30a): R = Rz(c) Ry(b) Rx(a) of an ``orientation`` [a, b, c] in degrees."""
    a, b, c = (math.radians(value) for value in angles_deg)
    rx = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(a), -math.sin(a)], [0.0, math.sin(a), math.cos(a)]])
    ry = np.array([[math.cos(b), 0.0, math.sin(b)], [0.0, 1.0, 0.0], [-math.sin(b), 0.0, math.cos(b)]])
    return _rotation_z(math.degrees(c)) @ ry @ rx


def _orientation_angles(matrix):
    """The ``orientation`` [a, b, c] in degrees with Rz(c) Ry(b) Rx(a) = ``matrix`` (b in [-90, 90])."""
    b = math.asin(-max(-1.0, min(1.0, matrix[2, 0])))
    if abs(math.cos(b)) > 1e-12:
        a = math.atan2(matrix[2, 1], matrix[2, 2])
        c = math.atan2(matrix[1, 0], matrix[0, 0])
    else:  # b = +-90 deg: only a -+ c is defined; take a = 0
        a = 0.0
        c = math.atan2(-matrix[0, 1], matrix[1, 1])
    return [_clean(math.degrees(angle)) for angle in (a, b, c)]


def _clean(value):
    """``value`` rounded to 1e-9 (so 180.00000000000003 is written as 180.0), with -0.0 as 0.0."""
    return float(round(value, 9)) + 0.0


def rotated_unit(craft, *, angle_deg):
    """``craft`` with the whole spacecraft rotated by ``angle_deg`` about Z_c.

    The central body's inertia tensor and cm become R I R^T and R cm, and each body attached to it
    gets attach R a and orientation R R_orientation (Eq. 2.30a); bodies further down the tree are
    given relative to their parents and keep their data.  Used for the OOP configuration of the
    SFU (:data:`OOP_ROTATION_DEG`).

    Raises
    ------
    StudyError
        The central body is not rigid.
    """
    central = craft.bodies[0]
    if central.kind != "rigid":
        raise StudyError(f"rotated_unit needs a rigid central body (got kind {central.kind!r}): a beam or plate "
                         "central body lies along X_c by definition")
    rotation = _rotation_z(angle_deg)
    data = craft.model_dump(exclude_unset=True)
    data["bodies"][0]["inertia"] = [[_clean(value) for value in row]
                                    for row in rotation @ np.array(central.inertia) @ rotation.T]
    data["bodies"][0]["cm"] = [_clean(value) for value in rotation @ np.array(central.cm)]
    for entry, body in zip(data["bodies"][1:], craft.bodies[1:]):
        if body.parent == central.name:
            entry["attach"] = [_clean(value) for value in rotation @ np.array(body.attach)]
            entry["orientation"] = _orientation_angles(rotation @ _orientation_matrix(body.orientation))
    return Spacecraft.from_data(data, source=f"{craft.name}, rotated by {angle_deg:g} deg about Z_c")


def _pedal_lengths(base):
    """(stowed, deployed) length of the pedals [m]: configs/sfu.yaml's deployment, 3 m -> 9.7 m."""
    lengths = {(base.body(pedal).deploy.from_length, base.body(pedal).deploy.to_length) for pedal in PEDALS}
    if len(lengths) != 1:
        raise StudyError(f"the pedals of {SFU_CONFIG} deploy over different lengths ({sorted(lengths)}); the cases "
                         "assume one stowed and one deployed length")
    stowed, deployed = lengths.pop()
    if not stowed < deployed:
        raise StudyError(f"{SFU_CONFIG} must describe the deployment (from_length < to_length, got {stowed:g} m -> "
                         f"{deployed:g} m)")
    return stowed, deployed


#: How an OOP case treats the main body (:func:`sfu_variant`): ``"kept"``, the pedals go to the orbit
#: normal and the main body keeps its inertia axes (orbit normal 7,524 kg m^2); ``"rolled"``, the whole
#: unit is rolled, main body included ("the SFU then undergoes a 90 deg roll so that the longitudinal axes
#: of the SAPs are aligned with the orbit normal", §4.5 strategy ii; "the SFU undergoes a 90 deg roll
#: before the deployment", on Fig. 4-31b): main-body inertia diag(4410, 7524, 5764) kg m^2.
OOP_MAIN_BODY = ("kept", "rolled")


def sfu_variant(base, *, case, deployment_model="thesis", oop_main_body="kept"):
    """The spacecraft of a Table 4-6 case, from ``configs/sfu.yaml``'s, ``base``.

    The moving pedals deploy (stowed -> deployed length) or retrieve (deployed -> stowed) at a
    constant rate from t = 0 over ``case.duration``; in the one-pedal cases B_1 (``sap_1``) keeps
    its stowed length throughout (a deploy block from and to the stowed length).  OOP cases are
    :func:`rotated_unit` by :data:`OOP_ROTATION_DEG`, the main body's inertia rotated too
    (``oop_main_body="rolled"``) or not (``"kept"``, :data:`OOP_MAIN_BODY`).
    """
    if oop_main_body not in OOP_MAIN_BODY:
        raise StudyError(f"oop_main_body must be one of {', '.join(OOP_MAIN_BODY)} (got {oop_main_body!r})")
    stowed, deployed = _pedal_lengths(base)
    begin, end = (stowed, deployed) if case.maneuver == "deployment" else (deployed, stowed)
    data = base
    for pedal in PEDALS:
        if case.pedals == "both" or pedal == SINGLE_PEDAL:
            data = with_deploy(data, body=pedal, from_length=begin, to_length=end, start=0.0, duration=case.duration)
        else:
            data = with_deploy(data, body=pedal, from_length=stowed, to_length=stowed, start=0.0,
                               duration=case.duration)
    if case.direction == "OOP":
        # The pedals go to the orbit normal; the main body keeps its inertia axes. Rolling the
        # main body's tensor too (a literal 90 deg roll) puts its largest moment on the local
        # vertical, which makes its pitch gravity-gradient unstable, while the thesis's OOP runs
        # (Figs. 4-31b, 4-33) show bounded pitch of a few degrees.
        data = rotated_unit(data, angle_deg=OOP_ROTATION_DEG)
        if oop_main_body == "kept":
            data = data.with_body(base.bodies[0].name, inertia=base.bodies[0].inertia)
    return data.with_changes(deployment_model=deployment_model)


def _moving_pedals(case):
    """The pedals whose length changes in ``case``."""
    return PEDALS if case.pedals == "both" else (SINGLE_PEDAL,)


# --------------------------------------------------------------------------
# Running a case


@dataclass
class CaseRun:
    """A simulated case: its recorded result and how the run ended.

    Attributes
    ----------
    case : SfuCase
    result : fmpy.simulation.SimulationResult
        The recorded outputs (up to shortly before the failure, if the integrator failed).
    requested_orbits : float
        The run length asked for.
    failure : str
        ``""``, or the integrator's message when it failed.
    failure_orbit : float or None
        Where it failed [orbit].
    """

    case: SfuCase
    result: object
    requested_orbits: float
    failure: str = ""
    failure_orbit: float | None = None

    @property
    def end_orbit(self):
        """The last recorded orbit."""
        return float(_orbits(self.result)[-1])

    def angle_deg(self, name):
        """A librational angle over the run [deg]."""
        return np.degrees(_series(self.result, name))

    def tip_cm(self, pedal):
        """A pedal's tip deflection over the run [cm]."""
        return _CENTIMETRES_PER_METRE * _series(self.result, f"{pedal}.tip")

    @property
    def tumbling_orbit(self):
        """The first orbit at which |pitch|, |roll| or |yaw| exceeds :data:`TUMBLING_ANGLE_DEG`, or ``None``."""
        beyond = np.zeros(len(self.result), dtype=bool)
        for name in ATTITUDE_NAMES:
            beyond |= np.abs(self.angle_deg(name)) > TUMBLING_ANGLE_DEG
        return float(_orbits(self.result)[np.argmax(beyond)]) if beyond.any() else None

    @property
    def stable(self):
        """Stable: no tumbling within the run and no integrator failure."""
        return self.tumbling_orbit is None and not self.failure

    @property
    def stable_until(self):
        """Onset of tumbling, else the failure, else the end of the run [orbit]."""
        tumbling = self.tumbling_orbit
        if tumbling is not None:
            return tumbling
        return self.failure_orbit if self.failure else self.end_orbit


def _failure_time(error):
    """The simulated time [s] a SimulationError reports the failure at, or ``None`` if it names none."""
    match = _FAILURE_TIME.search(str(error))
    return float(match.group(1)) if match else None


def _run_case(workspace, data, *, case, orbits, outputs, period):
    """Simulate ``case`` for ``orbits``; if the integrator fails, record the motion up to the failure.

    A failure is rerun up to :data:`_RERUN_FRACTION` of the time it happened at (the run is
    deterministic, so it reproduces the motion before it), to have the diverging motion on record.

    Raises
    ------
    SimulationError
        The failure happened at initialization (not a diverging motion), or reruns keep failing.
    """
    comment = f"{STUDY_NAME}: {case.label} ({case.figure or 'Table 4-6'}), from configs/sfu.yaml"
    try:
        result = workspace.run(data, case=case.slug, orbits=orbits, outputs=outputs, output_interval=OUTPUT_INTERVAL,
                               comment=comment)
        return CaseRun(case=case, result=result, requested_orbits=orbits)
    except SimulationError as error:
        first_failure = error
    failure, target = first_failure, orbits
    for _ in range(_MAX_RERUNS):
        time = _failure_time(failure)
        if time is None or time <= 0:
            raise failure
        target = _RERUN_FRACTION * time / period
        try:
            result = workspace.run(data, case=case.slug, orbits=target, outputs=outputs,
                                   output_interval=min(OUTPUT_INTERVAL, target * period / 10.0), comment=comment)
        except SimulationError as error:
            failure = error
            continue
        return CaseRun(case=case, result=result, requested_orbits=orbits, failure=str(first_failure),
                       failure_orbit=_failure_time(first_failure) / period)
    raise SimulationError(f"{case.slug}: the integrator failed ({first_failure}) and {_MAX_RERUNS} reruns to just "
                          f"before the failure failed too (last: {failure})")


# --------------------------------------------------------------------------
# Metrics of a run


def _during(run):
    """Samples during the maneuver (every maneuver starts at t = 0)."""
    return _series(run.result, "time") <= run.case.duration


def _after(run):
    """Samples from the end of the maneuver on."""
    return _series(run.result, "time") >= run.case.duration


def _signed_extreme(values):
    """The value of largest magnitude, with its sign."""
    return float(values[np.argmax(np.abs(values))])


def _peak_to_peak(values):
    """max - min, ``nan`` for no samples (the run ended before the maneuver did)."""
    if values.size == 0:
        return math.nan
    return float(np.max(values) - np.min(values))


def _per_pedal(run, quote, function, *, reduce=max):
    """``function(run, pedal)`` for the quote's pedal, or ``reduce`` of it over the moving pedals."""
    pedals = (quote.pedal,) if quote.pedal else _moving_pedals(run.case)
    return reduce(function(run, pedal) for pedal in pedals)


def _tip_abs_at(run, pedal, orbit):
    """|tip| of ``pedal`` at ``orbit`` [cm], ``nan`` when the run ended before."""
    if orbit > run.end_orbit:
        return math.nan
    return abs(_CENTIMETRES_PER_METRE * _value_at_orbit(run.result, f"{pedal}.tip", orbit=orbit))


#: Metric key -> (quantity with its unit, function of (CaseRun, ThesisQuote)).
METRICS = {
    "pitch_min": ("min pitch [deg]", lambda run, quote: float(np.min(run.angle_deg("pitch")))),
    "pitch_max": ("max pitch [deg]", lambda run, quote: float(np.max(run.angle_deg("pitch")))),
    "roll_max_abs": ("max |roll| [deg]", lambda run, quote: float(np.max(np.abs(run.angle_deg("roll"))))),
    "yaw_max_abs": ("max |yaw| [deg]", lambda run, quote: float(np.max(np.abs(run.angle_deg("yaw"))))),
    "roll_extreme": ("roll of largest magnitude [deg]", lambda run, quote: _signed_extreme(run.angle_deg("roll"))),
    "yaw_extreme": ("yaw of largest magnitude [deg]", lambda run, quote: _signed_extreme(run.angle_deg("yaw"))),
    "tip_pp_after": ("peak-to-peak tip after the maneuver [cm]", lambda run, quote: _per_pedal(
        run, quote, lambda run, pedal: _peak_to_peak(run.tip_cm(pedal)[_after(run)]))),
    "tip_min_during": ("min tip during the maneuver [cm]", lambda run, quote: _per_pedal(
        run, quote, lambda run, pedal: float(np.min(run.tip_cm(pedal)[_during(run)])), reduce=min)),
    "tip_max_abs": ("max |tip| [cm]", lambda run, quote: _per_pedal(
        run, quote, lambda run, pedal: float(np.max(np.abs(run.tip_cm(pedal)))))),
    "tip_abs_at": ("|tip| at the orbit [cm]", lambda run, quote: _per_pedal(
        run, quote, lambda run, pedal: _tip_abs_at(run, pedal, quote.orbit))),
    "stable_orbits": ("stable until [orbit] (onset of tumbling; end of run if none)",
                      lambda run, quote: run.stable_until),
}


def _quantity(quote):
    """The quantity a quote compares, naming its pedal and instant."""
    text = METRICS[quote.metric][0]
    if quote.orbit is not None:
        text = text.replace("at the orbit", f"at {quote.orbit:g} orbit")
    if quote.pedal:
        text = f"{quote.pedal}: {text}"
    return text


def _comparisons(runs):
    """The thesis's quoted numbers against orbiflex's (one :class:`Comparison` per quote)."""
    rows = []
    for quote in THESIS_QUOTES:
        run = runs[quote.case]
        rows.append(Comparison(run.case.label, _quantity(quote), METRICS[quote.metric][1](run, quote), quote.value,
                               quote.source))
    return rows


# --------------------------------------------------------------------------
# The stability table


#: Columns of the stability table (stability.csv and the first table of table.md).
STABILITY_COLUMNS = ("case", "maneuver", "direction", "pedals", "period [min]", "orbiflex", "thesis (Table 4-6)",
                     "agreement", "max |pitch| [deg]", "max |roll| [deg]", "max |yaw| [deg]", "max |tip| [cm]",
                     "stable until [orbit]", "figure", "note")


@dataclass(frozen=True)
class StabilityRow:
    """One row of the stability table: a case, orbiflex's class and the thesis's.

    Attributes
    ----------
    run : CaseRun
        The simulated case.
    """

    run: CaseRun

    @property
    def agrees(self):
        """orbiflex's class is Table 4-6's."""
        return self.run.stable == self.run.case.thesis_stable

    @property
    def note(self):
        """How the run ended, when it is not a plain 0.5-orbit run."""
        parts = []
        tumbling = self.run.tumbling_orbit
        if tumbling is not None:
            parts.append(f"tumbling (|angle| > {TUMBLING_ANGLE_DEG:g} deg) from {tumbling:.4g} orbit")
        if self.run.failure:
            parts.append(f"integrator failed at {self.run.failure_orbit:.4g} orbit, counted unstable; recorded to "
                         f"{self.run.end_orbit:.4g} orbit")
        return "; ".join(parts)

    def cells(self):
        """The row as text cells, in :data:`STABILITY_COLUMNS` order."""
        run, case = self.run, self.run.case
        maxima = [float(np.max(np.abs(run.angle_deg(name)))) for name in ATTITUDE_NAMES]
        tip = max(float(np.max(np.abs(run.tip_cm(pedal)))) for pedal in PEDALS)
        return (case.slug, case.maneuver, case.direction, PEDAL_SETS[case.pedals], f"{case.minutes:g}",
                "stable" if run.stable else "unstable", "stable" if case.thesis_stable else "unstable",
                "yes" if self.agrees else "NO", *(f"{value:.4g}" for value in maxima), f"{tip:.4g}",
                f"{run.stable_until:.4g}", case.figure, self.note)


@dataclass
class SfuReport(StudyReport):
    """A :class:`~orbiflex.studies.StudyReport` with the stability table of Table 4-6 in front.

    Attributes
    ----------
    stability : list of StabilityRow
        One per case of :data:`TABLE_4_6`.
    """

    stability: list = field(default_factory=list)

    @property
    def agreement(self):
        """(cases whose class agrees with Table 4-6, cases)."""
        return sum(row.agrees for row in self.stability), len(self.stability)

    def markdown(self):
        """The stability table, the agreement count, then the quoted numbers and notes."""
        agreed, total = self.agreement
        lines = [f"## {self.name}: stability (Table 4-6)", "", "| " + " | ".join(STABILITY_COLUMNS) + " |",
                 "|" + "---|" * 4 + "---:|" + "---|" * 3 + "---:|" * 5 + "---|---|"]
        lines += ["| " + " | ".join(markdown_cell(cell) for cell in row.cells()) + " |" for row in self.stability]
        lines += ["", f"Agreement with Table 4-6: {agreed} of {total} cases.", "", ""]
        quoted = super().markdown().replace(f"## {self.name}", f"## {self.name}: the thesis's quoted numbers (§4.5)",
                                            1)
        return "\n".join(lines) + quoted

    def write_tables(self):
        """Write table.csv and table.md (:meth:`StudyReport.write_tables`) and stability.csv."""
        tables = super().write_tables()
        path = self.directory / "stability.csv"
        with path.open("w", encoding="utf-8", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(STABILITY_COLUMNS)
            writer.writerows(row.cells() for row in self.stability)
        self.tables = [*tables, path]
        return self.tables


# --------------------------------------------------------------------------
# Figures


def _case_figure(workspace, *, run):
    """Libration [deg], pedal tip deflections [cm] and pedal lengths [m] against orbits flown."""
    orbits = _orbits(run.result)
    tips = tuple(Curve(pedal, orbits, run.tip_cm(pedal)) for pedal in PEDALS)
    lengths = tuple(Curve(pedal, orbits, _series(run.result, f"{pedal}.{LENGTH_OUTPUT}"), style)
                    for pedal, style in zip(PEDALS, ("-", "--")))
    panels = [_libration_panel({run.case.label: run.result}, styles=("-",)),
              Panel("pedal tip deflections", "tip [cm]", tips),
              Panel("pedal lengths", "length [m]", lengths)]
    verdict = "stable" if run.stable else f"unstable ({StabilityRow(run).note})"
    figure = run.case.figure or "Table 4-6"
    title = f"SFU {run.case.label} ({figure}):\n{verdict}"  # two lines: the verdict can be long
    workspace.save_figure(_figure(title=title, panels=panels), stem=run.case.slug)


# --------------------------------------------------------------------------
# The study


def _check_orbits(orbits):
    """Refuse a run length that is not a finite number > 0 (``None``: the thesis's)."""
    if orbits is not None and (isinstance(orbits, bool) or not isinstance(orbits, (int, float))
                               or not math.isfinite(orbits) or orbits <= 0):
        raise StudyError(f"orbits must be a finite number > 0 (got {orbits!r})")


def sfu_deploy(*, out_root="out", orbits=None, deployment_model="thesis", oop_main_body="kept", name=None):
    """Table 4-6: the SFU's stability in 16 deployment and retrieval cases, and §4.5's quoted numbers.

    Parameters
    ----------
    out_root : str or os.PathLike, optional
        The study writes into ``out_root/sfu-deploy/``.
    orbits : float, optional
        Run length of every case instead of :data:`RUN_ORBITS` (the classification and the thesis's
        numbers then no longer compare like with like).
    deployment_model : str, optional
        The configurations' ``deployment_model`` (``thesis``: Eq. 4.6's (m'/m) term with the system's
        dT/dq_dot; ``thesis_appendage``: each pedal's own; ``thesis_flexible``; ``material``).
    oop_main_body : str, optional
        :data:`OOP_MAIN_BODY`: whether the OOP cases roll the main body's inertia with the pedals.
    name : str, optional
        The output directory's name (default: ``sfu-deploy`` or ``sfu-deploy-<deployment_model>``).

    Returns
    -------
    SfuReport
        The stability rows, the quoted-number comparisons, notes, and the files written.

    Raises
    ------
    StudyError
        ``orbits`` not > 0, or ``configs/sfu.yaml`` does not describe a deployment.
    ConfigError, BuildError, SimulationError
        A variant is invalid, cannot be built, or fails to simulate other than by diverging.
    """
    _check_orbits(orbits)
    run_orbits = RUN_ORBITS if orbits is None else orbits
    if name is None:
        name = STUDY_NAME if deployment_model == "thesis" else f"{STUDY_NAME}-{deployment_model}"
    directory = Path(out_root) / name
    workspace = StudyWorkspace(name=name, directory=directory)
    base = load_spacecraft(SFU_CONFIG)
    period = base.orbit.period
    outputs = ["orbit_count", *ATTITUDE_NAMES, *(f"{pedal}.tip" for pedal in PEDALS),
               *(f"{pedal}.{LENGTH_OUTPUT}" for pedal in PEDALS)]
    runs = {}
    for case in TABLE_4_6:
        run = _run_case(workspace, sfu_variant(base, case=case, deployment_model=deployment_model,
                                               oop_main_body=oop_main_body),
                        case=case, orbits=run_orbits, outputs=outputs, period=period)
        runs[case.slug] = run
        _case_figure(workspace, run=run)
    stability = [StabilityRow(run) for run in runs.values()]
    agreed, total = sum(row.agrees for row in stability), len(stability)
    stowed, deployed = _pedal_lengths(base)
    notes = [
        f"Every case starts from rest in the design attitude and runs {run_orbits:g} orbit; the pedals move at a "
        f"constant rate from t = 0 ({stowed:g} m <-> {deployed:g} m). Stability criterion: unstable when |pitch|, "
        f"|roll| or |yaw| exceeds {TUMBLING_ANGLE_DEG:g} deg within the run (tumbling), or when the integrator fails "
        "(a diverging motion; the run is then repeated to just before the failure and the note says so).",
        "IP: configs/sfu.yaml, the pedals along the local vertical (B_1 up, B_2 toward the Earth), deflecting in "
        f"the orbital plane. OOP: the pedals rotated by {OOP_ROTATION_DEG:g} deg about Z_c (along +-X_c, the orbit "
        "normal), from zero attitude: a design configuration, not an initial roll; "
        + ("the main body rolled with them (inertia diag(4410, 7524, 5764) kg m^2: its largest moment on the local "
           "vertical, so its pitch equilibrium is gravity-gradient unstable and only what excites pitch grows)."
           if oop_main_body == "rolled" else
           "the main body keeps its inertia axes (diag(7524, 4410, 5764) kg m^2, pitch gravity-gradient stable).")
        + f" Deployment model: {deployment_model}.",
        f"One pedal: only B_2 ({SINGLE_PEDAL}) deploys or retrieves; B_1 stays at {stowed:g} m throughout (in "
        "the retrievals too: 'when only one of the SAPs is deployed, its retrieval ...', §4.5).",
        "Stowed pedal material (mass x (1 - current length / length)) sits at the pedal's root; the main body is "
        "Table 4-5's after-deployment body (3,886 kg), so the total mass, 4,000 kg, is constant.",
        "Max |tip| is over both pedals and the run; tips are the plates' tip deflections (Eq. 4.2a, unit-tip "
        "mode shape), along Z_c (the local horizontal) in both configurations.",
        "Quoted numbers: 'roll of largest magnitude' is the signed extreme over the run; 'peak-to-peak tip after "
        "the maneuver' and 'min tip during the maneuver' are over the moving pedals unless one is named; a "
        "thesis value read as an order of magnitude ('of the order 1e-5', 'two orders smaller', 'less than 1e-7') "
        "compares in order only; nan: the run ended before that time.",
        f"Agreement with Table 4-6: {agreed} of {total} cases.",
    ]
    if orbits is not None and orbits != RUN_ORBITS:
        notes.append(f"Runs of {orbits:g} orbit instead of {RUN_ORBITS:g}: the classification and the quoted numbers "
                     "do not compare like with like.")
    report = SfuReport(name=name, directory=directory, comparisons=_comparisons(runs), notes=notes,
                       figures=workspace.figures, stability=stability)
    report.write_tables()
    print(report.markdown())
    return report


sfu_deploy.description = ("SFU solar array pedal deployment and retrieval with the thesis's (m'/m) term, both or one "
                          "pedal: stability (thesis §4.5, Table 4-6, Figs. 4-31 to 4-35)")
sfu_deploy.name = STUDY_NAME


def sfu_deploy_material(*, out_root="out", orbits=None):
    """Table 4-6 with orbiflex's default deployment model (material sliding out, momentum conserved)."""
    return sfu_deploy(out_root=out_root, orbits=orbits, deployment_model="material")


sfu_deploy_material.description = ("SFU deployment/retrieval with the momentum-conserving material model, "
                                   "without the thesis's (m'/m) term (thesis §4.5, Table 4-6)")
sfu_deploy_material.name = f"{STUDY_NAME}-material"


def sfu_deploy_appendage(*, out_root="out", orbits=None):
    """Table 4-6 with Eq. 4.6's (m'/m) term per pedal (``thesis_appendage``) and the OOP unit rolled whole.

    Each pedal's own generalized momenta times its l_dot / l (m: the pedal's deployed mass, Table 4-5's
    m_i = 17.6 -> 57 kg), instead of the whole system's momenta times the pedals' summed rate; the OOP
    main body rolled with the pedals (:data:`OOP_MAIN_BODY` ``"rolled"``, "the SFU undergoes a 90 deg
    roll", §4.5).  The OOP pitch it gives is the thesis's few degrees (Figs. 4-31b, 4-32b, 4-33).
    """
    return sfu_deploy(out_root=out_root, orbits=orbits, deployment_model="thesis_appendage", oop_main_body="rolled",
                      name=f"{STUDY_NAME}-appendage")


sfu_deploy_appendage.description = ("SFU deployment/retrieval with the (m'/m) term per pedal and the OOP unit rolled "
                                    "whole (thesis §4.5, Table 4-6)")
sfu_deploy_appendage.name = f"{STUDY_NAME}-appendage"
