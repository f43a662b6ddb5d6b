"""Attitude controllers for :func:`orbiflex.control.closed_loop.simulate_closed_loop`.

* :func:`flt_controller` — the feedback linearization (computed torque) of
  thesis §5.2-5.4, Eqs. 5.2 and 5.8: ``Q_r = M~ v + F~`` with
  ``v = K_p (q_d - q) + K_v (0 - q_dot)``; under it the librational
  coordinates obey ``e_dd + K_v e_d + K_p e = 0`` exactly (Eqs. 5.4, 5.9a).
  This is the quasi-closed loop scheme (§5.3.2): M~ and F~ come from the
  plant's actual flexible state.
* :func:`gains_from_orbit_units` — the thesis quotes gains in orbit-rate
  units (``K_p = 36 x 10^4``, ``K_v = 1.2 x 10^3``); SI gains are
  ``kp = kp_bar n^2`` [s^-2] and ``kv = kv_bar n`` [s^-1].
* :func:`linearize_fd` — a finite-difference (central-difference)
  linearization of the plant FMU as a ``control.StateSpace``.
* :func:`lqr_controller` — full-state LQR feedback ``u = -K (x - x_ref)``.
* :func:`pd_controller` — PD on body-frame torques with saturation (the
  ``pd`` controller FMU's law).
* :func:`state_feedback`, :func:`lqr_design`, :func:`place_design` — full-state
  feedback designed on an exact linearization (:func:`orbiflex.control.linearization.linearize`),
  returned as python-control systems with the operating point, for the loop.
"""
from __future__ import annotations

import math

import control
import numpy as np

from .closed_loop import _state_nominals, reduced_dynamics
from ..fmu.plant import PlantFunction
from .loop_blocks import LinearController

__all__ = ["flt_controller", "gains_from_orbit_units", "linearize_fd", "lqr_controller", "pd_controller",
           "qolc_controller", "state_feedback", "lqr_design", "bryson_lqr_design", "place_design",
           "ATTITUDE_INPUTS"]

#: The generalized torques on pitch, roll and yaw (N m), in that order.
ATTITUDE_INPUTS = ("Q_pitch", "Q_roll", "Q_yaw")
_ANGLES = ("pitch", "roll", "yaw")


def gains_from_orbit_units(kp_bar, kv_bar, orbital_rate):
    """SI gains from the thesis's nondimensional (orbit-rate) gains.

    Parameters
    ----------
    kp_bar, kv_bar : float or array_like
        Position and velocity gains with the true anomaly as independent
        variable (e.g. 36e4 and 1.2e3, §5.2).
    orbital_rate : float
        Mean motion n = 2 pi / period [rad/s].

    Returns
    -------
    kp : float or ndarray
        ``kp_bar * n**2`` [s^-2].
    kv : float or ndarray
        ``kv_bar * n`` [s^-1].
    """
    n = float(orbital_rate)
    if not (math.isfinite(n) and n > 0):
        raise ValueError(f"orbital_rate must be finite and > 0 (got {orbital_rate!r})")
    return np.asarray(kp_bar, dtype=float) * n**2, np.asarray(kv_bar, dtype=float) * n


def flt_controller(*, kp, kv, q_desired=(0.0, 0.0, 0.0), switch_on_time=0.0, reduced_terms=reduced_dynamics):
    """Feedback-linearizing attitude controller, Eqs. 5.2 and 5.8.

    Parameters
    ----------
    kp : float or array_like of 3
        Position gains (diagonal of K_p) for pitch, roll, yaw [s^-2].
    kv : float or array_like of 3
        Velocity gains (diagonal of K_v) [s^-1]. Critically damped: kv**2 = 4 kp (Eq. 5.5).
    q_desired : array_like of 3 or callable, optional
        The desired trajectory (q_r)_d of Eq. 5.2b. Three constant angles
        (pitch, roll, yaw) [rad], whose desired rates and accelerations are
        zero; or a callable ``q_desired(t) -> (q_d, q_d_dot, q_d_ddot)``
        giving the desired angles [rad], rates [rad/s] and accelerations
        [rad/s^2] at time t, each three values.
    switch_on_time : float, optional
        Time [s] the controller is turned on; before it every torque is
        zero (thesis §5.5: the MSS controller is turned on half-way through
        the maneuver, the error "purposely allowed to build up").
    reduced_terms : callable, optional
        ``reduced_terms(plant, t, x) -> (M~, F~)``, where the controller
        takes M~ and F~ of Eq. 5.8a from: by default
        :func:`orbiflex.control.closed_loop.reduced_dynamics`, the plant's actual
        state (quasi-closed loop, §5.3.2); :func:`qolc_controller` passes a
        model's (quasi-open loop, §5.3.1).

    Returns
    -------
    callable
        ``controller(t, x, plant) -> {"Q_pitch": ..., "Q_roll": ..., "Q_yaw": ...}``
        for :func:`orbiflex.control.closed_loop.simulate_closed_loop`; its attribute
        ``desired(t)`` is the checked desired trajectory, an array of rows
        (q_d, q_d_dot, q_d_ddot).

    Raises
    ------
    ValueError
        If a gain, a desired angle or the switch-on time is not finite, a gain
        or the switch-on time is negative; the returned controller raises it
        when a desired trajectory callable returns anything but three finite
        angles, rates and accelerations.
    """
    kp = _diagonal("kp", kp)
    kv = _diagonal("kv", kv)
    switch_on_time = float(switch_on_time)
    if not (math.isfinite(switch_on_time) and switch_on_time >= 0):
        raise ValueError(f"switch_on_time must be a finite time >= 0 in s (got {switch_on_time!r})")
    if callable(q_desired):
        trajectory = q_desired
    else:
        constant = np.asarray(q_desired, dtype=float)
        if constant.shape != (3,) or not np.all(np.isfinite(constant)):
            raise ValueError(f"q_desired must be three finite angles in rad or a callable (got {q_desired!r})")
        at_rest = (constant, np.zeros(3), np.zeros(3))

        def trajectory(t):
            return at_rest
    indices = {}

    def desired(t):
        """(q_d, q_d_dot, q_d_ddot) at t, checked: three finite values each."""
        raw = trajectory(t)
        try:
            values = np.asarray(raw, dtype=float)
        except (TypeError, ValueError):
            values = None
        if values is None or values.shape != (3, 3) or not np.all(np.isfinite(values)):
            raise ValueError(f"q_desired({t:.6g}) must return three finite (pitch, roll, yaw) triples: "
                             f"angles, rates and accelerations (got {raw!r})")
        return values

    def controller(t, x, plant):
        if t < switch_on_time:
            return dict.fromkeys(ATTITUDE_INPUTS, 0.0)
        key = id(plant)
        if key not in indices:
            names = plant.state_names
            indices[key] = ([names.index(a) for a in _ANGLES], [names.index(a + "_rate") for a in _ANGLES])
        angle, rate = indices[key]
        x = np.asarray(x, dtype=float)
        q_d, q_d_dot, q_d_ddot = desired(t)
        v = q_d_ddot + kv * (q_d_dot - x[rate]) + kp * (q_d - x[angle])   # Eq. 5.2b
        M, F = reduced_terms(plant, t, x)
        Q = M @ v + F                                                      # Eqs. 5.2a, 5.8
        return dict(zip(ATTITUDE_INPUTS, Q))

    controller.desired = desired
    return controller


def linearize_fd(fmu_path, x0, *, inputs=ATTITUDE_INPUTS, parameters=None, t=0.0, relative_step=1e-5):
    """Finite-difference linearization ``x_dot ~ A (x - x0) + B u + f(x0)`` of a plant FMU.

    Central differences with steps ``relative_step`` times each state's
    nominal value (and the input's nominal, 1 N m if none); it is a numerical
    linearization about ``(t, x0, u = 0)``, not the model's analytic Jacobian,
    and ``x0`` need not be an equilibrium (the drift ``f(x0)`` is dropped).

    Parameters
    ----------
    fmu_path : path-like
        The plant FMU.
    x0 : array_like
        Linearization state, in the plant's state order.
    inputs : sequence of str, optional
        Inputs forming B's columns; default the generalized torques on pitch, roll, yaw.
    parameters : dict, optional
        FMU parameter values (SI).
    t : float, optional
        Time of the linearization [s] (the orbit position).
    relative_step : float, optional
        Difference step relative to the nominal values.

    Returns
    -------
    control.StateSpace
        With A, B from the differences, C = identity, D = 0; states and
        outputs named after the plant's states (``.`` written ``__``, which
        python-control requires: ``power_boom__P1``), inputs after ``inputs``.
    """
    with PlantFunction(fmu_path, parameters=parameters) as plant:
        x0 = np.asarray(x0, dtype=float)
        if x0.shape != (plant.nx,):
            raise ValueError(f"x0 must have {plant.nx} entries, got shape {x0.shape}")
        zero = dict.fromkeys(inputs, 0.0)
        for name in inputs:
            plant.vr(name)

        def f(x, u):
            return plant.derivatives(x, t=t, inputs=u)

        A = np.empty((plant.nx, plant.nx))
        for j, h in enumerate(relative_step * _state_nominals(plant)):
            step = np.zeros(plant.nx)
            step[j] = h
            A[:, j] = (f(x0 + step, zero) - f(x0 - step, zero)) / (2 * h)
        B = np.empty((plant.nx, len(inputs)))
        for j, name in enumerate(inputs):
            h = relative_step * float(plant.variables[name].nominal or 1.0)
            B[:, j] = (f(x0, {**zero, name: h}) - f(x0, {**zero, name: -h})) / (2 * h)
        f(x0, zero)  # leave the inputs at zero
        names = [name.replace(".", "__") for name in plant.state_names]  # python-control forbids '.'
        return control.ss(A, B, np.eye(plant.nx), np.zeros((plant.nx, len(inputs))),
                          states=names, outputs=names, inputs=list(inputs),
                          name=f"{plant.path.stem}_fd_linearization")


def lqr_controller(ss, Q, R, x_ref, *, u_ref=None):
    """Full-state LQR feedback ``u = u_ref - K (x - x_ref)`` on a linearization.

    Parameters
    ----------
    ss : control.StateSpace
        Linear model, e.g. from :func:`linearize_fd`; its input labels are the
        plant input names the controller sets.
    Q : array_like, shape (nx, nx)
        State weight.
    R : array_like, shape (nu, nu)
        Input weight.
    x_ref : array_like, shape (nx,)
        Reference state.
    u_ref : array_like, shape (nu,), optional
        Feedforward inputs (default zero).

    Returns
    -------
    callable
        ``controller(t, x, plant) -> dict``, with attributes ``gain`` (K) and
        ``closed_loop_poles`` (eigenvalues of A - B K).
    """
    K, _, poles = control.lqr(ss, Q, R)
    K = np.asarray(K)
    x_ref = np.asarray(x_ref, dtype=float)
    u_ref = np.zeros(K.shape[0]) if u_ref is None else np.asarray(u_ref, dtype=float)
    if x_ref.shape != (K.shape[1],) or u_ref.shape != (K.shape[0],):
        raise ValueError(f"x_ref must have {K.shape[1]} entries and u_ref {K.shape[0]}")
    names = list(ss.input_labels)

    def controller(t, x, plant):
        u = u_ref - K @ (np.asarray(x, dtype=float) - x_ref)
        return dict(zip(names, u))

    controller.gain = K
    controller.closed_loop_poles = np.asarray(poles)
    return controller


def _diagonal(name, gain):
    """A gain as the three diagonal entries (pitch, roll, yaw), checked finite and non-negative."""
    values = np.broadcast_to(np.asarray(gain, dtype=float), (3,)).copy()
    if not np.all(np.isfinite(values)) or np.any(values < 0):
        raise ValueError(f"{name} must be finite and >= 0 for pitch, roll and yaw (got {gain!r})")
    return values


def pd_controller(*, kp, kd, torque_max, desired=(0.0, 0.0, 0.0)):
    """PD attitude control on body-frame torques with saturation (what the ``pd`` controller FMU runs).

    Per body axis of B_c: ``torque = clip(-kp (angle - desired) - kd omega, +-torque_max)``,
    the angle about body x, y, z being pitch, yaw and roll (small angles, DESIGN §3) and
    omega the plant's ``angular_velocity.x/y/z`` (Eq. 3.11).

    Parameters
    ----------
    kp : float or array_like of 3
        Attitude gains about body x, y, z [N m/rad].
    kd : float or array_like of 3
        Rate gains [N m s/rad].
    torque_max : float
        Saturation of each component [N m], > 0.
    desired : array_like of 3, optional
        Desired pitch, yaw, roll [rad] (body x, y, z order).

    Returns
    -------
    callable
        ``controller(t, x, plant) -> {"torque_x": ..., "torque_y": ..., "torque_z": ...}``.
    """
    kp = _diagonal("kp", kp)
    kd = _diagonal("kd", kd)
    desired = np.asarray(desired, dtype=float)
    if desired.shape != (3,) or not np.all(np.isfinite(desired)):
        raise ValueError(f"desired must be three finite angles in rad (got {desired!r})")
    if not (math.isfinite(torque_max) and torque_max > 0):
        raise ValueError(f"torque_max must be finite and > 0 N m (got {torque_max!r})")
    about = ("pitch", "yaw", "roll")
    rates = ("angular_velocity.x", "angular_velocity.y", "angular_velocity.z")

    def controller(t, x, plant):
        # states with attitude: euler, outputs with attitude: quaternion
        torque = -kp * (plant.get(about) - desired) - kd * plant.get(rates)
        return dict(zip(("torque_x", "torque_y", "torque_z"), np.clip(torque, -torque_max, torque_max)))

    return controller


def state_feedback(linearization, gain, *, name="state_feedback"):
    """Full-state feedback ``u = u0 - K (x - x0)`` on a linearization, ready for the loop.

    Parameters
    ----------
    linearization : control.StateSpace
        From :func:`orbiflex.control.linearization.linearize` (its ``operating_point`` gives x0, u0).
    gain : array_like, shape (inputs, states)
        K.
    name : str, optional
        The controller's name.

    Returns
    -------
    orbiflex.control.loop_blocks.LinearController
        A static python-control system reading the plant's states and driving its inputs,
        with attributes ``gain`` (K) and ``closed_loop_poles`` (eigenvalues of A - B K).
    """
    K = np.asarray(gain, dtype=float)
    nu, nx = linearization.ninputs, linearization.nstates
    if K.shape != (nu, nx):
        raise ValueError(f"the gain must be {nu} x {nx} (inputs x states of {linearization.name}), got {K.shape}")
    if not np.all(np.isfinite(K)):
        raise ValueError("the gain has non-finite entries")
    point = linearization.operating_point
    system = control.ss([], [], [], -K, inputs=list(linearization.state_labels),
                        outputs=list(linearization.input_labels), name=name)
    controller = LinearController(system, input_offset=dict(point.x), output_offset=dict(point.u))
    controller.gain = K
    controller.closed_loop_poles = np.linalg.eigvals(np.asarray(linearization.A) - np.asarray(linearization.B) @ K)
    return controller


def lqr_design(linearization, Q, R):
    """LQR state feedback on a linearization (``control.lqr``), as :func:`state_feedback`."""
    K, _, _ = control.lqr(linearization, Q, R)
    return state_feedback(linearization, K, name="lqr")


def bryson_lqr_design(linearization, *, angle_deg, rate_deg_s, torque):
    """LQR by Bryson's rule on the attitude: weights 1/max^2 on pitch, roll, yaw [deg], their rates
    [deg/s] and every input [N m]; the modal coordinates unweighted. As :func:`lqr_design`."""
    for name, value in (("angle_deg", angle_deg), ("rate_deg_s", rate_deg_s), ("torque", torque)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"LQR weight {name} must be finite and > 0 (got {value!r})")
    states = [label.replace("__", ".") for label in linearization.state_labels]
    weights = np.zeros(len(states))
    weights[[states.index(a) for a in _ANGLES]] = math.radians(angle_deg) ** -2
    weights[[states.index(a + "_rate") for a in _ANGLES]] = math.radians(rate_deg_s) ** -2
    return lqr_design(linearization, np.diag(weights), np.eye(linearization.ninputs) / torque**2)


def place_design(linearization, poles):
    """Pole placement (``control.place``) on a linearization, as :func:`state_feedback`.

    ``poles`` are the closed-loop eigenvalues [1/s], one per state.
    """
    poles = np.asarray(poles, dtype=complex)
    if poles.shape != (linearization.nstates,) or not np.all(np.isfinite(poles)):
        raise ValueError(f"give {linearization.nstates} finite closed-loop poles (got shape {poles.shape})")
    K = control.place(linearization.A, linearization.B, poles)
    return state_feedback(linearization, K, name="pole_placement")


def qolc_controller(fmu_path, *, kp, kv, t_end, q_desired=(0.0, 0.0, 0.0), switch_on_time=0.0, parameters=None,
                    rtol=1e-10):
    """Feedback linearization with the quasi-open loop scheme of §5.3.1 (Fig. 5-5a).

    M~ and F~ (Eq. 5.8a) are evaluated not on the plant's state but on a model's, whose
    librational coordinates are the desired ones, q_r = (q_r)_d, and whose flexible coordinates
    are integrated off-line, before the run, from Eq. 5.9b with v = (q_r_dd)_d: the model is
    driven by ``Q_r = M~ (q_r_dd)_d + F~``, which keeps its q_r on the desired trajectory. The
    control is then ``Q_r = M~_model v + F~_model`` with v from the plant's actual librational
    state (Eq. 5.2b); the closed loop is exactly Eq. 5.4 only while the plant's flexible state is
    the model's.

    Parameters
    ----------
    fmu_path : path-like
        The plant FMU, of which a second instance is the model.
    kp, kv, q_desired, switch_on_time
        As for :func:`flt_controller`.
    t_end : float
        End of the model's off-line integration [s]; the controller refuses later times.
    parameters : dict, optional
        FMU parameter values (SI) of the model, as given to the plant.
    rtol : float, optional
        Relative tolerance of the model's integration (absolute: ``rtol`` times the nominals).

    Returns
    -------
    callable
        ``controller(t, x, plant) -> dict`` as :func:`flt_controller`'s, with attributes
        ``model_state(t)`` (the model's full state at t) and ``close()``, which frees the model
        instance (call it when done, e.g. with ``contextlib.closing``).

    Raises
    ------
    ValueError
        As :func:`flt_controller`, or if ``t_end`` is not a finite time > 0; the controller raises
        it for a time outside [0, t_end].
    SimulationError
        If the model's integration fails.
    """
    from scipy.integrate import solve_ivp

    from ..errors import SimulationError

    t_end = float(t_end)
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end must be a finite time > 0 in s (got {t_end!r})")
    model = PlantFunction(fmu_path, parameters=parameters)
    try:
        names = model.state_names
        angle = [names.index(a) for a in _ANGLES]
        rate = [names.index(a + "_rate") for a in _ANGLES]
        flexible = [j for j in range(model.nx) if j not in angle + rate]

        def model_state(t, flexible_state):
            """The model's full state: the desired q_r, q_r_dot and the given flexible coordinates and rates."""
            q_d, q_d_dot, _ = desired(t)
            x = np.empty(model.nx)
            x[angle], x[rate], x[flexible] = q_d, q_d_dot, flexible_state
            return x

        def flexible_rates(t, flexible_state):
            """Eq. 5.9b with q_r = (q_r)_d: the model under Q_r = M~ (q_r_dd)_d + F~."""
            x = model_state(t, flexible_state)
            M, F = reduced_dynamics(model, t, x)
            torques = dict(zip(ATTITUDE_INPUTS, M @ desired(t)[2] + F))
            return model.derivatives(x, t=t, inputs=torques)[flexible]

        def model_terms(plant, t, x):
            """M~ and F~ of the model at t (the plant's state x is not used: quasi-open loop)."""
            if not 0.0 <= t <= t_end:
                raise ValueError(f"the quasi-open loop model was integrated over [0, {t_end:g}] s "
                                 f"(asked for t = {t:.6g} s)")
            return reduced_dynamics(model, t, model_state(t, trajectory(t)))

        controller = flt_controller(kp=kp, kv=kv, q_desired=q_desired, switch_on_time=switch_on_time,
                                    reduced_terms=model_terms)
        desired = controller.desired
        if flexible:
            solution = solve_ivp(flexible_rates, (0.0, t_end), model.x0[flexible], method="LSODA", rtol=rtol,
                                 atol=rtol * _state_nominals(model)[flexible], dense_output=True)
            if not solution.success:
                raise SimulationError(f"{model.path.name}: the quasi-open loop model failed at t = "
                                      f"{solution.t[-1]:.6g} s: {solution.message}")
            trajectory = solution.sol
        else:  # a rigid plant: the model is the desired attitude alone
            def trajectory(t):
                return np.empty(0)
    except BaseException:
        model.close()
        raise
    controller.model_state = lambda t: model_state(t, trajectory(t))
    controller.close = model.close
    return controller
