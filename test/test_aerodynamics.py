# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Aerodynamics: surface coefficients, bridging, Table 1, corrections, surfaces, heating.

Free-molecular and continuum surface coefficients, the bridge, Table 1, the Kn/M correction,
control surfaces, the out-of-table policy, heating, and numeric/symbolic agreement.

References checked: kinetic-theory flux integrals of a drifting Maxwellian (numerical quadrature,
independent of the closed forms), the free-molecular sphere drag of Schaaf & Chambre (1958) /
Bird (1994), NACA Report 1135 (Rayleigh pitot), Anderson (C_p,max -> 1.839), the printed
Table 1 of the paper, the Sutton-Graves law, the Stefan-Boltzmann radiative equilibrium and the
US Standard Atmosphere 1976 (ussa1976 package) for the Knudsen calibration.
"""

import math

from aeroassist_ros.core.models.aero import heating, rarefied
from aeroassist_ros.core.models.aero.panels import (build_reference_geometry, FlowCondition,
                                                    panel_loads, wind_direction_B)
from aeroassist_ros.core.models.aero.table import load_table
from aeroassist_ros.core.models.interfaces import (AeroCoefficients, AerodynamicModel,
                                                   ControlDeflections)
from aeroassist_ros.core.models.vehicle import load_vehicle
from aeroassist_ros.core.numerics.ops import CA, NP
import casadi as ca
import numpy as np
import pytest
from scipy import integrate

DEG = math.pi / 180.0
#: Table 1's condition of the default vehicle (DESIGN.md 4.4: M = 21, the Knudsen number of
#: 80 km with the vehicle's Knudsen length, US76 temperature at 80 km).
_TABLE = load_vehicle().config.aerodynamics
REF = {'mach': _TABLE.table_mach, 'knudsen': _TABLE.table_knudsen,
       'freestream_temperature_K': _TABLE.table_freestream_temperature_K}

# Table 1 exactly as printed in the paper (C_mx x 10, C_my x 10^3, C_mz x 10^3), beta = 0, 5, 10.
PRINTED_ALPHA = [-45, -35, -25, -15, -10, -5, 0, 5, 10, 15, 25, 35, 45]
PRINTED = {
    'C_X': """-0.103 -0.103 -0.103 -0.097 -0.097 -0.098 -0.087 -0.087 -0.088 -0.074 -0.075 -0.076
              -0.067 -0.068 -0.069 -0.060 -0.061 -0.063 -0.055 -0.056 -0.058 -0.051 -0.052 -0.053
              -0.048 -0.049 -0.051 -0.047 -0.048 -0.049 -0.048 -0.048 -0.049 -0.050 -0.050 -0.051
              -0.052 -0.052 -0.053""",
    'C_mx': """0.000 0.114 -0.161 0.000 0.226 0.181 0.000 0.348 0.518 0.000 0.471 0.813
               0.000 0.521 0.894 0.000 0.566 0.844 0.000 0.529 0.537 0.000 0.166 -0.170
               0.000 -0.535 -1.267 0.000 -1.358 -2.685 0.000 -2.877 -5.686 0.000 -4.153 -8.348
               0.000 -5.213 -10.570""",
    'C_Y': """0.000 -0.072 -0.142 0.000 -0.063 -0.126 0.000 -0.053 -0.106 0.000 -0.042 -0.083
              0.000 -0.036 -0.072 0.000 -0.030 -0.063 0.000 -0.027 -0.056 0.000 -0.024 -0.052
              0.000 -0.024 -0.050 0.000 -0.025 -0.050 0.000 -0.027 -0.054 0.000 -0.030 -0.060
              0.000 -0.033 -0.066""",
    'C_my': """1.091 1.087 1.077 0.690 0.689 0.687 0.356 0.358 0.364 0.134 0.138 0.148
               0.077 0.081 0.090 0.057 0.059 0.063 0.065 0.064 0.059 0.079 0.072 0.057
               0.066 0.057 0.034 0.019 0.010 -0.014 -0.177 -0.184 -0.203 -0.485 -0.488 -0.499
               -0.863 -0.863 -0.865""",
    'C_Z': """0.638 0.637 0.633 0.454 0.454 0.454 0.284 0.285 0.289 0.147 0.149 0.156
              0.096 0.099 0.106 0.058 0.060 0.066 0.028 0.029 0.033 -0.007 -0.006 -0.004
              -0.055 -0.055 -0.054 -0.119 -0.118 -0.117 -0.289 -0.288 -0.285 -0.504 -0.501 -0.494
              -0.741 -0.737 -0.724""",
    'C_mz': """0.000 5.124 10.200 0.000 3.715 7.475 0.000 2.194 4.557 0.000 0.640 1.606
               0.000 -0.103 0.249 0.000 -0.687 -0.641 0.000 -0.882 -0.733 0.000 -0.475 -0.010
               0.000 0.491 1.433 0.000 1.665 3.410 0.000 3.927 7.727 0.000 5.910 11.620
               0.000 7.594 14.960""",
}
PRINT_SCALE = {'C_X': 1.0, 'C_Y': 1.0, 'C_Z': 1.0, 'C_mx': 10.0, 'C_my': 1e3, 'C_mz': 1e3}
ORDER = ('C_X', 'C_Y', 'C_Z', 'C_mx', 'C_my', 'C_mz')
ODD = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])


def printed_table() -> np.ndarray:
    """Return the true coefficients (13, 3, 6) of the printed (scaled) Table 1."""
    out = np.empty((13, 3, 6))
    for k, name in enumerate(ORDER):
        values = np.array(PRINTED[name].split(), dtype=float).reshape(13, 3)
        out[:, :, k] = values / PRINT_SCALE[name]
    return out


@pytest.fixture(scope='module')
def model():
    return load_vehicle().aerodynamics


def coefficient_vector(model, alpha, beta, mach=REF['mach'], knudsen=REF['knudsen'],
                       controls=(0.0, 0.0, 0.0),
                       temperature=REF['freestream_temperature_K']) -> np.ndarray:
    return np.array(model.coefficients(alpha, beta, mach, knudsen, ControlDeflections(*controls),
                                       temperature))


# -- kinetic theory by quadrature (independent of the closed forms) ------------------------------

def maxwellian_fluxes(eta, s, tau, sigma_n, sigma_t, alpha_e, gamma=1.4):
    """
    Pressure, shear and heat-flux coefficients from flux integrals of a drifting Maxwellian.

    Units with 2 R T_inf = 1 and rho = 1, so V = s and q = s^2 / 2. Incident fluxes are
    integrals over the normal velocity u > 0 toward the wall of the 1-D Gaussian with mean
    s sin(eta); the tangential drift s cos(eta) and thermal spread add in closed form. Reflection:
    Maxwell's model (a fraction sigma specular, the rest re-emitted diffusely at T_w), the
    re-emitted half-range Maxwellian at T_w also integrated numerically.
    """
    un, ut = s * math.sin(eta), s * math.cos(eta)

    def gauss(u, mean, spread):
        return math.exp(-((u - mean) / spread) ** 2) / (math.sqrt(math.pi) * spread)

    def moment(k, mean=un, spread=1.0):
        upper = max(mean, 0.0) + 14.0 * spread
        peak = [mean] if 0.0 < mean < upper else None
        return integrate.quad(lambda u: u ** k * gauss(u, mean, spread), 0.0, upper,
                              points=peak, epsabs=1e-14, epsrel=1e-12, limit=200)[0]

    number = moment(1)
    normal_momentum = moment(2)
    tangential_momentum = ut * number
    rt = 0.5  # R T_inf
    translational_in = 0.5 * moment(3) + 0.5 * (ut ** 2 + 2 * rt) * number
    internal_per_molecule = (5 - 3 * gamma) / (2 * (gamma - 1)) * rt
    spread_w = math.sqrt(tau)  # thermal speed sqrt(2 R T_w)
    emitted_number = moment(1, 0.0, spread_w)
    emitted_momentum = number * moment(2, 0.0, spread_w) / emitted_number
    emitted_translational = number * (0.5 * moment(3, 0.0, spread_w) / emitted_number
                                      + 0.5 * 2 * rt * tau)
    pressure = (2 - sigma_n) * normal_momentum + sigma_n * emitted_momentum
    shear = sigma_t * tangential_momentum
    heat = alpha_e * (translational_in - emitted_translational) + alpha_e * (
        internal_per_molecule * number * (1 - tau))
    q = 0.5 * s * s
    return pressure / q, shear / q, heat / (q * s)


@pytest.mark.parametrize('eta_deg, s, tau, sigma_n, sigma_t, alpha_e', [
    (90.0, 17.57, 5.0, 1.0, 1.0, 1.0),
    (30.0, 17.57, 5.0, 1.0, 1.0, 1.0),
    (10.0, 3.0, 2.0, 0.8, 0.9, 0.7),
    (0.0, 2.0, 1.0, 1.0, 1.0, 1.0),
    (-20.0, 1.5, 3.0, 0.6, 0.9, 0.9),
    (60.0, 0.5, 1.0, 0.0, 0.0, 1.0),
])
def test_free_molecular_coefficients_match_kinetic_theory(eta_deg, s, tau, sigma_n, sigma_t,
                                                          alpha_e):
    cp, ct, ch = maxwellian_fluxes(eta_deg * DEG, s, tau, sigma_n, sigma_t, alpha_e)
    eta = eta_deg * DEG
    assert rarefied.fm_pressure_coefficient(eta, s, tau, sigma_n) == pytest.approx(cp, rel=1e-8)
    assert rarefied.fm_shear_coefficient(eta, s, sigma_t) == pytest.approx(
        ct, rel=1e-8, abs=1e-14)
    assert rarefied.fm_heat_transfer_coefficient(eta, s, tau, 1.4, alpha_e) == pytest.approx(
        ch, rel=1e-8, abs=1e-14)


def test_free_molecular_closed_form_limits():
    s = 20.0
    # Specular reflection at normal incidence: C_p = (2 s^2 + 1)(1 + erf s)/s^2 + ... -> 4.
    assert rarefied.fm_pressure_coefficient(math.pi / 2, s, 5.0, 0.0) == pytest.approx(
        4.0 + 2.0 / s ** 2, rel=1e-14)
    # Diffuse, large speed ratio: C_p -> 2 sin^2 eta + sqrt(pi tau) sin(eta) / s + 1/s^2.
    eta, tau = 30.0 * DEG, 5.0
    expected = 2 * math.sin(eta) ** 2 + math.sqrt(math.pi * tau) * math.sin(eta) / s + 1 / s ** 2
    assert rarefied.fm_pressure_coefficient(eta, s, tau, 1.0) == pytest.approx(expected,
                                                                               rel=1e-14)
    # Shear -> 2 sigma_t sin(eta) cos(eta); at grazing incidence sigma_t / (sqrt(pi) s).
    assert rarefied.fm_shear_coefficient(eta, s, 0.8) == pytest.approx(0.8 * math.sin(2 * eta),
                                                                       rel=1e-12)
    assert rarefied.fm_shear_coefficient(0.0, s, 1.0) == pytest.approx(
        1 / (math.sqrt(math.pi) * s))
    # Heat transfer at normal incidence tends to the energy accommodation coefficient.
    for alpha_e in (1.0, 0.6):
        assert rarefied.fm_heat_transfer_coefficient(math.pi / 2, 1e3, 1.0, 1.4, alpha_e) == \
            pytest.approx(alpha_e, rel=1e-5)
    # A gas at rest exerts its static pressure rho R T whatever the accommodation (tau = 1).
    for sigma_n in (0.0, 0.5, 1.0):
        s_small = 1e-4
        cp = rarefied.fm_pressure_coefficient(0.3, s_small, 1.0, sigma_n)
        assert cp * s_small ** 2 == pytest.approx(1.0, rel=1e-3)


def sphere_drag_published(s, tau):
    """Free-molecular sphere drag, diffuse re-emission (Schaaf & Chambre 1958; Bird 1994)."""
    return (math.exp(-s * s) * (2 * s * s + 1) / (math.sqrt(math.pi) * s ** 3)
            + math.erf(s) * (4 * s ** 4 + 4 * s * s - 1) / (2 * s ** 4)
            + 2 * math.sqrt(math.pi) / (3 * s) * math.sqrt(tau))


@pytest.mark.parametrize('s, tau', [(0.5, 1.0), (1.0, 1.0), (3.0, 2.0), (10.0, 5.0),
                                    (17.57, 5.03)])
def test_local_coefficients_integrate_to_the_published_sphere_drag(s, tau):
    """Integrating C_p and C_t of the flat element over a sphere gives its published C_D."""
    def integrand(theta):
        eta = math.pi / 2 - theta  # theta from the stagnation point; sin(eta) = cos(theta)
        cp = rarefied.fm_pressure_coefficient(eta, s, tau, 1.0)
        ct = rarefied.fm_shear_coefficient(eta, s, 1.0)
        return 2.0 * (cp * math.cos(theta) + ct * math.sin(theta)) * math.sin(theta)
    drag = integrate.quad(integrand, 0.0, math.pi, epsabs=1e-13, epsrel=1e-11, limit=200)[0]
    assert drag == pytest.approx(sphere_drag_published(s, tau), rel=1e-9)
    if s > 10:  # hypersonic limit: 2 plus the re-emission term
        assert drag == pytest.approx(2.0 + 2 * math.sqrt(math.pi * tau) / (3 * s), abs=0.02)


def test_modified_newtonian_and_rayleigh_pitot_published_values():
    # NACA Report 1135 tables: p02/p1 = 5.640 at M = 2, 129.2 at M = 10 (gamma = 1.4).
    assert rarefied.rayleigh_pitot_pressure_ratio(2.0) == pytest.approx(5.640, abs=5e-4)
    assert rarefied.rayleigh_pitot_pressure_ratio(10.0) == pytest.approx(129.2, abs=0.05)
    # Anderson (2006): C_p,max -> 1.839 for gamma = 1.4 as M -> infinity; (gamma + 3)/(gamma + 1)
    # is the strong-shock limit of the pitot formula's leading factor.
    assert rarefied.stagnation_pressure_coefficient(1e5) == pytest.approx(1.839, abs=5e-4)
    cp_max = rarefied.stagnation_pressure_coefficient(21.0)
    assert 1.83 < cp_max < 1.839
    assert rarefied.continuum_pressure_coefficient(30 * DEG, cp_max) == pytest.approx(
        cp_max * 0.25)
    assert rarefied.continuum_pressure_coefficient(-30 * DEG, cp_max) == 0.0


def test_bridge_limits_and_reference_weight():
    fm, c = 2.3, 0.4
    assert rarefied.bridge(fm, c, 0.0) == c
    assert rarefied.bridge(fm, c, 200.0) == pytest.approx(fm, abs=1e-40)
    assert rarefied.bridging_weight(0.07) == pytest.approx(math.exp(-0.07 / math.sqrt(2)))
    kn = np.array([0.0, 0.01, 0.1, 1.0, 10.0])
    weights = rarefied.bridging_weight(kn)
    assert np.all(np.diff(weights) < 0) and weights[0] == 1.0


@pytest.mark.parametrize('kn', [0.05, 0.3, 1.0, 3.0])
def test_panel_model_at_intermediate_knudsen_follows_the_papers_bridge(model, kn):
    """
    Between the limits the vehicle's panel coefficients are the paper's bridge of its limits.

    Each panel's pressure and shear coefficients are bridged, and the vehicle's coefficients
    are linear in them: so the whole vector at Kn must be C_FM + (C_c - C_FM) exp(-Kn / sqrt 2),
    with C_FM the free-molecular limit (Kn = 1e3) and C_c the continuum one (Kn = 0), both
    checked against first principles in the test below. The weight is typed here from the
    paper's formula (DESIGN.md 4.5), not taken from the source: a wrong exponent fails here.
    """
    alpha, beta, mach, temperature = 25 * DEG, 3 * DEG, 21.0, 198.64
    deflections = ControlDeflections(5 * DEG, 2 * DEG, -3 * DEG)

    def at(knudsen):
        return np.array(model.panel_coefficients(alpha, beta, mach, knudsen, deflections,
                                                 temperature))
    free_molecular, continuum = at(1e3), at(0.0)
    weight = math.exp(-kn / math.sqrt(2.0))
    expected = free_molecular + (continuum - free_molecular) * weight
    assert np.max(np.abs(free_molecular - continuum)) > 0.05  # the limits differ
    np.testing.assert_allclose(at(kn), expected, rtol=1e-10, atol=1e-12)


def test_panel_model_limits_of_the_bridge(model):
    """At Kn = 0 the panels carry Newtonian pressure only; at Kn -> infinity free-molecular."""
    alpha, beta = 25 * DEG, 3 * DEG
    v_hat = wind_direction_B(NP, alpha, beta)
    for kn, expect in ((0.0, 'continuum'), (1e3, 'free-molecular')):
        c = np.array(model.panel_coefficients(alpha, beta, 21.0, kn, ControlDeflections(),
                                              198.64))
        s = rarefied.speed_ratio(21.0)
        force = np.zeros(3)
        for panel in model.geometry.panels(NP):
            for face in ((1.0, -1.0) if panel.two_sided else (1.0,)):
                n = face * np.array(panel.normal_B)
                sin_eta = float(n @ v_hat)
                if expect == 'continuum':
                    cp = rarefied.stagnation_pressure_coefficient(21.0) * max(sin_eta, 0) ** 2
                    ct = 0.0
                else:
                    cp = rarefied.fm_pressure_coefficient(math.asin(sin_eta), s,
                                                          1000.0 / 198.64, 1.0)
                    ct = rarefied.fm_shear_per_cos(sin_eta, s, 1.0)
                force += panel.area_m2 * (-cp * n + ct * (sin_eta * n - np.array(v_hat)))
        assert c[:3] == pytest.approx(force / model.reference_area_m2, rel=1e-12, abs=1e-15)


# -- reference geometry --------------------------------------------------------------------------

def test_reference_geometry_is_closed_and_sized(model):
    geometry = model.geometry
    closed = [p for p in geometry.body if not p.two_sided]
    vector_area = sum(p.area_m2 * np.array(p.normal_B) for p in closed)
    assert np.allclose(vector_area, 0.0, atol=1e-12)  # a closed surface
    bottom = next(p for p in geometry.body if p.name == 'bottom')
    assert bottom.area_m2 == pytest.approx(26.62)
    assert bottom.normal_B == pytest.approx((0.0, 0.0, 1.0))
    for surface in (geometry.elevator, geometry.rudder):
        assert surface.area_m2 == pytest.approx(0.08 * 26.62)
    assert geometry.aileron_right.area_m2 + geometry.aileron_left.area_m2 == pytest.approx(
        0.08 * 26.62)
    # Hinges at the base, aft of the c.g.; ailerons mirror images; rudder above the c.g.
    for surface in (geometry.elevator, geometry.aileron_right, geometry.rudder):
        assert surface.hinge_mid_B[0] == pytest.approx(5.45 - 8.62)
    assert geometry.aileron_left.hinge_mid_B[1] == -geometry.aileron_right.hinge_mid_B[1]
    assert geometry.rudder.hinge_mid_B[2] < 0.0
    for panel in model.geometry.panels(NP, 0.1, -0.2, 0.3):
        assert np.linalg.norm(panel.normal_B) == pytest.approx(1.0)


def test_reference_geometry_rejects_impossible_planform():
    with pytest.raises(ValueError, match='L b / 2 <= S <= L b'):
        build_reference_geometry(length_m=8.62, span_m=4.23, area_m2=40.0, nose_height_m=0.3,
                                 base_height_m=1.6, cg_from_nose_m=5.0, cg_above_bottom_m=0.4,
                                 fin_area_m2=2.0, elevator=(2.0, 1.0), aileron=(1.0, 1.0),
                                 rudder=(2.0, 1.0))


# -- Table 1 -------------------------------------------------------------------------------------

def test_data_file_holds_the_printed_table_as_true_values():
    table = load_table()
    assert np.degrees(table.alpha_grid_rad) == pytest.approx(PRINTED_ALPHA)
    assert np.degrees(table.beta_grid_rad) == pytest.approx([-10, -5, 0, 5, 10])
    printed = printed_table()
    assert table.values[:, 2:, :] == pytest.approx(printed, abs=1e-15)
    assert table.values[:, 1, :] == pytest.approx(printed[:, 1, :] * ODD, abs=1e-15)
    assert table.values[:, 0, :] == pytest.approx(printed[:, 2, :] * ODD, abs=1e-15)


def test_table_reproduced_exactly_at_every_grid_point(model):
    """
    All 6 coefficients at 13 x 5 points (beta mirrored), spline and model at Table 1's condition.

    The C_mx column is read with the vehicle's configured scale (README: Table 1 rolling moment).
    """
    factor = load_vehicle().config.aerodynamics.table_rolling_moment_factor
    printed = printed_table() * np.array([1.0, 1.0, 1.0, factor, 1.0, 1.0])
    for i, alpha in enumerate(PRINTED_ALPHA):
        for j, beta in enumerate((0, 5, 10)):
            for sign in (1, -1):
                expected = printed[i, j] * (ODD if sign < 0 else 1.0)
                a, b = alpha * DEG, sign * beta * DEG
                assert model.table(a, b) == pytest.approx(expected, abs=1e-13)
                assert coefficient_vector(model, a, b) == pytest.approx(expected, abs=1e-13)


def test_beta_symmetry_inside_and_outside_the_table(model):
    rng = np.random.default_rng(1)
    for _ in range(20):
        alpha = rng.uniform(-70, 80) * DEG
        beta = rng.uniform(-25, 25) * DEG
        de, da, dr = rng.uniform(-20, 20, 3) * DEG
        mach, kn = rng.uniform(15, 30), rng.uniform(0.0, 1.0)
        plus = coefficient_vector(model, alpha, beta, mach, kn, (de, da, dr), 210.0)
        minus = coefficient_vector(model, alpha, -beta, mach, kn, (de, -da, -dr), 210.0)
        assert minus == pytest.approx(ODD * plus, abs=1e-13)
    spline = model.table(0.3, 0.1), model.table(0.3, -0.1)
    assert spline[1] == pytest.approx(ODD * spline[0], abs=1e-15)


def test_lift_to_drag_of_table_1_at_its_grid_points(model):
    printed = printed_table()
    ld = []
    for i, alpha in enumerate(PRINTED_ALPHA):
        a = alpha * DEG
        cx, cz = printed[i, 0, 0], printed[i, 0, 2]
        lift, drag = -cz * math.cos(a) + cx * math.sin(a), -cx * math.cos(a) - cz * math.sin(a)
        ld.append(lift / drag)
        assert model.lift_to_drag(a, **REF) == pytest.approx(lift / drag, rel=1e-12)
    best = int(np.argmax(ld))
    assert PRINTED_ALPHA[best] == 25 and round(ld[best], 2) == 1.46


def test_interpolated_maximum_lift_to_drag_at_the_table_condition(model):
    """
    Between grid points the smooth interpolation peaks above the best grid value (1.459 at 25 deg).

    Checked through invariants (a stationary maximum, above every grid value and a dense scan,
    in (15, 25) deg, not unphysically high) and against three independent interpolants of the
    printed beta = 0 columns (scipy's not-a-knot cubic spline, PCHIP, Akima): the maximum lies
    within their spread, widened by 0.3 % and 0.3 deg (what a cubic interpolant of this grid can
    claim; a wrong axis, sign or scale of C_X or C_Z moves it by far more).
    """
    ld_max, alpha_star = model.max_lift_to_drag(**REF)
    assert 1.459 < ld_max < 1.6
    assert 15 * DEG < alpha_star < 25 * DEG
    scan = np.radians(np.linspace(0, 45, 901))
    assert ld_max >= model.lift_to_drag(scan, **REF).max() - 1e-12
    h = 1e-5
    slope = (model.lift_to_drag(alpha_star + h, **REF)
             - model.lift_to_drag(alpha_star - h, **REF)) / (2 * h)
    assert abs(slope) < 1e-6
    from scipy.interpolate import Akima1DInterpolator, CubicSpline, PchipInterpolator
    printed = printed_table()
    grid = np.radians(PRINTED_ALPHA)
    dense = np.radians(np.linspace(0.0, 45.0, 4501))
    maxima, arguments = [], []
    for kind in (CubicSpline, PchipInterpolator, Akima1DInterpolator):
        cx, cz = kind(grid, printed[:, 0, 0])(dense), kind(grid, printed[:, 0, 2])(dense)
        ratio = ((-cz * np.cos(dense) + cx * np.sin(dense))
                 / (-cx * np.cos(dense) - cz * np.sin(dense)))
        maxima.append(ratio.max())
        arguments.append(math.degrees(dense[np.argmax(ratio)]))
    assert min(maxima) * 0.997 < ld_max < max(maxima) * 1.003
    assert min(arguments) - 0.3 < math.degrees(alpha_star) < max(arguments) + 0.3


# -- Kn / Mach correction ------------------------------------------------------------------------

def test_correction_is_the_panel_model_difference_and_vanishes_at_the_reference(model):
    rng = np.random.default_rng(2)
    for _ in range(10):
        a, b = rng.uniform(-40, 40) * DEG, rng.uniform(-9, 9) * DEG
        mach, kn, t = rng.uniform(10, 30), rng.uniform(0.0, 2.0), rng.uniform(180, 260)
        total = coefficient_vector(model, a, b, mach, kn, temperature=t)
        at_ref = coefficient_vector(model, a, b)
        panel = np.array(model.panel_coefficients(a, b, mach, kn, ControlDeflections(), t))
        panel_ref = np.array(model.panel_coefficients(a, b, REF['mach'], REF['knudsen'],
                                                      ControlDeflections(),
                                                      REF['freestream_temperature_K']))
        assert total - at_ref == pytest.approx(panel - panel_ref, abs=1e-13)


def test_more_rarefied_flow_gives_lower_lift_to_drag(model):
    knudsen = [0.0, 0.01, 0.07, 0.2, 0.5, 2.0]
    best = [model.max_lift_to_drag(21.0, kn, 198.64)[0] for kn in knudsen]
    assert np.all(np.diff(best) < 0)
    drag = [model.wind_coefficients(20 * DEG, 0.0, 21.0, kn, freestream_temperature_K=198.64).C_D
            for kn in knudsen]
    assert np.all(np.diff(drag) > 0)
    # The free-molecular limit of a diffusely reflecting lifting body has a small L/D.
    assert model.max_lift_to_drag(21.0, 50.0, 198.64)[0] < 0.3
    # The Mach effect is small in hypersonic flow (Mach independence).
    assert model.max_lift_to_drag(26.0, 0.07, 198.64)[0] == pytest.approx(best[2], rel=0.02)


def test_knudsen_number_is_the_papers_and_table_1_sits_at_80_km(model):
    """Kn = lambda / L, L the overall length (Fig. 1: 8.62 m); Table 1's condition is 80 km."""
    ussa1976 = pytest.importorskip('ussa1976')
    mean_free_path = float(ussa1976.compute(z=np.array([80e3]))['mfp'].values[0])
    assert model.knudsen_reference_length_m == 8.62
    assert model.knudsen_number(mean_free_path) == pytest.approx(mean_free_path / 8.62)
    assert REF['knudsen'] == pytest.approx(mean_free_path / 8.62, rel=1e-3)
    # The rarefied variant keeps the first calibration: Kn(80 km) = 0.07 as Table 1's header.
    rarefied = load_vehicle('reference_spacecraft_rarefied').aerodynamics
    assert rarefied.knudsen_number(mean_free_path) == pytest.approx(0.07, rel=1e-4)
    assert rarefied.config.aerodynamics.table_knudsen == 0.07


# -- control surfaces ----------------------------------------------------------------------------

@pytest.mark.parametrize('beta_deg', [0.0, 5.0])
@pytest.mark.parametrize('alpha_deg', [0.0, 5.0, 10.0, 20.0, 30.0, 45.0])
def test_control_derivatives_have_the_stevens_lewis_signs(model, alpha_deg, beta_deg):
    f = model.coefficient_function()
    x = [ca.SX.sym(n) for n in ('a', 'b', 'm', 'k', 'de', 'da', 'dr', 't')]
    jac = ca.Function('j', x, [ca.jacobian(f(*x), ca.vertcat(*x[4:7]))])
    d = np.array(jac(alpha_deg * DEG, beta_deg * DEG, 21.0, 0.07, 0.0, 0.0, 0.0, 198.64))
    assert d[4, 0] < 0.0  # dC_my / d delta_e: trailing edge down pitches nose down
    assert d[3, 1] < 0.0  # dC_mx / d delta_a: right trailing edge down rolls left
    assert d[5, 2] < 0.0  # dC_mz / d delta_r: trailing edge left yaws nose left
    # The same signs for finite deflections of +-10 deg.
    base = coefficient_vector(model, alpha_deg * DEG, beta_deg * DEG)
    for k, index in ((0, 4), (1, 3), (2, 5)):
        controls = [0.0, 0.0, 0.0]
        controls[k] = 10 * DEG
        up = coefficient_vector(model, alpha_deg * DEG, beta_deg * DEG, controls=controls)
        controls[k] = -10 * DEG
        down = coefficient_vector(model, alpha_deg * DEG, beta_deg * DEG, controls=controls)
        assert up[index] < base[index] < down[index]


def test_control_increments_vanish_at_zero_deflection_and_follow_the_panel_model(model):
    a, b, mach, kn, t = 18 * DEG, 2 * DEG, 24.0, 0.2, 205.0
    controls = ControlDeflections(8 * DEG, -5 * DEG, 12 * DEG)
    total = coefficient_vector(model, a, b, mach, kn, controls, t)
    clean = coefficient_vector(model, a, b, mach, kn, (0.0, 0.0, 0.0), t)
    increment = np.array(model.panel_coefficients(a, b, mach, kn, controls, t)) - np.array(
        model.panel_coefficients(a, b, mach, kn, ControlDeflections(), t))
    assert total - clean == pytest.approx(increment, abs=1e-14)


# -- outside the table ---------------------------------------------------------------------------

@pytest.mark.parametrize('edge', ['alpha_high', 'alpha_low', 'beta'])
def test_extension_beyond_the_table_is_continuous_with_continuous_slope(model, edge):
    f = model.coefficient_function()
    x = [ca.SX.sym(n) for n in ('a', 'b', 'm', 'k', 'de', 'da', 'dr', 't')]
    grad = ca.Function('g', x, [ca.jacobian(f(*x), ca.vertcat(x[0], x[1]))])
    point = {'alpha_high': (45 * DEG, 3 * DEG, 0), 'alpha_low': (-45 * DEG, 3 * DEG, 0),
             'beta': (20 * DEG, 10 * DEG, 1)}[edge]
    eps = 1e-9
    inside, outside = list(point[:2]), list(point[:2])
    sign = -1.0 if edge == 'alpha_low' else 1.0
    inside[point[2]] -= sign * eps
    outside[point[2]] += sign * eps
    rest = (22.0, 0.1, 0.0, 0.0, 0.0, 200.0)
    assert np.array(f(*inside, *rest)) == pytest.approx(np.array(f(*outside, *rest)), abs=1e-8)
    assert np.array(grad(*inside, *rest)) == pytest.approx(np.array(grad(*outside, *rest)),
                                                           abs=1e-6)


def test_extension_beyond_the_table_behaves_physically(model):
    alphas = np.radians([45, 50, 60, 70, 80])
    c = model.coefficients(alphas, 0.0, **REF)
    assert np.all(np.diff(c.C_Z) < 0)  # the normal force keeps growing with incidence
    assert np.all(np.isfinite(np.array(c)))
    wind = model.wind_coefficients(alphas, 0.0, **REF)
    assert np.all(np.diff(wind.C_D) > 0)
    beyond = model.coefficients(np.radians(20), np.radians([10, 15, 20, 30]), **REF)
    assert np.all(np.diff(beyond.C_Y) < 0)  # side force keeps its sign and grows
    far = model.coefficients(np.radians(120), np.radians(60), **REF)
    assert np.all(np.isfinite(np.array(far)))


# -- heating -------------------------------------------------------------------------------------

def test_heat_rate_limits_of_the_bridge(model):
    rho, v, mach, t = 1.8458e-5, 7300.0, 25.8, 198.64
    sutton_graves = 1.7415e-4 * math.sqrt(rho / 1.0) * v ** 3
    assert model.heat_rate_W_m2(rho, v, mach, 0.0, t) == pytest.approx(sutton_graves, rel=1e-14)
    free_molecular = model.heat_rate_W_m2(rho, v, mach, 1e3, t)
    # alpha_e = 1: C_h,FM = 1 - O((3 T_w/T_inf - 7/2) / s^2), 2.5 % below 1 here.
    assert free_molecular == pytest.approx(0.5 * rho * v ** 3, rel=0.03)
    s = rarefied.speed_ratio(mach)
    assert free_molecular == pytest.approx(
        0.5 * rho * v ** 3 * rarefied.fm_heat_transfer_coefficient(math.pi / 2, s, 1000 / t),
        rel=1e-12)
    middle = model.heat_rate_W_m2(rho, v, mach, 0.07, t)
    assert sutton_graves < middle < free_molecular


@pytest.mark.parametrize('kn', [0.1, 0.5, 2.0])
def test_heat_rate_at_intermediate_knudsen_from_first_principles(model, kn):
    """
    Heat rate q = C_h rho V^3 / 2, C_h bridged between limits written here from their sources.

    Free-molecular: the energy flux of a drifting Maxwellian onto a fully accommodating wall
    facing the flow (Schaaf & Chambre 1958; Bird 1994, eq. 7.74 with s_n = s):
    C_h = [(s^2 + g/(g-1) - (g+1)/(2(g-1)) tau) chi(s) - exp(-s^2)/2] / (2 sqrt(pi) s^3),
    chi(s) = exp(-s^2) + sqrt(pi) s (1 + erf s), s = M sqrt(g/2), tau = T_w / T_inf.
    Continuum: Sutton & Graves (1971), q = k sqrt(rho / R_N) V^3. Bridge: the paper's
    exp(-Kn / sqrt 2) (DESIGN.md 4.5). A wrong factor in q, a wrong exponent or a wrong limit
    fails here.
    """
    config = load_vehicle().config
    wall, nose = config.aerodynamics.wall_temperature_K, config.heating.nose_radius_m
    constant = config.heating.sutton_graves_constant
    rho, v, mach, t_inf, g = 3.9921e-5, 7300.0, 25.2, 208.4, 1.4
    s = mach * math.sqrt(g / 2.0)
    tau = wall / t_inf
    chi = math.exp(-s * s) + math.sqrt(math.pi) * s * (1.0 + math.erf(s))
    ch_fm = (((s * s + g / (g - 1.0) - (g + 1.0) / (2.0 * (g - 1.0)) * tau) * chi
              - 0.5 * math.exp(-s * s)) / (2.0 * math.sqrt(math.pi) * s ** 3))
    q_fm = 0.5 * ch_fm * rho * v ** 3
    q_c = constant * math.sqrt(rho / nose) * v ** 3
    expected = q_fm + (q_c - q_fm) * math.exp(-kn / math.sqrt(2.0))
    assert model.heat_rate_W_m2(rho, v, mach, kn, t_inf) == pytest.approx(expected, rel=1e-9)


def test_radiative_equilibrium_wall_temperature(model):
    # epsilon sigma T^4 at T = 1666 K, epsilon = 0.85: 37.1 W/cm^2 (DESIGN.md 4.8).
    q_limit = 0.85 * 5.670374419e-8 * 1666.0 ** 4
    assert q_limit / 1e4 == pytest.approx(37.1, abs=0.05)
    assert model.wall_temperature_K(q_limit) == pytest.approx(1666.0, rel=1e-12)
    assert model.wall_temperature_K(37e4) == pytest.approx(1666.0, abs=2.0)
    assert heating.radiative_heat_rate_W_m2(model.wall_temperature_K(5e5)) == pytest.approx(5e5)
    heat = load_vehicle().config.heating
    assert heat.heat_rate_at_temperature_limit_W_m2 == pytest.approx(q_limit)
    assert heat.binding_heat_rate_limit_W_m2 == pytest.approx(q_limit)  # binds before 50 W/cm^2
    assert np.isfinite(model.wall_temperature_K(0.0))


# -- numeric and symbolic agree, derivatives -----------------------------------------------------

def test_local_coefficients_numpy_and_casadi_agree():
    eta = np.radians([-80, -20, 0, 15, 45, 90])
    s, tau = 12.0, 4.0
    x = ca.SX.sym('x')
    checks = [
        (lambda e: rarefied.fm_pressure_coefficient(e, s, tau, 0.9)),
        (lambda e: rarefied.fm_shear_coefficient(e, s, 0.8)),
        (lambda e: rarefied.fm_heat_transfer_coefficient(e, s, tau, 1.4, 0.9, 0.7)),
        (lambda e: rarefied.continuum_pressure_coefficient(e, 1.838)),
    ]
    for fn in checks:
        symbolic = ca.Function('f', [x], [fn(x)])
        values = np.array([float(symbolic(e)) for e in eta])
        assert values == pytest.approx(fn(eta), rel=1e-13, abs=1e-15)


def test_panel_model_numpy_and_casadi_agree(model):
    rng = np.random.default_rng(3)
    n = 12
    args = [rng.uniform(-60, 80, n) * DEG, rng.uniform(-20, 20, n) * DEG, rng.uniform(10, 30, n),
            rng.uniform(0, 3, n), rng.uniform(180, 260, n)]
    controls = [rng.uniform(-25, 25, n) * DEG for _ in range(3)]
    numeric = np.array(model.panel_coefficients(args[0], args[1], args[2], args[3],
                                                ControlDeflections(*controls), args[4]))
    x = [ca.SX.sym(k) for k in 'abmktelr']
    expr = ca.vertcat(*model.panel_coefficients(x[0], x[1], x[2], x[3],
                                                ControlDeflections(x[5], x[6], x[7]), x[4]))
    f = ca.Function('g', x, [expr])
    symbolic = np.array(f(*(np.reshape(v, (1, -1)) for v in (*args, *controls))))
    assert symbolic == pytest.approx(numeric, rel=1e-12, abs=1e-15)
    # The generic rarefied helpers used by the panels agree with the NP/CA namespaces directly.
    flow = model.flow_condition(21.0, 0.07, 198.64)
    force_np, _ = panel_loads(NP, model.geometry.panels(NP), wind_direction_B(NP, 0.3, 0.1),
                              flow)
    a = ca.SX.sym('a')
    force_ca, _ = panel_loads(CA, model.geometry.panels(CA), wind_direction_B(CA, a, 0.1),
                              FlowCondition(*flow))
    assert float(ca.Function('h', [a], [force_ca[2]])(0.3)) == pytest.approx(force_np[2])


def test_full_model_float_array_and_symbolic_paths_agree(model):
    rng = np.random.default_rng(4)
    n = 9
    alpha, beta = rng.uniform(-60, 70, n) * DEG, rng.uniform(-15, 15, n) * DEG
    mach, kn, t = rng.uniform(12, 30, n), rng.uniform(0, 1.5, n), rng.uniform(180, 250, n)
    de, da, dr = (rng.uniform(-20, 20, n) * DEG for _ in range(3))
    arrays = np.array(model.coefficients(alpha, beta, mach, kn, ControlDeflections(de, da, dr), t))
    assert arrays.shape == (6, n)
    x = [ca.SX.sym(k) for k in 'abmkelrt']
    c = model.coefficients(x[0], x[1], x[2], x[3], ControlDeflections(*x[4:7]), x[7])
    assert isinstance(c.C_X, ca.SX)
    f = ca.Function('f', x, [ca.vertcat(*c)])
    m = ca.MX.sym('a')
    mx = ca.Function('fm', [m], [ca.vertcat(*model.coefficients(m, beta[0], mach[0], kn[0],
                                                                ControlDeflections(), t[0]))])
    for i in range(n):
        point = (alpha[i], beta[i], mach[i], kn[i], de[i], da[i], dr[i], t[i])
        floats = coefficient_vector(model, point[0], point[1], point[2], point[3], point[4:7],
                                    point[7])
        assert floats == pytest.approx(arrays[:, i], rel=1e-14, abs=1e-16)
        assert np.array(f(*point)).ravel() == pytest.approx(floats, rel=1e-12, abs=1e-15)
    clean = coefficient_vector(model, alpha[0], beta[0], mach[0], kn[0], temperature=t[0])
    assert np.array(mx(alpha[0])).ravel() == pytest.approx(clean, rel=1e-12, abs=1e-15)
    assert isinstance(model, AerodynamicModel)
    assert isinstance(model.coefficients(0.1, 0.0, 21.0, 0.07), AeroCoefficients)


@pytest.mark.parametrize('point', [
    (20.0, 2.0, 22.0, 0.1, 5.0, -3.0, 4.0, 200.0),
    (-30.0, -8.0, 15.0, 0.7, -10.0, 6.0, -2.0, 230.0),
    (60.0, 4.0, 25.0, 0.05, 0.0, 0.0, 0.0, 190.0),
    (10.0, 14.0, 20.0, 0.3, 2.0, 2.0, 2.0, 210.0),
])
def test_casadi_derivatives_match_finite_differences(model, point):
    args = [v * DEG if i in (0, 1, 4, 5, 6) else v for i, v in enumerate(point)]
    f = model.coefficient_function()
    x = [ca.SX.sym(n) for n in ('a', 'b', 'm', 'k', 'de', 'da', 'dr', 't')]
    jac = np.array(ca.Function('j', x, [ca.jacobian(f(*x), ca.vertcat(*x))])(*args))
    for k in range(8):
        h = 1e-6 * max(1.0, abs(args[k]))
        up, down = list(args), list(args)
        up[k] += h
        down[k] -= h
        fd = (coefficient_vector(model, up[0], up[1], up[2], up[3], up[4:7], up[7])
              - coefficient_vector(model, down[0], down[1], down[2], down[3], down[4:7],
                                   down[7])) / (2 * h)
        assert jac[:, k] == pytest.approx(fd, rel=1e-5, abs=1e-8)


def test_heating_numpy_casadi_and_derivatives(model):
    x = [ca.SX.sym(n) for n in ('rho', 'v', 'm', 'k', 't')]
    q = model.heat_rate_W_m2(*x)
    tw = model.wall_temperature_K(q)
    f = ca.Function('q', x, [q, tw, ca.jacobian(ca.vertcat(q, tw), ca.vertcat(*x))])
    point = [3.4e-6, 7300.0, 26.0, 0.38, 187.0]
    q_ca, tw_ca, jac = f(*point)
    jac = np.array(jac)
    q_np = model.heat_rate_W_m2(*point)
    assert float(q_ca) == pytest.approx(q_np, rel=1e-13)
    assert float(tw_ca) == pytest.approx(model.wall_temperature_K(q_np), rel=1e-13)
    for k in range(5):
        h = 1e-6 * abs(point[k])
        up, down = list(point), list(point)
        up[k] += h
        down[k] -= h
        fd = [(model.heat_rate_W_m2(*up) - model.heat_rate_W_m2(*down)) / (2 * h),
              (model.wall_temperature_K(model.heat_rate_W_m2(*up))
               - model.wall_temperature_K(model.heat_rate_W_m2(*down))) / (2 * h)]
        assert jac[:, k] == pytest.approx(fd, rel=1e-5)
    arrays = model.heat_rate_W_m2(np.array([1e-5, 2e-5]), 7300.0, 25.0, np.array([0.1, 0.05]))
    assert arrays.shape == (2,)


def test_max_lift_to_drag_symbolic_derivatives_and_arrays(model):
    m, kn = ca.SX.sym('m'), ca.SX.sym('kn')
    ld, alpha = model.max_lift_to_drag(m, kn, 198.64)
    f = ca.Function('f', [m, kn], [ld, alpha, ca.jacobian(ca.vertcat(ld, alpha),
                                                          ca.vertcat(m, kn))])
    value, alpha_star, jac = f(21.0, 0.07)
    jac = np.array(jac)
    ref = model.max_lift_to_drag(21.0, 0.07, 198.64)
    assert float(value) == pytest.approx(ref[0], rel=1e-12)
    assert float(alpha_star) == pytest.approx(ref[1], rel=1e-10)
    for k, (dm, dk) in enumerate(((1e-4, 0.0), (0.0, 1e-6))):
        up = model.max_lift_to_drag(21.0 + dm, 0.07 + dk, 198.64)
        down = model.max_lift_to_drag(21.0 - dm, 0.07 - dk, 198.64)
        step = 2 * (dm + dk)
        assert jac[:, k] == pytest.approx([(up[0] - down[0]) / step, (up[1] - down[1]) / step],
                                          rel=1e-4, abs=1e-7)
    values, alphas = model.max_lift_to_drag(21.0, np.array([0.03, 0.07, 0.3]), 198.64)
    assert values.shape == (3,) and values[1] == pytest.approx(ref[0])


def test_numeric_inputs_outside_the_model_are_refused_by_name(model):
    with pytest.raises(ValueError, match='mach = 0.5'):
        model.coefficients(0.1, 0.0, 0.5, 0.07)
    with pytest.raises(ValueError, match='knudsen'):
        model.coefficients(np.array([0.1, 0.2]), 0.0, 21.0, np.array([0.07, -1.0]))
    with pytest.raises(ValueError, match='alpha_rad is not finite'):
        model.coefficients(float('nan'), 0.0, 21.0, 0.07)
    with pytest.raises(ValueError, match='freestream_temperature_K'):
        model.coefficients(0.1, 0.0, 21.0, 0.07, freestream_temperature_K=0.0)
