"""A Model Exchange FMU as a function: states in, state derivatives and outputs out; the instance
layer it shares with the Co-Simulation one (:mod:`orbiflex.fmu.slave`).

Equilibrium search, linearization and benchmarks need the right-hand side
of the plant at chosen states, not a time integration; this wraps fmpy's
low-level FMI 2.0 calls for exactly that.
"""
from __future__ import annotations

import ctypes
import shutil
import tempfile
from pathlib import Path

import fmpy
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Model, calloc, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Real, fmi2ValueReference, fmi2Warning,
                       free)

from ..errors import SimulationError


def _needed_by_an_instance(name):
    """Whether an FMU's file ``name`` is unpacked for an instance: not its sources (~1500 files) nor
    the binaries of other platforms (a 2-MB Windows DLL)."""
    return not name.startswith("sources/") and (not name.startswith("binaries/")
                                                or name.startswith(f"binaries/{fmpy.platform}/"))


class FmuInstance:
    """One instance of an FMU, either interface: its variables by name, the FMU's messages kept
    for the errors raised here, and its unpacked files removed on :meth:`close`.

    Subclasses instantiate it (:meth:`_instantiate`) and initialize it.
    """

    def __init__(self, fmu_path):
        self.path = Path(fmu_path)
        self._dir = Path(tempfile.mkdtemp(prefix="orbiflex-"))
        try:   # the description from the unpacked file: the archive is read once
            extract(str(self.path), unzipdir=self._dir, include=_needed_by_an_instance)
            self.description = read_model_description(self._dir)
        except BaseException:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.input_names = [name for name, v in self.variables.items() if v.causality == "input"]
        self.output_names = [name for name, v in self.variables.items() if v.causality == "output"]
        self.state_names = [d.variable.derivative.name for d in self.description.derivatives]
        self.nx = len(self.state_names)
        self._fmu = None
        self._instantiated = False

    def _instantiate(self, fmu_class, interface):
        """Instantiate as ``fmu_class`` (fmpy's FMU2Model or FMU2Slave) of ``interface`` (the model
        description's modelExchange or coSimulation)."""
        self._fmu = fmu_class(guid=self.description.guid, unzipDirectory=self._dir,
                              modelIdentifier=interface.modelIdentifier, instanceName="orbiflex")
        self._messages = []
        self._callbacks = self._logging_callbacks()
        self._call(self._fmu.instantiate, False, self._callbacks)
        self._instantiated = True

    def _initialize(self, parameters, tolerance=None):
        """Set up the experiment at t = 0 (``tolerance``: the integrator's, None for the FMU's own),
        apply the parameter values (SI) and leave initialization mode."""
        self._call(self._fmu.setupExperiment, tolerance, 0.0)
        self._call(self._fmu.enterInitializationMode)
        if parameters:
            self.set(parameters)
        self._call(self._fmu.exitInitializationMode)

    def _logging_callbacks(self):
        """FMI callbacks keeping this instance's error messages for the exceptions raised here.

        orbiflex FMUs pass the whole message as the format string (fmi2_api.cpp), so a plain
        ctypes logger suffices (fmpy's logger proxy keeps a single logger per process).
        """
        def log(component, instance, status, category, message):
            if status >= 2:  # discard, error, fatal
                self._messages.append(message.decode("utf-8", "replace").replace("%%", "%"))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(log)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        return callbacks

    def _call(self, function, *args):
        """Call an FMI function; a failure becomes a SimulationError with the FMU's own message."""
        self._messages.clear()
        try:
            return function(*args)
        except Exception as exc:
            detail = "; ".join(self._messages) or str(exc)
            raise SimulationError(f"{self.path.name}: {detail}") from None

    def vr(self, name):
        """Value reference of a variable, with a clear error for an unknown name."""
        try:
            return self.variables[name].valueReference
        except KeyError:
            import difflib

            near = difflib.get_close_matches(name, self.variables, n=3)
            raise SimulationError(f"{self.path.name} has no variable {name!r}"
                                  + (f"; did you mean {', '.join(near)}?" if near else "")) from None

    def set(self, values):
        """Set real variables by name (SI)."""
        self._call(self._fmu.setReal, [self.vr(k) for k in values], [float(v) for v in values.values()])

    def get(self, names):
        """Real variables by name, at the last state set."""
        return np.array(self._call(self._fmu.getReal, [self.vr(n) for n in names]))

    def directional_derivative(self, unknowns, knowns, seed):
        """d unknowns = (d unknowns / d knowns) seed, exact, from fmi2GetDirectionalDerivative (value references)."""
        return np.array(self._call(self._fmu.getDirectionalDerivative, list(unknowns), list(knowns),
                                   [float(s) for s in seed]))

    def _c_function(self, name, *bound, argtypes=None):
        """The FMI function ``name`` through ctypes directly, without fmpy's Python wrapper, for the
        loops, which call a few functions thousands of times: a function of the arguments after the
        component and ``bound`` (given once). ``argtypes``: the ctypes types of the arguments after
        the component (``c_void_p`` for an array passed by its address, which ctypes converts
        fastest), else fmpy's. A status above warning is a SimulationError with the FMU's own
        message, as :meth:`_call` raises."""
        function = self._fmu.dll[name]   # an object of its own: fmpy's keeps its argument types
        function.argtypes = (ctypes.c_void_p, *argtypes) if argtypes else getattr(self._fmu.dll, name).argtypes
        function.restype = ctypes.c_int
        head = (self._fmu.component, *bound)

        def call(*args):
            self._messages.clear()
            status = function(*head, *args)
            if status > fmi2Warning:
                raise self._failure(name, status)
        return call

    def _failure(self, name, status):
        """The SimulationError of the FMI function ``name`` having returned ``status`` (above
        warning): the FMU's messages since they were last cleared."""
        detail = "; ".join(self._messages) or f"{name} failed with status {status}"
        return SimulationError(f"{self.path.name}: {detail}")

    def _c_pointers(self, *names):
        """The component and the addresses of the FMI functions ``names`` in the FMU's library, for
        a master in C (:mod:`orbiflex.fmu.master`)."""
        return (self._fmu.component, *(ctypes.cast(getattr(self._fmu.dll, name), ctypes.c_void_p).value
                                       for name in names))

    def reader(self, refs):
        """A function of no argument returning the real variables ``refs`` (value references) as a
        new array, exchanged through one :class:`RealValues` (for a loop that reads the same
        variables every step)."""
        exchange = RealValues(self, refs)

        def read():
            exchange.get()
            return exchange.values.copy()
        return read

    def writer(self, refs):
        """A function setting the real variables ``refs`` (value references) from a sequence, as :meth:`reader`."""
        exchange = RealValues(self, refs)

        def write(new):
            exchange.values[:] = new
            exchange.set()
        return write

    def close(self):
        """Free the instance and its unpacked files."""
        if self._fmu is not None and self._instantiated:
            try:
                self._fmu.terminate()
            except Exception:  # noqa: BLE001  (an instance in error still has to be freed)
                pass
            finally:
                self._fmu.freeInstance()
        self._fmu = None
        shutil.rmtree(self._dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class RealValues:
    """Real variables of one instance, by value reference, and an array of their values made once.

    :meth:`get` fills :attr:`values` (a NumPy view of the ctypes array fmi2GetReal writes) from
    the FMU; :meth:`set` gives the FMU the values in :attr:`values`. Neither allocates.
    """

    def __init__(self, instance, refs):
        n = len(refs)
        self._refs, buffer = (fmi2ValueReference * n)(*refs), (fmi2Real * n)()
        self.values = np.frombuffer(buffer, dtype=float, count=n)
        self._buffer = buffer   # the array behind values and the addresses below
        arrays = (ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p)
        bound = (ctypes.addressof(self._refs), n, ctypes.addressof(buffer))
        nothing = lambda: None  # noqa: E731  (no variable: no call)
        self.get = instance._c_function("fmi2GetReal", *bound, argtypes=arrays) if n else nothing
        self.set = instance._c_function("fmi2SetReal", *bound, argtypes=arrays) if n else nothing


class PlantFunction(FmuInstance):
    """Evaluate ``x_dot = f(t, x, u)`` and outputs of an orbiflex FMU (Model Exchange), initialized
    at t = 0 with the parameter values (SI) ``parameters``, a dict."""

    def __init__(self, fmu_path, *, parameters=None):
        super().__init__(fmu_path)
        try:
            self._instantiate(FMU2Model, self.description.modelExchange)
            self._initialize(parameters)
            self.next_event = self._event_update()   # [s] the next time event, or None
            self._x = (ctypes.c_double * self.nx)()
            self._dx = (ctypes.c_double * self.nx)()
            if self.nx:
                self._call(self._fmu.getContinuousStates, self._x, self.nx)
            self.x0 = np.array(self._x[:])
            # The calls of every right-hand side, straight through ctypes (as RealValues), on NumPy views
            # of the state and derivative arrays.
            self._x_values = np.frombuffer(self._x, dtype=float, count=self.nx)
            self._dx_values = np.frombuffer(self._dx, dtype=float, count=self.nx)
            arrays = (ctypes.c_void_p, ctypes.c_size_t)
            self._set_time = self._c_function("fmi2SetTime", argtypes=(ctypes.c_double,))
            self._set_states = self._c_function("fmi2SetContinuousStates", ctypes.addressof(self._x), self.nx,
                                                argtypes=arrays)
            self._get_derivatives = self._c_function("fmi2GetDerivatives", ctypes.addressof(self._dx), self.nx,
                                                     argtypes=arrays)
            self.state_sets = 0   # how many times set_state was called (a loop sees whether a controller did)
        except BaseException:
            self.close()   # nothing is left behind: the instance and the unpacked files go
            raise

    def set_state(self, x, *, t=0.0):
        """Set time ``t`` [s] and the continuous states ``x``; outputs read after this belong to them."""
        self._set_time(float(t))
        if self.nx:
            self._x_values[:] = x
            self._set_states()
        self.state_sets += 1

    def state_derivatives(self):
        """State derivatives at the state, time and inputs last set."""
        if self.nx:
            self._get_derivatives()
        return self._dx_values.copy()

    def derivatives(self, x, *, t=0.0, inputs=None):
        """State derivatives at time ``t`` and state ``x`` (with optional inputs by name)."""
        if inputs:
            self.set(inputs)
        self.set_state(x, t=t)
        return self.state_derivatives()

    def _event_update(self):
        """fmi2NewDiscreteStates in event mode, then back to continuous time; the next event time or None."""
        info = self._call(self._fmu.newDiscreteStates)
        self._call(self._fmu.enterContinuousTimeMode)
        return float(info[5]) if info[4] else None

    def time_event(self, x, *, t):
        """Process the time event at ``t`` (a constant-rate deployment starting or stopping: its
        impulse changes the rates) from the state ``x``; returns the state after it and sets
        :attr:`next_event`."""
        self.set_state(x, t=t)
        self._call(self._fmu.enterEventMode)
        self.next_event = self._event_update()
        if self.nx:
            self._call(self._fmu.getContinuousStates, self._x, self.nx)
        return np.array(self._x[:])
