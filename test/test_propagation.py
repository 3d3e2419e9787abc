# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Propagation: Kepler orbits, the rocket equation, rigid-body invariants, events, controls."""

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.dynamics import (point_mass_state, point_mass_state_from_rigid_body,
                                          PointMassModel, RigidBodyModel)
from aeroassist_ros.core.dynamics.common import flight_condition
from aeroassist_ros.core.dynamics.propagation import (altitude_crossing, apoapsis, custom_event,
                                                      discrete_step_function, Event, mass_below,
                                                      periapsis, PiecewiseConstantControls,
                                                      propagate, PropagatorConfig)
from aeroassist_ros.core.earth import attitude as att
from aeroassist_ros.core.earth import frames as fr
from aeroassist_ros.core.earth import orbits as orb
from aeroassist_ros.core.models.vehicle_config import MassProperties, Propulsion
import casadi as ca
import numpy as np
import pytest
from test_eom import ExponentialAtmosphere, FlatPlateAerodynamics

EARTH = fr.DEFAULT_EARTH
MU = EARTH.mu_m3_s2
PROPULSION = Propulsion()
MASS = MassProperties()
ATMOSPHERE = ExponentialAtmosphere()
AERO = FlatPlateAerodynamics()
C = PROPULSION.exhaust_velocity_m_s


def kepler_state(r0, v0, dt):
    """Analytic two-body propagation by Kepler's equation (elliptic orbit)."""
    el = orb.orbital_elements(r0, v0, MU)
    e = el.eccentricity
    half_nu = el.true_anomaly_rad / 2.0
    ecc_anomaly0 = 2.0 * math.atan(math.sqrt((1 - e) / (1 + e)) * math.tan(half_nu))
    mean = ecc_anomaly0 - e * math.sin(ecc_anomaly0) + math.sqrt(
        MU / el.semi_major_axis_m ** 3) * dt
    ecc_anomaly = mean
    for _ in range(50):
        ecc_anomaly -= (ecc_anomaly - e * math.sin(ecc_anomaly) - mean) / (
            1 - e * math.cos(ecc_anomaly))
    nu = 2.0 * math.atan(math.sqrt((1 + e) / (1 - e)) * math.tan(ecc_anomaly / 2))
    return orb.state_from_orbital_elements(el.semi_latus_rectum_m, e, el.inclination_rad,
                                           el.raan_rad, el.argument_of_periapsis_rad, nu, MU)


def inertial_state(model, t, x):
    """Inertial position and velocity (ECI) of a state of either model at time t."""
    if isinstance(model, PointMassModel):
        r_e, v_e = model.position_velocity_E(x)
    else:
        r_e, v_e = x[:3], x[3:6]
    return fr.position_ecef_to_eci(r_e, t), fr.velocity_ecef_to_eci(r_e, v_e, t)


def orbit_start(model, a=7.0e6, e=0.1, incl=0.5, nu=0.3):
    """Return the initial state of ``model`` on a given inertial orbit at t = 0."""
    r_i, v_i = orb.state_from_orbital_elements(a * (1 - e * e), e, incl, 0.3, 0.7, nu)
    r_e, v_e = fr.position_eci_to_ecef(r_i, 0.0), fr.velocity_eci_to_ecef(r_i, v_i, 0.0)
    lat, lon, radius = fr.ecef_to_spherical(r_e)
    speed, gamma, heading = att.speed_and_path_angles(fr.dcm_NE(lat, lon) @ v_e)
    if isinstance(model, PointMassModel):
        return point_mass_state(radius - EARTH.radius_m, lat, lon, speed, gamma, heading,
                                8000.0), (r_i, v_i)
    x = model.state_from_flight(radius - EARTH.radius_m, lat, lon, speed, gamma, heading, 0.1,
                                0.0, 0.2, 8000.0)
    return x, (r_i, v_i)


# -- two-body motion in vacuum ----------------------------------------------------------------

@pytest.mark.parametrize('kind', ['point_mass', 'rigid_body'])
def test_kepler_orbit_invariants_period_and_apses(kind):
    """
    Vacuum, rotating Earth, inclined ellipse (a = 7000 km, e = 0.1), three revolutions.

    Tolerances stated for rtol = 1e-12: energy and angular momentum constant to 1e-9, the
    period between periapses 2 pi sqrt(a^3/mu) and apoapsis-to-periapsis half of it to 1e-10,
    and the final state within 1 cm and 10 um/s of the analytic Kepler solution.
    """
    orbits = 3
    model = (PointMassModel(PROPULSION) if kind == 'point_mass'
             else RigidBodyModel(MASS, PROPULSION))
    a = 7.0e6
    period = 2.0 * math.pi * math.sqrt(a ** 3 / MU)
    x0, (r0, v0) = orbit_start(model, a)
    u = np.zeros(model.nu)
    result = propagate(model, x0, (0.0, orbits * period), u, events=[apoapsis(), periapsis()],
                       config=PropagatorConfig(relative_tolerance=1e-12,
                                               absolute_tolerance=1e-10))
    assert result.success and result.terminated_by is None

    energy0 = orb.specific_energy(r0, v0)
    h0 = np.cross(r0, v0)
    for t, x in zip(result.t, result.states):
        r, v = inertial_state(model, t, x)
        assert abs(orb.specific_energy(r, v) / energy0 - 1.0) < 1e-9
        assert np.linalg.norm(np.cross(r, v) - h0) < 1e-9 * np.linalg.norm(h0)

    peri = result.events['periapsis'].t
    apo = result.events['apoapsis'].t
    assert len(peri) == orbits and len(apo) == orbits
    np.testing.assert_allclose(np.diff(peri), period, rtol=1e-10)
    np.testing.assert_allclose(peri - apo, period / 2.0, rtol=1e-10)

    r_exact, v_exact = kepler_state(r0, v0, result.t[-1])
    r, v = inertial_state(model, result.t[-1], result.final_state)
    assert np.linalg.norm(r - r_exact) < 1e-2            # m
    assert np.linalg.norm(v - v_exact) < 1e-5            # m/s
    assert result['delta_i'][-1] == pytest.approx(0.5, abs=1e-9)   # i, inertial plane


@pytest.mark.parametrize('kind', ['point_mass', 'rigid_body'])
def test_circular_equatorial_orbit_at_180_km(kind):
    """V = 7322.66 m/s relative, eastbound at the equator: altitude and V stay fixed."""
    model = (PointMassModel(PROPULSION) if kind == 'point_mass'
             else RigidBodyModel(MASS, PROPULSION))
    speed = orb.earth_relative_circular_speed(180e3)
    assert abs(speed - 7322.0) < 1.0
    if kind == 'point_mass':
        x0 = point_mass_state(180e3, 0.0, 0.0, speed, 0.0, 0.0, 8562.0)
    else:
        x0 = model.state_from_flight(180e3, 0.0, 0.0, speed, 0.0, 0.0, 0.0, 0.0, 0.0, 8562.0,
                                     rates_relative_to_ned=True)
    radius = EARTH.radius_m + 180e3
    period = 2.0 * math.pi * math.sqrt(radius ** 3 / MU)
    result = propagate(model, x0, (0.0, period), np.zeros(model.nu),
                       config=PropagatorConfig(output_step_s=60.0))
    assert np.max(np.abs(result['altitude'] - 180e3)) < 1e-3
    assert np.max(np.abs(result['V'] - speed)) < 1e-6
    assert np.max(np.abs(result['latitude'])) < 1e-12
    # One inertial revolution: the longitude has moved by 2 pi - omega T.
    lon_change = 2 * math.pi - EARTH.rotation_rate_rad_s * period
    assert np.unwrap(result['longitude'])[-1] == pytest.approx(lon_change, abs=1e-9)
    if kind == 'rigid_body':   # attitude held in the local frame: alpha, beta, sigma stay 0
        assert np.max(np.abs(result['alpha'])) < 1e-7
        assert np.max(np.abs(result['pitch'])) < 1e-7


# -- variable mass ----------------------------------------------------------------------------

def test_vacuum_burn_matches_the_rocket_equation_rigid_body():
    """No gravity, rotating frame: the inertial delta-v is c ln(m0/m1) along the body x axis."""
    earth = fr.Earth(mu_m3_s2=0.0)
    model = RigidBodyModel(MASS, PROPULSION, earth=earth)
    x0 = model.state_from_flight(300e3, 0.4, 1.0, 2000.0, 0.3, 0.8, 0.1, 0.05, 0.4, 8562.0)
    x0[10:13] = 0.0                      # no inertial rotation: fixed thrust direction
    thrust = 89e3
    result = propagate(model, x0, (0.0, 120.0), [thrust, 0.0, 0.0, 0.0])
    m1 = result.final_state[13]
    assert m1 == pytest.approx(8562.0 - thrust * 120.0 / C, rel=1e-12)
    _, v0 = inertial_state(model, 0.0, x0)
    _, v1 = inertial_state(model, 120.0, result.final_state)
    body_x_i = fr.dcm_IE(0.0) @ att.dcm_from_quaternion(x0[6:10])[0]
    np.testing.assert_allclose(v1 - v0, C * math.log(8562.0 / m1) * body_x_i, rtol=0,
                               atol=1e-8 * C)


def test_vacuum_burn_matches_the_rocket_equation_point_mass_with_switches():
    """Piecewise-constant thrust (on between 10 s and 70 s): delta-V = c ln(m0/m1)."""
    earth = fr.Earth(mu_m3_s2=0.0, rotation_rate_rad_s=0.0)
    model = PointMassModel(PROPULSION, earth=earth)
    x0 = point_mass_state(300e3, 0.2, 0.3, 1000.0, 0.1, 0.5, 8562.0)
    table = PiecewiseConstantControls([0.0, 10.0, 70.0], [[0.0, 0.0, 0.0], [0.0, 0.0, 89e3],
                                                          [0.0, 0.0, 0.0]])
    result = propagate(model, x0, (0.0, 100.0), table)
    m1 = result.final_state[6]
    assert m1 == pytest.approx(8562.0 - 89e3 * 60.0 / C, rel=1e-12)
    assert result.final_state[0] - 1000.0 == pytest.approx(C * math.log(8562.0 / m1), rel=1e-10)
    assert 10.0 in result.t and 70.0 in result.t
    thrust = result['thrust']
    assert np.all(thrust[result.t < 10.0] == 0.0) and np.all(thrust[result.t >= 70.0] == 0.0)
    assert np.all(thrust[(result.t >= 10.0) & (result.t < 70.0)] == 89e3)


def test_burn_stops_when_the_propellant_is_gone():
    model = PointMassModel(PROPULSION, earth=fr.Earth(mu_m3_s2=0.0, rotation_rate_rad_s=0.0))
    x0 = point_mass_state(300e3, 0.0, 0.0, 1000.0, 0.0, 0.0, MASS.mass_kg)
    result = propagate(model, x0, (0.0, 1e4), [0.0, 0.0, 89e3],
                       events=[mass_below(MASS.dry_mass_kg)])
    assert result.terminated_by == 'mass_below'
    assert result.t[-1] == pytest.approx((MASS.mass_kg - MASS.dry_mass_kg) * C / 89e3,
                                         rel=1e-10)
    assert result['m'][-1] == pytest.approx(MASS.dry_mass_kg, rel=1e-12)


# -- rigid-body rotation ----------------------------------------------------------------------

def test_torque_free_tumbling_conserves_energy_and_inertial_angular_momentum():
    """Spin near the intermediate axis (unstable): invariants hold, the body tumbles."""
    model = RigidBodyModel(MASS, PROPULSION)
    x0 = model.state_from_flight(400e3, 0.1, 0.2, 7600.0, 0.0, 0.3, 0.0, 0.0, 0.0, 8000.0,
                                 (0.01, 0.3, 0.01))
    result = propagate(model, x0, (0.0, 120.0), np.zeros(4), config=PropagatorConfig(
        output_step_s=1.0, relative_tolerance=1e-12, absolute_tolerance=1e-12))
    inertia = np.diag([MASS.inertia_xx_kg_m2, MASS.inertia_yy_kg_m2, MASS.inertia_zz_kg_m2])
    energy, momentum = [], []
    for t, x in zip(result.t, result.states):
        omega = x[10:13]
        energy.append(0.5 * omega @ inertia @ omega)
        c_ib = fr.dcm_IE(t) @ att.dcm_from_quaternion(x[6:10]).T
        momentum.append(c_ib @ inertia @ omega)
    energy, momentum = np.array(energy), np.array(momentum)
    assert np.max(np.abs(energy / energy[0] - 1.0)) < 1e-9
    assert np.max(np.linalg.norm(momentum - momentum[0], axis=1)) < 1e-9 * np.linalg.norm(
        momentum[0])
    assert np.min(result['q']) < 0.0          # the pitch rate reversed: it tumbled
    assert np.max(np.abs(np.linalg.norm(result.states[:, 6:10], axis=1) - 1.0)) < 1e-9


# -- point mass against the 6-DOF -------------------------------------------------------------

def test_point_mass_and_rigid_body_agree_when_the_attitude_follows_alpha_sigma():
    """
    The 6-DOF attitude is driven through the control moments by a stiff servo to alpha, sigma.

    The deflections come from a PD law on the attitude error (natural frequency 20 rad/s) with
    the moment needed converted by the test model's known control power; the c.g. path then
    matches the point-mass C8 solution under the same alpha, sigma, T.
    """
    alpha, bank, thrust = 0.35, 0.8, 20e3
    pm = PointMassModel(PROPULSION, AERO, ATMOSPHERE)
    rb = RigidBodyModel(MASS, PROPULSION, AERO, ATMOSPHERE)
    inertia = np.array([MASS.inertia_xx_kg_m2, MASS.inertia_yy_kg_m2, MASS.inertia_zz_kg_m2])
    wn = 20.0
    kp, kd = wn * wn, 1.8 * wn

    def servo(t, x):
        lat, lon, radius = fr.ecef_to_spherical(x[:3])
        c_ne = fr.dcm_NE(lat, lon)
        v_n = c_ne @ x[3:6]
        speed, gamma, heading = att.speed_and_path_angles(v_n)
        c_bn = att.dcm_from_quaternion(x[6:10]) @ c_ne.T
        error = c_bn @ att.dcm_BN_from_flight_angles(alpha, 0.0, gamma, heading, bank).T
        phi = 0.5 * np.array([error[1, 2] - error[2, 1], error[2, 0] - error[0, 2],
                              error[0, 1] - error[1, 0]])
        omega = x[10:13]
        omega_ref = c_bn @ fr.omega_NI_N(lat, radius, v_n)
        gyroscopic = np.cross(omega, inertia * omega)
        moment = inertia * (-kp * phi - kd * (omega - omega_ref)) + gyroscopic
        cond = flight_condition(ATMOSPHERE, AERO, radius - EARTH.radius_m, speed)
        qsl = cond.dynamic_pressure_Pa * AERO.reference_area_m2 * AERO.moment_reference_length_m
        coefficient = moment / qsl + np.array([0.0, AERO.c_ma * alpha, 0.0])
        return [thrust, coefficient[1] / AERO.k, coefficient[0] / AERO.k, coefficient[2] / AERO.k]

    flight = (75e3, 0.3, 0.1, 7200.0, 0.002, 0.4)
    x6 = rb.state_from_flight(*flight, alpha, 0.0, bank, 8000.0, rates_relative_to_ned=True)
    config = PropagatorConfig(output_step_s=1.0)
    six = propagate(rb, x6, (0.0, 100.0), servo, config=config)
    three = propagate(pm, point_mass_state(*flight, 8000.0), (0.0, 100.0), [alpha, bank, thrust],
                      config=config)
    assert np.max(np.abs(six['alpha'] - alpha)) < 1e-4
    assert np.max(np.abs(six['sigma'] - bank)) < 1e-5
    assert np.max(np.abs(six['beta'])) < 1e-4
    assert three['psi_v'][-1] < 0.4 - 0.05 and three['h'][-1] - 75e3 > 1e3   # a real manoeuvre
    diff = {name: np.max(np.abs(six[name] - three[name]))
            for name in ('V', 'gamma', 'psi_v', 'N', 'E', 'altitude', 'm')}
    assert diff['V'] < 0.05 and diff['altitude'] < 2.0 and diff['m'] < 1e-9, diff
    assert max(diff[n] for n in ('gamma', 'psi_v', 'N', 'E')) < 1e-5, diff
    pm_states = np.array([point_mass_state_from_rigid_body(x) for x in six.states])
    np.testing.assert_allclose(pm_states[:, 0], six['V'], rtol=1e-14)


# -- events, sampling, options ----------------------------------------------------------------

def test_altitude_event_matches_keplers_time_of_flight():
    """Deorbit from 180 km: the descending 120 km crossing at the Kepler time from apoapsis."""
    model = PointMassModel(PROPULSION)
    r_a = EARTH.radius_m + 180e3
    v_a = math.sqrt(MU / r_a) - 60.0                 # inertial speed after a 60 m/s burn
    x0 = point_mass_state(180e3, 0.0, 0.0, v_a - EARTH.rotation_rate_rad_s * r_a, 0.0, 0.0,
                          8000.0)
    a = 1.0 / (2.0 / r_a - v_a * v_a / MU)
    e = r_a / a - 1.0
    r = EARTH.radius_m + 120e3
    ecc_anomaly = 2.0 * math.pi - math.acos((1.0 - r / a) / e)
    t_cross = (ecc_anomaly - e * math.sin(ecc_anomaly) - math.pi) / math.sqrt(MU / a ** 3)
    result = propagate(model, x0, (0.0, 1e4), np.zeros(3),
                       events=[altitude_crossing(120e3, direction=-1), periapsis()])
    assert result.terminated_by == 'altitude_120000_m'
    assert result.t[-1] == pytest.approx(t_cross, abs=1e-4)    # 1e-4 s, about 1 cm
    assert result['h'][-1] == pytest.approx(120e3, abs=1e-6)
    assert result.events['periapsis'].t.size == 0


def test_climbing_altitude_event_and_apoapsis_of_an_ascent():
    model = RigidBodyModel(MASS, PROPULSION)
    r_p = EARTH.radius_m + 100e3
    v_p = math.sqrt(MU / r_p) + 30.0
    x0 = model.state_from_flight(100e3, 0.0, 0.0, v_p - EARTH.rotation_rate_rad_s * r_p, 0.0,
                                 0.0, 0.0, 0.0, 0.0, 8000.0, rates_relative_to_ned=True)
    a = 1.0 / (2.0 / r_p - v_p * v_p / MU)
    period = 2.0 * math.pi * math.sqrt(a ** 3 / MU)
    result = propagate(model, x0, (0.0, period), np.zeros(4),
                       events=[altitude_crossing(150e3, direction=1, terminal=False),
                               apoapsis(terminal=True)])
    assert result.terminated_by == 'apoapsis'
    assert result.t[-1] == pytest.approx(period / 2.0, rel=1e-9)
    assert result['altitude'][-1] == pytest.approx(a * (2.0 - r_p / a) - EARTH.radius_m,
                                                   abs=1e-3)
    up = result.events['altitude_150000_m']
    assert up.t.size == 1 and 0.0 < up.t[0] < period / 2.0
    assert model.altitude(up.states[0]) == pytest.approx(150e3, abs=1e-6)


def test_output_sampling_and_lookup_by_paper_symbol():
    model = PointMassModel(PROPULSION, AERO, ATMOSPHERE)
    x0 = point_mass_state(80e3, 0.0, 0.0, 7300.0, 0.0, 0.0, 8000.0)
    result = propagate(model, x0, (0.0, 25.0), [0.2, 0.0, 0.0],
                       config=PropagatorConfig(output_step_s=10.0))
    np.testing.assert_array_equal(result.t, [0.0, 10.0, 20.0, 25.0])
    assert result['V'] is result.outputs['speed']
    np.testing.assert_array_equal(result['alpha'], 0.2)
    assert set(result.outputs) >= {'dynamic_pressure', 'mach', 'knudsen', 'inclination_change'}
    with pytest.raises(KeyError, match='not an output'):
        result['nonsense']
    sampled = propagate(model, x0, (0.0, 25.0), [0.2, 0.0, 0.0], t_eval=[0.0, 5.0, 12.5])
    np.testing.assert_array_equal(sampled.t, [0.0, 5.0, 12.5, 25.0])
    np.testing.assert_allclose(sampled.states[-1], result.states[-1], rtol=1e-12)


@pytest.mark.parametrize('method', ['Radau', 'LSODA'])
def test_implicit_methods_with_the_casadi_jacobian_agree_with_dop853(method):
    model = RigidBodyModel(MASS, PROPULSION, AERO, ATMOSPHERE)
    x0 = model.state_from_flight(75e3, 0.1, 0.0, 7200.0, 0.0, 0.2, 0.3, 0.0, 0.1, 8000.0,
                                 rates_relative_to_ned=True)
    u = [10e3, 0.0, 0.0, 0.0]
    ref = propagate(model, x0, (0.0, 20.0), u)
    other = propagate(model, x0, (0.0, 20.0), u, config=PropagatorConfig(
        method=method, relative_tolerance=1e-9, absolute_tolerance=1e-9))
    assert other.success
    np.testing.assert_allclose(other.final_state, ref.final_state, rtol=1e-6, atol=1e-6)


def test_numpy_and_casadi_right_hand_sides_give_the_same_trajectory():
    model = PointMassModel(PROPULSION, AERO, ATMOSPHERE)
    x0 = point_mass_state(78e3, 0.1, 0.2, 7300.0, -0.001, 0.3, 8000.0)

    def law(t, x):
        return [0.3, 0.2 * math.sin(0.05 * t), 1e4]

    slow = custom_event('slow', lambda t, x: x[0] - 7000.0)
    a = propagate(model, x0, (0.0, 60.0), law, events=[slow])
    b = propagate(model, x0, (0.0, 60.0), law, config=PropagatorConfig(rhs='numpy'))
    np.testing.assert_allclose(a.final_state, b.final_state, rtol=1e-11)
    np.testing.assert_allclose(a['bank_angle'], [0.2 * math.sin(0.05 * t) for t in a.t])
    assert a.terminated_by is None


def test_rk4_step_function_converges_at_fourth_order_and_has_jacobians():
    model = PointMassModel(PROPULSION, AERO, ATMOSPHERE)
    x0 = point_mass_state(75e3, 0.1, 0.2, 7200.0, 0.01, 0.3, 8000.0)
    u = np.array([0.4, 0.6, 3e4])
    dt = 20.0
    exact = propagate(model, x0, (0.0, dt), u, config=PropagatorConfig(
        relative_tolerance=1e-13, absolute_tolerance=1e-12)).final_state
    errors = []
    for substeps in (1, 2):
        step = discrete_step_function(model, dt, substeps)
        errors.append(np.abs(step(x0, u).full().ravel() - exact)[:6] / np.array(
            [1e3, 1.0, 1.0, 1.0, 1.0, 1e6]))
    ratio = np.max(errors[0]) / np.max(errors[1])
    assert 12.0 < ratio < 20.0                      # 2^4 = 16
    step = discrete_step_function(model, 0.5)
    x_sym, u_sym = ca.SX.sym('x', 7), ca.SX.sym('u', 3)
    a_matrix = ca.Function('a', [x_sym, u_sym], [ca.jacobian(step(x_sym, u_sym), x_sym)])
    exact_a = a_matrix(x0, u).full()
    scale_x = np.maximum(np.abs(x0), 1e-2)
    h = 1e-6 * scale_x
    fd = np.column_stack([(step(x0 + h[j] * np.eye(7)[j], u).full().ravel()
                           - step(x0 - h[j] * np.eye(7)[j], u).full().ravel()) / (2 * h[j])
                          for j in range(7)])
    # Compare d(x_next_i)/d(x_j) scaled by x_j / x_next_i: round-off is then ~1e-10.
    scale_next = np.maximum(np.abs(step(x0, u).full().ravel()), 1.0)[:, None]
    assert np.max(np.abs(fd - exact_a) * scale_x[None, :] / scale_next) < 1e-7
    # The step function's own Jacobian (as IPOPT's shooting constraints use it) in u as well.
    exact_b = step.jacobian()(x0, u, step(x0, u))[1].full()
    scale_u = np.maximum(np.abs(u), 1e-2)
    h = 1e-6 * scale_u
    fd_b = np.column_stack([(step(x0, u + h[j] * np.eye(3)[j]).full().ravel()
                             - step(x0, u - h[j] * np.eye(3)[j]).full().ravel()) / (2 * h[j])
                            for j in range(3)])
    assert np.max(np.abs(fd_b - exact_b) * scale_u[None, :] / scale_next) < 1e-7
    assert np.max(np.abs(exact_b[:, 2])) > 0.0      # thrust moves the state within the step


# -- bad input ---------------------------------------------------------------------------------

def test_bad_input_is_reported_clearly():
    model = PointMassModel(PROPULSION)
    x0 = point_mass_state(180e3, 0.0, 0.0, 7322.0, 0.0, 0.0, 8000.0)
    with pytest.raises(ValueError, match='t_end > t_start'):
        propagate(model, x0, (10.0, 0.0), np.zeros(3))
    with pytest.raises(ValueError, match='control has 4 elements'):
        propagate(model, x0, (0.0, 1.0), np.zeros(4))
    with pytest.raises(ValueError, match='control has 2 elements'):
        propagate(model, x0, (0.0, 1.0), lambda t, x: [0.0, 0.0])
    with pytest.raises(ValueError, match='not finite in speed'):
        propagate(model, np.r_[math.nan, x0[1:]], (0.0, 1.0), np.zeros(3))
    with pytest.raises(ValueError, match='unique'):
        propagate(model, x0, (0.0, 1.0), np.zeros(3), events=[apoapsis(), apoapsis()])
    with pytest.raises(ValueError, match='strictly increasing'):
        PiecewiseConstantControls([0.0, 0.0], np.zeros((2, 3)))
    with pytest.raises(ValueError, match='columns'):
        propagate(model, x0, (0.0, 1.0), PiecewiseConstantControls([0.0], [[0.0, 1.0]]))
    with pytest.raises(ValueError, match='direction'):
        Event('x', lambda m, t, x: 0.0, direction=2)
    with pytest.raises(ConfigError, match='method'):
        PropagatorConfig(method='Euler')
    with pytest.raises(ConfigError, match='relative_tolerance'):
        PropagatorConfig(relative_tolerance=0.5)
    with pytest.raises(ValueError, match='step_s'):
        discrete_step_function(model, 0.0)
