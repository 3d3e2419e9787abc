# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
A node's status <-> ``diagnostic_msgs/DiagnosticArray`` (one ``DiagnosticStatus`` per node).

The status record and its levels are :mod:`aeroassist_ros.bags.status` (no ROS, shared with the
analysis of bags). Values are sent as text: floats with 17 significant digits, so they read
back exactly.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import numpy as np

from .stamps import time_from_seconds
from ...bags.status import NodeStatus, STATUS_LEVELS, statuses_of_diagnostic_array

__all__ = ['STATUS_LEVELS', 'NodeStatus', 'diagnostic_array_from_status',
           'status_from_diagnostic_array']


def _status_text(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, (float, np.floating)):
        return format(float(value), '.17g')
    return str(value)


def diagnostic_array_from_status(name: str, level: str, message: str,
                                 values: Mapping[str, Any] | None = None, *, stamp_s: float,
                                 hardware_id: str = 'aeroassist_ros') -> DiagnosticArray:
    """
    ``diagnostic_msgs/DiagnosticArray`` holding one node's status.

    Parameters
    ----------
    name
        The node's name (``DiagnosticStatus.name``).
    level
        ``OK``, ``WARN``, ``ERROR`` or ``STALE``.
    message
        One line saying what the node is doing or what went wrong.
    values
        Named values (numbers in SI, strings, booleans), sent as text.
    stamp_s
        Sim time of the status [s] (``header.stamp``).
    hardware_id
        ``DiagnosticStatus.hardware_id``.

    """
    if level not in STATUS_LEVELS:
        raise ValueError(f'status level {level!r} is not one of {", ".join(STATUS_LEVELS)}')
    status = DiagnosticStatus(name=name, message=message, hardware_id=hardware_id,
                              level=bytes([STATUS_LEVELS[level]]))
    status.values = [KeyValue(key=str(k), value=_status_text(v))
                     for k, v in (values or {}).items()]
    msg = DiagnosticArray(status=[status])
    msg.header.stamp = time_from_seconds(stamp_s)
    return msg


def status_from_diagnostic_array(msg: Any) -> list[NodeStatus]:
    """
    Extract the statuses of a ``diagnostic_msgs/DiagnosticArray`` (inverse of the above).

    Also accepts the decoded messages of bag readers (whose ``level`` is an int).
    """
    return statuses_of_diagnostic_array(msg)
