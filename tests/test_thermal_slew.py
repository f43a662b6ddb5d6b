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


def radiation_eq_2_3(rho, inc, omega, theta):
    """u_hat, the direction the solar radiation travels, in F_s: Eqs. 2.3-2.4 as printed (a_1's sin phi as sin rho)."""
    a1 = np.cos(rho) * np.cos(omega) + np.sin(rho) * np.cos(inc) * np.sin(omega)
    a2 = np.cos(rho) * np.sin(omega) - np.sin(rho) * np.cos(inc) * np.cos(omega)
    a3 = np.sin(rho) * np.sin(inc)
    return np.array([a3, -a1 * np.cos(theta) + a2 * np.sin(theta), a1 * np.sin(theta) + a2 * np.cos(theta)])


def attitude_matrix(pitch, roll, yaw):
    """F_c -> F_s: pitch about X_s, roll about Z_1, yaw about Y_2 (Fig. 2-4), as intrinsic rotations."""
    return Rotation.from_euler("XZY", [pitch, roll, yaw]).as_matrix()


def test_sun_outputs_are_minus_u_hat_of_eqs_2_3_2_4_at_random_angles(tmp_path):
    """sun.* is the unit vector toward the sun, -u_hat, with u_hat from the printed Eqs. 2.3-2.4, for any rho, i,
    omega, true anomaly and attitude, to round-off (central body: F_c; upper_link: its own frame, Eq. 2.8b)."""
    fmu = fmu_for(CONFIGS / "chan_mss.yaml")
    rng = np.random.default_rng(2024)
    upper_in_station = Rotation.from_euler("y", -90.0, degrees=True).as_matrix()  # orientation [0, -90, 0]
    for _ in range(8):
        rho, inc, omega = rng.uniform(-np.pi, np.pi), rng.uniform(0.0, np.pi), rng.uniform(-np.pi, np.pi)
        parameters = {"orbit.ascending_node": rho, "orbit.inclination": inc, "orbit.perigee_argument": omega,
                      "orbit.eccentricity": rng.uniform(0.0, 0.5)}
        with PlantFunction(fmu, parameters=parameters) as plant:
            x = np.zeros(plant.nx)
            x[:3] = rng.uniform(-1.2, 1.2, 3)
            plant.derivatives(x, t=rng.uniform(0.0, 6000.0))
            theta, = plant.get(["true_anomaly"])
            station = np.array(plant.get([f"station.sun.{a}" for a in "xyz"]))
            upper = np.array(plant.get([f"upper_link.sun.{a}" for a in "xyz"]))
        toward_sun = attitude_matrix(*x[:3]).T @ -radiation_eq_2_3(rho, inc, omega, theta)
        assert station == pytest.approx(toward_sun, abs=1e-14)
        assert upper == pytest.approx(upper_in_station.T @ toward_sun, abs=1e-14)


def test_rho_is_the_sun_s_angle_from_the_ascending_node():
    """The geometry in words (README): the sun lies in the ecliptic at rho from the ascending node N, toward
    Z_e x N. At the node (omega + theta = 0) the local vertical points along N, so it makes the angle rho with
    the sun whatever the inclination; a quarter orbit on it points along M = W x N, where the sun's component is
    sin rho cos i."""
    rng = np.random.default_rng(5)
    for rho, inc, omega in rng.uniform(-np.pi, np.pi, (5, 3)):
        at_node = -radiation_eq_2_3(rho, inc, omega, -omega)
        assert at_node[1] == pytest.approx(np.cos(rho), abs=1e-15)
        assert -radiation_eq_2_3(rho, inc, omega, np.pi / 2 - omega)[1] == pytest.approx(np.sin(rho) * np.cos(inc),
                                                                                        abs=1e-15)
        assert at_node[0] == pytest.approx(-np.sin(rho) * np.sin(inc), abs=1e-15)  # orbit normal X_s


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
    """Eq. 2.17 against the exact centreline of Eq. 2.15, -l* ln cos(eta/l*) cos(phi), with phi measured from
    u_hat = -sun (the direction of the radiation).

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
    for tip, cosine in ((tip_y, -sun_y), (tip_z, -sun_z)):
        parabola = 0.5 * length**2 / lstar * cosine
        assert tip == pytest.approx(parabola, rel=1e-12)
        exact = -lstar * np.log(np.cos(length / lstar)) * cosine
        assert abs(tip - exact) / length <= 0.03 * abs(cosine)


def facing_the_sun(d, *, strain):
    """chan_mss with its upper link's own +Y (own X along X_c) and a plate's own +Z on +Y_c, the sun's
    direction at theta = 0 for rho = i = omega = 0 (README: the sun on the ascending node)."""
    d["thermal"] = True
    d["thermal_strain"] = strain
    d["orbit"].update(ascending_node=0.0, inclination=0.0, perigee_argument=0.0)
    upper = body(d, "upper_link")
    upper.update(orientation=[0.0, 0.0, 0.0], thermal={"ratio": 0.2}, modes=2)
    upper.pop("initial", None)
    plate = {"name": "panel", "kind": "plate", "parent": "station", "attach": [0.0, 0.0, 5.0],
             "orientation": [-90.0, 0.0, 0.0],  # own X = X_c, own Y = -Z_c, own Z = +Y_c
             "mass": 50.0, "length": 20.0, "width": 4.0, "frequency": 0.05, "modes": [2, 1],
             "thermal": {"ratio": 0.1}}
    d["bodies"] = [body(d, "station"), upper, plate]


@pytest.mark.parametrize("strain", ["thesis", "stress_free"])
def test_a_member_facing_the_sun_bows_away_from_it(strain, tmp_path):
    """Eqs. 2.17-2.18, phi from u_hat (the radiation's direction): a beam whose own +Y faces the sun deflects
    toward -Y by (l^2 / 2 l*) |cos phi^y|, a plate whose own +Z faces it toward -Z; tip_y/z and tip are the
    total deflection, tip_elastic_y/z and tip_elastic Eq. 4.1's (4.2a's) modal sum alone (unit tip scaling)."""
    config = write_variant(tmp_path, f"facing_{strain}", "chan_mss", lambda d: facing_the_sun(d, strain=strain))
    rng = np.random.default_rng(11)
    with PlantFunction(fmu_for(config, tmp_path)) as plant:
        modal = {name: rng.uniform(-0.05, 0.05) for name in plant.state_names if "." in name
                 and not name.endswith("_rate")}
        for pitch, modal_scale in ((0.0, 0.0), (np.radians(35.0), 0.0), (np.radians(-20.0), 1.0)):
            x = np.zeros(plant.nx)
            x[0] = pitch
            for name, value in modal.items():
                x[plant.state_names.index(name)] = modal_scale * value
            plant.derivatives(x)
            sun_y, sun_z, panel_sun_z = plant.get(["upper_link.sun.y", "upper_link.sun.z", "panel.sun.z"])
            assert sun_y == pytest.approx(np.cos(pitch), abs=1e-15) and panel_sun_z == pytest.approx(np.cos(pitch))
            tip = dict(zip(["y", "z", "ey", "ez", "p", "ep"], plant.get(
                ["upper_link.tip_y", "upper_link.tip_z", "upper_link.tip_elastic_y", "upper_link.tip_elastic_z",
                 "panel.tip", "panel.tip_elastic"])))
            beam_thermal, plate_thermal = 100.0**2 / (2 * 500.0), 20.0**2 / (2 * 200.0)
            elastic = {key: modal_scale * sum(v for n, v in modal.items() if n.startswith(prefix))
                       for key, prefix in (("ey", "upper_link.P"), ("ez", "upper_link.Q"))}
            # the plate's tip on y = 0, phi_s(l) = psi_1 = 1 (Eq. 4.2a)
            elastic["ep"] = modal_scale * (modal["panel.H1_1"] + modal["panel.H2_1"])
            for key in ("ey", "ez", "ep"):
                assert tip[key] == pytest.approx(elastic[key], rel=1e-12, abs=1e-15), key
            assert tip["y"] - tip["ey"] == pytest.approx(-beam_thermal * abs(sun_y), rel=1e-12)
            assert tip["z"] - tip["ez"] == pytest.approx(-beam_thermal * sun_z, rel=1e-12, abs=1e-15)
            assert tip["p"] - tip["ep"] == pytest.approx(-plate_thermal * abs(panel_sun_z), rel=1e-12)
            if modal_scale == 0.0:
                assert tip["y"] < 0 and tip["p"] < 0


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


@pytest.mark.parametrize("strain", ["thesis", "stress_free"])
def test_thermal_plate_and_beam_match_the_lagrangian_with_general_orbit_angles(strain, tmp_path):
    """INSAT II's thermally deformed array (a plate) and boom (a beam) in an eccentric orbit with rho, i, omega
    all nonzero: the fast assembly against the Lagrangian differentiated by dual numbers, whose thermal shape
    bows along u_hat of the printed Eqs. 2.3-2.4 (tests/cpp/check_main.cpp), not along sun.hpp's construction."""
    def general(d):
        d["thermal_strain"] = strain
        d["orbit"].update(eccentricity=0.15, ascending_node=-65.0, inclination=110.0, perigee_argument=140.0)
        d["initial"] = {"pitch": 20.0, "roll": -15.0, "yaw": 30.0}

    config = write_variant(tmp_path, f"insat2_general_{strain}", "insat2_thermal", general)
    for row in check_tool("lagrangian", str(normalized_json(config, tmp_path)), "4"):
        assert row["ok"] and row["mass_error"] < 1e-9 and row["force_error"] < 1e-9, row
