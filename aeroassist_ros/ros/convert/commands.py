# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
What the inverse simulation commanded: ``aeroassist_msgs/GuidanceCommands`` (guidance/commands).

One message per answered step, stamped t_k, frame ``base_link``: the c.g.-level commands
(angle of attack, sideslip, bank angle [rad], thrust [N], inertial body rates p, q, r [rad/s,
body FRD]), the imposed output laws at t_k (``desired_names[i]`` has the desired value
``desired[i]``, SI; the names are the engine's law names and ``roll_rate_law``), the step's
cost [1], Newton iterations and largest residual, and the limits hit (``saturated_<limit>``).
The names of the laws are fixed for a run, so the codec keeps the message's constant bytes and
packs the numbers into them.
"""

from __future__ import annotations

from collections.abc import Sequence
import math
import struct
from typing import Any

from aeroassist_msgs.msg import GuidanceCommands
import numpy as np

from .codec import serialize_plain_cdr, STAMP_SENTINEL
from .frames import BODY_FRAME
from .stamps import split_nanoseconds

__all__ = ['COMMAND_FIELDS', 'SATURATION_FIELDS', 'GuidanceCommandsCodec',
           'guidance_commands_codec']

_TYPES = GuidanceCommands.get_fields_and_field_types()
#: The scalar float64 fields before ``desired_names``: the c.g.-level commands, in order.
COMMAND_FIELDS = tuple(name for name in list(_TYPES)[:list(_TYPES).index('desired_names')]
                       if _TYPES[name] == 'double')
#: The limit flags, in order (``saturated_<limit>``).
SATURATION_FIELDS = tuple(name for name, kind in _TYPES.items() if kind == 'boolean')
_STAMP = struct.Struct('<iI')
#: newton_iterations (uint32), padding to 8 bytes, residual (float64), the limit flags.
_TAIL = struct.Struct(f'<I4xd{len(SATURATION_FIELDS)}?')


class GuidanceCommandsCodec:
    """
    Serializer of ``GuidanceCommands`` for the laws ``desired_names`` (fixed for a run).

    Parameters
    ----------
    desired_names
        Names of the imposed laws, in the order of their desired values.

    Raises
    ------
    ValueError
        If the message's layout is not the one this codec packs (a changed definition).

    """

    def __init__(self, desired_names: Sequence[str]) -> None:
        self.desired_names = tuple(desired_names)
        n = len(self.desired_names)
        commands = 1.0 + np.arange(len(COMMAND_FIELDS)) * 2.0**-20 + math.pi * 1e-3
        desired = 2.0 + np.arange(n + 1) * 2.0**-20 + math.pi * 1e-3  # the laws, then cost
        iterations, residual = 0x5E3779B9, 3.0 + math.pi * 1e-3
        flags = [i % 3 != 1 for i in range(len(SATURATION_FIELDS))]
        msg = self.message(commands, desired[:n], float(desired[n]), iterations, residual,
                           flags)
        msg.header.stamp.sec, msg.header.stamp.nanosec = STAMP_SENTINEL
        data = serialize_plain_cdr(msg)
        stamp = _STAMP.pack(*STAMP_SENTINEL)
        first, second = commands.tobytes(), desired.tobytes()
        tail = _TAIL.pack(iterations, residual, *flags)
        c_at, d_at = data.find(first), data.find(second)
        if (data.find(stamp) != 4 or c_at < 12 or d_at < c_at + len(first)
                or data.count(first) != 1 or data.count(second) != 1
                or data[d_at + len(second):] != tail):
            raise ValueError('aeroassist_msgs/GuidanceCommands: not the layout of '
                             'GuidanceCommandsCodec (commands, laws and cost contiguous, then '
                             'iterations, residual and flags)')
        self.length = len(data)
        self._head = data[:4]
        self._middle = data[12:c_at]
        self._between = data[c_at + len(first):d_at]
        self._commands = struct.Struct(f'<{len(COMMAND_FIELDS)}d')
        self._laws = struct.Struct(f'<{n + 1}d')

    def message(self, commands: Any, desired: Any, cost: float, iterations: int,
                residual: float, saturated: Sequence[bool]) -> GuidanceCommands:
        """Build the message object (unstamped) of the values :meth:`encode` takes."""
        msg = GuidanceCommands()
        msg.header.frame_id = BODY_FRAME
        for name, value in zip(COMMAND_FIELDS, np.asarray(commands, dtype=float).tolist()):
            setattr(msg, name, value)
        msg.desired_names = list(self.desired_names)
        msg.desired = [float(v) for v in desired]
        msg.cost = float(cost)
        msg.newton_iterations = int(iterations)
        msg.residual = float(residual)
        for name, flag in zip(SATURATION_FIELDS, saturated):
            setattr(msg, name, bool(flag))
        return msg

    def encode(self, t_ns: int, commands: Any, desired: Any, cost: float, iterations: int,
               residual: float, saturated: Sequence[bool]) -> bytes:
        """
        Serialize the commands of the step at ``t_ns`` [ns].

        ``commands``: the values of :data:`COMMAND_FIELDS` (rad, N, rad/s); ``desired``: one
        value per law (SI); ``cost`` [1]; ``iterations``: Newton iterations; ``residual``: the
        largest residual (SI of each condition); ``saturated``: one flag per
        :data:`SATURATION_FIELDS`.
        """
        sec, nanosec = split_nanoseconds(t_ns, 'stamp')
        try:
            return b''.join((self._head, _STAMP.pack(sec, nanosec), self._middle,
                             self._commands.pack(*commands), self._between,
                             self._laws.pack(*desired, cost),
                             _TAIL.pack(int(iterations), float(residual),
                                        *(bool(f) for f in saturated))))
        except struct.error:
            raise ValueError(f'GuidanceCommands: {len(commands)} commands, {len(desired)} laws '
                             f'and {len(saturated)} flags (expected {len(COMMAND_FIELDS)}, '
                             f'{len(self.desired_names)} and {len(SATURATION_FIELDS)})') from None


def guidance_commands_codec(desired_names: Sequence[str]) -> GuidanceCommandsCodec:
    """Codec of ``aeroassist_msgs/GuidanceCommands`` (see :class:`GuidanceCommandsCodec`)."""
    return GuidanceCommandsCodec(desired_names)
