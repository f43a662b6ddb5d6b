"""Benchmark of the dynamics core (issue: the dynamics core, item 7).

``python -m orbiflex.benchmark [CONFIG.yaml ...]`` prints, per configuration,
the microseconds per ``fmi2SetContinuousStates`` + ``fmi2GetDerivatives``
pair called through ctypes (what an importer pays), the microseconds per
evaluation of the C++ core alone (``orbiflex-check bench``), the wall
seconds per simulated orbit of ``pmc`` with fmpy's CVode at rtol 1e-8, and
one ``pmc`` orbit as Co-Simulation (10-s communication steps, the FMU's
own CVODE) beside fmpy's Model Exchange + CVode at the same tolerance, with
the internal steps, right-hand sides and Jacobians of each.
"""
from __future__ import annotations

import argparse
import ctypes
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

from .build import REPO, build_fmu, core_binary
from .config import load_config, write_normalized_json
from .fmu import PlantFunction


def fmi_derivative_microseconds(fmu_path, *, calls=20000):
    """Mean microseconds of one state update plus one fmi2GetDerivatives."""
    with PlantFunction(fmu_path) as plant:
        fmu, comp, nx = plant._fmu, plant._fmu.component, plant.nx
        x = (ctypes.c_double * nx)(*plant.x0)
        dx = (ctypes.c_double * nx)()
        set_states, get_derivatives = fmu.fmi2SetContinuousStates, fmu.fmi2GetDerivatives
        start = time.perf_counter()
        for i in range(calls):
            x[0] = 1e-3 * (i % 7)  # a new state each call: no cached evaluation
            set_states(comp, x, nx)
            get_derivatives(comp, dx, nx)
        return 1e6 * (time.perf_counter() - start) / calls, nx // 2


def core_microseconds(config):
    """Microseconds per evaluation of the core alone, from orbiflex-check."""
    with tempfile.TemporaryDirectory() as tmp:
        spacecraft = Path(tmp) / "spacecraft.json"
        write_normalized_json(load_config(config), spacecraft)
        out = subprocess.run([str(core_binary("orbiflex-check")), "bench", str(spacecraft)],
                             capture_output=True, text=True, check=True).stdout
    return json.loads(out)["microseconds_per_evaluation"]


def seconds_per_orbit(fmu_path, *, rtol=1e-8):
    """Wall seconds for one orbit with fmpy's CVode at the default output interval."""
    start = time.perf_counter()
    simulate_fmu(str(fmu_path), fmi_type="ModelExchange", relative_tolerance=rtol, output=["pitch"])
    return time.perf_counter() - start


def cosimulation_against_model_exchange(fmu_path, *, rtol=1e-8, communication_step=10.0):
    """One orbit as CS (the FMU's CVODE, ``communication_step``) and as ME (fmpy's CVode, the
    default output interval), in this process one after the other.

    Returns ``{"cs": {...}, "me": {...}}``, each with ``wall`` [s], ``steps``, ``rhs`` and
    ``jacobians`` (ME: CVode's own counts, its difference-quotient right-hand sides included in
    ``rhs``), and the largest difference of the final pitch, roll and yaw [rad].
    """
    from fmpy.sundials import CVodeSolver
    from fmpy.sundials.libraries import sundials_cvode

    messages = []

    def logger(component, instance, status, category, message):
        messages.append(message.decode())

    start = time.perf_counter()
    cs = simulate_fmu(str(fmu_path), fmi_type="CoSimulation", relative_tolerance=rtol,
                      output_interval=communication_step, output=["pitch", "roll", "yaw"], debug_logging=True,
                      logger=logger)
    cs_wall = time.perf_counter() - start
    counters = next(m for m in messages if m.startswith("Co-Simulation counters"))
    cs_steps, cs_rhs, cs_jacobians = (int(w) for w in counters.replace(",", " ").split() if w.isdigit())

    solvers, original_step = [], CVodeSolver.step

    def step(self, t, t_next):  # remember fmpy's CVode instance to read its counters
        if not solvers or solvers[-1] is not self:
            solvers.append(self)
        return original_step(self, t, t_next)

    CVodeSolver.step = step
    try:
        start = time.perf_counter()
        me = simulate_fmu(str(fmu_path), fmi_type="ModelExchange", relative_tolerance=rtol, output=["pitch", "roll", "yaw"])
        me_wall = time.perf_counter() - start
    finally:
        CVodeSolver.step = original_step
    counts = {}
    for name in ("CVodeGetNumSteps", "CVodeGetNumRhsEvals", "CVodeGetNumJacEvals", "CVodeGetNumLinRhsEvals"):
        value = ctypes.c_long()
        getattr(sundials_cvode, name)(ctypes.c_void_p(solvers[-1].cvode_mem), ctypes.byref(value))
        counts[name] = value.value
    difference = max(abs(float(cs[a][-1]) - float(me[a][-1])) for a in ("pitch", "roll", "yaw"))
    return {"cs": {"wall": cs_wall, "steps": cs_steps, "rhs": cs_rhs, "jacobians": cs_jacobians},
            "me": {"wall": me_wall, "steps": counts["CVodeGetNumSteps"],
                   "rhs": counts["CVodeGetNumRhsEvals"] + counts["CVodeGetNumLinRhsEvals"],
                   "jacobians": counts["CVodeGetNumJacEvals"]},
            "final_attitude_difference": difference}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m orbiflex.benchmark", description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="*", help="configurations (default: configs/*.yaml)")
    args = parser.parse_args(argv)
    configs = [Path(c) for c in args.configs] or sorted((REPO / "configs").glob("*.yaml"))
    print(f"{'configuration':<20} {'N_q':>4} {'FMI us/deriv':>13} {'core us/eval':>13}")
    for config in configs:
        fmu = build_fmu(config, Path(tempfile.mkdtemp()) / f"{config.stem}.fmu")
        us, nq = fmi_derivative_microseconds(fmu)
        print(f"{config.stem:<20} {nq:>4} {us:>13.2f} {core_microseconds(config):>13.2f}", flush=True)
    pmc = REPO / "configs" / "pmc.yaml"
    if pmc.exists():
        fmu = build_fmu(pmc, Path(tempfile.mkdtemp()) / "pmc.fmu")
        print(f"pmc: {seconds_per_orbit(fmu):.2f} wall seconds per orbit (CVode, rtol 1e-8)")
        runs = cosimulation_against_model_exchange(fmu)
        for label, run in (("CS, 10-s steps, the FMU's CVODE", runs["cs"]), ("ME, fmpy's CVode", runs["me"])):
            print(f"pmc orbit at rtol 1e-8, {label:<33}: {run['wall']:6.2f} s wall, {run['steps']} steps, "
                  f"{run['rhs']} right-hand sides, {run['jacobians']} Jacobians")
        print(f"pmc: final attitude CS - ME: {runs['final_attitude_difference']:.2e} rad")
    return 0


if __name__ == "__main__":
    sys.exit(main())
