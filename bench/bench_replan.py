# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the closed loop's warm re-plans (receding horizon during the optimal pass).

Plans the scenario once, then flies its pass core-only with re-planning on and prints:

1. the re-plans: count, accepted, IPOPT iterations and wall time per solve, median and worst
   (the target is a median of at most 1 s on the development machine), the build time of the
   re-plan program (once per run);
2. the main job: wall time of the closed-loop pass against the open-loop pass of the same
   plan (inverse simulation, 6-DOF integration and exit guidance), and the engine's steps/s.

Run: ``.venv/bin/python bench/bench_replan.py [--scenario optimal_10deg_closed_loop]
[--period 100] [--max-duration 0] [--set KEY=VALUE ...]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

from aeroassist_ros.core.mission.optimal import plan_for_scenario, run_optimal_scenario
from aeroassist_ros.core.mission.scenarios import load_scenario


def main() -> None:
    """Parse the options, plan, fly open and closed loop, print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--scenario', default='optimal_10deg_closed_loop')
    parser.add_argument('--period', type=float, default=0.0,
                        help="guidance.replan_period_s (0: the scenario's)")
    parser.add_argument('--max-duration', type=float, default=0.0,
                        help='inverse.max_duration_s (0: the whole window)')
    parser.add_argument('--set', action='append', default=[], metavar='KEY=VALUE')
    args = parser.parse_args()
    overrides = list(args.set)
    if args.period > 0.0:
        overrides.append(f'guidance.replan_period_s={args.period}')
    if args.max_duration > 0.0:
        overrides.append(f'inverse.max_duration_s={args.max_duration}')
    scenario = load_scenario(args.scenario, overrides)
    if not scenario.config.guidance.enabled:
        raise SystemExit(f'{args.scenario}: guidance.replan_period_s is 0 (give --period)')
    started = time.perf_counter()
    plan = plan_for_scenario(scenario)
    print(f'plan: {time.perf_counter() - started:.1f} s, m_p/m_i {plan.propellant_fraction:.4f}')
    open_loop = load_scenario(args.scenario, [*overrides, 'guidance.replan_period_s=0'])
    tick = time.perf_counter()
    _, reference = run_optimal_scenario(open_loop, plan=plan)
    open_wall = time.perf_counter() - tick
    tick = time.perf_counter()
    _, summary = run_optimal_scenario(scenario, plan=plan)
    closed_wall = time.perf_counter() - tick
    replan = summary['replan']
    records = replan['records']
    times = [r['solve_time_s'] for r in records]
    iterations = [r['iterations'] for r in records]
    print(f"re-plans: {replan['attempts']} every {replan['period_s']:g} s, "
          f"{replan['accepted']} accepted, program built in {replan['build_time_s']:.2f} s")
    if times:
        print(f'  warm re-plan solve time: median {statistics.median(times):.3f} s, worst '
              f'{max(times):.3f} s (target: median <= 1 s)')
        print(f'  IPOPT iterations: median {statistics.median(iterations):g}, worst '
              f'{max(iterations)}')
    for r in records:
        print(f"  {r['plan_id']:3d} t = {r['time_s']:7.1f} s  {r['status']:<28s} "
              f"{r['iterations']:4d} it  {r['solve_time_s']:6.3f} s")
    print(f'main job: closed loop {closed_wall:.1f} s, open loop {open_wall:.1f} s '
          f"({summary['steps']} steps; engine {summary['engine_steps_per_s']:.0f} steps/s "
          f"closed, {reference['engine_steps_per_s']:.0f} open)")


if __name__ == '__main__':
    main()
