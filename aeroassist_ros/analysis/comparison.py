# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
A run beside the paper (:func:`paper_rows`) and beside another run (:func:`comparison_rows`).

The paper's numbers come from the scenario file's ``paper:`` section; two runs of one paper
figure (case 1 with both thrust modes, case 3 nominal and redundant) are compared quantity by
quantity, as ``aeroassist compare`` prints them (:func:`format_comparison`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
import dataclasses
from typing import Any

import numpy as np

from .checks import output_symbol, OUTPUT_TEXT, output_text
from .run_data import RunData

__all__ = ['ComparisonRow', 'comparison_rows', 'format_comparison', 'markdown_table',
           'paper_rows']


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
        rows.append((f'final {output_symbol(name)}', output_text(name, float(achieved[-1]), 6),
                     output_text(name, float(desired[-1]), 6) + ' (law)'))
        k = int(np.argmax(np.abs(desired)))
        if abs(desired[k] - desired[-1]) > 1e-6 * max(abs(desired[k]), 1e-12):
            rows.append((f'peak {output_symbol(name)}', output_text(
                name, float(achieved[int(np.argmax(np.abs(achieved)))]), 6),
                output_text(name, float(desired[k]), 6) + ' (law)'))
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
        symbol, unit, factor = OUTPUT_TEXT.get(name, (name, 'SI', 1.0))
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
        return markdown_table(head, body)
    widths = [max(len(r[i]) for r in [head, *body]) for i in range(len(head))]
    lines = ['  '.join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(
        zip(r, widths))) for r in [head, *body]]
    lines.insert(1, '  '.join('-' * w for w in widths))
    return '\n'.join(lines)


def markdown_table(head: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """Return a Markdown table of a header and rows (``|`` escaped, newlines as spaces)."""
    lines = ['| ' + ' | '.join(head) + ' |', '|' + '---|' * len(head)]
    for row in rows:
        cells = [str(c).replace('|', '\\|').replace('\n', ' ') for c in row]
        lines.append('| ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)
