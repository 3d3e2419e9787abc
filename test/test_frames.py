# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Frames, attitude and orbital elements: round trips, published values and identities."""

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.earth import attitude as att
from aeroassist_ros.core.earth import frames as fr
from aeroassist_ros.core.earth import orbits as orb
import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

EARTH = fr.Earth()
ROUND_TRIP = 1e-12


def _random_euler(rng, n=20):
    return [(rng.uniform(-math.pi, math.pi), rng.uniform(-1.5, 1.5),
             rng.uniform(-math.pi, math.pi)) for _ in range(n)]


def _close(a, b, tol=ROUND_TRIP, scale=1.0):
    np.testing.assert_allclose(np.asarray(a, dtype=float), np.asarray(b, dtype=float),
                               rtol=0.0, atol=tol * scale)


# -- Earth model -------------------------------------------------------------------------------

def test_earth_defaults_are_the_design_constants():
    assert EARTH.radius_m == 6_371_000.0
    assert EARTH.mu_m3_s2 == 3.986004418e14
    assert EARTH.rotation_rate_rad_s == 7.2921159e-5


def test_earth_rejects_out_of_range_values_naming_the_field():
    with pytest.raises(ConfigError, match='radius_m'):
        fr.Earth(radius_m=-1.0)
    with pytest.raises(ConfigError, match='mu_m3_s2'):
        fr.Earth.from_mapping({'mu_m3_s2': 'heavy'})


def test_earth_relative_speed_of_circular_equatorial_orbit_at_180_km_is_7322():
    """DESIGN.md 4.1 / the paper's V_i: about 7322 m/s."""
    speed = orb.earth_relative_circular_speed(180e3)
    assert abs(speed - 7322.0) < 1.0
    radius = EARTH.radius_m + 180e3
    assert speed == pytest.approx(math.sqrt(EARTH.mu_m3_s2 / radius)
                                  - EARTH.rotation_rate_rad_s * radius, rel=1e-15)


# -- ECI / ECEF --------------------------------------------------------------------------------

def test_ecef_axes_after_a_quarter_sidereal_day():
    """After a quarter turn of the Earth, x_ECEF points along y_ECI."""
    quarter = 0.5 * math.pi / EARTH.rotation_rate_rad_s
    _close(fr.position_ecef_to_eci(np.array([1.0, 0.0, 0.0]), quarter), [0.0, 1.0, 0.0])
    _close(fr.dcm_EI(quarter) @ fr.dcm_IE(quarter), np.eye(3))


def test_eci_ecef_round_trip_position_and_velocity(rng):
    earth = fr.Earth(greenwich_angle_at_epoch_rad=0.7)
    for _ in range(20):
        r_i = rng.normal(size=3) * 7e6
        v_i = rng.normal(size=3) * 7e3
        t = rng.uniform(-1e5, 1e5)
        r_e = fr.position_eci_to_ecef(r_i, t, earth)
        v_e = fr.velocity_eci_to_ecef(r_i, v_i, t, earth)
        _close(fr.position_ecef_to_eci(r_e, t, earth), r_i, scale=7e6)
        _close(fr.velocity_ecef_to_eci(r_e, v_e, t, earth), v_i, scale=7e3)


def test_earth_fixed_point_has_zero_ecef_velocity():
    r_e = np.array([4e6, 3e6, 2e6])
    t = 1234.5
    r_i = fr.position_ecef_to_eci(r_e, t)
    v_i = np.cross([0.0, 0.0, EARTH.rotation_rate_rad_s], r_i)
    _close(fr.velocity_eci_to_ecef(r_i, v_i, t), np.zeros(3), scale=1e3)


# -- position on the sphere and NED ------------------------------------------------------------

def test_geodetic_round_trip(rng):
    for _ in range(20):
        lat, lon = rng.uniform(-1.5, 1.5), rng.uniform(-math.pi, math.pi)
        alt = rng.uniform(0.0, 1e6)
        r_e = fr.geodetic_to_ecef(lat, lon, alt)
        lat2, lon2, alt2 = fr.ecef_to_geodetic(r_e)
        _close([lat2, lon2], [lat, lon])
        assert abs(alt2 - alt) < ROUND_TRIP * 7e6


def test_ned_axes_point_north_east_down():
    lat, lon = 0.4, -1.1
    c_ne = fr.dcm_NE(lat, lon)
    _close(c_ne @ c_ne.T, np.eye(3))
    assert np.linalg.det(c_ne) == pytest.approx(1.0, abs=1e-14)
    r_hat = fr.spherical_to_ecef(lat, lon, 1.0)
    _close(c_ne[2], -r_hat)
    # North is the direction of increasing latitude, East of increasing longitude.
    step = 1e-7
    _close(c_ne[0], (fr.spherical_to_ecef(lat + step, lon, 1.0) - r_hat) / step, tol=1e-6)
    east = (fr.spherical_to_ecef(lat, lon + step, 1.0) - r_hat) / (step * math.cos(lat))
    _close(c_ne[1], east, tol=1e-6)


# -- Euler angles and quaternions --------------------------------------------------------------

def test_euler_dcm_quaternion_round_trips(rng):
    for roll, pitch, yaw in _random_euler(rng):
        dcm = att.dcm_BN_from_euler(roll, pitch, yaw)
        _close(dcm @ dcm.T, np.eye(3))
        _close(att.euler_from_dcm_BN(dcm), [roll, pitch, yaw])
        quat = att.quaternion_from_euler(roll, pitch, yaw)
        _close(att.dcm_from_quaternion(quat), dcm)
        q2 = att.quaternion_from_dcm(dcm)
        _close(q2 * np.sign(q2[0]), quat * np.sign(quat[0]))
        _close(att.euler_from_quaternion(quat), [roll, pitch, yaw])


def test_euler_matrix_is_the_papers_L_BV():
    """Eq. (C3) written out element by element."""
    chi, theta, psi = 0.3, -0.2, 1.1
    c, s = math.cos, math.sin
    l_bv = np.array([
        [c(theta) * c(psi), c(theta) * s(psi), -s(theta)],
        [s(chi) * s(theta) * c(psi) - c(chi) * s(psi),
         s(chi) * s(theta) * s(psi) + c(chi) * c(psi), s(chi) * c(theta)],
        [c(chi) * s(theta) * c(psi) + s(chi) * s(psi),
         c(chi) * s(theta) * s(psi) - s(chi) * c(psi), c(chi) * c(theta)]])
    _close(att.dcm_BN_from_euler(chi, theta, psi), l_bv)


def test_quaternion_product_composes_rotations():
    qa = att.quaternion_from_euler(0.1, 0.2, 0.3)
    qb = att.quaternion_from_euler(-0.5, 0.4, 1.2)
    _close(att.dcm_from_quaternion(att.quaternion_multiply(qa, qb)),
           att.dcm_from_quaternion(qb) @ att.dcm_from_quaternion(qa))


def test_shepperd_handles_every_branch():
    for dcm in (np.eye(3), np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]),
                np.diag([-1.0, -1.0, 1.0])):
        _close(att.dcm_from_quaternion(att.quaternion_from_dcm(dcm)), dcm)


def test_euler_kinematics_agree_with_quaternion_kinematics():
    """Integrate C4's Euler-angle rates and the quaternion rates under the same body rates."""
    def rates(t):
        return np.array([0.3 * math.sin(0.7 * t), 0.2 + 0.1 * math.cos(1.3 * t), -0.15 * t])

    def euler_ode(t, e):
        return att.euler_rates(e[0], e[1], rates(t))

    def quat_ode(t, q):
        return att.quaternion_rates(q, rates(t))

    e0 = np.array([0.2, -0.3, 0.5])
    t_end = 4.0
    e = solve_ivp(euler_ode, (0, t_end), e0, method='DOP853', rtol=1e-12, atol=1e-13).y[:, -1]
    q = solve_ivp(quat_ode, (0, t_end), att.quaternion_from_euler(*e0), method='DOP853',
                  rtol=1e-12, atol=1e-13).y[:, -1]
    _close(att.dcm_from_quaternion(q), att.dcm_BN_from_euler(*e), tol=1e-9)
    assert np.linalg.norm(q) == pytest.approx(1.0, abs=1e-10)


def test_quaternion_normalization_term_pulls_back_to_unit_norm():
    q = 1.1 * att.quaternion_from_euler(0.1, 0.2, 0.3)
    omega = np.array([0.1, -0.2, 0.3])
    q_dot = att.quaternion_rates(q, omega, normalization_gain_1_s=2.0)
    assert q @ q_dot < 0.0
    unit = q / np.linalg.norm(q)
    _close(att.quaternion_rates(unit, omega, 2.0), att.quaternion_rates(unit, omega), tol=1e-15)


# -- velocity and wind angles ------------------------------------------------------------------

def test_velocity_and_flight_angle_round_trips(rng):
    for _ in range(20):
        speed = rng.uniform(10.0, 8e3)
        gamma, heading = rng.uniform(-1.4, 1.4), rng.uniform(-math.pi, math.pi)
        alpha, beta, bank = rng.uniform(-1.0, 1.0), rng.uniform(-0.5, 0.5), rng.uniform(-3, 3)
        v_n = att.velocity_ned(speed, gamma, heading)
        _close(att.speed_and_path_angles(v_n), [speed, gamma, heading], scale=speed)
        v_b = att.velocity_body(speed, alpha, beta)
        _close(att.aerodynamic_angles(v_b), [speed, alpha, beta], scale=speed)
        c_bn = att.dcm_BN_from_flight_angles(alpha, beta, gamma, heading, bank)
        _close(c_bn @ v_n, v_b, scale=speed)
        _close(att.flight_angles(c_bn, v_n), [speed, alpha, beta, gamma, heading, bank],
               scale=speed)


def test_heading_is_measured_from_east_toward_north():
    _close(att.velocity_ned(1.0, 0.0, 0.0), [0.0, 1.0, 0.0])
    _close(att.velocity_ned(1.0, 0.0, 0.5 * math.pi), [1.0, 0.0, 0.0])
    _close(att.velocity_ned(1.0, 0.5 * math.pi, 0.0), [0.0, 0.0, -1.0])


def test_positive_bank_is_right_wing_down_and_tilts_lift_south_when_eastbound():
    """Standard aerospace bank (Stevens & Lewis): sigma > 0 rolls the right wing down."""
    c_bn = att.dcm_BN_from_flight_angles(0.0, 0.0, 0.0, 0.0, math.radians(30.0))
    right_wing_n = c_bn[1]
    assert right_wing_n[2] > 0.0           # right wing has a Down component
    lift_n = -att.dcm_WN(0.0, 0.0, math.radians(30.0))[2]
    assert lift_n[0] < 0.0                 # lift has a South (negative North) component
    assert lift_n[2] < 0.0                 # and an Up component
    _close(lift_n, [-0.5, 0.0, -math.sqrt(3.0) / 2.0])


def test_ned_frame_rate_matches_finite_differences():
    """omega_NI_N (C7's vector) against the numerical derivative of dcm_NI along a path."""
    lat0, lon0, radius = 0.5, 0.2, 6.5e6
    v_n = np.array([3000.0, 6000.0, 0.0])
    lat_rate = v_n[0] / radius
    lon_rate = v_n[1] / (radius * math.cos(lat0))

    def dcm_ni(t):
        return fr.dcm_NE(lat0 + lat_rate * t, lon0 + lon_rate * t) @ fr.dcm_EI(t)

    h = 1e-3
    c_dot = (dcm_ni(h) - dcm_ni(-h)) / (2 * h)
    skew = -c_dot @ dcm_ni(0.0).T           # dC/dt = -[w x] C
    omega = np.array([skew[2, 1], skew[0, 2], skew[1, 0]])
    _close(omega, fr.omega_NI_N(lat0, radius, v_n), tol=1e-10)


def test_symbolic_and_numeric_frames_agree():
    lat, lon = ca.SX.sym('lat'), ca.SX.sym('lon')
    euler = ca.SX.sym('e', 3)
    f = ca.Function('f', [lat, lon, euler],
                    [ca.vec(fr.dcm_NE(lat, lon)),
                     ca.vec(att.dcm_BN_from_euler(euler[0], euler[1], euler[2])),
                     att.quaternion_from_euler(euler[0], euler[1], euler[2])])
    args = (0.3, -1.2, np.array([0.1, 0.2, -0.4]))
    out = f(*args)
    _close(np.asarray(out[0]).reshape(3, 3, order='F'), fr.dcm_NE(0.3, -1.2))
    _close(np.asarray(out[1]).reshape(3, 3, order='F'), att.dcm_BN_from_euler(*args[2]))
    _close(np.asarray(out[2]).ravel(), att.quaternion_from_euler(*args[2]))


# -- orbits ------------------------------------------------------------------------------------

def test_orbital_elements_of_vallado_example_2_5():
    """Vallado, Fundamentals of Astrodynamics and Applications, Example 2-5 (published values)."""
    mu = 398600.4418e9
    r = np.array([6524.834, 6862.875, 6448.296]) * 1e3
    v = np.array([4.901327, 5.533756, -1.976341]) * 1e3
    el = orb.orbital_elements(r, v, mu)
    assert el.kind == 'elliptical inclined'
    assert el.semi_latus_rectum_m == pytest.approx(11067.790e3, abs=10.0)
    assert el.semi_major_axis_m == pytest.approx(36127.343e3, abs=10.0)
    assert el.eccentricity == pytest.approx(0.832853, abs=1e-6)
    assert math.degrees(el.inclination_rad) == pytest.approx(87.870, abs=1e-3)
    assert math.degrees(el.raan_rad) == pytest.approx(227.898, abs=1e-3)
    assert math.degrees(el.argument_of_periapsis_rad) == pytest.approx(53.38, abs=1e-2)
    assert math.degrees(el.true_anomaly_rad) == pytest.approx(92.335, abs=1e-3)


@pytest.mark.parametrize('ecc, incl, kind', [
    (0.3, 0.9, 'elliptical inclined'), (0.3, 0.0, 'elliptical equatorial'),
    (0.3, math.pi, 'elliptical equatorial'), (0.0, 0.9, 'circular inclined'),
    (0.0, 0.0, 'circular equatorial'), (0.0, math.pi, 'circular equatorial'),
    (1.7, 0.5, 'hyperbolic inclined')])
def test_orbital_elements_round_trip(ecc, incl, kind):
    p = 8.0e6
    r, v = orb.state_from_orbital_elements(p, ecc, incl, 1.1, 2.0, 0.6)
    el = orb.orbital_elements(r, v)
    assert el.kind == kind
    r2, v2 = orb.state_from_orbital_elements(
        el.semi_latus_rectum_m, el.eccentricity, el.inclination_rad, el.raan_rad,
        el.argument_of_periapsis_rad, el.true_anomaly_rad)
    _close(r2, r, tol=1e-9, scale=1e7)
    _close(v2, v, tol=1e-9, scale=1e4)
    assert el.inclination_rad == pytest.approx(incl, abs=1e-12)


def test_inclination_identities(rng):
    """Relative inclination of a point at latitude N heading psi_v: cos i = cos N cos psi_v."""
    for _ in range(10):
        lat, lon = rng.uniform(-1.2, 1.2), rng.uniform(-3.0, 3.0)
        heading = rng.uniform(-math.pi, math.pi)
        r_e = fr.geodetic_to_ecef(lat, lon, 1e5)
        v_e = fr.dcm_NE(lat, lon).T @ att.velocity_ned(7e3, 0.0, heading)
        assert orb.inclination(r_e, v_e) == pytest.approx(
            math.acos(math.cos(lat) * math.cos(heading)), abs=1e-12)
        assert orb.plane_angle(np.array([0.0, 0.0, 1.0]), r_e, v_e) == pytest.approx(
            orb.inclination(r_e, v_e), abs=1e-12)


def test_orbital_elements_rejects_degenerate_state():
    with pytest.raises(ValueError, match='not parallel'):
        orb.orbital_elements([7e6, 0.0, 0.0], [1e3, 0.0, 0.0])


def test_kepler_period():
    a = 7.0e6
    assert orb.orbital_period(a) == pytest.approx(2 * math.pi * math.sqrt(a ** 3 / 3.986004418e14),
                                                  rel=1e-15)
