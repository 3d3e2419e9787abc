# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Time at the boundary: float seconds, message stamps and durations, integer nanoseconds, clock.

The core uses float seconds; messages use ``builtin_interfaces/Time`` and ``Duration`` (int32
seconds plus uint32 nanoseconds) and ``rosgraph_msgs/Clock``; bags use integer nanoseconds.

:func:`nanoseconds_from_seconds` rounds to the nearest nanosecond; a float second count is exact
to the nanosecond only while ``|t| < 2**53 ns`` (about 104 days), which holds for simulation
time starting at zero.
"""

from __future__ import annotations

import math

from builtin_interfaces.msg import Duration, Time
from rosgraph_msgs.msg import Clock

from .checks import finite_scalar

__all__ = ['NS_PER_S', 'nanoseconds_from_seconds', 'seconds_from_nanoseconds',
           'split_nanoseconds', 'time_from_seconds', 'seconds_from_time',
           'time_from_nanoseconds', 'nanoseconds_from_time', 'duration_from_seconds',
           'seconds_from_duration', 'clock_from_seconds']

#: Nanoseconds per second.
NS_PER_S = 1_000_000_000

_INT32_MIN, _INT32_MAX = -2**31, 2**31 - 1


def nanoseconds_from_seconds(t_s: float) -> int:
    """
    Integer nanoseconds nearest to ``t_s`` seconds (bags and stamps use integer ns).

    Raises
    ------
    ValueError
        If ``t_s`` is NaN or infinite.

    """
    t = finite_scalar(t_s, 'time [s]')
    whole = math.floor(t)
    nsec = round((t - whole) * NS_PER_S)  # t - floor(t) is exact in binary floating point
    return whole * NS_PER_S + nsec


def seconds_from_nanoseconds(t_ns: int) -> float:
    """Float seconds of an integer nanosecond count."""
    whole, nsec = divmod(int(t_ns), NS_PER_S)
    return whole + nsec * 1e-9


def split_nanoseconds(t_ns: int, what: str) -> tuple[int, int]:
    """
    ``(sec, nanosec)`` of a nanosecond count, nanosec in [0, 1e9), as builtin_interfaces holds.

    Raises
    ------
    ValueError
        Naming ``what``, when the seconds do not fit an int32.

    """
    whole, nsec = divmod(int(t_ns), NS_PER_S)
    if not _INT32_MIN <= whole <= _INT32_MAX:
        raise ValueError(f'{what} {seconds_from_nanoseconds(t_ns)!r} s does not fit the int32 '
                         'seconds of builtin_interfaces')
    return whole, nsec


def time_from_nanoseconds(t_ns: int) -> Time:
    """``builtin_interfaces/Time`` of an integer nanosecond count (nanosec in [0, 1e9))."""
    sec, nanosec = split_nanoseconds(t_ns, 'time')
    return Time(sec=sec, nanosec=nanosec)


def time_from_seconds(t_s: float) -> Time:
    """``builtin_interfaces/Time`` nearest to ``t_s`` seconds."""
    return time_from_nanoseconds(nanoseconds_from_seconds(t_s))


def nanoseconds_from_time(stamp: Time) -> int:
    """Integer nanoseconds of a ``builtin_interfaces/Time``."""
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def seconds_from_time(stamp: Time) -> float:
    """Float seconds of a ``builtin_interfaces/Time``."""
    return seconds_from_nanoseconds(nanoseconds_from_time(stamp))


def duration_from_seconds(t_s: float) -> Duration:
    """``builtin_interfaces/Duration`` nearest to ``t_s`` seconds (negative allowed)."""
    sec, nanosec = split_nanoseconds(nanoseconds_from_seconds(t_s), 'duration')
    return Duration(sec=sec, nanosec=nanosec)


def seconds_from_duration(duration: Duration) -> float:
    """Float seconds of a ``builtin_interfaces/Duration``."""
    return seconds_from_nanoseconds(int(duration.sec) * NS_PER_S + int(duration.nanosec))


def clock_from_seconds(t_s: float) -> Clock:
    """``rosgraph_msgs/Clock`` at sim time ``t_s`` seconds."""
    return Clock(clock=time_from_seconds(t_s))
