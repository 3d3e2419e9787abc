# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The trimmed vehicle: the aerodynamic model with the elevator that zeroes the pitching moment.

DESIGN.md 4.13: the point-mass planning model must fly the vehicle the 6-DOF inverse simulation
will fly, so its lift and drag are those of the **trimmed** vehicle: at each angle of attack,
Mach and Knudsen number (zero sideslip, ailerons and rudder neutral) the elevator deflection
delta_e*(alpha, M, Kn) that solves C_my(alpha, 0, M, Kn, delta_e) = 0, and the six coefficients
at that deflection. With thrust along the body x axis through the c.g. (DESIGN.md 4.9) the
thrust has no pitching moment, and the slow rotation of a gliding vehicle (q of order the orbital
rate, 1e-3 rad/s) needs a moment four orders of magnitude below what a degree of elevator gives,
so C_my = 0 is the trim condition of the planned flight (Etkin and Reid, Dynamics of Flight,
section 2.4; the rate terms are left to the inverse simulation).

How delta_e* is represented (a smooth trim table): the root of C_my = 0 nearest to zero
deflection (bracketed by a scan of the deflection range, then safeguarded Newton steps with exact
derivatives), for a grid of (alpha, log10 Kn, M) at the table's free-stream temperature (where
no deflection trims, the limit with the smaller moment), then a cubic B-spline of the solutions,
clamped to the deflection limits. The table is computed once per vehicle and kept in the cache
folder of :mod:`..compiled` (about 2 s to compute). It covers Kn from 1e-5 to 1 (clamped
outside: the bridging weight is 1 - 7e-6 below 1e-5, and above Kn = 1 the dynamic pressure of
the pass is below 50 Pa even for the rarefied vehicle variant) and M from 10 to 34. The
planner's expressions therefore stay one B-spline plus one evaluation of the aerodynamic model,
smooth with exact first and second derivatives for IPOPT (an exact trim condition in the
program would add a control and a path equality per point). The C_my left by the interpolated
deflection, and by the free-stream temperature differing from the table's, is checked by the
tests: below 1e-5 over the planned pass, what 0.02 deg of elevator gives (6e-4 per degree).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from typing import Any

import casadi as ca
import numpy as np

from ..interfaces import AeroCoefficients, ControlDeflections
from ...earth.constants import DEG
from ...numerics.compiled import cache_dir
from ...numerics.ops import is_symbolic

__all__ = ['TrimmedAerodynamics']

#: Safeguarded Newton iterations inside the 5-deg bracket (C_my is close to linear in delta_e
#: there: 4 reach 1e-12 rad).
_NEWTON_ITERATIONS = 30
#: Version of the cached trim tables (bump when the algorithm changes).
_CACHE_VERSION = 1


class TrimmedAerodynamics:
    """
    An aerodynamic model flown at the trim elevator: ``coefficients`` with C_my = 0 (module docs).

    It satisfies :class:`~aeroassist_ros.core.models.interfaces.AerodynamicModel`, so the
    point-mass
    equations take it in place of the vehicle's model. Deflections passed to
    :meth:`coefficients` are increments about the trim (zero: the trimmed vehicle).

    Parameters
    ----------
    base
        The vehicle's model (:class:`~.model.TransitionAerodynamics`): ``coefficient_function``
        with the elevator as its fifth input.
    elevator_limits_rad
        (lowest, highest) elevator deflection [rad].
    alpha_range_rad
        Angles of attack the table covers [rad] (clamped outside).
    knudsen_range
        Knudsen numbers the table covers (log-spaced; clamped outside).
    mach_range
        Mach numbers the table covers (clamped outside).
    alpha_step_rad, log_knudsen_step, mach_points
        Grid spacing in alpha [rad] and log10 Kn, and the number of Mach points.

    """

    def __init__(self, base: Any, elevator_limits_rad: tuple[float, float],
                 alpha_range_rad: tuple[float, float] = (-15.0 * DEG, 50.0 * DEG),
                 knudsen_range: tuple[float, float] = (1e-5, 1.0),
                 mach_range: tuple[float, float] = (10.0, 34.0),
                 alpha_step_rad: float = 1.0 * DEG, log_knudsen_step: float = 0.25,
                 mach_points: int = 4) -> None:
        low, high = elevator_limits_rad
        if not low < high:
            raise ValueError(f'TrimmedAerodynamics: elevator limits {elevator_limits_rad} are '
                             'not increasing')
        self.base = base
        self.reference_area_m2 = base.reference_area_m2
        self.moment_reference_length_m = base.moment_reference_length_m
        self.knudsen_reference_length_m = base.knudsen_reference_length_m
        self.elevator_limits_rad = (float(low), float(high))
        count = int(round((alpha_range_rad[1] - alpha_range_rad[0]) / alpha_step_rad)) + 1
        self.alpha_grid_rad = np.linspace(alpha_range_rad[0], alpha_range_rad[1], count)
        log_lo, log_hi = math.log10(knudsen_range[0]), math.log10(knudsen_range[1])
        count = int(round((log_hi - log_lo) / log_knudsen_step)) + 1
        self.log_knudsen_grid = np.linspace(log_lo, log_hi, count)
        self.mach_grid = np.linspace(mach_range[0], mach_range[1], mach_points)
        self.freestream_temperature_K = float(
            base.config.aerodynamics.table_freestream_temperature_K)
        self.elevator_grid_rad = self._solve_grid()
        self._spline = ca.interpolant(
            'trim_elevator', 'bspline',
            [self.alpha_grid_rad.tolist(), self.log_knudsen_grid.tolist(),
             self.mach_grid.tolist()],
            self.elevator_grid_rad.transpose(2, 1, 0).ravel().tolist())

    # -- the table --------------------------------------------------------------------------

    def _solve_grid(self) -> np.ndarray:
        """
        Trim deflections on the grid [rad], shape (alpha, log Kn, M), cached on disk.

        For each point: C_my on a scan of the deflection range (every 5 deg), the sign change
        nearest to zero deflection brackets the root, then Newton steps kept inside the
        bracket (bisection when a step leaves it) to 1e-12 rad. Without a sign change the
        limit with the smaller |C_my| (the vehicle cannot trim there).
        """
        key = hashlib.sha256(json.dumps([
            self.base.config.to_mapping() if hasattr(self.base.config, 'to_mapping')
            else repr(self.base.config), self.elevator_limits_rad,
            self.alpha_grid_rad.tolist(), self.log_knudsen_grid.tolist(),
            self.mach_grid.tolist(), self.freestream_temperature_K, _CACHE_VERSION],
            sort_keys=True, default=repr).encode()).hexdigest()[:16]
        path = cache_dir() / f'trim_elevator_{key}.npy'
        shape = (self.alpha_grid_rad.size, self.log_knudsen_grid.size, self.mach_grid.size)
        try:
            cached = np.load(path)
            if cached.shape == shape and np.all(np.isfinite(cached)):
                return cached
        except (OSError, ValueError):
            pass
        grid = self._solve(shape)
        partial = path.with_name(f'{path.stem}.{os.getpid()}.partial.npy')
        try:
            np.save(partial, grid)
            os.replace(partial, path)
        except OSError:
            pass
        return grid

    def _solve(self, shape: tuple[int, int, int]) -> np.ndarray:
        alpha, log_kn, mach = np.meshgrid(self.alpha_grid_rad, self.log_knudsen_grid,
                                          self.mach_grid, indexing='ij')
        a, kn, m = alpha.ravel(), 10.0 ** log_kn.ravel(), mach.ravel()
        t = np.full(a.size, self.freestream_temperature_K)
        de = ca.SX.sym('de')
        syms = [ca.SX.sym(n) for n in ('a', 'm', 'kn', 't')]
        c_my = self.base.coefficient_function()(syms[0], 0.0, syms[1], syms[2], de, 0.0, 0.0,
                                                syms[3])[4]
        moment = ca.Function('trim_moment', [de, *syms], [c_my])
        newton = ca.Function('trim_newton', [de, *syms], [c_my, ca.jacobian(c_my, de)])
        low, high = self.elevator_limits_rad
        scan = np.linspace(low, high, max(3, int(math.ceil((high - low) / (5.0 * DEG))) + 1))
        values = np.stack([np.asarray(moment(np.full(a.size, d), a, m, kn, t)).ravel()
                           for d in scan], axis=1)
        change = np.sign(values[:, :-1]) * np.sign(values[:, 1:]) <= 0.0
        centre = 0.5 * (scan[:-1] + scan[1:])
        distance = np.where(change, np.abs(centre)[None, :], np.inf)
        j = np.argmin(distance, axis=1)
        has_root = np.isfinite(distance[np.arange(a.size), j])
        lo, hi = scan[j], scan[j + 1]
        f_lo = values[np.arange(a.size), j]
        delta = 0.5 * (lo + hi)
        for _ in range(_NEWTON_ITERATIONS):
            value, slope = (np.asarray(v).ravel() for v in newton(delta, a, m, kn, t))
            same = np.sign(value) == np.sign(f_lo)
            lo, f_lo = np.where(same, delta, lo), np.where(same, value, f_lo)
            hi = np.where(same, hi, delta)
            safe = np.where(np.abs(slope) > 1e-15, slope, 1e-15)
            step = delta - value / safe
            inside = (step > np.minimum(lo, hi)) & (step < np.maximum(lo, hi))
            delta = np.where(inside, step, 0.5 * (lo + hi))
        ends = np.stack([np.abs(values[:, 0]), np.abs(values[:, -1])], axis=1)
        saturated = np.where(np.argmin(ends, axis=1) == 0, low, high)
        return np.where(has_root, delta, saturated).reshape(shape)

    def trim_elevator_rad(self, alpha_rad: Any, mach: Any, knudsen: Any) -> Any:
        """
        Trim elevator deflection delta_e*(alpha, M, Kn) [rad] (the B-spline of the table).

        Numeric (floats or arrays, broadcast) or symbolic; inputs outside the table are
        clamped to its edges.
        """
        a_lo, a_hi = float(self.alpha_grid_rad[0]), float(self.alpha_grid_rad[-1])
        k_lo, k_hi = float(self.log_knudsen_grid[0]), float(self.log_knudsen_grid[-1])
        m_lo, m_hi = float(self.mach_grid[0]), float(self.mach_grid[-1])
        if any(is_symbolic(v) for v in (alpha_rad, mach, knudsen)):
            point = ca.vertcat(ca.fmin(ca.fmax(alpha_rad, a_lo), a_hi),
                               ca.fmin(ca.fmax(ca.log10(ca.fmax(knudsen, 1e-300)), k_lo), k_hi),
                               ca.fmin(ca.fmax(mach, m_lo), m_hi))
            low, high = self.elevator_limits_rad
            return ca.fmin(ca.fmax(self._spline(point), low), high)
        arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float)
                                       for v in (alpha_rad, mach, knudsen)))
        shape = arrays[0].shape
        points = np.vstack([np.clip(arrays[0].ravel(), a_lo, a_hi),
                            np.clip(np.log10(np.maximum(arrays[2].ravel(), 1e-300)), k_lo, k_hi),
                            np.clip(arrays[1].ravel(), m_lo, m_hi)])
        values = np.clip(np.asarray(self._spline(points)).ravel(), *self.elevator_limits_rad)
        return float(values[0]) if shape == () else values.reshape(shape)

    # -- AerodynamicModel -------------------------------------------------------------------

    def coefficients(self, alpha_rad: Any, beta_rad: Any, mach: Any, knudsen: Any,
                     controls: ControlDeflections = ControlDeflections(),
                     freestream_temperature_K: Any = 200.0) -> AeroCoefficients:
        """Body-axis coefficients of the base model at delta_e* + ``controls.elevator_rad``."""
        trimmed = ControlDeflections(
            self.trim_elevator_rad(alpha_rad, mach, knudsen) + controls.elevator_rad,
            controls.aileron_rad, controls.rudder_rad)
        return self.base.coefficients(alpha_rad, beta_rad, mach, knudsen, trimmed,
                                      freestream_temperature_K)

    def heat_rate_W_m2(self, density_kg_m3: Any, speed_m_s: Any, mach: Any, knudsen: Any,
                       freestream_temperature_K: Any = 200.0) -> Any:
        """Stagnation heat rate [W/m^2] of the base model (trim does not change it)."""
        return self.base.heat_rate_W_m2(density_kg_m3, speed_m_s, mach, knudsen,
                                        freestream_temperature_K)

    def wall_temperature_K(self, heat_rate_W_m2: Any) -> Any:
        """Radiative-equilibrium wall temperature [K] of the base model."""
        return self.base.wall_temperature_K(heat_rate_W_m2)

    def knudsen_number(self, mean_free_path_m: Any) -> Any:
        """Kn = lambda / l_ref of the base model."""
        return self.base.knudsen_number(mean_free_path_m)
