# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Orbits: angular momentum, inclination, energy, circular speed, classical orbital elements.

Vectors in the components of one frame (inertial for the elements); numeric or symbolic where
marked, as in :mod:`.frames`.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from .constants import EARTH_MU_M3_S2
from .frames import DEFAULT_EARTH, Earth, norm3, rot1, rot3
from ..numerics.ops import ops_for

__all__ = [
    'angular_momentum', 'circular_speed', 'earth_relative_circular_speed', 'inclination',
    'orbital_elements', 'orbital_period', 'OrbitalElements', 'plane_angle', 'specific_energy',
    'state_from_orbital_elements',
]


# -- orbits ------------------------------------------------------------------------------------

def angular_momentum(r: Any, v: Any) -> Any:
    """Specific angular momentum r x v [m^2/s] (components of the frame of r, v). Num./symb."""
    return ops_for(r, v).cross(r, v)


def inclination(r: Any, v: Any) -> Any:
    """
    Inclination [rad] of the plane of (r, v) to the equator, in [0, pi].

    With the inertial velocity (ECI or ECEF components: the frames share z) this is the orbit
    inclination; with the Earth-relative velocity it is the "relative" inclination.
    atan2(|h_xy|, h_z) is well conditioned near 0. Numeric or symbolic.
    """
    xp = ops_for(r, v)
    h = xp.cross(r, v)
    hx, hy, hz = (xp.component(h, i) for i in range(3))
    return xp.arctan2(xp.sqrt(hx * hx + hy * hy), hz)


def plane_angle(normal: Any, r: Any, v: Any) -> Any:
    """
    Angle [rad] between the plane of (r, v) and the plane of unit normal ``normal``.

    The angle between r x v and ``normal`` (same frame), in [0, pi]. Numeric or symbolic.
    """
    xp = ops_for(normal, r, v)
    h = xp.cross(r, v)
    c = xp.cross(h, normal)
    return xp.arctan2(norm3(c), xp.dot(h, normal))


def specific_energy(r_BI: Any, v_BI: Any, mu_m3_s2: float = EARTH_MU_M3_S2) -> Any:
    """Two-body specific orbital energy v^2/2 - mu/r [J/kg] of an inertial state. Num./symb."""
    xp = ops_for(r_BI, v_BI)
    return 0.5 * xp.dot(v_BI, v_BI) - mu_m3_s2 / norm3(r_BI)


def circular_speed(radius_m: Any, mu_m3_s2: float = EARTH_MU_M3_S2) -> Any:
    """Inertial speed [m/s] of a circular orbit of radius ``radius_m``: sqrt(mu / r)."""
    return ops_for(radius_m).sqrt(mu_m3_s2 / radius_m)


def earth_relative_circular_speed(altitude_m: Any, earth: Earth = DEFAULT_EARTH) -> Any:
    """
    Earth-relative speed [m/s] of a prograde circular equatorial orbit: sqrt(mu/r) - omega r.

    At 180 km this is the paper's V_i = 7322 m/s (DESIGN.md section 4.1).
    """
    radius = earth.radius_m + altitude_m
    return circular_speed(radius, earth.mu_m3_s2) - earth.rotation_rate_rad_s * radius


def orbital_period(semi_major_axis_m: Any, mu_m3_s2: float = EARTH_MU_M3_S2) -> Any:
    """Kepler period 2 pi sqrt(a^3 / mu) [s]."""
    xp = ops_for(semi_major_axis_m)
    return 2.0 * xp.pi * xp.sqrt(semi_major_axis_m ** 3 / mu_m3_s2)


class OrbitalElements(NamedTuple):
    """
    Classical orbital elements (Vallado, Fundamentals of Astrodynamics, Algorithm 9).

    Special cases follow Vallado: for an equatorial orbit raan = 0 and the argument of periapsis
    is measured from the x axis (true longitude of periapsis); for a circular inclined orbit
    argp = 0 and the true anomaly is the argument of latitude; for a circular equatorial orbit
    raan = argp = 0 and the true anomaly is the true longitude. ``kind`` names the case.
    """

    semi_major_axis_m: float
    eccentricity: float
    inclination_rad: float
    raan_rad: float
    argument_of_periapsis_rad: float
    true_anomaly_rad: float
    semi_latus_rectum_m: float
    kind: str


def orbital_elements(r_BI_I: Any, v_BI_I: Any, mu_m3_s2: float = EARTH_MU_M3_S2,
                     tolerance: float = 1e-11) -> OrbitalElements:
    """
    Classical orbital elements of an inertial state (Vallado's RV2COE, Algorithm 9).

    Parameters
    ----------
    r_BI_I, v_BI_I
        Inertial position [m] and velocity [m/s], ECI components.
    mu_m3_s2
        Gravitational parameter.
    tolerance
        Eccentricity and sin(inclination) below which the orbit counts as circular or
        equatorial.

    Notes
    -----
    Numeric only. The semi-major axis is infinite for a parabola and negative for a hyperbola.

    """
    r = np.asarray(r_BI_I, dtype=float)
    v = np.asarray(v_BI_I, dtype=float)
    r_norm = np.linalg.norm(r)
    h = np.cross(r, v)
    h_norm = np.linalg.norm(h)
    if r_norm == 0.0 or h_norm == 0.0:
        raise ValueError('orbital_elements: r and v must be non-zero and not parallel '
                         f'(|r| = {r_norm}, |r x v| = {h_norm})')
    node = np.array([-h[1], h[0], 0.0])
    node_norm = np.linalg.norm(node)
    e_vec = ((v @ v - mu_m3_s2 / r_norm) * r - (r @ v) * v) / mu_m3_s2
    ecc = float(np.linalg.norm(e_vec))
    energy = 0.5 * (v @ v) - mu_m3_s2 / r_norm
    semi_latus = h_norm ** 2 / mu_m3_s2
    a = -mu_m3_s2 / (2.0 * energy) if abs(1.0 - ecc) > tolerance else math.inf
    incl = math.atan2(math.hypot(h[0], h[1]), h[2])

    def angle(u: np.ndarray, w: np.ndarray) -> float:
        return math.atan2(np.linalg.norm(np.cross(u, w)), u @ w)

    equatorial = node_norm <= tolerance * h_norm
    circular = ecc <= tolerance
    raan = argp = 0.0
    if not equatorial:
        raan = math.atan2(node[1], node[0]) % (2.0 * math.pi)
    if circular and equatorial:
        kind = 'circular equatorial'
        nu = math.atan2(r[1], r[0]) if h[2] >= 0 else math.atan2(-r[1], r[0])
    elif circular:
        kind = 'circular inclined'
        nu = angle(node, r)
        if r[2] < 0.0:
            nu = 2.0 * math.pi - nu
    else:
        nu = angle(e_vec, r)
        if r @ v < 0.0:
            nu = 2.0 * math.pi - nu
        if equatorial:
            kind = 'elliptical equatorial' if ecc < 1.0 else 'hyperbolic equatorial'
            argp = math.atan2(e_vec[1], e_vec[0])
            if h[2] < 0.0:
                argp = 2.0 * math.pi - argp
        else:
            kind = 'elliptical inclined' if ecc < 1.0 else 'hyperbolic inclined'
            argp = angle(node, e_vec)
            if e_vec[2] < 0.0:
                argp = 2.0 * math.pi - argp
    return OrbitalElements(float(a), ecc, incl, raan, argp % (2.0 * math.pi),
                           nu % (2.0 * math.pi), float(semi_latus), kind)


def state_from_orbital_elements(semi_latus_rectum_m: float, eccentricity: float,
                                inclination_rad: float, raan_rad: float,
                                argument_of_periapsis_rad: float, true_anomaly_rad: float,
                                mu_m3_s2: float = EARTH_MU_M3_S2) -> tuple[np.ndarray, np.ndarray]:
    """
    Inertial position [m] and velocity [m/s] from classical elements (Vallado's COE2RV).

    Takes the semi-latus rectum p (finite for every conic) and the same special-case
    conventions as :func:`orbital_elements`. Numeric only.
    """
    nu = true_anomaly_rad
    factor = semi_latus_rectum_m / (1.0 + eccentricity * math.cos(nu))
    r_pqw = np.array([factor * math.cos(nu), factor * math.sin(nu), 0.0])
    speed = math.sqrt(mu_m3_s2 / semi_latus_rectum_m)
    v_pqw = np.array([-speed * math.sin(nu), speed * (eccentricity + math.cos(nu)), 0.0])
    # PQW to IJK: R3(-raan) R1(-i) R3(-argp).
    dcm = (np.asarray(rot3(-raan_rad)) @ np.asarray(rot1(-inclination_rad))
           @ np.asarray(rot3(-argument_of_periapsis_rad)))
    return dcm @ r_pqw, dcm @ v_pqw
