"""What the thesis's studies share: variant configurations, running cases, figures and comparison tables.

A study takes a shipped configuration, makes its variants (the thesis's cases), builds and
simulates each one, draws the thesis's panels and compares orbiflex's numbers with the thesis's.
:func:`orbiflex.studies.run_study` (or ``orbiflex study NAME``) writes, for a study ``NAME``::

    OUT/NAME/configs/<case>.yaml   the variant configurations
    OUT/NAME/fmus/<case>.fmu       their FMUs (build_fmu)
    OUT/NAME/runs/<case>.csv       the recorded time histories (result_to_csv)
    OUT/NAME/figures/<case>.png    the thesis's panels
    OUT/NAME/table.csv, table.md   the comparison table (case, quantity, orbiflex value,
                                   thesis value, deviation %, thesis source); the Markdown
                                   table, with its notes, is also printed to stdout

Variants are :class:`~orbiflex.config.Spacecraft` models: a configuration file read with
:func:`load_spacecraft`, changed by the ``with_*`` functions (each returns a validated copy) and
written by :func:`write_variant`.
"""

from __future__ import annotations

import csv
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from tqdm import tqdm

from ..control.closed_loop import simulate_closed_loop
from ..fmu.build import REPO, build_fmu
from ..config import FLEXIBLE_KINDS, Spacecraft
from ..errors import OrbiflexError
from ..simulation.plots import ATTITUDE_NAMES
from ..simulation.simulate import markdown_cell, result_to_csv, simulate

import matplotlib.pyplot as plt  # noqa: E402,I001  (after .plots has chosen the Agg backend)

__all__ = [
    "MSS_CONFIG",
    "PMC_CONFIG",
    "Comparison",
    "StudyError",
    "StudyReport",
    "StudyWorkspace",
    "load_spacecraft",
    "pmc_eccentric_variant",
    "pmc_thermal_variant",
    "with_attach",
    "with_initial",
    "with_orbit",
    "with_block",
    "with_slew",
    "with_stiffness_factor",
    "with_thermal",
    "thesis_study",
    "write_variant",
    "case_variant",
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
        lines += ["| " + " | ".join(markdown_cell(cell) for cell in row.cells()) + " |" for row in self.comparisons]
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


# --------------------------------------------------------------------------
# Variant configurations


def load_spacecraft(path):
    """A configuration file as a :class:`~orbiflex.config.Spacecraft`, to be changed into variants."""
    return Spacecraft.from_yaml(path)


def with_block(craft, *, body, block, **changes):
    """``craft`` with keys of ``body``'s existing ``block`` (``slew``, ``deploy`` ...) changed.

    Raises
    ------
    StudyError
        The body has no such block to change.
    """
    current = getattr(craft.body(body), block, None)
    if current is None:
        raise StudyError(f"{body} has no {block} block to change")
    return craft.with_body(body, **{block: {**current.model_dump(exclude_unset=True), **changes}})


def with_slew(craft, *, body, **changes):
    """``craft`` with keys of ``body``'s ``slew`` block changed (``axis=``, ``duration=`` ...)."""
    return with_block(craft, body=body, block="slew", **changes)


def with_attach(craft, *, body, attach):
    """``craft`` with ``body`` attached at ``attach`` [m] in its parent's frame."""
    return craft.with_body(body, attach=[float(coordinate) for coordinate in attach])


def with_stiffness_factor(craft, *, bodies, factor):
    """``craft`` with the bending stiffness of ``bodies`` multiplied by ``factor``.

    A body given by its first frequency gets ``frequency * sqrt(factor)`` (frequency goes with
    the square root of the stiffness); one given by ``EI`` (beam) or ``D`` (plate) gets it times
    ``factor``.
    """
    if not factor > 0:
        raise StudyError(f"stiffness factor must be > 0 (got {factor!r})")
    for name in bodies:
        entry = craft.body(name)
        if entry.kind not in FLEXIBLE_KINDS:
            raise StudyError(f"{name} has no stiffness (frequency, EI or D) to scale")
        if entry.frequency is not None:
            craft = craft.with_body(name, frequency=entry.frequency * math.sqrt(factor))
        elif entry.kind == "beam":
            craft = craft.with_body(name, EI=np.multiply(entry.EI, factor).tolist())
        else:
            craft = craft.with_body(name, D=entry.D * factor)
    return craft


def with_initial(craft, *, body, values):
    """``craft`` with initial modal coordinates of ``body`` set (``{"P1": 0.01}``, m and m/s)."""
    return craft.with_body(body, initial={**craft.body(body).initial, **values})


def with_thermal(craft, *, bodies, ratio):
    """``craft`` with thermal deformation on: the global switch and ``L* = ratio`` on ``bodies``."""
    for name in bodies:
        craft = craft.with_body(name, thermal={"ratio": float(ratio)})
    return craft.with_changes(thermal=True)


def with_orbit(craft, **changes):
    """``craft`` with orbit keys changed (``eccentricity=0.02`` ...)."""
    return craft.with_changes(orbit={**craft.orbit.model_dump(exclude_unset=True), **changes})


def write_variant(craft, *, case, path, comment=""):
    """Write a variant configuration as YAML, its model named ``<name>_<case>``.

    Parameters
    ----------
    craft : Spacecraft
        The variant (from :func:`load_spacecraft` and the ``with_*`` functions).
    case : str
        The case name (letters, digits, ``_``).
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
    """
    destination = Path(path)
    destination.parent.mkdir(parents=True, exist_ok=True)
    header = f"# {comment}\n" if comment else ""
    destination.write_text(header + case_variant(craft, case=case).to_yaml(), encoding="utf-8")
    return destination


def case_variant(craft, *, case):
    """``craft`` with its model named ``<name>_<case>``.

    Raises
    ------
    StudyError
        ``case`` is not usable in a model name (letters, digits, ``_``).
    """
    if not _CASE_NAME.match(case):
        raise StudyError(f"case name must consist of letters, digits and '_' (got {case!r})")
    return craft.with_changes(name=f"{craft.name}_{case}")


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

    def build(self, craft, *, case, comment=""):
        """Write ``configs/<case>.yaml`` and build ``fmus/<case>.fmu`` from the spacecraft; return the FMU."""
        write_variant(craft, case=case, path=self.directory / "configs" / f"{case}.yaml", comment=comment)
        return build_fmu(case_variant(craft, case=case), self.directory / "fmus" / f"{case}.fmu")

    def run(self, craft, *, case, orbits, outputs, output_interval, comment=""):
        """Build a case, simulate it for ``orbits`` with a progress bar, and write ``runs/<case>.csv``.

        Returns
        -------
        fmpy.simulation.SimulationResult
            The recorded ``outputs`` (an unknown name is a SimulationError naming the closest ones).
        """
        fmu = self.build(craft, case=case, comment=comment)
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


def _flexible_names(craft):
    """Names of the beams and plates of a spacecraft."""
    return [body.name for body in craft.bodies if body.kind in FLEXIBLE_KINDS]


def _tip_outputs(craft):
    """Tip-deflection outputs of every flexible body (beams: tip_y, tip_z; plates: tip)."""
    names = []
    for body in craft.bodies:
        if body.kind == "beam":
            names += [f"{body.name}.tip_y", f"{body.name}.tip_z"]
        elif body.kind == "plate":
            names.append(f"{body.name}.tip")
    return names


# --------------------------------------------------------------------------
# A study: the body's run, its tables and figures


def thesis_study(name, description):
    """Make a study body into a study ``name`` (:data:`orbiflex.studies.STUDIES` lists it) writing into ``OUT/<name>/``.

    The body takes ``workspace`` (a :class:`StudyWorkspace`) and ``orbits`` (``None``: the
    thesis's run lengths) and returns ``(comparisons, notes)``; the returned function, called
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
        study.name = name
        study.description = description
        return study

    return register


# --------------------------------------------------------------------------
# Closed-loop runs (the chapter-5 studies)


def _orbital_rate(craft):
    """Mean motion n = 2 pi / P [rad/s] of a spacecraft's orbit."""
    return 2.0 * math.pi / craft.orbit.period


def _closed_loop(workspace, fmu, *, case, period, controller, orbits, record, max_step=None):
    """Integrate ``fmu`` under ``controller`` for ``orbits`` (of ``period`` [s]) with a progress bar, and write
    ``runs/<case>.csv``.

    Returns
    -------
    dict
        Name -> array: ``time``, ``orbit_count``, the states, the inputs and the ``record``-ed
        outputs (what the figure and table helpers of :mod:`orbiflex.studies` read).
    """
    t_end = orbits * period
    print(f"{workspace.name}: {case}: {orbits:g} orbit(s), closed loop", file=sys.stderr, flush=True)
    with tqdm(total=t_end, unit="s", file=sys.stderr, desc="simulating", leave=False,
              bar_format="{l_bar}{bar}| {n:.0f}/{total:.0f} s simulated [{elapsed}<{remaining}]") as bar:
        def tracked(t, x, plant):
            bar.update(max(0.0, min(t, t_end) - bar.n))
            return controller(t, x, plant)

        run = simulate_closed_loop(fmu, tracked, t_end=t_end, rtol=1e-9, record=["orbit_count", *record],
                                   max_step=max_step)
    result = {"time": run["time"], **run["states"], **run["inputs"], **run["outputs"]}
    path = workspace.directory / "runs" / f"{case}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", encoding="utf-8", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(result)
        writer.writerows(np.column_stack(list(result.values())).tolist())
    return result


def _signed_peak(result, name):
    """The value of ``name`` of largest magnitude over the run (its sign kept)."""
    values = _series(result, name)
    return float(values[np.argmax(np.abs(values))])
