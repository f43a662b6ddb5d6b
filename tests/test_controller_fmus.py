"""Controller FMUs (controllers/: FLT/QCLC, QOLC, PD) and the closed loop with
FMUs, python-control systems and callables (thesis §5.2-5.3)."""
from __future__ import annotations

import math

import control
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from orbiflex.control.closed_loop import simulate_closed_loop
from orbiflex.control.designs import flt_controller, gains_from_orbit_units, pd_controller, qolc_controller
from orbiflex.fmu.controllers import build_controller_fmu, flt_gains
from orbiflex.errors import BuildError, SimulationError
from orbiflex.control.loop_blocks import ControllerFmu, LinearController
from physics import CONFIGS, fmu_for

ANGLES = ("pitch", "roll", "yaw")
E0 = math.radians(1.0)       # configs/insat2.yaml starts 1 deg off in every axis
INSAT = CONFIGS / "insat2.yaml"


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    """INSAT II and its three controller FMUs."""
    directory = tmp_path_factory.mktemp("controllers")
    plant = fmu_for(INSAT, directory)
    controllers = {kind: build_controller_fmu(INSAT, kind, directory / f"insat2_{kind}.fmu")
                   for kind in ("flt", "qolc", "pd")}
    period = float(__import__("yaml").safe_load(INSAT.read_text())["orbit"]["period"])
    return plant, controllers, period


def test_the_controller_fmus_pass_fmpy_validate(fmus):
    _, controllers, _ = fmus
    for kind, path in controllers.items():
        assert validate_fmu(str(path)) == [], kind


def test_the_flt_fmu_loop_gives_the_python_loop_trajectory(fmus):
    """QCLC on the flexible INSAT II, connected by name, against the same law in Python."""
    plant, controllers, period = fmus
    n = 2 * math.pi / period
    kp, kv = gains_from_orbit_units(36e4, 1.2e3, n)
    t_end = 0.005 * period
    python = simulate_closed_loop(plant, flt_controller(kp=kp, kv=kv), t_end=t_end, rtol=1e-10)
    fmu = simulate_closed_loop(plant, ControllerFmu(controllers["flt"], parameters=flt_gains(n, kp_bar=36e4, kv_bar=1.2e3)),
                               t_end=t_end, rtol=1e-10)
    assert fmu["time"][-1] == python["time"][-1] == t_end
    for name, values in python["states"].items():   # at the common end time (the step grids differ)
        scale = E0 if name in ANGLES else np.abs(values).max()
        assert abs(fmu["states"][name][-1] - values[-1]) < 1e-7 * scale, name
    for name in ("Q_pitch", "Q_roll", "Q_yaw"):
        assert np.abs(fmu["inputs"][name]).max() == pytest.approx(np.abs(python["inputs"][name]).max(), rel=1e-6)
    # Eq. 5.9a: the libration is the critically damped response in every axis.
    w = math.sqrt(kp)
    closed_form = E0 * (1 + w * fmu["time"]) * np.exp(-w * fmu["time"])
    for angle in ANGLES:
        assert np.abs(fmu["states"][angle] - closed_form).max() < 1e-7 * E0


def test_qolc_on_the_desired_trajectory_is_exact_and_equals_qclc(fmus):
    """Starting on the desired trajectory with the model's flexible state equal to the plant's, the
    quasi-open loop's model (Eq. 5.9b with q_r = q_r,d) is the plant itself: the libration follows
    the desired sine-ramp yaw slew exactly, and the torques and the appendages' motion (mm here)
    equal the quasi-closed loop's."""
    plant, controllers, period = fmus
    slew = {"desired.yaw_final": math.radians(10.0), "desired.duration": 60.0, "desired.start_time": 10.0}
    with __import__("orbiflex.fmu", fromlist=["PlantFunction"]).PlantFunction(plant) as p:
        x0 = p.x0.copy()
        names = p.state_names
    for angle in ANGLES:
        x0[names.index(angle)] = 0.0
    runs = {kind: simulate_closed_loop(plant, ControllerFmu(controllers[kind], parameters=slew), t_end=200.0,
                                       x0=x0, rtol=1e-10)
            for kind in ("flt", "qolc")}
    qolc, qclc = runs["qolc"], runs["flt"]
    tau = np.clip((qolc["time"] - 10.0) / 60.0, 0, 1)
    desired = math.radians(10.0) * (tau - np.sin(2 * math.pi * tau) / (2 * math.pi))   # Eq. 4.4
    assert np.abs(qolc["states"]["yaw"] - desired).max() < 1e-8 * math.radians(10.0)
    assert np.abs(qolc["states"]["pitch"]).max() < 1e-12 and np.abs(qolc["states"]["roll"]).max() < 1e-12
    # At the common end time (the step grids differ), relative to the peak torque: roll and yaw
    # torques are feedback on integration-error-sized angles (~1e-10 rad) there.
    peak = max(np.abs(qclc["inputs"][name]).max() for name in ("Q_pitch", "Q_roll", "Q_yaw"))
    for name in ("Q_pitch", "Q_roll", "Q_yaw"):
        assert abs(qolc["inputs"][name][-1] - qclc["inputs"][name][-1]) < 1e-5 * peak, name
    for rates in (False, True):   # every flexible coordinate, relative to the largest of its kind
        group = [n for n in names if n not in ANGLES and n.endswith("_rate") == rates and n[:-5] not in ANGLES]
        scale = max(np.abs(qclc["states"][n]).max() for n in group)
        for name in group:
            assert abs(qolc["states"][name][-1] - qclc["states"][name][-1]) < 1e-8 * scale, name
    # The slew excites the appendages: the test is not trivially at rest.
    flexible = [n for n in names if n not in ANGLES and not n.endswith("_rate")]
    assert max(np.abs(qolc["states"][n] - qolc["states"][n][0]).max() for n in flexible) > 1e-3


def test_the_qolc_fmu_loop_gives_the_python_quasi_open_loop(fmus):
    """From 1 deg off in every axis the quasi-open loop is not exact (its model's flexible state parts
    from the plant's); the FMU, which integrates its model together with the plant, and the Python
    controller, which integrates it off-line, give the same trajectory."""
    plant, controllers, period = fmus
    n = 2 * math.pi / period
    kp, kv = gains_from_orbit_units(36e4, 1.2e3, n)
    t_end = 0.003 * period
    python_controller = qolc_controller(plant, kp=kp, kv=kv, t_end=t_end)
    try:
        python = simulate_closed_loop(plant, python_controller, t_end=t_end, rtol=1e-10)
    finally:
        python_controller.close()
    fmu = simulate_closed_loop(plant, ControllerFmu(controllers["qolc"], parameters=flt_gains(n, kp_bar=36e4,
                                                                                              kv_bar=1.2e3)),
                               t_end=t_end, rtol=1e-10)
    w = math.sqrt(kp)
    for angle in ANGLES:
        assert abs(fmu["states"][angle][-1] - python["states"][angle][-1]) < 1e-7 * E0, angle
        closed_form = E0 * (1 + w * t_end) * math.exp(-w * t_end)
        assert abs(fmu["states"][angle][-1] - closed_form) > 1e-6 * E0   # not the exact FLT response


def test_qolc_of_a_rigid_spacecraft_is_refused(tmp_path):
    config = CONFIGS / "rigid_satellite.yaml"
    with pytest.raises(BuildError, match="is rigid: quasi-open-loop control needs flexible coordinates"):
        build_controller_fmu(config, "qolc", tmp_path / "rigid_qolc.fmu")


def test_the_pd_fmu_with_saturation_equals_the_python_pd(fmus):
    plant, controllers, period = fmus
    gains = {"kp.x": 0.5, "kp.y": 0.8, "kp.z": 0.8, "kd.x": 40.0, "kd.y": 60.0, "kd.z": 60.0, "torque_max": 0.004}
    t_end = 0.02 * period
    fmu = simulate_closed_loop(plant, ControllerFmu(controllers["pd"], parameters=gains), t_end=t_end, rtol=1e-10)
    python = simulate_closed_loop(plant, pd_controller(kp=(0.5, 0.8, 0.8), kd=(40.0, 60.0, 60.0), torque_max=0.004),
                                  t_end=t_end, rtol=1e-10)
    for name in ANGLES:
        other = np.interp(python["time"], fmu["time"], fmu["states"][name])
        assert np.abs(other - python["states"][name]).max() < 1e-7 * E0, name
    for axis in "xyz":
        torque = fmu["inputs"][f"torque_{axis}"]
        assert np.abs(torque).max() == pytest.approx(0.004, rel=1e-12)   # saturated at first
        assert np.abs(torque[-1]) < 0.004                                 # and out of saturation later
    assert all(abs(fmu["states"][a][-1]) < abs(fmu["states"][a][0]) for a in ANGLES)


def test_python_control_systems_in_the_loop(fmus):
    """A static state feedback as a continuous StateSpace equals the callable; its zero-order-hold
    discrete version (dt) equals the callable sampled at dt; a NonlinearIOSystem FLT on the plant's
    flt.* outputs equals the Python FLT; a TransferFunction equals its realization by hand."""
    plant, _, period = fmus
    n = 2 * math.pi / period
    kp, kv = gains_from_orbit_units(4e4, 4e2, n)
    inertia = np.array([700.0, 2500.0, 2500.0])
    K = np.hstack([np.diag(inertia * kp), np.diag(inertia * kv)])     # Q = -K (q, q_dot)
    labels = list(ANGLES) + [a + "_rate" for a in ANGLES]
    torques = ["Q_pitch", "Q_roll", "Q_yaw"]
    feedback = control.ss([], [], [], -K, inputs=labels, outputs=torques, name="static")

    def callable_feedback(t, x, p):
        state = np.array([x[p.state_names.index(s)] for s in labels])
        return dict(zip(torques, -K @ state))

    t_end = 0.01 * period
    a = simulate_closed_loop(plant, feedback, t_end=t_end, rtol=1e-10)
    b = simulate_closed_loop(plant, callable_feedback, t_end=t_end, rtol=1e-10)
    assert np.abs(a["states"]["pitch"][-1] - b["states"]["pitch"][-1]) < 1e-9 * E0
    dt = 5.0
    discrete = control.ss([], [], [], -K, dt, inputs=labels, outputs=torques, name="zoh")
    c = simulate_closed_loop(plant, discrete, t_end=t_end, rtol=1e-10)
    d = simulate_closed_loop(plant, callable_feedback, t_end=t_end, rtol=1e-10, sample_time=dt)
    assert np.abs(c["states"]["roll"][-1] - d["states"]["roll"][-1]) < 1e-9 * E0
    assert np.abs(c["states"]["roll"][-1] - a["states"]["roll"][-1]) > 1e-6 * E0   # the hold matters
    mass = [f"flt__M_{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)]
    force = ["flt__F_1", "flt__F_2", "flt__F_3"]

    def flt_output(t, x, u, params):
        q, rate, M, F = u[:3], u[3:6], u[6:15].reshape(3, 3), u[15:]
        return M @ (-kp * q - kv * rate) + F

    nonlinear = control.nlsys(None, flt_output, inputs=labels + mass + force, outputs=torques, name="flt_io")
    e = simulate_closed_loop(plant, nonlinear, t_end=t_end, rtol=1e-10)
    f = simulate_closed_loop(plant, flt_controller(kp=kp, kv=kv), t_end=t_end, rtol=1e-10)
    assert np.abs(e["states"]["yaw"] - np.interp(e["time"], f["time"], f["states"]["yaw"])).max() < 1e-8 * E0
    # A TransferFunction (a lead compensator on pitch) against its hand-made realization
    # x_dot = -b x + e, Q = K (a - b) x + K e, for C(s) = K (s + a) / (s + b).
    gain, a_, b_ = -2500.0 * kp * 5, 0.2 * math.sqrt(kp), 5 * math.sqrt(kp)
    lead = control.tf([gain, gain * a_], [1.0, b_], inputs=["pitch"], outputs=["Q_pitch"], name="lead")
    by_hand = control.ss([[-b_]], [[1.0]], [[gain * (a_ - b_)]], [[gain]], inputs=["pitch"], outputs=["Q_pitch"])
    h = simulate_closed_loop(plant, lead, t_end=t_end, rtol=1e-10)
    k = simulate_closed_loop(plant, by_hand, t_end=t_end, rtol=1e-10)
    assert abs(h["states"]["pitch"][-1] - k["states"]["pitch"][-1]) < 1e-9 * E0
    assert abs(h["states"]["pitch"][-1]) < 0.5 * E0   # the lead stabilizes pitch
    # An operating point: the loop holds the plant at the offset attitude.
    held = LinearController(feedback, input_offset={"pitch": E0, "roll": E0, "yaw": E0})
    g = simulate_closed_loop(plant, held, t_end=t_end, rtol=1e-10)
    assert abs(g["states"]["pitch"][-1] - E0) < abs(a["states"]["pitch"][-1] - E0)


def test_bad_loops_are_refused_before_integrating(fmus):
    plant, controllers, _ = fmus
    flt = controllers["flt"]
    cases = [
        (ControllerFmu(flt, connections={"pitchh": "pitch"}), "flt has no input 'pitchh'; did you mean pitch"),
        (ControllerFmu(flt, connections={"pitch": "ptch"}), "reads plant variable 'ptch'.*did you mean pitch"),
        (ControllerFmu(flt, outputs={"Q_pitch": "Q_pich"}), "drives 'Q_pich', which is not an input"),
        (ControllerFmu(flt, outputs={"Q_pith": "Q_pitch"}), "has no output 'Q_pith'"),
        (ControllerFmu(flt, parameters={"kp.pitch": -1.0}), r"kp.pitch must be >= 0"),
        (ControllerFmu(flt, parameters={"kv.roll": math.inf}), "kv.roll = inf is not finite"),
        (ControllerFmu(flt, parameters={"kp.pich": 1.0}), "no variable 'kp.pich'; did you mean kp.pitch"),
        ([ControllerFmu(flt), ControllerFmu(controllers["qolc"])], "Q_pitch is set by both"),
        (control.ss([], [], [], [[np.nan]], inputs=["pitch"], outputs=["Q_pitch"]), "non-finite"),
        (control.ss([], [], [], [[1.0]], inputs=["pitchh"], outputs=["Q_pitch"]), "reads 'pitchh'"),
        (control.ss([], [], [], [[1.0]], inputs=["pitch"], outputs=["pitch"]), "drives 'pitch', which is not an input"),
        (42, "a controller must be"),
        (control.ss([], [], [], [[1.0]], inputs=["angular_acceleration__x"], outputs=["Q_pitch"]),
         "reads angular_acceleration.x, which depend.* on the plant's inputs"),
    ]
    for controller, message in cases:
        with pytest.raises(SimulationError, match=message):
            simulate_closed_loop(plant, controller, t_end=1.0)
    with pytest.raises(SimulationError, match="x0 must have"):
        simulate_closed_loop(plant, ControllerFmu(flt), t_end=1.0, x0=[0.0, 0.0])
    with pytest.raises(BuildError, match="kp_bar must be finite"):
        flt_gains(1e-3, kp_bar=[1.0, math.nan, 1.0])


def test_gains_show_in_the_thesis_orbit_rate_units(fmus):
    """The FLT FMU's gains are SI; their display units are the thesis's orbit-rate units (§5.2), so
    an FMI tool shows the default K_p, K_v as 36e4 and 1.2e3 (K_p = k_p n^2, K_v = k_v n)."""
    from fmpy import read_model_description

    _, controllers, period = fmus
    description = read_model_description(str(controllers["flt"]))
    variables = {v.name: v for v in description.modelVariables}
    n = 2 * math.pi / period
    for name, shown, power in (("kp.pitch", 36e4, 2), ("kv.yaw", 1.2e3, 1)):
        variable = variables[name]
        unit = next(u for u in description.unitDefinitions if u.name == variable.unit)
        factor = next(d.factor for d in unit.displayUnits if d.name == variable.displayUnit)
        assert factor == pytest.approx(n ** -power, rel=1e-12)
        assert float(variable.start) * factor == pytest.approx(shown, rel=1e-12)


def test_the_loop_processes_the_plant_time_events(tmp_path):
    """configs/sfu.yaml deploys at a constant rate over [0, 600] s: the stop is a time event whose
    impulse changes the rates. With no torque the closed loop must follow fmpy's own event-handling
    CVode run."""
    from orbiflex.simulation import simulate

    sfu = fmu_for(CONFIGS / "sfu.yaml", tmp_path)
    t_end = 700.0
    loop = simulate_closed_loop(sfu, lambda t, x, plant: {}, t_end=t_end, rtol=1e-10)
    with __import__("orbiflex.fmu", fromlist=["PlantFunction"]).PlantFunction(sfu) as p:
        period = p.get(["orbit.period"])[0]
    free = simulate(sfu, orbits=t_end / period, rtol=1e-10, progress=False)
    for name in ("pitch", "pitch_rate"):
        scale = np.abs(free[name]).max()
        assert abs(loop["states"][name][-1] - free[name][-1]) < 1e-6 * scale, name
    # The jump at 600 s is recorded: the time appears twice, with the rates before and after.
    at_stop = np.flatnonzero(np.isclose(loop["time"], 600.0, rtol=0, atol=1e-9))
    assert len(at_stop) == 2


def test_every_block_is_sampled_once_per_instant():
    """Two discrete counters at dt = 0.1 s and 0.3 s over 1 s: 10 and 4 updates (t = 0 included),
    although 3 x 0.1 is not 0.3 in floating point."""
    from orbiflex.control.closed_loop import _merged_instants

    instants = _merged_instants([k * 0.1 for k in range(1, 10)] + [k * 0.3 for k in range(1, 4)], 1.0)
    assert len(instants) == 9 + 0  # 0.3, 0.6, 0.9 merge with 3 x 0.1, 6 x 0.1, 9 x 0.1
