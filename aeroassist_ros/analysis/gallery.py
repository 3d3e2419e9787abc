# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Regenerate the README figures: run the default scenarios through the core, draw the figures.

Usage (from the repository root)::

    python -m aeroassist_ros.analysis.gallery            # writes docs/figures/*.png
    python -m aeroassist_ros.analysis.gallery --out DIR --formats png,svg --report

Runs ``case1``, ``case1_onoff``, ``case2``, ``case3_nominal``, ``case3_redundant`` (and the
optimal scenarios ``optimal_5deg``, ``optimal_10deg`` when they are in ``config/scenarios``)
with :func:`aeroassist_ros.core.mission.runner.run_scenario` into a work folder (a temporary
one unless ``--work`` is given), then writes the paper's figures (``fig2_case1``, ``fig3_case2``,
``fig4_case3``, ``fig5a_optimal_5deg``, ``fig5b_optimal_10deg``) and, with ``--extras``, the
heating and tracking figures. ``--sweep FILE`` adds ``sweep`` from a Δi sweep file (columns
``delta_i_deg``, ``aeroassisted_fraction``, ``propulsive_fraction``; CSV or JSON).
``--report`` also writes ``report.md`` of all the runs beside the figures. An optional scenario
that fails to run is skipped with a message (a default one, or one named with ``--scenarios``,
stops the gallery). The inverse cases take about half a minute on one core.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path
import sys
import tempfile

from .figures import figure_sweep, figures_for_runs, read_sweep, save_figure
from .report import build_report
from .run_data import RunData
from .series import AnalysisError

__all__ = ['DEFAULT_SCENARIOS', 'OPTIONAL_SCENARIOS', 'main', 'make_gallery']

#: Scenarios whose figures the README shows.
DEFAULT_SCENARIOS = ('case1', 'case1_onoff', 'case2', 'case3_nominal', 'case3_redundant')
#: Added when present in config/scenarios.
OPTIONAL_SCENARIOS = ('optimal_5deg', 'optimal_10deg')


def _available(names: Sequence[str]) -> list[str]:
    from ..core.mission.scenarios import list_scenarios
    known = {name for name, _ in list_scenarios()}
    return [n for n in names if n in known]


def make_gallery(out_dir: str | Path, scenarios: Sequence[str] | None = None,
                 work_dir: str | Path | None = None, formats: Sequence[str] = ('png',),
                 extras: bool = False, sweep: str | Path | None = None,
                 report: bool = False, overrides: Sequence[str] = (),
                 quiet: bool = False) -> list[Path]:
    """
    Run ``scenarios`` core-only and write their figures into ``out_dir``; return the files.

    Parameters
    ----------
    out_dir
        Folder of the figures (created).
    scenarios
        Scenario names (default: :data:`DEFAULT_SCENARIOS` plus the optional ones present).
    work_dir
        Folder for the runs (``<work_dir>/<scenario>/``); a temporary folder when None.
    formats
        Figure formats.
    extras
        Also the heating and tracking figures.
    sweep
        A Δi sweep file for the sweep figure.
    report
        Also write ``report.md`` of the runs into ``out_dir``.
    overrides
        ``--set`` values applied to every scenario (e.g. a shorter duration for a quick look).
    quiet
        No progress lines.

    """
    from ..core.mission.runner import run_scenario
    names = list(scenarios) if scenarios else (list(DEFAULT_SCENARIOS)
                                               + _available(OPTIONAL_SCENARIOS))
    out = Path(out_dir)
    with tempfile.TemporaryDirectory(prefix='aeroassist-gallery-') as scratch:
        work = Path(work_dir) if work_dir is not None else Path(scratch)
        runs = []
        for name in names:
            if not quiet:
                print(f'running {name} (core only) ...', file=sys.stderr, flush=True)
            try:
                run_scenario(name, work / name, list(overrides))
            except Exception as error:  # noqa: B902 (an optional scenario may not run yet)
                if scenarios or name not in OPTIONAL_SCENARIOS:
                    raise
                print(f'gallery: skipped {name}: {type(error).__name__}: {error}',
                      file=sys.stderr)
                continue
            data = RunData.load(work / name)
            source = data.source if work_dir is not None else None  # no temporary paths
            runs.append(RunData(data.histories, data.summary, data.scenario, source,
                                list(overrides), data.read_warnings))
        by_stem: dict[str, list[Path]] = {}
        for stem, fig in figures_for_runs(runs, extras=extras).items():
            by_stem[stem] = save_figure(fig, out, stem, formats)
        if sweep is not None:
            data_sweep = read_sweep(sweep)
            fig = figure_sweep(data_sweep['delta_i_deg'], data_sweep['aeroassisted_fraction'],
                               data_sweep['propulsive_fraction'])
            by_stem['sweep'] = save_figure(fig, out, 'sweep', formats)
        written = [path for paths in by_stem.values() for path in paths]
        if report:
            text = build_report(runs, by_stem, out,
                                command='python -m aeroassist_ros.analysis.gallery --report')
            written.append(out / 'report.md')
            written[-1].write_text(text, encoding='utf-8')
    return written


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; returns the exit code."""
    parser = argparse.ArgumentParser(prog='python -m aeroassist_ros.analysis.gallery',
                                     description=__doc__.splitlines()[1] if __doc__ else None)
    parser.add_argument('--out', type=Path, default=Path('docs/figures'),
                        help='figure folder (default docs/figures)')
    parser.add_argument('--scenarios', nargs='+', default=None, help='scenario names')
    parser.add_argument('--work', type=Path, default=None,
                        help='keep the runs in this folder (default: a temporary one)')
    parser.add_argument('--formats', default='png', help='comma-separated (default png)')
    parser.add_argument('--extras', action='store_true',
                        help='also the heating and tracking figures')
    parser.add_argument('--sweep', type=Path, default=None, help='a Delta i sweep file')
    parser.add_argument('--report', action='store_true', help='also write report.md')
    parser.add_argument('--set', dest='overrides', action='append', default=[],
                        metavar='KEY=VALUE', help='override applied to every scenario')
    parser.add_argument('--quiet', action='store_true')
    args = parser.parse_args(argv)
    from ..core.config.params import ConfigError
    from ..core.inverse import InverseError
    try:
        files = make_gallery(args.out, args.scenarios, args.work,
                             [f.strip() for f in args.formats.split(',') if f.strip()],
                             args.extras, args.sweep, args.report, args.overrides, args.quiet)
    except (AnalysisError, ConfigError, InverseError) as error:
        print(f'gallery: {error}', file=sys.stderr)
        return 2
    for file in files:
        print(file)
    return 0


if __name__ == '__main__':
    sys.exit(main())
