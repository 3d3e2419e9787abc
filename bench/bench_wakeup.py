# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
What a lockstep step pays that a tight loop does not: waking up, and waking others.

In strict lockstep every node waits (sleeps) between two of its steps, and every message wakes
the processes that read it. This prints, as medians, on the machine it runs on:

1. the time of one rclpy ``publish`` of the serialized state vector (an
   ``aeroassist_msgs/VehicleState``, as the dynamics node publishes it) to 0, 1, 2 and 3
   subscriber processes that wait for it, back to back and after a 0.3 ms pause (as a lockstep
   peer publishes: right after waking);
2. the inverse engine's step and the 6-DOF step of ``case3_nominal``, in one process, in a
   tight loop and after a 0.3 ms pause before each step (what the inverse simulation and the
   dynamics node do between two messages).

The bare ping-pong of ``bench_pingpong.py`` pays two wake-ups per round trip and computes
nothing; a graph step pays one wake-up per reader of each of its messages and computes after
waking. Usage: ``python bench/bench_wakeup.py [--count 3000] [--pause 0.0003]``.
"""

import argparse
import importlib.util
import os
from pathlib import Path
import statistics
import subprocess
import sys
import time

HERE = Path(__file__).resolve().parent
#: A message the subscribers recognise by its length: the CDR of an empty header, the end.
STOP = b'\x00\x01\x00\x00' + bytes(8)


def _pingpong():
    spec = importlib.util.spec_from_file_location('bench_pingpong', HERE / 'bench_pingpong.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _qos():
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE)


def _subscriber(seconds: float) -> None:
    """Take every message of ``wake`` as it comes, waiting in a wait set (a lockstep peer)."""
    from aeroassist_msgs.msg import VehicleState
    import rclpy

    from aeroassist_ros.ros import runtime
    rclpy.init()
    node = rclpy.create_node(f'wake_subscriber_{os.getpid()}')
    subscription = node.create_subscription(VehicleState, 'wake', lambda msg: None, _qos(),
                                            raw=True)
    inbox = runtime.Inbox(node, [subscription])
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        inbox.wait(0.1)
        while (taken := runtime.Inbox.take(subscription)) is not None:
            if len(taken[0]) == len(STOP):
                end = 0.0
    rclpy.try_shutdown()


def _publish_times(env: dict, subscribers: int, count: int, pause_s: float) -> dict:
    from aeroassist_msgs.msg import VehicleState
    import numpy as np
    import rclpy
    from rclpy.duration import Duration

    from aeroassist_ros.ros import convert
    children = [subprocess.Popen([sys.executable, str(Path(__file__).resolve()), '--role',
                                  'sub'], env=env) for _ in range(subscribers)]
    try:
        node = rclpy.create_node(f'wake_publisher_{subscribers}')
        publisher = node.create_publisher(VehicleState, 'wake', _qos())
        deadline = time.monotonic() + 30.0
        while publisher.get_subscription_count() < subscribers:
            if time.monotonic() > deadline:
                raise RuntimeError(f'{subscribers} subscribers did not match within 30 s')
            time.sleep(0.05)
        time.sleep(0.5)
        data = convert.vehicle_state_codec().encode_state(0, np.zeros(14), 0.0, 0)
        result = {}
        for label, pause in (('back to back', 0.0), ('after a pause', pause_s)):
            times = []
            for _ in range(count):
                if pause:
                    time.sleep(pause)
                started = time.perf_counter()
                publisher.publish(data)
                times.append(time.perf_counter() - started)
            result[label] = statistics.median(times)
        publisher.publish(STOP)
        publisher.wait_for_all_acked(Duration(seconds=10))
        node.destroy_node()
        return result
    finally:
        for child in children:
            child.wait(30)


def _compute_times(count: int, pause_s: float) -> dict:
    from aeroassist_ros.core.inverse.run import StepIntegrator, trimmed_engine
    from aeroassist_ros.core.mission.model import build_model, surface_limits
    from aeroassist_ros.core.mission.scenarios import load_scenario

    scenario = load_scenario('case3_nominal')
    config = scenario.config.inverse
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    result = {}
    for label, pause in (('tight loop', 0.0), ('after a pause', pause_s)):
        engine, x, u = trimmed_engine(config, model, limits, rates)
        integrator = StepIntegrator.for_problem(config, model)
        engine_s, integrate_s = [], []
        for k in range(count):
            t = k * config.step_s
            if pause:
                time.sleep(pause)
            started = time.perf_counter()
            u = engine.step(t, x, u, k).u
            engine_s.append(time.perf_counter() - started)
            if pause:
                time.sleep(pause)
            started = time.perf_counter()
            x = integrator.step(x, u[:4], t)
            integrate_s.append(time.perf_counter() - started)
        result[label] = (statistics.median(engine_s), statistics.median(integrate_s))
    return result


def main() -> int:
    """Run the benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--count', type=int, default=3000)
    parser.add_argument('--pause', type=float, default=0.0003, help='pause before a step [s]')
    parser.add_argument('--role', choices=('sub',), help=argparse.SUPPRESS)
    args = parser.parse_args()
    env = _pingpong()._environment()
    if args.role:
        _subscriber(120.0)
        return 0
    os.environ.update({k: env[k] for k in ('AMENT_PREFIX_PATH', 'ROS_DOMAIN_ID',
                                           'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_LOG_DIR')})
    import rclpy
    rclpy.init()
    try:
        for subscribers in range(4):
            times = _publish_times(env, subscribers, args.count, args.pause)
            print(f'publish of the state vector to {subscribers} waiting subscriber '
                  f'process(es): {1e6 * times["back to back"]:.0f} us back to back, '
                  f'{1e6 * times["after a pause"]:.0f} us after a {1e3 * args.pause:g} ms pause')
    finally:
        rclpy.try_shutdown()
    compute = _compute_times(args.count // 2, args.pause)
    for label, (engine, integrate) in compute.items():
        print(f'case3_nominal, one process, {label}: inverse engine step {1e3 * engine:.3f} ms, '
              f'6-DOF step {1e3 * integrate:.3f} ms')
    return 0


if __name__ == '__main__':
    sys.exit(main())
