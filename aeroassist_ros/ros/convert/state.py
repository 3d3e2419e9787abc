# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The vehicle state at the boundary: ``nav_msgs/Odometry`` and the planned ``nav_msgs/Path``.

Odometry: pose of body FLU in ECEF (``r_BE_E`` in m), twist of body FLU relative to ECEF in
body FLU axes (Earth-relative velocity, angular velocity relative to the Earth); the state's
fixed-layout codec (:func:`odometry_codec`) and the fast values of a core rigid-body state
(:func:`odometry_values_of_state`, the dynamics node's). Path: planned positions as ECEF poses.
"""

from __future__ import annotations

import array
import math
from typing import Any, NamedTuple

from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion, Vector3
from nav_msgs.msg import Odometry, Path
import numpy as np

from .checks import check_rotation, finite_array, finite_vector3
from .codec import FixedLayoutCodec
from .frames import (BODY_FRAME, dcm_from_ros_quaternion, EARTH_FRAME, FLU_FROM_FRD,
                     quaternion_msg, quaternion_of_msg, ros_quaternion_from_dcm,
                     ros_quaternion_of_rotation)
from .stamps import seconds_from_time, time_from_seconds
from ...core.earth.attitude import dcm_from_quaternion as dcm_of_core_quaternion
from ...core.earth.constants import EARTH_ROTATION_RATE_RAD_S

__all__ = ['VehicleState', 'odometry_from_state', 'ODOMETRY_VALUES', 'odometry_values',
           'odometry_values_of_state', 'odometry_codec', 'state_from_odometry',
           'path_from_positions', 'positions_from_path']

_FLU_SIGNS = np.array([1.0, -1.0, -1.0])


class VehicleState(NamedTuple):
    """
    Kinematic state in the core's frames (what :func:`odometry_from_state` consumes).

    Attributes
    ----------
    t_s
        Sim time [s].
    r_BE_E
        Position of the c.g. B relative to the Earth centre, ECEF components [m].
    dcm_BE
        Direction-cosine matrix taking ECEF components to body FRD components.
    v_BE_B
        Earth-relative velocity of B, body FRD components [m/s].
    omega_BI_B
        Inertial angular velocity of the body (p, q, r), body FRD components [rad/s].

    """

    t_s: float
    r_BE_E: np.ndarray
    dcm_BE: np.ndarray
    v_BE_B: np.ndarray
    omega_BI_B: np.ndarray


def odometry_from_state(t_s: float, r_BE_E: Any, dcm_BE: Any, v_BE_B: Any, omega_BI_B: Any, *,
                        earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S,
                        frame_id: str = EARTH_FRAME,
                        child_frame_id: str = BODY_FRAME) -> Odometry:
    """
    ``nav_msgs/Odometry`` of the vehicle state (arguments as in :class:`VehicleState`).

    Pose: position ``r_BE_E`` [m] and orientation of body FLU relative to ECEF (the rotation
    taking FLU components to ECEF components). Twist, in body FLU axes (``child_frame_id``),
    relative to ECEF as nav_msgs specifies: linear = Earth-relative velocity, angular =
    ``omega_BE = omega_BI - omega_EI`` with the Earth's rate ``earth_rate_rad_s`` about z_E.
    Covariances are zero (simulation truth).
    """
    values = odometry_values(r_BE_E, dcm_BE, v_BE_B, omega_BI_B,
                             earth_rate_rad_s=earth_rate_rad_s)
    msg = _odometry_message(values, frame_id, child_frame_id)
    msg.header.stamp = time_from_seconds(t_s)
    return msg


#: Number of float64 values of a ``nav_msgs/Odometry`` (pose, its covariance, twist, its).
ODOMETRY_VALUES = 85


def odometry_values(r_BE_E: Any, dcm_BE: Any, v_BE_B: Any, omega_BI_B: Any, *,
                    earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S) -> np.ndarray:
    """
    Return the float64 fields of :func:`odometry_from_state`'s message, in serialization order.

    Position (3, m), orientation (x, y, z, w), pose covariance (36 zeros), linear and angular
    velocity (3 + 3, body FLU), twist covariance (36 zeros): the block of
    :func:`odometry_codec`.
    """
    r = finite_array(r_BE_E, 'r_BE_E', shape=(3,))
    dcm = check_rotation(dcm_BE, 'dcm_BE')
    v = finite_array(v_BE_B, 'v_BE_B', shape=(3,))
    omega_BI = finite_array(omega_BI_B, 'omega_BI_B', shape=(3,))
    omega_BE_B = omega_BI - dcm[:, 2] * float(earth_rate_rad_s)
    values = np.zeros(ODOMETRY_VALUES)
    values[0:3] = r
    values[3:7] = ros_quaternion_of_rotation(dcm.T @ FLU_FROM_FRD)
    values[43:46] = FLU_FROM_FRD @ v
    values[46:49] = FLU_FROM_FRD @ omega_BE_B
    return values


def odometry_values_of_state(x: np.ndarray, *,
                             earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S) -> np.ndarray:
    """
    :func:`odometry_values` of a core rigid-body state, the fast way (the dynamics node's).

    ``x`` = (r_BE_E [m], v_BE_E [m/s], q_BE scalar first, omega_BI_B [rad/s], mass [kg]) as
    integrated by the core, finite (the caller checks). The orientation comes straight from
    the quaternion: q_BE is, as a Hamilton quaternion, the rotation taking body FRD to ECEF
    components (Stevens & Lewis Eq. 1.8-16 gives its transpose), and FLU = FRD turned by pi
    about x, so the ROS quaternion (x, y, z, w) is (q0, q3, -q2, -q1), with w >= 0. Equal to
    the checked path to rounding (a test compares them).
    """
    q = x[6:10] / math.sqrt(float(x[6:10] @ x[6:10]))
    dcm_BE = np.asarray(dcm_of_core_quaternion(q), dtype=float)
    values = np.zeros(ODOMETRY_VALUES)
    values[0:3] = x[0:3]
    sign = -1.0 if q[1] > 0.0 else 1.0  # w = -q1 must not be negative
    values[3:7] = (sign * q[0], sign * q[3], -sign * q[2], -sign * q[1])
    values[43:46] = (dcm_BE @ x[3:6]) * _FLU_SIGNS
    values[46:49] = (x[10:13] - dcm_BE[:, 2] * float(earth_rate_rad_s)) * _FLU_SIGNS
    return values


def _odometry_message(values: np.ndarray, frame_id: str, child_frame_id: str) -> Odometry:
    msg = Odometry()
    msg.header.frame_id = frame_id
    msg.child_frame_id = child_frame_id
    x = [float(v) for v in values]
    msg.pose.pose.position = Point(x=x[0], y=x[1], z=x[2])
    msg.pose.pose.orientation = Quaternion(x=x[3], y=x[4], z=x[5], w=x[6])
    msg.pose.covariance = array.array('d', x[7:43])
    msg.twist.twist.linear = Vector3(x=x[43], y=x[44], z=x[45])
    msg.twist.twist.angular = Vector3(x=x[46], y=x[47], z=x[48])
    msg.twist.covariance = array.array('d', x[49:85])
    return msg


def odometry_codec(frame_id: str = EARTH_FRAME,
                   child_frame_id: str = BODY_FRAME) -> FixedLayoutCodec:
    """Codec of :func:`odometry_from_state`'s messages: ``encode(t_ns, odometry_values(...))``."""
    return FixedLayoutCodec(lambda values: _odometry_message(values, frame_id, child_frame_id),
                            ODOMETRY_VALUES)


def state_from_odometry(msg: Odometry, *,
                        earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S) -> VehicleState:
    """
    Vehicle state in core frames from ``nav_msgs/Odometry`` (the inverse of the above).

    Raises
    ------
    ValueError
        For a NaN or infinite field (named, e.g. ``Odometry.twist.twist.linear.y``) or an
        orientation that is not a unit quaternion.

    """
    r = finite_vector3(msg.pose.pose.position, 'Odometry.pose.pose.position')
    dcm_EF = dcm_from_ros_quaternion(quaternion_of_msg(msg.pose.pose.orientation),
                                     'Odometry.pose.pose.orientation')
    dcm_BE = FLU_FROM_FRD @ dcm_EF.T
    v_BE_B = FLU_FROM_FRD @ finite_vector3(msg.twist.twist.linear,
                                           'Odometry.twist.twist.linear')
    omega_BE_B = FLU_FROM_FRD @ finite_vector3(msg.twist.twist.angular,
                                               'Odometry.twist.twist.angular')
    omega_BI_B = omega_BE_B + dcm_BE @ np.array([0.0, 0.0, float(earth_rate_rad_s)])
    return VehicleState(seconds_from_time(msg.header.stamp), r, dcm_BE, v_BE_B, omega_BI_B)


def path_from_positions(t_s: Any, r_BE_E: Any, dcm_BE: Any | None = None, *,
                        stamp_s: float | None = None, frame_id: str = EARTH_FRAME) -> Path:
    """
    ``nav_msgs/Path`` of ECEF positions ``r_BE_E`` (n, 3) [m] at times ``t_s`` (n,) [s].

    Orientations are those of body FLU relative to ECEF from ``dcm_BE`` (n, 3, 3), or identity
    when None. ``header.stamp`` is ``stamp_s`` (default: the first time).
    """
    times = finite_array(t_s, 't_s')
    if times.ndim != 1:
        raise ValueError(f't_s must be 1-D, got shape {times.shape}')
    positions = finite_array(r_BE_E, 'r_BE_E', shape=(times.size, 3))
    msg = Path()
    start = stamp_s if stamp_s is not None else (float(times[0]) if times.size else 0.0)
    msg.header.stamp = time_from_seconds(start)
    msg.header.frame_id = frame_id
    poses = []
    for k in range(times.size):
        pose = PoseStamped()
        pose.header.stamp = time_from_seconds(times[k])
        pose.header.frame_id = frame_id
        x, y, z = (float(c) for c in positions[k])
        orientation = (Quaternion(w=1.0) if dcm_BE is None else quaternion_msg(
            ros_quaternion_from_dcm(check_rotation(dcm_BE[k], f'dcm_BE[{k}]').T @ FLU_FROM_FRD)))
        pose.pose = Pose(position=Point(x=x, y=y, z=z), orientation=orientation)
        poses.append(pose)
    msg.poses = poses
    return msg


def positions_from_path(msg: Path) -> tuple[np.ndarray, np.ndarray]:
    """``(t_s, r_BE_E)`` of a ``nav_msgs/Path``: times (n,) [s] and positions (n, 3) [m]."""
    times = np.array([seconds_from_time(p.header.stamp) for p in msg.poses])
    positions = np.array([finite_vector3(p.pose.position, f'Path.poses[{k}].pose.position')
                          for k, p in enumerate(msg.poses)]).reshape(-1, 3)
    return times, positions
