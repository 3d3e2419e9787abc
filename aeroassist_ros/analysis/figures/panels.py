# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Building blocks of the figures: panel grids, curves, limit lines and the shared panels.

A figure is a grid of panels (:func:`panel_grid`); each run is drawn in its own colour and line
style (:func:`run_line_style`), imposed laws as a grey band beneath (:func:`plot_law`). Limits
(deflection, throttle, heat rate, wall temperature, tracking tolerance) are drawn as lines when
they lie near the data (within :attr:`~.style.FigureStyle.limit_view_factor` data spans);
otherwise drawing them would flatten the curve, and the limit is written in the axis label
(:func:`limit_lines`). :func:`require_runs` refuses a run of another scenario with an
:class:`~aeroassist_ros.analysis.series.AnalysisError` naming both.
"""

from __future__ import annotations

from collections.abc import Sequence
import math
from typing import Any

import matplotlib
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
import numpy as np

from .style import FigureStyle, rc_params
from ..catalog import FIGURE_OF_SCENARIO, paper_figure_of
from ..run_data import RunData
from ..series import AnalysisError, display_label, Series

__all__ = ['RUN_STYLES', 'as_run_list', 'deflection_panel', 'empty_note', 'figure_legend',
           'heating_panels', 'limit_lines', 'panel_grid', 'plot_law', 'plot_series',
           'require_runs', 'run_labels', 'run_line_style', 'throttle_panel']

#: Colour and line style of the runs overlaid in a panel, in order.
RUN_STYLES = (('C0', '-'), ('C1', '--'), ('C2', ':'), ('C3', '-.'), ('C4', '-'), ('C5', '--'))


def panel_grid(rows: int, cols: int, style: FigureStyle, title: str, sharex: bool = True
               ) -> tuple[Figure, np.ndarray]:
    """Return a new figure of ``rows`` x ``cols`` panels (t on x) and its axes array."""
    with matplotlib.rc_context(rc_params(style)):
        fig = Figure(figsize=(style.width_in, style.header_height_in + rows *
                              style.panel_height_in), dpi=style.dpi, layout='constrained')
        FigureCanvasAgg(fig)
        axes = np.atleast_2d(fig.subplots(rows, cols, sharex=sharex, squeeze=False))
        fig.suptitle(title, fontsize=style.font_size_pt + 2)
    for ax in axes.ravel():
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis='y', useOffset=False)
    for ax in axes[-1]:
        ax.set_xlabel('$t$ [s]')
    return fig, axes


def run_line_style(index: int) -> tuple[str, str]:
    """Colour and line style of the run drawn ``index``-th in a panel."""
    return RUN_STYLES[index % len(RUN_STYLES)]


def plot_series(ax: Axes, series: Series, index: int, label: str, style: FigureStyle,
                unit: str | None = None, **kw: Any) -> Any:
    """Draw a series in the display unit (or ``unit``) in the run's style."""
    shown = series.to(unit) if unit else series.display()
    color, line = run_line_style(index)
    kw.setdefault('color', color)
    kw.setdefault('linestyle', line)
    kw.setdefault('linewidth', style.line_width_pt)
    return ax.plot(shown.t, shown.values, label=label, **kw)[0]


def plot_law(ax: Axes, series: Series, style: FigureStyle, unit: str | None = None) -> Any:
    """Draw the imposed law as a wide grey band beneath the achieved curves."""
    shown = series.to(unit) if unit else series.display()
    return ax.plot(shown.t, shown.values, color='0.6', alpha=0.45, solid_capstyle='butt',
                   linewidth=4.0 * style.line_width_pt, label='imposed law', zorder=1)[0]


def _data_range(ax: Axes) -> tuple[float, float] | None:
    values = [line.get_ydata() for line in ax.get_lines() if not line.get_gid() == 'limit']
    data = np.concatenate([np.asarray(v, dtype=float).ravel() for v in values]) if values \
        else np.zeros(0)
    data = data[np.isfinite(data)]
    if not data.size:
        return None
    return float(np.min(data)), float(np.max(data))


def limit_lines(ax: Axes, limits: Sequence[float], unit: str, style: FigureStyle,
                color: str = 'C3', linestyle: str = '--', always: bool = False,
                word: str = 'limit') -> list[float]:
    """
    Draw horizontal limit lines near the data, else name them in the axis label.

    Returns the limits drawn; those off scale are added to the y label (``limit ±30 deg off
    scale``), in ``unit``.
    """
    span = _data_range(ax)
    drawn: list[float] = []
    if span is None:
        return drawn
    low, high = span
    width = max(high - low, 1e-12 * max(abs(low), abs(high), 1.0))
    reach = style.limit_view_factor * width
    off_scale = []
    for value in limits:
        if always or (low - reach <= value <= high + reach):
            line = ax.axhline(value, color=color, linestyle=linestyle, linewidth=1.0,
                              alpha=0.8, zorder=1.5)
            line.set_gid('limit')
            drawn.append(value)
        else:
            off_scale.append(value)
    if off_scale:
        suffix = f' {unit}' if unit and unit != '1' else ''
        if len(off_scale) == 2 and math.isclose(off_scale[0], -off_scale[1]):
            text = f'±{abs(off_scale[0]):g}{suffix}'
        else:
            text = ', '.join(f'{v:g}' for v in off_scale) + suffix
        ax.set_ylabel(f'{ax.get_ylabel()}\n{word} {text} off scale')
    return drawn


def _surface_limits(run: RunData, name: str) -> tuple[float, float]:
    low, high = getattr(run.vehicle.control_surfaces, name).deflection_limits_rad
    return math.degrees(low), math.degrees(high)


def deflection_panel(ax: Axes, runs: Sequence[RunData], name: str, style: FigureStyle,
                     labels: Sequence[str]) -> None:
    """Draw a control-surface deflection of each run with its limits."""
    for i, run in enumerate(runs):
        if run.has(f'control/{name}'):
            plot_series(ax, run.control(name), i, labels[i], style)
    ax.set_ylabel(display_label(name))
    limit_lines(ax, _surface_limits(runs[0], name), 'deg', style)


def _throttle(run: RunData) -> Series:
    """Thrust level δT = T / T_max (for on-off thrust: the mean level T0 Δt ν_T / T_max)."""
    thrust = run.control('thrust')
    t_max = run.vehicle.propulsion.thrust_max_N
    return Series('throttle', '1', thrust.t, thrust.values / t_max, key='control/thrust')


def _pulse_impulse_Ns(run: RunData) -> float:
    """T0 Δt of the pulses [N s]: the vehicle's, checked against thrust / ν_T of the run."""
    propulsion = run.vehicle.propulsion
    return propulsion.pulse_thrust_N * propulsion.pulse_width_s


def throttle_panel(ax: Axes, runs: Sequence[RunData], style: FigureStyle,
                   labels: Sequence[str]) -> None:
    """Draw the thrust level of each run (and the pulse frequency axis)."""
    for i, run in enumerate(runs):
        if run.has('control/thrust'):
            plot_series(ax, _throttle(run), i, labels[i], style)
    ax.set_ylabel(r'$\delta_T$ [1]')
    pulsed = [run for run in runs if run.thrust_mode == 'pulses']
    if pulsed:
        scale = pulsed[0].vehicle.propulsion.thrust_max_N / _pulse_impulse_Ns(pulsed[0])
        right = ax.secondary_yaxis('right', functions=(lambda x: x * scale,
                                                       lambda y: y / scale))
        right.set_ylabel(r'$\nu_T$ [Hz] (on-off thrust)')
        right.ticklabel_format(useOffset=False, style='plain')
    limit_lines(ax, (0.0, 1.0), '1', style)


def figure_legend(fig: Figure, axes: np.ndarray, style: FigureStyle) -> None:
    """One legend below the panels, each label once."""
    handles, labels = [], []
    for ax in axes.ravel():
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label and not label.startswith('_') and label not in labels:
                handles.append(handle)
                labels.append(label)
    if handles:
        fig.legend(handles, labels, loc='outside lower center', ncols=min(len(labels), 4),
                   frameon=False, fontsize=style.font_size_pt)


def run_labels(runs: Sequence[RunData]) -> list[str]:
    """Legend labels: scenario names, with the source when two runs share a scenario."""
    names = [run.label() for run in runs]
    out = []
    for run, name in zip(runs, names):
        mode = {'pulses': 'on-off thrust', 'continuous': 'continuous thrust'}.get(
            run.thrust_mode, '')
        label = name if not mode else f'{name} ({mode})'
        if names.count(name) > 1:
            source = run.summary.get('mode') or (run.source.name if run.source else '')
            label = f'{label}, {source}'
        out.append(label)
    return out


def require_runs(runs: Sequence[RunData], figure: str, keys: Sequence[str]) -> None:
    """Refuse runs of another scenario (by paper figure) or without the needed histories."""
    if not runs:
        raise AnalysisError(f'{figure}: no run given')
    wanted = sorted(s for s, f in FIGURE_OF_SCENARIO.items() if f.startswith(figure))
    for run in runs:
        shown = paper_figure_of(run)
        where = f' ({run.source})' if run.source else ''
        if shown and not shown.startswith(figure):
            raise AnalysisError(
                f'{figure} is drawn from a run of {" or ".join(wanted)}; run '
                f'{run.scenario!r}{where} belongs to {shown}')
        missing = [k for k in keys if not (run.has(k) or (k.startswith('plan/') and
                                                          run.has_plan_profile(k[5:])))]
        if missing:
            raise AnalysisError(f'{figure}: run {run.scenario or run.source!r}{where} lacks '
                                f'{", ".join(missing)}')


def empty_note(ax: Axes, text: str) -> None:
    """Write a grey note in the middle of an empty panel."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha='center', va='center', color='0.4')


def as_run_list(runs: RunData | Sequence[RunData]) -> list[RunData]:
    """Return one run or several as a list."""
    return [runs] if isinstance(runs, RunData) else list(runs)


def heating_panels(q_ax: Axes, tw_ax: Axes, runs: Sequence[RunData], style: FigureStyle,
                   labels: Sequence[str], plan: bool = False) -> None:
    """Draw heat rate and wall temperature with their limits (and plans)."""
    for i, run in enumerate(runs):
        if plan and run.has_plan_profile('heat_rate'):
            kw = {'color': '0.45', 'linestyle': '--'}
            plot_series(q_ax, run.plan('heat_rate'), i, 'plan', style, **kw)
            plot_series(tw_ax, run.plan('wall_temperature'), i, 'plan', style, **kw)
        if run.has('state/altitude') or run.has('derived/heat_rate'):
            plot_series(q_ax, run.heat_rate(), i, labels[i], style)
            plot_series(tw_ax, run.wall_temperature(), i, labels[i], style)
    limits = runs[0].heat_limits()
    q_ax.set_ylabel(display_label('heat_rate'))
    tw_ax.set_ylabel(display_label('wall_temperature'))
    q_ax.axhline(limits['heat_rate_W_cm2'], color='C3', linestyle='--', linewidth=1.0,
                 label='heat-rate limit', gid='limit')
    equivalent = limits.get('heat_rate_at_wall_temperature_limit_W_cm2')
    if equivalent:
        q_ax.axhline(equivalent, color='C1', linestyle=':', linewidth=1.2, gid='limit',
                     label=r'$\dot q$ at the $T_w$ limit')
    tw_ax.axhline(limits['wall_temperature_K'], color='C3', linestyle='--', linewidth=1.0,
                  label='wall-temperature limit', gid='limit')
