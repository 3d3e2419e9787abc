# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The planning action ``aeroassist_msgs/action/PlanPlaneChange`` <-> the core planner's values.

A goal becomes a :class:`PlanRequest` (Delta i_f in degrees, the vehicle, and the dotted
overrides of :class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangeConfig` for
the settings the goal gives; 0 or "" keeps the configured value); an IPOPT iteration
(:class:`~aeroassist_ros.core.planner.solve.IterationReport`) becomes a feedback message; the
planner's summary (``PlaneChangeResult.summary()``, the keys of ``summary.json``) becomes an
``aeroassist_msgs/PlanSummary`` (SI: radians, W/m^2), and the plan's profile the
``trajectory_msgs/JointTrajectory`` of ``guidance/profile`` (:func:`plan_profile`); a re-plan of
the closed loop is one too, with its id and the sim time from which it holds
(:func:`replan_trajectory`).
"""

from __future__ import annotations

import array
from collections.abc import Mapping
import dataclasses
import math
from typing import Any

from aeroassist_msgs.action import PlanPlaneChange
from aeroassist_msgs.msg import PlanSummary
import numpy as np
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from .profiles import joint_trajectory_from_profile, profile_from_joint_trajectory
from .stamps import seconds_from_time, time_from_seconds
from ..contract import plan_from_joints, PLAN_ID_JOINT, plan_to_joints

__all__ = ['PlanRequest', 'plan_request_from_goal', 'plan_feedback',
           'plan_summary_from_summary', 'plan_profile', 'plan_trajectory', 'plan_result',
           'replan_trajectory', 'replan_of_trajectory']

#: Largest Delta i_f a goal may ask for [rad] (the planner's range is (0, 90) deg).
MAX_DELTA_I_RAD = math.pi / 2.0


@dataclasses.dataclass(frozen=True)
class PlanRequest:
    """
    A goal of ``plan_plane_change`` in the core's terms.

    Attributes
    ----------
    delta_i_deg
        Target inclination change Delta i_f [deg].
    vehicle
        Vehicle name (``config/vehicles/<name>.yaml``) or path; "" for the node's vehicle.
    changes
        Dotted overrides of the planner configuration for the settings the goal gives
        (``transcription.intervals``, ``ipopt.max_iterations``, ``guess.starts``,
        ``heat_rate_limit_W_cm2``, ``wall_temperature_limit_K``); empty when it keeps them all.

    """

    delta_i_deg: float
    vehicle: str = ''
    changes: dict[str, Any] = dataclasses.field(default_factory=dict)


def plan_request_from_goal(goal: Any) -> PlanRequest:
    """
    Read a ``PlanPlaneChange.Goal`` into a :class:`PlanRequest`.

    Raises
    ------
    ValueError
        Naming the goal field and why: ``delta_i_final`` not in (0, pi/2) rad or not finite,
        a negative or non-finite limit.

    """
    delta_i = float(goal.delta_i_final)
    if not (math.isfinite(delta_i) and 0.0 < delta_i < MAX_DELTA_I_RAD):
        raise ValueError(f'goal delta_i_final: {delta_i!r} rad must lie in (0, '
                         f'{MAX_DELTA_I_RAD:.6g}) rad, i.e. (0, 90) deg')
    changes: dict[str, Any] = {}
    for field, key in (('intervals', 'transcription.intervals'),
                       ('max_iterations', 'ipopt.max_iterations'), ('starts', 'guess.starts')):
        count = int(getattr(goal, field))
        if count:
            changes[key] = count
    for field, key, scale in (('heat_rate_limit', 'heat_rate_limit_W_cm2', 1e-4),
                              ('wall_temperature_limit', 'wall_temperature_limit_K', 1.0)):
        value = float(getattr(goal, field))
        if not (math.isfinite(value) and value >= 0.0):
            raise ValueError(f"goal {field}: {value!r} must be >= 0 (0: the vehicle's limit)")
        if value:
            changes[key] = value * scale
    return PlanRequest(math.degrees(delta_i), str(goal.vehicle).strip(), changes)


def plan_feedback(solve: int, stage: str, iteration: int, objective: float,
                  constraint_violation: float,
                  dual_infeasibility: float = math.nan) -> Any:
    """
    ``PlanPlaneChange.Feedback`` of one IPOPT iteration.

    ``solve`` counts the solves of the plan from 0, ``stage`` is the solve's name (``start:
    <guess>``, ``final mesh``, ``coast refinement <k>``, ``mesh <n>``, ``unregularized``),
    ``objective`` the objective in the problem's units, ``constraint_violation`` the largest
    scaled constraint violation; ``dual_infeasibility`` NaN when not reported.
    """
    feedback = PlanPlaneChange.Feedback()
    feedback.solve = int(solve)
    feedback.stage = str(stage)
    feedback.iteration = int(iteration)
    feedback.objective = float(objective)
    feedback.constraint_violation = float(constraint_violation)
    feedback.dual_infeasibility = float(dual_infeasibility)
    return feedback


def _get(mapping: Any, *keys: str, default: float = math.nan) -> Any:
    """``mapping[k1][k2]...``, or ``default`` where a level is missing or None."""
    value = mapping
    for key in keys:
        if not isinstance(value, Mapping) or value.get(key) is None:
            return default
        value = value[key]
    return value


def plan_summary_from_summary(summary: Mapping[str, Any]) -> PlanSummary:
    """
    ``aeroassist_msgs/PlanSummary`` of a planner summary (``PlaneChangeResult.summary()``).

    Degrees become radians and W/cm^2 W/m^2; the final orbit is NaN when the plan was not
    re-integrated.
    """
    msg = PlanSummary()
    msg.delta_i_target = math.radians(float(summary['delta_i_target_deg']))
    msg.delta_i_final = math.radians(float(summary['delta_i_final_deg']))
    msg.propellant_fraction = float(summary['propellant_fraction'])
    msg.propulsive_propellant_fraction = float(_get(summary, 'propulsive_comparison',
                                                    'propellant_fraction'))
    msg.final_mass = float(summary['final_mass_kg'])
    msg.max_heat_rate = float(summary['max_heat_rate_W_cm2']) * 1e4
    msg.max_wall_temperature = float(summary['max_wall_temperature_K'])
    msg.heat_rate_limit = float(summary['heat_rate_limit_W_cm2']) * 1e4
    msg.wall_temperature_limit = float(summary['wall_temperature_limit_K'])
    msg.min_altitude = float(summary['min_altitude_m'])
    msg.interface_entry_time = float(_get(summary, 'timeline_s', 'interface_entry'))
    msg.interface_exit_time = float(_get(summary, 'timeline_s', 'interface_exit'))
    msg.circularization_time = float(_get(summary, 'timeline_s', 'circularization'))
    msg.final_orbit_radius = float(_get(summary, 'final_orbit', 'radius_m'))
    msg.final_orbit_eccentricity = float(_get(summary, 'final_orbit', 'eccentricity'))
    msg.final_orbit_inclination = math.radians(float(_get(summary, 'final_orbit',
                                                          'inclination_deg')))
    msg.solver_status = str(_get(summary, 'ipopt', 'status', default=''))  # type: ignore[arg-type]
    msg.iterations = int(_get(summary, 'ipopt', 'iterations', default=0))
    msg.constraint_violation = float(_get(summary, 'ipopt', 'constraint_violation'))
    msg.solve_time = float(summary.get('solve_time_s', math.nan))
    return msg


def plan_profile(profiles: Mapping[str, np.ndarray]
                 ) -> dict[str, tuple[np.ndarray, np.ndarray, None]]:
    """
    Select the planner profiles published on ``guidance/profile``: joint -> (t [s], values).

    The joints of :data:`~aeroassist_ros.ros.contract.PLAN_JOINTS` (SI), on the plan's time
    axis ``time_s`` (0 at the deorbit impulse).
    """
    t = np.asarray(profiles['time_s'], dtype=float)
    return {joint: (t, values, None) for joint, values in plan_to_joints(profiles).items()}


def plan_trajectory(profiles: Mapping[str, np.ndarray], stamp_s: float = 0.0) -> Any:
    """``trajectory_msgs/JointTrajectory`` of a plan's profiles (the ``guidance/profile`` one)."""
    return joint_trajectory_from_profile(plan_profile(profiles), stamp_s=stamp_s)


def plan_result(success: bool, message: str, summary: Mapping[str, Any] | None = None,
                profiles: Mapping[str, np.ndarray] | None = None) -> Any:
    """``PlanPlaneChange.Result``: the outcome, and the summary and profile of a plan if any."""
    result = PlanPlaneChange.Result()
    result.success = bool(success)
    result.message = str(message)
    if summary is not None:
        result.summary = plan_summary_from_summary(summary)
    if profiles is not None:
        result.profile = plan_trajectory(profiles)
    return result


def replan_trajectory(plan_id: int, valid_from_s: float,
                      profiles: Mapping[str, np.ndarray] | None) -> Any:
    """
    ``guidance/profile`` of a closed-loop re-plan: its plan id, from when it holds, its pass.

    The joints of :func:`plan_profile` (the re-plan's profiles, the pass from its switch on,
    on the plan's time axis) plus :data:`~aeroassist_ros.ros.contract.PLAN_ID_JOINT` (the id at
    every point); ``header.stamp`` is the sim time from which it is flown (``valid_from_s``
    [s]). A re-plan that failed (``profiles`` None: the plan flown is kept) has the id joint
    alone, one point.
    """
    if profiles is None:
        msg = JointTrajectory()
        msg.header.stamp = time_from_seconds(valid_from_s)
        msg.joint_names = [PLAN_ID_JOINT]
        point = JointTrajectoryPoint()
        point.positions = array.array('d', [float(plan_id)])
        msg.points = [point]
        return msg
    profile: dict[str, Any] = dict(plan_profile(profiles))
    t = np.asarray(profiles['time_s'], dtype=float)
    profile[PLAN_ID_JOINT] = (t, np.full(t.size, float(plan_id)), None)
    return joint_trajectory_from_profile(profile, stamp_s=valid_from_s)


def replan_of_trajectory(msg: Any) -> tuple[int, float, dict[str, np.ndarray] | None]:
    """
    ``(plan id, valid from [s], plan profiles or None)`` of a ``guidance/profile`` message.

    The open-loop plan (no id joint) is plan 0; a failed re-plan has no profiles.
    """
    series = profile_from_joint_trajectory(msg)
    valid_from = seconds_from_time(msg.header.stamp)
    if PLAN_ID_JOINT not in series:
        return 0, valid_from, plan_from_joints({j: s.values for j, s in series.items()})
    plan_id = int(series[PLAN_ID_JOINT].values[0])
    joints = {j: s.values for j, s in series.items() if j != PLAN_ID_JOINT}
    return plan_id, valid_from, plan_from_joints(joints) if joints else None
