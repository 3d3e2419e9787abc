# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Figures of studies over many plans: the Δi sweep and the sensitivity tornado.

* :func:`figure_sweep`: propellant fraction against Δi, aeroassisted and all-propulsive, with
  the crossover (:func:`crossover`) marked; :func:`read_sweep` reads a sweep file;
* :func:`figure_tornado`: the change of m_p/m_i per case of a sensitivity study.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import csv
import dataclasses
import json
import math
import os
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure
import numpy as np

from .panels import panel_grid
from .style import DEFAULT_STYLE, FigureStyle, styled
from ..series import AnalysisError

__all__ = ['PAPER_SWEEP_POINTS', 'crossover', 'figure_sweep', 'figure_tornado', 'read_sweep']


#: The paper's propellant fractions (DESIGN.md section 5): Δi [deg] -> (aeroassisted,
#: all-propulsive).
PAPER_SWEEP_POINTS = {5.0: (0.12, 0.17), 10.0: (0.22, 0.30)}


def crossover(delta_i_deg: Any, aeroassisted: Any, propulsive: Any) -> list[float]:
    """
    Find the Δi [deg] where the aeroassisted and all-propulsive curves cross.

    Linear interpolation of their difference between samples; empty when they do not cross
    in the range.
    """
    x = np.asarray(delta_i_deg, dtype=float)
    diff = np.asarray(aeroassisted, dtype=float) - np.asarray(propulsive, dtype=float)
    out = []
    for k in range(len(x) - 1):
        a, b = diff[k], diff[k + 1]
        if not (np.isfinite(a) and np.isfinite(b)):
            continue
        if a == 0.0:
            out.append(float(x[k]))
        elif a * b < 0.0:
            out.append(float(x[k] + (x[k + 1] - x[k]) * a / (a - b)))
    if len(x) and diff[-1] == 0.0:
        out.append(float(x[-1]))
    return out


@styled
def figure_sweep(delta_i_deg: Any, aeroassisted_fraction: Any, propulsive_fraction: Any,
                 paper_points: Mapping[float, tuple[float, float]] | None = None,
                 style: FigureStyle = DEFAULT_STYLE,
                 others: Mapping[str, Any] | None = None,
                 label: str = 'aeroassisted (optimal plan)') -> Figure:
    """
    Propellant fraction m_p/m_i against Δi_f: aeroassisted (optimal) and all-propulsive.

    Parameters
    ----------
    delta_i_deg
        Target inclination changes [deg], increasing.
    aeroassisted_fraction, propulsive_fraction
        m_p/m_i of each [1]; NaN where a plan failed (left as a gap).
    paper_points
        Δi [deg] -> (aeroassisted, propulsive) values to mark (default: the paper's at 5 and
        10 deg; ``{}`` for none).
    style
        Sizes and rendering.
    others
        Further aeroassisted series (label -> m_p/m_i at the same Δi), e.g. another vehicle.
    label
        Legend label of ``aeroassisted_fraction``.

    Raises
    ------
    AnalysisError
        Arrays of different lengths, fewer than two points, or Δi not increasing.

    """
    x = np.asarray(delta_i_deg, dtype=float)
    aero = np.asarray(aeroassisted_fraction, dtype=float)
    prop = np.asarray(propulsive_fraction, dtype=float)
    if not (x.ndim == aero.ndim == prop.ndim == 1 and x.size == aero.size == prop.size):
        raise AnalysisError(f'sweep: delta_i_deg, aeroassisted_fraction and '
                            f'propulsive_fraction must be 1-D of one length (got {x.shape}, '
                            f'{aero.shape}, {prop.shape})')
    if x.size < 2 or np.any(np.diff(x) <= 0):
        raise AnalysisError('sweep: need at least two increasing delta_i_deg values')
    points = PAPER_SWEEP_POINTS if paper_points is None else paper_points
    style = dataclasses.replace(style, width_in=min(style.width_in, 7.5),
                                panel_height_in=max(style.panel_height_in, 3.6))
    fig, axes = panel_grid(1, 1, style, r'Propellant for a plane change $\Delta i_f$: '
                           'aeroassisted vs all-propulsive', sharex=False)
    ax = axes[0, 0]
    ax.plot(x, aero, 'o-', color='C0', markersize=3, label=label)
    for k, (name, values) in enumerate((others or {}).items()):
        ax.plot(x, np.asarray(values, dtype=float), '^--', color=f'C{k + 4}', markersize=3,
                label=name)
    ax.plot(x, prop, 's-', color='C3', markersize=3, label='all-propulsive')
    ax.fill_between(x, aero, prop, where=np.isfinite(aero) & (aero < prop), color='C0',
                    alpha=0.12, label='aeroassisted saves', interpolate=True)
    for value in crossover(x, aero, prop):
        ax.axvline(value, color='0.3', linestyle=':', linewidth=1.0)
        ax.annotate(rf'crossover $\Delta i$ = {value:.2f} deg', xy=(value, np.interp(
            value, x, prop)), xytext=(8, -24), textcoords='offset points',
            arrowprops={'arrowstyle': '->', 'color': '0.3'}, fontsize=style.font_size_pt)
    if points:
        xs = sorted(points)
        ax.plot(xs, [points[k][0] for k in xs], 'D', color='C0', markerfacecolor='none',
                markersize=8, label='paper, aeroassisted')
        ax.plot(xs, [points[k][1] for k in xs], 'D', color='C3', markerfacecolor='none',
                markersize=8, label='paper, all-propulsive')
    ax.set_xlabel(r'$\Delta i_f$ [deg]')
    ax.set_ylabel(r'$m_p / m_i$ [1]')
    ax.set_ylim(bottom=0.0)
    ax.legend(loc='upper left', frameon=False)
    return fig


def figure_tornado(rows: Sequence[Mapping[str, Any]],
                   style: FigureStyle = DEFAULT_STYLE) -> Figure:
    """
    Tornado chart of a sensitivity study: change of m_p/m_i per case, a panel per Δi_f.

    Parameters
    ----------
    rows
        Rows of :func:`aeroassist_ros.core.mission.sensitivity.sensitivity_study`
        (``delta_i_deg``, ``factor``, ``case``, ``propellant_fraction``, ``change``); the
        baseline row of each Δi_f gives the panel's reference value; a case without a plan is
        drawn as a cross at zero and labelled "no plan".
    style
        Sizes and rendering.

    Raises
    ------
    AnalysisError
        No baseline row.

    """
    angles = sorted({float(r['delta_i_deg']) for r in rows})
    bases = {float(r['delta_i_deg']): float(r['propellant_fraction']) for r in rows
             if r['factor'] == 'baseline'}
    if not angles or any(a not in bases for a in angles):
        raise AnalysisError('tornado: every Delta i_f needs its baseline row')
    cases = [r for r in rows if r['factor'] != 'baseline']
    labels = list(dict.fromkeys(f"{r['factor']}: {r['case']}" for r in cases))
    change = {(float(r['delta_i_deg']), f"{r['factor']}: {r['case']}"): float(r['change'])
              for r in cases}

    def size(label: str) -> float:
        values = [abs(change.get((a, label), math.nan)) for a in angles]
        finite = [v for v in values if math.isfinite(v)]
        return max(finite) if finite else 0.0
    labels.sort(key=size, reverse=True)   # one order for every panel: the largest effect first
    style = dataclasses.replace(style, panel_height_in=max(3.0, 0.32 * len(labels) + 1.0))
    fig, axes = panel_grid(1, len(angles), style, r'Sensitivity of the optimal $m_p/m_i$ to what '
                           'the paper leaves open', sharex=False)
    y = np.arange(len(labels))
    for k, (ax, angle) in enumerate(zip(axes[0], angles)):
        values = np.array([change.get((angle, label), math.nan) for label in labels])
        ax.barh(y, np.nan_to_num(values), color=['C3' if v > 0 else 'C0'
                                                 for v in np.nan_to_num(values)])
        for j in np.flatnonzero(~np.isfinite(values)):
            ax.plot(0.0, j, 'kx')
            ax.annotate('no plan', (0.0, j), xytext=(4, -3), textcoords='offset points',
                        fontsize=style.font_size_pt)
        ax.set_yticks(y, labels if k == 0 else [''] * len(labels),
                      fontsize=style.font_size_pt)
        ax.invert_yaxis()
        ax.axvline(0.0, color='0.2', linewidth=0.8)
        ax.set_xlabel(rf'change of $m_p/m_i$ [1] (baseline {bases[angle]:.4f})')
        ax.set_title(rf'$\Delta i_f$ = {angle:g} deg', fontsize=style.font_size_pt + 1)
    return fig


def read_sweep(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """
    Read a Δi sweep: CSV with a header, or JSON (a list of rows or a mapping of columns).

    Columns ``delta_i_deg``, ``aeroassisted_fraction``, ``propulsive_fraction``; rows are
    returned sorted by Δi.

    Raises
    ------
    AnalysisError
        Unreadable file or missing columns (the message names them).

    """
    path = Path(path)
    columns = ('delta_i_deg', 'aeroassisted_fraction', 'propulsive_fraction')
    try:
        text = path.read_text(encoding='utf-8')
    except OSError as error:
        raise AnalysisError(f'{path}: cannot read the sweep ({error})') from None
    rows: Any
    if path.suffix == '.json':
        try:
            rows = json.loads(text)
        except ValueError as error:
            raise AnalysisError(f'{path}: not JSON ({error})') from None
        if isinstance(rows, dict) and 'rows' in rows:
            rows = rows['rows']
    else:
        rows = list(csv.DictReader(text.splitlines()))
    if isinstance(rows, dict):
        data = rows
    elif isinstance(rows, list) and all(isinstance(r, dict) for r in rows):
        data = {c: [r.get(c) for r in rows] for c in columns}
    else:
        raise AnalysisError(f'{path}: expected rows or columns {", ".join(columns)}')
    missing = [c for c in columns if c not in data or any(v is None for v in data[c])]
    if missing:
        raise AnalysisError(f'{path}: missing column(s) {", ".join(missing)}')
    out = {}
    for c in columns:
        try:
            out[c] = np.array([float('nan') if v in ('', 'nan', None) else float(v)
                               for v in data[c]])
        except (TypeError, ValueError) as error:
            raise AnalysisError(f'{path}: column {c}: {error}') from None
    order = np.argsort(out['delta_i_deg'])
    return {c: v[order] for c, v in out.items()}
