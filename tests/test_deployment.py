"""Deployment and retrieval (issue: thermal deformation, slewing and deployment).

A deploying appendage keeps its full mass: the part not yet deployed is
stowed at its root, and its material slides out along its axis at the rate
l_dot, with the mode shapes stretched over the current length (Eq. 4.7). The
fast equations are checked against the Lagrangian of the material particles
differentiated by dual numbers, the angular momentum of the whole spacecraft
against its conservation in free space, and a deployment of zero extent
against the core without deployment."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from fmpy import simulate_fmu

from orbiflex.fmu import PlantFunction
from physics import check_tool, fmu_for, normalized_json

BASE = {
    "name": "deploying",
    "orbit": {"period": 5400.0, "eccentricity": 0.1},
    "initial": {"pitch": 5.0, "roll": -3.0, "yaw": 2.0, "pitch_rate": 0.02, "yaw_rate": -0.01},
    "bodies": [
        {"name": "hub", "kind": "rigid", "mass": 800.0, "inertia": [[900.0, 10.0, 0], [10.0, 700.0, -5.0], [0, -5.0, 500.0]],
         "cm": [0.05, -0.1, 0.0]},
        {"name": "pedal", "kind": "plate", "parent": "hub", "mass": 57.0, "length": 9.7, "width": 2.4,
         "frequency": 0.185, "modes": [2, 2], "attach": [0.0, 2.45, 0.1], "orientation": [10.0, -5.0, 90.0],
         "initial": {"H1_1": 0.02, "H2_1_rate": 0.01},
         "deploy": {"from_length": 3.0, "to_length": 9.7, "start": 50.0, "duration": 600.0, "rigid_below": 3.0}},
        {"name": "mast", "kind": "beam", "parent": "hub", "mass": 8.0, "length": 12.0, "frequency": 0.4, "modes": 2,
         "attach": [0.0, -2.0, 0.2], "orientation": [0.0, 10.0, -80.0], "initial": {"P1": 0.05, "Q2_rate": 0.002},
         "deploy": {"from_length": 12.0, "to_length": 4.0, "start": 0.0, "duration": 900.0, "profile": "sine_ramp"}},
    ],
}


def write(tmp_path, name, data):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("model", ["material", "thesis", "thesis_appendage", "thesis_flexible"])
def test_deployment_equations_match_the_lagrangian_of_the_material(model, tmp_path):
    data = yaml.safe_load(yaml.safe_dump(BASE))
    data["deployment_model"] = model  # "thesis" adds Eq. 4.6's (m'/m) dT/dq_dot to both paths
    for body in data["bodies"][1:]:  # deploying during the whole orbit the check samples
        body["deploy"].update(start=0.0, duration=6000.0)
    config = write(tmp_path, f"deploying_{model}", data)
    rows = check_tool("lagrangian", str(normalized_json(config, tmp_path)), "4")
    for row in rows:
        assert row["ok"] and row["mass_error"] < 1e-9 and row["force_error"] < 1e-9, row
    (row,) = check_tool("allocations", str(normalized_json(config, tmp_path)))
    assert row["allocations_per_evaluation"] == 0


def test_angular_momentum_is_conserved_in_free_space_while_deploying_and_retracting(tmp_path):
    data = yaml.safe_load(yaml.safe_dump(BASE))
    data["orbit"] = {"period": 1.0e12, "eccentricity": 0.0}  # gravity gradient and orbital rate vanish
    data["initial"] = {"pitch_rate": 0.5, "roll_rate": -0.3, "yaw_rate": 0.2}
    # the pedal at the thesis's constant rate: its start and stop are impulses (FMI time events)
    data["bodies"][1]["modes"] = [1, 1]  # keep the run short: the 3 m pedal's higher modes are stiff
    data["bodies"][1]["initial"] = {"H1_1": 0.02}
    data["bodies"][2]["modes"] = 1
    data["bodies"][2]["initial"] = {"P1": 0.05, "Q1_rate": 0.002}
    fmu = fmu_for(write(tmp_path, "free", data), tmp_path)
    names = ["angular_momentum.x", "angular_momentum.y", "angular_momentum.z", "pedal.deployed_length", "mast.deployed_length"]
    # the FMU's own CVODE, which meets the two impulses as FMI time events of its own (fmpy's ME loop meets sfu's
    # in test_cosimulation.py's references; here it would need an output every 0.05 s, as its CVode takes at most
    # 500 steps per output)
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=1000.0, relative_tolerance=1e-11,
                          output_interval=1.0, output=names)
    H = np.column_stack([result[n] for n in names[:3]])
    assert result["pedal.deployed_length"][-1] == pytest.approx(9.7) and result["mast.deployed_length"][-1] == pytest.approx(4.0)
    assert np.linalg.norm(H[0]) > 0
    assert np.max(np.linalg.norm(H - H[0], axis=1)) < 1e-7 * np.linalg.norm(H[0])


def test_angular_momentum_is_conserved_in_free_space_while_slewing(tmp_path):
    """A slew is driven from inside the spacecraft too: the hub's spin changes, the total does not."""
    data = yaml.safe_load(yaml.safe_dump(BASE))
    data["orbit"] = {"period": 1.0e12, "eccentricity": 0.0}
    data["initial"] = {"pitch_rate": 0.5}
    for body in data["bodies"][1:]:
        body.pop("deploy")
    data["bodies"][1]["modes"] = [1, 1]
    data["bodies"][1]["initial"] = {"H1_1": 0.02}
    data["bodies"][2]["slew"] = {"axis": "z", "profile": "sine_ramp", "angle": 90.0, "duration": 300.0}
    fmu = fmu_for(write(tmp_path, "slewing_free", data), tmp_path)
    names = ["angular_momentum.x", "angular_momentum.y", "angular_momentum.z"]
    result = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=400.0, relative_tolerance=1e-11,
                          output_interval=0.5, output=names)
    H = np.column_stack([result[n] for n in names])
    assert np.max(np.linalg.norm(H - H[0], axis=1)) < 1e-7 * np.linalg.norm(H[0])


def test_a_deployment_of_zero_extent_leaves_the_core_unchanged(tmp_path):
    data = yaml.safe_load(yaml.safe_dump(BASE))
    for body in data["bodies"][1:]:
        body.pop("deploy")
    base = fmu_for(write(tmp_path, "fixed", data), tmp_path)
    for body in data["bodies"][1:]:
        body["deploy"] = {"from_length": body["length"], "to_length": body["length"], "duration": 600.0}
    still = fmu_for(write(tmp_path, "still", data), tmp_path)
    rng = np.random.default_rng(9)
    with PlantFunction(base) as a, PlantFunction(still) as b:
        for sample in range(4):
            x = a.x0 + rng.uniform(-1, 1, a.nx) * 1e-2
            assert b.derivatives(x, t=100.0 * sample) == pytest.approx(a.derivatives(x, t=100.0 * sample), rel=1e-12, abs=1e-18)
