# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The physics core at a glance: the reference vehicle's aerothermodynamics and two propagations.

:func:`showcase` returns the figures as data; :func:`format_showcase` renders them as text
(the ``aeroassist showcase`` command). Everything is computed, nothing is quoted.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..dynamics.outputs import heating_along
from ..dynamics.point_mass import point_mass_state, PointMassModel
from ..dynamics.propagation import altitude_crossing, apoapsis, propagate, PropagatorConfig
from ..earth.frames import DEFAULT_EARTH
from ..earth.orbits import circular_speed, earth_relative_circular_speed, orbital_period
from ..models.atmosphere import build_atmosphere
from ..models.interfaces import AtmosphereModel
from ..models.vehicle import load_vehicle, Vehicle

__all__ = ['VARIANTS', 'format_showcase', 'showcase']

#: Vehicle files the showcase puts side by side (DESIGN.md 4.4: the paper's Kn = lambda / L,
#: and the first calibration, Kn(80 km) = 0.07).
VARIANTS = ('reference_spacecraft', 'reference_spacecraft_rarefied')


def _aerothermal_row(vehicle: Vehicle, atmosphere: AtmosphereModel, altitude_m: float,
                     speed_m_s: float) -> dict[str, float]:
    props = atmosphere.properties(altitude_m)
    aero = vehicle.aerodynamics
    mach = speed_m_s / float(props.speed_of_sound_m_s)
    knudsen = float(props.mean_free_path_m) / aero.knudsen_reference_length_m
    ld_max, alpha_star = aero.max_lift_to_drag(mach, knudsen, float(props.temperature_K))
    heat, wall = heating_along(vehicle, atmosphere, np.array([altitude_m]),
                               np.array([speed_m_s]))
    return {'altitude_km': altitude_m / 1e3, 'speed_m_s': speed_m_s,
            'density_kg_m3': float(props.density_kg_m3), 'mach': mach, 'knudsen': knudsen,
            'ld_max': float(ld_max), 'alpha_at_ld_max_deg': math.degrees(float(alpha_star)),
            'heat_rate_W_cm2': float(heat[0]) / 1e4, 'wall_temperature_K': float(wall[0])}


def showcase(vehicle: Vehicle | None = None, speed_m_s: float = 7315.0,
             variants: tuple[str, ...] = VARIANTS) -> dict[str, Any]:
    """
    Figures of the physics core for the reference vehicle.

    Returns
    -------
    dict
        ``aerothermal``: (L/D)max, its alpha, Kn, Mach, heat rate and wall temperature at 75,
        80, 85 and 90 km at ``speed_m_s``; ``orbit``: the 180 km circular orbit (inertial and
        Earth-relative speed, period) and its propagation over one period in vacuum (radius
        drift); ``entry``: a zero-lift deorbit from 180 km with a 60 m/s retro impulse to
        the 120 km crossing (time, speed, flight-path angle) and on to periapsis;
        ``variants``: the ``aerothermal`` rows of each vehicle file named in ``variants``.

    """
    vehicle = vehicle or load_vehicle()
    atmosphere = build_atmosphere()
    earth = DEFAULT_EARTH
    altitudes = (75e3, 80e3, 85e3, 90e3)
    rows = [_aerothermal_row(vehicle, atmosphere, h, speed_m_s) for h in altitudes]
    others = {name: [_aerothermal_row(load_vehicle(name), atmosphere, h, speed_m_s)
                     for h in altitudes] for name in variants}

    radius = earth.radius_m + 180e3
    period = float(orbital_period(radius, earth.mu_m3_s2))
    v_rel = float(earth_relative_circular_speed(180e3, earth))
    vacuum = PointMassModel(vehicle.propulsion, earth=earth)
    x0 = point_mass_state(180e3, 0.0, 0.0, v_rel, 0.0, 0.0, vehicle.mass.mass_kg, earth)
    tight = PropagatorConfig(relative_tolerance=1e-12, absolute_tolerance=1e-9)
    orbit = propagate(vacuum, x0, (0.0, period), np.zeros(3), config=tight)
    drift = float(np.max(np.abs(orbit['radius'] - radius)))

    # Deorbit: a retrograde impulse dv lowers the inertial speed; the Earth-relative speed
    # drops by the same amount for an equatorial prograde orbit.
    air = PointMassModel(vehicle.propulsion, vehicle.aerodynamics, atmosphere, earth)
    x_entry = point_mass_state(180e3, 0.0, 0.0, v_rel - 60.0, 0.0, 0.0, vehicle.mass.mass_kg,
                               earth)
    zero_lift = np.array([0.0, 0.0, 0.0])
    entry = propagate(air, x_entry, (0.0, period), zero_lift,
                      events=[altitude_crossing(120e3, direction=-1, terminal=False,
                                                name='entry_interface'),
                              apoapsis(terminal=False), altitude_crossing(60e3)])
    crossing = entry.events['entry_interface']
    out: dict[str, Any] = {
        'aerothermal': rows,
        'orbit': {'altitude_km': 180.0, 'inertial_speed_m_s': float(circular_speed(radius)),
                  'earth_relative_speed_m_s': v_rel, 'period_s': period,
                  'radius_drift_one_period_m': drift},
        'entry': {'retro_impulse_m_s': 60.0},
        'vehicle': vehicle.name,
        'variants': others,
    }
    if crossing.t.size:
        xs = crossing.states[0]
        out['entry'].update({'time_to_120km_s': float(crossing.t[0]),
                             'speed_at_120km_m_s': float(xs[0]),
                             'flight_path_at_120km_deg': math.degrees(float(xs[1]))})
    out['entry']['lowest_altitude_km'] = float(np.min(entry['altitude'])) / 1e3
    return out


def format_showcase(data: dict[str, Any]) -> str:
    """Text rendering of :func:`showcase` (tables of fixed-width columns)."""
    speed = data['aerothermal'][0]['speed_m_s']
    tables = {data.get('vehicle', 'reference_spacecraft'): data['aerothermal']}
    tables.update({name: rows for name, rows in data.get('variants', {}).items()
                   if name not in tables})
    lines: list[str] = []
    for name, rows in tables.items():
        if lines:
            lines.append('')
        lines += [f'{name}: transition-regime aerodynamics (Table 1 + Appendix A), '
                  f'V = {speed:.0f} m/s, US76:',
                  '  h [km]    Mach       Kn     (L/D)max  alpha* [deg]  q [W/cm^2]  T_w [K]']
        for row in rows:
            lines.append(f'  {row["altitude_km"]:6.1f}  {row["mach"]:6.2f}  '
                         f'{row["knudsen"]:9.2e}  {row["ld_max"]:8.3f}  '
                         f'{row["alpha_at_ld_max_deg"]:12.2f}  {row["heat_rate_W_cm2"]:10.2f}'
                         f'  {row["wall_temperature_K"]:7.0f}')
    orbit = data['orbit']
    lines += ['',
              f'Circular orbit at {orbit["altitude_km"]:.0f} km: inertial speed '
              f'{orbit["inertial_speed_m_s"]:.2f} m/s, Earth-relative '
              f'{orbit["earth_relative_speed_m_s"]:.2f} m/s, period {orbit["period_s"]:.1f} s; '
              f'radius drift over one propagated period {orbit["radius_drift_one_period_m"]:.2e}'
              ' m']
    entry = data['entry']
    if 'time_to_120km_s' in entry:
        lines.append(f'Zero-lift deorbit with a {entry["retro_impulse_m_s"]:.0f} m/s retro '
                     f'impulse: 120 km after {entry["time_to_120km_s"]:.1f} s at '
                     f'{entry["speed_at_120km_m_s"]:.1f} m/s, gamma '
                     f'{entry["flight_path_at_120km_deg"]:.3f} deg; lowest altitude '
                     f'{entry["lowest_altitude_km"]:.1f} km')
    return '\n'.join(lines)
