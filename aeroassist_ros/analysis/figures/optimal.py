# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The paper's figure of an optimal plane change: Fig. 5a/5b (:func:`figure_optimal`).

h, Δi, T over the whole maneuver; α with α[(L/D)max], σ, L/D with (L/D)max, β, δe, δa, δr,
heat rate and wall temperature over the atmospheric pass; the planner's profiles beside the
6-DOF inverse simulation that flies them. A closed-loop pass also gets its plan history
(:func:`figure_replans`).
"""

from __future__ import annotations

import math

from matplotlib.figure import Figure
import numpy as np

from .panels import (deflection_panel, empty_note, figure_legend, heating_panels, panel_grid,
                     plot_series, require_runs)
from .style import DEFAULT_STYLE, FigureStyle, styled
from ..catalog import CAPTIONS, paper_figure_of
from ..run_data import RunData
from ..series import display_label, Series

__all__ = ['figure_optimal', 'figure_replans']


@styled
def figure_optimal(run: RunData, style: FigureStyle = DEFAULT_STYLE) -> Figure:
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
    require_runs([run], 'Fig. 5', ('plan/altitude', 'plan/inclination_change',
                                   'plan/angle_of_attack', 'plan/bank_angle', 'plan/thrust'))
    figure = paper_figure_of(run) or 'Fig. 5'
    target = run.summary.get('delta_i_target_deg')
    if target is None:
        target = math.degrees(float(run.plan('inclination_change').values[-1]))
    fig, axes = panel_grid(4, 3, style, f'{figure} — {CAPTIONS["Fig. 5"]}, '
                           rf'$\Delta i_f$ = {target:g} deg', sharex=False)
    p = axes.ravel()
    window = run.plan_phase_window(1)
    six_dof = run.has('state/altitude')
    plan_kw = {'color': '0.45', 'linestyle': '--'}
    # Whole maneuver.
    for ax, name in zip(p[:3], ('altitude', 'inclination_change', 'thrust')):
        plot_series(ax, run.plan(name), 0, 'plan', style, **plan_kw)
        if six_dof and run.has(f'state/{name}' if name != 'thrust' else 'control/thrust'):
            series = run.state(name) if name != 'thrust' else run.control('thrust')
            plot_series(ax, series, 0, '6-DOF inverse simulation', style)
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
    plot_series(alpha_ax, run.plan('angle_of_attack'), 0, 'plan', style, **plan_kw)
    if six_dof:
        plot_series(alpha_ax, run.state('angle_of_attack'), 0, '6-DOF inverse simulation', style)
    ld_max, alpha_max = _max_ld(run)
    if alpha_max is not None:
        plot_series(alpha_ax, alpha_max, 0, _MAX_LD_LABEL, style, color='C2', linestyle='-.')
    alpha_ax.set_ylabel(display_label('angle_of_attack'))
    plot_series(sigma_ax, run.plan('bank_angle'), 0, 'plan', style, **plan_kw)
    if six_dof:
        plot_series(sigma_ax, run.state('bank_angle'), 0, '6-DOF inverse simulation', style)
    sigma_ax.set_ylabel(display_label('bank_angle'))
    if run.has_plan_profile('lift_to_drag'):
        plot_series(ld_ax, run.plan('lift_to_drag'), 0, 'plan', style, **plan_kw)
    if six_dof:
        plot_series(ld_ax, run.lift_to_drag('model'), 0, '6-DOF inverse simulation', style)
    if ld_max is not None:
        plot_series(ld_ax, ld_max, 0, _MAX_LD_LABEL, style, color='C2', linestyle='-.')
    ld_ax.set_ylabel(r'$L/D$, $(L/D)_{max}$')
    if run.has('state/sideslip'):
        plot_series(beta_ax, run.state('sideslip'), 0, '6-DOF inverse simulation', style)
    else:
        empty_note(beta_ax, 'no inverse simulation in this run')
    beta_ax.set_ylabel(display_label('sideslip'))
    for ax, name in ((de_ax, 'elevator'), (da_ax, 'aileron'), (dr_ax, 'rudder')):
        if run.has(f'control/{name}'):
            deflection_panel(ax, [run], name, style, ['6-DOF inverse simulation'])
        else:
            ax.set_ylabel(display_label(name))
            empty_note(ax, 'no inverse simulation in this run')
    heating_panels(q_ax, tw_ax, [run], style, ['6-DOF inverse simulation'], plan=True)
    for ax in pass_axes[-3:]:
        ax.set_xlabel('$t$ [s]')
    if window:
        pad = 0.03 * (window[1] - window[0])
        pass_axes[0].set_xlim(window[0] - pad, window[1] + pad)
    for ax in pass_axes[:-3]:
        ax.tick_params(labelbottom=False)
    figure_legend(fig, axes, style)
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


#: Panels of :func:`figure_replans`: (history key of the re-plans, 6-DOF state, label, to SI
#: display factor).
_REPLAN_PANELS = (('altitude_m', 'altitude', 'altitude $h$ [km]', 1e-3),
                  ('speed_m_s', 'speed', 'speed $V$ [m/s]', 1.0),
                  ('angle_of_attack_rad', 'angle_of_attack', r'$\alpha$ [deg]', 180.0 / math.pi),
                  ('bank_angle_rad', 'bank_angle', r'$\sigma$ [deg]', 180.0 / math.pi))


@styled
def figure_replans(run: RunData, style: FigureStyle = DEFAULT_STYLE) -> Figure:
    """
    Draw the plan history of a closed-loop pass: every re-plan faint, what was flown bold.

    h, V, alpha, sigma over the atmospheric pass: the open-loop plan (dashed grey), each
    accepted re-plan from its switch on (thin, faint), the 6-DOF states flown (bold), and the
    re-plan times (dotted; red for a failed re-plan, whose plan was not flown).

    Raises
    ------
    AnalysisError
        A run without re-plans (``replan/`` histories: a closed-loop optimal run).

    """
    from ..series import AnalysisError
    h = run.histories
    if 'replan/record/time_s' not in h:
        raise AnalysisError(f'{run.label()}: no re-plans in this run (closed-loop optimal '
                            'scenarios have them: guidance.replan_period_s > 0)')
    fig, axes = panel_grid(2, 2, style, f'{run.label()}: plan history of the pass '
                           '(re-plans faint, flown bold)')
    ids = h.get('replan/plan_id', np.zeros(0))
    window = run.plan_phase_window(1)
    plan_time = h.get('plan/time_s', h.get('plan/t'))
    for ax, (key, state, label, factor) in zip(axes.ravel(), _REPLAN_PANELS):
        if plan_time is not None and f'plan/{key}' in h:
            ax.plot(plan_time, h[f'plan/{key}'] * factor, color='0.45', linestyle='--',
                    linewidth=style.line_width_pt, label='open-loop plan')
        for k, plan_id in enumerate(np.unique(ids)):
            mine = ids == plan_id
            ax.plot(h['replan/time_s'][mine], h[f'replan/{key}'][mine] * factor, color='C0',
                    alpha=0.35, linewidth=0.6 * style.line_width_pt,
                    label='re-plans' if k == 0 else '_')
        if f'state/{state}' in h:
            ax.plot(h['t'], h[f'state/{state}'] * factor, color='C3',
                    linewidth=1.6 * style.line_width_pt, label='flown (6-DOF)')
        for t_s, accepted in zip(h['replan/record/time_s'], h['replan/record/accepted']):
            ax.axvline(t_s, color='0.6' if accepted else 'C3', linestyle=':', linewidth=0.6)
        ax.set_ylabel(label)
        ax.set_xlabel('$t$ [s]')
        if window:
            pad = 0.03 * (window[1] - window[0])
            ax.set_xlim(window[0] - pad, window[1] + pad)
    figure_legend(fig, axes, style)
    return fig
