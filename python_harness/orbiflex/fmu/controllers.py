"""Controller FMUs for a spacecraft (the C++ sources are in ``controllers/``).

Each is an FMI 2.0 Model Exchange FMU built for one spacecraft configuration
(its orbit sets the default gains; the quasi-open-loop one carries the
spacecraft model itself), with variables named like the plant's so that
connecting by name needs no table:

* ``flt`` — feedback linearization Q_r = M~ v + F~ (Eqs. 5.2, 5.8): inputs
  ``pitch, roll, yaw, pitch_rate, roll_rate, yaw_rate`` and the plant's
  ``flt.M_ij``, ``flt.F_i``; outputs ``Q_pitch, Q_roll, Q_yaw``. On a rigid
  plant it is the FLT of §5.2, on a flexible one the quasi-closed-loop
  control (QCLC) of §5.3.2.
* ``qolc`` — the quasi-open-loop control of §5.3.1: the same law with M~, F~
  from the controller's own model, whose flexible coordinates it integrates
  with the librational ones at their desired values (Eq. 5.9b).
* ``pd`` — PD on body-frame torques with saturation: inputs ``pitch, yaw,
  roll`` and ``angular_velocity.x/y/z``; outputs ``torque_x/y/z``.

Parameters (FMU names, SI): ``kp.<angle>`` [1/s2], ``kv.<angle>`` [1/s],
``desired.<angle>`` and ``desired.<angle>_final`` [rad], ``desired.start_time``,
``desired.duration``, ``switch_on_time`` [s] for flt/qolc; ``kp.<axis>``
[N m/rad], ``kd.<axis>`` [N m s/rad], ``desired.<angle>`` [rad],
``torque_max`` [N m] for pd. :func:`flt_gains` converts the thesis's
orbit-rate units.
"""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np

from .build import REPO, build_fmu
from ..config import load_config
from ..errors import BuildError
from .plant import PlantFunction

__all__ = ["CONTROLLER_KINDS", "build_controller_fmu", "controller_resources", "flt_gains"]

#: Controller kinds and the FMU type that implements each.
CONTROLLER_KINDS = {"flt": "flt", "qclc": "flt", "qolc": "qolc", "pd": "pd"}
#: Default PD bandwidth in orbital rates, and the default torque limit [N m].
PD_BANDWIDTH_ORBIT_RATES = 100.0
PD_TORQUE_MAX = 1.0
_ANGLES = ("pitch", "roll", "yaw")


def flt_gains(orbital_rate, *, kp_bar=None, kv_bar=None, kp=None, kv=None):
    """FMU gain parameters ``kp.<angle>``, ``kv.<angle>`` from either unit system.

    Parameters
    ----------
    orbital_rate : float
        Mean motion n [rad/s].
    kp_bar, kv_bar : float or sequence of 3, optional
        Gains in the thesis's orbit-rate units (true anomaly as the
        independent variable, §5.2): K_p = kp_bar n^2, K_v = kv_bar n.
    kp, kv : float or sequence of 3, optional
        Gains in s^-2 and s^-1 (not together with the barred ones).

    Returns
    -------
    dict
        ``{"kp.pitch": ..., ..., "kv.yaw": ...}`` for the gains given.
    """
    out = {}
    for si, bar, power, label in ((kp, kp_bar, 2, "kp"), (kv, kv_bar, 1, "kv")):
        if si is not None and bar is not None:
            raise BuildError(f"give {label} in s^-{power} or {label}_bar in orbit-rate units, not both")
        if si is None and bar is None:
            continue
        values = np.broadcast_to(np.asarray(si if si is not None else bar, dtype=float), (3,))
        if not np.all(np.isfinite(values)) or np.any(values < 0):
            raise BuildError(f"{label}{'' if si is not None else '_bar'} must be finite and >= 0 "
                             f"(got {si if si is not None else bar!r})")
        scale = 1.0 if si is not None else orbital_rate**power
        out.update({f"{label}.{a}": float(v) * scale for a, v in zip(_ANGLES, values)})
    return out


def controller_resources(config_path, kind, *, parameters=None, inertia=None, bandwidth=None,
                         torque_max=PD_TORQUE_MAX, plant_fmu=None):
    """The ``resources/controller.json`` of a controller FMU for a spacecraft.

    Parameters
    ----------
    config_path : path-like
        The spacecraft YAML.
    kind : str
        One of :data:`CONTROLLER_KINDS`.
    parameters : dict, optional
        Start values of the controller's FMU parameters (SI).
    inertia : sequence of 3, optional
        PD only: moments of inertia about body x, y, z [kg m^2] for the
        default gains; default the spacecraft's system inertia at its
        initial state.
    bandwidth : float, optional
        PD only: natural frequency of the default gains [rad/s]; default
        :data:`PD_BANDWIDTH_ORBIT_RATES` orbital rates.
    torque_max : float, optional
        PD only: torque saturation [N m].
    plant_fmu : path-like, optional
        PD only: the spacecraft's FMU, if already built, for its inertia (else one is built).
    """
    if kind not in CONTROLLER_KINDS:
        raise BuildError(f"controller kind must be one of {', '.join(CONTROLLER_KINDS)} (got {kind!r})")
    cfg = load_config(config_path)
    if CONTROLLER_KINDS[kind] != "pd" and cfg.get("attitude") == "quaternion":
        raise BuildError(f"{kind} control feeds back pitch, roll, yaw and their rates (Eqs. 5.2, 5.8), the states of "
                         f"attitude: euler; {Path(config_path).name} has attitude: quaternion (use pd, or attitude: "
                         f"euler)")
    n = 2 * math.pi / cfg["orbit"]["period"]
    resources = {"type": CONTROLLER_KINDS[kind], "orbital_rate": n, "parameters": dict(parameters or {})}
    if CONTROLLER_KINDS[kind] == "pd":
        if inertia is None:
            inertia = system_inertia(config_path, plant_fmu)
        resources.update(inertia=[float(i) for i in inertia],
                         bandwidth=float(bandwidth if bandwidth is not None else PD_BANDWIDTH_ORBIT_RATES * n),
                         torque_max=float(torque_max))
    for name, value in resources["parameters"].items():
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise BuildError(f"controller parameter {name} must be a finite number (got {value!r})")
    return resources


def system_inertia(config_path, plant_fmu=None):
    """Principal moments (xx, yy, zz) [kg m^2] of the spacecraft at its initial state, from its FMU
    (``plant_fmu``, or one built from ``config_path`` for the purpose)."""
    with tempfile.TemporaryDirectory() as tmp:
        fmu = plant_fmu if plant_fmu is not None else build_fmu(config_path, Path(tmp) / "plant.fmu")
        with PlantFunction(fmu) as plant:
            plant.derivatives(plant.x0)
            return plant.get(["system_inertia.xx", "system_inertia.yy", "system_inertia.zz"])


def build_controller_fmu(config_path, kind, output=None, *, fmi_version=2, reuse=False, **options):
    """Build a controller FMU (FMI 2.0 by default, or 3.0) for a spacecraft; returns its path.

    ``output`` defaults to ``build/fmus/<config>_<kind>.fmu``; ``reuse`` is that of
    :func:`orbiflex.fmu.build.build_fmu`; ``options`` are those of :func:`controller_resources`.
    Bad parameter names or values are reported with the parameter's name before anything is written.
    """
    output = Path(output) if output else REPO / "build" / "fmus" / f"{Path(config_path).stem}_{kind}.fmu"
    return build_fmu(config_path, output, controller=controller_resources(config_path, kind, **options),
                     fmi_version=fmi_version, reuse=reuse)
