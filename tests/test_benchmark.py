"""The counts ``python -m orbiflex.benchmark`` reads: fmpy's CVode counters of a Model Exchange run
against the right-hand sides fmpy actually called, and the points phase of a sweep's task stream."""
from __future__ import annotations

import math

import pytest
from fmpy.sundials import CVodeSolver

from orbiflex.benchmark import _points_phase, amdahl_bound, build_oscillator_fmu, model_exchange_run

OMEGA = 2.0   # rad/s


def test_model_exchange_counts_every_right_hand_side_fmpy_calls(tmp_path, monkeypatch):
    """CVode's counters (its own right-hand sides and those of its difference-quotient Jacobians)
    add up to the calls of fmpy's right-hand-side callback, fmpy reinitializes CVode at no output
    point, and the oscillator follows x = cos(omega t) from x = 1, v = 0."""
    fmu = build_oscillator_fmu(tmp_path / "oscillator.fmu", omega=OMEGA)
    calls = []
    original = CVodeSolver.f

    def counted(self, t, y, ydot, user_data):
        calls.append(t)
        return original(self, t, y, ydot, user_data)

    monkeypatch.setattr(CVodeSolver, "f", counted)
    result, run = model_exchange_run(fmu, rtol=1e-8, stop_time=20.0, output_interval=0.05)
    assert run["rhs"] == len(calls)
    assert run["jacobians"] > 0 and run["rhs"] >= run["steps"] + 2 * run["jacobians"]   # 2 states per Jacobian
    assert run["reinits"] == 0 and run["outputs"] == len(result) == 401
    t = result["time"]
    assert max(abs(x - math.cos(OMEGA * s)) for x, s in zip(result["x"], t)) < 1e-6


def test_model_exchange_restores_fmpy_after_the_run(tmp_path):
    """The counting hooks leave fmpy's CVodeSolver as it was, also when the run fails."""
    step, reset = CVodeSolver.step, CVodeSolver.reset
    fmu = build_oscillator_fmu(tmp_path / "oscillator.fmu")
    model_exchange_run(fmu, stop_time=1.0)
    with pytest.raises(Exception):
        model_exchange_run(tmp_path / "missing.fmu")
    assert (CVodeSolver.step, CVodeSolver.reset) == (step, reset)


def test_points_phase_from_a_task_stream():
    """Two workers: the first point starts at 10 s, the last ends at 19 s on worker a, worker b's
    last at 18 s; 13.5 s of the 2 x 9 s computed points (a shipping task is not a point)."""
    def task(key, worker, *spans):
        return {"key": key, "worker": worker,
                "startstops": [{"action": "transfer", "start": 0.0, "stop": 1.0}]
                + [{"action": "compute", "start": a, "stop": b} for a, b in spans]}

    tasks = [task("_evaluate_shipped-1", "a", (10.0, 14.0)), task("_evaluate_shipped-2", "b", (10.5, 14.5)),
             task("_evaluate_shipped-3", "a", (14.0, 19.0)), task("_evaluate_shipped-4", "b", (15.0, 15.5)),
             task("_evaluate_shipped-5", "b", (18.0, 18.0)), task("scatter-x", "a", (9.0, 19.5))]
    phase = _points_phase(tasks, workers=2)
    assert phase == {"first": 10.0, "last": 19.0, "busy": 13.5 / 18.0, "apart": 1.0}


def test_amdahl_bound():
    """No serial part: the workers' number; all serial: 1; 10 % serial on 2 workers: 1 / 0.55."""
    assert amdahl_bound(20.0, 0.0, 2) == 2.0
    assert amdahl_bound(20.0, 20.0, 2) == 1.0
    assert amdahl_bound(20.0, 2.0, 2) == pytest.approx(1 / 0.55)
