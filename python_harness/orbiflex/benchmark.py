"""Benchmark of the dynamics core (issue: the dynamics core, item 7).

``python -m orbiflex.benchmark [CONFIG.yaml ...]`` prints, per configuration,
the microseconds per ``fmi2SetContinuousStates`` + ``fmi2GetDerivatives``
pair called through ctypes (what an importer pays), the microseconds per
evaluation of the C++ core alone (``orbiflex-check bench``), and the wall
seconds per simulated orbit of ``pmc`` with fmpy's CVode at rtol 1e-8.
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

from .fmu.build import REPO, build_fmu, core_binary
from .config import load_config, write_normalized_json
from .fmu.plant import PlantFunction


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
    simulate_fmu(str(fmu_path), relative_tolerance=rtol, output=["pitch"])
    return time.perf_counter() - start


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
    return 0


if __name__ == "__main__":
    sys.exit(main())
