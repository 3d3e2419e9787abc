# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's figures: which scenario each reproduces, its caption, and its file stem.

Shared by the figures (their titles, which runs are drawn together) and the report (captions,
which runs are compared); plain data, no plotting.
"""

from __future__ import annotations

from .run_data import RunData

__all__ = ['CAPTIONS', 'FIGURE_OF_SCENARIO', 'STEMS', 'paper_figure_of']

#: The paper figure each default scenario reproduces (a scenario file's ``paper.figure`` wins).
FIGURE_OF_SCENARIO = {'case1': 'Fig. 2', 'case1_onoff': 'Fig. 2', 'case2': 'Fig. 3',
                      'case3_nominal': 'Fig. 4', 'case3_redundant': 'Fig. 4',
                      'optimal_5deg': 'Fig. 5a', 'optimal_10deg': 'Fig. 5b'}
#: Caption of each paper figure (Fig. 5 for both of its panels).
CAPTIONS = {'Fig. 2': 'Solution for an assigned change of the orbital radius (Case 1)',
            'Fig. 3': 'Solution for an assigned change of latitude (Case 2)',
            'Fig. 4': r'Solution for a change of the orbit plane angle $\Delta i_f$ = 10 deg '
                      '(Case 3)',
            'Fig. 5': 'Optimal trajectory and necessary controls'}
#: File stem of each paper figure drawn from runs.
STEMS = {'Fig. 2': 'fig2_case1', 'Fig. 3': 'fig3_case2', 'Fig. 4': 'fig4_case3',
         'Fig. 5a': 'fig5a_optimal_5deg', 'Fig. 5b': 'fig5b_optimal_10deg'}


def paper_figure_of(run: RunData) -> str:
    """
    Return the paper figure a run reproduces ('' for none).

    The scenario file's ``paper.figure``, else :data:`FIGURE_OF_SCENARIO` of the run's scenario
    name.
    """
    return str(run.paper.get('figure') or FIGURE_OF_SCENARIO.get(run.scenario, ''))
