"""Reading a configuration file, and naming where in it a validation error is.

The YAML loader refuses duplicate keys and reads YAML 1.2 exponent floats (``1e5``); a validation
error of the model becomes a :class:`~orbiflex.errors.ConfigError` naming the file, the line (when
the configuration came from a file), the field's dotted path (a body by its name: ``boom.mass``),
the problem and the value.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from ..errors import ConfigError
from .fields import IDENTIFIER


class _ConfigLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` reading ``1e5``/``1.0e5`` as floats (YAML 1.2; PyYAML's 1.1 makes them strings)
    and refusing a key given twice (which would silently keep the last value)."""

    def construct_mapping(self, node, deep=False):
        """Construct a mapping, refusing a key given twice (merge keys ``<<`` aside)."""
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _value_node in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                if not isinstance(key, (str, int, float, bool)) and key is not None:
                    continue  # unhashable keys: the base class reports them
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark,
                        f"found duplicate key {key!r}", key_node.start_mark,
                    )
                seen.add(key)
        return super().construct_mapping(node, deep=deep)


_ConfigLoader.yaml_implicit_resolvers = {
    first: list(resolvers) for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
# YAML 1.2 floats with an exponent: 1e5, 1.0e5, -2.5E-3, .5e3.
_ConfigLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def read_config_data(path):
    """A configuration file parsed (``1e5`` a float, duplicate keys refused), not yet validated."""
    return parse_config_text(read_config_text(path), path)


def read_config_text(path):
    """The text of a configuration file."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot be read ({exc})", path=path) from exc


def parse_config_text(text, path):
    """Parse the text of configuration ``path`` (duplicate keys refused, ``1e5`` a float)."""
    try:
        return yaml.load(text, Loader=_ConfigLoader)  # noqa: S506 -- a SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        raise ConfigError(f"{where}invalid YAML: {exc.problem or exc.context}", path=path) from exc
    except yaml.YAMLError as exc:
        raise ConfigError(f"invalid YAML: {exc}", path=path) from exc


def configuration_error(error, *, raw, source, text=None):
    """The :class:`ConfigError` of the first problem in a pydantic ``ValidationError`` of ``raw``.

    ``raw`` (as parsed) gives the bodies' names for the field path; ``text``, the file's, the line.
    """
    first = error.errors(include_url=False)[0]
    parts = list(first["loc"])
    if parts[:1] == ["bodies"] and len(parts) > 2:
        del parts[2]  # the body's kind, which pydantic's discriminated union puts in the location
    parts += list(first.get("ctx", {}).get("at", ()))
    if first["type"] == "orbiflex":
        problem = first["msg"]
    else:  # a check of pydantic's own
        problem = f"{first['msg'][:1].lower()}{first['msg'][1:]} (got {first['input']!r})"
    line = _line(text, parts) if text is not None else None
    return ConfigError(problem, path=source, field=_field_path(parts, raw) or None, line=line)


def _field_path(parts, raw):
    """``bodies.1.mass`` -> ``boom.mass`` (the body by its name once it has a usable one), else ``bodies[1].mass``."""
    head, rest = "", parts
    if parts[:1] == ["bodies"] and len(parts) > 1 and isinstance(parts[1], int):
        body = raw["bodies"][parts[1]]
        name = body.get("name") if isinstance(body, dict) else None
        usable = isinstance(name, str) and IDENTIFIER.match(name) and parts[2:] != ["name"]
        head, rest = (name, parts[2:]) if usable else (f"bodies[{parts[1]}]", parts[2:])
    for part in rest:
        head = f"{head}[{part}]" if isinstance(part, int) else (f"{head}.{part}" if head else str(part))
    return head


def _line(text, parts):
    """Line (1-based) of the deepest node of ``parts`` that the document has (a missing key: its mapping's)."""
    try:
        node = yaml.compose(text, Loader=_ConfigLoader)  # noqa: S506 -- a SafeLoader subclass
    except yaml.YAMLError:
        return None
    line = None if node is None else node.start_mark.line + 1
    for part in parts:
        if isinstance(node, yaml.MappingNode):
            match = next(((key, value) for key, value in node.value if key.value == part), None)
            if match is None:
                break
            line, node = match[0].start_mark.line + 1, match[1]
        elif isinstance(node, yaml.SequenceNode) and isinstance(part, int) and part < len(node.value):
            node = node.value[part]
            line = node.start_mark.line + 1
        else:
            break
    return line
