# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Node status records: the levels of ``diagnostic_msgs/DiagnosticStatus`` and one node's status.

The one definition of a status, shared by the ROS boundary
(:func:`aeroassist_ros.ros.convert.diagnostic_array_from_status` and its inverse) and by the
analysis of bags (:func:`aeroassist_ros.bags.histories.read_graph_bag`).
:func:`statuses_of_diagnostic_array` reads a ``DiagnosticArray`` by its fields only, so it takes
an rclpy message as well as a message decoded from a bag; nothing here imports ROS.
"""

from __future__ import annotations

import dataclasses
from typing import Any

__all__ = ['STATUS_LEVELS', 'NodeStatus', 'level_name', 'statuses_of_diagnostic_array']

#: Level names of ``diagnostic_msgs/DiagnosticStatus`` and their values.
STATUS_LEVELS = {'OK': 0, 'WARN': 1, 'ERROR': 2, 'STALE': 3}
_LEVEL_NAMES = {value: name for name, value in STATUS_LEVELS.items()}


@dataclasses.dataclass(frozen=True)
class NodeStatus:
    """One node's status: sim time [s], name, level name, message and named values (text)."""

    stamp_s: float
    name: str
    level: str
    message: str
    values: dict[str, str]
    #: Wall-clock publication time [ns] (a bag's publish time; 0 when unknown).
    sent_ns: int = 0


def level_name(level: Any) -> str:
    """
    Name of a status level: ``OK``, ``WARN``, ``ERROR``, ``STALE``, or the number as text.

    ``level`` is the field of a ``DiagnosticStatus``: one byte (rclpy) or an int (bag readers).
    """
    number = level[0] if isinstance(level, (bytes, bytearray)) else int(level)
    return _LEVEL_NAMES.get(number, str(number))


def statuses_of_diagnostic_array(msg: Any, sent_ns: int = 0) -> list[NodeStatus]:
    """
    Return the statuses of a ``diagnostic_msgs/DiagnosticArray``, stamped by its header [s].

    ``sent_ns`` is the wall-clock publication time given to each (a bag's publish time).
    """
    stamp_s = int(msg.header.stamp.sec) + int(msg.header.stamp.nanosec) * 1e-9
    return [NodeStatus(stamp_s, str(status.name), level_name(status.level), str(status.message),
                       {str(kv.key): str(kv.value) for kv in status.values}, sent_ns)
            for status in msg.status]
