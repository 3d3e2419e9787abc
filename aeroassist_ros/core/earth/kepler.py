# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Closed-form two-body arcs used by the plane-change planner (numeric or symbolic).

The coasts of the aeroassisted plane change above the atmospheric interface are Kepler arcs;
they are evaluated here in closed form, written once against ``xp``
(:mod:`aeroassist_ros.core.numerics.ops`) so the same code runs with numpy (initial guess, reports)
and
with CasADi SX (boundary conditions of the optimal-control problem, exact derivatives):

* :func:`coast_to_radius` -- the state where a conic first reaches a given radius on its
  descending or ascending branch, the angle swept and the time of flight (Kepler's equation
  in closed form from the true anomaly, Vallado, *Fundamentals of Astrodynamics and
  Applications*, 4th ed., Algorithms 5 and 6);
* :func:`apoapsis_state` -- position and velocity at the apoapsis of a conic;
* :func:`relative_state` / :func:`inertial_state` -- the point-mass state (V, gamma, psi_v, N,
  E, R) of :mod:`aeroassist_ros.core.dynamics.point_mass` from an inertial position and velocity
  and
  back, in a frame whose z axis is the Earth's spin axis (ECI or ECEF at the instant: the
  geometry used here is invariant under rotations about z).

Vectors are 3-vectors (numpy 1-D arrays or CasADi columns); angles in radians, SI units.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from .frames import DEFAULT_EARTH, Earth
from ..numerics.ops import ops_for

__all__ = ['CoastArc', 'apoapsis_state', 'coast_to_radius', 'inertial_state', 'local_axes',
           'relative_state', 'state_to_inertial']


class CoastArc(NamedTuple):
    """End of a Kepler coast: position [m], velocity [m/s], angle swept [rad], time [s]."""

    position_m: Any
    velocity_m_s: Any
    swept_angle_rad: Any
    time_of_flight_s: Any


def _unit(xp: Any, v: Any) -> Any:
    return v / xp.norm(v)


def _wrap_positive(xp: Any, sin_value: Any, cos_value: Any) -> Any:
    """Angle in (0, 2 pi] of the given sine and cosine (for arcs that sweep forward)."""
    return xp.pi + xp.arctan2(-sin_value, -cos_value)


def coast_to_radius(position_m: Any, velocity_m_s: Any, radius_m: Any, branch: int,
                    mu_m3_s2: float = DEFAULT_EARTH.mu_m3_s2,
                    minimum_radial_speed_sq: float = 1e-6) -> CoastArc:
    """
    State where the two-body orbit of (r, v) next reaches ``radius_m``.

    Parameters
    ----------
    position_m, velocity_m_s
        Inertial position and velocity at the start of the coast.
    radius_m
        Radius to reach [m].
    branch
        -1: the descending crossing (radial speed < 0), +1: the ascending one.
    mu_m3_s2
        Gravitational parameter.
    minimum_radial_speed_sq
        Floor of the squared radial speed at the crossing [m^2/s^2]: a conic that does not
        reach the radius gets a tangential "crossing" instead of a NaN (an optimiser can then
        move away from it; check reachability where it matters).

    Returns
    -------
    CoastArc
        Position and velocity at the crossing, the true-anomaly change in (0, 2 pi] and the
        time of flight (elliptic orbits) from Kepler's equation.

    Notes
    -----
    With p = h^2 / mu, the true anomaly nu satisfies e cos(nu) = p / r - 1 and
    e sin(nu) = h v_r / mu, so no division by the eccentricity is needed; the eccentric
    anomaly is E = atan2(sqrt(1 - e^2) e sin(nu), e^2 + e cos(nu)) and the mean anomaly
    M = E - e sin(E) with e sin(E) = sqrt(1 - e^2) e sin(nu) / (1 + e cos(nu)).

    """
    xp = ops_for(position_m, velocity_m_s, radius_m)
    r0 = xp.norm(position_m)
    h_vec = xp.cross(position_m, velocity_m_s)
    h = xp.norm(h_vec)
    h_hat = h_vec / h
    radial_speed_0 = xp.dot(position_m, velocity_m_s) / r0
    energy = 0.5 * xp.dot(velocity_m_s, velocity_m_s) - mu_m3_s2 / r0
    speed_sq = 2.0 * (energy + mu_m3_s2 / radius_m)
    horizontal = h / radius_m
    radial_speed = branch * xp.sqrt(xp.fmax(speed_sq - horizontal * horizontal,
                                            minimum_radial_speed_sq))
    p = h * h / mu_m3_s2
    c0, s0 = p / r0 - 1.0, h * radial_speed_0 / mu_m3_s2
    c1, s1 = p / radius_m - 1.0, h * radial_speed / mu_m3_s2
    swept = _wrap_positive(xp, s1 * c0 - c1 * s0, c1 * c0 + s1 * s0)
    r_hat_0 = position_m / r0
    in_plane = xp.cross(h_hat, r_hat_0)
    r_hat = xp.cos(swept) * r_hat_0 + xp.sin(swept) * in_plane
    position = radius_m * r_hat
    velocity = radial_speed * r_hat + horizontal * xp.cross(h_hat, r_hat)
    e_sq = c0 * c0 + s0 * s0
    root = xp.sqrt(xp.fmax(1.0 - e_sq, 1e-12))

    def mean_anomaly(c: Any, s: Any) -> tuple[Any, Any]:
        eccentric = xp.arctan2(root * s, e_sq + c)
        e_sin_e = root * s / (1.0 + c)
        return xp.sin(eccentric - e_sin_e), xp.cos(eccentric - e_sin_e)

    sin_m0, cos_m0 = mean_anomaly(c0, s0)
    sin_m1, cos_m1 = mean_anomaly(c1, s1)
    delta_mean = _wrap_positive(xp, sin_m1 * cos_m0 - cos_m1 * sin_m0,
                                cos_m1 * cos_m0 + sin_m1 * sin_m0)
    semi_major = -mu_m3_s2 / (2.0 * energy)
    mean_motion = xp.sqrt(mu_m3_s2 / xp.fmax(semi_major, 1.0) ** 3)
    return CoastArc(position, velocity, swept, delta_mean / mean_motion)


def apoapsis_state(position_m: Any, velocity_m_s: Any,
                   mu_m3_s2: float = DEFAULT_EARTH.mu_m3_s2) -> tuple[Any, Any, Any]:
    """
    Apoapsis of the elliptic orbit of (r, v): position [m], velocity [m/s], radius [m].

    r_a = p / (1 - e) along minus the eccentricity vector, speed h / r_a perpendicular to it
    in the orbit plane (Vallado, Eq. 2-82). Needs e > 0 (undefined for a circle).
    """
    xp = ops_for(position_m, velocity_m_s)
    r = xp.norm(position_m)
    h_vec = xp.cross(position_m, velocity_m_s)
    h = xp.norm(h_vec)
    e_vec = ((xp.dot(velocity_m_s, velocity_m_s) - mu_m3_s2 / r) * position_m
             - xp.dot(position_m, velocity_m_s) * velocity_m_s) / mu_m3_s2
    e = xp.norm(e_vec)
    radius = h * h / mu_m3_s2 / (1.0 - e)
    r_hat = -e_vec / e
    position = radius * r_hat
    velocity = (h / radius) * xp.cross(h_vec / h, r_hat)
    return position, velocity, radius


def local_axes(position_m: Any) -> tuple[Any, Any, Any]:
    """
    Return unit vectors up, east, north at a position (spin axis z; not at the poles).

    East is horizontal in the equatorial plane, north = up x east; the components are those
    of ``position_m`` (inertial or Earth-fixed), numeric or symbolic.
    """
    xp = ops_for(position_m)
    up = _unit(xp, position_m)
    east = _unit(xp, xp.vec(-xp.component(position_m, 1), xp.component(position_m, 0), 0.0))
    north = xp.cross(up, east)
    return up, east, north


def relative_state(position_m: Any, velocity_m_s: Any, earth: Earth = DEFAULT_EARTH
                   ) -> tuple[Any, Any, Any, Any, Any, Any]:
    """
    Earth-relative (V, gamma, psi_v, N, E, R) of an inertial state (frame with z = spin axis).

    v_rel = v - omega x r; psi_v from East toward North, as in the point-mass equations. The
    longitude E is the one of the frame the vectors are given in.
    """
    xp = ops_for(position_m, velocity_m_s)
    w = earth.rotation_rate_rad_s
    v_rel = velocity_m_s - xp.cross(xp.vec(0.0, 0.0, w), position_m)
    up, east, north = local_axes(position_m)
    v_up, v_east, v_north = xp.dot(v_rel, up), xp.dot(v_rel, east), xp.dot(v_rel, north)
    horizontal = xp.sqrt(v_east * v_east + v_north * v_north)
    x, y, z = (xp.component(position_m, i) for i in range(3))
    radius = xp.norm(position_m)
    return (xp.sqrt(horizontal * horizontal + v_up * v_up), xp.arctan2(v_up, horizontal),
            xp.arctan2(v_north, v_east), xp.arctan2(z, xp.sqrt(x * x + y * y)),
            xp.arctan2(y, x), radius)


def inertial_state(speed_m_s: Any, flight_path_rad: Any, heading_rad: Any, latitude_rad: Any,
                   longitude_rad: Any, radius_m: Any, earth: Earth = DEFAULT_EARTH
                   ) -> tuple[Any, Any]:
    """Inertial position and velocity of an Earth-relative state (inverse of relative_state)."""
    xp = ops_for(speed_m_s, flight_path_rad, heading_rad, latitude_rad, longitude_rad, radius_m)
    cn, sn = xp.cos(latitude_rad), xp.sin(latitude_rad)
    ce, se = xp.cos(longitude_rad), xp.sin(longitude_rad)
    up = xp.vec(cn * ce, cn * se, sn)
    east = xp.vec(-se, ce, 0.0)
    north = xp.vec(-sn * ce, -sn * se, cn)
    horizontal = speed_m_s * xp.cos(flight_path_rad)
    v_rel = (speed_m_s * xp.sin(flight_path_rad) * up + horizontal * xp.cos(heading_rad) * east
             + horizontal * xp.sin(heading_rad) * north)
    position = radius_m * up
    w = earth.rotation_rate_rad_s
    return position, v_rel + xp.cross(xp.vec(0.0, 0.0, w), position)


def state_to_inertial(x: Any, earth: Earth = DEFAULT_EARTH) -> tuple[Any, Any]:
    """:func:`inertial_state` of a point-mass state vector (V, gamma, psi_v, N, E, R, ...)."""
    xp = ops_for(x)
    c = [xp.component(x, i) for i in range(6)]
    return inertial_state(c[0], c[1], c[2], c[3], c[4], c[5], earth)
