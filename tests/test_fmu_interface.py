"""The FMI 2.0 boundary: validation, tunable parameters, FMU state, and
errors that come back as fmi2Error with a message instead of a crash."""
from __future__ import annotations

import ctypes
import json
import re
import zipfile

import numpy as np
import pytest
import yaml
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from orbiflex.errors import SimulationError
from orbiflex.fmu import PlantFunction
from physics import DATA, fmu_for, libration_frequencies, linearize


@pytest.fixture(scope="module")
def tree_fmu():
    return fmu_for(DATA / "general_tree.yaml")


def instantiate(fmu_path, tmp_path):
    md = read_model_description(str(fmu_path))
    unzip = extract(str(fmu_path), unzipdir=str(tmp_path / "unzip"))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.modelExchange.modelIdentifier,
                     instanceName="t")
    return md, fmu


def test_model_description_validates(tree_fmu):
    assert validate_fmu(str(tree_fmu)) == []


def test_a_parameter_set_before_initialization_takes_effect():
    fmu = fmu_for(DATA / "beam_on_heavy_hub.yaml")
    with PlantFunction(fmu) as plant:
        base = libration_frequencies(linearize(plant, np.zeros(plant.nx)))
    with PlantFunction(fmu, parameters={"boom.EI_z": 4 * 9000.0}) as plant:
        stiff = libration_frequencies(linearize(plant, np.zeros(plant.nx)))
    omega = 1.875104068712**2 * np.sqrt(9000.0 / (10.0 * 20.0**3))
    assert np.min(np.abs(base / omega - 1)) < 1e-3
    assert np.min(np.abs(stiff / (2 * omega) - 1)) < 1e-3  # bending along Y uses EI_z


@pytest.mark.parametrize("attitude", ["euler", "quaternion"])
def test_fmu_state_round_trip_and_serialization(tree_fmu, attitude, tmp_path):
    if attitude == "quaternion":  # the same tree, states quaternion.w/x/y/z and omega.x/y/z
        config = yaml.safe_load((DATA / "general_tree.yaml").read_text())
        (tmp_path / "tree_quaternion.yaml").write_text(yaml.safe_dump({**config, "attitude": "quaternion"}))
        tree_fmu = fmu_for(tmp_path / "tree_quaternion.yaml", tmp_path)
    md, fmu = instantiate(tree_fmu, tmp_path)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    nx = md.numberOfContinuousStates
    x = (ctypes.c_double * nx)()
    dx = (ctypes.c_double * nx)()
    fmu.getContinuousStates(x, nx)
    fmu.setTime(123.0)
    fmu.getDerivatives(dx, nx)
    before = np.array(dx[:])
    state = fmu.getFMUstate()
    blob = fmu.serializeFMUstate(state)
    x[0] += 0.3
    fmu.setTime(500.0)
    fmu.setContinuousStates(x, nx)
    fmu.getDerivatives(dx, nx)
    assert not np.allclose(np.array(dx[:]), before)
    fmu.setFMUstate(fmu.deSerializeFMUstate(blob))
    fmu.getDerivatives(dx, nx)
    assert np.array(dx[:]) == pytest.approx(before, rel=0, abs=0)
    fmu.freeFMUstate(state)
    fmu.terminate()
    fmu.freeInstance()


def test_two_instances_do_not_share_state(tree_fmu):
    with PlantFunction(tree_fmu) as a, PlantFunction(tree_fmu, parameters={"tipmass.mass": 50.0}) as b:
        x = a.x0.copy()
        x[0] = 0.2
        da1 = a.derivatives(x, t=10.0)
        db = b.derivatives(x, t=10.0)
        da2 = a.derivatives(x, t=10.0)
        assert np.array_equal(da1, da2)
        assert not np.allclose(da1, db)


def test_bad_values_and_references_return_errors(tree_fmu):
    with PlantFunction(tree_fmu) as plant:
        fmu = plant._fmu
        with pytest.raises(Exception):
            fmu.setReal([plant.vr("Q_pitch")], [float("nan")])
        with pytest.raises(Exception):
            fmu.getReal([100000])
        with pytest.raises(Exception):
            fmu.setReal([plant.vr("tipmass.mass")], [-5.0])  # parameters are not settable in continuous time
        with pytest.raises(Exception):
            fmu.setReal([plant.vr("energy.kinetic")], [1.0])
        # still alive and consistent after the refused calls
        out = "\n".join(plant._messages)   # what the FMU logged for the refused calls
        assert np.all(np.isfinite(plant.derivatives(plant.x0)))
    assert "Q_pitch must be finite" in out
    assert "value reference 100000 does not exist" in out
    assert "energy.kinetic (output) cannot be set" in out


def test_a_non_physical_parameter_fails_initialization_cleanly(tree_fmu):
    with pytest.raises(SimulationError, match=re.escape("tipmass.mass must be > 0 (got -270)")):
        PlantFunction(tree_fmu, parameters={"tipmass.mass": -270.0})


def test_instantiation_with_a_bad_spacecraft_fails_cleanly(tree_fmu, tmp_path):
    bad = tmp_path / "bad.fmu"
    with zipfile.ZipFile(tree_fmu) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "resources/spacecraft.json":
                cfg = json.loads(data)
                cfg["bodies"][1]["parent"] = "nowhere"
                data = json.dumps(cfg).encode()
            dst.writestr(item, data)
    with pytest.raises(SimulationError, match=re.escape("boom.parent names no body (got nowhere)")):
        PlantFunction(bad)   # fmi2Instantiate returns NULL; its logged message becomes the error


def test_the_benchmark_reference_oscillator_is_an_fmu_of_x_dd_equal_minus_omega_squared_x(tmp_path):
    """The trivial FMU of ``python -m orbiflex.benchmark``: a valid 2-state FMU through the same
    FMI layer, whose derivatives are (v, -omega^2 x) at the state the importer sets."""
    from orbiflex.benchmark import MeInstance, build_oscillator_fmu

    fmu = build_oscillator_fmu(tmp_path / "oscillator.fmu", omega=2.5)
    assert validate_fmu(str(fmu)) == []
    instance = MeInstance(fmu)
    try:
        assert instance.nx == 2 and list(instance.x0) == [1.0, 0.0]
        assert list(instance.derivatives([0.3, -0.7])) == [-0.7, -2.5 ** 2 * 0.3]
    finally:
        instance.close()


def test_reuse_keeps_an_fmu_of_the_same_content_and_rebuilds_any_other(tmp_path):
    """``build_fmu(..., reuse=True)`` (what ``orbiflex control`` builds with) keeps an FMU packaged from
    the same content, and packages a new one when the configuration or the controller differs."""
    from orbiflex.fmu import build_controller_fmu, build_fmu
    from orbiflex.fmu.build import REPO

    config, other = REPO / "configs" / "rigid_satellite.yaml", REPO / "configs" / "insat2.yaml"
    plant = build_fmu(config, tmp_path / "plant.fmu")
    built = plant.stat().st_ino
    assert build_fmu(config, plant, reuse=True).stat().st_ino == built              # kept
    assert build_fmu(config, plant).stat().st_ino != built                          # reuse off: packaged again
    built = plant.stat().st_ino
    assert build_fmu(other, plant, reuse=True).stat().st_ino != built               # another spacecraft
    assert read_model_description(str(plant)).modelName == read_model_description(
        str(build_fmu(other, tmp_path / "insat2.fmu"))).modelName

    controller = build_controller_fmu(config, "flt", tmp_path / "flt.fmu", parameters={"kp.pitch": 1e-4}, reuse=True)
    built = controller.stat().st_ino
    assert build_controller_fmu(config, "flt", controller, parameters={"kp.pitch": 1e-4},
                                reuse=True).stat().st_ino == built
    assert build_controller_fmu(config, "flt", controller, parameters={"kp.pitch": 2e-4},
                                reuse=True).stat().st_ino != built                  # another gain
    with zipfile.ZipFile(controller) as z:
        assert json.loads(z.read("resources/controller.json"))["parameters"]["kp.pitch"] == 2e-4
