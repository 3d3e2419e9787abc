# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Bags without ROS: MCAP bags in the rosbag2 layout, written and read without rclpy.

- :mod:`.writer` -- :class:`~.writer.BagWriter`, the MCAP writer (rosbag2 layout, crash safety,
  full disks), and :func:`~.writer.repair_bag`; the ``recorder`` node feeds it.
- :mod:`.reader` -- :class:`~.reader.BagReader`, reading bags written by rosbag2 or the recorder,
  decoded from the definitions stored in them.
- :mod:`.definitions` -- message definitions and type hashes as rosbag2 stores them (from the
  interface files of the ament index; no message package imported).
- :mod:`.status` -- the node status record and its levels, shared by the ROS boundary and the
  analysis of bags.
- :mod:`.histories` -- a bag of the node graph read into the histories of a core-only run
  (:func:`~.histories.read_graph_bag`: the graph run's summary and the analysis use it).

Nothing here imports rclpy or a message package: the ROS layer (:mod:`aeroassist_ros.ros`)
imports this package, never the reverse.
"""
