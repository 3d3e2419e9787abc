# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's figures of the inverse cases: Figs. 2, 3 and 4 (Cases 1, 2 and 3).

* :func:`figure_case1` (Fig. 2): V, h, α, δT with ν_T, δe and m against t, the thrust modes
  overlaid;
* :func:`figure_case2` (Fig. 3): N, V/h, α, σ, β, δT, δe, δa, δr, Δi;
* :func:`figure_case3` (Fig. 4): Δi, α, σ, β, δT, δe, δa, δr, nominal and redundant overlaid.

Where the paper's panel is uninformative for a computed run, the choice is stated in the
function's docstring.
"""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.figure import Figure

from .panels import (as_run_list, deflection_panel, figure_legend, panel_grid, plot_law,
                     plot_series, require_runs, run_labels, run_line_style, throttle_panel)
from .style import DEFAULT_STYLE, FigureStyle, styled
from ..catalog import CAPTIONS
from ..run_data import RunData
from ..series import display_label

__all__ = ['figure_case1', 'figure_case2', 'figure_case3']


@styled
def figure_case1(runs: RunData | Sequence[RunData], style: FigureStyle = DEFAULT_STYLE
                 ) -> Figure:
    """
    Fig. 2: Case 1 (orbit-radius increase), the thrust modes overlaid.

    Panels: V and h (with the imposed law as a grey band), α, δT (left axis; for on-off thrust
    the mean level T0 Δt ν_T / T_max, read as ν_T on the right axis), δe, and the mass m (the
    paper's remark that α ends lower as the mass drops).

    Parameters
    ----------
    runs
        One or more runs of ``case1`` / ``case1_onoff`` (any order).
    style
        Sizes and rendering.

    Raises
    ------
    AnalysisError
        A run of another scenario, or missing histories.

    """
    runs = as_run_list(runs)
    require_runs(runs, 'Fig. 2', ('state/speed', 'state/altitude', 'state/angle_of_attack',
                                  'control/thrust', 'control/elevator'))
    labels = run_labels(runs)
    fig, axes = panel_grid(3, 2, style, f'Fig. 2 — {CAPTIONS["Fig. 2"]}')
    panels = axes.ravel()
    for name, ax in zip(('speed', 'altitude'), panels[:2]):
        if runs[0].has(f'desired/{name}'):
            plot_law(ax, runs[0].desired(name), style)
        for i, run in enumerate(runs):
            plot_series(ax, run.state(name), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    for i, run in enumerate(runs):
        plot_series(panels[2], run.state('angle_of_attack'), i, labels[i], style)
        plot_series(panels[5], run.state('mass'), i, labels[i], style)
    panels[2].set_ylabel(display_label('angle_of_attack'))
    panels[5].set_ylabel(display_label('mass'))
    throttle_panel(panels[3], runs, style, labels)
    deflection_panel(panels[4], runs, 'elevator', style, labels)
    figure_legend(fig, axes, style)
    return fig


@styled
def figure_case2(runs: RunData | Sequence[RunData], style: FigureStyle = DEFAULT_STYLE
                 ) -> Figure:
    """
    Fig. 3: Case 2 (assigned latitude change).

    Panels: N (with the imposed law), V and h, α, σ, β, δT, δe, δa, δr, Δi. V and h are held
    constant in this case, so their panel shows the deviations V - V_DES (left axis) and
    h - h_DES (right axis): the paper's flat lines would carry no information.

    Raises
    ------
    AnalysisError
        A run of another scenario, or missing histories.

    """
    runs = as_run_list(runs)
    require_runs(runs, 'Fig. 3', ('state/latitude', 'desired/speed', 'desired/altitude',
                                  'control/thrust', 'control/elevator', 'control/aileron',
                                  'control/rudder'))
    labels = run_labels(runs)
    fig, axes = panel_grid(5, 2, style, f'Fig. 3 — {CAPTIONS["Fig. 3"]}')
    p = axes.ravel()
    if runs[0].has('desired/latitude'):
        plot_law(p[0], runs[0].desired('latitude'), style)
    for i, run in enumerate(runs):
        plot_series(p[0], run.state('latitude'), i, labels[i], style)
    p[0].set_ylabel(display_label('latitude'))
    right = p[1].twinx()
    for i, run in enumerate(runs):
        line = run_line_style(i)[1]
        plot_series(p[1], run.tracking_error('speed'), i, '_', style, 'm/s', color='C0',
                    linestyle=line)
        plot_series(right, run.tracking_error('altitude'), i, '_', style, 'm', color='C3',
                    linestyle=line)
    p[1].set_ylabel(r'$V - V_{DES}$ [m/s]', color='C0')
    right.set_ylabel(r'$h - h_{DES}$ [m]', color='C3')
    right.ticklabel_format(axis='y', useOffset=False, style='plain')
    right.grid(False)
    for ax, name in zip((p[2], p[3], p[4]), ('angle_of_attack', 'bank_angle', 'sideslip')):
        for i, run in enumerate(runs):
            plot_series(ax, run.state(name), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    throttle_panel(p[5], runs, style, labels)
    for ax, name in zip((p[6], p[7], p[8]), ('elevator', 'aileron', 'rudder')):
        deflection_panel(ax, runs, name, style, labels)
    for i, run in enumerate(runs):
        plot_series(p[9], run.delta_i(), i, labels[i], style)
    p[9].set_ylabel(display_label('inclination_change'))
    figure_legend(fig, axes, style)
    return fig


@styled
def figure_case3(runs: RunData | Sequence[RunData], style: FigureStyle = DEFAULT_STYLE
                 ) -> Figure:
    """
    Fig. 4: Case 3 (Δi_f = 10 deg), nominal and redundant overlaid.

    Panels: Δi (with the imposed law), α, σ, β, δT, δe, δa, δr.

    Raises
    ------
    AnalysisError
        A run of another scenario, or missing histories.

    """
    runs = as_run_list(runs)
    require_runs(runs, 'Fig. 4', ('state/inclination_change', 'control/thrust', 'control/elevator',
                                  'control/aileron', 'control/rudder'))
    labels = run_labels(runs)
    fig, axes = panel_grid(4, 2, style, f'Fig. 4 — {CAPTIONS["Fig. 4"]}')
    p = axes.ravel()
    if runs[0].has('desired/inclination_change'):
        plot_law(p[0], runs[0].desired('inclination_change'), style)
    for ax, name in zip(p[:4], ('inclination_change', 'angle_of_attack', 'bank_angle',
                                'sideslip')):
        for i, run in enumerate(runs):
            plot_series(ax, run.state(name), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    throttle_panel(p[4], runs, style, labels)
    for ax, name in zip(p[5:8], ('elevator', 'aileron', 'rudder')):
        deflection_panel(ax, runs, name, style, labels)
    figure_legend(fig, axes, style)
    return fig
