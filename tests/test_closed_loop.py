"""Closed-loop attitude control (thesis §5.2-5.4): the feedback linearization
on INSAT II, input validation of the closed-loop simulator, and an LQR
designed on a finite-difference linearization of the (unstable) FEL."""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from orbiflex.control.closed_loop import reduced_dynamics, simulate_closed_loop
from orbiflex.control.designs import (flt_controller, gains_from_orbit_units, linearize_fd,
                                      lqr_controller)
from orbiflex.errors import SimulationError
from orbiflex.fmu import PlantFunction
from physics import CONFIGS, fmu_for

ANGLES = ("pitch", "roll", "yaw")
TORQUES = ("Q_pitch", "Q_roll", "Q_yaw")
E0 = math.radians(1.0)          # INSAT II's initial error in every axis (configs/insat2.yaml)

# §5.2: the three critically damped gain sets (orbit-rate units), the error at 0.001 orbit
# quoted in the text [deg], and Table 5-2's rigid rows (psi_0 = phi_0 = lambda_0 = 1 deg) [N m].
THESIS_GAIN_SETS = [
    # kp_bar, kv_bar, error at 0.001 orbit, (Q_psi, Q_phi, Q_lambda) max
    (36e4, 1.2e3, 0.11, (-0.023, -0.088, -0.089)),
    (64e4, 1.6e3, 0.04, (-0.040, -0.154, -0.155)),
    (100e4, 2.0e3, 0.01, (-0.061, -0.235, -0.236)),
]


@pytest.fixture(scope="module")
def rigid_insat2(tmp_path_factory):
    """INSAT II with the solar array and boom removed: the main body B_c alone."""
    config = yaml.safe_load((CONFIGS / "insat2.yaml").read_text())
    config["bodies"] = config["bodies"][:1]
    config["name"] = "insat2_rigid"
    config["description"] = "INSAT II main body alone (closed-loop tests)"
    directory = tmp_path_factory.mktemp("insat2_rigid")
    path = directory / "insat2_rigid.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return fmu_for(path, directory), config["orbit"]["period"]


@pytest.mark.parametrize("kp_bar, kv_bar, thesis_error_deg, thesis_torques", THESIS_GAIN_SETS)
def test_flt_on_rigid_insat2_gives_the_critically_damped_closed_form(rigid_insat2, kp_bar, kv_bar,
                                                                     thesis_error_deg, thesis_torques):
    """Eq. 5.4 with K_v^2 = 4 K_p: e(t) = e0 (1 + w t) exp(-w t), w = sqrt(kp), in every axis.

    The rigid plant is INSAT II's main body alone (Table 5-1: I = 718, 1960,
    1810 kg m^2), so the torques are not the thesis's: Table 5-2's rigid rows
    imply about (660, 2550, 2490) kg m^2 for the composite with rigid
    appendages, whose tabulated inertias no uniform array or boom of Table
    5-1's mass and length has (configs/insat2.yaml; with uniform appendages our
    composite is ~1.7x the thesis's in roll and yaw). Only the pitch torque,
    where the main body dominates, is compared within 15 %; roll and yaw are
    printed side by side.
    """
    fmu, period = rigid_insat2
    n = 2 * math.pi / period
    kp, kv = gains_from_orbit_units(kp_bar, kv_bar, n)
    assert kv**2 == pytest.approx(4 * kp, rel=1e-12)            # critically damped (Eq. 5.5)
    w = math.sqrt(kp)
    t_end = 0.002 * period                                        # ~7.5 time constants 1/w at the lowest gain
    run = simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv), t_end=t_end, rtol=1e-10)
    t = run["time"]
    closed_form = E0 * (1 + w * t) * np.exp(-w * t)
    for angle in ANGLES:
        assert np.max(np.abs(run["states"][angle] - closed_form)) <= 1e-6 * E0, angle
    # same gains in every axis: identical responses (§5.2)
    assert np.max(np.abs(run["states"]["roll"] - run["states"]["pitch"])) <= 1e-9 * E0
    assert np.max(np.abs(run["states"]["yaw"] - run["states"]["pitch"])) <= 1e-9 * E0
    # §5.2's pointing errors at 0.001 orbit (quoted to one significant figure)
    error_deg = math.degrees(np.interp(0.001 * period, t, run["states"]["pitch"]))
    assert error_deg == pytest.approx(thesis_error_deg, abs=0.005)

    # control effort: Q = M~ v + F~ with v = -w^2 e0 (1 - w t) exp(-w t): largest at t = 0, where
    # the gravity-gradient and orbital-rate terms in F~ are ~1e-6 of M~ v
    with PlantFunction(fmu) as plant:
        M, F = reduced_dynamics(plant, 0.0, plant.x0)
    initial = M @ np.full(3, -kp * E0) + F
    peaks = [run["inputs"][q][np.argmax(np.abs(run["inputs"][q]))] for q in TORQUES]
    assert peaks == pytest.approx(initial, rel=1e-9)
    print(f"\nK_p = {kp_bar:.3g}: error at 0.001 orbit {error_deg:.4f} deg (thesis {thesis_error_deg}); "
          f"max relative deviation from the closed form "
          f"{max(np.max(np.abs(run['states'][a] - closed_form)) for a in ANGLES) / E0:.1e}")
    for q, ours, theirs in zip(TORQUES, peaks, thesis_torques):
        print(f"  max {q:8s} {ours:+.4f} N m   Table 5-2 (rigid) {theirs:+.3f} N m   ratio {ours / theirs:.2f}")
    assert peaks[0] == pytest.approx(thesis_torques[0], rel=0.15)


def test_flt_with_zero_order_hold_tracks_the_closed_form_and_holds_the_torque(rigid_insat2):
    """Sampled at 0.5 s (about 1/46 of 1/w) the response stays within 1 % of e0 of the closed form."""
    fmu, period = rigid_insat2
    kp, kv = gains_from_orbit_units(36e4, 1.2e3, 2 * math.pi / period)
    sample_time = 0.5
    run = simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv), t_end=100.0, sample_time=sample_time)
    t = run["time"]
    w = math.sqrt(kp)
    closed_form = E0 * (1 + w * t) * np.exp(-w * t)
    deviation = np.max(np.abs(run["states"]["pitch"] - closed_form))
    assert 1e-6 * E0 < deviation < 1e-2 * E0                      # not continuous, but close
    # Held over [k Ts, (k+1) Ts): at every sample instant the time appears twice (before and after
    # the new value), and between the instants the torque is constant.
    torque = run["inputs"]["Q_roll"]
    jumps = np.flatnonzero(np.diff(t) == 0) + 1
    assert np.allclose(t[jumps], sample_time * np.arange(1, round(100.0 / sample_time)), rtol=0, atol=1e-9)
    for segment in np.split(torque, jumps):
        assert np.all(segment == segment[0])


def test_unknown_input_is_rejected_before_integrating(rigid_insat2):
    fmu, _ = rigid_insat2
    calls = []

    def controller(t, x, plant):
        calls.append(t)
        return {"Q_pitch": 0.0, "Q_rol": 1.0}

    with pytest.raises(SimulationError, match="'Q_rol'"):
        simulate_closed_loop(fmu, controller, t_end=10.0)
    assert calls == [0.0]


def test_non_finite_gains_and_torques_are_errors(rigid_insat2):
    fmu, _ = rigid_insat2
    with pytest.raises(ValueError, match="kp"):
        flt_controller(kp=math.nan, kv=1.0)
    with pytest.raises(ValueError, match="kv"):
        flt_controller(kp=1.0, kv=[1.0, math.inf, 1.0])
    calls = []

    def infinite(t, x, plant):
        calls.append(t)
        return {"Q_yaw": math.inf}

    with pytest.raises(SimulationError, match="non-finite Q_yaw"):
        simulate_closed_loop(fmu, infinite, t_end=10.0)
    assert calls == [0.0]

    def fails_later(t, x, plant):
        return {"torque_x": math.nan if t > 1.0 else 0.0}

    with pytest.raises(SimulationError, match="non-finite torque_x"):
        simulate_closed_loop(fmu, fails_later, t_end=10.0)


def test_lqr_on_the_fd_linearization_stabilizes_the_flexible_fel():
    """The FEL is unstable in its design orientation (§4.2): an LQR designed on the
    finite-difference linearization at x = 0 brings 1 deg errors in all three angles
    to below 0.05 deg within 0.2 orbit, while the open loop drifts away."""
    fmu = fmu_for(CONFIGS / "fel.yaml")
    with PlantFunction(fmu) as plant:
        nx, names, period = plant.nx, plant.state_names, plant.get(["orbit.period"])[0]
    model = linearize_fd(fmu, np.zeros(nx))
    assert model.nstates == nx and list(model.input_labels) == list(TORQUES)
    assert np.max(np.linalg.eigvals(model.A).real) > 1e-4       # unstable libration (~1.2e-3 s^-1)

    n = 2 * math.pi / period
    weights = np.zeros(nx)
    weights[[names.index(a) for a in ANGLES]] = 1 / math.radians(0.01) ** 2
    weights[[names.index(a + "_rate") for a in ANGLES]] = 1 / (math.radians(0.01) * 20 * n) ** 2
    controller = lqr_controller(model, np.diag(weights), np.eye(3), np.zeros(nx))
    assert np.all(controller.closed_loop_poles.real < 0)

    x0 = np.zeros(nx)
    x0[[names.index(a) for a in ANGLES]] = math.radians(1.0)
    t_end = 0.2 * period
    closed = simulate_closed_loop(fmu, controller, t_end=t_end, x0=x0, rtol=1e-8)
    opened = simulate_closed_loop(fmu, lambda t, x, plant: {}, t_end=t_end, x0=x0, rtol=1e-8)
    final_closed = [math.degrees(closed["states"][a][-1]) for a in ANGLES]
    final_open = [math.degrees(opened["states"][a][-1]) for a in ANGLES]
    peak = [np.max(np.abs(closed["inputs"][q])) for q in TORQUES]
    print(f"\nFEL after 0.2 orbit: LQR {np.round(final_closed, 6)} deg, open loop {np.round(final_open, 3)} deg; "
          f"peak |Q| {np.round(peak, 1)} N m")
    assert max(abs(e) for e in final_closed) < 0.05
    assert max(abs(e) for e in final_open) > 2.0


def test_quasi_closed_loop_flt_on_flexible_insat2_reproduces_fig_5_7():
    """§5.4: with M~ and F~ from the actual flexible state (quasi-closed loop, Eqs. 5.8-5.9)
    the librational response is still the rigid closed form (Eq. 5.9a), and the control
    excites the appendages: for K_p = 100 x 10^4 the thesis's peak tip deflections are
    0.054 cm (array, epsilon_1^x), 0.073 cm and 0.071 cm (boom, delta_2^y and delta_2^z)."""
    fmu = fmu_for(CONFIGS / "insat2.yaml")
    with PlantFunction(fmu) as plant:
        period = plant.get(["orbit.period"])[0]
    kp, kv = gains_from_orbit_units(100e4, 2.0e3, 2 * math.pi / period)
    tips = ("solar_array.tip", "solar_boom.tip_y", "solar_boom.tip_z")
    run = simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv), t_end=0.002 * period, rtol=1e-9,
                               record=tips)
    w = math.sqrt(kp)
    t = run["time"]
    closed_form = E0 * (1 + w * t) * np.exp(-w * t)
    for angle in ANGLES:
        assert np.max(np.abs(run["states"][angle] - closed_form)) <= 1e-6 * E0, angle
    peaks_cm = [100 * np.max(np.abs(run["outputs"][tip])) for tip in tips]
    torques = [run["inputs"][q][np.argmax(np.abs(run["inputs"][q]))] for q in TORQUES]
    print(f"\nflexible INSAT II, K_p = 1e6: peak tips {np.round(peaks_cm, 4)} cm (thesis 0.054, 0.073, 0.071); "
          f"max Q {np.round(torques, 3)} N m (Table 5-2: -0.067, -0.151, +0.329; our roll/yaw inertia "
          f"is ~1.7x the thesis's)")
    assert peaks_cm == pytest.approx([0.054, 0.073, 0.071], rel=0.15)


def test_the_cosimulation_loop_of_the_qclc_fmu_equals_the_model_exchange_loop(tmp_path):
    """Flexible INSAT II under the qclc controller FMU sampled every 2 s, 120 s: the CS loop (plant
    and controller FMUs stepped by their Co-Simulation interfaces, the plant's own CVODE) and the
    ME loop (scipy's LSODA over the ME interface, piecewise between the same samples) integrate
    the same sampled system, each at rtol 1e-10."""
    from orbiflex.control import ControllerFmu
    from orbiflex.fmu import build_controller_fmu, flt_gains

    plant = fmu_for(CONFIGS / "insat2.yaml", tmp_path)
    period = 86164.1
    controller = ControllerFmu(build_controller_fmu(CONFIGS / "insat2.yaml", "qclc", tmp_path / "qclc.fmu"),
                               parameters=flt_gains(2 * math.pi / period, kp_bar=36e4, kv_bar=1.2e3), sample_time=2.0)
    record = ["solar_array.tip"]
    cs = simulate_closed_loop(plant, controller, t_end=120.0, rtol=1e-10, record=record, interface="cs")
    me = simulate_closed_loop(plant, controller, t_end=120.0, rtol=1e-10, record=record)
    assert np.allclose(cs["time"], np.arange(0.0, 121.0, 2.0), rtol=0, atol=1e-12)
    # the ME row of a sample instant after the jump (the later of two equal times) holds the new torque
    index = np.searchsorted(me["time"], cs["time"] + 1e-9) - 1
    assert np.allclose(me["time"][index], cs["time"], rtol=0, atol=1e-9)
    for name in ANGLES:   # rad; at rtol 1e-10 each integrator's error is ~1e-11 of the 1e-2 rad error
        assert np.abs(cs["states"][name] - me["states"][name][index]).max() < 1e-9
    for name in ANGLES:   # rad/s, on rates of ~1e-4 rad/s; the yaw rate, which carries the array's 0.29-Hz
        # vibration, is the least accurate: the CS run differs from itself at rtol 1e-12 by 8e-11 rad/s
        assert np.abs(cs["states"][f"{name}_rate"] - me["states"][f"{name}_rate"][index]).max() < 1e-9
    for name in TORQUES:  # N m: the same law of the sampled states, which multiplies the rates' differences
        # by M~ K_v (Eq. 5.2): 1e-10 rad/s of yaw rate is 1e-7 N m of Q_yaw, 1e-6 of its largest value
        assert np.abs(cs["inputs"][name] - me["inputs"][name][index]).max() < 1e-6 * np.abs(me["inputs"][name]).max()
    assert np.abs(cs["outputs"]["solar_array.tip"] - me["outputs"]["solar_array.tip"][index]).max() < 1e-9
    assert cs["inputs"]["Q_pitch"][0] != 0.0 and np.ptp(cs["inputs"]["Q_pitch"]) > 0


def test_the_cosimulation_loop_refuses_what_it_cannot_run(rigid_insat2, tmp_path):
    fmu, period = rigid_insat2
    kp, kv = gains_from_orbit_units(36e4, 1.2e3, 2 * math.pi / period)
    with pytest.raises(SimulationError, match="couples controller FMUs"):
        simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv), t_end=10.0, sample_time=1.0, interface="cs")
    with pytest.raises(SimulationError, match="method belong"):
        simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv), t_end=10.0, method="BDF", interface="cs")
    with pytest.raises(SimulationError, match="interface must be"):
        simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv), t_end=10.0, interface="ssp")


def test_the_cosimulation_loop_reports_failures_as_the_fmus_word_them_and_a_progress_bar_changes_nothing(tmp_path):
    """The CS loop runs in C (orbiflex.fmu.master, fmu_src/master/sampled_loop.cpp): a step the plant
    fails and a controller output the controller refuses are SimulationErrors with the FMU's own
    message; shown with a progress bar (the points run in chunks) the results are the same to the bit."""
    from orbiflex.control import ControllerFmu
    from orbiflex.fmu import build_controller_fmu, flt_gains

    plant = fmu_for(CONFIGS / "insat2.yaml", tmp_path)
    qclc = build_controller_fmu(CONFIGS / "insat2.yaml", "qclc", tmp_path / "qclc.fmu")
    gains = flt_gains(2 * math.pi / 86164.1, kp_bar=36e4, kv_bar=1.2e3)
    controller = ControllerFmu(qclc, parameters=gains, sample_time=1.0)
    with pytest.raises(SimulationError, match=r"\.fmu: fmi2DoStep from t = 0\.000000 s by 1\.000000 s failed.*"
                                              r"CV_TOO_MUCH_ACC"):
        simulate_closed_loop(plant, controller, t_end=5.0, rtol=1e-300, interface="cs")
    overflowing = ControllerFmu(qclc, parameters={**gains, **{f"kp.{a}": 1e308 for a in ANGLES}}, sample_time=1.0)
    with pytest.raises(SimulationError, match=r"qclc\.fmu: fmi2GetReal: Q_pitch of flt is not finite at t = 0"):
        simulate_closed_loop(plant, overflowing, t_end=5.0, interface="cs")
    quiet = simulate_closed_loop(plant, controller, t_end=600.0, rtol=1e-8, record=["flt.M_11"], interface="cs")
    shown = simulate_closed_loop(plant, controller, t_end=600.0, rtol=1e-8, record=["flt.M_11"], interface="cs",
                                 progress=True)
    assert np.array_equal(quiet["time"], shown["time"]) and len(quiet["time"]) == 601
    for part in ("states", "inputs", "outputs"):
        for name in quiet[part]:
            assert np.array_equal(quiet[part][name], shown[part][name]), (part, name)
    assert np.ptp(quiet["inputs"]["Q_pitch"]) > 0
