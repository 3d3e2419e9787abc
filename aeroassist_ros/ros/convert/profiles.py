# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Sampled profiles ``{output: (t, values, rates)}`` <-> ``trajectory_msgs/JointTrajectory``.

``joint_names`` are the output names, one point per sample time with ``positions``,
``velocities`` and ``time_from_start`` (the sample time from the profile's origin, which is
``header.stamp``).
"""

from __future__ import annotations

import array
from collections.abc import Mapping
from typing import Any, NamedTuple

import numpy as np
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from .checks import finite_array
from .stamps import duration_from_seconds, seconds_from_duration, time_from_seconds

__all__ = ['ProfileSeries', 'joint_trajectory_from_profile', 'profile_from_joint_trajectory']


class ProfileSeries(NamedTuple):
    """Samples of one output: times from the profile's origin [s], values and rates (SI)."""

    t_s: np.ndarray
    values: np.ndarray
    rates: np.ndarray | None


def joint_trajectory_from_profile(profile: Mapping[str, Any], *, stamp_s: float = 0.0,
                                  frame_id: str = '') -> JointTrajectory:
    """
    ``trajectory_msgs/JointTrajectory`` of a sampled profile.

    Parameters
    ----------
    profile
        Output name (``angle_of_attack``, ``bank_angle``, ``speed``, ``thrust`` ...) ->
        ``(t_s, values, rates)``: sample times from the profile's origin [s], values and rates
        (SI), 1-D arrays of one length; ``rates`` may be None for every output (no velocities).
        All outputs share the same sample times (one trajectory point per time).
    stamp_s
        Sim time of the profile's origin [s] (``header.stamp``); ``time_from_start`` of a point
        is its sample time.
    frame_id
        ``header.frame_id``.

    """
    names = list(profile)
    if not names:
        raise ValueError('profile has no outputs')
    series = {n: tuple(profile[n]) for n in names}
    for name, entry in series.items():
        if len(entry) != 3:
            raise ValueError(f'profile[{name!r}] must be (t_s, values, rates), got {len(entry)} '
                             'items')
    t_s = finite_array(series[names[0]][0], f'profile[{names[0]!r}].t_s')
    if t_s.ndim != 1:
        raise ValueError(f'profile[{names[0]!r}].t_s must be 1-D, got shape {t_s.shape}')
    with_rates = [series[n][2] is not None for n in names]
    if any(with_rates) and not all(with_rates):
        raise ValueError('profile: give rates for every output or for none; missing for '
                         f'{[n for n, r in zip(names, with_rates) if not r]}')
    values = np.empty((len(names), t_s.size))
    rates = np.empty((len(names), t_s.size)) if with_rates[0] else None
    for i, name in enumerate(names):
        times, vals, rts = series[name]
        if not np.array_equal(np.asarray(times, dtype=float), t_s):
            raise ValueError(f'profile[{name!r}].t_s differs from the sample times of '
                             f'{names[0]!r}: all outputs must share one time grid')
        values[i] = finite_array(vals, f'profile[{name!r}].values', shape=t_s.shape)
        if rates is not None:
            rates[i] = finite_array(rts, f'profile[{name!r}].rates', shape=t_s.shape)
    msg = JointTrajectory()
    msg.header.stamp = time_from_seconds(stamp_s)
    msg.header.frame_id = frame_id
    msg.joint_names = names
    points = []
    for k in range(t_s.size):
        point = JointTrajectoryPoint()
        point.positions = array.array('d', values[:, k])
        if rates is not None:
            point.velocities = array.array('d', rates[:, k])
        point.time_from_start = duration_from_seconds(t_s[k])
        points.append(point)
    msg.points = points
    return msg


def profile_from_joint_trajectory(msg: JointTrajectory) -> dict[str, ProfileSeries]:
    """
    Extract the sampled profile of a ``trajectory_msgs/JointTrajectory`` (inverse of above).

    Raises
    ------
    ValueError
        For a NaN or infinite entry (naming the point, the field and the output), duplicate
        names, or points whose arrays do not match ``joint_names``.

    """
    names = list(msg.joint_names)
    if len(set(names)) != len(names):
        raise ValueError(f'JointTrajectory.joint_names has duplicates: {names}')
    n_points = len(msg.points)
    values = np.empty((len(names), n_points))
    has_rates = n_points > 0 and len(msg.points[0].velocities) > 0
    rates = np.empty((len(names), n_points)) if has_rates else None
    t_s = np.empty(n_points)
    for k, point in enumerate(msg.points):
        where = f'JointTrajectory.points[{k}]'
        if len(point.positions) != len(names):
            raise ValueError(f'{where}.positions has {len(point.positions)} entries for '
                             f'{len(names)} joint_names')
        values[:, k] = finite_array(point.positions, f'{where}.positions', names)
        if rates is not None:
            if len(point.velocities) != len(names):
                raise ValueError(f'{where}.velocities has {len(point.velocities)} entries for '
                                 f'{len(names)} joint_names')
            rates[:, k] = finite_array(point.velocities, f'{where}.velocities', names)
        elif len(point.velocities):
            raise ValueError(f'{where}.velocities is set but points[0].velocities is empty')
        t_s[k] = seconds_from_duration(point.time_from_start)
    return {name: ProfileSeries(t_s.copy(), values[i].copy(),
                                None if rates is None else rates[i].copy())
            for i, name in enumerate(names)}
