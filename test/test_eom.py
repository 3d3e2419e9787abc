# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Equations of motion: point mass (C8) and rigid body (C1-C7).

The models used here are small ones of the tests' own (an isothermal exponential atmosphere and
a Newtonian flat plate with linear control moments), written against ``xp`` like the real ones.
"""

import math

from aeroassist_ros.core.dynamics import (lift_drag_coefficients, paper_state_from_rigid_body,
                                          point_mass_rhs, point_mass_state,
                                          point_mass_state_from_rigid_body, PointMassModel,
                                          rigid_body_rhs, rigid_body_state_from_flight,
                                          rigid_body_state_from_paper, RigidBodyModel,
                                          RigidBodySettings)
from aeroassist_ros.core.earth import attitude as att
from aeroassist_ros.core.earth import frames as fr
from aeroassist_ros.core.earth import orbits as orb
from aeroassist_ros.core.models.interfaces import (AeroCoefficients, AerodynamicModel,
                                                   AtmosphereModel, AtmosphereProperties,
                                                   ControlDeflections)
from aeroassist_ros.core.models.vehicle_config import MassProperties, Propulsion
from aeroassist_ros.core.numerics.ops import ops_for
import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp


class ExponentialAtmosphere:
    """Isothermal exponential atmosphere (test model): rho = rho0 exp(-h / H)."""

    def __init__(self, rho0=1.225, scale_height_m=7200.0, temperature_K=200.0):
        self.rho0, self.scale_height_m, self.temperature_K = rho0, scale_height_m, temperature_K

    def properties(self, altitude_m):
        xp = ops_for(altitude_m)
        rho = self.rho0 * xp.exp(-altitude_m / self.scale_height_m)
        t = self.temperature_K + 0.0 * altitude_m
        gas = 287.05
        # Hard-sphere mean free path, lambda = m / (sqrt(2) pi d^2 rho), d = 3.65e-10 m.
        mfp = 4.81e-26 / (math.sqrt(2.0) * math.pi * 3.65e-10 ** 2 * rho)
        return AtmosphereProperties(rho, t, rho * gas * t, xp.sqrt(1.4 * gas * t), mfp, 1.4)


class FlatPlateAerodynamics:
    """
    Newtonian flat plate in the body x-y plane (test model) with linear control moments.

    C_Z = -2 sin(alpha)|sin(alpha)| - C_f-like C_X = -c_x0, C_Y = -c_yb beta; moments
    C_m = k * deflection about each axis plus a static pitch term -c_ma alpha.
    """

    reference_area_m2 = 26.62
    moment_reference_length_m = 8.62
    knudsen_reference_length_m = 8.62

    def __init__(self, c_x0=0.05, c_yb=0.5, c_ma=0.001, control_power=0.01):
        self.c_x0, self.c_yb, self.c_ma, self.k = c_x0, c_yb, c_ma, control_power

    def coefficients(self, alpha_rad, beta_rad, mach, knudsen,
                     controls=ControlDeflections(), freestream_temperature_K=200.0):
        xp = ops_for(alpha_rad, beta_rad, mach, controls.elevator_rad, controls.aileron_rad)
        sa = xp.sin(alpha_rad)
        zero = 0.0 * alpha_rad
        return AeroCoefficients(
            -self.c_x0 + zero, -self.c_yb * beta_rad, -2.0 * sa * xp.fabs(sa),
            self.k * controls.aileron_rad + zero,
            self.k * controls.elevator_rad - self.c_ma * alpha_rad,
            self.k * controls.rudder_rad + zero)

    def heat_rate_W_m2(self, density_kg_m3, speed_m_s, mach, knudsen,
                       freestream_temperature_K=200.0):
        return 0.5 * density_kg_m3 * speed_m_s ** 3 * 1e-3

    def wall_temperature_K(self, heat_rate_W_m2):
        return (heat_rate_W_m2 / (0.85 * 5.670374419e-8)) ** 0.25


ATMOSPHERE = ExponentialAtmosphere()
AERO = FlatPlateAerodynamics()
PROPULSION = Propulsion()
MASS = MassProperties()


def point_mass_model(atmosphere=ATMOSPHERE, earth=fr.DEFAULT_EARTH):
    return PointMassModel(PROPULSION, AERO if atmosphere else None, atmosphere, earth)


def rigid_body_model(atmosphere=ATMOSPHERE, earth=fr.DEFAULT_EARTH):
    return RigidBodyModel(MASS, PROPULSION, AERO if atmosphere else None, atmosphere, earth)


def sample_point_mass(rng):
    x = point_mass_state(rng.uniform(60e3, 120e3), rng.uniform(-1.0, 1.0),
                         rng.uniform(-3.0, 3.0), rng.uniform(6e3, 8e3), rng.uniform(-0.1, 0.1),
                         rng.uniform(-3.0, 3.0), rng.uniform(5e3, 8.5e3))
    u = np.array([rng.uniform(-0.6, 0.6), rng.uniform(-2.0, 2.0), rng.uniform(0.0, 89e3)])
    return x, u


def sample_rigid_body(rng):
    x = rigid_body_state_from_flight(
        rng.uniform(60e3, 120e3), rng.uniform(-1.0, 1.0), rng.uniform(-3.0, 3.0),
        rng.uniform(6e3, 8e3), rng.uniform(-0.1, 0.1), rng.uniform(-3.0, 3.0),
        rng.uniform(-0.6, 0.6), rng.uniform(-0.2, 0.2), rng.uniform(-2.0, 2.0),
        rng.uniform(5e3, 8.5e3), rng.normal(size=3) * 0.05)
    u = np.array([rng.uniform(0.0, 89e3), *rng.uniform(-0.3, 0.3, size=3)])
    return x, u


def test_models_satisfy_the_protocols():
    assert isinstance(ATMOSPHERE, AtmosphereModel)
    assert isinstance(AERO, AerodynamicModel)


# -- one source: numpy and CasADi --------------------------------------------------------------

@pytest.mark.parametrize('atmosphere', [ATMOSPHERE, None], ids=['air', 'vacuum'])
@pytest.mark.parametrize('kind', ['point_mass', 'rigid_body'])
def test_casadi_and_numpy_rhs_agree(kind, atmosphere, rng):
    model = point_mass_model(atmosphere) if kind == 'point_mass' else rigid_body_model(atmosphere)
    sample = sample_point_mass if kind == 'point_mass' else sample_rigid_body
    f = model.rhs_function()
    for _ in range(10):
        x, u = sample(rng)
        numeric = model.rhs(x, u)
        symbolic = f(x, u).full().ravel()
        scale = np.maximum(np.abs(numeric), 1e-300)
        assert np.all(np.abs(symbolic - numeric) <= 1e-12 * scale + 1e-300), (numeric, symbolic)
        y_num = model.output_vector(x)
        y_sym = model.outputs_function()(x).full().ravel()
        np.testing.assert_allclose(y_sym, y_num, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize('kind', ['point_mass', 'rigid_body'])
def test_casadi_jacobians_match_finite_differences(kind, rng):
    model = point_mass_model() if kind == 'point_mass' else rigid_body_model()
    sample = sample_point_mass if kind == 'point_mass' else sample_rigid_body
    jac = model.jacobian_function()
    for _ in range(3):
        x, u = sample(rng)
        _, a_exact, b_exact = (m.full() for m in jac(x, u))
        for arg, exact, size in ((0, a_exact, model.nx), (1, b_exact, model.nu)):
            fd = np.zeros_like(exact)
            for j in range(size):
                base = x if arg == 0 else u
                step = 1e-6 * max(abs(base[j]), 1e-2)
                plus, minus = base.copy(), base.copy()
                plus[j] += step
                minus[j] -= step
                args_p = (plus, u) if arg == 0 else (x, plus)
                args_m = (minus, u) if arg == 0 else (x, minus)
                fd[:, j] = (model.rhs(*args_p) - model.rhs(*args_m)) / (2 * step)
            col_scale = np.max(np.abs(exact), axis=0, keepdims=True) + 1e-12
            row_scale = np.max(np.abs(exact), axis=1, keepdims=True) + 1e-12
            err = np.abs(fd - exact) / np.minimum(col_scale, row_scale)
            assert np.max(err) < 1e-5, (arg, np.unravel_index(np.argmax(err), err.shape))


def test_free_functions_match_the_model_methods(rng):
    x, u = sample_point_mass(rng)
    np.testing.assert_array_equal(point_mass_rhs(x, u, PROPULSION, AERO, ATMOSPHERE),
                                  point_mass_model().rhs(x, u))
    x, u = sample_rigid_body(rng)
    np.testing.assert_array_equal(rigid_body_rhs(x, u, MASS, PROPULSION, AERO, ATMOSPHERE),
                                  rigid_body_model().rhs(x, u))


# -- point-mass equations ----------------------------------------------------------------------

def test_lift_and_drag_of_a_newtonian_flat_plate():
    """Newtonian plate without friction: C_L = 2 sin^2 a cos a, C_D = 2 sin^3 a."""
    plate = FlatPlateAerodynamics(c_x0=0.0)
    for alpha in (0.1, 0.4, 0.8):
        c_l, c_d = lift_drag_coefficients(plate.coefficients(alpha, 0.0, 20.0, 0.01), alpha)
        assert c_l == pytest.approx(2 * math.sin(alpha) ** 2 * math.cos(alpha), rel=1e-14)
        assert c_d == pytest.approx(2 * math.sin(alpha) ** 3, rel=1e-14)


def test_circular_equatorial_orbit_is_an_equilibrium_of_c8():
    """At V = sqrt(mu/r) - omega r, eastbound at the equator in vacuum: V, gamma, psi_v fixed."""
    model = point_mass_model(None)
    speed = orb.earth_relative_circular_speed(180e3)
    x = point_mass_state(180e3, 0.0, 0.3, speed, 0.0, 0.0, 8562.0)
    rates = model.rhs(x, [0.0, 0.0, 0.0])
    assert abs(rates[0]) < 1e-12 and abs(rates[1]) < 1e-16 and abs(rates[2]) < 1e-16
    assert rates[4] == pytest.approx(speed / x[5], rel=1e-15)


def test_point_mass_forces_have_the_right_signs():
    model = point_mass_model()
    x = point_mass_state(75e3, 0.0, 0.0, 7200.0, 0.0, 0.0, 8000.0)
    level = model.rhs(x, [0.3, 0.0, 0.0])
    banked = model.rhs(x, [0.3, 0.5, 0.0])
    thrust = model.rhs(x, [0.3, 0.0, 50e3])
    assert banked[2] < 0.0                         # sigma > 0 eastbound turns South
    assert banked[1] < level[1]                    # less vertical lift
    assert level[0] < 0.0                          # drag decelerates
    assert thrust[0] - level[0] == pytest.approx(50e3 * math.cos(0.3) / 8000.0, rel=1e-12)
    assert thrust[6] == pytest.approx(-50e3 / PROPULSION.exhaust_velocity_m_s, rel=1e-15)


def test_point_mass_agrees_with_rotating_frame_cartesian_integration():
    """
    C8 against the Cartesian equations in ECEF (Coriolis and centrifugal terms explicit).

    The c.g. is integrated with the rigid-body translational equations while the attitude is
    set kinematically from the same alpha, sigma (beta = 0) at every instant: the paths agree
    to integration accuracy, which checks each term of C8, the heading convention and the
    bank sign independently of the spherical formulation.
    """
    pm, rb = point_mass_model(), rigid_body_model()
    alpha, bank, thrust = 0.35, 0.8, 20e3
    flight = (75e3, 0.3, 0.1, 7200.0, 0.002, 0.4)

    def cartesian(t, y):
        lat, lon, radius = fr.ecef_to_spherical(y[:3])
        speed, gamma, heading = att.speed_and_path_angles(fr.dcm_NE(lat, lon) @ y[3:6])
        x = rigid_body_state_from_flight(radius - fr.DEFAULT_EARTH.radius_m, lat, lon, speed,
                                         gamma, heading, alpha, 0.0, bank, y[6])
        d = rb.rhs(x, [thrust, 0.0, 0.0, 0.0])
        return np.concatenate([d[:6], d[13:]])

    x6 = rigid_body_state_from_flight(*flight, alpha, 0.0, bank, 8000.0)
    t_end = 150.0
    y = solve_ivp(cartesian, (0, t_end), np.concatenate([x6[:6], x6[13:]]), method='DOP853',
                  rtol=1e-11, atol=1e-9).y[:, -1]
    x_pm = solve_ivp(lambda t, x: pm.rhs(x, [alpha, bank, thrust]), (0, t_end),
                     point_mass_state(*flight, 8000.0), method='DOP853', rtol=1e-11,
                     atol=1e-9).y[:, -1]
    x_cart = point_mass_state_from_rigid_body(np.concatenate([y[:6], [1, 0, 0, 0, 0, 0, 0],
                                                              y[6:]]))
    assert x_pm[2] < 0.4 - 0.05                    # the turn is real (toward the South)
    tolerance = np.array([1e-5, 1e-9, 1e-9, 1e-9, 1e-9])   # m/s, then rad
    assert np.all(np.abs(x_cart[:5] - x_pm[:5]) < tolerance), x_cart[:5] - x_pm[:5]
    assert abs(x_cart[5] - x_pm[5]) < 1e-3         # radius [m]
    assert abs(x_cart[6] - x_pm[6]) < 1e-9


def test_point_mass_rejects_atmosphere_without_aerodynamics():
    with pytest.raises(ValueError, match='aerodynamic model'):
        PointMassModel(PROPULSION, None, ATMOSPHERE)
    with pytest.raises(ValueError, match='aerodynamic model'):
        RigidBodyModel(MASS, PROPULSION, None, ATMOSPHERE)


def test_state_checks_name_the_problem():
    model = point_mass_model()
    with pytest.raises(ValueError, match='expected 7'):
        model.check_state(np.zeros(6))
    with pytest.raises(ValueError, match='mass'):
        model.check_state([7e3, 0, 0, 0, 0, 6.4e6, math.nan])
    with pytest.raises(ValueError, match='bank_angle'):
        model.check_control([0.1, math.inf, 0.0])


# -- rigid-body equations ----------------------------------------------------------------------

def test_paper_state_round_trip(rng):
    for _ in range(10):
        x, _ = sample_rigid_body(rng)
        paper = paper_state_from_rigid_body(x)
        x2 = rigid_body_state_from_paper(paper)
        np.testing.assert_allclose(x2[:3], x[:3], rtol=0, atol=1e-12 * 7e6)
        np.testing.assert_allclose(x2[3:6], x[3:6], rtol=0, atol=1e-12 * 8e3)
        np.testing.assert_allclose(x2[6:10] * np.sign(x2[6]), x[6:10] * np.sign(x[6]), rtol=0,
                                   atol=1e-12)
        np.testing.assert_allclose(x2[10:], x[10:], rtol=0, atol=1e-12)
        np.testing.assert_allclose(paper_state_from_rigid_body(x2), paper, rtol=1e-12,
                                   atol=1e-12)


def test_state_from_flight_gives_back_the_flight_variables():
    model = rigid_body_model()
    flight = {'altitude_m': 80e3, 'latitude_rad': 0.2, 'longitude_rad': -0.4,
              'speed_m_s': 7300.0, 'flight_path_rad': -0.02, 'heading_rad': 0.6,
              'alpha_rad': 0.3, 'beta_rad': 0.05, 'bank_rad': -0.7, 'mass_kg': 8000.0}
    rates = (0.01, -0.02, 0.03)
    x = model.state_from_flight(**flight, body_rates_rad_s=rates, rates_relative_to_ned=True)
    out = model.outputs(x)
    names = {'altitude_m': 'altitude', 'latitude_rad': 'latitude',
             'longitude_rad': 'longitude', 'speed_m_s': 'speed',
             'flight_path_rad': 'flight_path_angle', 'heading_rad': 'heading',
             'alpha_rad': 'angle_of_attack', 'beta_rad': 'sideslip', 'bank_rad': 'bank_angle',
             'mass_kg': 'mass'}
    for key, name in names.items():
        assert out[name] == pytest.approx(flight[key], rel=1e-12, abs=1e-12)
    for value, name in zip(rates, ('relative_roll_rate', 'relative_pitch_rate',
                                   'relative_yaw_rate')):
        assert out[name] == pytest.approx(value, abs=1e-15)
    # A body at rest in the local frame turns with it: inertial rates = frame rate.
    x0 = model.state_from_flight(**flight, rates_relative_to_ned=True)
    c_bn = att.dcm_BN_from_flight_angles(0.3, 0.05, -0.02, 0.6, -0.7)
    v_n = att.velocity_ned(7300.0, -0.02, 0.6)
    np.testing.assert_allclose(x0[10:13], c_bn @ fr.omega_NI_N(0.2, 6451e3, v_n), atol=1e-15)
    point_mass = point_mass_state_from_rigid_body(x)
    np.testing.assert_allclose(point_mass, point_mass_state(80e3, 0.2, -0.4, 7300.0, -0.02, 0.6,
                                                            8000.0), rtol=1e-12, atol=1e-12)


def test_rigid_body_and_point_mass_have_the_same_cg_acceleration(rng):
    """With beta = 0, no deflections and the attitude of (alpha, sigma), the c.g. rates agree."""
    aero = FlatPlateAerodynamics(c_yb=0.0)
    pm = PointMassModel(PROPULSION, aero, ATMOSPHERE)
    rb = RigidBodyModel(MASS, PROPULSION, aero, ATMOSPHERE)
    for _ in range(5):
        x_pm, u_pm = sample_point_mass(rng)
        x6 = rigid_body_state_from_flight(x_pm[5] - 6371e3, x_pm[3], x_pm[4], x_pm[0], x_pm[1],
                                          x_pm[2], u_pm[0], 0.0, u_pm[1], x_pm[6])
        d6 = rb.rhs(x6, [u_pm[2], 0.0, 0.0, 0.0])
        h = 1e-3    # tiny Euler step of the c.g. only, then the point-mass view of it
        x6_next = x6.copy()
        x6_next[:6] += h * d6[:6]
        x6_prev = x6.copy()
        x6_prev[:6] -= h * d6[:6]
        numeric = (point_mass_state_from_rigid_body(x6_next)
                   - point_mass_state_from_rigid_body(x6_prev)) / (2 * h)
        expected = pm.rhs(x_pm, u_pm)
        floor = np.array([1e-6, 1e-12, 1e-12, 1e-12, 1e-12, 1e-6])
        tolerance = 1e-6 * np.abs(expected[:6]) + floor
        assert np.all(np.abs(numeric[:6] - expected[:6]) < tolerance), numeric - expected
        assert d6[13] == pytest.approx(expected[6], rel=1e-15)


def test_eulers_equations_signs_and_gyroscopic_terms():
    """The paper's C4 prints -M_x; the correct form is p' = ((I_y - I_z) q r + M_x) / I_x."""
    model = rigid_body_model()
    x = model.state_from_flight(75e3, 0.0, 0.0, 7200.0, 0.0, 0.0, 0.3, 0.0, 0.0, 8000.0)
    d_aileron = model.rhs(x, [0.0, 0.0, 0.1, 0.0])[10:13] - model.rhs(x, [0.0] * 4)[10:13]
    qsl = (0.5 * ATMOSPHERE.properties(75e3).density_kg_m3 * 7200.0 ** 2
           * AERO.reference_area_m2 * AERO.moment_reference_length_m)
    assert d_aileron[0] == pytest.approx(qsl * AERO.k * 0.1 / MASS.inertia_xx_kg_m2, rel=1e-9)
    assert abs(d_aileron[1]) < 1e-15 and abs(d_aileron[2]) < 1e-15
    vacuum = rigid_body_model(None)
    x = vacuum.state_from_flight(400e3, 0.0, 0.0, 7e3, 0.0, 0.0, 0.0, 0.0, 0.0, 8000.0,
                                 (0.1, 0.2, 0.3))
    ix, iy, iz = MASS.inertia_xx_kg_m2, MASS.inertia_yy_kg_m2, MASS.inertia_zz_kg_m2
    np.testing.assert_allclose(vacuum.rhs(x, [0.0] * 4)[10:13],
                               [(iy - iz) * 0.06 / ix, (iz - ix) * 0.03 / iy,
                                (ix - iy) * 0.02 / iz], rtol=1e-14)


def test_torque_free_invariants_have_zero_rate(rng):
    """The rates of rotational energy and inertial angular momentum vanish without torque."""
    model = rigid_body_model(None)
    inertia = np.diag([MASS.inertia_xx_kg_m2, MASS.inertia_yy_kg_m2, MASS.inertia_zz_kg_m2])
    for _ in range(5):
        x, _ = sample_rigid_body(rng)
        x[10:13] = rng.normal(size=3)
        d = model.rhs(x, [0.0] * 4)
        omega, omega_dot = x[10:13], d[10:13]
        assert abs(omega @ inertia @ omega_dot) < 1e-12 * (omega @ inertia @ omega)
        # H_I = C_IB J w; dH_I/dt = C_IB (J w' + w x J w).
        h_rate = inertia @ omega_dot + np.cross(omega, inertia @ omega)
        assert np.linalg.norm(h_rate) < 1e-12 * np.linalg.norm(inertia @ omega)


def test_vacuum_thrust_accelerates_along_body_x():
    """No gravity, no rotation, no air: v' = T/m along body x, m' = -T/c."""
    earth = fr.Earth(mu_m3_s2=0.0, rotation_rate_rad_s=0.0)
    model = rigid_body_model(None, earth)
    x = model.state_from_flight(500e3, 0.3, 0.2, 100.0, 0.1, 0.4, 0.2, -0.1, 0.5, 6000.0)
    d = model.rhs(x, [60e3, 0.0, 0.0, 0.0])
    body_x_e = att.dcm_from_quaternion(x[6:10])[0]
    np.testing.assert_allclose(d[3:6], 60e3 / 6000.0 * body_x_e, rtol=1e-13, atol=1e-13)
    assert d[13] == pytest.approx(-60e3 / (400.0 * 9.80665), rel=1e-15)


def test_quaternion_normalization_gain_is_a_setting(rng):
    x, u = sample_rigid_body(rng)
    x[6:10] *= 1.01
    gain_off = RigidBodyModel(MASS, PROPULSION, AERO, ATMOSPHERE,
                              settings=RigidBodySettings(quaternion_normalization_gain_1_s=0.0))
    gain_on = rigid_body_model()
    q = x[6:10]
    assert abs(q @ gain_off.rhs(x, u)[6:10]) < 1e-14
    assert q @ gain_on.rhs(x, u)[6:10] < 0.0


@pytest.mark.parametrize('kind', ['point_mass', 'rigid_body'])
def test_buffered_evaluators_match_the_functions(kind, rng):
    model = point_mass_model() if kind == 'point_mass' else rigid_body_model()
    x, u = sample_point_mass(rng) if kind == 'point_mass' else sample_rigid_body(rng)
    np.testing.assert_array_equal(model.rhs_evaluator()(x, u), model.rhs_function()(x, u)
                                  .full().ravel())
    xdot, a, b = model.jacobian_evaluator()(x, u)
    expected = [m.full() for m in model.jacobian_function()(x, u)]
    np.testing.assert_array_equal(xdot, expected[0].ravel())
    np.testing.assert_array_equal(a, expected[1])     # sparse in CasADi, dense here
    np.testing.assert_array_equal(b, expected[2])
    first = model.rhs_evaluator()(x, u)
    model.rhs_evaluator()(x + 1.0, u)
    np.testing.assert_array_equal(first, model.rhs_evaluator()(x, u))   # results not aliased


def test_symbolic_rhs_builds_sx_functions_with_jacobians(rng):
    model = rigid_body_model()
    f = model.rhs_function()
    assert isinstance(f, ca.Function) and f.n_in() == 2 and f.size1_out(0) == 14
    assert f.is_a('SXFunction')
    assert model.rhs_function() is f                   # cached
    # CasADi's own Jacobian of the SX function is the derivative of the function's values.
    x, u = sample_rigid_body(rng)
    d_dx, d_du = (m.full() for m in f.jacobian()(x, u, f(x, u)))
    for exact, base, other in ((d_dx, x, u), (d_du, u, x)):
        steps = 1e-6 * np.maximum(np.abs(base), 1e-2)
        columns = []
        for j, step in enumerate(steps):
            shift = np.eye(base.size)[j] * step
            args = [(base + shift, other), (base - shift, other)]
            if base is u:
                args = [(other, base + shift), (other, base - shift)]
            columns.append((f(*args[0]).full() - f(*args[1]).full()).ravel() / (2 * step))
        scale = np.max(np.abs(exact), axis=0, keepdims=True) + 1e-12
        assert np.max(np.abs(np.column_stack(columns) - exact) / scale) < 1e-5
