"""The spacecraft configuration: the typed model (:mod:`.model`), reading it, and the normalized JSON the core reads."""

import json
from pathlib import Path

from .model import (BODY_KINDS, BODY_MODELS, FLEXIBLE_KINDS, Attitude, Beam, Deploy, Orbit, Plate, PointMass, Pointing,
                    Rigid, Slew, Spacecraft, Thermal, coordinate_names)
from .reading import read_config_data

__all__ = ["BODY_KINDS", "BODY_MODELS", "FLEXIBLE_KINDS", "Attitude", "Beam", "Deploy", "Orbit", "Plate", "PointMass",
           "Pointing", "Rigid", "Slew", "Spacecraft", "Thermal", "coordinate_names", "load_config", "normalize_config",
           "read_config_data", "write_normalized_json"]


def load_config(path):
    """Read, validate and normalize a configuration file: the core's form, in SI units (:mod:`.model`).

    Raises
    ------
    ConfigError
        The file is unreadable, not YAML, or not a valid configuration; the message names the
        file, the line, the field and the value.
    """
    return Spacecraft.from_yaml(path).to_core()


def normalize_config(raw, source="<dict>"):
    """Validate an in-memory configuration (as parsed from YAML; not modified) and normalize it."""
    return Spacecraft.from_data(raw, source).to_core()


def write_normalized_json(cfg, path):
    """Write a normalized configuration as the JSON the C++ core reads (parent directories created).

    Raises
    ------
    ValueError
        ``cfg`` holds a NaN or an infinity (a normalized configuration never does).
    """
    destination = Path(path)
    destination.parent.mkdir(parents=True, exist_ok=True)
    destination.write_text(json.dumps(cfg, indent=2, allow_nan=False) + "\n", encoding="utf-8")
