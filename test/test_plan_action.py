# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The planning action ``plan_plane_change`` of the trajectory_planner node (``mode: serve``).

The node runs as a process of its own in a private ROS domain; an action client in the test
process sends goals on a small problem (6 intervals of degree 4, one start, one coast
refinement: seconds), and the results are compared with the core planner's for the same
settings, computed here (the same numbers, bit for bit).
"""

import math
import time

from aeroassist_ros.core.mission.scenarios import load_scenario
from aeroassist_ros.core.planner.problems.plane_change import PlaneChangePlanner
import numpy as np
import pytest

pytestmark = pytest.mark.ros

SCENARIO = 'optimal_5deg'
#: The node's configured planner (a goal changes the intervals only): small and quick.
OVERRIDES = ['planner.coarse_start=false', 'planner.guess.starts=1',
             'planner.transcription.degree=4', 'planner.mesh_refinements=0',
             'planner.coast_refinements=1']
INTERVALS = 6
DELTA_I_RAD = math.radians(5.0)


class ActionClient:
    """An rclpy action client of ``plan_plane_change`` in its own context and domain."""

    def __init__(self, domain_id: int) -> None:
        import rclpy
        from rclpy.action import ActionClient as RclpyActionClient
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node
        from rclpy.signals import SignalHandlerOptions

        from aeroassist_msgs.action import PlanPlaneChange
        self.action_type = PlanPlaneChange
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context, domain_id=domain_id,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node('plan_action_client', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.client = RclpyActionClient(self.node, PlanPlaneChange, 'plan_plane_change')
        # What the node publishes of the plans it served (latched, like a run's plan).
        from nav_msgs.msg import Path
        from trajectory_msgs.msg import JointTrajectory

        from aeroassist_ros.ros.contract import latched_qos
        self.profiles: list = []
        self.paths: list = []
        self.node.create_subscription(JointTrajectory, 'guidance/profile', self.profiles.append,
                                      latched_qos())
        self.node.create_subscription(Path, 'guidance/path', self.paths.append, latched_qos())

    def spin_until(self, condition, timeout_s: float, what: str):
        deadline = time.monotonic() + timeout_s
        while not condition():
            if time.monotonic() > deadline:
                pytest.fail(f'timed out after {timeout_s} s waiting for {what}')
            self.executor.spin_once(timeout_sec=0.05)

    def goal(self, **fields):
        goal = self.action_type.Goal()
        for key, value in fields.items():
            setattr(goal, key, value)
        return goal

    def send(self, goal, feedback: list):
        """Send a goal; return its (accepted) goal handle."""
        future = self.client.send_goal_async(
            goal, feedback_callback=lambda msg: feedback.append(msg.feedback))
        self.spin_until(future.done, 30.0, 'the goal response')
        handle = future.result()
        assert handle.accepted
        return handle

    def result(self, handle, timeout_s: float = 240.0):
        """Wait for a goal's result: (status, result)."""
        future = handle.get_result_async()
        self.spin_until(future.done, timeout_s, 'the result')
        response = future.result()
        return response.status, response.result

    def close(self) -> None:
        import rclpy
        self.client.destroy()
        self.executor.shutdown(timeout_sec=0.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


@pytest.fixture
def served(node_processes, private_domain):
    """Start the planner node in ``mode: serve`` and a client that found its action server."""
    node = node_processes.start(
        'aeroassist_ros.ros.nodes.planner', '--ros-args', '-p', 'mode:=serve', '-p',
        'recorder_subscribers:=0', '-p', f'scenario:={SCENARIO}', '-p',
        'overrides:=[' + ', '.join(f"'{o}'" for o in OVERRIDES) + ']',
        name='trajectory_planner', env=private_domain)
    client = ActionClient(int(private_domain['ROS_DOMAIN_ID']))
    try:
        deadline = time.monotonic() + 90.0
        while not client.client.server_is_ready():
            assert node.alive, node.output()
            assert time.monotonic() < deadline, node.output()
            client.executor.spin_once(timeout_sec=0.1)
        yield node, client
    finally:
        client.close()


def _core_plan(delta_i_deg: float, intervals: int):
    scenario = load_scenario(SCENARIO, OVERRIDES)
    config = scenario.config.planner.with_overrides({'transcription.intervals': intervals})
    planner = PlaneChangePlanner(config, scenario.vehicle, scenario.atmosphere)
    return planner.solve(delta_i_deg)


def test_a_goal_plans_with_feedback_and_a_cancelled_goal_ends_canceled(served):
    from action_msgs.msg import GoalStatus

    from aeroassist_ros.ros import convert
    node, client = served
    goal = client.goal(delta_i_final=DELTA_I_RAD, intervals=INTERVALS)
    feedback: list = []
    status, result = client.result(client.send(goal, feedback))
    assert status == GoalStatus.STATUS_SUCCEEDED, (result.message, node.output()[-3000:])
    assert result.success, result.message

    # Feedback once per IPOPT iteration, numbered from 0 within each solve.
    assert feedback, 'no feedback'
    keys = [(f.solve, f.iteration) for f in feedback]
    assert keys == sorted(keys) and len(set(keys)) == len(keys)
    for before, after in zip(feedback, feedback[1:]):
        assert (after.iteration == before.iteration + 1 if after.solve == before.solve
                else after.solve == before.solve + 1 and after.iteration == 0)
    assert feedback[0].stage == 'start: sustained glide' and feedback[0].iteration == 0

    # The summary is the core planner's for the same settings.
    request = convert.plan_request_from_goal(goal)
    plan = _core_plan(request.delta_i_deg, INTERVALS)
    expected = convert.plan_summary_from_summary(plan.summary())
    got = result.summary
    for field in ('delta_i_target', 'delta_i_final', 'propellant_fraction',
                  'propulsive_propellant_fraction', 'final_mass', 'max_heat_rate',
                  'max_wall_temperature', 'heat_rate_limit', 'wall_temperature_limit',
                  'min_altitude', 'interface_entry_time', 'interface_exit_time',
                  'circularization_time', 'final_orbit_radius', 'final_orbit_eccentricity',
                  'final_orbit_inclination', 'constraint_violation'):
        assert getattr(got, field) == getattr(expected, field), field  # the same numbers
    assert got.solver_status == expected.solver_status
    assert got.iterations == expected.iterations == sum(plan.iterations.values())
    assert len(feedback) == sum(n + 1 for n in plan.iterations.values())
    # The profile: the joints of guidance/profile on the plan's time axis.
    profile = convert.profile_from_joint_trajectory(result.profile)
    assert {'angle_of_attack', 'bank_angle', 'speed', 'thrust', 'time'} <= set(profile)
    assert profile['time'].values[-1] == plan.profiles['time_s'][-1]
    # ... and the node published the same profile on guidance/profile, with its planned path.
    client.spin_until(lambda: client.profiles and client.paths, 10.0, 'the served plan')
    assert len(client.profiles) == 1
    published = convert.profile_from_joint_trajectory(client.profiles[0])
    assert set(published) == set(profile)
    for name, joint in profile.items():
        assert np.array_equal(published[name].values, joint.values), name
    poses = client.paths[0].poses
    assert len(poses) > 10 and client.paths[0].header.frame_id == 'earth'

    # A second goal, cancelled after its first feedback, ends CANCELED at once.
    feedback = []
    handle = client.send(goal, feedback)
    client.spin_until(lambda: feedback, 60.0, 'the first feedback')
    cancelled = time.monotonic()
    cancel = handle.cancel_goal_async()
    client.spin_until(cancel.done, 10.0, 'the cancel response')
    assert cancel.result().goals_canceling
    status, result = client.result(handle, timeout_s=30.0)
    took = time.monotonic() - cancelled
    assert status == GoalStatus.STATUS_CANCELED, (result.message, node.output()[-3000:])
    assert not result.success and 'canceled' in result.message, node.output()[-3000:]
    assert took < 10.0, took
    assert len(feedback) < sum(n + 1 for n in plan.iterations.values())
    client.executor.spin_once(timeout_sec=0.2)
    assert len(client.profiles) == 1, 'a cancelled goal published a plan'
    assert node.alive
    assert node.stop() == 0, node.output()


def test_bad_goals_are_aborted_with_their_reason(served):
    from action_msgs.msg import GoalStatus
    node, client = served
    for fields, words in (({'delta_i_final': 0.0}, ['delta_i_final', 'must lie in (0']),
                          ({'delta_i_final': -0.1}, ['delta_i_final', '-0.1']),
                          ({'delta_i_final': DELTA_I_RAD, 'vehicle': 'no_such_vehicle'},
                           ['unknown vehicle', 'no_such_vehicle']),
                          ({'delta_i_final': DELTA_I_RAD, 'heat_rate_limit': -1.0},
                           ['heat_rate_limit'])):
        status, result = client.result(client.send(client.goal(**fields), []), 30.0)
        assert status == GoalStatus.STATUS_ABORTED, fields
        assert not result.success
        for word in words:
            assert word in result.message, (word, result.message)
    assert node.alive
    assert node.stop() == 0, node.output()


def test_a_goal_keeps_the_configured_settings_it_leaves_at_zero():
    from aeroassist_msgs.action import PlanPlaneChange

    from aeroassist_ros.ros import convert
    goal = PlanPlaneChange.Goal(delta_i_final=math.radians(10.0))
    request = convert.plan_request_from_goal(goal)
    assert request.delta_i_deg == pytest.approx(10.0, rel=1e-15)
    assert request.vehicle == '' and request.changes == {}
    goal = PlanPlaneChange.Goal(delta_i_final=0.1, vehicle=' reference_spacecraft ',
                                intervals=12, max_iterations=300, starts=3,
                                heat_rate_limit=4.0e5, wall_temperature_limit=1500.0)
    request = convert.plan_request_from_goal(goal)
    assert request.vehicle == 'reference_spacecraft'
    assert request.changes == {'transcription.intervals': 12, 'ipopt.max_iterations': 300,
                               'guess.starts': 3, 'heat_rate_limit_W_cm2': 40.0,
                               'wall_temperature_limit_K': 1500.0}
    for bad in (0.0, -0.1, math.nan, math.pi / 2):
        with pytest.raises(ValueError, match='delta_i_final'):
            convert.plan_request_from_goal(PlanPlaneChange.Goal(delta_i_final=bad))
    with pytest.raises(ValueError, match='wall_temperature_limit'):
        convert.plan_request_from_goal(PlanPlaneChange.Goal(delta_i_final=0.1,
                                                            wall_temperature_limit=-1.0))


def test_a_plan_summary_goes_to_si_units():
    from aeroassist_ros.ros import convert
    summary = {'delta_i_target_deg': 10.0, 'delta_i_final_deg': 9.5,
               'propellant_fraction': 0.2, 'final_mass_kg': 3000.0,
               'max_heat_rate_W_cm2': 49.0, 'max_wall_temperature_K': 1600.0,
               'heat_rate_limit_W_cm2': 50.0, 'wall_temperature_limit_K': 1666.0,
               'min_altitude_m': 70e3, 'final_orbit': None,
               'timeline_s': {'interface_entry': 1000.0, 'interface_exit': 2000.0,
                              'circularization': 4000.0},
               'ipopt': {'status': 'Solve_Succeeded', 'iterations': 42,
                         'constraint_violation': 1e-9},
               'propulsive_comparison': {'propellant_fraction': 0.3}, 'solve_time_s': 2.5}
    msg = convert.plan_summary_from_summary(summary)
    assert msg.delta_i_target == math.radians(10.0) and msg.delta_i_final == math.radians(9.5)
    assert msg.max_heat_rate == 49.0e4 and msg.heat_rate_limit == 50.0e4
    assert msg.propulsive_propellant_fraction == 0.3 and msg.iterations == 42
    assert msg.solver_status == 'Solve_Succeeded' and msg.solve_time == 2.5
    assert math.isnan(msg.final_orbit_radius) and math.isnan(msg.final_orbit_inclination)


def test_one_goal_at_a_time_and_sigint_aborts_the_running_plan(served):
    import signal

    from action_msgs.msg import GoalStatus
    node, client = served
    goal = client.goal(delta_i_final=DELTA_I_RAD, intervals=INTERVALS)
    feedback: list = []
    handle = client.send(goal, feedback)
    result = handle.get_result_async()
    client.spin_until(lambda: feedback, 60.0, 'the first feedback')
    second = client.client.send_goal_async(goal)
    client.spin_until(second.done, 30.0, 'the second goal response')
    assert not second.result().accepted  # one goal at a time
    node.send_signal(signal.SIGINT)
    client.spin_until(result.done, 30.0, 'the result of the stopped plan')
    assert result.result().status == GoalStatus.STATUS_ABORTED
    assert 'the node is stopping' in result.result().result.message
    assert node.wait(30) == 0, node.output()
    assert 'goal rejected: a plan is being computed' in node.output()
