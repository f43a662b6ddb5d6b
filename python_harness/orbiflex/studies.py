"""The thesis's parametric studies, rerun: variant configurations, figures and comparison tables.

A study takes a shipped configuration, makes its variants (the thesis's cases), builds and
simulates each one, draws the thesis's panels and compares orbiflex's numbers with the thesis's.
:func:`run_study` (or ``orbiflex study NAME``) writes, for a study ``NAME``::

    OUT/NAME/configs/<case>.yaml   the variant configurations (validated with load_config)
    OUT/NAME/fmus/<case>.fmu       their FMUs (build_fmu)
    OUT/NAME/runs/<case>.csv       the recorded time histories (result_to_csv)
    OUT/NAME/figures/<case>.png    the thesis's panels
    OUT/NAME/table.csv, table.md   the comparison table (case, quantity, orbiflex value,
                                   thesis value, deviation %, thesis source); the Markdown
                                   table, with its notes, is also printed to stdout

Studies (:data:`STUDIES`):

``mss-slew``
    Mobile Servicing System, 180 deg lower-link slews (thesis §4.4, Table 4-4, Figs. 4-22 to 4-29).
``pmc-thermal``
    Space Station PMC with thermally deformed PV arrays, and in an eccentric orbit (§4.3.2,
    Figs. 4-15, 4-16).
``pmc-microgravity``
    PMC angular velocities, angular accelerations and boom-centre accelerations (§4.3.3,
    Figs. 4-17 to 4-20).

Variants are plain data: a configuration file read with ``read_config_data``, changed by the
``with_*`` functions (each returns a modified deep copy) and written by :func:`write_variant`.
"""

from __future__ import annotations

import copy
import csv
import difflib
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .build import REPO, build_fmu
from .config import load_config, read_config_data
from .errors import OrbiflexError
from .plots import ATTITUDE_NAMES
from .simulate import result_to_csv, simulate

import matplotlib.pyplot as plt  # noqa: E402,I001  (after .plots has chosen the Agg backend)

__all__ = [
    "MICROGRAVITY_CASES",
    "MSS_CONFIG",
    "PMC_CONFIG",
    "SLEW_CASES",
    "STUDIES",
    "TABLE_4_4",
    "Comparison",
    "MicrogravityCase",
    "SlewCase",
    "StudyError",
    "StudyReport",
    "StudyWorkspace",
    "find_body",
    "load_config_dict",
    "microgravity_variant",
    "pmc_eccentric_variant",
    "pmc_thermal_variant",
    "run_study",
    "slew_variant",
    "with_attach",
    "with_initial",
    "with_orbit",
    "with_block",
    "with_slew",
    "with_stiffness_factor",
    "with_thermal",
    "write_variant",
]

MSS_CONFIG = REPO / "configs" / "mss.yaml"
PMC_CONFIG = REPO / "configs" / "pmc.yaml"

#: Columns of every comparison table (CSV header and Markdown header).
TABLE_COLUMNS = ("case", "quantity", "orbiflex value", "thesis value", "deviation %", "thesis source")

_CENTIMETRES_PER_METRE = 100.0
_CASE_NAME = re.compile(r"[A-Za-z0-9_]+\Z")  # appended to the model name, which must stay an identifier
_PANEL_HEIGHT = 2.4  # inch
_PANEL_WIDTH = 8.0  # inch
_DPI = 120


class StudyError(OrbiflexError):
    """A study cannot be run: unknown name, a bad variant, or a quantity outside the simulated time."""


# --------------------------------------------------------------------------
# Comparison tables


@dataclass(frozen=True)
class Comparison:
    """One row of a comparison table.

    Parameters
    ----------
    case : str
        The case, as the thesis names it (``"OP 5 min"``).
    quantity : str
        What is compared, with its unit (``"max |tip deflection|, upper link [cm]"``).
    orbiflex : float
        orbiflex's value.
    thesis : float or None, optional
        The thesis's value; ``None`` where the thesis quotes none.
    source : str, optional
        Where the thesis value comes from, with its qualifier (``"Fig. 4-18a: 'over 1,000'"``).
    """

    case: str
    quantity: str
    orbiflex: float
    thesis: float | None = None
    source: str = ""

    def __post_init__(self):
        if self.thesis == 0:
            raise ValueError(f"{self.case}, {self.quantity}: a relative deviation from a thesis value of 0 "
                             "is undefined; give None instead")

    @property
    def deviation_percent(self):
        """``100 (orbiflex - thesis) / |thesis|``, or ``None`` without a thesis value."""
        if self.thesis is None:
            return None
        return 100.0 * (self.orbiflex - self.thesis) / abs(self.thesis)

    def cells(self):
        """The row as text cells, in :data:`TABLE_COLUMNS` order."""
        deviation = self.deviation_percent
        return (self.case, self.quantity, f"{self.orbiflex:.4g}",
                "" if self.thesis is None else f"{self.thesis:g}",
                "" if deviation is None else f"{deviation:+.1f}", self.source)


@dataclass
class StudyReport:
    """What a study produced: its comparison rows, notes, and the files written.

    Attributes
    ----------
    name : str
        The study.
    directory : pathlib.Path
        ``OUT/<name>``.
    comparisons : list of Comparison
        The table rows.
    notes : list of str
        How the table is to be read (printed under it).
    figures : list of pathlib.Path
        The PNG files written.
    tables : list of pathlib.Path
        ``table.csv`` and ``table.md`` once :meth:`write_tables` ran.
    """

    name: str
    directory: Path
    comparisons: list
    notes: list
    figures: list = field(default_factory=list)
    tables: list = field(default_factory=list)

    def markdown(self):
        """The comparison table and its notes as Markdown."""
        lines = [f"## {self.name}", "", "| " + " | ".join(TABLE_COLUMNS) + " |",
                 "|---|---|---:|---:|---:|---|"]
        lines += ["| " + " | ".join(_markdown_cell(cell) for cell in row.cells()) + " |" for row in self.comparisons]
        if self.notes:
            lines += ["", "Notes:", ""] + [f"- {note}" for note in self.notes]
        return "\n".join(lines) + "\n"

    def write_tables(self):
        """Write ``table.csv`` (the rows) and ``table.md`` (rows and notes); return their paths."""
        self.directory.mkdir(parents=True, exist_ok=True)
        csv_path = self.directory / "table.csv"
        with csv_path.open("w", encoding="utf-8", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(TABLE_COLUMNS)
            for row in self.comparisons:
                writer.writerow((row.case, row.quantity, repr(row.orbiflex),
                                 "" if row.thesis is None else repr(row.thesis),
                                 "" if row.deviation_percent is None else f"{row.deviation_percent:.3f}",
                                 row.source))
        markdown_path = self.directory / "table.md"
        markdown_path.write_text(self.markdown(), encoding="utf-8")
        self.tables = [csv_path, markdown_path]
        return self.tables


def _markdown_cell(text):
    """A table cell with its pipes escaped (``max |tip|`` would otherwise split the cell)."""
    return text.replace("|", "\\|")


# --------------------------------------------------------------------------
# Variant configurations


def load_config_dict(path):
    """A configuration file as plain YAML data, to be changed into variants.

    Parameters
    ----------
    path : str or os.PathLike
        A configuration in the format of DESIGN §3.

    Returns
    -------
    dict
        The file's data as the configuration loader reads it (degrees, as in the file).

    Raises
    ------
    ConfigError
        The file cannot be read or is not YAML.
    StudyError
        The file does not hold a mapping.
    """
    data = read_config_data(path)
    if not isinstance(data, dict) or not isinstance(data.get("bodies"), list):
        raise StudyError(f"{path}: expected a configuration mapping with a list of bodies")
    return data


def find_body(data, name):
    """The body called ``name`` in configuration data (the dict itself, not a copy).

    Raises
    ------
    StudyError
        There is no such body; the message lists the bodies.
    """
    for body in data["bodies"]:
        if body.get("name") == name:
            return body
    names = [body.get("name") for body in data["bodies"]]
    raise StudyError(f"configuration {data.get('name')!r} has no body {name!r} (bodies: {', '.join(map(str, names))})")


def with_block(data, *, body, block, **changes):
    """A copy of ``data`` with keys of ``body``'s existing ``block`` (``slew``, ``deploy`` ...) changed.

    Raises
    ------
    StudyError
        The body has no such block to change.
    """
    variant = copy.deepcopy(data)
    entry = find_body(variant, body)
    if not isinstance(entry.get(block), dict):
        raise StudyError(f"{body} has no {block} block to change (got {entry.get(block)!r})")
    entry[block].update(changes)
    return variant


def with_slew(data, *, body, **changes):
    """A copy of ``data`` with keys of ``body``'s ``slew`` block changed (``axis=``, ``duration=`` ...)."""
    return with_block(data, body=body, block="slew", **changes)


def with_attach(data, *, body, attach):
    """A copy of ``data`` with ``body`` attached at ``attach`` [m] in its parent's frame."""
    variant = copy.deepcopy(data)
    find_body(variant, body)["attach"] = [float(coordinate) for coordinate in attach]
    return variant


def with_stiffness_factor(data, *, bodies, factor):
    """A copy of ``data`` with the bending stiffness of ``bodies`` multiplied by ``factor``.

    A body given by its first frequency gets ``frequency * sqrt(factor)`` (frequency goes with
    the square root of the stiffness); one given by ``EI`` (beam) or ``D`` (plate) gets it times
    ``factor``.
    """
    if not factor > 0:
        raise StudyError(f"stiffness factor must be > 0 (got {factor!r})")
    variant = copy.deepcopy(data)
    for name in bodies:
        entry = find_body(variant, name)
        if "frequency" in entry:
            entry["frequency"] = _number(entry["frequency"], field=f"{name}.frequency") * math.sqrt(factor)
        elif "EI" in entry:
            rigidity = entry["EI"]
            entry["EI"] = ([_number(value, field=f"{name}.EI") * factor for value in rigidity]
                           if isinstance(rigidity, list) else _number(rigidity, field=f"{name}.EI") * factor)
        elif "D" in entry:
            entry["D"] = _number(entry["D"], field=f"{name}.D") * factor
        else:
            raise StudyError(f"{name} has no stiffness (frequency, EI or D) to scale")
    return variant


def with_initial(data, *, body, values):
    """A copy of ``data`` with initial modal coordinates of ``body`` set (``{"P1": 0.01}``, m and m/s)."""
    variant = copy.deepcopy(data)
    entry = find_body(variant, body)
    entry["initial"] = {**(entry.get("initial") or {}), **{key: float(value) for key, value in values.items()}}
    return variant


def with_thermal(data, *, bodies, ratio):
    """A copy of ``data`` with thermal deformation on: the global switch and ``L* = ratio`` on ``bodies``."""
    variant = copy.deepcopy(data)
    variant["thermal"] = True
    for name in bodies:
        find_body(variant, name)["thermal"] = {"ratio": float(ratio)}
    return variant


def with_orbit(data, **changes):
    """A copy of ``data`` with orbit keys changed (``eccentricity=0.02`` ...)."""
    variant = copy.deepcopy(data)
    variant["orbit"] = {**variant["orbit"], **changes}
    return variant


def write_variant(data, *, case, path, comment=""):
    """Write a variant configuration and check that it is valid.

    Parameters
    ----------
    data : dict
        The configuration data (as from :func:`load_config_dict` and the ``with_*`` functions).
    case : str
        The case name (letters, digits, ``_``); the variant's model name is ``<name>_<case>``.
    path : str or os.PathLike
        The YAML file to write; missing parent directories are created.
    comment : str, optional
        A line written as a YAML comment at the top of the file.

    Returns
    -------
    pathlib.Path
        The written file.

    Raises
    ------
    StudyError
        ``case`` is not usable in a model name.
    ConfigError
        The variant is not a valid configuration (the message names the field).
    """
    if not _CASE_NAME.match(case):
        raise StudyError(f"case name must consist of letters, digits and '_' (got {case!r})")
    variant = copy.deepcopy(data)
    variant["name"] = f"{data['name']}_{case}"
    destination = Path(path)
    destination.parent.mkdir(parents=True, exist_ok=True)
    header = f"# {comment}\n" if comment else ""
    destination.write_text(header + yaml.safe_dump(variant, sort_keys=False), encoding="utf-8")
    load_config(destination)
    return destination


def _number(value, *, field):
    """``value`` as a float, refusing what is not a number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise StudyError(f"{field} must be a number to compute with (got {value!r})")
    return float(value)


# --------------------------------------------------------------------------
# Running cases


class StudyWorkspace:
    """The directory of one study: builds, runs and records its cases.

    Parameters
    ----------
    name : str
        The study.
    directory : pathlib.Path
        ``OUT/<name>``.
    """

    def __init__(self, *, name, directory):
        self.name = name
        self.directory = Path(directory)
        self.figures = []

    def build(self, data, *, case, comment=""):
        """Write ``configs/<case>.yaml`` and build ``fmus/<case>.fmu``; return the FMU."""
        config = write_variant(data, case=case, path=self.directory / "configs" / f"{case}.yaml", comment=comment)
        return build_fmu(config, self.directory / "fmus" / f"{case}.fmu")

    def run(self, data, *, case, orbits, outputs, output_interval, comment=""):
        """Build a case, simulate it for ``orbits`` with a progress bar, and write ``runs/<case>.csv``.

        Returns
        -------
        fmpy.simulation.SimulationResult
            The recorded ``outputs`` (an unknown name is a SimulationError naming the closest ones).
        """
        fmu = self.build(data, case=case, comment=comment)
        print(f"{self.name}: {case}: {orbits:g} orbit(s)", file=sys.stderr, flush=True)
        result = simulate(fmu, orbits=orbits, outputs=outputs, output_interval=output_interval, progress=True)
        result_to_csv(result, self.directory / "runs" / f"{case}.csv")
        return result

    def save_figure(self, figure, *, stem):
        """Write ``figures/<stem>.png``, close the figure and remember the path."""
        path = self.directory / "figures" / f"{stem}.png"
        path.parent.mkdir(parents=True, exist_ok=True)
        figure.savefig(path, dpi=_DPI)
        plt.close(figure)
        self.figures.append(path)
        return path


def _series(result, name):
    """A recorded variable as a float array."""
    return np.asarray(result[name], dtype=float)


def _orbits(result):
    """Orbits flown, the thesis's abscissa (true anomaly / 2 pi)."""
    return _series(result, "orbit_count")


def _value_at_orbit(result, name, *, orbit):
    """``name`` interpolated at ``orbit`` orbits flown; refuses an orbit outside the run."""
    orbits = _orbits(result)
    if not orbits[0] <= orbit <= orbits[-1] + 1e-9:
        raise StudyError(f"{name} at {orbit:g} orbit is outside the run ({orbits[0]:g} to {orbits[-1]:.4g} orbit); "
                         "simulate at least that long")
    return float(np.interp(orbit, orbits, _series(result, name)))


def _tail_mean(result, name, *, fraction):
    """Mean of ``name`` over the last ``fraction`` of the run's time."""
    time = _series(result, "time")
    tail = time >= time[-1] - fraction * (time[-1] - time[0])
    return float(np.mean(_series(result, name)[tail]))


def _max_abs(result, name):
    """Largest magnitude of ``name`` over the run."""
    return float(np.max(np.abs(_series(result, name))))


def _max_norm(result, names):
    """Largest Euclidean norm over the run of the vector whose components are ``names``."""
    return float(np.max(np.sqrt(sum(_series(result, name) ** 2 for name in names))))


# --------------------------------------------------------------------------
# Figures


@dataclass(frozen=True)
class Curve:
    """One line of a panel: its label, abscissa (orbits), ordinate and line style."""

    label: str
    orbits: np.ndarray
    values: np.ndarray
    style: str = "-"


@dataclass(frozen=True)
class Panel:
    """One panel of a figure: title, ordinate label and curves (empty: the slot is left blank)."""

    title: str
    ylabel: str
    curves: tuple


def _figure(*, title, panels, columns=1):
    """A figure of ``panels`` in ``columns`` columns, lettered (a), (b) ... against orbits flown."""
    rows = math.ceil(len(panels) / columns)
    figure, axes = plt.subplots(rows, columns, sharex=True, squeeze=False,
                                figsize=(_PANEL_WIDTH * (1 if columns == 1 else 0.6 * columns),
                                         _PANEL_HEIGHT * rows + 0.7))
    flat = axes.ravel()
    for letter, panel, axis in zip("abcdefghijklmnopqrstuvwxyz", panels, flat):
        if not panel.curves:
            axis.set_visible(False)
            continue
        for curve in panel.curves:
            axis.plot(curve.orbits, curve.values, curve.style, label=curve.label, linewidth=1.0)
        axis.set_title(f"({letter}) {panel.title}", loc="left", fontsize="medium")
        axis.set_ylabel(panel.ylabel)
        axis.grid(True, alpha=0.3)
        axis.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useMathText=True)
        if len(panel.curves) > 1:
            axis.legend(loc="best", fontsize="small", ncol=2)
    for axis in flat[len(panels):]:
        axis.set_visible(False)
    for column in range(columns):  # the lowest visible panel of each column carries the abscissa
        visible = [axes[row, column] for row in range(rows) if axes[row, column].get_visible()]
        if visible:
            visible[-1].xaxis.set_tick_params(labelbottom=True)
            visible[-1].set_xlabel("orbits flown")
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def _libration_panel(results, *, styles):
    """Pitch, roll and yaw [deg] of one or more runs (``results``: label -> result)."""
    curves = tuple(Curve(f"{angle}{'' if len(results) == 1 else f' ({label})'}", _orbits(result),
                         np.degrees(_series(result, angle)), style)
                   for (label, result), style in zip(results.items(), styles) for angle in ATTITUDE_NAMES)
    return Panel("libration", "angle [deg]", curves)


# --------------------------------------------------------------------------
# Registry


STUDIES = {}


def _study(name, description):
    """Register a study body under ``name``; the registered function writes into ``OUT/<name>/``.

    The body takes ``workspace`` (a :class:`StudyWorkspace`) and ``orbits`` (``None``: the
    thesis's run lengths) and returns ``(comparisons, notes)``; the registered function, called
    with ``out_root`` and ``orbits``, writes the tables, prints the Markdown and returns the
    :class:`StudyReport`.
    """

    def register(body):
        def study(*, out_root="out", orbits=None):
            if orbits is not None and (isinstance(orbits, bool) or not isinstance(orbits, (int, float))
                                       or not math.isfinite(orbits) or orbits <= 0):
                raise StudyError(f"orbits must be a finite number > 0 (got {orbits!r})")
            directory = Path(out_root) / name
            workspace = StudyWorkspace(name=name, directory=directory)
            comparisons, notes = body(workspace=workspace, orbits=orbits)
            report = StudyReport(name=name, directory=directory, comparisons=comparisons, notes=notes,
                                 figures=workspace.figures)
            report.write_tables()
            print(report.markdown())
            return report

        study.__name__ = body.__name__
        study.__qualname__ = body.__qualname__
        study.__doc__ = body.__doc__
        study.description = description
        STUDIES[name] = study
        return study

    return register


def run_study(name, *, out_root="out", orbits=None):
    """Run a thesis study: variant configurations, FMUs, runs, figures and the comparison table.

    Parameters
    ----------
    name : str
        A key of :data:`STUDIES` (``"mss-slew"``, ``"pmc-thermal"``, ``"pmc-microgravity"``).
    out_root : str or os.PathLike, optional
        The study writes into ``out_root/<name>/``.
    orbits : float, optional
        Run every case for this many orbits instead of the thesis's run lengths (for a quick
        look; the thesis's values then no longer compare like with like).

    Returns
    -------
    StudyReport
        The comparison rows, notes, and the files written.

    Raises
    ------
    StudyError
        Unknown study, or ``orbits`` not > 0.
    ConfigError, BuildError, SimulationError
        A variant is invalid, or cannot be built or simulated.
    """
    if name not in STUDIES:
        nearest = difflib.get_close_matches(name, list(STUDIES), n=1)
        hint = f"did you mean {nearest[0]!r}? " if nearest else ""
        raise StudyError(f"no study {name!r} ({hint}studies: {', '.join(STUDIES)})")
    return STUDIES[name](out_root=out_root, orbits=orbits)


# --------------------------------------------------------------------------
# mss-slew: thesis §4.4, Table 4-4, Figs. 4-22 to 4-29

UPPER_LINK = "upper_link"
LOWER_LINK = "lower_link"
#: Slew axis of the lower link for each maneuver (configs/mss.yaml explains the frame): about its
#: own Y the link sweeps through X_s, out of the orbital plane; about its own Z, in it (§4.4).
MANEUVER_AXES = {"out-of-plane": "y", "in-plane": "z"}
MANEUVER_ABBREVIATIONS = {"out-of-plane": "OP", "in-plane": "IP"}
#: Run length of every case: Table 4-4 gives the pointing error "at 0.25 orbit".
SLEW_ORBITS = 0.25
#: Fraction of the run averaged for the in-plane mean pointing error (Table 4-4, footnote *).
MEAN_POINTING_FRACTION = 0.05
#: Output interval [s]: >= 47 samples per period of the stiffest link (0.03 sqrt(2) Hz).
SLEW_OUTPUT_INTERVAL = 0.5

#: Table 4-4 (thesis §4.4), "System performance vs. type of the maneuver and its period":
#: maximum tip deflections of the upper and lower links [cm] and the pointing error at 0.25 orbit
#: [cm], for the in-plane cases the *mean* pointing error (the table's footnote *).
TABLE_4_4 = {
    "op_5min": (33.3, 9.5, 103.4),
    "ip_5min": (62.4, 17.0, 40.9),
    "op_7_5min": (11.4, 3.4, 94.4),
    "ip_7_5min": (19.2, 4.6, 14.7),
    "op_10min": (6.3, 1.8, 86.0),
    "ip_10min": (7.9, 1.9, 9.5),
    "op_10min_base_50m": (10.4, 3.1, 126.7),   # footnote **: manipulator located at 50 m from O_c
    "ip_10min_base_50m": (11.8, 3.1, 95.9),
    "op_5min_stiffness_x2": (5.9, 1.8, 101.4),  # footnote ***: stiffness of the links doubled
    "ip_5min_stiffness_x2": (8.0, 1.9, 9.5),
}


@dataclass(frozen=True)
class SlewCase:
    """One row of Table 4-4: a 180 deg slew of the lower link.

    Attributes
    ----------
    slug : str
        Case name (files, model name, :data:`TABLE_4_4` key).
    maneuver : str
        ``"out-of-plane"`` or ``"in-plane"``.
    duration_minutes : float
        Slewing period tau_sl of Eq. (4.4).
    figures : str
        The thesis's figures of the case.
    base_offset : float
        Position of the manipulator base along X_c [m] (Figs. 4-26, 4-27: 50 m).
    stiffness_factor : float
        Link bending stiffness relative to Table 4-3 (Figs. 4-28, 4-29: 2).
    """

    slug: str
    maneuver: str
    duration_minutes: float
    figures: str
    base_offset: float = 0.0
    stiffness_factor: float = 1.0

    @property
    def label(self):
        """The case as the table names it: ``"OP 10 min, base 50 m"``."""
        text = f"{MANEUVER_ABBREVIATIONS[self.maneuver]} {self.duration_minutes:g} min"
        if self.base_offset:
            text += f", base {self.base_offset:g} m"
        if self.stiffness_factor != 1:
            text += f", stiffness x{self.stiffness_factor:g}"
        return text


SLEW_CASES = (
    SlewCase("op_5min", "out-of-plane", 5.0, "Figs. 4-22a, 4-25a"),
    SlewCase("ip_5min", "in-plane", 5.0, "Figs. 4-22b, 4-25a"),
    SlewCase("op_7_5min", "out-of-plane", 7.5, "Figs. 4-23a, 4-25b"),
    SlewCase("ip_7_5min", "in-plane", 7.5, "Figs. 4-23b, 4-25b"),
    SlewCase("op_10min", "out-of-plane", 10.0, "Figs. 4-24a, 4-25c"),
    SlewCase("ip_10min", "in-plane", 10.0, "Figs. 4-24b, 4-25c"),
    SlewCase("op_10min_base_50m", "out-of-plane", 10.0, "Figs. 4-26a, 4-27", base_offset=50.0),
    SlewCase("ip_10min_base_50m", "in-plane", 10.0, "Figs. 4-26b, 4-27", base_offset=50.0),
    SlewCase("op_5min_stiffness_x2", "out-of-plane", 5.0, "Figs. 4-28a, 4-29", stiffness_factor=2.0),
    SlewCase("ip_5min_stiffness_x2", "in-plane", 5.0, "Figs. 4-28b, 4-29", stiffness_factor=2.0),
)

_POINTING_NAMES = ("pointing.x", "pointing.y", "pointing.z", "pointing.total")
_LINK_TIPS = {link: (f"{link}.tip_y", f"{link}.tip_z") for link in (UPPER_LINK, LOWER_LINK)}


def slew_variant(base, *, case):
    """The configuration data of a Table 4-4 case, from ``configs/mss.yaml``'s data ``base``.

    Sets the lower link's slew axis (:data:`MANEUVER_AXES`) and period, the base position
    ``[0, base_offset, 0]`` on the station, and the links' stiffness factor. The thesis moves the
    manipulator "50 m in the X_c direction", its station's long axis (the smallest inertia, Table 4-3);
    here that axis is Y_c, the local vertical (configs/mss.yaml puts the station's 8e5 kg m^2 there).
    """
    data = with_slew(base, body=LOWER_LINK, axis=MANEUVER_AXES[case.maneuver],
                     duration=60.0 * case.duration_minutes)
    data = with_attach(data, body=UPPER_LINK, attach=[0.0, case.base_offset, 0.0])
    return with_stiffness_factor(data, bodies=(UPPER_LINK, LOWER_LINK), factor=case.stiffness_factor)


@_study("mss-slew", "MSS 180 deg lower-link slews, out of plane and in plane (thesis §4.4, Table 4-4, "
                    "Figs. 4-22 to 4-29)")
def mss_slew(*, workspace, orbits):
    """Table 4-4: ten slews of the MSS lower link, maximum link deflections and pointing error."""
    run_orbits = SLEW_ORBITS if orbits is None else orbits
    base = load_config_dict(MSS_CONFIG)
    outputs = ["orbit_count", *ATTITUDE_NAMES, *_LINK_TIPS[UPPER_LINK], *_LINK_TIPS[LOWER_LINK], *_POINTING_NAMES]
    comparisons = []
    for case in SLEW_CASES:
        result = workspace.run(slew_variant(base, case=case), case=case.slug, orbits=run_orbits, outputs=outputs,
                               output_interval=SLEW_OUTPUT_INTERVAL,
                               comment=f"mss-slew: {case.label} ({case.figures}), from configs/mss.yaml")
        upper, lower, pointing = TABLE_4_4[case.slug]
        source = f"Table 4-4 ({case.figures})"
        comparisons.append(Comparison(case.label, "max |tip deflection|, upper link [cm]",
                                      _CENTIMETRES_PER_METRE * _max_norm(result, _LINK_TIPS[UPPER_LINK]),
                                      upper, source))
        comparisons.append(Comparison(case.label, "max |tip deflection|, lower link [cm]",
                                      _CENTIMETRES_PER_METRE * _max_norm(result, _LINK_TIPS[LOWER_LINK]),
                                      lower, source))
        if case.maneuver == "in-plane":
            comparisons.append(Comparison(
                case.label, f"mean S_tot, last {100 * MEAN_POINTING_FRACTION:g} % of {run_orbits:g} orbit [cm]",
                _CENTIMETRES_PER_METRE * _tail_mean(result, "pointing.total", fraction=MEAN_POINTING_FRACTION),
                pointing, f"{source}, mean (footnote *)"))
        else:
            comparisons.append(Comparison(
                case.label, f"S_tot at {_orbits(result)[-1]:.4g} orbit [cm]",
                _CENTIMETRES_PER_METRE * _series(result, "pointing.total")[-1], pointing, source))
        _slew_figure(workspace, case=case, result=result, slew_end=60.0 * case.duration_minutes
                     + float(find_body(base, LOWER_LINK)["slew"]["start"]))
    notes = [
        "Max |tip deflection| is max over the run of sqrt(tip_y^2 + tip_z^2) (Eq. 4.1 with unit-tip mode shapes).",
        "S_tot is pointing.total, |target - tip| in F_s relative to the system's centre of mass (Eq. 4.5), "
        "target (0, 7.5, 7.5) m.",
        f"For the in-plane cases Table 4-4 gives the MEAN pointing error (its footnote *): orbiflex's value is the "
        f"mean of pointing.total over the last {100 * MEAN_POINTING_FRACTION:g} % of the run. The out-of-plane value "
        "is pointing.total at the end of the run.",
        "Doubled stiffness: link frequencies x sqrt(2) (0.0424 Hz). Base 50 m: upper link attached at [0, 50, 0] m "
        "on the station, along its long axis (the thesis's X_c; here Y_c, see configs/mss.yaml).",
        "Slew: Eq. 4.4 (sine ramp, 180 deg) in time from t = 0; out of plane about the lower link's own Y, in plane "
        "about its own Z (configs/mss.yaml).",
    ]
    if orbits is not None and orbits != SLEW_ORBITS:
        notes.append(f"Runs shortened/lengthened to {orbits:g} orbit: Table 4-4 is at {SLEW_ORBITS:g} orbit, so the "
                     "deviations do not compare like with like.")
    return comparisons, notes


def _slew_figure(workspace, *, case, result, slew_end):
    """Libration, link tip deflections and pointing errors of one slew case (Figs. 4-22 to 4-29).

    The pointing errors are drawn over the whole run and, on a scale that shows their
    oscillation, from the end of the slew (``slew_end`` [s]) on.
    """
    orbits = _orbits(result)
    after = _series(result, "time") >= slew_end
    tips = tuple(Curve(f"{link}.{component}", orbits, _CENTIMETRES_PER_METRE * _series(result, f"{link}.{component}"))
                 for link in (UPPER_LINK, LOWER_LINK) for component in ("tip_y", "tip_z"))
    pointing = tuple(Curve(label, orbits, _CENTIMETRES_PER_METRE * _series(result, name))
                     for label, name in zip(("S_x", "S_y", "S_z", "S_tot"), _POINTING_NAMES))
    settled = tuple(Curve(curve.label, curve.orbits[after], curve.values[after]) for curve in pointing)
    panels = [_libration_panel({case.label: result}, styles=("-",)),
              Panel("link tip deflections", "deflection [cm]", tips),
              Panel("pointing error (Eq. 4.5)", "error [cm]", pointing),
              Panel(f"pointing error after the slew (t >= {slew_end:g} s)", "error [cm]", settled)]
    title = f"MSS, 180 deg lower-link slew: {case.label} ({case.figures})"
    workspace.save_figure(_figure(title=title, panels=panels), stem=case.slug)


# --------------------------------------------------------------------------
# PMC variants shared by pmc-thermal and pmc-microgravity (thesis §4.3.2, §4.3.3)

#: The four PV arrays B_6 ... B_9, the only thermally deformed members (§4.3.2).
PV_ARRAYS = ("pv_array_starboard_upper", "pv_array_starboard_lower", "pv_array_port_upper", "pv_array_port_lower")
#: L* = l / l* of the PV arrays (§4.3.2: l* = 3,300 m for the 33 m arrays).
PV_ARRAY_THERMAL_RATIO = 0.01
#: "near circular orbit (e = 0.02)" (§4.3.2, Figs. 4-16, 4-20b).
PMC_ECCENTRICITY = 0.02
#: Run length of pmc-thermal's cases (one orbit; the thesis's numbers are at 0.2 orbit).
PMC_ORBITS = 1.0
#: Output interval [s]: 20 samples per period of the stiffest member (stinger, 0.5 Hz).
PMC_OUTPUT_INTERVAL = 0.1


def pmc_thermal_variant(base):
    """PMC with thermally deformed PV arrays, L* = 0.01 (Fig. 4-15)."""
    return with_thermal(base, bodies=PV_ARRAYS, ratio=PV_ARRAY_THERMAL_RATIO)


def pmc_eccentric_variant(base):
    """PMC in an orbit of eccentricity 0.02 (Fig. 4-16)."""
    return with_orbit(base, eccentricity=PMC_ECCENTRICITY)


def _flexible_names(data):
    """Names of the beams and plates of configuration data."""
    return [body["name"] for body in data["bodies"] if body["kind"] in ("beam", "plate")]


def _tip_outputs(data):
    """Tip-deflection outputs of every flexible body (beams: tip_y, tip_z; plates: tip)."""
    names = []
    for body in data["bodies"]:
        if body["kind"] == "beam":
            names += [f"{body['name']}.tip_y", f"{body['name']}.tip_z"]
        elif body["kind"] == "plate":
            names.append(f"{body['name']}.tip")
    return names


# --------------------------------------------------------------------------
# pmc-thermal: thesis §4.3.2, Figs. 4-15, 4-16

#: Where pitch is compared: "At 0.2 orbit, the pitch angle attains a magnitude of -10 deg and is
#: still increasing" (§4.3.2, Fig. 4-15).
THERMAL_PITCH_ORBIT = 0.2
THERMAL_PITCH_DEG = -10.0


@_study("pmc-thermal", "PMC with thermally deformed PV arrays (L* = 0.01) and in an eccentric orbit, "
                       "vs. the reference (thesis §4.3.2, Figs. 4-15, 4-16)")
def pmc_thermal(*, workspace, orbits):
    """Figs. 4-15 and 4-16: the PMC from its design configuration, thermal and eccentric vs. reference."""
    run_orbits = PMC_ORBITS if orbits is None else orbits
    base = load_config_dict(PMC_CONFIG)
    cases = {
        "reference": (base, "design configuration, circular orbit, no thermal deformation (Fig. 4-11)"),
        "thermal": (pmc_thermal_variant(base), f"PV arrays thermally deformed, L* = {PV_ARRAY_THERMAL_RATIO:g} "
                                               "(Fig. 4-15)"),
        "eccentric": (pmc_eccentric_variant(base), f"eccentricity {PMC_ECCENTRICITY:g} (Fig. 4-16)"),
    }
    sun = [f"{PV_ARRAYS[0]}.sun.{axis}" for axis in "xyz"]
    elastic = [f"{array}.tip_elastic" for array in PV_ARRAYS]  # Eq. 4.2a alone: the arrays' tips add the thermal shape
    outputs = ["orbit_count", *ATTITUDE_NAMES, "pitch_rate", *_tip_outputs(base), *elastic, *sun]
    results = {case: workspace.run(data, case=case, orbits=run_orbits, outputs=outputs,
                                   output_interval=PMC_OUTPUT_INTERVAL, comment=f"pmc-thermal: {text}")
               for case, (data, text) in cases.items()}

    comparisons = []
    for case, result in results.items():
        comparisons.append(Comparison(
            case, f"pitch at {THERMAL_PITCH_ORBIT:g} orbit [deg]",
            math.degrees(_value_at_orbit(result, "pitch", orbit=THERMAL_PITCH_ORBIT)),
            THERMAL_PITCH_DEG if case == "thermal" else None,
            "§4.3.2 (Fig. 4-15): 'a magnitude of -10 deg and is still increasing'" if case == "thermal" else ""))
        comparisons.append(Comparison(
            case, f"pitch rate at {THERMAL_PITCH_ORBIT:g} orbit [deg/s]",
            math.degrees(_value_at_orbit(result, "pitch_rate", orbit=THERMAL_PITCH_ORBIT)), None,
            "§4.3.2: pitch 'still increasing' in magnitude (negative rate)" if case == "thermal" else ""))
        for angle in ATTITUDE_NAMES:
            comparisons.append(Comparison(case, f"max |{angle}| [deg]", math.degrees(_max_abs(result, angle))))
    for body in _flexible_names(base):
        names = [name for name in _tip_outputs(base) if name.startswith(f"{body}.")]
        reference = _max_norm(results["reference"], names)
        comparisons.append(Comparison(
            "thermal", f"max |tip| of {body}, thermal / reference [-]",
            _max_norm(results["thermal"], names) / reference, None,
            "§4.3.2: 'the stinger and the PV array radiators experience the highest increase'"
            if body.startswith(("stinger", "pv_radiator")) else ""))
    for name in elastic:
        comparisons.append(Comparison(
            "thermal", f"max |{name}| (elastic part), thermal / reference [-]",
            _max_abs(results["thermal"], name) / _max_abs(results["reference"], name)))

    _thermal_figure(workspace, results=results, compared="thermal", base=base, sun=sun,
                    title="PMC, thermally deformed PV arrays (Fig. 4-15) vs. reference (Fig. 4-11)")
    _thermal_figure(workspace, results=results, compared="eccentric", base=base, sun=(),
                    title=f"PMC, eccentric orbit e = {PMC_ECCENTRICITY:g} (Fig. 4-16) vs. reference (Fig. 4-11)")
    notes = [
        f"All cases start in the design configuration with no initial disturbance; {run_orbits:g} orbit each.",
        f"Thermal: top-level thermal: true, thermal: {{ratio: {PV_ARRAY_THERMAL_RATIO:g}}} on the four PV arrays "
        "(l* = 3,300 m), thermal strain model 'thesis' (Eq. 2.40); sun direction from the orbit elements "
        "(Eqs. 2.3-2.8, all angles 0).",
        "The arrays bow away from the sun, along u_hat (Eq. 2.18; issue 14: they used to bow toward it). That "
        "flips the sign of their thermal shape and of their tips (at 0.2 orbit pv_array_starboard_upper.tip "
        "-0.0159 -> +0.0161 m) and moved the pitch at 0.2 orbit by 5e-5 deg only (-9.88505 -> -9.88501 deg; "
        "rate -0.0237271 -> -0.0237270 deg/s; max |pitch|, |roll|, |yaw| by < 0.01 %); the thermal / reference "
        "tip ratios changed by up to 7 % (power boom 3.26 -> 3.35, station_radiator_starboard 1.42 -> 1.52, "
        "pv_radiator_port 22.1 -> 22.5, the arrays 409-418 -> 405-419).",
        "tip and tip_y/z are the total deflection, elastic plus thermal; tip_elastic is Eq. 4.2a's elastic part "
        "alone. With the thesis's strain model the arrays' elastic coordinates nearly cancel the thermal shape "
        "(at 0.2 orbit: elastic -0.130 m, thermal +0.146 m, total +0.016 m), hence the large elastic ratios.",
        "Pitch 'at 0.2 orbit' is interpolated at 0.2 orbits flown (true anomaly / 2 pi, the thesis's abscissa).",
        "The thesis quotes no numbers for the reference and eccentric runs (Figs. 4-11, 4-16): their rows have no "
        "thesis value.",
    ]
    return comparisons, notes


def _thermal_figure(workspace, *, results, compared, base, sun, title):
    """Libration and every flexible body's tip deflection, ``compared`` case solid, reference dashed."""
    pair = {compared: results[compared], "reference": results["reference"]}
    panels = [_libration_panel(pair, styles=("-", "--"))]
    for body in _flexible_names(base):
        names = [name for name in _tip_outputs(base) if name.startswith(f"{body}.")]
        curves = tuple(Curve(f"{name.split('.')[-1]} ({label})", _orbits(result),
                             _CENTIMETRES_PER_METRE * _series(result, name), style)
                       for label, result, style in ((compared, pair[compared], "-"),
                                                    ("reference", pair["reference"], "--"))
                       for name in names)
        panels.append(Panel(body, "tip [cm]", curves))
    if sun:
        panels.append(Panel(f"solar incidence cosines of {PV_ARRAYS[0]} ({compared})", "cos [-]",
                            tuple(Curve(name.split(".", 1)[1], _orbits(pair[compared]),
                                        _series(pair[compared], name)) for name in sun)))
    workspace.save_figure(_figure(title=title, panels=panels, columns=2), stem=f"{compared}_vs_reference")


# --------------------------------------------------------------------------
# pmc-microgravity: thesis §4.3.3, Figs. 4-17 to 4-20

POWER_BOOM = "power_boom"
STINGER = "stinger"
#: Initial tip deflection of the disturbance cases [m] (Figs. 4-12, 4-13: 1 cm).
DISTURBANCE_TIP = 0.01
#: Run length of the disturbance cases: Fig. 4-12 shows "the system response over 0.02 orbit".
DISTURBANCE_ORBITS = 0.02
#: Run length of the undisturbed, thermal and eccentric cases. The thesis does not state it, but
#: Fig. 4-15's pitch is described "at 0.2 orbit ... still increasing" (the end of its plot), and the
#: omega_x maxima quoted for Figs. 4-17, 4-20a and 4-20b (1e-8, 0.02, 0.002 deg/s) are this model's
#: values over 0.2 orbit (7e-9, 0.024, 0.0021 deg/s), not over one orbit (7e-4, 0.064, 0.053).
LIBRATION_ORBITS = 0.2
_AXES = ("x", "y", "z")
_BOOM_DIRECTIONS = ("y", "z")


@dataclass(frozen=True)
class MicrogravityCase:
    """One case of Figs. 4-17 to 4-20.

    Attributes
    ----------
    slug : str
        Case name.
    label : str
        What the case is.
    figure : str
        The thesis's figure.
    orbits : float
        Run length.
    initial : tuple
        ``(body, coordinate)`` given :data:`DISTURBANCE_TIP` at t = 0, or ``()``.
    thermal, eccentric : bool
        The Fig. 4-15 / 4-16 variants.
    thesis : dict
        Quantity key (``omega_x``, ``alpha_y``, ``boom_z``, ``boom``: the larger of the two boom
        directions) -> ``(value, source)``, as quoted in §4.3.3.
    """

    slug: str
    label: str
    figure: str
    orbits: float
    thesis: dict
    initial: tuple = ()
    thermal: bool = False
    eccentric: bool = False


# Which modal coordinate is which direction (configs/pmc.yaml): the power boom lies along X_c with its own
# axes those of F_c, so P (own Y) is the local vertical and Q (own Z) the local horizontal; the stinger's own
# Y is +Y_c (P: local vertical) and its own Z is +X_c (Q: orbit normal).
MICROGRAVITY_CASES = (
    MicrogravityCase("design", "design configuration", "Fig. 4-17", LIBRATION_ORBITS, thesis={
        "omega_x": (1e-8, "§4.3.3 (on Fig. 4-20a): 'without the thermal deformation ... 1e-8 deg/s'"),
        "alpha_x": (3e-4, "§4.3.3 (on Fig. 4-20a): '... and 3e-4 ug/m'"),
    }),
    MicrogravityCase("boom_lv", "power boom tip 1 cm, local vertical", "Fig. 4-18a", DISTURBANCE_ORBITS,
                     initial=(POWER_BOOM, "P1"), thesis={
                         "omega_x": (0.004, "Fig. 4-18a: 'maximum omega_x ... 0.004 deg/s'"),
                         "alpha_x": (500.0, "Fig. 4-18a: 'alpha_x ... 500 ug/m'"),
                         "boom": (1000.0, "Fig. 4-18a: 'over 1,000 ug' near the boom centre"),
                     }),
    MicrogravityCase("boom_lh", "power boom tip 1 cm, local horizontal", "Fig. 4-18b", DISTURBANCE_ORBITS,
                     initial=(POWER_BOOM, "Q1"), thesis={
                         "omega_x": (2e-4, "Fig. 4-18b: '2e-4 deg/s' about X_c"),
                         "alpha_x": (10.0, "Fig. 4-18b: '10 ug/m' about X_c"),
                         "boom_z": (1000.0, "Fig. 4-18b: 'exceeding 1,000 ug in the local horizontal direction'"),
                     }),
    MicrogravityCase("stinger_lv", "stinger tip 1 cm, local vertical", "Fig. 4-18c", DISTURBANCE_ORBITS,
                     initial=(STINGER, "P1"), thesis={
                         "omega_x": (0.0025, "Fig. 4-18c: 'maximum drift rate is 0.0025 deg/s about X_c'"),
                         "alpha_y": (300.0, "Fig. 4-18c: '300 ug/m about Y_c'"),
                         "boom_y": (6.0, "Fig. 4-18c: '6 ug in the local vertical direction'"),
                     }),
    MicrogravityCase("stinger_on", "stinger tip 1 cm, orbit normal", "Fig. 4-18d", DISTURBANCE_ORBITS,
                     initial=(STINGER, "Q1"), thesis={
                         "omega_z": (0.3e-6, "Fig. 4-18d: '0.3e-6 deg/s' about Z_c"),
                         "alpha_z": (0.01, "Fig. 4-18d: '0.01 ug/m' about Z_c"),
                         "boom": (0.02, "Fig. 4-18d: '0.02 ug'"),
                     }),
    MicrogravityCase("thermal", f"PV arrays thermally deformed, L* = {PV_ARRAY_THERMAL_RATIO:g}", "Fig. 4-20a",
                     LIBRATION_ORBITS, thermal=True, thesis={
                         "omega_x": (0.02, "Fig. 4-20a: '0.02 deg/s'"),
                         "alpha_x": (10.0, "Fig. 4-20a: '10 ug/m'"),
                     }),
    MicrogravityCase("eccentric", f"eccentric orbit, e = {PMC_ECCENTRICITY:g}", "Fig. 4-20b", LIBRATION_ORBITS,
                     eccentric=True, thesis={
                         "omega_x": (0.002, "Fig. 4-20b: '0.002 deg/s'"),
                         "alpha_x": (0.3, "Fig. 4-20b: '0.3 ug/m'"),
                         "boom": (0.03, "Fig. 4-20b: 'a maximum value of 0.03 ug'"),
                     }),
)


def microgravity_variant(base, *, case):
    """The configuration data of a microgravity case, from ``configs/pmc.yaml``'s data ``base``."""
    data = base
    if case.initial:
        body, coordinate = case.initial
        data = with_initial(data, body=body, values={coordinate: DISTURBANCE_TIP})
    if case.thermal:
        data = pmc_thermal_variant(data)
    if case.eccentric:
        data = pmc_eccentric_variant(data)
    return copy.deepcopy(data)


@_study("pmc-microgravity", "PMC angular velocities, angular accelerations and boom-centre accelerations "
                            "(thesis §4.3.3, Figs. 4-17 to 4-20)")
def pmc_microgravity(*, workspace, orbits):
    """Figs. 4-17, 4-18a-d and 4-20a-b: peak angular rates and microgravity levels of the PMC."""
    base = load_config_dict(PMC_CONFIG)
    boom = base["bodies"][0]["name"]
    omega = [f"angular_velocity.{axis}" for axis in _AXES]
    alpha = [f"angular_acceleration_ug.{axis}" for axis in _AXES]
    centre = [f"{boom}.centre_acceleration.{direction}" for direction in _BOOM_DIRECTIONS]
    outputs = ["orbit_count", *omega, *alpha, *centre]
    comparisons = []
    for case in MICROGRAVITY_CASES:
        run_orbits = case.orbits if orbits is None else orbits
        result = workspace.run(microgravity_variant(base, case=case), case=case.slug, orbits=run_orbits,
                               outputs=outputs, output_interval=PMC_OUTPUT_INTERVAL,
                               comment=f"pmc-microgravity: {case.label} ({case.figure}), from configs/pmc.yaml")
        label = f"{case.label} ({case.figure})"
        peaks = {f"omega_{axis}": (f"max |omega_{axis}| [deg/s]", math.degrees(_max_abs(result, name)))
                 for axis, name in zip(_AXES, omega)}
        peaks |= {f"alpha_{axis}": (f"max |alpha_{axis}| [ug/m]", _max_abs(result, name))
                  for axis, name in zip(_AXES, alpha)}
        peaks |= {f"boom_{direction}": (f"max |a_c^{direction}| boom centre [ug]", _max_abs(result, name))
                  for direction, name in zip(_BOOM_DIRECTIONS, centre)}
        peaks["boom"] = ("max |a_c| boom centre, larger of y, z [ug]",
                         max(peaks[f"boom_{direction}"][1] for direction in _BOOM_DIRECTIONS))
        unknown = set(case.thesis) - set(peaks)
        if unknown:
            raise StudyError(f"{case.slug}: thesis data for unknown quantities {sorted(unknown)}")
        for key, (quantity, value) in peaks.items():
            thesis, source = case.thesis.get(key, (None, ""))
            comparisons.append(Comparison(label, quantity, value, thesis, source))
        _microgravity_figure(workspace, case=case, result=result, omega=omega, alpha=alpha, centre=centre)
    notes = [
        "omega: angular_velocity (Eq. 3.11, the librational rate without the orbital rate), in F_c; alpha: "
        "angular_acceleration_ug, its rate in ug per metre from O_c; a_c: boom-centre elastic acceleration "
        "(Eq. 4.3) in ug. Maxima of |.| over the run.",
        "Thesis values are the peaks §4.3.3 quotes in its text, read off its figures to about one digit ('about', "
        "'over'): deviations of tens of percent are within that reading; orders of magnitude are what compares.",
        f"Run lengths: disturbance cases {DISTURBANCE_ORBITS:g} orbit (as Figs. 4-12, 4-13); design, thermal and "
        f"eccentric {LIBRATION_ORBITS:g} orbit. The thesis does not state the latter; Fig. 4-15 is described 'at "
        "0.2 orbit ... still increasing', and the omega_x it quotes for Figs. 4-17, 4-20a, 4-20b are this model's "
        "maxima over 0.2 orbit, not over one (the PMC diverges slowly from its design configuration).",
        "Initial deflections: 1 cm tip (modal coordinate 0.01 m, unit-tip shapes). Power boom P1 = local vertical, "
        "Q1 = local horizontal; stinger P1 = local vertical, Q1 = orbit normal (configs/pmc.yaml).",
        "The design configuration is 0.021 deg from this model's equilibrium (the I_xz of the fitted dyadic, "
        "configs/pmc.yaml) where the thesis has 0.002 deg: the design case's roll and yaw rates scale with that "
        "offset.",
        "Reading the thesis's alpha: its Fig. 4-18a pair (omega_x 0.004 deg/s, alpha_x 500 ug/m) implies an "
        "oscillation at alpha/omega = 70 rad/s (11 Hz), while the motion is the boom's (0.19 Hz, 1.2 rad/s, which "
        "orbiflex's pair shows); the ratio is 180/pi, as if the thesis's alpha were in deg/s^2 per g. orbiflex's "
        "alpha is rad/s^2 per g (1 ug/m = 9.81e-6 rad/s^2).",
    ]
    if orbits is not None:
        notes.append(f"Every case run for {orbits:g} orbit instead of the thesis's lengths: maxima do not compare "
                     "like with like.")
    return comparisons, notes


def _microgravity_figure(workspace, *, case, result, omega, alpha, centre):
    """The thesis's panels: omega_x,y,z [deg/s], alpha_x,y,z [ug/m], a_c^y, a_c^z [ug] against orbits."""
    orbits = _orbits(result)
    panels = [Panel(f"omega_{axis}", "[deg/s]", (Curve(f"omega_{axis}", orbits, np.degrees(_series(result, name))),))
              for axis, name in zip(_AXES, omega)]
    panels += [Panel(f"alpha_{axis}", "[ug/m]", (Curve(f"alpha_{axis}", orbits, _series(result, name)),))
               for axis, name in zip(_AXES, alpha)]
    panels += [Panel(f"a_c^{direction} (boom centre)", "[ug]", (Curve(f"a_c^{direction}", orbits,
                                                                      _series(result, name)),))
               for direction, name in zip(_BOOM_DIRECTIONS, centre)]
    title = f"PMC velocities and accelerations: {case.label} ({case.figure})"
    workspace.save_figure(_figure(title=title, panels=panels, columns=3), stem=case.slug)

from . import study_sfu  # noqa: E402,F401,I001  (registers sfu-deploy in STUDIES; imports this module back)
from . import study_control  # noqa: E402,F401,I001  (registers insat2-flt and mss-control)
