# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Which figures a set of runs supports (:func:`figures_for_runs`), by file stem.

Runs of one paper figure are drawn together (:data:`~aeroassist_ros.analysis.catalog.STEMS`
names the files); runs of other scenarios get an overview.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from matplotlib.figure import Figure

from .diagnostics import figure_heating, figure_overview, figure_tracking
from .inverse_cases import figure_case1, figure_case2, figure_case3
from .optimal import figure_optimal, figure_replans
from .style import DEFAULT_STYLE, FigureStyle
from ..catalog import paper_figure_of, STEMS
from ..run_data import RunData

__all__ = ['figures_for_runs']


def _group_by_figure(runs: Sequence[RunData]) -> dict[str, list[RunData]]:
    groups: dict[str, list[RunData]] = {}
    for run in runs:
        groups.setdefault(paper_figure_of(run), []).append(run)
    return groups


#: Builder of each paper figure of the inverse cases.
_BUILDERS: dict[str, Callable[..., Figure]] = {'Fig. 2': figure_case1, 'Fig. 3': figure_case2,
                                               'Fig. 4': figure_case3}


def figures_for_runs(runs: Sequence[RunData], style: FigureStyle = DEFAULT_STYLE,
                     extras: bool = True) -> dict[str, Figure]:
    """
    Draw the figures a set of runs supports, by file stem.

    Runs of one paper figure are drawn together (case1 with case1_onoff, the two case-3
    variants); optimal runs each get their Fig. 5; runs of other scenarios get
    :func:`figure_overview`. With ``extras``: :func:`figure_heating` and
    :func:`figure_tracking` of the runs of each group.
    """
    out: dict[str, Figure] = {}
    for figure, group in _group_by_figure(runs).items():
        if figure.startswith('Fig. 5'):
            for run in group:
                stem = STEMS.get(figure) or f'fig5_{run.label()}'
                out[stem] = figure_optimal(run, style)
                if 'replan/record/time_s' in run.histories:
                    out[f'{stem}_replans'] = figure_replans(run, style)
            stem_base = STEMS.get(figure, 'fig5')
        elif figure in _BUILDERS:
            stem_base = STEMS[figure]
            out[stem_base] = _BUILDERS[figure](group, style)
        else:
            stem_base = 'overview_' + '_'.join(dict.fromkeys(r.label() for r in group))
            out[stem_base] = figure_overview(group, style)
        if extras:
            out[f'{stem_base}_heating'] = figure_heating(group, style)
            if any(run.imposed_outputs() for run in group):
                out[f'{stem_base}_tracking'] = figure_tracking(group, style=style)
    return out
