# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's figures from runs (:class:`~.series.RunData`), as matplotlib Figure objects.

Every function takes runs and returns a :class:`matplotlib.figure.Figure` built without pyplot
(no global state, never shown; the Agg canvas renders it); :func:`save_figure` writes PNG and
SVG. Layouts follow the paper's figures; where the paper's panel is uninformative for a
computed run, the choice is stated in the function's docstring:

* :func:`figure_case1` (Fig. 2): V, h, α, δT with ν_T, δe and m against t, the thrust modes
  overlaid;
* :func:`figure_case2` (Fig. 3): N, V/h, α, σ, β, δT, δe, δa, δr, Δi;
* :func:`figure_case3` (Fig. 4): Δi, α, σ, β, δT, δe, δa, δr, nominal and redundant overlaid;
* :func:`figure_optimal` (Fig. 5a/5b): h, Δi, T over the whole maneuver; α with α[(L/D)max],
  σ, L/D with (L/D)max, β, δe, δa, δr, heat rate and wall temperature over the atmospheric pass;
* :func:`figure_heating`, :func:`figure_tracking`, :func:`figure_overview`: heat rate and wall
  temperature against their limits, tracking errors against their tolerances, and a general
  layout for any other scenario;
* :func:`figure_sweep`: propellant fraction against Δi, aeroassisted and all-propulsive, with
  the crossover marked.

Limits (deflection, throttle, heat rate, wall temperature, tracking tolerance) are drawn as
lines when they lie near the data (within :attr:`FigureStyle.limit_view_factor` data spans);
otherwise drawing them would flatten the curve, and the limit is written in the axis label.
A figure that needs a particular scenario refuses a run of another one with an
:class:`~.series.AnalysisError` naming both.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import csv
import dataclasses
import functools
import inspect
import json
import math
import os
from pathlib import Path
from typing import Any, TypeVar

import matplotlib

matplotlib.use('Agg')

from matplotlib.axes import Axes  # noqa: E402, I100 (after selecting the backend)
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
import numpy as np  # noqa: E402

from .run_data import AnalysisError, display_label, RunData, Series
from ..core.config.params import Config, param

__all__ = ['FIGURE_OF_SCENARIO', 'FigureStyle', 'crossover', 'figure_case1', 'figure_case2',
           'figure_case3', 'figure_heating', 'figure_optimal', 'figure_overview',
           'figure_sweep', 'figure_tornado', 'figure_tracking', 'figures_for_runs', 'read_sweep',
           'save_figure']

#: The paper figure each default scenario reproduces (a scenario file's ``paper.figure`` wins).
FIGURE_OF_SCENARIO = {'case1': 'Fig. 2', 'case1_onoff': 'Fig. 2', 'case2': 'Fig. 3',
                      'case3_nominal': 'Fig. 4', 'case3_redundant': 'Fig. 4',
                      'optimal_5deg': 'Fig. 5a', 'optimal_10deg': 'Fig. 5b'}
#: Paper captions.
_CAPTIONS = {'Fig. 2': 'Solution for an assigned change of the orbital radius (Case 1)',
             'Fig. 3': 'Solution for an assigned change of latitude (Case 2)',
             'Fig. 4': r'Solution for a change of the orbit plane angle $\Delta i_f$ = 10 deg '
                       '(Case 3)',
             'Fig. 5': 'Optimal trajectory and necessary controls'}
#: Tolerance display units: tracking errors of altitude are shown in m, not km.
_ERROR_UNITS = {'speed': 'm/s', 'altitude': 'm', 'latitude': 'deg',
                'inclination_change': 'deg', 'sideslip': 'deg', 'bank_angle': 'deg',
                'angle_of_attack': 'deg', 'roll_rate_law': 'deg/s', 'thrust': 'N'}


@dataclasses.dataclass(frozen=True)
class FigureStyle(Config):
    """Sizes and rendering of the figures."""

    width_in: float = param(11.0, unit='in', minimum=4.0, maximum=40.0,
                            description='Figure width')
    panel_height_in: float = param(1.9, unit='in', minimum=1.0, maximum=10.0,
                                   description='Height of one row of panels')
    header_height_in: float = param(0.8, unit='in', minimum=0.0, maximum=5.0,
                                    description='Height added for the title and the legend')
    dpi: int = param(110, unit='1/in', minimum=30, maximum=600,
                     description='Resolution of the PNG files')
    font_size_pt: float = param(9.0, unit='pt', minimum=4.0, maximum=30.0,
                                description='Base font size')
    line_width_pt: float = param(1.3, unit='pt', minimum=0.2, maximum=10.0,
                                 description='Width of the data lines')
    limit_view_factor: float = param(
        1.5, unit='1', minimum=0.0, maximum=1e6,
        description='A limit is drawn as a line when it lies within this many data spans of '
                    'the data; otherwise it is named in the axis label')


_DEFAULT_STYLE = FigureStyle()
_RUN_STYLES = (('C0', '-'), ('C1', '--'), ('C2', ':'), ('C3', '-.'), ('C4', '-'), ('C5', '--'))


# -- building blocks ------------------------------------------------------------------------


def _rc(style: FigureStyle) -> Any:
    return {'font.size': style.font_size_pt, 'axes.titlesize': style.font_size_pt,
            'axes.labelsize': style.font_size_pt, 'legend.fontsize': style.font_size_pt,
            'xtick.labelsize': style.font_size_pt - 1, 'ytick.labelsize': style.font_size_pt - 1,
            'lines.linewidth': style.line_width_pt, 'axes.formatter.useoffset': False,
            'axes.grid': True, 'grid.alpha': 0.3, 'svg.hashsalt': 'aeroassist_ros'}


F = TypeVar('F', bound=Callable[..., Figure])


def _styled(function: F) -> F:
    """Build the figure under the rc settings of its ``style`` argument."""
    signature = inspect.signature(function)

    @functools.wraps(function)
    def wrapper(*args: Any, **kwargs: Any) -> Figure:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        with matplotlib.rc_context(_rc(bound.arguments.get('style', _DEFAULT_STYLE))):
            return function(*args, **kwargs)
    return wrapper  # type: ignore[return-value]


def _grid(rows: int, cols: int, style: FigureStyle, title: str, sharex: bool = True
          ) -> tuple[Figure, np.ndarray]:
    with matplotlib.rc_context(_rc(style)):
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


def _run_style(index: int) -> tuple[str, str]:
    return _RUN_STYLES[index % len(_RUN_STYLES)]


def _plot(ax: Axes, series: Series, index: int, label: str, style: FigureStyle,
          unit: str | None = None, **kw: Any) -> Any:
    shown = series.to(unit) if unit else series.display()
    color, line = _run_style(index)
    kw.setdefault('color', color)
    kw.setdefault('linestyle', line)
    kw.setdefault('linewidth', style.line_width_pt)
    return ax.plot(shown.t, shown.values, label=label, **kw)[0]


def _law(ax: Axes, series: Series, style: FigureStyle, unit: str | None = None) -> Any:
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


def _limits(ax: Axes, limits: Sequence[float], unit: str, style: FigureStyle,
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


def _deflection_panel(ax: Axes, runs: Sequence[RunData], name: str, style: FigureStyle,
                      labels: Sequence[str]) -> None:
    for i, run in enumerate(runs):
        if run.has(f'control/{name}'):
            _plot(ax, run.control(name), i, labels[i], style)
    ax.set_ylabel(display_label(name))
    _limits(ax, _surface_limits(runs[0], name), 'deg', style)


def _throttle(run: RunData) -> Series:
    """Thrust level δT = T / T_max (for on-off thrust: the mean level T0 Δt ν_T / T_max)."""
    thrust = run.control('thrust')
    t_max = run.vehicle.propulsion.thrust_max_N
    return Series('throttle', '1', thrust.t, thrust.values / t_max, key='control/thrust')


def _pulse_impulse_Ns(run: RunData) -> float:
    """T0 Δt of the pulses [N s]: the vehicle's, checked against thrust / ν_T of the run."""
    propulsion = run.vehicle.propulsion
    return propulsion.pulse_thrust_N * propulsion.pulse_width_s


def _throttle_panel(ax: Axes, runs: Sequence[RunData], style: FigureStyle,
                    labels: Sequence[str]) -> None:
    for i, run in enumerate(runs):
        if run.has('control/thrust'):
            _plot(ax, _throttle(run), i, labels[i], style)
    ax.set_ylabel(r'$\delta_T$ [1]')
    pulsed = [run for run in runs if run.thrust_mode == 'pulses']
    if pulsed:
        scale = pulsed[0].vehicle.propulsion.thrust_max_N / _pulse_impulse_Ns(pulsed[0])
        right = ax.secondary_yaxis('right', functions=(lambda x: x * scale,
                                                       lambda y: y / scale))
        right.set_ylabel(r'$\nu_T$ [Hz] (on-off thrust)')
        right.ticklabel_format(useOffset=False, style='plain')
    _limits(ax, (0.0, 1.0), '1', style)


def _legend(fig: Figure, axes: np.ndarray, style: FigureStyle) -> None:
    handles, labels = [], []
    for ax in axes.ravel():
        for handle, label in zip(*ax.get_legend_handles_labels()):
            if label and not label.startswith('_') and label not in labels:
                handles.append(handle)
                labels.append(label)
    if handles:
        fig.legend(handles, labels, loc='outside lower center', ncols=min(len(labels), 4),
                   frameon=False, fontsize=style.font_size_pt)


def _labels(runs: Sequence[RunData]) -> list[str]:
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


def _figure_of(run: RunData) -> str:
    return str(run.paper.get('figure') or FIGURE_OF_SCENARIO.get(run.scenario, ''))


def _require(runs: Sequence[RunData], figure: str, keys: Sequence[str]) -> None:
    """Refuse runs of another scenario (by paper figure) or without the needed histories."""
    if not runs:
        raise AnalysisError(f'{figure}: no run given')
    wanted = sorted(s for s, f in FIGURE_OF_SCENARIO.items() if f.startswith(figure))
    for run in runs:
        shown = _figure_of(run)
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


def _empty_note(ax: Axes, text: str) -> None:
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha='center', va='center', color='0.4')


def _as_list(runs: RunData | Sequence[RunData]) -> list[RunData]:
    return [runs] if isinstance(runs, RunData) else list(runs)


# -- the paper's figures --------------------------------------------------------------------


@_styled
def figure_case1(runs: RunData | Sequence[RunData], style: FigureStyle = _DEFAULT_STYLE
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
    runs = _as_list(runs)
    _require(runs, 'Fig. 2', ('state/speed', 'state/altitude', 'state/angle_of_attack',
                              'control/thrust', 'control/elevator'))
    labels = _labels(runs)
    fig, axes = _grid(3, 2, style, f'Fig. 2 — {_CAPTIONS["Fig. 2"]}')
    panels = axes.ravel()
    for name, ax in zip(('speed', 'altitude'), panels[:2]):
        if runs[0].has(f'desired/{name}'):
            _law(ax, runs[0].desired(name), style)
        for i, run in enumerate(runs):
            _plot(ax, run.state(name), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    for i, run in enumerate(runs):
        _plot(panels[2], run.state('angle_of_attack'), i, labels[i], style)
        _plot(panels[5], run.state('mass'), i, labels[i], style)
    panels[2].set_ylabel(display_label('angle_of_attack'))
    panels[5].set_ylabel(display_label('mass'))
    _throttle_panel(panels[3], runs, style, labels)
    _deflection_panel(panels[4], runs, 'elevator', style, labels)
    _legend(fig, axes, style)
    return fig


@_styled
def figure_case2(runs: RunData | Sequence[RunData], style: FigureStyle = _DEFAULT_STYLE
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
    runs = _as_list(runs)
    _require(runs, 'Fig. 3', ('state/latitude', 'desired/speed', 'desired/altitude',
                              'control/thrust', 'control/elevator', 'control/aileron',
                              'control/rudder'))
    labels = _labels(runs)
    fig, axes = _grid(5, 2, style, f'Fig. 3 — {_CAPTIONS["Fig. 3"]}')
    p = axes.ravel()
    if runs[0].has('desired/latitude'):
        _law(p[0], runs[0].desired('latitude'), style)
    for i, run in enumerate(runs):
        _plot(p[0], run.state('latitude'), i, labels[i], style)
    p[0].set_ylabel(display_label('latitude'))
    right = p[1].twinx()
    for i, run in enumerate(runs):
        line = _run_style(i)[1]
        _plot(p[1], run.tracking_error('speed'), i, '_', style, 'm/s', color='C0',
              linestyle=line)
        _plot(right, run.tracking_error('altitude'), i, '_', style, 'm', color='C3',
              linestyle=line)
    p[1].set_ylabel(r'$V - V_{DES}$ [m/s]', color='C0')
    right.set_ylabel(r'$h - h_{DES}$ [m]', color='C3')
    right.ticklabel_format(axis='y', useOffset=False, style='plain')
    right.grid(False)
    for ax, name in zip((p[2], p[3], p[4]), ('angle_of_attack', 'bank_angle', 'sideslip')):
        for i, run in enumerate(runs):
            _plot(ax, run.state(name), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    _throttle_panel(p[5], runs, style, labels)
    for ax, name in zip((p[6], p[7], p[8]), ('elevator', 'aileron', 'rudder')):
        _deflection_panel(ax, runs, name, style, labels)
    for i, run in enumerate(runs):
        _plot(p[9], run.delta_i(), i, labels[i], style)
    p[9].set_ylabel(display_label('inclination_change'))
    _legend(fig, axes, style)
    return fig


@_styled
def figure_case3(runs: RunData | Sequence[RunData], style: FigureStyle = _DEFAULT_STYLE
                 ) -> Figure:
    """
    Fig. 4: Case 3 (Δi_f = 10 deg), nominal and redundant overlaid.

    Panels: Δi (with the imposed law), α, σ, β, δT, δe, δa, δr.

    Raises
    ------
    AnalysisError
        A run of another scenario, or missing histories.

    """
    runs = _as_list(runs)
    _require(runs, 'Fig. 4', ('state/inclination_change', 'control/thrust', 'control/elevator',
                              'control/aileron', 'control/rudder'))
    labels = _labels(runs)
    fig, axes = _grid(4, 2, style, f'Fig. 4 — {_CAPTIONS["Fig. 4"]}')
    p = axes.ravel()
    if runs[0].has('desired/inclination_change'):
        _law(p[0], runs[0].desired('inclination_change'), style)
    for ax, name in zip(p[:4], ('inclination_change', 'angle_of_attack', 'bank_angle',
                                'sideslip')):
        for i, run in enumerate(runs):
            _plot(ax, run.state(name), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    _throttle_panel(p[4], runs, style, labels)
    for ax, name in zip(p[5:8], ('elevator', 'aileron', 'rudder')):
        _deflection_panel(ax, runs, name, style, labels)
    _legend(fig, axes, style)
    return fig


@_styled
def figure_optimal(run: RunData, style: FigureStyle = _DEFAULT_STYLE) -> Figure:
    """
    Fig. 5a/5b: an optimal plane change and the controls that fly it.

    First row, over the whole maneuver (deorbit to circularization; the atmospheric pass
    shaded): h, Δi, T. Then over the atmospheric pass: α with α[(L/D)max], σ, L/D with
    (L/D)max, β, δe, δa, δr, heat rate and wall temperature with their limits, and the mass.
    Trajectory quantities come from the planner profiles (``plan/*``, dashed grey "plan") and,
    when the run holds the 6-DOF inverse simulation of the plan, from its states (solid);
    controls from that inverse simulation (panels say so when it is absent).

    Raises
    ------
    AnalysisError
        A run of another scenario, or a run without planner profiles.

    """
    _require([run], 'Fig. 5', ('plan/altitude', 'plan/inclination_change',
                               'plan/angle_of_attack', 'plan/bank_angle', 'plan/thrust'))
    figure = _figure_of(run) or 'Fig. 5'
    target = run.summary.get('delta_i_target_deg')
    if target is None:
        target = math.degrees(float(run.plan('inclination_change').values[-1]))
    fig, axes = _grid(4, 3, style, f'{figure} — {_CAPTIONS["Fig. 5"]}, '
                      rf'$\Delta i_f$ = {target:g} deg', sharex=False)
    p = axes.ravel()
    window = run.plan_phase_window(1)
    six_dof = run.has('state/altitude')
    plan_kw = {'color': '0.45', 'linestyle': '--'}
    # Whole maneuver.
    for ax, name in zip(p[:3], ('altitude', 'inclination_change', 'thrust')):
        _plot(ax, run.plan(name), 0, 'plan', style, **plan_kw)
        if six_dof and run.has(f'state/{name}' if name != 'thrust' else 'control/thrust'):
            series = run.state(name) if name != 'thrust' else run.control('thrust')
            _plot(ax, series, 0, '6-DOF inverse simulation', style)
        ax.set_ylabel(display_label(name))
        if window:
            ax.axvspan(*window, color='C2', alpha=0.08, label='atmospheric pass', zorder=0)
    for ax in p[1:3]:
        ax.sharex(p[0])
    p[0].set_xlabel('$t$ [s]')
    p[1].set_xlabel('$t$ [s]')
    p[2].set_xlabel('$t$ [s]')
    # Atmospheric pass.
    pass_axes = p[3:]
    for ax in pass_axes[1:]:
        ax.sharex(pass_axes[0])
    alpha_ax, sigma_ax, ld_ax, beta_ax, de_ax, da_ax, dr_ax, q_ax, tw_ax = pass_axes
    _plot(alpha_ax, run.plan('angle_of_attack'), 0, 'plan', style, **plan_kw)
    if six_dof:
        _plot(alpha_ax, run.state('angle_of_attack'), 0, '6-DOF inverse simulation', style)
    ld_max, alpha_max = _max_ld(run)
    if alpha_max is not None:
        _plot(alpha_ax, alpha_max, 0, _MAX_LD_LABEL, style, color='C2', linestyle='-.')
    alpha_ax.set_ylabel(display_label('angle_of_attack'))
    _plot(sigma_ax, run.plan('bank_angle'), 0, 'plan', style, **plan_kw)
    if six_dof:
        _plot(sigma_ax, run.state('bank_angle'), 0, '6-DOF inverse simulation', style)
    sigma_ax.set_ylabel(display_label('bank_angle'))
    if run.has_plan_profile('lift_to_drag'):
        _plot(ld_ax, run.plan('lift_to_drag'), 0, 'plan', style, **plan_kw)
    if six_dof:
        _plot(ld_ax, run.lift_to_drag('model'), 0, '6-DOF inverse simulation', style)
    if ld_max is not None:
        _plot(ld_ax, ld_max, 0, _MAX_LD_LABEL, style, color='C2', linestyle='-.')
    ld_ax.set_ylabel(r'$L/D$, $(L/D)_{max}$')
    if run.has('state/sideslip'):
        _plot(beta_ax, run.state('sideslip'), 0, '6-DOF inverse simulation', style)
    else:
        _empty_note(beta_ax, 'no inverse simulation in this run')
    beta_ax.set_ylabel(display_label('sideslip'))
    for ax, name in ((de_ax, 'elevator'), (da_ax, 'aileron'), (dr_ax, 'rudder')):
        if run.has(f'control/{name}'):
            _deflection_panel(ax, [run], name, style, ['6-DOF inverse simulation'])
        else:
            ax.set_ylabel(display_label(name))
            _empty_note(ax, 'no inverse simulation in this run')
    _heating_panels(q_ax, tw_ax, [run], style, ['6-DOF inverse simulation'], plan=True)
    for ax in pass_axes[-3:]:
        ax.set_xlabel('$t$ [s]')
    if window:
        pad = 0.03 * (window[1] - window[0])
        pass_axes[0].set_xlim(window[0] - pad, window[1] + pad)
    for ax in pass_axes[:-3]:
        ax.tick_params(labelbottom=False)
    _legend(fig, axes, style)
    return fig


_MAX_LD_LABEL = r'$(L/D)_{max}$ and $\alpha[(L/D)_{max}]$'


def _max_ld(run: RunData) -> tuple[Series | None, Series | None]:
    if run.has_plan_profile('max_lift_to_drag') and run.has_plan_profile(
            'alpha_max_lift_to_drag'):
        return (run.plan('max_lift_to_drag').finite(),
                run.plan('alpha_max_lift_to_drag').finite())
    if run.has('state/mach'):
        return run.max_lift_to_drag()
    return None, None


def _heating_panels(q_ax: Axes, tw_ax: Axes, runs: Sequence[RunData], style: FigureStyle,
                    labels: Sequence[str], plan: bool = False) -> None:
    for i, run in enumerate(runs):
        if plan and run.has_plan_profile('heat_rate'):
            kw = {'color': '0.45', 'linestyle': '--'}
            _plot(q_ax, run.plan('heat_rate'), i, 'plan', style, **kw)
            _plot(tw_ax, run.plan('wall_temperature'), i, 'plan', style, **kw)
        if run.has('state/altitude') or run.has('derived/heat_rate'):
            _plot(q_ax, run.heat_rate(), i, labels[i], style)
            _plot(tw_ax, run.wall_temperature(), i, labels[i], style)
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


@_styled
def figure_heating(runs: RunData | Sequence[RunData], style: FigureStyle = _DEFAULT_STYLE
                   ) -> Figure:
    """
    Heat-transfer rate and wall temperature against t, with their limits, for any runs.

    The heat-rate limit (50 W/cm^2), the heat rate at which the radiative-equilibrium wall
    temperature reaches its limit (the binding one at the default emissivity) and the
    wall-temperature limit (1666 K) are always drawn.
    """
    runs = _as_list(runs)
    if not runs:
        raise AnalysisError('heating figure: no run given')
    labels = _labels(runs)
    style = dataclasses.replace(style, width_in=style.width_in)
    fig, axes = _grid(1, 2, style, 'Heat-transfer rate and wall temperature', sharex=True)
    _heating_panels(axes[0, 0], axes[0, 1], runs, style, labels, plan=True)
    _legend(fig, axes, style)
    return fig


@_styled
def figure_tracking(runs: RunData | Sequence[RunData], tolerances_si: Mapping[str, float]
                    | None = None, style: FigureStyle = _DEFAULT_STYLE) -> Figure:
    """
    Tracking error (achieved - desired) of every imposed output against t.

    Parameters
    ----------
    runs
        Runs to overlay.
    tolerances_si
        Output name -> tolerance (SI), drawn as ±lines (or named in the label when far off
        scale); default: those of :class:`~.report.ReportConfig`.
    style
        Sizes and rendering.

    """
    runs = _as_list(runs)
    if tolerances_si is None:
        from .report import ReportConfig
        tolerances_si = ReportConfig().tolerances_si()
    names: list[str] = []
    for run in runs:
        names += [n for n in run.imposed_outputs() if n not in names and run.has(
            f'achieved/{n}')]
    if not names:
        raise AnalysisError('tracking figure: the runs have no imposed outputs')
    cols = 2
    rows = math.ceil(len(names) / cols)
    fig, axes = _grid(rows, cols, style, 'Tracking error of the imposed outputs '
                      '(6-DOF integration minus the imposed law)')
    labels = _labels(runs)
    for ax, name in zip(axes.ravel(), names):
        unit = _ERROR_UNITS.get(name)
        shown_unit = unit or runs[0].tracking_error(name).unit
        for i, run in enumerate(runs):
            if run.has(f'achieved/{name}'):
                _plot(ax, run.tracking_error(name), i, labels[i], style, shown_unit)
        symbol = display_label(name, '').split(' [')[0]
        ax.set_ylabel(f'error of {symbol} [{shown_unit}]')
        if name in tolerances_si:
            base = runs[0].tracking_error(name)
            tol = float(Series(name, base.unit, np.zeros(1), np.array([tolerances_si[name]])
                               ).to(shown_unit).values[0])
            _limits(ax, (-tol, tol), shown_unit, style, color='C2', word='tolerance')
    for ax in axes.ravel()[len(names):]:
        ax.set_visible(False)
    if len(names) % cols:
        axes[-2, -1].tick_params(labelbottom=True)
        axes[-2, -1].set_xlabel('$t$ [s]')
    _legend(fig, axes, style)
    return fig


@_styled
def figure_overview(runs: RunData | Sequence[RunData], style: FigureStyle = _DEFAULT_STYLE
                    ) -> Figure:
    """General layout for a run of any scenario: V, h, α, β, σ, Δi, T, m, δe, δa, δr, N."""
    runs = _as_list(runs)
    if not runs:
        raise AnalysisError('overview figure: no run given')
    labels = _labels(runs)
    title = ', '.join(dict.fromkeys(run.label() for run in runs))
    fig, axes = _grid(4, 3, style, f'States and controls: {title}')
    names = (('state', 'speed'), ('state', 'altitude'), ('state', 'latitude'),
             ('state', 'angle_of_attack'), ('state', 'sideslip'), ('state', 'bank_angle'),
             ('state', 'inclination_change'), ('control', 'thrust'), ('state', 'mass'),
             ('control', 'elevator'), ('control', 'aileron'), ('control', 'rudder'))
    for ax, (group, name) in zip(axes.ravel(), names):
        if group == 'control' and name != 'thrust':
            _deflection_panel(ax, runs, name, style, labels)
            continue
        for i, run in enumerate(runs):
            if run.has(f'{group}/{name}'):
                _plot(ax, run.series(f'{group}/{name}'), i, labels[i], style)
        ax.set_ylabel(display_label(name))
    _legend(fig, axes, style)
    return fig


# -- the Δi sweep ---------------------------------------------------------------------------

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


@_styled
def figure_sweep(delta_i_deg: Any, aeroassisted_fraction: Any, propulsive_fraction: Any,
                 paper_points: Mapping[float, tuple[float, float]] | None = None,
                 style: FigureStyle = _DEFAULT_STYLE,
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
    fig, axes = _grid(1, 1, style, r'Propellant for a plane change $\Delta i_f$: aeroassisted '
                      'vs all-propulsive', sharex=False)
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
                   style: FigureStyle = _DEFAULT_STYLE) -> Figure:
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
    fig, axes = _grid(1, len(angles), style, r'Sensitivity of the optimal $m_p/m_i$ to what '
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


# -- choosing and saving --------------------------------------------------------------------


def _group_by_figure(runs: Sequence[RunData]) -> dict[str, list[RunData]]:
    groups: dict[str, list[RunData]] = {}
    for run in runs:
        groups.setdefault(_figure_of(run), []).append(run)
    return groups


_STEMS = {'Fig. 2': 'fig2_case1', 'Fig. 3': 'fig3_case2', 'Fig. 4': 'fig4_case3',
          'Fig. 5a': 'fig5a_optimal_5deg', 'Fig. 5b': 'fig5b_optimal_10deg'}
_BUILDERS: dict[str, Callable[..., Figure]] = {'Fig. 2': figure_case1, 'Fig. 3': figure_case2,
                                               'Fig. 4': figure_case3}


def figures_for_runs(runs: Sequence[RunData], style: FigureStyle = _DEFAULT_STYLE,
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
                stem = _STEMS.get(figure) or f'fig5_{run.label()}'
                out[stem] = figure_optimal(run, style)
            stem_base = _STEMS.get(figure, 'fig5')
        elif figure in _BUILDERS:
            stem_base = _STEMS[figure]
            out[stem_base] = _BUILDERS[figure](group, style)
        else:
            stem_base = 'overview_' + '_'.join(dict.fromkeys(r.label() for r in group))
            out[stem_base] = figure_overview(group, style)
        if extras:
            out[f'{stem_base}_heating'] = figure_heating(group, style)
            if any(run.imposed_outputs() for run in group):
                out[f'{stem_base}_tracking'] = figure_tracking(group, style=style)
    return out


def save_figure(fig: Figure, directory: str | os.PathLike[str], stem: str,
                formats: Sequence[str] = ('png', 'svg')) -> list[Path]:
    """
    Write ``fig`` as ``<directory>/<stem>.<format>`` for each format; return the paths.

    SVG files carry no date and a fixed id salt, so a rerun writes the same file.
    """
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for fmt in formats:
        path = directory / f'{stem}.{fmt}'
        metadata = {'Date': None} if fmt == 'svg' else None
        with matplotlib.rc_context(_rc(_DEFAULT_STYLE)):
            fig.savefig(path, format=fmt, metadata=metadata)
        paths.append(path)
    return paths
