# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Figures for any run: heating, tracking errors, and an overview of states and controls.

* :func:`figure_heating`: heat rate and wall temperature against their limits;
* :func:`figure_tracking`: tracking errors of the imposed outputs against their tolerances
  (default: those of :class:`~aeroassist_ros.analysis.checks.ReportConfig`);
* :func:`figure_overview`: the general layout for a run of a scenario without a paper figure.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import dataclasses
import math

from matplotlib.figure import Figure
import numpy as np

from .panels import (as_run_list, deflection_panel, figure_legend, heating_panels, limit_lines,
                     panel_grid, plot_series, run_labels)
from .style import DEFAULT_STYLE, FigureStyle, styled
from ..checks import ReportConfig
from ..run_data import RunData
from ..series import AnalysisError, display_label, Series

__all__ = ['figure_heating', 'figure_overview', 'figure_tracking']

#: Tolerance display units: tracking errors of altitude are shown in m, not km.
_ERROR_UNITS = {'speed': 'm/s', 'altitude': 'm', 'latitude': 'deg',
                'inclination_change': 'deg', 'sideslip': 'deg', 'bank_angle': 'deg',
                'angle_of_attack': 'deg', 'roll_rate_law': 'deg/s', 'thrust': 'N'}


@styled
def figure_heating(runs: RunData | Sequence[RunData], style: FigureStyle = DEFAULT_STYLE
                   ) -> Figure:
    """
    Heat-transfer rate and wall temperature against t, with their limits, for any runs.

    The heat-rate limit (50 W/cm^2), the heat rate at which the radiative-equilibrium wall
    temperature reaches its limit (the binding one at the default emissivity) and the
    wall-temperature limit (1666 K) are always drawn.
    """
    runs = as_run_list(runs)
    if not runs:
        raise AnalysisError('heating figure: no run given')
    labels = run_labels(runs)
    style = dataclasses.replace(style, width_in=style.width_in)
    fig, axes = panel_grid(1, 2, style, 'Heat-transfer rate and wall temperature', sharex=True)
    heating_panels(axes[0, 0], axes[0, 1], runs, style, labels, plan=True)
    figure_legend(fig, axes, style)
    return fig


@styled
def figure_tracking(runs: RunData | Sequence[RunData], tolerances_si: Mapping[str, float]
                    | None = None, style: FigureStyle = DEFAULT_STYLE) -> Figure:
    """
    Tracking error (achieved - desired) of every imposed output against t.

    Parameters
    ----------
    runs
        Runs to overlay.
    tolerances_si
        Output name -> tolerance (SI), drawn as ±lines (or named in the label when far off
        scale); default: those of :class:`~aeroassist_ros.analysis.checks.ReportConfig`.
    style
        Sizes and rendering.

    """
    runs = as_run_list(runs)
    if tolerances_si is None:
        tolerances_si = ReportConfig().tolerances_si()
    names: list[str] = []
    for run in runs:
        names += [n for n in run.imposed_outputs() if n not in names and run.has(
            f'achieved/{n}')]
    if not names:
        raise AnalysisError('tracking figure: the runs have no imposed outputs')
    cols = 2
    rows = math.ceil(len(names) / cols)
    fig, axes = panel_grid(rows, cols, style, 'Tracking error of the imposed outputs '
                           '(6-DOF integration minus the imposed law)')
    labels = run_labels(runs)
    for ax, name in zip(axes.ravel(), names):
        unit = _ERROR_UNITS.get(name)
        shown_unit = unit or runs[0].tracking_error(name).unit
        for i, run in enumerate(runs):
            if run.has(f'achieved/{name}'):
                plot_series(ax, run.tracking_error(name), i, labels[i], style, shown_unit)
        symbol = display_label(name, '').split(' [')[0]
        ax.set_ylabel(f'error of {symbol} [{shown_unit}]')
        if name in tolerances_si:
            base = runs[0].tracking_error(name)
            tol = float(Series(name, base.unit, np.zeros(1), np.array([tolerances_si[name]])
                               ).to(shown_unit).values[0])
            limit_lines(ax, (-tol, tol), shown_unit, style, color='C2', word='tolerance')
    for ax in axes.ravel()[len(names):]:
        ax.set_visible(False)
    if len(names) % cols:
        axes[-2, -1].tick_params(labelbottom=True)
        axes[-2, -1].set_xlabel('$t$ [s]')
    figure_legend(fig, axes, style)
    return fig


@styled
def figure_overview(runs: RunData | Sequence[RunData], style: FigureStyle = DEFAULT_STYLE
                    ) -> Figure:
    """General layout for a run of any scenario: V, h, α, β, σ, Δi, T, m, δe, δa, δr, N."""
    runs = as_run_list(runs)
    if not runs:
        raise AnalysisError('overview figure: no run given')
    labels = run_labels(runs)
    title = ', '.join(dict.fromkeys(run.label() for run in runs))
    fig, axes = panel_grid(4, 3, style, f'States and controls: {title}')
    names = (('state', 'speed'), ('state', 'altitude'), ('state', 'latitude'),
             ('state', 'angle_of_attack'), ('state', 'sideslip'), ('state', 'bank_angle'),
             ('state', 'inclination_change'), ('control', 'thrust'), ('state', 'mass'),
             ('control', 'elevator'), ('control', 'aileron'), ('control', 'rudder'))
    for ax, (group, name) in zip(axes.ravel(), names):
        if group == 'control' and name != 'thrust':
            deflection_panel(ax, runs, name, style, labels)
            continue
        for i, run in enumerate(runs):
            if run.has(f'{group}/{name}'):
                plot_series(ax, run.series(f'{group}/{name}'), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    figure_legend(fig, axes, style)
    return fig
