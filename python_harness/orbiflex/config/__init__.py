"""The spacecraft configuration: reading the YAML, checking it, and the normalized JSON the core reads."""

from .normalize import (BODY_KINDS, FLEXIBLE_KINDS, coordinate_names, load_config, normalize_config, read_config_data,
                        write_normalized_json)

__all__ = ["BODY_KINDS", "FLEXIBLE_KINDS", "coordinate_names", "load_config", "normalize_config", "read_config_data",
           "write_normalized_json"]
