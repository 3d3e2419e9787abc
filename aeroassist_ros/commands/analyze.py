# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
``aeroassist analyze PATH [PATH ...] --out DIR``: figures and a Markdown report of runs.

Each PATH is a run directory of ``aeroassist run`` (``histories.npz`` + ``summary.json``, or a
``bag/`` folder), a bag (rosbag2 directory or ``.mcap`` file), a plan directory of
``aeroassist plan``, or a folder holding several of those. Writes ``DIR/report.md`` and the
figures ``DIR/figures/<stem>.png`` (and ``.svg``): the paper's Fig. 2-5 for the runs of their
scenarios (runs of one figure drawn together), plus heating and tracking figures
(:mod:`aeroassist_ros.analysis.figures`, :mod:`aeroassist_ros.analysis.report`).

``--scenario NAME`` refuses runs of another scenario. Exit codes: 0 written, 1 with
``--strict`` when a check failed, 2 nothing readable, a run of another scenario than
``--scenario``, or a run that cannot be analysed (the message names it).
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys
from typing import Any

__all__ = ['add_parser', 'run']


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Declare ``analyze`` and its arguments on the ``aeroassist`` sub-parser collection."""
    parser = subparsers.add_parser(
        'analyze', help='figures and a Markdown report of runs or bags',
        description=__doc__.splitlines()[1] if __doc__ else None)
    parser.add_argument('paths', nargs='+', metavar='BAG_OR_DIR',
                        help='run directory, bag directory, .mcap file, plan directory, or a '
                             'folder of those')
    parser.add_argument('--out', type=Path, default=Path('analysis'),
                        help='output folder for report.md and figures/ (default analysis/)')
    parser.add_argument('--formats', default='png,svg',
                        help='figure formats, comma-separated (default png,svg)')
    parser.add_argument('--no-figures', action='store_true', help='write the report only')
    parser.add_argument('--prefer', choices=('histories', 'bag'), default='histories',
                        help='what to read from a run directory that holds both')
    parser.add_argument('--scenario', default=None,
                        help='refuse runs of another scenario (e.g. a bag recorded for '
                             'another case)')
    parser.add_argument('--strict', action='store_true',
                        help='exit with status 1 when a check fails')
    parser.set_defaults(command_run=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Read the runs, write the figures and ``report.md``, print where they are."""
    from ..analysis.checks import check_run, FAIL
    from ..analysis.loading import find_runs
    from ..analysis.report import write_report
    from .. import api
    from ..analysis.series import AnalysisError
    formats = tuple(f.strip().lower() for f in args.formats.split(',') if f.strip())
    unknown = [f for f in formats if f not in ('png', 'svg', 'pdf')]
    if unknown or not formats:
        print(f'aeroassist analyze: --formats {args.formats!r}: use png, svg and/or pdf',
              file=sys.stderr)
        return 2
    from ..core.config.params import ConfigError
    from ..core.config.resources import writable_directory
    try:
        writable_directory(args.out)
    except ConfigError as error:
        print(f'aeroassist analyze: {error}', file=sys.stderr)
        return 2
    command = 'aeroassist analyze ' + ' '.join(str(p) for p in args.paths) + f' --out {args.out}'
    from ..analysis.campaign import is_campaign_dir, write_campaign_results
    if len(args.paths) == 1 and is_campaign_dir(args.paths[0]):
        # A campaign folder: its table, statistics, figures and report, written in place.
        report = write_campaign_results(args.paths[0], formats, figures=not args.no_figures,
                                        command=command)
        print(f'campaign report: {report}')
        return 0
    try:
        # Read through the Python API (the same reader and errors as api.load_run).
        runs = [api.load_run(p, args.prefer).data for path in args.paths
                for p in find_runs(path)]
        for data in runs:
            if args.scenario and data.scenario != args.scenario:
                raise AnalysisError(f'{data.source} is a run of '
                                    f'{data.scenario or "an unknown scenario"!r}, '
                                    f'not of {args.scenario!r}')
        report = write_report(runs, args.out, formats, command=command,
                              figures=not args.no_figures)
    except AnalysisError as error:
        print(f'aeroassist analyze: {error}', file=sys.stderr)
        return 2
    failed = 0
    for data in runs:
        checks = check_run(data)
        bad = [c.name for c in checks if c.status == FAIL]
        failed += bool(bad)
        state = f'{len(bad)} check(s) failed: {", ".join(bad)}' if bad else 'checks passed'
        print(f'{data.label():18s} m_p/m_i = {data.propellant_fraction:.4f}  {state}')
    figures = sorted((args.out / 'figures').glob('*.png')) if not args.no_figures else []
    print(f'report: {report}' + (f' ({len(figures)} figures in {args.out / "figures"})'
                                 if figures else ''))
    return 1 if args.strict and failed else 0
