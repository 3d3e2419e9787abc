# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The Earth model and the reference frames: rotations, ECI/ECEF, the sphere, local NED.

Frames (see :mod:`aeroassist_ros.core`): I = ECI, E = ECEF, N = local NED at the vehicle,
B = body FRD, W = wind axes (x along the Earth-relative velocity). ``dcm_XY`` takes Y components
to X components (``v_X = dcm_XY @ v_Y``). I and E share the z axis (spin axis); the angle from
x_I to x_E (Greenwich) is ``greenwich_angle_at_epoch_rad + omega t``. Latitude N, longitude E,
geocentric radius R on the spherical Earth (geocentric and geodetic latitude coincide on a
sphere), all angles in radians. Attitude parametrizations are in :mod:`.attitude`, orbital
elements in :mod:`.orbits`.

Functions marked "numeric or symbolic" are written once against
:mod:`aeroassist_ros.core.numerics.ops` and accept floats, numpy arrays or CasADi symbols; the
others are numeric (numpy) only.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np


from .constants import EARTH_MU_M3_S2, EARTH_RADIUS_M, EARTH_ROTATION_RATE_RAD_S
from ..config.params import Config, param
from ..numerics.ops import ops_for

__all__ = [
    'cross3', 'dcm_EI', 'dcm_IE', 'dcm_NE', 'DEFAULT_EARTH', 'Earth', 'earth_rate_E',
    'ecef_to_geodetic',
    'ecef_to_spherical', 'geodetic_to_ecef', 'matmul', 'norm3', 'omega_NI_N',
    'position_ecef_to_eci', 'position_eci_to_ecef', 'rot1', 'rot2', 'rot3',
    'spherical_to_ecef', 'velocity_ecef_to_eci', 'velocity_eci_to_ecef',
]


@dataclasses.dataclass(frozen=True)
class Earth(Config):
    """
    Spherical, uniformly rotating Earth with inverse-square gravity (DESIGN.md section 4.1).

    The defaults are the project constants of :mod:`aeroassist_ros.core.earth.constants`; other
    values
    serve tests (a non-rotating Earth, no gravity) and other planets.
    """

    KIND = 'earth model'

    radius_m: float = param(EARTH_RADIUS_M, unit='m', minimum=1.0,
                            description='Radius of the spherical Earth (altitude reference)')
    mu_m3_s2: float = param(EARTH_MU_M3_S2, unit='m^3/s^2', minimum=0.0,
                            description='Gravitational parameter GM of inverse-square gravity')
    rotation_rate_rad_s: float = param(EARTH_ROTATION_RATE_RAD_S, unit='rad/s', minimum=-1.0,
                                       maximum=1.0,
                                       description='Rotation rate about the ECI/ECEF z axis')
    greenwich_angle_at_epoch_rad: float = param(
        0.0, unit='rad', minimum=-2.0 * math.pi, maximum=2.0 * math.pi,
        description='Angle from x_ECI to x_ECEF at t = 0')


DEFAULT_EARTH = Earth()


# -- elementary rotations (numeric or symbolic) ------------------------------------------------

def rot1(angle: Any) -> Any:
    """
    Frame rotation by ``angle`` [rad] about axis 1: takes old components to new ones.

    Numeric or symbolic.
    """
    xp = ops_for(angle)
    c, s = xp.cos(angle), xp.sin(angle)
    return xp.matrix([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def rot2(angle: Any) -> Any:
    """Frame rotation by ``angle`` [rad] about axis 2. Numeric or symbolic."""
    xp = ops_for(angle)
    c, s = xp.cos(angle), xp.sin(angle)
    return xp.matrix([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def rot3(angle: Any) -> Any:
    """Frame rotation by ``angle`` [rad] about axis 3. Numeric or symbolic."""
    xp = ops_for(angle)
    c, s = xp.cos(angle), xp.sin(angle)
    return xp.matrix([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def norm3(v: Any) -> Any:
    """Return the Euclidean norm of a 3-vector. Numeric or symbolic."""
    xp = ops_for(v)
    return xp.sqrt(xp.dot(v, v))


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of two numpy 3-vectors (numpy.cross costs ten times more for one pair)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def matmul(a: Any, b: Any) -> Any:
    """Matrix product ``a @ b`` (matrix-matrix or matrix-vector). Numeric or symbolic."""
    return ops_for(a, b).matvec(a, b)


# -- ECI / ECEF --------------------------------------------------------------------------------

def dcm_EI(t_s: Any, earth: Earth = DEFAULT_EARTH) -> Any:
    """
    ECI to ECEF direction-cosine matrix at time ``t_s`` [s]: R3(theta_g0 + omega t).

    Numeric or symbolic.
    """
    return rot3(earth.greenwich_angle_at_epoch_rad + earth.rotation_rate_rad_s * t_s)


def dcm_IE(t_s: Any, earth: Earth = DEFAULT_EARTH) -> Any:
    """ECEF to ECI direction-cosine matrix at time ``t_s`` [s]. Numeric or symbolic."""
    xp = ops_for(t_s)
    return xp.transpose(dcm_EI(t_s, earth))


def earth_rate_E(earth: Earth = DEFAULT_EARTH, xp: Any = None) -> Any:
    """Earth angular velocity omega_EI in ECEF (= ECI) components [rad/s]."""
    xp = ops_for() if xp is None else xp
    return xp.vec(0.0, 0.0, earth.rotation_rate_rad_s)


def position_eci_to_ecef(r_BI_I: Any, t_s: Any, earth: Earth = DEFAULT_EARTH) -> Any:
    """Position r_BE_E [m] from r_BI_I [m] at time ``t_s`` [s]. Numeric or symbolic."""
    return matmul(dcm_EI(t_s, earth), r_BI_I)


def position_ecef_to_eci(r_BE_E: Any, t_s: Any, earth: Earth = DEFAULT_EARTH) -> Any:
    """Position r_BI_I [m] from r_BE_E [m] at time ``t_s`` [s]. Numeric or symbolic."""
    return matmul(dcm_IE(t_s, earth), r_BE_E)


def velocity_eci_to_ecef(r_BI_I: Any, v_BI_I: Any, t_s: Any,
                         earth: Earth = DEFAULT_EARTH) -> Any:
    """
    Earth-relative velocity v_BE_E [m/s] from the inertial state (r_BI_I, v_BI_I).

    v_BE_E = dcm_EI (v_BI_I - omega_EI x r_BI_I) (transport theorem). Numeric or symbolic.
    """
    xp = ops_for(r_BI_I, v_BI_I, t_s)
    w = earth_rate_E(earth, xp)
    return matmul(dcm_EI(t_s, earth), v_BI_I - xp.cross(w, r_BI_I))


def velocity_ecef_to_eci(r_BE_E: Any, v_BE_E: Any, t_s: Any,
                         earth: Earth = DEFAULT_EARTH) -> Any:
    """
    Inertial velocity v_BI_I [m/s] from the Earth-relative state (r_BE_E, v_BE_E).

    v_BI_I = dcm_IE (v_BE_E + omega_EI x r_BE_E). Numeric or symbolic.
    """
    xp = ops_for(r_BE_E, v_BE_E, t_s)
    w = earth_rate_E(earth, xp)
    return matmul(dcm_IE(t_s, earth), v_BE_E + xp.cross(w, r_BE_E))


# -- position on the sphere --------------------------------------------------------------------

def spherical_to_ecef(latitude_rad: Any, longitude_rad: Any, radius_m: Any) -> Any:
    """ECEF position [m] from latitude N, longitude E [rad] and radius R [m]. Numeric/symbolic."""
    xp = ops_for(latitude_rad, longitude_rad, radius_m)
    cn = xp.cos(latitude_rad)
    return xp.vec(radius_m * cn * xp.cos(longitude_rad), radius_m * cn * xp.sin(longitude_rad),
                  radius_m * xp.sin(latitude_rad))


def ecef_to_spherical(r_BE_E: Any) -> tuple[Any, Any, Any]:
    """
    Latitude N [rad], longitude E [rad] in (-pi, pi] and radius R [m] of an ECEF position.

    Numeric or symbolic.
    """
    xp = ops_for(r_BE_E)
    x, y, z = (xp.component(r_BE_E, i) for i in range(3))
    rho = xp.sqrt(x * x + y * y)
    return xp.arctan2(z, rho), xp.arctan2(y, x), xp.sqrt(rho * rho + z * z)


def geodetic_to_ecef(latitude_rad: Any, longitude_rad: Any, altitude_m: Any,
                     earth: Earth = DEFAULT_EARTH) -> Any:
    """ECEF position [m] from latitude, longitude [rad] and altitude [m] over the sphere."""
    return spherical_to_ecef(latitude_rad, longitude_rad, earth.radius_m + altitude_m)


def ecef_to_geodetic(r_BE_E: Any, earth: Earth = DEFAULT_EARTH) -> tuple[Any, Any, Any]:
    """Latitude, longitude [rad] and altitude [m] over the sphere of an ECEF position."""
    lat, lon, radius = ecef_to_spherical(r_BE_E)
    return lat, lon, radius - earth.radius_m


def dcm_NE(latitude_rad: Any, longitude_rad: Any) -> Any:
    """
    ECEF to local NED direction-cosine matrix at latitude N, longitude E [rad].

    Rows are the North, East and Down unit vectors in ECEF components (Stevens & Lewis
    Eq. 1.4-11 with geocentric latitude). Numeric or symbolic.
    """
    xp = ops_for(latitude_rad, longitude_rad)
    sn, cn = xp.sin(latitude_rad), xp.cos(latitude_rad)
    se, ce = xp.sin(longitude_rad), xp.cos(longitude_rad)
    return xp.matrix([[-sn * ce, -sn * se, cn], [-se, ce, 0.0], [-cn * ce, -cn * se, -sn]])


def omega_NI_N(latitude_rad: Any, radius_m: Any, v_BE_N: Any,
               earth: Earth = DEFAULT_EARTH) -> Any:
    """
    Inertial angular velocity of the local NED frame, NED components [rad/s].

    ((omega + E') cos N, -N', -(omega + E') sin N), the vector of the paper's Eq. (C7), with
    E' cos N = v_east / R and N' = v_north / R (Stevens & Lewis Eq. 1.6-13). Numeric or symbolic.
    """
    xp = ops_for(latitude_rad, radius_m, v_BE_N)
    north = xp.component(v_BE_N, 0)
    east = xp.component(v_BE_N, 1)
    w = earth.rotation_rate_rad_s
    return xp.vec(w * xp.cos(latitude_rad) + east / radius_m, -north / radius_m,
                  -w * xp.sin(latitude_rad) - east * xp.tan(latitude_rad) / radius_m)
