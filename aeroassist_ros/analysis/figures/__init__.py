# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's figures from runs (:class:`~aeroassist_ros.analysis.run_data.RunData`).

Every figure function takes runs (or study rows) and returns a
:class:`matplotlib.figure.Figure` built without pyplot; :func:`save_figure` writes PNG and
SVG. This package is the one import point of the figures; its modules, by family:

* :mod:`.inverse_cases`: Figs. 2, 3 and 4 (:func:`figure_case1`, :func:`figure_case2`,
  :func:`figure_case3`);
* :mod:`.optimal`: Fig. 5a/5b (:func:`figure_optimal`) and a closed-loop pass's plan history
  (:func:`figure_replans`);
* :mod:`.diagnostics`: :func:`figure_heating`, :func:`figure_tracking` and
  :func:`figure_overview`, for any run;
* :mod:`.studies`: the Δi sweep (:func:`figure_sweep`, :func:`crossover`,
  :func:`read_sweep`) and the sensitivity tornado (:func:`figure_tornado`);
* :mod:`.selection`: which figures a set of runs supports (:func:`figures_for_runs`);
* :mod:`.panels`: the building blocks (panel grids, curves, limit lines, shared panels);
* :mod:`.style`: :class:`FigureStyle`, the rc settings and :func:`save_figure`.

The paper's captions, file stems and the figure of each scenario are in
:mod:`aeroassist_ros.analysis.catalog`.
"""

from .diagnostics import figure_heating, figure_overview, figure_tracking
from .inverse_cases import figure_case1, figure_case2, figure_case3
from .optimal import figure_optimal, figure_replans
from .selection import figures_for_runs
from .studies import crossover, figure_sweep, figure_tornado, PAPER_SWEEP_POINTS, read_sweep
from .style import DEFAULT_STYLE, FigureStyle, save_figure

__all__ = ['DEFAULT_STYLE', 'FigureStyle', 'PAPER_SWEEP_POINTS', 'crossover', 'figure_case1',
           'figure_case2', 'figure_case3', 'figure_heating', 'figure_optimal', 'figure_overview',
           'figure_replans', 'figure_sweep', 'figure_tornado', 'figure_tracking',
           'figures_for_runs', 'read_sweep', 'save_figure']
