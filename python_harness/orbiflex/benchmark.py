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
  internal steps, right-hand sides and Jacobians of each; and what bounds the ME orbit: fmpy's
  cost per right-hand side with the trivial FMU (the oscillator through the same ME + CVode path
  over the same span), the floor it sets for pmc's right-hand sides (fmpy's CVode rebuilds a
  difference-quotient Jacobian, one right-hand side per state, once the last one is 51 steps old,
  CVODE's default, and calls Python for each right-hand side: no FMU changes either), the pmc
  FMU's own share, and whether the output interval changes the count (fmpy reinitializes CVode
  after events only);
* a closed loop of the insat2 plant and its qclc controller FMU sampled every second through
  the Co-Simulation interface against the plant alone stepped the same way (the open loop: free,
  and driven by the torques the loop applied), in CPU seconds of this process (the FMUs run in
  it), and the wall time of ``orbiflex control configs/insat2.yaml --controller qclc --orbits
  0.05`` as run by default (continuous, Model Exchange) and sampled every second (Co-Simulation),
  FMU builds included (``--no-loop`` skips these);
* the points per minute of a co-design sweep on one and on two Dask workers, with the CPU
  seconds per second each worker got, this process got (the client, the local cluster's
  scheduler and nannies, the FMU build and the report) and every other process of the machine
  got (the workers' add up to their number only when nothing else wants the cores), the seconds
  each run spent before its first point started (the FMU build, shipping it) and after its last
  ended (the results, table and plot), and the ratio two workers can reach at most with that
  serial part (``--no-sweep`` skips it).

Timings on a shared machine vary: each figure is the median of ``--repeats``
rounds, and the ratios are taken within each round before the median.
"""
from __future__ import annotations

import argparse
import ctypes
import importlib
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
from fmpy import read_model_description, simulate_fmu

from .fmu.build import REPO, build_fmu, core_binary, package_fmu, variable_table
from .fmu.plant import PlantFunction
from .config import load_config, write_normalized_json

sys.path.insert(0, str(REPO))
from model_description.generate import render  # noqa: E402  (repository module)


#: The reference FMU's modelIdentifier (its binary's name).
OSCILLATOR_IDENTIFIER = "orbiflex_oscillator"


def build_oscillator_fmu(output, *, omega=1.0):
    """The trivial reference FMU: resources/oscillator.json, the same library and FMI layer."""
    output = Path(output)
    with tempfile.TemporaryDirectory() as tmp:
        resources = Path(tmp)
        (resources / "oscillator.json").write_text(json.dumps({"omega": omega}))
        xml = render(variable_table(resources), model_identifier=OSCILLATOR_IDENTIFIER)
        return package_fmu(resources, xml, output, model_identifier=OSCILLATOR_IDENTIFIER)


class MeInstance(PlantFunction):
    """A plant FMU (Model Exchange, continuous-time mode) timed through fmpy's ctypes functions."""

    def microseconds_per_call(self, calls):
        """Mean microseconds of one fmi2SetContinuousStates plus one fmi2GetDerivatives."""
        comp, nx = self._fmu.component, self.nx
        x = (ctypes.c_double * nx)(*self.x0)
        dx = (ctypes.c_double * nx)()
        set_states, get_derivatives = self._fmu.fmi2SetContinuousStates, self._fmu.fmi2GetDerivatives
        start = time.perf_counter()
        for i in range(calls):
            x[0] = self.x0[0] + 1e-3 * (i % 7)  # a new state each call: no cached evaluation
            set_states(comp, x, nx)
            get_derivatives(comp, dx, nx)
        return 1e6 * (time.perf_counter() - start) / calls


def per_call_microseconds(trivial, plants, *, calls, repeats):
    """Microseconds per call (:meth:`MeInstance.microseconds_per_call`) of the trivial FMU and of each
    of ``plants`` (``{name: MeInstance}``), over ``repeats`` rounds of ``calls`` each: the trivial FMU's
    median and ``{name: (median, median ratio to the trivial FMU)}``, each ratio taken within its round."""
    reference, rounds, ratios = [], {name: [] for name in plants}, {name: [] for name in plants}
    for _ in range(repeats):
        base = trivial.microseconds_per_call(calls)
        reference.append(base)
        for name, plant in plants.items():
            us = plant.microseconds_per_call(calls)
            rounds[name].append(us)
            ratios[name].append(us / base)
    return statistics.median(reference), {name: (statistics.median(rounds[name]), statistics.median(ratios[name]))
                                          for name in plants}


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


def model_exchange_run(fmu_path, *, rtol=1e-8, stop_time=None, output_interval=None, output=None):
    """``simulate_fmu`` through Model Exchange and fmpy's CVode (its defaults: BDF, a dense
    difference-quotient Jacobian), in this process.

    Returns ``(result, run)``: fmpy's result and ``{"wall": s, "steps", "rhs", "jacobians",
    "reinits", "outputs"}``, CVode's own counts (``rhs`` includes the right-hand sides of the
    difference-quotient Jacobians), the CVodeReInit calls fmpy made (it makes one after each event)
    and the output points.
    """
    from fmpy.sundials import CVodeSolver
    from fmpy.sundials.libraries import sundials_cvode

    solvers, reinits = [], []
    original_step, original_reset = CVodeSolver.step, CVodeSolver.reset

    def step(self, t, t_next):  # remember fmpy's CVode instance to read its counters
        if not solvers or solvers[-1] is not self:
            solvers.append(self)
        return original_step(self, t, t_next)

    def reset(self, t):
        reinits.append(t)
        return original_reset(self, t)

    CVodeSolver.step, CVodeSolver.reset = step, reset
    try:
        start = time.perf_counter()
        result = simulate_fmu(str(fmu_path), fmi_type="ModelExchange", relative_tolerance=rtol, stop_time=stop_time,
                              output_interval=output_interval, output=output)
        wall = time.perf_counter() - start
    finally:
        CVodeSolver.step, CVodeSolver.reset = original_step, original_reset
    counts = {}
    for name in ("CVodeGetNumSteps", "CVodeGetNumRhsEvals", "CVodeGetNumJacEvals", "CVodeGetNumLinRhsEvals"):
        value = ctypes.c_long()
        getattr(sundials_cvode, name)(ctypes.c_void_p(solvers[-1].cvode_mem), ctypes.byref(value))
        counts[name] = value.value
    return result, {"wall": wall, "steps": counts["CVodeGetNumSteps"],
                    "rhs": counts["CVodeGetNumRhsEvals"] + counts["CVodeGetNumLinRhsEvals"],
                    "jacobians": counts["CVodeGetNumJacEvals"], "reinits": len(reinits), "outputs": len(result)}


def cosimulation_against_model_exchange(fmu_path, *, rtol=1e-8, communication_step=10.0):
    """One orbit as CS (the FMU's CVODE, ``communication_step``) and as ME (fmpy's CVode, the
    default output interval), in this process one after the other.

    Returns ``{"cs": {...}, "me": {...}}``, each with ``wall`` [s], ``steps``, ``rhs`` and
    ``jacobians`` (ME: those of :func:`model_exchange_run`), and the largest difference of the final
    pitch, roll and yaw [rad].
    """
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
    me, me_run = model_exchange_run(fmu_path, rtol=rtol, output=["pitch", "roll", "yaw"])
    difference = max(abs(float(cs[a][-1]) - float(me[a][-1])) for a in ("pitch", "roll", "yaw"))
    return {"cs": {"wall": cs_wall, "steps": cs_steps, "rhs": cs_rhs, "jacobians": cs_jacobians},
            "me": me_run, "final_attitude_difference": difference}


def fmpy_seconds_per_rhs(trivial_fmu, *, stop_time, rtol=1e-8):
    """What fmpy's Model Exchange loop and CVode cost per right-hand side when the FMU costs
    (almost) nothing: the trivial oscillator FMU over ``stop_time`` (a span with as many output
    points as the run it is compared with), wall seconds over its right-hand sides. Each of them is
    a Python callback through ctypes (``fmi2SetTime``, ``fmi2SetContinuousStates``,
    ``fmi2GetDerivatives``), which no FMU can avoid.

    Returns ``(seconds per right-hand side, the run of model_exchange_run)``.
    """
    _, run = model_exchange_run(trivial_fmu, rtol=rtol, stop_time=stop_time)
    return run["wall"] / run["rhs"], run


def closed_loop_against_open_loop(config, *, orbits=0.05, sample_time=1.0, rtol=1e-8, directory, repeats=5):
    """The plant of ``config`` under its qclc controller FMU, sampled every ``sample_time`` s through
    the Co-Simulation interface, against the plant alone over the same communication points: free
    (no torque) and driven by the torques the loop applied (the same integration work, no loop),
    each stepped from Python (fmi2SetReal, fmi2DoStep per point), and free through the loop's own
    master in C (:class:`orbiflex.fmu.master.SampledLoop` with no controller).

    Each of ``repeats`` rounds runs the four one after the other, then opens and closes the FMU
    instances each holds (unzip, model description, fmi2Instantiate ... fmi2FreeInstance, removal:
    the closed loop's plant and controller, an open run's plant), a cost fixed per run, not per
    simulated time. Returns ``{"closed": s, "free": s, "replayed": s, "free in C": s, "instances
    closed": s, "instances open": s, "t_end": s}``, medians of the CPU times (this process's: the
    FMUs run in it; wall time on a shared machine is the load's), and ``"closed / RUN"`` and
    ``"closed / RUN per simulated time"`` (the instances' cost taken off both), medians of the
    ratios within the rounds.
    """
    from .control import ControllerFmu
    from .control.closed_loop import simulate_cosimulation_loop
    from .fmu import build_controller_fmu, flt_gains
    from .fmu.master import SampledLoop
    from .fmu.slave import Slave

    plant = build_fmu(config, directory / f"{config.stem}.fmu")
    controller = build_controller_fmu(config, "qclc", directory / f"{config.stem}_qclc.fmu")
    period = float(read_model_description(str(plant)).defaultExperiment.stopTime)
    gains = flt_gains(2 * np.pi / period, kp_bar=36e4, kv_bar=1.2e3)
    loop = {}

    def closed():
        loop.update(simulate_cosimulation_loop(plant, [ControllerFmu(controller, parameters=gains,
                                                                     sample_time=sample_time)],
                                               t_end=orbits * period, rtol=rtol))

    def open_run(inputs):
        with Slave(plant, tolerance=rtol) as slave:
            write = slave.writer([slave.vr(n) for n in loop["inputs"]])
            for t, u in zip(loop["time"][1:], inputs):
                write(u)
                slave.step_to(t)

    def free_in_c():
        points = loop["time"]
        with Slave(plant, tolerance=rtol) as slave:
            SampledLoop(slave, [], [], points, np.zeros((len(points), 0), dtype=bool)).run(0, len(points))

    def cpu(run, *args):
        start = time.process_time()
        run(*args)
        return time.process_time() - start

    def instances(*opened):
        for instance in [open_one() for open_one in opened]:
            instance.close()

    rounds = []
    for _ in range(repeats):
        row = {"closed": cpu(closed)}
        torques = np.column_stack(list(loop["inputs"].values()))
        row.update({"free": cpu(open_run, np.zeros_like(torques)), "replayed": cpu(open_run, torques),
                    "free in C": cpu(free_in_c)})
        row["instances closed"] = cpu(instances, lambda: Slave(plant, tolerance=rtol),
                                      lambda: Slave(controller, parameters=gains))
        row["instances open"] = cpu(instances, lambda: Slave(plant, tolerance=rtol))
        for label in ("free", "replayed", "free in C"):
            row[f"closed / {label}"] = row["closed"] / row[label]
            row[f"closed / {label} per simulated time"] = ((row["closed"] - row["instances closed"])
                                                           / (row[label] - row["instances open"]))
        rounds.append(row)
    return {"t_end": orbits * period, **{key: statistics.median(row[key] for row in rounds) for key in rounds[0]}}


def control_command_seconds(config, *, orbits=0.05, sample_time=1.0):
    """Wall time of ``orbiflex control CONFIG --controller qclc --orbits ORBITS`` as run by default
    (continuous: the ME loop) and with ``--sample-time`` (the CS loop): :func:`run_control`, which
    builds the plant and controller FMUs as the command does, after a first short run (imports)."""
    from .control.run import run_control

    run_control(config, "qclc", orbits=1e-4)
    walls = {}
    for label, sample in (("continuous (ME, scipy LSODA)", None), (f"sampled every {sample_time:g} s (CS)", sample_time)):
        start = time.perf_counter()
        run_control(config, "qclc", orbits=orbits, sample_time=sample)
        walls[label] = time.perf_counter() - start
    return walls


def _cpu_seconds():
    """This process's CPU time [s] (user and system, every thread): on a Dask worker, or here."""
    import resource

    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _busy_cpu_seconds():
    """CPU time [s] every process of this machine has had (all cores: busy, not idle or waiting;
    Linux counts a virtual machine's guest time in user time too)."""
    import psutil

    times = psutil.cpu_times()._asdict()
    return sum(seconds for name, seconds in times.items() if name not in ("idle", "iowait", "guest", "guest_nice"))


def sweep_points_per_minute(spec, *, directory, workers=(1, 2)):
    """Points per minute of the sweep ``spec`` on a local Dask cluster of each size in ``workers``, the
    cluster started and its workers' imports done beforehand (a fresh output directory each, so
    every point is computed and the FMU is built), who had the cores meanwhile, and how long the
    run spent before its first point started and after its last point ended.

    Returns
    -------
    dict
        ``{workers: {"rate": points per minute, "workers": the CPU seconds of each worker,
        "here": this process's (the client and the local cluster's scheduler and nannies, the FMU
        build and the report), "others": every other process's on the machine, "wall": seconds,
        "before" [s]: until the first point started (the FMU build, shipping it to the workers),
        "after" [s]: from the last point's end (the results, the table and the plot), and "busy" and
        "apart" of :func:`_points_phase`}}``.
        The CPU seconds per wall second of the workers add up to the number of workers when
        nothing else wants the cores; those of this process and of the others say who else had them.
    """
    import matplotlib.pyplot  # noqa: F401  (imported before the clock starts: the sweep's plot needs it)
    from dask.distributed import Client, get_task_stream

    from .sweep.codesign import local_cluster, run_sweep

    runs = {}
    for n in workers:
        with local_cluster(n) as cluster, Client(cluster) as client:
            client.run(importlib.import_module, "orbiflex.sweep.codesign")
            before, here, busy = client.run(_cpu_seconds), _cpu_seconds(), _busy_cpu_seconds()
            start = time.time()   # the task stream's clock (this machine's)
            with get_task_stream(client) as stream:
                report = run_sweep(spec, out_dir=directory / f"sweep-{n}", scheduler=cluster.scheduler_address,
                                   progress=False)
            end = time.time()
            here, busy = _cpu_seconds() - here, _busy_cpu_seconds() - busy
            spent = [seconds - before[worker] for worker, seconds in client.run(_cpu_seconds).items()]
            phase = _points_phase(stream.data, workers=n)
            runs[n] = {"rate": 60.0 * report.computed / (end - start), "workers": spent, "here": here,
                       "others": max(busy - here - sum(spent), 0.0), "wall": end - start,
                       "before": phase.pop("first") - start, "after": end - phase.pop("last"), **phase}
    return runs


def _points_phase(tasks, *, workers):
    """From a Dask task stream: ``"first"`` and ``"last"``, when the first point started and the last
    ended (seconds since the epoch), ``"busy"``, the share of that points phase the workers spent
    computing points, and ``"apart"`` [s], how far apart the workers' last points ended (what a dear
    point left to run alone at the end costs)."""
    spans = {}
    for task in tasks:
        if str(task["key"]).startswith("_evaluate_shipped"):
            spans.setdefault(task["worker"], []).extend(
                (part["start"], part["stop"]) for part in task["startstops"] if part["action"] == "compute")
    first = min(start for parts in spans.values() for start, _ in parts)
    ends = [max(stop for _, stop in parts) for parts in spans.values()]
    computing = sum(stop - start for parts in spans.values() for start, stop in parts)
    return {"first": first, "last": max(ends), "busy": computing / (workers * (max(ends) - first)),
            "apart": max(ends) - min(ends)}


def amdahl_bound(wall, serial, workers):
    """The largest speed-up ``workers`` can give a run of ``wall`` seconds of which ``serial`` no
    worker shares (Amdahl: wall / (serial + (wall - serial) / workers))."""
    return wall / (serial + (wall - serial) / workers)


#: The sweep the benchmark times: INSAT II under the FLT, 4 x 4 points of a few seconds each.
BENCHMARK_SWEEP = {
    "description": "benchmark: FLT gain against the array stiffness",
    "duration_orbits": 0.002,
    "controller": {"type": "flt", "kp_bar": 36.0e+4, "kv_bar": "critical"},
    "grid": {"controller.kp_bar": [36.0e+4, 49.0e+4, 64.0e+4, 100.0e+4],
             "plant.solar_array.frequency": [0.1, 0.2, 0.29, 1.0]},
    "metrics": {"settling": {"relative": 0.02}},
    "solver": {"method": "LSODA", "rtol": 1.0e-8},
}


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m orbiflex.benchmark", description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="*", help="spacecraft configurations (default: configs/*.yaml)")
    parser.add_argument("--repeats", type=int, default=5, help="rounds per figure (the median is printed)")
    parser.add_argument("--calls", type=int, default=20000, help="FMI calls per round")
    parser.add_argument("--no-orbit", action="store_true", help="skip the pmc orbit")
    parser.add_argument("--no-loop", action="store_true", help="skip the closed loops")
    parser.add_argument("--no-sweep", action="store_true", help="skip the sweep")
    args = parser.parse_args(argv)
    configs = [Path(c) for c in args.configs] or sorted((REPO / "configs").glob("*.yaml"))
    tmp = Path(tempfile.mkdtemp(prefix="orbiflex-benchmark-"))
    try:
        oscillator = build_oscillator_fmu(tmp / "oscillator.fmu")
        trivial = MeInstance(oscillator)
        plants = [(c.stem, MeInstance(build_fmu(c, tmp / f"{c.stem}.fmu")), normalized(c, tmp)) for c in configs]
        base, per_call = per_call_microseconds(trivial, {name: plant for name, plant, _ in plants},
                                               calls=args.calls, repeats=args.repeats)
        print(f"trivial 2-state FMU (oscillator): {base:.2f} us per setContinuousStates + getDerivatives")
        print(f"{'configuration':<20} {'states':>6} {'FMI us/call':>12} {'x trivial':>10} {'core us/eval':>13}")
        for name, plant, spacecraft in plants:
            core = statistics.median(core_microseconds(spacecraft) for _ in range(args.repeats))
            us, ratio = per_call[name]
            print(f"{name:<20} {plant.nx:>6} {us:>12.2f} {ratio:>10.2f} {core:>13.2f}", flush=True)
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
            pmc_fmu = build_fmu(pmc, tmp / "pmc_orbit.fmu")
            runs = cosimulation_against_model_exchange(pmc_fmu)
            for label, run in (("CS, 10-s steps, the FMU's CVODE", runs["cs"]), ("ME, fmpy's CVode", runs["me"])):
                print(f"pmc orbit at rtol 1e-8, {label:<33}: {run['wall']:6.2f} s wall, {run['steps']} steps, "
                      f"{run['rhs']} right-hand sides, {run['jacobians']} Jacobians")
            print(f"pmc: final attitude CS - ME: {runs['final_attitude_difference']:.2e} rad")
            me = runs["me"]
            span = float(read_model_description(str(pmc_fmu)).defaultExperiment.stopTime)
            with MeInstance(oscillator) as trivial, MeInstance(pmc_fmu) as plant:
                trivial_us, pmc_call = per_call_microseconds(trivial, {"pmc": plant}, calls=args.calls,
                                                             repeats=args.repeats)
            own_us = pmc_call["pmc"][0] - trivial_us
            walls, per_rhs, floor_shares, own_shares = [], [], [], []
            for _ in range(args.repeats):   # the pmc orbit and the oscillator's, one after the other
                _, orbit = model_exchange_run(pmc_fmu, output=["pitch"])
                seconds, idle = fmpy_seconds_per_rhs(oscillator, stop_time=span)
                walls.append(orbit["wall"])
                per_rhs.append(seconds)
                floor_shares.append(orbit["rhs"] * seconds / orbit["wall"])
                own_shares.append(1e-6 * orbit["rhs"] * own_us / orbit["wall"])
            wall, seconds = statistics.median(walls), statistics.median(per_rhs)
            floor_share, own_share = statistics.median(floor_shares), statistics.median(own_shares)
            print(f"  fmpy's own cost per right-hand side (the trivial oscillator FMU through the same ME + CVode, "
                  f"{span:.0f} s, {idle['outputs']} output points: {idle['rhs']} right-hand sides): "
                  f"{1e6 * seconds:.2f} us")
            print(f"  pmc ME {wall:.2f} s = fmpy's floor {me['rhs']} x {1e6 * seconds:.2f} us = "
                  f"{me['rhs'] * seconds:.2f} s ({100 * floor_share:.0f} %; the target is 1 s)")
            print(f"{'':<16}+ the pmc FMU beyond the trivial one {me['rhs']} x ({pmc_call['pmc'][0]:.2f} - "
                  f"{trivial_us:.2f}) us per call = {1e-6 * me['rhs'] * own_us:.2f} s ({100 * own_share:.0f} %)")
            print(f"{'':<16}+ the rest (CVode's 30-state dense Jacobian factorizations and solves, the load): "
                  f"{100 * (1 - floor_share - own_share):.0f} %   [medians of {args.repeats} rounds]")
            _, fine = model_exchange_run(pmc_fmu, output_interval=1.0, output=["pitch"])
            print(f"  output points every {span / (me['outputs'] - 1):g} s / every 1 s: {me['rhs']} / {fine['rhs']} "
                  f"right-hand sides, CVode reinitialized {me['reinits']} / {fine['reinits']} times (fmpy does "
                  f"after events only)")

        insat2 = REPO / "configs" / "insat2.yaml"
        if insat2.exists() and not args.no_loop:
            loop = closed_loop_against_open_loop(insat2, directory=tmp, repeats=args.repeats)
            print(f"insat2 + qclc FMU sampled every 1 s through CS, {loop['t_end']:.0f} s: closed loop "
                  f"{loop['closed']:.3f} s CPU; the plant alone over the same steps from Python: free "
                  f"{loop['free']:.3f} s (closed / free {loop['closed / free']:.2f}), driven by the loop's torques "
                  f"{loop['replayed']:.3f} s (closed / driven {loop['closed / replayed']:.2f}); free through the "
                  f"loop's master in C {loop['free in C']:.3f} s (closed / free {loop['closed / free in C']:.2f})")
            print(f"{'':<16}of which the FMU instances (unzip, model description, instantiation, removal; fixed "
                  f"per run): closed {loop['instances closed']:.3f} s (plant and controller), open "
                  f"{loop['instances open']:.3f} s; without them, per simulated time: closed / free "
                  f"{loop['closed / free per simulated time']:.2f}, closed / driven "
                  f"{loop['closed / replayed per simulated time']:.2f}, closed / free in C "
                  f"{loop['closed / free in C per simulated time']:.2f}   [medians of {args.repeats} rounds]")
            for label, wall in control_command_seconds(insat2).items():
                print(f"orbiflex control configs/insat2.yaml --controller qclc --orbits 0.05, {label}: {wall:.2f} s")
        if insat2.exists() and not args.no_sweep:
            spec = tmp / "sweep.yaml"
            spec.write_text(yaml.safe_dump({"config": str(insat2), **BENCHMARK_SWEEP}), encoding="utf-8")
            runs = sweep_points_per_minute(spec, directory=tmp)
            points = int(np.prod([len(values) for values in BENCHMARK_SWEEP["grid"].values()]))
            print(f"sweep of {points} insat2 FLT points on a local Dask cluster (started beforehand):")
            for n, run in runs.items():
                print(f"  {n} worker(s): {run['rate']:.1f} points/min ({run['wall']:.2f} s): {run['before']:.2f} s "
                      f"before the first point (FMU build, shipping it), {run['after']:.2f} s after the last one "
                      f"(results, table, plot); the workers computed points {100 * run['busy']:.0f} % of the points "
                      f"phase" + (f", their last points ended {run['apart']:.2f} s apart" if n > 1 else ""))
                print(f"{'':<16}CPU s per wall s: workers "
                      + " + ".join(f"{seconds / run['wall']:.2f}" for seconds in run["workers"])
                      + f", this process (client, scheduler, nannies, build, report) {run['here'] / run['wall']:.2f}, "
                      f"other processes {run['others'] / run['wall']:.2f}")
            one, two = runs[1], runs[2]
            serial = one["before"] + one["after"]
            print(f"  2 / 1 workers: {two['rate'] / one['rate']:.2f}x; with the {serial:.2f} s of the 1-worker run "
                  f"before its first and after its last point, which no worker shares, 2 workers reach at most "
                  f"{amdahl_bound(one['wall'], serial, 2):.2f}x")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
