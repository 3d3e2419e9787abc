# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Stagnation-region heat-transfer rate and radiative-equilibrium wall temperature (DESIGN.md 4.8).

``q = C_h rho V^3 / 2`` with the bridged heat-transfer coefficient of the paper
``C_h = C_h,FM + (C_h,c - C_h,FM) exp(-Kn / sqrt(2))``:

- ``C_h,FM``: the free-molecular coefficient of a flat element normal to the stream
  (eta = 90 deg, Appendix A); it tends to alpha_e at large speed ratio;
- ``C_h,c``: the continuum value of the Sutton-Graves correlation
  ``q_c = k sqrt(rho / R_N) V^3`` (K. Sutton and R. A. Graves, NASA TR R-376, 1971; k =
  1.7415e-4 kg^0.5/m for Earth air), i.e. ``C_h,c = 2 k / sqrt(rho R_N)``.

So the rate is the Sutton-Graves value as Kn -> 0 and the free-molecular value
``alpha_e rho V^3 / 2`` as Kn -> infinity. Wall temperature from radiative equilibrium
``q = epsilon sigma T_w^4``. Every function takes floats, arrays or CasADi symbols.
"""

from __future__ import annotations

from typing import Any

from . import rarefied
from ...earth.constants import STEFAN_BOLTZMANN_W_M2_K4
from ...numerics.ops import ops_for

__all__ = ['continuum_heat_transfer_coefficient', 'heat_rate_W_m2', 'radiative_heat_rate_W_m2',
           'sutton_graves_heat_rate_W_m2', 'wall_temperature_K']

#: Smallest heat rate used by :func:`wall_temperature_K` (keeps the 1/4 power differentiable).
_MIN_HEAT_RATE_W_M2 = 1e-12


def sutton_graves_heat_rate_W_m2(density_kg_m3: Any, speed_m_s: Any, nose_radius_m: Any = 1.0,
                                 constant: Any = 1.7415e-4) -> Any:
    """
    Continuum stagnation-point convective heat rate k sqrt(rho / R_N) V^3 [W/m^2].

    Sutton & Graves (1971) for Earth air; ``constant`` in kg^0.5/m, ``nose_radius_m`` in m.
    """
    xp = ops_for(density_kg_m3, speed_m_s, nose_radius_m)
    return constant * xp.sqrt(density_kg_m3 / nose_radius_m) * speed_m_s ** 3


def continuum_heat_transfer_coefficient(density_kg_m3: Any, nose_radius_m: Any = 1.0,
                                        constant: Any = 1.7415e-4) -> Any:
    """Sutton-Graves rate over rho V^3 / 2: C_h,c = 2 k / sqrt(rho R_N) [1]."""
    xp = ops_for(density_kg_m3, nose_radius_m)
    return 2.0 * constant / xp.sqrt(density_kg_m3 * nose_radius_m)


def heat_rate_W_m2(density_kg_m3: Any, speed_m_s: Any, mach: Any, knudsen: Any,
                   freestream_temperature_K: Any, *, wall_temperature_K: Any,
                   nose_radius_m: Any = 1.0, sutton_graves_constant: Any = 1.7415e-4,
                   gamma: Any = 1.4, alpha_e: Any = 1.0,
                   alpha_e_internal: Any = None) -> Any:
    """
    Bridged stagnation-region heat-transfer rate q = C_h rho V^3 / 2 [W/m^2].

    Parameters
    ----------
    density_kg_m3, speed_m_s
        Free-stream density [kg/m^3] and air-relative speed [m/s].
    mach, knudsen
        Free-stream Mach and Knudsen numbers [1].
    freestream_temperature_K
        Free-stream temperature [K] (for T_w / T_inf of the free-molecular term).
    wall_temperature_K
        Wall temperature of the free-molecular term [K].
    nose_radius_m, sutton_graves_constant
        R_N [m] and k [kg^0.5/m] of the continuum term.
    gamma, alpha_e, alpha_e_internal
        Ratio of specific heats and energy accommodation coefficients [1].

    """
    s = rarefied.speed_ratio(mach, gamma)
    ch_fm = rarefied.fm_heat_transfer_from_sin(1.0, s,
                                               wall_temperature_K / freestream_temperature_K,
                                               gamma, alpha_e, alpha_e_internal)
    ch_c = continuum_heat_transfer_coefficient(density_kg_m3, nose_radius_m,
                                               sutton_graves_constant)
    ch = rarefied.bridge(ch_fm, ch_c, knudsen)
    return 0.5 * ch * density_kg_m3 * speed_m_s ** 3


def wall_temperature_K(heat_rate_W_m2: Any, emissivity: Any = 0.85) -> Any:
    """
    Radiative-equilibrium wall temperature (q / (epsilon sigma))^(1/4) [K].

    Heat rates below 1e-12 W/m^2 (including negative ones) are raised to that value, so the
    result and its derivative stay finite.
    """
    xp = ops_for(heat_rate_W_m2, emissivity)
    q = xp.fmax(heat_rate_W_m2, _MIN_HEAT_RATE_W_M2)
    return (q / (emissivity * STEFAN_BOLTZMANN_W_M2_K4)) ** 0.25


def radiative_heat_rate_W_m2(wall_temperature_K: Any, emissivity: Any = 0.85) -> Any:
    """Heat rate epsilon sigma T_w^4 radiated by a wall at temperature T_w [W/m^2]."""
    return emissivity * STEFAN_BOLTZMANN_W_M2_K4 * wall_temperature_K ** 4
