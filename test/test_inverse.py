# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Inverse simulation: the paper's three maneuvers over their whole duration, and the engine.

The tracking requirements of the issue (speed 0.5 m/s, altitude 5 m, latitude 0.001 deg,
Delta i 0.01 deg) are checked on the independent 6-DOF integration of each full maneuver.
"""

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.dynamics.common import BufferedFunction
from aeroassist_ros.core.dynamics.propagation import (PiecewiseConstantControls, propagate,
                                                      PropagatorConfig)
from aeroassist_ros.core.inverse import InverseConfig, InverseError
from aeroassist_ros.core.inverse.engine import InverseSimulation
from aeroassist_ros.core.inverse.pulses import PulseTrain
from aeroassist_ros.core.inverse.run import (chattering_index, roll_law_gain, run_inverse,
                                             trimmed_engine)
from aeroassist_ros.core.mission.model import build_model, surface_limits
from aeroassist_ros.core.mission.runner import run_inverse_scenario
from aeroassist_ros.core.mission.scenarios import load_scenario
import casadi as ca
import numpy as np
import pytest

TOLERANCE = {'speed': 0.5, 'altitude': 5.0, 'latitude': math.radians(0.001),
             'inclination_change': math.radians(0.01)}
SCENARIOS = ('case1', 'case1_onoff', 'case2', 'case3_nominal', 'case3_redundant')


@pytest.fixture(scope='module')
def runs():
    """Each scenario run once, in full, through the core."""
    out = {}
    for name in SCENARIOS:
        scenario = load_scenario(name)
        histories, summary = run_inverse_scenario(scenario)
        out[name] = (scenario, histories, summary)
    return out


@pytest.mark.parametrize('name', SCENARIOS)
def test_outputs_tracked_over_the_whole_maneuver(runs, name):
    scenario, histories, summary = runs[name]
    assert histories['t'][-1] >= scenario.config.inverse.duration_s - 0.2
    for output, error in summary['max_tracking_error'].items():
        if output in TOLERANCE:
            assert error < TOLERANCE[output], (name, output, error)
    assert set(summary['max_tracking_error']) >= {'speed', 'altitude'}


@pytest.mark.parametrize('name', SCENARIOS)
def test_controls_do_not_chatter_and_stay_in_limits(runs, name):
    scenario, histories, summary = runs[name]
    # Step-to-step oscillation below 0.1 % of each control's range (0.06 deg of a surface).
    for control, index in summary['chattering_index'].items():
        assert index < 1e-3, (name, control, index)
    surfaces = scenario.vehicle.control_surfaces
    for control, limits in (('elevator', surfaces.elevator.deflection_limits_rad),
                            ('aileron', surfaces.aileron.deflection_limits_rad),
                            ('rudder', surfaces.rudder.deflection_limits_rad)):
        low, high = summary['control_extremes'][control]
        assert limits[0] - 1e-12 <= low and high <= limits[1] + 1e-12
    assert 0.0 <= summary['control_extremes']['thrust'][0]
    assert summary['control_extremes']['thrust'][1] <= scenario.vehicle.propulsion.thrust_max_N
    # The surfaces move no faster than their rate limits, and the paper's maneuvers need no
    # saturated surface at all (the counts are what the engine reports, step by step).
    dt = histories['t'][1] - histories['t'][0]
    for control in ('elevator', 'aileron', 'rudder'):
        rate = np.max(np.abs(np.diff(histories[f'control/{control}']))) / dt
        assert rate <= getattr(surfaces, control).max_rate_rad_s * (1 + 1e-9), (name, control)
    assert not {'elevator', 'aileron', 'rudder'} & set(summary['saturated_steps']), name


def test_saturated_surfaces_are_counted_and_held_at_their_limits():
    """
    A slow surface and a short throw must saturate: counted, the limits never passed.

    The limits are set from a free run of the same 10 s of case 3 (so the test holds for any
    vehicle file): the busiest surface gets 1 % of the rate it used, another surface 20 % of the
    deflection it reached. A step counts as saturated when a surface sits on a limit and the
    moment it was asked for is not met.
    """
    names = ('elevator', 'aileron', 'rudder')
    free, _ = run_inverse_scenario(load_scenario('case3_nominal', {'inverse.duration_s': 10.0}))
    dt = free['t'][1] - free['t'][0]
    rates = {n: np.max(np.abs(np.diff(free[f'control/{n}']))) / dt for n in names}
    slow = max(rates, key=rates.get)
    throw = {n: np.max(free[f'control/{n}']) for n in names if n != slow}
    short = max(throw, key=throw.get)
    rate_deg_s, max_deg = math.degrees(0.01 * rates[slow]), math.degrees(0.2 * throw[short])
    assert rate_deg_s > 1e-3 and max_deg > 0.0, (rates, throw)
    scenario = load_scenario('case3_nominal', {
        'inverse.duration_s': 10.0,
        f'vehicle_overrides.control_surfaces.{slow}.max_rate_deg_s': rate_deg_s,
        f'vehicle_overrides.control_surfaces.{short}.max_deflection_deg': max_deg})
    histories, summary = run_inverse_scenario(scenario)
    rate = np.abs(np.diff(histories[f'control/{slow}'])) / dt
    assert np.max(rate) <= math.radians(rate_deg_s) * (1 + 1e-9)
    at_rate_limit = int(np.sum(rate > math.radians(rate_deg_s) * (1 - 1e-6)))
    deflection = histories[f'control/{short}']
    assert np.max(deflection) <= math.radians(max_deg) + 1e-12
    at_position_limit = int(np.sum(deflection > math.radians(max_deg) - 1e-9))
    counts = summary['saturated_steps']
    assert counts.get(slow, 0) >= 5 and counts.get(short, 0) >= 5, (slow, short, counts)
    # Each count is a number of steps that sat on a limit (rate or position), not more.
    assert counts[slow] <= at_rate_limit + 1
    assert counts[short] <= at_position_limit + 1


def test_case1_on_off_and_continuous_thrust_use_the_same_propellant(runs):
    continuous = runs['case1'][2]['propellant_fraction']
    pulsed = runs['case1_onoff'][2]['propellant_fraction']
    assert abs(pulsed - continuous) / continuous < 0.01
    assert runs['case1_onoff'][2]['pulses'] > 100
    # The paper: alpha ends lower than it starts (the vehicle is lighter and faster).
    alpha = runs['case1'][1]['state/angle_of_attack']
    assert alpha[-1] < alpha[0]


def test_case2_mass_and_ailerons_as_the_paper_describes(runs):
    _, histories, summary = runs['case2']
    # The paper: "the mass has changed of about 18 %" (with its Kn = lambda / L).
    assert 0.17 <= summary['propellant_fraction'] <= 0.19
    ranges = {c: np.ptp(histories[f'control/{c}']) for c in ('elevator', 'aileron', 'rudder')}
    # "delta_a undergoes extremely small variations with respect to the other two".
    assert ranges['aileron'] < 0.2 * max(ranges['elevator'], ranges['rudder'])
    assert np.degrees(np.max(histories['state/latitude'])) == pytest.approx(1.0, abs=1e-3)


def test_case3_nominal_and_redundant(runs):
    _, nominal, s_nom = runs['case3_nominal']
    _, redundant, s_red = runs['case3_redundant']
    for h in (nominal, redundant):
        assert np.degrees(h['state/inclination_change'][-1]) == pytest.approx(10.0, abs=0.01)
    # Thrust and elevator nearly the same ...
    thrust_scale = np.max(nominal['control/thrust'])
    assert np.max(np.abs(nominal['control/thrust'] - redundant['control/thrust'])) < (
        0.02 * thrust_scale)
    assert np.max(np.abs(nominal['control/elevator'] - redundant['control/elevator'])) < (
        math.radians(0.1))
    assert abs(s_nom['propellant_fraction'] - s_red['propellant_fraction']) < 0.005
    # "the final m_p/m_i is a little more than 22 %".
    for summary in (s_nom, s_red):
        assert 0.22 <= summary['propellant_fraction'] <= 0.235
    # ... different ailerons and rudder ...
    assert np.max(np.abs(nominal['control/rudder'] - redundant['control/rudder'])) > (
        math.radians(1.0))

    def cost(h):
        dt = h['t'][1] - h['t'][0]
        return float(np.sum(h['control/rudder'] ** 2 + h['control/aileron'] ** 2
                            + h['state/sideslip'] ** 2) * dt)
    # ... and the redundant solution has the lower J = dr^2 + da^2 + beta^2 over the maneuver.
    assert cost(redundant) < 0.5 * cost(nominal)


#: The scenarios with continuous thrust: their controls are constant over each step, so the
#: histories replay exactly (case1_onoff's pulses start and end inside the steps).
CONTINUOUS = ('case1', 'case2', 'case3_nominal', 'case3_redundant')


def _trajectory(runs, name):
    """States at every step and the end, controls, times, the model, of a full run."""
    scenario, histories, _ = runs[name]
    model = build_model(scenario.vehicle)
    states = np.vstack([histories['state/x'], histories['final_state']])
    controls = np.column_stack([histories[f'control/{c}']
                                for c in ('thrust', 'elevator', 'aileron', 'rudder')])
    t = histories['t']
    return scenario, model, states, controls, np.append(t, t[-1] + (t[1] - t[0]))


def _specific_force_E(scenario, model, states, controls):
    """
    Non-gravitational specific force (thrust along body x + aerodynamics) [m/s^2], ECEF.

    From the vehicle's aerodynamic model and US76 directly (not from the equations of motion):
    C_X, C_Y, C_Z at the state's alpha, beta, Mach, Kn, free-stream temperature and the
    deflections, times q S, rotated with the state's attitude quaternion.
    """
    from aeroassist_ros.core.earth.attitude import dcm_from_quaternion
    out = model.outputs_along(states)
    temperature = np.asarray(model.atmosphere.properties(out['altitude']).temperature_K,
                             dtype=float)
    rows = [np.reshape(v, (1, -1)) for v in (
        out['angle_of_attack'], out['sideslip'], out['mach'], out['knudsen'], controls[:, 1],
        controls[:, 2], controls[:, 3], temperature)]
    coefficients = np.asarray(scenario.vehicle.aerodynamics.coefficient_function()(*rows))
    area = scenario.vehicle.config.aerodynamics.reference_area_m2
    aero_B = (out['dynamic_pressure'] * area)[:, None] * coefficients[:3].T
    thrust_B = np.zeros_like(aero_B)
    thrust_B[:, 0] = controls[:, 0]
    dcm_EB = np.array([np.asarray(dcm_from_quaternion(q)).T for q in states[:, 6:10]])
    return tuple(np.einsum('nij,nj->ni', dcm_EB, f) / states[:, 13:14]
                 for f in (thrust_B + aero_B, thrust_B, aero_B))


@pytest.mark.parametrize('name', CONTINUOUS)
def test_energy_balance_over_the_whole_maneuver(runs, name):
    """
    Delta E = integral of f . V dt over the full run, f the thrust and aerodynamic force per mass.

    E = V^2 / 2 - mu / r - |omega x r|^2 / 2 (Earth-relative, rotating frame: the Coriolis force
    does no work, the centrifugal one has that potential). The integrand is evaluated at both
    ends of every step with that step's controls (trapezoid); the residual is compared with the
    gross work of thrust and drag, each counted positive.
    """
    scenario, model, states, controls, t = _trajectory(runs, name)
    mu, omega = model.earth.mu_m3_s2, np.array([0.0, 0.0, model.earth.rotation_rate_rad_s])
    r, v = states[:, 0:3], states[:, 3:6]
    energy = (0.5 * np.sum(v * v, axis=1) - mu / np.linalg.norm(r, axis=1)
              - 0.5 * np.sum(np.cross(omega, r) ** 2, axis=1))
    power, gross = [], 0.0
    for sl in (slice(0, -1), slice(1, None)):
        total, thrust, aero = _specific_force_E(scenario, model, states[sl], controls)
        power.append(np.sum(total * v[sl], axis=1))
        gross += np.sum(0.5 * np.diff(t) * (np.abs(np.sum(thrust * v[sl], axis=1))
                                            + np.abs(np.sum(aero * v[sl], axis=1))))
    work = 0.5 * np.diff(t) * (power[0] + power[1])
    assert gross > 1e6                                  # J/kg: thrust and drag did work
    assert abs(np.sum(work) - (energy[-1] - energy[0])) < 1e-6 * gross, (
        np.sum(work), energy[-1] - energy[0], gross)


@pytest.mark.parametrize('name', CONTINUOUS)
def test_inclination_change_equals_the_integrated_lateral_force(runs, name):
    """
    The orbit plane turns by the torque of the non-gravitational force (Gauss's equation).

    dh/dt = r x f in inertial axes (gravity is central), h = r x v_I; the inclination of
    h(0) + integral of r x f dt must be the run's Delta i.
    """
    from aeroassist_ros.core.earth.frames import dcm_IE
    scenario, model, states, controls, t = _trajectory(runs, name)
    omega = np.array([0.0, 0.0, model.earth.rotation_rate_rad_s])
    dcm = np.array([np.asarray(dcm_IE(time, model.earth)) for time in t])
    r_I = np.einsum('nij,nj->ni', dcm, states[:, 0:3])
    v_I = np.einsum('nij,nj->ni', dcm, states[:, 3:6] + np.cross(omega, states[:, 0:3]))
    torque = [np.cross(r_I[sl], np.einsum('nij,nj->ni', dcm[sl], _specific_force_E(
        scenario, model, states[sl], controls)[0])) for sl in (slice(0, -1), slice(1, None))]
    h = np.cross(r_I[0], v_I[0]) + np.sum(
        0.5 * np.diff(t)[:, None] * (torque[0] + torque[1]), axis=0)
    h_final = np.cross(r_I[-1], v_I[-1])
    inclination = math.atan2(math.hypot(h[0], h[1]), h[2])
    final = model.outputs_along(states[-1:])['inclination_change'][0]
    assert math.atan2(math.hypot(h_final[0], h_final[1]), h_final[2]) == pytest.approx(
        final, abs=1e-12)
    assert inclination == pytest.approx(final, abs=math.radians(1e-4))
    if name.startswith('case3'):
        assert math.degrees(final) == pytest.approx(10.0, abs=0.01)


@pytest.mark.slow
@pytest.mark.parametrize('name', CONTINUOUS)
def test_controls_reintegrated_independently_reproduce_the_states(runs, name):
    """
    The run's RK4 steps against scipy's DOP853 at tight tolerance, over the whole run.

    The controls are replayed open loop from the run's state at the start of each 20-s segment
    (every step of the maneuver is covered): the free 6-DOF attitude motion is unstable (the
    inverse simulation is what stabilizes it), so a single open-loop replay of 500-2000 s
    would amplify round-off differences of 1e-8 m into kilometres (e-folding in about 5 s).
    """
    _, model, states, controls, t = _trajectory(runs, name)
    segment = 200
    worst_position = worst_speed = 0.0
    for start in range(0, controls.shape[0], segment):
        stop = min(start + segment, controls.shape[0])
        result = propagate(model, states[start], (t[start], t[stop]),
                           PiecewiseConstantControls(t[start:stop], controls[start:stop]),
                           config=PropagatorConfig(relative_tolerance=1e-11,
                                                   absolute_tolerance=1e-9),
                           t_eval=t[start:stop + 1])
        reference = states[start:stop + 1]
        worst_position = max(worst_position, np.max(np.linalg.norm(
            result.states[:, 0:3] - reference[:, 0:3], axis=1)))
        worst_speed = max(worst_speed, np.max(np.linalg.norm(
            result.states[:, 3:6] - reference[:, 3:6], axis=1)))
    assert worst_position < 0.01 and worst_speed < 1e-4, (worst_position, worst_speed)


def test_relative_degrees_and_roll_law_gain():
    scenario = load_scenario('case2')
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    engine = InverseSimulation(scenario.config.inverse, model, limits, rates)
    assert engine.relative_degree == {'speed': 1, 'altitude': 2, 'latitude': 2}
    x, _ = engine.initial_state()
    radius, speed = np.linalg.norm(x[0:3]), np.linalg.norm(x[3:6])
    gravity = 3.986004418e14 / radius ** 2
    expected = 2.0 * math.sqrt(30.0 * (gravity / speed - speed / radius))
    assert roll_law_gain(scenario.config.inverse, model, x, model.atmosphere) == pytest.approx(
        expected, rel=1e-12)
    assert 0.15 < expected < 0.18
    case3 = load_scenario('case3_redundant')
    engine3 = InverseSimulation(case3.config.inverse, model, limits, rates)
    assert engine3.relative_degree['inclination_change'] == 1
    assert engine3.redundant and engine3.n_conditions == engine3.nz - 1


def test_compiled_and_interpreted_functions_give_the_same_run():
    scenario = load_scenario('case1', ['inverse.duration_s=5'])
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    compiled = run_inverse(scenario.config.inverse, model, limits, rates)
    interpreted = run_inverse(scenario.config.inverse.with_overrides({'compile': False}), model,
                              limits, rates)
    np.testing.assert_allclose(compiled.states, interpreted.states, rtol=1e-9, atol=1e-9)


def test_bad_problems_get_clear_errors():
    base = load_scenario('case1').config.inverse.to_mapping()
    over = dict(base, outputs=dict(base['outputs'],
                                   latitude={'law': 'sine_cubed', 'amplitude_deg': 1.0}))
    with pytest.raises(ConfigError, match='over-determined'):
        InverseConfig.from_mapping(over)
    with pytest.raises(ConfigError, match='no output has a law'):
        InverseConfig.from_mapping({'outputs': {}})
    with pytest.raises(ConfigError, match='roll_rate_law and sideslip'):
        InverseConfig.from_mapping({'outputs': {'sideslip': {'law': 'constant'},
                                                'roll_rate_law': {'enabled': True}}})
    scenario = load_scenario('case1', ['inverse.newton_max_iterations=1',
                                       'inverse.newton_tolerance=1e-15', 'inverse.duration_s=1'])
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    with pytest.raises(InverseError, match=r'step 0 \(t = 0\.000 s\): c\.g\. level did not '
                                           r'converge in 1 iterations, residual'):
        run_inverse(scenario.config.inverse, model, limits, rates)


def test_chattering_index_separates_smooth_from_alternating():
    t = np.linspace(0.0, 10.0, 101)
    smooth = np.sin(0.3 * t)
    assert chattering_index(smooth, 2.0) < 1e-4
    alternating = 0.01 * (-1.0) ** np.arange(t.size)
    assert chattering_index(smooth + alternating, 2.0) == pytest.approx(0.005, rel=0.01)
    assert chattering_index(np.ones(5), 1.0) == 0.0
    assert chattering_index(np.array([0.0, 1.0, 0.0, 1.0, 0.0]), 1.0) == pytest.approx(0.5)


def test_pulse_train_mean_thrust_and_count():
    train = PulseTrain(89_000.0, 0.02)
    dt, frequency = 0.1, 3.7
    segments = []
    for k in range(1000):
        segments += train.segments(k * dt, (k + 1) * dt, frequency)
    total = sum(b - a for a, b, _ in segments)
    assert total == pytest.approx(100.0)
    assert all(b >= a for a, b, _ in segments)
    on_time = sum(b - a for a, b, thrust in segments if thrust > 0)
    assert on_time == pytest.approx(train.pulses * 0.02, rel=1e-9)
    assert abs(train.pulses - frequency * 100.0) <= 1.0
    assert PulseTrain.mean_thrust(segments) == pytest.approx(89_000.0 * 0.02 * frequency,
                                                             rel=0.01)
    with pytest.raises(ValueError, match='exceeds 1/pulse width'):
        train.segments(0.0, 0.1, 51.0)
    with pytest.raises(ValueError, match='frequency must be finite'):
        train.segments(0.0, 0.1, float('nan'))


def test_an_engine_restored_from_a_snapshot_steps_as_if_nothing_happened():
    scenario = load_scenario('case3_nominal', ['inverse.duration_s=2'])
    config = scenario.config.inverse
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    engine, x, u = trimmed_engine(config, model, limits, rates)
    first = engine.step(0.0, x, u, 0)
    saved = engine.snapshot()
    reference = engine.step(config.step_s, x, first.u, 1)
    engine.restore(saved)
    disturbed = x.copy()
    disturbed[10:13] += 0.05  # a different step in between changes what it leaves behind
    detour = engine.step(config.step_s, disturbed, first.u, 1)
    assert not np.array_equal(detour.u, reference.u)
    engine.restore(saved)
    again = engine.step(config.step_s, x, first.u, 1)
    np.testing.assert_array_equal(again.u, reference.u)
    np.testing.assert_array_equal(again.pseudo_controls, reference.pseudo_controls)
    assert (again.cost, again.residual) == (reference.cost, reference.residual)


def test_the_redundant_problem_allocates_moments_in_one_compiled_call():
    """
    Its attitude step (two Newton iterations, compiled) matches the iterative allocation.

    After the first 10 s: from the trimmed initial state the surfaces start where their
    moments are least linear (local incidence near zero), and the residual of two Newton
    iterations decays below the acceptance threshold over the first seconds (the iterative
    allocation, with the same result, takes those steps).
    """
    from aeroassist_ros.core.inverse.run import StepIntegrator
    scenario = load_scenario('case3_redundant', ['inverse.duration_s=13'])
    config = scenario.config.inverse
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    engine, x, u = trimmed_engine(config, model, limits, rates)
    assert engine.redundant and engine._fused_attitude is not None
    integrator = StepIntegrator.for_problem(config, model)
    settle = int(round(10.0 / config.step_s))
    for k in range(settle):
        u = engine.step(k * config.step_s, x, u, k).u
        x = integrator.step(x, u, k * config.step_s)
    fallbacks = []
    iterative = engine.attitude_controls
    engine.attitude_controls = lambda *a: fallbacks.append(a) or iterative(*a)
    compiled_steps = 0
    for k in range(settle, settle + 30):
        t = k * config.step_s
        saved = engine.snapshot()
        before = len(fallbacks)
        compiled = engine.step(t, x, u, k)
        compiled_steps += len(fallbacks) == before
        engine.restore(saved)
        kept, engine._fused_attitude = engine._fused_attitude, None
        reference = engine.step(t, x, u, k)
        engine._fused_attitude = kept
        engine.restore(saved)
        engine.step(t, x, u, k)
        np.testing.assert_allclose(compiled.u[1:], reference.u[1:], atol=1e-7)
        np.testing.assert_allclose(compiled.rate_command, reference.rate_command, atol=1e-9)
        u = compiled.u
        x = integrator.step(x, u, t)
    assert compiled_steps >= 25, compiled_steps


def test_the_redundant_c_g_level_in_one_call_is_the_newton_kkt_iteration():
    """
    Its unrolled Newton-KKT iteration gives what the Python iteration gives, step by step.

    The same iterations, the same Jacobian for the rates, the solution to the last bits (the
    LU factorizations are LAPACK's in both, through CasADi and numpy); a singular Jacobian
    makes the call fail (its outputs are not this call's), and the Python iteration decides.
    """
    from aeroassist_ros.core.inverse.run import StepIntegrator
    scenario = load_scenario('case3_redundant', ['inverse.duration_s=3'])
    config = scenario.config.inverse
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    engine, x, u = trimmed_engine(config, model, limits, rates)
    assert engine._cg_unrolled is not None
    integrator = StepIntegrator.for_problem(config, model)
    unrolled = engine._cg_unrolled
    for k in range(int(round(config.duration_s / config.step_s))):
        t = k * config.step_s
        direction = engine.inclination_direction(x, engine.turn_sign, engine._direction)
        laws = engine.law_values(t)
        w, iterations, accepted, _, _, jacobian, _ = unrolled(x, engine._w_prev, direction, laws,
                                                              engine._surface)
        assert accepted[0] == 1.0, k
        engine._cg_unrolled = None
        reference = engine.solve_cg(t, x, engine._w_prev, k, direction)
        engine._cg_unrolled = unrolled
        assert int(iterations[0]) == reference[1]
        np.testing.assert_allclose(w, reference[0], rtol=1e-14, atol=1e-18)
        np.testing.assert_array_equal(jacobian, engine._cg_jacobian)
        u = engine.step(t, x, u, k).u
        x = integrator.step(x, u, t)
    at_rest = x.copy()
    at_rest[3:6] = 0.0   # no finite Jacobian: not taken, the Python iteration reports it
    with pytest.raises(InverseError, match='did not converge'):
        engine.solve_cg(0.0, at_rest, engine._w_prev, 7, direction)
    # What the fallback relies on: CasADi reports a singular factorization as a failed call.
    matrix, rhs = ca.MX.sym('A', 2, 2), ca.MX.sym('b', 2)
    lu = BufferedFunction(ca.Function('lu', [matrix, rhs], [ca.solve(
        matrix, rhs, 'lapacklu', {'equilibration': False})]))
    lu(np.eye(2), np.ones(2))
    assert not lu.failed
    lu(np.zeros((2, 2)), np.ones(2))
    assert lu.failed
