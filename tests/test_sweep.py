"""Co-design sweeps (orbiflex.sweep): metrics against the FLT's closed form on a rigid body,
Dask and serial runs agreeing row for row, resuming, failed points, spec changes and bad specs."""
from __future__ import annotations

import csv
import math
import shutil

import numpy as np
import pytest
import yaml
from scipy.integrate import simpson
from scipy.optimize import brentq

from orbiflex.cli import main
from orbiflex.control.closed_loop import reduced_dynamics
from orbiflex.control.designs import gains_from_orbit_units
from orbiflex.errors import ConfigError
from orbiflex.fmu import PlantFunction
from orbiflex.sweep import SweepError, load_sweep_spec, run_sweep
from physics import CONFIGS

E0 = math.radians(1.0)            # INSAT II's initial error in every axis (configs/insat2.yaml)
BAND = 0.02                       # settling band, relative to E0
KP_BARS = [36e4, 64e4]            # thesis gains (orbit-rate units, §5.2)
INERTIAS_XX = [718.0, 1000.0]     # kg m^2: Table 5-1's pitch inertia and a heavier one
TORQUES = ("Q_pitch", "Q_roll", "Q_yaw")


def _spec(directory, *, inertias=INERTIAS_XX, **changes):
    """Write a 2 x 2 FLT sweep on the rigid INSAT II main body into ``directory``; return its path."""
    config = yaml.safe_load((CONFIGS / "insat2.yaml").read_text())
    config["bodies"] = config["bodies"][:1]
    config["name"] = "insat2_rigid"
    (directory / "insat2_rigid.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    spec = {
        "description": "rigid INSAT II, FLT",
        "config": "insat2_rigid.yaml",
        "duration_orbits": 0.003,                      # 258 s: the 2 % band is reached by 134 s
        "controller": {"type": "flt", "kp_bar": 1.0e5, "kv_bar": "critical"},
        "grid": {"controller.kp_bar": KP_BARS, "plant.main_body.inertia.xx": list(inertias)},
        "metrics": {"settling": {"relative": BAND}},
        "solver": {"method": "LSODA", "rtol": 1e-10},
        **changes,
    }
    path = directory / "sweep.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory):
    """The 2 x 2 sweep, run once without Dask."""
    directory = tmp_path_factory.mktemp("sweep")
    spec = _spec(directory)
    return spec, run_sweep(spec, out_dir=directory / "out", serial=True, progress=False)


def _csv_rows(path):
    with path.open(newline="") as stream:
        return list(csv.DictReader(stream))


def _closed_form_effort(fmu, parameters, w, t_end, samples=2001):
    """Integral of |M~ v + F~| over [0, t_end] with every angle on e0 (1 + w t) exp(-w t)."""
    t = np.linspace(0.0, t_end, samples)
    e = E0 * (1 + w * t) * np.exp(-w * t)
    e_dot = -E0 * w**2 * t * np.exp(-w * t)
    v = E0 * w**2 * (w * t - 1) * np.exp(-w * t)
    norms = []
    with PlantFunction(fmu, parameters=parameters) as plant:
        for k in range(samples):
            M, F = reduced_dynamics(plant, t[k], np.concatenate([np.full(3, e[k]), np.full(3, e_dot[k])]))
            norms.append(np.linalg.norm(M @ np.full(3, v[k]) + F))
    return simpson(norms, x=t)


def test_metrics_match_the_critically_damped_closed_form(serial_run):
    """FLT on a rigid body: e(t) = e0 (1 + w t) exp(-w t), w = sqrt(kp) (Eqs. 5.4, 5.5), in every
    axis, so the 2 % settling time solves (1 + x) exp(-x) = 0.02 with x = w t; the torque
    Q = M~ v + F~ peaks at t = 0, where v = -kp e0 (M~ of the point's I_xx, F~ ~1e-6 of M~ v), and
    its integral (the control effort) has a closed form too."""
    spec, report = serial_run
    assert report.computed == 4 and [row["status"] for row in report.rows] == ["ok"] * 4
    fmu = report.directory / "insat2_rigid.fmu"
    x_settle = brentq(lambda x: (1 + x) * math.exp(-x) - BAND, 1.0, 20.0)
    for row in report.rows:
        parameters = {"main_body.inertia.xx": row["plant.main_body.inertia.xx"]}
        with PlantFunction(fmu, parameters=parameters) as plant:
            period = plant.get(["orbit.period"])[0]
            M, F = reduced_dynamics(plant, 0.0, plant.x0)
        kp, _ = gains_from_orbit_units(row["controller.kp_bar"], 0.0, 2 * math.pi / period)
        w = math.sqrt(kp)
        t_end = 0.003 * period
        assert row["settling time [s]"] == pytest.approx(x_settle / w, rel=1e-4)
        assert row["final error [deg]"] == pytest.approx(1.0 * (1 + w * t_end) * math.exp(-w * t_end), rel=1e-5)
        initial = M @ np.full(3, -kp * E0) + F
        for name, value in zip(TORQUES, initial):
            assert row[f"peak |{name}| [N.m]"] == pytest.approx(abs(value), rel=1e-9), name
        assert row["peak |Q| [N.m]"] == pytest.approx(np.linalg.norm(initial), rel=1e-9)
        # The control effort, integral of |Q| dt: Q = M~ v + F~ along the closed-form trajectory,
        # v = e_dd = e0 w^2 (w t - 1) exp(-w t), integrated on a fine grid (Simpson). The metric
        # integrates on the solver's output times (steps of seconds here), and the corner of |Q|
        # where v changes sign (w t = 1) makes any rule O(h^2) there: ~1e-4 observed.
        assert row["control effort [N.m.s]"] == pytest.approx(_closed_form_effort(fmu, parameters, w, t_end),
                                                             rel=1e-3)
        assert M[0, 0] == pytest.approx(parameters["main_body.inertia.xx"], rel=1e-3)   # the swept I_xx
    table = report.table.read_text()
    assert table.count("| ok |") == 4 and report.plot.stat().st_size > 0
    assert len(_csv_rows(report.results)) == 4


def test_dask_local_cluster_gives_the_serial_rows(serial_run, tmp_path):
    spec, report = serial_run
    parallel = run_sweep(spec, out_dir=tmp_path / "dask", workers=2, progress=False)
    assert parallel.computed == 4
    assert parallel.results.read_text() == report.results.read_text()


def test_rerun_computes_only_the_missing_point(serial_run, tmp_path):
    spec, report = serial_run
    directory = tmp_path / "resume"
    shutil.copytree(report.directory, directory)
    rows = _csv_rows(directory / "results.csv")
    with (directory / "results.csv").open("w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows[:2] + rows[3:])
    fmu = directory / "insat2_rigid.fmu"
    built = fmu.stat().st_ino
    again = run_sweep(spec, out_dir=directory, serial=True, progress=False)
    assert again.computed == 1
    assert (directory / "results.csv").read_text() == report.results.read_text()
    assert run_sweep(spec, out_dir=directory, serial=True, progress=False).computed == 0
    assert fmu.stat().st_ino == built   # the same content: the FMU is kept, not packaged again


def test_a_directory_without_results_gets_the_fmu_of_the_new_configuration(serial_run, tmp_path):
    """With results.csv gone nothing refuses a changed configuration of the same name: the FMU an
    earlier run left is replaced (its content differs), and the points run on the new one."""
    spec, report = serial_run
    directory = tmp_path / "reused"
    shutil.copytree(report.directory, directory)
    (directory / "results.csv").unlink()
    built = (directory / "insat2_rigid.fmu").stat().st_ino
    changed = tmp_path / "changed"
    changed.mkdir()
    spec = _spec(changed)
    config = yaml.safe_load((changed / "insat2_rigid.yaml").read_text())
    config["initial"]["pitch"] = 2.0   # deg
    (changed / "insat2_rigid.yaml").write_text(yaml.safe_dump(config, sort_keys=False))
    rerun = run_sweep(spec, out_dir=directory, serial=True, progress=False)
    assert rerun.computed == 4 and (directory / "insat2_rigid.fmu").stat().st_ino != built
    with PlantFunction(directory / "insat2_rigid.fmu") as plant:
        assert plant.get(["pitch"])[0] == pytest.approx(math.radians(2.0), rel=1e-15)
    assert rerun.rows[0]["final error [deg]"] != report.rows[0]["final error [deg]"]


def test_a_failed_point_is_kept_with_its_error_and_retried(tmp_path):
    """I_xx = 5000 kg m^2 > I_yy + I_zz = 3770 violates the triangle inequality: the FMU refuses it."""
    spec = _spec(tmp_path, inertias=[718.0, 5000.0])
    report = run_sweep(spec, out_dir=tmp_path / "out", serial=True, progress=False)
    status = {(row["controller.kp_bar"], row["plant.main_body.inertia.xx"]): row["status"] for row in report.rows}
    assert status == {(kp, xx): "ok" if xx == 718.0 else "failed" for kp in KP_BARS for xx in (718.0, 5000.0)}
    failed = report.failed[0]
    assert "fmi2ExitInitializationMode" in failed["error"] and math.isnan(failed["peak |Q| [N.m]"])
    assert len(_csv_rows(report.results)) == 4
    assert run_sweep(spec, out_dir=tmp_path / "out", serial=True, progress=False).computed == 2
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--serial", "--no-progress"]) == 1


def test_a_changed_spec_is_refused_and_a_longer_axis_only_adds_points(serial_run, tmp_path):
    spec, report = serial_run
    directory = tmp_path / "changed"
    shutil.copytree(report.directory, directory)
    (tmp_path / "longer").mkdir()
    longer = _spec(tmp_path / "longer", inertias=[*INERTIAS_XX, 1500.0])
    assert run_sweep(longer, out_dir=directory, serial=True, progress=False).computed == 2
    changed = _spec(tmp_path, inertias=[*INERTIAS_XX, 1500.0], duration_orbits=0.004)
    with pytest.raises(SweepError, match=r"different sweep spec \(duration_orbits 0.003 -> 0.004\)"):
        run_sweep(changed, out_dir=directory, serial=True, progress=False)


@pytest.mark.parametrize("change, field, message", [
    ({"grid": {"plant.main_body.inertia.x": [1.0]}}, "grid.plant.main_body.inertia.x",
     "did you mean .*main_body.inertia.xx"),
    ({"grid": {"controller.kp_bar": []}}, "grid.controller.kp_bar", "non-empty list"),
    ({"grid": {"controller.kp_bar": [float("nan")]}}, r"grid.controller.kp_bar\[0\]", "must be finite"),
    ({"grid": {"controller.kp_bar": [1.0, 1.0]}}, "grid.controller.kp_bar", "twice"),
    ({"grid": {"plant.main_body.inertia.xx": ["1deg"]}}, r"grid.plant.main_body.inertia.xx\[0\]", "kg.m2"),
    ({"grid": {"controller.kpbar": [1.0]}}, "grid.controller.kpbar", "did you mean .kp_bar."),
    ({"controller": {"type": "pid"}}, "controller.type", "flt, lqr"),
    ({"duration_orbits": -1.0}, "duration_orbits", "must be > 0"),
    ({"metrics": {"settling": {"relative": 0.02}, "pointing_at_orbits": 0.001}}, "metrics.pointing_at_orbits",
     "pointing block"),
    ({"metric": {}}, "metric", "did you mean 'metrics'"),
])
def test_bad_specs_are_refused_naming_file_field_and_value(tmp_path, change, field, message):
    spec = _spec(tmp_path, **change)
    with pytest.raises(ConfigError, match=f"sweep.yaml: {field} .*{message}"):
        run_sweep(spec, out_dir=tmp_path / "out", serial=True, progress=False)


def test_shipped_sweep_specs_are_valid():
    for path in sorted((CONFIGS / "sweeps").glob("*.yaml")):
        assert load_sweep_spec(path).points(), path
