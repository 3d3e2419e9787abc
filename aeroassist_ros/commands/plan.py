# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
``aeroassist plan --delta-i-deg X [--out DIR] [--set KEY=VALUE ...]``: the planner alone.

Plans the minimum-propellant aeroassisted plane change to Delta i_f = X deg (a thin layer over
:func:`aeroassist_ros.api.plan`, which runs
:class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangePlanner`; settings from
``config/planner/plane_change.yaml`` and the ``--set`` overrides), re-integrates it with the
independent propagator (unless ``--no-check``), prints a short summary and writes into DIR
(default ``plan_<X>deg``):

``summary.json``
    The summary of ``PlaneChangeResult.summary()``
    (:mod:`aeroassist_ros.core.planner.problems.plane_change.result`; DESIGN.md section 7 keys, SI
    unless the name says otherwise): ``propellant_fraction``, ``delta_i_final_deg``,
    ``max_heat_rate_W_cm2``, ``max_wall_temperature_K``,
    ``final_orbit`` (``radius_m`` = semi-major axis, ``eccentricity``, ``inclination_deg``, from
    the re-integration), ``impulses``, ``thrust_arcs`` (start, end, mean thrust), ``ipopt``
    (status, iterations), ``solve_time_s``, ``planning_time_s``, ``wall_time_s``,
    ``reintegration``, ``propulsive_comparison``, the multi-start record, and the settings
    used (``config``).
``profiles.npz``
    numpy archive of 1-D arrays of equal length sampled on the paper's time axis ``time_s``
    (0 at the deorbit impulse): ``phase`` (0 coast down, 1 atmospheric pass, 2 coast up, 3 after
    the circularization impulse), ``altitude_m``, ``speed_m_s`` (Earth-relative V),
    ``flight_path_angle_rad``, ``heading_rad``, ``latitude_rad``, ``longitude_rad``, ``mass_kg``,
    ``angle_of_attack_rad``, ``bank_angle_rad``, ``thrust_N``, ``inclination_change_rad``
    (inertial plane), ``inclination_change_relative_rad``, ``heat_rate_W_cm2``,
    ``wall_temperature_K``, ``lift_to_drag``, ``max_lift_to_drag`` and
    ``alpha_max_lift_to_drag_rad`` (NaN outside the pass), ``mach``, ``knudsen``,
    ``dynamic_pressure_Pa``. Units: ``PROFILE_UNITS`` of
    :mod:`aeroassist_ros.core.planner.problems.plane_change.result`. Read with
    ``numpy.load('profiles.npz')``.

Exit codes: 0 planned and checked, 1 planned but the re-integration check failed (files are
still written), 2 bad input (unknown key, out-of-range value), 3 no feasible plan (the error
says why, with IPOPT's status).
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys
from typing import Any

import numpy as np

__all__ = ['add_parser', 'run']


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Declare ``plan`` and its arguments on the ``aeroassist`` sub-parser collection."""
    parser = subparsers.add_parser(
        'plan', help='plan the optimal aeroassisted plane change and write its summary',
        description=__doc__.splitlines()[1] if __doc__ else None)
    target = parser.add_mutually_exclusive_group(required=True)
    target.add_argument('--delta-i-deg', type=float,
                        help='target inclination change Delta i_f [deg]')
    target.add_argument('--sweep', metavar='X1,X2,...',
                        help='plan each Delta i_f [deg] of the list by continuation, with the '
                             'all-propulsive reference; writes sweep.csv and sweep.png')
    parser.add_argument('--out', type=Path, default=None,
                        help='output directory (default: plan_<X>deg or plan_sweep)')
    parser.add_argument('--set', dest='overrides', action='append', default=[],
                        metavar='KEY=VALUE',
                        help='override a planner setting (dotted key of '
                             'config/planner/plane_change.yaml), repeatable')
    parser.add_argument('--config', type=Path, default=None,
                        help='planner settings YAML (default: config/planner/plane_change.yaml)')
    parser.add_argument('--vehicle', nargs='+', default=['reference_spacecraft'],
                        metavar='VEHICLE',
                        help='vehicle name in config/vehicles or a YAML path; with --sweep, '
                             'several (one sweep each, drawn together)')
    parser.add_argument('--no-check', action='store_true',
                        help='skip the re-integration with the independent propagator')
    parser.add_argument('--quiet', action='store_true', help='no progress output')
    parser.set_defaults(command_run=run)
    return parser


def run_sweep(args: argparse.Namespace, config: Any, vehicles: list[Any]) -> int:
    """
    Plan a list of Delta i_f by continuation; write ``sweep.csv`` and ``sweep.png``.

    ``sweep.csv`` columns: ``delta_i_deg``, ``aeroassisted_fraction`` (the first vehicle),
    ``propulsive_fraction``, then ``aeroassisted_fraction_<vehicle>`` and
    ``lands_in_target_<vehicle>`` for every vehicle (empty fractions where no plan was found).
    """
    from .. import api
    from ..analysis.figures import crossover, figure_sweep, save_figure
    from ..core.config.params import ConfigError
    from ..core.config.resources import writable_directory
    from ..progress import Progress
    try:
        values = [float(v) for v in str(args.sweep).split(',') if v.strip()]
    except ValueError:
        print(f'aeroassist plan: --sweep: expected numbers separated by commas, got '
              f'{args.sweep!r}', file=sys.stderr)
        return 2
    try:
        values = api.sweep_angles(values)
    except ConfigError as error:
        print(f'aeroassist plan: --sweep: {error}', file=sys.stderr)
        return 2
    out = args.out if args.out is not None else Path('plan_sweep')
    try:
        writable_directory(out)
    except ConfigError as error:
        print(f'aeroassist plan: {error}', file=sys.stderr)
        return 2
    fractions: dict[str, np.ndarray] = {}
    landed: dict[str, list[bool]] = {}
    propulsive = np.full(len(values), np.nan)
    for vehicle in vehicles:
        with Progress(quiet=args.quiet) as progress:
            progress.phase(f'{vehicle.name}: planning the sweep '
                           f'{", ".join(f"{v:g}" for v in values)} deg (IPOPT, continuation)')
            plans = api.sweep(values, vehicle=vehicle, settings=config,
                              check=not args.no_check)
        fractions[vehicle.name] = np.array([p.propellant_fraction for p in plans])
        landed[vehicle.name] = [p.lands for p in plans]
        propulsive = np.array([p.result.propulsive.best.propellant_fraction for p in plans])
    names = list(fractions)
    with open(out / 'sweep.csv', 'w', encoding='utf-8') as handle:
        handle.write(','.join(['delta_i_deg', 'aeroassisted_fraction', 'propulsive_fraction',
                               *(f'aeroassisted_fraction_{n}' for n in names),
                               *(f'lands_in_target_{n}' for n in names)]) + '\n')
        for k, value in enumerate(values):
            cells = [f'{value:.6g}', f'{fractions[names[0]][k]:.6g}', f'{propulsive[k]:.6g}',
                     *(f'{fractions[n][k]:.6g}' for n in names),
                     *(str(landed[n][k]) for n in names)]
            handle.write(','.join(cells) + '\n')
    delta = np.array(values)
    save_figure(figure_sweep(delta, fractions[names[0]], propulsive, label=names[0],
                             others={n: fractions[n] for n in names[1:]}),
                out, 'sweep', ('png',))
    print(f'{"Delta i_f [deg]":>16s} ' + ' '.join(f'{n:>30s}' for n in names)
          + f' {"propulsive":>11s}')
    for k, value in enumerate(values):
        print(f'{value:16g} ' + ' '.join(
            f'{fractions[n][k]:24.4f} {"lands" if landed[n][k] else "MISSES":>5s}'
            for n in names) + f' {propulsive[k]:11.4f}')
    for name in names:
        angles = crossover(delta, fractions[name], propulsive)
        print(f'crossover ({name}): ' + (', '.join(f'{a:.2f} deg' for a in angles) if angles
                                         else 'none in the sweep'))
    print(f'wrote {out / "sweep.csv"} and {out / "sweep.png"}')
    if not args.no_check and not all(all(v) for v in landed.values()):
        print('aeroassist plan: a re-integrated plan of the sweep missed the target orbit or a '
              'heating limit (sweep.csv: lands_in_target_*)', file=sys.stderr)
        return 1
    return 0


def run(args: argparse.Namespace) -> int:
    """Plan, check, write ``summary.json`` and ``profiles.npz``, print a summary."""
    from .. import api
    from ..core.config.params import ConfigError, parse_assignments
    from ..core.config.resources import writable_directory
    from ..progress import Progress
    try:
        config = api.planner_settings(args.config, parse_assignments(args.overrides, 'override'))
        if args.delta_i_deg is not None:
            config = config.with_overrides({'delta_i_deg': args.delta_i_deg},
                                           source='--delta-i-deg')
        vehicles = [api.load_vehicle(name) for name in args.vehicle]
    except ConfigError as error:
        print(f'aeroassist plan: {error}', file=sys.stderr)
        return 2
    if args.sweep is not None:
        try:
            return run_sweep(args, config, vehicles)
        except api.PlannerError as error:   # PlaneChangeUnreachable too
            print(f'aeroassist plan: {error}', file=sys.stderr)
            return 3
    if len(vehicles) > 1:
        print('aeroassist plan: --vehicle: one vehicle for a plan (several only with --sweep)',
              file=sys.stderr)
        return 2
    out = args.out if args.out is not None else Path(f'plan_{args.delta_i_deg:g}deg')
    try:
        writable_directory(out)
    except ConfigError as error:
        print(f'aeroassist plan: {error}', file=sys.stderr)
        return 2
    check = '' if args.no_check else ', then the re-integration check'
    try:
        with Progress(quiet=args.quiet) as progress:
            progress.phase(f'planning the {config.delta_i_deg:g} deg plane change (IPOPT{check})')
            planned = api.plan(vehicle=vehicles[0], settings=config, check=not args.no_check,
                               on_iteration=lambda name, report: progress.detail(
                                   f'{name}: IPOPT iteration {report.iteration}, objective '
                                   f'{report.objective:.6g}, constraint violation '
                                   f'{report.constraint_violation:.1e}'))
    except api.PlannerError as error:   # PlaneChangeUnreachable too
        print(f'aeroassist plan: {error}', file=sys.stderr)
        return 3
    planned.save(out)
    summary_path, profiles_path = out / 'summary.json', out / 'profiles.npz'
    print(format_summary(planned.summary))
    print(f'wrote {summary_path} and {profiles_path}')
    check = planned.reintegration
    if check is not None and not (check.lands_in_target and check.limits_respected):
        print('aeroassist plan: the re-integration check FAILED (see reintegration in '
              f'{summary_path})', file=sys.stderr)
        return 1
    return 0


def format_summary(summary: dict[str, Any]) -> str:
    """Short human-readable summary of a plan (a few lines)."""
    lines = [f"plane change {summary['delta_i_target_deg']:g} deg: propellant m_p/m_i = "
             f"{summary['propellant_fraction']:.4f} (all-propulsive "
             f"{summary['propulsive_comparison']['propellant_fraction']:.4f}, "
             f"{summary['propulsive_comparison']['best']})"]
    for impulse in summary['impulses']:
        lines.append(f"  {impulse['name']:<16} t = {impulse['time_s']:8.1f} s  "
                     f"|dv| = {impulse['magnitude_m_s']:7.1f} m/s  "
                     f"propellant {impulse['propellant_kg']:7.1f} kg")
    for arc in summary['thrust_arcs']:
        lines.append(f"  thrust arc       t = {arc['start_s']:8.1f} - {arc['end_s']:8.1f} s  "
                     f"mean {arc['mean_thrust_N'] / 1e3:6.2f} kN (peak "
                     f"{arc['peak_thrust_N'] / 1e3:.2f})  propellant "
                     f"{arc['propellant_kg']:7.1f} kg")
    lines.append(f"  heat rate max {summary['max_heat_rate_W_cm2']:.2f} W/cm^2 (limit "
                 f"{summary['heat_rate_limit_W_cm2']:g}), wall temperature max "
                 f"{summary['max_wall_temperature_K']:.1f} K (limit "
                 f"{summary['wall_temperature_limit_K']:g}), lowest altitude "
                 f"{summary['min_altitude_m'] / 1e3:.1f} km")
    ipopt = summary['ipopt']
    lines.append(f"  IPOPT {ipopt['status']}, {ipopt['iterations']} iterations in all solves, "
                 f"planning {summary['planning_time_s']:.2f} s, total "
                 f"{summary['wall_time_s']:.2f} s")
    mesh = summary.get('mesh') or {}
    for miss in mesh.get('refinements', []):
        lines.append(f"  mesh {miss['intervals']} intervals: the re-integration missed "
                     f"(a - r_target = {miss['radius_error_m']:.0f} m, e = "
                     f"{miss['eccentricity']:.2e}, limits respected: "
                     f"{miss['limits_respected']}); refined to {2 * miss['intervals']}")
    check = summary['reintegration']
    if check is not None:
        lines.append(f"  re-integration: a - r_target = {check['radius_error_m']:.0f} m, e = "
                     f"{check['eccentricity']:.2e}, i = {check['inclination_deg']:.4f} deg; "
                     f"lands in target: {check['lands_in_target']}, limits respected: "
                     f"{check['limits_respected']}")
    return '\n'.join(lines)
