# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Closed-loop guidance in the core: re-plans of the pass from the measured 6-DOF state.

A short stretch of the 10 deg pass (60 s from the window start, one re-plan at 30 s) flown in a
world that is not the model: the re-plan must start at the measured state with the commanded
alpha and sigma continuous, the surfaces must not step at the switch beyond what their rate
limits allow over one step (nor more than elsewhere), and a re-plan whose IPOPT status is not a
success must keep the plan flown (the run then is the open-loop run, bit for bit) and be
recorded.
"""

import dataclasses
import math

from aeroassist_ros.core.dynamics.rigid_body import point_mass_state_from_rigid_body
from aeroassist_ros.core.earth.frames import DEFAULT_EARTH
from aeroassist_ros.core.mission.closed_loop import (law_at, load_ratio_function,
                                                     LoadEstimator, switched_laws)
from aeroassist_ros.core.mission.optimal import (pass_problem, plan_for_scenario,
                                                 run_optimal_scenario)
from aeroassist_ros.core.mission.scenarios import load_scenario
from aeroassist_ros.core.planner.problems.plane_change.replan import GuidanceSettings
from aeroassist_ros.core.planner.solve import OcpSolver
import numpy as np
import pytest

SHORT = ['inverse.max_duration_s=60', 'truth.density_scale=1.1', 'truth.lift_scale=0.97']
REPLAN = ['guidance.replan_period_s=30', 'guidance.density_estimate=true',
          'guidance.lift_estimate=true']


@pytest.fixture(scope='module')
def plan():
    return plan_for_scenario(load_scenario('optimal_10deg'))


@pytest.fixture(scope='module')
def closed(plan):
    scenario = load_scenario('optimal_10deg', SHORT + REPLAN)
    return scenario, *run_optimal_scenario(scenario, plan=plan)


@pytest.fixture(scope='module')
def open_loop(plan):
    scenario = load_scenario('optimal_10deg', SHORT)
    return scenario, *run_optimal_scenario(scenario, plan=plan)


def test_the_default_is_open_loop(open_loop):
    scenario, histories, summary = open_loop
    assert not scenario.config.guidance.enabled
    assert 'replan' not in summary
    assert not any(key.startswith('replan/') for key in histories)


def test_a_replan_mid_pass_starts_at_the_measured_state(plan, closed):
    scenario, histories, summary = closed
    replan = summary['replan']
    assert replan['attempts'] == replan['accepted'] == 1, replan
    record = replan['records'][0]
    assert record['plan_id'] == 1 and record['step'] == 300 and record['time_s'] == 30.0
    assert record['accepted'] and record['iterations'] > 0 and record['solve_time_s'] > 0.0
    assert replan['flown_plan_id'] == 1
    _, profiles, start = pass_problem(scenario.config.inverse, plan.profiles)
    k = record['step']
    t_plan = histories['t'][k]
    mine = histories['replan/plan_id'] == 1
    first = {key: histories[f'replan/{key}'][mine][0] for key in (
        'time_s', 'speed_m_s', 'altitude_m', 'angle_of_attack_rad', 'bank_angle_rad')}
    assert first['time_s'] == pytest.approx(t_plan, abs=1e-9)
    measured = point_mass_state_from_rigid_body(histories['state/x'][k])
    assert first['speed_m_s'] == pytest.approx(measured[0], rel=1e-12)
    assert first['altitude_m'] + DEFAULT_EARTH.radius_m == pytest.approx(measured[5], rel=1e-12)
    # The world is not the model: the measured speed is not the planned one.
    planned_speed = law_at(profiles['speed'], k * 0.1)[0]
    assert abs(measured[0] - planned_speed) > 1e-3
    # alpha and sigma start where the law flown is at the switch.
    for name, key in (('angle_of_attack', 'angle_of_attack_rad'),
                      ('bank_angle', 'bank_angle_rad')):
        assert first[key] == pytest.approx(law_at(profiles[name], k * 0.1)[0], abs=1e-9)


def test_the_switch_asks_no_step_of_the_commands_or_the_surfaces(closed):
    scenario, histories, summary = closed
    k = summary['replan']['records'][0]['step']
    dt = scenario.config.inverse.step_s
    for name in ('angle_of_attack', 'bank_angle'):
        desired = histories[f'desired/{name}']
        steps = np.abs(np.diff(desired))
        # The planned rate limits (1 and 3 deg/s) over one step, and no more than nearby.
        limit = math.radians(1.0 if name == 'angle_of_attack' else 3.0) * dt
        assert steps[k - 1] <= limit, name
        nearby = np.max(steps[k - 50:k - 1])
        assert steps[k - 1] <= 2.0 * nearby + 1e-9, (name, steps[k - 1], nearby)
    surfaces = scenario.vehicle.control_surfaces
    settled = np.arange(histories['t'].size - 1) > 100
    for name in ('elevator', 'aileron', 'rudder'):
        step = np.abs(np.diff(histories[f'control/{name}']))
        rate_step = getattr(surfaces, name).max_rate_rad_s * dt
        at_switch = float(np.max(step[k - 2:k + 2]))
        elsewhere = float(np.percentile(step[settled], 99))
        assert at_switch <= rate_step, name
        assert at_switch <= 2.0 * elsewhere + math.radians(1e-3), (name, at_switch, elsewhere)


def test_a_failed_replan_keeps_the_plan_and_the_run_goes_on(plan, open_loop, monkeypatch):
    original = OcpSolver._run

    def refused(self, args, constants, on_iteration):
        solution = original(self, args, constants, on_iteration)
        if self.problem.name.endswith('_replan'):
            return dataclasses.replace(solution, status='Infeasible_Problem_Detected',
                                       success=False)
        return solution
    monkeypatch.setattr(OcpSolver, '_run', refused)
    scenario = load_scenario('optimal_10deg', SHORT + REPLAN)
    histories, summary = run_optimal_scenario(scenario, plan=plan)
    replan = summary['replan']
    assert (replan['attempts'], replan['accepted'], replan['failed']) == (1, 0, 1)
    assert replan['flown_plan_id'] == 0
    record = replan['records'][0]
    assert record['status'] == 'Infeasible_Problem_Detected' and not record['accepted']
    assert record['iterations'] > 0 and record['solve_time_s'] > 0.0
    assert histories['replan/record/accepted'].tolist() == [0.0]
    assert 'replan/plan_id' not in histories
    # The plan flown is kept: the run is the open-loop one, bit for bit.
    _, reference, open_summary = open_loop
    assert histories['t'].size == reference['t'].size == 600
    for key, values in reference.items():
        np.testing.assert_array_equal(histories[key], values, err_msg=key)
    assert summary['exit_guidance'] == open_summary['exit_guidance']


def test_the_estimates_measure_the_worlds_density_and_lift(plan, closed, open_loop):
    """
    The drag measured over each step against the planned drag: the world's density scale.

    SHORT's world has 1.1 times the planning density and 0.97 times its lift (which leaves the
    drag alone): every step's drag ratio is 1.1 to 0.5 % (the 6-DOF's deflections and sideslip
    differ from the trimmed plan's) and its lift-to-drag ratio over the planned one 0.97 to
    0.5 % (the density cancels), the estimator's filters give the same, and the re-plan is
    solved with them. The nominal world's steps give 1 to 1e-4.
    """
    scenario, histories, summary = closed
    function = load_ratio_function(plan.problem)
    dt = scenario.config.inverse.step_s
    x = open_loop[1]['state/x']
    ratios = np.array([float(function(x[k - 1], x[k], dt)[0]) for k in range(1, x.shape[0])])
    np.testing.assert_allclose(ratios, 1.1, rtol=5e-3)
    lift = np.array([float(function(x[k - 1], x[k], dt)[2]) for k in range(1, x.shape[0])])
    np.testing.assert_allclose(lift, 0.97, rtol=5e-3)
    estimator = LoadEstimator(plan.problem, scenario.config.guidance, dt)
    for k in range(x.shape[0]):
        estimator.observe(k, x[k])
    assert estimator.samples == x.shape[0] - 1
    assert estimator.scale == pytest.approx(1.1, rel=5e-3)
    assert estimator.lift_scale == pytest.approx(0.97, rel=5e-3)
    held = estimator.scale
    estimator.observe(x.shape[0] + 5, x[0])  # not the next step: no difference taken
    assert estimator.scale == held and estimator.samples == x.shape[0] - 1
    record = summary['replan']['records'][0]
    assert record['density_scale'] == pytest.approx(1.1, rel=5e-3)
    assert histories['replan/record/density_scale'].tolist() == [record['density_scale']]
    assert record['lift_scale'] == pytest.approx(0.97, rel=5e-3)
    assert histories['replan/record/lift_scale'].tolist() == [record['lift_scale']]
    nominal, _ = run_optimal_scenario(load_scenario('optimal_10deg', ['inverse.max_duration_s=5']),
                                      plan=plan)
    x = nominal['state/x']
    ratios = np.array([[float(v) for v in function(x[k - 1], x[k], dt)]
                       for k in range(1, x.shape[0])])
    np.testing.assert_allclose(ratios[:, [0, 2]], 1.0, atol=1e-4)


def test_a_small_planned_lift_or_a_bad_drag_gives_no_lift_sample(plan):
    """The lift sample needs a planned L/D of 0.1 and a positive drag; the density does not."""
    estimator = LoadEstimator(plan.problem, GuidanceSettings(), 0.1)
    # (drag ratio, planned drag [m/s^2], L/D ratio, planned L/D, measured drag [N]) per step
    samples = iter([(1.1, 1.0, 5.0, 0.05, 100.0), (1.1, 1.0, 0.9, 1.5, -1.0),
                    (1.1, 1.0, 0.95, 1.5, 100.0)])
    estimator.function = lambda *_: next(samples)
    for k in range(4):
        estimator.observe(k, np.zeros(14))
    assert estimator.samples == 3 and estimator.scale == pytest.approx(1.1)
    assert estimator.lift_samples == 1 and estimator.lift_scale == 0.95


def test_without_the_estimates_a_replan_keeps_the_planning_model(plan):
    scenario = load_scenario('optimal_10deg', SHORT + REPLAN + [
        'guidance.density_estimate=false', 'guidance.lift_estimate=false'])
    _, summary = run_optimal_scenario(scenario, plan=plan)
    record = summary['replan']['records'][0]
    assert record['accepted'] and record['density_scale'] == 1.0
    assert record['lift_scale'] == 1.0


def test_a_replan_that_starts_over_a_heating_limit_raises_it_to_the_start_only(plan):
    """
    The re-plan's limits: the vehicle's less the margin, raised for a start above them.

    At a hot sample of the plan with the planning density nothing is raised; in an
    atmosphere 1.1 times denser the wall temperature there is above its limit less the
    margin: its limit is raised to the start's value plus the headroom (the heat rate, far
    below its 50 W/cm^2, is not); 2 times denser the start exceeds the vehicle's own limit and
    the raise stops there.
    """
    from aeroassist_ros.core.dynamics.common import flight_condition
    from aeroassist_ros.core.models.atmosphere.scaled import ScaledAtmosphere
    from aeroassist_ros.core.planner.problems.plane_change import plane_change_transcription
    from aeroassist_ros.core.planner.problems.plane_change.replan import (
        RELAXATION_HEADROOM, Replanner)
    problem = plan.problem
    replanner = Replanner(problem, plane_change_transcription(problem.config.transcription),
                          GuidanceSettings(replan_period_s=100.0, density_estimate=True),
                          plan.constants)
    profiles = plan.profiles
    limit = plan.constants['wall_temperature_limit_K']
    margin = 1.0 - problem.config.heating_margin
    # The hottest sample 0.5 % under the bound (samples between collocation points graze it).
    wall = np.where(profiles['phase'] == 1, profiles['wall_temperature_K'], 0.0)
    k = int(np.argmax(np.where(wall < 0.995 * margin * limit, wall, 0.0)))
    x0 = np.array([profiles['speed_m_s'][k], profiles['flight_path_angle_rad'][k],
                   profiles['heading_rad'][k], profiles['latitude_rad'][k], 0.0,
                   profiles['altitude_m'][k] + problem.earth.radius_m, profiles['mass_kg'][k],
                   profiles['angle_of_attack_rad'][k], profiles['bank_angle_rad'][k], 0.0, 0.0])
    constants = replanner.constants_for(x0, 1.0)
    assert replanner.relaxed == [] and constants['wall_temperature_limit_K'] == limit
    constants = replanner.constants_for(x0, 1.1)
    assert replanner.relaxed == ['wall_temperature']
    assert constants['heat_rate_limit_W_m2'] == plan.constants['heat_rate_limit_W_m2']
    condition = flight_condition(ScaledAtmosphere(problem.atmosphere, 1.1), problem.aerodynamics,
                                 x0[5] - problem.earth.radius_m, x0[0])
    start = problem.heating.wall_temperature_K(problem.heating.heat_rate_W_m2(
        condition.density_kg_m3, x0[0], condition.mach, condition.knudsen,
        condition.temperature_K))
    assert margin * limit < start < limit
    assert constants['wall_temperature_limit_K'] * margin == pytest.approx(
        start * (1.0 + RELAXATION_HEADROOM), rel=1e-9)
    constants = replanner.constants_for(x0, 2.0)
    assert constants['wall_temperature_limit_K'] == pytest.approx(limit / margin, rel=1e-15)


def test_switched_laws_keep_the_past_and_reset_the_speed_error():
    t = np.linspace(0.0, 100.0, 101)
    laws = {'angle_of_attack': (t, 0.3 + 0.001 * t), 'speed': (t, 7000.0 - t)}
    later = np.linspace(50.0, 120.0, 71)
    new = {'angle_of_attack': (later, 0.35 + 0.001 * (later - 50.0)),
           'speed': (later, 6955.0 - (later - 50.0))}
    out = switched_laws(laws, new, 50.0)
    times, values = out['angle_of_attack']
    assert np.all(np.diff(times) > 0.0) and times[-1] == 120.0
    # The samples long before the switch are kept, the last 20 s are the law's values
    # every 0.5 s, then the new plan's samples.
    np.testing.assert_array_equal(values[times < 29.0], laws['angle_of_attack'][1][t < 29.0])
    dense = (times >= 30.0) & (times < 50.0)
    assert np.count_nonzero(dense) == 40
    np.testing.assert_allclose(values[dense], 0.3 + 0.001 * times[dense], rtol=1e-9)
    np.testing.assert_array_equal(values[times >= 50.0], new['angle_of_attack'][1])
    speed_t, speed = out['speed']
    # The speed samples before the switch are shifted by the speed error at it (+5 m/s).
    before = speed_t < 50.0
    np.testing.assert_allclose(speed[before], 7000.0 - speed_t[before] + 5.0, rtol=1e-12)
    assert law_at(out['speed'], 50.0)[0] == pytest.approx(6955.0, abs=1e-9)
    assert law_at(out['speed'], 50.0)[1] == pytest.approx(-1.0, abs=1e-6)


@pytest.mark.ros
def test_the_graph_replans_as_the_core_does_bit_for_bit(tmp_path):
    """
    The closed loop in the node graph: the same re-plan from the same state, the same bytes.

    The trajectory_planner re-plans from the state it reads on ``state/vector``, the
    inverse_simulation waits for that plan at the re-plan step (sim time waits): every state,
    control, command and desired law of the run equals the core-only run's, and so do the
    re-plan's record and profiles (its solve time aside).
    """
    import json

    from aeroassist_ros.core.mission.histories import read_histories
    from aeroassist_ros.core.mission.runner import run_scenario
    from conftest import aeroassist_cli, assert_histories_equal

    overrides = SHORT + REPLAN
    sets = [arg for item in overrides for arg in ('--set', item)]
    graph = aeroassist_cli('run', 'optimal_10deg', *sets, '--out', str(tmp_path / 'graph'),
                           '--quiet', timeout=1200,
                           # Its BLAS starts with 2 threads: the same plan only because the
                           # solvers pin one (core.numerics.blas).
                           env={'OPENBLAS_NUM_THREADS': '2'})
    assert graph.returncode == 0, graph.stdout + graph.stderr
    run_scenario('optimal_10deg', tmp_path / 'core', overrides)
    mine = read_histories(tmp_path / 'graph' / 'histories.npz')
    core = read_histories(tmp_path / 'core' / 'histories.npz')
    assert mine['t'].size == core['t'].size == 600
    assert core['replan/record/accepted'].tolist() == [1.0]
    assert_histories_equal(mine, core, unsent='plan/')
    summary = json.loads((tmp_path / 'graph' / 'summary.json').read_text())
    reference = json.loads((tmp_path / 'core' / 'summary.json').read_text())
    assert summary['mode'] == 'graph' and summary['completed'] is True

    def without_times(replan):
        records = [{k: v for k, v in r.items() if k != 'solve_time_s'}
                   for r in replan['records']]
        return {**{k: v for k, v in replan.items() if 'time' not in k}, 'records': records}
    assert without_times(summary['replan']) == without_times(reference['replan'])
    assert summary['exit_guidance'] == reference['exit_guidance']
    assert summary['nodes']['trajectory_planner']['returncode'] == 0


@pytest.mark.slow
def test_the_closed_loop_lands_in_the_nominal_and_the_dispersed_world(plan):
    """
    The whole 10 deg pass re-planned every 100 s, then the circularization from the exit.

    Nominal world: every re-plan converges and the 6-DOF reaches the target orbit (1 km,
    e < 1e-3, 0.01 deg) for at most 1 % more propellant than the plan. Dispersed world (density
    +15 %, lift -5 %, entry -0.05 deg): it reaches it too, with both heating limits of the
    vehicle held by the 6-DOF (the re-plans fly the density and lift estimates); the
    open-loop pass through that world misses the orbit and exceeds the wall-temperature limit.
    """
    vehicle = load_scenario('optimal_10deg_dispersed').vehicle.heating
    results = {}
    for name in ('optimal_10deg_closed_loop', 'optimal_10deg_dispersed_closed_loop',
                 'optimal_10deg_dispersed'):
        _, summary = run_optimal_scenario(load_scenario(name), plan=plan)
        results[name] = summary
    nominal = results['optimal_10deg_closed_loop']
    assert nominal['replan']['attempts'] == 16 and nominal['replan']['failed'] == 0
    for name in ('optimal_10deg_closed_loop', 'optimal_10deg_dispersed_closed_loop'):
        summary = results[name]
        orbit = summary['exit_guidance']['re_planned']
        assert orbit['lands_in_target'], (name, orbit)
        assert summary['inverse']['max_wall_temperature_K'] <= vehicle.wall_temperature_limit_K
        assert summary['inverse']['max_heat_rate_W_cm2'] <= vehicle.heat_rate_limit_W_cm2
        assert summary['replan']['records'][-1]['accepted']
    assert (nominal['exit_guidance']['re_planned']['propellant_fraction']
            <= 1.01 * plan.propellant_fraction)
    open_loop = results['optimal_10deg_dispersed']
    assert not open_loop['exit_guidance']['open_loop']['lands_in_target']
    assert open_loop['inverse']['max_wall_temperature_K'] > vehicle.wall_temperature_limit_K
