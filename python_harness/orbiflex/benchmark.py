"""Benchmark of the dynamics core and its FMI path.

``python -m orbiflex.benchmark [CONFIG.yaml ...]`` prints, in one run:

* the microseconds per ``fmi2SetContinuousStates`` + ``fmi2GetDerivatives``
  pair called through fmpy's ctypes functions (what an importer pays) of a
  trivial 2-state FMU (a harmonic oscillator behind the same FMI layer) and of
  each spacecraft, with the spacecraft's ratio to the trivial one;
* the microseconds per evaluation of the C++ core alone (``orbiflex-check bench``);
* the chan_mss 4-mode / 1-mode cost ratio (the thesis's Table 3-5 comparison);
* the exponent p of cost ~ N^p over a generated hub-and-beams family;
* one pmc orbit at rtol 1e-8 as Co-Simulation (10-s communication steps, the
  FMU's own CVODE) and through fmpy's Model Exchange + CVode, with the
  internal steps, right-hand sides and Jacobians of each.

Timings on a shared machine vary: each figure is the median of ``--repeats``
rounds, and the ratios are taken within each round before the median.
"""
from __future__ import annotations

import argparse
import ctypes
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from fmpy import extract, instantiate_fmu, read_model_description, simulate_fmu

from .fmu.build import REPO, build_fmu, core_binary, package_fmu, render, variable_table
from .config import load_config, write_normalized_json


def build_oscillator_fmu(output, *, omega=1.0):
    """The trivial reference FMU: resources/oscillator.json, the same library and FMI layer."""
    output = Path(output)
    with tempfile.TemporaryDirectory() as tmp:
        resources = Path(tmp)
        (resources / "oscillator.json").write_text(json.dumps({"omega": omega}))
        return package_fmu(resources, render(variable_table(resources)), output)


class MeInstance:
    """An FMU instance in continuous-time mode, driven through fmpy's ctypes functions."""

    def __init__(self, fmu_path):
        self._dir = extract(str(fmu_path))
        md = read_model_description(self._dir)
        self.nx = md.numberOfContinuousStates
        self.fmu = instantiate_fmu(self._dir, md, fmi_type="ModelExchange")
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.fmu.enterContinuousTimeMode()
        x0 = (ctypes.c_double * self.nx)()
        self.fmu.getContinuousStates(x0, self.nx)
        self.x0 = np.array(x0)

    def microseconds_per_call(self, calls):
        """Mean microseconds of one fmi2SetContinuousStates plus one fmi2GetDerivatives."""
        comp, nx = self.fmu.component, self.nx
        x = (ctypes.c_double * nx)(*self.x0)
        dx = (ctypes.c_double * nx)()
        set_states, get_derivatives = self.fmu.fmi2SetContinuousStates, self.fmu.fmi2GetDerivatives
        start = time.perf_counter()
        for i in range(calls):
            x[0] = self.x0[0] + 1e-3 * (i % 7)  # a new state each call: no cached evaluation
            set_states(comp, x, nx)
            get_derivatives(comp, dx, nx)
        return 1e6 * (time.perf_counter() - start) / calls

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self._dir, ignore_errors=True)


def normalized(config, directory):
    """The normalized spacecraft.json of a configuration (a path or a dict) in directory."""
    if isinstance(config, dict):
        path = Path(directory) / f"{config['name']}.yaml"
        path.write_text(yaml.safe_dump(config))
        config = path
    out = Path(directory) / f"{Path(config).stem}.json"
    write_normalized_json(load_config(config), out)
    return out


def core_microseconds(spacecraft_json):
    """Microseconds per evaluation of the core alone, from orbiflex-check."""
    out = subprocess.run([str(core_binary("orbiflex-check")), "bench", str(spacecraft_json)],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)["microseconds_per_evaluation"]


def with_modes(config_path, modes):
    """The configuration with every flexible body's modes set to `modes` (plates: modes x 1)."""
    cfg = yaml.safe_load(Path(config_path).read_text())
    for body in cfg["bodies"]:
        if body["kind"] in ("beam", "plate"):
            body["modes"] = modes if body["kind"] == "beam" else [modes, 1]
    cfg["name"] = f"{cfg['name']}_{modes}modes"
    return cfg


def hub_and_beams(beams, modes):
    """A rigid hub with `beams` cantilevers of `modes` modes per direction: 2 (3 + 2 beams modes) states."""
    bodies = [{"name": "hub", "kind": "rigid", "mass": 1000.0,
               "inertia": [[800.0, 0, 0], [0, 600.0, 0], [0, 0, 700.0]]}]
    for b in range(beams):
        angle = 360.0 * b / beams
        bodies.append({"name": f"beam{b}", "kind": "beam", "parent": "hub", "attach": [0.5, 0.0, 0.0],
                       "orientation": [0.0, 0.0, angle], "mass": 10.0, "length": 20.0,
                       "frequency": 0.2 + 0.05 * b, "modes": modes})
    return {"name": f"hub_{beams}x{modes}", "description": "benchmark family",
            "orbit": {"period": 5400.0, "eccentricity": 0.0, "true_anomaly_start": 0.0, "ascending_node": 0.0,
                      "inclination": 0.0, "perigee_argument": 0.0, "frozen": False},
            "initial": {"pitch": 0.01, "roll": 0.0, "yaw": 0.0}, "bodies": bodies}


def growth_exponent(points):
    """Least-squares p of cost ~ N^p over (coordinates, microseconds) points."""
    n, us = np.log([p[0] for p in points]), np.log([p[1] for p in points])
    return float(np.polyfit(n, us, 1)[0])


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
    parser.add_argument("configs", nargs="*", help="spacecraft configurations (default: configs/*.yaml)")
    parser.add_argument("--repeats", type=int, default=5, help="rounds per figure (the median is printed)")
    parser.add_argument("--calls", type=int, default=20000, help="FMI calls per round")
    parser.add_argument("--no-orbit", action="store_true", help="skip the pmc orbit")
    args = parser.parse_args(argv)
    configs = [Path(c) for c in args.configs] or sorted((REPO / "configs").glob("*.yaml"))
    tmp = Path(tempfile.mkdtemp(prefix="orbiflex-benchmark-"))
    try:
        trivial = MeInstance(build_oscillator_fmu(tmp / "oscillator.fmu"))
        plants = [(c.stem, MeInstance(build_fmu(c, tmp / f"{c.stem}.fmu")), normalized(c, tmp)) for c in configs]
        rounds = {name: [] for name, _, _ in plants}
        ratios = {name: [] for name, _, _ in plants}
        reference = []
        for _ in range(args.repeats):
            base = trivial.microseconds_per_call(args.calls)
            reference.append(base)
            for name, plant, _ in plants:
                us = plant.microseconds_per_call(args.calls)
                rounds[name].append(us)
                ratios[name].append(us / base)
        base = statistics.median(reference)
        print(f"trivial 2-state FMU (oscillator): {base:.2f} us per setContinuousStates + getDerivatives")
        print(f"{'configuration':<20} {'states':>6} {'FMI us/call':>12} {'x trivial':>10} {'core us/eval':>13}")
        for name, plant, spacecraft in plants:
            core = statistics.median(core_microseconds(spacecraft) for _ in range(args.repeats))
            print(f"{name:<20} {plant.nx:>6} {statistics.median(rounds[name]):>12.2f} "
                  f"{statistics.median(ratios[name]):>10.2f} {core:>13.2f}", flush=True)
        for _, plant, _ in plants:
            plant.close()
        trivial.close()

        chan = REPO / "configs" / "chan_mss.yaml"
        if chan.exists():
            one, four = normalized(with_modes(chan, 1), tmp), normalized(with_modes(chan, 4), tmp)
            ratio = statistics.median(core_microseconds(four) / core_microseconds(one) for _ in range(args.repeats))
            print(f"chan_mss core cost, 4 modes / 1 mode: {ratio:.2f}x (thesis Table 3-5: 34x)")

        family = []
        for beams, modes in [(2, 1), (4, 1), (4, 2), (4, 3), (6, 3), (8, 3), (7, 4)]:
            spacecraft = normalized(hub_and_beams(beams, modes), tmp)
            n = 3 + 2 * beams * modes
            family.append((n, statistics.median(core_microseconds(spacecraft) for _ in range(args.repeats))))
        print("hub-and-beams family (coordinates: core us): " + ", ".join(f"{n}: {us:.1f}" for n, us in family))
        print(f"cost growth exponent p (cost ~ N^p, {family[0][0]} to {family[-1][0]} coordinates, "
              f"{2 * family[0][0]} to {2 * family[-1][0]} states): {growth_exponent(family):.2f}")

        pmc = REPO / "configs" / "pmc.yaml"
        if pmc.exists() and not args.no_orbit:
            runs = cosimulation_against_model_exchange(build_fmu(pmc, tmp / "pmc_orbit.fmu"))
            for label, run in (("CS, 10-s steps, the FMU's CVODE", runs["cs"]), ("ME, fmpy's CVode", runs["me"])):
                print(f"pmc orbit at rtol 1e-8, {label:<33}: {run['wall']:6.2f} s wall, {run['steps']} steps, "
                      f"{run['rhs']} right-hand sides, {run['jacobians']} Jacobians")
            print(f"pmc: final attitude CS - ME: {runs['final_attitude_difference']:.2e} rad")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
