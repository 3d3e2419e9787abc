# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ``aeroassist`` command (DESIGN.md section 7).

``scenarios``, ``showcase``, ``run``, ``plan`` and, as they land, ``analyze``, ``compare`` and
``play``. Sub-commands that need ROS import it lazily, so ``aeroassist run --core-only`` and
the analysis commands work on a machine without rclpy. ``run --core-only`` and ``plan`` are
thin layers over the Python API (:func:`aeroassist_ros.api.run`,
:func:`aeroassist_ros.api.plan`). Errors in the input (unknown scenario,
bad ``--set``, an output folder that cannot be created or written) print one line naming the
problem and exit with status 2, before any work starts; a failed run exits 1 (a core-only run
whose inverse simulation fails prints the step's error in one line), and a core-only optimal
run without a feasible plan exits 3, as ``aeroassist plan`` does.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
import importlib
import json
from pathlib import Path
import sys
from typing import Any

from .core.config.params import ConfigError

#: Scenario of ``aeroassist run`` without a name (the main job of the README).
DEFAULT_SCENARIO = 'optimal_10deg'
#: Optional sub-commands: module under aeroassist_ros.commands with add_parser() and run().
_PLUGINS = ('plan', 'sensitivity', 'analyze', 'compare', 'play', 'campaign')


def build_parser() -> argparse.ArgumentParser:
    """Argument parser of the ``aeroassist`` command."""
    parser = argparse.ArgumentParser(
        prog='aeroassist',
        description='Aeroassisted orbit plane change: planning, inverse simulation, 6-DOF '
                    'dynamics, MCAP bags and analysis.')
    sub = parser.add_subparsers(dest='command', required=True)
    sub.add_parser('scenarios', help='list the scenarios in config/ with a description each')
    show = sub.add_parser('showcase', help='the physics core at a glance: (L/D)max, Kn, '
                          'heat rate at 75-90 km, orbit and entry propagation')
    show.add_argument('--json', action='store_true', help='print the figures as JSON')
    run = sub.add_parser('run', help='run a scenario end to end (summary.json, histories.npz)')
    run.add_argument('scenario', nargs='?', default=DEFAULT_SCENARIO,
                     help=f'scenario name or YAML path (default {DEFAULT_SCENARIO})')
    run.add_argument('--out', default='out', help='output folder (default out/)')
    run.add_argument('--core-only', action='store_true',
                     help='run through the numerical core, without ROS')
    run.add_argument('--set', dest='overrides', action='append', default=[],
                     metavar='KEY=VALUE', help='override a scenario value (dotted key); '
                     'vehicle_overrides.<key> for the vehicle file; repeatable')
    run.add_argument('--vehicle', default=None,
                     help='vehicle name in config/vehicles or a YAML path (default: the '
                     "scenario's vehicle key; the same as --set vehicle=NAME)")
    run.add_argument('--namespace', default='', metavar='NS',
                     help='ROS namespace of the whole graph (default: the root; each run '
                     'takes a free ROS domain unless ROS_DOMAIN_ID is set, see docs/ros.md)')
    run.add_argument('--quiet', action='store_true', help='no progress output')
    run.add_argument('--no-report', action='store_true',
                     help='do not write report.md and its figures beside the summary')
    for name in _PLUGINS:
        module = _plugin(name)
        if module is not None:
            module.add_parser(sub)
    return parser


def _plugin(name: str) -> Any:
    try:
        return importlib.import_module(f'aeroassist_ros.commands.{name}')
    except ModuleNotFoundError as error:
        if error.name in (f'aeroassist_ros.commands.{name}', 'aeroassist_ros.commands'):
            return None
        raise


def _progress(progress: Any) -> Any:
    """Return the core runner's progress callback ``report(t, duration)`` on ``progress``."""
    if progress.quiet:
        return None

    def report(t: float, duration: float) -> None:
        if progress.phase_name != 'inverse simulation (core)':
            progress.phase('inverse simulation (core)', total_s=duration)
        progress.update(t)
    return report


def print_summary(summary: dict[str, Any], out: Path) -> None:
    """Print the short summary of a run: propellant, tracking, heating, files, timing."""
    errors = ', '.join(f'{name} {value:.3g}' for name, value in
                       summary.get('max_tracking_error', {}).items())
    print(f'scenario {summary["scenario"]} ({summary.get("mode", "")}): '
          f'm_p/m_i = {summary["propellant_fraction"]:.4f}')
    print(f'  max tracking error (SI): {errors}')
    planned = 'planned ' if isinstance(summary.get('inverse'), dict) else ''
    print(f'  {planned}max heat rate {summary["max_heat_rate_W_cm2"]:.1f} W/cm^2, max wall '
          'temperature '
          f'{summary["max_wall_temperature_K"]:.0f} K, final Delta i '
          f'{summary["delta_i_final_deg"]:.4f} deg')
    flown = summary.get('inverse')
    if isinstance(flown, dict) and 'max_heat_rate_W_cm2' in flown:
        print(f'  6-DOF pass: max heat rate {flown["max_heat_rate_W_cm2"]:.1f} W/cm^2, max wall '
              f'temperature {flown["max_wall_temperature_K"]:.0f} K')
    for key, label in (('open_loop', 'planned impulse'), ('re_planned', 're-planned')):
        orbit = summary.get('exit_guidance', {}).get(key)
        if orbit and 'error' in orbit:
            print(f'  6-DOF exit, {label}: {orbit["error"]}')
        elif orbit:
            print(f'  6-DOF exit, {label}: radius error {orbit["radius_error_m"] / 1e3:+.2f} km,'
                  f' Delta i error {orbit["inclination_error_deg"]:+.4f} deg, m_p/m_i = '
                  f'{orbit["propellant_fraction"]:.4f}')
    replan = summary.get('replan')
    if isinstance(replan, dict) and replan.get('attempts'):
        print(f'  re-plans during the pass: {replan["attempts"]} ({replan["failed"]} failed), '
              f'solve time median {replan["solve_time_median_s"]:.2f} s, worst '
              f'{replan["solve_time_max_s"]:.2f} s; flown plan {replan["flown_plan_id"]}')
    rate = summary.get('engine_steps_per_s')
    extra = f', inverse engine {rate:.0f} steps/s' if rate else ''
    factor = summary['sim_time_s'] / summary['wall_time_s'] if summary['wall_time_s'] else 0
    print(f'  {summary["steps"]} steps, {summary["sim_time_s"]:.1f} s simulated in '
          f'{summary["wall_time_s"]:.1f} s wall (real-time factor {factor:.0f}){extra}')
    for name in ('bag', 'report'):
        if name in summary:
            print(f'  {name}: {summary[name]}')
    print(f'  summary: {out / "summary.json"}, histories: {out / "histories.npz"}')


def _run(args: argparse.Namespace) -> int:
    from .core.config.resources import writable_directory
    from .progress import Progress
    out = writable_directory(args.out)
    if args.vehicle:
        args.overrides = [f'vehicle={args.vehicle}', *args.overrides]
    core_run = None
    if args.core_only:
        from . import api
        from .core.config.params import parse_assignments
        # Validated before any work starts (a bad --set is one line, exit 2).
        scenario = api.load_scenario(args.scenario, parse_assignments(args.overrides, '--set'))
        try:
            with Progress(quiet=args.quiet) as progress:
                progress.phase('building the engine (a first run compiles it)')
                core_run = api.run(scenario, progress=_progress(progress))
                core_run = core_run.save(out)
            summary = core_run.summary
        except api.PlannerError as error:  # an optimal scenario without a feasible plan
            print(f'aeroassist run: {error}', file=sys.stderr)
            return 3
        except api.InverseError as error:  # a step of the inverse simulation failed
            print(f'aeroassist run: {error}', file=sys.stderr)
            return 1
        except OSError as error:  # a full disk or a folder gone under the run
            partial = Path(error.filename) if error.filename else None
            if partial is not None and partial.parent.resolve() == out.resolve():
                partial.unlink(missing_ok=True)  # no half-written result file
            print(f'aeroassist run: cannot write {error.filename or out}: '
                  f'{error.strerror or error}', file=sys.stderr)
            return 1
    else:
        try:
            graph = importlib.import_module('aeroassist_ros.ros.graph.run')
        except ModuleNotFoundError as error:
            raise SystemExit(f'aeroassist run: the ROS graph is not available ({error}); '
                             'use --core-only') from None
        summary = graph.run_graph(args.scenario, out, args.overrides, quiet=args.quiet,
                                  namespace=args.namespace)
    if not args.no_report:
        from .analysis.report import report_for_run_dir
        from .analysis.series import AnalysisError
        try:
            with Progress(quiet=args.quiet) as progress:
                progress.phase('writing the report and its figures')
                report = (core_run.report(out) if core_run is not None else
                          report_for_run_dir(out, overrides=args.overrides))
                summary = {**summary, 'report': str(report)}
        except AnalysisError as error:
            # The run's files are written; a report that cannot be drawn does not undo them.
            print(f'aeroassist run: no report: {error}', file=sys.stderr)
    print_summary(summary, out)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``aeroassist`` console script; returns the process exit code."""
    args = build_parser().parse_args(argv)
    try:
        if args.command == 'scenarios':
            from .core.mission.scenarios import list_scenarios
            for name, description in list_scenarios():
                print(f'{name:18s} {description}')
            return 0
        if args.command == 'showcase':
            from .core.mission.showcase import format_showcase, showcase
            data = showcase()
            print(json.dumps(data, indent=2) if args.json else format_showcase(data))
            return 0
        if args.command == 'run':
            return _run(args)
        return int(_plugin(args.command).run(args))
    except ConfigError as error:
        print(f'aeroassist {args.command}: {error}', file=sys.stderr)
        return 2
    except BrokenPipeError:
        # Output piped into a program that stopped reading (`aeroassist scenarios | head`).
        sys.stderr.close()
        return 0


if __name__ == '__main__':
    sys.exit(main())
