# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Bags without ROS: reading MCAP bags written by rosbag2 or the recorder (:mod:`.reader`)."""
