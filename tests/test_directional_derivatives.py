"""Exact directional derivatives through fmi2GetDirectionalDerivative.

The FMU differentiates its equations of motion by forward-mode automatic
differentiation (fmu_src/model/linearization.hpp). Here, through fmpy:

* the derivatives of all state derivatives and of a selection of outputs with
  respect to every state and input against Richardson-extrapolated central
  differences of the FMU's own values, for every configuration;
* the derivatives with respect to the inputs against the reduced mass matrix
  M~ the FMU reports (Eq. 5.8a): d(q_r_dd)/dQ_r = M~^-1, and the body torque
  enters through E^T (Eq. 2.2);
* references that are not a state or input (knowns) or not a derivative or
  output (unknowns) give fmi2Error with a message, not a crash.

Also orbiflex-check jacobian: the same comparison in C++ at random states and
times for every configuration, with M^-1 from the differentiated Lagrangian.
"""
from __future__ import annotations

import re

import numpy as np
import pytest

from orbiflex.errors import SimulationError
from orbiflex.fmu import PlantFunction
from physics import CONFIGS, DATA, check_tool, fmu_for, normalized_json

ALL_CONFIGS = sorted(CONFIGS.glob("*.yaml")) + [DATA / "general_tree.yaml"]

#: The selected outputs by quantity: the rows of one quantity share one magnitude.
QUANTITIES = {
    "flt.M": r"flt\.M_\d\d",
    "flt.F": r"flt\.F_\d",
    "angular_velocity": r"angular_velocity\.[xyz]",
    "tip": r".+\.tip(_[yz])?",
    "tip_elastic": r".+\.tip_elastic(_[yz])?",
    "pointing": r"pointing\.(x|y|z|total)",
    "energy": r"energy\.(kinetic|potential|jacobi)",
}

#: During sfu's deployment (0-600 s) and mss's slew (0-300 s).
TIME = 150.0
#: Relative difference step (of the state's size, at least its nominal; inputs: N m).
STEP = 1e-3
#: Richardson-extrapolated central differences have truncation error ~STEP^4 = 1e-12
#: and rounding ~1e-16 F_i / r_i; the C++ check measures at most 4e-9 (orbiflex-check jacobian).
TOLERANCE = 1e-6


def selected_outputs(plant):
    names, quantity = [], []
    for name, v in plant.variables.items():
        if v.causality != "output":
            continue
        for key, pattern in QUANTITIES.items():
            if re.fullmatch(pattern, name):
                names.append(name)
                quantity.append(key)
    return names, quantity


def values(plant, x, inputs, outputs, t):
    """State derivatives then the outputs at (t, x, inputs)."""
    return np.concatenate([plant.derivatives(x, t=t, inputs=inputs), plant.get(outputs)])


def jacobians(config, t=TIME):
    """AD and finite-difference changes over the steps, rows (derivatives, outputs),
    columns (states, inputs); the row magnitudes; and the plant's names."""
    rng = np.random.default_rng(19920101)
    with PlantFunction(fmu_for(config)) as plant:
        outputs, quantity = selected_outputs(plant)
        states = plant.state_names
        inputs = [n for n, v in plant.variables.items() if v.causality == "input"]
        derivatives = [d.variable.name for d in plant.description.derivatives]
        nominal = np.array([float(plant.variables[n].nominal or 1.0) for n in states])
        x = plant.x0 + 3.0 * nominal * rng.uniform(-1, 1, plant.nx)
        u = dict(zip(inputs, rng.uniform(-1, 1, len(inputs))))
        knowns = states + inputs
        size = np.concatenate([np.maximum(nominal, np.abs(x)), np.ones(len(inputs))])
        unknown_refs = [plant.vr(n) for n in derivatives + outputs]
        f0 = values(plant, x, u, outputs, t)
        ad = np.empty((len(unknown_refs), len(knowns)))
        fd = np.empty_like(ad)
        for j, name in enumerate(knowns):
            h = STEP * size[j]

            def central(step):
                xp, xm, up, um = x.copy(), x.copy(), dict(u), dict(u)
                if j < plant.nx:
                    xp[j] += step
                    xm[j] -= step
                else:
                    up[name] += step
                    um[name] -= step
                return (values(plant, xp, up, outputs, t) - values(plant, xm, um, outputs, t)) / (2 * step)

            fd[:, j] = h * (4 * central(h / 2) - central(h)) / 3
            plant.derivatives(x, t=t, inputs=u)  # the point of the derivative
            ad[:, j] = h * np.array(plant._fmu.getDirectionalDerivative(unknown_refs, [plant.vr(name)], [1.0]))
        rows = [f"d{i}" for i in range(len(derivatives))] + quantity  # derivatives each alone
        magnitude = np.array([max(abs(f0[k]) for k in range(len(rows)) if rows[k] == r) for r in rows])
        return ad, fd, f0, magnitude, derivatives + outputs, knowns, x


def assert_agree(ad, fd, magnitude, unknowns, knowns):
    change = np.abs(ad).max(axis=1)
    # Below 1e-7 of the quantity's magnitude a change is rounding (see orbiflex-check jacobian).
    scale = np.maximum.reduce([change, 1e-7 * magnitude, np.full_like(change, 1e-15)])
    error = np.abs(ad - fd) / scale[:, None]
    i, j = np.unravel_index(np.argmax(error), error.shape)
    assert error.max() < TOLERANCE, (unknowns[i], knowns[j], ad[i, j], fd[i, j])
    zero = change == 0  # AD: no dependence at all; the differences must agree
    assert np.all(np.abs(fd[zero]) <= 1e-12 * np.maximum(magnitude[zero], 1.0)[:, None])


@pytest.mark.parametrize("config", ALL_CONFIGS, ids=lambda p: p.stem)
def test_directional_derivatives_match_central_differences(config):
    ad, fd, _, magnitude, unknowns, knowns, _ = jacobians(config)
    assert_agree(ad, fd, magnitude, unknowns, knowns)


@pytest.mark.parametrize("config", ALL_CONFIGS, ids=lambda p: p.stem)
def test_nothing_depends_on_what_the_model_structure_leaves_out(config):
    """ModelStructure's dependencies (what a sparse Jacobian is built from) cover
    every nonzero directional derivative."""
    rng = np.random.default_rng(7)
    with PlantFunction(fmu_for(config)) as plant:
        md = plant.description
        inputs = [n for n, v in plant.variables.items() if v.causality == "input"]
        nominal = np.array([float(plant.variables[n].nominal or 1.0) for n in plant.state_names])
        plant.derivatives(plant.x0 + 3.0 * nominal * rng.uniform(-1, 1, plant.nx), t=TIME,
                          inputs=dict(zip(inputs, rng.uniform(-1, 1, len(inputs)))))
        unknowns = list(md.derivatives) + list(md.outputs)
        refs = [u.variable.valueReference for u in unknowns]
        undeclared = []
        for known in plant.state_names + inputs:
            column = plant._fmu.getDirectionalDerivative(refs, [plant.vr(known)], [1.0])
            undeclared += [(u.variable.name, known) for u, d in zip(unknowns, column)
                           if d != 0 and known not in {v.name for v in u.dependencies}]
    assert undeclared == []


def test_at_a_time_event_the_derivatives_belong_to_the_left_limit():
    """sfu's constant-rate deployment stops at 600 s (a time event not yet
    processed): the values and their derivatives are those before the rates jump."""
    ad, fd, _, magnitude, unknowns, knowns, _ = jacobians(CONFIGS / "sfu.yaml", t=600.0)
    assert_agree(ad, fd, magnitude, unknowns, knowns)
    after, *_ = jacobians(CONFIGS / "sfu.yaml", t=600.0 + 1e-3)
    assert np.abs(after - ad).max() > 1e-6 * np.abs(ad).max()  # the right limit differs


@pytest.mark.parametrize("config", ALL_CONFIGS, ids=lambda p: p.stem)
def test_input_derivatives_are_the_inverse_reduced_mass_matrix(config):
    with PlantFunction(fmu_for(config)) as plant:
        x = plant.x0.copy()
        x[:3] = [0.1, -0.2, 0.3]
        n = plant.nx // 2
        plant.derivatives(x, t=TIME)
        accel = [plant.vr(d.variable.name) for d in plant.description.derivatives][n:n + 3]
        M = plant.get([f"flt.M_{i}{j}" for i in range(1, 4) for j in range(1, 4)]).reshape(3, 3)
        fmu = plant._fmu
        generalized = np.array([fmu.getDirectionalDerivative(accel, [plant.vr(f"Q_{a}")], [1.0])
                                for a in ("pitch", "roll", "yaw")]).T
        body = np.array([fmu.getDirectionalDerivative(accel, [plant.vr(f"torque_{a}")], [1.0]) for a in "xyz"]).T
    assert M @ generalized == pytest.approx(np.eye(3), abs=1e-12)
    roll, yaw = x[1], x[2]
    E = np.array([[np.cos(roll) * np.cos(yaw), -np.sin(yaw), 0],
                  [-np.sin(roll), 0, 1],
                  [np.cos(roll) * np.sin(yaw), np.cos(yaw), 0]])  # Eq. (2.2)
    assert body == pytest.approx(generalized @ E.T, rel=1e-12, abs=1e-14 * np.abs(generalized).max())


@pytest.mark.parametrize("config", ALL_CONFIGS, ids=lambda p: p.stem)
def test_the_cpp_core_matches_central_differences_and_the_lagrangian(config, tmp_path):
    rows = check_tool("jacobian", str(normalized_json(config, tmp_path)), "2")
    assert len(rows) == 2
    for row in rows:
        assert row["ok"], row
        assert row["max_error"] < TOLERANCE, row
        assert row["zero_row_change"] < 1e-12, row
        assert row["input_error"] < 1e-10, row


def test_the_directional_derivative_allocates_nothing(tmp_path):
    (row,) = check_tool("tangent-bench", str(normalized_json(CONFIGS / "pmc.yaml", tmp_path)))
    assert row["allocations_per_direction"] == 0
    assert row["allocations_all_outputs"] == 0


def test_bad_references_give_errors():
    with PlantFunction(fmu_for(DATA / "general_tree.yaml")) as plant:
        fmu = plant._fmu
        der = plant.vr(plant.description.derivatives[0].variable.name)
        cases = [
            ([der], [plant.vr("energy.kinetic")], "known energy.kinetic (output) is neither a state nor an input"),
            ([der], [plant.vr("tipmass.mass")], "known tipmass.mass (parameter) is neither a state nor an input"),
            ([plant.vr("tipmass.mass")], [plant.vr("pitch")],
             "unknown tipmass.mass (parameter) is neither a state derivative nor an output"),
            ([der], [100000], "value reference 100000 does not exist"),
            ([100000], [plant.vr("pitch")], "value reference 100000 does not exist"),
        ]
        for unknown, known, message in cases:   # fmi2Error, with the FMU's message in the exception
            with pytest.raises(SimulationError, match=re.escape(message)):
                plant.directional_derivative(unknown, known, [1.0])
        # still alive and consistent after the refused calls
        assert np.all(np.isfinite(plant.derivatives(plant.x0)))
        assert np.all(np.isfinite(fmu.getDirectionalDerivative([der], [plant.vr("pitch_rate")], [1.0])))
        # a state is an output too: its derivative along a seed is the seed's component
        assert fmu.getDirectionalDerivative([plant.vr("pitch"), plant.vr("roll")], [plant.vr("pitch")], [2.0]) == [2.0, 0.0]
