# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The checks of a run, each PASS, FAIL, WARN or INFO (:func:`check_run`).

Completion, finite histories, tracking errors against the issue's tolerances
(:class:`ReportConfig`: speed 0.5 m/s, altitude 5 m, latitude 0.001 deg, Δi 0.01 deg), control
limits, chattering, heating limits, the re-integration of an optimal plan, and the warnings met
while reading. :func:`output_text` writes a value of an imposed output in its display unit.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .run_data import RunData
from .series import AnalysisError
from ..core.config.params import Config, param

__all__ = ['Check', 'FAIL', 'INFO', 'OUTPUT_TEXT', 'PASS', 'ReportConfig', 'WARN', 'check_run',
           'output_symbol', 'output_text']

#: Status of a check.
PASS, FAIL, WARN, INFO = 'PASS', 'FAIL', 'WARN', 'INFO'


@dataclasses.dataclass(frozen=True)
class ReportConfig(Config):
    """Tolerances and thresholds of the report's checks."""

    speed_tolerance_m_s: float = param(0.5, unit='m/s', minimum=0.0,
                                       description='Largest speed tracking error (issue)')
    altitude_tolerance_m: float = param(5.0, unit='m', minimum=0.0,
                                        description='Largest altitude tracking error (issue)')
    latitude_tolerance_deg: float = param(0.001, unit='deg', minimum=0.0,
                                          description='Largest latitude tracking error (issue)')
    inclination_change_tolerance_deg: float = param(
        0.01, unit='deg', minimum=0.0, description='Largest Delta i tracking error (issue)')
    chattering_limit: float = param(
        1e-3, unit='1', minimum=0.0,
        description='Largest step-to-step oscillation of a control, as a fraction of its span '
                    '(the inverse-simulation tests use the same bound)')

    def tolerances_si(self) -> dict[str, float]:
        """Imposed output name -> tracking tolerance (SI: m/s, m, rad)."""
        return {'speed': self.speed_tolerance_m_s, 'altitude': self.altitude_tolerance_m,
                'latitude': math.radians(self.latitude_tolerance_deg),
                'inclination_change': math.radians(self.inclination_change_tolerance_deg)}


@dataclasses.dataclass(frozen=True)
class Check:
    """One check of a run: what, the value found, the bound, the status, and a remark."""

    name: str
    value: str
    bound: str
    status: str
    remark: str = ''


#: Symbol, display unit and factor from SI of each imposed output, for text.
OUTPUT_TEXT = {'speed': ('V', 'm/s', 1.0), 'altitude': ('h', 'm', 1.0),
               'latitude': ('N', 'deg', 180.0 / math.pi),
               'inclination_change': ('Δi', 'deg', 180.0 / math.pi),
               'sideslip': ('β', 'deg', 180.0 / math.pi),
               'bank_angle': ('σ', 'deg', 180.0 / math.pi),
               'angle_of_attack': ('α', 'deg', 180.0 / math.pi),
               'roll_rate_law': ('p − p_DES', 'deg/s', 180.0 / math.pi)}


def output_text(name: str, value_si: float, digits: int = 4) -> str:
    """Return ``value_si`` of output ``name`` in its display unit, ``digits`` significant."""
    symbol, unit, factor = OUTPUT_TEXT.get(name, (name, 'SI', 1.0))
    return f'{value_si * factor:.{digits}g} {unit}'


def output_symbol(name: str) -> str:
    """Return the symbol of output ``name`` (the name itself when it has none)."""
    return OUTPUT_TEXT.get(name, (name, '', 1.0))[0]


def check_run(run: RunData, config: ReportConfig = ReportConfig()) -> list[Check]:
    """
    Run the checks of one run.

    Completion (simulated time reaches the scenario's duration), finite histories, each
    imposed output within its tracking tolerance (outputs without one are INFO), control
    deflections and thrust within the vehicle's limits, no chattering, heat rate and wall
    temperature within the limits (FAIL for an optimal plan, where they are constraints; INFO
    for the prescribed inverse maneuvers, where they are not), the re-integration check of an
    optimal plan when reported, and any warning met while reading (WARN).
    """
    checks: list[Check] = []
    summary = run.summary
    scenario = run.scenario_config()
    duration = None
    if scenario is not None and hasattr(scenario.config, 'inverse'):
        duration = getattr(scenario.config.inverse, 'duration_s', None)
    if isinstance(summary.get('completed'), bool):  # a graph run says so itself
        checks.append(Check('run completed', str(summary['completed']), 'True',
                            PASS if summary['completed'] else FAIL, str(summary.get('run', ''))))
    elif duration is not None and len(run.t):
        end = float(run.histories.get('final_time', run.t[-1]))
        step = float(np.median(np.diff(run.t))) if len(run.t) > 1 else 0.0
        reached = end >= duration - step - 1e-9
        remark = ''
        status = PASS if reached else FAIL
        if not reached and not run.overrides_known and not run.read_warnings:
            status = INFO
            remark = ("the run's --set overrides are not recorded: compared with the scenario "
                      "file's duration")
        checks.append(Check('run reaches the scenario duration', f'{end:.1f} s',
                            f'{duration:g} s', status, remark))
    bad = [k for k, v in run.histories.items() if k.partition('/')[0] in (
        'state', 'control', 'command', 'desired', 'achieved') and v.dtype.kind == 'f'
        and not np.all(np.isfinite(v))]
    checks.append(Check('histories finite', 'all finite' if not bad else ', '.join(bad[:5]), '',
                        PASS if not bad else FAIL))
    tolerances = config.tolerances_si()
    for name, error in run.tracking_errors().items():
        if name in tolerances:
            checks.append(Check(f'tracking of {output_symbol(name)}', output_text(name, error, 3),
                                '≤ ' + output_text(name, tolerances[name], 3),
                                PASS if error <= tolerances[name] else FAIL))
        else:
            checks.append(Check(f'tracking of {output_symbol(name)}', output_text(name, error, 3),
                                'no tolerance', INFO))
    checks.extend(_control_checks(run, config))
    checks.extend(_heating_checks(run))
    check = summary.get('reintegration')
    if isinstance(check, dict) and 'lands_in_target' in check:
        checks.append(Check('plan re-integrated lands in the target orbit',
                            str(check['lands_in_target']), 'True',
                            PASS if check['lands_in_target'] else FAIL))
    orbits = summary.get('exit_guidance')
    if isinstance(orbits, dict):
        for key, name, binding in (
                ('re_planned', '6-DOF exit, circularization re-planned: lands in the target '
                 'orbit', True),
                ('open_loop', '6-DOF exit, planned impulse: lands in the target orbit', False)):
            orbit = orbits.get(key)
            if isinstance(orbit, dict) and 'lands_in_target' in orbit:
                lands = bool(orbit['lands_in_target'])
                checks.append(Check(
                    name, f'radius {orbit["radius_error_m"] / 1e3:+.3f} km, '
                    f'Δi {orbit["inclination_error_deg"]:+.4f}°', '1 km, e 1e-3, 0.01°',
                    (PASS if lands else FAIL) if binding else (PASS if lands else INFO),
                    '' if binding or lands else 'open loop: no guidance after the exit'))
    for note in run.read_warnings:
        checks.append(Check('reading', note, '', WARN))
    return checks


def _control_checks(run: RunData, config: ReportConfig) -> list[Check]:
    out = []
    surfaces = run.vehicle.control_surfaces
    for name in ('elevator', 'aileron', 'rudder'):
        if not run.has(f'control/{name}'):
            continue
        values = run.control(name).values
        low, high = getattr(surfaces, name).deflection_limits_rad
        extreme = float(np.max(np.abs(values)))
        ok = bool(np.all((values >= low - 1e-12) & (values <= high + 1e-12)))
        out.append(Check(f'{name} within its deflection limits',
                         f'{math.degrees(float(values.min())):+.3g} .. '
                         f'{math.degrees(float(values.max())):+.3g} deg',
                         f'{math.degrees(low):+.0f} .. {math.degrees(high):+.0f} deg',
                         PASS if ok else FAIL,
                         f'{extreme / max(abs(low), abs(high)):.1%} of the limit'))
    if run.has('control/thrust'):
        thrust = run.control('thrust').values
        t_max = run.vehicle.propulsion.thrust_max_N
        ok = bool(np.all((thrust >= -1e-6) & (thrust <= t_max * (1 + 1e-9))))
        out.append(Check('thrust within 0 .. T_max', f'{thrust.min() / 1e3:.3f} .. '
                         f'{thrust.max() / 1e3:.3f} kN', f'0 .. {t_max / 1e3:g} kN',
                         PASS if ok else FAIL))
    inner = run.summary.get('inverse')
    chatter = run.summary.get('chattering_index') or (
        inner.get('chattering_index') if isinstance(inner, dict) else None) or {}
    if chatter:
        worst = max(chatter, key=lambda k: chatter[k])
        out.append(Check('controls do not chatter (step-to-step oscillation / span)',
                         f'{chatter[worst]:.2e} ({worst})', f'< {config.chattering_limit:g}',
                         PASS if chatter[worst] < config.chattering_limit else FAIL))
    saturated = run.summary.get('saturated_steps') or {}
    if saturated:
        out.append(Check('steps at a control limit', ', '.join(
            f'{k}: {v}' for k, v in saturated.items()), '', INFO))
    return out


def _heating_checks(run: RunData) -> list[Check]:
    try:
        heat = run.heat_rate().to('W/cm^2').values
        wall = run.wall_temperature().values
    except AnalysisError:
        return []
    limits = run.heat_limits()
    constrained = run.kind == 'optimal'
    remark = '' if constrained else 'not a constraint of this prescribed maneuver'
    out = []
    for name, value, limit, unit in (
            ('heat rate within its limit', float(np.nanmax(heat)), limits['heat_rate_W_cm2'],
             'W/cm²'),
            ('wall temperature within its limit', float(np.nanmax(wall)),
             limits['wall_temperature_K'], 'K')):
        ok = value <= limit * (1 + 1e-9)
        status = (PASS if ok else FAIL) if constrained else (PASS if ok else INFO)
        detail = remark if not ok and not constrained else ''
        if not ok:
            detail = (detail + '; ' if detail else '') + f'{value / limit - 1:+.1%} over'
        out.append(Check(name, f'max {value:.4g} {unit}', f'≤ {limit:g} {unit}', status,
                         detail))
    return out
