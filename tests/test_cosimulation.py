"""FMI 2.0 Co-Simulation (fmu_src/cosimulation.hpp, the CS entry points of fmi2_api.cpp).

Every CS trajectory is checked against the Model Exchange one that fmpy's CVode integrates at
rtol 1e-10 (an independent integrator on the same derivatives), at the communication points.
"""
from __future__ import annotations

import ctypes
import math
import shutil
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import (FMU2Slave, calloc, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Discard, fmi2Error,
                       fmi2LastSuccessfulTime, fmi2OK, fmi2Terminated, free)
from fmpy.validation import validate_fmu

from orbiflex.fmu.build import core_binary
from orbiflex.cli import main
from orbiflex.control import ControllerFmu, simulate_closed_loop
from orbiflex.fmu import build_controller_fmu, flt_gains
from orbiflex.errors import SimulationError
from orbiflex.fmu.model_description import continuous_state_names
from orbiflex.simulation.simulate import simulate, simulate_cs
from physics import CONFIGS, fmu_for

RTOL = 1e-10
#: Simulated spans [s]: fel and pmc over many periods of their fastest modes, sfu through both of
#: its deployment events (start at 0 s, stop at 600 s), insat2 over an hour of its slow libration.
SPANS = {"fel": 600.0, "pmc": 600.0, "sfu": 900.0, "insat2": 3600.0}
#: Agreement with the ME reference: rad for the attitude, m for the modal coordinates (and per s
#: for the rates).
LIMIT = 1e-6


@pytest.fixture(scope="module")
def fmus():
    return {name: fmu_for(CONFIGS / f"{name}.yaml") for name in SPANS}


@pytest.fixture(scope="module")
def references(fmus):
    """ME + CVode at rtol 1e-10, sampled every second."""
    runs = {}
    for name, fmu in fmus.items():
        states = continuous_state_names(read_model_description(str(fmu)))
        runs[name] = simulate_fmu(str(fmu), fmi_type="ModelExchange", stop_time=SPANS[name], output_interval=1.0,
                                  relative_tolerance=RTOL, output=states)
    return runs


def deviation(run, reference):
    """Largest |CS - ME| over the states at the CS run's communication points (whole seconds); at
    an event the ME run has two rows, and the later one (the right limit) is the CS state."""
    index = np.searchsorted(reference["time"], run["time"] + 1e-9) - 1
    assert np.allclose(reference["time"][index], run["time"], rtol=0, atol=1e-9)
    names = [n for n in reference.dtype.names if n != "time"]
    return max(float(np.abs(run[n] - reference[n][index]).max()) for n in names)


@pytest.mark.parametrize("step", [60.0, 1.0])
@pytest.mark.parametrize("name", list(SPANS))
def test_fmpy_cosimulation_matches_model_exchange(fmus, references, name, step):
    reference = references[name]
    states = [n for n in reference.dtype.names if n != "time"]
    run = simulate_fmu(str(fmus[name]), fmi_type="CoSimulation", stop_time=SPANS[name], output_interval=step,
                       relative_tolerance=RTOL, output=states)
    assert run["time"][-1] == pytest.approx(SPANS[name], abs=1e-9)
    assert len(run) == round(SPANS[name] / step) + 1
    assert deviation(run, reference) < LIMIT


def test_a_deployment_event_inside_a_step_is_met_exactly(fmus, references):
    """sfu's deployment stops at 600 s, inside the 585-630 s step of 45-s steps: the pedals' rates
    jump there (Eq. 4.6's impulse), and the run agrees with ME only if the step stops at the event."""
    reference = references["sfu"]
    states = [n for n in reference.dtype.names if n != "time"]
    run = simulate_fmu(str(fmus["sfu"]), fmi_type="CoSimulation", stop_time=900.0, output_interval=45.0,
                       relative_tolerance=RTOL, output=states + ["sap_1.deployed_length"])
    assert 600.0 not in run["time"]
    assert deviation(run, reference) < LIMIT
    length = run["sap_1.deployed_length"]
    assert length[run["time"] >= 630][0] == pytest.approx(9.7, abs=1e-12)


def test_simulate_cs_is_simulate_through_cosimulation(fmus, references):
    run = simulate_cs(fmus["fel"], orbits=600.0 / 5400.0, rtol=RTOL, communication_step=30.0, progress=False)
    me = simulate(fmus["fel"], orbits=10.0 / 5400.0, rtol=RTOL, output_interval=1.0, progress=False)
    assert run.dtype.names == me.dtype.names
    assert deviation(run[list(references["fel"].dtype.names)], references["fel"]) < LIMIT
    with pytest.raises(SimulationError, match="output_interval must be a finite number > 0"):
        simulate_cs(fmus["fel"], communication_step=-1.0)


def test_cli_simulates_through_either_interface(fmus, tmp_path, capsys):
    """orbiflex simulate --interface cs (the default) and me give the same final attitude."""
    finals = {}
    for interface in ("cs", "me"):
        csv = tmp_path / f"{interface}.csv"
        assert main(["simulate", str(fmus["pmc"]), "--orbits", "0.02", "--interface", interface, "--rtol", "1e-10",
                     "--output", str(csv), "--no-progress"]) == 0
        table = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
        assert table["time"][-1] == pytest.approx(0.02 * 5400.0)
        finals[interface] = np.array([table[n][-1] for n in ("pitch", "roll", "yaw")])
    assert np.abs(finals["cs"] - finals["me"]).max() < LIMIT
    capsys.readouterr()
    assert main(["simulate", str(fmus["pmc"]), "--solver", "Euler", "--step-size", "0.1", "--no-progress"]) == 1
    assert "--solver and --step-size choose fmpy's integrator for --interface me" in capsys.readouterr().err


# --------------------------------------------------------------------------
# The FMI 2 CS interface, called directly


class Slave:
    """An FMU instantiated for Co-Simulation with fmpy's low-level API, keeping the FMU's messages."""

    def __init__(self, fmu, *, name="cs", tolerance=RTOL, stop_time=None, parameters=None, logging=False):
        self.description = read_model_description(str(fmu))
        self.directory = extract(str(fmu))
        self.vrs = {v.name: v.valueReference for v in self.description.modelVariables}
        self.states = continuous_state_names(self.description)
        self.messages, self.log = [], []
        self.fmu = FMU2Slave(guid=self.description.guid, unzipDirectory=self.directory,
                             modelIdentifier=self.description.coSimulation.modelIdentifier, instanceName=name)

        def log(component, instance, status, category, message):
            self.log.append(message.decode())
            if status >= fmi2Discard:
                self.messages.append(message.decode())

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(log)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging)
        self.initialize(tolerance=tolerance, stop_time=stop_time, parameters=parameters)
        self.time = 0.0

    def initialize(self, *, tolerance=RTOL, stop_time=None, parameters=None):
        self.fmu.setupExperiment(tolerance=tolerance, startTime=0.0, stopTime=stop_time)
        self.fmu.enterInitializationMode()
        if parameters:
            self.set(parameters)
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def get(self, names):
        return np.array(self.fmu.getReal([self.vrs[n] for n in names]))

    def set(self, values):
        self.fmu.setReal([self.vrs[n] for n in values], list(values.values()))

    def step(self, h):
        self.fmu.doStep(self.time, h)
        self.time += h

    def raw(self, function, *args):
        """Call an FMI function without fmpy's checks: (status, the FMU's messages)."""
        self.messages.clear()
        status = getattr(self.fmu.dll, function)(self.fmu.component, *args)
        return status, " ".join(self.messages)

    def close(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.directory, ignore_errors=True)


def test_variable_communication_steps_match_model_exchange(fmus, references):
    reference = references["pmc"]
    slave = Slave(fmus["pmc"])
    try:
        steps = [0.5, 7.0, 1.5, 60.0, 31.0, 100.0]   # ends at whole seconds: 0.5, 7.5, 9, 69, 100, 200
        for h in steps:
            slave.step(h)
            index = int(slave.time) if slave.time == round(slave.time) else None   # pmc has no events
            if index is not None:
                expected = np.array([reference[n][index] for n in slave.states])
                assert np.abs(slave.get(slave.states) - expected).max() < LIMIT, slave.time
        assert slave.time == 200.0
    finally:
        slave.close()


def test_solver_settings_are_parameters(fmus):
    """solver.max_step bounds CVODE's internal steps; solver.tolerance applies when the experiment
    defines no tolerance (the counters the FMU logs at fmi2Terminate)."""
    def internal_steps(**kwargs):
        slave = Slave(fmus["fel"], logging=True, **kwargs)
        try:
            slave.step(30.0)
            slave.fmu.terminate()
            counters = next(m for m in slave.log if m.startswith("Co-Simulation counters"))
            return int(counters.split()[2]), slave.get(slave.states)
        finally:
            slave.close()

    free, x_free = internal_steps(tolerance=None)
    bounded, x_bounded = internal_steps(tolerance=None, parameters={"solver.max_step": 0.01})
    assert free < 3000 <= bounded
    tight, x_tight = internal_steps(tolerance=None, parameters={"solver.tolerance": 1e-11})
    overruled, _ = internal_steps(tolerance=1e-6, parameters={"solver.tolerance": 1e-11})
    assert overruled < free < tight
    assert np.abs(x_free - x_tight).max() < 1e-6 and np.abs(x_bounded - x_tight).max() < 1e-6


def test_fmu_state_get_set_and_serialize_continue_identically(fmus):
    slave = Slave(fmus["sfu"])   # the snapshot is taken during the deployment, before its stop event
    try:
        for _ in range(5):
            slave.step(60.0)
        snapshot = slave.fmu.getFMUstate()
        serialized = slave.fmu.serializeFMUstate(snapshot)
        for _ in range(6):
            slave.step(60.0)
        first = slave.get(slave.states)
        slave.fmu.setFMUstate(snapshot)
        slave.time = 300.0
        for _ in range(6):
            slave.step(60.0)
        assert np.array_equal(slave.get(slave.states), first)
        restored = slave.fmu.deSerializeFMUstate(serialized)
        slave.fmu.setFMUstate(restored)
        assert slave.fmu.getRealStatus(fmi2LastSuccessfulTime) == 300.0
        slave.time = 300.0
        for _ in range(6):
            slave.step(60.0)
        assert np.array_equal(slave.get(slave.states), first)
        slave.fmu.freeFMUstate(snapshot)
        slave.fmu.freeFMUstate(restored)
    finally:
        slave.close()


def test_bad_communication_steps_are_errors_and_reset_recovers(fmus):
    slave = Slave(fmus["fel"], stop_time=100.0)
    doStep = "fmi2DoStep"
    try:
        real = ctypes.c_double
        cases = [
            ((real(0.0), real(-1.0), 1), "communicationStepSize must be > 0 and finite (got -1"),
            ((real(0.0), real(0.0), 1), "communicationStepSize must be > 0 and finite (got 0"),
            ((real(0.0), real(math.nan), 1), "communicationStepSize must be > 0 and finite (got nan"),
            ((real(0.0), real(math.inf), 1), "communicationStepSize must be > 0 and finite (got inf"),
            ((real(5.0), real(1.0), 1), "currentCommunicationPoint 5.000000 s is not the instance's time 0.000000 s"),
            ((real(0.0), real(150.0), 1), "passes the stop time 100.000000 s of fmi2SetupExperiment"),
        ]
        for args, message in cases:
            status, text = slave.raw(doStep, *args)
            assert status == fmi2Error and message in text, (args, text)
        for name, args, message in [
            ("fmi2CancelStep", (), "no step is pending"),
            ("fmi2SetRealInputDerivatives", ((ctypes.c_uint * 1)(slave.vrs["Q_pitch"]), ctypes.c_size_t(1),
                                             (ctypes.c_int * 1)(1), (real * 1)(0.0)), "cannot interpolate inputs"),
            ("fmi2GetRealOutputDerivatives", ((ctypes.c_uint * 1)(slave.vrs["pitch"]), ctypes.c_size_t(1),
                                              (ctypes.c_int * 1)(1), (real * 1)()), "no output derivatives"),
            ("fmi2GetStatus", (ctypes.c_int(0), ctypes.byref(ctypes.c_int())), "no step is pending"),
            ("fmi2GetRealStatus", (ctypes.c_int(0), ctypes.byref(real())), "the only Real status is fmi2LastSuccessfulTime"),
        ]:
            status, text = slave.raw(name, *args)
            assert status == fmi2Error and message in text, (name, text)
        assert slave.fmu.getRealStatus(fmi2LastSuccessfulTime) == 0.0
        assert not slave.fmu.getBooleanStatus(fmi2Terminated)
        slave.step(100.0)                       # still usable: up to the stop time
        status, text = slave.raw(doStep, real(100.0), real(1.0), 1)
        assert status == fmi2Error and "passes the stop time" in text
        slave.fmu.reset()
        status, text = slave.raw(doStep, real(0.0), real(1.0), 1)   # before initialization
        assert status == fmi2Error and "fmi2DoStep is not allowed in Instantiated" in text
        slave.initialize(stop_time=None)
        slave.step(250.0)
        assert np.all(np.isfinite(slave.get(slave.states)))
    finally:
        slave.close()


def test_a_failed_step_is_discarded_and_keeps_the_last_good_state(fmus):
    """solver.tolerance (the experiment defines none) set to 1e-300 mid-run: CVODE refuses a
    tolerance below the round-off at once (too much accuracy requested)."""
    slave = Slave(fmus["fel"], tolerance=None)
    try:
        slave.step(10.0)
        good = slave.get(["time", *slave.states])
        snapshot = slave.fmu.getFMUstate()
        slave.set({"solver.tolerance": 1e-300})
        status, text = slave.raw("fmi2DoStep", ctypes.c_double(10.0), ctypes.c_double(10.0), 1)
        assert status == fmi2Discard
        assert "fmi2DoStep from t = 10.000000 s by 10.000000 s failed; the instance stays at t = 10.000000 s" in text
        assert "CVODE failed" in text and "CV_TOO_MUCH_ACC" in text, text
        assert slave.fmu.getRealStatus(fmi2LastSuccessfulTime) == 10.0
        assert np.array_equal(slave.get(["time", *slave.states]), good)
        status, text = slave.raw("fmi2DoStep", ctypes.c_double(10.0), ctypes.c_double(10.0), 1)
        assert status == fmi2Error and "fmi2DoStep is not allowed in StepFailed" in text
        slave.fmu.setFMUstate(snapshot)   # back to StepComplete, with the tolerance of the snapshot
        slave.step(10.0)
        assert slave.fmu.getRealStatus(fmi2LastSuccessfulTime) == 20.0
        slave.fmu.freeFMUstate(snapshot)
    finally:
        slave.close()


def test_a_cosimulation_loop_of_plant_and_controller_fmus_equals_the_me_loop(tmp_path):
    """insat2 + the flt controller FMU, both CS, coupled every 10 s (zero-order hold of the torques),
    against the ME closed loop sampled at the same instants."""
    plant = fmu_for(CONFIGS / "insat2.yaml", tmp_path)
    controller = build_controller_fmu(CONFIGS / "insat2.yaml", "flt", tmp_path / "insat2_flt.fmu")
    period = float(read_model_description(str(plant)).defaultExperiment.stopTime)
    gains = flt_gains(2 * math.pi / period, kp_bar=36e4, kv_bar=1.2e3)
    h, t_end = 10.0, 600.0
    me = simulate_closed_loop(plant, ControllerFmu(controller, parameters=gains), t_end=t_end, rtol=1e-10,
                              sample_time=h)
    p, c = Slave(plant, name="plant"), Slave(controller, name="flt", parameters=gains)
    try:
        controller_inputs = [v.name for v in c.description.modelVariables if v.causality == "input"]
        plant_inputs = {v.name for v in p.description.modelVariables if v.causality == "input"}
        torques = [v.name for v in c.description.modelVariables if v.causality == "output" and v.name in plant_inputs]
        # every controller input is a plant output (the states included): wiring outputs to inputs suffices
        assert set(controller_inputs) <= {v.name for v in p.description.modelVariables if v.causality == "output"}
        assert torques == ["Q_pitch", "Q_roll", "Q_yaw"]
        while p.time < t_end - 1e-9:
            c.set(dict(zip(controller_inputs, p.get(controller_inputs))))
            p.set(dict(zip(torques, c.get(torques))))
            c.step(h)
            p.step(h)
        states = p.get(p.states)
    finally:
        p.close()
        c.close()
    expected = np.array([me["states"][n][-1] for n in p.states])
    assert me["time"][-1] == t_end
    assert np.abs(states - expected).max() < LIMIT


def test_libcosim_runs_the_fel_fmu_as_fmpy_and_me_do(fmus, references):
    """The Open Simulation Platform's libcosim (libcosimpy): 60-s steps, solver.tolerance set as
    an initial value (libcosim defines no experiment tolerance)."""
    libcosim = pytest.importorskip("libcosimpy.CosimExecution", reason="libcosimpy is not installed")
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)
    vrs = {v.name: v.valueReference for v in read_model_description(str(fmus["fel"])).modelVariables}
    reference = references["fel"]
    states = [n for n in reference.dtype.names if n != "time"]
    execution = libcosim.CosimExecution.from_step_size(step_size=int(60e9))   # ns
    index = execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(fmus["fel"]), instance_name="fel"))
    execution.real_initial_value(slave_index=index, variable_reference=vrs["solver.tolerance"], value=RTOL)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    assert execution.simulate_until(target_time=int(600e9))
    values = observer.last_real_values(slave_index=index, variable_references=[vrs[n] for n in states])
    expected = [reference[n][-1] for n in states]
    assert reference["time"][-1] == 600.0
    assert np.abs(np.array(values) - expected).max() < LIMIT


def test_the_fmu_carries_no_sundials_or_new_runtime_dependency():
    library = core_binary("orbiflex.so")
    needed = subprocess.run(["ldd", str(library)], capture_output=True, text=True, check=True).stdout
    assert "sundials" not in needed
    exported = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True, text=True,
                              check=True).stdout
    assert "CVode" not in exported and "N_V" not in exported
    assert " T fmi2DoStep" in exported


def test_every_fmu_declares_both_interfaces_with_states_as_outputs(fmus, tmp_path):
    paths = [fmu_for(path) for path in sorted(CONFIGS.glob("*.yaml"))]
    paths += [build_controller_fmu(CONFIGS / "insat2.yaml", kind, tmp_path / f"insat2_{kind}.fmu")
              for kind in ("flt", "qolc", "pd")]
    for path in paths:
        assert validate_fmu(str(path)) == [], path.name
        description = read_model_description(str(path))
        cs = description.coSimulation
        assert description.modelExchange is not None and cs is not None
        assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
        assert not cs.canInterpolateInputs
        outputs = {o.variable.name for o in description.outputs}
        assert set(continuous_state_names(description)) <= outputs, path.name
        variables = {v.name: v for v in description.modelVariables}
        assert float(description.defaultExperiment.tolerance) == float(variables["solver.tolerance"].start)


def test_a_pmc_orbit_at_the_default_tolerance_matches_the_tight_reference(fmus):
    """One pmc orbit as CS at rtol 1e-8 (the default: the solver settings of cosimulation.hpp)
    against ME + fmpy's CVode at rtol 1e-10, every 60 s: the attitude within 1e-6 rad."""
    attitude = ["pitch", "roll", "yaw"]
    cs = simulate_fmu(str(fmus["pmc"]), fmi_type="CoSimulation", stop_time=5400.0, output_interval=60.0,
                      relative_tolerance=1e-8, output=attitude)
    me = simulate_fmu(str(fmus["pmc"]), fmi_type="ModelExchange", stop_time=5400.0, output_interval=1.0,
                      relative_tolerance=RTOL, output=attitude)   # (fmpy's CVode: <= 500 steps per interval)
    me = me[::60]
    assert np.array_equal(cs["time"], me["time"]) and cs["time"][-1] == 5400.0
    assert max(np.abs(cs[a] - me[a]).max() for a in attitude) < LIMIT
    assert np.abs(me["roll"]).max() > 0.1   # the orbit moves the attitude well beyond the bound


@pytest.mark.parametrize("name", list(SPANS))
def test_torques_that_jump_at_every_communication_point_keep_the_accuracy_of_the_tolerance(fmus, name):
    """A zero-order hold of torques that change sign at every 1-s communication point for 300 s (the
    solver's history carried through each jump, cosimulation.hpp): the attitude at rtol 1e-8 stays
    within 1e-8 rad (the tolerance, on angles of order 1 rad) of the same run at rtol 1e-12 at every
    communication point. Keeping CVODE's history uncorrected across the jumps (insat2 + qclc every
    second) drifted 6.8e-6 rad off; correcting its higher derivatives too (nordsieck_jump.hpp) drifts
    1.7e-7 rad off here on insat2."""
    torques, attitude = ["Q_pitch", "Q_roll", "Q_yaw"], ["pitch", "roll", "yaw"]
    runs = []
    for tolerance in (1e-8, 1e-12):
        slave = Slave(fmus[name], tolerance=tolerance)
        try:
            history = []
            for k in range(300):
                sign = 1.0 if k % 2 else -1.0
                slave.set(dict(zip(torques, 0.1 * sign * (1 + 0.1 * math.sin(k)) * np.array([1.0, -0.5, 0.3]))))
                slave.step(1.0)
                history.append(slave.get(attitude))
            runs.append(np.array(history))
        finally:
            slave.close()
    moved = np.abs(runs[1] - runs[1][0]).max()
    assert moved > 1e-5   # the torques move the attitude well beyond the bound
    assert np.abs(runs[0] - runs[1]).max() < 1e-8
