"""The SFU deployment/retrieval study (orbiflex.studies.sfu_deploy): Table 4-6, the thesis's quoted numbers,
the OOP rotation, the variant configurations, the stability criterion and one short real run.

The study itself runs for many minutes and is not run here (``orbiflex study sfu-deploy``)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from orbiflex.studies import sfu_deploy as study_sfu
from orbiflex.config import load_config
from orbiflex.errors import ConfigError, SimulationError
from orbiflex.fmu.model_description import load_model_description, output_names
from orbiflex.simulation import simulate
from orbiflex.studies import STUDIES, StudyError, run_study
from orbiflex.studies.common import load_spacecraft, write_variant
from orbiflex.studies.sfu_deploy import (LENGTH_OUTPUT, OOP_ROTATION_DEG, PEDALS, SFU_CONFIG, TABLE_4_6, THESIS_QUOTES,
                                CaseRun, SfuCase, SfuReport, StabilityRow, rotated_unit, sfu_variant)

STOWED, DEPLOYED = 3.0, 9.7  # m, Table 4-5


def _deploy_unsupported():
    """Why configs/sfu.yaml cannot be loaded yet (config.py without `deploy`), or None."""
    try:
        load_config(SFU_CONFIG)
    except ConfigError as error:
        if "deploy" in str(error):
            return f"orbiflex.config does not accept the `deploy` block yet: {error}"
        raise
    return None


def body(cfg, name):
    return next(entry for entry in cfg["bodies"] if entry["name"] == name)


def _rotation(angles_deg):
    return study_sfu._orientation_matrix(angles_deg)


# --------------------------------------------------------------------------
# Table 4-6 and the quoted numbers


def test_table_4_6_has_its_sixteen_rows_with_the_thesis_stability():
    assert len(TABLE_4_6) == 16 and len({case.slug for case in TABLE_4_6}) == 16
    deployment = [case for case in TABLE_4_6 if case.maneuver == "deployment"]
    retrieval = [case for case in TABLE_4_6 if case.maneuver == "retrieval"]
    assert {(case.direction, case.pedals, case.minutes) for case in deployment} == {
        (direction, pedals, 10.0) for direction in ("IP", "OOP") for pedals in ("both", "one")}
    assert all(case.thesis_stable for case in deployment)  # "the SFU remained stable for ... deployment"
    assert {(case.direction, case.pedals, case.minutes) for case in retrieval} == {
        (direction, pedals, minutes) for direction in ("IP", "OOP") for pedals in ("both", "one")
        for minutes in (5.0, 10.0, 20.0)}
    # Only the out-of-plane retrieval of both pedals is stable (Table 4-6).
    assert {case.slug for case in retrieval if case.thesis_stable} == {
        f"retrieval_oop_both_{minutes}min" for minutes in (5, 10, 20)}
    assert TABLE_4_6[0].label == "deployment IP B_1 & B_2 10 min" and TABLE_4_6[0].figure == "Fig. 4-31a"
    assert TABLE_4_6[-1].slug == "retrieval_oop_one_20min" and TABLE_4_6[-1].figure == "Fig. 4-35c"


def test_an_invalid_case_is_refused():
    with pytest.raises(StudyError, match="direction must be one of IP, OOP"):
        SfuCase("deployment", "sideways", "both", 10.0, True)


def test_the_quoted_numbers_belong_to_known_cases_and_metrics():
    slugs = {case.slug for case in TABLE_4_6}
    for quote in THESIS_QUOTES:
        assert quote.case in slugs and quote.metric in study_sfu.METRICS and quote.source
        assert quote.pedal in (None, *PEDALS)
    values = {(quote.case, quote.metric): quote.value for quote in THESIS_QUOTES if quote.pedal is None}
    assert values[("deployment_ip_both_10min", "pitch_min")] == -63.0      # Fig. 4-31a
    assert values[("deployment_oop_both_10min", "pitch_min")] == -5.8      # Fig. 4-31b
    assert values[("deployment_oop_one_10min", "roll_extreme")] == -12.9   # Fig. 4-32b
    assert values[("deployment_oop_one_10min", "yaw_extreme")] == -2.7
    assert values[("retrieval_oop_both_5min", "pitch_max")] == 6.0         # Fig. 4-33a
    assert values[("retrieval_ip_both_5min", "stable_orbits")] == 0.0004   # Fig. 4-34a


def test_the_study_is_registered():
    assert STUDIES["sfu-deploy"] is study_sfu.sfu_deploy
    assert "Table 4-6" in study_sfu.sfu_deploy.description
    with pytest.raises(StudyError, match="orbits must be"):
        run_study("sfu-deploy", orbits=-1.0)


# --------------------------------------------------------------------------
# Variants


def test_the_oop_rotation_puts_the_pedals_along_the_orbit_normal():
    base = load_spacecraft(SFU_CONFIG)
    rolled = rotated_unit(base, angle_deg=OOP_ROTATION_DEG)
    assert np.allclose(rolled.bodies[0].inertia, np.diag([4410.0, 7524.0, 5764.0]))
    for pedal, axis in (("sap_1", [1.0, 0.0, 0.0]), ("sap_2", [-1.0, 0.0, 0.0])):
        ip, oop = base.body(pedal), rolled.body(pedal)
        assert np.allclose(_rotation(ip.orientation)[:, 0], [0.0, math.copysign(1.0, ip.attach[1]), 0.0])
        assert np.allclose(_rotation(oop.orientation)[:, 0], axis)           # length along +-X_c
        assert np.allclose(_rotation(oop.orientation)[:, 2], [0.0, 0.0, 1.0])  # deflection along Z_c
        assert np.allclose(oop.attach, 2.45 * np.array(axis))
    assert load_spacecraft(SFU_CONFIG) == base  # a copy


def test_orientation_angles_invert_eq_2_30a():
    for angles in ([10.0, -20.0, 30.0], [0.0, 90.0, 45.0], [-170.0, 5.0, 180.0]):
        matrix = _rotation(angles)
        assert np.allclose(_rotation(study_sfu._orientation_angles(matrix)), matrix)


def test_variants_set_the_pedal_lengths_of_each_case():
    base = load_spacecraft(SFU_CONFIG)
    for case in TABLE_4_6:
        data = sfu_variant(base, case=case)
        for pedal in PEDALS:
            deploy = data.body(pedal).deploy.model_dump()
            moving = case.pedals == "both" or pedal == "sap_2"
            if not moving:
                expected = (STOWED, STOWED)
            elif case.maneuver == "deployment":
                expected = (STOWED, DEPLOYED)
            else:
                expected = (DEPLOYED, STOWED)
            assert (deploy["from_length"], deploy["to_length"]) == expected, (case.slug, pedal)
            assert deploy["start"] == 0.0 and deploy["duration"] == 60.0 * case.minutes


def test_variant_configurations_load(tmp_path):
    reason = _deploy_unsupported()
    if reason:
        pytest.skip(reason)
    base = load_spacecraft(SFU_CONFIG)
    for case in TABLE_4_6:
        cfg = load_config(write_variant(sfu_variant(base, case=case), case=case.slug,
                                        path=tmp_path / f"{case.slug}.yaml"))
        assert cfg["name"] == f"sfu_{case.slug}"
        for pedal in PEDALS:
            assert body(cfg, pedal)["length"] == DEPLOYED and body(cfg, pedal)["mass"] == 57.0


def test_the_table_4_5_frequencies_fit_a_constant_plate_rigidity():
    # f ~ 1/l^2 for a cantilever plate of constant D and mass per area: 0.185 Hz at 9.7 m -> 1.934 Hz at 3 m.
    assert 0.185 * (DEPLOYED / STOWED) ** 2 == pytest.approx(1.934, abs=5e-4)
    assert load_spacecraft(SFU_CONFIG).body("sap_1").frequency == 0.185


# --------------------------------------------------------------------------
# Stability criterion and report (synthetic runs)


def _synthetic_result(pitch_deg):
    samples = len(pitch_deg)
    fields = ["time", "orbit_count", "pitch", "roll", "yaw", *(f"{p}.tip" for p in PEDALS),
              *(f"{p}.{LENGTH_OUTPUT}" for p in PEDALS)]
    result = np.zeros(samples, dtype=[(name, float) for name in fields])
    result["time"] = np.linspace(0.0, 2700.0, samples)
    result["orbit_count"] = result["time"] / 5400.0
    result["pitch"] = np.radians(pitch_deg)
    result["sap_1.tip"] = 0.01
    return result


def _synthetic_run(case, *, pitch_deg, failure=""):
    return CaseRun(case=case, result=_synthetic_result(pitch_deg), requested_orbits=0.5, failure=failure,
                   failure_orbit=0.5 if failure else None)


def test_tumbling_beyond_90_degrees_or_a_failed_integration_is_unstable(tmp_path):
    stable_case, unstable_case = TABLE_4_6[0], TABLE_4_6[4]
    calm = _synthetic_run(stable_case, pitch_deg=np.linspace(0.0, -63.0, 11))
    tumbling = _synthetic_run(unstable_case, pitch_deg=np.linspace(0.0, 200.0, 11))
    failed = _synthetic_run(stable_case, pitch_deg=np.zeros(11), failure="CVode error")
    assert calm.stable and calm.stable_until == pytest.approx(0.5)
    assert not tumbling.stable and tumbling.tumbling_orbit == pytest.approx(0.25)
    assert not failed.stable and "integrator failed" in StabilityRow(failed).note
    rows = [StabilityRow(calm), StabilityRow(tumbling), StabilityRow(failed)]
    assert [row.agrees for row in rows] == [True, True, False]
    assert rows[0].cells()[8] == "63" and rows[0].cells()[11] == "1"  # max |pitch| deg, max |tip| cm
    report = SfuReport(name="sfu-deploy", directory=tmp_path, comparisons=[], notes=["n"], stability=rows)
    tables = report.write_tables()
    assert [path.name for path in tables] == ["table.csv", "table.md", "stability.csv"]
    markdown = (tmp_path / "table.md").read_text()
    assert "Agreement with Table 4-6: 2 of 3 cases." in markdown
    assert markdown.index("stability (Table 4-6)") < markdown.index("quoted numbers")
    assert (tmp_path / "stability.csv").read_text().splitlines()[0].startswith("case,maneuver,direction,pedals")


class _FailingWorkspace:
    """Fails every run longer than ``fails_beyond`` orbit the way orbiflex.simulate reports it."""

    def __init__(self, *, fails_beyond, message="simulation of sfu_x failed at t = {time:g} s (orbit {orbit:.4g} "
                                                "of 0.5): CVode error -3: the error test failed repeatedly"):
        self.fails_beyond, self.message, self.orbits = fails_beyond, message, []

    def run(self, data, *, case, orbits, outputs, output_interval, comment):
        self.orbits.append(orbits)
        if orbits > self.fails_beyond:
            raise SimulationError(self.message.format(time=5400.0 * self.fails_beyond, orbit=self.fails_beyond))
        return _synthetic_result(np.linspace(0.0, 30.0, 11))


def test_a_failed_integration_is_rerun_to_just_before_the_failure_and_counted_unstable():
    case = TABLE_4_6[4]
    workspace = _FailingWorkspace(fails_beyond=0.01)
    run = study_sfu._run_case(workspace, {}, case=case, orbits=0.5, outputs=[], period=5400.0)
    assert workspace.orbits == [0.5, pytest.approx(0.95 * 0.01)]
    assert run.failure_orbit == pytest.approx(0.01) and "CVode error -3" in run.failure
    assert not run.stable and "integrator failed at 0.01 orbit, counted unstable" in StabilityRow(run).note
    # A failure that names no time (e.g. at initialization) is not a diverging motion: it is raised.
    with pytest.raises(SimulationError, match="rejected"):
        study_sfu._run_case(_FailingWorkspace(fails_beyond=0.0, message="the FMU rejected its start values"), {},
                            case=case, orbits=0.5, outputs=[], period=5400.0)


# --------------------------------------------------------------------------
# A short real run


def test_in_plane_deployment_excites_pitch_only_and_lengthens_the_pedals(tmp_path):
    reason = _deploy_unsupported()
    if reason:
        pytest.skip(reason)
    from orbiflex.fmu import build_fmu

    case = TABLE_4_6[0]
    config = write_variant(sfu_variant(load_spacecraft(SFU_CONFIG), case=case), case=case.slug,
                           path=tmp_path / "case.yaml")
    fmu = build_fmu(config, tmp_path / "case.fmu")
    outputs = set(output_names(load_model_description(fmu)))
    missing = [f"{pedal}.{quantity}" for pedal in PEDALS for quantity in ("tip", LENGTH_OUTPUT)
               if f"{pedal}.{quantity}" not in outputs]
    if missing:
        pytest.skip(f"the core does not output {', '.join(missing)} yet (current pedal length of a deploying body)")
    lengths = [f"{pedal}.{LENGTH_OUTPUT}" for pedal in PEDALS]
    result = simulate(fmu, orbits=0.01, outputs=["pitch", "roll", "yaw", "sap_1.tip", "sap_2.tip", *lengths],
                      output_interval=0.5, progress=False)
    time = result["time"]
    for pedal in PEDALS:  # constant rate, 3 m -> 9.7 m in 600 s
        assert np.allclose(result[f"{pedal}.{LENGTH_OUTPUT}"], STOWED + (DEPLOYED - STOWED) * time / 600.0, atol=1e-9)
    assert result["pitch"][-1] < 0  # the growing inertia about the orbit normal slows the unit down
    assert np.max(np.abs(result["roll"])) < 1e-9 and np.max(np.abs(result["yaw"])) < 1e-9
    # Both pedals deflect in the orbital plane, in opposite directions (§4.5 on Fig. 4-31a).
    assert np.max(np.abs(result["sap_1.tip"])) > 0
    assert np.allclose(result["sap_1.tip"], -result["sap_2.tip"], atol=1e-12)


def test_oop_main_body_option_rolls_or_keeps_the_main_body_inertia():
    base = load_spacecraft(SFU_CONFIG)
    case = next(case for case in TABLE_4_6 if case.direction == "OOP")
    kept = sfu_variant(base, case=case)
    rolled = sfu_variant(base, case=case, oop_main_body="rolled", deployment_model="thesis_appendage")
    assert np.allclose(kept.bodies[0].inertia, np.diag([7524.0, 4410.0, 5764.0]))
    assert np.allclose(rolled.bodies[0].inertia, np.diag([4410.0, 7524.0, 5764.0]))
    assert rolled.deployment_model == "thesis_appendage"
    assert [b.attach for b in kept.bodies[1:]] == [b.attach for b in rolled.bodies[1:]]
    with pytest.raises(StudyError, match="oop_main_body must be one of"):
        sfu_variant(base, case=case, oop_main_body="yawed")
    assert STUDIES["sfu-deploy-appendage"] is study_sfu.sfu_deploy_appendage


def _oop_pitch_deg(tmp_path, case, **variant):
    from orbiflex.fmu import build_fmu

    config = write_variant(sfu_variant(load_spacecraft(SFU_CONFIG), case=case, **variant), case=case.slug,
                           path=tmp_path / f"{case.slug}.yaml")
    fmu = build_fmu(config, tmp_path / f"{case.slug}.fmu")
    result = simulate(fmu, orbits=0.5, outputs=["pitch", "roll", "yaw"], output_interval=5.0, progress=False)
    return np.degrees(result["pitch"]), np.degrees(np.maximum(np.abs(result["roll"]), np.abs(result["yaw"])))


def test_per_pedal_mass_rate_term_keeps_the_rolled_oop_retrieval_stable_at_a_few_degrees(tmp_path):
    """Eq. 4.6's (m'/m) term with each pedal's own momenta: the OOP retrieval of both pedals (Fig. 4-33a,
    'stable with a maximum pitch angle of 6 deg') stays at a few degrees, where the system-momentum
    form ('thesis') tumbles it."""
    reason = _deploy_unsupported()
    if reason:
        pytest.skip(reason)
    case = next(case for case in TABLE_4_6 if case.slug == "retrieval_oop_both_5min")
    pitch, off_plane = _oop_pitch_deg(tmp_path, case, deployment_model="thesis_appendage", oop_main_body="rolled")
    assert 3.0 < np.max(pitch) < 15.0 and np.min(pitch) > -1e-6  # retrieval: positive pitch (Fig. 4-33a: +6 deg)
    assert np.max(off_plane) < 1e-3  # roll and yaw stay small (Fig. 4-33a: 1e-3 deg)
    pitch, _ = _oop_pitch_deg(tmp_path / "system", case, deployment_model="thesis", oop_main_body="rolled")
    assert np.max(np.abs(pitch)) > 90.0  # the system-momentum form tumbles the same case
