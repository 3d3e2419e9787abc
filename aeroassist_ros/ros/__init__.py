# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
ROS 2 layer of aeroassist_ros: thin rclpy nodes around the core, bags and run supervision.

Non-ROS work must not be implemented here; the numbers come from :mod:`aeroassist_ros.core`.

Modules:

- :mod:`.contract` -- the one table of the wire: topics, their types and QoS, the names of the
  named vectors.
- :mod:`.convert` -- the one door that converts core numbers to messages and back, a package
  split by kind: time, frames (body FRD to FLU, NED to ENU), named vectors, profiles, vehicle
  state and path, NavSatFix, status, fixed-layout CDR codecs.
- :mod:`.messages` -- the Python message class of a ROS type name.
- :mod:`.node` -- the base of the graph nodes (:class:`~.node.GraphNode`: start-up, parameters,
  counted publishers, status, exit codes); not a node itself.
- :mod:`.problem` -- the inverse problem the inverse and dynamics nodes run (from the scenario
  and the plan), shared by both.
- :mod:`.lockstep` -- the lockstep protocol between the node that owns sim time and its peers.
- :mod:`.runtime` -- process plumbing shared by the nodes (signals, matching waits, takes,
  parameters from Config classes).
- :mod:`.isolation` -- one run per ROS domain (lock files, domain claims).
- :mod:`.nodes` -- the executables, one module each (none imports another):
  ``trajectory_planner`` (:mod:`.nodes.planner`), ``inverse_simulation``
  (:mod:`.nodes.inverse`), ``dynamics`` (:mod:`.nodes.dynamics`), ``recorder``
  (:mod:`.nodes.recorder`), ``player`` (:mod:`.nodes.player`) and the demonstration nodes
  (:mod:`.nodes.demo`) used by the tests and the benchmarks.
- :mod:`.graph` -- the node graph of a run: :mod:`.graph.supervisor` starts node processes,
  checks readiness, relays logs, stops in order; :mod:`.graph.run` runs a scenario as a graph.

Bags are written and read without ROS by :mod:`aeroassist_ros.bags` (the MCAP writer, the reader,
message definitions and the node status record).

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
