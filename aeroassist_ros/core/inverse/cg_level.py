# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The c.g. level of the inverse simulation (paper Appendix B; the method: :mod:`.engine`).

Outputs of the c.g. (speed, altitude, latitude, Delta i) differentiated to their relative
degree, the stable error dynamics of the laws, and the Newton (nominal) or Newton-KKT
(redundant, eq. B4) solve for the pseudo-controls alpha, beta, sigma, the throttle and the trim
deflections. :class:`CgLevel` is one half of :class:`~.engine.InverseSimulation`.
"""

from __future__ import annotations

import math
from typing import Any

import casadi as ca
import numpy as np

from .base import EngineBase, InverseError, OUTPUT_SCALE
from .config import InverseConfig
from .laws import law_expression, profile_expression
from ..dynamics.common import BufferedFunction
from ..dynamics.rigid_body import rigid_body_loads
from ..earth.attitude import dcm_BN_from_flight_angles, speed_and_path_angles
from ..earth.frames import cross3, dcm_NE, Earth, ecef_to_spherical, matmul, norm3


__all__ = ['CgLevel']

#: Newton-KKT solves of the unrolled c.g. iteration (redundant problems; see
#: :meth:`CgLevel._build_cg_unrolled`): the iterative solver takes 2 to 4 on case 3.
_UNROLLED_ITERATIONS = 5


class CgLevel(EngineBase):
    """The c.g. level: builds its functions and solves them at each step."""

    def _loads(self, r: Any, v: Any, mass: Any, alpha: Any, beta: Any, sigma: Any,
               thrust: Any, deflections: Any) -> tuple[Any, Any]:
        lat, lon, _ = ecef_to_spherical(r)
        c_ne = dcm_NE(lat, lon)
        _, gamma, heading = speed_and_path_angles(matmul(c_ne, v))
        c_be = matmul(dcm_BN_from_flight_angles(alpha, beta, gamma, heading, sigma), c_ne)
        u = ca.vertcat(thrust, deflections)
        return rigid_body_loads(r, v, c_be, mass, u, self.model.aerodynamics,
                                self.model.atmosphere, self.earth)

    def _build_cg_level(self) -> None:
        cfg = self.config
        t = ca.SX.sym('t')
        x = ca.SX.sym('x', 14)
        z = ca.SX.sym('z', self.nz)
        direction = ca.SX.sym('d', 2)
        r, v, mass = x[0:3], x[3:6], x[13]
        alpha, beta, sigma, throttle = z[0], z[1], z[2], z[3]
        thrust = throttle * self.propulsion.thrust_max_N
        # Surface forces at the c.g. level: those of the deflections applied, low-pass
        # filtered (``surface_force_time_constant_s``; 0 neglects them, the paper's hypothesis
        # of force coefficients independent of the control angles). Unfiltered, they close a
        # loop alpha* -> delta_e -> surface force -> alpha* whose gain exceeds one where the
        # Newtonian panels lose effectiveness (zero local incidence) and the attitude
        # oscillates; neglected, the steady surface drag is missing from the plan of an
        # optimal trajectory and the speed drifts where the thrust is zero (it cannot brake).
        surface = ca.SX.sym('delta_filtered', 3)
        accel, _ = self._loads(r, v, mass, alpha, beta, sigma, thrust, surface)
        trim = ca.SX.zeros(3)
        for k, i in enumerate(self.trim_surfaces):
            trim[i] = z[4 + k]
        laws = _law_expressions(cfg, t, self.profiles)
        self.law_names = list(laws)
        # Relative degree of each c.g. output and its derivatives along the translation.
        self.relative_degree: dict[str, int] = {}
        output_derivatives: dict[str, list[ca.SX]] = {}
        for name in self.cg_outputs:
            y = _translational_output(name, r, v, direction, self.earth)
            derivatives = [y]
            while True:
                last = derivatives[-1]
                nxt = ca.jacobian(last, r) @ v + ca.jacobian(last, v) @ accel
                derivatives.append(nxt)
                if ca.depends_on(nxt, z):
                    break
                if len(derivatives) > 3:
                    raise ValueError(f'output {name}: the controls do not reach it within three '
                                     'derivatives')
            self.relative_degree[name] = len(derivatives) - 1
            output_derivatives[name] = derivatives
        for name in ('angle_of_attack', 'sideslip', 'bank_angle'):
            if name in laws:
                self.relative_degree[name] = 0
        # The laws enter the per-step functions as inputs, not as constants: each law has the
        # slots y, y', ..., y^(r+1) (evaluated in :meth:`law_values`), so the compiled functions
        # depend on the problem's structure only, not on the laws' numbers (a new plan or a
        # --set of a law reuses them).
        self.law_slots: dict[str, slice] = {}
        start = 0
        for name in self.law_names:
            size = self.relative_degree[name] + 2
            self.law_slots[name] = slice(start, start + size)
            start += size
        self._law_size = start
        law_in = ca.SX.sym('laws', start)
        law_rate = ca.SX.zeros(start)
        for block in self.law_slots.values():
            for k in range(block.start, block.stop - 1):
                law_rate[k] = law_in[k + 1]
        self._law_eval = self._law_function(laws, t)

        residuals: list[ca.SX] = []
        for name in self.cg_outputs:
            section = getattr(cfg.outputs, name)
            degree = self.relative_degree[name]
            derivatives = output_derivatives[name]
            law_derivs = [law_in[self.law_slots[name].start + j] for j in range(degree + 1)]
            gains = _error_gains(degree, section.bandwidth_rad_s, section.damping)
            target = law_derivs[degree] + sum(
                gains[j] * (law_derivs[j] - derivatives[j]) for j in range(degree))
            residuals.append((derivatives[degree] - target) * OUTPUT_SCALE[name])
        for name, index in (('angle_of_attack', 0), ('sideslip', 1), ('bank_angle', 2)):
            if name in laws:
                residuals.append(z[index] - law_in[self.law_slots[name].start])
        if self.planar:
            residuals += [beta, sigma]
        if self.sideslip_measured:
            beta_now = self._attitude_angles(x)[1]
            residuals.append(beta - beta_now)
        # Quasi-static moment balance of each trim surface axis (elevator-pitch, aileron-roll,
        # rudder-yaw), scaled to an angular acceleration [rad/s^2].
        if self.trim_surfaces:
            _, moment = self._loads(r, v, mass, alpha, beta, sigma, thrust, trim)
            inertia = self._inertia()
            for i in self.trim_surfaces:
                axis = (1, 0, 2)[i]
                residuals.append(moment[axis] / inertia[axis])
        residual = ca.vertcat(*residuals)
        n_eq = residual.numel()
        if not self.redundant and n_eq != self.nz:
            raise ValueError(f'inverse problem: {n_eq} conditions for {self.nz} unknowns '
                             f'({", ".join(self.unknown_names)}); outputs {self.outputs}')
        if self.redundant:
            w = cfg.cost
            cost = (w.sideslip_weight_1_rad2 * beta ** 2
                    + w.aileron_weight_1_rad2 * trim[1] ** 2
                    + w.rudder_weight_1_rad2 * trim[2] ** 2
                    + w.regularization_1_rad2 * ca.sumsqr(z))
            mu = ca.SX.sym('mu', n_eq)
            lagrangian = cost + ca.dot(mu, residual)
            system = ca.vertcat(ca.gradient(lagrangian, z), residual)
            unknowns = ca.vertcat(z, mu)
            # The KKT matrix [[d2L/dz2, dc/dz^T], [dc/dz, 0]] by blocks: the symmetric
            # Hessian of L costs a third fewer operations than the Jacobian of the whole
            # system (which recomputes it without its symmetry); the same matrix up to
            # rounding.
            hessian, _ = ca.hessian(lagrangian, z)
            conditions_z = ca.jacobian(residual, z)
            system_jacobian = ca.blockcat([[hessian, conditions_z.T],
                                           [conditions_z, ca.SX(n_eq, n_eq)]])
        else:
            cost = ca.SX(0.0)
            system = residual
            unknowns = z
            system_jacobian = ca.jacobian(system, unknowns)
        self.n_unknowns = unknowns.numel()
        self.n_conditions = n_eq
        # The state derivative seen by the c.g. level: translation under the pseudo-controls
        # realised, attitude frozen over the step (time-scale separation; see cg_rates).
        exhaust = self.propulsion.exhaust_velocity_m_s
        xdot_model = ca.vertcat(v, accel, ca.SX.zeros(7), -thrust / exhaust)
        rate_seed = ca.jtimes(system, ca.vertcat(x, law_in), ca.vertcat(xdot_model, law_rate))
        args, names = ([x, unknowns, direction, law_in, surface],
                       ['x', 'w', 'd', 'laws', 'delta_filtered'])
        self._cg_newton = self._function('inverse_cg_newton', args, names,
                                         [system, system_jacobian], ['F', 'F_w'])
        self._cg_residual = self._function('inverse_cg_residual', args, names, [system],
                                           ['F'])
        self._cg_final = self._function('inverse_cg_final', args, names,
                                        [residual, cost, rate_seed],
                                        ['residual', 'cost', 'F_x_xdot_plus_F_t'])
        self._cg_unrolled = (self._build_cg_unrolled() if self.redundant and cfg.fused
                             else None)

    def _build_cg_unrolled(self) -> BufferedFunction:
        """
        Build the Newton-KKT iteration of :meth:`solve_cg` unrolled into one call (redundant).

        The same iteration, step by step: one Jacobian at the guess, then chord steps with it
        (at most ``_UNROLLED_ITERATIONS`` solves, the angular update limited to 0.2 rad), each
        residual evaluated only while the last step is at least ``newton_tolerance``, then
        the final residual, cost and rate seed at the solution. The linear systems are solved
        by LAPACK's LU with partial pivoting, as numpy's ``solve`` does (CasADi's LAPACK, so the
        last bit may differ). It reports whether
        the iterative solver would have stopped within these steps without a fresh Jacobian
        (a step that contracts less than ten-fold asks for one); otherwise, and when the call
        fails (a singular Jacobian stops the factorization), :meth:`solve_cg` iterates in
        Python. A graph of a few dozen operations around the compiled functions
        of the c.g. level, evaluated by CasADi's virtual machine (compiling it would compile
        those functions again); it saves the Python loop's calls and conversions.
        """
        x = ca.MX.sym('x', 14)
        guess = ca.MX.sym('w', self.n_unknowns)
        direction = ca.MX.sym('d', 2)
        laws = ca.MX.sym('laws', self._law_size)
        surface = ca.MX.sym('delta_filtered', 3)
        system_in = ca.MX.sym('F', self.n_unknowns)
        args = [x, guess, direction, laws, surface]
        newton = self._cg_newton.function
        # The residual at a new iterate, skipped (the last one kept) once converged.
        chord = ca.Function.if_else(
            'inverse_cg_chord_residual',
            ca.Function('keep', [*args, system_in], [system_in]),
            ca.Function('evaluate', [*args, system_in], [self._cg_residual.function(*args)]))
        lu = {'equilibration': False}
        tol = self.config.newton_tolerance
        system, jacobian = newton(*args)
        w = guess
        iterations = ca.MX(0.0)
        converged = ca.MX(0.0)
        chord_only = ca.MX(1.0)
        previous = ca.MX(math.inf)
        for k in range(_UNROLLED_ITERATIONS):
            delta = ca.solve(jacobian, system, 'lapacklu', lu)
            biggest = ca.mmax(ca.fabs(delta[0:3]))
            delta = delta * ca.fmin(1.0, 0.2 / ca.fmax(biggest, 1e-300))
            size = ca.mmax(ca.fabs(delta))
            iterations = iterations + (1.0 - converged)
            w = ca.if_else(converged, w, w - delta)
            # The iterative solver takes a fresh Jacobian after a step that is not converged
            # and contracts less than ten-fold: not this function's iteration.
            chord_only = ca.logic_and(chord_only, ca.logic_or(
                converged, ca.logic_or(size < tol, size < 0.1 * previous)))
            converged = ca.logic_or(converged, size < tol)
            previous = size
            if k < _UNROLLED_ITERATIONS - 1:
                system = chord(converged, x, w, direction, laws, surface, system)
        residual, cost, seed = self._cg_final.function(x, w, direction, laws, surface)
        function = ca.Function(
            'inverse_cg_unrolled', args,
            [w, iterations, converged * chord_only, ca.mmax(ca.fabs(residual)),
             cost, jacobian, seed],
            ['x', 'w', 'd', 'laws', 'delta_filtered'],
            ['w_out', 'iterations', 'converged', 'residual', 'cost', 'F_w',
             'F_x_xdot_plus_F_t'])
        return BufferedFunction(function)

    def inclination_direction(self, x: np.ndarray, turn_sign: float = 1.0,
                              previous: np.ndarray | None = None) -> np.ndarray:
        """
        Direction d of the horizontal part h_xy of the inertial angular momentum.

        The inclination output is atan2(h_xy . d, h_z): the inclination itself, signed, with
        d the unit vector of h_xy. At Delta i = 0, h_xy is numerical noise and its direction
        flips from step to step, and with it the bank the output asks for; so d is the
        direction of a turn toward the North (``turn_sign`` = +1) or the South (-1) at the
        current position until h_xy is clearly out of the noise (Delta i > 1e-5 rad) and
        points the same way as the ``previous`` d.
        """
        w = self.earth.rotation_rate_rad_s
        r, v = x[0:3], x[3:6]
        v_i = v + np.array([-w * r[1], w * r[0], 0.0])
        h = cross3(r, v_i)
        h_xy = np.array([h[0], h[1]])
        size = math.hypot(h[0], h[1])
        if previous is None:
            # A northward velocity component makes h_xy point along -(z x r).
            east = np.array([-r[1], r[0]])
            previous = -turn_sign * east / float(np.linalg.norm(east))
        if size > 1e-5 * float(np.linalg.norm(h)) and float(h_xy @ previous) > 0.0:
            return h_xy / size
        return previous

    def solve_cg(self, t: float, x: np.ndarray, guess: np.ndarray, step: int = 0,
                 direction: np.ndarray | None = None) -> tuple[np.ndarray, int, float, float]:
        """
        Solve the c.g. level at (t, x) from ``guess`` (unknowns, and multipliers if redundant).

        Returns
        -------
        tuple
            (solution w, iterations, largest residual, cost J).

        Raises
        ------
        InverseError
            When Newton's method does not converge; names the step, time and residual.

        """
        d = self.inclination_direction(x) if direction is None else direction
        w = np.array(guess, dtype=float)
        tol = self.config.newton_tolerance
        laws = self.law_values(t)
        if self._cg_unrolled is not None:
            # Taken when it converged as the iteration below would have; otherwise (more
            # steps, a fresh Jacobian, a singular one: a failed call) the iteration decides.
            solved, count, converged, largest, cost, jac, seed = self._cg_unrolled(
                x, w, d, laws, self._surface)
            if (not self._cg_unrolled.failed and converged[0]
                    and np.all(np.isfinite(solved))):
                self._cg_jacobian, self._cg_seed = jac, seed
                return solved, int(count[0]), float(largest[0]), float(cost[0])
        system, jac = self._cg_newton(x, w, d, laws, self._surface)
        previous = math.inf
        for iteration in range(1, self.config.newton_max_iterations + 1):
            try:
                delta = np.linalg.solve(jac, system)
            except np.linalg.LinAlgError:
                unknowns = dict(zip(self.unknown_names, np.round(w[:self.nz], 6).tolist()))
                raise InverseError(f'step {step} (t = {t:.3f} s): singular c.g.-level Jacobian; '
                                   f'unknowns {unknowns}') from None
            # Limit the angular update to 0.2 rad per iteration (robust far from the solution).
            biggest = float(np.max(np.abs(delta[:3]))) if delta.size else 0.0
            if biggest > 0.2:
                delta = delta * (0.2 / biggest)
            w = w - delta
            size = float(np.max(np.abs(delta)))
            if size < tol:
                self._cg_jacobian = jac
                residual, cost, seed = self._cg_final(x, w, d, laws, self._surface)
                self._cg_seed = seed
                return w, iteration, float(np.max(np.abs(residual))), float(np.ravel(cost)[0])
            # Chord iterations with the step's Jacobian while they contract fast; a fresh
            # Jacobian (full Newton) otherwise.
            if size < 0.1 * previous:
                system = self._cg_residual(x, w, d, laws, self._surface)
            else:
                system, jac = self._cg_newton(x, w, d, laws, self._surface)
            previous = size
        residual, _, _ = self._cg_final(x, w, d, laws, self._surface)
        unknowns = dict(zip(self.unknown_names, np.round(w[:self.nz], 6).tolist()))
        raise InverseError(f'step {step} (t = {t:.3f} s): c.g. level did not converge in '
                           f'{self.config.newton_max_iterations} iterations, residual '
                           f'{float(np.max(np.abs(residual))):.3e}; unknowns {unknowns}')

    def cg_rates(self) -> np.ndarray:
        """
        Time derivative of the last c.g. solution (implicit-function theorem), unknowns only.

        dz/dt = -F_w^-1 (F_x xdot + F_t), with the c.g. level's own state derivative:
        translation under the pseudo-controls realised, attitude frozen over the step
        (time-scale separation). Using the actual derivative instead lets the attitude
        level's transient feed back into its own commands within a step (an algebraic loop
        through the measured sideslip of case 2 whose gain exceeds one).
        """
        rates = -np.linalg.solve(self._cg_jacobian, self._cg_seed)
        return rates[:self.nz]

    def law_values(self, t: float) -> np.ndarray:
        """Values and time derivatives of the laws at ``t`` [s] (the slots of ``law_slots``)."""
        return self._law_eval(t) if self._law_size else np.zeros(0)

    def set_profiles(self, profiles: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
        """
        Fly new samples of the ``profile`` laws from now on (a re-plan of the pass).

        Only the function of the laws' values is rebuilt (the same expressions of the new
        samples): the per-step functions take the laws as inputs, so they are unchanged, and
        what the previous step left (Newton's start, deflections) carries over.
        """
        self.profiles = dict(profiles)
        t = ca.SX.sym('t')
        self._law_eval = self._law_function(_law_expressions(self.config, t, self.profiles), t)

    def _law_function(self, laws: dict[str, Any], t: ca.SX) -> BufferedFunction:
        """Return the function t -> the laws' values and derivatives in their slots."""
        return BufferedFunction(ca.Function('inverse_law_values', [t], [ca.vertcat(*[
            ca.vertcat(*_time_derivatives(laws[name], t, self.relative_degree[name] + 1))
            for name in self.law_names]) if self.law_names else ca.SX(0, 1)]))


def _translational_output(name: str, r: ca.SX, v: ca.SX, direction: ca.SX,
                          earth: Earth) -> ca.SX:
    """Return the CasADi expression of a c.g. output of (r_BE_E, v_BE_E)."""
    if name == 'speed':
        return norm3(v)
    if name == 'altitude':
        return norm3(r) - earth.radius_m
    if name == 'latitude':
        return ecef_to_spherical(r)[0]
    if name == 'inclination_change':
        w = earth.rotation_rate_rad_s
        v_i = v + ca.vertcat(-w * r[1], w * r[0], 0.0)
        h = ca.cross(r, v_i)
        # Delta i = atan2(|h_xy|, h_z); |h_xy| is written h_xy . d with d the unit vector of
        # h_xy at the current state (a parameter), so the output is smooth at Delta i = 0.
        return ca.atan2(h[0] * direction[0] + h[1] * direction[1], h[2])
    raise KeyError(name)


def _law_expressions(config: InverseConfig, t: ca.SX,
                     profiles: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, ca.SX]:
    laws: dict[str, ca.SX] = {}
    for name in config.outputs.active():
        if name == 'roll_rate_law':
            continue
        section = getattr(config.outputs, name)
        if section.law == 'profile':
            if name not in profiles:
                raise ValueError(f'output {name}: its law is a profile, but no samples were '
                                 f'given (known: {", ".join(profiles) or "none"})')
            laws[name] = profile_expression(*profiles[name], t, name=f'profile_{name}')
        else:
            laws[name] = law_expression(section.time_law(), t)
    return laws


def _time_derivatives(expression: ca.SX, t: ca.SX, order: int) -> list[ca.SX]:
    """Return [y, y', ..., y^(order)] of an expression of time (CasADi AD)."""
    out = [expression]
    for _ in range(order):
        out.append(ca.jacobian(out[-1], t))
    return out


def _error_gains(degree: int, bandwidth: float, damping: float) -> list[float]:
    """Return k_0..k_{r-1} of the error dynamics with poles at -w (s + w)(s^2 + 2 z w s + w^2)."""
    if degree == 0:
        return []
    if degree == 1:
        return [bandwidth]
    if degree == 2:
        return [bandwidth ** 2, 2.0 * damping * bandwidth]
    if degree == 3:
        w, zeta = bandwidth, damping
        # (s + w)(s^2 + 2 zeta w s + w^2) = s^3 + (2 zeta + 1) w s^2 + (2 zeta + 1) w^2 s + w^3
        return [w ** 3, (2.0 * zeta + 1.0) * w ** 2, (2.0 * zeta + 1.0) * w]
    raise ValueError(f'relative degree {degree} not supported')
