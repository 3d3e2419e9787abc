# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The inverse problem a graph node runs, from its scenario and the plan on ``guidance/profile``.

Shared by the ``inverse_simulation`` and ``dynamics`` nodes (a node does not import another):
both build the same problem, through the core functions the core-only run uses
(:func:`aeroassist_ros.core.mission.optimal.pass_problem` for an optimal scenario), so the
graph's numbers are the core's.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from . import convert
from .contract import plan_from_joints
from .node import GraphNode
from ..core.inverse.config import InverseConfig
from ..core.mission.optimal import pass_problem

__all__ = ['GraphProblem', 'graph_problem', 'plan_of_profile']


@dataclasses.dataclass(frozen=True)
class GraphProblem:
    """The inverse problem a graph node runs, and where its sim time 0 is."""

    #: The declared problem (for an optimal scenario: the plan's window, as the core builds it).
    config: InverseConfig
    #: Samples of the outputs whose law is ``profile`` (None when there are none).
    profiles: dict[str, tuple[np.ndarray, np.ndarray]] | None
    #: Time of sim time 0 on the scenario's own axis [s] (optimal: the window start).
    time_offset_s: float = 0.0
    #: The plan's profile arrays (plan keys) of an optimal scenario (None otherwise).
    plan: dict[str, np.ndarray] | None = None


def plan_of_profile(msg: Any) -> dict[str, np.ndarray]:
    """Rebuild the planner's profile arrays (plan keys) from an optimal ``guidance/profile``."""
    series = convert.profile_from_joint_trajectory(msg)
    return plan_from_joints({joint: s.values for joint, s in series.items()})


def graph_problem(gn: GraphNode, scenario: Any, timeout_s: float) -> GraphProblem | None:
    """
    Build the problem of a scenario for the inverse and dynamics nodes (None on a stop).

    Inverse scenarios: their declared problem (waiting up to ``timeout_s`` [s] for
    ``guidance/profile`` only when an output follows a ``profile`` law). Optimal scenarios: the
    planner's profiles from ``guidance/profile``, then the pass's window, problem and profile
    samples by :func:`aeroassist_ros.core.mission.optimal.pass_problem`, as
    :func:`aeroassist_ros.core.mission.optimal.run_optimal_scenario` builds them.
    """
    if scenario.kind == 'inverse':
        config = scenario.config.inverse
        laws = [n for n in config.outputs.active() if n != 'roll_rate_law'
                and getattr(config.outputs, n).law == 'profile']
        if not laws:
            return GraphProblem(config, None)
        msg = gn.wait_latched('guidance/profile', timeout_s, f'the profiles of {laws}')
        if msg is None:
            return None
        series = convert.profile_from_joint_trajectory(msg)
        missing = [n for n in laws if n not in series]
        if missing:
            raise ValueError(f'guidance/profile lacks {missing} (has {list(series)})')
        return GraphProblem(config, {n: (s.t_s, s.values) for n, s in series.items()})
    msg = gn.wait_latched('guidance/profile', timeout_s, 'the plan of trajectory_planner')
    if msg is None:
        return None
    plan = plan_of_profile(msg)
    config, profiles, start = pass_problem(scenario.config.inverse, plan)
    return GraphProblem(config, profiles, start, plan)
