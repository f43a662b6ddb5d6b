"""The environment beyond gravity gradient (issue 12): solar radiation
pressure with the Earth's cylindrical shadow and aerodynamic drag, as
distributed loads on the surfaces the bodies declare.

* the fast generalized forces (every coordinate, the modal ones too) against
  the virtual work of the load spread over the material points, by central
  differences in the speeds (tests/cpp/check_main.cpp ``loads``);
* a flat facet and a plate at a known incidence against the closed-form
  force and torque (the srp_torque and drag_torque outputs);
* eclipse entry and exit against the cylindrical shadow's geometry;
* directional derivatives and allocations with the environment on;
* defaults unchanged, bad input refused.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from fmpy import read_model_description

from orbiflex.config.model import Spacecraft
from orbiflex.config.reading import parse_config_text
from orbiflex.errors import ConfigError
from orbiflex.fmu import PlantFunction
from physics import CONFIGS, DATA, check_tool, fmu_for, normalized_json

TREE = DATA / "environment_tree.yaml"
MU, RE = 3.986004418e14, 6378.137e3
P_SUN = 4.56e-6


def write(tmp_path, name, data):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("density", ["exponential", 3e-11], ids=["exponential", "constant"])
def test_generalized_forces_equal_the_virtual_work_of_the_distributed_load(density, tmp_path):
    data = parse_config_text(TREE.read_text(), str(TREE))
    data["environment"]["density"] = density
    rows = check_tool("loads", str(normalized_json(write(tmp_path, "tree", data), tmp_path)), "4")
    assert any(not row["eclipse"] for row in rows)  # the solar part is exercised
    for row in rows:
        assert row["largest"] > 0
        assert row["force_error"] < 1e-9, row
        assert row["torque_error"] < 1e-9, row


def test_equations_with_the_environment_allocate_nothing_and_differentiate(tmp_path):
    path = str(normalized_json(TREE, tmp_path))
    (row,) = check_tool("allocations", path)
    assert row["allocations_per_evaluation"] == 0
    for row in check_tool("jacobian", path, "2"):
        assert row["ok"]
        assert row["max_error"] < 1e-6, row


def facet_spacecraft(*, normal, position, coefficients, drag_density=None, node=0.0):
    """A rigid cube-like body with one facet in a circular orbit, the sun in the orbit plane at ``node`` deg."""
    environment = {"solar_pressure": drag_density is None, "drag": drag_density is not None}
    if drag_density is not None:
        environment["density"] = drag_density
    return {"name": "facet", "orbit": {"period": 5600.0, "ascending_node": node},
            "initial": {"pitch": 20.0, "roll": -15.0, "yaw": 35.0},
            "environment": environment,
            "bodies": [{"name": "hub", "kind": "rigid", "mass": 500.0,
                        "inertia": [[300, 0, 0], [0, 400, 0], [0, 0, 350]], "cm": [0.2, -0.1, 0.3],
                        "surface": {**coefficients, "drag_coefficient": 2.2,
                                    "facets": [{"area": 2.0, "normal": normal, "position": position}]}}]}


def attitude_matrix(pitch, roll, yaw):
    def rx(a): return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    def ry(a): return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])
    def rz(a): return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    return rx(pitch) @ rz(roll) @ ry(yaw)


def test_a_flat_facet_at_a_known_incidence_has_the_closed_form_force_and_torque(tmp_path):
    """F = -P A cos t [(1 - c_s) s + 2 (c_s cos t + c_d / 3) n] at the facet, torque (r - r_cm) x F,
    with s the sun as the body sees it (the hub.sun outputs, Eq. 2.8)."""
    coefficients = {"absorbed": 0.3, "specular": 0.5, "diffuse": 0.2}
    normal = [0.0, 0.6, 0.8]
    position = np.array([0.5, 1.0, -0.4])
    data = facet_spacecraft(normal=normal, position=position.tolist(), coefficients=coefficients, node=100.0)
    with PlantFunction(fmu_for(write(tmp_path, "facet", data), tmp_path)) as plant:
        checked = 0
        for t in np.linspace(0.0, 5600.0, 29):
            plant.derivatives(plant.x0, t=t)
            s = plant.get(["hub.sun.x", "hub.sun.y", "hub.sun.z"])
            eclipse, = plant.get(["environment.eclipse"])
            torque = plant.get(["srp_torque.x", "srp_torque.y", "srp_torque.z"])
            n = np.array(normal)
            cos_t = n @ s
            expected = np.zeros(3)
            if cos_t > 0 and not eclipse:
                force = -P_SUN * 2.0 * cos_t * ((1 - 0.5) * s + 2 * (0.5 * cos_t + 0.2 / 3) * n)
                expected = np.cross(position - np.array([0.2, -0.1, 0.3]), force)
                checked += 1
            assert torque == pytest.approx(expected, abs=1e-12 * P_SUN), t
    assert checked >= 5


def test_a_plate_facing_the_flow_has_the_closed_form_drag(tmp_path):
    """A plate appendage: F = -1/2 rho C_D l w |n . v| v at its centre (undeformed), v = r theta_dot Z_s
    in a circular orbit (a from the period), less the co-rotating air omega_E r Z_s."""
    rho, cd = 2e-11, 2.2
    data = {"name": "sail", "orbit": {"period": 5600.0},
            "initial": {"pitch": 25.0, "roll": 10.0, "yaw": -20.0},
            "environment": {"drag": True, "density": rho, "co_rotation": True},
            "bodies": [{"name": "hub", "kind": "rigid", "mass": 500.0, "inertia": [[300, 0, 0], [0, 400, 0], [0, 0, 350]]},
                       {"name": "sail", "kind": "plate", "parent": "hub", "mass": 10.0, "length": 6.0, "width": 2.0,
                        "frequency": 0.5, "modes": [1, 1], "attach": [1.0, 0.0, 0.0], "orientation": [0, 30, 40],
                        "surface": {"drag_coefficient": cd}}]}
    with PlantFunction(fmu_for(write(tmp_path, "sail", data), tmp_path)) as plant:
        plant.derivatives(plant.x0, t=0.0)
        torque = plant.get(["drag_torque.x", "drag_torque.y", "drag_torque.z"])
        density, altitude = plant.get(["environment.density", "environment.altitude"])
        cm = plant.get(["cm_shift.x", "cm_shift.y", "cm_shift.z"])
    a = (MU * 5600.0**2 / (4 * math.pi**2)) ** (1 / 3)
    assert altitude == pytest.approx(a - RE, rel=1e-12)
    assert density == rho
    C = attitude_matrix(*np.radians([25.0, 10.0, -20.0]))  # F_c -> F_s
    v = C.T @ np.array([0.0, 0.0, a * 2 * math.pi / 5600.0 - 7.2921159e-5 * a])
    def rot(axis, angle):
        c, s = math.cos(angle), math.sin(angle)
        return {"x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
                "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]
    R = rot("z", math.radians(40)) @ rot("y", math.radians(30)) @ rot("x", 0.0)  # Eq. 2.30a
    n = R[:, 2]
    force = -0.5 * rho * cd * 12.0 * abs(n @ v) * v
    centre = np.array([1.0, 0.0, 0.0]) + R @ np.array([3.0, 0.0, 0.0])
    system_cm = (10.0 * centre) / 510.0 + cm  # undeformed cm (hub cm at 0) plus its shift (zero here)
    expected = np.cross(centre - system_cm, force)
    assert torque == pytest.approx(expected, rel=1e-10, abs=1e-14 * np.abs(expected).max())


def test_eclipse_entry_and_exit_follow_the_cylindrical_shadow(tmp_path):
    """Circular orbit in the ecliptic (i = 0), the sun at rho from the node: s . Y_s = cos(u - rho), the
    shadow is u - rho in (pi - beta, pi + beta), sin beta = R_E / r; entry and exit to 1e-6 s."""
    rho, period = 40.0, 5600.0
    data = facet_spacecraft(normal=[1.0, 0.0, 0.0], position=[0.0, 0.0, 0.0],
                            coefficients={"absorbed": 1.0}, node=rho)
    n = 2 * math.pi / period
    r = (MU * period**2 / (4 * math.pi**2)) ** (1 / 3)
    beta = math.asin(RE / r)
    entry = (math.radians(rho) + math.pi - beta) / n
    exit_ = (math.radians(rho) + math.pi + beta) / n
    with PlantFunction(fmu_for(write(tmp_path, "shadow", data), tmp_path)) as plant:
        def eclipse(t):
            plant.derivatives(plant.x0, t=t)
            return plant.get(["environment.eclipse"])[0]
        assert [eclipse(entry - 1e-6), eclipse(entry + 1e-6)] == [0.0, 1.0]
        assert [eclipse(exit_ - 1e-6), eclipse(exit_ + 1e-6)] == [1.0, 0.0]
        times = np.linspace(0, period, 561)
        flags = np.array([eclipse(t) for t in times])
        fraction = flags.mean()
    assert fraction == pytest.approx(2 * beta / (2 * math.pi), abs=2 / 561)


def test_defaults_leave_the_thesis_models_unchanged():
    """No environment block: no environment variables, the equations as before (the suite's thesis tests)."""
    md = read_model_description(str(fmu_for(CONFIGS / "fel.yaml")))
    names = {v.name for v in md.modelVariables}
    assert not any(name.startswith(("environment.", "srp_torque", "drag_torque")) for name in names)


def test_bad_environment_input_is_refused_naming_the_field():
    base = parse_config_text(TREE.read_text(), str(TREE))

    def changed(edit):
        data = yaml.safe_load(yaml.safe_dump(base))
        edit(data)
        return data

    def set_in(path, value):
        def edit(data):
            node = data
            for key in path[:-1]:
                node = node[key]
            node[path[-1]] = value
        return edit

    def no_surfaces(data):
        for body in data["bodies"]:
            body.pop("surface", None)

    cases = [
        (set_in(["bodies", 0, "surface", "facets", 1, "area"], -4.0), r"hub\.surface\.facets\[1\]\.area must be > 0"),
        (set_in(["bodies", 1, "surface", "absorbed"], 1.2), r"boom\.surface\.absorbed must be in \[0, 1\]"),
        (set_in(["bodies", 2, "surface", "specular"], -0.1), r"panel\.surface\.specular must be in \[0, 1\]"),
        (set_in(["bodies", 2, "surface", "diffuse"], 0.5), r"panel\.surface\.absorbed \+ specular \+ diffuse"),
        (no_surfaces, r"environment\.solar_pressure is on but no body declares a surface"),
        (set_in(["bodies", 3, "surface"], {"absorbed": 1.0}), r"tipmass\.surface.*point_mass"),
        (lambda d: d["bodies"][1]["surface"].pop("diameter"), r"boom\.surface\.diameter is required"),
        (set_in(["bodies", 0, "surface", "facets", 0, "normal"], [1, 1, 0]), r"hub\.surface\.facets\[0\]\.normal"),
        (set_in(["environment", "density"], -1.0), r"environment\.density"),
    ]
    for edit, message in cases:
        with pytest.raises(ConfigError, match=message):
            Spacecraft.from_data(changed(edit))


def test_the_core_refuses_bad_surfaces_and_quaternions_naming_the_field(tmp_path):
    """The normalized JSON is checked again where the FMU reads it (resources/spacecraft.json)."""
    import json
    import subprocess

    from orbiflex.fmu import build

    base = json.loads(normalized_json(TREE, tmp_path).read_text())
    cases = [
        (lambda d: d["bodies"][0]["surface"]["facets"][0].update(area=-1.0), "hub.surface.facets[0].area must be > 0"),
        (lambda d: d["bodies"][2]["surface"].update(specular=1.5), "panel.surface.specular must be in [0, 1]"),
        (lambda d: d["bodies"][3].update(surface={"absorbed": 1.0}), "tipmass.surface: a point mass has no surface"),
        (lambda d: [b.pop("surface", None) for b in d["bodies"]], "environment.solar_pressure is on but no body"),
        (lambda d: d.update(attitude="quaternion", initial={"quaternion": [1.0, 1.0, 0.0, 0.0]}),
         "initial.quaternion's norm must be 1"),
    ]
    for edit, message in cases:
        data = json.loads(json.dumps(base))
        edit(data)
        path = tmp_path / "bad.json"
        path.write_text(json.dumps(data))
        proc = subprocess.run([str(build.core_binary("orbiflex-check")), "allocations", str(path)],
                              capture_output=True, text=True)
        assert proc.returncode == 1 and message in proc.stderr, (message, proc.stderr)
