# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Local surface coefficients in free-molecular, continuum and transitional flow.

Each function gives a coefficient of one flat surface element as a function of its *local
incidence* ``eta`` [rad]: the angle between the free-stream velocity and the element's plane,
positive when the stream impinges on the element's outer face (``sin(eta) = n . v_hat`` for an
outward unit normal ``n`` and the direction ``v_hat`` of the vehicle's velocity relative to the
air). Coefficients are referred to the free-stream dynamic pressure ``q = rho V^2 / 2`` (pressure
and shear) and to ``rho V^3 / 2`` (heat transfer).

Free-molecular flow (the paper's Appendix A, Eq. A1, in its correct form). With the molecular speed
ratio ``s = M sqrt(gamma / 2)``, ``s_n = s sin(eta)``, wall-to-free-stream temperature ratio
``tau = T_w / T_inf`` and ``chi(x) = exp(-x^2) + sqrt(pi) x (1 + erf x)``:

- pressure, Maxwell specular/diffuse reflection with normal-momentum accommodation sigma_n::

    C_p = { [(2 - sigma_n) s_n / sqrt(pi) + sigma_n/2 sqrt(tau)] exp(-s_n^2)
            + [(2 - sigma_n)(s_n^2 + 1/2) + sigma_n/2 sqrt(pi tau) s_n] (1 + erf s_n) } / s^2

- shear (along the tangential component of the stream), tangential accommodation sigma_t::

    C_t = sigma_t cos(eta) chi(s_n) / (sqrt(pi) s)

- heat transfer, translational and internal energy accommodation alpha_e, alpha_e_int::

    C_h = { [alpha_e (s^2 + 5/2 - 2 tau) + alpha_e_int (5 - 3 gamma)/(2 gamma - 2) (1 - tau)]
            chi(s_n) - alpha_e/2 exp(-s_n^2) } / (2 sqrt(pi) s^3)

  With ``alpha_e_int = alpha_e`` the bracket is the familiar
  ``s^2 + gamma/(gamma-1) - (gamma+1)/(2(gamma-1)) tau``.

References: S. A. Schaaf and P. L. Chambre, *Flow of Rarefied Gases*, Princeton, 1958, Sec. H;
G. A. Bird, *Molecular Gas Dynamics and the Direct Simulation of Gas Flows*, Oxford, 1994, Ch. 7;
F. J. Regan and S. M. Anandakrishnan, *Dynamics of Atmospheric Re-Entry*, AIAA, 1993, Ch. 11.
The scanned Appendix A prints ``(2 - alpha_n)/(sqrt(pi) c_eta)`` for ``(2 - alpha_n) c_eta /
sqrt(pi)`` and a garbled prefactor of C_h; the forms above are the ones of the references (and the
test suite checks them against kinetic-theory flux integrals and the published sphere drag).

Continuum flow: modified Newtonian pressure ``C_p = C_p,max max(sin eta, 0)^2`` with ``C_p,max``
from the normal-shock (Rayleigh pitot) stagnation pressure at the flight Mach number (J. D.
Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed., AIAA, 2006, Sec. 3.2);
continuum shear is a constant skin-friction coefficient times ``cos eta`` (zero by default).

Transitional flow (the paper's bridging formula, DESIGN.md 4.5):
``C_J = C_J,FM + (C_J,c - C_J,FM) exp(-Kn / sqrt(2))``, J = p, t, h.

Every function takes floats, numpy arrays or CasADi symbols (:func:`~..ops.ops_for`).
"""

from __future__ import annotations

import math
from typing import Any

from ...numerics.ops import ops_for

__all__ = ['bridge', 'bridging_weight', 'chi', 'continuum_pressure_coefficient',
           'continuum_pressure_from_sin', 'fm_heat_transfer_coefficient',
           'fm_heat_transfer_from_sin', 'fm_pressure_coefficient', 'fm_pressure_from_sin',
           'fm_shear_coefficient', 'fm_shear_per_cos', 'rayleigh_pitot_pressure_ratio',
           'speed_ratio', 'stagnation_pressure_coefficient']

_SQRT_PI = math.sqrt(math.pi)


def speed_ratio(mach: Any, gamma: Any = 1.4) -> Any:
    """
    Molecular speed ratio s = V / sqrt(2 R T) = M sqrt(gamma / 2) (paper, Appendix A).

    Parameters
    ----------
    mach
        Free-stream Mach number [1].
    gamma
        Ratio of specific heats of the free stream [1].

    """
    xp = ops_for(mach, gamma)
    return mach * xp.sqrt(gamma / 2.0)


def chi(x: Any) -> Any:
    """Return the Schaaf-Chambre flux function exp(-x^2) + sqrt(pi) x (1 + erf x) (Eq. A1)."""
    xp = ops_for(x)
    return xp.exp(-x * x) + _SQRT_PI * x * (1.0 + xp.erf(x))


def fm_pressure_coefficient(eta_rad: Any, s: Any, wall_to_freestream_temperature: Any,
                            sigma_n: Any = 1.0) -> Any:
    """
    Free-molecular pressure coefficient of a flat element (Schaaf & Chambre; paper Eq. A1).

    Parameters
    ----------
    eta_rad
        Local incidence [rad], positive on the windward face.
    s
        Molecular speed ratio (:func:`speed_ratio`) [1].
    wall_to_freestream_temperature
        T_w / T_inf [1].
    sigma_n
        Normal-momentum accommodation coefficient (0 specular, 1 diffuse) [1].

    Returns
    -------
    Any
        Normal pressure p / (rho V^2 / 2), acting along the inward normal.

    """
    xp = ops_for(eta_rad)
    return fm_pressure_from_sin(xp.sin(eta_rad), s, wall_to_freestream_temperature, sigma_n)


def fm_pressure_from_sin(sin_eta: Any, s: Any, wall_to_freestream_temperature: Any,
                         sigma_n: Any = 1.0) -> Any:
    """:func:`fm_pressure_coefficient` as a function of sin(eta) (no arcsin on panels)."""
    xp = ops_for(sin_eta, s, wall_to_freestream_temperature, sigma_n)
    sn = s * sin_eta
    root_tau = xp.sqrt(wall_to_freestream_temperature)
    first = ((2.0 - sigma_n) * sn / _SQRT_PI + 0.5 * sigma_n * root_tau) * xp.exp(-sn * sn)
    second = ((2.0 - sigma_n) * (sn * sn + 0.5) + 0.5 * sigma_n * _SQRT_PI * root_tau * sn) * (
        1.0 + xp.erf(sn))
    return (first + second) / (s * s)


def fm_shear_per_cos(sin_eta: Any, s: Any, sigma_t: Any = 1.0) -> Any:
    """
    Free-molecular shear coefficient over cos(eta), sigma_t chi(s sin eta) / (sqrt(pi) s).

    Takes sin(eta). The shear force of an element is ``q A C_t t_hat``, ``t_hat`` the unit
    tangential component of the stream; ``C_t t_hat = (C_t / cos eta) (sin(eta) n - v_hat)``,
    so this quotient gives the force without dividing by cos(eta) (regular at eta = 90 deg).
    """
    return sigma_t * chi(s * sin_eta) / (_SQRT_PI * s)


def fm_shear_coefficient(eta_rad: Any, s: Any, sigma_t: Any = 1.0) -> Any:
    """
    Free-molecular shear-stress coefficient tau / (rho V^2 / 2) of a flat element (Eq. A1).

    Parameters
    ----------
    eta_rad
        Local incidence [rad].
    s
        Molecular speed ratio [1].
    sigma_t
        Tangential-momentum accommodation coefficient [1].

    """
    xp = ops_for(eta_rad)
    return xp.cos(eta_rad) * fm_shear_per_cos(xp.sin(eta_rad), s, sigma_t)


def fm_heat_transfer_coefficient(eta_rad: Any, s: Any, wall_to_freestream_temperature: Any,
                                 gamma: Any = 1.4, alpha_e: Any = 1.0,
                                 alpha_e_internal: Any = None) -> Any:
    """
    Free-molecular heat-transfer coefficient q_w / (rho V^3 / 2) of a flat element (Eq. A1).

    Parameters
    ----------
    eta_rad
        Local incidence [rad].
    s
        Molecular speed ratio [1].
    wall_to_freestream_temperature
        T_w / T_inf [1].
    gamma
        Ratio of specific heats [1] (its internal degrees of freedom carry (5 - 3 gamma) /
        (2 gamma - 2) kT per molecule).
    alpha_e
        Thermal (translational) energy accommodation coefficient [1].
    alpha_e_internal
        Accommodation of the internal energy [1]; ``None`` takes ``alpha_e``.

    """
    xp = ops_for(eta_rad)
    return fm_heat_transfer_from_sin(xp.sin(eta_rad), s, wall_to_freestream_temperature, gamma,
                                     alpha_e, alpha_e_internal)


def fm_heat_transfer_from_sin(sin_eta: Any, s: Any, wall_to_freestream_temperature: Any,
                              gamma: Any = 1.4, alpha_e: Any = 1.0,
                              alpha_e_internal: Any = None) -> Any:
    """:func:`fm_heat_transfer_coefficient` as a function of sin(eta)."""
    xp = ops_for(sin_eta, s, wall_to_freestream_temperature, gamma, alpha_e)
    if alpha_e_internal is None:
        alpha_e_internal = alpha_e
    tau = wall_to_freestream_temperature
    sn = s * sin_eta
    internal = (5.0 - 3.0 * gamma) / (2.0 * gamma - 2.0)
    bracket = alpha_e * (s * s + 2.5 - 2.0 * tau) + alpha_e_internal * internal * (1.0 - tau)
    return (bracket * chi(sn) - 0.5 * alpha_e * xp.exp(-sn * sn)) / (2.0 * _SQRT_PI * s ** 3)


def rayleigh_pitot_pressure_ratio(mach: Any, gamma: Any = 1.4) -> Any:
    """
    Stagnation pressure behind a normal shock over free-stream static pressure, p_02 / p_1.

    Rayleigh pitot formula (NACA Report 1135, Eq. 100), valid for M >= 1.
    """
    m2 = mach * mach
    g = gamma
    return ((g + 1.0) ** 2 * m2 / (4.0 * g * m2 - 2.0 * (g - 1.0))) ** (g / (g - 1.0)) * (
        (1.0 - g + 2.0 * g * m2) / (g + 1.0))


def stagnation_pressure_coefficient(mach: Any, gamma: Any = 1.4) -> Any:
    """
    C_p,max = (p_02 - p_1) / q_1 of the modified Newtonian theory (Anderson 2006, Eq. 3.15).

    Tends to 1.839 for gamma = 1.4 as M goes to infinity.
    """
    return (rayleigh_pitot_pressure_ratio(mach, gamma) - 1.0) / (0.5 * gamma * mach * mach)


def continuum_pressure_coefficient(eta_rad: Any, cp_max: Any) -> Any:
    """Return the modified Newtonian C_p = C_p,max max(sin eta, 0)^2 (zero in the shadow)."""
    xp = ops_for(eta_rad)
    return continuum_pressure_from_sin(xp.sin(eta_rad), cp_max)


def continuum_pressure_from_sin(sin_eta: Any, cp_max: Any) -> Any:
    """:func:`continuum_pressure_coefficient` as a function of sin(eta)."""
    xp = ops_for(sin_eta, cp_max)
    windward = xp.fmax(sin_eta, 0.0)
    return cp_max * windward * windward


def bridging_weight(knudsen: Any) -> Any:
    """Continuum weight exp(-Kn / sqrt(2)) of the bridging formula (DESIGN.md 4.5)."""
    xp = ops_for(knudsen)
    return xp.exp(-knudsen / math.sqrt(2.0))


def bridge(free_molecular: Any, continuum: Any, knudsen: Any) -> Any:
    """
    Transitional coefficient C_FM + (C_c - C_FM) exp(-Kn / sqrt(2)) (paper's bridging formula).

    Evaluated as ``w C_c + (1 - w) C_FM`` with ``w = exp(-Kn / sqrt(2))``: exactly the continuum
    value at Kn = 0, and the free-molecular value as Kn -> infinity.
    """
    weight = bridging_weight(knudsen)
    return weight * continuum + (1.0 - weight) * free_molecular
