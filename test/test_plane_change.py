# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The aeroassisted plane-change planner: closed-form coasts, propulsive reference, one shared solve.

One coarse-mesh 5-deg plan (module-scoped fixture, about 3 s) serves most tests: its open-loop
re-integration by the independent propagator must land in the target orbit with the heating
limits respected at every second of the pass; a multiple-shooting solve of the same problem must
agree with it. References: Kepler invariants, the rocket equation, 2 V sin(Delta i / 2)
(DESIGN.md section 5: 0.159 and 0.293), the bi-elliptic limit 2 (sqrt 2 - 1) V, and the paper's
V_i = 7322 m/s.
"""

import argparse
import csv
import json
import math

from aeroassist_ros.commands import plan as plan_command
from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.dynamics.point_mass import PointMassModel
from aeroassist_ros.core.dynamics.propagation import altitude_crossing, propagate, PropagatorConfig
from aeroassist_ros.core.earth.frames import DEFAULT_EARTH
from aeroassist_ros.core.earth.kepler import (apoapsis_state, coast_to_radius, relative_state,
                                              state_to_inertial)
from aeroassist_ros.core.earth.orbits import orbital_elements
from aeroassist_ros.core.models.vehicle import load_vehicle
from aeroassist_ros.core.planner import TranscriptionSettings
from aeroassist_ros.core.planner.problems.plane_change import (load_plane_change_config,
                                                               PlaneChangeConfig,
                                                               PlaneChangePlanner,
                                                               PlaneChangeUnreachable)
from aeroassist_ros.core.planner.problems.plane_change.result import PROFILE_UNITS
from aeroassist_ros.core.planner.problems.propulsive import (_three_impulse_delta_v,
                                                             propulsive_plane_change)
import casadi as ca
import numpy as np
import pytest

MU = DEFAULT_EARTH.mu_m3_s2
R_ORBIT = DEFAULT_EARTH.radius_m + 180e3
ISP = 400.0
C = ISP * 9.80665
#: Coarse but validated mesh for the suite (the default is 15 x 6 after an 8 x 5 multi-start).
TEST_SETTINGS = {'coarse_start': False, 'guess.starts': 1, 'transcription.intervals': 10,
                 'transcription.degree': 5}


@pytest.fixture(scope='module')
def planner():
    return PlaneChangePlanner(PlaneChangeConfig().with_overrides(TEST_SETTINGS))


@pytest.fixture(scope='module')
def plan5(planner):
    """Plan the 5-deg plane change on the test mesh, re-integrated (shared by the tests)."""
    return planner.solve(5.0)


# -- closed-form pieces ------------------------------------------------------------------------

def test_circular_orbit_speed_relative_to_the_earth_is_the_papers_initial_speed():
    speed = math.sqrt(MU / R_ORBIT)
    state = relative_state(np.array([R_ORBIT, 0, 0]), np.array([0, speed, 0]))
    assert state[0] == pytest.approx(7322.0, abs=1.0)   # paper: V_i = 7322 m/s
    assert state[1] == pytest.approx(0.0, abs=1e-12) and state[2] == pytest.approx(0.0)
    r, v = state_to_inertial(np.array(state))
    np.testing.assert_allclose(r, [R_ORBIT, 0, 0], atol=1e-6)
    np.testing.assert_allclose(v, [0, speed, 0], atol=1e-9)


def test_coast_to_radius_matches_a_numerical_vacuum_propagation():
    r0 = np.array([R_ORBIT, 0.0, 0.0])
    v0 = np.array([-4.0, math.sqrt(MU / R_ORBIT) - 45.0, 60.0])
    arc = coast_to_radius(r0, v0, DEFAULT_EARTH.radius_m + 120e3, -1)
    model = PointMassModel(load_vehicle().propulsion)
    x0 = np.array([*relative_state(r0, v0), 8000.0])
    res = propagate(model, x0, (0.0, 6000.0), np.zeros(3),
                    events=[altitude_crossing(120e3)],
                    config=PropagatorConfig(relative_tolerance=1e-12, absolute_tolerance=1e-9))
    assert res.t[-1] == pytest.approx(arc.time_of_flight_s, abs=1e-4)
    expected = relative_state(arc.position_m, arc.velocity_m_s)
    np.testing.assert_allclose(res.final_state[:4], expected[:4], rtol=0, atol=1e-7)
    # Kepler invariants: energy and angular momentum are those of the start.
    energy = lambda r, v: 0.5 * v @ v - MU / np.linalg.norm(r)  # noqa: E731
    assert energy(arc.position_m, arc.velocity_m_s) == pytest.approx(energy(r0, v0), rel=1e-12)
    h0 = np.cross(r0, v0)
    np.testing.assert_allclose(np.cross(arc.position_m, arc.velocity_m_s), h0, rtol=0,
                               atol=1e-12 * np.linalg.norm(h0))


def test_coast_and_apoapsis_are_exact_and_differentiable_in_casadi():
    r = ca.SX.sym('r', 3)
    v = ca.SX.sym('v', 3)
    _, _, radius = apoapsis_state(r, v)
    f = ca.Function('ra', [r, v], [radius, ca.jacobian(radius, v)])
    r0, v0 = np.array([6.5e6, 1e5, 2e4]), np.array([-100.0, 7700.0, 300.0])
    value, jac = (np.asarray(a, dtype=float).ravel() for a in f(r0, v0))
    elements = orbital_elements(r0, v0)
    assert value[0] == pytest.approx(elements.semi_major_axis_m
                                     * (1 + elements.eccentricity), rel=1e-12)
    step = 1e-3
    for k in range(3):
        dv = np.zeros(3)
        dv[k] = step
        plus = orbital_elements(r0, v0 + dv)
        minus = orbital_elements(r0, v0 - dv)
        fd = (plus.semi_major_axis_m * (1 + plus.eccentricity)
              - minus.semi_major_axis_m * (1 + minus.eccentricity)) / (2 * step)
        assert jac[k] == pytest.approx(fd, rel=1e-5)


# -- propulsive reference ----------------------------------------------------------------------

def test_single_impulse_is_two_v_sin_half_angle_and_matches_design_values():
    for delta_i, expected in ((5.0, 0.159), (10.0, 0.293)):   # DESIGN.md section 5
        cmp = propulsive_plane_change(delta_i, R_ORBIT, MU, ISP)
        dv = 2.0 * math.sqrt(MU / R_ORBIT) * math.sin(math.radians(delta_i) / 2)
        assert cmp.single.total_delta_v_m_s == pytest.approx(dv, rel=1e-12)
        assert cmp.single.propellant_fraction == pytest.approx(1 - math.exp(-dv / C), rel=1e-12)
        assert cmp.single.propellant_fraction == pytest.approx(expected, abs=6e-4)
        # Splitting between the nodes never helps (sin is concave); the bi-elliptic with the
        # plane change shared never loses (it contains the single impulse as a limit).
        assert cmp.two_impulse.total_delta_v_m_s >= cmp.single.total_delta_v_m_s
        assert cmp.three_impulse.total_delta_v_m_s <= cmp.single.total_delta_v_m_s + 1e-9
        assert cmp.best.propellant_fraction <= cmp.single.propellant_fraction


def test_bielliptic_limit_and_rejected_input():
    # All of the plane change at an apoapsis far away: 2 (sqrt 2 - 1) V, whatever the angle.
    first, middle = _three_impulse_delta_v(R_ORBIT, 1e6 * R_ORBIT, 0.0, math.radians(60), MU)
    assert 2 * first + middle == pytest.approx(2 * (math.sqrt(2) - 1) * math.sqrt(MU / R_ORBIT),
                                               rel=1e-3)
    # Above about 48.9 deg the far bi-elliptic beats the single impulse.
    cmp = propulsive_plane_change(60.0, R_ORBIT, MU, ISP)
    assert cmp.best.name.startswith('three impulses')
    with pytest.raises(ValueError, match='delta_i_deg'):
        propulsive_plane_change(-1.0, R_ORBIT, MU, ISP)


# -- configuration -----------------------------------------------------------------------------

def test_yaml_defaults_equal_the_declared_defaults_and_bad_values_are_rejected():
    assert load_plane_change_config() == PlaneChangeConfig()
    with pytest.raises(ConfigError, match='alpha_min_deg'):
        PlaneChangeConfig(alpha_min_deg=50.0, alpha_max_deg=40.0)
    with pytest.raises(ConfigError, match='interface_altitude_m'):
        PlaneChangeConfig(orbit_altitude_m=110e3)
    with pytest.raises(ConfigError, match='transcription.intervalz'):
        PlaneChangeConfig().with_overrides(['transcription.intervalz=3'])


def test_delta_i_out_of_range_is_a_clear_error(planner):
    with pytest.raises(ValueError, match='delta_i_deg'):
        planner.solve(0.0)


# -- the shared plan ---------------------------------------------------------------------------

def test_reintegration_lands_in_the_target_orbit(plan5):
    check = plan5.reintegration
    assert check.lands_in_target, check.as_dict()
    assert abs(check.radius_error_m) <= 1000.0
    assert check.eccentricity <= 1e-3
    assert abs(check.inclination_deg - 5.0) <= 0.01
    assert plan5.solution.status in ('Solve_Succeeded', 'Solved_To_Acceptable_Level')


def test_heating_limits_hold_at_every_second_of_the_reintegrated_pass(plan5):
    check = plan5.reintegration
    assert check.samples >= plan5.solution.final_time_s   # one sample per second at least
    assert check.limits_respected
    assert check.max_wall_temperature_K <= 1666.0
    assert check.max_heat_rate_W_cm2 <= 50.0
    # The limit binds (the optimum rides it): the wall-temperature limit, as DESIGN.md 4.8 says.
    assert check.max_wall_temperature_K > 1600.0


def test_propellant_is_the_rocket_equation_of_the_impulses_plus_the_burn(plan5):
    m_i = 8562.0
    deorbit, circ = plan5.impulses
    m_after_1 = m_i * math.exp(-deorbit.magnitude_m_s / C)
    assert deorbit.propellant_kg == pytest.approx(m_i - m_after_1, rel=1e-9)
    mass = plan5.profiles['mass_kg']
    pass_mask = plan5.profiles['phase'] == 1
    # The thrust is piecewise linear and the pass samples include its edges: the trapezoid
    # rule is the exact integral of T / c.
    burn = np.trapezoid(plan5.profiles['thrust_N'][pass_mask],
                        plan5.profiles['time_s'][pass_mask]) / C
    assert mass[pass_mask][0] - mass[pass_mask][-1] == pytest.approx(burn, rel=1e-6)
    assert sum(a.propellant_kg for a in plan5.thrust_arcs) <= burn
    m_f = m_i * (1 - plan5.propellant_fraction)
    assert m_f == pytest.approx(mass[pass_mask][-1] * math.exp(-circ.magnitude_m_s / C),
                                rel=1e-9)
    # Non-increasing, up to IPOPT's bound relaxation of T >= 0 (1e-8 of T_max).
    assert np.all(np.diff(mass) <= 1e-4)


def test_timeline_is_the_papers_axis_and_profiles_are_complete(plan5, tmp_path):
    p = plan5.profiles
    assert set(p) == set(PROFILE_UNITS)
    assert p['time_s'][0] == 0.0 and np.all(np.diff(p['time_s']) > 0)
    assert np.all(np.diff(p['phase']) >= 0)
    assert 0.0 < plan5.entry_time_s < plan5.exit_time_s < plan5.circularization_time_s
    assert p['altitude_m'][0] == pytest.approx(180e3, abs=1.0)
    pass_mask = p['phase'] == 1
    assert np.all(np.isfinite(p['max_lift_to_drag'][pass_mask]))
    assert np.all(p['lift_to_drag'][pass_mask] <= p['max_lift_to_drag'][pass_mask] + 1e-6)
    assert np.degrees(p['inclination_change_rad'][-1]) == pytest.approx(5.0, abs=1e-3)
    summary = plan5.summary()
    for key in ('propellant_fraction', 'delta_i_final_deg', 'max_heat_rate_W_cm2',
                'max_wall_temperature_K', 'final_orbit', 'impulses', 'thrust_arcs', 'ipopt',
                'solve_time_s', 'propulsive_comparison', 'wall_time_s'):
        assert key in summary
    assert set(summary['final_orbit']) == {'radius_m', 'eccentricity', 'inclination_deg'}
    summary_path, profiles_path = plan5.write(tmp_path)
    loaded = json.loads(summary_path.read_text())
    assert loaded['propellant_fraction'] == pytest.approx(plan5.propellant_fraction)
    with np.load(profiles_path) as archive:
        assert set(archive.files) == set(PROFILE_UNITS)
        assert archive['time_s'].shape == p['time_s'].shape


def test_multiple_shooting_agrees_with_radau(planner, plan5):
    shooting = TranscriptionSettings(method='multiple_shooting', intervals=40, substeps=2,
                                     control='linear')
    other = planner.solve(5.0, warm_start=plan5, transcription=shooting)
    assert 'MultipleShooting' in other.solution.transcription
    assert other.propellant_fraction == pytest.approx(plan5.propellant_fraction, rel=0.02)
    assert other.impulses[0].magnitude_m_s == pytest.approx(plan5.impulses[0].magnitude_m_s,
                                                            abs=5.0)
    assert other.solution.final_time_s == pytest.approx(plan5.solution.final_time_s, rel=0.05)
    assert other.reintegration.lands_in_target, other.reintegration.as_dict()


def test_an_unreachable_plane_change_is_a_clear_error():
    vehicle = load_vehicle(overrides={'mass.dry_mass_kg': 8300.0})   # 3 % of propellant
    config = PlaneChangeConfig().with_overrides({**TEST_SETTINGS, 'ipopt.max_iterations': 80})
    with pytest.raises(PlaneChangeUnreachable, match='not reachable') as info:
        PlaneChangePlanner(config, vehicle).solve(10.0)
    assert info.value.status                  # IPOPT's status is carried
    assert '8300' in str(info.value)


def test_plan_command_rejects_an_unknown_key_before_solving(capsys):
    parser = argparse.ArgumentParser()
    plan_command.add_parser(parser.add_subparsers(dest='command'))
    args = parser.parse_args(['plan', '--delta-i-deg', '5', '--set', 'heating_margn=0.1'])
    assert plan_command.run(args) == 2
    assert 'heating_margin' in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.parametrize('vehicle, delta_i', [('reference_spacecraft', 1.0),
                                              ('reference_spacecraft_rarefied', 5.0),
                                              ('reference_spacecraft_rarefied', 30.0)])
def test_default_plans_land_for_both_vehicles(vehicle, delta_i):
    """
    Default settings (multi-start, 15 x 6 mesh, refined when the re-integration misses).

    Cold plans; the sweep by continuation lands at every angle of 1-30 deg for both vehicles
    (README). A cold 20 deg plan of the default vehicle still misses by 2.5 km after two mesh
    refinements (the miss does not shrink from 30 to 60 intervals): not a collocation error,
    left open on the issue.
    """
    result = PlaneChangePlanner(load_plane_change_config(), load_vehicle(vehicle)).solve(delta_i)
    check = result.reintegration
    assert abs(check.radius_error_m) < 1000.0, check.as_dict()
    assert check.eccentricity < 1e-3
    assert abs(check.inclination_error_deg) < 0.01
    assert check.max_heat_rate_W_cm2 <= check.heat_rate_limit_W_cm2
    assert check.max_wall_temperature_K <= check.wall_temperature_limit_K
    assert result.propellant_fraction < result.propulsive.best.propellant_fraction or \
        delta_i < 2.0


def test_a_coarse_mesh_that_misses_is_refined_until_the_plan_lands():
    config = PlaneChangeConfig().with_overrides({**TEST_SETTINGS, 'transcription.intervals': 4,
                                                 'transcription.degree': 4,
                                                 'mesh_refinements': 3})
    result = PlaneChangePlanner(config).solve(10.0)
    assert result.mesh_refinements, 'a 4 x 4 mesh should not land at 10 deg'
    first = result.mesh_refinements[0]
    assert first['intervals'] == 4
    assert abs(first['radius_error_m']) > 1000.0 or not first['limits_respected']
    assert result.intervals == 4 * 2 ** len(result.mesh_refinements)
    assert result.reintegration.lands_in_target and result.reintegration.limits_respected
    assert result.summary()['mesh']['refinements'] == result.mesh_refinements


def test_sensitivity_command_on_a_reduced_grid(tmp_path, capsys):
    from aeroassist_ros.commands import sensitivity
    parser = argparse.ArgumentParser()
    sensitivity.add_parser(parser.add_subparsers(dest='command'))
    args = parser.parse_args(
        ['sensitivity', '--delta-i-deg', '5', '--factors', 'emissivity', '--out',
         str(tmp_path), *[f'--set={k}={v}' for k, v in TEST_SETTINGS.items()]])
    assert sensitivity.run(args) == 0
    rows = {row['case']: row for row in csv.DictReader(
        (tmp_path / 'sensitivity.csv').read_text().splitlines())}
    assert len(rows) == 3
    base = float(rows['paper reading (default vehicle)']['propellant_fraction'])
    # A wall that radiates better stays below 1666 K at a higher heat rate: the pass can fly
    # lower, in denser air, and turns the plane for less propellant.
    assert float(rows['epsilon = 0.90']['propellant_fraction']) < base
    assert float(rows['epsilon = 0.80']['propellant_fraction']) > base
    assert all(row['lands_in_target'] == 'True' for row in rows.values())
    assert (tmp_path / 'tornado.png').stat().st_size > 10_000
    assert 'emissivity' in (tmp_path / 'sensitivity.md').read_text()


class _RestorationFails:
    """IPOPT as it ends when its restoration phase fails: the start point, that status."""

    def __init__(self, solver):
        self.solver = solver

    def __call__(self, **args):
        x0 = np.asarray(args['x0'], dtype=float)
        ng = self.solver.size1_out('g')
        return {'x': x0, 'f': np.array(0.0), 'g': np.zeros(ng), 'lam_x': np.zeros_like(x0),
                'lam_g': np.zeros(ng)}

    def stats(self):
        return {'return_status': 'Restoration_Failed', 'iter_count': 7}


def test_an_ipopt_restoration_failure_is_reported_with_its_status(monkeypatch, tmp_path, capsys):
    from aeroassist_ros.core.planner.solve import OcpSolver, PlannerError
    built = OcpSolver.__init__

    def failing(self, *args, **kwargs):
        built(self, *args, **kwargs)
        self._solver = _RestorationFails(self._solver)
    monkeypatch.setattr(OcpSolver, '__init__', failing)
    config = PlaneChangeConfig().with_overrides(TEST_SETTINGS)
    with pytest.raises(PlannerError) as info:
        PlaneChangePlanner(config).solve(5.0)
    assert info.value.status == 'Restoration_Failed'
    assert 'Restoration_Failed after 7 iterations' in str(info.value)
    # The command line: exit 3 (no feasible plan), one line naming the status, no files.
    parser = argparse.ArgumentParser()
    plan_command.add_parser(parser.add_subparsers(dest='command'))
    settings = [f'{key}={value}' for key, value in TEST_SETTINGS.items()]
    args = parser.parse_args(['plan', '--delta-i-deg', '5', '--out', str(tmp_path / 'plan'),
                              '--quiet', *[a for s in settings for a in ('--set', s)]])
    assert plan_command.run(args) == 3
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('aeroassist plan: '), captured.err
    assert 'Restoration_Failed' in lines[0]
    assert not any((tmp_path / 'plan').iterdir())


def test_every_solve_of_a_plan_reports_its_ipopt_iterations(planner, plan5):
    """A plan names each solve's iterations; reporting them changes no number of the plan."""
    seen: dict[str, list] = {}
    reported = planner.solve(5.0, on_iteration=lambda name, report:
                             seen.setdefault(name, []).append(report))
    assert 'start: sustained glide' in seen
    assert set(seen) == set(plan5.iterations)
    for name, count in plan5.iterations.items():
        assert [r.iteration for r in seen[name]] == list(range(count + 1)), name
    np.testing.assert_array_equal(reported.solution.decision, plan5.solution.decision)
    assert reported.propellant_fraction == plan5.propellant_fraction
    with pytest.raises(PlaneChangeUnreachable, match='User_Requested_Stop'):
        planner.solve(5.0, on_iteration=lambda name, report: report.iteration >= 2)
