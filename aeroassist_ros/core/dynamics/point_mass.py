# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Point-mass (c.g.) equations of motion over the rotating spherical Earth, the paper's Eq. (C8).

State ``x`` (7), control ``u`` (3), SI units and radians::

    x = (V, gamma, psi_v, N, E, R, m)     speed relative to the Earth [m/s], flight-path angle,
                                          heading from East toward North, latitude, longitude
                                          [rad], geocentric radius [m], mass [kg]
    u = (alpha, sigma, T)                 angle of attack, bank angle (positive right wing
                                          down) [rad], thrust along body x [N]

The equations are those of Vinh, Busemann & Culp (Hypersonic and Planetary Entry Flight
Mechanics, 1980, Eqs. 2.98 with the heading measured from East), which the scanned C8 garbles:

.. code-block:: text

    R'       = V sin(gamma)
    E'       = V cos(gamma) cos(psi_v) / (R cos N)
    N'       = V cos(gamma) sin(psi_v) / R
    V'       = F_T/m - g sin(gamma) + w^2 R cos N (sin(gamma) cos N - cos(gamma) sin(psi_v) sin N)
    V gamma' = F_N cos(sigma)/m - g cos(gamma) + V^2/R cos(gamma) + 2 w V cos(psi_v) cos N
               + w^2 R cos N (cos(gamma) cos N + sin(gamma) sin(psi_v) sin N)
    V psi_v' = -F_N sin(sigma)/(m cos(gamma)) - V^2/R cos(gamma) cos(psi_v) tan N
               + 2 w V (tan(gamma) sin(psi_v) cos N - sin N)
               - w^2 R cos(psi_v) sin N cos N / cos(gamma)
    m'       = -T / c

with g = mu / R^2, F_T = T cos(alpha) - D, F_N = T sin(alpha) + L (thrust through the c.g. in
the plane of the lift), c = Isp g0. **Sign of the bank term**: the scan (and Vinh) print
+F_N sin(sigma) / cos(gamma), which is a left-wing-down positive bank; this package uses the
standard aerospace bank (Stevens & Lewis, Zipfel: positive right wing down, so eastbound flight
with sigma > 0 turns toward the South), hence the minus sign. The scan's Coriolis term of the
heading equation is corrected to 2 w V (tan(gamma) sin(psi_v) cos N - sin N) and its
"tan psi_v" to tan N. The tests check every term against a Cartesian integration in the
rotating frame and against the analytic Kepler orbit.

Lift and drag come from the body coefficients of the aerodynamic model at zero sideslip and
zero control deflections (control-surface forces neglected at the c.g. level, as in the paper):
L = q S C_L, D = q S C_D (see :func:`~aeroassist_ros.core.dynamics.common.lift_drag_coefficients`).
Without an atmosphere (``atmosphere=None``) the vehicle flies in vacuum.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .common import aerodynamic_coefficients, EquationSet, flight_condition, lift_drag_coefficients
from ..earth.attitude import velocity_ned
from ..earth.frames import dcm_NE, DEFAULT_EARTH, Earth, earth_rate_E, matmul, spherical_to_ecef
from ..earth.orbits import inclination
from ..models.interfaces import AerodynamicModel, AtmosphereModel
from ..models.vehicle_config import Propulsion
from ..numerics.ops import ops_for

__all__ = ['PointMassModel', 'point_mass_rhs', 'point_mass_state', 'POINT_MASS_STATES',
           'POINT_MASS_CONTROLS']

POINT_MASS_STATES = ('speed', 'flight_path_angle', 'heading', 'latitude', 'longitude',
                     'radius', 'mass')
POINT_MASS_CONTROLS = ('angle_of_attack', 'bank_angle', 'thrust')
_KINEMATIC_OUTPUTS = POINT_MASS_STATES + ('altitude', 'inclination_change',
                                          'inclination_change_relative')
_AERO_OUTPUTS = ('dynamic_pressure', 'mach', 'knudsen')


def point_mass_rhs(x: Any, u: Any, propulsion: Propulsion,
                   aerodynamics: AerodynamicModel | None = None,
                   atmosphere: AtmosphereModel | None = None,
                   earth: Earth = DEFAULT_EARTH) -> Any:
    """
    Right-hand side of the point-mass equations (C8): dx/dt for ``x``, ``u`` (module docstring).

    Parameters
    ----------
    x, u
        State (V, gamma, psi_v, N, E, R, m) and control (alpha, sigma, T), SI and radians;
        numpy arrays or CasADi symbols.
    propulsion
        Engine (its exhaust velocity c gives m' = -T/c).
    aerodynamics, atmosphere
        Models behind :mod:`aeroassist_ros.core.models.interfaces`; ``atmosphere=None`` is vacuum.
    earth
        Radius, gravitational parameter and rotation rate.

    Returns
    -------
    Any
        The time derivative of ``x``, same kind as the input. Numeric or symbolic.

    """
    xp = ops_for(x, u)
    speed, gamma, heading, lat, _, radius, mass = (xp.component(x, i) for i in range(7))
    alpha, bank, thrust = (xp.component(u, i) for i in range(3))
    w = earth.rotation_rate_rad_s
    g = earth.mu_m3_s2 / (radius * radius)

    lift: Any = 0.0
    drag: Any = 0.0
    if atmosphere is not None:
        if aerodynamics is None:
            raise ValueError('point_mass_rhs: an atmosphere needs an aerodynamic model')
        cond = flight_condition(atmosphere, aerodynamics, radius - earth.radius_m, speed)
        c_lift, c_drag = lift_drag_coefficients(
            aerodynamic_coefficients(aerodynamics, cond, alpha, 0.0), alpha)
        qs = cond.dynamic_pressure_Pa * aerodynamics.reference_area_m2
        lift, drag = qs * c_lift, qs * c_drag
    f_t = thrust * xp.cos(alpha) - drag
    f_n = thrust * xp.sin(alpha) + lift

    sg, cg = xp.sin(gamma), xp.cos(gamma)
    sh, ch = xp.sin(heading), xp.cos(heading)
    sn, cn = xp.sin(lat), xp.cos(lat)
    sb, cb = xp.sin(bank), xp.cos(bank)

    radius_dot = speed * sg
    lon_dot = speed * cg * ch / (radius * cn)
    lat_dot = speed * cg * sh / radius
    speed_dot = f_t / mass - g * sg + w * w * radius * cn * (sg * cn - cg * sh * sn)
    gamma_dot = (f_n * cb / mass - g * cg + speed * speed / radius * cg + 2.0 * w * speed * ch * cn
                 + w * w * radius * cn * (cg * cn + sg * sh * sn)) / speed
    heading_dot = (-f_n * sb / (mass * cg) - speed * speed / radius * cg * ch * sn / cn
                   + 2.0 * w * speed * (sg / cg * sh * cn - sn)
                   - w * w * radius * ch * sn * cn / cg) / speed
    mass_dot = -thrust / propulsion.exhaust_velocity_m_s
    return xp.vec(speed_dot, gamma_dot, heading_dot, lat_dot, lon_dot, radius_dot, mass_dot)


def point_mass_state(altitude_m: float, latitude_rad: float, longitude_rad: float,
                     speed_m_s: float, flight_path_rad: float, heading_rad: float,
                     mass_kg: float, earth: Earth = DEFAULT_EARTH) -> np.ndarray:
    """Point-mass state (V, gamma, psi_v, N, E, R, m) from flight variables (altitude in m)."""
    return np.array([speed_m_s, flight_path_rad, heading_rad, latitude_rad, longitude_rad,
                     earth.radius_m + altitude_m, mass_kg], dtype=float)


class PointMassModel(EquationSet):
    """
    The point-mass equations (C8) of one vehicle in one environment.

    Parameters
    ----------
    propulsion
        Engine of the vehicle.
    aerodynamics, atmosphere
        Aerodynamic and atmosphere models; ``atmosphere=None`` (and any ``aerodynamics``) is
        vacuum.
    earth
        Earth model.

    Notes
    -----
    :attr:`output_names`: the states, then ``altitude``, ``inclination_change`` (Delta i, the
    inclination of the inertial orbit plane r x v_I: the initial orbit is equatorial, so
    Delta i = i) and ``inclination_change_relative`` (the same with the Earth-relative velocity,
    acos(cos N cos psi_v)); with an atmosphere also ``dynamic_pressure`` [Pa], ``mach``,
    ``knudsen``.

    """

    state_names = POINT_MASS_STATES
    control_names = POINT_MASS_CONTROLS
    name = 'point_mass'

    def __init__(self, propulsion: Propulsion, aerodynamics: AerodynamicModel | None = None,
                 atmosphere: AtmosphereModel | None = None,
                 earth: Earth = DEFAULT_EARTH) -> None:
        super().__init__()
        if atmosphere is not None and aerodynamics is None:
            raise ValueError('PointMassModel: an atmosphere needs an aerodynamic model')
        self.propulsion = propulsion
        self.aerodynamics = aerodynamics
        self.atmosphere = atmosphere
        self.earth = earth
        self.output_names = _KINEMATIC_OUTPUTS + (_AERO_OUTPUTS if atmosphere else ())

    def rhs(self, x: Any, u: Any) -> Any:
        """Return dx/dt of the C8 equations (numeric or symbolic); see :func:`point_mass_rhs`."""
        return point_mass_rhs(x, u, self.propulsion, self.aerodynamics, self.atmosphere,
                              self.earth)

    def position_velocity_E(self, x: Any) -> tuple[Any, Any]:
        """Return ECEF position r_BE_E [m] and Earth-relative velocity v_BE_E [m/s]."""
        xp = ops_for(x)
        speed, gamma, heading, lat, lon, radius = (xp.component(x, i) for i in range(6))
        r_e = spherical_to_ecef(lat, lon, radius)
        v_e = matmul(xp.transpose(dcm_NE(lat, lon)), velocity_ned(speed, gamma, heading))
        return r_e, v_e

    def output_vector(self, x: Any) -> Any:
        """Return the outputs in :attr:`output_names` order (numeric or symbolic)."""
        xp = ops_for(x)
        r_e, v_e = self.position_velocity_E(x)
        v_inertial = v_e + xp.cross(earth_rate_E(self.earth, xp), r_e)
        values = [xp.component(x, i) for i in range(7)]
        values += [self.altitude(x), inclination(r_e, v_inertial), inclination(r_e, v_e)]
        if self.atmosphere is not None:
            assert self.aerodynamics is not None
            cond = flight_condition(self.atmosphere, self.aerodynamics, self.altitude(x),
                                    xp.component(x, 0))
            values += [cond.dynamic_pressure_Pa, cond.mach, cond.knudsen]
        return xp.vec(*values)

    def altitude(self, x: Any) -> Any:
        """Return the altitude R - R_E [m] (numeric or symbolic)."""
        return ops_for(x).component(x, 5) - self.earth.radius_m

    def radial_speed(self, x: Any) -> Any:
        """Return R' = V sin(gamma) [m/s] (numeric or symbolic)."""
        xp = ops_for(x)
        return xp.component(x, 0) * xp.sin(xp.component(x, 1))
