# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The results of a Monte Carlo campaign folder: table, statistics, figures and report.

From the run records of :func:`aeroassist_ros.core.mission.campaign.run_campaign`
(``runs/run_NNNNN.json``), :func:`write_campaign_results` writes

- ``runs.csv``: one row per run (index, status, every sampled value under its key, every
  outcome figure; SI unless the name says otherwise), sorted by index;
- ``campaign.json``: the settings and the statistics
  (:func:`~aeroassist_ros.core.mission.campaign.campaign_statistics`: success probability
  with a Wilson 95 % interval, percentiles of propellant and margins);
- ``figures/campaign_histograms``: propellant, peak wall temperature and heat rate against the
  limits, radius errors (re-planned and open loop);
  ``figures/campaign_fan``: altitude and Delta i of every run against time;
  ``figures/campaign_orbit_errors``: final radius error against inclination error;
- ``report.md``.

``aeroassist analyze DIR`` recognizes a campaign folder (it has ``campaign_settings.json``)
and writes the same.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import csv
import json
import math
import os
from pathlib import Path
from typing import Any

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
import numpy as np

from .comparison import markdown_table
from .figures.style import DEFAULT_STYLE, FigureStyle, rc_params, save_figure
from ..core.mission.campaign import campaign_statistics, read_runs

__all__ = ['campaign_figures', 'campaign_limits', 'campaign_table', 'is_campaign_dir',
           'write_campaign_results']


def is_campaign_dir(path: str | os.PathLike[str]) -> bool:
    """Tell whether ``path`` is a campaign folder (it holds ``campaign_settings.json``)."""
    return (Path(path) / 'campaign_settings.json').is_file()


def campaign_table(records: Sequence[Mapping[str, Any]]) -> tuple[list[str], list[list[Any]]]:
    """
    Return the table of runs of ``runs.csv``: (header, rows), one row per record in its order.

    Columns: ``index``, ``status``, every sampled key (its scenario key, in the key's unit),
    every outcome figure (SI unless the name says otherwise), ``wall_time_s`` and ``reason``;
    a value a run does not have (a failed run's outcome) is ``''``.
    """
    sampled = sorted({k for r in records for k in r.get('sampled', {})})
    outcome = sorted({k for r in records for k in r.get('outcome', {})})
    header = ['index', 'status', *sampled, *outcome, 'wall_time_s', 'reason']
    rows = []
    for r in records:
        rows.append([r['index'], r.get('status', ''),
                     *[r.get('sampled', {}).get(k, '') for k in sampled],
                     *[r.get('outcome', {}).get(k, '') for k in outcome],
                     r.get('wall_time_s', ''), r.get('reason', '')])
    return header, rows


def _new_figure(width_in: float, height_in: float, style: FigureStyle) -> Figure:
    fig = Figure(figsize=(width_in, height_in), dpi=style.dpi, layout='tight')
    FigureCanvasAgg(fig)
    return fig


def campaign_figures(records: Sequence[Mapping[str, Any]], limits: Mapping[str, float],
                     style: FigureStyle = DEFAULT_STYLE) -> dict[str, Figure]:
    """
    Draw the figures of a campaign's records: file stem -> Figure (built without pyplot).

    ``campaign_histograms``: propellant, peak wall temperature and heat rate (with the limits
    of ``limits``: ``wall_temperature_K`` [K], ``heat_rate_W_cm2`` [W/cm^2], from
    :func:`campaign_limits`) and the final radius errors; ``campaign_fan``: altitude and
    Delta i of every finished run against time (blue: success, red: not);
    ``campaign_orbit_errors``: final radius error against inclination error, re-planned and
    open loop (optimal scenarios only). No figure without a finished run.
    """
    finished = [r for r in records if r.get('status') == 'ok']
    if not finished:
        return {}

    def values(key: str) -> np.ndarray:
        return np.array([r['outcome'][key] for r in finished if key in r['outcome']], float)
    figures: dict[str, Figure] = {}
    with matplotlib.rc_context(rc_params(style)):
        panels = [('propellant_fraction', 'm_p / m_i (whole manoeuvre)', None),
                  ('max_wall_temperature_K', 'peak wall temperature [K]',
                   limits.get('wall_temperature_K')),
                  ('max_heat_rate_W_cm2', 'peak heat rate [W/cm^2]',
                   limits.get('heat_rate_W_cm2')),
                  ('radius_error_m', 'final radius error, re-planned [km]', None),
                  ('open_loop_radius_error_m', 'final radius error, open loop [km]', None)]
        panels = [p for p in panels if values(p[0]).size]
        fig = _new_figure(3.2 * len(panels), 3.0, style)
        axes = fig.subplots(1, len(panels), squeeze=False)
        for ax, (key, label, limit) in zip(axes[0], panels):
            data = values(key) / (1e3 if key.endswith('radius_error_m') else 1.0)
            ax.hist(data, bins=min(30, max(5, data.size // 5)), color='tab:blue', alpha=0.8)
            if limit is not None:
                ax.axvline(limit, color='tab:red', linestyle='--', label='limit')
                ax.legend()
            ax.set_xlabel(label)
        axes[0][0].set_ylabel('runs')
        fig.suptitle(f'{len(finished)} runs')
        figures['campaign_histograms'] = fig

        fig = _new_figure(7.0, 5.5, style)
        top, bottom = fig.subplots(2, 1, sharex=True)
        for r in finished:
            fan = r.get('fan') or {}
            if not fan.get('t_s'):
                continue
            color = 'tab:blue' if r['outcome'].get('success') else 'tab:red'
            t = np.asarray(fan['t_s'])
            top.plot(t, np.asarray(fan['altitude_m']) / 1e3, color=color, alpha=0.3, lw=0.8)
            bottom.plot(t, np.degrees(fan['inclination_change_rad']), color=color, alpha=0.3,
                        lw=0.8)
        top.set_ylabel('altitude [km]')
        bottom.set_ylabel('Delta i [deg]')
        bottom.set_xlabel('time [s]')
        top.set_title('every run (blue: success, red: not)')
        figures['campaign_fan'] = fig

        if values('radius_error_m').size:
            fig = _new_figure(5.5, 4.0, style)
            ax = fig.subplots()
            for prefix, label, marker in (('', 're-planned circularization', 'o'),
                                          ('open_loop_', 'planned impulse (open loop)', 'x')):
                ax.scatter(values(f'{prefix}inclination_error_deg'),
                           values(f'{prefix}radius_error_m') / 1e3, marker=marker, s=14,
                           label=label)
            ax.set_xlabel('inclination error [deg]')
            ax.set_ylabel('radius error [km]')
            ax.legend()
            figures['campaign_orbit_errors'] = fig
    return figures


def campaign_limits(settings: Mapping[str, Any]) -> dict[str, float]:
    """
    Return the heating limits of a campaign's vehicle, for the figures' limit lines.

    ``settings``: what ``campaign_settings.json`` holds (the campaign's scenario and fixed
    overrides). ``heat_rate_W_cm2`` [W/cm^2] and ``wall_temperature_K`` [K]; empty when the
    scenario no longer loads here (the figures are then drawn without the lines).
    """
    from ..core.mission.scenarios import load_scenario
    try:
        scenario = load_scenario(settings['campaign']['scenario'],
                                 settings['campaign'].get('overrides') or None)
    except Exception:  # noqa: B902 (figures without the limit lines, not no figures)
        return {}
    heating = scenario.vehicle.heating
    return {'heat_rate_W_cm2': heating.heat_rate_limit_W_cm2,
            'wall_temperature_K': heating.wall_temperature_limit_K}


def _format(value: float, key: str) -> str:
    if key.endswith('radius_error_m'):
        return f'{value / 1e3:+.3f} km'
    if key.endswith('_deg'):
        return f'{value:+.4f} deg'
    return f'{value:.4g}'


def write_campaign_results(out_dir: str | os.PathLike[str], formats: Sequence[str] = ('png',),
                           figures: bool = True, command: str = '') -> Path:
    """
    Write ``runs.csv``, ``campaign.json``, the figures and ``report.md`` of a campaign folder.

    Returns the path of ``report.md``. Reads only the folder (no ROS, no re-run).
    """
    out = Path(out_dir)
    settings = json.loads((out / 'campaign_settings.json').read_text(encoding='utf-8'))
    records = read_runs(out)
    header, rows = campaign_table(records)
    with (out / 'runs.csv').open('w', newline='', encoding='utf-8') as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        writer.writerows(rows)
    stats = campaign_statistics(records)
    (out / 'campaign.json').write_text(json.dumps({**settings, 'statistics': stats}, indent=2,
                                                  allow_nan=True) + '\n', encoding='utf-8')
    paths: list[Path] = []
    if figures:
        for stem, figure in campaign_figures(records, campaign_limits(settings)).items():
            paths += save_figure(figure, out / 'figures', stem, formats)
    campaign = settings['campaign']
    low, high = stats['success_probability_95']
    lines = [f'# Campaign {campaign["name"]}: {campaign["scenario"]}', '']
    if campaign.get('description'):
        lines += [campaign['description'], '']
    if command:
        lines += [f'Made by `{command}`.', '']
    probability = stats['success_probability']
    lines += [markdown_table(('', ''), [
        ('runs', stats['runs']), ('seed', settings['seed']),
        ('finished / failed', f'{stats["finished"]} / {stats["failed"]}'),
        ('successes', stats['successes']),
        ('success probability (95 % Wilson interval)',
         f'{probability:.3f} ({low:.3f} .. {high:.3f})' if not math.isnan(probability) else '—'),
        ('run wall time, median / max',
         ' / '.join(f'{stats["run_wall_time_s"][k]:.1f} s' for k in ('median', 'max'))
         if stats['run_wall_time_s'] else '—')]), '']
    orbital = any('lands_in_target' in r.get('outcome', {}) for r in records)
    lines += [('A run succeeds when, with the circularization re-planned from its exit state, it '
               'lands within the success criteria below and (if required) its 6-DOF pass held '
               'both heating limits.') if orbital else
              ('A run of a prescribed maneuver (no target orbit) succeeds when it finishes and '
               '(if required) held both heating limits.'), '']
    lines += ['## Dispersions', '', markdown_table(
        ('key', 'distribution', 'mean', 'sigma', 'low', 'high', 'unit'),
        [(k, d['distribution'], d['mean'], d['sigma'],
          d['low'] if d['distribution'] != 'normal' else '—',
          d['high'] if d['distribution'] != 'normal' else '—', d['unit'] or '—')
         for k, d in campaign['dispersions'].items()]
        + [(k, 'seed per run', '—', '—', '—', '—', '—') for k in campaign['seeded']]), '']
    lines += ['## Success criteria', '', markdown_table(('criterion', 'value'),
                                                        list(campaign['success'].items())), '']
    if stats['percentiles']:
        lines += ['## Outcomes of the finished runs', '', markdown_table(
            ('quantity', 'p5', 'median', 'p95', 'min', 'max'),
            [(key, *(_format(v[p], key) for p in ('p5', 'p50', 'p95', 'min', 'max')))
             for key, v in stats['percentiles'].items()]), '']
    if stats['failures']:
        lines += ['## Failed runs', '', markdown_table(
            ('run', 'reason'), list(stats['failures'].items())), '']
    if paths:
        lines += ['## Figures', '']
        lines += [f'![{p.stem}]({p.relative_to(out).as_posix()})' for p in paths
                  if p.suffix == '.png'] + ['']
    lines += ['The table of runs: `runs.csv`; the statistics: `campaign.json`.', '']
    report = out / 'report.md'
    report.write_text('\n'.join(lines), encoding='utf-8')
    return report
