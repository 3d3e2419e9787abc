# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The summary of a run (``summary.json``), computed from its histories.

Keys (DESIGN.md section 7; SI unless the name says otherwise): ``scenario``,
``propellant_fraction`` (m_p / m_i), ``max_tracking_error`` (output name -> largest
|achieved - desired| over the run, SI), ``max_heat_rate_W_cm2``, ``max_wall_temperature_K``,
``delta_i_final_deg``, ``final_orbit`` (``radius_m`` the final geocentric radius,
``eccentricity``, ``inclination_deg``, ``semi_major_axis_m``, ``periapsis_altitude_m``,
``apoapsis_altitude_m``), ``steps``, ``sim_time_s``, ``wall_time_s``, and also
``control_extremes`` (name -> [min, max], SI), ``chattering_index`` (name -> step-to-step
oscillation as a fraction of the control's span, see
:func:`~aeroassist_ros.core.inverse.run.chattering_index`), ``saturated_steps`` (limit -> count),
``cost_integral`` (integral of J dt for redundant problems), ``heat_limits`` (the vehicle's).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..earth.frames import DEFAULT_EARTH, Earth
from ..earth.orbits import orbital_elements
from ..inverse.run import chattering_index

__all__ = ['control_spans', 'final_orbit', 'summarize']


def control_spans(vehicle: Any) -> dict[str, float]:
    """Full range of each control of ``vehicle`` (SI): deflection limits, T_max, 1, nu_max."""
    cs, prop = vehicle.control_surfaces, vehicle.propulsion
    spans = {name: float(np.ptp(getattr(cs, name).deflection_limits_rad))
             for name in ('elevator', 'aileron', 'rudder')}
    spans.update(thrust=prop.thrust_max_N, throttle=1.0,
                 pulse_frequency=min(prop.max_pulse_frequency_Hz, 1.0 / prop.pulse_width_s))
    return spans


def final_orbit(x: np.ndarray, earth: Earth = DEFAULT_EARTH) -> dict[str, float]:
    """Orbit of the final state: radius, eccentricity, inclination, a, periapsis, apoapsis."""
    r = np.asarray(x[0:3], dtype=float)
    v_e = np.asarray(x[3:6], dtype=float)
    w = earth.rotation_rate_rad_s
    v_i = v_e + np.array([-w * r[1], w * r[0], 0.0])
    # ECI and ECEF share z, so the elements that matter here are frame-independent.
    elements = orbital_elements(r, v_i, earth.mu_m3_s2)
    a = float(elements.semi_major_axis_m)
    e = float(elements.eccentricity)
    out = {'radius_m': float(np.linalg.norm(r)), 'eccentricity': e,
           'inclination_deg': math.degrees(float(elements.inclination_rad)),
           'semi_major_axis_m': a}
    if e < 1.0 and a > 0:
        out['periapsis_altitude_m'] = a * (1.0 - e) - earth.radius_m
        out['apoapsis_altitude_m'] = a * (1.0 + e) - earth.radius_m
    return out


def summarize(histories: dict[str, np.ndarray], scenario: str, *, wall_time_s: float,
              vehicle: Any = None, saturation: dict[str, int] | None = None,
              step_s: float | None = None, extra: dict[str, Any] | None = None,
              earth: Earth = DEFAULT_EARTH) -> dict[str, Any]:
    """
    Build the summary dictionary of one run from its histories.

    Parameters
    ----------
    histories
        See :mod:`aeroassist_ros.core.mission.histories`.
    scenario
        Scenario name.
    wall_time_s
        Wall-clock duration of the run [s].
    vehicle
        The vehicle (for its heating limits), optional.
    saturation
        Limit name -> number of steps it was hit.
    step_s
        Step length [s] (for the cost integral); from ``t`` when omitted.
    extra
        More keys to merge in.
    earth
        Earth model (for the final orbit).

    """
    t = histories['t']
    mass = histories['state/mass']
    m0 = float(mass[0]) if mass.size else float('nan')
    m_end = float(histories['final_state'][13]) if 'final_state' in histories else float(
        mass[-1])
    dt = step_s if step_s is not None else (float(np.median(np.diff(t))) if t.size > 1 else 0.0)
    errors = {}
    for key in histories:
        if key.startswith('desired/'):
            name = key[len('desired/'):]
            diff = histories[f'achieved/{name}'] - histories[key]
            errors[name] = float(np.max(np.abs(diff))) if diff.size else 0.0
    controls = {k[len('control/'):]: v for k, v in histories.items() if k.startswith('control/')}
    extremes = {n: [float(np.min(v)), float(np.max(v))] for n, v in controls.items() if v.size}
    spans = control_spans(vehicle) if vehicle is not None else {}
    chatter = {}
    for name, values in controls.items():
        span = spans.get(name) or (float(np.ptp(values)) if values.size else 0.0)
        chatter[name] = chattering_index(values, span)
    heat = histories.get('derived/heat_rate', np.zeros(0))
    wall = histories.get('derived/wall_temperature', np.zeros(0))
    x_end = histories['final_state'] if 'final_state' in histories else histories['state/x'][-1]
    orbit = final_orbit(x_end, earth)
    summary: dict[str, Any] = {
        'scenario': scenario,
        'propellant_fraction': (m0 - m_end) / m0,
        'propellant_kg': m0 - m_end,
        'max_tracking_error': errors,
        'max_heat_rate_W_cm2': float(np.max(heat)) / 1e4 if heat.size else 0.0,
        'max_wall_temperature_K': float(np.max(wall)) if wall.size else 0.0,
        'delta_i_final_deg': orbit['inclination_deg'],
        'final_orbit': orbit,
        'steps': int(t.size),
        'sim_time_s': float(histories.get('final_time', t[-1] if t.size else 0.0)),
        'wall_time_s': wall_time_s,
        'control_extremes': extremes,
        'chattering_index': chatter,
        'saturated_steps': dict(saturation or {}),
    }
    if 'derived/cost' in histories and histories['derived/cost'].size:
        summary['cost_integral'] = float(np.sum(histories['derived/cost']) * dt)
    if vehicle is not None:
        heating = vehicle.heating
        summary['heat_limits'] = {
            'heat_rate_W_cm2': heating.heat_rate_limit_W_cm2,
            'wall_temperature_K': heating.wall_temperature_limit_K,
            'heat_rate_at_wall_temperature_limit_W_cm2':
                heating.heat_rate_at_temperature_limit_W_m2 / 1e4}
    if extra:
        summary.update(extra)
    return summary
