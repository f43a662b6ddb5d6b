"""An FMU's model description: where the FMU is, and its variables' names, units and start values."""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import SimulationError

CONFIG_SUFFIXES = (".yaml", ".yml")


def resolve_fmu(model):
    """The FMU of a model given as an ``.fmu`` file or a YAML configuration.

    Parameters
    ----------
    model : str or os.PathLike
        An ``.fmu`` file, or a ``.yaml``/``.yml`` configuration, which is
        built with :func:`orbiflex.fmu.build.build_fmu` into ``build/fmus/``.

    Returns
    -------
    pathlib.Path
        The FMU file.

    Raises
    ------
    SimulationError
        The FMU does not exist, or ``model`` is neither an FMU nor a YAML file.
    ConfigError, BuildError
        Building the FMU from the configuration failed.
    """
    path = Path(model)
    suffix = path.suffix.lower()
    if suffix in CONFIG_SUFFIXES:
        from .build import build_fmu  # the build machinery (CMake, describe tool) is only needed here

        return build_fmu(path)
    if suffix != ".fmu":
        raise SimulationError(f"{path}: expected an .fmu file or a .yaml configuration (got suffix {suffix!r})")
    if not path.is_file():
        raise SimulationError(f"{path}: no such FMU file")
    return path


def load_model_description(fmu):
    """Read the model description of an FMU.

    Parameters
    ----------
    fmu : str or os.PathLike
        The FMU file.

    Returns
    -------
    fmpy.model_description.ModelDescription
        The parsed ``modelDescription.xml``.

    Raises
    ------
    SimulationError
        The file is missing, not an FMU, or its model description is invalid.
    """
    from fmpy import read_model_description

    try:
        return read_model_description(os.fspath(fmu))
    except Exception as exc:  # fmpy raises plain Exception, zipfile and lxml errors
        raise SimulationError(f"{fmu}: cannot read the model description ({exc})") from exc


def continuous_state_names(model_description):
    """Names of the continuous states, in state-vector order (``pitch``, ..., ``pitch_rate``, ...)."""
    return [derivative.variable.derivative.name for derivative in model_description.derivatives]


def output_names(model_description):
    """Names of the outputs besides the continuous states, in model-description order.

    Every state is an output too (causality ``output``, DESIGN §1); :func:`continuous_state_names`
    lists those.
    """
    states = set(continuous_state_names(model_description))
    return [output.variable.name for output in model_description.outputs if output.variable.name not in states]


def settable_names(model_description):
    """Names of the variables a start value can be given for: parameters, inputs and states."""
    return [variable.name for variable in model_description.modelVariables if variable.start is not None]


def variable_units(model_description):
    """Unit of every variable, ``name -> unit`` (``""`` for a dimensionless one)."""
    return {variable.name: variable_unit(variable) for variable in model_description.modelVariables}


def start_value(model_description, name):
    """The start value of a variable, as a float.

    Raises
    ------
    SimulationError
        The model has no such variable, or it has no start value.
    """
    for variable in model_description.modelVariables:
        if variable.name == name:
            if variable.start is None:
                raise SimulationError(f"{model_description.modelName}: {name} has no start value")
            return float(variable.start)
    raise SimulationError(f"{model_description.modelName}: has no variable {name!r}")


def variable_unit(variable):
    """Unit of an fmpy ``ScalarVariable``, declared on it or on its type (``""`` when none)."""
    if variable.unit:
        return variable.unit
    if variable.declaredType is not None and getattr(variable.declaredType, "unit", None):
        return variable.declaredType.unit
    return ""
