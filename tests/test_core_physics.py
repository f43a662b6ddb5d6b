"""The dynamics core against independent derivations (issue: the dynamics core).

* the fast Kane assembly against the Lagrangian differentiated by nested dual
  numbers over the material points (tests/cpp/check_main.cpp);
* mode shapes against their boundary conditions and Table 2-1's eigenvalues;
* small-amplitude libration against linear theory from Euler's equations;
* modal frequencies of a beam and a plate on a heavy hub against beta^2 sqrt(EI/m l^3).
"""
from __future__ import annotations

import numpy as np
import pytest

from orbiflex.benchmark import hub_and_beams, normalized
from orbiflex.fmu import PlantFunction
from physics import (CONFIGS, DATA, assert_matches_the_lagrangian, check_tool, fmu_for, libration_frequencies, linearize,
                     normalized_json)

ALL_CONFIGS = sorted(CONFIGS.glob("*.yaml")) + [DATA / "general_tree.yaml"]


@pytest.mark.parametrize("config", ALL_CONFIGS, ids=lambda p: p.stem)
def test_fast_equations_match_the_differentiated_lagrangian(config, tmp_path):
    assert_matches_the_lagrangian(normalized_json(config, tmp_path), bound=1e-9)


@pytest.mark.parametrize("config", ALL_CONFIGS, ids=lambda p: p.stem)
def test_derivative_evaluation_allocates_nothing(config, tmp_path):
    (row,) = check_tool("allocations", str(normalized_json(config, tmp_path)))
    assert row["allocations_per_evaluation"] == 0


def two_level_tree():
    """A rigid hub with four 4-mode booms, each carrying a 4-mode beam at its tip (67 coordinates):
    a tip beam's modes meet its own boom's, the attitude's and nobody else's."""
    config = hub_and_beams(4, 4)
    for b in range(4):
        config["bodies"].append({"name": f"tip{b}", "kind": "beam", "parent": f"beam{b}", "attach": [20.0, 0.0, 0.0],
                                 "orientation": [0.0, 0.0, 30.0], "mass": 5.0, "length": 10.0,
                                 "frequency": 0.5 + 0.1 * b, "modes": 4})
    config["name"] = "hub_two_level"
    return config


@pytest.mark.parametrize("config", [hub_and_beams(7, 4), two_level_tree()], ids=["hub_7x4", "hub_two_level"])
def test_large_trees_are_solved_by_the_tree_factorization(config, tmp_path):
    """Trees large enough for the tree-sparse factorization of the augmented mass matrix
    (tree_solver.hpp): accelerations against a dense solve of the Lagrangian equations, directional
    derivatives against differences, no allocation."""
    spec = normalized(config, tmp_path)
    rows = assert_matches_the_lagrangian(spec, bound=1e-12, samples=2)
    assert all(row["tree_factorization"] for row in rows)
    for row in check_tool("jacobian", str(spec), "1"):
        assert row["ok"] and row["max_error"] < 1e-6, row
    (row,) = check_tool("allocations", str(spec))
    assert row["allocations_per_evaluation"] == 0


@pytest.mark.parametrize("name", ["insat2", "pmc"])
def test_small_trees_keep_the_dense_cholesky(name, tmp_path):
    (row,) = check_tool("lagrangian", str(normalized_json(CONFIGS / f"{name}.yaml", tmp_path)), "1")
    assert not row["tree_factorization"]


def test_mode_shapes_satisfy_their_boundary_conditions():
    rows = check_tool("modes")
    # Table 2-1 / Blevins: cantilever and free-free beam eigenvalues.
    cantilever = [1.875104068712, 4.694091132974, 7.854757438238, 10.995540734875]
    free_free = [4.730040744863, 7.853204624096, 10.995607838002, 14.137165491257]
    for row, bc, bf in zip(rows, cantilever, free_free):
        beta = row["cantilever_beta"]
        assert beta == pytest.approx(bc, abs=1e-9)
        psi0, dpsi0, d2psi1, d3psi1, tip = row["cantilever"]
        assert abs(psi0) < 1e-12 and abs(dpsi0) < 1e-12 * beta
        assert abs(d2psi1) < 1e-10 * beta**2 and abs(d3psi1) < 1e-10 * beta**3
        assert tip == pytest.approx(1.0, abs=1e-14)
        beta = row["free_free_beta"]
        assert beta == pytest.approx(bf, abs=1e-9)
        d2psi0, d3psi0, d2psi1, d3psi1, tip = row["free_free"]
        for value, k in ((d2psi0, 2), (d3psi0, 3), (d2psi1, 2), (d3psi1, 3)):
            assert abs(value) < 1e-10 * beta**k
        assert tip == pytest.approx(1.0, abs=1e-14)


def euler_roll_yaw_matrix(ixx, iyy, izz, n):
    """Linearized roll-yaw dynamics from Euler's equations with the gravity-gradient
    torque 3 n^2 l x I l, for small rotations (e_y about Y_s, e_z about Z_s)."""
    return np.array([
        [0, 0, 1, 0],
        [0, 0, 0, 1],
        [-(ixx - izz) * n**2 / iyy, 0, 0, n - (ixx - izz) * n / iyy],
        [0, (iyy - ixx) * n**2 / izz + 3 * n**2 * (iyy - ixx) / izz, -n - (iyy - ixx) * n / izz, 0],
    ])


def test_small_libration_frequencies_match_linear_theory():
    ixx, iyy, izz, period = 3000.0, 1000.0, 2500.0, 5400.0
    n = 2 * np.pi / period
    with PlantFunction(fmu_for(DATA / "rigid_diagonal.yaml")) as plant:
        A = linearize(plant, np.zeros(plant.nx))
    got = libration_frequencies(A)
    pitch = n * np.sqrt(3 * (izz - iyy) / ixx)
    roll_yaw = libration_frequencies(euler_roll_yaw_matrix(ixx, iyy, izz, n))
    expected = np.sort(np.concatenate([[pitch], roll_yaw]))
    assert got == pytest.approx(expected, rel=1e-4)


def test_beam_and_plate_frequencies_on_a_heavy_hub():
    cantilever = [1.875104068712, 4.694091132974, 7.854757438238]
    m, l = 10.0, 20.0
    beam = [b**2 * np.sqrt(ei / (m * l**3)) for ei in (9000.0, 4000.0) for b in cantilever]
    mp, lp, wp, D = 10.0, 8.0, 2.0, 500.0
    plate = [b**2 * np.sqrt(D * wp / (mp * lp**3)) for b in cantilever[:2]]
    with PlantFunction(fmu_for(DATA / "beam_on_heavy_hub.yaml")) as plant:
        A = linearize(plant, np.zeros(plant.nx))
    got = libration_frequencies(A)
    got = got[got > 1e-3]  # the libration of a 1e9 s orbit is far below
    for omega in beam + plate:
        assert np.min(np.abs(got / omega - 1)) < 1e-3, (omega, got)
