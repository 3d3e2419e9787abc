# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Checks of incoming numbers: finite scalars and arrays, rotation matrices (errors name the field).

Every conversion of :mod:`aeroassist_ros.ros.convert` checks what it is given through these, so a
NaN, an infinity or a matrix that is not a rotation raises a :class:`ValueError` naming the
field (and the entry).
"""

from __future__ import annotations

from collections.abc import Sequence
import math
from typing import Any

import numpy as np

__all__ = ['UNIT_TOLERANCE', 'check_rotation', 'finite_array', 'finite_scalar', 'finite_vector3']

_EYE3 = np.eye(3)
#: Tolerance on the norm of an incoming quaternion and the orthonormality of a DCM.
UNIT_TOLERANCE = 1e-6


def finite_scalar(value: Any, field: str) -> float:
    """Return ``value`` as a float; ValueError naming ``field`` if it is NaN or infinite."""
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f'{field} is {number!r}: not a finite number')
    return number


def finite_array(values: Any, field: str, names: Sequence[str] | None = None,
                 shape: tuple[int, ...] | None = None) -> np.ndarray:
    """
    Return ``values`` as a float array of ``shape`` (when given), every entry finite.

    Raises
    ------
    ValueError
        Naming ``field``, the entry and (with ``names``) its name, or the shape expected.

    """
    data = np.asarray(values, dtype=float)
    if shape is not None and data.shape != shape:
        raise ValueError(f'{field}: expected shape {shape}, got {data.shape}')
    bad = np.flatnonzero(~np.isfinite(data.reshape(-1)))
    if bad.size:
        index = int(bad[0])
        label = f' ({names[index]})' if names is not None and index < len(names) else ''
        raise ValueError(f'{field}[{index}]{label} is {float(data.reshape(-1)[index])!r}: '
                         'not a finite number')
    return data


def finite_vector3(msg: Any, field: str) -> np.ndarray:
    """``(x, y, z)`` of a ``geometry_msgs/Point`` or ``Vector3``, each finite (named on error)."""
    return np.array([finite_scalar(msg.x, f'{field}.x'), finite_scalar(msg.y, f'{field}.y'),
                     finite_scalar(msg.z, f'{field}.z')])


def _det3(m: np.ndarray) -> float:
    return float(m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1])
                 - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
                 + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]))


def check_rotation(dcm: Any, field: str) -> np.ndarray:
    """
    Return ``dcm`` as a 3x3 float array if it is a rotation matrix (orthonormal, det > 0).

    Orthonormal within :data:`UNIT_TOLERANCE`; a ValueError names ``field`` otherwise.
    """
    matrix = finite_array(dcm, field, shape=(3, 3))
    error = float(np.max(np.abs(matrix @ matrix.T - _EYE3)))
    if error > UNIT_TOLERANCE or _det3(matrix) <= 0.0:
        raise ValueError(f'{field} is not a rotation matrix (|M M^T - I| = {error:.3g}, '
                         f'det = {np.linalg.det(matrix):.6g})')
    return matrix
