"""The chapter-5 control studies (orbiflex.studies.insat2_flt, orbiflex.studies.mss_control): the FLT's desired trajectory and switch-on
time, the rigid-appendage variant, the MSS half-way controller against §5.5 and Table 5-3, and each
study end to end on a reduced horizon.

What tests/test_closed_loop.py checks already (the rigid INSAT II closed form, Table 5-2's rigid
pitch torques, the flexible QCLC libration and Fig. 5-7's tips) is not repeated here."""
from __future__ import annotations

import math
from contextlib import closing

import numpy as np
import pytest
import yaml

from orbiflex.studies import mss_control
from orbiflex.fmu import build_fmu
from orbiflex.control.closed_loop import simulate_closed_loop
from orbiflex.control.designs import flt_controller, gains_from_orbit_units, qolc_controller
from orbiflex.fmu import PlantFunction
from orbiflex.studies import STUDIES, run_study
from orbiflex.studies.common import MSS_CONFIG, load_spacecraft, write_variant
from orbiflex.studies.insat2_flt import INSAT2_CONFIG, rigid_appendages
from orbiflex.studies.mss_control import MSS_CONTROL_CASES, MSS_GAINS, TABLE_5_3
from orbiflex.studies.mss_slew import slew_variant
from physics import CONFIGS, fmu_for

ANGLES = ("pitch", "roll", "yaw")
RATES = tuple(f"{angle}_rate" for angle in ANGLES)
TORQUES = ("Q_pitch", "Q_roll", "Q_yaw")
E0 = math.radians(1.0)
INERTIA = tuple(f"system_inertia.{pair}" for pair in ("xx", "yy", "zz", "xy", "xz", "yz"))


@pytest.fixture(scope="module")
def main_body(tmp_path_factory):
    """INSAT II's main body alone (rigid, unstable, Table 5-1): the FMU and its orbital rate."""
    config = yaml.safe_load((CONFIGS / "insat2.yaml").read_text())
    config["bodies"] = config["bodies"][:1]
    config["name"] = "insat2_main_body"
    directory = tmp_path_factory.mktemp("insat2_main_body")
    path = directory / "insat2_main_body.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return fmu_for(path, directory), 2 * math.pi / config["orbit"]["period"]


def _critically_damped(t, *, w, e0, e0_rate):
    """Eq. 5.4 with K_p = w^2, K_v = 2 w: e(t) = (e0 + (e0_rate + w e0) t) exp(-w t)."""
    return (e0 + (e0_rate + w * e0) * t) * np.exp(-w * t)


# --------------------------------------------------------------------------
# flt_controller: desired trajectory (Eq. 5.2b) and switch-on time (§5.5)


def test_flt_tracks_a_desired_trajectory_with_the_critically_damped_error(main_body):
    """q_d(t) = A sin(Omega t), different in each axis: the error e = q_d - q obeys Eq. 5.4 from
    e(0) = A*0 - 1 deg, e_dot(0) = A Omega, so q = q_d - e. Dropping q_d_ddot or q_d_dot from v
    (Eq. 5.2b) would leave a forced error of order A Omega^2 / w^2 or A Omega / w, > 1e-3 A here."""
    fmu, n = main_body
    kp, kv = gains_from_orbit_units(36e4, 1.2e3, n)
    w = math.sqrt(kp)
    amplitude = np.radians([0.5, -0.3, 0.2])
    omega = 0.5 * w

    def desired(t):
        s, c = math.sin(omega * t), math.cos(omega * t)
        return amplitude * s, amplitude * omega * c, -amplitude * omega**2 * s

    run = simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv, q_desired=desired), t_end=600.0, rtol=1e-10)
    t = run["time"]
    for k, angle in enumerate(ANGLES):
        error = _critically_damped(t, w=w, e0=-E0, e0_rate=amplitude[k] * omega)
        expected = amplitude[k] * np.sin(omega * t) - error
        assert np.max(np.abs(run["states"][angle] - expected)) <= 1e-6 * E0, angle
    # after 13 time constants the attitude is on the trajectory, over a full period (2 pi / Omega = 287 s)
    late = t > 300.0
    for k, angle in enumerate(ANGLES):
        assert np.ptp(run["states"][angle][late]) > 1.9 * abs(amplitude[k])
        assert np.max(np.abs(run["states"][angle][late] - amplitude[k] * np.sin(omega * t[late]))) < 1e-4 * E0


def test_constant_desired_attitude_is_a_step_reference(main_body):
    """q_d = (0.2, -0.1, 0.3) deg: e = q_d - q from e0 = q_d - 1 deg, critically damped (Eq. 5.4)."""
    fmu, n = main_body
    kp, kv = gains_from_orbit_units(64e4, 1.6e3, n)
    q_d = np.radians([0.2, -0.1, 0.3])
    run = simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv, q_desired=q_d), t_end=120.0, rtol=1e-10)
    for k, angle in enumerate(ANGLES):
        expected = q_d[k] - _critically_damped(run["time"], w=math.sqrt(kp), e0=q_d[k] - E0, e0_rate=0.0)
        assert np.max(np.abs(run["states"][angle] - expected)) <= 1e-6 * E0, angle


def test_switch_on_time_leaves_the_plant_free_then_closes_the_loop(main_body):
    """Before t_on the torques are exactly zero and the motion is the uncontrolled one; from the first
    output time after t_on the error follows Eq. 5.4 from the state there (the MSS 'half-way' strategy)."""
    fmu, n = main_body
    kp, kv = gains_from_orbit_units(36e4, 1.2e3, n)
    w = math.sqrt(kp)
    t_on = 2000.0   # 0.023 orbit: the unstable main body has drifted from its 1 deg
    run = simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv, switch_on_time=t_on), t_end=t_on + 150.0,
                               rtol=1e-10)
    t = run["time"]
    before = t < t_on
    for q in TORQUES:
        assert np.all(run["inputs"][q][before] == 0.0)
        assert np.max(np.abs(run["inputs"][q][~before])) > 0.0
    # the same integration without a controller, up to the last output time before the switch-on
    free = simulate_closed_loop(fmu, lambda t, x, plant: {}, t_end=t[before][-1], rtol=1e-10)
    for angle in ANGLES:
        assert run["states"][angle][before][-1] == pytest.approx(free["states"][angle][-1], rel=1e-9)
        assert abs(free["states"][angle][-1] - E0) > 1e-3 * E0
    start = np.flatnonzero(~before)[0]
    for angle, rate in zip(ANGLES, RATES):
        e0, e0_rate = -run["states"][angle][start], -run["states"][rate][start]
        expected = -_critically_damped(t[start:] - t[start], w=w, e0=e0, e0_rate=e0_rate)
        assert np.max(np.abs(run["states"][angle][start:] - expected)) <= 1e-6 * abs(e0), angle


def test_flt_rejects_bad_desired_trajectories_and_switch_on_times(main_body):
    fmu, _ = main_body
    for bad in (math.nan, -1.0, math.inf):
        with pytest.raises(ValueError, match="switch_on_time"):
            flt_controller(kp=1.0, kv=2.0, switch_on_time=bad)
    with pytest.raises(ValueError, match="q_desired"):
        flt_controller(kp=1.0, kv=2.0, q_desired=(0.0, math.nan, 0.0))
    with pytest.raises(ValueError, match="q_desired"):
        flt_controller(kp=1.0, kv=2.0, q_desired=(0.0, 0.0))
    with pytest.raises(ValueError, match="kv"):
        flt_controller(kp=1.0, kv=-2.0)
    with pytest.raises(ValueError, match=r"q_desired\(0\) must return three finite"):
        simulate_closed_loop(fmu, flt_controller(kp=1e-6, kv=2e-3, q_desired=lambda t: (0.0, 0.0, 0.0)),
                             t_end=1.0)
    with pytest.raises(ValueError, match=r"q_desired\(0\) must return three finite"):
        simulate_closed_loop(fmu, flt_controller(kp=1e-6, kv=2e-3, q_desired=lambda t: np.full((3, 3), math.inf)),
                             t_end=1.0)


# --------------------------------------------------------------------------
# The quasi-open loop scheme (§5.3.1)


def _flexible_insat2():
    fmu = fmu_for(INSAT2_CONFIG)
    with PlantFunction(fmu) as plant:
        period = plant.get(["orbit.period"])[0]
    return fmu, 2 * math.pi / period


def test_qolc_along_the_qclc_response_is_the_qclc():
    """Desired trajectory = the QCLC's own closed-loop libration, e0 (1 + w t) exp(-w t): the QOLC model
    (q_r = q_d, flexible coordinates from Eq. 5.9b) then is the QCLC plant, and the QOLC plant, starting
    on the trajectory, must follow it with the model's flexible state and the QCLC's torques."""
    fmu, n = _flexible_insat2()
    kp, kv = gains_from_orbit_units(100e4, 2.0e3, n)
    w = math.sqrt(kp)

    def qclc_response(t):
        decay = math.exp(-w * t)
        return (np.full(3, E0 * (1 + w * t) * decay), np.full(3, -E0 * w**2 * t * decay),
                np.full(3, -E0 * w**2 * (1 - w * t) * decay))

    t_end = 60.0   # 4.4 time constants, ~17 array periods
    with closing(qolc_controller(fmu, kp=kp, kv=kv, t_end=t_end, q_desired=qclc_response)) as controller:
        quasi_open = simulate_closed_loop(fmu, controller, t_end=t_end, rtol=1e-10)
        model = np.array([controller.model_state(t) for t in quasi_open["time"]])
    names = list(quasi_open["states"])
    plant = np.column_stack([quasi_open["states"][name] for name in names])
    tip_scale = np.max(np.abs(model[:, names.index("solar_boom.P1")]))
    assert tip_scale > 1e-5                                     # the model's boom does vibrate (~0.7 mm)
    assert np.max(np.abs(plant - model)[:, 3:6]) <= 1e-6 * tip_scale
    for angle in ANGLES:
        expected = np.array([qclc_response(t)[0][0] for t in quasi_open["time"]])
        assert np.max(np.abs(quasi_open["states"][angle] - expected)) <= 1e-6 * E0
    # pointwise, the QOLC torques are the QCLC law's (M~, F~ of the plant's own state) at the plant's state
    quasi_closed = flt_controller(kp=kp, kv=kv)
    applied = np.column_stack([quasi_open["inputs"][q] for q in TORQUES])
    with PlantFunction(fmu) as instance:
        law = np.array([[quasi_closed(t, x, instance)[q] for q in TORQUES]
                        for t, x in zip(quasi_open["time"][::5], plant[::5])])
    assert np.max(np.abs(applied[::5] - law)) <= 1e-6 * np.max(np.abs(law))


def test_qolc_regulator_departs_from_the_closed_form_but_stays_bounded():
    """q_d = 0 from 1 deg: the model stays undeformed, so the appendages' elastic reaction on the plant is
    not cancelled and the libration is not Eq. 5.4's: > 1 % of e0 off in yaw, the axis the array and boom
    bend in, a slow departure which over the last eighth of the 7.5 time constants (0.002 orbit at
    K_p = 36 x 10^4) is more than twice the closed form's decayed error (~1 % of e0) but < 10 % of e0;
    pitch, which they hardly couple to, stays within 1 % of e0 of the closed form."""
    fmu, n = _flexible_insat2()
    kp, kv = gains_from_orbit_units(36e4, 1.2e3, n)
    t_end = 0.002 * 2 * math.pi / n
    with closing(qolc_controller(fmu, kp=kp, kv=kv, t_end=t_end)) as controller:
        run = simulate_closed_loop(fmu, controller, t_end=t_end, rtol=1e-9)
        assert np.max(np.abs(controller.model_state(t_end)[3:])) < 1e-12   # nothing excites the model
        with PlantFunction(fmu) as plant, pytest.raises(ValueError, match="integrated over"):
            controller(t_end + 1.0, plant.x0, plant)
    closed_form = _critically_damped(run["time"], w=math.sqrt(kp), e0=E0, e0_rate=0.0)
    assert np.max(np.abs(run["states"]["yaw"] - closed_form)) > 1e-2 * E0
    assert np.max(np.abs(run["states"]["pitch"] - closed_form)) < 1e-2 * E0
    late = run["time"] > 0.875 * t_end
    residual = np.max(np.abs(run["states"]["yaw"] - closed_form)[late])
    assert 2 * np.max(closed_form[late]) < residual < 0.1 * E0
    with pytest.raises(ValueError, match="t_end"):
        qolc_controller(fmu, kp=kp, kv=kv, t_end=-1.0)


# --------------------------------------------------------------------------
# The rigid INSAT II of Table 5-2


def test_rigid_appendages_keep_the_undeformed_mass_distribution(tmp_path):
    """Rigid array and boom: the same composite inertia about the system c.m. as the flexible
    spacecraft undeformed (both from the FMUs, ~1e-9), and no modal states left."""
    base = load_spacecraft(INSAT2_CONFIG)
    rigid = write_variant(rigid_appendages(base), case="rigid", path=tmp_path / "rigid.yaml")
    with PlantFunction(build_fmu(rigid, tmp_path / "rigid.fmu")) as plant:
        assert plant.state_names == [*ANGLES, *RATES]
        plant.derivatives(np.zeros(plant.nx))
        rigid_inertia = plant.get(INERTIA)
    with PlantFunction(fmu_for(INSAT2_CONFIG)) as plant:
        plant.derivatives(np.zeros(plant.nx))
        flexible_inertia = plant.get(INERTIA)
    assert rigid_inertia == pytest.approx(flexible_inertia, rel=1e-9, abs=1e-9 * flexible_inertia[0])
    # the composite differs from the main body alone (Table 5-1's 718, 1960, 1810) by the appendages
    assert rigid_inertia[1] > 1960.0 + 1000.0 and rigid_inertia[2] > 1810.0 + 1000.0


# --------------------------------------------------------------------------
# MSS, §5.5 and Table 5-3


def test_mss_half_way_control_reproduces_the_attitude_and_yaw_torque_of_fig_5_16(tmp_path):
    """5-minute OP slew, controller on at 2.5 min: at 0.25 orbit §5.5 quotes pitch, roll, yaw of
    0.103, -0.058, -1.05 deg (uncontrolled yaw 8.2 deg); Table 5-3's peak |Q_lambda| is 25.5 N m.
    The attitude is the slew's excitation decaying under the (slow, K_p = 1) controller."""
    case = MSS_CONTROL_CASES[0]
    assert case.slug == "op_5min_halfway" and case.switch_on == "half-way"
    data = slew_variant(load_spacecraft(MSS_CONFIG), case=case.slew)
    slew = data.body("lower_link").slew
    assert (slew.axis, slew.duration) == ("y", 300.0)
    fmu = build_fmu(write_variant(data, case="c", path=tmp_path / "c.yaml"), tmp_path / "c.fmu")
    n = 2 * math.pi / data.orbit.period
    kp, kv = gains_from_orbit_units(*MSS_GAINS, n)
    t_end = 0.25 * data.orbit.period
    run = simulate_closed_loop(fmu, flt_controller(kp=kp, kv=kv, switch_on_time=150.0), t_end=t_end, rtol=1e-9,
                               max_step=1.0)
    free = simulate_closed_loop(fmu, lambda t, x, plant: {}, t_end=t_end, rtol=1e-9, max_step=1.0)
    final = [math.degrees(run["states"][angle][-1]) for angle in ANGLES]
    print(f"\nMSS OP 5 min, half-way: attitude at 0.25 orbit {np.round(final, 4)} deg (thesis 0.103, -0.058, -1.05); "
          f"uncontrolled yaw {math.degrees(free['states']['yaw'][-1]):.2f} deg (thesis 8.2)")
    assert final == pytest.approx([0.103, -0.058, -1.05], rel=0.1)
    assert math.degrees(free["states"]["yaw"][-1]) == pytest.approx(8.2, rel=0.1)
    assert np.max(np.abs(run["inputs"]["Q_yaw"])) == pytest.approx(abs(TABLE_5_3[case.slug][0][2]), rel=0.1)


# --------------------------------------------------------------------------
# The studies end to end, reduced horizons


def _rows(report):
    return {(row.case, row.quantity): row for row in report.comparisons}


def test_insat2_flt_study_end_to_end_on_a_thousandth_of_an_orbit(tmp_path):
    """orbits = 0.001: every controlled case (rigid, unit rates, flexible, 10 % rigidity, thermal, three
    gains) follows the closed form (Eq. 5.9a), the rigid pitch torques are Table 5-2's within 15 %
    (the composite's pitch inertia, ~768 vs ~660 kg m^2), the unit-rate errors are §5.2's."""
    report = run_study("insat2-flt", out_root=tmp_path, orbits=0.001)
    rows = _rows(report)
    deviations = [row for row in report.comparisons if row.quantity.startswith("max |q - closed form|")]
    assert len(deviations) == 15
    assert max(row.orbiflex for row in deviations) <= 1e-6
    for kp_bar, thesis_peak, thesis_end in zip((36e4, 64e4, 100e4), (0.04, 0.03, 0.02), (0.009, 0.002, 0.001)):
        label = f"rigid array & boom, unit rates, K_p = {kp_bar:.3g}"
        # e' t exp(-w t) peaks at 1/(sqrt(K_p) e) rad (e' = 1 rad/rad); the run's samples, at least ~20 per time
        # constant 1/w, see a peak lower by (w dt)^2 / 2 < 1e-3 relative; the thesis quotes one digit
        peak = math.degrees(1 / (math.sqrt(kp_bar) * math.e))
        assert peak * (1 - 1e-3) <= rows[(label, "peak error [deg]")].orbiflex <= peak * (1 + 1e-9)
        assert rows[(label, "peak error [deg]")].orbiflex == pytest.approx(thesis_peak, abs=0.006)
        # read off Fig. 5-3b: within one unit of the thesis's last digit
        assert rows[(label, "error at 0.001 orbit [deg]")].orbiflex == pytest.approx(thesis_end, abs=0.001)
        # Q_psi(0) = -I_pitch K_p e0 (1 deg) or -I_pitch K_v n (unit rates): the composite's pitch inertia is ~16 %
        # above the ~660 kg m^2 Table 5-2 implies; the unit-rate values (-0.005 ... -0.007) have one digit, +-7 % more
        for case, bound in (("rigid array & boom, 1 deg", 0.15), ("rigid array & boom, unit rates", 0.25)):
            row = rows[(f"{case}, K_p = {kp_bar:.3g}", "peak Q_psi [N m]")]
            assert row.orbiflex == pytest.approx(row.thesis, rel=bound)
    assert {path.name for path in report.figures} >= {"rigid.png", "flexible.png", "thermal.png",
                                                       "open_loop_rigid.png", "open_loop_thermal_at_rest.png"}
    assert (tmp_path / "insat2-flt" / "table.md").read_text().count("\n|") == len(report.comparisons) + 2
    assert (tmp_path / "insat2-flt" / "runs" / "flexible_kp1000000.csv").exists()


def test_mss_control_study_end_to_end_on_a_tenth_of_an_orbit(tmp_path):
    """orbits = 0.1 (600 s, both slews over): no torque before the switch-on; controlled from the start the
    libration stays at zero to integration accuracy; every peak |Q_lambda| within 25 % of Table 5-3."""
    report = run_study("mss-control", out_root=tmp_path, orbits=0.1)
    rows = _rows(report)
    for case in MSS_CONTROL_CASES:
        assert rows[(case.label, "max |Q| before the switch-on [N m]")].orbiflex == 0.0
        yaw_torque = rows[(case.label, "max |Q_lambda| [N m]")]
        assert yaw_torque.orbiflex == pytest.approx(yaw_torque.thesis, rel=0.25), case.slug
        yaw = rows[(case.label, "yaw at 0.1 orbit [deg]")].orbiflex
        if case.switch_on == "start":
            assert abs(yaw) < 1e-6
        assert rows[(case.label, "mean S_tot at 0.1 orbit [cm]")].thesis is None   # not Table 5-3's 0.25 orbit
    assert len(report.figures) == len(MSS_CONTROL_CASES)
    assert "mss-control" in STUDIES and "insat2-flt" in STUDIES
    assert mss_control.mss_control is STUDIES["mss-control"]
