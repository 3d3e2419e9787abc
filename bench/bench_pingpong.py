# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Lockstep speed: bare rclpy ping-pong between two processes, and our lockstep pair against it.

Prints, as the median of several runs: round trips per second and p50 latency of a bare rclpy
ping-pong (std_msgs/Header both ways, reliable QoS, SingleThreadedExecutor ``spin_once`` loops,
the idiomatic way), then the steps per second of the toy lockstep pair of
:mod:`aeroassist_ros.ros.nodes.demo` (plant publishes /clock and the state, waits for the
controller's stamped reply) and its ratio to the bare rate.

Usage: ``python bench/bench_pingpong.py [--runs 5] [--round-trips 3000]``.
"""

import argparse
import json
import os
from pathlib import Path
import statistics
import subprocess
import sys
import tempfile
import time


def _environment() -> dict:
    env = dict(os.environ)
    env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    env.setdefault('ROS_DOMAIN_ID', str(141 + os.getpid() % 92))
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    env.setdefault('ROS_LOG_DIR', tempfile.mkdtemp(prefix='bench-ros-log-'))
    env['PYTHONUNBUFFERED'] = '1'
    return env


def _peer(role: str, round_trips: int) -> None:
    """One side of the bare ping-pong (runs in its own process)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Header

    rclpy.init()
    node = rclpy.create_node(role)
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    out_topic, in_topic = ('ping', 'pong') if role == 'ping' else ('pong', 'ping')
    publisher = node.create_publisher(Header, out_topic, qos)
    inbox = []
    node.create_subscription(Header, in_topic, inbox.append, qos)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    deadline = time.monotonic() + 30.0
    while (publisher.get_subscription_count() == 0 or node.count_publishers(in_topic) == 0) \
            and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.01)

    def receive() -> Header:
        limit = time.monotonic() + 10.0
        while not inbox:
            executor.spin_once(timeout_sec=1.0)
            if time.monotonic() > limit:
                raise TimeoutError(f'{role}: no message within 10 s')
        return inbox.pop(0)

    try:
        if role == 'pong':
            while True:
                msg = receive()
                publisher.publish(msg)
                if msg.frame_id == 'stop':
                    break
        else:
            msg = Header()
            for k in range(200):  # warm-up
                msg.stamp.nanosec = k
                publisher.publish(msg)
                receive()
            latencies = []
            started = time.perf_counter()
            for k in range(round_trips):
                msg.stamp.sec = k
                sent = time.perf_counter()
                publisher.publish(msg)
                reply = receive()
                latencies.append(time.perf_counter() - sent)
                assert reply.stamp.sec == k
            elapsed = time.perf_counter() - started
            msg.frame_id = 'stop'
            publisher.publish(msg)
            receive()
            print(json.dumps({'rate': round_trips / elapsed,
                              'p50_us': statistics.median(latencies) * 1e6}))
    finally:
        rclpy.try_shutdown()


def _bare_run(env: dict, round_trips: int) -> dict:
    me = str(Path(__file__).resolve())
    pong = subprocess.Popen([sys.executable, me, '--role', 'pong'], env=env)
    try:
        ping = subprocess.run([sys.executable, me, '--role', 'ping', '--round-trips',
                               str(round_trips)], env=env, capture_output=True, text=True,
                              timeout=120)
        if ping.returncode != 0:
            raise RuntimeError(ping.stderr)
        return json.loads(ping.stdout.strip().splitlines()[-1])
    finally:
        try:
            pong.wait(30)
        except subprocess.TimeoutExpired:  # the ping side failed: do not leave it running
            pong.kill()
            pong.wait(30)


def _lockstep_run(env: dict, steps: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        result = Path(tmp) / 'result.json'
        demo = [sys.executable, '-m', 'aeroassist_ros.ros.nodes.demo']
        controller = subprocess.Popen([*demo, 'controller'], env=env, stdout=subprocess.DEVNULL,
                                      stderr=subprocess.DEVNULL)
        try:
            plant = subprocess.run([*demo, 'plant', '--steps', str(steps), '--result',
                                    str(result)], env=env, capture_output=True, text=True,
                                   timeout=300)
            if plant.returncode != 0:
                raise RuntimeError(plant.stderr)
        finally:
            controller.send_signal(2)
            controller.wait(30)
        data = json.loads(result.read_text())
        return {'rate': data['steps'] / data['wall_time_s']}


def main() -> int:
    """Run the benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--runs', type=int, default=5)
    parser.add_argument('--round-trips', type=int, default=3000)
    parser.add_argument('--role', choices=('ping', 'pong'), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role:
        _peer(args.role, args.round_trips)
        return 0
    env = _environment()
    bare = [_bare_run(env, args.round_trips) for _ in range(args.runs)]
    pair = [_lockstep_run(env, args.round_trips) for _ in range(args.runs)]
    bare_rate = statistics.median(r['rate'] for r in bare)
    pair_rate = statistics.median(r['rate'] for r in pair)
    bare_runs = ', '.join(f"{r['rate']:.0f}" for r in bare)
    pair_runs = ', '.join(f"{r['rate']:.0f}" for r in pair)
    p50 = statistics.median(r['p50_us'] for r in bare)
    print(f'bare rclpy ping-pong, 2 processes: {bare_rate:,.0f} round trips/s (median of '
          f'{args.runs}; runs {bare_runs}), p50 latency {p50:.0f} us')
    print(f'lockstep pair (plant + controller): {pair_rate:,.0f} steps/s (median of '
          f'{args.runs}; runs {pair_runs}), {pair_rate / bare_rate:.0%} of bare ping-pong')
    return 0


if __name__ == '__main__':
    sys.exit(main())
