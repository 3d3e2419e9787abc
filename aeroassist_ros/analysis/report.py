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
* the tracking errors against the issue's tolerances (:class:`ReportConfig`: speed 0.5 m/s,
  altitude 5 m, latitude 0.001 deg, Δi 0.01 deg);
* the checks (:func:`check_run`), each PASS, FAIL, WARN or INFO.

Runs of one paper figure (case 1 with both thrust modes, case 3 nominal and redundant) are
compared in a table (:func:`comparison_rows`, also printed by ``aeroassist compare``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
import dataclasses
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from .run_data import AnalysisError, RunData
from ..core.config.params import Config, load_yaml, param

__all__ = ['Check', 'ComparisonRow', 'ReportConfig', 'build_report', 'check_run',
           'comparison_rows', 'format_comparison', 'paper_rows', 'report_for_run_dir',
           'write_report']

PASS, FAIL, WARN, INFO = 'PASS', 'FAIL', 'WARN', 'INFO'


@dataclasses.dataclass(frozen=True)
class ReportConfig(Config):
    """Tolerances and thresholds of the report's checks."""

    speed_tolerance_m_s: float = param(0.5, unit='m/s', minimum=0.0,
                                       description='Largest speed tracking error (issue)')
    altitude_tolerance_m: float = param(5.0, unit='m', minimum=0.0,
                                        description='Largest altitude tracking error (issue)')
    latitude_tolerance_deg: float = param(0.001, unit='deg', minimum=0.0,
                                          description='Largest latitude tracking error (issue)')
    inclination_change_tolerance_deg: float = param(
        0.01, unit='deg', minimum=0.0, description='Largest Delta i tracking error (issue)')
    chattering_limit: float = param(
        1e-3, unit='1', minimum=0.0,
        description='Largest step-to-step oscillation of a control, as a fraction of its span '
                    '(the inverse-simulation tests use the same bound)')

    def tolerances_si(self) -> dict[str, float]:
        """Imposed output name -> tracking tolerance (SI: m/s, m, rad)."""
        return {'speed': self.speed_tolerance_m_s, 'altitude': self.altitude_tolerance_m,
                'latitude': math.radians(self.latitude_tolerance_deg),
                'inclination_change': math.radians(self.inclination_change_tolerance_deg)}


@dataclasses.dataclass(frozen=True)
class Check:
    """One check of a run: what, the value found, the bound, the status, and a remark."""

    name: str
    value: str
    bound: str
    status: str
    remark: str = ''


_OUTPUT_TEXT = {'speed': ('V', 'm/s', 1.0), 'altitude': ('h', 'm', 1.0),
                'latitude': ('N', 'deg', 180.0 / math.pi),
                'inclination_change': ('Δi', 'deg', 180.0 / math.pi),
                'sideslip': ('β', 'deg', 180.0 / math.pi),
                'bank_angle': ('σ', 'deg', 180.0 / math.pi),
                'angle_of_attack': ('α', 'deg', 180.0 / math.pi),
                'roll_rate_law': ('p − p_DES', 'deg/s', 180.0 / math.pi)}


def _output_text(name: str, value_si: float, digits: int = 4) -> str:
    symbol, unit, factor = _OUTPUT_TEXT.get(name, (name, 'SI', 1.0))
    return f'{value_si * factor:.{digits}g} {unit}'


def _symbol(name: str) -> str:
    return _OUTPUT_TEXT.get(name, (name, '', 1.0))[0]


def check_run(run: RunData, config: ReportConfig = ReportConfig()) -> list[Check]:
    """
    Run the checks of one run.

    Completion (simulated time reaches the scenario's duration), finite histories, each
    imposed output within its tracking tolerance (outputs without one are INFO), control
    deflections and thrust within the vehicle's limits, no chattering, heat rate and wall
    temperature within the limits (FAIL for an optimal plan, where they are constraints; INFO
    for the prescribed inverse maneuvers, where they are not), the re-integration check of an
    optimal plan when reported, and any warning met while reading (WARN).
    """
    checks: list[Check] = []
    summary = run.summary
    scenario = run.scenario_config()
    duration = None
    if scenario is not None and hasattr(scenario.config, 'inverse'):
        duration = getattr(scenario.config.inverse, 'duration_s', None)
    if isinstance(summary.get('completed'), bool):  # a graph run says so itself
        checks.append(Check('run completed', str(summary['completed']), 'True',
                            PASS if summary['completed'] else FAIL, str(summary.get('run', ''))))
    elif duration is not None and len(run.t):
        end = float(run.histories.get('final_time', run.t[-1]))
        step = float(np.median(np.diff(run.t))) if len(run.t) > 1 else 0.0
        reached = end >= duration - step - 1e-9
        remark = ''
        status = PASS if reached else FAIL
        if not reached and not run.overrides_known and not run.read_warnings:
            status = INFO
            remark = ("the run's --set overrides are not recorded: compared with the scenario "
                      "file's duration")
        checks.append(Check('run reaches the scenario duration', f'{end:.1f} s',
                            f'{duration:g} s', status, remark))
    bad = [k for k, v in run.histories.items() if k.partition('/')[0] in (
        'state', 'control', 'command', 'desired', 'achieved') and v.dtype.kind == 'f'
        and not np.all(np.isfinite(v))]
    checks.append(Check('histories finite', 'all finite' if not bad else ', '.join(bad[:5]), '',
                        PASS if not bad else FAIL))
    tolerances = config.tolerances_si()
    for name, error in run.tracking_errors().items():
        if name in tolerances:
            checks.append(Check(f'tracking of {_symbol(name)}', _output_text(name, error, 3),
                                '≤ ' + _output_text(name, tolerances[name], 3),
                                PASS if error <= tolerances[name] else FAIL))
        else:
            checks.append(Check(f'tracking of {_symbol(name)}', _output_text(name, error, 3),
                                'no tolerance', INFO))
    checks.extend(_control_checks(run, config))
    checks.extend(_heating_checks(run))
    check = summary.get('reintegration')
    if isinstance(check, dict) and 'lands_in_target' in check:
        checks.append(Check('plan re-integrated lands in the target orbit',
                            str(check['lands_in_target']), 'True',
                            PASS if check['lands_in_target'] else FAIL))
    for note in run.read_warnings:
        checks.append(Check('reading', note, '', WARN))
    return checks


def _control_checks(run: RunData, config: ReportConfig) -> list[Check]:
    out = []
    surfaces = run.vehicle.control_surfaces
    for name in ('elevator', 'aileron', 'rudder'):
        if not run.has(f'control/{name}'):
            continue
        values = run.control(name).values
        low, high = getattr(surfaces, name).deflection_limits_rad
        extreme = float(np.max(np.abs(values)))
        ok = bool(np.all((values >= low - 1e-12) & (values <= high + 1e-12)))
        out.append(Check(f'{name} within its deflection limits',
                         f'{math.degrees(float(values.min())):+.3g} .. '
                         f'{math.degrees(float(values.max())):+.3g} deg',
                         f'{math.degrees(low):+.0f} .. {math.degrees(high):+.0f} deg',
                         PASS if ok else FAIL,
                         f'{extreme / max(abs(low), abs(high)):.1%} of the limit'))
    if run.has('control/thrust'):
        thrust = run.control('thrust').values
        t_max = run.vehicle.propulsion.thrust_max_N
        ok = bool(np.all((thrust >= -1e-6) & (thrust <= t_max * (1 + 1e-9))))
        out.append(Check('thrust within 0 .. T_max', f'{thrust.min() / 1e3:.3f} .. '
                         f'{thrust.max() / 1e3:.3f} kN', f'0 .. {t_max / 1e3:g} kN',
                         PASS if ok else FAIL))
    inner = run.summary.get('inverse')
    chatter = run.summary.get('chattering_index') or (
        inner.get('chattering_index') if isinstance(inner, dict) else None) or {}
    if chatter:
        worst = max(chatter, key=lambda k: chatter[k])
        out.append(Check('controls do not chatter (step-to-step oscillation / span)',
                         f'{chatter[worst]:.2e} ({worst})', f'< {config.chattering_limit:g}',
                         PASS if chatter[worst] < config.chattering_limit else FAIL))
    saturated = run.summary.get('saturated_steps') or {}
    if saturated:
        out.append(Check('steps at a control limit', ', '.join(
            f'{k}: {v}' for k, v in saturated.items()), '', INFO))
    return out


def _heating_checks(run: RunData) -> list[Check]:
    try:
        heat = run.heat_rate().to('W/cm^2').values
        wall = run.wall_temperature().values
    except AnalysisError:
        return []
    limits = run.heat_limits()
    constrained = run.kind == 'optimal'
    remark = '' if constrained else 'not a constraint of this prescribed maneuver'
    out = []
    for name, value, limit, unit in (
            ('heat rate within its limit', float(np.nanmax(heat)), limits['heat_rate_W_cm2'],
             'W/cm²'),
            ('wall temperature within its limit', float(np.nanmax(wall)),
             limits['wall_temperature_K'], 'K')):
        ok = value <= limit * (1 + 1e-9)
        status = (PASS if ok else FAIL) if constrained else (PASS if ok else INFO)
        detail = remark if not ok and not constrained else ''
        if not ok:
            detail = (detail + '; ' if detail else '') + f'{value / limit - 1:+.1%} over'
        out.append(Check(name, f'max {value:.4g} {unit}', f'≤ {limit:g} {unit}', status,
                         detail))
    return out


# -- the paper's values ---------------------------------------------------------------------

#: Paper keys of a scenario's ``paper:`` section compared with a summary value (path in the
#: summary, format). Other numeric keys are listed with the run's column empty.
_PAPER_KEYS = {
    'propellant_fraction': (('propellant_fraction',), 'propellant fraction m_p/m_i', '{:.4f}'),
    'propulsive_fraction': (('propulsive_comparison', 'propellant_fraction'),
                            'all-propulsive m_p/m_i (same Δi)', '{:.4f}'),
    'delta_i_final_deg': (('delta_i_final_deg',), 'final Δi [deg]', '{:.4f}'),
}


def _dig(mapping: Mapping[str, Any], path: Sequence[str]) -> Any:
    value: Any = mapping
    for key in path:
        if not isinstance(value, Mapping) or key not in value:
            return None
        value = value[key]
    return value


def paper_rows(run: RunData) -> list[tuple[str, str, str]]:
    """
    (quantity, this run, paper) rows of the results beside the paper.

    The paper's numbers come from the scenario file's ``paper:`` section; the imposed outputs'
    laws are the paper's prescriptions (eqs. 1 and 2, Δi/Δi_f = f(t)), so their final value,
    and their peak when it differs, are set beside the run's.
    """
    rows: list[tuple[str, str, str]] = []
    paper = run.paper
    scenario = run.scenario_config()
    section = scenario.config.paper.to_mapping() if scenario is not None and hasattr(
        scenario.config, 'paper') else dict(paper)
    for key, value in section.items():
        if key in ('figure', 'note') or not isinstance(value, (int, float)):
            continue
        path, label, fmt = _PAPER_KEYS.get(key, ((key,), key, '{:.4g}'))
        mine = _dig(run.summary, path)
        if key == 'propellant_fraction' and mine is None:
            mine = run.propellant_fraction
        paper_text = fmt.format(value) if value is not None and value >= 0 else 'not reported'
        rows.append((label, fmt.format(mine) if isinstance(mine, (int, float)) else '—',
                     paper_text))
    if not any(r[0].startswith('propellant fraction') for r in rows):
        rows.insert(0, ('propellant fraction m_p/m_i', f'{run.propellant_fraction:.4f}',
                        'not reported'))
    for name in run.imposed_outputs():
        if name in ('roll_rate_law',) or not run.has(f'achieved/{name}'):
            continue
        desired, achieved = run.desired(name).values, run.achieved(name).values
        if not desired.size or not np.any(desired):
            continue  # a regulated zero (beta, sigma held at 0): see the tracking errors
        rows.append((f'final {_symbol(name)}', _output_text(name, float(achieved[-1]), 6),
                     _output_text(name, float(desired[-1]), 6) + ' (law)'))
        k = int(np.argmax(np.abs(desired)))
        if abs(desired[k] - desired[-1]) > 1e-6 * max(abs(desired[k]), 1e-12):
            rows.append((f'peak {_symbol(name)}', _output_text(
                name, float(achieved[int(np.argmax(np.abs(achieved)))]), 6),
                _output_text(name, float(desired[k]), 6) + ' (law)'))
    return rows


# -- comparison -----------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class ComparisonRow:
    """One row of a comparison of two runs: quantity, unit, A, B and B - A (NaN if none)."""

    quantity: str
    unit: str
    a: float
    b: float

    @property
    def difference(self) -> float:
        """B - A."""
        return self.b - self.a


_NAN = float('nan')


def _time_difference(a: RunData, b: RunData, key: str) -> float:
    """Largest |B - A| of a history over the common time span (B interpolated on A's t)."""
    if not (a.has(key) and b.has(key)):
        return _NAN
    sa, sb = a.series(key).display(), b.series(key).display()
    start, end = max(sa.t[0], sb.t[0]), min(sa.t[-1], sb.t[-1])
    if end < start:
        return _NAN
    mask = (sa.t >= start) & (sa.t <= end)
    return float(np.max(np.abs(sb.at(sa.t[mask]) - sa.values[mask])))


def comparison_rows(a: RunData, b: RunData) -> list[ComparisonRow]:
    """
    Differences between two runs (e.g. nominal vs redundant, on-off vs continuous thrust).

    Propellant, final Δi, peak heat rate and wall temperature, the largest tracking error of
    each imposed output, each control's extremes, and the largest |B - A| over time of each
    control and of α, β, σ (B interpolated at A's times over the common span). Display units.
    """
    rows = [ComparisonRow('propellant fraction m_p/m_i', '1', a.propellant_fraction,
                          b.propellant_fraction),
            ComparisonRow('propellant used over the simulated span', 'kg',
                          a.initial_mass_kg - a.final_mass_kg,
                          b.initial_mass_kg - b.final_mass_kg)]

    def summary_value(run: RunData, key: str) -> float:
        value = run.summary.get(key)
        return float(value) if isinstance(value, (int, float)) else _NAN

    for key, label, unit in (('delta_i_final_deg', 'final Δi', 'deg'),
                             ('max_heat_rate_W_cm2', 'max heat rate', 'W/cm²'),
                             ('max_wall_temperature_K', 'max wall temperature', 'K')):
        rows.append(ComparisonRow(label, unit, summary_value(a, key), summary_value(b, key)))
    errors_a, errors_b = a.tracking_errors(), b.tracking_errors()
    for name in dict.fromkeys([*errors_a, *errors_b]):
        symbol, unit, factor = _OUTPUT_TEXT.get(name, (name, 'SI', 1.0))
        rows.append(ComparisonRow(f'max tracking error of {symbol}', unit,
                                  errors_a.get(name, _NAN) * factor,
                                  errors_b.get(name, _NAN) * factor))
    controls = list(dict.fromkeys([*a.names('control'), *b.names('control')]))
    for name in controls:
        key = f'control/{name}'
        for which, pick in (('min', np.min), ('max', np.max)):
            va = float(pick(a.series(key).display().values)) if a.has(key) else _NAN
            vb = float(pick(b.series(key).display().values)) if b.has(key) else _NAN
            unit = (a.series(key) if a.has(key) else b.series(key)).display().unit
            rows.append(ComparisonRow(f'{which} {name}', unit, va, vb))
    for key in [f'control/{n}' for n in controls] + ['state/angle_of_attack', 'state/sideslip',
                                                     'state/bank_angle']:
        if a.has(key) or b.has(key):
            unit = (a.series(key) if a.has(key) else b.series(key)).display().unit
            rows.append(ComparisonRow(f'max |B − A| of {key.partition("/")[2]} over t', unit,
                                      0.0, _time_difference(a, b, key)))
    return rows


def _fmt(value: float) -> str:
    if value is None or not np.isfinite(value):
        return '—'
    return f'{value:.5g}'


def format_comparison(a: RunData, b: RunData, rows: Sequence[ComparisonRow] | None = None,
                      markdown: bool = False) -> str:
    """Format the comparison as an aligned text table (or a Markdown table)."""
    rows = comparison_rows(a, b) if rows is None else rows
    head = ['quantity', 'unit', f'A: {a.label()}', f'B: {b.label()}', 'B − A']
    body = []
    for row in rows:
        if row.quantity.startswith('max |B − A|'):
            body.append([row.quantity, row.unit, '', '', _fmt(row.b)])
        else:
            body.append([row.quantity, row.unit, _fmt(row.a), _fmt(row.b),
                         _fmt(row.difference)])
    if markdown:
        return _table(head, body)
    widths = [max(len(r[i]) for r in [head, *body]) for i in range(len(head))]
    lines = ['  '.join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(
        zip(r, widths))) for r in [head, *body]]
    lines.insert(1, '  '.join('-' * w for w in widths))
    return '\n'.join(lines)


# -- the report -----------------------------------------------------------------------------


def _flatten(mapping: Mapping[str, Any], prefix: str = '') -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = []
    for key, value in mapping.items():
        if isinstance(value, Mapping):
            out.extend(_flatten(value, f'{prefix}{key}.'))
        else:
            out.append((f'{prefix}{key}', value))
    return out


def _table(head: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for row in rows:
        cells = [str(c).replace('|', '\\|').replace('\n', ' ') for c in row]
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def _parameters(run: RunData) -> str:
    scenario = run.scenario_config()
    if scenario is None:
        return ('Scenario configuration not available here (scenario '
                f'{run.scenario or "unknown"!r}).')
    parts = []
    data = load_yaml(scenario.path)
    given = [(k, v) for k, v in _flatten(data) if not k.startswith(('paper.', 'description'))]
    try:
        shown_path = scenario.path.relative_to(Path.cwd())
    except ValueError:
        shown_path = Path('config/scenarios') / scenario.path.name
    parts.append(f'Scenario file `{shown_path}`, vehicle `{scenario.vehicle.name}`.')
    parts.append(_table(('key', 'value'), given))
    if run.overrides:
        parts.append('Overrides of this run: ' + ', '.join(f'`{o}`' for o in run.overrides))
    elif 'overrides' not in run.summary:
        parts.append('(The run did not record its `--set` overrides: the values above are the '
                     "scenario file's.)")
    declared = {p.name: p for p in type(scenario.config).declarations()}
    resolved = [(k, v, declared[k].unit if k in declared else '') for k, v in
                scenario.config.flat().items() if not k.startswith(('paper.', 'description'))]
    parts.append(f'<details><summary>All {len(resolved)} resolved values</summary>\n\n'
                 + _table(('key', 'value', 'unit'), resolved) + '\n\n</details>')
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
    lines += [_table(('', ''), facts), '']
    lines += ['### Parameters', '', _parameters(run), '']
    lines += ['### Results beside the paper', '', _table(('quantity', 'this run', 'paper'),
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
        lines += [_table(('heating', 'this run', 'limit (paper)'), heat_rows), '']
    tolerances = config.tolerances_si()
    tracking = []
    for name, error in run.tracking_errors().items():
        tol = tolerances.get(name)
        status = (PASS if error <= tol else FAIL) if tol is not None else INFO
        tracking.append((_symbol(name), _output_text(name, error, 3),
                         _output_text(name, tol, 3) if tol is not None else '—', status))
    lines += ['### Tracking errors', '', 'Largest |achieved − imposed| over the run, in the '
              '6-DOF integration.', '']
    lines += [_table(('output', 'max error', 'tolerance', 'status'), tracking) if tracking
              else 'No imposed outputs in this run.', '']
    checks = check_run(run, config)
    passed = sum(c.status == PASS for c in checks)
    failed = sum(c.status == FAIL for c in checks)
    lines += ['### Checks', '', f'{passed} passed, {failed} failed, '
              f'{len(checks) - passed - failed} for information or warnings.', '']
    lines += [_table(('check', 'value', 'bound', 'status', 'remark'),
                     [(c.name, c.value, c.bound, c.status, c.remark) for c in checks]), '']
    return '\n'.join(lines), checks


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
    head += [_table(('run', 'paper figure', 'm_p/m_i', 'paper m_p/m_i', 'checks'), overview), '']
    body = sections
    comparisons = _comparisons(runs)
    if comparisons:
        body.append('## Comparisons\n\n' + comparisons)
    if figures:
        body.append('## Figures\n\n' + _figure_links(figures, report_dir))
    return '\n'.join(head) + '\n' + '\n'.join(body).rstrip() + '\n'


def _comparisons(runs: Sequence[RunData]) -> str:
    from .figures import FIGURE_OF_SCENARIO
    groups: dict[str, list[RunData]] = {}
    for run in runs:
        figure = run.paper.get('figure') or FIGURE_OF_SCENARIO.get(run.scenario, '')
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
    from .figures import _CAPTIONS, _STEMS
    for figure, figure_stem in _STEMS.items():
        if stem == figure_stem:
            return f'{figure} of the paper: ' + _CAPTIONS.get(figure, _CAPTIONS['Fig. 5'])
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
    from .figures import _DEFAULT_STYLE, figures_for_runs, save_figure
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: dict[str, list[Path]] = {}
    if figures:
        for stem, fig in figures_for_runs(runs, style or _DEFAULT_STYLE).items():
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
