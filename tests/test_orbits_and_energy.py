"""Every shipped FMU simulates an orbit; the Jacobi integral and the
frozen-orbit energy are conserved (issue: the dynamics core, items 1 and 3)."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from fmpy import read_model_description, simulate_fmu

from physics import CONFIGS, fmu_for

SHIPPED = sorted(CONFIGS.glob("*.yaml"))


@pytest.mark.parametrize("config", SHIPPED, ids=lambda p: p.stem)
def test_fmu_simulates_one_orbit_and_ten_fixed_step_seconds(config):
    """The default experiment (one orbit) to its end as Co-Simulation, in 1000 communication steps of the
    FMU's own CVODE; Model Exchange over 10 s by fmpy's Euler (10,000 steps of 1 ms, each a Python step of
    fmpy's) and CVode. (fmpy validates every FMU in
    test_cosimulation.py. An orbit through fmpy's Model Exchange CVode is step-limited to the fastest
    mode's period (at most 500 steps per output interval): a geosynchronous day of insat2_fe's 1.9-Hz
    modes is 162,000 output points and spends minutes in fmpy's own loop.)"""
    fmu = fmu_for(config)
    md = read_model_description(str(fmu))
    period = float(md.defaultExperiment.stopTime)
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", relative_tolerance=1e-8, output_interval=period / 1000,
                          output=["pitch", "roll", "yaw", "orbit_count"])
    assert result["time"][-1] == pytest.approx(period)
    assert result["orbit_count"][-1] == pytest.approx(1.0, abs=1e-9)
    assert np.all(np.isfinite(result["pitch"]))
    # fmpy's fixed-step Euler steps at the output interval
    euler = simulate_fmu(str(fmu), fmi_type="ModelExchange", solver="Euler", stop_time=10.0, step_size=1e-3, output_interval=1e-3,
                         output=["pitch", "roll", "yaw"])[::1000]
    assert euler["time"][-1] == pytest.approx(10.0)
    cvode = simulate_fmu(str(fmu), fmi_type="ModelExchange", stop_time=10.0, relative_tolerance=1e-10, output_interval=1.0,
                         output=["pitch", "roll", "yaw"])
    for angle in ("pitch", "roll", "yaw"):  # first-order Euler at 1 ms stays close to CVode
        assert np.max(np.abs(euler[angle] - cvode[angle])) < 1e-6 + 1e-3 * np.max(np.abs(cvode[angle]))


def variant(config, tmp_path, **orbit):
    """A copy of a configuration with orbit fields replaced."""
    data = yaml.safe_load(config.read_text())
    data["orbit"].update(orbit)
    path = tmp_path / config.name
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("name", ["rigid_satellite", "ng_satellite", "chan_mss", "fel"])
def test_jacobi_integral_is_conserved_in_a_circular_orbit(name, tmp_path):
    """The default experiment in the FMU's own CVODE at rtol 1e-12 (Co-Simulation, 1000 communication points; fmpy's
    Model Exchange CVode would need an output every half of the fastest mode's period): T2 - T0 + U constant."""
    fmu = fmu_for(variant(CONFIGS / f"{name}.yaml", tmp_path, eccentricity=0.0), tmp_path)
    stop = float(read_model_description(str(fmu)).defaultExperiment.stopTime)
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", relative_tolerance=1e-12, output_interval=stop / 1000,
                          output=["energy.jacobi", "pitch"])
    j = result["energy.jacobi"]
    assert np.max(np.abs(j - j[0])) / abs(j[0]) < 1e-8


@pytest.mark.parametrize("disturbance", [{"pitch": 1.0}, {"roll": 1.0}, {"yaw": 1.0}], ids=["pitch", "roll", "yaw"])
def test_frozen_orbit_conserves_energy(disturbance, tmp_path):
    """Figs. 3-4 to 3-6: with the orbital rate frozen (theta_dot = 0) T + U is constant."""
    data = yaml.safe_load((CONFIGS / "rigid_satellite.yaml").read_text())
    data["orbit"]["frozen"] = True
    data["initial"] = disturbance
    path = tmp_path / "rigid_frozen.yaml"
    path.write_text(yaml.safe_dump(data))
    fmu = fmu_for(path, tmp_path)
    result = simulate_fmu(str(fmu), fmi_type="ModelExchange", relative_tolerance=1e-12, output=["energy.kinetic", "energy.potential", "pitch"])
    e = result["energy.kinetic"] + result["energy.potential"]
    swing = np.max(np.abs(result["energy.potential"] - result["energy.potential"][0]))
    assert swing > 0  # the disturbance really exchanges energy
    assert np.max(np.abs(e - e[0])) / np.max(np.abs(e)) < 1e-8
