# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the inverse simulation (core only): steps per second, wall time, growth, memory.

Prints, for each of the paper's maneuvers (scenarios case1 ... case3_redundant), the median
over ``--repeats`` runs of: the inverse steps per second (c.g. and attitude levels, the
verification integration excluded, as the issue asks), the wall time of the whole run
(integration and I/O included) and the peak resident memory, and the redundant problem's rate
as a share of the nominal one's (case 3, same invocation); then the time per step of case 1
at growing durations (linear growth means a constant time per step). Each run is a separate
process, so memory and caches do not leak between runs; the compiled functions are built
once beforehand (their disk cache is what a user's second run sees).

Usage: ``.venv/bin/python bench/bench_inverse.py [--repeats 3] [--quick]``
"""

import argparse
import json
import statistics
import subprocess
import sys

SCENARIOS = ('case1', 'case1_onoff', 'case2', 'case3_nominal', 'case3_redundant')
TARGET_STEPS_PER_S = 5000.0
#: The redundant problem's steps/s over the nominal one's, in the same invocation [1].
REDUNDANT_RATIO_TARGET = 0.5


def worker(name: str, duration: float | None) -> None:
    """Run one scenario and print its figures as JSON (in a fresh process)."""
    import resource
    import time

    from aeroassist_ros.core.mission.runner import run_inverse_scenario
    from aeroassist_ros.core.mission.scenarios import load_scenario

    overrides = [f'inverse.duration_s={duration}'] if duration else []
    scenario = load_scenario(name, overrides)
    started = time.perf_counter()
    _, summary = run_inverse_scenario(scenario)
    wall = time.perf_counter() - started
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(json.dumps({'steps': summary['steps'], 'engine_s': summary['engine_time_s'],
                      'wall_s': wall, 'peak_mb': peak_mb}))


def measure(name: str, duration: float | None = None) -> dict:
    """Run ``worker`` in a subprocess and return its figures."""
    args = [sys.executable, __file__, '--worker', name]
    if duration:
        args += ['--duration', str(duration)]
    result = subprocess.run(args, capture_output=True, text=True, check=True, timeout=3600)
    return json.loads(result.stdout.strip().splitlines()[-1])


def main() -> int:
    """Print the benchmark figures."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--quick', action='store_true', help='100 s of each maneuver only')
    parser.add_argument('--worker')
    parser.add_argument('--duration', type=float)
    args = parser.parse_args()
    if args.worker:
        worker(args.worker, args.duration)
        return 0
    duration = 100.0 if args.quick else None
    for name in SCENARIOS:   # build the compiled functions once (disk cache)
        measure(name, 1.0)
    print(f'inverse simulation, core only, median of {args.repeats} runs '
          f'({"100 s of each maneuver" if args.quick else "full maneuvers"}):')
    print(f'  {"scenario":16s} {"steps":>6s} {"steps/s":>9s} {"wall [s]":>9s} '
          f'{"peak RSS [MB]":>14s}')
    rates = []
    for name in SCENARIOS:
        runs = [measure(name, duration) for _ in range(args.repeats)]
        rate = statistics.median(r['steps'] / r['engine_s'] for r in runs)
        rates.append(rate)
        print(f'  {name:16s} {runs[0]["steps"]:6d} {rate:9.0f} '
              f'{statistics.median(r["wall_s"] for r in runs):9.2f} '
              f'{max(r["peak_mb"] for r in runs):14.0f}')
    nominal, redundant = (rates[SCENARIOS.index(n)] for n in ('case3_nominal', 'case3_redundant'))
    print(f'  case3_redundant at {100.0 * redundant / nominal:.0f} % of the steps/s of '
          f'case3_nominal (target at least {100.0 * REDUNDANT_RATIO_TARGET:.0f} %: '
          f'{"met" if redundant >= REDUNDANT_RATIO_TARGET * nominal else "missed"})')
    print(f'  target {TARGET_STEPS_PER_S:.0f} steps/s: '
          f'{"met" if min(rates) >= TARGET_STEPS_PER_S else "missed"} '
          f'(lowest {min(rates):.0f} steps/s)')
    print('growth with the number of steps (case1, median engine time per step):')
    for seconds in (50.0, 100.0, 200.0, 400.0):
        runs = [measure('case1', seconds) for _ in range(args.repeats)]
        per_step = statistics.median(r['engine_s'] / r['steps'] for r in runs)
        print(f'  {runs[0]["steps"]:6d} steps: {per_step * 1e6:7.1f} us/step, engine '
              f'{statistics.median(r["engine_s"] for r in runs):6.2f} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())
