# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The optimal scenarios end to end: the plan, then the inverse simulation of its pass in 6-DOF.

The 5 and 10 deg plane changes: the 6-DOF controls must make the vehicle fly the planned alpha
and sigma and speed over the inverse-simulated window (speed within 0.5 m/s), burn what the plan
burns, stay within the heating limits, leave the pass on the plan's orbit plane, and move the
surfaces at the plan's mesh edges no faster than anywhere else (the planned attitude has
continuous rates and accelerations: a piecewise-linear alpha asked for a step of the
deflections at every edge).
"""

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.mission.optimal import run_optimal_scenario, window_of
from aeroassist_ros.core.mission.scenarios import load_scenario
import numpy as np
import pytest


@pytest.fixture(scope='module', params=['optimal_5deg', 'optimal_10deg'])
def optimal_run(request):
    scenario = load_scenario(request.param)
    histories, summary = run_optimal_scenario(scenario)
    return scenario, histories, summary


@pytest.fixture(scope='module')
def optimal_5deg(optimal_run):
    return optimal_run


def test_plan_lands_in_the_target_orbit(optimal_5deg):
    scenario, _, summary = optimal_5deg
    orbit = summary['final_orbit']
    assert abs(orbit['radius_m'] - (6_371_000.0 + 180_000.0)) < 1_000.0
    assert orbit['eccentricity'] < 1e-3
    assert orbit['inclination_deg'] == pytest.approx(scenario.config.planner.delta_i_deg,
                                                     abs=0.01)
    # Cheaper than the all-propulsive plane change, and at or below the paper's optimum
    # (0.12 at 5 deg, 0.22 at 10 deg: the scenario files carry the paper's values).
    assert summary['propellant_fraction'] < summary['propulsive_comparison'][
        'propellant_fraction']
    assert summary['propellant_fraction'] <= scenario.config.paper.propellant_fraction


def test_inverse_simulation_flies_the_plan(optimal_5deg):
    scenario, histories, summary = optimal_5deg
    errors = summary['max_tracking_error']
    assert set(errors) == {'angle_of_attack', 'bank_angle', 'speed'}
    assert errors['angle_of_attack'] < math.radians(0.05)
    assert errors['bank_angle'] < math.radians(0.2)
    assert errors['speed'] < 0.5
    inverse = summary['inverse']
    start, end = inverse['window_s']
    assert histories['t'][0] == pytest.approx(start)
    # The 6-DOF burns what the plan burns over the window (all thrust arcs lie inside).
    planned = sum(arc['propellant_kg'] for arc in summary['thrust_arcs'])
    assert inverse['propellant_kg'] == pytest.approx(planned, rel=0.02)
    # The heating limits hold along the 6-DOF pass too.
    limits = scenario.vehicle.heating
    assert inverse['max_heat_rate_W_cm2'] <= limits.heat_rate_limit_W_cm2
    assert inverse['max_wall_temperature_K'] <= limits.wall_temperature_limit_K
    # The pass ends on the plan's orbit plane (the circularization finishes the turn).
    planned_exit = float(np.interp(end, histories['plan/time_s'],
                                   histories['plan/inclination_change_rad']))
    assert inverse['exit_orbit']['inclination_deg'] == pytest.approx(
        math.degrees(planned_exit), abs=0.05)
    for name, index in inverse['chattering_index'].items():
        assert index < 1e-3, name


def test_no_deflection_step_at_the_mesh_edges(optimal_run):
    scenario, histories, summary = optimal_run
    dt = scenario.config.inverse.step_s
    entry, exit_ = summary['timeline_s']['interface_entry'], summary['timeline_s'][
        'interface_exit']
    intervals = summary['mesh']['intervals']
    edges = entry + np.arange(intervals + 1) * (exit_ - entry) / intervals
    t = histories['t']
    middle = 0.5 * (t[1:] + t[:-1])
    settled = middle > t[0] + 10.0  # the first seconds leave the trimmed initial state
    near = np.zeros(middle.size, dtype=bool)
    for edge in edges:
        near |= np.abs(middle - edge) <= 1.0
    assert np.any(near & settled)
    surfaces = scenario.vehicle.control_surfaces
    for name in ('elevator', 'aileron', 'rudder'):
        step = np.abs(np.diff(histories[f'control/{name}']))
        rate_step = getattr(surfaces, name).max_rate_rad_s * dt
        at_edges = float(np.max(step[near & settled]))
        elsewhere = float(np.percentile(step[~near & settled], 99))
        assert at_edges <= rate_step, name
        assert at_edges <= 2.0 * elsewhere + math.radians(1e-3), (name, at_edges, elsewhere)


def test_window_refuses_thrust_in_thin_air():
    t = np.linspace(0.0, 100.0, 101)
    pressure = np.where((t > 20) & (t < 80), 200.0, 1.0)
    thrust = np.where((t > 10) & (t < 30), 1000.0, 0.0)
    profiles = {'time_s': t, 'dynamic_pressure_Pa': pressure, 'thrust_N': thrust}
    with pytest.raises(ConfigError, match='where the dynamic pressure is only 1 Pa'):
        window_of(profiles, 100.0)
    thrust = np.where((t > 30) & (t < 50), 1000.0, 0.0)
    assert window_of({**profiles, 'thrust_N': thrust}, 100.0) == (21.0, 79.0)
    with pytest.raises(ConfigError, match='never reaches 500 Pa'):
        window_of(profiles, 500.0)


def test_the_6dof_exit_lands_in_the_target_orbit_once_the_circularization_is_replanned(
        optimal_run):
    """Nominal world: the re-planned circularization lands; it costs < 1 % more than the plan."""
    scenario, _, summary = optimal_run
    orbits = summary['exit_guidance']
    replanned, open_loop = orbits['re_planned'], orbits['open_loop']
    assert replanned['lands_in_target'], replanned
    assert abs(replanned['radius_error_m']) < 1000.0
    assert replanned['eccentricity'] < 1e-3
    assert abs(replanned['inclination_error_deg']) < 0.01
    assert replanned['propellant_fraction'] == pytest.approx(summary['propellant_fraction'],
                                                             rel=0.01)
    # Open loop the planned impulse lands wherever the 6-DOF's apoapsis is (above the target:
    # mm/s at the exit are kilometres there); guidance after the exit does better.
    assert abs(open_loop['radius_error_m']) > abs(replanned['radius_error_m'])
    assert open_loop['impulses_m_s'][0] == pytest.approx(
        summary['impulses'][1]['magnitude_m_s'], rel=1e-9)
