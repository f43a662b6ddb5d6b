"""orbiflex.linearize: the state space from the FMU's exact directional derivatives, against finite
differences, against the frequencies of free small-amplitude motion, and designs on it in the loop
(thesis §4.2: the FEL's nominal orientation is unstable)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

import orbiflex
from orbiflex.control.closed_loop import simulate_closed_loop
from orbiflex.control.designs import linearize_fd, lqr_design, place_design, state_feedback
from orbiflex.errors import SimulationError
from orbiflex.fmu import PlantFunction
from physics import CONFIGS, fmu_for

ANGLES = ("pitch", "roll", "yaw")


@pytest.fixture(scope="module")
def fel(tmp_path_factory):
    fmu = fmu_for(CONFIGS / "fel.yaml", tmp_path_factory.mktemp("fel"))
    return fmu, orbiflex.linearize(fmu, at="equilibrium")


def test_the_exact_linearization_agrees_with_central_differences(fel):
    fmu, linear = fel
    x0 = np.array(list(linear.operating_point.x.values()))
    fd = linearize_fd(fmu, x0, relative_step=1e-4)
    A, A_fd = np.asarray(linear.A), np.asarray(fd.A)
    B, B_fd = np.asarray(linear.B), np.asarray(fd.B)
    # Central differences err by ~h^2 f''' / 6 and by rounding ~eps f / h: ~1e-7 of the largest entries.
    assert np.abs(A - A_fd).max() < 1e-6 * np.abs(A).max()
    assert np.abs(B - B_fd).max() < 1e-6 * np.abs(B).max()
    assert linear.operating_point.x["yaw"] == pytest.approx(math.radians(0.7437), abs=math.radians(1e-4))
    assert np.max(np.linalg.eigvals(A).real) > 1e-4   # the unstable libration of §4.2


def test_eigenvalues_match_the_frequencies_of_free_small_motion(fel):
    """Start on the real part of an eigenvector of a stable oscillatory pair: the linear response is
    Re(v e^(lambda t)); the zero crossings of the free nonlinear motion (the FMU's own CVODE at rtol 1e-11,
    every state's start value set) give |Im lambda| (measured: pitch 9e-9, the first three appendage modes
    2e-11 relative)."""
    fmu, linear = fel
    A = np.asarray(linear.A)
    names = [s.replace("__", ".") for s in linear.state_labels]
    x_eq = np.array([linear.operating_point.x[n] for n in names])
    eigenvalues, vectors = np.linalg.eig(A)
    oscillatory = [k for k in np.argsort(np.abs(eigenvalues.imag))
                   if eigenvalues[k].imag > 1e-6 and abs(eigenvalues[k].real) < 1e-3 * abs(eigenvalues[k])]
    checked = 0
    for k in oscillatory[:4]:   # the slowest four: libration and the first appendage modes
        v = vectors[:, k].real
        n = len(names) // 2
        dominant = int(np.argmax(np.abs(v[:n]) / np.array([0.1 if name in ANGLES else 1e-3 for name in names[:n]])))
        scale = (1e-4 if names[dominant] in ANGLES else 1e-6) / abs(v[dominant])
        period = 2 * math.pi / eigenvalues[k].imag
        t_end = 4 * period   # nonlinear, but at 1e-4 rad / 1e-6 m the frequency shift is ~1e-8
        run = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=t_end, relative_tolerance=1e-11,
                           output_interval=t_end / 8000, start_values=dict(zip(names, x_eq + scale * v)),
                           output=[names[dominant]])
        t, y = run["time"], run[names[dominant]] - x_eq[dominant]
        change = np.sign(y[:-1]) != np.sign(y[1:])
        crossings = t[:-1][change] - y[:-1][change] / np.diff(y)[change] * np.diff(t)[change]
        measured = math.pi / np.mean(np.diff(crossings))
        # The issue asks for 1 %; the zero crossings of 4 periods at 8000 samples resolve ~1e-8.
        assert measured == pytest.approx(eigenvalues[k].imag, rel=1e-6), names[dominant]
        checked += 1
    assert checked == 4


def test_designs_on_the_linearization_stabilize_the_nonlinear_fel(fel):
    """LQR and pole placement on the exact linearization, in the loop as python-control systems
    about the operating point, bring the flexible FEL from 1 deg off the equilibrium back to it."""
    fmu, linear = fel
    names = [s.replace("__", ".") for s in linear.state_labels]
    with PlantFunction(fmu) as plant:
        period = plant.get(["orbit.period"])[0]
    n = 2 * math.pi / period
    weights = np.zeros(len(names))
    weights[[names.index(a) for a in ANGLES]] = 1 / math.radians(0.01) ** 2
    weights[[names.index(a + "_rate") for a in ANGLES]] = 1 / (math.radians(0.01) * 20 * n) ** 2
    lqr = lqr_design(linear, np.diag(weights), np.eye(3))
    assert np.max(lqr.closed_loop_poles.real) < 0
    x0 = np.array([linear.operating_point.x[name] for name in names])
    start = x0.copy()
    start[[names.index(a) for a in ANGLES]] += math.radians(1.0)
    run = simulate_closed_loop(fmu, lqr, t_end=0.2 * period, x0=start, rtol=1e-8)
    for angle in ANGLES:
        assert abs(run["states"][angle][-1] - linear.operating_point.x[angle]) < math.radians(1e-3)
    # Pole placement: move the unstable and slow poles left, keep the rest (a real design keeps
    # the appendage modes); the closed loop has the poles asked for.
    poles = np.linalg.eigvals(np.asarray(linear.A))
    target = np.where(poles.real > -1e-3, -np.abs(poles) - 2e-3, poles)
    target = np.where(np.abs(target.imag) < 1e-9, target.real, target)
    placed = place_design(linear, target)
    assert np.sort_complex(placed.closed_loop_poles) == pytest.approx(np.sort_complex(target), rel=1e-6, abs=1e-9)
    with pytest.raises(ValueError, match="the gain must be 3 x"):
        state_feedback(linear, np.zeros((2, len(names))))


def test_bad_linearization_requests_are_refused(fel):
    fmu, _ = fel
    with pytest.raises(SimulationError, match="did you mean pitch"):
        orbiflex.linearize(fmu, at={"pich": 0.1})
    with pytest.raises(SimulationError, match="not an input"):
        orbiflex.linearize(fmu, inputs=["pitch"])
    with pytest.raises(SimulationError, match="must have"):
        orbiflex.linearize(fmu, at=[0.0, 1.0])
