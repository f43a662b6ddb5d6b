"""The controllers a closed loop can hold, behind one interface.

:func:`as_block` turns what the user hands :func:`orbiflex.control.closed_loop.simulate_closed_loop`
into a :class:`Block`:

* a Python callable ``controller(t, x, plant) -> {plant input: value}``;
* a python-control system — ``StateSpace``, ``TransferFunction`` or
  ``NonlinearIOSystem``, continuous (integrated together with the plant) or
  discrete (``dt > 0``: updated at its sample times, its output held between
  them, a zero-order hold). Its input labels name plant variables (states or
  outputs; python-control forbids ``.`` in names, so ``__`` stands for it:
  ``flt__M_11``), its output labels name plant inputs. Wrap it in
  :class:`LinearController` to give it an operating point;
* a controller FMU (:class:`ControllerFmu`), connected by variable names.

A block reads plant variables ``reads`` (SI) and writes plant inputs
``writes``; it may have continuous states (``nx``) or discrete ones.
"""
from __future__ import annotations

import copy
import difflib
import math
from dataclasses import dataclass, field

import control
import numpy as np

from ..errors import SimulationError
from ..fmu.plant import PlantFunction

__all__ = ["Block", "ControllerFmu", "LinearController", "as_block", "load_loop", "plant_name"]


def plant_name(label):
    """A python-control signal label as a plant variable name (``__`` -> ``.``)."""
    return label.replace("__", ".")


def _suggest(name, names):
    near = difflib.get_close_matches(name, list(names), n=3)
    return f"; did you mean {', '.join(near)}?" if near else ""


class Block:
    """One controller in the loop (see the module docstring).

    Attributes
    ----------
    name : str
        For messages and recorded outputs.
    reads : list of str
        Plant variables the block reads, in the order of its ``y`` argument.
    writes : list of str
        Plant inputs the block sets, in the order of its outputs.
    nx : int
        Number of its states; ``x0`` their initial values.
    sample_time : float or None
        None: continuous (outputs at every evaluation). A value: outputs and
        discrete states change at multiples of it only.
    """

    name = "controller"
    reads: list = []
    writes: list = []
    nx = 0
    sample_time = None

    @property
    def x0(self):
        return np.zeros(self.nx)

    def outputs(self, t, xc, y):
        """Values of ``writes`` at time t [s], block state xc and plant values y."""
        raise NotImplementedError

    def derivatives(self, t, xc, y):
        """Continuous blocks: the rate of xc."""
        return np.zeros(self.nx)

    def update(self, t, xc, y):
        """Discrete blocks: xc at the next sample."""
        return xc

    def close(self):
        """Release what the block holds."""


class _CallableBlock(Block):
    """``controller(t, x, plant) -> dict``; reads the full plant state (x)."""

    def __init__(self, function, plant, sample_time):
        self.function = function
        self.plant = plant
        self.name = getattr(function, "__name__", "controller")
        self.reads = list(plant.state_names)
        self.writes = None  # decided by the dict it returns
        self.sample_time = sample_time

    def outputs(self, t, xc, y):
        return self.function(t, y, self.plant)


@dataclass
class LinearController:
    """A python-control system with an operating point.

    The system sees ``y - input_offset`` and the plant receives
    ``system output + output_offset`` (offsets by label; missing ones are 0):
    the form of a design on a linearization about ``(x0, u0)``.
    """

    system: object
    input_offset: dict = field(default_factory=dict)
    output_offset: dict = field(default_factory=dict)


class _IOSystemBlock(Block):
    """A python-control ``InputOutputSystem``."""

    def __init__(self, system, plant, input_offset=None, output_offset=None):
        if isinstance(system, control.TransferFunction):
            system = control.tf2ss(system, inputs=system.input_labels, outputs=system.output_labels)
        if not isinstance(system, control.InputOutputSystem):
            raise SimulationError(f"a controller must be a callable, a python-control system or a ControllerFmu "
                                  f"(got {type(system).__name__})")
        self.system = system
        self.name = system.name
        self.reads = [plant_name(s) for s in system.input_labels]
        self.writes = [plant_name(s) for s in system.output_labels]
        self.nx = system.nstates
        dt = system.dt   # 0: continuous; None: unspecified (a static gain), taken as continuous
        if dt is True or (dt not in (0, None) and not (math.isfinite(dt) and dt > 0)):
            raise SimulationError(f"{self.name}: a discrete controller needs a numeric sample time dt > 0 "
                                  f"(got dt = {dt!r})")
        self.sample_time = None if dt in (0, None) else float(dt)
        self.u0 = self._offsets("input_offset", input_offset, self.reads)
        self.y0 = self._offsets("output_offset", output_offset, self.writes)
        self.linear = isinstance(system, control.StateSpace)
        if self.linear:
            self.A, self.B, self.C, self.D = (np.asarray(m, dtype=float) for m in (system.A, system.B, system.C, system.D))
            for label, matrix in zip("ABCD", (self.A, self.B, self.C, self.D)):
                if not np.all(np.isfinite(matrix)):
                    raise SimulationError(f"{self.name}: matrix {label} has non-finite entries")

    def _offsets(self, what, offsets, names):
        offsets = dict(offsets or {})
        unknown = sorted(set(map(plant_name, offsets)) - set(names))
        if unknown:
            raise SimulationError(f"{self.name}: {what} names {', '.join(unknown)}, which the system does not have "
                                  f"(its signals are {', '.join(names)})")
        values = np.array([float(offsets.get(n, offsets.get(n.replace('.', '__'), 0.0))) for n in names])
        if not np.all(np.isfinite(values)):
            raise SimulationError(f"{self.name}: {what} must be finite")
        return values

    def outputs(self, t, xc, y):
        e = np.asarray(y, dtype=float) - self.u0
        out = self.C @ xc + self.D @ e if self.linear else np.asarray(self.system.output(t, xc, e), dtype=float)
        return np.atleast_1d(out) + self.y0

    def derivatives(self, t, xc, y):
        e = np.asarray(y, dtype=float) - self.u0
        if self.linear:
            return self.A @ xc + self.B @ e
        return np.atleast_1d(np.asarray(self.system.dynamics(t, xc, e), dtype=float))

    def update(self, t, xc, y):
        return self.derivatives(t, xc, y)  # for a discrete system, dynamics() is the next state


class ControllerFmu(Block):
    """A controller FMU (Model Exchange) connected to the plant by variable names.

    Parameters
    ----------
    path : path-like
        The FMU, e.g. from ``orbiflex build CONFIG --controller flt``.
    connections : dict, optional
        ``{controller input: plant variable}``; every controller input not
        named here reads the plant variable of the same name.
    outputs : dict, optional
        ``{controller output: plant input}``; by default every controller
        output named like a plant input drives that input.
    parameters : dict, optional
        The controller's parameter values (SI), e.g. ``{"kp.pitch": 0.01}``.
    sample_time : float, optional
        Evaluate it every ``sample_time`` seconds and hold its outputs (a
        sampled coupling, as a co-simulation master would); default continuous.
    """

    def __init__(self, path, *, connections=None, outputs=None, parameters=None, sample_time=None):
        self.path = path
        self.connections = dict(connections or {})
        self.output_map = None if outputs is None else dict(outputs)
        self.parameters = dict(parameters or {})
        self.sample_time = sample_time
        self.fmu = None

    def bind(self, plant, instance=PlantFunction):
        """Open the FMU as ``instance`` (Model Exchange: :class:`orbiflex.fmu.PlantFunction`; Co-Simulation:
        :class:`orbiflex.fmu.slave.Slave`) and check the connections against both variable tables."""
        for name, value in self.parameters.items():
            if not math.isfinite(float(value)):
                raise SimulationError(f"{self.path}: parameter {name} = {value} is not finite")
        self.fmu = instance(self.path, parameters=self.parameters)
        try:
            return self._connect(plant)
        except BaseException:
            self.close()
            raise

    def _connect(self, plant):
        """Check the connections against both variable tables and fix the value references."""
        self.name = self.fmu.description.modelName
        inputs, outputs = self.fmu.input_names, self.fmu.output_names
        for name in self.connections:
            if name not in inputs:
                raise SimulationError(f"connection: {self.name} has no input {name!r}{_suggest(name, inputs)}")
        self.reads = [self.connections.get(n, n) for n in inputs]
        for n, source in zip(inputs, self.reads):
            if source not in plant.variables:
                raise SimulationError(f"connection: {self.name}.{n} reads plant variable {source!r}, which "
                                      f"{plant.path.name} does not have{_suggest(source, plant.variables)}")
        plant_inputs = plant.input_names
        if self.output_map is None:
            self.output_map = {n: n for n in outputs if n in plant_inputs}
            if not self.output_map:
                raise SimulationError(f"connection: no output of {self.name} ({', '.join(outputs)}) is named like "
                                      f"a plant input ({', '.join(plant_inputs)}); give outputs={{...}}")
        for out, dest in self.output_map.items():
            if out not in outputs:
                raise SimulationError(f"connection: {self.name} has no output {out!r}{_suggest(out, outputs)}")
            if dest not in plant_inputs:
                raise SimulationError(f"connection: {self.name}.{out} drives {dest!r}, which is not an input of "
                                      f"{plant.path.name}{_suggest(dest, plant_inputs)}")
        self.writes = list(self.output_map.values())
        self.input_refs = [self.fmu.vr(n) for n in inputs]                # the Co-Simulation loop's
        self.output_refs = [self.fmu.vr(n) for n in self.output_map]      # (orbiflex.fmu.master)
        self._set_inputs, self._get_outputs = self.fmu.writer(self.input_refs), self.fmu.reader(self.output_refs)
        self.nx = self.fmu.nx
        if self.nx and self.sample_time is not None:
            raise SimulationError(f"{self.name} has {self.nx} continuous states: couple it continuously "
                                  f"(no sample_time)")
        return self

    @property
    def x0(self):
        return self.fmu.x0.copy()

    def _at(self, t, xc, y):
        self._set_inputs(y)
        self.fmu.set_state(xc, t=t)

    def outputs(self, t, xc, y):
        self._at(t, xc, y)
        return self._get_outputs()

    def derivatives(self, t, xc, y):
        self._at(t, xc, y)
        return self.fmu.state_derivatives()

    def close(self):
        if self.fmu is not None:
            self.fmu.close()
            self.fmu = None


def as_block(controller, plant, *, sample_time=None):
    """The :class:`Block` for a controller (see the module docstring), bound to the plant."""
    if isinstance(controller, ControllerFmu):
        block = copy.copy(controller)   # bound per run: the caller's object stays as given
        if sample_time is not None and block.sample_time is None:
            block.sample_time = sample_time
        return block.bind(plant)
    if isinstance(controller, LinearController):
        block = _IOSystemBlock(controller.system, plant, controller.input_offset, controller.output_offset)
    elif isinstance(controller, control.InputOutputSystem):
        block = _IOSystemBlock(controller, plant)
    elif callable(controller):
        return _CallableBlock(controller, plant, sample_time)
    else:
        raise SimulationError(f"a controller must be a callable, a python-control system, a LinearController or "
                              f"a ControllerFmu (got {type(controller).__name__})")
    for name in block.reads:
        if name not in plant.variables:
            raise SimulationError(f"{block.name} reads {name!r}, which {plant.path.name} does not have"
                                  f"{_suggest(name, plant.variables)}")
    plant_inputs = plant.input_names
    for name in block.writes:
        if name not in plant_inputs:
            raise SimulationError(f"{block.name} drives {name!r}, which is not an input of {plant.path.name} "
                                  f"(its inputs: {', '.join(plant_inputs)}){_suggest(name, plant_inputs)}")
    if block.sample_time is None and sample_time is not None and block.nx == 0:
        block.sample_time = sample_time
    return block


#: Keys of one controller in a loop file (:func:`load_loop`).
LOOP_CONTROLLER_KEYS = ("fmu", "connections", "outputs", "parameters", "sample_time")


def load_loop(path):
    """The controller FMUs of a small YAML loop file, for :func:`orbiflex.control.closed_loop.simulate_closed_loop`.

    ::

        controllers:
          - fmu: insat2_flt.fmu            # relative to the file
            parameters: {kp.pitch: 1.9e-3} # SI
            connections: {pitch: pitch}    # controller input: plant variable (default: same name)
            outputs: {Q_pitch: Q_pitch}    # controller output: plant input (default: same names)
            sample_time: 1.0               # optional: sampled and held [s]

    Returns
    -------
    list of ControllerFmu
        Their names are checked against the FMUs when the loop starts.

    Raises
    ------
    ConfigError
        Naming the file and the field: a missing FMU file, an unknown key (with the nearest
        one), a mapping that is not ``name: name``, a non-finite number.
    """
    from pathlib import Path

    from ..config import read_config_data
    from ..errors import ConfigError

    path = Path(path)
    data = read_config_data(path)
    if not isinstance(data, dict) or set(data) != {"controllers"} or not isinstance(data["controllers"], list) \
            or not data["controllers"]:
        raise ConfigError("must hold exactly one key, controllers: a non-empty list", path=path)
    loop = []
    for k, entry in enumerate(data["controllers"]):
        field = f"controllers[{k}]"
        if not isinstance(entry, dict) or "fmu" not in entry:
            raise ConfigError("must be a mapping with at least the key fmu", path=path, field=field)
        for key in entry:
            if key not in LOOP_CONTROLLER_KEYS:
                near = difflib.get_close_matches(key, LOOP_CONTROLLER_KEYS, n=1)
                raise ConfigError(f"is not a valid key ({'did you mean ' + repr(near[0]) + '? ' if near else ''}"
                                  f"valid keys: {', '.join(LOOP_CONTROLLER_KEYS)})", path=path, field=f"{field}.{key}")
        fmu = path.parent / str(entry["fmu"])
        if not fmu.is_file():
            raise ConfigError(f"names {fmu}, which does not exist", path=path, field=f"{field}.fmu")
        for key in ("connections", "outputs"):
            mapping = entry.get(key, {})
            if not isinstance(mapping, dict) or not all(isinstance(a, str) and isinstance(b, str)
                                                        for a, b in mapping.items()):
                raise ConfigError("must map variable names to variable names", path=path, field=f"{field}.{key}")
        parameters = entry.get("parameters", {})
        if not isinstance(parameters, dict):
            raise ConfigError("must map parameter names to numbers", path=path, field=f"{field}.parameters")
        for name, value in [*parameters.items(), *([("sample_time", entry["sample_time"])]
                                                  if "sample_time" in entry else [])]:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ConfigError(f"must be a finite number (got {value!r})", path=path, field=f"{field}.{name}")
        if "sample_time" in entry and not entry["sample_time"] > 0:
            raise ConfigError(f"must be > 0 s (got {entry['sample_time']!r})", path=path, field=f"{field}.sample_time")
        loop.append(ControllerFmu(fmu, connections=entry.get("connections"), outputs=entry.get("outputs"),
                                  parameters=parameters, sample_time=entry.get("sample_time")))
    return loop
