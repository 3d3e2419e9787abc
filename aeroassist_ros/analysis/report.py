# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Markdown report of one or several runs.

Scenario, parameters, results beside the paper, tracking errors, checks and figures.

:func:`write_report` writes ``report.md`` and the figures (``figures/*.png`` and ``.svg``,
embedded by relative links) into a folder. For each run:

* the scenario (name, description, where the run was read from, steps, simulated time);
* its parameters: the values of the scenario file and the ``--set`` overrides, and every
  resolved value with its unit (collapsed);
* the results beside the paper's (DESIGN.md section 5, through the scenario file's ``paper:``
  section): propellant fraction, and the final (and peak) value of each imposed output beside
  the paper's law;
* the tracking errors against the issue's tolerances (:class:`~.checks.ReportConfig`: speed
  0.5 m/s, altitude 5 m, latitude 0.001 deg, Δi 0.01 deg);
* the checks (:func:`~.checks.check_run`), each PASS, FAIL, WARN or INFO.

Runs of one paper figure (case 1 with both thrust modes, case 3 nominal and redundant) are
compared in a table (:func:`~.comparison.comparison_rows`, also printed by
``aeroassist compare``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import os
from pathlib import Path
from typing import Any

import numpy as np

from .catalog import CAPTIONS, paper_figure_of, STEMS
from .checks import (Check, check_run, FAIL, INFO, output_symbol, output_text, PASS,
                     ReportConfig)
from .comparison import format_comparison, markdown_table, paper_rows
from .figures import DEFAULT_STYLE, figures_for_runs, save_figure
from .run_data import RunData
from .series import AnalysisError
from ..core.config.params import flat_items, load_yaml

__all__ = ['build_report', 'report_for_run_dir', 'write_report']


def _parameters(run: RunData) -> str:
    scenario = run.scenario_config()
    if scenario is None:
        return ('Scenario configuration not available here (scenario '
                f'{run.scenario or "unknown"!r}).')
    parts = []
    data = load_yaml(scenario.path)
    given = [(k, v) for k, v in flat_items(data) if not k.startswith(('paper.', 'description'))]
    try:
        shown_path = scenario.path.relative_to(Path.cwd())
    except ValueError:
        shown_path = Path('config/scenarios') / scenario.path.name
    parts.append(f'Scenario file `{shown_path}`, vehicle `{scenario.vehicle.name}`.')
    parts.append(markdown_table(('key', 'value'), given))
    if run.overrides:
        parts.append('Overrides of this run: ' + ', '.join(f'`{o}`' for o in run.overrides))
    elif 'overrides' not in run.summary:
        parts.append('(The run did not record its `--set` overrides: the values above are the '
                     "scenario file's.)")
    declared = {p.name: p for p in type(scenario.config).declarations()}
    resolved = [(k, v, declared[k].unit if k in declared else '') for k, v in
                scenario.config.flat().items() if not k.startswith(('paper.', 'description'))]
    parts.append(f'<details><summary>All {len(resolved)} resolved values</summary>\n\n'
                 + markdown_table(('key', 'value', 'unit'), resolved) + '\n\n</details>')
    return '\n\n'.join(parts)


def _shown_path(path: Path) -> str:
    """Show a path relative to the working folder when inside it, else as given."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _run_section(run: RunData, config: ReportConfig) -> tuple[str, list[Check]]:
    summary = run.summary
    title = run.label()
    description = summary.get('description') or (
        run.scenario_config().config.description if run.scenario_config() else '')
    lines = [f'## {title}', '']
    if description:
        lines += [description, '']
    facts = [('source', f'`{_shown_path(run.source)}`' if run.source else '—'),
             ('mode', summary.get('mode', 'bag' if 'bag' in str(run.source) else '—')),
             ('kind', run.kind), ('paper figure', run.paper.get('figure') or '—'),
             ('steps', len(run.t)),
             ('simulated time', f'{float(run.histories.get("final_time", run.t[-1] if len(run.t) else 0)):.1f} s'),  # noqa: E501
             ('wall time', f'{summary["wall_time_s"]:.1f} s' if 'wall_time_s' in summary
              else '—'),
             ('thrust', run.thrust_mode or '—')]
    lines += [markdown_table(('', ''), facts), '']
    lines += ['### Parameters', '', _parameters(run), '']
    lines += ['### Results beside the paper', '', markdown_table(('quantity', 'this run', 'paper'),
                                                                 paper_rows(run)), '']
    note = run.paper.get('note')
    if note:
        lines += [f'The paper: “{note}”.', '']
    limits = run.heat_limits()
    heat_rows = []
    try:
        heat_rows.append(('max heat rate', f'{np.nanmax(run.heat_rate().to("W/cm^2").values):.2f}'
                          ' W/cm²', f'{limits["heat_rate_W_cm2"]:g} W/cm²'))
        heat_rows.append(('max wall temperature', f'{np.nanmax(run.wall_temperature().values):.0f}'
                          ' K', f'{limits["wall_temperature_K"]:g} K'))
    except AnalysisError:
        pass
    if heat_rows:
        lines += [markdown_table(('heating', 'this run', 'limit (paper)'), heat_rows), '']
    exit_rows = _exit_guidance_rows(summary.get('exit_guidance'))
    if exit_rows:
        lines += ['### Orbit after the pass', '',
                  'From the 6-DOF state at the end of the inverse-simulated window: the planned '
                  'circularization impulse applied at the apoapsis reached (open loop), and the '
                  'circularization re-planned from that state (two impulses).', '']
        lines += [markdown_table(('circularization', 'apoapsis reached', 'impulses',
                                  'radius error', 'eccentricity', 'Δi error', 'm_p/m_i',
                                  'lands in the target orbit'), exit_rows), '']
    lines += _replan_lines(summary.get('replan'))
    tolerances = config.tolerances_si()
    tracking = []
    for name, error in run.tracking_errors().items():
        tol = tolerances.get(name)
        status = (PASS if error <= tol else FAIL) if tol is not None else INFO
        tracking.append((output_symbol(name), output_text(name, error, 3),
                         output_text(name, tol, 3) if tol is not None else '—', status))
    lines += ['### Tracking errors', '', 'Largest |achieved − imposed| over the run, in the '
              '6-DOF integration.', '']
    lines += [markdown_table(('output', 'max error', 'tolerance', 'status'), tracking) if tracking
              else 'No imposed outputs in this run.', '']
    checks = check_run(run, config)
    passed = sum(c.status == PASS for c in checks)
    failed = sum(c.status == FAIL for c in checks)
    lines += ['### Checks', '', f'{passed} passed, {failed} failed, '
              f'{len(checks) - passed - failed} for information or warnings.', '']
    lines += [markdown_table(('check', 'value', 'bound', 'status', 'remark'),
                             [(c.name, c.value, c.bound, c.status, c.remark) for c in checks]), '']
    return '\n'.join(lines), checks


def _replan_lines(replan: Any) -> list[str]:
    """Return the 'Re-plans during the pass' section of a closed-loop run's ``replan`` summary."""
    if not isinstance(replan, Mapping) or not replan.get('records'):
        return []
    lines = ['### Re-plans during the pass', '',
             f"{replan['attempts']} re-plans every {replan['period_s']:g} s of the pass "
             f"({replan['accepted']} accepted, {replan['failed']} failed; the plan flown at the "
             f"end is plan {replan['flown_plan_id']}); solve time median "
             f"{replan['solve_time_median_s']:.2f} s, worst {replan['solve_time_max_s']:.2f} s.",
             '']
    rows = [(str(r['plan_id']), f"{r['time_s']:.1f} s", r['status'], str(r['iterations']),
             f"{r['solve_time_s']:.2f} s",
             f"{r['propellant_fraction']:.4f}" if r.get('propellant_fraction') is not None
             else '—', 'flown' if r['accepted'] else 'kept the previous plan')
            for r in replan['records']]
    lines += [markdown_table(('id', 't (from the window start)', 'IPOPT status', 'iterations',
                              'solve time', 'planned m_p/m_i', 'outcome'), rows), '']
    return lines


def _exit_guidance_rows(exit_guidance: Any) -> list[tuple[str, ...]]:
    """Rows of the 'orbit after the pass' table of an optimal run's ``exit_guidance``."""
    if not isinstance(exit_guidance, Mapping):
        return []
    rows = []
    for key, label in (('open_loop', 'planned impulse (open loop)'),
                       ('re_planned', 're-planned from the exit state')):
        orbit = exit_guidance.get(key)
        if not isinstance(orbit, Mapping) or 'error' in orbit:
            continue
        rows.append((label, f'{orbit["apoapsis_altitude_m"] / 1e3:.2f} km',
                     ' + '.join(f'{dv:.2f}' for dv in orbit['impulses_m_s']) + ' m/s',
                     f'{orbit["radius_error_m"] / 1e3:+.3f} km', f'{orbit["eccentricity"]:.2e}',
                     f'{orbit["inclination_error_deg"]:+.4f}°',
                     f'{orbit["propellant_fraction"]:.4f}', str(orbit['lands_in_target'])))
    return rows


def build_report(runs: Sequence[RunData], figures: Mapping[str, Sequence[Path]] | None = None,
                 report_dir: str | os.PathLike[str] = '.', config: ReportConfig =
                 ReportConfig(), command: str | None = None) -> str:
    """
    Build the Markdown text of the report of ``runs``.

    Parameters
    ----------
    runs
        The runs, in the order to report them.
    figures
        Figure stem -> written files (the PNG is embedded, the others linked), relative to
        ``report_dir`` in the links.
    report_dir
        Folder of the report file (for relative links).
    config
        Tolerances of the checks.
    command
        The command that produced the report, shown at the top.

    """
    if not runs:
        raise AnalysisError('report: no run given')
    report_dir = Path(report_dir)
    sections, all_checks = [], []
    for run in runs:
        text, checks = _run_section(run, config)
        sections.append(text)
        all_checks.append(checks)
    head = ['# Run report', '']
    if command:
        head += [f'Produced by `{command}`.', '']
    overview = []
    for run, checks in zip(runs, all_checks):
        paper_fraction = run.paper.get('propellant_fraction')
        failed = [c.name for c in checks if c.status == FAIL]
        overview.append((run.label(), run.paper.get('figure') or '—',
                         f'{run.propellant_fraction:.4f}',
                         f'{paper_fraction:.2f}' if isinstance(paper_fraction, float) else '—',
                         f'{sum(c.status == PASS for c in checks)} passed, {len(failed)} failed'
                         + (f' ({", ".join(failed)})' if failed else '')))
    head += [markdown_table(('run', 'paper figure', 'm_p/m_i', 'paper m_p/m_i', 'checks'),
                            overview), '']
    body = sections
    comparisons = _comparisons(runs)
    if comparisons:
        body.append('## Comparisons\n\n' + comparisons)
    if figures:
        body.append('## Figures\n\n' + _figure_links(figures, report_dir))
    return '\n'.join(head) + '\n' + '\n'.join(body).rstrip() + '\n'


def _comparisons(runs: Sequence[RunData]) -> str:
    groups: dict[str, list[RunData]] = {}
    for run in runs:
        figure = paper_figure_of(run)
        if figure:
            groups.setdefault(figure, []).append(run)
    parts = []
    for figure, group in groups.items():
        for other in group[1:]:
            parts.append(f'### {figure}: {group[0].label()} (A) vs {other.label()} (B)\n\n'
                         + format_comparison(group[0], other, markdown=True))
    return '\n\n'.join(parts)


_FIGURE_TEXT = {
    'heating': 'heat-transfer rate and wall temperature against their limits',
    'tracking': 'tracking errors of the imposed outputs against their tolerances',
}


def _paper_caption(stem: str) -> str:
    for figure, figure_stem in STEMS.items():
        if stem == figure_stem:
            return f'{figure} of the paper: ' + CAPTIONS.get(figure, CAPTIONS['Fig. 5'])
    return stem.replace('_', ' ')


def _figure_links(figures: Mapping[str, Sequence[Path]], report_dir: Path) -> str:
    parts = []
    for stem, paths in figures.items():
        png = [p for p in paths if p.suffix == '.png']
        others = [p for p in paths if p.suffix != '.png']
        kind = stem.rsplit('_', 1)[-1]
        caption = _FIGURE_TEXT.get(kind) or _paper_caption(stem)
        rel = [os.path.relpath(p, report_dir) for p in (png + others)]
        line = f'**{stem}** — {caption}'
        if others:
            line += ' (' + ', '.join(f'[{Path(r).suffix[1:]}]({r})' for r in rel[len(png):]) + ')'
        parts.append(line + '\n\n' + (f'![{stem}]({rel[0]})' if png else ''))
    return '\n\n'.join(parts)


def write_report(runs: Sequence[RunData], out_dir: str | os.PathLike[str],
                 formats: Sequence[str] = ('png', 'svg'), style: Any = None,
                 config: ReportConfig = ReportConfig(), command: str | None = None,
                 figures: bool = True) -> Path:
    """
    Write ``<out_dir>/report.md`` and its figures (``<out_dir>/figures/``); return its path.

    Raises
    ------
    AnalysisError
        No runs, or a run that cannot be drawn (the message names it).

    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: dict[str, list[Path]] = {}
    if figures:
        for stem, fig in figures_for_runs(runs, style or DEFAULT_STYLE).items():
            written[stem] = save_figure(fig, out / 'figures', stem, formats)
    path = out / 'report.md'
    path.write_text(build_report(runs, written, out, config, command), encoding='utf-8')
    return path


def report_for_run_dir(run_dir: str | os.PathLike[str], formats: Sequence[str] = ('png',),
                       overrides: list[str] | None = None) -> Path:
    """
    Write the report of the run in ``run_dir`` beside it (``report.md``, ``figures/``).

    What ``aeroassist run`` calls at the end of its job; ``overrides`` are the run's
    ``--set`` values (so its parameters are reported as run).
    """
    run = RunData.load(run_dir)
    if overrides is not None:
        run = RunData(run.histories, run.summary, run.scenario, run.source, overrides,
                      run.read_warnings)
    return write_report([run], run_dir, formats, command=f'aeroassist analyze {run_dir}')
