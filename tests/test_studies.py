"""The thesis studies (orbiflex.studies): registry, thesis data, variant configurations, and
short real runs of the MSS slew that check the pointing error and the maneuver axes.

The studies themselves run for minutes and are not run here (``orbiflex study NAME``)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from orbiflex.studies import common as studies
from orbiflex.cli import main
from orbiflex.config import load_config
from orbiflex.fmu.model_description import load_model_description, output_names
from orbiflex.simulation import simulate
from orbiflex.studies import STUDIES, StudyError, run_study
from orbiflex.errors import ConfigError
from orbiflex.studies.common import Comparison, StudyReport, load_spacecraft, write_variant
from orbiflex.studies.mss_slew import SLEW_CASES, TABLE_4_4, slew_variant
from orbiflex.studies.pmc_microgravity import MICROGRAVITY_CASES, microgravity_variant

SLEW_AXIS_INDEX = {"out-of-plane": 1, "in-plane": 2}  # normalized slew axis: the lower link's own Y / Z
LINK_FREQUENCY = 0.03  # Hz, Table 4-3


def body(cfg, name):
    return next(entry for entry in cfg["bodies"] if entry["name"] == name)


# --------------------------------------------------------------------------
# Registry and thesis data


def test_the_registry_lists_the_studies_with_a_one_line_description():
    assert list(STUDIES) == ["mss-slew", "pmc-thermal", "pmc-microgravity", "sfu-deploy", "sfu-deploy-material",
                             "sfu-deploy-appendage", "insat2-flt", "mss-control"]
    for study in STUDIES.values():
        assert callable(study)
        assert study.description.strip() and "\n" not in study.description


def test_an_unknown_study_is_refused_naming_the_nearest_one(tmp_path):
    with pytest.raises(StudyError, match="did you mean 'mss-slew'"):
        run_study("mss-slw", out_root=tmp_path)
    with pytest.raises(StudyError, match="orbits must be"):
        run_study("mss-slew", out_root=tmp_path, orbits=0)


def test_the_cli_lists_the_studies_and_reports_an_unknown_one(capsys):
    assert main(["study", "--list"]) == 0
    assert [line.split()[0] for line in capsys.readouterr().out.splitlines()] == list(STUDIES)
    assert main(["study", "pmc-thermals"]) == 1
    assert "orbiflex: error: no study 'pmc-thermals' (did you mean 'pmc-thermal'?" in capsys.readouterr().err


def test_table_4_4_has_ten_rows_of_three_numbers_one_per_case():
    assert len(TABLE_4_4) == 10
    assert set(TABLE_4_4) == {case.slug for case in SLEW_CASES}
    assert len(SLEW_CASES) == len({case.slug for case in SLEW_CASES}) == 10
    for values in TABLE_4_4.values():
        assert len(values) == 3 and all(isinstance(value, float) and value > 0 for value in values)
    assert TABLE_4_4["op_5min"] == (33.3, 9.5, 103.4)          # first row of Table 4-4
    assert TABLE_4_4["ip_5min_stiffness_x2"] == (8.0, 1.9, 9.5)  # last row
    # The cases: {5, 7.5, 10} min x {OP, IP}, the 10-min pair with the base offset, the 5-min pair stiffened.
    plain = {(case.duration_minutes, case.maneuver) for case in SLEW_CASES
             if not case.base_offset and case.stiffness_factor == 1}
    assert plain == {(minutes, maneuver) for minutes in (5.0, 7.5, 10.0) for maneuver in SLEW_AXIS_INDEX}
    assert {(case.duration_minutes, case.maneuver) for case in SLEW_CASES if case.base_offset} == {
        (10.0, "out-of-plane"), (10.0, "in-plane")}
    assert {(case.duration_minutes, case.maneuver) for case in SLEW_CASES if case.stiffness_factor == 2} == {
        (5.0, "out-of-plane"), (5.0, "in-plane")}


def test_microgravity_cases_carry_the_thesis_numbers_of_section_4_3_3():
    cases = {case.slug: case for case in MICROGRAVITY_CASES}
    assert cases["boom_lv"].thesis["omega_x"][0] == 0.004 and cases["boom_lv"].thesis["alpha_x"][0] == 500
    assert cases["boom_lh"].thesis["omega_x"][0] == 2e-4 and cases["boom_lh"].thesis["alpha_x"][0] == 10
    assert cases["stinger_lv"].thesis["alpha_y"][0] == 300 and cases["stinger_lv"].thesis["boom_y"][0] == 6
    assert cases["stinger_on"].thesis["omega_z"][0] == 0.3e-6 and cases["stinger_on"].thesis["alpha_z"][0] == 0.01
    assert cases["thermal"].thesis["omega_x"][0] == 0.02 and cases["eccentric"].thesis["alpha_x"][0] == 0.3
    for case in MICROGRAVITY_CASES:
        assert case.thesis, case.slug
        for key, (value, source) in case.thesis.items():
            assert key in {"omega_x", "omega_y", "omega_z", "alpha_x", "alpha_y", "alpha_z", "boom_y", "boom_z", "boom"}
            assert value > 0 and source


def test_a_report_writes_its_table_as_csv_and_markdown(tmp_path):
    rows = [Comparison("OP 5 min", "max |tip| [cm]", 12.0, 10.0, "Table 4-4"), Comparison("x", "y [-]", 1.0)]
    assert rows[0].deviation_percent == pytest.approx(20.0)
    assert rows[1].deviation_percent is None
    with pytest.raises(ValueError, match="undefined"):
        Comparison("x", "y", 1.0, 0.0)
    report = StudyReport(name="demo", directory=tmp_path / "demo", comparisons=rows, notes=["a note"])
    csv_path, markdown_path = report.write_tables()
    header, first, second = csv_path.read_text().splitlines()
    assert header == "case,quantity,orbiflex value,thesis value,deviation %,thesis source"
    assert first == "OP 5 min,max |tip| [cm],12.0,10.0,20.000,Table 4-4"
    assert second == "x,y [-],1.0,,,"
    markdown = markdown_path.read_text()
    assert "| OP 5 min | max \\|tip\\| [cm] | 12 | 10 | +20.0 | Table 4-4 |" in markdown
    assert "- a note" in markdown


# --------------------------------------------------------------------------
# Variant configurations


def test_slew_variants_are_valid_configurations_with_the_intended_changes(tmp_path):
    base = load_spacecraft(studies.MSS_CONFIG)
    for case in SLEW_CASES:
        path = write_variant(slew_variant(base, case=case), case=case.slug, path=tmp_path / f"{case.slug}.yaml")
        cfg = load_config(path)
        assert cfg["name"] == f"mss_{case.slug}"
        upper, lower = body(cfg, "upper_link"), body(cfg, "lower_link")
        slew = lower["slew"]
        assert slew["axis"] == SLEW_AXIS_INDEX[case.maneuver]
        assert slew["profile"] == "sine_ramp"
        assert slew["duration"] == pytest.approx(60.0 * case.duration_minutes)
        assert slew["angle"] == pytest.approx(math.pi)
        assert upper["attach"] == pytest.approx([0.0, case.base_offset, 0.0])
        for link in (upper, lower):  # stiffness x2 is frequency x sqrt(2)
            assert link["frequency"] == pytest.approx(LINK_FREQUENCY * math.sqrt(case.stiffness_factor))
        assert cfg["pointing"] == {"tip": "lower_link", "base": "upper_link", "target": [0.0, 7.5, 7.5], "origin": "base"}
    assert load_spacecraft(studies.MSS_CONFIG) == base  # the variants are copies


def test_pmc_variants_are_valid_configurations_with_the_intended_changes(tmp_path):
    base = load_spacecraft(studies.PMC_CONFIG)
    thermal = load_config(write_variant(studies.pmc_thermal_variant(base), case="thermal",
                                        path=tmp_path / "thermal.yaml"))
    assert thermal["thermal"] is True
    for name in studies.PV_ARRAYS:  # L* = 0.01 on 33 m arrays: l* = 3,300 m (§4.3.2)
        assert body(thermal, name)["thermal"]["reference_length"] == pytest.approx(3300.0)
    assert sum(entry["thermal"] is not None for entry in thermal["bodies"]) == 4
    eccentric = load_config(write_variant(studies.pmc_eccentric_variant(base), case="eccentric",
                                          path=tmp_path / "eccentric.yaml"))
    assert eccentric["orbit"]["eccentricity"] == 0.02 and eccentric["thermal"] is False
    expected_initial = {"boom_lv": ("power_boom", "P1"), "boom_lh": ("power_boom", "Q1"),
                        "stinger_lv": ("stinger", "P1"), "stinger_on": ("stinger", "Q1")}
    for case in MICROGRAVITY_CASES:
        cfg = load_config(write_variant(microgravity_variant(base, case=case), case=case.slug,
                                        path=tmp_path / f"{case.slug}.yaml"))
        disturbed = {(entry["name"], key): value for entry in cfg["bodies"] for key, value in entry["initial"].items()}
        assert disturbed == ({expected_initial[case.slug]: 0.01} if case.slug in expected_initial else {})
        assert cfg["thermal"] is (case.slug == "thermal")
        assert cfg["orbit"]["eccentricity"] == (0.02 if case.slug == "eccentric" else 0.0)


def test_variant_helpers_refuse_what_they_cannot_change(tmp_path):
    base = load_spacecraft(studies.MSS_CONFIG)
    with pytest.raises(ConfigError, match="no body 'elbow'"):
        studies.with_attach(base, body="elbow", attach=[0, 0, 0])
    with pytest.raises(StudyError, match="no slew block"):
        studies.with_slew(base, body="upper_link", axis="z")
    with pytest.raises(StudyError, match="letters, digits"):
        write_variant(base, case="op-5min", path=tmp_path / "bad.yaml")
    with pytest.raises(StudyError, match="stiffness factor must be > 0"):
        studies.with_stiffness_factor(base, bodies=["upper_link"], factor=0.0)
    with pytest.raises(StudyError, match="station has no stiffness"):
        studies.with_stiffness_factor(base, bodies=["station"], factor=2.0)
    # a variant is validated: what yaml.safe_load makes of 3e-2 (a string) cannot get in
    with pytest.raises(ConfigError, match=r"upper_link\.frequency must be a number \(got '3e-2'\)"):
        base.with_body("upper_link", frequency="3e-2")


# --------------------------------------------------------------------------
# Short real runs of the MSS (need the core's pointing and slew outputs)

POINTING = ["pointing.x", "pointing.y", "pointing.z", "pointing.total"]
SLEW_OUTPUTS = [*POINTING, "lower_link.slew_angle"]


@pytest.fixture(scope="module")
def slew_fmus(tmp_path_factory):
    """FMUs of the 5-minute OP and IP cases; skips naming the outputs the core does not provide yet."""
    directory = tmp_path_factory.mktemp("mss_slew")
    workspace = studies.StudyWorkspace(name="test", directory=directory)
    base = load_spacecraft(studies.MSS_CONFIG)
    fmus = {case.maneuver: workspace.build(slew_variant(base, case=case), case=case.slug)
            for case in SLEW_CASES if case.duration_minutes == 5.0 and case.stiffness_factor == 1}
    missing = [name for name in SLEW_OUTPUTS
               if name not in output_names(load_model_description(fmus["out-of-plane"]))]
    if missing:
        pytest.skip(f"the core does not provide the output(s) {', '.join(missing)} yet")
    return fmus


def test_the_pointing_error_starts_at_the_distance_from_the_hanging_tip_to_the_target(slew_fmus):
    result = simulate(slew_fmus["out-of-plane"], orbits=0.02, outputs=POINTING, progress=False)
    # Tip at (0, -7.5, 7.5) m, target (0, 7.5, 7.5) m relative to the base: S = target - tip = (0, 15, 0) m.
    assert [result[name][0] for name in POINTING] == pytest.approx([0.0, 15.0, 0.0, 15.0], abs=1e-6)


@pytest.mark.parametrize("maneuver", ["out-of-plane", "in-plane"])
def test_the_slew_brings_the_tip_to_the_target_through_the_intended_plane(slew_fmus, maneuver):
    """OP sweeps the tip through X_s (out of the orbital plane); IP keeps it in the orbital plane."""
    result = simulate(slew_fmus[maneuver], orbits=0.06, outputs=SLEW_OUTPUTS, output_interval=0.5, progress=False)
    assert result["lower_link.slew_angle"][-1] == pytest.approx(math.pi)
    # After the slew the tip is off the target only by libration and link deflection (< 1 m, Table 4-4),
    # not by the metres a wrong axis or sense would leave.
    assert result["pointing.total"][-1] < 1.0
    out_of_plane = np.max(np.abs(result["pointing.x"]))
    if maneuver == "out-of-plane":
        assert out_of_plane > 7.0  # the link passes through X_s (7.5 m from the base line)
    else:
        assert out_of_plane < 1e-6  # symmetric about the orbital plane: nothing leaves it
