# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Rigid-body 6-DOF equations with variable mass over the rotating spherical Earth (Eqs. C1-C7).

The paper writes the force equations in body axes (C1) and Euler-angle kinematics (C4); C2 and C5
are missing from the scan and C4 carries sign errors (DESIGN.md section 4.10). This module
integrates an equivalent, singularity-free state and gives the paper's variables as outputs.

Internal state ``x`` (14) and control ``u`` (4), SI units and radians::

    x[0:3]   r_BE_E      c.g. position relative to the Earth centre, ECEF components [m]
    x[3:6]   v_BE_E      velocity relative to the Earth, ECEF components [m/s]
    x[6:10]  q_BE        attitude quaternion of body FRD relative to ECEF, scalar first
    x[10:13] omega_BI_B  inertial angular velocity (p, q, r) in body axes [rad/s]
    x[13]    m           mass [kg]
    u = (T, delta_e, delta_a, delta_r)   thrust along body x (or along thrust_direction_B) [N];
                                         elevator, aileron and rudder deflections [rad]
                                         (ControlDeflections)

Equations (Stevens & Lewis, Aircraft Control and Simulation, 3rd ed., Section 1.7, "flat-Earth"
terms replaced by the rotating-Earth ones; Zipfel, Modeling and Simulation of Aerospace Vehicle
Dynamics, Chapter 10)::

    r_BE_E'     = v_BE_E
    v_BE_E'     = dcm_EB (F_aero_B + T d_B) / m - mu r / |r|^3
                  - 2 omega_EI x v_BE_E - omega_EI x (omega_EI x r_BE_E)
    q_BE'       = quaternion kinematics with omega_BE_B = omega_BI_B - dcm_BE omega_EI_E
                  (+ K (1 - |q|^2) q, see RigidBodySettings)
    omega_BI_B' = J^-1 (M_B - omega_BI_B x J omega_BI_B)     Euler's equations, the paper's C4
                  with the sign of the moments corrected: p' = ((I_y - I_z) q r + M_x) / I_x ...
    m'          = -T / c                                    (C6)

F_aero_B = q S (C_X, C_Y, C_Z) and M_B = q S l (C_mx, C_my, C_mz) from the aerodynamic model at
the Earth-relative (air-relative) velocity v_B = dcm_BE v_BE_E: V = |v_B|, alpha = atan2(w, u),
beta = asin(v / V). Thrust acts through the c.g. along the unit vector d_B: body x, (1, 0, 0),
unless the model is given another ``thrust_direction_B`` (a truth model's thrust misalignment,
:class:`~aeroassist_ros.core.mission.truth.ThrustMisalignment`); its line passing through the
c.g., the thrust adds no moment whatever its direction.

Variable mass: the mass decreases at -T/c; the c.g. is fixed in the body, the principal
moments of inertia keep their configured values (as in the paper, Fig. 1), and the jet-damping
and dJ/dt terms of a variable-mass body (Zipfel Section 10.3) are neglected: for the reference
vehicle at full thrust (m' = 22.7 kg/s) jet damping, m' l_e^2 omega with l_e of a few metres,
gives a time constant of minutes against the seconds of the aerodynamic attitude motion.

Outputs (:meth:`RigidBodyModel.output_vector`) are the paper's state x = (V, alpha, beta, chi,
theta, psi, p, q, r, N, E, R, m) -- chi, theta, psi the roll, pitch and yaw 3-2-1 Euler angles
of the body relative to local NED -- then gamma, psi_v (from East toward North), sigma (positive
right wing down), Delta i, altitude and the body rates relative to NED (P, Q, R) of Eq. (C7).
"""

from __future__ import annotations

from collections.abc import Sequence
import dataclasses
import math
from typing import Any

import numpy as np

from .common import aerodynamic_coefficients, EquationSet, flight_condition
from ..config.params import Config, param
from ..earth.attitude import (aerodynamic_angles, dcm_BN_from_euler, dcm_BN_from_flight_angles,
                              dcm_from_quaternion, euler_from_dcm_BN, flight_angles,
                              quaternion_from_dcm, quaternion_rates, velocity_body, velocity_ned)
from ..earth.frames import (dcm_NE, DEFAULT_EARTH, Earth, earth_rate_E, ecef_to_spherical,
                            geodetic_to_ecef, matmul, norm3, omega_NI_N, spherical_to_ecef)
from ..earth.orbits import inclination
from ..models.interfaces import AerodynamicModel, AtmosphereModel, ControlDeflections
from ..models.vehicle_config import MassProperties, Propulsion
from ..numerics.ops import ops_for

__all__ = ['RigidBodyModel', 'RigidBodySettings', 'rigid_body_loads', 'rigid_body_rhs',
           'RIGID_BODY_STATES',
           'RIGID_BODY_CONTROLS', 'PAPER_STATE_NAMES', 'rigid_body_state_from_flight',
           'rigid_body_state_from_paper', 'paper_state_from_rigid_body',
           'point_mass_state_from_rigid_body']

RIGID_BODY_STATES = ('r_x_E', 'r_y_E', 'r_z_E', 'v_x_E', 'v_y_E', 'v_z_E', 'q0_BE', 'q1_BE',
                     'q2_BE', 'q3_BE', 'roll_rate', 'pitch_rate', 'yaw_rate', 'mass')
RIGID_BODY_CONTROLS = ('thrust', 'elevator', 'aileron', 'rudder')
#: Names of the paper's state x = (V, alpha, beta, chi, theta, psi, p, q, r, N, E, R, m).
PAPER_STATE_NAMES = ('speed', 'angle_of_attack', 'sideslip', 'roll', 'pitch', 'yaw',
                     'roll_rate', 'pitch_rate', 'yaw_rate', 'latitude', 'longitude', 'radius',
                     'mass')
_EXTRA_OUTPUTS = ('flight_path_angle', 'heading', 'bank_angle', 'inclination_change',
                  'altitude', 'relative_roll_rate', 'relative_pitch_rate', 'relative_yaw_rate',
                  'inclination_change_relative')
_AERO_OUTPUTS = ('dynamic_pressure', 'mach', 'knudsen')


@dataclasses.dataclass(frozen=True)
class RigidBodySettings(Config):
    """Numerical settings of the rigid-body equations."""

    quaternion_normalization_gain_1_s: float = param(
        0.01, unit='1/s', minimum=0.0, maximum=1.0e3,
        description='Gain K of the term K (1 - |q|^2) q that keeps the attitude quaternion '
                    'normalized (0: none)')


def _split(x: Any, xp: Any) -> tuple[Any, Any, Any, Any, Any]:
    return x[0:3], x[3:6], x[6:10], x[10:13], xp.component(x, 13)


def rigid_body_loads(r_BE_E: Any, v_BE_E: Any, dcm_BE: Any, mass_kg: Any, u: Any,
                     aerodynamics: AerodynamicModel | None = None,
                     atmosphere: AtmosphereModel | None = None,
                     earth: Earth = DEFAULT_EARTH,
                     thrust_direction_B: Sequence[float] | None = None) -> tuple[Any, Any]:
    """
    Return the translational acceleration and external moment at a given attitude.

    The force side of the rigid-body equations, shared by :func:`rigid_body_rhs` and by the
    c.g. level of the inverse simulation (which prescribes the attitude ``dcm_BE`` instead of
    integrating it).

    Parameters
    ----------
    r_BE_E, v_BE_E
        Position [m] and Earth-relative velocity [m/s], ECEF components.
    dcm_BE
        Attitude: ECEF to body FRD direction-cosine matrix.
    mass_kg
        Mass [kg].
    u
        Control (T [N], delta_e, delta_a, delta_r [rad]).
    aerodynamics, atmosphere, earth
        Models; ``atmosphere=None`` is vacuum.
    thrust_direction_B
        Unit vector of the thrust in body FRD axes [1]; None: body x, (1, 0, 0) (the thrust
        is then ``(T, 0, 0)`` exactly). The line of thrust passes through the c.g. either way.

    Returns
    -------
    tuple
        (dv_BE_E/dt [m/s^2] in ECEF components, including gravity, Coriolis and centrifugal
        terms; moment about the c.g. M_B [N m] in body axes: the aerodynamic moment, the
        thrust adding none). Numeric or symbolic.

    """
    xp = ops_for(r_BE_E, v_BE_E, dcm_BE, mass_kg, u)
    thrust = xp.component(u, 0)
    w_e = earth_rate_E(earth, xp)
    if thrust_direction_B is None:
        force_b = xp.vec(thrust, 0.0, 0.0)
    else:
        d_x, d_y, d_z = (float(c) for c in thrust_direction_B)
        force_b = xp.vec(thrust * d_x, thrust * d_y, thrust * d_z)
    moment_b: Any = xp.vec(0.0, 0.0, 0.0)
    if atmosphere is not None:
        if aerodynamics is None:
            raise ValueError('rigid_body_loads: an atmosphere needs an aerodynamic model')
        speed, alpha, beta = aerodynamic_angles(matmul(dcm_BE, v_BE_E))
        cond = flight_condition(atmosphere, aerodynamics, norm3(r_BE_E) - earth.radius_m, speed)
        deflections = ControlDeflections(xp.component(u, 1), xp.component(u, 2),
                                         xp.component(u, 3))
        coef = aerodynamic_coefficients(aerodynamics, cond, alpha, beta, deflections)
        qs = cond.dynamic_pressure_Pa * aerodynamics.reference_area_m2
        qsl = qs * aerodynamics.moment_reference_length_m
        force_b = force_b + qs * xp.vec(coef.C_X, coef.C_Y, coef.C_Z)
        moment_b = qsl * xp.vec(coef.C_mx, coef.C_my, coef.C_mz)
    radius = norm3(r_BE_E)
    accel = (matmul(xp.transpose(dcm_BE), force_b) / mass_kg
             - earth.mu_m3_s2 / radius ** 3 * r_BE_E
             - 2.0 * xp.cross(w_e, v_BE_E) - xp.cross(w_e, xp.cross(w_e, r_BE_E)))
    return accel, moment_b


def rigid_body_rhs(x: Any, u: Any, mass_properties: MassProperties, propulsion: Propulsion,
                   aerodynamics: AerodynamicModel | None = None,
                   atmosphere: AtmosphereModel | None = None, earth: Earth = DEFAULT_EARTH,
                   settings: RigidBodySettings = RigidBodySettings(),
                   thrust_direction_B: Sequence[float] | None = None) -> Any:
    """
    Right-hand side of the rigid-body equations: dx/dt for ``x``, ``u`` (module docstring).

    Parameters
    ----------
    x, u
        Internal state (14) and control (T, delta_e, delta_a, delta_r); numpy or CasADi.
    mass_properties
        Principal moments of inertia (the mass is a state).
    propulsion
        Engine (exhaust velocity c).
    aerodynamics, atmosphere
        Models behind :mod:`aeroassist_ros.core.models.interfaces`; ``atmosphere=None`` is vacuum.
    earth, settings
        Earth model; quaternion normalization gain.
    thrust_direction_B
        Unit vector of the thrust in body FRD axes; None: body x (:func:`rigid_body_loads`).

    Returns
    -------
    Any
        dx/dt, same kind as the input. Numeric or symbolic.

    """
    xp = ops_for(x, u)
    if not xp.symbolic:
        x = np.asarray(x, dtype=float).ravel()
    r_e, v_e, quat, omega, mass = _split(x, xp)
    c_be = dcm_from_quaternion(quat)
    w_e = earth_rate_E(earth, xp)
    accel, moment_b = rigid_body_loads(r_e, v_e, c_be, mass, u, aerodynamics, atmosphere, earth,
                                       thrust_direction_B)
    quat_dot = quaternion_rates(quat, omega - matmul(c_be, w_e),
                                settings.quaternion_normalization_gain_1_s)
    ixx = mass_properties.inertia_xx_kg_m2
    iyy = mass_properties.inertia_yy_kg_m2
    izz = mass_properties.inertia_zz_kg_m2
    p, q, r = (xp.component(omega, i) for i in range(3))
    omega_dot = xp.vec(((iyy - izz) * q * r + xp.component(moment_b, 0)) / ixx,
                       ((izz - ixx) * r * p + xp.component(moment_b, 1)) / iyy,
                       ((ixx - iyy) * p * q + xp.component(moment_b, 2)) / izz)
    mass_dot = -xp.component(u, 0) / propulsion.exhaust_velocity_m_s
    return xp.stack([v_e, accel, quat_dot, omega_dot, xp.vec(mass_dot)])


def _kinematic_outputs(x: Any, earth: Earth) -> list[Any]:
    """Paper state, then gamma, psi_v, sigma, Delta i, h, P, Q, R, Delta i relative."""
    xp = ops_for(x)
    if not xp.symbolic:
        x = np.asarray(x, dtype=float).ravel()
    r_e, v_e, quat, omega, mass = _split(x, xp)
    lat, lon, radius = ecef_to_spherical(r_e)
    c_ne = dcm_NE(lat, lon)
    c_bn = matmul(dcm_from_quaternion(quat), xp.transpose(c_ne))
    v_n = matmul(c_ne, v_e)
    angles = flight_angles(c_bn, v_n)
    roll, pitch, yaw = euler_from_dcm_BN(c_bn)
    omega_rel = omega - matmul(c_bn, omega_NI_N(lat, radius, v_n, earth))
    v_inertial = v_e + xp.cross(earth_rate_E(earth, xp), r_e)
    return [angles.speed_m_s, angles.alpha_rad, angles.beta_rad, roll, pitch, yaw,
            xp.component(omega, 0), xp.component(omega, 1), xp.component(omega, 2),
            lat, lon, radius, mass,
            angles.flight_path_rad, angles.heading_rad, angles.bank_rad,
            inclination(r_e, v_inertial), radius - earth.radius_m,
            xp.component(omega_rel, 0), xp.component(omega_rel, 1), xp.component(omega_rel, 2),
            inclination(r_e, v_e)]


def paper_state_from_rigid_body(x: Any, earth: Earth = DEFAULT_EARTH) -> np.ndarray:
    """
    Return the paper's state (V, alpha, beta, chi, theta, psi, p, q, r, N, E, R, m).

    Numeric only (see :meth:`RigidBodyModel.outputs_function` for the symbolic form).
    """
    return np.array([float(v) for v in _kinematic_outputs(x, earth)[:13]])


def rigid_body_state_from_paper(x_paper: Any, earth: Earth = DEFAULT_EARTH) -> np.ndarray:
    """
    Return the internal state (r_BE_E, v_BE_E, q_BE, omega_BI_B, m) of a paper state.

    Inverse of :func:`paper_state_from_rigid_body`. Numeric only.
    """
    xs = np.asarray(x_paper, dtype=float).ravel()
    if xs.size != 13:
        raise ValueError(f'rigid_body_state_from_paper: expected 13 values ({PAPER_STATE_NAMES})'
                         f', got {xs.size}')
    speed, alpha, beta, roll, pitch, yaw, p, q, r, lat, lon, radius, mass = xs
    c_bn = np.asarray(dcm_BN_from_euler(roll, pitch, yaw))
    c_ne = np.asarray(dcm_NE(lat, lon))
    v_n = c_bn.T @ np.asarray(velocity_body(speed, alpha, beta))
    return np.concatenate([np.asarray(spherical_to_ecef(lat, lon, radius)), c_ne.T @ v_n,
                           quaternion_from_dcm(c_bn @ c_ne), [p, q, r, mass]])


def rigid_body_state_from_flight(altitude_m: float, latitude_rad: float, longitude_rad: float,
                                 speed_m_s: float, flight_path_rad: float, heading_rad: float,
                                 alpha_rad: float, beta_rad: float, bank_rad: float,
                                 mass_kg: float, body_rates_rad_s: Any = (0.0, 0.0, 0.0),
                                 rates_relative_to_ned: bool = False,
                                 earth: Earth = DEFAULT_EARTH) -> np.ndarray:
    """
    Return the internal state of paper-style initial conditions.

    Parameters
    ----------
    altitude_m, latitude_rad, longitude_rad
        Position over the sphere.
    speed_m_s, flight_path_rad, heading_rad
        Earth-relative velocity: V, gamma, psi_v (from East toward North).
    alpha_rad, beta_rad, bank_rad
        Attitude relative to the velocity: alpha, beta and the bank sigma (right wing down
        positive).
    mass_kg
        Mass.
    body_rates_rad_s
        Body angular velocity in body axes [rad/s].
    rates_relative_to_ned
        False: ``body_rates_rad_s`` are the inertial rates (p, q, r); True: the rates relative
        to local NED (P, Q, R of Eq. C7; zero keeps the attitude fixed in the local frame).
    earth
        Earth model.

    Returns
    -------
    numpy.ndarray
        The 14-element state (see the module docstring). Numeric only.

    """
    c_ne = np.asarray(dcm_NE(latitude_rad, longitude_rad))
    c_bn = np.asarray(dcm_BN_from_flight_angles(alpha_rad, beta_rad, flight_path_rad,
                                                heading_rad, bank_rad))
    v_n = np.asarray(velocity_ned(speed_m_s, flight_path_rad, heading_rad))
    radius = earth.radius_m + altitude_m
    omega = np.asarray(body_rates_rad_s, dtype=float).ravel()
    if omega.size != 3:
        raise ValueError(f'body_rates_rad_s: expected 3 values, got {omega.size}')
    if rates_relative_to_ned:
        omega = omega + c_bn @ np.asarray(omega_NI_N(latitude_rad, radius, v_n, earth))
    r_e = np.asarray(geodetic_to_ecef(latitude_rad, longitude_rad, altitude_m, earth))
    return np.concatenate([r_e, c_ne.T @ v_n, quaternion_from_dcm(c_bn @ c_ne), omega,
                           [mass_kg]])


def point_mass_state_from_rigid_body(x: Any, earth: Earth = DEFAULT_EARTH) -> np.ndarray:
    """Point-mass state (V, gamma, psi_v, N, E, R, m) of the c.g. of an internal state."""
    out = _kinematic_outputs(x, earth)
    return np.array([float(out[i]) for i in (0, 13, 14, 9, 10, 11, 12)])


class RigidBodyModel(EquationSet):
    """
    The rigid-body equations of one vehicle in one environment.

    Parameters
    ----------
    mass_properties, propulsion
        Vehicle inertia and engine.
    aerodynamics, atmosphere
        Aerodynamic and atmosphere models; ``atmosphere=None`` is vacuum.
    earth, settings
        Earth model; numerical settings.
    thrust_direction_B
        Unit vector of the thrust in body FRD axes [1], through the c.g.; None (default):
        body x. A truth model's thrust misalignment sets it
        (:func:`~aeroassist_ros.core.mission.truth.thrust_direction_B`).

    Notes
    -----
    :attr:`output_names`: the paper's state :data:`PAPER_STATE_NAMES`, then
    ``flight_path_angle``, ``heading``, ``bank_angle``, ``inclination_change`` (inertial plane,
    Delta i = i from the equatorial initial orbit), ``altitude``, ``relative_roll_rate``,
    ``relative_pitch_rate``, ``relative_yaw_rate`` (P, Q, R of C7),
    ``inclination_change_relative``; with an atmosphere also ``dynamic_pressure``, ``mach``,
    ``knudsen``.

    """

    state_names = RIGID_BODY_STATES
    control_names = RIGID_BODY_CONTROLS
    name = 'rigid_body'

    def __init__(self, mass_properties: MassProperties, propulsion: Propulsion,
                 aerodynamics: AerodynamicModel | None = None,
                 atmosphere: AtmosphereModel | None = None, earth: Earth = DEFAULT_EARTH,
                 settings: RigidBodySettings = RigidBodySettings(),
                 thrust_direction_B: Sequence[float] | None = None) -> None:
        super().__init__()
        if atmosphere is not None and aerodynamics is None:
            raise ValueError('RigidBodyModel: an atmosphere needs an aerodynamic model')
        #: Unit vector of the thrust in body FRD axes, or None for body x.
        self.thrust_direction_B: tuple[float, float, float] | None = None
        if thrust_direction_B is not None:
            d = tuple(float(c) for c in thrust_direction_B)
            if len(d) != 3 or not math.isclose(math.hypot(*d), 1.0, rel_tol=0.0, abs_tol=1e-12):
                raise ValueError('RigidBodyModel: thrust_direction_B must be a unit vector of 3 '
                                 f'components, got {thrust_direction_B!r}')
            self.thrust_direction_B = (d[0], d[1], d[2])
        self.mass_properties = mass_properties
        self.propulsion = propulsion
        self.aerodynamics = aerodynamics
        self.atmosphere = atmosphere
        self.earth = earth
        self.settings = settings
        self.output_names = PAPER_STATE_NAMES + _EXTRA_OUTPUTS + (
            _AERO_OUTPUTS if atmosphere else ())

    def rhs(self, x: Any, u: Any) -> Any:
        """Return dx/dt (numeric or symbolic); see :func:`rigid_body_rhs`."""
        return rigid_body_rhs(x, u, self.mass_properties, self.propulsion, self.aerodynamics,
                              self.atmosphere, self.earth, self.settings,
                              self.thrust_direction_B)

    def output_vector(self, x: Any) -> Any:
        """Return the outputs in :attr:`output_names` order (numeric or symbolic)."""
        xp = ops_for(x)
        values = _kinematic_outputs(x, self.earth)
        if self.atmosphere is not None:
            assert self.aerodynamics is not None
            cond = flight_condition(self.atmosphere, self.aerodynamics, values[17], values[0])
            values += [cond.dynamic_pressure_Pa, cond.mach, cond.knudsen]
        return xp.vec(*values)

    def altitude(self, x: Any) -> Any:
        """Return |r_BE_E| - R_E [m] (numeric or symbolic)."""
        xp = ops_for(x)
        return xp.sqrt(sum(xp.component(x, i) ** 2 for i in range(3))) - self.earth.radius_m

    def radial_speed(self, x: Any) -> Any:
        """Return dR/dt = r . v / |r| [m/s] (numeric or symbolic)."""
        xp = ops_for(x)
        r2 = sum(xp.component(x, i) ** 2 for i in range(3))
        return sum(xp.component(x, i) * xp.component(x, i + 3) for i in range(3)) / xp.sqrt(r2)

    def state_from_flight(self, *args: Any, **kwargs: Any) -> np.ndarray:
        """Return :func:`rigid_body_state_from_flight` with this model's Earth."""
        kwargs.setdefault('earth', self.earth)
        return rigid_body_state_from_flight(*args, **kwargs)
