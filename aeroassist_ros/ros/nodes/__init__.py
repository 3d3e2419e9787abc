# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS 2 nodes, one module each; none imports another.

- :mod:`.planner` -- ``trajectory_planner``: the guidance profiles and the planned path;
- :mod:`.inverse` -- ``inverse_simulation``: the controls of each step of the lockstep;
- :mod:`.dynamics` -- ``dynamics``: integrates the 6-DOF equations and owns sim time;
- :mod:`.recorder` -- ``recorder``: records topics into an MCAP bag
  (:mod:`aeroassist_ros.bags.writer`);
- :mod:`.player` -- ``player``: republishes a bag with its timing and QoS, and ``/clock``;
- :mod:`.demo` -- demonstration nodes (a talker, a toy lockstep plant and controller) used by the
  tests and the benchmarks.

What two nodes share lives beside them in :mod:`aeroassist_ros.ros` (:mod:`~aeroassist_ros.ros.
node`, :mod:`~aeroassist_ros.ros.problem`, :mod:`~aeroassist_ros.ros.convert` ...).
"""
