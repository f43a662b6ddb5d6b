"""The Python harness: simulate, CSV, plots, info and the ``orbiflex`` command line.

One FMU (a rigid hub with one beam boom, built from a YAML written here) is
built per session with :func:`orbiflex.fmu.build_fmu`; with
``ORBIFLEX_CORE_DIR`` set the already compiled core is reused, otherwise the
core is compiled into ``build/core`` first (about a minute).
"""

import math
import os
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from orbiflex.cli import main
from orbiflex.errors import OrbiflexError, SimulationError
from orbiflex.fmu.info import describe
from orbiflex.fmu.model_description import continuous_state_names, load_model_description, output_names, variable_units
from orbiflex.simulation import parse_assignments, result_to_csv, simulate
from orbiflex.simulation.plots import plot_response

REPO = Path(__file__).resolve().parent.parent
PERIOD = 5400.0  # s
# A short run: 0.02 orbit = 108 s = 20 output intervals of 5.4 s.
SHORT = 0.02

HUB_BEAM_YAML = f"""\
name: hub_beam
description: rigid hub with one cantilevered beam (harness tests)
orbit:
  period: {PERIOD}
  eccentricity: 0.05
  true_anomaly_start: 10.0
initial:
  pitch: 2.0
  roll: 0.5
bodies:
  - name: hub
    kind: rigid
    mass: 500.0
    inertia: [[400.0, 3.0, -2.0], [3.0, 300.0, 1.0], [-2.0, 1.0, 200.0]]
  - name: boom
    kind: beam
    parent: hub
    attach: [0.0, 0.5, 0.0]
    orientation: [0.0, 0.0, 90.0]
    mass: 5.0
    length: 10.0
    frequency: 0.05
    modes: 1
    initial: {{P1: 0.001}}
"""


@pytest.fixture(scope="session")
def fmu(tmp_path_factory):
    """The hub + beam FMU, built once per session."""
    from orbiflex.fmu import build_fmu

    directory = tmp_path_factory.mktemp("harness")
    config = directory / "hub_beam.yaml"
    config.write_text(HUB_BEAM_YAML, encoding="utf-8")
    return build_fmu(config, directory / "hub_beam.fmu")


@pytest.fixture(scope="session")
def short_result(fmu):
    """A short simulation from pitch = 1 deg (shared by the CSV and plot tests)."""
    return simulate(fmu, orbits=SHORT, start_values={"pitch": math.radians(1.0)}, progress=False)


# --------------------------------------------------------------------------
# --set parsing


def test_parse_assignments_converts_degrees_and_keeps_si():
    values = parse_assignments(["pitch=1deg", "roll_rate = 0.5 deg/s", "orbit.eccentricity=0.1",
                                "boom.P1=-2e-3", "yaw=0.25rad"])
    assert values == {
        "pitch": pytest.approx(math.pi / 180),
        "roll_rate": pytest.approx(0.5 * math.pi / 180),
        "orbit.eccentricity": 0.1,
        "boom.P1": -2e-3,
        "yaw": 0.25,
    }
    assert list(values) == ["pitch", "roll_rate", "orbit.eccentricity", "boom.P1", "yaw"]


@pytest.mark.parametrize("text", ["pitch", "pitch=", "=1.0", "pitch=abc", "pitch=1km", "pitch=1 degrees",
                                  "pitch=nan", "pitch=inf"])
def test_parse_assignments_rejects_bad_syntax_naming_the_text(text):
    with pytest.raises(SimulationError) as raised:
        parse_assignments([text])
    assert repr(text) in str(raised.value)


def test_parse_assignments_rejects_a_name_given_twice():
    with pytest.raises(SimulationError, match="pitch is assigned more than once"):
        parse_assignments(["pitch=1deg", "pitch=2deg"])


def test_parse_assignments_checks_the_suffix_against_the_unit(fmu):
    units = variable_units(load_model_description(fmu))
    assert parse_assignments(["pitch_rate=1deg/s"], units=units) == {"pitch_rate": pytest.approx(math.pi / 180)}
    with pytest.raises(SimulationError, match=r"pitch_rate is in rad/s; the suffix 'deg' is for rad"):
        parse_assignments(["pitch_rate=1deg"], units=units)
    with pytest.raises(SimulationError, match=r"boom.mass is in kg"):
        parse_assignments(["boom.mass=1deg"], units=units)


# --------------------------------------------------------------------------
# simulate


def test_simulate_starts_from_the_given_start_values(fmu, short_result):
    result = short_result
    assert result["time"][0] == 0.0
    assert result["pitch"][0] == pytest.approx(math.radians(1.0), rel=1e-14)
    assert result["roll"][0] == pytest.approx(math.radians(0.5), rel=1e-14)  # the configuration's value
    assert result["boom.P1"][0] == pytest.approx(1e-3, rel=1e-14)
    assert result["time"][-1] == pytest.approx(SHORT * PERIOD, rel=1e-12)
    model_description = load_model_description(fmu)
    expected = ["time", *continuous_state_names(model_description), *output_names(model_description)]
    assert list(result.dtype.names) == expected
    assert {"pitch", "pitch_rate", "boom.P1", "boom.Q1_rate", "boom.tip_y", "energy.jacobi"} <= set(expected)
    assert np.all(np.isfinite(result["pitch"]))
    assert np.ptp(result["pitch"]) > 0  # it moved


def test_simulate_uses_the_default_output_interval_and_the_overridden_period(fmu):
    step = float(load_model_description(fmu).defaultExperiment.stepSize)
    assert step == pytest.approx(PERIOD / 1000)  # the slow boom: the orbit sets the recommended interval
    result = simulate(fmu, orbits=0.05, start_values={"orbit.period": 400.0}, outputs=["pitch"], progress=False)
    assert result["time"][-1] == pytest.approx(20.0, rel=1e-12)  # 0.05 orbit of the overridden period
    # The 5.4 s recommended interval exceeds a tenth of the 20 s run: it is capped at 2 s.
    assert np.diff(result["time"]) == pytest.approx(2.0, rel=1e-9)
    assert list(result.dtype.names) == ["time", "pitch"]
    default = simulate(fmu, orbits=SHORT, outputs=["pitch"], progress=False)
    assert np.diff(default["time"]) == pytest.approx(step, rel=1e-9)


def test_simulate_reports_an_unknown_start_value_with_the_closest_names(fmu):
    with pytest.raises(SimulationError) as raised:
        simulate(fmu, orbits=SHORT, start_values={"pich": 0.1}, progress=False)
    message = str(raised.value)
    assert "'pich'" in message and "closest names" in message and "pitch" in message
    with pytest.raises(SimulationError, match=r"'bom\.P1'.*boom\.P1"):
        simulate(fmu, orbits=SHORT, start_values={"bom.P1": 0.1}, progress=False)


def test_simulate_rejects_unsettable_and_non_finite_start_values(fmu):
    with pytest.raises(SimulationError, match=r"true_anomaly \(causality output\).*cannot be set"):
        simulate(fmu, orbits=SHORT, start_values={"true_anomaly": 0.1}, progress=False)
    with pytest.raises(SimulationError, match=r"start value of pitch must be finite \(got nan\)"):
        simulate(fmu, orbits=SHORT, start_values={"pitch": float("nan")}, progress=False)
    with pytest.raises(SimulationError, match=r"no variable to record 'pitch_rat'.*pitch_rate"):
        simulate(fmu, orbits=SHORT, outputs=["pitch_rat"], progress=False)


def test_simulate_rejects_bad_arguments(fmu):
    with pytest.raises(SimulationError, match=r"orbits must be a finite number > 0 \(got -1\)"):
        simulate(fmu, orbits=-1, progress=False)
    with pytest.raises(SimulationError, match="solver must be one of CVode, Euler"):
        simulate(fmu, orbits=SHORT, solver="RK4", progress=False)
    with pytest.raises(SimulationError, match="solver 'Euler' needs step_size"):
        simulate(fmu, orbits=SHORT, solver="Euler", progress=False)
    with pytest.raises(SimulationError, match="step_size is the fixed step of the Euler solver"):
        simulate(fmu, orbits=SHORT, step_size=0.1, progress=False)
    with pytest.raises(SimulationError, match="must be a multiple of the Euler step size"):
        simulate(fmu, orbits=SHORT, solver="Euler", step_size=0.7, output_interval=1.0, progress=False)
    with pytest.raises(SimulationError, match="no such FMU"):
        simulate(REPO / "build" / "no_such_model.fmu", progress=False)
    with pytest.raises(SimulationError, match=r"expected an \.fmu file or a \.yaml configuration"):
        simulate(REPO / "pyproject.toml", progress=False)
    with pytest.raises(SimulationError, match=r"orbit\.period must be a finite number > 0"):
        simulate(fmu, start_values={"orbit.period": -5400.0}, progress=False)


def test_simulate_with_euler_matches_cvode_roughly(fmu):
    kwargs = {"orbits": 0.002, "outputs": ["pitch"], "output_interval": 1.0, "progress": False}
    cvode = simulate(fmu, **kwargs)
    euler = simulate(fmu, solver="Euler", step_size=0.01, **kwargs)
    assert euler["pitch"] == pytest.approx(cvode["pitch"], abs=1e-5)


def test_simulate_explains_a_stiff_failure(fmu):
    # A 5 Hz boom with the recommended interval of a 0.05 Hz one: > 500 CVode steps per interval.
    with pytest.raises(SimulationError) as raised:
        simulate(fmu, orbits=SHORT, start_values={"boom.frequency": 5.0}, progress=False)
    message = str(raised.value)
    assert "failed at t = " in message
    assert "mxstep" in message
    assert "smaller output interval" in message


def test_simulate_reports_the_fmu_message_when_it_rejects_a_parameter(fmu):
    with pytest.raises(SimulationError) as raised:
        simulate(fmu, orbits=SHORT, start_values={"boom.mass": -1.0}, progress=False)
    message = str(raised.value)
    assert "during initialization" in message
    assert "boom.mass must be > 0" in message


def test_simulate_applies_input_torques(fmu):
    torque = np.array([(0.0, 0.0), (1e3, 0.0)], dtype=[("time", float), ("Q_pitch", float)])
    free = simulate(fmu, orbits=SHORT, outputs=["pitch"], progress=False)
    torque["Q_pitch"] = 0.01
    forced = simulate(fmu, orbits=SHORT, outputs=["pitch"], input=torque, progress=False)
    assert forced["pitch"][-1] > free["pitch"][-1]  # a positive pitch torque pitches up
    bad = np.array([(0.0, 1.0)], dtype=[("time", float), ("Q_pich", float)])
    with pytest.raises(SimulationError, match=r"no input 'Q_pich'.*Q_pitch"):
        simulate(fmu, orbits=SHORT, input=bad, progress=False)


# --------------------------------------------------------------------------
# CSV and plot


def test_result_to_csv_writes_names_units_and_exact_values(short_result, tmp_path):
    path = result_to_csv(short_result, tmp_path / "out" / "run.csv")
    header, units, first = path.read_text(encoding="utf-8").splitlines()[:3]
    names = header.split(",")
    assert names == list(short_result.dtype.names)
    assert units.startswith("# ")
    unit_of = dict(zip(names, units[2:].split(",")))
    assert unit_of["time"] == "s"
    assert unit_of["pitch"] == "rad"
    assert unit_of["pitch_rate"] == "rad/s"
    assert unit_of["boom.P1"] == "m"
    assert unit_of["boom.tip_y"] == "m"
    assert unit_of["energy.jacobi"] == "J"
    assert unit_of["orbit_count"] == "-"
    assert float(first.split(",")[names.index("pitch")]) == short_result["pitch"][0]
    table = np.genfromtxt(path, delimiter=",", names=True, deletechars="")
    assert len(table) == len(short_result)
    for name in ("time", "pitch", "boom.tip_y", "energy.jacobi"):
        np.testing.assert_array_equal(table[name], short_result[name])


def test_result_to_csv_needs_a_model_description(short_result, tmp_path):
    bare = np.array(short_result[["time", "pitch"]])  # a plain ndarray, no modelDescription
    with pytest.raises(SimulationError, match="needs the model description"):
        result_to_csv(bare, tmp_path / "bare.csv")


def test_plot_response_writes_a_png(short_result, tmp_path):
    path = plot_response(short_result, tmp_path / "plots" / "run.png", title="hub + beam")
    data = path.read_bytes()
    assert data.startswith(b"\x89PNG\r\n\x1a\n")
    assert len(data) > 10_000


def test_plot_response_without_orbit_count_or_data(short_result, tmp_path):
    attitude_only = short_result[["time", "pitch", "roll", "yaw"]]  # keeps the model description
    assert plot_response(attitude_only, tmp_path / "attitude.png").stat().st_size > 0
    with pytest.raises(ValueError, match="nothing to plot"):
        plot_response(short_result[["time", "cm_shift.x"]], tmp_path / "empty.png")


# --------------------------------------------------------------------------
# info


def test_describe_lists_states_with_units_and_degrees(fmu):
    text = describe(fmu)
    assert text.splitlines()[0].startswith("hub_beam: rigid hub with one cantilevered beam")
    assert "5 generalized coordinates (10 continuous states)" in text
    assert "default experiment: 0 s to 5400 s" in text
    pitch_line = next(line for line in text.splitlines() if line.split()[:1] == ["pitch"])
    assert " rad " in pitch_line
    assert f"{math.radians(2.0):.6g} (2 deg)" in pitch_line
    rate_line = next(line for line in text.splitlines() if line.split()[:1] == ["pitch_rate"])
    assert "rad/s" in rate_line and "deg/s" in rate_line
    for section in ("States (10)", "Inputs (6)", "Outputs (", "Parameters ("):
        assert section in text
    for name in ("boom.P1", "Q_pitch", "boom.tip_y", "energy.jacobi", "orbit.period", "boom.frequency"):
        assert f"  {name} " in text


# --------------------------------------------------------------------------
# command line


def test_cli_reports_a_bad_config_path(tmp_path, capsys):
    missing = tmp_path / "no_such_config.yaml"
    assert main(["simulate", str(missing)]) == 1
    captured = capsys.readouterr()
    assert captured.err.startswith("orbiflex: error: ")
    assert str(missing) in captured.err
    assert "Traceback" not in captured.err
    assert main(["info", str(tmp_path / "no_such.fmu")]) == 1
    assert "no such FMU" in capsys.readouterr().err


def test_cli_reports_bad_assignments(fmu, capsys):
    assert main(["simulate", str(fmu), "--set", "pich=1deg", "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("orbiflex: error: ") and "'pich'" in err and "pitch" in err
    assert main(["simulate", str(fmu), "--set", "pitch:1deg", "--no-progress"]) == 1
    assert "expected NAME=VALUE" in capsys.readouterr().err


def test_cli_simulate_writes_csv_and_plot_and_summarizes(fmu, tmp_path, capsys):
    csv, png = tmp_path / "run.csv", tmp_path / "run.png"
    status = main(["simulate", str(fmu), "--orbits", str(SHORT), "--set", "pitch=3deg", "yaw=0.001",
                   "--output", str(csv), "--plot", str(png), "--no-progress"])
    assert status == 0
    out = capsys.readouterr().out
    assert "final attitude [deg]: pitch " in out
    assert "max |tip deflection|: " in out and "(boom.tip_" in out
    assert "Jacobi integral drift" in out
    assert f"wrote {csv}" in out and f"wrote {png}" in out
    table = np.genfromtxt(csv, delimiter=",", names=True, deletechars="")
    assert table["pitch"][0] == pytest.approx(math.radians(3.0), rel=1e-14)
    assert table["yaw"][0] == 0.001
    assert png.stat().st_size > 10_000


def test_cli_build_and_info(tmp_path, capsys):
    config = tmp_path / "cli_craft.yaml"
    config.write_text(HUB_BEAM_YAML, encoding="utf-8")
    output = tmp_path / "cli_craft.fmu"
    assert main(["build", str(config), "-o", str(output)]) == 0
    assert capsys.readouterr().out.strip() == str(output)
    assert output.stat().st_size > 0
    assert main(["info", str(output)]) == 0
    assert "pitch" in capsys.readouterr().out


def test_cli_equilibrium_prints_the_trim(fmu, monkeypatch, capsys):
    calls = []

    def find_equilibrium(fmu_path):
        calls.append(fmu_path)
        return {"attitude_deg": [0.74, -0.01, 0.0], "modal": {"boom.P1": -1.5e-3, "boom.Q1": 2e-6},
                "residual": 3e-12}

    monkeypatch.setitem(sys.modules, "orbiflex.control.equilibrium",
                        types.SimpleNamespace(find_equilibrium=find_equilibrium))
    assert main(["equilibrium", str(fmu)]) == 0
    out = capsys.readouterr().out
    assert calls == [Path(fmu)]
    assert "residual 3.000e-12" in out
    assert "pitch    +0.740000 deg" in out
    assert "boom.P1  -1.5 mm" in out


def test_python_dash_m_orbiflex(fmu, tmp_path):
    environment = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(REPO / "python_harness"), os.environ.get("PYTHONPATH", "")]))
    ok = subprocess.run([sys.executable, "-m", "orbiflex", "info", str(fmu)], capture_output=True, text=True,
                        env=environment, check=False)
    assert ok.returncode == 0, ok.stderr
    assert "generalized coordinates" in ok.stdout
    bad = subprocess.run([sys.executable, "-m", "orbiflex", "build", str(tmp_path / "missing.yaml")],
                         capture_output=True, text=True, env=environment, check=False)
    assert bad.returncode == 1
    assert bad.stderr.startswith("orbiflex: error: ") and "Traceback" not in bad.stderr


def test_every_error_is_an_orbiflex_error():
    assert issubclass(SimulationError, OrbiflexError)


def test_build_from_a_spacecraft_variant(tmp_path):
    """orbiflex.build takes a validated Spacecraft: its change reaches the FMU, its YAML ships in resources/."""
    import zipfile

    import orbiflex
    from orbiflex.config import Spacecraft
    from orbiflex.fmu.model_description import start_value

    craft = Spacecraft.from_yaml(REPO / "configs" / "insat2.yaml").with_body("solar_array", frequency=0.1)
    fmu = orbiflex.build(craft, tmp_path / "soft.fmu")
    description = load_model_description(fmu)
    assert start_value(description, "solar_array.frequency") == pytest.approx(0.1)
    with zipfile.ZipFile(fmu) as archive:
        shipped = archive.read("resources/insat2.yaml").decode("utf-8")
    (tmp_path / "shipped.yaml").write_text(shipped, encoding="utf-8")
    assert Spacecraft.from_yaml(tmp_path / "shipped.yaml") == craft
