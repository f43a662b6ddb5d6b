"""Co-design sweeps: closed-loop metrics over a grid of controller gains and plant parameters.

A sweep spec (YAML) names a spacecraft configuration, a controller, a run length and a grid;
:func:`run_sweep` (or ``orbiflex sweep SPEC.yaml``) runs the closed loop
(:func:`orbiflex.control.closed_loop.simulate_closed_loop`) at every grid point, in parallel with
Dask, and writes into the output directory::

    OUT/<config>.fmu   the plant FMU, built from the configuration; a rerun keeps it while
                       its content (configuration, core library) is unchanged
    OUT/spec.json      the part of the spec the results depend on (what a rerun must match)
    OUT/results.csv    one row per point: parameters (SI), metrics, status, error, spec_hash
    OUT/table.md       the same as a Markdown table
    OUT/metrics.png    each metric against the axis (one axis), as heat maps (two axes), or
                       against the first axis with one curve per combination of the others

Spec format (paths relative to the spec file; every number SI unless its key says otherwise)::

    description: FLT gains against the array stiffness      # optional
    config: ../insat2.yaml
    duration_orbits: 0.002
    controller: {type: flt, kp_bar: 36.0e+4, kv_bar: critical}
    grid:
      controller.kp_bar: [36.0e+4, 64.0e+4, 100.0e+4]
      plant.solar_array.frequency: [0.1, 0.29, 1.0]         # Hz
    metrics:
      settling: {relative: 0.02}        # or {absolute_deg: 0.01}
      pointing_at_orbits: 0.05          # optional; needs a pointing block in the configuration
    solver: {method: LSODA, rtol: 1.0e-8, sample_time: 0.5}  # optional, these keys only

Controllers (:func:`controller_from_spec`):

``flt``
    Feedback linearization, Eqs. 5.2 and 5.8, with gains in orbit-rate units ``kp_bar``,
    ``kv_bar`` (thesis §5.2; ``kv_bar: critical`` is ``2 sqrt(kp_bar)``, Eq. 5.5).
``lqr``
    LQR on the exact linearization (directional derivatives) about the design orientation (x = 0, t = 0),
    weights by Bryson's rule: ``angle_deg`` and ``rate_deg_s`` (largest acceptable attitude
    error and rate, per axis) and ``torque`` (largest acceptable generalized torque, N m);
    the modal coordinates are not weighted.

Both regulate the attitude to the orbital frame (pitch = roll = yaw = 0), so the attitude
error is the attitude itself.

Grid axes are ``controller.<key>`` (a numeric key of the controller) or ``plant.<name>``,
where ``<name>`` is an FMU parameter or a state (its initial value), as ``orbiflex info``
lists them. Values are numbers in SI units or, as on the CLI's ``--set``, a number with a
``deg`` or ``deg/s`` suffix for an angle (``"90deg"``).

Metrics per point (columns of ``results.csv``, units in brackets):

* ``peak |Q_pitch|``, ``peak |Q_roll|``, ``peak |Q_yaw|`` [N.m]: largest generalized control
  torque; ``peak |Q|`` [N.m]: largest Euclidean norm of the three; ``control effort`` [N.m.s]: the
  angular impulse, the integral of that norm over the run (Simpson's rule on the output times);
* ``settling time`` [s]: the last time the attitude error ``e(t) = max(|pitch|, |roll|, |yaw|)``
  leaves the band (``relative`` times e(0), or ``absolute_deg``), interpolated in log(e) between
  output samples; 0 if it never leaves it, NaN if it is still outside at the end of the run;
* ``final error`` [deg]: e at the end of the run;
* ``peak |<body>.tip_y|`` ... [m]: largest tip deflection of every flexible body;
* ``pointing error`` [m]: ``pointing.total`` (Eq. 4.5) at ``pointing_at_orbits`` (default the
  end of the run), when the configuration has a pointing block.

On Dask, each worker thread gets one point at a time, the dearest expected first
(:mod:`orbiflex.sweep.schedule`); the rows do not depend on the order.

A point that fails (the FMU rejects a parameter, the integration fails, a worker dies) is
recorded with ``status`` ``failed``, its error and NaN metrics; it never stops the others.
``results.csv`` is rewritten atomically after every finished point, so a crash keeps every
finished row. A rerun into the same directory computes only the points that are missing or
failed; it refuses to mix rows computed with a different spec (configuration file contents,
run length, controller settings that are not swept, axes, metrics, solver). Adding values to
an axis is not such a change: only the new points are computed.
"""
from __future__ import annotations

import contextlib
import csv
import difflib
import hashlib
import io
import itertools
import json
import logging
import math
import os
import shutil
import tempfile
import time
import zipfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..fmu.build import build_fmu
from ..control.closed_loop import simulate_closed_loop
from ..config import read_config_data
from ..control.designs import bryson_lqr_design, flt_controller, gains_from_orbit_units
from ..errors import ConfigError, OrbiflexError, SimulationError
from ..control.linearization import linearize
from ..control.metrics import POINTING_OUTPUT, metric_columns, point_metrics
from ..simulation.plots import TIP_SUFFIXES
from ..fmu.model_description import continuous_state_names, load_model_description, output_names, start_value, \
    variable_units
from ..simulation.simulate import markdown_cell, parse_assignments
from .schedule import CostOrder

import matplotlib.pyplot as plt  # noqa: E402,I001  (after .plots has chosen the Agg backend)

__all__ = ["Axis", "SweepError", "SweepReport", "SweepSpec", "controller_from_spec", "evaluate_point",
           "load_sweep_spec", "run_sweep"]

#: Controller types and, for each, its numeric settings (all required, in the controller mapping or
#: as a grid axis) with their lower bounds (a setting must be a finite number > its bound).
CONTROLLER_SETTINGS = {
    "flt": {"kp_bar": 0.0, "kv_bar": 0.0},
    "lqr": {"angle_deg": 0.0, "rate_deg_s": 0.0, "torque": 0.0},
}
#: ``kv_bar: critical``: the critically damped velocity gain 2 sqrt(kp_bar) (Eq. 5.5).
CRITICAL = "critical"
SOLVER_METHODS = ("LSODA", "Radau", "BDF", "DOP853", "RK45", "RK23")
DEFAULT_SOLVER = {"method": "LSODA", "rtol": 1e-8, "sample_time": None}
RESULTS = "results.csv"
STATUS_OK, STATUS_FAILED = "ok", "failed"
_BOOKKEEPING = ("status", "error", "spec_hash")
_SPEC_KEYS = ("description", "config", "duration_orbits", "controller", "grid", "metrics", "solver")
_PLOT_COLUMNS = 3
_ANNOTATE_MAX_CELLS = 64
#: The sweep plot's layout, fixed rather than found by a layout engine (tight_layout measured every
#: text of the figure: 0.6 s of a 1.4-s plot of 10 heat maps, time no worker shares): a panel's size,
#: the margins around the panels (left, right, bottom, top) [in], and the gaps between panels
#: (across, down) as fractions of a panel's width and height, room for a colour bar and the labels.
_PANEL_SIZE = (4.2, 3.2)
_PANEL_MARGINS = (0.95, 0.6, 0.8, 0.8)
_PANEL_GAPS = (0.6, 0.6)


class SweepError(OrbiflexError):
    """A sweep cannot run: conflicting options, or results computed with a different spec."""


@dataclass(frozen=True)
class Axis:
    """One grid axis.

    Attributes
    ----------
    name : str
        As in the spec: ``controller.kp_bar`` or ``plant.solar_array.frequency``.
    values : tuple of float
        The values in SI units (controller settings in their own units, e.g. orbit-rate gains).
    raw : tuple
        The values as written in the spec (numbers, or strings with a unit suffix).
    unit : str
        The SI unit of ``values`` (``""`` for controller settings and dimensionless parameters).
    """

    name: str
    values: tuple
    raw: tuple
    unit: str = ""

    @property
    def target(self):
        """``"controller"`` or ``"plant"``."""
        return self.name.partition(".")[0]

    @property
    def key(self):
        """The controller setting or FMU variable name the axis sets."""
        return self.name.partition(".")[2]


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep spec (see the module docstring for the file format).

    Attributes
    ----------
    path : pathlib.Path
        The spec file.
    config : pathlib.Path
        The spacecraft configuration.
    duration_orbits : float
        Run length in orbital periods of each point (its own ``orbit.period`` if swept).
    controller : dict
        ``type`` and the settings of :data:`CONTROLLER_SETTINGS` (those on an axis may be absent).
    axes : tuple of Axis
        The grid, in spec order; plant values are SI only after :func:`load_sweep_spec` was
        given the model description.
    settling : tuple
        ``("relative", fraction of e(0))`` or ``("absolute_deg", band in deg)``.
    pointing_at_orbits : float or None
        When the pointing error is taken [orbits]; None: the end of the run.
    solver : dict
        ``method``, ``rtol`` and ``sample_time`` [s] (None: continuous control).
    description : str
    """

    path: Path
    config: Path
    duration_orbits: float
    controller: dict
    axes: tuple
    settling: tuple
    pointing_at_orbits: float | None
    solver: dict
    description: str = ""

    def points(self):
        """Every grid point as a tuple of SI values, in axis order (the last axis varies fastest)."""
        return list(itertools.product(*(axis.values for axis in self.axes)))

    def invariant(self):
        """What the results depend on besides the grid values: a rerun must match it (JSON-able)."""
        swept = {axis.key for axis in self.axes if axis.target == "controller"}
        return {
            "config": self.config.name,
            "config_sha256": hashlib.sha256(self.config.read_bytes()).hexdigest(),
            "duration_orbits": self.duration_orbits,
            "controller": {key: value for key, value in self.controller.items() if key not in swept},
            "axes": [axis.name for axis in self.axes],
            "settling": list(self.settling),
            "pointing_at_orbits": self.pointing_at_orbits,
            "solver": self.solver,
        }

    def spec_hash(self):
        """A short hash of :meth:`invariant`, stored in every row of ``results.csv``."""
        text = json.dumps(self.invariant(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass(frozen=True)
class _PointPlan:
    """Everything a worker needs to evaluate a point, besides the FMU and the point's values."""

    axes: tuple
    controller: dict
    duration_orbits: float
    period: float
    settling: tuple
    pointing_at_orbits: float | None
    solver: dict
    tips: tuple
    pointing: bool

    def columns(self):
        """The metric columns, in order."""
        return metric_columns(tips=self.tips, pointing=self.pointing)


@dataclass
class SweepReport:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    directory : pathlib.Path
        The output directory.
    rows : list of dict
        The rows of the current grid, in grid order (column -> float, or str for the
        bookkeeping columns).
    computed : int
        Points evaluated in this run (the others were kept from ``results.csv``).
    results, table, plot : pathlib.Path
        ``results.csv``, ``table.md`` and ``metrics.png``.
    """

    directory: Path
    rows: list
    computed: int
    results: Path
    table: Path
    plot: Path

    @property
    def files(self):
        """The files written, results first."""
        return [self.results, self.table, self.plot]

    @property
    def failed(self):
        """The rows whose status is ``failed``."""
        return [row for row in self.rows if row["status"] != STATUS_OK]


# --------------------------------------------------------------------------
# The spec


def load_sweep_spec(path, *, model_description=None):
    """Read and validate a sweep spec.

    Parameters
    ----------
    path : path-like
        The spec YAML (format in the module docstring).
    model_description : fmpy.model_description.ModelDescription, optional
        The plant's; with it the ``plant.*`` axis names are checked against the FMU's
        parameters and states and their values converted to SI (``"90deg"``), without it
        they must wait (their values stay as written).

    Returns
    -------
    SweepSpec

    Raises
    ------
    ConfigError
        Naming the spec file, the field and the value: an unknown key, axis or controller
        setting (with the nearest name), an empty or repeated axis list, a non-finite or
        out-of-range number, a missing configuration file.
    """
    path = Path(path)
    raw = read_config_data(path)
    if not isinstance(raw, dict):
        raise ConfigError(f"must be a mapping with the keys {', '.join(_SPEC_KEYS)} (got {raw!r})", path=path)
    _check_keys(raw, allowed=_SPEC_KEYS, path=path, field=None)
    for key in ("config", "duration_orbits", "controller", "grid", "metrics"):
        if key not in raw:
            raise ConfigError("is required but missing", path=path, field=key)
    config = Path(os.path.normpath(path.parent / _string(raw["config"], path=path, field="config")))
    if not config.is_file():
        raise ConfigError(f"must name an existing configuration file, relative to the spec (no file {config})",
                          path=path, field="config")
    duration = _number(raw["duration_orbits"], path=path, field="duration_orbits", lower=0.0)
    controller = _controller_base(raw["controller"], path=path)
    axes = _axes(raw["grid"], controller=controller, path=path)
    missing = [key for key in CONTROLLER_SETTINGS[controller["type"]]
               if key not in controller and f"controller.{key}" not in {axis.name for axis in axes}]
    if missing:
        raise ConfigError(f"needs {', '.join(missing)} (in the controller or as a grid axis)",
                          path=path, field="controller")
    settling, pointing_at = _metrics(raw["metrics"], duration=duration, path=path)
    spec = SweepSpec(path=path, config=config, duration_orbits=duration, controller=controller, axes=axes,
                     settling=settling, pointing_at_orbits=pointing_at, solver=_solver(raw.get("solver"), path=path),
                     description=_string(raw.get("description", ""), path=path, field="description", empty=True))
    return spec if model_description is None else _with_plant_axes_in_si(spec, model_description)


def _controller_base(raw, *, path):
    """The ``controller`` mapping checked: a known type and finite settings above their bounds."""
    _mapping(raw, path=path, field="controller")
    kind = raw.get("type")
    if kind not in CONTROLLER_SETTINGS:
        raise ConfigError(f"must be one of {', '.join(CONTROLLER_SETTINGS)} (got {kind!r})", path=path,
                          field="controller.type")
    settings = CONTROLLER_SETTINGS[kind]
    _check_keys(raw, allowed=("type", *settings), path=path, field="controller")
    base = {"type": kind}
    for key, value in raw.items():
        if key != "type":
            base[key] = _setting(value, key=key, kind=kind, path=path, field=f"controller.{key}")
    return base


def _setting(value, *, key, kind, path, field):
    """A controller setting: a finite number above its bound (or ``critical`` for an FLT kv_bar)."""
    if kind == "flt" and key == "kv_bar" and value == CRITICAL:
        return CRITICAL
    return _number(value, path=path, field=field, lower=CONTROLLER_SETTINGS[kind][key])


def _axes(raw, *, controller, path):
    """The ``grid`` mapping as axes; plant values are kept as written until the model is known."""
    _mapping(raw, path=path, field="grid")
    if not raw:
        raise ConfigError("must name at least one axis (controller.<setting> or plant.<FMU variable>)",
                          path=path, field="grid")
    axes = []
    for name, values in raw.items():
        where = f"grid.{name}"
        target, _, key = name.partition(".")
        if target not in ("controller", "plant") or not key:
            raise ConfigError("is not an axis: write controller.<setting> or plant.<FMU parameter or state>",
                              path=path, field=where)
        if not isinstance(values, list) or not values:
            raise ConfigError(f"must be a non-empty list of values (got {values!r})", path=path, field=where)
        if target == "controller":
            kind = controller["type"]
            _check_keys({key: None}, allowed=tuple(CONTROLLER_SETTINGS[kind]), path=path, field="grid.controller")
            numbers = [_setting(value, key=key, kind=kind, path=path, field=f"{where}[{i}]")
                       for i, value in enumerate(values)]
            if CRITICAL in numbers:
                raise ConfigError(f"must hold numbers ({CRITICAL!r} is a controller setting, not an axis value)",
                                  path=path, field=where)
        else:
            for i, value in enumerate(values):
                if not isinstance(value, str):
                    _number(value, path=path, field=f"{where}[{i}]")
            numbers = values
        axes.append(Axis(name=name, values=tuple(numbers), raw=tuple(values)))
        _check_unique(axes[-1], path=path)
    return tuple(axes)


def _with_plant_axes_in_si(spec, model_description):
    """The spec with every ``plant.*`` axis checked against the FMU and its values in SI."""
    units = variable_units(model_description)
    settable = [v.name for v in model_description.modelVariables if v.causality == "parameter"] \
        + continuous_state_names(model_description)
    axes = []
    for axis in spec.axes:
        if axis.target == "plant":
            if axis.key not in settable:
                near = difflib.get_close_matches(axis.key, settable, n=3, cutoff=0.6)
                hint = f"did you mean {', '.join(near)}? " if near else ""
                raise ConfigError(f"names no parameter or state of {model_description.modelName} ({hint}"
                                  "`orbiflex info CONFIG` lists them)", path=spec.path, field=f"grid.{axis.name}")
            values = []
            for i, value in enumerate(axis.raw):
                try:
                    values.append(parse_assignments([f"{axis.key}={value}"], units=units)[axis.key])
                except SimulationError as error:
                    raise ConfigError(f"is not a value of {axis.key} ({error})", path=spec.path,
                                      field=f"grid.{axis.name}[{i}]") from None
            axis = Axis(name=axis.name, values=tuple(values), raw=axis.raw, unit=units[axis.key])
            _check_unique(axis, path=spec.path)
        axes.append(axis)
    return replace(spec, axes=tuple(axes))


def _metrics(raw, *, duration, path):
    """``metrics``: the settling band and when the pointing error is taken."""
    _mapping(raw, path=path, field="metrics")
    _check_keys(raw, allowed=("settling", "pointing_at_orbits"), path=path, field="metrics")
    if "settling" not in raw:
        raise ConfigError("is required but missing ({relative: 0.02} or {absolute_deg: 0.01})", path=path,
                          field="metrics.settling")
    settling = _mapping(raw["settling"], path=path, field="metrics.settling")
    _check_keys(settling, allowed=("relative", "absolute_deg"), path=path, field="metrics.settling")
    if len(settling) != 1:
        raise ConfigError(f"must hold exactly one of relative, absolute_deg (got {settling!r})", path=path,
                          field="metrics.settling")
    (kind, value), = settling.items()
    band = _number(value, path=path, field=f"metrics.settling.{kind}", lower=0.0)
    pointing_at = raw.get("pointing_at_orbits")
    if pointing_at is not None:
        pointing_at = _number(pointing_at, path=path, field="metrics.pointing_at_orbits", lower=0.0, closed=True)
        if pointing_at > duration:
            raise ConfigError(f"must be <= duration_orbits = {duration:g} (got {pointing_at:g})", path=path,
                              field="metrics.pointing_at_orbits")
    return (kind, band), pointing_at


def _solver(raw, *, path):
    """``solver``: the ``solve_ivp`` method, rtol and an optional zero-order-hold sample time [s]."""
    if raw is None:
        return dict(DEFAULT_SOLVER)
    _mapping(raw, path=path, field="solver")
    _check_keys(raw, allowed=tuple(DEFAULT_SOLVER), path=path, field="solver")
    solver = {**DEFAULT_SOLVER, **raw}
    if solver["method"] not in SOLVER_METHODS:
        raise ConfigError(f"must be one of {', '.join(SOLVER_METHODS)} (got {solver['method']!r})", path=path,
                          field="solver.method")
    solver["rtol"] = _number(solver["rtol"], path=path, field="solver.rtol", lower=0.0)
    if solver["sample_time"] is not None:
        solver["sample_time"] = _number(solver["sample_time"], path=path, field="solver.sample_time", lower=0.0)
    return solver


def _check_unique(axis, *, path):
    """Refuse an axis that lists one value twice (two points with one key)."""
    seen = {}
    for value, raw in zip(axis.values, axis.raw):
        if value in seen:
            raise ConfigError(f"lists the value {raw!r} twice (as {seen[value]!r})", path=path,
                              field=f"grid.{axis.name}")
        seen[value] = raw


def _check_keys(mapping, *, allowed, path, field):
    """Refuse a key that is not ``allowed``, naming the nearest one."""
    for key in mapping:
        if key not in allowed:
            near = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
            hint = f"did you mean {near[0]!r}? " if near else ""
            where = f"{field}.{key}" if field else str(key)
            raise ConfigError(f"is not a valid key ({hint}valid keys: {', '.join(allowed)})", path=path, field=where)


def _mapping(value, *, path, field):
    """``value`` if it is a mapping."""
    if not isinstance(value, dict):
        raise ConfigError(f"must be a mapping (got {value!r})", path=path, field=field)
    return value


def _string(value, *, path, field, empty=False):
    """``value`` if it is a (non-empty, unless ``empty``) string."""
    if not isinstance(value, str) or not (value or empty):
        raise ConfigError(f"must be a {'' if empty else 'non-empty '}string (got {value!r})", path=path, field=field)
    return value


def _number(value, *, path, field, lower=None, closed=False):
    """``value`` as a finite float, > ``lower`` (>= with ``closed``) when given."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"must be a number (got {value!r})", path=path, field=field)
    number = float(value)
    if not math.isfinite(number):
        raise ConfigError(f"must be finite (got {value!r})", path=path, field=field)
    if lower is not None and (number < lower if closed else number <= lower):
        raise ConfigError(f"must be {'>=' if closed else '>'} {lower:g} (got {value!r})", path=path, field=field)
    return number


# --------------------------------------------------------------------------
# One point


def controller_from_spec(settings, *, fmu_path, parameters, orbital_rate):
    """The controller of a point from its settings.

    Parameters
    ----------
    settings : dict
        ``type`` (``flt`` or ``lqr``) and its settings (module docstring), swept values applied.
    fmu_path : path-like
        The plant FMU (the LQR is designed on its linearization).
    parameters : dict
        The point's FMU parameter values (SI).
    orbital_rate : float
        Mean motion n [rad/s] of the point's orbit (converts the FLT's orbit-rate gains).

    Returns
    -------
    callable or LinearController
        For :func:`orbiflex.control.closed_loop.simulate_closed_loop`: the FLT as ``controller(t, x, plant)``,
        the LQR as a python-control system on the exact linearization at x = 0, t = 0.
    """
    if settings["type"] == "flt":
        kv_bar = 2.0 * math.sqrt(settings["kp_bar"]) if settings["kv_bar"] == CRITICAL else settings["kv_bar"]
        kp, kv = gains_from_orbit_units(settings["kp_bar"], kv_bar, orbital_rate)
        return flt_controller(kp=kp, kv=kv)
    nx = len(continuous_state_names(load_model_description(fmu_path)))
    model = linearize(fmu_path, np.zeros(nx), parameters=parameters)   # exact: directional derivatives
    return bryson_lqr_design(model, angle_deg=settings["angle_deg"], rate_deg_s=settings["rate_deg_s"],
                             torque=settings["torque"])


def evaluate_point(fmu_path, plan, values):
    """Run one grid point; a failure becomes a ``failed`` row, never an exception.

    Parameters
    ----------
    fmu_path : path-like
        The plant FMU.
    plan : _PointPlan
        The sweep's settings.
    values : tuple of float
        The point's axis values (SI), in axis order.

    Returns
    -------
    dict
        The row: axis name -> value, metric column -> value (NaN when failed),
        ``status`` and ``error``.
    """
    row = dict(zip((axis.name for axis in plan.axes), values))
    try:
        parameters = {axis.key: value for axis, value in zip(plan.axes, values) if axis.target == "plant"}
        settings = {**plan.controller, **{axis.key: value for axis, value in zip(plan.axes, values)
                                          if axis.target == "controller"}}
        period = parameters.get("orbit.period", plan.period)
        controller = controller_from_spec(settings, fmu_path=fmu_path, parameters=parameters,
                                          orbital_rate=2 * math.pi / period)
        record = list(plan.tips) + [POINTING_OUTPUT] * plan.pointing
        run = simulate_closed_loop(fmu_path, controller, t_end=plan.duration_orbits * period, parameters=parameters,
                                   record=record, method=plan.solver["method"], rtol=plan.solver["rtol"],
                                   sample_time=plan.solver["sample_time"])
        pointing_orbits = plan.duration_orbits if plan.pointing_at_orbits is None else plan.pointing_at_orbits
        row.update(point_metrics(run, settling=plan.settling, tips=plan.tips,
                                 pointing_time=pointing_orbits * period if plan.pointing else None))
        row.update(status=STATUS_OK, error="")
    except Exception as error:  # noqa: BLE001 -- any failure of one point is that point's result
        row.update(_failed(plan, error))
    return row


def _failed(plan, error):
    """The metric and status columns of a failed point."""
    message = " ".join(f"{type(error).__name__}: {error}".split())
    return {**dict.fromkeys(plan.columns(), math.nan), "status": STATUS_FAILED, "error": message}


# --------------------------------------------------------------------------
# Running the grid


def run_sweep(spec_path, *, out_dir=None, workers=None, scheduler=None, serial=False, progress=True):
    """Run (or resume) a sweep and write its results, table and plot.

    Parameters
    ----------
    spec_path : path-like
        The sweep spec.
    out_dir : path-like, optional
        Output directory; default ``out/sweeps/<spec stem>``.
    workers : int, optional
        Worker processes of the local Dask cluster (one thread each); default the cores.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``) to run the points on;
        its workers need orbiflex importable, and receive the FMU from this process.
    serial : bool, optional
        Run the points one after the other in this process, without Dask.
    progress : bool, optional
        A progress bar over the points on stderr.

    Returns
    -------
    SweepReport

    Raises
    ------
    ConfigError
        The spec or the configuration is invalid.
    SweepError
        Conflicting options, or ``results.csv`` holds rows of a different spec (the message
        says what differs).
    BuildError
        The FMU cannot be built.
    """
    if workers is not None and (scheduler is not None or serial):
        raise SweepError("workers sets the size of the local cluster: it does not go with a scheduler or serial")
    if workers is not None and workers < 1:
        raise SweepError(f"workers must be >= 1 (got {workers})")
    if scheduler is not None and serial:
        raise SweepError("choose a scheduler or serial, not both")
    spec = load_sweep_spec(spec_path)
    directory = Path(out_dir) if out_dir is not None else Path("out") / "sweeps" / spec.path.stem
    directory.mkdir(parents=True, exist_ok=True)
    kept = _read_results(directory / RESULTS, spec)
    fmu = build_fmu(spec.config, directory / f"{spec.config.stem}.fmu", reuse=True)
    model_description = load_model_description(fmu)
    spec = load_sweep_spec(spec_path, model_description=model_description)
    plan = _plan(spec, model_description)
    (directory / "spec.json").write_text(json.dumps(spec.invariant(), indent=2) + "\n", encoding="utf-8")

    columns = [axis.name for axis in spec.axes] + plan.columns() + list(_BOOKKEEPING)
    def finished(row):
        """A kept row counts when it succeeded and has every metric of this version of orbiflex."""
        return row.get("status") == STATUS_OK and all(name in row for name in plan.columns())

    todo = [point for point in spec.points() if not finished(kept.get(_key(point), {}))]
    if serial:
        rows = (evaluate_point(fmu, plan, point) for point in todo)
    else:
        rows = _evaluate_with_dask(fmu, plan, todo, workers=workers, scheduler=scheduler)
    from tqdm import tqdm

    with contextlib.closing(rows):
        for row in tqdm(rows, total=len(todo), unit="point", disable=not progress or not todo):
            row["spec_hash"] = spec.spec_hash()
            kept[_key(tuple(row[axis.name] for axis in spec.axes))] = row
            _write_results(directory / RESULTS, kept, columns)
    current = [kept[_key(point)] for point in spec.points()]
    return SweepReport(directory=directory, rows=current, computed=len(todo), results=directory / RESULTS,
                       table=_write_table(directory / "table.md", current, spec, plan),
                       plot=_plot(directory / "metrics.png", current, spec, plan))


def _plan(spec, model_description):
    """The worker's settings: the spec's plus the FMU's tip and pointing outputs and period."""
    outputs = output_names(model_description)
    pointing = POINTING_OUTPUT in outputs
    if spec.pointing_at_orbits is not None and not pointing:
        raise ConfigError(f"needs a pointing block in {spec.config} (its FMU has no {POINTING_OUTPUT} output)",
                          path=spec.path, field="metrics.pointing_at_orbits")
    return _PointPlan(axes=spec.axes, controller=spec.controller, duration_orbits=spec.duration_orbits,
                      period=start_value(model_description, "orbit.period"), settling=spec.settling,
                      pointing_at_orbits=spec.pointing_at_orbits, solver=spec.solver,
                      tips=tuple(name for name in outputs if name.endswith(TIP_SUFFIXES)), pointing=pointing)


#: Dask's settings for the processes of the local cluster. Each worker process samples its own stack
#: every 10 ms (the profiler), wakes its event loop every 20 ms (the tick) and measures itself every
#: 100 ms (the nanny's memory monitor) and 500 ms (the system monitor); with as many workers as cores
#: that time is taken from the other worker's points, and none of it serves a sweep (there is no
#: dashboard). The benchmark's sweep (16 insat2 points; python -m orbiflex.benchmark), 2 / 1 workers
#: in two runs each: 1.76x and 1.72x with Dask's defaults, 1.83x and 1.79x with these.
_QUIET_PROCESSES = {"distributed.worker.profile.enabled": False, "distributed.admin.tick.interval": "1s",
                    "distributed.worker.memory.monitor-interval": "1s",
                    "distributed.admin.system-monitor.interval": "2s"}


def local_cluster(workers):
    """A Dask cluster on this machine: ``workers`` worker processes of one thread each, no dashboard,
    no logs, none of the processes' own monitors that would compete with the points for the cores
    (:data:`_QUIET_PROCESSES`)."""
    import dask
    from dask.distributed import LocalCluster

    with dask.config.set(_QUIET_PROCESSES):
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                            silence_logs=logging.CRITICAL)


def _evaluate_with_dask(fmu, plan, points, *, workers, scheduler):
    """Yield the rows of ``points`` as Dask finishes them (a local cluster unless ``scheduler``).

    One point per worker thread at a time, the next one chosen when one finishes, dearest expected
    first (:class:`.schedule.CostOrder`, from the CPU seconds of the points finished so far), so
    that no dear point is left to run alone at the end.
    """
    if not points:
        return
    from dask.distributed import Client, as_completed

    with contextlib.ExitStack() as stack:
        if scheduler is None:
            cluster = stack.enter_context(local_cluster(workers or os.cpu_count()))
            client = stack.enter_context(Client(cluster))
        else:
            client = stack.enter_context(Client(scheduler))
        shipped = _FmuPayload.of(fmu)
        payload = client.scatter(shipped, broadcast=True)
        stack.callback(client.run, _remove_shipped, shipped.directory().name)
        order = CostOrder(plan.axes, points)
        running = {}
        finished = as_completed()

        def hand_out():
            """Submit points until every worker thread has one (one at least: workers may join later)."""
            threads = max(1, sum(client.nthreads().values()))
            while order and len(running) < threads:
                point = order.pop()
                future = client.submit(_evaluate_shipped, payload, plan, point, pure=False)
                running[future] = point
                finished.add(future)

        hand_out()
        for future in finished:
            point = running.pop(future)
            try:
                row, seconds = future.result()
                order.record(point, seconds)
            except Exception as error:  # noqa: BLE001 -- a lost worker fails its point, not the sweep
                row = {**dict(zip((axis.name for axis in plan.axes), point)), **_failed(plan, error)}
            hand_out()   # before the caller writes the row: no worker waits for it
            yield row


@dataclass(frozen=True)
class _FmuPayload:
    """The FMU as sent once to every worker (which need not share this file system): its entries
    but the sources (a worker runs the binaries), stored uncompressed, since every point unpacks
    it again (:class:`orbiflex.fmu.plant.FmuInstance`): copying ~5 MB of binaries costs a fifth
    of inflating them."""

    name: str
    data: bytes
    digest: str

    @classmethod
    def of(cls, path):
        """The payload of an FMU file."""
        buffer = io.BytesIO()
        with zipfile.ZipFile(path) as fmu, zipfile.ZipFile(buffer, "w", zipfile.ZIP_STORED) as payload:
            for entry in fmu.infolist():
                if not entry.filename.startswith("sources/"):
                    payload.writestr(entry.filename, fmu.read(entry), compress_type=zipfile.ZIP_STORED)
        data = buffer.getvalue()
        return cls(name=Path(path).name, data=data, digest=hashlib.sha256(data).hexdigest()[:16])

    def directory(self):
        """Where a worker keeps its copy: a directory of this machine's temporary files."""
        return Path(tempfile.gettempdir()) / f"orbiflex-sweep-{self.digest}"

    def path(self):
        """The FMU as a file on this machine (written once per content, atomically)."""
        target = self.directory() / self.name
        if not target.exists():
            target.parent.mkdir(parents=True, exist_ok=True)
            partial = target.with_name(f"{self.name}.{os.getpid()}.partial")
            partial.write_bytes(self.data)
            partial.replace(target)
        return target


def _remove_shipped(name):
    """Remove a worker's copy of the shipped FMU (run on every worker when the sweep ends)."""
    shutil.rmtree(Path(tempfile.gettempdir()) / name, ignore_errors=True)


def _evaluate_shipped(payload, plan, point):
    """:func:`evaluate_point` on a Dask worker, from the shipped FMU; the row and the CPU seconds it took."""
    start = time.thread_time()
    row = evaluate_point(payload.path(), plan, point)
    return row, time.thread_time() - start


# --------------------------------------------------------------------------
# results.csv, table.md, metrics.png


def _key(values):
    """A point's key: its axis values, exactly."""
    return tuple(repr(float(value)) for value in values)


def _read_results(path, spec):
    """The rows of an existing ``results.csv`` by point key, refusing rows of another spec."""
    if not path.exists():
        return {}
    with path.open(newline="", encoding="utf-8") as stream:
        rows = list(csv.DictReader(stream))
    stale = {row.get("spec_hash") for row in rows} - {spec.spec_hash()}
    if stale:
        raise SweepError(f"{path} holds results of a different sweep spec{_spec_changes(path.parent, spec)}; "
                         "write to another output directory (--out) or delete it")
    names = [axis.name for axis in spec.axes]
    parsed = {}
    for row in rows:
        row = {name: value if name in _BOOKKEEPING else float(value) for name, value in row.items()}
        parsed[_key(row[name] for name in names)] = row
    return parsed


def _spec_changes(directory, spec):
    """``: what changed ...`` from the stored ``spec.json``, or nothing if it is missing."""
    try:
        old = json.loads((directory / "spec.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return ""
    new = json.loads(json.dumps(spec.invariant()))
    changes = [f"{key} {old.get(key)!r} -> {new.get(key)!r}" for key in sorted(set(old) | set(new))
               if old.get(key) != new.get(key)]
    return f" ({'; '.join(changes)})" if changes else ""


def _write_results(path, rows, columns):
    """Write every row to ``path`` atomically (a temporary file renamed over it), in key order."""
    partial = path.with_name(path.name + ".partial")
    with partial.open("w", newline="", encoding="utf-8") as stream:
        writer = csv.DictWriter(stream, fieldnames=columns)
        writer.writeheader()
        for key in sorted(rows, key=lambda k: tuple(map(float, k))):
            writer.writerow({name: value if name in _BOOKKEEPING else repr(float(value))
                             for name, value in rows[key].items()})
        stream.flush()
        os.fsync(stream.fileno())
    partial.replace(path)


def _write_table(path, rows, spec, plan):
    """The current grid's rows as a Markdown table (4 significant digits)."""

    header = [_label(axis) for axis in spec.axes] + plan.columns() + ["status"]
    lines = [f"# Sweep {spec.path.stem}: {spec.description}".rstrip(": "), "",
             f"{spec.config}, {spec.duration_orbits:g} orbit(s), controller {spec.controller['type']}, "
             f"settling band {spec.settling[0]} {spec.settling[1]:g}", "",
             "| " + " | ".join(map(markdown_cell, header)) + " |", "|" + "---|" * len(header)]
    for row in rows:
        cells = [f"{row[axis.name]:.6g}" for axis in spec.axes] + [f"{row[name]:.4g}" for name in plan.columns()]
        status = row["status"] if row["status"] == STATUS_OK else f"{row['status']}: {row['error']}"
        lines.append("| " + " | ".join(map(markdown_cell, cells + [status])) + " |")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _plot(path, rows, spec, plan):
    """Every metric against the grid: curves (one axis, or the first with one per combination of
    the others) or heat maps (two axes); failed points are gaps."""
    columns = plan.columns()
    count = len(columns)
    ncols = min(_PLOT_COLUMNS, count)
    nrows = math.ceil(count / ncols)
    width, height = _PANEL_SIZE[0] * ncols, _PANEL_SIZE[1] * nrows
    left, right, bottom, top = _PANEL_MARGINS
    figure, panels = plt.subplots(nrows, ncols, figsize=(width, height), squeeze=False, gridspec_kw=dict(
        left=left / width, right=1 - right / width, bottom=bottom / height, top=1 - top / height,
        wspace=_PANEL_GAPS[0], hspace=_PANEL_GAPS[1]))
    first = spec.axes[0]
    for ax, column in zip(panels.flat, columns):
        values = np.array([row[column] for row in rows])
        if len(spec.axes) == 2:
            _heat_map(figure, ax, values.reshape(len(first.values), len(spec.axes[1].values)), spec.axes)
        else:
            others = len(values) // len(first.values)
            for j, curve in enumerate(values.reshape(len(first.values), others).T):
                combination = spec.points()[j][1:]
                name = ", ".join(f"{a.key}={v:.4g}" for a, v in zip(spec.axes[1:], combination))
                ax.plot(first.values, curve, "o-", label=name or None)
            if min(first.values) > 0 and max(first.values) >= 10 * min(first.values):
                ax.set_xscale("log")
            ax.set_xlabel(_label(first))
            if len(spec.axes) > 2:
                ax.legend(fontsize="x-small")
            ax.grid(True, alpha=0.3)
        ax.set_title(column, fontsize="small")
    for ax in list(panels.flat)[count:]:
        ax.set_visible(False)
    figure.suptitle(f"{spec.path.stem}: {spec.config.name}, {spec.controller['type']}, "
                    f"{spec.duration_orbits:g} orbit(s)")
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path


def _label(axis):
    """An axis's name with its unit in brackets (none for a dimensionless one)."""
    return f"{axis.name} [{axis.unit}]" if axis.unit else axis.name


def _heat_map(figure, ax, grid, axes):
    """One metric over two axes (rows: the first axis), cells annotated on small grids (n/a: NaN)."""
    masked = np.ma.masked_invalid(grid)
    image = ax.imshow(masked, origin="lower", aspect="auto", cmap="viridis")
    if masked.count():
        figure.colorbar(image, ax=ax)
    ax.set_yticks(range(len(axes[0].values)), [f"{v:.4g}" for v in axes[0].values])
    ax.set_xticks(range(len(axes[1].values)), [f"{v:.4g}" for v in axes[1].values], rotation=45)
    ax.set_ylabel(_label(axes[0]), fontsize="small")
    ax.set_xlabel(_label(axes[1]), fontsize="small")
    if grid.size <= _ANNOTATE_MAX_CELLS:
        for (i, j), value in np.ndenumerate(grid):
            # Viridis grows lighter with the value: white text on its darker half, black on its lighter
            # half and on a gap (no box behind the text: drawing 160 of them took a third of the plot).
            dark = not math.isnan(value) and image.norm(value) < 0.5
            ax.text(j, i, "n/a" if math.isnan(value) else f"{value:.3g}", ha="center", va="center",
                    fontsize="x-small", color="white" if dark else "black")
