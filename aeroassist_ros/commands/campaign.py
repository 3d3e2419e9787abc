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
``DIR/figures/`` and ``DIR/report.md`` (:mod:`aeroassist_ros.analysis.campaign`).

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
    from ..analysis.campaign import write_campaign_results
    from ..core.config.params import ConfigError
    from ..core.config.resources import writable_directory
    from ..core.mission.campaign import load_campaign, run_campaign
    if args.runs < 1 or (args.scheduler is None and args.workers < 1):
        print('aeroassist campaign: --runs and --workers must be at least 1', file=sys.stderr)
        return 2
    try:
        config = load_campaign(args.name)
        writable_directory(args.out)
    except ConfigError as error:
        print(f'aeroassist campaign: {error}', file=sys.stderr)
        return 2
    from tqdm import tqdm
    bar = tqdm(total=args.runs, unit='run', disable=args.quiet or None, dynamic_ncols=True,
               desc=f'campaign {config.name}')
    failures = 0

    def progress(record: dict[str, Any], done: int, total: int) -> None:
        nonlocal failures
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
    command = (f'aeroassist campaign {args.name} --runs {args.runs} --seed {args.seed} '
               + (f'--scheduler {args.scheduler}' if args.scheduler else
                  f'--workers {args.workers}') + f' --out {args.out}')
    try:
        records = run_campaign(config, args.runs, args.seed, args.out, workers=args.workers,
                               scheduler=args.scheduler, on_record=progress)
    except ConfigError as error:
        bar.close()
        print(f'aeroassist campaign: {error}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        bar.close()
        print(f'aeroassist campaign: interrupted; the finished runs are in {args.out / "runs"} '
              '(run the same command again to finish)', file=sys.stderr)
        return 130
    bar.close()
    formats = tuple(f.strip() for f in args.formats.split(',') if f.strip())
    report = write_campaign_results(args.out, formats, command=command)
    ok = sum(r.get('status') == 'ok' for r in records)
    import json
    stats = json.loads((args.out / 'campaign.json').read_text(encoding='utf-8'))['statistics']
    low, high = stats['success_probability_95']
    print(f'campaign {config.name}: {len(records)} runs, {ok} finished, '
          f'{len(records) - ok} failed; success probability {stats["success_probability"]:.3f} '
          f'(95 % {low:.3f} .. {high:.3f})')
    print(f'  table: {args.out / "runs.csv"}, statistics: {args.out / "campaign.json"}, '
          f'report: {report}')
    return 0
