# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Recorder throughput: messages per second recorded with none lost, median of several runs.

A publisher process sends N ``sensor_msgs/JointState`` messages (4 names, reliable, keep-all,
retrying when back-pressure refuses a sample) at a target rate, or as fast as it can; the
recorder (``aeroassist_ros.ros.nodes.recorder``, another process) records them and stops after N.
From the bag: the count, the gaps in the publisher sequence numbers (lost messages), and the
recorded rate (messages over the span of their log times).

Usage: ``python bench/bench_recorder.py [--runs 3] [--messages 60000] [--rates 20000 0]``.
"""

import argparse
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


def _publish(count: int, rate: float) -> None:
    """Publish ``count`` messages at ``rate`` per second (0: flat out); a process of its own."""
    import rclpy
    from rclpy.duration import Duration
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState

    from aeroassist_ros.ros import runtime

    rclpy.init()
    node = rclpy.create_node('bench_publisher')
    qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE)
    publisher = node.create_publisher(JointState, '/bench', qos)
    runtime.wait_for_matched(publishers={publisher: 1}, timeout_s=30.0, what='bench')
    msg = JointState(name=['elevator', 'aileron', 'rudder', 'throttle'],
                     position=[0.1, 0.2, 0.3, 0.4])
    started = time.perf_counter()
    for k in range(count):
        if rate > 0 and k % 50 == 0:
            delay = started + k / rate - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
        msg.header.stamp.sec = k
        runtime.publish_reliably(publisher, msg, 30.0)
    elapsed = time.perf_counter() - started
    publisher.wait_for_all_acked(Duration(seconds=30))
    print(f'{count / elapsed:.0f}', flush=True)
    rclpy.try_shutdown()


def _run(env: dict, count: int, rate: float) -> dict:
    from aeroassist_ros.bags.reader import BagReader

    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / 'bag'
        recorder = subprocess.Popen(
            [sys.executable, '-m', 'aeroassist_ros.ros.nodes.recorder', '/bench', '-o', str(bag),
             '--max-messages', str(count)], env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE, text=True)
        publisher = subprocess.run(
            [sys.executable, str(Path(__file__).resolve()), '--role', 'publisher', '--messages',
             str(count), '--rates', str(rate)], env=env, capture_output=True, text=True,
            timeout=600)
        try:
            recorder.wait(60)
        except subprocess.TimeoutExpired:
            recorder.send_signal(2)
            recorder.wait(60)
        if publisher.returncode != 0:
            raise RuntimeError(publisher.stderr)
        with BagReader(bag) as reader:
            messages = reader.read(decode=False)
        times = [m.log_time_ns for m in messages]
        sequences = sorted(m.sequence for m in messages)
        lost = count - len(set(sequences))
        span = (max(times) - min(times)) / 1e9 if len(times) > 1 else float('nan')
        return {'recorded': len(messages), 'lost': lost, 'rate': (len(times) - 1) / span,
                'published_rate': float(publisher.stdout.strip().splitlines()[-1])}


def main() -> int:
    """Run the benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--runs', type=int, default=3)
    parser.add_argument('--messages', type=int, default=60000)
    parser.add_argument('--rates', type=float, nargs='+', default=[20000.0, 0.0],
                        help='publisher target rates [1/s] (0: as fast as possible)')
    parser.add_argument('--role', choices=('publisher',), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role:
        _publish(args.messages, args.rates[0])
        return 0
    env = _environment()
    for rate in args.rates:
        runs = [_run(env, args.messages, rate) for _ in range(args.runs)]
        target = f'{rate:,.0f}/s' if rate > 0 else 'as fast as possible'
        median = statistics.median(r['rate'] for r in runs)
        rates = ', '.join(f"{r['rate']:.0f}" for r in runs)
        lost = sum(r['lost'] for r in runs)
        published = statistics.median(r['published_rate'] for r in runs)
        print(f'publisher {target} (achieved {published:,.0f}/s): recorded {median:,.0f} '
              f'messages/s (median of {args.runs}; runs {rates}), {lost} lost of '
              f'{args.messages * args.runs}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
