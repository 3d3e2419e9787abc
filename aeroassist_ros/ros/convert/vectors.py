# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Named vectors (controls, flight state, state vector) <-> ``sensor_msgs/JointState``.

``name`` holds the output names, ``position`` the values (SI), ``velocity`` their rates
(optional); ``effort`` is unused.
"""

from __future__ import annotations

import array
from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np
from sensor_msgs.msg import JointState

from .checks import finite_array
from .stamps import seconds_from_time, time_from_seconds

__all__ = ['NamedVector', 'joint_state_from_named', 'named_from_joint_state',
           'vector_from_joint_state']


class NamedVector(NamedTuple):
    """A stamped set of named values (and optionally their rates), SI units."""

    stamp_s: float
    values: dict[str, float]
    rates: dict[str, float]


def joint_state_from_named(values: Mapping[str, float], rates: Mapping[str, float] | None = None,
                           *, stamp_s: float, frame_id: str = '') -> JointState:
    """
    ``sensor_msgs/JointState`` carrying named values (``position``) and rates (``velocity``).

    Parameters
    ----------
    values
        Output name -> value (SI: rad, m/s, 1 ...), in the order to publish.
    rates
        Output name -> time derivative (SI per second), for the same names; None for none.
    stamp_s
        Sim time the values refer to [s] (``header.stamp``).
    frame_id
        ``header.frame_id`` (empty: not tied to a frame).

    """
    names = list(values)
    msg = JointState()
    msg.header.stamp = time_from_seconds(stamp_s)
    msg.header.frame_id = frame_id
    msg.name = names
    msg.position = array.array('d', finite_array([values[n] for n in names], 'values', names))
    if rates is not None:
        if set(rates) != set(names):
            raise ValueError(f'rates must name the same outputs as values: {sorted(names)} != '
                             f'{sorted(rates)}')
        msg.velocity = array.array('d', finite_array([rates[n] for n in names], 'rates', names))
    return msg


def named_from_joint_state(msg: JointState, required: Sequence[str] = ()) -> NamedVector:
    """
    Stamp, values and rates of a ``sensor_msgs/JointState`` (the inverse of the above).

    Raises
    ------
    ValueError
        For a NaN or infinite value (naming the field and the output), duplicate or missing
        names, or arrays whose lengths do not match ``name``.

    """
    names = list(msg.name)
    if len(set(names)) != len(names):
        raise ValueError(f'JointState.name has duplicates: {names}')
    missing = [n for n in required if n not in names]
    if missing:
        raise ValueError(f'JointState lacks the outputs {missing} (has {names})')
    for field in ('position', 'velocity'):
        length = len(getattr(msg, field))
        if length not in (0, len(names)) or (field == 'position' and length != len(names)):
            raise ValueError(f'JointState.{field} has {length} entries for {len(names)} names')
    position = finite_array(msg.position, 'JointState.position', names)
    velocity = finite_array(msg.velocity, 'JointState.velocity', names)
    stamp_s = seconds_from_time(msg.header.stamp)
    return NamedVector(stamp_s, dict(zip(names, position.tolist())),
                       dict(zip(names, velocity.tolist())))


def vector_from_joint_state(msg: JointState, names: Sequence[str], topic: str) -> np.ndarray:
    """
    Return the ``position`` values of a JointState named exactly ``names``, checked.

    Raises
    ------
    ValueError
        Naming ``topic``: the names differ from the expected ones, the counts differ, or a
        value is not finite (naming the entry).

    """
    if len(msg.name) != len(names) or list(msg.name) != list(names):
        raise ValueError(f'{topic}: names {list(msg.name)} differ from the contract '
                         f'{list(names)}')
    values = np.array(msg.position, dtype=float)
    if values.size != len(names) or not np.all(np.isfinite(values)):
        try:
            named_from_joint_state(msg)  # raises, naming the field and the entry
        except ValueError as error:
            raise ValueError(f'{topic}: {error}') from None
        raise ValueError(f'{topic}: {values.size} values for {len(names)} names')
    return values
