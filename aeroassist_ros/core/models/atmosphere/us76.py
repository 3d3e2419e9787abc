# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The US Standard Atmosphere 1976 (the default atmosphere, DESIGN.md section 4.3).

Reference: *U.S. Standard Atmosphere, 1976*, NOAA-S/T 76-1562 / NASA-TM-X-74335 (below: "the
Standard"). The values come from the PyPI package ``ussa1976``, tabulated once when a
:class:`US76Atmosphere` is built (about 50 ms, cached per configuration; no table file is shipped,
so the table always matches the installed ``ussa1976``), with these corrections:

* **Atomic oxygen** (``ussa1976`` 0.3.4): in the diffusion term of the Standard's eq. (36) it uses
  the molar mass of N2 instead of the mean molar mass M = M0 between 86 and 100 km. That puts n(O)
  7.2 % above the Standard's Table VIII from about 95 km up, and the mass density up to 6.7 % too
  high between 300 and 600 km (the "drift" of DESIGN.md section 3). We multiply n(O) by the exact
  correction factor exp(-integral of the integrand difference from 86 km), computed with
  ``ussa1976``'s own functions, and only when a probe of ``ussa1976`` shows the defect. With it
  the densities match the printed Table I to within 0.07 % up to 500 km, 0.11 % at 600-750 km
  and 0.21 % at 1000 km (ussa1976's helium, 0.22 % low, dominates there).
* **Kinetic temperature from 80 to 86 km**: ``ussa1976`` returns the molecular-scale temperature
  T_M there; we apply the Standard's Table 8 ratio M/M0, T = T_M M/M0 (its eq. 22), so that
  T(86 km) = 186.87 K joins the upper atmosphere continuously. Density and pressure are unchanged.
* **Speed of sound above 86 km** (NaN in ``ussa1976``; the Standard does not define it there):
  a = sqrt(gamma R* T / M) (= sqrt(gamma p / rho)). The ratio of specific heats is the Standard's
  1.4 up to 86 km. Above 86 km the gas is a frozen mixture of ideal gases with translational and
  rotational modes excited and vibration frozen (the same assumption that gives 1.4 for air):
  ``cv/R* = 5/2 (1 - x) + 3/2 x``, with x the mole fraction of the monatomic species produced
  above the homopause (O, He, H; argon is counted with the molecular "air" as the Standard's 1.4
  does), so gamma rises from 1.400 at 86 km to 1.43 at 120 km, 1.52 at 200 km and 5/3 above about
  600 km (it steps by 2e-4 at 86 km, where the Standard's composition starts with 0.06 % atomic
  oxygen). A constant 1.4 would understate the speed of sound by up to 9 % there. The molecular
  speed ratio s = V / sqrt(2 R* T / M) = Ma sqrt(gamma / 2) does not depend on gamma as long as
  the returned gamma is used with the returned speed of sound.
* **Mean free path**: ``ussa1976``'s ``mfp`` (the Standard's L = sqrt(2) / (2 pi sigma^2 n),
  sigma = 3.65e-10 m), rescaled with the corrected number density. At 80 km it is 4.40e-3 m
  (printed T = 198.639 K and p = 1.0524 Pa give n = 3.837e20 m^-3). The viscosity of
  ``ussa1976`` (its constant is wrong by 1e12) is not used.

Interpolation: five channels, ``log rho, log p, T, log lambda, gamma``, are interpolated by ONE
vector-valued cubic B-spline (not-a-knot) through the table, numerically with
:class:`scipy.interpolate.BSpline` and symbolically with ``casadi.interpolant(..., 'bspline')``;
the two are the same spline (equal to round-off). It is C2 everywhere, so the kinks of the
Standard's piecewise temperature profile are rounded: the knots are ``table_step_m`` apart
(default 1 km) and ``refined_step_m`` apart (default 50 m) within ``refined_half_width_m`` of each
break, which keeps the rounding below 0.03 K in temperature and 1.3e-4 in density.

Outside 0-1000 km (never a silent wrong value):

* below 0 km, a numeric altitude raises ValueError (``below_range_policy = 'raise'``, default) or
  is extrapolated (``'extrapolate'``). A symbolic altitude cannot raise: it is always extrapolated,
  so constrain the altitude to be >= 0 in an optimization problem. Extrapolation: log rho and T to
  first order with their slopes at 0 km, composition frozen, p and lambda from the ideal-gas law.
* above 1000 km: density decays exponentially with its local scale height at 1000 km (about
  240 km), temperature, mean molar mass and gamma are frozen at their 1000-km values, pressure
  is proportional to rho and the mean free path to 1/rho. Density and temperature are C1 at
  1000 km; pressure and mean free path are C0 there (their log-slope changes by the gradient of the
  mean molar mass). Above :data:`EXTRAPOLATION_CEILING_M` the values are held (density < 1e-190
  kg/m^3, i.e. vacuum), which keeps exp() from overflowing.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any, NamedTuple

import casadi as ca
import numpy as np
from scipy.integrate import cumulative_trapezoid
from scipy.interpolate import BSpline, make_interp_spline

from ..interfaces import AtmosphereProperties
from ...config.params import Config, ConfigError, param
from ...earth.constants import US76_GAS_CONSTANT_J_KMOL_K
from ...numerics.ops import is_symbolic, ops_for

__all__ = ['AIR_GAMMA', 'COLLISION_DIAMETER_M', 'EXTRAPOLATION_CEILING_M', 'GAS_CONSTANT_J_MOL_K',
           'SEA_LEVEL_MOLAR_MASS_KG_MOL', 'US76_MAX_ALTITUDE_M', 'US76_MIN_ALTITUDE_M',
           'US76Atmosphere', 'US76Config', 'US76Table', 'us76_knots', 'us76_table']


#: Validity range of the US Standard Atmosphere 1976 in geometric altitude [m].
US76_MIN_ALTITUDE_M = 0.0
US76_MAX_ALTITUDE_M = 1_000_000.0
#: Above this altitude [m] the extrapolated US76 values are held (vacuum; avoids overflow).
EXTRAPOLATION_CEILING_M = 1.0e8

#: Universal gas constant of the Standard [J/(mol K)].
GAS_CONSTANT_J_MOL_K = US76_GAS_CONSTANT_J_KMOL_K / 1000.0
#: Sea-level mean molar mass of air M0 [kg/mol] (the Standard, Table 3).
SEA_LEVEL_MOLAR_MASS_KG_MOL = 0.0289644
#: Ratio of specific heats of air below 86 km (the Standard, eq. 50).
AIR_GAMMA = 1.4
#: Mean effective collision diameter sigma [m] (the Standard, section 1.3.9).
COLLISION_DIAMETER_M = 3.65e-10
#: Base of the upper atmosphere Z7 [m] (the Standard: 86 km geometric).
_Z7_M = 86_000.0
#: The Standard's Table 8: molecular-weight ratio M/M0 from 80 to 86 km, every 0.5 km.
_MOLAR_MASS_RATIO_Z_M = np.arange(80_000.0, 86_001.0, 500.0)
_MOLAR_MASS_RATIO = np.array([1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909,
                              0.999870, 0.999829, 0.999786, 0.999741, 0.999694, 0.999641,
                              0.999579])
#: Geometric altitudes [m] where the Standard's temperature profile has a slope break (layer
#: boundaries H = 11, 20, 32, 47, 51, 71, 84.852 km') or a curvature break (91, 110, 120 km), and
#: 100 km, where the molar mass in the N2 diffusion equation switches from M0 to M(N2).
_BREAKS_M = (11_019.067, 20_063.138, 32_161.906, 47_350.120, 51_412.486, 71_802.022, 86_000.0,
             91_000.0, 100_000.0, 110_000.0, 120_000.0)
#: Upper-atmosphere species of the Standard and those counted as monatomic products for gamma.
_SPECIES = ('N2', 'O', 'O2', 'Ar', 'He', 'H')
_MONATOMIC_PRODUCTS = ('O', 'He', 'H')
#: Points of the trapezoid integration of the atomic-oxygen correction from 86 to 100 km (10 m).
_OXYGEN_CORRECTION_POINTS = 1401
#: Spline channels, in order.
_CHANNELS = ('log_density', 'log_pressure', 'temperature', 'log_mean_free_path', 'gamma')


@dataclasses.dataclass(frozen=True)
class US76Config(Config):
    """Tabulation, interpolation and range policy of :class:`US76Atmosphere`."""

    table_step_m: float = param(
        1000.0, unit='m', minimum=100.0, maximum=20_000.0,
        description='Knot spacing of the interpolated US76 table (rounded so that a whole number '
                    'of steps spans 0-1000 km)')
    refined_step_m: float = param(
        50.0, unit='m', minimum=5.0, maximum=20_000.0,
        description='Knot spacing near the breaks of the US76 temperature profile (limits how '
                    'much the C2 spline rounds them)')
    refined_half_width_m: float = param(
        1000.0, unit='m', minimum=0.0, maximum=10_000.0,
        description='Half-width of the refined-knot window around each temperature break')
    below_range_policy: str = param(
        'raise', unit='1', choices=('raise', 'extrapolate'),
        description='Numeric altitude below 0 km: raise ValueError, or extrapolate to first '
                    'order (symbolic altitudes are always extrapolated)')
    correct_ussa1976_oxygen: bool = param(
        True, unit='1',
        description='Correct the atomic-oxygen number density of ussa1976 (molar mass defect '
                    'between 86 and 100 km) when the installed version has the defect')

    def check(self) -> None:
        """Reject a refined spacing larger than the base spacing."""
        if self.refined_step_m > self.table_step_m:
            raise ConfigError(f'refined_step_m: {self.refined_step_m} m must not exceed '
                              f'table_step_m {self.table_step_m} m')


# -- US76 table ------------------------------------------------------------------------------


class US76Table(NamedTuple):
    """US Standard Atmosphere 1976 at given geometric altitudes (SI arrays, see module notes)."""

    altitude_m: np.ndarray
    density_kg_m3: np.ndarray
    temperature_K: np.ndarray
    pressure_Pa: np.ndarray
    speed_of_sound_m_s: np.ndarray
    mean_free_path_m: np.ndarray
    ratio_of_specific_heats: np.ndarray
    mean_molar_mass_kg_mol: np.ndarray
    number_density_m3: np.ndarray


def us76_table(altitude_m: Any, correct_oxygen: bool = True) -> US76Table:
    """
    Tabulate the US Standard Atmosphere 1976 with ``ussa1976`` and the documented corrections.

    This is the generator of the interpolated table of :class:`US76Atmosphere` (a table could be
    written from it, but none is shipped: the model tabulates at construction).

    Parameters
    ----------
    altitude_m
        Geometric altitudes [m], 1-D, within 0-1000 km.
    correct_oxygen
        Apply the atomic-oxygen correction (see the module notes) if ``ussa1976`` has the defect.

    Returns
    -------
    US76Table
        Density, kinetic temperature, pressure, speed of sound, mean free path, ratio of specific
        heats, mean molar mass and total number density at ``altitude_m``.

    Raises
    ------
    ValueError
        For altitudes outside 0-1000 km or not finite.

    """
    import ussa1976  # deferred: it imports xarray (about 0.5 s)
    from ussa1976 import constants as uc

    z = np.atleast_1d(np.asarray(altitude_m, dtype=float))
    if z.ndim != 1 or not np.all(np.isfinite(z)):
        raise ValueError(f'altitude_m: expected finite 1-D altitudes, got {altitude_m!r}')
    if z.min() < US76_MIN_ALTITUDE_M or z.max() > US76_MAX_ALTITUDE_M:
        raise ValueError(f'altitude_m: {z.min():g}..{z.max():g} m is outside the US76 range '
                         f'{US76_MIN_ALTITUDE_M:g}..{US76_MAX_ALTITUDE_M:g} m')
    data = ussa1976.compute(z=z, variables=['t', 'p', 'rho', 'n', 'n_tot', 'mfp'])
    temperature = np.array(data['t'].values, dtype=float)
    pressure = np.array(data['p'].values, dtype=float)
    density = np.array(data['rho'].values, dtype=float)
    number_raw = np.array(data['n_tot'].values, dtype=float)
    mfp_raw = np.array(data['mfp'].values, dtype=float)
    gamma = np.full(z.shape, AIR_GAMMA)
    number = number_raw.copy()

    low = z <= _Z7_M  # ussa1976's own split: its low-altitude formulas include 86 km
    ratio = np.interp(z[low], _MOLAR_MASS_RATIO_Z_M, _MOLAR_MASS_RATIO, left=1.0)
    temperature[low] *= ratio
    number[low] = number_raw[low] / ratio  # n = N_A p / (R* T): T changed, p did not

    high = ~low
    if np.any(high):
        species = {s: np.array(data['n'].sel(s=s).values, dtype=float)[high] for s in _SPECIES}
        if correct_oxygen and _ussa1976_has_oxygen_defect():
            species['O'] = species['O'] * _oxygen_correction(z[high])
        total = sum(species.values())
        number[high] = total
        density[high] = sum(species[s] * uc.M[s] for s in _SPECIES) / uc.NA
        pressure[high] = uc.K * total * temperature[high]
        monatomic = sum(species[s] for s in _MONATOMIC_PRODUCTS) / total
        gamma[high] = 1.0 + 1.0 / (2.5 * (1.0 - monatomic) + 1.5 * monatomic)
    mean_free_path = mfp_raw * number_raw / number
    molar_mass = density * uc.NA / number
    speed_of_sound = np.sqrt(gamma * pressure / density)
    return US76Table(z, density, temperature, pressure, speed_of_sound, mean_free_path, gamma,
                     molar_mass, number)


@functools.lru_cache(maxsize=1)
def _ussa1976_has_oxygen_defect() -> bool:
    """Whether ussa1976 uses M(N2) instead of M0 for atomic oxygen below 100 km (see module)."""
    probe = _oxygen_integrands(np.array([88_000.0, 95_000.0]))
    used, with_m0, with_n2 = probe
    if np.allclose(used, with_m0, rtol=1e-12, atol=0.0):
        return False
    if np.allclose(used, with_n2, rtol=1e-12, atol=0.0):
        return True
    raise RuntimeError('ussa1976: unrecognised atomic-oxygen diffusion term; set '
                       'us76.correct_ussa1976_oxygen to false or update aeroassist_ros')


def _oxygen_integrands(z_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Atomic-oxygen integrand of eq. (36) as ussa1976 evaluates it, with M0 and with M(N2)."""
    from ussa1976 import constants as uc
    from ussa1976 import core

    g = core.compute_gravity(z_m)
    t = core.compute_temperature_high_altitude(z_m)
    dt_dz = core.compute_temperature_gradient_high_altitude(z_m)
    eddy = core.eddy_diffusion_coefficient(z_m)
    n_n2 = np.array(core.compute_number_densities_high_altitude(z_m).sel(s='N2').values)
    diffusion = core.thermal_diffusion_coefficient(n_n2, t, uc.A['O'], uc.B['O'])
    used = core.thermal_diffusion_term_atomic_oxygen(z_m, g, t, dt_dz, diffusion, eddy)
    terms = [core.f_below_115_km(g, t, dt_dz, m, uc.M['O'], uc.ALPHA['O'], diffusion, eddy)
             for m in (uc.M0, uc.M['N2'])]
    return used, terms[0], terms[1]


def _oxygen_correction(z_m: np.ndarray) -> np.ndarray:
    """Factor taking ussa1976's n(O) to the Standard's: exp(-int_86^z (f_M0 - f_used) dz)."""
    grid = np.linspace(_Z7_M, 100_000.0, _OXYGEN_CORRECTION_POINTS)
    used, with_m0, _ = _oxygen_integrands(grid)
    integral = cumulative_trapezoid(with_m0 - used, grid, initial=0.0)
    return np.exp(-np.interp(z_m, grid, integral))


def us76_knots(config: US76Config | None = None) -> np.ndarray:
    """Knot altitudes [m] of the US76 spline: uniform, refined around the profile's breaks."""
    config = US76Config() if config is None else config
    top = US76_MAX_ALTITUDE_M
    coarse = np.linspace(0.0, top, int(round(top / config.table_step_m)) + 1)
    keep = np.ones(coarse.shape, dtype=bool)
    parts = []
    half = config.refined_half_width_m
    if config.refined_step_m < config.table_step_m and half > 0.0:
        count = int(round(half / config.refined_step_m))
        for brk in _BREAKS_M:
            keep &= np.abs(coarse - brk) >= count * config.refined_step_m + config.refined_step_m
            parts.append(brk + config.refined_step_m * np.arange(-count, count + 1))
    knots = np.unique(np.concatenate([coarse[keep], *parts, [0.0, top]]))
    knots = knots[(knots >= 0.0) & (knots <= top)]
    # Overlapping windows could leave near-duplicates: keep knots at least half a step apart.
    spaced = [knots[0]]
    for knot in knots[1:-1]:
        if knot - spaced[-1] >= 0.5 * config.refined_step_m and top - knot >= \
                0.5 * config.refined_step_m:
            spaced.append(knot)
    spaced.append(top)
    return np.array(spaced)


class _Spline(NamedTuple):
    knots_m: np.ndarray
    table: US76Table
    numeric: BSpline
    symbolic: ca.Function
    slope_bottom: np.ndarray  # channel slopes [1/m, K/m, ...] at 0 km
    slope_top: np.ndarray     # channel slopes at 1000 km


@functools.lru_cache(maxsize=8)
def _us76_spline(config: US76Config) -> _Spline:
    knots = us76_knots(config)
    table = us76_table(knots, correct_oxygen=config.correct_ussa1976_oxygen)
    values = np.column_stack([np.log(table.density_kg_m3), np.log(table.pressure_Pa),
                              table.temperature_K, np.log(table.mean_free_path_m),
                              table.ratio_of_specific_heats])
    numeric = make_interp_spline(knots, values, k=3)
    symbolic = ca.interpolant('us76', 'bspline', [knots], values.ravel().tolist(),
                              {'lookup_mode': ['binary']})
    derivative = numeric.derivative()
    return _Spline(knots, table, numeric, symbolic, np.asarray(derivative(knots[0])),
                   np.asarray(derivative(knots[-1])))


# -- models ----------------------------------------------------------------------------------


class _MathOps:
    """Scalar namespace (Python floats, math module): the fast path of numeric scalar calls."""

    symbolic = False
    exp = staticmethod(math.exp)
    log = staticmethod(math.log)
    sqrt = staticmethod(math.sqrt)
    fmin = staticmethod(min)
    fmax = staticmethod(max)


_MATH = _MathOps()


class US76Atmosphere:
    """
    US Standard Atmosphere 1976, 0-1000 km, C2-interpolated (see the module notes).

    Parameters
    ----------
    config
        Tabulation, interpolation and out-of-range policy; defaults of :class:`US76Config`.

    Notes
    -----
    Reference: U.S. Standard Atmosphere, 1976, NOAA-S/T 76-1562, via ``ussa1976``. Agreement with
    the printed Table I (the tests): density within 0.07 % to 500 km, 0.11 % to 750 km and
    0.21 % at 1000 km; temperature within 0.01 K away from the layer breaks (rounded by at most
    0.03 K near them).

    """

    def __init__(self, config: US76Config | None = None) -> None:
        self.config = US76Config() if config is None else config
        self._spline = _us76_spline(self.config)
        self._raise_below = self.config.below_range_policy == 'raise'
        self._h_bottom = float(self._spline.knots_m[0])
        self._h_top = float(self._spline.knots_m[-1])
        self._excess_max = EXTRAPOLATION_CEILING_M - self._h_top
        self._slopes = (tuple(float(s) for s in self._spline.slope_bottom),
                        tuple(float(s) for s in self._spline.slope_top))

    @property
    def knots_m(self) -> np.ndarray:
        """Return the knot altitudes of the interpolating spline [m]."""
        return self._spline.knots_m.copy()

    @property
    def table(self) -> US76Table:
        """Return the tabulated values at :attr:`knots_m` (arrays; do not modify)."""
        return self._spline.table

    def properties(self, altitude_m: Any) -> AtmosphereProperties:
        """
        Free-stream properties at geometric altitude ``altitude_m`` [m].

        Parameters
        ----------
        altitude_m
            Float, numpy array or CasADi SX/MX/DM expression (any shape).

        Returns
        -------
        AtmosphereProperties
            Density [kg/m^3], kinetic temperature [K], pressure [Pa], speed of sound [m/s],
            mean free path [m] and ratio of specific heats, of the same kind and shape.

        Raises
        ------
        ValueError
            For a numeric altitude that is not finite, or below 0 km with
            ``below_range_policy = 'raise'``.

        """
        if is_symbolic(altitude_m):
            return self._symbolic(altitude_m)
        if isinstance(altitude_m, (float, int)) and not isinstance(altitude_m, bool):
            h = float(altitude_m)
            if not (self._h_bottom <= h <= self._h_top):
                self._check(np.asarray(h))
            h_in = min(max(h, self._h_bottom), self._h_top)
            return self._assemble(_MATH, h, h_in, self._spline.numeric(h_in).tolist())
        h_arr = np.asarray(altitude_m, dtype=float)
        self._check(h_arr)
        h_in = np.clip(h_arr, self._h_bottom, self._h_top)
        values = self._spline.numeric(h_in)
        return self._assemble(ops_for(h_arr), h_arr, h_in,
                              [values[..., i] for i in range(len(_CHANNELS))])

    def _check(self, h: np.ndarray) -> None:
        if not np.all(np.isfinite(h)):
            raise ValueError(f'altitude_m: must be finite, got {h!r}')
        if self._raise_below and np.any(h < self._h_bottom):
            raise ValueError(
                f'altitude_m: {np.min(h):g} m is below the US76 lower limit '
                f'{self._h_bottom:g} m (us76.below_range_policy = raise; set it to extrapolate '
                'to accept it)')

    def _symbolic(self, altitude_m: Any) -> AtmosphereProperties:
        shape = altitude_m.shape
        h = ca.reshape(altitude_m, 1, altitude_m.numel())
        h_in = ca.fmin(ca.fmax(h, self._h_bottom), self._h_top)
        values = self._spline.symbolic(h_in)
        channels = [ca.reshape(values[i, :], shape[0], shape[1]) for i in range(len(_CHANNELS))]
        return self._assemble(ops_for(altitude_m), altitude_m,
                              ca.reshape(h_in, shape[0], shape[1]), channels)

    def _assemble(self, xp: Any, h: Any, h_in: Any, channels: list[Any]) -> AtmosphereProperties:
        """Channels at the clamped altitude ``h_in`` -> properties at ``h`` (written once)."""
        log_rho, log_p, temperature, log_mfp, gamma = channels
        if xp is not _MATH or h != h_in:
            (s_rho_lo, _, s_t_lo, _, _), (s_rho_hi, *_) = self._slopes
            below = xp.fmin(h - h_in, 0.0)
            above = xp.fmin(h - h_in, self._excess_max)
            above = xp.fmax(above, 0.0)
            d_log_rho = s_rho_lo * below + s_rho_hi * above
            temperature_in = temperature
            temperature = temperature_in + s_t_lo * below
            log_rho = log_rho + d_log_rho
            log_p = log_p + d_log_rho + xp.log(temperature / temperature_in)
            log_mfp = log_mfp - d_log_rho
        density = xp.exp(log_rho)
        pressure = xp.exp(log_p)
        return AtmosphereProperties(
            density_kg_m3=density, temperature_K=temperature, pressure_Pa=pressure,
            speed_of_sound_m_s=xp.sqrt(gamma * pressure / density),
            mean_free_path_m=xp.exp(log_mfp), ratio_of_specific_heats=gamma)
