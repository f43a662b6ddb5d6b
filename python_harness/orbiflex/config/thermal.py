"""Thermal reference length l* of a beam or plate from its material (thesis §2.3.3, Eqs. 2.16 and 2.19)."""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from .fields import invalid

STEFAN_BOLTZMANN = 5.670374419e-8  # W m^-2 K^-4, sigma_t
SOLAR_FLUX = 1353.0                # W m^-2, q_s (the thesis's value)


def beam_reference_length(*, absorptivity, expansion, conductivity, emissivity, a, b, solar_flux):
    """Eq. (2.16): thermal reference length of a thin-walled tubular beam (radius a, wall b).

    l* = 2a/(alpha_s alpha_t q_s) [k b/a^2 + 4 eps sigma (q_s alpha_s/(pi eps sigma))^(3/4) (8 - eps)/(4 - eps)].
    The bracket is the tube's conductive plus linearized radiative conductance; (q_s alpha_s/(pi eps sigma))^(1/4)
    is its mean temperature.
    """
    sigma = STEFAN_BOLTZMANN
    conduction = conductivity * b / a**2
    mean_temperature_cubed = (solar_flux * absorptivity / (math.pi * emissivity * sigma)) ** 0.75
    radiation = 4.0 * emissivity * sigma * mean_temperature_cubed * (8.0 - emissivity) / (4.0 - emissivity)
    return 2.0 * a / (absorptivity * expansion * solar_flux) * (conduction + radiation)


def plate_reference_length(*, absorptivity, expansion, conductivity, emissivity, thickness, solar_flux):
    """Eq. (2.19): l* = t/(alpha_t dT), dT = T1 - T2 from the plate's steady heat balance.

    The sunlit face (T1) and the dark face (T2) radiate what the plate absorbs, and the dark face radiates
    what conducts through the thickness::

        eps sigma (T1^4 + T2^4) = alpha_s q_s,        eps sigma T2^4 = (k/t) (T1 - T2).

    The second gives dT(T2) = eps sigma T2^4 t/k, so the first is one equation in T2, increasing from
    -alpha_s q_s at T2 = 0 to a positive value at T2 = (alpha_s q_s/(eps sigma))^(1/4): one physical root
    in between, found by bracketing (no cancellation in dT, which is computed from T2, not as T1 - T2).
    """
    radiating = emissivity * STEFAN_BOLTZMANN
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
        raise invalid(f"has no physical solution of the plate heat balance (Eq. 2.19): {exc} "
                                   f"(got alpha_s={absorptivity:g}, k={conductivity:g}, eps={emissivity:g}, "
                                   f"t={thickness:g}, q_s={solar_flux:g})") from None
    with np.errstate(over="ignore"):
        temperature_difference = float(difference(np.float64(dark)))
    if not (dark > 0.0 and math.isfinite(temperature_difference) and temperature_difference > 0.0):
        raise invalid(f"has no physical solution of the plate heat balance (Eq. 2.19): T2 = {dark:g} K, "
                                   f"T1 - T2 = {temperature_difference:g} K (got alpha_s={absorptivity:g}, "
                                   f"k={conductivity:g}, eps={emissivity:g}, t={thickness:g}, q_s={solar_flux:g})")
    return thickness / (expansion * temperature_difference)
