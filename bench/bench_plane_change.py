# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark and results of the aeroassisted plane-change planner (default settings).

Sections (median of several runs where timed):

1. cold start: a fresh Python process imports the package, loads the vehicle and the
   atmosphere, declares and builds the problem and plans Delta i_f (1, 5, 10, 20, 30 deg) for
   each vehicle: wall time to the solved plan and to the checked result (with the mesh
   refinements a missed re-integration triggers), IPOPT iterations of all solves;
2. warm process: the same plans with the planner object already built;
3. mesh-refinement study (5 and 10 deg, each vehicle; every mesh started from the same coarse
   solution): solve time, iterations, time per iteration, propellant and its change from the
   previous mesh, the re-integration error;
4. multi-start spread: every documented guess variant on the coarse mesh, each vehicle;
5. the 5 and 10 deg results beside the paper, and the sweep Delta i_f = 1...30 deg against
   the all-propulsive reference, with the crossover angle;
6. independent cold starts over 1...30 deg (robustness of the documented guess);
7. the thrust regularisation option: propellant with and without it.

Run: ``.venv/bin/python bench/bench_plane_change.py [--repeats N] [--sections 1,2,3,4,5]
[--vehicles reference_spacecraft reference_spacecraft_rarefied]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

from aeroassist_ros.core.planner import PlannerError, TranscriptionSettings
from aeroassist_ros.core.planner.problems.plane_change import (GUESS_VARIANTS, PlaneChangeConfig,
                                                               PlaneChangePlanner)
import numpy as np

COLD = """
import json, time
start = time.perf_counter()
from aeroassist_ros.core.planner.problems.plane_change import PlaneChangePlanner
from aeroassist_ros.core.models.vehicle import load_vehicle
planner = PlaneChangePlanner(vehicle=load_vehicle({vehicle!r}))
before = time.perf_counter() - start
result = planner.solve({delta_i})
solved = before + result.planning_time_s
check = result.reintegration
print(json.dumps({{'solved': solved, 'planned': solved,
                   'checked': time.perf_counter() - start,
                   'iterations': sum(result.iterations.values()),
                   'by_solve': result.iterations, 'stages': result.timings,
                   'propellant': result.propellant_fraction, 'intervals': result.intervals,
                   'lands': check.lands_in_target and check.limits_respected,
                   'radius_error_m': check.radius_error_m}}))
"""

PAPER = {5.0: {'propellant': 0.12, 'propulsive': 0.17, 'thrust': '21.8 kN, 1984-2131 s'},
         10.0: {'propellant': 0.22, 'propulsive': 0.30, 'thrust': '58 kN, 1853-1968 s'}}


def section_cold(repeats: int, vehicles: list[str], angles: list[float]) -> None:
    """Section 1: fresh processes."""
    print(f'1. Cold start in a fresh process (import, vehicle, atmosphere, problem, solver build, '
          f'guesses, multi-start, final mesh, coast refinement, re-integration and the mesh '
          f'refinements it asks for), median of {repeats}')
    print('   solved: the checked plan; total: the whole process')
    for vehicle in vehicles:
        print(f'  {vehicle}')
        print(f'{"Delta i":>8}{"solved s":>10}{"total s":>9}{"iter":>6}{"mesh":>6}'
              f'{"m_p/m_i":>9}{"lands":>7}  stages (median s)')
        for delta_i in angles:
            rows = []
            for _ in range(repeats):
                out = subprocess.run([sys.executable, '-c',
                                      COLD.format(delta_i=delta_i, vehicle=vehicle)],
                                     capture_output=True, text=True, check=True)
                rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
            stages = {k: statistics.median(r['stages'].get(k, 0.0) for r in rows)
                      for k in rows[0]['stages']}
            print(f'{delta_i:8.1f}{statistics.median(r["solved"] for r in rows):10.2f}'
                  f'{statistics.median(r["checked"] for r in rows):9.2f}'
                  f'{statistics.median(r["iterations"] for r in rows):6.0f}'
                  f'{rows[0]["intervals"]:6d}'
                  f'{rows[0]["propellant"]:9.4f}{str(all(r["lands"] for r in rows)):>7}  '
                  + ', '.join(f'{k[:-2]} {v:.2f}' for k, v in stages.items()))
    print()


def section_warm(repeats: int) -> None:
    """Section 2: planner object built once."""
    print(f'2. Warm process: planner built once, median of {repeats} plans (validate=False)')
    planner = PlaneChangePlanner()
    planner.solve(10.0, validate=False)
    print(f'{"Delta i":>8}{"plan s":>9}{"IPOPT s":>9}{"iter":>6}{"m_p/m_i":>9}')
    for delta_i in (5.0, 10.0):
        rows = []
        for _ in range(repeats):
            start = time.perf_counter()
            result = planner.solve(delta_i, validate=False)
            rows.append((time.perf_counter() - start, result.solve_time_s,
                         sum(result.iterations.values()), result.propellant_fraction))
        columns = ((0, 9, 2), (1, 9, 2), (2, 6, 0), (3, 9, 4))
        print(f'{delta_i:8.1f}' + ''.join(f'{statistics.median(r[k] for r in rows):{w}.{p}f}'
                                          for k, w, p in columns))
    print()


def section_growth(repeats: int, meshes: list[tuple[int, int]], vehicles: list[str]) -> None:
    """Section 3: mesh-refinement study."""
    print('3. Mesh refinement (each mesh started from the same coarse solution; median of '
          f'{repeats}; no automatic refinement: the mesh as given)')
    for vehicle in vehicles:
        for delta_i in (5.0, 10.0):
            print(f'  {vehicle}, {delta_i:g} deg')
            _growth(repeats, meshes, vehicle, delta_i)
    print()


def _growth(repeats: int, meshes: list[tuple[int, int]], vehicle: str, delta_i: float) -> None:
    from aeroassist_ros.core.models.vehicle import load_vehicle
    planner = PlaneChangePlanner(PlaneChangeConfig().with_overrides({'mesh_refinements': 0}),
                                 load_vehicle(vehicle))
    coarse = planner.solve(delta_i, validate=False,
                           transcription=planner.config.coarse_transcription)
    print(f'{"mesh":>7}{"points":>7}{"vars":>7}{"build s":>9}{"solve s":>9}{"iter":>6}'
          f'{"ms/iter":>9}{"m_p/m_i":>10}{"change":>10}{"a err m":>9}{"lands":>7}')
    previous = None
    for intervals, degree in meshes:
        settings = TranscriptionSettings(intervals=intervals, degree=degree, control='linear')
        times = []
        result = None
        start = time.perf_counter()
        solver = planner.solver(settings)
        build = time.perf_counter() - start
        for _ in range(repeats):
            start = time.perf_counter()
            solution = solver.solve(coarse.solution, coarse.constants)
            times.append(time.perf_counter() - start)
        result = planner.solve(delta_i, warm_start=coarse, transcription=settings)
        check = result.reintegration
        median = statistics.median(times)
        change = (f'{result.propellant_fraction - previous:+10.1e}' if previous is not None
                  else f'{"":>10}')
        previous = result.propellant_fraction
        print(f'{intervals:3d}x{degree:<3d}{intervals * degree:7d}{solver.nlp.size[0]:7d}'
              f'{build:9.2f}{median:9.2f}{solution.iterations:6d}'
              f'{1e3 * median / max(solution.iterations, 1):9.1f}'
              f'{result.propellant_fraction:10.5f}{change}{check.radius_error_m:9.0f}'
              f'{str(check.lands_in_target):>7}')


def section_spread(vehicles: list[str]) -> None:
    """Section 4: every guess variant on the coarse mesh."""
    from aeroassist_ros.core.models.vehicle import load_vehicle
    for vehicle in vehicles:
        print(f'4. Multi-start spread: every documented guess variant, coarse mesh (8 x 5), '
              f'{vehicle}')
        _spread(PlaneChangePlanner(vehicle=load_vehicle(vehicle)))


def _spread(planner: PlaneChangePlanner) -> None:
    solver = planner.coarse_solver()
    for delta_i in (5.0, 10.0, 20.0):
        constants = planner.problem.constants_for(delta_i)
        guesses = planner.guesses(delta_i, len(GUESS_VARIANTS))
        values = []
        for label, guess in guesses.items():
            start = time.perf_counter()
            try:
                solution = solver.solve(guess, constants)
                values.append(solution.objective)
                text = f'{solution.objective:.5f} ({solution.iterations} it)'
            except PlannerError as error:
                text = f'failed: {error.status} ({error.iterations} it)'
            print(f'  {delta_i:4.1f} deg  {label:<36} {text}  {time.perf_counter() - start:.2f} s')
        if values:
            print(f'  {delta_i:4.1f} deg  best {min(values):.5f}, worst {max(values):.5f}, '
                  f'spread {max(values) - min(values):.5f}')
    print()


def section_results(sweep: list[float]) -> None:
    """Section 5: the paper's cases and the sweep with the crossover."""
    print('5. Results (default settings)')
    planner = PlaneChangePlanner()
    for delta_i in (5.0, 10.0):
        result = planner.solve(delta_i)
        s = result.summary()
        paper = PAPER[delta_i]
        print(f'  Delta i_f = {delta_i:g} deg: m_p/m_i = {s["propellant_fraction"]:.4f} '
              f'(paper {paper["propellant"]}); all-propulsive '
              f'{s["propulsive_comparison"]["single"]["propellant_fraction"]:.4f} single, '
              f'{s["propulsive_comparison"]["propellant_fraction"]:.4f} best (paper '
              f'{paper["propulsive"]})')
        for impulse in s['impulses']:
            print(f'    {impulse["name"]:<16} t = {impulse["time_s"]:7.1f} s, |dv| = '
                  f'{impulse["magnitude_m_s"]:6.1f} m/s (up/east/north '
                  f'{", ".join(f"{c:.1f}" for c in impulse["up_east_north_m_s"])})')
        for arc in s['thrust_arcs']:
            print(f'    thrust arc {arc["start_s"]:7.1f}-{arc["end_s"]:7.1f} s, mean '
                  f'{arc["mean_thrust_N"] / 1e3:.2f} kN, peak {arc["peak_thrust_N"] / 1e3:.2f} kN '
                  f'(paper {paper["thrust"]})')
        check = s['reintegration']
        print(f'    pass {s["timeline_s"]["interface_entry"]:.0f}-'
              f'{s["timeline_s"]["interface_exit"]:.0f} s, lowest {s["min_altitude_m"] / 1e3:.1f} '
              f'km; heat rate max {s["max_heat_rate_W_cm2"]:.2f} W/cm^2, wall '
              f'{s["max_wall_temperature_K"]:.1f} K; re-integration a-r '
              f'{check["radius_error_m"]:.0f} m, e {check["eccentricity"]:.1e}, i '
              f'{check["inclination_deg"]:.4f} deg')
    print()
    print(f'  Sweep (continuation; m_p/m_i): {"Delta i":>7} {"aeroassisted":>12} '
          f'{"propulsive":>11} {"single imp.":>11} {"saving":>8} {"lands":>6}')
    results = planner.sweep(sweep, validate=True)
    aero = np.array([r.propellant_fraction for r in results])
    prop = np.array([r.propulsive.best.propellant_fraction for r in results])
    for value, result, a, p in zip(sweep, results, aero, prop):
        print(f'  {"":31}{value:7.1f} {a:12.4f} {p:11.4f} '
              f'{result.propulsive.single.propellant_fraction:11.4f} {p - a:8.4f} '
              f'{str(result.reintegration.lands_in_target):>6}')
    diff = prop - aero
    crossings = [k for k in range(len(diff) - 1) if diff[k] <= 0 < diff[k + 1]]
    if crossings:
        k = crossings[0]
        angle = sweep[k] + (sweep[k + 1] - sweep[k]) * (-diff[k]) / (diff[k + 1] - diff[k])
        print(f'  crossover: the aeroassisted plane change needs less propellant above '
              f'{angle:.2f} deg (linear interpolation between {sweep[k]:g} and '
              f'{sweep[k + 1]:g} deg)')
    elif np.all(diff > 0):
        print(f'  crossover: below {sweep[0]:g} deg (aeroassisted cheaper over the whole sweep)')
    else:
        print('  crossover: none in the sweep (propulsive cheaper throughout)')


def section_cold_starts(values: list[float]) -> None:
    """Section 6: every Delta i_f from the documented guesses alone (no continuation)."""
    print('6. Independent cold starts (documented guesses, default multi-start, no '
          'continuation)')
    planner = PlaneChangePlanner()
    for value in values:
        start = time.perf_counter()
        try:
            result = planner.solve(value)
            check = result.reintegration
            print(f'  {value:5.1f} deg  m_p/m_i {result.propellant_fraction:.4f}  iterations '
                  f'{sum(result.iterations.values()):4d}  {time.perf_counter() - start:5.2f} s  '
                  f'best start: {result.best_start}; lands {check.lands_in_target} '
                  f'(a - r {check.radius_error_m:.0f} m)')
        except PlannerError as error:
            print(f'  {value:5.1f} deg  FAILED: {error}')
    print()


def section_regularization(weight: float) -> None:
    """Section 7: the thrust regularisation option and what it costs."""
    config = PlaneChangeConfig().with_overrides({'thrust_regularization': weight})
    result = PlaneChangePlanner(config).solve(10.0)
    print(f'7. Thrust regularisation w = {weight:g} (10 deg): propellant with it '
          f'{result.propellant_fraction:.5f}, re-solved without it '
          f'{result.propellant_fraction_unregularized:.5f}; thrust arcs '
          + '; '.join(f'{a.start_s:.0f}-{a.end_s:.0f} s mean {a.mean_thrust_N / 1e3:.2f} kN'
                      for a in result.thrust_arcs))
    print()


def main() -> None:
    """Run the selected sections."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--repeats', type=int, default=5, help='runs per median (default 5)')
    parser.add_argument('--sections', default='1,2,3,4,5,6,7', help='comma-separated sections')
    parser.add_argument('--quick', action='store_true', help='fewer meshes and sweep points')
    parser.add_argument('--vehicles', nargs='+',
                        default=['reference_spacecraft', 'reference_spacecraft_rarefied'],
                        help='vehicle files of sections 1, 3 and 4')
    args = parser.parse_args()
    sections = {int(s) for s in args.sections.split(',')}
    repeats = max(1, args.repeats)
    if 1 in sections:
        section_cold(repeats, args.vehicles, [5.0, 10.0] if args.quick
                     else [1.0, 5.0, 10.0, 20.0, 30.0])
    if 2 in sections:
        section_warm(repeats)
    if 3 in sections:
        meshes = [(15, 6), (30, 6)] if args.quick else [(15, 6), (30, 6), (60, 6)]
        section_growth(max(1, repeats - 2), meshes, args.vehicles)
    if 4 in sections:
        section_spread(args.vehicles)
    if 5 in sections:
        sweep = [1.0, 2.0, 5.0, 10.0, 20.0, 30.0] if args.quick else \
            [1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 15.0, 18.0, 20.0, 22.0, 25.0,
             28.0, 30.0]
        section_results(sweep)
    if 6 in sections:
        section_cold_starts([1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0])
    if 7 in sections:
        section_regularization(0.1)


if __name__ == '__main__':
    main()
