"""Simulate an orbiflex FMU with fmpy, and write its result.

The FMU is FMI 2.0 Model Exchange and Co-Simulation (DESIGN §1).
:func:`simulate` runs it as Model Exchange, integrated by fmpy's SUNDIALS
CVode (or forward Euler); :func:`simulate_cs` as Co-Simulation, integrated
by the FMU's own CVODE (fmu_src/cosimulation.hpp) between communication
points.  Both run for a number of orbits, after checking every name and
value they are given, and turn every fmpy, CVode or FMU failure into a
:class:`~orbiflex.errors.SimulationError` that says what went wrong, when,
and how to fix it.

Everything here is in SI units, the FMU's units (DESIGN §3);
:func:`parse_assignments` accepts ``deg`` and ``deg/s`` on the command line
and converts them.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import sys
import warnings
from pathlib import Path

import numpy as np

from ..errors import SimulationError
from ..fmu.model_description import (continuous_state_names, load_model_description, output_names, resolve_fmu,
                                      settable_names, start_value, variable_units)

__all__ = [
    "UNIT_SUFFIXES",
    "parse_assignments",
    "markdown_cell",
    "result_to_csv",
    "simulate",
    "simulate_cs",
]

#: Unit suffixes :func:`parse_assignments` accepts: suffix -> (SI unit, factor to SI).
UNIT_SUFFIXES = {
    "deg": ("rad", math.pi / 180.0),
    "deg/s": ("rad/s", math.pi / 180.0),
    "rad": ("rad", 1.0),
    "rad/s": ("rad/s", 1.0),
}

SOLVERS = ("CVode", "Euler")

#: fmpy's CVode takes at most this many internal steps per output interval.
CVODE_MAX_STEPS_PER_INTERVAL = 500
#: Show a progress bar when a run has more output intervals than this.
PROGRESS_MIN_INTERVALS = 100
#: The default output interval is at most this fraction of the stop time.
MAX_INTERVAL_FRACTION = 0.1

_FMI_STATUS_LABELS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")
_FMI_WARNING = 1
_CVODE_TIME = re.compile(r"[Aa]t t\s*=\s*([-+0-9.eE]+)")
# fmpy: "CVode error (code -1) in module CVode, function /path/cvode.c: At t = 2.3, mxstep steps taken ..."
_CVODE_ERROR = re.compile(r"CVode error \(code (-?\d+)\) in module \S+, function [^:]*: (.*)", re.DOTALL)


# --------------------------------------------------------------------------
# Names


def _check_names(names, *, known, what, model_name):
    """Raise a SimulationError for the first of ``names`` that is not in ``known``, naming the closest ones."""
    known_set = set(known)
    for name in names:
        if name in known_set:
            continue
        nearest = difflib.get_close_matches(name, known, n=5, cutoff=0.6)
        hint = (f"closest names: {', '.join(nearest)}" if nearest
                else "`orbiflex info MODEL` lists the variables")
        raise SimulationError(f"{model_name} has no {what} {name!r} ({hint})")


# --------------------------------------------------------------------------
# Command-line assignments


def parse_assignments(assignments, *, units=None):
    """Parse ``NAME=VALUE`` texts (the CLI's ``--set``) into start values in SI units.

    Parameters
    ----------
    assignments : iterable of str
        Texts such as ``"orbit.eccentricity=0.1"``, ``"pitch=1deg"``,
        ``"roll_rate=0.01 deg/s"``.  A value is a number in SI units,
        optionally followed by one of :data:`UNIT_SUFFIXES` (``deg``,
        ``deg/s``, or explicitly ``rad``, ``rad/s``), which is converted to SI.
    units : mapping of str to str, optional
        The model's units (:func:`variable_units`).  When given, a unit
        suffix must match the unit of the variable it is applied to
        (``pitch_rate=1deg`` is refused).  Names it does not hold are left
        for :func:`simulate` to report.

    Returns
    -------
    dict of str to float
        ``name -> value`` in SI units, in the order given.

    Raises
    ------
    SimulationError
        A text is not ``NAME=VALUE``, the value is not a finite number, the
        unit suffix is unknown or does not fit the variable, or a name is
        assigned twice; the message quotes the offending text.
    """
    values = {}
    for text in assignments:
        name, separator, value_text = text.partition("=")
        name = name.strip()
        if not separator or not name or not value_text.strip():
            raise SimulationError(f"--set {text!r}: expected NAME=VALUE, e.g. pitch=1deg or orbit.eccentricity=0.1")
        if name in values:
            raise SimulationError(f"--set {text!r}: {name} is assigned more than once")
        value, suffix = _parse_quantity(value_text, text=text)
        if suffix is not None:
            si_unit, factor = UNIT_SUFFIXES[suffix]
            if units is not None and name in units and units[name] != si_unit:
                unit = units[name] or "dimensionless"
                raise SimulationError(f"--set {text!r}: {name} is in {unit}; the suffix {suffix!r} is for {si_unit}")
            value *= factor
        values[name] = value
    return values


def _parse_quantity(value_text, *, text):
    """Split ``"1.5deg"`` into ``(1.5, "deg")`` (suffix ``None`` when there is none)."""
    stripped = value_text.strip()
    number_text, suffix = stripped, None
    for candidate in sorted(UNIT_SUFFIXES, key=len, reverse=True):  # 'deg/s' before 'deg'
        if stripped.endswith(candidate):
            number_text, suffix = stripped[: -len(candidate)].strip(), candidate
            break
    try:
        value = float(number_text)
    except ValueError:
        known = ", ".join(UNIT_SUFFIXES)
        raise SimulationError(f"--set {text!r}: {value_text.strip()!r} is not a number in SI units "
                              f"(optionally followed by one of: {known})") from None
    if not math.isfinite(value):
        raise SimulationError(f"--set {text!r}: the value must be finite (got {value_text.strip()!r})")
    return value, suffix


# --------------------------------------------------------------------------
# Simulation


def simulate(model, *, orbits=1.0, start_values=None, outputs=None, rtol=1e-8, output_interval=None,
             solver="CVode", step_size=None, progress=True, input=None):  # noqa: A002 -- fmpy's name
    """Simulate a spacecraft FMU for a number of orbits.

    Parameters
    ----------
    model : str or os.PathLike
        An ``.fmu`` file, or a YAML configuration that is built first
        (into ``build/fmus/<stem>.fmu``).
    orbits : float, optional
        Simulated time in orbital periods: the stop time is
        ``orbits * orbit.period`` (the period of ``start_values`` if it sets
        one, else the FMU's).
    start_values : mapping of str to float, optional
        Start values of states, parameters or inputs, in SI units
        (e.g. ``{"pitch": 0.01, "orbit.eccentricity": 0.1}``).
    outputs : sequence of str, optional
        Variables to record; default all continuous states and all outputs.
    rtol : float, optional
        Relative tolerance of CVode (absolute tolerances are ``rtol`` times
        the states' nominal values).
    output_interval : float, optional
        Interval of the recorded samples [s]; default the FMU's
        DefaultExperiment stepSize, at most a tenth of the stop time.  CVode
        may take at most 500 internal steps per interval.
    solver : {"CVode", "Euler"}, optional
        Variable-step BDF (CVode) or fixed-step forward Euler.
    step_size : float, optional
        Fixed step of the Euler solver [s]; required for, and only for,
        ``solver="Euler"``, and ``output_interval`` must be a multiple of it.
    progress : bool, optional
        Show a progress bar over simulated time on stderr when the run has
        more than 100 output intervals (it appears after one second of
        wall time, so quick runs stay silent).
    input : numpy.ndarray, optional
        Input signals for fmpy: a structured array with a ``time`` field
        and one field per input (``Q_pitch``, ``torque_x`` ...) in N.m.

    Returns
    -------
    fmpy.simulation.SimulationResult
        A structured numpy array with a ``time`` field and one field per
        recorded variable; its ``modelDescription`` attribute is the FMU's.

    Raises
    ------
    SimulationError
        An argument, a start value name or value is invalid (the message
        names it and the closest variable names), or the integration failed
        (the message says what, at which simulated time, and how to fix it).
    ConfigError, BuildError
        ``model`` is a configuration that cannot be built.
    """
    experiment = _Experiment(model, orbits=orbits, start_values=start_values, outputs=outputs, rtol=rtol,
                             output_interval=output_interval, input=input)
    _check_solver(solver, step_size=step_size, output_interval=experiment.output_interval)
    return experiment.run("ModelExchange", progress=progress, solver=solver, step_size=step_size)


def simulate_cs(model, *, orbits=1.0, start_values=None, outputs=None, rtol=1e-8, communication_step=None,
                progress=True, input=None):  # noqa: A002 -- fmpy's name
    """Simulate a spacecraft FMU as Co-Simulation for a number of orbits.

    The FMU integrates itself with its embedded SUNDIALS CVODE between
    communication points (fmu_src/cosimulation.hpp); fmpy samples the
    variables at every communication point and holds the inputs over each
    step.  The arguments are those of :func:`simulate`, but for:

    Parameters
    ----------
    rtol : float, optional
        Relative tolerance of the FMU's CVODE, passed in fmi2SetupExperiment
        (absolute tolerances are ``rtol`` times the states' nominal values,
        as in :func:`simulate`).
    communication_step : float, optional
        Communication step [s], also the interval of the recorded samples;
        default the FMU's DefaultExperiment stepSize, at most a tenth of the
        stop time.  Any step works: the FMU takes as many internal steps as
        it needs.

    Returns
    -------
    fmpy.simulation.SimulationResult
        As :func:`simulate`.

    Raises
    ------
    SimulationError
        An argument, a start value name or value is invalid, or a step
        failed (the message has the FMU's own, with the simulated time).
    ConfigError, BuildError
        ``model`` is a configuration that cannot be built.
    """
    experiment = _Experiment(model, orbits=orbits, start_values=start_values, outputs=outputs, rtol=rtol,
                             output_interval=communication_step, input=input)
    return experiment.run("CoSimulation", progress=progress)


class _Experiment:
    """The checked arguments of one run of an FMU, and the run itself (:func:`simulate`, :func:`simulate_cs`)."""

    def __init__(self, model, *, orbits, start_values, outputs, rtol, output_interval, input):  # noqa: A002
        fmu = resolve_fmu(model)
        model_description = load_model_description(fmu)
        model_name = model_description.modelName
        start_values = dict(start_values or {})
        _check_start_values(start_values, model_description=model_description)
        recorded = list(outputs) if outputs is not None else (
            continuous_state_names(model_description) + output_names(model_description))
        recordable = [variable.name for variable in model_description.modelVariables]
        _check_names(recorded, known=recordable, what="variable to record", model_name=model_name)
        if input is not None:
            _check_input(input, model_description=model_description)

        _check_positive(orbits, name="orbits")
        _check_positive(rtol, name="rtol")
        period = start_values.get("orbit.period", start_value(model_description, "orbit.period"))
        _check_positive(period, name="orbit.period")
        experiment = model_description.defaultExperiment
        # FMI 2.0: a missing DefaultExperiment startTime means 0.
        start_time = float(experiment.startTime) if experiment is not None and experiment.startTime else 0.0
        duration = orbits * period
        if output_interval is None:
            if experiment is None or experiment.stepSize is None:
                raise SimulationError(f"{model_name} recommends no output interval (DefaultExperiment stepSize): "
                                      "pass output_interval")
            output_interval = min(float(experiment.stepSize), MAX_INTERVAL_FRACTION * duration)
        _check_positive(output_interval, name="output_interval")
        self.fmu, self.model_name, self.start_values, self.recorded, self.input = \
            fmu, model_name, start_values, recorded, input
        self.rtol, self.period, self.output_interval = rtol, period, output_interval
        self.start_time, self.stop_time, self.duration = start_time, start_time + duration, duration

    def run(self, fmi_type, *, progress, **solver):
        """Simulate with fmpy as ``fmi_type``; ``solver`` holds fmpy's solver arguments (Model Exchange)."""
        log = _FmuLog()
        tracker = _ProgressTracker(start_time=self.start_time, stop_time=self.stop_time,
                                   show=progress and self.duration > PROGRESS_MIN_INTERVALS * self.output_interval)
        from fmpy import simulate_fmu

        try:
            result = simulate_fmu(
                os.fspath(self.fmu), start_time=self.start_time, stop_time=self.stop_time,
                relative_tolerance=self.rtol, output_interval=self.output_interval, start_values=self.start_values,
                output=self.recorded, input=self.input, fmi_type=fmi_type, logger=log.callback,
                step_finished=tracker.step_finished, **solver,
            )
        except Exception as exc:  # fmpy raises plain Exception, RuntimeError (CVode) and FMICallException
            raise _simulation_failure(exc, model_name=self.model_name, time=tracker.time, stop_time=self.stop_time,
                                      period=self.period, output_interval=self.output_interval, log=log) from exc
        finally:
            tracker.close()
        for message in log.messages:
            warnings.warn(f"{self.model_name}: {message}", RuntimeWarning, stacklevel=3)
        return result


def _check_positive(value, *, name):
    """Refuse a value that is not a finite number > 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
            or not math.isfinite(value) or value <= 0:
        raise SimulationError(f"{name} must be a finite number > 0 (got {value!r})")


def _check_start_values(start_values, *, model_description):
    """Check that every start value names a settable variable and is a finite number."""
    model_name = model_description.modelName
    settable = settable_names(model_description)
    unsettable = {variable.name: variable.causality for variable in model_description.modelVariables
                  if variable.start is None}
    for name, value in start_values.items():
        if name in unsettable:
            raise SimulationError(f"{model_name}: {name} (causality {unsettable[name]}) has no start value "
                                  "and cannot be set; set states, parameters or inputs")
        _check_names([name], known=settable, what="state, parameter or input", model_name=model_name)
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise SimulationError(f"start value of {name} must be a number in SI units (got {value!r})")
        if not math.isfinite(value):
            raise SimulationError(f"start value of {name} must be finite (got {value!r})")


def _check_input(signals, *, model_description):
    """Check that an input array has a ``time`` field and that its other fields are inputs."""
    names = signals.dtype.names
    if not names or names[0] != "time":
        raise SimulationError(f"input must be a structured array whose first field is 'time' (got fields {names})")
    inputs = [variable.name for variable in model_description.modelVariables if variable.causality == "input"]
    _check_names(names[1:], known=inputs, what="input", model_name=model_description.modelName)


def _check_solver(solver, *, step_size, output_interval):
    """Check the solver and its step size."""
    if solver not in SOLVERS:
        raise SimulationError(f"solver must be one of {', '.join(SOLVERS)} (got {solver!r})")
    if solver == "CVode":
        if step_size is not None:
            raise SimulationError("step_size is the fixed step of the Euler solver; CVode chooses its own "
                                  "steps (set rtol or output_interval instead)")
        return
    if step_size is None:
        raise SimulationError(f"solver 'Euler' needs step_size, a fixed step that divides the output interval "
                              f"({output_interval:g} s)")
    _check_positive(step_size, name="step_size")
    ratio = output_interval / step_size
    if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6 * ratio:
        raise SimulationError(f"output interval {output_interval:g} s must be a multiple of the Euler step "
                              f"size {step_size:g} s")


class _FmuLog:
    """Collects the FMU's warning and error messages (fmpy's ``logger`` callback)."""

    def __init__(self):
        self.messages = []

    def callback(self, component, instance_name, status, category, message):
        """fmi2CallbackLogger: keep messages of status WARNING and worse."""
        if status >= _FMI_WARNING:
            label = _FMI_STATUS_LABELS[status] if status < len(_FMI_STATUS_LABELS) else str(status)
            self.messages.append(f"[{label}] {message.decode('utf-8', errors='replace')}")


class _ProgressTracker:
    """Remembers the simulated time reached and drives an optional tqdm bar (fmpy's ``step_finished``).

    The bar appears only once the run has taken a second of wall time, so
    short runs print nothing.
    """

    def __init__(self, *, start_time, stop_time, show):
        self.time = start_time
        self._bar = None
        if show:
            from tqdm import tqdm

            self._bar = tqdm(total=stop_time - start_time, unit="s", file=sys.stderr, desc="simulating",
                             delay=1.0, mininterval=0.5,
                             bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} s simulated [{elapsed}<{remaining}]")

    def step_finished(self, time, recorder):
        """Record ``time``; return True to continue the simulation."""
        if self._bar is not None:
            self._bar.update(time - self.time)
        self.time = time
        return True

    def close(self):
        """Close the bar, if any."""
        if self._bar is not None:
            self._bar.close()


def _simulation_failure(exc, *, model_name, time, stop_time, period, output_interval, log):
    """A SimulationError saying what failed, when, and how to fix it."""
    cause = str(exc).strip() or type(exc).__name__
    cvode = _CVODE_ERROR.match(cause)
    if cvode:
        cause = f"CVode error {cvode.group(1)}: {cvode.group(2).strip()}"
    cause = cause.rstrip(".")
    match = _CVODE_TIME.search(cause)
    failed_at = float(match.group(1)) if match else time
    when = (f"at t = {failed_at:.6g} s (orbit {failed_at / period:.4g} of {stop_time / period:.4g})"
            if failed_at > 0 else "during initialization")
    lowered = cause.lower()
    if "mxstep" in lowered or "too much work" in lowered:
        fix = (f"CVode needed more than {CVODE_MAX_STEPS_PER_INTERVAL} internal steps within one output "
               f"interval of {output_interval:.4g} s: the fastest modes are too stiff for it; use a smaller "
               f"output interval (e.g. {output_interval / 10:.3g} s: output_interval=, CLI --output-interval), "
               "or check the start values for a diverging motion")
    elif "error test" in lowered or "convergence" in lowered or "corrector" in lowered:
        fix = ("the solution varies too fast for the solver, or diverges: check the start values and "
               "parameters (e.g. an initial deflection far beyond the linear range), or use a smaller output "
               "interval")
    elif "output_interval must be a multiple" in lowered:
        fix = "choose an output interval that is a multiple of the Euler step size"
    elif failed_at == 0 or "initialization" in lowered:
        fix = "the FMU rejected its start values or parameters; correct the value it names"
    else:
        fix = "check the start values and parameters, or use a smaller output interval"
    fmu_messages = f"; the FMU reported: {' '.join(log.messages)}" if log.messages else ""
    return SimulationError(f"simulation of {model_name} failed {when}: {cause}{fmu_messages}. To fix: {fix}.")


# --------------------------------------------------------------------------
# Results


def result_to_csv(result, path, *, model_description=None):
    """Write a simulation result as CSV: a header of names, a comment line of units, the samples.

    Parameters
    ----------
    result : numpy.ndarray
        A structured array from :func:`simulate` (or fmpy).
    path : str or os.PathLike
        The CSV file to write; missing parent directories are created.
    model_description : fmpy.model_description.ModelDescription, optional
        Where the units come from; default ``result.modelDescription``,
        which :func:`simulate` results carry.

    Notes
    -----
    The first line holds the column names, the second is ``# `` followed by
    each column's unit (``-`` when dimensionless), e.g.::

        time,pitch,roll,...
        # s,rad,rad,...
        0,0.0174532925199433,0,...

    ``numpy.genfromtxt(path, delimiter=",", names=True, deletechars="")`` and
    ``pandas.read_csv(path, comment="#")`` read it back.  Values are written
    with 17 significant digits, so they round-trip exactly.

    Raises
    ------
    SimulationError
        The result carries no model description and none is given, or a
        column is not a variable of the model.
    """
    model_description = model_description if model_description is not None else getattr(
        result, "modelDescription", None)
    if model_description is None:
        raise SimulationError("result_to_csv needs the model description for the units: pass "
                              "model_description= (results of orbiflex.simulate carry it)")
    names = list(result.dtype.names)
    units = variable_units(model_description)
    units["time"] = "s"
    _check_names(names, known=list(units), what="variable", model_name=model_description.modelName)
    destination = Path(path)
    destination.parent.mkdir(parents=True, exist_ok=True)
    columns = np.column_stack([np.asarray(result[name], dtype=float) for name in names])
    with destination.open("w", encoding="utf-8") as stream:
        stream.write(",".join(names) + "\n")
        stream.write("# " + ",".join(units[name] or "-" for name in names) + "\n")
        np.savetxt(stream, columns, delimiter=",", fmt="%.17g")
    return destination


def markdown_cell(text):
    """A Markdown table cell with its pipes escaped (``max |tip|`` would otherwise split the cell)."""
    return text.replace("|", "\\|")
