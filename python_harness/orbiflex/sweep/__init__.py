"""Co-design sweeps: closed-loop metrics over a grid of controller gains and plant parameters (:mod:`.codesign`)."""

from .codesign import SweepError, SweepReport, SweepSpec, controller_from_spec, evaluate_point, load_sweep_spec, run_sweep

__all__ = ["SweepError", "SweepReport", "SweepSpec", "controller_from_spec", "evaluate_point", "load_sweep_spec",
           "run_sweep"]
