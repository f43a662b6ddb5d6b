"""Thermal deformation and slewing (issue: thermal deformation, slewing and
deployment): invariants, the sun geometry and the parabolic thermal shape."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from fmpy import read_model_description, simulate_fmu
from scipy.integrate import cumulative_simpson
from scipy.spatial.transform import Rotation

from orbiflex.fmu import PlantFunction
from physics import CONFIGS, DATA, check_tool, fmu_for, normalized_json


def write_variant(tmp_path, name, base, change):
    data = yaml.safe_load((CONFIGS / f"{base}.yaml").read_text())
    change(data)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def body(data, name):
    return next(b for b in data["bodies"] if b["name"] == name)


def random_states(plant, count, seed=3):
    rng = np.random.default_rng(seed)
    n = plant.nx // 2
    nominal = np.array([float(plant.variables[s].nominal) for s in plant.state_names])
    return [np.concatenate([rng.uniform(-0.3, 0.3, 3), rng.uniform(-1, 1, n - 3) * 50 * nominal[3:n],
                            rng.uniform(-1, 1, n) * nominal[n:]]) for _ in range(count)]


def test_zero_slew_and_switched_off_thermal_leave_the_core_unchanged(tmp_path):
    base = fmu_for(CONFIGS / "chan_mss.yaml")

    def zero_slew(d):
        body(d, "lower_link")["slew"] = {"axis": "y", "profile": "sine_ramp", "angle": 0.0, "duration": 600.0}

    def thermal_off(d):
        d["thermal"] = False
        for b in d["bodies"]:
            if b["kind"] == "beam":
                b["thermal"] = {"ratio": 0.3}

    variants = [fmu_for(write_variant(tmp_path, n, "chan_mss", f), tmp_path) for n, f in
                (("zero_slew", zero_slew), ("thermal_off", thermal_off))]
    with PlantFunction(base) as reference:
        states = random_states(reference, 5)
        expected = [reference.derivatives(x, t=300.0 * i) for i, x in enumerate(states)]
    for fmu in variants:
        with PlantFunction(fmu) as plant:
            for i, x in enumerate(states):
                assert plant.derivatives(x, t=300.0 * i) == pytest.approx(expected[i], rel=1e-13, abs=1e-300)


def test_thermal_and_slewing_equations_match_the_differentiated_lagrangian(tmp_path):
    def thermal_slew(d):
        d["thermal"] = True
        d["orbit"].update(eccentricity=0.1, ascending_node=20.0, inclination=35.0, perigee_argument=50.0)
        body(d, "upper_link")["thermal"] = {"ratio": 0.4}
        lower = body(d, "lower_link")
        lower["thermal"] = {"reference_length": 250.0}
        lower["slew"] = {"axis": "z", "profile": "table", "table": [[0, 0], [900, 40], [2000, -25], [3000, 60]]}

    config = write_variant(tmp_path, "thermal_slew", "chan_mss", thermal_slew)
    for row in check_tool("lagrangian", str(normalized_json(config, tmp_path)), "4"):
        assert row["ok"] and row["mass_error"] < 1e-9 and row["force_error"] < 1e-9, row
    (row,) = check_tool("allocations", str(normalized_json(config, tmp_path)))
    assert row["allocations_per_evaluation"] == 0


def test_a_slew_in_progress_matches_the_differentiated_lagrangian_evaluation_after_evaluation(tmp_path):
    """Every sample (t in [3000, 6000] s) inside the slew, with its rate and acceleration nonzero, and the
    samples evaluated one after another on one workspace: nothing of one evaluation leaks into the next."""
    def slewing(d):
        body(d, "lower_link")["slew"] = {"axis": "z", "profile": "sine_ramp", "angle": 60.0, "duration": 3000.0,
                                         "start": 3000.0}

    config = write_variant(tmp_path, "slewing_now", "chan_mss", slewing)
    for row in check_tool("lagrangian", str(normalized_json(config, tmp_path)), "4"):
        assert row["ok"] and row["mass_error"] < 1e-9 and row["force_error"] < 1e-9, row


def test_jacobi_integral_changes_by_the_work_of_the_slew(tmp_path):
    def slewing(d):
        body(d, "lower_link")["slew"] = {"axis": "y", "profile": "sine_ramp", "angle": 120.0, "duration": 600.0,
                                         "start": 100.0}

    fmu = fmu_for(write_variant(tmp_path, "slewing", "chan_mss", slewing), tmp_path)
    result = simulate_fmu(str(fmu), fmi_type="ModelExchange", stop_time=1200.0, relative_tolerance=1e-12, output_interval=0.5,
                          output=["energy.jacobi", "lower_link.slew_power", "lower_link.slew_angle"])
    work = cumulative_simpson(result["lower_link.slew_power"], x=result["time"], initial=0.0)
    change = result["energy.jacobi"] - result["energy.jacobi"][0]
    assert np.degrees(result["lower_link.slew_angle"][-1]) == pytest.approx(120.0)
    assert np.max(np.abs(work)) > 0
    assert np.max(np.abs(change - work)) < 1e-6 * np.max(np.abs(work))


def sun_in_orbit_frame(rho, inc, omega, theta):
    """Independent construction: perifocal axes by rotations Rz(rho) Rx(i) Rz(omega) in the ecliptic frame whose X points to the sun."""
    R = Rotation.from_euler("ZXZ", [rho, inc, omega]).as_matrix()
    P, Q, W = R[:, 0], R[:, 1], R[:, 2]
    u = np.array([1.0, 0.0, 0.0])
    y = np.cos(theta) * P + np.sin(theta) * Q
    z = -np.sin(theta) * P + np.cos(theta) * Q
    return np.array([u @ W, u @ y, u @ z])


def test_sun_direction_and_incidence_cosines(tmp_path):
    elements = dict(ascending_node=25.0, inclination=23.45, perigee_argument=40.0, eccentricity=0.0)

    def pointing_at_sun(d):
        d["orbit"].update(elements)
        d["initial"] = {"pitch": 0.0, "roll": 0.0, "yaw": 0.0}
        for b in d["bodies"]:
            b.pop("initial", None)

    fmu = fmu_for(write_variant(tmp_path, "sun", "chan_mss", pointing_at_sun), tmp_path)
    result = simulate_fmu(str(fmu), fmi_type="ModelExchange", relative_tolerance=1e-10, output_interval=60.0,
                          output=["true_anomaly", "pitch", "station.sun.x", "station.sun.y", "station.sun.z"])
    rho, inc, omega = (np.radians(elements[k]) for k in ("ascending_node", "inclination", "perigee_argument"))
    for row in result[:: len(result) // 20]:
        expected = sun_in_orbit_frame(rho, inc, omega, row["true_anomaly"])
        attitude = Rotation.from_euler("xzy", [row["pitch"], 0, 0]).as_matrix()  # F_c -> F_s (roll, yaw stay 0)
        got = np.array([row["station.sun.x"], row["station.sun.y"], row["station.sun.z"]])
        assert np.linalg.norm(got) == pytest.approx(1.0, abs=1e-12)
        assert got == pytest.approx(attitude.T @ expected, abs=1e-9)


def test_a_body_aligned_with_the_sun_sees_incidence_cosines_1_0_0(tmp_path):
    def aligned(d):  # i = rho = omega = 0: at theta = 0 the sun is along the local vertical Y_s
        d["orbit"].update(ascending_node=0.0, inclination=0.0, perigee_argument=0.0)
        body(d, "upper_link")["orientation"] = [0.0, 0.0, 90.0]  # own X along Y_c
        body(d, "upper_link").pop("initial", None)

    fmu = fmu_for(write_variant(tmp_path, "aligned", "chan_mss", aligned), tmp_path)
    with PlantFunction(fmu) as plant:
        plant.derivatives(np.zeros(plant.nx))
        assert plant.get(["upper_link.sun.x", "upper_link.sun.y", "upper_link.sun.z"]) == pytest.approx([1, 0, 0], abs=1e-15)
        # a quarter orbit later the sun has swept to -Z_s (the orbital frame turns about +X_s)
        plant.derivatives(np.zeros(plant.nx), t=1500.0)
        assert plant.get(["station.sun.x", "station.sun.y", "station.sun.z"]) == pytest.approx([0, 0, -1], abs=1e-12)


@pytest.mark.parametrize("ratio", [0.1, 0.3, 0.6])
def test_parabolic_thermal_shape_against_eq_2_15(ratio, tmp_path):
    """Eq. 2.17 against the exact centreline of Eq. 2.15, -l* ln cos(eta/l*) cos(phi).

    The thesis calls the difference about 3 % for eta/l* < 0.6. Measured
    against the distance eta along the appendage it is at most 2.0 % there;
    against the exact deflection itself it grows to 6.2 % at eta/l* = 0.6
    (3 % at 0.42)."""
    def thermal(d):
        d["thermal"] = True
        d["orbit"].update(ascending_node=0.0, inclination=0.0, perigee_argument=0.0)
        upper = body(d, "upper_link")
        upper["thermal"] = {"ratio": ratio}
        upper["orientation"] = [0.0, 0.0, 90.0]  # own X along Y_c, own Y along -X_c, own Z along Z_c
        upper.pop("initial", None)
        upper["slew"] = None
        d["bodies"] = [b for b in d["bodies"] if b["name"] in ("station", "upper_link")]
        d["bodies"][1].pop("slew")

    fmu = fmu_for(write_variant(tmp_path, f"thermal_{ratio}", "chan_mss", thermal), tmp_path)
    length = 100.0
    lstar = length / ratio
    with PlantFunction(fmu) as plant:
        # turn the body by 30 deg of pitch so the sun (along Y_s at theta = 0) has components on its Y and Z
        x = np.zeros(plant.nx)
        x[0] = np.radians(30.0)
        plant.derivatives(x)
        tip_y, tip_z, sun_y, sun_z = plant.get(["upper_link.tip_y", "upper_link.tip_z", "upper_link.sun.y", "upper_link.sun.z"])
    assert abs(sun_z) > 0.1
    for tip, cosine in ((tip_y, sun_y), (tip_z, sun_z)):
        parabola = 0.5 * length**2 / lstar * cosine
        assert tip == pytest.approx(parabola, rel=1e-12)
        exact = -lstar * np.log(np.cos(length / lstar)) * cosine
        assert abs(tip - exact) / length <= 0.03 * abs(cosine)


def test_table_slews_are_twice_continuously_differentiable_and_start_and_end_at_rest():
    table = [(0.0, 0.0), (60.0, 0.2), (120.0, 0.6), (200.0, 0.5)]
    eps = 1e-7
    knots = [t for t, _ in table]
    times = [t + s for t in knots for s in (-eps, eps)] + list(np.linspace(1.0, 199.0, 37))
    args = [str(v) for row in table for v in row] + ["at"] + [repr(t) for t in times]
    rows = {r["t"]: r for r in check_tool("slew", *args)}
    for t in knots:  # no jump in angle, rate or acceleration across a knot or at the ends
        before, after = rows[t - eps], rows[t + eps]
        for key, scale in (("angle", 1.0), ("rate", 1e-2), ("acceleration", 1e-4)):
            assert abs(after[key] - before[key]) < 1e-5 * scale, (t, key, before[key], after[key])
    for t in (knots[0], knots[-1]):
        assert abs(rows[t + eps]["rate"]) < 1e-9 and abs(rows[t + eps]["acceleration"]) < 1e-6
    for t, angle in table:
        assert rows[t + eps]["angle"] == pytest.approx(angle, abs=1e-7)
    inner = sorted(t for t in rows if 1.0 <= t <= 199.0 and t not in [k + s for k in knots for s in (-eps, eps)])
    for t in inner:  # the rate and acceleration are the derivatives of the angle
        h = 1e-3
        ahead, back = check_tool("slew", *[str(v) for row in table for v in row], "at", repr(t + h), repr(t - h))
        assert (ahead["angle"] - back["angle"]) / (2 * h) == pytest.approx(rows[t]["rate"], rel=1e-6, abs=1e-9)
        assert (ahead["rate"] - back["rate"]) / (2 * h) == pytest.approx(rows[t]["acceleration"], rel=1e-6, abs=1e-9)
