# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Configuration of the core.

- :mod:`.params` -- declared, validated values: every tunable value is a field of a frozen
  dataclass with its type, unit, range and default, read from YAML, ``--set`` and ROS
  parameters through the same declaration;
- :mod:`.resources` -- where the shipped configuration and data files are (source tree or
  install).
"""
