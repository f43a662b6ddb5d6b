"""The thesis's thermal results (issue: thermal deformation, slewing and
deployment, item 5): Fig. 4-15 and Fig. 5-12."""
from __future__ import annotations

import numpy as np
from fmpy import read_model_description, simulate_fmu

from physics import CONFIGS, fmu_for


def test_thermally_deformed_pv_arrays_drive_the_pmc_pitch_to_about_minus_10_degrees():
    """Fig. 4-15: 'At 0.2 orbit, the pitch angle attains a magnitude of -10 deg and is still increasing.'"""
    fmu = fmu_for(CONFIGS / "pmc_thermal.yaml")
    result = simulate_fmu(str(fmu), fmi_type="ModelExchange", stop_time=0.25 * 5400.0, relative_tolerance=1e-8, output_interval=2.0,
                          output=["pitch", "orbit_count"])
    pitch = np.degrees(result["pitch"])
    at = np.argmin(np.abs(result["orbit_count"] - 0.2))
    assert -11.5 < pitch[at] < -8.5  # 'about -10 deg', read off a figure
    assert pitch[at + 10] < pitch[at]  # still growing in magnitude
    reference = simulate_fmu(str(fmu_for(CONFIGS / "pmc.yaml")), fmi_type="ModelExchange", stop_time=0.25 * 5400.0, relative_tolerance=1e-8,
                             output_interval=2.0, output=["pitch"])
    assert np.max(np.abs(np.degrees(reference["pitch"]))) < 0.01  # without thermal the PMC barely moves


def test_thermally_deformed_insat2_at_ten_percent_rigidity_tumbles_within_half_an_orbit():
    """Fig. 5-12: 'In less than 0.5 orbit, the satellite starts to tumble (the pitch angle reaches -90 deg).'"""
    fmu = fmu_for(CONFIGS / "insat2_thermal.yaml")
    md = read_model_description(str(fmu))
    result = simulate_fmu(str(fmu), fmi_type="ModelExchange", stop_time=0.5 * float(md.defaultExperiment.stopTime), relative_tolerance=1e-8,
                          output_interval=float(md.defaultExperiment.stepSize),
                          output=["pitch", "orbit_count", "solar_array.tip", "solar_boom.tip_y"])
    pitch = np.degrees(result["pitch"])
    assert np.min(pitch) < -90.0
    # the thesis chose L* for 1 cm thermal tip deflections (l^2 / (2 l*) = 0.975 cm for the boom)
    assert 0.005 < np.max(np.abs(result["solar_boom.tip_y"])) < 0.02
