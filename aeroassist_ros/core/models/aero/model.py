# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The transition-regime aerodynamic model of a vehicle: Table 1 + panel model + control surfaces.

Body-axis coefficients (FRD, moments about the c.g.) at (alpha, beta, M, Kn, T_inf, deflections)::

    C = G(alpha, beta, M, Kn, T_inf, delta) + R_ext(alpha, beta)

- ``G`` is the local-inclination (panel) model of the reference geometry (:mod:`.panels`) with
  the bridged free-molecular/continuum surface coefficients (:mod:`.rarefied`), control surfaces
  at their deflections;
- ``R`` is a cubic B-spline through ``T - G_ref`` at the grid points of Table 1 (mirrored in
  beta, :mod:`.table`): the printed values ``T`` minus the panel model at the table's condition
  (M_ref = 21, Kn_ref = 0.07, T_ref = 198.64 K, no deflection).

Inside the table (|alpha| <= 45 deg, |beta| <= 10 deg) ``R_ext = R``, so:

- at the reference condition and zero deflection ``C = G_ref + R``: Table 1 exactly at its grid
  points, and between them a smooth interpolation that follows the panel model's shape plus a
  spline of the remainder (a physics-based interpolation; between grid points it differs from
  the plain spline of the table values, ``table``, by at most 9e-4 in C_Z, 7e-5 in C_X and
  4e-5 in C_my, and gives the same (L/D)max, 1.516 at alpha = 20.6 deg);
- elsewhere the body coefficients get the Kn/Mach correction ``G(M, Kn) - G(M_ref, Kn_ref)``
  of the panel model, which vanishes at the reference condition;
- the control-surface increments are ``G(delta) - G(0)``: forces and moments of the deflected
  plates from the same bridged pressure and shear model.

Outside the table (policy): the residual is continued from the nearest table edge with its
slope, the slope fading over ``x0 = aerodynamics.extension_blend_deg``::

    R_ext = R(a_c, b_c) + dR/dalpha (a_c, b_c) h(alpha - a_c) + dR/dbeta (a_c, b_c) h(beta - b_c)

with ``a_c, b_c`` alpha and beta clamped to the table and ``h(x) = x0 tanh(x / x0)``. So the
coefficients are continuous with continuous first derivatives across the table edges, follow the
table's slope just outside, and far outside change like the panel model (the physics of a flat
plate at high incidence), shifted by a bounded amount (|R_alpha| x0). Nothing is clamped
silently: at alpha = 60 deg the normal force keeps growing with sin^2 of the incidence.

Validity: hypersonic flow. In the symbolic functions M is raised to at least 1 and Kn to at
least 0 (the Rayleigh pitot formula and the bridge need them); the numeric path refuses such
inputs with a ValueError naming the argument.

Wind axes (Stevens & Lewis, Eq. 2.3-2; the body-to-wind rotation R3(beta) R2(-alpha))::

    C_D = -(C_X cos a cos b + C_Y sin b + C_Z sin a cos b)
    C_Yw = -C_X cos a sin b + C_Y cos b - C_Z sin a sin b
    C_L = C_X sin a - C_Z cos a

(at beta = 0: C_L = -C_Z cos a + C_X sin a, C_D = -C_X cos a - C_Z sin a).
"""

from __future__ import annotations

import math
import threading
from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from . import heating, rarefied
from .panels import (build_reference_geometry, FlowCondition, panel_loads, ReferenceGeometry,
                     wind_direction_B)
from .table import AeroTable, COEFFICIENT_NAMES, load_table
from ..interfaces import AeroCoefficients, ControlDeflections
from ..vehicle_config import VehicleConfig
from ...earth.constants import DEG
from ...numerics.ops import is_symbolic, ops_for

__all__ = ['TransitionAerodynamics', 'WindCoefficients', 'lift_to_drag_ratio',
           'wind_axes_coefficients']

_INPUT_NAMES = ('alpha_rad', 'beta_rad', 'mach', 'knudsen', 'elevator_rad', 'aileron_rad',
                'rudder_rad', 'freestream_temperature_K')
#: Newton steps of the symbolic (L/D)max search (quadratic convergence from a guess within a few
#: degrees: 6 steps reach machine precision).
_NEWTON_STEPS = 6


class WindCoefficients(NamedTuple):
    """Lift, drag and wind-axis side-force coefficients (see the module docstring)."""

    C_L: Any
    C_D: Any
    C_Yw: Any


def wind_axes_coefficients(coefficients: AeroCoefficients, alpha_rad: Any,
                           beta_rad: Any = 0.0) -> WindCoefficients:
    """
    Lift, drag and side-force coefficients from the body-axis force coefficients.

    Parameters
    ----------
    coefficients
        Body FRD coefficients (only C_X, C_Y, C_Z are used).
    alpha_rad, beta_rad
        Angle of attack and sideslip [rad].

    """
    xp = ops_for(coefficients.C_X, alpha_rad, beta_rad)
    ca_, sa = xp.cos(alpha_rad), xp.sin(alpha_rad)
    cb, sb = xp.cos(beta_rad), xp.sin(beta_rad)
    cx, cy, cz = coefficients.C_X, coefficients.C_Y, coefficients.C_Z
    return WindCoefficients(C_L=cx * sa - cz * ca_,
                            C_D=-(cx * ca_ * cb + cy * sb + cz * sa * cb),
                            C_Yw=-cx * ca_ * sb + cy * cb - cz * sa * sb)


def lift_to_drag_ratio(coefficients: AeroCoefficients, alpha_rad: Any,
                       beta_rad: Any = 0.0) -> Any:
    """Aerodynamic efficiency C_L / C_D (the paper's Fig. 5 "efficiency")."""
    wind = wind_axes_coefficients(coefficients, alpha_rad, beta_rad)
    return wind.C_L / wind.C_D


class TransitionAerodynamics:
    """
    Aerodynamic and aerothermodynamic model of a vehicle configuration (AerodynamicModel).

    Parameters
    ----------
    config
        A validated :class:`~..vehicle.VehicleConfig`.

    Attributes
    ----------
    reference_area_m2, moment_reference_length_m, knudsen_reference_length_m
        S, l (all three moments) and l_ref of Kn = lambda / l_ref.
    table
        The Table 1 interpolant.
    geometry
        The reference panel geometry.

    """

    def __init__(self, config: VehicleConfig) -> None:
        aero, geo, surfaces = config.aerodynamics, config.geometry, config.control_surfaces
        self.config = config
        self.reference_area_m2 = aero.reference_area_m2
        self.moment_reference_length_m = aero.moment_reference_length_m
        self.knudsen_reference_length_m = aero.knudsen_reference_length_m
        self.table: AeroTable = load_table(
            aero.table_file, (1.0, 1.0, 1.0, aero.table_rolling_moment_factor, 1.0, 1.0))
        S = aero.reference_area_m2
        self.geometry: ReferenceGeometry = build_reference_geometry(
            length_m=aero.overall_length_m, span_m=aero.span_m, area_m2=S,
            nose_height_m=geo.nose_height_m, base_height_m=geo.base_height_m,
            cg_from_nose_m=geo.cg_from_nose_m, cg_above_bottom_m=geo.cg_above_bottom_m,
            fin_area_m2=geo.fin_area_m2,
            elevator=(surfaces.elevator.area_fraction * S, surfaces.elevator.chord_m),
            aileron=(0.5 * surfaces.aileron.area_fraction * S, surfaces.aileron.chord_m),
            rudder=(surfaces.rudder.area_fraction * S, surfaces.rudder.chord_m))
        self._functions: dict[str, ca.Function] = {}
        self._evaluator: _NumericEvaluator | None = None

    # -- panel model ------------------------------------------------------------------------

    def flow_condition(self, mach: Any, knudsen: Any, freestream_temperature_K: Any
                       ) -> FlowCondition:
        """Parameters of the bridged surface coefficients at one free-stream condition."""
        aero = self.config.aerodynamics
        xp = ops_for(mach, knudsen, freestream_temperature_K)
        gamma = aero.ratio_of_specific_heats
        mach_eff = xp.fmax(mach, 1.0)
        return FlowCondition(
            speed_ratio=rarefied.speed_ratio(mach_eff, gamma),
            wall_to_freestream_temperature=aero.wall_temperature_K / freestream_temperature_K,
            cp_max=rarefied.stagnation_pressure_coefficient(mach_eff, gamma),
            continuum_weight=rarefied.bridging_weight(xp.fmax(knudsen, 0.0)),
            sigma_n=aero.normal_momentum_accommodation,
            sigma_t=aero.tangential_momentum_accommodation,
            skin_friction=aero.continuum_skin_friction)

    def panel_coefficients(self, alpha_rad: Any, beta_rad: Any, mach: Any, knudsen: Any,
                           controls: ControlDeflections = ControlDeflections(),
                           freestream_temperature_K: Any = 200.0) -> AeroCoefficients:
        """
        Coefficients of the reference panel geometry alone, G (no Table 1).

        Written once against ``xp``: floats, numpy arrays (any broadcastable shapes) or CasADi
        symbols.
        """
        xp = ops_for(alpha_rad, beta_rad, mach, knudsen, freestream_temperature_K, *controls)
        flow = self.flow_condition(mach, knudsen, freestream_temperature_K)
        panels = self.geometry.panels(xp, controls.elevator_rad, controls.aileron_rad,
                                      controls.rudder_rad)
        force, moment = panel_loads(xp, panels, wind_direction_B(xp, alpha_rad, beta_rad), flow)
        S = self.reference_area_m2
        Sl = S * self.moment_reference_length_m
        return AeroCoefficients(force[0] / S, force[1] / S, force[2] / S,
                                moment[0] / Sl, moment[1] / Sl, moment[2] / Sl)

    # -- full model, symbolic ---------------------------------------------------------------

    def _expression(self, alpha: Any, beta: Any, mach: Any, knudsen: Any, controls: Any,
                    temperature: Any) -> Any:
        """Build the CasADi expression of the six total coefficients (module docstring)."""
        aero = self.config.aerodynamics
        residual = self.residual_interpolant
        (a_lo, a_hi), (b_lo, b_hi) = self.table.alpha_range_rad, self.table.beta_range_rad
        a_c = ca.fmin(ca.fmax(alpha, a_lo), a_hi)
        b_c = ca.fmin(ca.fmax(beta, b_lo), b_hi)
        point = ca.vertcat(a_c, b_c)
        value = residual(point)
        x0 = aero.extension_blend_deg * DEG
        h_alpha = x0 * ca.tanh((alpha - a_c) / x0)
        h_beta = x0 * ca.tanh((beta - b_c) / x0)
        slope = self._residual_slope_function()(point)
        extension = value + slope[:, 0] * h_alpha + slope[:, 1] * h_beta
        if aero.model == 'table':
            # Table 1 at its own condition at every flight condition (vehicle key docstring).
            mach, knudsen = aero.table_mach, aero.table_knudsen
            temperature = aero.table_freestream_temperature_K
        body = ca.vertcat(*self.panel_coefficients(alpha, beta, mach, knudsen, controls,
                                                   temperature))
        return body + extension

    @property
    def residual_interpolant(self) -> ca.Function:
        """
        B-spline of R = T - G_ref on the Table 1 grid (mirrored in beta), [alpha; beta] -> 6.

        G_ref is the panel model at the table's condition without deflection, so that
        ``G_ref + R`` reproduces Table 1 exactly at its grid points and interpolates it between
        them with the panel model's shape plus a smooth spline of the remainder.
        """
        if 'residual' not in self._functions:
            aero = self.config.aerodynamics
            alpha, beta = np.meshgrid(self.table.alpha_grid_rad, self.table.beta_grid_rad,
                                      indexing='ij')
            ref = np.stack(self.panel_coefficients(
                alpha, beta, aero.table_mach, aero.table_knudsen, ControlDeflections(),
                aero.table_freestream_temperature_K), axis=-1)
            residual = self.table.values - ref
            flat = residual.transpose(1, 0, 2).reshape(-1)
            self._functions['residual'] = ca.interpolant(
                'aero_table_residual', 'bspline',
                [self.table.alpha_grid_rad.tolist(), self.table.beta_grid_rad.tolist()],
                flat.tolist())
        return self._functions['residual']

    def _residual_slope_function(self) -> ca.Function:
        """Jacobian of :attr:`residual_interpolant`, [alpha; beta] -> 6x2."""
        if 'residual_slope' not in self._functions:
            point = ca.SX.sym('point', 2)
            self._functions['residual_slope'] = ca.Function(
                'aero_table_residual_slope', [point],
                [ca.jacobian(self.residual_interpolant(point), point)])
        return self._functions['residual_slope']

    def coefficient_function(self) -> ca.Function:
        """
        ``casadi.Function`` of the total coefficients (SX, cached).

        ``aero_coefficients(alpha_rad, beta_rad, mach, knudsen, elevator_rad, aileron_rad,
        rudder_rad, freestream_temperature_K) -> coefficients`` (6x1: C_X, C_Y, C_Z, C_mx,
        C_my, C_mz). Row-vector arguments evaluate many points at once.
        """
        if 'coefficients' not in self._functions:
            syms = [ca.SX.sym(n) for n in _INPUT_NAMES]
            a, b, m, kn, de, da, dr, t = syms
            expr = self._expression(a, b, m, kn, ControlDeflections(de, da, dr), t)
            self._functions['coefficients'] = ca.Function(
                'aero_coefficients', syms, [expr], list(_INPUT_NAMES), ['coefficients'],
                {'cse': True})
        return self._functions['coefficients']

    def _numeric(self) -> _NumericEvaluator:
        if self._evaluator is None:
            x = ca.SX.sym('inputs', len(_INPUT_NAMES))
            expr = self.coefficient_function()(*(x[i] for i in range(len(_INPUT_NAMES))))
            self._evaluator = _NumericEvaluator(ca.Function(
                'aero_coefficients_vector', [x], [expr], ['inputs'], ['coefficients'],
                {'cse': True}))
        return self._evaluator

    # -- AerodynamicModel ---------------------------------------------------------------------

    def coefficients(self, alpha_rad: Any, beta_rad: Any, mach: Any, knudsen: Any,
                     controls: ControlDeflections = ControlDeflections(),
                     freestream_temperature_K: Any = 200.0) -> AeroCoefficients:
        """
        Total body-axis coefficients: Table 1 body with Kn/M correction plus control surfaces.

        Parameters
        ----------
        alpha_rad, beta_rad
            Angle of attack and sideslip [rad].
        mach, knudsen
            Free-stream Mach (>= 1) and Knudsen (>= 0) numbers [1].
        controls
            Elevator, aileron, rudder deflections [rad] (signs: :mod:`..aerodynamics`).
        freestream_temperature_K
            Free-stream temperature [K] (T_w / T_inf of the free-molecular terms).

        Returns
        -------
        AeroCoefficients
            Floats for float inputs, arrays of the broadcast shape for arrays, CasADi
            expressions (1x1, or 1xn for row vectors) for CasADi inputs.

        Raises
        ------
        ValueError
            Numeric inputs that are not finite, M < 1, Kn < 0 or T_inf <= 0.

        """
        args = (alpha_rad, beta_rad, mach, knudsen, *controls, freestream_temperature_K)
        if any(is_symbolic(x) for x in args):
            out = self.coefficient_function()(*args)
            return AeroCoefficients(*(out[i, :] for i in range(6)))
        return AeroCoefficients(*self._numeric()(args))

    def heat_rate_W_m2(self, density_kg_m3: Any, speed_m_s: Any, mach: Any, knudsen: Any,
                       freestream_temperature_K: Any = 200.0) -> Any:
        """
        Stagnation-region heat-transfer rate [W/m^2] (:func:`.heating.heat_rate_W_m2`).

        Bridged between the free-molecular value (alpha_e rho V^3 / 2 at large speed ratio)
        and the Sutton-Graves continuum value, with this vehicle's R_N, k, T_w and alpha_e.
        """
        aero, heat = self.config.aerodynamics, self.config.heating
        return heating.heat_rate_W_m2(
            density_kg_m3, speed_m_s, mach, knudsen, freestream_temperature_K,
            wall_temperature_K=aero.wall_temperature_K, nose_radius_m=heat.nose_radius_m,
            sutton_graves_constant=heat.sutton_graves_constant,
            gamma=aero.ratio_of_specific_heats, alpha_e=aero.energy_accommodation,
            alpha_e_internal=aero.internal_energy_accommodation)

    def wall_temperature_K(self, heat_rate_W_m2: Any) -> Any:
        """Radiative-equilibrium wall temperature [K] for a heat rate [W/m^2]."""
        return heating.wall_temperature_K(heat_rate_W_m2, self.config.heating.emissivity)

    # -- conveniences -------------------------------------------------------------------------

    def knudsen_number(self, mean_free_path_m: Any) -> Any:
        """Kn = lambda / l_ref with this vehicle's Knudsen reference length."""
        return mean_free_path_m / self.knudsen_reference_length_m

    def wind_coefficients(self, alpha_rad: Any, beta_rad: Any, mach: Any, knudsen: Any,
                          controls: ControlDeflections = ControlDeflections(),
                          freestream_temperature_K: Any = 200.0) -> WindCoefficients:
        """Lift, drag and side-force coefficients of the total model (module docstring)."""
        c = self.coefficients(alpha_rad, beta_rad, mach, knudsen, controls,
                              freestream_temperature_K)
        return wind_axes_coefficients(c, alpha_rad, beta_rad)

    def lift_to_drag(self, alpha_rad: Any, mach: Any, knudsen: Any,
                     freestream_temperature_K: Any = 200.0, beta_rad: Any = 0.0,
                     controls: ControlDeflections = ControlDeflections()) -> Any:
        """Aerodynamic efficiency C_L / C_D of the total model."""
        wind = self.wind_coefficients(alpha_rad, beta_rad, mach, knudsen, controls,
                                      freestream_temperature_K)
        return wind.C_L / wind.C_D

    def _max_ld_function(self) -> ca.Function:
        """Unrolled Newton iteration on d(L/D)/d(alpha) = 0 at beta = 0, no deflection."""
        if 'max_ld' not in self._functions:
            names = ('alpha_rad', 'mach', 'knudsen', 'freestream_temperature_K')
            alpha, m, kn, t = (ca.SX.sym(n) for n in names)
            coefficients = self.coefficient_function()
            a = ca.SX.sym('a')
            c = coefficients(a, 0.0, m, kn, 0.0, 0.0, 0.0, t)
            ld = lift_to_drag_ratio(AeroCoefficients(*(c[i] for i in range(6))), a)
            d1 = ca.jacobian(ld, a)
            d2 = ca.jacobian(d1, a)
            step = ca.Function('ld_newton_step', [a, m, kn, t], [a - d1 / d2])
            ld_of = ca.Function('ld', [a, m, kn, t], [ld, d1, d2])
            x = alpha
            for _ in range(_NEWTON_STEPS):
                x = step(x, m, kn, t)
            value, slope, curvature = ld_of(x, m, kn, t)
            self._functions['max_ld'] = ca.Function(
                'max_lift_to_drag', [alpha, m, kn, t], [value, x, slope, curvature],
                ['alpha_guess_rad', 'mach', 'knudsen', 'freestream_temperature_K'],
                ['ld_max', 'alpha_rad', 'slope', 'curvature'])
        return self._functions['max_ld']

    def max_lift_to_drag(self, mach: Any, knudsen: Any, freestream_temperature_K: Any = 200.0,
                         alpha_guess_rad: Any = None) -> tuple[Any, Any]:
        """
        Maximum aerodynamic efficiency (C_L/C_D)max and its angle of attack, at beta = 0.

        The paper's Fig. 5 plots both along the trajectory. The maximum is the root of
        d(L/D)/d(alpha) found by Newton's method: numerically from the best point of a 1-deg
        scan of [0, 45] deg (checked to be a maximum), symbolically from ``alpha_guess_rad``
        (default 20 deg) with a fixed number of steps, so that CasADi differentiates the result
        (the derivative of a converged Newton iteration is the implicit-function derivative).

        Returns
        -------
        tuple
            ((L/D)max, alpha at (L/D)max [rad]): floats, arrays of the broadcast shape, or
            CasADi expressions.

        Raises
        ------
        RuntimeError
            Numeric case: Newton's method does not converge to a maximum.

        """
        function = self._max_ld_function()
        if any(is_symbolic(x) for x in (mach, knudsen, freestream_temperature_K,
                                        alpha_guess_rad)):
            guess = 20.0 * DEG if alpha_guess_rad is None else alpha_guess_rad
            value, alpha = function(guess, mach, knudsen, freestream_temperature_K)[:2]
            return value, alpha
        arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (
            mach, knudsen, freestream_temperature_K)))
        shape = arrays[0].shape
        values, alphas = np.empty(shape), np.empty(shape)
        scan = np.radians(np.arange(0.0, 45.5, 1.0))
        for index in np.ndindex(shape):
            m, kn, t = (float(a[index]) for a in arrays)
            _check_numeric(_INPUT_NAMES[2:4], (m, kn))
            ld_scan = self.lift_to_drag(scan, m, kn, t)
            guess = float(scan[int(np.argmax(ld_scan))]) if alpha_guess_rad is None \
                else float(alpha_guess_rad)
            value, alpha, slope, curvature = (float(v) for v in function(guess, m, kn, t))
            if not (math.isfinite(alpha) and abs(slope) < 1e-8 and curvature < 0.0):
                raise RuntimeError(f'(L/D)max search did not converge at M = {m}, Kn = {kn}, '
                                   f'T = {t} K (alpha {math.degrees(alpha):.3f} deg, '
                                   f'slope {slope:.2e})')
            values[index], alphas[index] = value, alpha
        if shape == ():
            return float(values), float(alphas)
        return values, alphas


#: Lowest admissible value of the numeric inputs (exclusive for the temperature).
_LOWER_BOUNDS = {'mach': (1.0, False), 'knudsen': (0.0, False),
                 'freestream_temperature_K': (0.0, True)}


def _check_numeric(names: tuple[str, ...], values: tuple[Any, ...]) -> None:
    """Raise ValueError naming the first input that is not finite or below its bound."""
    for name, value in zip(names, values):
        array = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(array)):
            raise ValueError(f'aerodynamic model: {name} is not finite ({value!r})')
        if name in _LOWER_BOUNDS and array.size:
            bound, strict = _LOWER_BOUNDS[name]
            low = float(array.min())
            if low < bound or (strict and low <= bound):
                raise ValueError(f'aerodynamic model: {name} = {low} is outside the model '
                                 f'(must be {">" if strict else ">="} {bound:g}; hypersonic '
                                 'transition-regime model)')


class _NumericEvaluator:
    """
    Numeric evaluation of the vector-input coefficient function with little call overhead.

    Floats go through CasADi's buffer interface (preallocated arrays, no conversion; guarded
    by a lock, so one model may be shared between threads); arrays through one mapped call.
    """

    def __init__(self, function: ca.Function) -> None:
        self.function = function
        self._inputs = np.zeros(len(_INPUT_NAMES))
        self._outputs = np.zeros(6)
        self._buffer, self._evaluate = function.buffer()
        # The casadi stubs list (buffer, size); the SWIG typemap takes one buffer object.
        self._buffer.set_arg(0, memoryview(self._inputs))  # type: ignore[call-arg,arg-type]
        self._buffer.set_res(0, memoryview(self._outputs))  # type: ignore[call-arg,arg-type]
        self._lock = threading.Lock()

    def __call__(self, args: tuple[Any, ...]) -> list[Any]:
        if not all(isinstance(a, (float, int)) for a in args) and all(
                np.ndim(a) == 0 for a in args):
            args = tuple(float(a) for a in args)
        if all(isinstance(a, (float, int)) for a in args):
            for name, value in zip(_INPUT_NAMES, args):
                if not math.isfinite(value):
                    raise ValueError(f'aerodynamic model: {name} is not finite ({value!r})')
            if args[2] < 1.0 or args[3] < 0.0 or args[7] <= 0.0:
                _check_numeric(_INPUT_NAMES, args)
            with self._lock:
                self._inputs[:] = args
                self._evaluate()
                return self._outputs.tolist()
        _check_numeric(_INPUT_NAMES, args)
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in args))
        shape = arrays[0].shape
        if arrays[0].size == 0:
            return [np.zeros(shape) for _ in COEFFICIENT_NAMES]
        stacked = np.stack([a.reshape(-1) for a in arrays])
        out = self.function(stacked).full()
        return [out[i].reshape(shape) for i in range(6)]
