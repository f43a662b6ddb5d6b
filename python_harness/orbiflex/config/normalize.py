"""Spacecraft configurations: load, validate and normalize (DESIGN §3).

A configuration is a YAML file that users write, in engineering units
(degrees, degrees per second).  :func:`load_config` reads it,
:func:`normalize_config` validates it and converts it to the *normalized*
form, a plain ``dict`` in SI units (radians, rad/s) that
:func:`write_normalized_json` writes for the C++ core.  Every problem is
rejected where it enters, as a :class:`~orbiflex.errors.ConfigError` that
names the file, the field and the offending value; nothing non-physical
reaches the dynamics to come back later as a NaN.

Normalized schema (every key is always present; a key that does not apply
to a body's kind is ``null``, except ``modes`` (``[]``) and ``initial``
(``{}``))::

    {"name": str, "description": str,
     "orbit": {"period": s, "eccentricity": -, "true_anomaly_start": rad,
               "ascending_node": rad, "inclination": rad,
               "perigee_argument": rad, "frozen": bool},
     "initial": {"pitch", "roll", "yaw": rad,
                 "pitch_rate", "roll_rate", "yaw_rate": rad/s},
     "thermal": bool, "thermal_strain": "thesis" | "stress_free",
     "pointing": {"tip": body, "base": body, "target": [3] m, "origin": "base"|"centre_of_mass"} or null,
     "bodies": [{"name", "kind", "parent", "mass", "inertia", "cm", "attach",
                 "orientation", "length", "width", "frequency", "EI", "D",
                 "poisson", "modes", "damping", "initial",
                 "thermal": {"reference_length": m} or null,
                 "slew": {"axis": 0 | 1 | 2, "profile": "sine_ramp" | "table",
                          "angle": rad, "duration": s, "start": s,
                          "table": [[s, rad], ...] or null} or null}, ...]}

Bodies keep the order of the file; the first one is the central body B_c
(the root of the tree, ``parent`` null).  A beam or plate appendage is
cantilevered at its own x = 0 and extends along its own +X; a beam or plate
central body is free-free and centred on the origin along X
(x in [-l/2, l/2]).  A plate spans y in [-w/2, w/2] and deflects along its
own Z.

Thermal deformation (thesis §2.3.3, §3.5).  The top-level ``thermal`` switch
is the thesis's '0'/'1' index: ``true`` includes the thermal shape of every
body with a ``thermal`` block, ``false`` ignores them (they are still
validated).  A body's block gives its thermal reference length l* directly,
as the ratio L* = l / l* (§4.3.2), or from material properties (Eq. 2.16 for
a thin-walled tubular beam, Eq. 2.19 with its heat balance for a plate); the
normalized form is always l* in metres.  ``thermal_strain`` selects how the
thermal shape enters the strain energy: ``"thesis"`` (Eq. 2.40, inside it)
or ``"stress_free"`` (the elastic coordinates measured from it).

Slewing (thesis §4.4).  A ``slew`` block prescribes the rotation mu(t) of a
body relative to its parent about one of its own axes.  ``sine_ramp`` is
Eq. (4.4) in time: mu = A [(t - t0)/T - sin(2 pi (t - t0)/T) / (2 pi)] for
t0 <= t <= t0 + T, 0 before and A after, with zero rate and acceleration at
both ends.  ``table`` lists [t, mu] rows (absolute times, first angle 0)
that the core interpolates by a clamped cubic spline with zero end rates,
constant after the last row; its normalized ``start``, ``duration`` and
``angle`` are the first time, the time span and the last angle.

Pointing (Eq. 4.5).  ``pointing`` names a beam whose tip is the end
effector, a base body whose attachment point (joint) is the reference
origin, and the desired tip position relative to that origin in F_s.
"""

from __future__ import annotations

import difflib
import json
import math
import numbers
import re
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import brentq

from ..errors import ConfigError

__all__ = [
    "BODY_KINDS",
    "FLEXIBLE_KINDS",
    "coordinate_names",
    "load_config",
    "normalize_config",
    "read_config_data",
    "write_normalized_json",
]

BODY_KINDS = ("rigid", "point_mass", "beam", "plate")
FLEXIBLE_KINDS = ("beam", "plate")

_TOP_LEVEL_KEYS = ("name", "description", "orbit", "initial", "thermal", "thermal_strain", "pointing",
                   "deployment_model", "bodies")
# How a deploying appendage's changing mass enters (§4.5): "material" (the stowed material slides
# out, momentum conserved) or "thesis" (adds Eq. 4.6's (m'/m) dT/dq_dot term).
_DEPLOYMENT_MODELS = ("material", "thesis", "thesis_appendage", "thesis_flexible")
_THERMAL_STRAIN_MODELS = ("thesis", "stress_free")  # Eq. 2.40 as written | strain measured from the thermal shape
_POINTING_KEYS = ("tip", "base", "target", "origin")
_POINTING_ORIGINS = ("base", "centre_of_mass")
_ORBIT_ANGLES = ("true_anomaly_start", "ascending_node", "inclination", "perigee_argument")
_ORBIT_KEYS = ("period", "eccentricity", *_ORBIT_ANGLES, "frozen")
_ATTITUDE_ANGLES = ("pitch", "roll", "yaw")
_ATTITUDE_KEYS = (*_ATTITUDE_ANGLES, *(f"{angle}_rate" for angle in _ATTITUDE_ANGLES))

_COMMON_BODY_KEYS = ("name", "kind", "parent", "mass", "attach", "orientation")
_KIND_BODY_KEYS = {
    "rigid": ("inertia", "cm", "slew"),
    "point_mass": (),
    "beam": ("length", "frequency", "EI", "modes", "damping", "initial", "thermal", "slew", "deploy"),
    "plate": ("length", "width", "frequency", "D", "poisson", "modes", "damping", "initial", "thermal", "slew", "deploy"),
}
# Why a key is refused on a kind, where "only on: ..." alone would not say it.
_KIND_KEY_REASONS = {("point_mass", "slew"): "a point has no orientation to slew"}
# Order of the keys in a normalized body.
_BODY_KEYS = (
    "name", "kind", "parent", "mass", "inertia", "cm", "attach", "orientation",
    "length", "width", "frequency", "EI", "D", "poisson", "modes", "damping", "initial",
    "thermal", "slew", "deploy",
)
# A slew is a rotation relative to the parent, which the central body does not have;
# a deployment extends an appendage out of its parent.
_FIRST_BODY_FORBIDDEN_KEYS = ("attach", "orientation", "slew", "deploy")
# Deployment / retrieval (§4.5): the length goes from from_length to to_length.
_DEPLOY_KEYS = ("from_length", "to_length", "start", "duration", "profile", "rigid_below")
_DEPLOY_PROFILES = ("constant_rate", "sine_ramp")

# Thermal deformation (§2.3.3): one of three ways to give the thermal reference length l*.
_THERMAL_SPECS = {
    "reference_length": "m, l*",
    "ratio": "L* = length / l*",
    "material": "physical properties, Eq. 2.16 or 2.19",
}
_STEFAN_BOLTZMANN = 5.670374419e-8  # W m^-2 K^-4, sigma_t
_SOLAR_FLUX = 1353.0                # W m^-2, q_s (the thesis's value)
# Material keys: (meaning, bounds for _check_number).  Beam: thin-walled tube of radius a, wall b (Eq. 2.16).
_POSITIVE = {"lower": 0.0, "lower_open": True}
_FRACTION = {"lower": 0.0, "upper": 1.0, "lower_open": True}
_MATERIAL_COMMON_KEYS = {
    "absorptivity": ("alpha_s, solar absorptivity in (0, 1]", _FRACTION),
    "expansion": ("alpha_t, coefficient of thermal expansion, 1/K", _POSITIVE),
    "conductivity": ("k, thermal conductivity, W/(m K)", _POSITIVE),
    "emissivity": ("epsilon, infrared emissivity in (0, 1]", _FRACTION),
}
_MATERIAL_KIND_KEYS = {
    "beam": {"a": ("a, tube radius, m", _POSITIVE), "b": ("b, tube wall thickness, m", _POSITIVE)},
    "plate": {"thickness": ("t, plate thickness, m", _POSITIVE)},
}
_MATERIAL_OPTIONAL_KEYS = ("solar_flux",)  # q_s, W/m^2, default _SOLAR_FLUX

# Slewing (§4.4): prescribed rotation about one of the body's own axes.
_SLEW_AXES = ("x", "y", "z")
_SLEW_KEYS = ("axis", "profile", "angle", "duration", "start", "table")
_SLEW_PROFILE_KEYS = {"sine_ramp": ("angle", "duration", "start"), "table": ("table",)}

# Tensor entries of the mapping form of an inertia; I[x][y] = -∫xy dm (DESIGN §3).
_INERTIA_MOMENTS = ("xx", "yy", "zz")
_INERTIA_PRODUCTS = ("xy", "xz", "yz")
_INERTIA_INDEX = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}

_DEFAULT_POISSON = 0.3
_INERTIA_RELATIVE_TOLERANCE = 1e-9
_GEOMETRY_TOLERANCE = 1e-9  # m: how far an attachment may sit off a beam axis or plate plane
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_MAX_VALUE_TEXT = 80


# --------------------------------------------------------------------------
# YAML reading


class _ConfigLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` that reads ``1e5``/``1.0e5`` as floats and rejects duplicate keys.

    PyYAML follows YAML 1.1, whose float syntax needs a dot *and* a signed
    exponent, so ``1.0e5`` or ``1e5`` would silently become strings.  A
    repeated key would silently keep the last value.  Both would let a typo
    pass, so this loader fixes the first and rejects the second.
    """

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
    """Parse a configuration file into plain Python objects, not yet validated.

    The loader reads exponent numbers such as ``1e5`` as floats and refuses
    duplicate keys, so studies that derive variants from a file read it the
    same way the validator does.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    object
        Whatever the document holds (``None`` for an empty file).

    Raises
    ------
    ConfigError
        The file cannot be read, or is not valid YAML (with line and column).
    """
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot be read ({exc})", path=path) from exc
    try:
        return yaml.load(text, Loader=_ConfigLoader)  # noqa: S506 -- a SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        raise ConfigError(f"{where}invalid YAML: {exc.problem or exc.context}", path=path) from exc
    except yaml.YAMLError as exc:
        raise ConfigError(f"invalid YAML: {exc}", path=path) from exc


# --------------------------------------------------------------------------
# Public API


def load_config(path):
    """Read, validate and normalize a spacecraft configuration file.

    Parameters
    ----------
    path : str or os.PathLike
        YAML file in the format of DESIGN §3.

    Returns
    -------
    dict
        The normalized configuration, in SI units (see the module docstring).

    Raises
    ------
    ConfigError
        The file is unreadable, not YAML, or not a valid configuration; the
        message names the file, the field and the value.
    """
    return normalize_config(read_config_data(path), source=str(path))


def normalize_config(raw, source="<dict>"):
    """Validate an in-memory configuration and convert it to the normalized form.

    Parameters
    ----------
    raw : dict
        A configuration as parsed from YAML (degrees, degrees per second).
        It is not modified.
    source : str, optional
        Where ``raw`` came from; used as the file name in error messages.

    Returns
    -------
    dict
        The normalized configuration, in SI units (see the module docstring).

    Raises
    ------
    ConfigError
        ``raw`` is not a valid configuration.
    """
    try:
        return _normalize_top_level(raw)
    except _InvalidField as invalid:
        raise ConfigError(invalid.problem, path=source, field=invalid.field) from None


def write_normalized_json(cfg, path):
    """Write a normalized configuration as the JSON the C++ core reads.

    Parameters
    ----------
    cfg : dict
        A configuration returned by :func:`load_config` or
        :func:`normalize_config`.
    path : str or os.PathLike
        Destination file; missing parent directories are created.

    Raises
    ------
    ValueError
        ``cfg`` holds a NaN or an infinity (a normalized configuration never does).
    """
    text = json.dumps(cfg, indent=2, allow_nan=False)
    destination = Path(path)
    destination.parent.mkdir(parents=True, exist_ok=True)
    destination.write_text(text + "\n", encoding="utf-8")


def coordinate_names(body):
    """Names of a normalized body's modal coordinates, in state order.

    Parameters
    ----------
    body : dict
        A normalized body (needs ``kind`` and ``modes``).

    Returns
    -------
    list of str
        Beam with ``modes == [n]``: ``P1 .. Pn`` (bending along the body's Y)
        then ``Q1 .. Qn`` (along Z).  Plate with ``modes == [S, T]``:
        ``H1_1, H1_2, .., H1_T, H2_1, .., HS_T`` (s outer, t inner).
        Rigid body or point mass: ``[]``.
    """
    kind = body["kind"]
    if kind == "beam":
        (count,) = body["modes"]
        return [f"P{r}" for r in range(1, count + 1)] + [f"Q{r}" for r in range(1, count + 1)]
    if kind == "plate":
        s_count, t_count = body["modes"]
        return [f"H{s}_{t}" for s in range(1, s_count + 1) for t in range(1, t_count + 1)]
    return []


# --------------------------------------------------------------------------
# Generic checks.  They raise _InvalidField, which normalize_config turns into
# a ConfigError carrying the file name.


class _InvalidField(Exception):
    """A field failed a check (internal; the public error is ConfigError)."""

    def __init__(self, field, problem):
        super().__init__(f"{field} {problem}")
        self.field = field
        self.problem = problem


def _describe(value):
    """Short text of a value for an error message (``repr``, truncated)."""
    text = repr(value)
    return text if len(text) <= _MAX_VALUE_TEXT else text[: _MAX_VALUE_TEXT - 3] + "..."


def _join(field, key):
    """Dotted path of ``key`` inside ``field`` (``field`` None: top level)."""
    return f"{field}.{key}" if field else str(key)


def _is_number(value):
    """Whether ``value`` is a real number; ``bool`` is not a number."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _is_integer(value):
    """Whether ``value`` is an integer; ``bool`` is not an integer."""
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


def _check_mapping(value, *, field, what="a mapping"):
    """Return ``value`` if it is a mapping with string keys."""
    subject = "" if field else "the top level "  # field None: the document itself
    if not isinstance(value, dict):
        raise _InvalidField(field, f"{subject}must be {what} (got {_describe(value)})")
    for key in value:
        if not isinstance(key, str):
            raise _InvalidField(field, f"{subject}has a key that is not a string (got {_describe(key)})")
    return value


def _check_keys(mapping, *, allowed, field):
    """Reject keys of ``mapping`` that are not in ``allowed``, suggesting the nearest one.

    Parameters
    ----------
    mapping : dict
        A mapping with string keys.
    allowed : sequence of str
        The valid keys.
    field : str or None
        Dotted path of ``mapping`` (None: top level).
    """
    for key in mapping:
        if key not in allowed:
            nearest = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
            hint = f"did you mean {nearest[0]!r}? " if nearest else ""
            raise _InvalidField(
                _join(field, key),
                f"is not a valid key ({hint}valid keys: {', '.join(allowed)}) (got {key!r})",
            )


def _require(mapping, key, *, field, meaning=""):
    """Return ``mapping[key]``, or fail naming the missing field."""
    if key not in mapping:
        explanation = f" ({meaning})" if meaning else ""
        raise _InvalidField(_join(field, key), f"is required{explanation} but missing")
    return mapping[key]


def _bounds_text(*, lower, upper, lower_open, upper_open):
    """Human text of an interval: ``> 0``, ``>= 0``, ``in [0, 1)`` ..."""
    if lower is not None and upper is not None:
        left = "(" if lower_open else "["
        right = ")" if upper_open else "]"
        return f"in {left}{lower:g}, {upper:g}{right}"
    if lower is not None:
        return f"{'>' if lower_open else '>='} {lower:g}"
    return f"{'<' if upper_open else '<='} {upper:g}"


def _check_number(value, *, field, lower=None, upper=None, lower_open=False, upper_open=False):
    """Return ``value`` as a finite float within optional bounds.

    Parameters
    ----------
    value : object
        The candidate.
    field : str
        Dotted path, for the error message.
    lower, upper : float, optional
        Bounds of the admissible interval.
    lower_open, upper_open : bool, optional
        Whether the bound itself is excluded.

    Returns
    -------
    float
    """
    if not _is_number(value):
        raise _InvalidField(field, f"must be a number (got {_describe(value)})")
    number = float(value)
    if not math.isfinite(number):
        raise _InvalidField(field, f"must be finite (got {_describe(value)})")
    below = lower is not None and (number <= lower if lower_open else number < lower)
    above = upper is not None and (number >= upper if upper_open else number > upper)
    if below or above:
        interval = _bounds_text(lower=lower, upper=upper, lower_open=lower_open, upper_open=upper_open)
        raise _InvalidField(field, f"must be {interval} (got {_describe(value)})")
    return number


def _check_integer(value, *, field, minimum):
    """Return ``value`` if it is an integer >= ``minimum``."""
    if not _is_integer(value):
        raise _InvalidField(field, f"must be an integer (got {_describe(value)})")
    if value < minimum:
        raise _InvalidField(field, f"must be >= {minimum} (got {_describe(value)})")
    return int(value)


def _check_sequence(value, *, field, length, what):
    """Return ``value`` if it is a list (or tuple) of ``length`` items."""
    if not isinstance(value, (list, tuple)) or len(value) != length:
        raise _InvalidField(field, f"must be a list of {length} {what} (got {_describe(value)})")
    return value


def _check_vector(value, *, field, length=3, **bounds):
    """Return ``value`` as a list of ``length`` finite floats (bounds as in :func:`_check_number`)."""
    items = _check_sequence(value, field=field, length=length, what="numbers")
    return [_check_number(item, field=f"{field}[{i}]", **bounds) for i, item in enumerate(items)]


def _check_angles(value, *, field):
    """Return a 3-vector given in degrees as radians."""
    return [math.radians(angle) for angle in _check_vector(value, field=field)]


def _check_string(value, *, field):
    """Return ``value`` if it is a string."""
    if not isinstance(value, str):
        raise _InvalidField(field, f"must be a string (got {_describe(value)})")
    return value


def _check_identifier(value, *, field):
    """Return ``value`` if it is a name usable in FMI variable names (``[A-Za-z_][A-Za-z0-9_]*``)."""
    if not _IDENTIFIER.match(_check_string(value, field=field)):
        raise _InvalidField(
            field, f"must be an identifier (letters, digits, '_'; not starting with a digit) (got {value!r})"
        )
    return value


def _check_bool(value, *, field):
    """Return ``value`` if it is ``true`` or ``false``."""
    if not isinstance(value, bool):
        raise _InvalidField(field, f"must be true or false (got {_describe(value)})")
    return value


def _check_choice(value, *, field, choices):
    """Return ``value`` if it is one of ``choices``, suggesting the nearest otherwise."""
    if value not in choices:
        nearest = difflib.get_close_matches(value, choices, n=1) if isinstance(value, str) else []
        hint = f"did you mean {nearest[0]!r}? " if nearest else ""
        valid = ", ".join(repr(choice) for choice in choices)
        raise _InvalidField(field, f"must be one of {valid} ({hint}got {_describe(value)})")
    return value


def _exactly_one(mapping, *, options, field, what):
    """Which one of the alternative keys ``options`` a mapping gives; exactly one is required.

    Parameters
    ----------
    mapping : dict
        A mapping with string keys.
    options : dict
        Alternative keys, each with a short meaning for the message (``""``: none).
    field : str
        Dotted path of ``mapping``.
    what : str
        What the keys specify (``"stiffness specification"``).

    Returns
    -------
    str
        The key given.
    """
    given = [key for key in options if key in mapping]
    if len(given) != 1:
        listed = [f"{key!r} ({meaning})" if meaning else repr(key) for key, meaning in options.items()]
        alternatives = ", ".join(listed[:-1]) + " or " + listed[-1]
        got = " and ".join(f"{key}={_describe(mapping[key])}" for key in given)
        got = got or ("neither" if len(options) == 2 else "none")
        raise _InvalidField(field, f"needs exactly one {what}, {alternatives} (got {got})")
    return given[0]


def _check_body_name(value, *, names, field):
    """Return ``value`` if it names one of the bodies ``names``, suggesting the nearest otherwise."""
    name = _check_string(value, field=field)
    if name not in names:
        nearest = difflib.get_close_matches(name, names, n=1)
        hint = f"did you mean {nearest[0]!r}? " if nearest else ""
        raise _InvalidField(field, f"names no body ({hint}known bodies: {', '.join(names)}) (got {name!r})")
    return name


# --------------------------------------------------------------------------
# Top level, orbit and initial attitude


def _normalize_top_level(raw):
    """Validate the whole configuration and return its normalized form."""
    top = _check_mapping(raw, field=None, what="a mapping of configuration keys")
    _check_keys(top, allowed=_TOP_LEVEL_KEYS, field=None)
    name = _check_identifier(_require(top, "name", field=None), field="name")
    description = _check_string(top.get("description", ""), field="description")
    orbit = _normalize_orbit(_require(top, "orbit", field=None, meaning="at least orbit.period"))
    initial = _normalize_attitude(top.get("initial", {}))
    bodies_raw = _require(top, "bodies", field=None, meaning="the central body first, then its appendages")
    if not isinstance(bodies_raw, list) or not bodies_raw:
        raise _InvalidField("bodies", f"must be a non-empty list of bodies (got {_describe(bodies_raw)})")
    # The thermal switch is the thesis's '0'/'1' index (§3.5): false ignores the bodies' thermal blocks.
    thermal = _check_bool(top.get("thermal", False), field="thermal")
    thermal_strain = _check_choice(_check_string(top.get("thermal_strain", "thesis"), field="thermal_strain"),
                                   field="thermal_strain", choices=_THERMAL_STRAIN_MODELS)
    bodies = [_normalize_body(body, index=index) for index, body in enumerate(bodies_raw)]
    _check_tree(bodies)
    _check_attachments(bodies)
    pointing = _normalize_pointing(top.get("pointing"), bodies=bodies)
    deployment_model = _check_choice(_check_string(top.get("deployment_model", "material"), field="deployment_model"),
                                     field="deployment_model", choices=_DEPLOYMENT_MODELS)
    return {"name": name, "description": description, "orbit": orbit, "initial": initial,
            "thermal": thermal, "thermal_strain": thermal_strain, "pointing": pointing,
            "deployment_model": deployment_model, "bodies": bodies}


def _normalize_orbit(raw):
    """Keplerian orbit: period [s], eccentricity, angles [deg -> rad], frozen flag."""
    orbit = _check_mapping(raw, field="orbit")
    _check_keys(orbit, allowed=_ORBIT_KEYS, field="orbit")
    normalized = {
        "period": _check_number(_require(orbit, "period", field="orbit"), field="orbit.period",
                                lower=0.0, lower_open=True),
        "eccentricity": _check_number(orbit.get("eccentricity", 0.0), field="orbit.eccentricity",
                                      lower=0.0, upper=1.0, upper_open=True),
    }
    for angle in _ORBIT_ANGLES:
        normalized[angle] = math.radians(_check_number(orbit.get(angle, 0.0), field=f"orbit.{angle}"))
    normalized["frozen"] = _check_bool(orbit.get("frozen", False), field="orbit.frozen")
    return normalized


def _normalize_attitude(raw):
    """Initial attitude relative to F_s: angles [deg -> rad] and rates [deg/s -> rad/s], default 0."""
    initial = _check_mapping(raw, field="initial")
    _check_keys(initial, allowed=_ATTITUDE_KEYS, field="initial")
    return {key: math.radians(_check_number(initial.get(key, 0.0), field=f"initial.{key}"))
            for key in _ATTITUDE_KEYS}


# --------------------------------------------------------------------------
# Bodies


def _blank_body(*, name, kind):
    """A normalized body with every key present and nothing specific to a kind."""
    body = dict.fromkeys(_BODY_KEYS)
    body.update(name=name, kind=kind, attach=[0.0, 0.0, 0.0], orientation=[0.0, 0.0, 0.0],
                modes=[], initial={})
    return body


def _normalize_body(raw, *, index):
    """Validate one body of the ``bodies`` list and return it normalized.

    Parameters
    ----------
    raw : object
        The body as written in the file.
    index : int
        Its position in ``bodies``; 0 is the central body.

    Returns
    -------
    dict
        The normalized body (the parent is checked later, by :func:`_check_tree`).
    """
    label = f"bodies[{index}]"
    body_raw = _check_mapping(raw, field=label)
    # Name a typo after the body when its name is usable already ("boom.lenght").
    name_given = body_raw.get("name")
    usable_name = isinstance(name_given, str) and _IDENTIFIER.match(name_given)
    _check_keys(body_raw, allowed=_BODY_KEYS, field=name_given if usable_name else label)
    name = _check_identifier(_require(body_raw, "name", field=label), field=f"{label}.name")
    kind_given = _require(body_raw, "kind", field=name, meaning=" | ".join(BODY_KINDS))
    kind = _check_choice(_check_string(kind_given, field=f"{name}.kind"), field=f"{name}.kind", choices=BODY_KINDS)
    if index == 0 and kind == "point_mass":
        raise _InvalidField(f"{name}.kind", f"cannot be 'point_mass' for the central (first) body (got {kind!r})")
    _check_kind_keys(body_raw, kind=kind, prefix=name)
    body = _blank_body(name=name, kind=kind)
    body["parent"] = _normalize_parent(body_raw, index=index, prefix=name)
    body["mass"] = _check_number(_require(body_raw, "mass", field=name), field=f"{name}.mass",
                                 lower=0.0, lower_open=True)
    _normalize_placement(body_raw, body=body, index=index, prefix=name)
    _KIND_NORMALIZERS[kind](body_raw, body=body, prefix=name)
    # _check_kind_keys and _normalize_placement have refused these where they do not apply.
    body["thermal"] = _normalize_thermal(body_raw.get("thermal"), body=body, field=f"{name}.thermal")
    body["slew"] = _normalize_slew(body_raw.get("slew"), field=f"{name}.slew")
    body["deploy"] = _normalize_deploy(body_raw.get("deploy"), body=body, field=f"{name}.deploy")
    return body


def _normalize_placement(body_raw, *, body, index, prefix):
    """Attachment point [m] and orientation [deg -> rad] in the parent's frame (Eq. 2.30a).

    The central body defines F_c and has no parent frame, so it takes neither.
    """
    if index == 0:
        for key in _FIRST_BODY_FORBIDDEN_KEYS:
            if key in body_raw:
                raise _InvalidField(f"{prefix}.{key}",
                                    f"is not allowed on the central (first) body, which has no parent frame "
                                    f"(got {_describe(body_raw[key])})")
        return
    body["attach"] = _check_vector(body_raw.get("attach", [0.0, 0.0, 0.0]), field=f"{prefix}.attach")
    body["orientation"] = _check_angles(body_raw.get("orientation", [0.0, 0.0, 0.0]), field=f"{prefix}.orientation")


def _check_kind_keys(body_raw, *, kind, prefix):
    """Reject keys that are valid for some body kind but not for this one."""
    allowed = _COMMON_BODY_KEYS + _KIND_BODY_KEYS[kind]
    for key in body_raw:
        if key not in allowed:
            kinds = [other for other, keys in _KIND_BODY_KEYS.items() if key in keys]
            reason = _KIND_KEY_REASONS.get((kind, key))
            only = ", ".join(kinds) + (f"; {reason}" if reason else "")
            raise _InvalidField(
                f"{prefix}.{key}",
                f"is not allowed on a {kind} body (only on: {only}) (got {_describe(body_raw[key])})",
            )


def _normalize_parent(body_raw, *, index, prefix):
    """The parent's name; ``None`` for the central body, required for every other."""
    field = f"{prefix}.parent"
    if index == 0:
        parent = body_raw.get("parent")
        if parent is not None:
            raise _InvalidField(field, f"must be absent: the first body is the central body, the root of the "
                                       f"tree (got {_describe(parent)})")
        return None
    parent = _require(body_raw, "parent", field=prefix, meaning="only the first body has no parent")
    if parent is None:
        raise _InvalidField(field, "must name a body: only the first (central) body is a root, "
                                   "a second root is not allowed (got None)")
    return _check_string(parent, field=field)


def _normalize_rigid(body_raw, *, body, prefix):
    """Rigid body: inertia tensor about its own cm [kg m^2] and cm position [m]."""
    inertia = _check_inertia_form(_require(body_raw, "inertia", field=prefix), field=f"{prefix}.inertia")
    body["inertia"] = _check_inertia_physical(inertia, field=f"{prefix}.inertia")
    body["cm"] = _check_vector(body_raw.get("cm", [0.0, 0.0, 0.0]), field=f"{prefix}.cm")


def _normalize_point_mass(body_raw, *, body, prefix):
    """Point mass: nothing beyond the common keys (its mass sits at its origin)."""


def _normalize_beam(body_raw, *, body, prefix):
    """Uniform Euler-Bernoulli beam along its own X: length, stiffness, n modes per bending direction."""
    body["length"] = _check_number(_require(body_raw, "length", field=prefix), field=f"{prefix}.length",
                                   lower=0.0, lower_open=True)
    stiffness = _stiffness_key(body_raw, alternative="EI", prefix=prefix)
    if stiffness == "frequency":
        body["frequency"] = _check_number(body_raw["frequency"], field=f"{prefix}.frequency",
                                          lower=0.0, lower_open=True)
    elif _is_number(body_raw["EI"]):  # one number: the same rigidity in both bending directions
        body["EI"] = 2 * [_check_number(body_raw["EI"], field=f"{prefix}.EI", lower=0.0, lower_open=True)]
    else:
        body["EI"] = _check_vector(body_raw["EI"], field=f"{prefix}.EI", length=2, lower=0.0, lower_open=True)
    modes = _require(body_raw, "modes", field=prefix, meaning="bending modes per direction, an integer >= 1")
    body["modes"] = [_check_integer(modes, field=f"{prefix}.modes", minimum=1)]
    _normalize_modal_extras(body_raw, body=body, prefix=prefix)


def _normalize_plate(body_raw, *, body, prefix):
    """Uniform Kirchhoff plate in its own XY plane: length, width, stiffness, [S, T] modes."""
    body["length"] = _check_number(_require(body_raw, "length", field=prefix), field=f"{prefix}.length",
                                   lower=0.0, lower_open=True)
    body["width"] = _check_number(_require(body_raw, "width", field=prefix), field=f"{prefix}.width",
                                  lower=0.0, lower_open=True)
    stiffness = _stiffness_key(body_raw, alternative="D", prefix=prefix)
    body[stiffness] = _check_number(body_raw[stiffness], field=f"{prefix}.{stiffness}", lower=0.0, lower_open=True)
    body["poisson"] = _check_number(body_raw.get("poisson", _DEFAULT_POISSON), field=f"{prefix}.poisson",
                                    lower=-1.0, upper=0.5, lower_open=True, upper_open=True)
    modes = _check_sequence(
        _require(body_raw, "modes", field=prefix, meaning="[s, t], modes along the length and across the width"),
        field=f"{prefix}.modes", length=2, what="integers [s, t]",
    )
    body["modes"] = [_check_integer(count, field=f"{prefix}.modes[{i}]", minimum=1) for i, count in enumerate(modes)]
    _normalize_modal_extras(body_raw, body=body, prefix=prefix)


def _stiffness_key(body_raw, *, alternative, prefix):
    """Which stiffness specification a flexible body gives: ``"frequency"`` or ``alternative``; exactly one."""
    return _exactly_one(body_raw, options={"frequency": "Hz, first bending mode", alternative: ""},
                        field=prefix, what="stiffness specification")


def _normalize_modal_extras(body_raw, *, body, prefix):
    """Modal damping ratio (default 0) and initial modal coordinates [m, m/s] of a flexible body."""
    body["damping"] = _check_number(body_raw.get("damping", 0.0), field=f"{prefix}.damping", lower=0.0)
    initial = _check_mapping(body_raw.get("initial", {}), field=f"{prefix}.initial")
    coordinates = coordinate_names(body)
    allowed = coordinates + [f"{coordinate}_rate" for coordinate in coordinates]
    _check_keys(initial, allowed=allowed, field=f"{prefix}.initial")
    body["initial"] = {key: _check_number(initial[key], field=f"{prefix}.initial.{key}")
                       for key in allowed if key in initial}


_KIND_NORMALIZERS = {
    "rigid": _normalize_rigid,
    "point_mass": _normalize_point_mass,
    "beam": _normalize_beam,
    "plate": _normalize_plate,
}


# --------------------------------------------------------------------------
# Thermal deformation (thesis §2.3.3)


def _normalize_thermal(raw, *, body, field):
    """Thermal reference length l* [m] of a beam or plate from one of its three specifications.

    Parameters
    ----------
    raw : object
        The body's ``thermal`` block: ``{reference_length: m}``, ``{ratio: L*}``
        with L* = l / l* (§4.3.2), or ``{material: {...}}`` (Eq. 2.16 or 2.19);
        ``None`` (absent) for no thermal deformation.
    body : dict
        The normalized body so far (needs ``kind`` and ``length``).
    field : str
        Dotted path of the block.

    Returns
    -------
    dict or None
        ``{"reference_length": l*}``, or ``None``.
    """
    if raw is None:
        return None
    spec = _check_mapping(raw, field=field, what="a mapping with one of reference_length, ratio, material")
    _check_keys(spec, allowed=tuple(_THERMAL_SPECS), field=field)
    given = _exactly_one(spec, options=_THERMAL_SPECS, field=field, what="thermal specification")
    if given == "reference_length":
        reference = _check_number(spec[given], field=f"{field}.{given}", **_POSITIVE)
    elif given == "ratio":
        ratio = _check_number(spec[given], field=f"{field}.{given}", **_POSITIVE)
        reference = body["length"] / ratio  # L* = l / l*
        if not math.isfinite(reference):
            raise _InvalidField(f"{field}.{given}", f"gives a non-finite l* = length / ratio = "
                                                    f"{body['length']:g} / {ratio:g} (got {_describe(spec[given])})")
    else:
        reference = _material_reference_length(spec[given], kind=body["kind"], field=f"{field}.{given}")
    return {"reference_length": reference}


def _material_reference_length(raw, *, kind, field):
    """l* [m] from the physical properties of a beam (Eq. 2.16) or a plate (Eq. 2.19)."""
    material = _check_mapping(raw, field=field)
    required = {**_MATERIAL_COMMON_KEYS, **_MATERIAL_KIND_KEYS[kind]}
    _check_keys(material, allowed=(*required, *_MATERIAL_OPTIONAL_KEYS), field=field)
    values = {key: _check_number(_require(material, key, field=field, meaning=meaning), field=f"{field}.{key}",
                                 **bounds)
              for key, (meaning, bounds) in required.items()}
    values["solar_flux"] = _check_number(material.get("solar_flux", _SOLAR_FLUX), field=f"{field}.solar_flux",
                                         **_POSITIVE)
    if kind == "beam" and values["b"] > values["a"]:
        raise _InvalidField(f"{field}.b", f"must be <= a = {values['a']:g} m: a tube's wall is no thicker "
                                          f"than its radius (got {_describe(material['b'])})")
    try:
        if kind == "beam":
            reference = _beam_reference_length(**values)
        else:
            reference = _plate_reference_length(**values, field=field)
    except (ZeroDivisionError, OverflowError):  # extreme values (1e-320, 1e300) that float arithmetic cannot carry
        reference = math.nan
    if not (math.isfinite(reference) and reference > 0.0):
        raise _InvalidField(field, f"gives no finite, positive thermal reference length (l* = {reference:g} m) "
                                   f"(got {_describe(raw)})")
    return reference


def _beam_reference_length(*, absorptivity, expansion, conductivity, emissivity, a, b, solar_flux):
    """Eq. (2.16): thermal reference length of a thin-walled tubular beam (radius a, wall b).

    l* = 2a/(alpha_s alpha_t q_s) [k b/a^2 + 4 eps sigma (q_s alpha_s/(pi eps sigma))^(3/4) (8 - eps)/(4 - eps)].
    The bracket is the tube's conductive plus linearized radiative conductance; (q_s alpha_s/(pi eps sigma))^(1/4)
    is its mean temperature.
    """
    sigma = _STEFAN_BOLTZMANN
    conduction = conductivity * b / a**2
    mean_temperature_cubed = (solar_flux * absorptivity / (math.pi * emissivity * sigma)) ** 0.75
    radiation = 4.0 * emissivity * sigma * mean_temperature_cubed * (8.0 - emissivity) / (4.0 - emissivity)
    return 2.0 * a / (absorptivity * expansion * solar_flux) * (conduction + radiation)


def _plate_reference_length(*, absorptivity, expansion, conductivity, emissivity, thickness, solar_flux, field):
    """Eq. (2.19): l* = t/(alpha_t dT), dT = T1 - T2 from the plate's steady heat balance.

    The sunlit face (T1) and the dark face (T2) radiate what the plate absorbs, and the dark face radiates
    what conducts through the thickness::

        eps sigma (T1^4 + T2^4) = alpha_s q_s,        eps sigma T2^4 = (k/t) (T1 - T2).

    The second gives dT(T2) = eps sigma T2^4 t/k, so the first is one equation in T2, increasing from
    -alpha_s q_s at T2 = 0 to a positive value at T2 = (alpha_s q_s/(eps sigma))^(1/4): one physical root
    in between, found by bracketing (no cancellation in dT, which is computed from T2, not as T1 - T2).
    """
    radiating = emissivity * _STEFAN_BOLTZMANN
    absorbed = absorptivity * solar_flux

    def difference(dark):
        return radiating * dark**4 * thickness / conductivity

    def imbalance(dark):
        with np.errstate(over="ignore", invalid="ignore"):
            dark = np.float64(dark)
            return float(radiating * ((dark + difference(dark)) ** 4 + dark**4) - absorbed)

    ceiling = (absorbed / radiating) ** 0.25
    try:
        dark = brentq(imbalance, 0.0, ceiling, xtol=1e-15 * ceiling, rtol=4.0 * np.finfo(float).eps)
    except (ValueError, RuntimeError) as exc:
        raise _InvalidField(field, f"has no physical solution of the plate heat balance (Eq. 2.19): {exc} "
                                   f"(got alpha_s={absorptivity:g}, k={conductivity:g}, eps={emissivity:g}, "
                                   f"t={thickness:g}, q_s={solar_flux:g})") from None
    with np.errstate(over="ignore"):
        temperature_difference = float(difference(np.float64(dark)))
    if not (dark > 0.0 and math.isfinite(temperature_difference) and temperature_difference > 0.0):
        raise _InvalidField(field, f"has no physical solution of the plate heat balance (Eq. 2.19): T2 = {dark:g} K, "
                                   f"T1 - T2 = {temperature_difference:g} K (got alpha_s={absorptivity:g}, "
                                   f"k={conductivity:g}, eps={emissivity:g}, t={thickness:g}, q_s={solar_flux:g})")
    return thickness / (expansion * temperature_difference)


# --------------------------------------------------------------------------
# Slewing (thesis §4.4)


def _normalize_deploy(raw, *, body, field):
    """Deployment (to_length > from_length) or retrieval of a beam or plate appendage (§4.5).

    The body's ``length`` and ``mass`` are its fully deployed values; the part
    not deployed is stowed at its root, so the spacecraft's mass is constant.
    ``rigid_below`` is the length below which the thesis treats the appendage
    as rigid (3 m for the SFU pedals); the deployment must stay at or above it.

    Returns
    -------
    dict or None
        ``{"from_length": m, "to_length": m, "start": s, "duration": s,
        "profile": "constant_rate" | "sine_ramp", "rigid_below": m}``.
    """
    if raw is None:
        return None
    deploy = _check_mapping(raw, field=field, what="a mapping (from_length, to_length, start, duration)")
    _check_keys(deploy, allowed=_DEPLOY_KEYS, field=field)
    if body["slew"] is not None or body["thermal"] is not None:
        raise _InvalidField(field, "cannot be combined with slew or thermal on the same body")
    length = body["length"]
    lengths = {}
    for key in ("from_length", "to_length"):
        value = _check_number(_require(deploy, key, field=field, meaning="m"), field=f"{field}.{key}", **_POSITIVE)
        if value > length:
            raise _InvalidField(f"{field}.{key}", f"must not exceed the body's length {length:g} m: a deployment "
                                                  f"beyond the body's length (got {value:g})")
        lengths[key] = value
    rigid_below = _check_number(deploy.get("rigid_below", 0.0), field=f"{field}.rigid_below", lower=0.0)
    shortest = min(lengths.values())
    if shortest < rigid_below:
        raise _InvalidField(f"{field}.rigid_below", f"is {rigid_below:g} m, but the deployment reaches {shortest:g} m: "
                                                    "below rigid_below the appendage is rigid and is not simulated")
    profile = _check_choice(_check_string(deploy.get("profile", "constant_rate"), field=f"{field}.profile"),
                            field=f"{field}.profile", choices=_DEPLOY_PROFILES)
    return {**lengths,
            "start": _check_number(deploy.get("start", 0.0), field=f"{field}.start", lower=0.0),
            "duration": _check_number(_require(deploy, "duration", field=field, meaning="s"),
                                      field=f"{field}.duration", **_POSITIVE),
            "profile": profile, "rigid_below": rigid_below}


def _normalize_slew(raw, *, field):
    """Prescribed rotation of a body relative to its parent about one of its own axes.

    Parameters
    ----------
    raw : object
        The body's ``slew`` block (angles in degrees), or ``None`` (absent).
    field : str
        Dotted path of the block.

    Returns
    -------
    dict or None
        ``{"axis": 0 | 1 | 2, "profile", "angle": rad, "duration": s, "start": s,
        "table": [[s, rad], ...] or None}``.  For a table, ``start``,
        ``duration`` and ``angle`` are its first time, its time span and its
        last angle.
    """
    if raw is None:
        return None
    slew = _check_mapping(raw, field=field, what="a mapping (axis, profile, ...)")
    _check_keys(slew, allowed=_SLEW_KEYS, field=field)
    axis_given = _require(slew, "axis", field=field, meaning="x | y | z, an axis of the body's own frame")
    axis = _check_choice(_check_string(axis_given, field=f"{field}.axis"), field=f"{field}.axis", choices=_SLEW_AXES)
    profile = _check_slew_profile(_require(slew, "profile", field=field, meaning="sine_ramp | table"),
                                  field=f"{field}.profile")
    for key in slew:
        owners = [other for other, keys in _SLEW_PROFILE_KEYS.items() if key in keys]
        if owners and profile not in owners:
            note = "; a table's rows give absolute times" if key == "start" else ""
            raise _InvalidField(f"{field}.{key}", f"is only for profile {owners[0]!r}, not {profile!r}{note} "
                                                  f"(got {_describe(slew[key])})")
    normalized = {"axis": _SLEW_AXES.index(axis), "profile": profile}
    if profile == "sine_ramp":
        # Eq. (4.4) with time for the true anomaly: mu = A [s - sin(2 pi s)/(2 pi)], s = (t - t0)/T in [0, 1].
        angle = _require(slew, "angle", field=field, meaning="deg, the total slew A")
        duration = _require(slew, "duration", field=field, meaning="s, the slewing period T")
        normalized["angle"] = math.radians(_check_number(angle, field=f"{field}.angle"))
        normalized["duration"] = _check_number(duration, field=f"{field}.duration", **_POSITIVE)
        normalized["start"] = _check_number(slew.get("start", 0.0), field=f"{field}.start", lower=0.0)
        normalized["table"] = None
    else:
        rows = _require(slew, "table", field=field, meaning="rows [t s, angle deg]")
        table = _check_slew_table(rows, field=f"{field}.table")
        normalized["angle"] = table[-1][1]
        normalized["duration"] = table[-1][0] - table[0][0]
        normalized["start"] = table[0][0]
        normalized["table"] = table
    return normalized


def _check_slew_profile(value, *, field):
    """Return the profile name if it is a smooth one (continuous angular acceleration)."""
    profile = _check_string(value, field=field)
    if profile not in _SLEW_PROFILE_KEYS:
        nearest = difflib.get_close_matches(profile, list(_SLEW_PROFILE_KEYS), n=1)
        hint = f" (did you mean {nearest[0]!r}?)" if nearest else ""
        raise _InvalidField(field, f"{profile!r} is not smooth enough: the prescribed angular acceleration must be "
                                   f"continuous; use sine_ramp or table{hint}")
    return profile


def _check_slew_table(value, *, field):
    """Rows [t s, angle deg] -> [[t s, angle rad], ...]: >= 2 rows, t >= 0 strictly increasing, first angle 0."""
    if not isinstance(value, (list, tuple)) or len(value) < 2:
        raise _InvalidField(field, f"must be a list of at least 2 rows [t s, angle deg] (got {_describe(value)})")
    rows = [_check_vector(row, field=f"{field}[{i}]", length=2) for i, row in enumerate(value)]
    _check_number(rows[0][0], field=f"{field}[0][0]", lower=0.0)
    if rows[0][1] != 0.0:
        raise _InvalidField(f"{field}[0][1]", f"must be 0: the body starts at its configured orientation "
                                              f"(got {_describe(value[0][1])})")
    for i in range(1, len(rows)):
        if rows[i][0] <= rows[i - 1][0]:
            raise _InvalidField(f"{field}[{i}][0]", f"must be greater than the previous row's time "
                                                    f"{rows[i - 1][0]:g} s: times must strictly increase "
                                                    f"(got {_describe(value[i][0])})")
    return [[time, math.radians(angle)] for time, angle in rows]


# --------------------------------------------------------------------------
# Inertia


def _check_inertia_form(value, *, field):
    """Read an inertia given as a 3x3 list or as ``{xx, yy, zz, xy, xz, yz}`` (products default 0)."""
    if isinstance(value, dict):
        entries = _check_mapping(value, field=field)
        _check_keys(entries, allowed=_INERTIA_MOMENTS + _INERTIA_PRODUCTS, field=field)
        tensor = [[0.0] * 3 for _ in range(3)]
        for key, (row, column) in _INERTIA_INDEX.items():
            if key in _INERTIA_MOMENTS:
                entry = _require(entries, key, field=field)
            else:
                entry = entries.get(key, 0.0)
            tensor[row][column] = tensor[column][row] = _check_number(entry, field=f"{field}.{key}")
        return tensor
    rows = _check_sequence(value, field=field, length=3,
                           what="rows of 3 numbers (or a mapping xx, yy, zz, xy, xz, yz)")
    return [_check_vector(row, field=f"{field}[{i}]") for i, row in enumerate(rows)]


def _check_inertia_physical(tensor, *, field):
    """Check that an inertia tensor is physical and return it exactly symmetric.

    The tensor must be symmetric (to 1e-9 relative to its largest entry), its
    principal moments non-negative and, for every permutation, satisfy the
    triangle inequality I1 + I2 >= I3 (to 1e-9 of the trace): a real mass
    distribution has I1 + I2 - I3 = 2∫ρ3² dm >= 0.
    """
    matrix = np.array(tensor, dtype=float)
    scale = np.max(np.abs(matrix))
    asymmetry = np.abs(matrix - matrix.T)
    if asymmetry.max() > _INERTIA_RELATIVE_TOLERANCE * scale:
        row, column = np.unravel_index(np.argmax(asymmetry), asymmetry.shape)
        raise _InvalidField(field, f"must be symmetric: [{row}][{column}] = {matrix[row, column]:g} but "
                                   f"[{column}][{row}] = {matrix[column, row]:g} (got {_describe(tensor)})")
    symmetric = 0.5 * (matrix + matrix.T)
    moments = np.linalg.eigvalsh(symmetric)  # ascending: I1 <= I2 <= I3
    tolerance = _INERTIA_RELATIVE_TOLERANCE * abs(np.trace(symmetric))
    moments_text = "[" + ", ".join(f"{moment:.6g}" for moment in moments) + "]"
    if moments[0] < -tolerance:
        raise _InvalidField(field, f"must be positive semi-definite: principal moments {moments_text} "
                                   f"(got {_describe(tensor)})")
    # With I1 <= I2 <= I3 sorted, I1 + I2 >= I3 is the only permutation that can fail.
    if moments[0] + moments[1] < moments[2] - tolerance:
        raise _InvalidField(field, f"is non-physical: principal moments {moments_text} violate the triangle "
                                   f"inequality I1 + I2 >= I3 (got {_describe(tensor)})")
    return symmetric.tolist()


# --------------------------------------------------------------------------
# Tree and attachment points


def _check_tree(bodies):
    """Check names are unique, parents exist and the parent links form a tree rooted at the first body."""
    index_of = {}
    for index, body in enumerate(bodies):
        name = body["name"]
        if name in index_of:
            raise _InvalidField(f"bodies[{index}].name",
                                f"duplicates the name of bodies[{index_of[name]}] (got {name!r})")
        index_of[name] = index
    names = list(index_of)
    for body in bodies[1:]:
        _check_body_name(body["parent"], names=names, field=f"{body['name']}.parent")
    parent_of = {body["name"]: body["parent"] for body in bodies}
    for body in bodies[1:]:
        chain = [body["name"]]
        ancestor = parent_of[body["name"]]
        while ancestor is not None:  # the root (first body) ends every chain of a tree
            if ancestor in chain:
                cycle = chain[chain.index(ancestor):] + [ancestor]
                raise _InvalidField(f"{cycle[0]}.parent",
                                    f"closes a cycle of parent links {' -> '.join(cycle)}; every body must "
                                    f"descend from the central body {bodies[0]['name']!r} "
                                    f"(got {parent_of[cycle[0]]!r})")
            chain.append(ancestor)
            ancestor = parent_of[ancestor]


def _flexible_extent(parent, *, central):
    """Region of a beam or plate where an appendage can attach, in the parent's frame.

    Returns
    -------
    list of (float, float)
        ``(low, high)`` of x, y and z.  x spans [0, l] for a cantilevered
        appendage and [-l/2, l/2] for a free-free central body; a beam is
        its axis (y = z = 0), a plate its mid-plane (|y| <= w/2, z = 0).
    """
    length = parent["length"]
    x_range = (-0.5 * length, 0.5 * length) if central else (0.0, length)
    y_range = (-0.5 * parent["width"], 0.5 * parent["width"]) if parent["kind"] == "plate" else (0.0, 0.0)
    return [x_range, y_range, (0.0, 0.0)]


def _check_attachments(bodies):
    """Check that every appendage of a beam or plate attaches on its parent's axis or surface."""
    by_name = {body["name"]: body for body in bodies}
    central_name = bodies[0]["name"]
    for body in bodies[1:]:
        parent = by_name[body["parent"]]
        if parent["kind"] not in FLEXIBLE_KINDS:
            continue
        extent = _flexible_extent(parent, central=parent["name"] == central_name)
        outside = any(not (low - _GEOMETRY_TOLERANCE <= coordinate <= high + _GEOMETRY_TOLERANCE)
                      for coordinate, (low, high) in zip(body["attach"], extent))
        if outside:
            (x_low, x_high), (y_low, y_high), _ = extent
            where = (f"the axis of beam {parent['name']!r} (x in [{x_low:g}, {x_high:g}], y = z = 0)"
                     if parent["kind"] == "beam" else
                     f"plate {parent['name']!r} (x in [{x_low:g}, {x_high:g}], y in [{y_low:g}, {y_high:g}], z = 0)")
            raise _InvalidField(f"{body['name']}.attach", f"must lie on {where} (got {body['attach']!r})")


# --------------------------------------------------------------------------
# Pointing (thesis §4.4, Eq. 4.5)


def _normalize_pointing(raw, *, bodies):
    """End effector (a beam's tip), reference origin (a body's joint) and target [m, in F_s].

    Parameters
    ----------
    raw : object
        The ``pointing`` block, or ``None`` (absent).
    bodies : list of dict
        The normalized bodies, already checked to form a tree.

    Returns
    -------
    dict or None
        ``{"tip": name, "base": name, "target": [x, y, z], "origin": "base" | "centre_of_mass"}``,
        or ``None``. The origin is the base's joint (default) or the system's
        instantaneous centre of mass, as the thesis measures (§4.4).
    """
    if raw is None:
        return None
    pointing = _check_mapping(raw, field="pointing", what="a mapping (tip, base, target)")
    _check_keys(pointing, allowed=_POINTING_KEYS, field="pointing")
    by_name = {body["name"]: body for body in bodies}
    names = list(by_name)
    tip_given = _require(pointing, "tip", field="pointing", meaning="the beam whose tip is the end effector")
    tip = _check_body_name(tip_given, names=names, field="pointing.tip")
    if by_name[tip]["kind"] != "beam":
        raise _InvalidField("pointing.tip", f"must name a beam, whose tip is the end effector "
                                            f"(got {tip!r}, a {by_name[tip]['kind']} body)")
    base = _check_body_name(_require(pointing, "base", field="pointing",
                                     meaning="the body whose attachment point (joint) is the reference origin"),
                            names=names, field="pointing.base")
    central = bodies[0]["name"]
    if base == central:
        raise _InvalidField("pointing.base", f"must name a non-central body: its attachment point (joint) is the "
                                             f"reference origin, and the central body has none (got {base!r})")
    chain = [tip]
    while by_name[chain[-1]]["parent"] is not None:
        chain.append(by_name[chain[-1]]["parent"])
    if base not in chain:
        raise _InvalidField("pointing.tip", f"must be base {base!r} or one of its descendants, but its chain to the "
                                            f"central body is {' -> '.join(chain)} (got {tip!r})")
    target = _require(pointing, "target", field="pointing",
                      meaning="m, desired tip position relative to the origin, in F_s")
    origin = _check_choice(pointing.get("origin", "base"), field="pointing.origin", choices=_POINTING_ORIGINS)
    return {"tip": tip, "base": base, "target": _check_vector(target, field="pointing.target"), "origin": origin}
