"""Flexible bodies from finite-element modal data (``kind: modal``, issue 13).

* the fast equations against the differentiated Lagrangian over the material points, for a general
  3-D FE model with nodal rotary inertias and children at nodes (~1e-16), and no allocation;
* the file's validation, each case naming the file and the array;
* our own Euler-Bernoulli cantilever (configs/fe/make_modal.py) on a heavy hub: frequencies and a
  libration + vibration trajectory converge to the analytic ``beam`` body's as the mesh is refined;
* a grillage (plate-like grid) against the analytic ``plate`` body's beam-like modes;
* a child at a node: its joint translation and rotation from the node's shapes, against the modal
  mass it adds, M t_r.t_s + theta_r^T J theta_s;
* a consistent mass matrix (consistent_mass.hpp): the Lagrangian of 1/2 V^T M V, the material-point
  integrals for lumped M, the exact ones for isotropic 3 x 3 blocks, the consistent cantilever's
  integrals, frequencies and trajectory against the beam body beside the lumped one's, OpenSeesPy's
  -cMass frequencies, the file's validation and the core's guard.
"""
from __future__ import annotations

import functools
import importlib.util
import json

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from orbiflex.config import Spacecraft
from orbiflex.errors import ConfigError
from orbiflex.fmu import PlantFunction
from physics import REPO, check_tool, fmu_for, libration_frequencies, linearize, normalized_json

_spec = importlib.util.spec_from_file_location("make_modal", REPO / "configs" / "fe" / "make_modal.py")
make_modal = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(make_modal)

CANTILEVER = [1.875104068712, 4.694091132974, 7.854757438238]
HEAVY_HUB = {"name": "hub", "kind": "rigid", "mass": 1.0e7, "inertia": [[1.0e11, 0, 0], [0, 1.2e11, 0], [0, 0, 1.4e11]]}


def random_fe_model(rng, nodes=9, modes=4):
    """A general 3-D FE model: random nodes (root at the origin), masses, rotary inertias, and shapes made
    mass-orthogonal by Gram-Schmidt in the modal mass of the nodes."""
    positions = np.vstack([np.zeros(3), rng.normal(size=(nodes - 1, 3)) * [3.0, 1.0, 0.5]])
    mass = rng.uniform(0.5, 2.0, nodes)
    A = rng.normal(size=(nodes, 3, 3)) * 0.3
    inertia = np.einsum("nij,nkj->nik", A, A)
    shapes = rng.normal(size=(modes, nodes, 6))
    shapes[:, 0] = 0.0
    from orbiflex.config.modal_file import modal_mass
    for r in range(modes):
        for s in range(r):
            m = modal_mass(shapes[[r, s]], mass, inertia)
            shapes[r] -= m[0, 1] / m[1, 1] * shapes[s]
    return {"nodes": positions, "mass": mass, "inertia": inertia, "shapes": shapes * 0.37,
            "frequency": np.sort(rng.uniform(0.05, 2.0, modes))}


def write_config(directory, bodies, name="modal_test", **top):
    config = {"name": name, "orbit": {"period": 6000.0, "eccentricity": 0.1}, "bodies": bodies, **top}
    path = directory / f"{name}.yaml"
    path.write_text(yaml.safe_dump(config), encoding="utf-8")
    return path


@pytest.mark.parametrize("mass_model", ["lumped", "consistent"])
def test_fast_equations_match_the_lagrangian_with_a_general_fe_model(tmp_path, mass_model):
    """Lumped: the slow path sums over the material points. Consistent (a random 3-D frame of consistent
    elements with nodal inertias, a lumped modal body on one node): it has no material points for that
    body, T = 1/2 V^T M V with the nodal velocities V and the gravity gradient from the inertia Z^T M Z of
    the nodal vectors, never the shape integrals."""
    lumped = mass_model == "lumped"
    data = random_fe_model(np.random.default_rng(7)) if lumped else random_consistent_model(np.random.default_rng(11))
    np.savez(tmp_path / "part.npz", **data)
    np.savez(tmp_path / "leaf.npz", **random_fe_model(np.random.default_rng(3), nodes=5, modes=2))
    last = ({"name": "lump", "kind": "point_mass", "parent": "part", "attach": data["nodes"][2].tolist(), "mass": 1.0}
            if lumped else
            {"name": "leaf", "kind": "modal", "parent": "part", "attach": data["nodes"][2].tolist(), "file": "leaf.npz"})
    bodies = [{"name": "hub", "kind": "rigid", "mass": 500.0, "inertia": [[300, 10, -5], [10, 400, 7], [-5, 7, 350]]},
              {"name": "part", "kind": "modal", "parent": "hub", "attach": [0.3, 1.0, -0.2],
               "orientation": [10.0, 20.0, 90.0], "file": "part.npz", "damping": [0.01, 0.0, 0.02, 0.005],
               "output_nodes": [3], "initial": {"E1": 0.1, "E2_rate": 0.01}},
              {"name": "box", "kind": "rigid", "parent": "part", "attach": data["nodes"][4].tolist(), "mass": 3.0,
               "inertia": [[1, 0.1, 0], [0.1, 2, 0], [0, 0, 2.5]], "cm": [0.1, 0.2, 0.0]}, last]
    config = write_config(tmp_path, bodies, initial={"pitch": 3.0, "roll": 2.0, "yaw": 1.0, "pitch_rate": 0.01})
    path = normalized_json(config, tmp_path)
    rows = check_tool("lagrangian", str(path), "3")
    for row in rows:
        assert row["ok"]
        assert row["mass_error"] < 1e-14, row
        assert row["force_error"] < 1e-14, row
        assert row["min_scaled_eigenvalue"] > 0, row
    (row,) = check_tool("allocations", str(path))
    assert row["allocations_per_evaluation"] == 0
    (row,) = check_tool("jacobian", str(path), "1")  # directional derivatives: AD vs differences
    assert row["ok"] and row["max_error"] < 1e-6, row


def test_modal_body_variables(tmp_path):
    data = make_modal.cantilever(length=20.0, mass=10.0, EI_y=4000.0, EI_z=9000.0, elements=8, modes=4)
    np.savez(tmp_path / "boom.npz", **data)
    config = write_config(tmp_path, [HEAVY_HUB, {"name": "boom", "kind": "modal", "parent": "hub", "file": "boom.npz",
                                                 "output_nodes": [8], "initial": {"E1": 0.01}}])
    with PlantFunction(fmu_for(config, tmp_path)) as plant:
        names = set(plant.variables)
        assert {"boom.E1", "boom.E4_rate", "boom.node8.x", "boom.node8.y", "boom.node8.z"} <= names
        plant.set_state(np.array([plant.variables[n].start or 0.0 for n in plant.state_names]))
        plant.state_derivatives()
        # E1 = 0.01 is the first mode's largest nodal translation: the tip's, along Z (EI_y < EI_z).
        y, z = plant.get(["boom.node8.y", "boom.node8.z"])
        assert z == pytest.approx(0.01, rel=1e-12) and y == 0.0


def _boom_config(directory, kind, *, elements=None, modes=3, name=None, hub=HEAVY_HUB, initial=None,
                 generator=make_modal.cantilever):
    common = {"name": "boom", "parent": "hub", "attach": [0.0, 1.0, 0.0], "orientation": [0.0, 0.0, 90.0],
              "damping": 0.0}
    if kind == "beam":
        body = {**common, "kind": "beam", "mass": 10.0, "length": 20.0, "EI": [4000.0, 9000.0], "modes": modes,
                **({"initial": {"Q1": initial}} if initial else {})}
    else:
        data = generator(length=20.0, mass=10.0, EI_y=4000.0, EI_z=9000.0, elements=elements, modes=2 * modes)
        np.savez(directory / f"boom{elements}.npz", **data)
        body = {**common, "kind": "modal", "file": f"boom{elements}.npz", "output_nodes": [elements],
                **({"initial": {"E1": initial}} if initial else {})}
    return write_config(directory, [hub, body], name=name or f"{kind}{elements or ''}")


def _frequencies(config, directory):
    with PlantFunction(fmu_for(config, directory)) as plant:
        got = libration_frequencies(linearize(plant, np.zeros(plant.nx)))
    return got[got > 1e-3]


def test_opensees_and_our_elements_give_the_same_modes():
    kwargs = dict(length=20.0, mass=10.0, EI_y=4000.0, EI_z=9000.0, elements=10, modes=6)
    ours, theirs = make_modal.cantilever(**kwargs), make_modal.opensees_cantilever(**kwargs)
    assert np.allclose(theirs["frequency"], ours["frequency"], rtol=1e-7)
    for a, b in zip(ours["shapes"], theirs["shapes"]):
        a, b = a / a.flat[np.argmax(np.abs(a))], b / b.flat[np.argmax(np.abs(b))]
        assert np.max(np.abs(a - b)) < 1e-7


@pytest.mark.parametrize("generator", [make_modal.cantilever, make_modal.opensees_cantilever],
                         ids=["own_elements", "opensees"])
def test_cantilever_frequencies_converge_to_the_beam_body(tmp_path, generator):
    exact = _frequencies(_boom_config(tmp_path, "beam"), tmp_path)
    assert len(exact) == 6
    errors = []
    for elements in (5, 10, 20):
        got = _frequencies(_boom_config(tmp_path, "modal", elements=elements, generator=generator), tmp_path)
        errors.append(np.max(np.abs(got / exact - 1)))
    print(f"{generator.__name__}: largest relative frequency error of 6 modes for 5, 10, 20 elements:", errors)
    # lumped-mass Hermite elements: O(h^2), the error falls about fourfold per halving
    assert errors[0] > 3.5 * errors[1] > 3.5**2 * errors[2], errors
    assert errors[2] < 8e-3, errors


def _trajectory(config, directory, state_names, t_end):
    with PlantFunction(fmu_for(config, directory)) as plant:
        x0 = np.array([plant.variables[n].start or 0.0 for n in plant.state_names])
        solution = solve_ivp(lambda t, x: plant.derivatives(x, t=t), (0.0, t_end), x0, method="DOP853",
                             rtol=1e-10, atol=1e-12, dense_output=True)
        times = np.linspace(0.0, t_end, 400)
        index = [plant.state_names.index(n) for n in state_names]
        return solution.sol(times)[index]


def test_libration_and_vibration_converge_to_the_beam_body(tmp_path):
    """A light hub (the boom's inertia about it is comparable), pitched and the boom deflected: lumped and
    consistent masses side by side."""
    hub = {"name": "hub", "kind": "rigid", "mass": 200.0, "inertia": [[900.0, 0, 0], [0, 800.0, 0], [0, 0, 1000.0]]}
    top = {"pitch": 5.0, "pitch_rate": 0.05}
    t_end = 40.0

    def run(kind, elements=None, mass_model="lumped"):
        generator = functools.partial(make_modal.cantilever, mass_model=mass_model)
        config = _boom_config(tmp_path, kind, elements=elements, modes=2, hub=hub, initial=0.05, generator=generator,
                              name=f"{kind}{mass_model}{elements or ''}")
        raw = yaml.safe_load(config.read_text())
        raw["initial"] = top
        config.write_text(yaml.safe_dump(raw))
        coordinate = "boom.Q1" if kind == "beam" else "boom.E1"
        return _trajectory(config, tmp_path, ["pitch", coordinate], t_end)

    reference = run("beam")
    errors = {}
    for mass_model in ("lumped", "consistent"):
        errors[mass_model] = np.array([[np.max(np.abs(got[0] - reference[0])), np.max(np.abs(got[1] - reference[1]))]
                                       for got in (run("modal", elements, mass_model) for elements in (5, 10, 20))])
        print(f"{mass_model}: pitch and first-mode errors (rad, m) for 5, 10, 20 elements:",
              errors[mass_model].tolist())
    lumped, consistent = errors["lumped"], errors["consistent"]
    assert np.all(lumped[0] > 3.0 * lumped[1]) and np.all(lumped[1] > 3.0 * lumped[2]), lumped
    assert lumped[2, 0] < 1e-3 * np.max(np.abs(reference[0])) * 10, lumped
    # consistent mass: the error falls faster (the frequencies' O(h^4)) and stays below the lumped one
    assert np.all(consistent[0] > 8.0 * consistent[1]) and np.all(consistent[1] > 8.0 * consistent[2]), consistent
    assert np.all(consistent < lumped), errors


def test_grillage_beam_like_modes_converge_to_the_plate_body(tmp_path):
    plate = {"name": "panel", "parent": "hub", "attach": [0.0, -1.0, 0.0], "orientation": [0.0, 0.0, -90.0]}
    analytic = {**plate, "kind": "plate", "mass": 10.0, "length": 8.0, "width": 2.0, "D": 500.0, "poisson": 0.0,
                "modes": [2, 1]}
    exact = _frequencies(write_config(tmp_path, [HEAVY_HUB, analytic], name="plate"), tmp_path)
    assert len(exact) == 2
    errors = []
    for nx, ny in ((8, 2), (16, 2), (32, 2)):
        data = make_modal.grillage(length=8.0, width=2.0, mass=10.0, D=500.0, poisson=0.0, nx=nx, ny=ny, modes=6)
        np.savez(tmp_path / f"grid{nx}.npz", **data)
        body = {**plate, "kind": "modal", "file": f"grid{nx}.npz"}
        got = _frequencies(write_config(tmp_path, [HEAVY_HUB, body], name=f"grid{nx}"), tmp_path)
        # the beam-like modes (psi_1 = 1 across the width): the grid's nearest frequencies
        errors.append(max(np.min(np.abs(got / omega - 1)) for omega in exact))
    print("grillage beam-like mode errors for 8, 16, 32 cells:", errors)
    assert errors[0] > 3.0 * errors[1] > 9.0 * errors[2], errors
    assert errors[2] < 2e-3, errors


def test_child_at_a_node_adds_its_mass_and_rotary_inertia_through_the_node_shapes(tmp_path):
    data = make_modal.cantilever(length=20.0, mass=10.0, EI_y=4000.0, EI_z=9000.0, elements=6, modes=12)
    np.savez(tmp_path / "boom.npz", **data)
    tip_mass, tip_inertia = 2.0, np.array([[30.0, 0.2, 0.1], [0.2, 40.0, 1.5], [0.1, 1.5, 25.0]])
    node = 4
    child = {"name": "box", "kind": "rigid", "parent": "boom", "attach": data["nodes"][node].tolist(),
             "mass": tip_mass, "inertia": tip_inertia.tolist()}
    boom = {"name": "boom", "kind": "modal", "parent": "hub", "file": "boom.npz"}
    got = _frequencies(write_config(tmp_path, [HEAVY_HUB, boom, child], name="child"), tmp_path)
    # The same from the node's 6-vector shapes in numpy: m + M t_r.t_s + theta_r^T J theta_s, k = omega^2 m_rr.
    from orbiflex.config.modal_file import read_modal_file, modal_mass
    scaled = read_modal_file(tmp_path / "boom.npz")
    shapes = scaled["shapes"]
    m = modal_mass(shapes, scaled["mass"], None)
    t, theta = shapes[:, node, :3], shapes[:, node, 3:]
    added = tip_mass * t @ t.T + theta @ tip_inertia @ theta.T
    K = np.diag((2 * np.pi * scaled["frequency"]) ** 2 * np.diag(m))
    expected = np.sqrt(eigh(K, m + added, eigvals_only=True))
    assert np.max(np.abs(np.sort(got) / expected - 1)) < 1e-5, (got, expected)


# --------------------------------------------------------------------------
# Validation of the file


def _validate(tmp_path, data, *, file="part.npz", **body):
    if isinstance(data, dict):
        np.savez(tmp_path / file, **data)
    bodies = [{"name": "hub", "kind": "rigid", "mass": 100.0, "inertia": [[10, 0, 0], [0, 10, 0], [0, 0, 10]]},
              {"name": "part", "kind": "modal", "parent": "hub", "file": file, **body}]
    return Spacecraft.from_yaml(write_config(tmp_path, bodies))


def _good():
    return make_modal.cantilever(length=2.0, mass=1.0, EI_y=10.0, EI_z=20.0, elements=4, modes=4)


@pytest.mark.parametrize("change, message", [
    (lambda d: d.pop("shapes"), "array 'shapes' is missing"),
    (lambda d: d.update(nodes=d["nodes"][:, :2]), "array 'nodes' must have shape (?, 3)"),
    (lambda d: d.update(mass=d["mass"][:-1]), "array 'mass' must have shape (5,)"),
    (lambda d: d.update(shapes=d["shapes"][:, :, :5]), "array 'shapes' must have shape (4, 5, 6)"),
    (lambda d: d["shapes"].__setitem__((1, 2, 1), np.nan), "array 'shapes' has a non-finite value at [1, 2, 1]"),
    (lambda d: d["mass"].__setitem__(2, -0.1), "array 'mass' must be >= 0 at every node (got -0.1 at node 2)"),
    (lambda d: d["frequency"].__setitem__(0, 0.0), "array 'frequency' must be > 0"),
    (lambda d: d.update(frequency=d["frequency"][::-1].copy()), "array 'frequency' must be sorted"),
    (lambda d: d["shapes"].__setitem__(1, d["shapes"][1] + 0.1 * d["shapes"][0]), "is not mass-orthogonal"),
    (lambda d: d.update(nodes=d["nodes"] + [0.1, 0.0, 0.0]), "must have a node at the body origin"),
    (lambda d: d.update(mass_matrix=np.eye(30)), "array 'mass' (total 1 kg) disagrees with array 'mass_matrix' "
                                                 "(rigid-body mass 5 kg)"),
    (lambda d: d.update(inertia=-np.ones((5, 3, 3))), "array 'inertia' must be positive semi-definite"),
    (lambda d: (d.update(mass=np.array([0.0, 0.0, 0.0, 0.0, 1.0])), d["shapes"][0].__setitem__(4, 0.0)),
     "has a mode without modal mass"),
])
def test_bad_modal_files_are_refused_naming_the_file_and_the_array(tmp_path, change, message):
    assert_refused(tmp_path, _good(), change, message)


def assert_refused(tmp_path, data, change, message):
    """``data`` with ``change`` applied is refused with ``message``, naming the file and the field."""
    change(data)
    with pytest.raises(ConfigError) as error:
        _validate(tmp_path, data)
    text = str(error.value)
    assert message in text and "part.npz" in text and "part.file" in text, text


def test_modal_body_errors_name_the_field(tmp_path):
    cases = [({"modes": 5}, "part.modes", "asks for 5 modes but"),
             ({"damping": [0.01, 0.02]}, "part.damping", "a list of 4"),
             ({"output_nodes": [9]}, "part.output_nodes[0]", "must be a node of the file (0 .. 4)"),
             ({"initial": {"P1": 0.1}}, "part.initial.P1", "valid keys: E1"),
             ({"mass": 3.0}, "part.mass", "sum of the file's node masses"),
             ({"thermal": {"ratio": 1.0}}, "part.thermal", "not supported on a modal (FE) body"),
             ({"slew": {"axis": "z", "angle": 10, "duration": 10}}, "part.slew", "not supported on a modal"),
             ({}, "part.file", "cannot be read as modal data")]
    for body, field, message in cases:
        with pytest.raises(ConfigError) as error:
            _validate(tmp_path, _good() if body else None, file="part.npz" if body else "missing.npz", **body)
        assert field in str(error.value) and message in str(error.value), str(error.value)


def test_modal_central_body_is_refused(tmp_path):
    np.savez(tmp_path / "part.npz", **_good())
    with pytest.raises(ConfigError, match="part.kind cannot be 'modal' for the central"):
        Spacecraft.from_yaml(write_config(tmp_path, [{"name": "part", "kind": "modal", "file": "part.npz"}]))


def test_child_off_the_nodes_is_refused(tmp_path):
    np.savez(tmp_path / "part.npz", **_good())
    bodies = [{"name": "hub", "kind": "rigid", "mass": 100.0, "inertia": [[10, 0, 0], [0, 10, 0], [0, 0, 10]]},
              {"name": "part", "kind": "modal", "parent": "hub", "file": "part.npz"},
              {"name": "lump", "kind": "point_mass", "parent": "part", "attach": [0.7, 0.0, 0.0], "mass": 1.0}]
    with pytest.raises(ConfigError, match="must be a node of the modal body 'part'"):
        Spacecraft.from_yaml(write_config(tmp_path, bodies))


def test_json_modal_file_and_rescaling(tmp_path):
    data = _good()
    (tmp_path / "part.json").write_text(json.dumps({key: value.tolist() for key, value in data.items()}))
    core = _validate(tmp_path, None, file="part.json").to_core()["bodies"][1]
    shapes = np.array(core["modal"]["shapes"])
    largest = np.linalg.norm(shapes[:, :, :3], axis=2).max(axis=1)
    assert np.allclose(largest, 1.0, rtol=1e-14)
    assert core["mass"] == pytest.approx(1.0)


def test_insat2_fe_array_is_what_the_script_writes():
    """The grid (nodes, masses) to the bit; the modes to the rounding of the eigen-solve, which is not
    the same from machine to machine: the OpenBLAS under numpy and scipy picks its kernels by CPU
    (DYNAMIC_ARCH). Measured between the shipped file and a run on another machine: shapes 1.0e-11 of
    their largest entry, frequencies 5.6e-13 relative; the bounds leave a factor 100."""
    shipped = np.load(REPO / "configs" / "fe" / "insat2_array.npz")
    generated = make_modal.insat2_array()
    assert sorted(shipped.files) == sorted(generated)
    for key in ("nodes", "mass"):
        assert np.array_equal(shipped[key], generated[key]), key
    shapes = generated["shapes"]
    assert np.abs(shipped["shapes"] - shapes).max() <= 1e-9 * np.abs(shapes).max()
    assert np.allclose(shipped["frequency"], generated["frequency"], rtol=6e-11, atol=0.0)
    craft = Spacecraft.from_yaml(REPO / "configs" / "insat2_fe.yaml")
    array = craft.body("solar_array").to_core()
    assert array["mass"] == pytest.approx(60.0)
    # the beam-like mode of the grid is the analytic plate's 0.29 Hz within the mesh error
    assert array["modal"]["frequency"][0] == pytest.approx(0.29, rel=2e-3)


# --------------------------------------------------------------------------
# A consistent mass matrix (mass_matrix, 6n x 6n)


def element_frame(axis, reference):
    """Rotation (3 x 3, rows the element's local axes in the body frame) of an element along ``axis``."""
    x = axis / np.linalg.norm(axis)
    z = np.cross(x, reference)
    z /= np.linalg.norm(z)
    return np.vstack([x, np.cross(z, x), z])


def frame_mass_matrix(nodes, elements, line_density, polar, point_mass, point_inertia):
    """Consistent mass (6n x 6n) of a 3-D frame of Euler-Bernoulli elements between ``nodes``, plus nodal
    point masses and rotary inertias: the mass of a body, whatever the elements' orientations."""
    n = len(nodes)
    M = np.zeros((6 * n, 6 * n))
    for (p, q), mu, j in zip(elements, line_density, polar):
        axis = nodes[q] - nodes[p]
        R = element_frame(axis, np.array([0.3, 0.5, 0.8]))
        Me = make_modal.beam_element_mass(line_density=mu, L=np.linalg.norm(axis), polar=j)
        Lam = np.kron(np.eye(4), R)  # global -> local DOFs
        dofs = np.r_[6 * p:6 * p + 6, 6 * q:6 * q + 6]
        M[np.ix_(dofs, dofs)] += Lam.T @ Me @ Lam
    for i in range(n):
        M[6 * i:6 * i + 3, 6 * i:6 * i + 3] += point_mass[i] * np.eye(3)
        M[6 * i + 3:6 * i + 6, 6 * i + 3:6 * i + 6] += point_inertia[i]
    return M


def clamped_orthogonal_shapes(rng, M, modes, nodes):
    """Random shapes (modes x nodes x 6), node 0 clamped, made orthogonal in M (Gram-Schmidt)."""
    shapes = rng.normal(size=(modes, nodes, 6))
    shapes[:, 0] = 0.0
    flat = shapes.reshape(modes, -1)
    for r in range(modes):
        for s in range(r):
            flat[r] -= (flat[r] @ M @ flat[s]) / (flat[s] @ M @ flat[s]) * flat[s]
    return flat.reshape(modes, nodes, 6)


def random_consistent_model(rng, nodes=8, modes=4):
    """A general 3-D consistent-mass FE model: a random frame (a chain and two braces), random shapes
    made orthogonal in its mass matrix."""
    positions = np.vstack([np.zeros(3), rng.normal(size=(nodes - 1, 3)) * [3.0, 1.0, 0.5]])
    elements = [(i, i + 1) for i in range(nodes - 1)] + [(0, 3), (2, 6)]
    A = rng.normal(size=(nodes, 3, 3)) * 0.2
    M = frame_mass_matrix(positions, elements, rng.uniform(0.2, 1.0, len(elements)),
                          rng.uniform(0.0, 0.05, len(elements)), rng.uniform(0.0, 0.5, nodes),
                          np.einsum("nij,nkj->nik", A, A))
    return {"nodes": positions, "mass_matrix": M, "shapes": 0.37 * clamped_orthogonal_shapes(rng, M, modes, nodes),
            "frequency": np.sort(rng.uniform(0.05, 2.0, modes))}


def _integrals(config, directory):
    return {row["body"]: row for row in check_tool("integrals", str(normalized_json(config, directory)))}


def test_lumped_mass_matrix_gives_the_material_point_integrals(tmp_path):
    """M = diag(m_i E, 0): the consistent formation reproduces the lumped path's integrals."""
    lumped = random_fe_model(np.random.default_rng(5), nodes=7, modes=3)
    lumped.pop("inertia")
    from orbiflex.config.modal_file import modal_mass
    flat = lumped["shapes"]
    for r in range(3):  # mass-orthogonal again without the rotary inertia
        for s in range(r):
            m = modal_mass(flat[[r, s]], lumped["mass"], None)
            flat[r] -= m[0, 1] / m[1, 1] * flat[s]
    matrix = np.zeros((42, 42))
    for i, m in enumerate(lumped["mass"]):
        matrix[6 * i:6 * i + 3, 6 * i:6 * i + 3] = m * np.eye(3)
    consistent = {key: value for key, value in lumped.items() if key != "mass"} | {"mass_matrix": matrix}
    np.savez(tmp_path / "lumped.npz", **lumped)
    np.savez(tmp_path / "consistent.npz", **consistent)
    hub = {"name": "hub", "kind": "rigid", "mass": 50.0, "inertia": [[30, 0, 0], [0, 40, 0], [0, 0, 35]]}
    got = {}
    for name in ("lumped", "consistent"):
        config = write_config(tmp_path, [hub, {"name": "part", "kind": "modal", "parent": "hub", "file": f"{name}.npz"}],
                              name=name)
        got[name] = _integrals(config, tmp_path)["part"]
    for key in ("mass", "S0", "N0", "S1", "P0", "Q", "modal_mass", "K"):
        a, b = np.asarray(got["lumped"][key]), np.asarray(got["consistent"][key])
        assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(a)), (key, a, b)


def _consistent_boom(directory, elements, modes=3):
    data = make_modal.cantilever(length=20.0, mass=10.0, EI_y=4000.0, EI_z=9000.0, elements=elements,
                                 modes=2 * modes, mass_model="consistent")
    np.savez(directory / f"boom{elements}.npz", **data)
    return data


def test_consistent_cantilever_frequencies_converge_to_the_beam_body_faster_than_lumped(tmp_path):
    exact = _frequencies(_boom_config(tmp_path, "beam"), tmp_path)
    errors = {}
    for model in ("lumped", "consistent"):
        generator = functools.partial(make_modal.cantilever, mass_model=model)
        errors[model] = []
        for elements in (5, 10, 20):
            got = _frequencies(_boom_config(tmp_path, "modal", elements=elements, generator=generator,
                                            name=f"{model}{elements}"), tmp_path)
            errors[model].append(float(np.max(np.abs(got / exact - 1))))
    print("largest relative frequency error of 6 modes for 5, 10, 20 elements:", errors)
    c = errors["consistent"]
    # consistent-mass Hermite elements: O(h^4), the error falls about sixteenfold per halving
    assert c[0] > 12 * c[1] > 12**2 * c[2], c
    assert c[2] < 2e-5 and all(x < y for x, y in zip(c, errors["lumped"])), errors


def test_opensees_consistent_mass_gives_our_frequencies():
    kwargs = dict(length=20.0, mass=10.0, EI_y=4000.0, EI_z=9000.0, elements=10, modes=6, mass_model="consistent")
    ours, theirs = make_modal.cantilever(**kwargs), make_modal.opensees_cantilever(**kwargs)
    assert np.allclose(theirs["frequency"], ours["frequency"], rtol=1e-7)


def _good_consistent():
    return make_modal.cantilever(length=2.0, mass=1.0, EI_y=10.0, EI_z=20.0, elements=4, modes=4,
                                 mass_model="consistent")


def _perturbed(matrix, i, j, delta):
    matrix = matrix.copy()
    matrix[i, j] += delta
    return matrix


@pytest.mark.parametrize("change, message", [
    (lambda d: d.update(mass_matrix=d["mass_matrix"][:-1]), "array 'mass_matrix' must have shape (30, 30)"),
    (lambda d: d["mass_matrix"].__setitem__((7, 8), np.inf), "array 'mass_matrix' has a non-finite value at [7, 8]"),
    (lambda d: d.update(mass_matrix=_perturbed(d["mass_matrix"], 7, 13, 1e-3)), "array 'mass_matrix' must be "
     "symmetric (entries [7, 13] and [13, 7]"),
    (lambda d: d.update(mass_matrix=d["mass_matrix"] - 0.2 * np.eye(30)), "array 'mass_matrix' must be positive "
     "semi-definite"),
    (lambda d: d.update(mass_matrix=d["mass_matrix"] + np.diag(np.tile([0.01, 0, 0, 0, 0, 0], 5))),
     "array 'mass_matrix' must give every rigid translation the same mass m"),
    (lambda d: d.update(mass_matrix=d["mass_matrix"] + np.kron(np.eye(5), np.diag([0.0, 0, 0, 1.0, 1.0, 1.0]))
                        + np.kron(np.eye(5), np.kron([[0, 1], [1, 0]], 0.01 * np.eye(3)))),
     "array 'mass_matrix' must couple the rigid translations and rotations as a body does"),
    (lambda d: d.update(mass=np.full(5, 0.3)), "array 'mass' (total 1.5 kg) disagrees with array 'mass_matrix'"),
    (lambda d: d.update(inertia=np.zeros((5, 3, 3))), "array 'inertia' cannot be given with 'mass_matrix'"),
    (lambda d: d["shapes"].__setitem__(1, d["shapes"][1] + 0.1 * d["shapes"][0]), "is not mass-orthogonal"),
])
def test_bad_mass_matrices_are_refused_naming_the_file_and_the_array(tmp_path, change, message):
    assert_refused(tmp_path, _good_consistent(), change, message)


def test_consistent_modal_file_as_json_and_npz(tmp_path):
    data = _good_consistent()
    (tmp_path / "part.json").write_text(json.dumps({key: value.tolist() for key, value in data.items()}))
    from_json = _validate(tmp_path, None, file="part.json").to_core()["bodies"][1]
    from_npz = _validate(tmp_path, data).to_core()["bodies"][1]
    assert from_json == from_npz
    assert from_npz["mass"] == pytest.approx(1.0, rel=1e-14)
    # the core gets the upper triangle's nonzeros: the banded matrix, not 30 x 30 numbers
    triplets = from_npz["modal"]["mass_matrix"]
    assert all(row <= col for row, col in zip(triplets["rows"], triplets["cols"]))
    dense = np.zeros((30, 30))
    dense[triplets["rows"], triplets["cols"]] = triplets["values"]
    assert np.array_equal(np.triu(data["mass_matrix"]), dense) and len(triplets["values"]) < 0.3 * 30 * 30
    assert from_npz["modal"]["mass"] is None


def _integrals_of(directory, body, name):
    """The core's shape integrals of ``body`` on the heavy hub, as arrays (modes in the body's order)."""
    row = _integrals(write_config(directory, [HEAVY_HUB, body], name=name), directory)[body["name"]]
    k = int(round(len(row["modal_mass"]) ** 0.5))
    column_major = lambda values, *shape: np.asarray(values).reshape(*shape[::-1]).T  # noqa: E731 (Eigen's order)
    return {"N0": column_major(row["N0"], 3, 3), "S1": column_major(row["S1"], 3, k),
            "P0": np.array([column_major(m, 3, 3) for m in np.reshape(row["P0"], (k, 9))]),
            "Q": np.array([column_major(m, 3, 3) for m in np.reshape(row["Q"], (k * k, 9))]).reshape(k, k, 3, 3),
            "modal_mass": column_major(row["modal_mass"], k, k), "S0": np.asarray(row["S0"]), "mass": row["mass"]}


def test_isotropic_block_mass_matrix_gives_the_exact_integrals(tmp_path):
    """M = M_bar (x) E over the translations (isoparametric solid elements, any coupling between nodes):
    the rule is exact, every integral is Σ_ij M_bar_ij f_i g_j^T."""
    rng = np.random.default_rng(17)
    n, k = 6, 3
    nodes = np.vstack([np.zeros(3), rng.normal(size=(n - 1, 3))])
    A = rng.normal(size=(n, n))
    Mbar = A @ A.T / n
    M = np.zeros((6 * n, 6 * n))
    for i in range(n):
        for j in range(n):
            M[6 * i:6 * i + 3, 6 * j:6 * j + 3] = Mbar[i, j] * np.eye(3)
    shapes = clamped_orthogonal_shapes(rng, M, k, n)
    np.savez(tmp_path / "solid.npz", nodes=nodes, mass_matrix=M, shapes=shapes, frequency=[0.1, 0.2, 0.3])
    got = _integrals_of(tmp_path, {"name": "solid", "kind": "modal", "parent": "hub", "file": "solid.npz"}, "solid")
    from orbiflex.config.modal_file import read_modal_file
    t = read_modal_file(tmp_path / "solid.npz")["shapes"][:, :, :3]  # as the core has them (rescaled)
    expected = {"mass": Mbar.sum(), "S0": Mbar.sum(axis=0) @ nodes, "N0": nodes.T @ Mbar @ nodes,
                "S1": np.einsum("ij,rjc->cr", Mbar, t), "P0": np.einsum("ij,ria,jb->rab", Mbar, t, nodes),
                "Q": np.einsum("ij,ria,sjb->rsab", Mbar, t, t), "modal_mass": np.einsum("ij,ria,sja->rs", Mbar, t, t)}
    for key, value in expected.items():
        assert np.max(np.abs(got[key] - value)) <= 1e-13 * np.max(np.abs(value)), (key, got[key], value)


def test_consistent_integrals_converge_to_the_beam_body(tmp_path):
    """Every shape integral of the consistent cantilever against the analytic beam body's (3 modes per plane):
    the ones M determines exactly converge as the frequencies do, O(h^4); the rule's (the symmetric part of
    ∫Φ_r Φ_s^T dm, whose trace then differs from the modal mass) as the lumped ones, O(h^2)."""
    beam = _integrals_of(tmp_path, {"name": "boom", "kind": "beam", "parent": "hub", "mass": 10.0, "length": 20.0,
                                    "EI": [4000.0, 9000.0], "modes": 3}, "beam")
    order = [3, 0, 4, 1, 5, 2]  # the FE modes by frequency (Z1, Y1, Z2, ...) as the beam's (P1..P3, Q1..Q3)
    expected = {"N0": beam["N0"], "S1": beam["S1"][:, order], "modal_mass": beam["modal_mass"][np.ix_(order, order)],
                "P0": beam["P0"][order], "Q": beam["Q"][np.ix_(order, order)]}
    sym = lambda A: 0.5 * (A + np.swapaxes(A, -1, -2))  # noqa: E731
    errors = {}
    for mass_model in ("lumped", "consistent"):
        for elements in (5, 10, 20):
            data = make_modal.cantilever(length=20.0, mass=10.0, EI_y=4000.0, EI_z=9000.0, elements=elements, modes=6,
                                         mass_model=mass_model)
            np.savez(tmp_path / f"{mass_model}{elements}.npz", **data)
            got = _integrals_of(tmp_path, {"name": "boom", "kind": "modal", "parent": "hub",
                                           "file": f"{mass_model}{elements}.npz"}, f"{mass_model}{elements}")
            rel = lambda key, f=lambda A: A: float(np.abs(f(got[key]) - f(expected[key])).max()  # noqa: E731
                                                   / np.abs(f(expected[key])).max())
            trace_defect = np.abs(np.trace(got["Q"], axis1=2, axis2=3) - got["modal_mass"]).max()
            errors[mass_model, elements] = {
                "N0": rel("N0"), "S1": rel("S1"), "modal_mass": rel("modal_mass"), "sym P0": rel("P0", sym),
                "skew P0": rel("P0", lambda A: A - np.swapaxes(A, -1, -2)), "sym Q": rel("Q", sym),
                "tr Q - modal mass": float(trace_defect / np.abs(got["modal_mass"]).max())}
    for key, row in errors.items():
        print(key, {name: f"{value:.2e}" for name, value in row.items()})
    c = {elements: errors["consistent", elements] for elements in (5, 10, 20)}
    assert c[5]["N0"] < 1e-14  # the rigid inertia is exact for any mesh
    for name in ("S1", "modal_mass", "sym P0", "skew P0"):
        assert c[5][name] > 12 * c[10][name] > 12**2 * c[20][name], (name, c)
    for name in ("sym Q", "tr Q - modal mass"):
        assert c[5][name] > 3 * c[10][name] > 3**2 * c[20][name], (name, c)
    assert c[20]["sym Q"] < 1.5 * errors["lumped", 20]["sym Q"], errors


def test_core_refuses_a_bad_mass_matrix_block(tmp_path):
    """The core's own guard on the normalized block (the harness validated the file)."""
    import subprocess
    from orbiflex.fmu import build
    np.savez(tmp_path / "part.npz", **_good_consistent())
    path = normalized_json(write_config(tmp_path, [HEAVY_HUB, {"name": "part", "kind": "modal", "parent": "hub",
                                                               "file": "part.npz"}]), tmp_path)
    good = json.loads(path.read_text())
    for edit, message in ((lambda M: M["rows"].__setitem__(0, 29), "must be finite with 0 <= row <= col < 6 n"),
                          (lambda M: M["values"].pop(), "rows, cols and values must be non-empty and of one length")):
        spacecraft = json.loads(json.dumps(good))
        edit(spacecraft["bodies"][1]["modal"]["mass_matrix"])
        path.write_text(json.dumps(spacecraft))
        run = subprocess.run([str(build.core_binary("orbiflex-check")), "integrals", str(path)], capture_output=True,
                             text=True)
        assert run.returncode == 1 and message in run.stderr and "part.modal.mass_matrix" in run.stderr, run.stderr
