# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The frames of ``/tf`` and ``/tf_static`` (REP-103, REP-105): earth, base_link, local_enu.

``/tf`` (``tf2_msgs/TFMessage``, one transform per step, stamp t_k): ``earth`` (ECEF) ->
``base_link`` (body FLU at the c.g.). Translation: r_BE_E [m], the state's position bit for
bit; rotation: the rotation taking FLU components to ECEF components, i.e. the core's
quaternion q_BE (ECEF -> body FRD) composed with the FLU flip (pi about body x), as
``(x, y, z, w)`` with w >= 0 -- the pose of ``state/odometry``
(:func:`~aeroassist_ros.ros.convert.state.odometry_values_of_state`).

``/tf_static`` (transient local, once): ``earth`` -> ``local_enu``, a fixed ``map``-like frame
to view a run in: origin at the sub-vehicle point of the run's initial state (``state/vector``
at step 0, the state the dynamics node flies from) on the core's
spherical Earth (the point of radius ``earth_radius_m``, 6371 km by default, below the initial
position along the geocentric vertical: geocentric latitude and longitude of r_BE_E(t_0), zero
altitude), axes East, North, Up there (x East, y North, z Up along the sphere's outward normal;
on a sphere geocentric and geodetic verticals coincide). Rotation: the rotation taking ENU
components to ECEF components.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from tf2_msgs.msg import TFMessage

from .checks import finite_array
from .codec import FixedLayoutCodec
from .frames import BODY_FRAME, EARTH_FRAME, ros_quaternion_of_rotation
from .stamps import time_from_nanoseconds

__all__ = ['LOCAL_ENU_FRAME', 'TRANSFORM_VALUES', 'tf_codec', 'transform_message',
           'local_enu_values', 'local_enu_transform']

#: Frame id of the local ENU frame at the run's initial sub-vehicle point (``/tf_static``).
LOCAL_ENU_FRAME = 'local_enu'
#: Values of one transform: translation x, y, z [m], rotation x, y, z, w [1].
TRANSFORM_VALUES = 7


def transform_message(values: Any, frame_id: str, child_frame_id: str,
                      t_ns: int = 0) -> TFMessage:
    """``TFMessage`` of one transform parent ``frame_id`` -> ``child_frame_id`` at t_ns [ns]."""
    from geometry_msgs.msg import TransformStamped
    v = [float(x) for x in values]
    transform = TransformStamped()
    transform.header.frame_id = frame_id
    transform.header.stamp = time_from_nanoseconds(t_ns)
    transform.child_frame_id = child_frame_id
    t, q = transform.transform.translation, transform.transform.rotation
    t.x, t.y, t.z = v[0:3]
    q.x, q.y, q.z, q.w = v[3:7]
    return TFMessage(transforms=[transform])


def tf_codec(frame_id: str = EARTH_FRAME, child_frame_id: str = BODY_FRAME) -> FixedLayoutCodec:
    """
    Codec of ``/tf`` with one transform ``frame_id`` -> ``child_frame_id``.

    ``encode(t_ns, values)`` with the :data:`TRANSFORM_VALUES` values; for ``earth`` ->
    ``base_link`` they are the first seven of the odometry values (position, orientation).
    """
    return FixedLayoutCodec(lambda values: transform_message(values, frame_id, child_frame_id),
                            TRANSFORM_VALUES)


def local_enu_values(r_BE_E: Any, earth_radius_m: float) -> np.ndarray:
    """
    Transform values ``earth`` -> ``local_enu`` at the sub-vehicle point of ``r_BE_E`` [m].

    The origin is r_BE_E scaled to the sphere of radius ``earth_radius_m`` [m]; the axes are
    East, North and Up of its geocentric latitude phi and longitude lambda:
    E = (-sin lambda, cos lambda, 0), N = (-sin phi cos lambda, -sin phi sin lambda, cos phi),
    U = (cos phi cos lambda, cos phi sin lambda, sin phi), ECEF components. Returns the
    translation [m] and the rotation (x, y, z, w) taking ENU components to ECEF components.
    """
    r = finite_array(r_BE_E, 'r_BE_E', shape=(3,))
    longitude = math.atan2(r[1], r[0])
    latitude = math.atan2(r[2], math.hypot(r[0], r[1]))
    sp, cp = math.sin(latitude), math.cos(latitude)
    sl, cl = math.sin(longitude), math.cos(longitude)
    up = np.array([cp * cl, cp * sl, sp])
    east = np.array([-sl, cl, 0.0])
    north = np.array([-sp * cl, -sp * sl, cp])
    ecef_from_enu = np.column_stack([east, north, up])
    values = np.empty(TRANSFORM_VALUES)
    values[0:3] = float(earth_radius_m) * up
    values[3:7] = ros_quaternion_of_rotation(ecef_from_enu)
    return values


def local_enu_transform(r_BE_E: Any, earth_radius_m: float) -> TFMessage:
    """Return ``/tf_static``'s ``earth`` -> ``local_enu`` (:func:`local_enu_values`), stamp 0."""
    return transform_message(local_enu_values(r_BE_E, earth_radius_m), EARTH_FRAME,
                             LOCAL_ENU_FRAME)
