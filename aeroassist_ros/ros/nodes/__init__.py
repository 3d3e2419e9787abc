# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The ROS 2 nodes (one module each; none imports another): trajectory planner, inverse simulation, dynamics, recorder, player and the demonstration nodes."""
