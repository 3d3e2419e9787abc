# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of the optimal-control planner on Betts' shuttle maximum-crossrange reentry.

Prints, as medians of several runs in fresh solver objects (one Python process):

1. the 150-collocation-point Radau problem (50 intervals of degree 3), building included:
   problem declaration, transcription, ``nlpsol`` construction, IPOPT solve, iterations and the
   final latitude against Betts, for both cases and for SX and MX graphs;
2. where the time of one solve goes (IPOPT's function-evaluation timers; the rest is IPOPT
   itself: MUMPS factorizations, line search, bookkeeping);
3. growth with the number of collocation points;
4. multiple shooting at the same scale;
5. a multi-start from a grid of starting guesses.

Run: ``.venv/bin/python bench/bench_planner.py [--repeats N] [--quick]``.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
import functools
import itertools
import statistics
import time
from typing import Any

from aeroassist_ros.core.planner import multi_start, MultipleShooting, OcpSolver, RadauCollocation
from aeroassist_ros.core.planner.problems.shuttle import (BETTS_FINAL_LATITUDE_DEG,
                                                          final_latitude_deg, shuttle_guess,
                                                          shuttle_problem, ShuttleSettings)

EVALUATIONS = ('nlp_f', 'nlp_g', 'nlp_grad_f', 'nlp_jac_g', 'nlp_hess_l')


def run_once(case: str, transcription_factory: Callable[[], Any],
             repeats: int) -> dict[str, Any]:
    """Declare, transcribe, build and solve ``repeats`` times; return medians and the first."""
    rows: list[dict[str, Any]] = []
    for _ in range(repeats):
        start = time.perf_counter()
        settings = ShuttleSettings(limit_heat_rate=case == 'heat_limited')
        problem = shuttle_problem(settings)
        guess = shuttle_guess(problem, settings)
        declared = time.perf_counter()
        solver = OcpSolver(problem, transcription_factory())
        built = time.perf_counter()
        solution = solver.solve(guess)
        done = time.perf_counter()
        rows.append({
            'declare': declared - start, 'transcribe': solver.discretize_time_s,
            'nlpsol': solver.build_time_s - solver.discretize_time_s,
            'solve': done - built, 'total': done - start, 'iterations': solution.iterations,
            'latitude': final_latitude_deg(solution), 'final_time': solution.final_time_s,
            'size': solver.nlp.size,
            **{key: solution.timings.get(f't_wall_{key}', 0.0) for key in EVALUATIONS}})
    median = {key: statistics.median(r[key] for r in rows) for key in rows[0]
              if key != 'size'}
    median['size'] = rows[0]['size']
    median['first_total'] = rows[0]['total']
    return median


def relative_error(case: str, latitude: float) -> float:
    """Relative error of a final latitude against Betts."""
    return abs(latitude - BETTS_FINAL_LATITUDE_DEG[case]) / BETTS_FINAL_LATITUDE_DEG[case]


def section_reference(repeats: int) -> None:
    """Section 1 and 2: the 150-point problem, building included, and its time breakdown."""
    print('1. Shuttle, Radau 50 intervals x degree 3 = 150 collocation points, building '
          f'included (median of {repeats})')
    header = (f'{"case":<14}{"graph":<6}{"declare":>9}{"transcr.":>9}{"nlpsol":>9}'
              f'{"solve":>9}{"total":>9}{"1st run":>9}{"iter":>6}{"theta_f":>11}{"rel.err":>9}'
              f'{"t_f":>9}')
    print(header)
    breakdowns = {}
    for case in ('unconstrained', 'heat_limited'):
        for graph in ('SX', 'MX'):
            m = run_once(case, functools.partial(RadauCollocation, 50, 3, symbolic=graph),
                         repeats)
            breakdowns[(case, graph)] = m
            print(f'{case:<14}{graph:<6}{m["declare"]:9.3f}{m["transcribe"]:9.3f}'
                  f'{m["nlpsol"]:9.3f}{m["solve"]:9.3f}{m["total"]:9.3f}{m["first_total"]:9.3f}'
                  f'{m["iterations"]:6.0f}{m["latitude"]:11.5f}'
                  f'{relative_error(case, m["latitude"]):9.1e}{m["final_time"]:9.2f}')
    print('   (times in s; Betts: theta_f = 34.1412 deg, t_f = 2008.59 s unconstrained; '
          '30.6255 deg, 2198.67 s heat-limited)')
    print()
    print('2. Where the time of one IPOPT solve goes (median, ms)')
    print(f'{"case":<14}{"graph":<6}' + ''.join(f'{k:>11}' for k in EVALUATIONS)
          + f'{"IPOPT rest":>12}{"solve":>9}{"per iter":>10}')
    for (case, graph), m in breakdowns.items():
        evaluations = sum(m[k] for k in EVALUATIONS)
        print(f'{case:<14}{graph:<6}' + ''.join(f'{1e3 * m[k]:11.1f}' for k in EVALUATIONS)
              + f'{1e3 * (m["solve"] - evaluations):12.1f}{1e3 * m["solve"]:9.1f}'
              f'{1e3 * m["solve"] / m["iterations"]:10.2f}')
    print()


def section_growth(repeats: int, sizes: list[int]) -> None:
    """Section 3: growth with the number of collocation points (degree 3)."""
    print(f'3. Growth with the number of collocation points (Radau degree 3, unconstrained, '
          f'median of {repeats})')
    print(f'{"points":>7}{"graph":>6}{"vars":>7}{"cons":>7}{"build":>9}{"solve":>9}'
          f'{"total":>9}{"iter":>6}{"ms/iter":>9}{"theta_f":>11}{"rel.err":>9}')
    for points in sizes:
        for graph in ('SX', 'MX'):
            m = run_once('unconstrained',
                         functools.partial(RadauCollocation, points // 3, 3, symbolic=graph),
                         repeats)
            build = m['transcribe'] + m['nlpsol']
            n_var, n_con = m['size']
            print(f'{points:7d}{graph:>6}{n_var:7d}{n_con:7d}{build:9.3f}{m["solve"]:9.3f}'
                  f'{m["total"]:9.3f}{m["iterations"]:6.0f}'
                  f'{1e3 * m["solve"] / m["iterations"]:9.2f}{m["latitude"]:11.5f}'
                  f'{relative_error("unconstrained", m["latitude"]):9.1e}')
    print()


def section_shooting(repeats: int, intervals: list[int]) -> None:
    """Section 4: multiple shooting (RK4, 2 substeps, linear controls)."""
    print(f'4. Multiple shooting, RK4 2 substeps, piecewise-linear controls (median of '
          f'{repeats})')
    print(f'{"case":<14}{"intervals":>10}{"graph":>6}{"build":>9}{"solve":>9}{"total":>9}'
          f'{"iter":>6}{"theta_f":>11}{"rel.err":>9}')
    for case in ('unconstrained', 'heat_limited'):
        for n in intervals:
            for graph in ('MX', 'SX') if n <= 50 else ('MX',):
                m = run_once(case, functools.partial(MultipleShooting, n, 2, 'linear',
                                                     symbolic=graph), repeats)
                build = m['transcribe'] + m['nlpsol']
                print(f'{case:<14}{n:10d}{graph:>6}{build:9.3f}{m["solve"]:9.3f}'
                      f'{m["total"]:9.3f}{m["iterations"]:6.0f}{m["latitude"]:11.5f}'
                      f'{relative_error(case, m["latitude"]):9.1e}')
    print()


def section_multistart(quick: bool) -> None:
    """Section 5: one built solver, a grid of documented starting guesses."""
    print('5. Multi-start on one built solver (Radau 50 x 3, SX): grid of starting guesses')
    for case in ('unconstrained', 'heat_limited'):
        settings = ShuttleSettings(limit_heat_rate=case == 'heat_limited')
        problem = shuttle_problem(settings)
        solver = OcpSolver(problem, RadauCollocation(50, 3))
        grid = list(itertools.product((5.0, 17.0, 30.0), (-20.0, -60.0, -85.0),
                                      (10.0, 30.0), (1500.0, 2500.0)))
        if quick:
            grid = grid[::6]
        guesses = {
            f'alpha {a:g}, bank {b:g}, theta_f {th:g}, t_f {tf:g}': shuttle_guess(
                problem, settings.with_overrides({
                    'guess_angle_of_attack_deg': a, 'guess_initial_bank_deg': b,
                    'guess_final_latitude_deg': th, 'guess_final_time_s': tf}))
            for a, b, th, tf in grid}
        start = time.perf_counter()
        result = multi_start(solver, guesses)
        elapsed = time.perf_counter() - start
        solutions = [a.solution for a in result.converged if a.solution is not None]
        latitudes = [final_latitude_deg(s) for s in solutions]
        iterations = [s.iterations for s in solutions]
        print(f'{case:<14} {len(result.converged)}/{len(guesses)} converged in {elapsed:.2f} s '
              f'({elapsed / len(guesses):.3f} s per start); theta_f from {min(latitudes):.5f} '
              f'to {max(latitudes):.5f} deg; iterations {min(iterations)}-{max(iterations)}; '
              f'best: {result.best_label}')
    print()


def main() -> None:
    """Run all sections."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--repeats', type=int, default=5, help='runs per median (default 5)')
    parser.add_argument('--quick', action='store_true', help='fewer sizes and starts')
    args = parser.parse_args()
    repeats = max(1, args.repeats)
    section_reference(repeats)
    sizes = [30, 90, 150, 300] if args.quick else [30, 60, 90, 150, 240, 360, 600]
    section_growth(max(1, repeats - 2), sizes)
    section_shooting(max(1, repeats - 2), [50, 150] if args.quick else [50, 100, 150])
    section_multistart(args.quick)


if __name__ == '__main__':
    main()
