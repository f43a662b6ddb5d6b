"""Exception hierarchy of orbiflex.

Every error orbiflex raises on purpose derives from :class:`OrbiflexError`, so
a caller can catch the whole family with one ``except`` clause and still tell a
bad configuration (:class:`ConfigError`) from a failed build
(:class:`BuildError`) or a failed simulation (:class:`SimulationError`).
"""

from __future__ import annotations

__all__ = ["OrbiflexError", "ConfigError", "BuildError", "SimulationError"]


class OrbiflexError(Exception):
    """Base class of every error orbiflex raises on purpose."""


class ConfigError(OrbiflexError):
    """A spacecraft configuration is malformed or non-physical.

    The message names the file, the line when it is known, the offending field and its value, e.g.
    ``configs/fel.yaml: line 31: stinger.mass must be > 0 (got -270)``.

    Parameters
    ----------
    problem : str
        What is wrong with the field, phrased to follow the field name
        (``"must be > 0 (got -270)"``).
    path : str or os.PathLike
        The configuration file (or a label such as ``"<dict>"`` for an
        in-memory configuration).
    field : str or None, optional
        Dotted path of the offending field (``"stinger.mass"``,
        ``"bodies[2].name"``, ``"orbit.period"``); ``None`` when the problem
        concerns the file as a whole (malformed YAML, not a mapping).
    line : int or None, optional
        The line of the field in the file (1-based), when the configuration came from one.

    Attributes
    ----------
    path : str
        The configuration file.
    field : str or None
        Dotted path of the offending field.
    problem : str
        The message without the file and field prefix.
    line : int or None
        The line of the field.
    """

    def __init__(self, problem, *, path, field=None, line=None):
        self.path = str(path)
        self.field = field
        self.problem = problem
        self.line = line
        prefix = self.path + (f": line {line}" if line is not None else "") + (f": {field} " if field else ": ")
        super().__init__(prefix + problem)

    def __reduce__(self):
        # Keyword-only arguments defeat Exception's default pickling
        # (needed when errors cross process boundaries).
        return (_rebuild_config_error, (self.problem, self.path, self.field, self.line))


def _rebuild_config_error(problem, path, field, line):
    """Recreate a :class:`ConfigError` from its pickled parts."""
    return ConfigError(problem, path=path, field=field, line=line)


class BuildError(OrbiflexError):
    """Building an FMU (model description, C++ core, packaging) failed."""


class SimulationError(OrbiflexError):
    """Loading, initializing or integrating an FMU failed."""
