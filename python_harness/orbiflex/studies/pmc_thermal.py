"""Study ``pmc-thermal``: the Space Station PMC with thermally deformed PV arrays, and in an eccentric orbit
(thesis §4.3.2, Figs. 4-15, 4-16).
"""

from __future__ import annotations

import math

from ..simulation.plots import ATTITUDE_NAMES
from .common import (_CENTIMETRES_PER_METRE, PMC_CONFIG, PMC_ECCENTRICITY, PMC_ORBITS, PMC_OUTPUT_INTERVAL,
                     PV_ARRAY_THERMAL_RATIO, PV_ARRAYS, Comparison, Curve, Panel, _figure, _flexible_names,
                     _libration_panel, _max_abs, _max_norm, _orbits, _series, _tip_outputs, _value_at_orbit,
                     load_spacecraft, pmc_eccentric_variant, pmc_thermal_variant, thesis_study)

__all__ = ["pmc_thermal"]


# --------------------------------------------------------------------------
# pmc-thermal: thesis §4.3.2, Figs. 4-15, 4-16

#: Where pitch is compared: "At 0.2 orbit, the pitch angle attains a magnitude of -10 deg and is
#: still increasing" (§4.3.2, Fig. 4-15).
THERMAL_PITCH_ORBIT = 0.2
THERMAL_PITCH_DEG = -10.0


@thesis_study("pmc-thermal", "PMC with thermally deformed PV arrays (L* = 0.01) and in an eccentric orbit, "
                       "vs. the reference (thesis §4.3.2, Figs. 4-15, 4-16)")
def pmc_thermal(*, workspace, orbits):
    """Figs. 4-15 and 4-16: the PMC from its design configuration, thermal and eccentric vs. reference."""
    run_orbits = PMC_ORBITS if orbits is None else orbits
    base = load_spacecraft(PMC_CONFIG)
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


