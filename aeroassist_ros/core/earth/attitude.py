# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Attitude: Euler angles, quaternions, flight-path and aerodynamic angles, bank angle.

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
:mod:`aeroassist_ros.core.numerics.ops` and accept floats, numpy arrays or CasADi symbols; the
others are numeric (numpy) only.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from .frames import matmul, rot1, rot2, rot3
from ..numerics.ops import ops_for

__all__ = [
    'aerodynamic_angles', 'dcm_BN_from_euler', 'dcm_BN_from_flight_angles', 'dcm_BW',
    'dcm_from_quaternion', 'dcm_WN', 'euler_from_dcm_BN', 'euler_from_quaternion',
    'euler_rates', 'flight_angles', 'FlightAngles', 'quaternion_from_dcm',
    'quaternion_from_euler', 'quaternion_multiply', 'quaternion_rates',
    'speed_and_path_angles', 'velocity_body', 'velocity_ned',
]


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
