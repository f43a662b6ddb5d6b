"""``orbiflex control``: one closed-loop run of a spacecraft under a chosen controller.

Controllers (thesis chapter 5 and what a controls engineer adds):

* ``flt`` / ``qclc`` — the feedback-linearization FMU (``controllers/``) fed
  with the plant's own M~, F~ (Eq. 5.8a): the FLT of a rigid spacecraft, the
  quasi-closed-loop control of a flexible one (the two are the same FMU);
* ``qolc`` — the quasi-open-loop FMU, M~, F~ from its own model (§5.3.1);
* ``pd`` — the PD FMU on body-frame torques with saturation;
* ``lqr`` — LQR on the exact linearization (:func:`orbiflex.control.linearization.linearize`)
  about the equilibrium, Bryson's rule weights, as a python-control system.

The run records the torques, the tip deflections and the pointing error (when
the configuration has a pointing block) and reports the metrics of
:func:`orbiflex.control.metrics.point_metrics`.
"""
from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .closed_loop import simulate_closed_loop
from .designs import ATTITUDE_INPUTS, bryson_lqr_design
from ..fmu.controllers import CONTROLLER_KINDS, build_controller_fmu, flt_gains
from ..errors import SimulationError
from ..fmu.plant import PlantFunction
from .linearization import linearize
from .loop_blocks import ControllerFmu, load_loop
from .metrics import POINTING_OUTPUT, point_metrics
from .ssp import export_ssp as write_ssp
from ..simulation.plots import ATTITUDE_NAMES, TIP_SUFFIXES

__all__ = ["CONTROL_CHOICES", "ControlRun", "run_control", "plot_control", "write_control_csv"]

#: The ``--controller`` choices.
CONTROL_CHOICES = (*CONTROLLER_KINDS, "lqr")
_BODY_TORQUES = ("torque_x", "torque_y", "torque_z")


@dataclass
class ControlRun:
    """A closed-loop run: the :func:`simulate_closed_loop` result, its metrics and what was run."""

    result: dict
    metrics: dict
    description: str
    period: float


def run_control(config, kind, *, orbits=0.01, gains=None, switch_on_time=None, bandwidth=None, torque_max=None,
                lqr_weights=(0.01, 0.01, 0.1), parameters=None, sample_time=None, interface=None, rtol=1e-8,
                fmu_dir=None, loop=None, export_ssp=None, progress=False):
    """Simulate ``config`` under the controller ``kind`` (or the loop file ``loop``) for ``orbits`` orbits.

    Parameters
    ----------
    config : path-like
        The spacecraft YAML.
    kind : str or None
        One of :data:`CONTROL_CHOICES`; None with ``loop``.
    orbits : float, optional
        Run length in orbits.
    gains : dict, optional
        flt/qclc/qolc: ``kp_bar``, ``kv_bar`` (orbit-rate units) or ``kp``, ``kv``
        [s^-2, s^-1] (:func:`orbiflex.fmu.controllers.flt_gains`); pd: ``kp``, ``kd``
        [N m/rad, N m s/rad] per body axis (scalar or three).
    switch_on_time : float, optional
        flt/qclc/qolc: the controller acts from this time [s] on.
    bandwidth, torque_max : float, optional
        pd: natural frequency of the default gains [rad/s] and the saturation [N m].
    lqr_weights : tuple, optional
        lqr: Bryson's rule maxima (angle [deg], rate [deg/s], torque [N m]).
    parameters : dict, optional
        Plant start values and parameters (SI), as ``simulate --set``.
    sample_time : float, optional
        Sample and hold the controller's output every ``sample_time`` seconds.
    interface : {"cs", "me"}, optional
        ``"cs"``: co-simulate the plant and the sampled controller FMUs
        (:func:`orbiflex.control.closed_loop.simulate_cosimulation_loop`); ``"me"``: integrate the plant's
        Model Exchange interface with scipy. Default: ``"cs"`` when every controller is a sampled FMU,
        else ``"me"``.
    rtol : float, optional
        Integration tolerance.
    fmu_dir : path-like, optional
        Where the FMUs are built (default ``build/fmus``); one there built from the same content is
        reused (:func:`orbiflex.fmu.build.build_fmu`).
    loop : path-like, optional
        A loop file of controller FMUs and their connections (:func:`orbiflex.control.loop_blocks.load_loop`)
        instead of ``kind``.
    export_ssp : path-like, optional
        Also write the loop of controller FMUs as an SSP 1.0 archive (:func:`orbiflex.control.ssp.export_ssp`),
        with the plant parameters and the run's length as its default experiment.
    progress : bool, optional
        Show a progress bar on stderr once the run has taken a second.

    Returns
    -------
    ControlRun
    """
    if (kind is None) == (loop is None):
        raise SimulationError("give a controller kind or a loop file (one of them)")
    if loop is None and kind not in CONTROL_CHOICES:
        raise SimulationError(f"--controller must be one of {', '.join(CONTROL_CHOICES)} (got {kind!r})")
    if not (math.isfinite(orbits) and orbits > 0):
        raise SimulationError(f"orbits must be finite and > 0 (got {orbits!r})")
    if export_ssp is not None and kind == "lqr":
        raise SimulationError("--export-ssp needs controller FMUs: lqr is a python-control system (use flt, qclc, "
                              "qolc, pd or a loop file)")
    from ..fmu.build import REPO, build_fmu

    config = Path(config)
    if config.suffix not in (".yaml", ".yml"):
        raise SimulationError(f"{config}: orbiflex control needs a YAML configuration (it builds the controller "
                              "FMU for it)")
    out = Path(fmu_dir) if fmu_dir else REPO / "build" / "fmus"
    plant = build_fmu(config, out / f"{config.stem}.fmu", reuse=True)
    parameters = dict(parameters or {})
    with PlantFunction(plant, parameters=parameters) as p:
        period = float(p.get(["orbit.period"])[0])
        outputs = p.output_names
    n = 2 * math.pi / period
    tips = [name for name in outputs if name.endswith(TIP_SUFFIXES)]
    pointing = POINTING_OUTPUT in outputs
    gains = dict(gains or {})
    if loop is not None:
        controller, description, torques = load_loop(loop), f"the controllers of {loop}", None
    elif kind == "lqr":
        controller, description = _lqr(plant, parameters, lqr_weights, gains)
        torques = ATTITUDE_INPUTS
    else:
        fmu_parameters, description = _fmu_parameters(kind, n, gains, switch_on_time)
        options = {}
        if kind == "pd":
            options = {"bandwidth": bandwidth, "plant_fmu": plant,
                       **({"torque_max": torque_max} if torque_max is not None else {})}
        path = build_controller_fmu(config, kind, out / f"{config.stem}_{kind}.fmu", parameters=fmu_parameters,
                                    reuse=True, **options)
        controller = ControllerFmu(path)
        torques = _BODY_TORQUES if kind == "pd" else ATTITUDE_INPUTS
    t_end = orbits * period
    record = tips + [POINTING_OUTPUT] * pointing
    if export_ssp is not None:   # before the run: a refused loop costs no simulation
        write_ssp(plant, controller, export_ssp, parameters=parameters, stop_time=t_end, record=record)
    if interface is None:
        fmus = controller if isinstance(controller, list) else [controller]
        sampled = all(isinstance(c, ControllerFmu) and (c.sample_time or sample_time) for c in fmus)
        interface = "cs" if sampled else "me"
    result = simulate_closed_loop(plant, controller, t_end=t_end, parameters=parameters, record=record,
                                  sample_time=sample_time, rtol=rtol, progress=progress, interface=interface)
    if torques is None:   # a loop file: the plant inputs its controllers drive
        torques = [name for name, values in result["inputs"].items() if np.any(values != 0)] or ATTITUDE_INPUTS
    metrics = point_metrics(result, settling=("relative", 0.02), tips=tips,
                            pointing_time=t_end if pointing else None, torques=torques)
    return ControlRun(result=result, metrics=metrics, description=f"{config.stem}: {description}", period=period)


def _fmu_parameters(kind, n, gains, switch_on_time):
    """The controller FMU's parameter values and a one-line description."""
    if kind == "pd":
        values = {}
        for label in ("kp", "kd"):
            if label in gains:
                values.update({f"{label}.{axis}": float(v) for axis, v in
                               zip("xyz", np.broadcast_to(np.asarray(gains[label], dtype=float), (3,)))})
        unknown = set(gains) - {"kp", "kd"}
        if unknown:
            raise SimulationError(f"pd gains are kp and kd (got {', '.join(sorted(unknown))})")
        return values, "PD on body-frame torques with saturation (controllers/pd_attitude.cpp)"
    unknown = set(gains) - {"kp", "kv", "kp_bar", "kv_bar"}
    if unknown:
        raise SimulationError(f"{kind} gains are kp_bar/kv_bar or kp/kv (got {', '.join(sorted(unknown))})")
    values = flt_gains(n, **gains)
    if switch_on_time is not None:
        if not (math.isfinite(switch_on_time) and switch_on_time >= 0):
            raise SimulationError(f"switch_on_time must be finite and >= 0 s (got {switch_on_time!r})")
        values["switch_on_time"] = float(switch_on_time)
    scheme = {"flt": "feedback linearization (Eqs. 5.2, 5.8)", "qclc": "quasi-closed-loop control (§5.3.2)",
              "qolc": "quasi-open-loop control (§5.3.1)"}[kind]
    return values, scheme


def _lqr(plant, parameters, weights, gains):
    """LQR (Bryson's rule on the attitude, modal coordinates unweighted) on the exact linearization."""
    if gains:
        raise SimulationError("lqr takes weights (--lqr-weights), not gains")
    angle, rate, torque = (float(w) for w in weights)
    try:
        linear, where = linearize(plant, at="equilibrium", parameters=parameters), "the equilibrium"
    except SimulationError:   # e.g. no equilibrium near the design orientation
        linear, where = linearize(plant, parameters=parameters), "the initial state"
    try:
        controller = bryson_lqr_design(linear, angle_deg=angle, rate_deg_s=rate, torque=torque)
    except ValueError as error:
        raise SimulationError(str(error)) from None
    slowest = np.max(controller.closed_loop_poles.real)
    return controller, (f"LQR on the exact linearization about {where} (Bryson: {angle:g} deg, {rate:g} deg/s, "
                        f"{torque:g} N m; slowest closed-loop pole {slowest:.3g} 1/s)")


def plot_control(run, path):
    """Attitude [deg], control torques [N m] and tip deflections [mm] against orbits; returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    result = run.result
    orbits = result["time"] / run.period
    torques = {k: v for k, v in result["inputs"].items() if np.any(v != 0)}
    panels = 2 + bool(result["outputs"])
    fig, axes = plt.subplots(panels, 1, figsize=(8, 2.6 * panels), sharex=True, dpi=120)
    for name in ATTITUDE_NAMES:
        axes[0].plot(orbits, np.degrees(result["states"][name]), label=name)
    axes[0].set_ylabel("attitude [deg]")
    for name, values in torques.items():
        axes[1].plot(orbits, values, label=name)
    axes[1].set_ylabel("torque [N m]")
    if panels == 3:
        for name, values in result["outputs"].items():
            axes[2].plot(orbits, 1e3 * values, label=name)
        axes[2].set_ylabel("deflection [mm]")
    for axis in axes:
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("orbits")
    fig.suptitle(textwrap.fill(run.description, 110), fontsize=9)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def write_control_csv(run, path):
    """The run as CSV: time, the plant's states, inputs and recorded outputs (SI, units in the header)."""
    result = run.result
    columns = {"time [s]": result["time"]}
    columns.update({name: values for name, values in result["states"].items()})
    columns.update({f"{name} [N.m]": values for name, values in result["inputs"].items()})
    columns.update({f"{name} [m]": values for name, values in result["outputs"].items()})
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savetxt(path, np.column_stack(list(columns.values())), delimiter=",", header=",".join(columns), comments="")
    return path
