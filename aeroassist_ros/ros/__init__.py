# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 layer of aeroassist_ros: thin rclpy nodes around the core, bags and run supervision.

Non-ROS work must not be implemented here; the numbers come from :mod:`aeroassist_ros.core`.

Modules:

- :mod:`.convert` -- the one module that converts core numbers to messages and back: time
  (float seconds, builtin_interfaces/Time, integer nanoseconds), named vectors, profiles,
  vehicle state, and the frame changes at the boundary (body FRD to FLU, NED to ENU).
- :mod:`.recorder` -- writes MCAP bags the way rosbag2's MCAP storage does (library and node).
- :mod:`.player` -- republishes a bag with its original timing and QoS, and ``/clock``.
- :mod:`.lockstep` -- the lockstep protocol between the node that owns sim time and its peers.
- :mod:`.supervisor` -- starts node processes, checks readiness, relays logs, stops in order.
- :mod:`.runtime` -- process plumbing shared by the nodes (signals, matching waits, takes).
- :mod:`.demo` -- small demonstration nodes (a talker, a toy lockstep plant and controller) used
  by the tests and the benchmarks.

Bags are read without ROS by :mod:`aeroassist_ros.bags.reader`.

:func:`ros_environment` gives a process what rclpy needs from the interpreter's own prefix
(the virtual environment holding the ROS 2 wheels is an ament prefix), so the executables work
without a sourced set-up file or a variable exported by hand.
"""

from __future__ import annotations

from collections.abc import MutableMapping
import os
from pathlib import Path
import sys

__all__ = ['ros_environment']


def ros_environment(environ: MutableMapping[str, str] | None = None,
                    prefix: str | None = None) -> dict[str, str]:
    """
    Put this interpreter's prefix first on ``AMENT_PREFIX_PATH`` when it is an ament prefix.

    rcl finds the RMW implementation and the message type support through the ament index
    (``<prefix>/share/ament_index``) of every prefix on ``AMENT_PREFIX_PATH``. A virtual
    environment with the ROS 2 wheels is such a prefix; it goes first so that its libraries,
    the ones its rclpy was built with, are found before those of a sourced ROS installation
    (kept after it). Nothing changes for an interpreter whose prefix has no ament index.

    Parameters
    ----------
    environ
        The environment to update (default ``os.environ``, which the C libraries and child
        processes see).
    prefix
        The prefix (default ``sys.prefix``).

    Returns
    -------
    dict
        The variables set (empty when nothing was needed).

    """
    environ = os.environ if environ is None else environ
    prefix = sys.prefix if prefix is None else prefix
    if not (Path(prefix) / 'share' / 'ament_index').is_dir():
        return {}
    paths = [p for p in environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    if paths and Path(paths[0]).resolve() == Path(prefix).resolve():
        return {}
    rest = [p for p in paths if Path(p).resolve() != Path(prefix).resolve()]
    changed = {'AMENT_PREFIX_PATH': os.pathsep.join([prefix, *rest])}
    environ.update(changed)
    return changed
