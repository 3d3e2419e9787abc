# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Frames at the ROS boundary (REP-103, REP-105): body FRD <-> FLU, local NED <-> ENU, orientations.

Core: body FRD (x forward, y right, z down), local NED, ECEF ``E``. ROS: body FLU
(``base_link``: x forward, y left, z up), local ENU, and ECEF as the ``earth`` frame.
``FLU_FROM_FRD`` and ``ENU_FROM_NED`` are their own inverses. A ROS pose orientation is the
rotation taking child-frame components to parent-frame components, as a unit quaternion
``(x, y, z, w)``: :func:`ros_quaternion_from_dcm` and :func:`dcm_from_ros_quaternion`, built on
the core's scalar-first quaternion of a direction-cosine matrix
(:func:`aeroassist_ros.core.earth.attitude.quaternion_from_dcm`, Shepperd's method), whose
``dcm_CP`` (parent components to child components) is the transpose of the ROS rotation.
"""

from __future__ import annotations

from typing import Any

from geometry_msgs.msg import Quaternion
import numpy as np

from .checks import check_rotation, finite_array, UNIT_TOLERANCE
from ...core.earth.attitude import dcm_from_quaternion, quaternion_from_dcm

__all__ = ['EARTH_FRAME', 'BODY_FRAME', 'FLU_FROM_FRD', 'ENU_FROM_NED', 'flu_from_frd',
           'frd_from_flu', 'enu_from_ned', 'ned_from_enu', 'ros_quaternion_from_dcm',
           'ros_quaternion_of_rotation', 'dcm_from_ros_quaternion', 'orientation_enu_from_ned',
           'quaternion_msg', 'quaternion_of_msg']

#: Frame id of ECEF (REP-105 ``earth``).
EARTH_FRAME = 'earth'
#: Frame id of the vehicle body, FLU axes at the c.g. (REP-105 ``base_link``).
BODY_FRAME = 'base_link'
#: Takes body FRD components to body FLU components (and back: it is its own inverse).
FLU_FROM_FRD = np.diag([1.0, -1.0, -1.0])
#: Takes local NED components to local ENU components (and back).
ENU_FROM_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


def flu_from_frd(v_frd: Any) -> np.ndarray:
    """Body FLU components of a vector (or of each row of an (n, 3) array) given in FRD."""
    return np.asarray(v_frd, dtype=float) @ FLU_FROM_FRD.T


def frd_from_flu(v_flu: Any) -> np.ndarray:
    """Body FRD components of a vector (or rows) given in FLU."""
    return np.asarray(v_flu, dtype=float) @ FLU_FROM_FRD.T


def enu_from_ned(v_ned: Any) -> np.ndarray:
    """Local ENU components of a vector (or rows) given in NED."""
    return np.asarray(v_ned, dtype=float) @ ENU_FROM_NED.T


def ned_from_enu(v_enu: Any) -> np.ndarray:
    """Local NED components of a vector (or rows) given in ENU."""
    return np.asarray(v_enu, dtype=float) @ ENU_FROM_NED.T


def ros_quaternion_from_dcm(dcm_PC: Any) -> np.ndarray:
    """
    Return the unit quaternion ``(x, y, z, w)`` (ROS order, w >= 0) of ``dcm_PC``.

    ``dcm_PC`` takes child-frame components to parent-frame components (``v_P = dcm_PC v_C``),
    which is what a ROS pose orientation of frame C in frame P means.

    Raises
    ------
    ValueError
        If ``dcm_PC`` is not a finite rotation matrix.

    """
    return ros_quaternion_of_rotation(check_rotation(dcm_PC, 'rotation matrix'))


def ros_quaternion_of_rotation(dcm_PC: np.ndarray) -> np.ndarray:
    """
    :func:`ros_quaternion_from_dcm` of a rotation matrix checked already.

    The core's scalar-first quaternion of ``dcm_CP = dcm_PC^T`` (q0 >= 0) has the components of
    the ROS quaternion: ``(x, y, z, w) = (q1, q2, q3, q0)``.
    """
    q = quaternion_from_dcm(dcm_PC.T)
    return np.array([q[1], q[2], q[3], q[0]])


def dcm_from_ros_quaternion(quaternion_xyzw: Any, field: str = 'quaternion') -> np.ndarray:
    """
    Rotation matrix ``dcm_PC`` of a unit ROS quaternion ``(x, y, z, w)`` (see above).

    The transpose of the core's direction-cosine matrix of the scalar-first ``(w, x, y, z)``
    (:func:`aeroassist_ros.core.earth.attitude.dcm_from_quaternion`).

    Raises
    ------
    ValueError
        If a component is not finite or the norm differs from 1 by more than 1e-6.

    """
    q = finite_array(quaternion_xyzw, field, names=('x', 'y', 'z', 'w'), shape=(4,))
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > UNIT_TOLERANCE:
        raise ValueError(f'{field} {tuple(q)} is not a unit quaternion (norm {norm!r})')
    x, y, z, w = q / norm
    return np.asarray(dcm_from_quaternion(np.array([w, x, y, z])), dtype=float).T


def quaternion_msg(quaternion_xyzw: np.ndarray) -> Quaternion:
    """``geometry_msgs/Quaternion`` of ``(x, y, z, w)``."""
    x, y, z, w = (float(c) for c in quaternion_xyzw)
    return Quaternion(x=x, y=y, z=z, w=w)


def quaternion_of_msg(msg: Quaternion) -> np.ndarray:
    """``(x, y, z, w)`` of a ``geometry_msgs/Quaternion`` (not checked)."""
    return np.array([msg.x, msg.y, msg.z, msg.w], dtype=float)


def orientation_enu_from_ned(dcm_BN: Any) -> np.ndarray:
    """
    Quaternion ``(x, y, z, w)`` of the body FLU axes relative to local ENU.

    ``dcm_BN`` takes local NED components to body FRD components (core convention); the result
    is the ROS orientation of ``base_link`` in a local ENU frame.
    """
    dcm_BN = check_rotation(dcm_BN, 'dcm_BN')
    return ros_quaternion_from_dcm(ENU_FROM_NED @ dcm_BN.T @ FLU_FROM_FRD)
