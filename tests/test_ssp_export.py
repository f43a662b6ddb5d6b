"""SSP 1.0 export of a closed loop (orbiflex.control.ssp): fmpy's SSP master runs it.

fmpy's master (fmpy.ssp.simulation.simulate_ssp) steps every component over a
communication step h with the inputs it had at the step's start and then passes
the outputs along (a Jacobi scheme, every connector starting at zero): the
torque acting over a step was computed from the attitude one step earlier. The
exported loop therefore converges to the continuous closed loop of
simulate_closed_loop at first order in h, which is what shows that the archive
connects what the loop connects, with the parameters it has.
"""
import zipfile

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd, read_ssv

from orbiflex.control import ControllerFmu, simulate_closed_loop
from orbiflex.control.ssp import PARAMETERS_RESOURCE, export_ssp
from orbiflex.errors import SimulationError
from orbiflex.fmu.build import REPO, build_fmu
from orbiflex.fmu.controllers import build_controller_fmu

ATTITUDE = ("pitch", "roll", "yaw")
T_END = 100.0   # s: about 0.7 of the insat2 FLT's closed-loop time constant 1/(600 n)


@pytest.fixture(scope="module")
def loop(tmp_path_factory):
    out = tmp_path_factory.mktemp("ssp")
    config = REPO / "configs" / "insat2.yaml"
    return build_fmu(config, out / "insat2.fmu"), build_controller_fmu(config, "flt", out / "insat2_flt.fmu"), out


def _final_attitude_error(result, reference):
    # A row of simulate_ssp's result holds the values at the end of the step that starts at its time.
    return max(abs(result[f"plant.{n}"][-1] - reference["states"][n][-1]) for n in ATTITUDE)


def test_the_archive_holds_the_fmus_and_validates_against_the_ssp_schema(loop):
    plant, controller, out = loop
    path = export_ssp(plant, ControllerFmu(controller), out / "loop.ssp", stop_time=T_END)
    names = zipfile.ZipFile(path).namelist()
    assert set(names) == {"SystemStructure.ssd", "resources/insat2.fmu", "resources/insat2_flt.fmu"}
    ssd = read_ssd(str(path), validate=True)
    connections = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    # Every flt input reads the plant output of its name; every torque drives the plant input of its name.
    flt_inputs = [c.name for e in ssd.system.elements if e.name == "flt" for c in e.connectors if c.kind == "input"]
    assert len(flt_inputs) == 18
    assert all(("plant", n, "flt", n) in connections for n in flt_inputs)
    assert {("flt", q, "plant", q) for q in ("Q_pitch", "Q_roll", "Q_yaw")} <= connections


def test_fmpy_runs_the_exported_loop_converging_at_first_order_to_the_closed_loop(loop):
    plant, controller, out = loop
    path = export_ssp(plant, ControllerFmu(controller), out / "converge.ssp", stop_time=T_END)
    reference = simulate_closed_loop(plant, ControllerFmu(controller), t_end=T_END)
    initial = np.radians(1.0)
    errors = [_final_attitude_error(simulate_ssp(str(path), stop_time=T_END, step_size=h), reference)
              for h in (0.25, 0.125)]
    # Measured 2.4e-6 and 1.1e-6 rad from a 1-deg start: a one-step delay, halving with the step.
    assert errors[0] < 2e-4 * initial
    assert 0.4 < errors[1] / errors[0] < 0.6


def test_the_parameter_set_carries_plant_and_controller_values(loop):
    plant, controller, out = loop
    gains = {f"kp.{n}": 2.0e-3 for n in ATTITUDE} | {f"kv.{n}": 9.0e-2 for n in ATTITUDE}
    start = {"pitch": np.radians(0.5), "solar_boom.P1": 0.01}
    path = export_ssp(plant, ControllerFmu(controller, parameters=gains), out / "parameters.ssp",
                      parameters=start, stop_time=T_END)
    values = {p.name: float(p.value) for p in read_ssv(str(path), resource=PARAMETERS_RESOURCE).parameters}
    assert values == pytest.approx({**{f"plant.{k}": v for k, v in start.items()},
                                    **{f"flt.{k}": v for k, v in gains.items()}}, rel=1e-15)
    reference = simulate_closed_loop(plant, ControllerFmu(controller, parameters=gains), t_end=T_END,
                                     parameters=start)
    parameter_set = read_ssv(str(path), resource=PARAMETERS_RESOURCE)
    errors = [_final_attitude_error(simulate_ssp(str(path), stop_time=T_END, step_size=h, parameter_set=parameter_set),
                                    reference) for h in (0.25, 0.125)]
    without = _final_attitude_error(simulate_ssp(str(path), stop_time=T_END, step_size=0.125), reference)
    # Measured 3.2e-5 and 1.6e-5 rad (the boom's 1-cm start drives the attitude); without the set 6e-4.
    assert 0.4 < errors[1] / errors[0] < 0.6
    assert without > 10 * errors[1]


def test_bad_exports_are_refused_and_leave_an_earlier_archive_intact(loop):
    plant, controller, out = loop
    path = export_ssp(plant, ControllerFmu(controller), out / "kept.ssp", stop_time=T_END)
    before = path.read_bytes()
    with pytest.raises(SimulationError, match="needs controller FMUs"):
        export_ssp(plant, lambda t, x, p: np.zeros(3), path)
    with pytest.raises(SimulationError, match="not an output"):
        export_ssp(plant, ControllerFmu(controller, connections={"pitch": "orbit.period"}), path)
    with pytest.raises(SimulationError, match="stop_time"):
        export_ssp(plant, ControllerFmu(controller), path, stop_time=float("nan"))
    with pytest.raises(SimulationError, match="pitch must be finite"):
        export_ssp(plant, ControllerFmu(controller), path, parameters={"pitch": float("inf")})
    assert path.read_bytes() == before


def test_orbiflex_control_exports_the_loop_it_runs(loop, tmp_path):
    from orbiflex.control.run import run_control

    _, _, out = loop
    path = tmp_path / "cli.ssp"
    run = run_control(REPO / "configs" / "insat2.yaml", "flt", orbits=T_END / 86164.1, fmu_dir=out,
                      export_ssp=path)
    ssd = read_ssd(str(path))
    assert {e.name for e in ssd.system.elements} == {"plant", "flt"}
    result = simulate_ssp(str(path), stop_time=T_END, step_size=0.125)
    assert max(abs(result[f"plant.{n}"][-1] - run.result["states"][n][-1]) for n in ATTITUDE) < 2e-4 * np.radians(1)
    with pytest.raises(SimulationError, match="python-control"):
        run_control(REPO / "configs" / "insat2.yaml", "lqr", orbits=0.001, fmu_dir=out, export_ssp=path)
