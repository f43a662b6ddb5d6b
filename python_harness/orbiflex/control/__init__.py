"""Attitude control: the closed loop, its blocks, controller designs, trim and linearization, ``orbiflex control``."""

from .closed_loop import reduced_dynamics, simulate_closed_loop
from .designs import (ATTITUDE_INPUTS, bryson_lqr_design, flt_controller, gains_from_orbit_units, linearize_fd,
                      lqr_controller, lqr_design, pd_controller, place_design, qolc_controller, state_feedback)
from .equilibrium import find_equilibrium
from .linearization import OperatingPoint, linearize
from .loop_blocks import ControllerFmu, LinearController, load_loop

__all__ = ["ATTITUDE_INPUTS", "ControllerFmu", "LinearController", "OperatingPoint", "bryson_lqr_design",
           "find_equilibrium", "flt_controller", "gains_from_orbit_units", "linearize", "linearize_fd", "load_loop",
           "lqr_controller", "lqr_design", "pd_controller", "place_design", "qolc_controller", "reduced_dynamics",
           "simulate_closed_loop", "state_feedback"]
