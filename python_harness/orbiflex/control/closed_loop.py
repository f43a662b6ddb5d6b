"""Closed-loop simulation: an orbiflex plant FMU driven by a Python controller.

The plant is integrated as ``x_dot = f(t, x, u)`` through
:class:`orbiflex.fmu.PlantFunction` with scipy's ``solve_ivp``; the controller
is any callable ``u = controller(t, x, plant)`` returning a dict
``{input name: value}`` (generalized torques ``Q_pitch``, ``Q_roll``,
``Q_yaw`` on the Euler angles and body-frame torques ``torque_x/y/z``, N m).
Inputs the controller does not return are zero.

The controller may read the reduced librational dynamics of Eq. 5.8a,
``M~ q_r_dd + F~ = Q_r``, with :func:`reduced_dynamics`; that is what the
feedback linearization of thesis §5.2-5.4 needs (see
:mod:`orbiflex.control.designs`).
"""
from __future__ import annotations

import contextlib
import copy
import math
import sys

import numpy as np
from scipy.integrate import solve_ivp
from tqdm import tqdm

from ..errors import SimulationError
from ..fmu.plant import PlantFunction
from ..fmu.master import SampledLoop
from ..fmu.slave import Slave
from .loop_blocks import ControllerFmu, as_block

__all__ = ["simulate_closed_loop", "simulate_cosimulation_loop", "reduced_dynamics", "REDUCED_MASS_NAMES", "REDUCED_FORCE_NAMES"]

#: Output names of the reduced mass matrix M~ (row-major) of Eq. 5.8a.
REDUCED_MASS_NAMES = tuple(f"flt.M_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3))
#: Output names of the reduced force vector F~ of Eq. 5.8a.
REDUCED_FORCE_NAMES = ("flt.F_1", "flt.F_2", "flt.F_3")


def reduced_dynamics(plant, t, x):
    """The reduced librational dynamics ``M~ q_r_dd + F~ = Q_r`` (Eq. 5.8a) at a state.

    Parameters
    ----------
    plant : PlantFunction
        The plant.
    t : float
        Time [s].
    x : array_like
        Full state vector, in ``plant.state_names`` order.

    Returns
    -------
    M : ndarray, shape (3, 3)
        Reduced mass matrix M~ = M_rr - M_rf M_ff^-1 M_fr [kg m^2] (pitch, roll, yaw).
    F : ndarray, shape (3,)
        Reduced force vector F~ [N m], with every input at zero.

    Notes
    -----
    Evaluates the plant once with zero inputs; the outputs do not depend on
    the inputs (no feedthrough), so this is the M~ and F~ of the state alone.
    """
    plant.derivatives(x, t=t, inputs=_zero_inputs(plant))
    M = plant.get(REDUCED_MASS_NAMES).reshape(3, 3)
    F = plant.get(REDUCED_FORCE_NAMES)
    return M, F


def simulate_closed_loop(fmu_path, controller, *, t_end, method="LSODA", rtol=1e-10, atol=None,
                         parameters=None, x0=None, sample_time=None, record=(), max_step=None, progress=False,
                         interface="me"):
    """Integrate an orbiflex plant FMU under feedback.

    Parameters
    ----------
    fmu_path : path-like
        The plant FMU (Model Exchange).
    controller : controller or list of controllers
        Each a Python callable ``controller(t, x, plant) -> dict`` of input
        name to value (SI; it may call :func:`reduced_dynamics`), a
        python-control system (``StateSpace``, ``TransferFunction``,
        ``NonlinearIOSystem``; continuous or discrete), a
        :class:`orbiflex.control.loop_blocks.LinearController` or a
        :class:`orbiflex.control.loop_blocks.ControllerFmu` (see
        :mod:`orbiflex.control.loop_blocks`). Plant inputs no controller sets are
        zero; two controllers may not set the same input.
    t_end : float
        End time [s]; the run starts at t = 0.
    method : str, optional
        ``solve_ivp`` method: ``"LSODA"`` (default), or ``"Radau"`` / ``"BDF"``
        for stiff flexible plants, or ``"DOP853"`` / ``"RK45"``.
    rtol : float, optional
        Relative integration tolerance.
    atol : float or array_like, optional
        Absolute tolerance; default ``rtol`` times each state's nominal value.
    parameters : dict, optional
        FMU parameter values (SI) applied before initialization.
    x0 : array_like, optional
        Initial plant state; default the FMU's initial state (from the configuration).
    sample_time : float, optional
        With a value, callables and controller FMUs are evaluated at
        t = k * sample_time and held (zero-order hold), the plant being
        integrated piecewise between samples; without, they are evaluated
        continuously. Discrete python-control systems use their own dt.
    record : sequence of str, optional
        Plant output names to record at the output times.
    max_step : float, optional
        Largest integration step (passed to ``solve_ivp``).
    progress : bool, optional
        Show a progress bar on stderr once the run has taken a second.
    interface : {"me", "cs"}, optional
        ``"me"`` (default): the plant's Model Exchange interface integrated by ``solve_ivp``, as
        above. ``"cs"``: a co-simulation of sampled controller FMUs, as an FMI master runs it
        (:func:`simulate_cosimulation_loop`); ``method``, ``atol``, ``max_step`` and ``x0``
        belong to the ME path and are refused.

    Returns
    -------
    dict
        ``"time"`` (ndarray), ``"states"``, ``"inputs"`` and ``"outputs"``
        (dicts of name to ndarray, aligned with ``"time"``). Every plant input
        appears in ``"inputs"``, the ones no controller sets as zeros.

    Raises
    ------
    SimulationError
        Before integrating: an unknown variable in a connection or a record,
        an input set twice, a controller of the wrong kind, a non-finite
        gain, offset or output (checked at t = 0); during: a non-finite
        output or a failed integration.
    """
    t_end = float(t_end)
    if not (math.isfinite(t_end) and t_end > 0):
        raise SimulationError(f"t_end must be a finite time > 0 (got {t_end!r})")
    if sample_time is not None and not (math.isfinite(sample_time) and sample_time > 0):
        raise SimulationError(f"sample_time must be a finite time > 0 (got {sample_time!r})")
    controllers = list(controller) if isinstance(controller, (list, tuple)) else [controller]
    if interface == "cs":
        given = [name for name, value in (("atol", atol), ("max_step", max_step), ("x0", x0)) if value is not None]
        given = ["method"] * (method != "LSODA") + given
        if given:
            raise SimulationError(f"{', '.join(given)} belong(s) to the Model Exchange loop (interface 'me'); "
                                  "the Co-Simulation loop integrates with the plant FMU's own solver at rtol")
        return simulate_cosimulation_loop(fmu_path, controllers, t_end=t_end, rtol=rtol, parameters=parameters,
                                          sample_time=sample_time, record=record, progress=progress)
    if interface != "me":
        raise SimulationError(f"interface must be 'me' or 'cs' (got {interface!r})")
    with PlantFunction(fmu_path, parameters=parameters) as plant, contextlib.ExitStack() as stack:
        input_names = plant.input_names
        for name in record:
            plant.vr(name)  # raises SimulationError naming an unknown output
        x_start = plant.x0.copy() if x0 is None else np.asarray(x0, dtype=float).copy()
        if x_start.shape != (plant.nx,):
            raise SimulationError(f"x0 must have {plant.nx} entries ({', '.join(plant.state_names)}), "
                                  f"got shape {x_start.shape}")
        blocks = []
        for c in controllers:
            block = as_block(c, plant, sample_time=sample_time)
            stack.callback(block.close)
            blocks.append(block)
        loop = _Loop(plant, blocks, input_names)
        if progress:
            loop.reached = _progress_bar(stack, t_end)
        z_start = np.concatenate([x_start] + [b.x0 for b in blocks])
        if atol is None:
            atol = rtol * np.concatenate([_state_nominals(plant)] + [np.ones(b.nx) for b in blocks])
        options = dict(method=method, rtol=rtol, atol=atol)
        if max_step is not None:
            options["max_step"] = max_step
        times, states, inputs = loop.integrate(z_start, t_end, options)
        outputs = np.empty((len(times), len(record)))
        if record:
            for k, (t, z) in enumerate(zip(times, states)):
                plant.set(dict(zip(input_names, inputs[k])))
                plant.set_state(z[:plant.nx], t=t)
                outputs[k] = plant.get(list(record))
        return {
            "time": times,
            "states": {name: states[:, j] for j, name in enumerate(plant.state_names)},
            "inputs": {name: inputs[:, j] for j, name in enumerate(input_names)},
            "outputs": {name: outputs[:, j] for j, name in enumerate(record)},
        }


def simulate_cosimulation_loop(fmu_path, controllers, *, t_end, rtol=1e-10, parameters=None, sample_time=None,
                               record=(), progress=False):
    """The plant and its controller FMUs coupled as an FMI Co-Simulation master couples them.

    The plant's Co-Simulation interface integrates it with its own CVODE at ``rtol``
    (fmu_src/cosimulation.hpp) from one communication point to the next; each controller
    FMU, at its sample instants t_k = k h (its ``sample_time``, else ``sample_time``), reads the
    plant's values at t_k, gives its outputs, which the plant holds until the controller's next
    sample (a zero-order hold), and is stepped to t_k + h. The ME loop with the same sample
    times integrates the same sampled system.

    Parameters are those of :func:`simulate_closed_loop` (``controllers`` a list of
    :class:`orbiflex.control.loop_blocks.ControllerFmu`). The result has one row per
    communication point (the instants of every controller, and ``t_end``); the inputs of a row
    are those held from it on.
    """
    t_end = float(t_end)
    if not (math.isfinite(t_end) and t_end > 0):
        raise SimulationError(f"t_end must be a finite time > 0 (got {t_end!r})")
    for c in controllers:
        if not isinstance(c, ControllerFmu):
            raise SimulationError(f"the Co-Simulation loop couples controller FMUs (got {type(c).__name__}); "
                                  "run a Python or python-control controller with interface 'me'")
        if c.sample_time is None and sample_time is None:
            raise SimulationError(f"the Co-Simulation loop samples its controllers: give {c.path} a sample_time "
                                  "(or the loop one)")
    if sample_time is not None and not (math.isfinite(sample_time) and sample_time > 0):
        raise SimulationError(f"sample_time must be a finite time > 0 (got {sample_time!r})")
    with Slave(fmu_path, parameters=parameters, tolerance=rtol) as plant, contextlib.ExitStack() as stack:
        blocks = []
        for c in controllers:
            block = copy.copy(c)   # bound per run: the caller's object stays as given
            block.sample_time = block.sample_time or sample_time
            stack.callback(block.close)
            blocks.append(block.bind(plant, instance=Slave))
        _refuse_algebraic_loops(plant, sorted({name for b in blocks for name in b.reads}))
        owner = {}
        for block in blocks:
            for name in block.writes:
                if name in owner:
                    raise SimulationError(f"plant input {name} is set by both {owner[name]} and {block.name}")
                owner[name] = block.name
        reached = _progress_bar(stack, t_end) if progress else None
        points, due = _schedule(blocks, t_end)
        recorded = [plant.vr(n) for n in [*plant.state_names, *record]]
        wiring = [(b.name, b.fmu, b.sample_time, [plant.vr(n) for n in b.reads], b.input_refs, b.output_refs,
                   [plant.input_names.index(n) for n in b.writes]) for b in blocks]
        loop = SampledLoop(plant, recorded, wiring, points, due)
        # in chunks: an interrupt (Ctrl-C) takes effect between two, and the progress bar moves
        chunk = 1024 if reached is None else max(1, min(1024, len(points) // 256))
        for first in range(0, len(points), chunk):
            last = min(first + chunk, len(points))
            loop.run(first, last)
            if reached is not None:
                reached(points[last - 1])
        times, inputs = np.array(points), loop.inputs
        states, outputs = loop.rows[:, :plant.nx], loop.rows[:, plant.nx:]
        return {
            "time": times,
            "states": {name: states[:, j] for j, name in enumerate(plant.state_names)},
            "inputs": {name: inputs[:, j] for j, name in enumerate(plant.input_names)},
            "outputs": {name: outputs[:, j] for j, name in enumerate(record)},
        }


def _schedule(blocks, t_end):
    """The communication points of a Co-Simulation loop (0, every block's instants k h in between,
    merged within rounding, and ``t_end``) and which blocks are due at each (points x blocks,
    bool): those whose sample time the point is a multiple of, none at ``t_end`` (nor within
    rounding of it)."""
    instants = [np.arange(math.ceil(t_end / b.sample_time - 1e-9)) * b.sample_time for b in blocks]
    points = [0.0, *_merged_instants(np.concatenate([np.empty(0), *instants]), t_end), t_end]
    due = np.zeros((len(points), len(blocks)), dtype=bool)
    inner = np.array(points[:-1])
    for j, block in enumerate(blocks):
        due[:-1, j] = _is_multiple(inner, block.sample_time) & ~_same_time(inner, t_end)
    return points, due


def _progress_bar(stack, t_end):
    """A progress bar on stderr, shown once the run has taken a second, closed with ``stack``:
    the function that tells it the simulated time reached."""
    bar = stack.enter_context(tqdm(
        total=t_end, unit="s", file=sys.stderr, desc="simulating", delay=1.0, mininterval=0.5, leave=False,
        bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} s simulated [{elapsed}<{remaining}]"))
    return lambda t: bar.update(max(0.0, min(t, t_end) - bar.n))


class _Loop:
    """The plant and its controllers as one ODE in z = (plant x, the blocks' continuous states)."""

    def __init__(self, plant, blocks, input_names):
        self.plant, self.blocks, self.input_names = plant, blocks, input_names
        self.nx = plant.nx
        reads = sorted({name for b in blocks for name in b.reads})
        _refuse_algebraic_loops(plant, reads)
        self._read = plant.reader([plant.vr(n) for n in reads])
        self._read_index = {b: [reads.index(n) for n in b.reads] for b in blocks}
        self._set_inputs = plant.writer([plant.vr(n) for n in input_names])
        offsets = np.cumsum([self.nx] + [b.nx for b in blocks])
        self._slices = {b: slice(o - b.nx, o) for b, o in zip(blocks, offsets[1:])}
        self.reached = None  # optional callable(t) told the time of every right-hand side (a progress bar)

    def _plant_values(self, t, z):
        self.plant.set_state(z[:self.nx], t=t)  # plant outputs do not depend on its inputs
        return self._read()

    def _outputs(self, block, t, z, values):
        out = block.outputs(t, z[self._slices[block]], values[self._read_index[block]])
        if isinstance(out, dict):
            return _checked_inputs(out, self.input_names, t)
        out = np.asarray(out, dtype=float)
        if out.shape != (len(block.writes),):
            raise SimulationError(f"{block.name} returned {out.shape} values for its {len(block.writes)} outputs "
                                  f"({', '.join(block.writes)})")
        if not np.all(np.isfinite(out)):
            raise SimulationError(f"{block.name} returned non-finite outputs {out} at t = {t:.6g} s")
        return dict(zip(block.writes, out))

    def inputs(self, t, z, held):
        """The full plant input dict at (t, z), sampled blocks at their held values."""
        values = self._plant_values(t, z)
        u = dict.fromkeys(self.input_names, 0.0)
        owner = {}
        for block in self.blocks:
            out = held[block] if block.sample_time is not None else self._outputs(block, t, z, values)
            for name, value in out.items():
                if name in owner:
                    raise SimulationError(f"plant input {name} is set by both {owner[name]} and {block.name}")
                owner[name] = block.name
                u[name] = value
        return u, values

    def rhs(self, t, z, held):
        if self.reached is not None:
            self.reached(t)
        sets = self.plant.state_sets + 1   # inputs() sets the state once
        u, values = self.inputs(t, z, held)
        self._set_inputs([u[n] for n in self.input_names])
        if self.plant.state_sets != sets:   # a callable controller probed other states: back to this one
            self.plant.set_state(z[:self.nx], t=t)
        dz = [self.plant.state_derivatives()]
        for block in self.blocks:
            if block.nx and block.sample_time is None:
                dz.append(block.derivatives(t, z[self._slices[block]], values[self._read_index[block]]))
            elif block.nx:
                dz.append(np.zeros(block.nx))  # discrete states move at the samples only
        return np.concatenate(dz)

    def sample(self, t, z, due, held):
        """At a sample instant t_k: hold u_k = g(x_k, y_k) and advance x_k+1 = f(x_k, y_k) of the blocks due."""
        values = self._plant_values(t, z)
        z = z.copy()
        for block in due:
            s = self._slices[block]
            held[block] = self._outputs(block, t, z, values)
            if block.nx:
                z[s] = block.update(t, z[s], values[self._read_index[block]])
        return z

    def integrate(self, z, t_end, options):
        """Piecewise between the sample instants and the plant's time events (a constant-rate
        deployment's impulses); returns times, states and the plant inputs at them. At a sample
        instant or an event the time appears twice: before and after the jump."""
        sampled = [b for b in self.blocks if b.sample_time is not None]
        pending = _merged_instants([k * b.sample_time for b in sampled
                                    for k in range(1, int(math.ceil(t_end / b.sample_time - 1e-9)))], t_end)
        held = {}
        z = self.sample(0.0, z, sampled, held)  # validates every sampled block at t = 0
        self.inputs(0.0, z, held)               # and every continuous one
        times, states, inputs = [], [], []
        t0 = 0.0
        while t0 < t_end and not _same_time(t0, t_end):
            t1 = min(pending[0] if pending else t_end, t_end)
            event = self.plant.next_event
            if event is not None and event > t0 and not _same_time(event, t0):
                t1 = min(t1, event)
            solution = solve_ivp(lambda t, y: self.rhs(t, y, held), (t0, t1), z, **options)
            if not solution.success:
                raise SimulationError(f"{self.plant.path.name}: integration failed at t = {solution.t[-1]:.6g} s: "
                                      f"{solution.message}")
            for t, y in zip(solution.t, solution.y.T):
                self._record(t, y, held, times, states, inputs)
            z = solution.y[:, -1].copy()
            if event is not None and _same_time(t1, event):
                z[:self.nx] = self.plant.time_event(z[:self.nx], t=t1)
            if pending and _same_time(t1, pending[0]):
                pending.pop(0)
                z = self.sample(t1, z, [b for b in sampled if _is_multiple(t1, b.sample_time)], held)
            t0 = t1
        self._record(t0, z, held, times, states, inputs)
        return np.array(times), np.array(states), np.array(inputs)

    def _record(self, t, z, held, times, states, inputs):
        """Append (t, z) and the plant inputs there, unless it only repeats the last row."""
        u = self.inputs(t, z, held)[0]
        row = [u[n] for n in self.input_names]
        if times and times[-1] == t and np.array_equal(states[-1], z) and inputs[-1] == row:
            return   # a segment's start that continues the last one without a jump
        times.append(t)
        states.append(np.array(z))
        inputs.append(row)


def _same_time(a, b):
    """Whether the times a and b (numbers or arrays) are the same instant within rounding."""
    return np.abs(a - b) <= 1e-9 * np.maximum(1.0, np.maximum(np.abs(a), np.abs(b)))


def _merged_instants(instants, t_end):
    """Sorted instants in (0, t_end), a list, those within rounding of each other (and of t_end)
    merged into the first."""
    t = np.unique(np.asarray(instants, dtype=float))   # sorted, each value once
    t = t[(t > 0) & (t < t_end) & ~_same_time(t, t_end)].tolist()
    if not np.any(_same_time(np.array(t[1:]), np.array(t[:-1]))):
        return t
    merged = []
    for instant in t:
        if not (merged and _same_time(instant, merged[-1])):
            merged.append(instant)
    return merged


def _refuse_algebraic_loops(plant, reads):
    """A controller may not read a plant output that depends on the plant's inputs (an
    acceleration, say): with it in the loop the inputs would be defined by themselves."""
    feedthrough = {unknown.variable.name for unknown in plant.description.outputs
                   if any(v.causality == "input" for v in (unknown.dependencies or []))}
    looped = sorted(set(reads) & feedthrough)
    if looped:
        raise SimulationError(f"a controller reads {', '.join(looped)}, which depend(s) on the plant's inputs "
                              "(an algebraic loop); feed back states or outputs without feedthrough")


def _is_multiple(t, step):
    """Whether the time t (a number or an array) is a multiple of step within rounding."""
    return np.abs(t - np.round(t / step) * step) <= 1e-9 * np.maximum(1.0, np.abs(t))


def _checked_inputs(values, input_names, t):
    """A callable controller's output dict, checked: plant input names and finite values."""
    if not isinstance(values, dict):
        raise SimulationError(f"the controller must return a dict of input name to value "
                              f"(got {type(values).__name__} at t = {t:.6g} s)")
    unknown = sorted(set(values) - set(input_names))
    if unknown:
        raise SimulationError(f"the controller returned unknown input(s) {', '.join(map(repr, unknown))}; "
                              f"the plant's inputs are {', '.join(input_names)}")
    checked = {}
    for name, value in values.items():
        value = float(value)
        if not math.isfinite(value):
            raise SimulationError(f"the controller returned a non-finite {name} = {value} at t = {t:.6g} s")
        checked[name] = value
    return checked


def _zero_inputs(plant):
    """Every plant input at zero."""
    return dict.fromkeys(plant.input_names, 0.0)


def _state_nominals(plant):
    """The states' nominal values (1 where the model description gives none)."""
    return np.array([float(plant.variables[name].nominal or 1.0) for name in plant.state_names])
