# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The truth model: a world that differs from the planning model, and only for the 6-DOF."""

from __future__ import annotations

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.dynamics.common import lift_drag_coefficients
from aeroassist_ros.core.dynamics.rigid_body import rigid_body_loads, RigidBodyModel
from aeroassist_ros.core.earth.attitude import dcm_from_quaternion
from aeroassist_ros.core.inverse.run import StepIntegrator, trimmed_engine
from aeroassist_ros.core.mission.model import build_model, surface_limits
from aeroassist_ros.core.mission.scenarios import load_scenario
from aeroassist_ros.core.mission.truth import (build_truth_model, truth_initial_state,
                                               TruthModel, world_of)
from aeroassist_ros.core.models.aero.scaled import ScaledAerodynamics
from aeroassist_ros.core.models.atmosphere import build_atmosphere
from aeroassist_ros.core.models.atmosphere.perturbed import PerturbedAtmosphere
from aeroassist_ros.core.models.interfaces import ControlDeflections
import casadi as ca
import numpy as np
import pytest


@pytest.fixture(scope='module')
def case1():
    scenario = load_scenario('case1', ['inverse.duration_s=1'])
    model = build_model(scenario.vehicle, scenario.atmosphere)
    limits, rates = surface_limits(scenario.vehicle)
    _, x0, u0 = trimmed_engine(scenario.config.inverse, model, limits, rates)
    return scenario, model, x0, u0


def test_the_density_perturbation_has_the_declared_statistics():
    """Over many seeds, log(rho'/rho) has mean 0, variance sigma^2 and the SE correlation."""
    base = build_atmosphere()
    sigma, length = 0.1, 8000.0
    h = np.array([70e3, 70e3 + length, 70e3 + 2.0 * length])
    samples = np.array([PerturbedAtmosphere(base, sigma, length, seed).log_density_factor(h)
                        for seed in range(2000)])
    assert abs(samples.mean()) < 5.0 * sigma / math.sqrt(samples.size)
    np.testing.assert_allclose(samples.var(axis=0), sigma ** 2, rtol=0.1)
    correlation = np.corrcoef(samples.T)
    assert correlation[0, 1] == pytest.approx(math.exp(-0.5), abs=0.05)
    assert correlation[0, 2] == pytest.approx(math.exp(-2.0), abs=0.05)


def test_the_density_perturbation_is_reproducible_positive_and_the_same_in_casadi():
    base = build_atmosphere()
    first, again = (PerturbedAtmosphere(base, 0.15, 10e3, 7) for _ in range(2))
    other = PerturbedAtmosphere(base, 0.15, 10e3, 8)
    h = np.linspace(60e3, 120e3, 61)
    rho = first.properties(h).density_kg_m3
    np.testing.assert_array_equal(rho, again.properties(h).density_kg_m3)
    assert not np.allclose(rho, other.properties(h).density_kg_m3)
    assert np.all(rho > 0.0)
    nominal = base.properties(h)
    ratio = rho / nominal.density_kg_m3
    np.testing.assert_allclose(first.properties(h).pressure_Pa / nominal.pressure_Pa, ratio,
                               rtol=1e-12)
    np.testing.assert_allclose(nominal.mean_free_path_m / first.properties(h).mean_free_path_m,
                               ratio, rtol=1e-12)
    np.testing.assert_array_equal(first.properties(h).temperature_K, nominal.temperature_K)
    symbol = ca.SX.sym('h')
    density = ca.Function('rho', [symbol], [first.properties(symbol).density_kg_m3])
    np.testing.assert_allclose(np.asarray(density(h.reshape(1, -1))).ravel(), rho, rtol=1e-12)


def test_bad_perturbation_settings_are_refused_by_name():
    base = build_atmosphere()
    with pytest.raises(ValueError, match='correlation_length_m'):
        PerturbedAtmosphere(base, 0.1, 0.0, 1)
    with pytest.raises(ConfigError, match='lift_scale'):
        TruthModel.from_mapping({'lift_scale': -1.0})
    with pytest.raises(ConfigError, match='density_perturbation'):
        TruthModel.from_mapping({'density_perturbation': {'sigmaa': 0.1}})
    with pytest.raises(ConfigError, match='thrust_misalignment.pitch_deg'):
        TruthModel.from_mapping({'thrust_misalignment': {'pitch_deg': 20.0}})


def test_scaled_aerodynamics_scales_lift_and_drag_and_keeps_the_rest(case1):
    scenario, _, _, _ = case1
    base = scenario.vehicle.aerodynamics
    scaled = ScaledAerodynamics(base, lift_scale=0.95, drag_scale=1.1)
    controls = ControlDeflections(0.05, -0.02, 0.01)
    for alpha, beta in ((0.3, 0.0), (0.5, 0.05), (-0.2, -0.03)):
        c0 = base.coefficients(alpha, beta, 21.0, 0.01, controls)
        c1 = scaled.coefficients(alpha, beta, 21.0, 0.01, controls)
        lift0, drag0 = lift_drag_coefficients(c0, alpha)
        lift1, drag1 = lift_drag_coefficients(c1, alpha)
        assert float(lift1) == pytest.approx(0.95 * float(lift0), rel=1e-12)
        assert float(drag1) == pytest.approx(1.1 * float(drag0), rel=1e-12)
        for name in ('C_Y', 'C_mx', 'C_my', 'C_mz'):
            assert float(getattr(c1, name)) == float(getattr(c0, name))
    assert scaled.reference_area_m2 == base.reference_area_m2
    assert scaled.heat_rate_W_m2(1e-5, 7000.0, 21.0, 0.01) == \
        base.heat_rate_W_m2(1e-5, 7000.0, 21.0, 0.01)


def test_the_initial_errors_move_exactly_the_declared_quantities(case1):
    _, model, x0, _ = case1
    truth = TruthModel.from_mapping({
        'mass_error_kg': 25.0,
        'initial_state_errors': {'altitude_m': 150.0, 'speed_m_s': -3.0,
                                 'flight_path_angle_deg': -0.05, 'heading_deg': 0.2}})
    x = truth_initial_state(truth, x0, model)
    before, after = model.outputs_along(x0[None]), model.outputs_along(x[None])

    def change(name):
        return float(after[name][0] - before[name][0])
    assert change('altitude') == pytest.approx(150.0, abs=1e-6)
    assert change('speed') == pytest.approx(-3.0, abs=1e-8)
    assert change('flight_path_angle') == pytest.approx(math.radians(-0.05), abs=1e-12)
    assert change('heading') == pytest.approx(math.radians(0.2), abs=1e-12)
    for name in ('angle_of_attack', 'sideslip', 'bank_angle', 'latitude', 'longitude'):
        assert change(name) == pytest.approx(0.0, abs=1e-12), name
    np.testing.assert_array_equal(x[10:13], x0[10:13])
    assert x[13] == x0[13] + 25.0
    np.testing.assert_array_equal(truth_initial_state(TruthModel(), x0, model), x0)


def test_a_nominal_truth_is_the_planning_model_itself(case1):
    scenario, model, _, _ = case1
    assert scenario.config.truth.nominal
    assert world_of(scenario, model) == (model, None)
    dispersed = load_scenario('case1', ['truth.density_scale=1.2'])
    truth_model, initial = world_of(dispersed, model)
    assert truth_model is not model and initial is None
    # The planner's and the inverse simulation's atmosphere is not the truth's.
    h = 80e3
    assert dispersed.atmosphere.properties(h).density_kg_m3 == \
        scenario.atmosphere.properties(h).density_kg_m3
    assert truth_model.atmosphere.properties(h).density_kg_m3 == pytest.approx(
        1.2 * scenario.atmosphere.properties(h).density_kg_m3, rel=1e-12)


def test_the_truth_isp_burns_propellant_in_inverse_proportion(case1):
    """Constant thrust over a step: dm = -T dt / (Isp g0), so dm ratio = 1 / Isp factor."""
    scenario, model, x0, u0 = case1
    truth = TruthModel.from_mapping({'specific_impulse_scale': 0.8})
    truth_model = build_truth_model(truth, scenario.vehicle, scenario.atmosphere, model)
    u = np.array([20_000.0, *u0[1:]])
    burnt = [x0[13] - StepIntegrator(m, 0.1, 4).step(x0, u, 0.0)[13]
             for m in (model, truth_model)]
    # rel 1e-9: dm (0.5 kg) is the difference of two masses of 8.6 t
    assert burnt[1] / burnt[0] == pytest.approx(1.0 / 0.8, rel=1e-9)


def test_the_truth_changes_the_flown_world_not_the_controls_of_the_first_step(tmp_path):
    """Same trimmed start and same engine: the first controls agree, the flight then differs."""
    from aeroassist_ros.core.mission.runner import run_scenario
    from aeroassist_ros.core.mission.histories import read_histories
    short = ['inverse.duration_s=2']
    run_scenario('case1', tmp_path / 'nominal', short)
    run_scenario('case1', tmp_path / 'denser', [*short, 'truth.density_scale=1.2'])
    nominal = read_histories(tmp_path / 'nominal' / 'histories.npz')
    denser = read_histories(tmp_path / 'denser' / 'histories.npz')
    np.testing.assert_array_equal(nominal['state/x'][0], denser['state/x'][0])
    np.testing.assert_array_equal(nominal['control/elevator'][0], denser['control/elevator'][0])
    assert not np.array_equal(nominal['state/x'][-1], denser['state/x'][-1])
    # The denser world needs more thrust to hold the speed (case 1 tracks a constant V).
    assert denser['control/thrust'][-1] > nominal['control/thrust'][-1]
    assert np.all(denser['state/dynamic_pressure'][1:] > nominal['state/dynamic_pressure'][1:])


def _rhs(model, x, u):
    return np.asarray(model.rhs(x, u), dtype=float).ravel()


def test_a_thrust_misalignment_turns_the_thrust_by_the_declared_angles(case1):
    """d_B = R_z(yaw) R_y(pitch) x_B exactly; the force follows it, the moment is the nominal's."""
    scenario, model, x0, u0 = case1
    truth = TruthModel.from_mapping({'thrust_misalignment': {'pitch_deg': 0.2,
                                                             'yaw_deg': -0.15}})
    truth_model = build_truth_model(truth, scenario.vehicle, scenario.atmosphere, model)
    assert model.thrust_direction_B is None
    pitch, yaw = math.radians(0.2), math.radians(-0.15)
    r_y = np.array([[math.cos(pitch), 0.0, math.sin(pitch)], [0.0, 1.0, 0.0],
                    [-math.sin(pitch), 0.0, math.cos(pitch)]])
    r_z = np.array([[math.cos(yaw), -math.sin(yaw), 0.0], [math.sin(yaw), math.cos(yaw), 0.0],
                    [0.0, 0.0, 1.0]])
    expected = r_z @ (r_y @ np.array([1.0, 0.0, 0.0]))
    np.testing.assert_array_equal(np.array(truth_model.thrust_direction_B), expected)
    assert expected[2] < 0.0 and expected[1] < 0.0  # pitch up (-z_B), yaw left (-y_B)
    # The thrust force in body axes: m (a(T) - a(0)) turned into body axes is T d_B.
    thrust = 20_000.0
    u, coasting = np.array([thrust, *u0[1:]]), np.array([0.0, *u0[1:]])
    dcm_be = np.asarray(dcm_from_quaternion(x0[6:10]), dtype=float)
    for flown, direction in ((model, np.array([1.0, 0.0, 0.0])), (truth_model, expected)):
        force_b = dcm_be @ (_rhs(flown, x0, u)[3:6] - _rhs(flown, x0, coasting)[3:6]) * x0[13]
        np.testing.assert_allclose(force_b, thrust * direction, rtol=0.0, atol=1e-6)
    # Through the c.g.: no thrust moment, so the attitude equations and the mass flow are the
    # nominal world's bit for bit (the mass flow is the commanded thrust's).
    np.testing.assert_array_equal(_rhs(truth_model, x0, u)[6:14], _rhs(model, x0, u)[6:14])
    r_e, v_e = x0[0:3], x0[3:6]
    moments = [rigid_body_loads(r_e, v_e, dcm_be, x0[13], u, model.aerodynamics,
                                model.atmosphere, thrust_direction_B=d)[1]
               for d in (None, truth_model.thrust_direction_B)]
    np.testing.assert_array_equal(moments[1], moments[0])
    with pytest.raises(ValueError, match='unit vector'):
        RigidBodyModel(model.mass_properties, model.propulsion, thrust_direction_B=(1.0, 0.1, 0))


def test_a_zero_thrust_misalignment_flies_the_nominal_world_bit_for_bit(case1):
    scenario, model, x0, u0 = case1
    zero = ['truth.thrust_misalignment.pitch_deg=0.0', 'truth.thrust_misalignment.yaw_deg=0.0']
    assert world_of(load_scenario('case1', zero), model) == (model, None)
    # With another error the truth is rebuilt, its thrust still exactly (T, 0, 0).
    u = np.array([20_000.0, *u0[1:]])
    rates = []
    for changes in (['truth.lift_scale=0.97'], ['truth.lift_scale=0.97', *zero],
                    ['truth.lift_scale=0.97', 'truth.thrust_misalignment.yaw_deg=0.1']):
        truth_model, _ = world_of(load_scenario('case1', changes), model)
        rates.append(_rhs(truth_model, x0, u))
    np.testing.assert_array_equal(rates[1], rates[0])
    assert not np.array_equal(rates[2][3:6], rates[0][3:6])
