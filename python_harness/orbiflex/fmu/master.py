"""The sampled Co-Simulation loop in C (fmu_src/master/sampled_loop.cpp): a plant FMU and its
controller FMUs, each a :class:`orbiflex.fmu.slave.Slave`, exchanging values at the communication
points without a round trip from Python per FMI call.

:func:`orbiflex.control.closed_loop.simulate_cosimulation_loop` decides what happens where (the
points, the controllers due at each); this runs it, point after point, and raises a
:class:`SimulationError` as the Python calls would (:meth:`orbiflex.fmu.plant.FmuInstance._failure`).
"""
from __future__ import annotations

import ctypes
import functools
from ctypes import POINTER, Structure, byref, c_double, c_int, c_long, c_size_t, c_void_p

import numpy as np

from ..errors import SimulationError
from .build import core_binary

_FUNCTIONS = ("fmi2GetReal", "fmi2SetReal", "fmi2DoStep")


class _Slave(Structure):
    _fields_ = [("component", c_void_p), ("getReal", c_void_p), ("setReal", c_void_p), ("doStep", c_void_p),
                ("time", c_double)]


class _Block(Structure):
    _fields_ = [("slave", _Slave), ("sampleTime", c_double), ("nInputs", c_size_t), ("plantReads", c_void_p),
                ("inputs", c_void_p), ("inputValues", c_void_p), ("nOutputs", c_size_t), ("outputs", c_void_p),
                ("outputValues", c_void_p), ("slots", c_void_p)]


class _Loop(Structure):
    _fields_ = [("plant", _Slave), ("nRecorded", c_size_t), ("recorded", c_void_p), ("nInputs", c_size_t),
                ("inputs", c_void_p), ("u", c_void_p), ("nBlocks", c_size_t), ("blocks", POINTER(_Block)),
                ("nPoints", c_size_t), ("points", c_void_p), ("due", c_void_p), ("rows", c_void_p),
                ("inputRows", c_void_p)]


class _Failure(Structure):
    _fields_ = [("point", c_long), ("block", c_long), ("call", c_int), ("status", c_int)]


#: Each OrbiflexCall of sampled_loop.cpp: the FMI function (None: a non-finite controller output) and
#: whether the plant (else the controller) was called.
_CALLS = (("fmi2GetReal", True), ("fmi2GetReal", True), ("fmi2SetReal", False), ("fmi2GetReal", False),
          (None, False), ("fmi2DoStep", False), ("fmi2SetReal", True), ("fmi2DoStep", True))


@functools.lru_cache(maxsize=1)
def _library():
    library = ctypes.CDLL(str(core_binary("orbiflex_master.so")))
    library.orbiflex_run_loop.argtypes = (POINTER(_Loop), c_size_t, c_size_t, POINTER(_Failure))
    library.orbiflex_run_loop.restype = c_int
    return library


def _slave(instance):
    component, get_real, set_real, do_step = instance._c_pointers(*_FUNCTIONS)
    return _Slave(component, get_real, set_real, do_step, instance.time)


def _address(array):
    return array.ctypes.data if array.size else None


class SampledLoop:
    """The loop of ``plant`` (a Slave) and ``blocks``, each ``(name, slave, sample_time, plant
    reads, inputs, outputs, slots)`` (value references; slots: the index in ``plant.input_names``
    each output drives), at the communication points ``points`` with ``due`` (points x blocks,
    bool) the blocks due at each.

    :meth:`run` fills :attr:`rows` (per point: the plant's values ``recorded``, value
    references) and :attr:`inputs` (per point: the plant inputs held from it on, in
    ``plant.input_names`` order, zero until a block sets them).
    """

    def __init__(self, plant, recorded, blocks, points, due):
        self._plant, self._names = plant, [block[0] for block in blocks]
        self._slaves = [block[1] for block in blocks]
        self._points = np.ascontiguousarray(points, dtype=float)
        n = len(self._points)
        self._due = np.ascontiguousarray(due, dtype=np.uint8).reshape(n, len(blocks))
        self._recorded = np.array(recorded, dtype=np.uint32)
        self._inputs = np.array([plant.vr(name) for name in plant.input_names], dtype=np.uint32)
        self._u = np.zeros(len(self._inputs))
        self.rows, self.inputs = np.empty((n, len(self._recorded))), np.empty((n, len(self._inputs)))
        self._arrays = []   # what the structures point into, kept alive with them
        self._blocks = (_Block * len(blocks))()
        self._outputs = []
        for b, (_, slave, sample_time, reads, inputs, outputs, slots) in zip(self._blocks, blocks):
            reads, inputs = np.array(reads, dtype=np.uint32), np.array(inputs, dtype=np.uint32)
            outputs, slots = np.array(outputs, dtype=np.uint32), np.array(slots, dtype=np.int64)
            input_values, output_values = np.empty(len(inputs)), np.empty(len(outputs))
            self._arrays += [reads, inputs, outputs, slots, input_values, output_values]
            self._outputs.append(output_values)
            b.slave, b.sampleTime = _slave(slave), float(sample_time)
            b.nInputs, b.plantReads, b.inputs, b.inputValues = (len(inputs), _address(reads), _address(inputs),
                                                                _address(input_values))
            b.nOutputs, b.outputs, b.outputValues, b.slots = (len(outputs), _address(outputs),
                                                              _address(output_values), _address(slots))
        self._loop = _Loop(_slave(plant), len(self._recorded), _address(self._recorded), len(self._inputs),
                           _address(self._inputs), _address(self._u), len(blocks), self._blocks, n,
                           _address(self._points), _address(self._due), _address(self.rows),
                           _address(self.inputs))

    def run(self, first, last):
        """Communication points ``first`` to ``last - 1``; a failed FMI call or a non-finite
        controller output is a SimulationError, raised where the loop stopped."""
        instances = [self._plant, *self._slaves]
        for instance in instances:
            instance._messages.clear()
        failure = _Failure()
        failed = _library().orbiflex_run_loop(byref(self._loop), first, last, byref(failure))
        self._plant.time = self._loop.plant.time
        for slave, block in zip(self._slaves, self._blocks):
            slave.time = block.slave.time
        if failed:
            function, on_plant = _CALLS[failure.call]
            if function is None:
                out, t = self._outputs[failure.block].copy(), self._points[failure.point]
                name = self._names[failure.block]
                raise SimulationError(f"{name} returned non-finite outputs {out} at t = {t:.6g} s")
            instance = self._plant if on_plant else self._slaves[failure.block]
            raise instance._failure(function, failure.status)
