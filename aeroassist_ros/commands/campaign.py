# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
``aeroassist campaign NAME --runs N [--seed S] [--workers W | --scheduler ADDRESS] --out DIR``.

Monte Carlo campaign of dispersed runs of one scenario through the core, on Dask
(:mod:`aeroassist_ros.core.mission.campaign`): NAME is a campaign file
(``config/campaigns/<NAME>.yaml``, usually named after its scenario) or a YAML path. By default
a local cluster of ``--workers`` processes on 127.0.0.1; ``--scheduler tcp://host:8786`` uses an
existing Dask scheduler instead (a cluster: see the manual's campaign how-to for
dask-jobqueue on SLURM or PBS). A progress bar shows the runs done, the failures and the ETA.
Started again with the same folder, seed and file, a campaign runs only its missing runs.
Writes ``DIR/runs/`` (one record per run), ``DIR/runs.csv``, ``DIR/campaign.json``,
``DIR/figures/`` and ``DIR/report.md`` (:mod:`aeroassist_ros.analysis.campaign`). A thin layer
over :func:`aeroassist_ros.api.campaign`, which checks the arguments and raises the errors this
command reports.

Exit codes: 0 written (whatever the runs' outcomes), 2 bad arguments or campaign file, 130
interrupted (the finished runs are kept).
"""

from __future__ import annotations

import argparse
from pathlib import Path
import sys
from typing import Any

__all__ = ['add_parser', 'run']


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Declare ``campaign`` and its arguments on the ``aeroassist`` sub-parser collection."""
    parser = subparsers.add_parser(
        'campaign', help='Monte Carlo campaign of dispersed runs on Dask',
        description=__doc__.splitlines()[1] if __doc__ else None)
    parser.add_argument('name', metavar='CAMPAIGN',
                        help='campaign file: a name in config/campaigns/ or a YAML path')
    parser.add_argument('--runs', type=int, required=True, help='number of runs (N >= 1)')
    parser.add_argument('--seed', type=int, default=0, help='campaign seed (default 0)')
    where = parser.add_mutually_exclusive_group()
    where.add_argument('--workers', type=int, default=2,
                       help='worker processes of the local cluster (default 2)')
    where.add_argument('--scheduler', default=None, metavar='ADDRESS',
                       help='address of an existing Dask scheduler (tcp://host:8786)')
    parser.add_argument('--out', type=Path, required=True, help='campaign folder')
    parser.add_argument('--formats', default='png',
                        help='figure formats, comma-separated (default png)')
    parser.add_argument('--quiet', action='store_true', help='no progress bar')
    parser.set_defaults(command_run=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Run (or resume) the campaign, then write its table, statistics, figures and report."""
    from .. import api
    bar: Any = None
    failures = 0

    def progress(done: int, total: int, record: dict[str, Any] | None) -> None:
        nonlocal bar, failures
        if record is None:  # the runs start: every argument was accepted
            from tqdm import tqdm
            bar = tqdm(total=total, initial=done, unit='run', dynamic_ncols=True,
                       disable=args.quiet or None, desc=f'campaign {Path(args.name).stem}')
            return
        failures += record.get('status') != 'ok'
        if bar.disable:
            if not args.quiet:
                state = 'ok' if record.get('status') == 'ok' else record.get('reason', '')
                print(f'run {record["index"]}: {state} ({done}/{total} done, {failures} '
                      'failed)', flush=True)
            return
        bar.n = done
        bar.set_postfix(failed=failures, refresh=False)
        bar.refresh()
    formats = tuple(f.strip() for f in args.formats.split(',') if f.strip())
    try:
        result = api.campaign(args.name, args.runs, args.out, seed=args.seed,
                              workers=None if args.scheduler else args.workers,
                              scheduler=args.scheduler, progress=progress, formats=formats)
    except api.ConfigError as error:
        if bar is not None:
            bar.close()
        print(f'aeroassist campaign: {error}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        if bar is not None:
            bar.close()
        print(f'aeroassist campaign: interrupted; the finished runs are in {args.out / "runs"} '
              '(run the same command again to finish)', file=sys.stderr)
        return 130
    bar.close()
    stats = result.statistics
    low, high = result.success_interval
    print(f'campaign {result.name}: {stats["runs"]} runs, {stats["finished"]} finished, '
          f'{stats["failed"]} failed; success probability {result.success_probability:.3f} '
          f'(95 % {low:.3f} .. {high:.3f})')
    print(f'  table: {args.out / "runs.csv"}, statistics: {args.out / "campaign.json"}, '
          f'report: {args.out / "report.md"}')
    return 0
