# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Aeroassisted orbit plane change: planning, inverse simulation and 6-DOF dynamics.

The Python API is :mod:`aeroassist_ros.api`; its functions and result classes are also
attributes of this package, imported on first use (``import aeroassist_ros`` stays light)::

    from aeroassist_ros import plan, run

Layers (docs/architecture.md): :mod:`aeroassist_ros.core` is pure Python (numpy, scipy,
casadi) and never imports ROS; :mod:`aeroassist_ros.bags` reads and writes MCAP bags without
ROS; :mod:`aeroassist_ros.analysis` draws figures and reports without ROS;
:mod:`aeroassist_ros.api` sits on those three; :mod:`aeroassist_ros.ros` holds the thin rclpy
nodes.
"""

from typing import Any

__version__ = '0.1.0'

#: Names of :mod:`aeroassist_ros.api` available here (imported on first use).
API_NAMES = ('AnalysisError', 'Campaign', 'ConfigError', 'InverseError', 'Plan',
             'PlaneChangeUnreachable', 'PlannerError', 'Run', 'campaign', 'change_scenario',
             'change_vehicle', 'list_scenarios', 'load_campaign', 'load_plan', 'load_run',
             'load_scenario', 'load_vehicle', 'plan', 'planner_settings', 'run', 'sweep')


def __getattr__(name: str) -> Any:
    """Return a name of the Python API, importing :mod:`aeroassist_ros.api` on first use."""
    if name in API_NAMES:
        from . import api
        return getattr(api, name)
    raise AttributeError(f'module {__name__!r} has no attribute {name!r}')


def __dir__() -> list[str]:
    """List the package's names, those of the API included."""
    return sorted([*globals(), *API_NAMES])
