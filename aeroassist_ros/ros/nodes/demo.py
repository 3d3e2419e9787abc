# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Small demonstration nodes, used by the tests and the benchmarks (and handy to check a setup).

``python -m aeroassist_ros.ros.nodes.demo talker``
    Publishes a known sequence of messages (:func:`talker_messages`) on the topics and with the
    QoS of the real graph (:data:`TALKER_TOPICS`): ``/clock``, odometry, NavSatFix, controls, a
    string, and a transient-local profile and path published once.
``python -m aeroassist_ros.ros.nodes.demo plant`` / ``controller``
    A toy lockstep pair over :mod:`aeroassist_ros.ros.lockstep`: the plant integrates
    x' = u (explicit Euler, step ``dt``) and owns sim time; the controller answers u = -k x.
    The exact discrete solution is x_k = x_0 (1 - k dt)^k.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
import math
import sys
import time
from typing import Any

import numpy as np
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .. import convert as cv

__all__ = ['TALKER_TOPICS', 'talker_messages', 'talker_qos', 'plant_solution', 'main']

#: Sim-time step of the talker's messages [s].
TALKER_STEP_S = 0.01
#: Topic -> (type, transient local) of the talker.
TALKER_TOPICS: dict[str, tuple[str, bool]] = {
    '/guidance/profile': ('trajectory_msgs/msg/JointTrajectory', True),
    '/guidance/path': ('nav_msgs/msg/Path', True),
    '/clock': ('rosgraph_msgs/msg/Clock', False),
    '/state/odometry': ('nav_msgs/msg/Odometry', False),
    '/state/navsat': ('sensor_msgs/msg/NavSatFix', False),
    '/controls': ('sensor_msgs/msg/JointState', False),
    '/chatter': ('std_msgs/msg/String', False),
}


def talker_qos(latched: bool, depth: int = 1000) -> QoSProfile:
    """Reliable QoS of the talker; transient local (depth 1) for latched topics."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=1 if latched else depth,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


def talker_messages(count: int) -> list[tuple[str, Any]]:
    """
    List the talker's messages in publication order: (topic, message) pairs.

    Latched topics get one message first; then, for each step k < count, one message on each
    other topic stamped t_k = k * TALKER_STEP_S.
    """
    from std_msgs.msg import String
    t = np.arange(6) * 100.0
    profile = {'angle_of_attack': (t, 0.3 - 1e-4 * t, np.full(6, -1e-4)),
               'bank_angle': (t, np.sin(t / 100.0), np.cos(t / 100.0) / 100.0),
               'speed': (t, 7315.0 + 0.29 * t, np.full(6, 0.29)),
               'thrust': (t, np.where(t > 250.0, 89e3, 0.0), np.zeros(6))}
    radius = 6_371_000.0 + 80e3
    out: list[tuple[str, Any]] = [
        ('/guidance/profile', cv.joint_trajectory_from_profile(profile, stamp_s=0.0)),
        ('/guidance/path', cv.path_from_positions(
            t, np.column_stack([radius * np.cos(t / 1e3), radius * np.sin(t / 1e3), 0 * t]))),
    ]
    for k in range(count):
        t_s = k * TALKER_STEP_S
        angle = 1e-3 * k
        c, s = math.cos(angle), math.sin(angle)
        dcm_BE = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        out.append(('/clock', cv.clock_from_seconds(t_s)))
        out.append(('/state/odometry', cv.odometry_from_state(
            t_s, [radius * c, radius * s, 10.0 * k], dcm_BE, [7.3e3, 0.1 * k, -1.0],
            [1e-3, -2e-3 * k, 3e-3])))
        out.append(('/state/navsat', cv.navsat_from_position(
            t_s, 1e-4 * k, angle, 80e3 - k)))
        out.append(('/controls', cv.joint_state_from_named(
            {'elevator': -0.01 * k, 'aileron': 1e-3, 'rudder': 0.0, 'throttle': k / count},
            stamp_s=t_s)))
        out.append(('/chatter', String(data=f'step {k} \u03b1=0.3')))
    return out


# -- talker ---------------------------------------------------------------------------------------

def _talker(args: argparse.Namespace, stop: Any) -> int:
    from rclpy.node import Node

    from .. import runtime
    from ..messages import message_class

    node = Node(args.node_name, start_parameter_services=False)
    publishers: dict[str, Any] = {
        topic: node.create_publisher(message_class(type_name), topic, talker_qos(latched))
        for topic, (type_name, latched) in TALKER_TOPICS.items()}
    waited = args.wait_on or list(publishers)
    runtime.wait_for_matched(publishers={publishers[t]: args.wait_subscribers for t in waited},
                             timeout_s=args.timeout, stop=stop, what='talker topics')
    period = 0.0 if args.rate <= 0 else 1.0 / args.rate
    start = time.monotonic()
    step = 0
    for topic, msg in talker_messages(args.count):
        if stop.requested:
            return 1
        if period and topic == '/clock':  # each step starts with its /clock message
            delay = start + step * period - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            step += 1
        runtime.publish_reliably(publishers[topic], msg, args.timeout)
    from rclpy.duration import Duration
    for topic in waited:
        if not publishers[topic].wait_for_all_acked(Duration(seconds=args.timeout)):
            print(f'talker: {topic} not acknowledged by all subscribers', file=sys.stderr)
            return 1
    print(f'talker: published {len(talker_messages(args.count))} messages', flush=True)
    while args.linger and not stop.requested:
        time.sleep(0.05)
    return 0


# -- toy lockstep pair ----------------------------------------------------------------------------

def plant_solution(x0: float, gain: float, dt_s: float, steps: int) -> np.ndarray:
    """Exact states x_0..x_steps of explicit Euler on x' = -gain x: x_k = x0 (1 - gain dt)^k."""
    return x0 * (1.0 - gain * dt_s) ** np.arange(steps + 1)


def _plant(args: argparse.Namespace, stop: Any) -> int:
    import json

    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from .. import lockstep, runtime

    node = Node(args.node_name)
    config = runtime.declare_config(node, lockstep.LockstepConfig)
    server = lockstep.LockstepServer(node, {'/controls': JointState}, config, stop=stop)
    state = server.publisher('/state', JointState)
    server.start({'/state': args.min_subscribers, '/clock': args.clock_subscribers})
    dt_ns = cv.nanoseconds_from_seconds(args.dt)
    dt_s = cv.seconds_from_nanoseconds(dt_ns)
    x = args.x0
    xs, us = [], []
    started = time.perf_counter()
    log = node.get_logger()
    log.info(f'lockstep: running {args.steps} steps of {dt_s} s')
    try:
        for k in range(args.steps + 1):
            msg = JointState(name=['x'], position=[x])
            msg.header.stamp = cv.time_from_nanoseconds(k * dt_ns)
            replies = server.exchange(k * dt_ns, [(state, msg)])
            if replies is None:
                log.info(f'lockstep: stopped ({stop.signal_name}) at step {k}')
                return 0
            u = cv.named_from_joint_state(replies['/controls'], required=('u',)).values['u']
            xs.append(x)
            us.append(u)
            if args.log_every and k % args.log_every == 0:
                log.info(f'step {k}')
            x = x + dt_s * u
    except lockstep.LockstepTimeout as error:
        print(f'plant: lockstep timeout: {error}', file=sys.stderr, flush=True)
        return 3
    finally:
        wall = time.perf_counter() - started
        if args.result:
            with open(args.result, 'w', encoding='utf-8') as f:
                json.dump({'x': xs, 'u': us, 'steps': len(xs), 'wall_time_s': wall,
                           'stale_replies': server.stale_replies}, f)
        server.destroy()
        node.destroy_node()
    print(f'plant: {len(xs)} steps in {wall:.3f} s ({len(xs) / wall:.0f} steps/s)', flush=True)
    return 0


def _controller(args: argparse.Namespace, stop: Any) -> int:
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from .. import lockstep, runtime

    node = Node(args.node_name)
    config = runtime.declare_config(node, lockstep.LockstepConfig)

    def control(state: Any) -> Any:
        x = cv.named_from_joint_state(state, required=('x',)).values['x']
        return JointState(name=['u'], position=[-args.gain * x])

    client = lockstep.LockstepClient(node, '/state', JointState, '/controls', JointState,
                                     control, config, stop=stop)
    try:
        client.start(args.min_subscribers)
        client.spin()
    finally:
        client.destroy()
        node.destroy_node()
    print(f'controller: answered {client.answered} requests', flush=True)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: ``python -m aeroassist_ros.ros.nodes.demo {talker,plant,controller} ...``."""
    from .. import runtime

    ros_args, own = runtime.ros_argv(argv)
    parser = argparse.ArgumentParser(prog='python -m aeroassist_ros.ros.nodes.demo')
    sub = parser.add_subparsers(dest='role', required=True)
    talker = sub.add_parser('talker', help='publish talker_messages(count)')
    talker.add_argument('--count', type=int, default=100)
    talker.add_argument('--rate', type=float, default=0.0,
                        help='steps per second (0: as fast as possible)')
    talker.add_argument('--wait-subscribers', type=int, default=1,
                        help='subscribers each topic needs before publishing starts')
    talker.add_argument('--wait-on', nargs='+', metavar='TOPIC',
                        help='topics that need the subscribers (default: all)')
    talker.add_argument('--timeout', type=float, default=20.0, help='matching timeout [s]')
    talker.add_argument('--linger', action='store_true', help='stay alive until stopped')
    talker.add_argument('--node-name', default='talker')
    plant = sub.add_parser('plant', help="toy lockstep plant x' = u (owns sim time)")
    plant.add_argument('--steps', type=int, default=1000)
    plant.add_argument('--dt', type=float, default=0.01, help='time step [s]')
    plant.add_argument('--x0', type=float, default=1.0)
    plant.add_argument('--min-subscribers', type=int, default=1,
                       help='subscribers /state needs before the first step')
    plant.add_argument('--clock-subscribers', type=int, default=0,
                       help='subscribers /clock needs before the first step')
    plant.add_argument('--log-every', type=int, default=0, help='log "step k" every k steps')
    plant.add_argument('--result', help='JSON file for the states, controls and timing')
    plant.add_argument('--node-name', default='plant')
    controller = sub.add_parser('controller', help='toy lockstep controller u = -gain x')
    controller.add_argument('--gain', type=float, default=1.0, help='gain [1/s]')
    controller.add_argument('--min-subscribers', type=int, default=1,
                            help='subscribers /controls needs before answering')
    controller.add_argument('--node-name', default='controller')
    args = parser.parse_args(own)
    stop = runtime.StopRequest().install()
    runtime.init(ros_args)
    try:
        return {'talker': _talker, 'plant': _plant, 'controller': _controller}[args.role](
            args, stop)
    except (runtime.MatchTimeout, runtime.PublishTimeout) as error:
        print(f'{args.role}: {error}', file=sys.stderr)
        return 1
    finally:
        runtime.shutdown()


if __name__ == '__main__':
    sys.exit(main())
