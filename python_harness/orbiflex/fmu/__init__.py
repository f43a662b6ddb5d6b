"""FMUs: building them from a configuration, their model descriptions, the plant as a function, controller FMUs."""

from .build import build_fmu
from .controllers import CONTROLLER_KINDS, build_controller_fmu, flt_gains
from .info import describe
from .plant import PlantFunction

__all__ = ["CONTROLLER_KINDS", "PlantFunction", "build_controller_fmu", "build_fmu", "describe", "flt_gains"]
