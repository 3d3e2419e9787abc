# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Earth model, reference frames, attitude parametrizations and orbital elements.

Frames (see :mod:`aeroassist_ros.core`): I = ECI, E = ECEF, N = local NED at the vehicle,
B = body FRD, W = wind axes (x along the Earth-relative velocity). ``dcm_XY`` takes Y components
to X components (``v_X = dcm_XY @ v_Y``). I and E share the z axis (spin axis); the angle from
x_I to x_E (Greenwich) is ``greenwich_angle_at_epoch_rad + omega t``.

Angles, all in radians:

- latitude N, longitude E, geocentric radius R on the spherical Earth (geocentric and geodetic
  latitude coincide on a sphere);
- Euler angles of the body relative to local NED, 3-2-1 sequence (yaw psi, pitch theta, roll chi),
  matrix L_BV of the paper's Eq. (C3) (Stevens & Lewis, Eq. 1.3-20);
- flight-path angle gamma (positive climbing) and heading psi_v of the Earth-relative velocity,
  **measured from East toward North** (the paper's C8 and Vinh, Busemann & Culp), so that
  v_N = V (cos gamma sin psi_v, cos gamma cos psi_v, -sin gamma) in NED components;
- angle of attack alpha and sideslip beta of the body relative to the wind axes (Stevens & Lewis
  Eq. 2.3-2): v_B = V (cos alpha cos beta, sin beta, sin alpha cos beta);
- bank angle sigma: the rotation of the wind axes about the velocity vector, in the standard
  aerospace sense (Stevens & Lewis, Zipfel): **positive right wing down**, so that for eastbound
  flight sigma > 0 tilts the lift toward the South and psi_v decreases.
  dcm_WN = R1(sigma) R2(gamma) R3(pi/2 - psi_v), dcm_BN = dcm_BW(alpha, beta) dcm_WN.

Quaternions are scalar first, q = (q0, q1, q2, q3), the "passive" convention of Stevens & Lewis
(Section 1.8): :func:`dcm_from_quaternion` gives dcm_BX, and
q' = 1/2 (-w.qv, q0 w + qv x w) with w the body rates relative to X in body axes.

Functions marked "numeric or symbolic" are written once against
:mod:`aeroassist_ros.core.numerics.ops`
and accept floats, numpy arrays or CasADi symbols; the others are numeric (numpy) only.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, NamedTuple

import numpy as np

from .constants import EARTH_MU_M3_S2, EARTH_RADIUS_M, EARTH_ROTATION_RATE_RAD_S
from ..config.params import Config, param
from ..numerics.ops import ops_for

__all__ = [
    'Earth', 'FlightAngles', 'OrbitalElements',
    'rot1', 'rot2', 'rot3', 'matmul', 'norm3',
    'dcm_EI', 'dcm_IE', 'position_eci_to_ecef', 'position_ecef_to_eci',
    'velocity_eci_to_ecef', 'velocity_ecef_to_eci', 'earth_rate_E',
    'spherical_to_ecef', 'ecef_to_spherical', 'geodetic_to_ecef', 'ecef_to_geodetic',
    'dcm_NE', 'dcm_BN_from_euler', 'euler_from_dcm_BN', 'euler_rates',
    'dcm_from_quaternion', 'quaternion_from_dcm', 'quaternion_from_euler',
    'euler_from_quaternion', 'quaternion_multiply', 'quaternion_rates',
    'velocity_ned', 'speed_and_path_angles', 'velocity_body', 'aerodynamic_angles',
    'dcm_BW', 'dcm_WN', 'dcm_BN_from_flight_angles', 'flight_angles',
    'omega_NI_N',
    'angular_momentum', 'inclination', 'plane_angle', 'specific_energy', 'circular_speed',
    'earth_relative_circular_speed', 'orbital_period', 'orbital_elements',
    'state_from_orbital_elements',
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


# -- Euler angles and quaternions --------------------------------------------------------------

def dcm_BN_from_euler(roll_rad: Any, pitch_rad: Any, yaw_rad: Any) -> Any:
    """
    Direction-cosine matrix of the 3-2-1 Euler angles (the paper's L_BV, Eq. C3).

    dcm_BN = R1(roll chi) R2(pitch theta) R3(yaw psi). Numeric or symbolic.
    """
    return matmul(rot1(roll_rad), matmul(rot2(pitch_rad), rot3(yaw_rad)))


def euler_from_dcm_BN(dcm: Any) -> tuple[Any, Any, Any]:
    """
    3-2-1 Euler angles (roll chi, pitch theta, yaw psi) [rad] of a direction-cosine matrix.

    Roll and yaw in (-pi, pi], pitch in [-pi/2, pi/2] (singular at |pitch| = pi/2).
    Numeric or symbolic.
    """
    xp = ops_for(dcm)
    sin_pitch = xp.fmin(xp.fmax(-dcm[0, 2], -1.0), 1.0)
    return (xp.arctan2(dcm[1, 2], dcm[2, 2]), xp.arcsin(sin_pitch),
            xp.arctan2(dcm[0, 1], dcm[0, 0]))


def euler_rates(roll_rad: Any, pitch_rad: Any, omega_BN_B: Any) -> Any:
    """
    Euler-angle rates (chi', theta', psi') [rad/s] from the body rates relative to NED.

    The paper's Eq. (C4) kinematics with (P, Q, R) = ``omega_BN_B`` [rad/s] (Stevens & Lewis
    Eq. 1.4-4). Singular at |pitch| = pi/2. Numeric or symbolic.
    """
    xp = ops_for(roll_rad, pitch_rad, omega_BN_B)
    p, q, r = (xp.component(omega_BN_B, i) for i in range(3))
    sr, cr = xp.sin(roll_rad), xp.cos(roll_rad)
    qr = q * sr + r * cr
    return xp.vec(p + xp.tan(pitch_rad) * qr, q * cr - r * sr, qr / xp.cos(pitch_rad))


def dcm_from_quaternion(quaternion: Any) -> Any:
    """
    Direction-cosine matrix dcm_BX of a scalar-first quaternion (Stevens & Lewis Eq. 1.8-16).

    The quaternion need not be normalized: it is divided by its squared norm, so the result is
    always orthogonal. Numeric or symbolic.
    """
    xp = ops_for(quaternion)
    q0, q1, q2, q3 = (xp.component(quaternion, i) for i in range(4))
    n2 = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3
    s = 2.0 / n2
    return xp.matrix([
        [1.0 - s * (q2 * q2 + q3 * q3), s * (q1 * q2 + q0 * q3), s * (q1 * q3 - q0 * q2)],
        [s * (q1 * q2 - q0 * q3), 1.0 - s * (q1 * q1 + q3 * q3), s * (q2 * q3 + q0 * q1)],
        [s * (q1 * q3 + q0 * q2), s * (q2 * q3 - q0 * q1), 1.0 - s * (q1 * q1 + q2 * q2)],
    ])


def quaternion_from_dcm(dcm: Any) -> np.ndarray:
    """
    Return the unit scalar-first quaternion (q0 >= 0) of an orthogonal matrix (Shepperd).

    Numeric only. Inverse of :func:`dcm_from_quaternion`.
    """
    c = np.asarray(dcm, dtype=float)
    trace = c[0, 0] + c[1, 1] + c[2, 2]
    candidates = np.array([trace, c[0, 0], c[1, 1], c[2, 2]])
    k = int(np.argmax(candidates))
    if k == 0:
        q0 = 0.5 * math.sqrt(1.0 + trace)
        q = [q0, (c[1, 2] - c[2, 1]) / (4 * q0), (c[2, 0] - c[0, 2]) / (4 * q0),
             (c[0, 1] - c[1, 0]) / (4 * q0)]
    elif k == 1:
        q1 = 0.5 * math.sqrt(1.0 + 2 * c[0, 0] - trace)
        q = [(c[1, 2] - c[2, 1]) / (4 * q1), q1, (c[0, 1] + c[1, 0]) / (4 * q1),
             (c[2, 0] + c[0, 2]) / (4 * q1)]
    elif k == 2:
        q2 = 0.5 * math.sqrt(1.0 + 2 * c[1, 1] - trace)
        q = [(c[2, 0] - c[0, 2]) / (4 * q2), (c[0, 1] + c[1, 0]) / (4 * q2), q2,
             (c[1, 2] + c[2, 1]) / (4 * q2)]
    else:
        q3 = 0.5 * math.sqrt(1.0 + 2 * c[2, 2] - trace)
        q = [(c[0, 1] - c[1, 0]) / (4 * q3), (c[2, 0] + c[0, 2]) / (4 * q3),
             (c[1, 2] + c[2, 1]) / (4 * q3), q3]
    out = np.array(q)
    out /= np.linalg.norm(out)
    return -out if out[0] < 0.0 else out


def quaternion_from_euler(roll_rad: Any, pitch_rad: Any, yaw_rad: Any) -> Any:
    """Scalar-first quaternion of 3-2-1 Euler angles (Stevens & Lewis Eq. 1.8-18). Num./symb."""
    xp = ops_for(roll_rad, pitch_rad, yaw_rad)
    cr, sr = xp.cos(0.5 * roll_rad), xp.sin(0.5 * roll_rad)
    cp, sp = xp.cos(0.5 * pitch_rad), xp.sin(0.5 * pitch_rad)
    cy, sy = xp.cos(0.5 * yaw_rad), xp.sin(0.5 * yaw_rad)
    return xp.vec(cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                  cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def euler_from_quaternion(quaternion: Any) -> tuple[Any, Any, Any]:
    """3-2-1 Euler angles (roll, pitch, yaw) [rad] of a quaternion. Numeric or symbolic."""
    return euler_from_dcm_BN(dcm_from_quaternion(quaternion))


def quaternion_multiply(a: Any, b: Any) -> Any:
    """
    Quaternion product a * b (scalar first).

    With the passive convention, dcm(a * b) = dcm(b) dcm(a): if b is q_CB and a is q_BA then
    a * b is q_CA. Numeric or symbolic.
    """
    xp = ops_for(a, b)
    a0, a1, a2, a3 = (xp.component(a, i) for i in range(4))
    b0, b1, b2, b3 = (xp.component(b, i) for i in range(4))
    return xp.vec(a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
                  a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
                  a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
                  a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


def quaternion_rates(quaternion: Any, omega_BX_B: Any, normalization_gain_1_s: float = 0.0) -> Any:
    """
    Time derivative of the quaternion q_BX for body rates ``omega_BX_B`` [rad/s].

    q0' = -1/2 w.qv, qv' = 1/2 (q0 w + qv x w) (Stevens & Lewis Eq. 1.8-15). With a positive
    ``normalization_gain_1_s`` K the term K (1 - |q|^2) q is added, which makes |q| = 1 an
    attracting manifold without changing the motion on it (Stevens & Lewis Section 1.8).
    Numeric or symbolic.
    """
    xp = ops_for(quaternion, omega_BX_B)
    q0, q1, q2, q3 = (xp.component(quaternion, i) for i in range(4))
    p, q, r = (xp.component(omega_BX_B, i) for i in range(3))
    rates = [-0.5 * (p * q1 + q * q2 + r * q3), 0.5 * (p * q0 + r * q2 - q * q3),
             0.5 * (q * q0 - r * q1 + p * q3), 0.5 * (r * q0 + q * q1 - p * q2)]
    if normalization_gain_1_s:
        k = normalization_gain_1_s * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3))
        rates = [rate + k * qi for rate, qi in zip(rates, (q0, q1, q2, q3))]
    return xp.vec(*rates)


# -- velocity, wind axes and bank angle --------------------------------------------------------

class FlightAngles(NamedTuple):
    """Earth-relative speed and the angles of velocity and body (see the module docstring)."""

    speed_m_s: Any
    alpha_rad: Any
    beta_rad: Any
    flight_path_rad: Any
    heading_rad: Any
    bank_rad: Any


def velocity_ned(speed_m_s: Any, flight_path_rad: Any, heading_rad: Any) -> Any:
    """
    NED components [m/s] of the Earth-relative velocity from V, gamma, psi_v (East toward North).

    Numeric or symbolic.
    """
    xp = ops_for(speed_m_s, flight_path_rad, heading_rad)
    horizontal = speed_m_s * xp.cos(flight_path_rad)
    return xp.vec(horizontal * xp.sin(heading_rad), horizontal * xp.cos(heading_rad),
                  -speed_m_s * xp.sin(flight_path_rad))


def speed_and_path_angles(v_BE_N: Any) -> tuple[Any, Any, Any]:
    """
    Speed V [m/s], flight-path angle gamma and heading psi_v [rad] of an NED velocity.

    Inverse of :func:`velocity_ned`; psi_v in (-pi, pi]. Numeric or symbolic.
    """
    xp = ops_for(v_BE_N)
    north, east, down = (xp.component(v_BE_N, i) for i in range(3))
    horizontal = xp.sqrt(north * north + east * east)
    return (xp.sqrt(horizontal * horizontal + down * down), xp.arctan2(-down, horizontal),
            xp.arctan2(north, east))


def velocity_body(speed_m_s: Any, alpha_rad: Any, beta_rad: Any) -> Any:
    """Body-axis components [m/s] of the velocity from V, alpha, beta. Numeric or symbolic."""
    xp = ops_for(speed_m_s, alpha_rad, beta_rad)
    cb = xp.cos(beta_rad)
    return xp.vec(speed_m_s * xp.cos(alpha_rad) * cb, speed_m_s * xp.sin(beta_rad),
                  speed_m_s * xp.sin(alpha_rad) * cb)


def aerodynamic_angles(v_B: Any, minimum_speed_m_s: float = 1e-9) -> tuple[Any, Any, Any]:
    """
    Speed V [m/s], angle of attack alpha and sideslip beta [rad] of a body-axis velocity.

    alpha = atan2(w, u), beta = asin(v / V) (Stevens & Lewis Eq. 2.3-6); beta uses
    max(V, ``minimum_speed_m_s``) so that zero speed gives zero, not NaN. Numeric or symbolic.
    """
    xp = ops_for(v_B)
    u, v, w = (xp.component(v_B, i) for i in range(3))
    speed = xp.sqrt(u * u + v * v + w * w)
    ratio = xp.fmin(xp.fmax(v / xp.fmax(speed, minimum_speed_m_s), -1.0), 1.0)
    return speed, xp.arctan2(w, u), xp.arcsin(ratio)


def dcm_BW(alpha_rad: Any, beta_rad: Any) -> Any:
    """
    Wind to body direction-cosine matrix R2(alpha) R3(-beta) (Stevens & Lewis Eq. 2.3-2).

    Numeric or symbolic.
    """
    return matmul(rot2(alpha_rad), rot3(-beta_rad))


def dcm_WN(flight_path_rad: Any, heading_rad: Any, bank_rad: Any) -> Any:
    """
    NED to wind direction-cosine matrix R1(sigma) R2(gamma) R3(pi/2 - psi_v).

    ``heading_rad`` is psi_v, measured from East toward North; ``bank_rad`` sigma is positive
    right wing down. Numeric or symbolic.
    """
    xp = ops_for(flight_path_rad, heading_rad, bank_rad)
    return matmul(rot1(bank_rad), matmul(rot2(flight_path_rad), rot3(0.5 * xp.pi - heading_rad)))


def dcm_BN_from_flight_angles(alpha_rad: Any, beta_rad: Any, flight_path_rad: Any,
                              heading_rad: Any, bank_rad: Any) -> Any:
    """Body attitude dcm_BN = dcm_BW(alpha, beta) dcm_WN(gamma, psi_v, sigma). Num./symb."""
    return matmul(dcm_BW(alpha_rad, beta_rad), dcm_WN(flight_path_rad, heading_rad, bank_rad))


def flight_angles(dcm_BN: Any, v_BE_N: Any) -> FlightAngles:
    """
    Speed and flight angles (V, alpha, beta, gamma, psi_v, sigma) from attitude and velocity.

    Inverse of :func:`dcm_BN_from_flight_angles` together with :func:`velocity_ned`; sigma is
    undefined for vertical flight. Numeric or symbolic.
    """
    xp = ops_for(dcm_BN, v_BE_N)
    speed, alpha, beta = aerodynamic_angles(matmul(dcm_BN, v_BE_N))
    _, gamma, heading = speed_and_path_angles(v_BE_N)
    c_wn = matmul(xp.transpose(dcm_BW(alpha, beta)), dcm_BN)
    bank = xp.arctan2(c_wn[1, 2], c_wn[2, 2])
    return FlightAngles(speed, alpha, beta, gamma, heading, bank)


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
