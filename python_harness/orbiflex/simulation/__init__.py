"""Simulating an FMU with fmpy, writing its result, and plotting it."""

from .plots import plot_response
from .simulate import parse_assignments, result_to_csv, simulate

__all__ = ["parse_assignments", "plot_response", "result_to_csv", "simulate"]
