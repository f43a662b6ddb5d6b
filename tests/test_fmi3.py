"""FMI 3.0 (issue 8, item 3): the same core and variable table as FMI 2, Model Exchange and
Co-Simulation in one FMU (fmu_src/fmi3_api.cpp). fmpy loads, validates and simulates the FMI 3
FMUs of fel, pmc, sfu (with its deployment's time events) and insat2, and the insat2 + flt
closed loop runs as a co-simulation of two FMI 3 FMUs; all agree with the FMI 2 Model Exchange
reference to <= 1e-6 rad and m."""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from orbiflex.fmu import build
from orbiflex.control import ControllerFmu, simulate_closed_loop
from orbiflex.fmu import build_controller_fmu

CONFIGS = build.REPO / "configs"
#: How long each spacecraft runs: sfu past the end of its deployment at 600 s (a time event).
WINDOWS = {"fel": 100.0, "pmc": 600.0, "sfu": 700.0, "insat2": 600.0}
RTOL = 1e-10


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    directory = tmp_path_factory.mktemp("fmi3")
    out = {}
    for name in WINDOWS:
        for version in (2, 3):
            out[name, version] = build.build_fmu(CONFIGS / f"{name}.yaml", directory / f"{name}{version}.fmu",
                                                 fmi_version=version)
    for version in (2, 3):
        out["insat2_flt", version] = build_controller_fmu(CONFIGS / "insat2.yaml", "flt",
                                                          directory / f"insat2_flt{version}.fmu", fmi_version=version)
    return out


def test_fmi3_fmus_pass_fmpy_validate(fmus):
    for (name, version), path in fmus.items():
        if version == 3:
            assert validate_fmu(str(path)) == [], name


def test_fmi3_model_description_is_the_fmi2_table(fmus):
    """One variable table: the same names, value references, causalities and token."""
    for name in (*WINDOWS, "insat2_flt"):
        md2, md3 = (read_model_description(str(fmus[name, v])) for v in (2, 3))
        assert md3.fmiVersion == "3.0" and md3.instantiationToken == md2.guid
        assert md3.modelExchange is not None and md3.coSimulation is not None
        assert [(v.name, v.valueReference, v.causality, v.variability) for v in md3.modelVariables] == \
               [(v.name, v.valueReference, v.causality, v.variability) for v in md2.modelVariables]
        assert all(v.type == "Float64" for v in md3.modelVariables)
        assert len(md3.derivatives) == len(md2.derivatives) > 0 or name == "insat2_flt"


def _states(md) -> list[str]:
    """The continuous states' names (the variables a derivative refers to)."""
    return [v.derivative.name for v in md.modelVariables if v.derivative is not None]


@pytest.mark.parametrize("name", list(WINDOWS))
def test_fmi3_model_exchange_and_co_simulation_agree_with_fmi2(fmus, name):
    md = read_model_description(str(fmus[name, 2]))
    states = _states(md)
    window = WINDOWS[name]
    interval = window / math.ceil(window / min(float(md.defaultExperiment.stepSize), 10.0))   # divides the window
    kw = dict(stop_time=window, output_interval=interval,
              relative_tolerance=RTOL, output=states, record_events=False)
    reference = simulate_fmu(str(fmus[name, 2]), fmi_type="ModelExchange", solver="CVode", **kw)
    me = simulate_fmu(str(fmus[name, 3]), fmi_type="ModelExchange", solver="CVode", **kw)
    cs = simulate_fmu(str(fmus[name, 3]), fmi_type="CoSimulation", **kw)
    for run in (me, cs):
        assert run["time"][-1] == pytest.approx(WINDOWS[name]) and len(run) == len(reference)
        worst = max(np.abs(run[s] - reference[s]).max() for s in states if not s.endswith("_rate"))
        assert worst <= 1e-6, f"{name}: {worst:.2e} rad or m"


def _cs_loop(plant_path, controller_path, *, t_end, step):
    """A fixed-step co-simulation master: at each communication point the controller reads the
    plant's outputs it names, the plant its torques, both held over the step."""
    units = []
    for path in (plant_path, controller_path):
        md = read_model_description(str(path))
        fmu = FMU3Slave(guid=md.instantiationToken, unzipDirectory=extract(str(path)),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=path.stem)
        fmu.instantiate()
        fmu.enterInitializationMode(tolerance=RTOL, startTime=0.0)
        fmu.exitInitializationMode()
        units.append((md, fmu, {v.name: v.valueReference for v in md.modelVariables}))
    (pmd, plant, pvr), (cmd, controller, cvr) = units
    wires_in = [v.name for v in cmd.modelVariables if v.causality == "input"]        # plant -> controller
    wires_out = [v.name for v in cmd.modelVariables if v.causality == "output"]      # controller -> plant
    states = _states(pmd)
    t, rows = 0.0, []
    while True:
        rows.append(plant.getFloat64([pvr[s] for s in states]))
        if t >= t_end - 1e-9:
            break
        controller.setFloat64([cvr[n] for n in wires_in], plant.getFloat64([pvr[n] for n in wires_in]))
        plant.setFloat64([pvr[n] for n in wires_out], controller.getFloat64([cvr[n] for n in wires_out]))
        plant.doStep(t, step)
        controller.doStep(t, step)
        t += step
    for _, fmu, _ in units:
        fmu.terminate()
        fmu.freeInstance()
    return states, np.array(rows)


def test_fmi3_closed_loop_insat2_flt_co_simulation_agrees_with_fmi2(fmus):
    """insat2 + flt as two FMI 3 Co-Simulation FMUs against the FMI 2 Model Exchange loop with the
    controller sampled at the same communication points (zero-order hold)."""
    step, t_end = 1.0, 200.0
    states, cs = _cs_loop(fmus["insat2", 3], fmus["insat2_flt", 3], t_end=t_end, step=step)
    reference = simulate_closed_loop(fmus["insat2", 2], ControllerFmu(fmus["insat2_flt", 2]), t_end=t_end,
                                     rtol=RTOL, sample_time=step)
    for i, name in enumerate(states):
        if name.endswith("_rate"):
            continue
        ref = np.interp(np.arange(len(cs)) * step, reference["time"], reference["states"][name])
        assert np.abs(cs[:, i] - ref).max() <= 1e-6, name
    assert abs(cs[-1, 0]) < 0.5 * math.radians(1.0)   # the controller acts: pitch leaves its 1 deg start
