"""The thesis's parametric studies, rerun: the registry (:data:`STUDIES`) and :func:`run_study`.

Each study is one module; :mod:`orbiflex.studies.common` holds what they share (variant
configurations, comparison tables, figures, the workspace a study writes into).
:func:`run_study` (or ``orbiflex study NAME``) writes, for a study ``NAME``, into ``OUT/NAME/``
(:mod:`orbiflex.studies.common` lists the files).

``mss-slew`` (:mod:`.mss_slew`)
    Mobile Servicing System, 180 deg lower-link slews (thesis §4.4, Table 4-4, Figs. 4-22 to 4-29).
``pmc-thermal`` (:mod:`.pmc_thermal`)
    Space Station PMC with thermally deformed PV arrays, and in an eccentric orbit (§4.3.2, Figs. 4-15, 4-16).
``pmc-microgravity`` (:mod:`.pmc_microgravity`)
    PMC angular velocities, angular accelerations and boom-centre accelerations (§4.3.3, Figs. 4-17 to 4-20).
``sfu-deploy``, ``sfu-deploy-material``, ``sfu-deploy-appendage`` (:mod:`.sfu_deploy`)
    The Space Flyer Unit deploying and retrieving its solar array pedals (§4.5, Table 4-6).
``insat2-flt`` (:mod:`.insat2_flt`)
    INSAT II under feedback linearization (§5.2-5.4, Table 5-2).
``mss-control`` (:mod:`.mss_control`)
    MSS out-of-plane slews under feedback linearization (§5.5, Table 5-3).
"""

from __future__ import annotations

import difflib

from . import insat2_flt, mss_control, mss_slew, pmc_microgravity, pmc_thermal, sfu_deploy
from .common import StudyError

__all__ = ["STUDIES", "StudyError", "run_study"]

#: Study name -> the study (called with ``out_root`` and ``orbits``; ``.description`` says what it reruns).
STUDIES = {study.name: study for study in (
    mss_slew.mss_slew, pmc_thermal.pmc_thermal, pmc_microgravity.pmc_microgravity, sfu_deploy.sfu_deploy,
    sfu_deploy.sfu_deploy_material, sfu_deploy.sfu_deploy_appendage, insat2_flt.insat2_flt, mss_control.mss_control)}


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
