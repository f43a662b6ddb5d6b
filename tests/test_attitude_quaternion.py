"""Large-angle attitude (issue 12): ``attitude: quaternion``, the quaternion of
F_c relative to F_s with omega (F_c relative to F_s, in F_c) as the
generalized speeds of the Kane assembly, q_dot = 1/2 q (x) omega.

* the fast equations against the Euler twin's differentiated Lagrangian
  through the kinematic map u = diag(E, 1) q_dot (tests/cpp/check_main.cpp);
  the random quaternions there are not of unit norm, so the check also shows
  that the equations do not see the norm;
* directional derivatives, allocations;
* near roll = +-90 deg: the Euler accelerations' 1 / cos roll growth, the
  quaternion model's none;
* trajectories: quaternion vs Euler away from the singularity; the FEL
  through roll = +-90 deg; a circular-orbit tumble's Jacobi integral; a
  torque-free axisymmetric body against the closed-form precession;
* linearization, the PD loop in quaternion mode, FLT refused (FMU state: test_fmu_interface.py);
* bad input.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from fmpy import read_model_description, simulate_fmu
from scipy.spatial.transform import Rotation

from orbiflex.config import load_config
from orbiflex.control.closed_loop import simulate_closed_loop
from orbiflex.control.designs import pd_controller
from orbiflex.control.linearization import linearize as orbiflex_linearize
from orbiflex.control.loop_blocks import ControllerFmu
from orbiflex.config.model import Spacecraft
from orbiflex.config.reading import parse_config_text
from orbiflex.errors import BuildError, ConfigError
from orbiflex.fmu import PlantFunction
from orbiflex.fmu.controllers import build_controller_fmu
from physics import (CONFIGS, DATA, assert_matches_the_lagrangian, check_tool, fmu_for, libration_frequencies, linearize,
                     normalized_json)

ANGLES = ("pitch", "roll", "yaw")
E0 = math.radians(1.0)  # configs/insat2.yaml starts 1 deg off in every axis
QUATERNION = tuple(f"quaternion.{c}" for c in "wxyz")
OMEGA = tuple(f"omega.{c}" for c in "xyz")
TREES = [CONFIGS / "fel.yaml", CONFIGS / "pmc.yaml", CONFIGS / "sfu.yaml", DATA / "general_tree.yaml"]


def variant(config, tmp_path, suffix, **changes):
    """A copy of a configuration with top-level fields replaced (``orbit`` and ``initial`` merged)."""
    data = parse_config_text(config.read_text(), str(config))
    for key, value in changes.items():
        if key in ("orbit", "initial") and isinstance(value, dict):
            data[key] = {**data.get(key, {}), **value}
        else:
            data[key] = value
    path = tmp_path / f"{config.stem}_{suffix}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def quaternion_variant(config, tmp_path, **changes):
    return variant(config, tmp_path, "quaternion", attitude="quaternion", **changes)


def attitude_from_quaternion(result):
    """Attitude matrices F_c -> F_s of recorded quaternion states (w, x, y, z)."""
    q = np.column_stack([result[name] for name in QUATERNION])
    return Rotation.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()


# ---------------------------------------------------------------- the equations


@pytest.mark.parametrize("config", TREES + [CONFIGS / "rigid_satellite.yaml", CONFIGS / "insat2_thermal.yaml"],
                         ids=lambda p: p.stem)
def test_quaternion_equations_match_the_lagrangian_through_the_kinematic_map(config, tmp_path):
    assert_matches_the_lagrangian(normalized_json(quaternion_variant(config, tmp_path), tmp_path), bound=1e-12)


@pytest.mark.parametrize("config", [DATA / "general_tree.yaml", CONFIGS / "insat2_thermal.yaml"], ids=lambda p: p.stem)
def test_quaternion_directional_derivatives_match_differences_and_the_lagrangian(config, tmp_path):
    rows = check_tool("jacobian", str(normalized_json(quaternion_variant(config, tmp_path), tmp_path)), "2")
    for row in rows:
        assert row["ok"]
        assert row["max_error"] < 1e-6, row
        assert row["input_error"] < 1e-9, row


def test_quaternion_evaluation_allocates_nothing(tmp_path):
    (row,) = check_tool("allocations", str(normalized_json(quaternion_variant(DATA / "general_tree.yaml", tmp_path),
                                                            tmp_path)))
    assert row["allocations_per_evaluation"] == 0


def test_quaternion_states_start_from_the_initial_angles(tmp_path):
    """Initial pitch, roll, yaw and their rates become the quaternion and omega = E (Eq. 2.2) rates."""
    initial = {"pitch": 20.0, "roll": -35.0, "yaw": 50.0, "pitch_rate": 0.01, "roll_rate": -0.02, "yaw_rate": 0.03}
    path = quaternion_variant(CONFIGS / "rigid_satellite.yaml", tmp_path, initial=initial)
    with PlantFunction(fmu_for(path, tmp_path)) as plant:
        assert plant.state_names[:7] == [*QUATERNION, *OMEGA]
        plant.derivatives(plant.x0)
        angles = plant.get(ANGLES)
        omega = plant.x0[4:7]
    assert np.degrees(angles) == pytest.approx([20.0, -35.0, 50.0], abs=1e-12)
    pitch, roll, yaw = (math.radians(initial[a]) for a in ANGLES)
    E = np.array([[math.cos(roll) * math.cos(yaw), -math.sin(yaw), 0],
                  [-math.sin(roll), 0, 1],
                  [math.cos(roll) * math.sin(yaw), math.cos(yaw), 0]])
    rates = np.radians([initial[f"{a}_rate"] for a in ANGLES])
    assert omega == pytest.approx(E @ rates, abs=1e-15)


# ---------------------------------------------------------------- trajectories


def simulate(fmu, stop_time, outputs, interval, fmi_type="CoSimulation", rtol=1e-12):
    """CVODE at `rtol` (the FMU's own for Co-Simulation, fmpy's for Model Exchange: both BDF, absolute
    tolerances rtol times the nominals), outputs every `interval` s; for Model Exchange at most every half
    of the FMU's step (its fastest mode's period), as fmpy's CVode takes at most 500 steps per output."""
    if fmi_type == "ModelExchange":
        interval = min(interval, float(read_model_description(str(fmu)).defaultExperiment.stepSize) / 2)
    return simulate_fmu(str(fmu), fmi_type=fmi_type, stop_time=stop_time, relative_tolerance=rtol,
                        output_interval=interval, output=list(outputs))


@pytest.mark.parametrize("config", TREES, ids=lambda p: p.stem)
def test_quaternion_and_euler_agree_over_an_orbit(config, tmp_path):
    """The same spacecraft and start in both modes: pitch, roll, yaw within 1e-8 rad over an orbit
    (an orbit's first 40 % for the FEL, before its tumble takes roll near 90 deg)."""
    period = float(load_config(config)["orbit"]["period"])
    stop = 0.4 * period if config.stem == "fel" else period
    euler_fmu = fmu_for(config, tmp_path)
    quaternion_fmu = fmu_for(quaternion_variant(config, tmp_path), tmp_path)
    interval = stop / 400
    euler = simulate(euler_fmu, stop, ANGLES, interval)
    quaternion = simulate(quaternion_fmu, stop, [*ANGLES, *QUATERNION], interval)
    assert np.abs(euler["roll"]).max() < math.radians(80)  # away from the singularity
    worst = {name: np.abs(np.angle(np.exp(1j * (quaternion[name] - euler[name])))).max() for name in ANGLES}
    norm = np.sqrt(sum(quaternion[name] ** 2 for name in QUATERNION))
    print(f"{config.stem}: quaternion - Euler {worst} rad, max | |q| - 1 | = {np.abs(norm - 1).max():.2e}")
    assert max(worst.values()) < 1e-8, worst
    assert np.abs(norm - 1).max() < 1e-9


RATES = ("pitch_rate", "roll_rate", "yaw_rate")


def test_near_roll_90_the_euler_accelerations_grow_as_1_over_cos_roll_and_the_quaternion_ones_do_not(tmp_path):
    """The FEL at roll = 90 deg - delta, tumbling (0.3 deg/s in roll, 0.01 and 0.02 deg/s in pitch and yaw): in
    Euler angles E of Eq. 2.2 loses rank as cos roll = sin delta -> 0, and the pitch and yaw accelerations grow as
    1 / sin delta (sin delta times them the same within 1 % from delta = 1e-3 to 1e-5 rad, a 100-fold growth); at the
    same attitudes and body rates the quaternion model's omega_dot converges as delta -> 0, roll = 90 deg itself included
    (each step of delta changes it by less than the step before)."""
    def accelerations(delta, attitude):
        start = {"pitch": 10.0, "roll": 90.0 - math.degrees(delta), "yaw": 20.0,
                 "pitch_rate": 0.01, "roll_rate": 0.3, "yaw_rate": 0.02}
        config = variant(CONFIGS / "fel.yaml", tmp_path, f"{attitude}_{delta:g}", attitude=attitude, initial=start)
        with PlantFunction(fmu_for(config, tmp_path)) as plant:
            rates = [plant.state_names.index(n) for n in (OMEGA if attitude == "quaternion" else RATES)]
            return plant.derivatives(plant.x0)[rates]

    deltas = (1e-3, 1e-4, 1e-5)
    scaled = np.array([math.sin(d) * accelerations(d, "euler") for d in deltas])
    print("sin(delta) x (pitch, roll, yaw) accelerations:", scaled)
    assert scaled[:, [0, 2]] == pytest.approx(np.tile(scaled[0, [0, 2]], (3, 1)), rel=1e-2)
    assert np.abs(scaled[0, [0, 2]]).min() > 1e3 * np.abs(scaled[0, 1])   # pitch and yaw carry the singularity
    omega_dot = np.array([accelerations(d, "quaternion") for d in (*deltas, 0.0)])
    steps = np.linalg.norm(np.diff(omega_dot, axis=0), axis=1)
    print("quaternion omega_dot:", omega_dot, "changes:", steps)
    assert np.all(np.isfinite(omega_dot)) and np.all(steps[1:] < steps[:-1])
    assert steps[-1] < 1e-3 * np.linalg.norm(omega_dot[-1])


def test_fel_tumbles_through_roll_90_for_five_orbits(tmp_path):
    """The FEL rolled at 0.3 deg/s (4.5 orbital rates) from its design attitude, in quaternion mode: five orbits
    through several passes near roll = +-90 deg, with its quaternion's norm kept (drift reported) and its Jacobi
    integral conserved. (The default experiment tumbles in pitch: its roll stays far from 90 deg.)"""
    config = quaternion_variant(CONFIGS / "fel.yaml", tmp_path, initial={"roll_rate": 0.3})
    period = float(load_config(config)["orbit"]["period"])
    fmu = fmu_for(config, tmp_path)
    # rtol 1e-10: 9 passes, drift 9e-14, Jacobi change 1.1e-10, final roll 2e-11 rad from the run at 1e-12
    result = simulate(fmu, 5 * period, [*ANGLES, *QUATERNION, "energy.jacobi", "orbit_count"], period / 2000,
                      rtol=1e-10)
    assert result["orbit_count"][-1] == pytest.approx(5.0, abs=1e-9)
    # |roll| near 90 deg: count the separate passes
    near = np.abs(result["roll"]) > math.radians(85)
    passes = int(np.count_nonzero(near[1:] & ~near[:-1]))
    norm = np.sqrt(sum(result[name] ** 2 for name in QUATERNION))
    drift = np.abs(norm - 1).max()
    jacobi = result["energy.jacobi"]
    change = np.abs(jacobi - jacobi[0]).max() / np.abs(jacobi).max()
    print(f"fel rolling, 5 orbits: {passes} passes of |roll| > 85 deg, max | |q| - 1 | = {drift:.3e}, "
          f"Jacobi change {change:.2e} of its largest value")
    assert passes >= 2, passes
    assert drift < 1e-9
    assert change < 1e-6  # circular orbit, undamped FEL: conserved to the integration


def test_jacobi_integral_of_a_circular_orbit_tumble_is_conserved(tmp_path):
    """A rigid satellite (circular orbit) spun up to several orbital rates about every axis tumbles through
    roll = +-90 deg; T2 - T0 + U stays within 1e-8 of the energy scale (the largest of |T2|, |T0|, |U|)."""
    config = quaternion_variant(DATA / "rigid_diagonal.yaml", tmp_path, initial={"omega": [0.1, -0.2, 1.0]})
    period = float(load_config(config)["orbit"]["period"])
    fmu = fmu_for(config, tmp_path)
    result = simulate(fmu, period, ["roll", "energy.jacobi", "energy.kinetic", "energy.potential"], period / 2000)
    assert np.abs(result["roll"]).max() > math.radians(85)  # a real tumble
    scale = max(np.abs(result["energy.kinetic"]).max(), np.abs(result["energy.potential"]).max())
    jacobi = result["energy.jacobi"]
    error = np.abs(jacobi - jacobi[0]).max() / scale
    print(f"tumble Jacobi error {error:.3e} of {scale:.6e} J")
    assert error < 1e-8


def test_torque_free_axisymmetric_body_precesses_as_the_closed_form(tmp_path):
    """Orbit frozen (F_s inertial) and gravity negligible (period 1e12 s: n^2 ~ 4e-23 s^-2 against
    omega^2 ~ 1e-2): body-frame omega_perp turns at lambda = (I_a - I_t) / I_t omega_z and the symmetry
    axis precesses about the fixed angular momentum H at |H| / I_t (Goldstein §5.6)."""
    it, ia = 300.0, 500.0
    w0 = np.array([0.05, 0.0, 0.1])
    data = {"name": "spinner", "attitude": "quaternion",
            "orbit": {"period": 1e12, "frozen": True},
            "initial": {"quaternion": [1.0, 0.0, 0.0, 0.0], "omega": [float(w) for w in np.degrees(w0)]},
            "bodies": [{"name": "hub", "kind": "rigid", "mass": 100.0,
                        "inertia": [[it, 0, 0], [0, it, 0], [0, 0, ia]]}]}
    path = tmp_path / "spinner.yaml"
    path.write_text(yaml.safe_dump(data))
    fmu = fmu_for(path, tmp_path)
    stop = 200.0
    result = simulate(fmu, stop, [*QUATERNION, *OMEGA], 0.5, fmi_type="ModelExchange")
    t = result["time"]
    lam = (ia - it) / it * w0[2]
    assert result["omega.x"] == pytest.approx(w0[0] * np.cos(lam * t), abs=1e-10)
    assert result["omega.y"] == pytest.approx(w0[0] * np.sin(lam * t), abs=1e-10)
    assert result["omega.z"] == pytest.approx(w0[2], abs=1e-12)
    C = attitude_from_quaternion(result)  # F_c -> F_s, F_s inertial
    H = C[0] @ (np.diag([it, it, ia]) @ w0)
    h = H / np.linalg.norm(H)
    axis = C[:, :, 2]  # the symmetry axis in F_s
    assert axis @ h == pytest.approx(np.full(len(t), ia * w0[2] / np.linalg.norm(H)), abs=1e-10)
    e1 = axis[0] - (axis[0] @ h) * h
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(h, e1)
    azimuth = np.unwrap(np.arctan2(axis @ e2, axis @ e1))
    assert azimuth == pytest.approx(np.linalg.norm(H) / it * t, abs=1e-9)
    assert azimuth[-1] > 2 * np.pi  # more than one precession cycle


# ---------------------------------------------------------------- FMU state, linearization, control


def test_linearization_in_quaternion_mode_has_the_euler_frequencies(tmp_path):
    """At the equilibrium of a rigid satellite (circular orbit, principal axes along F_s) the libration
    frequencies of both modes agree (the quaternion's extra direction, its norm, is a zero eigenvalue)."""
    config = variant(DATA / "rigid_diagonal.yaml", tmp_path, "at_rest", initial={}, orbit={"eccentricity": 0.0})
    with PlantFunction(fmu_for(config, tmp_path)) as plant:
        assert np.abs(plant.derivatives(plant.x0)).max() < 1e-18  # principal axes along F_s: an equilibrium
        euler = libration_frequencies(linearize(plant, plant.x0))
    quaternion_fmu = fmu_for(quaternion_variant(config, tmp_path), tmp_path)
    with PlantFunction(quaternion_fmu) as plant:
        differences = libration_frequencies(linearize(plant, plant.x0))
    torques = ("torque_x", "torque_y", "torque_z")
    exact = orbiflex_linearize(quaternion_fmu, inputs=torques)  # from the FMU's directional derivatives
    assert exact.A.shape == (7, 7) and exact.B.shape == (7, 3)
    exact = libration_frequencies(np.asarray(exact.A))
    euler = euler[euler > 1e-9]
    for quaternion in (differences, exact):
        assert quaternion[quaternion > 1e-9] == pytest.approx(euler, rel=1e-6)


def angles_of(matrices):
    """Pitch, roll, yaw of attitude matrices C = Rx(pitch) Rz(roll) Ry(yaw)."""
    return np.column_stack([np.arctan2(matrices[:, 2, 1], matrices[:, 1, 1]), np.arcsin(-matrices[:, 0, 1]),
                            np.arctan2(matrices[:, 0, 2], matrices[:, 0, 0])])


def test_pd_control_works_in_both_modes(tmp_path):
    """The PD FMU and the Python PD on the quaternion INSAT II: the same response as on the Euler
    plant (pitch, roll, yaw within 1e-7 of the 1 deg start, as the Euler PD test), read from the plant's
    pitch, roll, yaw outputs."""
    config = CONFIGS / "insat2.yaml"
    period = float(load_config(config)["orbit"]["period"])
    gains = dict(kp=(0.5, 0.8, 0.8), kd=(40.0, 60.0, 60.0), torque_max=0.004)
    t_end = 0.02 * period
    euler = simulate_closed_loop(fmu_for(config, tmp_path), pd_controller(**gains), t_end=t_end, rtol=1e-11)
    path = quaternion_variant(config, tmp_path)
    plant = fmu_for(path, tmp_path)
    python = simulate_closed_loop(plant, pd_controller(**gains), t_end=t_end, rtol=1e-11)
    pd = build_controller_fmu(path, "pd", tmp_path / "q_pd.fmu")
    parameters = {f"kp.{a}": k for a, k in zip("xyz", gains["kp"])} | \
                 {f"kd.{a}": k for a, k in zip("xyz", gains["kd"])} | {"torque_max": gains["torque_max"]}
    fmu = simulate_closed_loop(plant, ControllerFmu(pd, parameters=parameters), t_end=t_end, rtol=1e-11)
    for run in (python, fmu):
        angles = angles_of(attitude_from_quaternion(run["states"]))
        for j, name in enumerate(ANGLES):
            reference = np.interp(run["time"], euler["time"], euler["states"][name])
            assert np.abs(angles[:, j] - reference).max() < 1e-7 * E0, name
    assert abs(euler["states"]["roll"][-1]) < abs(euler["states"]["roll"][0])  # it controls


def test_flt_refuses_a_quaternion_plant(tmp_path):
    path = quaternion_variant(CONFIGS / "insat2.yaml", tmp_path)
    for kind in ("flt", "qclc", "qolc"):
        with pytest.raises(BuildError, match="attitude: quaternion"):
            build_controller_fmu(path, kind, tmp_path / f"q_{kind}.fmu")


# ---------------------------------------------------------------- bad input


def test_bad_quaternion_input_is_refused_naming_the_field(tmp_path):
    base = parse_config_text((CONFIGS / "rigid_satellite.yaml").read_text(), "rigid")
    cases = [
        ({"attitude": "quaternion", "initial": {"quaternion": [1.0, 0.1, 0.0, 0.0]}}, r"initial\.quaternion.*unit"),
        ({"attitude": "quaternion", "initial": {"quaternion": [1.0, 0.0, 0.0]}}, r"initial\.quaternion"),
        ({"attitude": "quaternion", "initial": {"quaternion": [1.0, 0, 0, 0], "roll": 3.0}},
         r"initial\.quaternion replaces roll"),
        ({"attitude": "quaternion", "initial": {"omega": [1.0, 0, 0], "yaw_rate": 3.0}}, r"initial\.omega replaces"),
        ({"initial": {"quaternion": [1.0, 0, 0, 0]}}, r"initial\.quaternion needs attitude: quaternion"),
        ({"attitude": "quaternions"}, r"attitude"),
    ]
    for change, message in cases:
        data = {**base, **change}
        with pytest.raises(ConfigError, match=message):
            Spacecraft.from_data(data)
