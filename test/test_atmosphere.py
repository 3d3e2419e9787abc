# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Atmosphere models against the printed US Standard Atmosphere 1976 and analytic laws.

References (published values only):

* US76 = U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562 (NASA-TM-X-74335): Table I
  (geometric altitude: T, p, rho, speed of sound), Table II (number density N, mean molecular
  weight M), Table VIII (number densities of the species above 86 km), its constants
  (R* = 8314.32 J/(kmol K), k = 1.380622e-23 J/K, sigma = 3.65e-10 m, M0 = 28.9644 kg/kmol) and
  its mean free path L = sqrt(2) / (2 pi sigma^2 N).
* Betts = J. T. Betts, Practical Methods for Optimal Control and Estimation Using Nonlinear
  Programming, 2nd ed., SIAM 2010, section 6.1 (Space Shuttle reentry): rho0 = 0.002378
  slug/ft^3, H = 23 800 ft.
"""

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.models.atmosphere import (atmosphere_function, AtmosphereConfig,
                                                   BETTS_SHUTTLE_DENSITY_KG_M3,
                                                   build_atmosphere, ExponentialAtmosphere,
                                                   us76_table, US76Atmosphere, US76Config)
from aeroassist_ros.core.models.atmosphere import us76 as us76_module
from aeroassist_ros.core.models.interfaces import AtmosphereModel, AtmosphereProperties
import casadi as ca
import numpy as np
import pytest

KM = 1000.0
# Constants of US76 (section 1.2 and Table 2).
R_STAR = 8.31432          # J/(mol K)
K_US76 = 1.380622e-23     # J/K
SIGMA = 3.65e-10          # m
M0 = 0.0289644            # kg/mol

# US76 Table I below 86 km: z [km] -> (T [K], p [Pa], rho [kg/m^3], a [m/s]), as printed.
TABLE_I_LOW = {
    0: (288.150, 1.01325e5, 1.2250, 340.294),
    20: (216.650, 5.5293e3, 8.8910e-2, 295.069),
    50: (270.650, 7.9779e1, 1.0269e-3, 329.799),
    80: (198.639, 1.0524e0, 1.8458e-5, 282.54),
}
# US76 Table I from 86 km: z [km] -> (T [K], p [Pa], rho [kg/m^3]), as printed (p is printed
# in mb in the upper table: 3.7338e-3 mb = 0.37338 Pa). None: not used.
TABLE_I_HIGH = {
    86: (186.87, 3.7338e-1, 6.958e-6),
    100: (195.08, 3.2011e-2, 5.604e-7),
    120: (360.00, 2.5382e-3, 2.222e-8),
    150: (634.39, 4.5422e-4, 2.076e-9),
    180: (None, None, 5.194e-10),
    200: (854.56, 8.4736e-5, 2.541e-10),
    300: (976.01, 8.7704e-6, 1.916e-11),
    500: (999.24, 3.0236e-7, 5.215e-13),
    1000: (1000.00, 7.5138e-9, 3.561e-15),
}
# The flight corridor, US76 Table I: z [km] -> (T [K], p [Pa], rho [kg/m^3]), as printed, except
# T at 85 km: the kinetic temperature T_M M/M0, with the printed molecular-scale temperature
# 188.893 K and M/M0 = 0.999700 (the Standard's Table 8 between 80 and 86 km): 188.836 K.
CORRIDOR = {
    70: (219.585, 5.2209e0, 8.2829e-5),
    75: (208.399, 2.3881e0, 3.9921e-5),
    85: (188.836, 4.4568e-1, 8.2196e-6),
    90: (186.87, 1.8359e-1, 3.416e-6),
    110: (240.00, 7.1042e-3, 9.708e-8),
}
# US76 Table 4, the layer bases: geopotential H_b [km], molecular-scale temperature T_M,b [K]
# and pressure P_b [Pa] (as printed), at geometric z_b = r0 H_b / (r0 - H_b), r0 = 6356.766 km.
LAYER_BASES = [(11.0, 216.65, 22632.06), (20.0, 216.65, 5474.889), (32.0, 228.65, 868.0187),
               (47.0, 270.65, 110.9063), (51.0, 270.65, 66.93887), (71.0, 214.65, 3.956420)]
# US76 Table II: z [km] -> (N [m^-3], M [kg/kmol]), as printed.
TABLE_II = {86: (1.447e20, 28.95), 120: (5.107e17, 26.20), 200: (7.182e15, 21.30),
            500: (2.192e13, 14.33)}
# US76 Table VIII: z [km] -> number densities [m^-3] of O, He, H (the monatomic species).
TABLE_VIII_MONATOMIC = {120: (9.275e16, 3.888e13, 0.0), 500: (1.836e13, 3.215e12, 8.0e10)}


@pytest.fixture(scope='module')
def us76() -> US76Atmosphere:
    return US76Atmosphere()


@pytest.fixture(scope='module')
def us76_extrapolating() -> US76Atmosphere:
    return US76Atmosphere(US76Config(below_range_policy='extrapolate'))


@pytest.fixture(scope='module')
def us76_sx(us76: US76Atmosphere) -> ca.Function:
    return atmosphere_function(us76, ca.SX)


def _numeric_array(props: AtmosphereProperties) -> np.ndarray:
    return np.array([np.asarray(v, dtype=float) for v in props])


def _symbolic_channels(model: AtmosphereModel) -> ca.Function:
    """Log-density, T, log-pressure, log-mean-free-path, gamma, a and their derivatives."""
    h = ca.SX.sym('h')
    p = model.properties(h)
    out = ca.vertcat(ca.log(p.density_kg_m3), p.temperature_K, ca.log(p.pressure_Pa),
                     ca.log(p.mean_free_path_m), p.ratio_of_specific_heats, p.speed_of_sound_m_s)
    return ca.Function('channels', [h], [out, ca.jacobian(out, h)])


# -- printed tables -------------------------------------------------------------------------


@pytest.mark.parametrize('z_km', sorted(TABLE_I_LOW))
def test_table_i_below_86_km(us76: US76Atmosphere, z_km: int) -> None:
    """
    T, p, rho and a below 86 km.

    Tolerances: p and rho are printed to 5 figures (rounding up to 5e-5 relative; at 80 km the
    printed 1.0524 Pa is truncated, ussa1976 gives 1.05246): 1e-4 relative. T is printed to
    1 mK; the C2 spline rounds the layer break at 20.063 km by 1 mK at 20 km: 5 mK. The speed of
    sound is printed to 5-6 figures: 2e-5 relative.
    """
    t_ref, p_ref, rho_ref, a_ref = TABLE_I_LOW[z_km]
    props = us76.properties(z_km * KM)
    assert props.temperature_K == pytest.approx(t_ref, abs=5e-3)
    assert props.pressure_Pa == pytest.approx(p_ref, rel=1e-4)
    assert props.density_kg_m3 == pytest.approx(rho_ref, rel=1e-4)
    assert props.speed_of_sound_m_s == pytest.approx(a_ref, rel=2e-5)
    assert props.ratio_of_specific_heats == pytest.approx(1.4, abs=1e-12)


def test_sea_level(us76: US76Atmosphere) -> None:
    """Sea level (US76 Table I): 1.2250 kg/m^3, 288.15 K, 101325 Pa, 340.29 m/s, 6.6328e-8 m."""
    props = us76.properties(0.0)
    assert props.density_kg_m3 == pytest.approx(1.2250, rel=5e-5)
    assert props.temperature_K == pytest.approx(288.15, abs=1e-9)
    assert props.pressure_Pa == pytest.approx(101325.0, rel=1e-9)
    assert props.speed_of_sound_m_s == pytest.approx(340.29, abs=0.005)
    assert props.mean_free_path_m == pytest.approx(6.6328e-8, rel=1e-4)


@pytest.mark.parametrize('z_km', sorted(TABLE_I_HIGH))
def test_table_i_from_86_km(us76: US76Atmosphere, z_km: int) -> None:
    """
    T, p and rho from 86 to 1000 km.

    Tolerances: rho is printed to 4 figures (rounding up to 8e-4 relative at 1.916e-11). With the
    atomic-oxygen correction ussa1976 reproduces Table VIII to within about 0.2 % (its helium is
    0.22 % low, which dominates at 1000 km): 1.5e-3 relative up to 500 km, 3e-3 at 1000 km, for
    p and rho. Without the correction rho is up to 6.7 % high (300-600 km). T is printed to
    0.01 K: 0.01 K.
    """
    t_ref, p_ref, rho_ref = TABLE_I_HIGH[z_km]
    rel = 3e-3 if z_km > 500 else 1.5e-3
    props = us76.properties(z_km * KM)
    assert props.density_kg_m3 == pytest.approx(rho_ref, rel=rel)
    if p_ref is not None:
        assert props.pressure_Pa == pytest.approx(p_ref, rel=rel)
    if t_ref is not None:
        assert props.temperature_K == pytest.approx(t_ref, abs=0.01)


@pytest.mark.parametrize('z_km', sorted(CORRIDOR))
def test_table_i_in_the_flight_corridor(us76: US76Atmosphere, z_km: int) -> None:
    """
    T, p, rho and the mean free path where the maneuvers fly (70-110 km).

    Tolerances: below 86 km as in :func:`test_table_i_below_86_km` (T 10 mK at 85 km, a km from
    the rounded 86-km break); above as in :func:`test_table_i_from_86_km`. The mean free path
    L = sqrt(2) / (2 pi sigma^2 N) with N = p / (k T) from the printed p and T (below 86 km,
    where the Standard's gas is the sea-level mixture): 2e-4.
    """
    t_ref, p_ref, rho_ref = CORRIDOR[z_km]
    props = us76.properties(z_km * KM)
    rel = 1e-4 if z_km < 86 else 1.5e-3
    assert props.temperature_K == pytest.approx(t_ref, abs=5e-3 if z_km < 80 else 1e-2)
    assert props.pressure_Pa == pytest.approx(p_ref, rel=rel)
    assert props.density_kg_m3 == pytest.approx(rho_ref, rel=rel)
    if z_km < 86:
        number_density = p_ref / (K_US76 * t_ref)
        mean_free_path = math.sqrt(2.0) / (2.0 * math.pi * SIGMA**2 * number_density)
        assert props.mean_free_path_m == pytest.approx(mean_free_path, rel=2e-4)


@pytest.mark.parametrize('base', LAYER_BASES, ids=[f'{b[0]:g}km' for b in LAYER_BASES])
def test_table_4_at_the_layer_bases(us76: US76Atmosphere, base: tuple) -> None:
    """
    T, p and rho = P M0 / (R* T_M) at each layer base below 86 km (US76 Table 4).

    The C2 spline rounds the temperature kink at each base (documented: below 0.03 K in T and
    1.3e-4 in density): 0.04 K and 2e-4 relative in p and rho.
    """
    h_km, t_ref, p_ref = base
    r0_km = 6356.766
    z_m = 1e3 * r0_km * h_km / (r0_km - h_km)
    props = us76.properties(z_m)
    assert props.temperature_K == pytest.approx(t_ref, abs=0.04)
    assert props.pressure_Pa == pytest.approx(p_ref, rel=2e-4)
    assert props.density_kg_m3 == pytest.approx(p_ref * M0 / (R_STAR * t_ref), rel=2e-4)


def test_density_checkpoints_of_the_design(us76: US76Atmosphere) -> None:
    """DESIGN.md section 5: rho(80) = 1.8458e-5, rho(120) = 2.222e-8, rho(180) = 5.194e-10."""
    rho = us76.properties(np.array([80.0, 120.0, 180.0]) * KM).density_kg_m3
    # 5 printed figures at 80 km, 4 above (rounding 2.3e-4 at 2.222e-8), see the tests above.
    assert rho[0] == pytest.approx(1.8458e-5, rel=1e-4)
    np.testing.assert_allclose(rho[1:], [2.222e-8, 5.194e-10], rtol=1e-3)


@pytest.mark.parametrize('z_km', sorted(TABLE_II))
def test_table_ii_number_density_and_molecular_weight(z_km: int) -> None:
    """N and M printed to 4 figures: 1e-3 relative on N, one unit (0.01 kg/kmol) on M."""
    n_ref, m_ref = TABLE_II[z_km]
    table = us76_table([z_km * KM])
    assert table.number_density_m3[0] == pytest.approx(n_ref, rel=1e-3)
    assert table.mean_molar_mass_kg_mol[0] * 1000.0 == pytest.approx(m_ref, abs=0.01)


def test_mean_free_path_is_the_standards(us76: US76Atmosphere) -> None:
    """
    L = sqrt(2) / (2 pi sigma^2 N) with printed N (Table II), and at 80 km with N = p/(k T).

    At 80 km the printed T = 198.639 K and p = 1.0524 Pa give L = 4.40e-3 m (not 4.0e-3).
    Tolerances: N printed to 4 figures: 1e-3; p at 80 km to 5 figures: 2e-4.
    """
    n_80 = 1.0524 / (K_US76 * 198.639)
    expected_80 = math.sqrt(2.0) / (2.0 * math.pi * SIGMA**2 * n_80)
    assert expected_80 == pytest.approx(4.40e-3, rel=1e-3)
    assert us76.properties(80 * KM).mean_free_path_m == pytest.approx(expected_80, rel=2e-4)
    for z_km, (n_ref, _) in TABLE_II.items():
        expected = math.sqrt(2.0) / (2.0 * math.pi * SIGMA**2 * n_ref)
        assert us76.properties(z_km * KM).mean_free_path_m == pytest.approx(expected, rel=1e-3)


@pytest.mark.parametrize('z_km', sorted(TABLE_VIII_MONATOMIC))
def test_speed_of_sound_above_86_km_from_printed_composition(us76: US76Atmosphere,
                                                             z_km: int) -> None:
    """
    Above 86 km a = sqrt(gamma R* T / M), gamma of the frozen mixture of Tables VIII and II.

    cv/R* = 5/2 (1 - x) + 3/2 x with x = (n_O + n_He + n_H) / N. Tolerance: M and N printed
    to 4 figures: 1e-3 on a, 1e-3 on gamma.
    """
    n_ref, m_ref = TABLE_II[z_km]
    t_ref = TABLE_I_HIGH[z_km][0]
    assert t_ref is not None
    x = sum(TABLE_VIII_MONATOMIC[z_km]) / n_ref
    gamma = 1.0 + 1.0 / (2.5 * (1.0 - x) + 1.5 * x)
    props = us76.properties(z_km * KM)
    assert props.ratio_of_specific_heats == pytest.approx(gamma, rel=1e-3)
    expected = math.sqrt(gamma * R_STAR * t_ref / (m_ref / 1000.0))
    assert props.speed_of_sound_m_s == pytest.approx(expected, rel=1e-3)


def test_temperature_at_86_and_1000_km(us76: US76Atmosphere) -> None:
    """T(86 km) = 186.87 K (Table 8 ratio applied to T_M) and T(1000 km) = 1000.00 K."""
    assert us76.properties(86 * KM).temperature_K == pytest.approx(186.87, abs=5e-3)
    assert us76.properties(1000 * KM).temperature_K == pytest.approx(1000.0, abs=5e-3)
    # The kinetic temperature joins the upper atmosphere continuously at 86 km.
    below, above = (us76.properties(86 * KM + d).temperature_K for d in (-1.0, 1.0))
    assert abs(above - below) < 5e-3


def test_ideal_gas_relations(us76: US76Atmosphere) -> None:
    """a^2 = gamma p / rho, and L = sqrt(2) k T / (2 pi sigma^2 p), at any altitude."""
    z = np.linspace(0.0, 1000 * KM, 997)
    p = us76.properties(z)
    np.testing.assert_allclose(p.speed_of_sound_m_s**2,
                               p.ratio_of_specific_heats * p.pressure_Pa / p.density_kg_m3,
                               rtol=1e-12)
    np.testing.assert_allclose(
        p.mean_free_path_m,
        math.sqrt(2.0) * K_US76 * p.temperature_K / (2.0 * math.pi * SIGMA**2 * p.pressure_Pa),
        rtol=1e-4)


def test_installed_ussa1976_has_the_oxygen_defect_we_correct() -> None:
    """If this fails, ussa1976 changed its atomic-oxygen term: revisit the module notes."""
    assert us76_module._ussa1976_has_oxygen_defect()


# -- interpolation: smoothness, numeric = symbolic, derivatives -------------------------------


def test_interpolant_reproduces_its_table_between_knots(us76: US76Atmosphere) -> None:
    """Away from the knots the spline stays within 1.5e-4 (rho) and 0.03 K of the table."""
    knots = us76.knots_m
    mid = 0.5 * (knots[:-1] + knots[1:])
    table = us76_table(mid)
    props = us76.properties(mid)
    np.testing.assert_allclose(props.density_kg_m3, table.density_kg_m3, rtol=1.5e-4)
    np.testing.assert_allclose(props.pressure_Pa, table.pressure_Pa, rtol=1.5e-4)
    np.testing.assert_allclose(props.temperature_K, table.temperature_K, atol=0.03)
    np.testing.assert_allclose(props.mean_free_path_m, table.mean_free_path_m, rtol=1.5e-4)


def test_derivatives_are_continuous_across_knots(us76: US76Atmosphere) -> None:
    """
    C1: the one-sided derivatives at every knot agree.

    For each channel, the jump of the derivative between h - eps and h + eps is below 1e-4 of
    the channel's largest derivative for eps = 0.1 mm, and shrinks in proportion to eps (a kink,
    e.g. a linear interpolant of the piecewise US76 temperature, gives jumps of order 1 on that
    scale, whatever eps).
    """
    f = _symbolic_channels(us76).map(len(us76.knots_m))
    knots = us76.knots_m.copy()
    knots[0] += 2e-2   # one-sided ends: test just inside
    knots[-1] -= 2e-2

    def jump(eps: float) -> tuple[np.ndarray, np.ndarray]:
        jac_lo = np.array(f(ca.DM(knots - eps).T)[1])
        jac_hi = np.array(f(ca.DM(knots + eps).T)[1])
        return np.abs(jac_hi - jac_lo), np.abs(jac_lo).max(axis=1, keepdims=True)

    small, scale = jump(1e-4)
    large, _ = jump(1e-2)
    assert np.all(small < 1e-4 * scale)
    assert np.all(small <= 0.02 * large + 1e-9 * scale)


def test_casadi_equals_numpy(us76_extrapolating: US76Atmosphere) -> None:
    """SX, MX and numpy give the same values, in range and in both extrapolations."""
    model = us76_extrapolating
    z = np.concatenate([np.linspace(-5 * KM, 1500 * KM, 2001), [12_345.678, 86 * KM]])
    numeric = _numeric_array(model.properties(z))
    for symbol in (ca.SX, ca.MX):
        f = atmosphere_function(model, symbol).map(len(z))
        symbolic = np.array([np.array(v).ravel() for v in f(ca.DM(z).T)])
        np.testing.assert_allclose(symbolic, numeric, rtol=1e-10, atol=0.0)
    scalar = _numeric_array(model.properties(float(z[7])))
    np.testing.assert_allclose(scalar, numeric[:, 7], rtol=1e-14)


def test_symbolic_vector_input(us76: US76Atmosphere) -> None:
    """A column vector of altitudes gives column vectors of properties."""
    h = ca.SX.sym('h', 3)
    props = us76.properties(h)
    f = ca.Function('f', [h], list(props))
    z = np.array([10 * KM, 85 * KM, 400 * KM])
    for value, expected in zip(f(z), _numeric_array(us76.properties(z))):
        assert value.shape == (3, 1)
        np.testing.assert_allclose(np.array(value).ravel(), expected, rtol=1e-10)


def test_casadi_derivatives_match_finite_differences(us76_extrapolating: US76Atmosphere) -> None:
    """d/dh of every output by CasADi against central differences of the numeric model."""
    model = us76_extrapolating
    h = ca.SX.sym('h')
    out = ca.vertcat(*model.properties(h))
    f = ca.Function('d_properties', [h], [ca.jacobian(out, h)])
    rng = np.random.default_rng(1976)
    # Points away from the refined breaks (where the third derivative is large).
    points = np.concatenate([rng.uniform(0.5 * KM, 10 * KM, 4), rng.uniform(122 * KM, 999 * KM, 8),
                             [-2 * KM, 1200 * KM, 1_000_000.0 - 300.0, 60 * KM]])
    step = 0.5
    for z in points:
        exact = np.array(f(z)).ravel()
        plus = _numeric_array(model.properties(z + step))
        minus = _numeric_array(model.properties(z - step))
        central = (plus - minus) / (2 * step)
        values = _numeric_array(model.properties(z))
        tol = 1e-6 * np.abs(values) / 1000.0 + 1e-5 * np.abs(exact)
        assert np.all(np.abs(exact - central) <= tol), (z, exact, central)


def test_density_decreases_monotonically(us76: US76Atmosphere, us76_sx: ca.Function) -> None:
    z = np.arange(0.0, 1500 * KM, 25.0)
    rho = us76.properties(z).density_kg_m3
    assert np.all(np.diff(rho) < 0.0)
    h = ca.SX.sym('h')
    drho = ca.Function('d', [h], [ca.jacobian(us76.properties(h).density_kg_m3, h)])
    assert np.all(np.array(drho.map(len(z[::40]))(ca.DM(z[::40]).T)) < 0.0)


# -- out of range ---------------------------------------------------------------------------


def test_below_sea_level_raises_by_default(us76: US76Atmosphere) -> None:
    with pytest.raises(ValueError, match='altitude_m.*below the US76 lower limit'):
        us76.properties(-1.0)
    with pytest.raises(ValueError, match='altitude_m'):
        us76.properties(np.array([10.0, -0.5]))
    with pytest.raises(ValueError, match='finite'):
        us76.properties(float('nan'))
    with pytest.raises(ValueError, match='finite'):
        us76.properties(np.array([1.0, np.inf]))


def test_below_sea_level_extrapolates_to_first_order(us76_extrapolating: US76Atmosphere,
                                                     us76: US76Atmosphere) -> None:
    """First order in log rho and T: at -1 km T = 288.15 + 6.5 K (the US76 lapse rate)."""
    props = us76_extrapolating.properties(-1 * KM)
    assert props.temperature_K == pytest.approx(288.15 + 6.5e-3 * 1000.0, abs=0.05)
    sea = us76.properties(0.0)
    # log-density slope at 0 km: -(dT/dh / T + g0 M0 / (R* T)) (hydrostatics, ideal gas)
    slope = -(-6.5e-3 / 288.15 + 9.80665 * M0 / (R_STAR * 288.15))
    assert math.log(props.density_kg_m3 / sea.density_kg_m3) == pytest.approx(
        slope * -1000.0, rel=1e-3)
    h = ca.SX.sym('h')
    rho = ca.Function('rho', [h], [us76.properties(h).density_kg_m3])
    assert float(rho(-1 * KM)) == pytest.approx(props.density_kg_m3, rel=1e-12)


def test_above_1000_km_density_decays_with_the_local_scale_height(
        us76: US76Atmosphere) -> None:
    """
    Above 1000 km: exponential density with the local scale height, composition frozen.

    rho = rho(1000 km) exp(-(h - 1000 km) / H) with H = -rho / (d rho / dh) at 1000 km.
    """
    top = 1000 * KM
    h = ca.SX.sym('h')
    rho = us76.properties(h).density_kg_m3
    drho = ca.Function('d', [h], [ca.jacobian(rho, h)])
    at_top = us76.properties(top)
    scale_height = -at_top.density_kg_m3 / float(drho(top - 1e-3))
    assert float(drho(top + 1e-3)) == pytest.approx(float(drho(top - 1e-3)), rel=1e-6)  # C1
    for z in (1001 * KM, 1500 * KM, 5000 * KM):
        props = us76.properties(z)
        assert props.density_kg_m3 == pytest.approx(
            at_top.density_kg_m3 * math.exp(-(z - top) / scale_height), rel=1e-9)
        assert props.temperature_K == at_top.temperature_K
        assert props.ratio_of_specific_heats == at_top.ratio_of_specific_heats
        assert props.pressure_Pa / props.density_kg_m3 == pytest.approx(
            at_top.pressure_Pa / at_top.density_kg_m3, rel=1e-12)
        assert props.mean_free_path_m * props.density_kg_m3 == pytest.approx(
            at_top.mean_free_path_m * at_top.density_kg_m3, rel=1e-12)
    far = us76.properties(2.0 * us76_module.EXTRAPOLATION_CEILING_M)
    assert far == us76.properties(us76_module.EXTRAPOLATION_CEILING_M)
    assert 0.0 <= far.density_kg_m3 < 1e-190 and math.isfinite(far.mean_free_path_m)


def test_us76_table_rejects_out_of_range() -> None:
    with pytest.raises(ValueError, match='outside the US76 range'):
        us76_table([0.0, 1001 * KM])


# -- exponential model ----------------------------------------------------------------------


def test_betts_shuttle_atmosphere_in_si() -> None:
    """Betts: 0.002378 slug/ft^3 and 23 800 ft; slug = lbf s^2/ft, lbf = 0.45359237 kg g0."""
    slug_kg = 0.45359237 * 9.80665 / 0.3048
    rho0 = 0.002378 * slug_kg / 0.3048**3
    model = ExponentialAtmosphere.betts_shuttle()
    assert model.config.rho0_kg_m3 == pytest.approx(rho0, rel=1e-12)
    assert rho0 == pytest.approx(1.22557, rel=1e-5)
    assert model.config.scale_height_m == pytest.approx(7254.24, rel=1e-12)
    for h in (0.0, 30_000.0, 80_000.0):
        assert model.properties(h).density_kg_m3 == pytest.approx(
            rho0 * math.exp(-h / 7254.24), rel=1e-12)


def test_exponential_constants_and_gas_relations() -> None:
    """At 288.15 K with M0 the speed of sound is the US76 sea-level 340.294 m/s."""
    model = ExponentialAtmosphere(1.225, 8000.0)
    props = model.properties(np.array([0.0, 5e3, 5e4]))
    np.testing.assert_allclose(props.speed_of_sound_m_s, 340.294, rtol=2e-6)
    np.testing.assert_allclose(props.temperature_K, 288.15)
    np.testing.assert_allclose(props.ratio_of_specific_heats, 1.4)
    np.testing.assert_allclose(props.pressure_Pa, props.density_kg_m3 * R_STAR * 288.15 / M0,
                               rtol=1e-12)
    sea = model.properties(0.0)
    assert sea.pressure_Pa == pytest.approx(101325.0, rel=1e-4)
    assert sea.mean_free_path_m == pytest.approx(6.6328e-8, rel=2e-4)


def test_exponential_symbolic_and_derivative() -> None:
    model = ExponentialAtmosphere(1.225, 8000.0)
    f = atmosphere_function(model, ca.SX)
    for z in (-1000.0, 0.0, 42_000.0):
        np.testing.assert_allclose(np.array([float(v) for v in f(z)]),
                                   _numeric_array(model.properties(z)), rtol=1e-14)
    h = ca.SX.sym('h')
    rho = model.properties(h).density_kg_m3
    drho = ca.Function('d', [h], [ca.jacobian(rho, h)])
    assert float(drho(1e4)) == pytest.approx(-model.properties(1e4).density_kg_m3 / 8000.0,
                                             rel=1e-12)
    with pytest.raises(ValueError, match='finite'):
        model.properties(float('nan'))


def test_exponential_rejects_bad_parameters() -> None:
    with pytest.raises(ConfigError, match='scale_height_m'):
        ExponentialAtmosphere(1.225, -5.0)
    with pytest.raises(ConfigError, match='rho0_kg_m3'):
        ExponentialAtmosphere(0.0, 7000.0)


# -- configuration and factory --------------------------------------------------------------


def test_build_atmosphere_from_configuration() -> None:
    assert isinstance(build_atmosphere(), US76Atmosphere)
    config = AtmosphereConfig.from_mapping(
        {'model': 'exponential', 'exponential': {'scale_height_m': 7000.0}}, source='test')
    model = build_atmosphere(config)
    assert isinstance(model, ExponentialAtmosphere)
    assert model.config.scale_height_m == 7000.0
    assert model.config.rho0_kg_m3 == BETTS_SHUTTLE_DENSITY_KG_M3
    for candidate in (model, build_atmosphere()):
        assert isinstance(candidate, AtmosphereModel)
    names = {p.name for p in AtmosphereConfig.declarations()}
    assert {'model', 'us76.table_step_m', 'us76.below_range_policy',
            'exponential.rho0_kg_m3', 'exponential.scale_height_m'} <= names


def test_configuration_errors_name_the_field() -> None:
    with pytest.raises(ConfigError, match='model'):
        AtmosphereConfig.from_mapping({'model': 'msis'}, source='test')
    with pytest.raises(ConfigError, match='refined_step_m'):
        US76Config(table_step_m=1000.0, refined_step_m=2000.0)
    with pytest.raises(ConfigError, match='table_step_m'):
        US76Config(table_step_m=1.0)
    with pytest.raises(ConfigError, match='below_range_policy'):
        US76Config(below_range_policy='clamp')


def test_coarser_table_still_meets_the_design_checkpoints() -> None:
    """A 5 km table (refined near breaks) keeps rho at 80/120/180 km within 1e-3."""
    model = US76Atmosphere(US76Config(table_step_m=5000.0))
    rho = model.properties(np.array([80.0, 120.0, 180.0]) * KM).density_kg_m3
    np.testing.assert_allclose(rho, [1.8458e-5, 2.222e-8, 5.194e-10], rtol=1e-3)
