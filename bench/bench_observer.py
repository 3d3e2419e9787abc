# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Observers cost the run nothing: lockstep rate alone and with a stalled subscriber on each view.

In one invocation, alternating, ``--runs`` times each: ``aeroassist run SCENARIO`` alone, then
the same run with a process subscribed (reliable, keep-all) to every per-step topic offered to
observers (:data:`aeroassist_ros.ros.contract.VIEWS`) that hangs as soon as the run's
publishers are matched (SIGSTOP): it never takes a message nor acknowledges one. Prints the
dynamics node's lockstep steps/s of each run, the medians and their ratio, and whether the
bags hold every message.

``--lockstep-topics`` adds stalled subscribers on the lockstep topics too (``state/vector``,
``controls``, ``/clock``); those stay reliable keep-all (the protocol between the nodes).

Usage: ``python bench/bench_observer.py [--runs 2] [--scenario case1] [--duration 200]``.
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


def stall(topics: list[str]) -> int:
    """
    Subscribe to ``topics`` (reliable, keep-all), then freeze: a hung observer.

    The process stops itself (SIGSTOP) once subscribed: it never takes a message, and its DDS
    participant never acknowledges one either (a hung RViz or ``ros2 topic echo``). End it with
    SIGKILL.
    """
    import signal

    import rclpy
    from rclpy.node import Node
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

    from aeroassist_ros.ros import ros_environment
    from aeroassist_ros.ros.contract import TOPICS
    from aeroassist_ros.ros.messages import message_class

    ros_environment()
    rclpy.init()
    node = Node('stalled_observer')
    qos = QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1,
                     reliability=ReliabilityPolicy.RELIABLE)
    keep = [node.create_subscription(message_class(TOPICS[t].type_name), t, lambda _: None, qos)
            for t in topics]
    deadline = time.monotonic() + 30.0
    while time.monotonic() < deadline and not all(s.get_publisher_count() for s in keep):
        time.sleep(0.01)  # matched with the run's publishers (started after this process)
    print(f'stalled on {len(keep)} topics', flush=True)
    os.kill(os.getpid(), signal.SIGSTOP)  # never spins, never acknowledges
    return 0


def _run(scenario: str, duration: float, env: dict) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        result = subprocess.run(
            [sys.executable, '-m', 'aeroassist_ros.cli', 'run', scenario, '--out', tmp,
             '--quiet', '--no-report', '--set', f'inverse.duration_s={duration}'],
            env=env, capture_output=True, text=True, timeout=1800)
        if result.returncode != 0:
            return {'ok': False, 'rate': 0.0, 'complete': False,
                    'error': (result.stdout + result.stderr)[-400:]}
        summary = json.loads((Path(tmp) / 'summary.json').read_text())
    return {'ok': True, 'rate': summary['lockstep_steps_per_s'],
            'complete': summary['completed'] and summary['bag_complete'],
            'messages': summary['bag_messages']}


def main() -> int:
    """Run the benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--runs', type=int, default=2)
    parser.add_argument('--scenario', default='case1')
    parser.add_argument('--duration', type=float, default=200.0, help='simulated time [s]')
    parser.add_argument('--lockstep-topics', action='store_true')
    parser.add_argument('--stall', nargs='*', help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.stall is not None:
        return stall(args.stall)
    from aeroassist_ros.ros.contract import VIEWS
    topics = list(VIEWS) + (['state/vector', 'controls', '/clock'] if args.lockstep_topics
                            else [])
    env = dict(os.environ, ROS_DOMAIN_ID=os.environ.get('ROS_DOMAIN_ID', '97'),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    alone, observed = [], []
    for _ in range(args.runs):
        alone.append(_run(args.scenario, args.duration, env))
        observer = subprocess.Popen([sys.executable, __file__, '--stall', *topics], env=env,
                                    stdout=subprocess.PIPE, text=True)
        try:
            observed.append(_run(args.scenario, args.duration, env))
        finally:
            observer.kill()  # stopped: only SIGKILL ends it
            observer.wait(10)
    median = statistics.median
    rate_alone = median(r['rate'] for r in alone)
    rate_observed = median(r['rate'] for r in observed)
    steps = round(args.duration / 0.1)
    print(f'{args.scenario}, {steps} steps, stalled subscribers on {", ".join(topics)}')

    def rates(runs: list) -> str:
        return ', '.join(f'{r["rate"]:.0f}' for r in runs)
    print(f'alone: {rate_alone:,.0f} steps/s (runs {rates(alone)})')
    print(f'with the stalled observer: {rate_observed:,.0f} steps/s (runs {rates(observed)}); '
          f'ratio {rate_observed / rate_alone:.2f}')
    for name, runs in (('alone', alone), ('observed', observed)):
        for r in runs:
            if not r['ok']:
                print(f'  a run {name} failed: {r["error"]}')
    print(f'every run completed with a complete bag: '
          f'{all(r["ok"] and r["complete"] for r in alone + observed)}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
