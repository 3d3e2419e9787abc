# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ``trajectory_planner`` node: publishes the desired laws of the scenario once, latched.

For an ``optimal`` scenario it solves the plane change through the core
(:class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangePlanner`, as
``run_optimal_scenario`` does), checks its inverse-simulation window, and publishes the planned
profiles (alpha, sigma, thrust, V and the c.g. state, :data:`.contract.PLAN_JOINTS`, on the
plan's time axis) and the planned c.g. path; the inverse simulation and the dynamics derive
their problem from the profile message. For the declared inverse problems (cases 1 to 3) it
publishes the prescribed output laws, sampled every ``profile_sample_period_s`` with their
exact rates. Both are transient local, so a subscriber that starts later (the inverse
simulation, a recorder, RViz) still gets them. Then it stays up, reporting its status, until it
is stopped. This is ``mode: run`` (the default, what a graph run starts).

Closed loop (an optimal scenario with ``guidance.replan_period_s`` > 0): after the plan it
reads ``state/vector`` and, at each re-plan step of the schedule the core-only run follows
(:mod:`aeroassist_ros.core.mission.closed_loop`), re-plans the rest of the pass from that
state and publishes the re-plan on ``guidance/profile`` with its ``plan_id`` joint, stamped with
the sim time from which it is flown (a failed re-plan: the id alone, the plan flown is kept; the
status says so, WARN). In lockstep the inverse simulation holds its reply to that step until
the re-plan came, so sim time waits for the solve and the run is the core-only run bit for
bit. Its status carries ``replan_summary`` (every attempt: id, time, IPOPT status, iterations,
solve time). A real-time variant (the plan applied after its solve latency) is not built.

With ``mode: serve`` it publishes nothing of a scenario and instead serves the planning action
``plan_plane_change`` (aeroassist_msgs/action/PlanPlaneChange,
:class:`~aeroassist_ros.ros.plan_action.PlanActionServer`) until it is stopped, publishing the
plan of each goal that succeeded on ``guidance/profile`` and ``guidance/path`` (latched, the
last one served), as a run publishes its plan: the planner
settings of an optimal scenario (its ``planner`` section), or of
``config/planner/plane_change.yaml`` for the others, with the scenario's vehicle and atmosphere,
are what a goal's 0 and "" keep. For use outside a run: ``ros2 run aeroassist_ros
trajectory_planner --ros-args -p mode:=serve -p recorder_subscribers:=0``, then ``ros2 action
send_goal /plan_plane_change aeroassist_msgs/action/PlanPlaneChange "{delta_i_final: 0.1745}"
--feedback``.

Topics (see :mod:`.contract`):
subscribes ``state/vector`` (closed loop only);
publishes ``guidance/profile`` (trajectory_msgs/JointTrajectory: ``joint_names`` are
output names, ``positions`` values in SI, ``velocities`` rates, ``time_from_start`` the
time from the start of the run), ``guidance/path`` (nav_msgs/Path in ``earth``, optimal
scenarios) and ``status``; serves the action ``plan_plane_change`` (``mode: serve``).
ROS parameters: ``scenario``, ``overrides`` and the scenario's values (see
:func:`~aeroassist_ros.ros.runtime.declare_scenario`), and :class:`PlannerNodeConfig`.
"""

from __future__ import annotations

from collections.abc import Sequence
import dataclasses
import json
import sys
import time
from typing import Any

import numpy as np

from .. import convert, runtime
from ..convert import plan_profile
from ..node import EXIT_OK, GraphNode, GraphNodeConfig, main as node_main
from ...core.config.params import param
from ...core.earth.frames import DEFAULT_EARTH, spherical_to_ecef
from ...core.inverse.config import InverseConfig
from ...core.inverse.laws import evaluate

__all__ = ['PlannerNodeConfig', 'prescribed_profile', 'plan_profile', 'planned_path', 'main']

NAME = 'trajectory_planner'


@dataclasses.dataclass(frozen=True)
class PlannerNodeConfig(GraphNodeConfig):
    """Parameters of the ``trajectory_planner`` node (besides the scenario's)."""

    KIND = 'trajectory_planner parameters'

    startup_timeout_s: float = param(
        60.0, unit='s', minimum=0.1, maximum=3600.0,
        description='Longest wait for the recorder readers of its status topic')
    profile_sample_period_s: float = param(
        1.0, unit='s', minimum=1e-3, maximum=1e3,
        description='Sampling period of the prescribed laws published for cases 1 to 3')
    mode: str = param(
        'run', unit='1', choices=('run', 'serve'),
        description="run: publish the scenario's laws or plan once (the graph run); serve: "
                    'serve the action plan_plane_change until stopped, publishing the plan of '
                    'each goal that succeeded on guidance/profile and guidance/path')
    planners_kept: int = param(
        2, unit='1', minimum=1, maximum=16,
        description='serve: built planners (CasADi and IPOPT objects) kept for reuse, one per '
                    'distinct goal settings and vehicle, the most recent ones')


def prescribed_profile(config: InverseConfig, period_s: float
                       ) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """
    Sample the time laws of a declared inverse problem: output -> (t [s], values, rates).

    Every imposed output with a time law (not the roll-rate law, which depends on the state,
    nor ``profile`` laws, which come from a planner) is sampled on one grid from 0 to the
    duration, about every ``period_s`` (at least 4 samples), values and first derivatives in SI
    (radians for angles), from :func:`aeroassist_ros.core.inverse.laws.evaluate`.
    """
    count = max(3, int(round(config.duration_s / period_s)))
    t_s = np.linspace(0.0, config.duration_s, count + 1)
    out = {}
    for name in config.outputs.active():
        if name == 'roll_rate_law':
            continue
        law = getattr(config.outputs, name).time_law()
        if law is None:
            continue
        derivatives = evaluate(law, t_s)
        out[name] = (t_s, derivatives[0].copy(), derivatives[1].copy())
    return out


def planned_path(result: Any, radius_m: float) -> tuple[np.ndarray, np.ndarray] | None:
    """
    ``(t [s], r_BE_E [m] (n, 3))`` of a plan result, or None when it has no path.

    Uses the result's ``profiles`` arrays ``time_s``, ``latitude_rad``, ``longitude_rad`` and
    ``altitude_m`` (over the sphere of radius ``radius_m``).
    """
    profiles = getattr(result, 'profiles', None)
    keys = ('time_s', 'latitude_rad', 'longitude_rad', 'altitude_m')
    if not isinstance(profiles, dict) or not all(k in profiles for k in keys):
        return None
    t, lat, lon, alt = (np.asarray(profiles[k], dtype=float) for k in keys)
    r = np.ascontiguousarray(np.asarray(spherical_to_ecef(lat, lon, radius_m + alt)).T)
    keep = np.concatenate([[True], np.diff(t) > 0.0])  # drop repeated phase-boundary samples
    return t[keep], r[keep]


def _run(gn: GraphNode) -> int:
    scenario = gn.load_scenario()
    if gn.config.mode == 'serve':
        return _serve(gn, scenario)
    started = time.perf_counter()
    path = None
    values: dict[str, Any] = {}
    if scenario.kind == 'inverse':
        profile: dict[str, Any] = prescribed_profile(scenario.config.inverse,
                                                     gn.config.profile_sample_period_s)
        what = 'prescribed laws'
    else:
        from ...core.mission.optimal import window_of
        from ...core.planner.problems.plane_change import PlaneChangePlanner
        config = scenario.config
        gn.log.info(f'{scenario.name}: solving the plane change of '
                    f'{config.planner.delta_i_deg:g} deg')
        plan = PlaneChangePlanner(config.planner, scenario.vehicle,
                                  scenario.atmosphere).solve(config.planner.delta_i_deg)
        start, end = window_of(plan.profiles, config.inverse.window_dynamic_pressure_Pa)
        profile = plan_profile(plan.profiles)
        path = planned_path(plan, DEFAULT_EARTH.radius_m)
        values = {'window_start_s': start, 'window_end_s': end,
                  'plan_summary': json.dumps(plan.summary(), allow_nan=False, default=float)}
        what = 'planned profiles'
    plan_time = time.perf_counter() - started
    _publish_plan(gn, profile, path)
    samples = len(next(iter(profile.values()))[0])
    message = f'{what} of {scenario.name} published: {", ".join(profile)} ({samples} samples)'
    gn.log.info(message)
    gn.report('OK', message, scenario=scenario.name, kind=scenario.kind,
              outputs=','.join(profile), samples=samples, plan_time_s=plan_time, **values)
    from ...core.mission.optimal import guidance_of
    if scenario.kind == 'optimal' and guidance_of(scenario) is not None:
        message = _closed_loop(gn, scenario, plan)
    while not gn.stop.requested:
        gn.idle(0.1)
        gn.maybe_report('OK', message)
    gn.final = ('OK', f'stopped by {gn.stop.signal_name} ({message})')
    return EXIT_OK


def _publish_plan(gn: GraphNode, profile: dict[str, Any],
                  path: tuple[np.ndarray, np.ndarray] | None) -> None:
    """Publish a profile on ``guidance/profile`` and, when given, a path on ``guidance/path``."""
    if 'guidance/profile' not in gn.published:
        gn.publisher('guidance/profile')
    gn.publish('guidance/profile', convert.joint_trajectory_from_profile(profile, stamp_s=0.0))
    if path is not None:  # no path topic at all for the prescribed laws of cases 1 to 3
        if 'guidance/path' not in gn.published:
            gn.publisher('guidance/path')
        gn.publish('guidance/path', convert.path_from_positions(*path, stamp_s=0.0))


def _closed_loop(gn: GraphNode, scenario: Any, plan: Any) -> str:
    """
    Re-plan the pass from the states of ``state/vector`` (closed-loop guidance); the status.

    The same schedule, states and re-planner as the core-only run
    (:func:`~aeroassist_ros.core.mission.optimal.closed_loop`): at each re-plan step k it
    re-plans from the state of step k and publishes the plan (or, when it failed, its id
    alone) on ``guidance/profile``, stamped t_k; the inverse simulation answers step k once it
    came. Returns when the run's last state came (or on a stop).
    """
    from aeroassist_msgs.msg import VehicleState
    from ..contract import stream_qos
    from ...core.mission.optimal import closed_loop, pass_problem, replan_summary_of
    inverse_config, profiles, start = pass_problem(scenario.config.inverse, plan.profiles)
    guidance, replanner = closed_loop(scenario, plan, profiles, start, inverse_config)
    codec = convert.vehicle_state_codec()
    states: list[bytes] = []
    subscription = gn.node.create_subscription(VehicleState, 'state/vector', states.append,
                                               stream_qos(), raw=True)
    impulse = plan.impulses[1].up_east_north_m_s
    build = replanner.replanner.build_time_s
    gn.log.info(f'{scenario.name}: closed loop, a re-plan every '
                f'{guidance.settings.replan_period_s:g} s of the pass (program built in '
                f'{build:.2f} s)')

    def summary_values() -> dict[str, Any]:
        out = replan_summary_of(guidance, replanner.flown_impulse(guidance, impulse), build)
        return {'replan_summary': json.dumps(out, allow_nan=False, default=_finite),
                'replans': out['attempts'], 'replans_failed': out['failed'],
                'flown_plan_id': guidance.plan_id}

    message = f'closed loop: waiting for the states of {scenario.name}'
    gn.report('OK', message, **summary_values())
    finished = False
    inbox = runtime.Inbox(gn.node, [subscription])
    gn.stop.on_request(inbox.wake)
    served = time.monotonic()
    try:
        while not gn.stop.requested and not finished:
            inbox.wait(0.05)
            while True:  # direct takes: thousands of states per second, in order
                taken = runtime.Inbox.take(subscription)
                if taken is None:
                    break
                states.append(taken[0])
            if time.monotonic() - served > 0.1:  # parameters, and the status when due
                served = time.monotonic()
                gn.spin_once(0.0)
                gn.maybe_report('OK', message)
            while states and not finished:
                _, values = codec.values(states.pop(0), 'state/vector')
                k = int(values[15])
                if k >= guidance.steps:
                    finished = True
                    break
                replanner.observe(guidance, k, values[:14])
                if not guidance.check(k):
                    continue
                gn.sim_time_s = k * guidance.step_s
                record, solved = replanner.replan(guidance, k, values[:14])
                gn.publish('guidance/profile', convert.replan_trajectory(
                    record.plan_id, record.time_s, solved.profiles if solved else None))
                message = (f're-plan {record.plan_id} at t = {record.time_s:g} s: '
                           f'{record.status} after {record.iterations} iterations in '
                           f'{record.solve_time_s:.2f} s'
                           + ('' if record.accepted else ', the plan flown is kept'))
                (gn.log.info if record.accepted else gn.log.warning)(message)
                gn.report('OK' if record.accepted else 'WARN', message, **summary_values())
    finally:
        inbox.destroy()
        gn.node.destroy_subscription(subscription)
    level = 'WARN' if any(not r.accepted for r in guidance.records) else 'OK'
    message = (f'closed loop done: {len(guidance.records)} re-plans, flown plan '
               f'{guidance.plan_id}')
    gn.report(level, message, **summary_values())
    return message


def _finite(value: Any) -> Any:
    """JSON of numpy numbers (NaN becomes null)."""
    number = float(value)
    return number if np.isfinite(number) else None


def _serve(gn: GraphNode, scenario: Any) -> int:
    """``mode: serve``: the action ``plan_plane_change`` until the node is stopped."""
    from ..plan_action import ACTION_NAME, PlanActionServer
    if scenario.kind == 'optimal':
        config, source = scenario.config.planner, f'the planner settings of {scenario.name}'
    else:
        from ...core.planner.problems.plane_change import load_plane_change_config
        config, source = load_plane_change_config(), 'config/planner/plane_change.yaml'
    for topic in ('guidance/profile', 'guidance/path'):
        gn.publisher(topic)  # discoverable before the first plan

    def on_plan(plan: Any) -> None:
        _publish_plan(gn, plan_profile(plan.profiles), planned_path(plan, DEFAULT_EARTH.radius_m))

    server = PlanActionServer(gn, config, scenario.vehicle, scenario.atmosphere,
                              gn.config.planners_kept, on_plan)
    message = (f'serving {ACTION_NAME} ({source}, vehicle {scenario.vehicle.name}); one goal '
               'at a time')
    gn.log.info(message)
    gn.report('OK', message, mode='serve', scenario=scenario.name, **server.counts)
    try:
        while not gn.stop.requested:
            gn.idle(0.05)  # the executor serves goals, cancels and results in between
            if gn.status_due():
                state = 'planning' if server.busy else 'idle'
                gn.report('OK', f'{message}; {state}', **server.counts)
        server.stop()
        while server.busy:  # the running plan stops at its next IPOPT iteration
            gn.idle(0.05)
        for _ in range(4):  # send its result to the clients waiting for it
            gn.idle(0.05)
    finally:
        server.destroy()
    gn.final = ('OK', f'stopped by {gn.stop.signal_name} ({message}; goals: '
                + ', '.join(f'{n} {k}' for k, n in server.counts.items()) + ')')
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``trajectory_planner`` executable; returns the exit code."""
    return node_main(NAME, _run, PlannerNodeConfig, argv,
                     'Publish the desired laws of a scenario (planned or prescribed), latched.')


if __name__ == '__main__':
    sys.exit(main())
