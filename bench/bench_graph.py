# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Node-graph speed: lockstep rate against the core-only run and a bare rclpy ping-pong, and more.

In one run, each figure the median of ``--runs`` runs:

1. bare rclpy ping-pong between two processes (``bench_pingpong.py``'s), round trips/s;
2. the core-only run of the scenario (``run_inverse``, no ROS): steps/s of its loop, and the
   inverse engine's own time per step;
3. the graph in lockstep (``aeroassist_ros.ros.graph.run.run_graph``, four processes, recorded):
   steps/s of the dynamics node's loop, with where its time goes (integration, the other views
   of the state, publishing the request, waiting for the controls) and the inverse engine's
   time per step (its steps computed ahead on a predicted state count too); ratios to 1
   and 2; and the messaging cost per step (graph step time less the core's per-step
   compute) against the ping-pong round trip;
4. the recorder alone (``bench_recorder.py``'s): messages/s as fast as a publisher can, lost;
5. the main job: ``aeroassist run`` with its default scenario (graph, bag, summary, report) as
   a command, wall time, and each node's peak resident memory; then the same command
   ``--core-only``, and the ratio of the two wall times.

The first line names the ROS 2 distribution (rclpy), Python and numpy: run it in each venv
(``make bench`` and ``make bench ROS_DISTRO=kilted``).

Usage: ``python bench/bench_graph.py [--runs 3] [--scenario case3_nominal] [--duration 200]``.
"""

import argparse
import importlib.util
import json
import os
from pathlib import Path
import statistics
import subprocess
import sys
import tempfile
import time

HERE = Path(__file__).resolve().parent


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, HERE / f'{name}.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _core_rate(scenario: str, duration: float) -> dict:
    from aeroassist_ros.core.inverse.run import run_inverse
    from aeroassist_ros.core.mission.model import build_model, surface_limits
    from aeroassist_ros.core.mission.scenarios import load_scenario

    loaded = load_scenario(scenario, [f'inverse.duration_s={duration}'])
    model = build_model(loaded.vehicle)
    limits, rates = surface_limits(loaded.vehicle)
    marks = []

    def progress(t: float, total: float) -> None:
        marks.append((t, time.perf_counter()))
    run = run_inverse(loaded.config.inverse, model, limits, rates, progress)
    end = time.perf_counter()
    step = loaded.config.inverse.step_s
    first_t, first_wall = marks[0]
    steps = len(run.t) - round(first_t / step) - 1  # the steps after the first mark
    return {'rate': steps / (end - first_wall),
            'engine_ms': 1e3 * run.engine_time_s / len(run.t)}


def _graph_rate(scenario: str, duration: float) -> dict:
    from aeroassist_ros.bags.histories import read_graph_bag
    from aeroassist_ros.ros.graph.run import run_graph

    with tempfile.TemporaryDirectory() as tmp:
        summary = run_graph(scenario, tmp, [f'inverse.duration_s={duration}'], quiet=True)
        statuses = read_graph_bag(Path(tmp) / 'bag').statuses
    dynamics = {k: float(v) for k, v in statuses['dynamics'].values.items()
                if not k.startswith('published') and k != 'scenario'}
    inverse = statuses['inverse_simulation'].values
    steps = dynamics['step']
    per_step = {key: 1e3 * dynamics[f'{key}_time_s'] / steps
                for key in ('integrate', 'views', 'request', 'wait')}
    return {'rate': dynamics['steps_per_s'], 'per_step_ms': per_step,
            'engine_ms': 1e3 * float(inverse['engine_time_s']) / steps,
            'wall_s': summary['wall_time_s']}


def _main_job(env: dict, *extra: str) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        started = time.perf_counter()
        result = subprocess.run([sys.executable, '-m', 'aeroassist_ros.cli', 'run', '--out', tmp,
                                 '--quiet', *extra], env=env, capture_output=True, text=True,
                                timeout=1800)
        wall = time.perf_counter() - started
        if result.returncode != 0:
            raise RuntimeError(result.stdout + result.stderr)
        summary = json.loads((Path(tmp) / 'summary.json').read_text())
    return {'wall_s': wall, 'scenario': summary['scenario'], 'steps': summary['steps'],
            'rss': {n: e['peak_rss_MB'] for n, e in summary.get('nodes', {}).items()}}


def _distribution() -> str:
    """Name the ROS 2 distribution, rclpy, Python and numpy this benchmark runs on."""
    from importlib.metadata import distributions, version
    import platform
    names = {d.metadata['Name'].lower() for d in distributions()}
    distro = 'Jazzy' if 'ros-jazzy-rclpy' in names else 'Kilted' if version(
        'ros-rclpy').startswith('9.') else 'unknown'
    return (f'ROS 2 {distro} (rclpy {version("ros-rclpy")}), CPython {platform.python_version()}, '
            f'numpy {version("numpy")}')


def main() -> int:
    """Run the benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--runs', type=int, default=3)
    parser.add_argument('--scenario', default='case3_nominal')
    parser.add_argument('--duration', type=float, default=200.0,
                        help='simulated duration of the lockstep runs [s]')
    parser.add_argument('--round-trips', type=int, default=3000)
    parser.add_argument('--messages', type=int, default=60000)
    parser.add_argument('--no-main-job', action='store_true')
    args = parser.parse_args()
    pingpong, recorder = _load('bench_pingpong'), _load('bench_recorder')
    env = pingpong._environment()
    shared = ('AMENT_PREFIX_PATH', 'ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE', 'ROS_LOG_DIR')
    os.environ.update({k: env[k] for k in shared})
    median = statistics.median

    print(_distribution())
    bare = [pingpong._bare_run(env, args.round_trips)['rate'] for _ in range(args.runs)]
    core = [_core_rate(args.scenario, args.duration) for _ in range(args.runs)]
    graph = [_graph_rate(args.scenario, args.duration) for _ in range(args.runs)]
    bare_rate = median(bare)
    core_rate = median(r['rate'] for r in core)
    graph_rate = median(r['rate'] for r in graph)
    core_engine = median(r['engine_ms'] for r in core)
    graph_engine = median(r['engine_ms'] for r in graph)
    parts = {key: median(r['per_step_ms'][key] for r in graph)
             for key in ('integrate', 'views', 'request', 'wait')}
    core_step_ms = 1e3 / core_rate
    graph_step_ms = 1e3 / graph_rate
    messaging_ms = graph_step_ms - core_step_ms
    steps = round(args.duration / 0.1)

    def runs(values: list) -> str:
        return ', '.join(f'{v:.0f}' for v in values)
    print(f'bare rclpy ping-pong, 2 processes: {bare_rate:,.0f} round trips/s '
          f'({1e3 / bare_rate:.2f} ms; runs {runs(bare)})')
    print(f'core-only {args.scenario} ({steps} steps): {core_rate:,.0f} steps/s '
          f'({core_step_ms:.2f} ms/step, of which inverse engine {core_engine:.2f} ms; runs '
          f'{runs([r["rate"] for r in core])})')
    print(f'graph lockstep, same scenario, 4 processes, recorded: {graph_rate:,.0f} steps/s '
          f'({graph_step_ms:.2f} ms/step; runs {runs([r["rate"] for r in graph])})')
    print(f'  ratios: {graph_rate / core_rate:.0%} of core-only, {graph_rate / bare_rate:.0%} '
          f'of bare ping-pong')
    print(f'  dynamics node per step: integrate {parts["integrate"]:.2f} ms, other views of '
          f'the state {parts["views"]:.2f} ms, publish /clock + state {parts["request"]:.2f} ms,'
          f' wait for the controls {parts["wait"]:.2f} ms; inverse engine '
          f'{graph_engine:.2f} ms per step (with speculation, mostly computed ahead while the '
          'dynamics node integrates and publishes)')
    print(f'  messaging cost per step (graph step - core step): {messaging_ms:.2f} ms, '
          f'{messaging_ms / (1e3 / bare_rate):.1f}x a bare round trip; lockstep rate without '
          f'the compute: {1e3 / messaging_ms:,.0f} steps/s = '
          f'{1e3 / messaging_ms / bare_rate:.0%} of bare ping-pong')

    recorded = [recorder._run(env, args.messages, 0.0) for _ in range(args.runs)]
    print(f'recorder, publisher as fast as possible: {median(r["rate"] for r in recorded):,.0f} '
          f'messages/s recorded (runs {runs([r["rate"] for r in recorded])}), '
          f'{sum(r["lost"] for r in recorded)} lost of {args.messages * args.runs}')
    if not args.no_main_job:
        job = _main_job(env)
        rss = ', '.join(f'{n} {v:.0f} MB' for n, v in job['rss'].items())
        core_job = _main_job(env, '--core-only')
        print(f'main job (aeroassist run, default scenario {job["scenario"]}, {job["steps"]} '
              f'steps, graph + bag + summary + report): {job["wall_s"]:.1f} s wall; peak '
              f'resident memory: {rss}')
        print(f'  the same --core-only (summary + report): {core_job["wall_s"]:.1f} s wall; '
              f'graph / core-only = {job["wall_s"] / core_job["wall_s"]:.2f}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
