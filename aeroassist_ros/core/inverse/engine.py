# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The inverse-simulation engine: from desired outputs y_DES(t) to the controls that realise them.

Method (paper Appendix B, with time-scale separation as in the paper's introduction)
-------------------------------------------------------------------------------------
At every step t_k the engine receives the vehicle state x_k (the full 6-DOF state; in the ROS
graph it comes from the dynamics node) and returns the controls u_k held over [t_k, t_k+1].

*c.g. level.* The attitude is replaced by the pseudo-controls alpha, beta, sigma; with the thrust
T and (for the surface forces and the trim conditions) the deflections, they form the unknown
vector z. Each c.g. output y_i(r_BE_E, v_BE_E) (speed, altitude, latitude, Delta i) is
differentiated along the translational equations (CasADi Lie derivatives) until the pseudo-
controls appear, at its relative degree r_i; the condition imposed is the output's r_i-th
derivative following the law with stable error dynamics,

    y^(r) = y_DES^(r) + sum_j k_j (y_DES^(j) - y^(j)),   poles at -bandwidth (damping zeta),

which is the differential form of eq. (B3): imposing y_{k+1} = y_DES(t_{k+1}) on the
discretised equations instead (the integration inverse) becomes ill-conditioned as the step
shrinks for r >= 2 and produces the well-known step-to-step control oscillation; the
differential form does not, and its error dynamics keep the achieved outputs on the laws in the
presence of the attitude lag. Pseudo-control outputs (alpha, beta, sigma laws) are imposed
directly; the quasi-static moment balance (trim) of each free surface axis closes the system.
A nominal problem (n_c = n_s) gives a square system, solved by Newton's method with exact
CasADi Jacobians; a redundant one (n_c > n_s) minimises J(x, u) under the conditions, through
the Newton-KKT system of eq. (B4) (Lagrange multipliers mu).

*Attitude level.* The commanded angles (alpha*, beta*, sigma*) and their rates (from the
implicit-function theorem applied to the c.g. system, so no numerical differentiation) give,
through the exact kinematics d(alpha, beta, sigma)/dt = A(x) omega + b(x), the commanded body
rates omega*; the commanded angular acceleration K_omega (omega* - omega) + d omega*/dt gives,
through Euler's equations, the moments to produce, and a Newton solve of the aerodynamic moment
model gives (delta_e, delta_a, delta_r). The roll-rate law of case 2 replaces the sideslip row.

Thrust: the c.g. level's T becomes the throttle delta_T = T / T_max (continuous) or the burning
frequency nu_T = T / (T_0 dt_pulse) of on-off pulses (the dynamics integrate real pulses).

"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import casadi as ca
import numpy as np

from .config import InverseConfig
from .laws import law_expression, profile_expression
from ..dynamics.common import BufferedFunction
from ..dynamics.rigid_body import rigid_body_loads, RigidBodyModel
from ..earth.frames import (dcm_BN_from_flight_angles, dcm_from_quaternion, dcm_NE, Earth,
                            earth_rate_E, ecef_to_spherical, flight_angles, matmul, norm3,
                            quaternion_rates, speed_and_path_angles)
from ..numerics.compiled import compile_function
from ..numerics.ops import CA

__all__ = ['InverseError', 'InverseSimulation', 'StepResult', 'OUTPUT_SCALE']

#: Scale that turns each output's condition into an acceleration-like residual (convergence).
OUTPUT_SCALE = {'speed': 1.0, 'altitude': 1.0, 'latitude': 6.4e6, 'inclination_change': 7.5e3}
_DEG = math.pi / 180.0
#: Largest second Newton step of the fused c.g. solve that is accepted without iterating.
_FUSED_ACCEPT = 1e-6


class InverseError(RuntimeError):
    """A step of the inverse simulation failed; the message names the step, time and residual."""


@dataclasses.dataclass
class StepResult:
    """Result of one inverse step (SI, radians)."""

    #: 6-DOF control (T [N], delta_e, delta_a, delta_r [rad]) mean over the step.
    u: np.ndarray
    #: Throttle delta_T in [0, 1] (continuous mode) or burning frequency nu_T [Hz] (pulses).
    thrust_command: float
    #: c.g.-level solution (alpha*, beta*, sigma*, T*) and its time derivative.
    pseudo_controls: np.ndarray
    pseudo_rates: np.ndarray
    #: Commanded body rates omega* [rad/s].
    rate_command: np.ndarray
    #: Newton iterations of the c.g. level and the largest residual after convergence.
    iterations: int
    residual: float
    #: Names of the limits hit at this step ('thrust_max', 'elevator', ...).
    saturated: tuple[str, ...]
    #: Cost J at the solution (redundant problems), else 0.
    cost: float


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


class InverseSimulation:
    """
    Inverse simulation of one declared problem for one vehicle (see the module docstring).

    Parameters
    ----------
    config
        The declared problem (:class:`~aeroassist_ros.core.inverse.config.InverseConfig`).
    model
        The rigid-body equations (vehicle, aerodynamics, atmosphere, Earth).
    deflection_limits_rad
        (min, max) of elevator, aileron and rudder [rad].
    deflection_rate_limits_rad_s
        Largest deflection rate of each surface [rad/s].
    profiles
        Samples (t [s], values [SI]) of the outputs whose law is ``profile`` (the planner's
        optimal alpha, sigma, V), interpolated by cubic B-splines.

    """

    def __init__(self, config: InverseConfig, model: RigidBodyModel,
                 deflection_limits_rad: tuple[tuple[float, float], ...],
                 deflection_rate_limits_rad_s: tuple[float, ...],
                 profiles: dict[str, tuple[np.ndarray, np.ndarray]] | None = None) -> None:
        if model.atmosphere is None or model.aerodynamics is None:
            raise ValueError('InverseSimulation: the model needs an atmosphere and '
                             'aerodynamics')
        self.config = config
        self.profiles = dict(profiles or {})
        self.model = model
        self.earth = model.earth
        self.propulsion = model.propulsion
        self.deflection_limits = np.array(deflection_limits_rad, dtype=float)
        self.rate_limits = np.array(deflection_rate_limits_rad_s, dtype=float)
        controls = config.controls
        self.planar = not (controls.aileron or controls.rudder)
        self.outputs = config.outputs.active()
        self.cg_outputs = [n for n in self.outputs if n in OUTPUT_SCALE]
        self.redundant = config.redundancy > 0
        self.sideslip_measured = config.outputs.roll_rate_law.enabled
        self.free_surfaces = [i for i, free in enumerate(
            (controls.elevator, controls.aileron, controls.rudder)) if free]
        # Unknowns of the c.g. level: alpha, beta, sigma, T/T_max and, when the cost needs them
        # (redundant problems: J contains delta_a, delta_r), the quasi-static trim deflections
        # of the lateral surfaces (the elevator is not in J and its trim is the attitude
        # level's business).
        self.trim_surfaces = [i for i in self.free_surfaces if i > 0] if self.redundant else []
        self.unknown_names = ['alpha', 'beta', 'sigma', 'throttle'] + [
            ('elevator', 'aileron', 'rudder')[i] for i in self.trim_surfaces]
        self.nz = len(self.unknown_names)
        self.rhs = model.rhs_function()
        self.rhs_eval = BufferedFunction(self.rhs)
        self._inertia_B = self._inertia()
        self._moment_axes = np.array([(1, 0, 2)[i] for i in self.free_surfaces], dtype=int)
        self._moment_cols = np.array(self.free_surfaces, dtype=int)
        self._sx: dict[str, ca.Function] = {}
        self._cg_jacobian = np.eye(1)
        self._cg_seed = np.zeros(1)
        self._build_cg_level()
        self._build_attitude_level()
        # One call per step for nominal problems; the redundant problem's KKT system makes that
        # call large (its compile time grows past a minute) for a small gain, so it keeps the
        # separate functions.
        self._fused = self._build_fused() if config.fused and not self.redundant else None
        # Its attitude half alone is small: the redundant problem uses it after its KKT solve.
        self._fused_attitude = (self._build_fused_attitude() if config.fused and self.redundant
                                else None)
        self.turn_sign = 1.0
        self.max_pulse_frequency_Hz = min(model.propulsion.max_pulse_frequency_Hz,
                                          1.0 / model.propulsion.pulse_width_s)
        self.chi0_1_s = 0.0
        self._delta_prev: np.ndarray | None = None
        self._w_prev = self.initial_guess()
        self._direction: np.ndarray | None = None
        self._surface = np.zeros(3)

    # -- c.g. level -----------------------------------------------------------------------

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
        self._law_eval = BufferedFunction(ca.Function('inverse_law_values', [t], [ca.vertcat(*[
            ca.vertcat(*_time_derivatives(laws[name], t, self.relative_degree[name] + 1))
            for name in self.law_names]) if self.law_names else ca.SX(0, 1)]))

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
        else:
            cost = ca.SX(0.0)
            system = residual
            unknowns = z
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
                                         [system, ca.jacobian(system, unknowns)], ['F', 'F_w'])
        self._cg_residual = self._function('inverse_cg_residual', args, names, [system],
                                           ['F'])
        self._cg_final = self._function('inverse_cg_final', args, names,
                                        [residual, cost, rate_seed],
                                        ['residual', 'cost', 'F_x_xdot_plus_F_t'])

    def _function(self, name: str, args: list[Any], arg_names: list[str], outputs: list[Any],
                  output_names: list[str]) -> BufferedFunction:
        """Build, compile (when enabled, cached) and buffer one per-step CasADi function."""
        function = ca.Function(name, args, outputs, arg_names, output_names, {'cse': True})
        self._sx[name] = function
        if self.config.compile:
            function = compile_function(function)
        return BufferedFunction(function)

    def _inertia(self) -> np.ndarray:
        mp = self.model.mass_properties
        return np.array([mp.inertia_xx_kg_m2, mp.inertia_yy_kg_m2, mp.inertia_zz_kg_m2])

    def _attitude_angles(self, x: Any) -> tuple[Any, Any, Any]:
        r, v, quat = x[0:3], x[3:6], x[6:10]
        lat, lon, _ = ecef_to_spherical(r)
        c_ne = dcm_NE(lat, lon)
        c_bn = matmul(dcm_from_quaternion(quat), c_ne.T)
        angles = flight_angles(c_bn, matmul(c_ne, v))
        return angles.alpha_rad, angles.beta_rad, angles.bank_rad

    # -- attitude level -------------------------------------------------------------------

    def _build_attitude_level(self) -> None:
        x = ca.SX.sym('x', 14)
        u = ca.SX.sym('u', 4)
        xdot = ca.SX.sym('xdot', 14)
        lat, lon, _ = ecef_to_spherical(x[0:3])
        # alpha, beta, sigma and the Euler roll chi, with their exact rates A(x) omega + b(x):
        # the rates are J(x) xdot with the actual state derivative xdot (an input), and A is
        # the part through the quaternion kinematics, which is linear in omega.
        angles = ca.vertcat(*self._attitude_angles(x), _roll_angle(x, lat, lon))
        jac = ca.jacobian(angles, x)
        angle_rates = jac @ xdot
        omega = x[10:13]
        c_be = dcm_from_quaternion(x[6:10])
        quat_dot = quaternion_rates(x[6:10], omega - c_be @ earth_rate_E(self.earth, CA))
        a_matrix = ca.jacobian(jac[:, 6:10] @ quat_dot, omega)
        b_vector = angle_rates - a_matrix @ omega
        altitude = ca.norm_2(x[0:3]) - self.earth.radius_m
        assert self.model.atmosphere is not None
        density = self.model.atmosphere.properties(altitude).density_kg_m3
        dynamic_pressure = 0.5 * density * ca.sumsqr(x[3:6])
        # The commanded body rates omega* solve rows omega* = rhs: the angle rates follow the
        # commanded ones plus K_theta times the angle error.
        command_in = ca.SX.sym('command', 3)
        command_rate_in = ca.SX.sym('command_rate', 3)
        chi0 = ca.SX.sym('chi0')
        command, command_rate = command_in, command_rate_in
        if self.sideslip_measured:
            # Case 2: the roll-rate law p = -chi_0 chi - chi_1 beta, solved for the sideslip,
            # beta* = -(p + chi_0 chi) / chi_1, and imposed through the sideslip row. Imposed
            # as a roll-rate row instead, it slaves beta to p with the time constant
            # sin(alpha) / chi_1 (about 10 ms at chi_1 = 30 1/s), which no rate loop with
            # aerodynamic controls can follow: the attitude oscillates.
            chi1 = self.config.outputs.roll_rate_law.chi1_1_s
            command = ca.vertcat(command[0], -(x[10] + chi0 * angles[3]) / chi1, command[2])
            command_rate = ca.vertcat(command_rate[0], 0.0, command_rate[2])
        error = command - angles[0:3]
        error[2] = ca.atan2(ca.sin(error[2]), ca.cos(error[2]))
        rows = a_matrix[0:3, :]
        rhs = (command_rate + self.config.attitude.angle_bandwidth_rad_s * error
               - b_vector[0:3])
        if self.planar:
            rows = ca.vertcat(rows[0, :], ca.DM([[1.0, 0.0, 0.0]]), ca.DM([[0.0, 0.0, 1.0]]))
            rhs = ca.vertcat(rhs[0], 0.0, 0.0)
        self._attitude = self._function(
            'inverse_attitude_rates', [x, xdot, command_in, command_rate_in, chi0],
            ['x', 'xdot', 'command', 'command_rate', 'chi0'],
            [rows, rhs, dynamic_pressure], ['rows', 'rhs', 'dynamic_pressure'])
        # Aerodynamic moment at the actual attitude as a function of the deflections.
        deflections = ca.SX.sym('delta', 3)
        _, moment = rigid_body_loads(x[0:3], x[3:6], c_be, x[13],
                                     ca.vertcat(u[0], deflections), self.model.aerodynamics,
                                     self.model.atmosphere, self.earth)
        self._moment = self._function('inverse_moment', [x, u, deflections],
                                      ['x', 'u', 'delta'],
                                      [moment, ca.jacobian(moment, deflections)],
                                      ['M', 'M_delta'])

    def _build_fused(self) -> BufferedFunction:
        """
        Build one function for a whole step in the usual case (see :meth:`step`).

        Two Newton iterations of the c.g. level from the previous solution, its rates, the
        attitude level's rate and moment commands and two Newton iterations of the moment
        allocation within the reachable deflections, in one compiled call; :meth:`step` checks
        the convergence it reports and falls back to the iterative solvers when needed.
        """
        sx = self._sx
        laws = ca.SX.sym('laws', self._law_size)
        x = ca.SX.sym('x', 14)
        w0 = ca.SX.sym('w', self.n_unknowns)
        d = ca.SX.sym('d', 2)
        u_prev = ca.SX.sym('u', 4)
        delta_prev = ca.SX.sym('delta_prev', 3)
        chi0 = ca.SX.sym('chi0')
        excess = ca.SX.sym('excess')
        surface = ca.SX.sym('delta_filtered', 3)
        c_be = dcm_from_quaternion(x[6:10])
        x_cg = ca.vertcat(x[0:3], x[3:6] - excess / x[13] * c_be[0, :].T, x[6:14])
        w = w0
        last = ca.SX(0.0)
        for _ in range(2):
            system, jac = sx['inverse_cg_newton'](x_cg, w, d, laws, surface)
            step = ca.solve(jac, system)
            biggest = ca.mmax(ca.fabs(step[0:3]))
            step = step * ca.fmin(1.0, 0.2 / ca.fmax(biggest, 1e-300))
            w = w - step
            last = ca.mmax(ca.fabs(step))
        residual, cost, seed = sx['inverse_cg_final'](x_cg, w, d, laws, surface)
        z_rate = -ca.solve(jac, seed)[0:self.nz]
        # Attitude level (the same functions as attitude_controls).
        delta, omega_cmd, moment_residual, at_bound = self._attitude_step(
            x, u_prev, w[0:3], z_rate[0:3], chi0, delta_prev)
        function = ca.Function(
            'inverse_step', [laws, x, w0, d, u_prev, delta_prev, chi0, excess, surface],
            [w, last, ca.mmax(ca.fabs(residual)), cost, z_rate, delta, omega_cmd,
             moment_residual, at_bound, jac],
            ['laws', 'x', 'w', 'd', 'u_prev', 'delta_prev', 'chi0', 'excess',
             'delta_filtered'],
            ['w_out', 'last_step', 'residual', 'cost', 'z_rate', 'delta', 'omega_cmd',
             'moment_residual', 'at_bound', 'F_w'], {'cse': True})
        if self.config.compile:
            function = compile_function(function)
        return BufferedFunction(function)

    def _attitude_step(self, x: ca.SX, u_prev: ca.SX, angles_cmd: ca.SX, angle_rates_cmd: ca.SX,
                       chi0: ca.SX, delta_prev: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
        """
        Build the attitude level of one step as expressions (fused step, redundant problem).

        Rate commands, then two Newton iterations of the moment allocation within the
        reachable deflections. Returns (deflections, commanded body rates, largest moment
        residual [rad/s^2], at-bound flags); the residual is 0 without aerodynamic authority
        (deflections held).
        """
        sx = self._sx
        gains = self.config.attitude
        dt = self.config.step_s
        rows, rhs, dynamic_pressure = sx['inverse_attitude_rates'](
            x, self.rhs(x, u_prev), angles_cmd, angle_rates_cmd, chi0)
        omega_cmd = ca.solve(rows, rhs)
        omega = x[10:13]
        inertia = ca.DM(self._inertia_B)
        accel_req = (gains.rate_bandwidth_rad_s * (omega_cmd - omega)
                     + ca.cross(omega, inertia * omega) / inertia)
        limits = ca.DM(self.deflection_limits)
        lower = ca.fmax(limits[:, 0], delta_prev - ca.DM(self.rate_limits) * dt)
        upper = ca.fmin(limits[:, 1], delta_prev + ca.DM(self.rate_limits) * dt)
        start = ca.fmin(ca.fmax(delta_prev, lower), upper)
        axes = [int(i) for i in self._moment_axes]
        cols = [int(i) for i in self._moment_cols]
        scale = inertia[axes]
        delta = start
        for _ in range(2):
            moment, jac_m = sx['inverse_moment'](x, u_prev, delta)
            res = moment[axes] / scale - accel_req[axes]
            step = ca.solve(jac_m[axes, cols] / ca.repmat(scale, 1, len(cols)), res)
            delta[cols] = ca.fmin(ca.fmax(delta[cols] - step, lower[cols]), upper[cols])
        moment, _ = sx['inverse_moment'](x, u_prev, delta)
        moment_residual = ca.mmax(ca.fabs(moment[axes] / scale - accel_req[axes]))
        authority = dynamic_pressure >= gains.minimum_dynamic_pressure_Pa
        delta = ca.if_else(authority, delta, start)
        moment_residual = ca.if_else(authority, moment_residual, 0.0)
        at_bound = ca.fmin(delta - lower, upper - delta) < 1e-12
        return delta, omega_cmd, moment_residual, at_bound

    def _build_fused_attitude(self) -> BufferedFunction:
        """
        Build the attitude half of the fused step alone, for the redundant problem.

        Its c.g. level (Newton-KKT) stays iterative; this call replaces the iterative moment
        allocation when its two Newton iterations converge, as in the fused step.
        """
        x = ca.SX.sym('x', 14)
        u_prev = ca.SX.sym('u', 4)
        angles = ca.SX.sym('angles', 3)
        rates = ca.SX.sym('angle_rates', 3)
        chi0 = ca.SX.sym('chi0')
        delta_prev = ca.SX.sym('delta_prev', 3)
        outputs = self._attitude_step(x, u_prev, angles, rates, chi0, delta_prev)
        function = ca.Function(
            'inverse_attitude_step', [x, u_prev, angles, rates, chi0, delta_prev],
            list(outputs), ['x', 'u_prev', 'angles', 'angle_rates', 'chi0', 'delta_prev'],
            ['delta', 'omega_cmd', 'moment_residual', 'at_bound'], {'cse': True})
        if self.config.compile:
            function = compile_function(function)
        return BufferedFunction(function)

    # -- public API -----------------------------------------------------------------------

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
        h = _cross(r, v_i)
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
        system, jac = self._cg_newton(x, w, d, laws, self._surface)
        previous = math.inf
        for iteration in range(1, self.config.newton_max_iterations + 1):
            try:
                delta = np.linalg.solve(jac, system)
            except np.linalg.LinAlgError:
                raise InverseError(
                    f'step {step} (t = {t:.3f} s): singular c.g.-level Jacobian; unknowns '
                    f'{dict(zip(self.unknown_names, np.round(w[:self.nz], 6)))}') from None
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
        raise InverseError(f'step {step} (t = {t:.3f} s): c.g. level did not converge in '
                           f'{self.config.newton_max_iterations} iterations, residual '
                           f'{float(np.max(np.abs(residual))):.3e}; unknowns '
                           f'{dict(zip(self.unknown_names, np.round(w[:self.nz], 6)))}')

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

    def attitude_controls(self, x: np.ndarray, u_prev: np.ndarray, angles_cmd: np.ndarray,
                          angle_rates_cmd: np.ndarray, dt: float,
                          step: int = 0) -> tuple[np.ndarray, np.ndarray, list[str]]:
        """
        Deflections that realise the commanded attitude (alpha*, beta*, sigma*) and its rates.

        Returns
        -------
        tuple
            (deflections (delta_e, delta_a, delta_r) [rad], commanded body rates [rad/s],
            names of the surfaces that hit a limit).

        """
        gains = self.config.attitude
        rows, rhs, dynamic_pressure = self._attitude(x, self.rhs_eval(x, u_prev), angles_cmd,
                                                     angle_rates_cmd, self.chi0_1_s)
        try:
            omega_cmd = np.linalg.solve(rows, rhs)
        except np.linalg.LinAlgError:
            # alpha = 0 with the roll-rate row: roll and bank coincide (initial iterations).
            omega_cmd = np.linalg.lstsq(rows, rhs, rcond=None)[0]
        omega = x[10:13]
        omega_dot_cmd = gains.rate_bandwidth_rad_s * (omega_cmd - omega)
        inertia = self._inertia_B
        moment_req = inertia * omega_dot_cmd + _cross(omega, inertia * omega)
        previous = (np.array(u_prev[1:4], dtype=float) if self._delta_prev is None
                    else self._delta_prev.copy())
        # Reachable deflections this step: position limits and rate limits.
        lower = np.maximum(self.deflection_limits[:, 0], previous - self.rate_limits * dt)
        upper = np.minimum(self.deflection_limits[:, 1], previous + self.rate_limits * dt)
        delta = np.clip(previous, lower, upper)
        saturated: list[str] = []
        if dynamic_pressure[0] >= gains.minimum_dynamic_pressure_Pa:
            delta, residual = self._solve_moments(x, u_prev, delta, lower, upper,
                                                  moment_req / inertia)
            names = ('elevator', 'aileron', 'rudder')
            for i in self.free_surfaces:
                at_bound = min(delta[i] - lower[i], upper[i] - delta[i]) < 1e-12
                if at_bound and residual > 1e-9:
                    saturated.append(names[i])
        self._delta_prev = delta.copy()
        return delta, omega_cmd, saturated

    def _solve_moments(self, x: np.ndarray, u_prev: np.ndarray, delta: np.ndarray,
                       lower: np.ndarray, upper: np.ndarray,
                       accel_req: np.ndarray) -> tuple[np.ndarray, float]:
        """
        Deflections within [lower, upper] whose moments give ``accel_req`` (M / I) [rad/s^2].

        Minimises |M(delta)/I - accel_req|^2 + rho^2 |delta - delta_prev|^2 by projected
        Gauss-Newton with backtracking (rho: ``attitude.allocation_damping_1_s2``). The moment
        of a Newtonian panel is flat at zero local incidence (the rudder at zero sideslip, the
        elevator at alpha = -delta_e): there an undamped solve asks for large deflections
        for tiny moments and, against the rate limit, makes the surface chatter; the damping
        term accepts a small moment error instead. Returns the deflections and the largest
        remaining moment residual [rad/s^2].
        """
        inertia = self._inertia_B
        axes, cols = self._moment_axes, self._moment_cols
        rho = self.config.attitude.allocation_damping_1_s2
        start = delta.copy()
        scale = inertia[axes]

        def evaluate(d: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
            moment, jac = self._moment(x, u_prev, d)
            res = moment[axes] / scale - accel_req[axes]
            change = d[cols] - start[cols]
            cost = float(res @ res) + rho * rho * float(change @ change)
            return res, jac[axes][:, cols] / scale[:, None], cost

        res, jac, cost = evaluate(delta)
        eye = np.eye(len(cols))
        for _ in range(self.config.newton_max_iterations):
            gradient = jac.T @ res + rho ** 2 * (delta[cols] - start[cols])
            step_delta = np.linalg.solve(jac.T @ jac + rho ** 2 * eye + 1e-30 * eye, gradient)
            factor = 1.0
            while True:
                trial = delta.copy()
                trial[cols] = np.clip(delta[cols] - factor * step_delta, lower[cols], upper[cols])
                res_t, jac_t, cost_t = evaluate(trial)
                if cost_t < cost or factor < 1e-3:
                    break
                factor *= 0.5
            if cost_t >= cost:
                break
            moved = float(np.max(np.abs(trial - delta)))
            delta, res, jac, cost = trial, res_t, jac_t, cost_t
            if moved < 1e-12:
                break
        return delta, float(np.max(np.abs(res))) if res.size else 0.0

    def step(self, t: float, x: np.ndarray, u_prev: np.ndarray, step: int = 0,
             impulse_excess_Ns: float = 0.0) -> StepResult:
        """
        Compute the controls for the state ``x`` at time ``t`` [s], held over the next step.

        ``u_prev`` is the control of the previous step (for the state derivative used by the
        attitude kinematics). With on-off thrust, ``impulse_excess_Ns`` is the impulse the
        pulses delivered beyond the commanded mean thrust (integral of T_pulse - T_mean dt,
        known exactly from the deterministic pulse train): the c.g. level works on the
        mean-thrust velocity v - (excess / m) x_B, so the pulse ripple (about 0.2 m/s per
        pulse) does not feed back into its commands. Raises InverseError naming the step when
        a solve fails.
        """
        dt = self.config.step_s
        x_cg = x
        if impulse_excess_Ns:
            x_cg = np.array(x, dtype=float)
            body_x_E = dcm_from_quaternion(x[6:10])[0]
            x_cg[3:6] = x[3:6] - impulse_excess_Ns / x[13] * body_x_E
        direction = self.inclination_direction(x_cg, self.turn_sign, self._direction)
        self._direction = direction
        fused = None
        if self._fused is not None:
            previous = (np.array(u_prev[1:4], dtype=float) if self._delta_prev is None
                        else self._delta_prev)
            fused = self._fused(self.law_values(t), x, self._w_prev, direction, u_prev, previous,
                                self.chi0_1_s, impulse_excess_Ns, self._surface)
        # Newton converges quadratically: a second step below 1e-6 leaves an error of about
        # 1e-12, below the iterative solver's tolerance.
        if fused is not None and fused[1][0] < _FUSED_ACCEPT and np.all(np.isfinite(fused[0])):
            w, iterations, residual, cost = fused[0], 2, float(fused[2][0]), float(fused[3][0])
            self._cg_jacobian = fused[9]
            z_rate = fused[4]
        else:
            w, iterations, residual, cost = self.solve_cg(t, x_cg, self._w_prev, step,
                                                          direction)
            z_rate = self.cg_rates()
            fused = None
        self._w_prev = w
        z = w[:self.nz]
        attitude = None
        if fused is not None:
            attitude = fused[5], fused[6], fused[7]
        elif self._fused_attitude is not None:
            previous = (np.array(u_prev[1:4], dtype=float) if self._delta_prev is None
                        else self._delta_prev)
            attitude = self._fused_attitude(x, u_prev, z[0:3], z_rate[0:3], self.chi0_1_s,
                                            previous)[0:3]
        if attitude is not None and attitude[2][0] < 1e-9 and np.all(np.isfinite(attitude[0])):
            delta, omega_cmd = attitude[0], attitude[1]
            self._delta_prev = delta.copy()
            saturated: list[str] = []
        else:
            delta, omega_cmd, saturated = self.attitude_controls(x, u_prev, z[0:3], z_rate[0:3],
                                                                 dt, step)
        tau = self.config.attitude.surface_force_time_constant_s
        if tau > 0.0:
            self._surface = self._surface + (1.0 - math.exp(-dt / tau)) * (delta - self._surface)
        thrust = z[3] * self.propulsion.thrust_max_N
        limit = self.propulsion.thrust_max_N
        if self.config.controls.thrust_mode == 'pulses':
            limit = min(limit, self.propulsion.pulse_thrust_N * self.propulsion.pulse_width_s
                        * self.max_pulse_frequency_Hz)
        if thrust < 0.0:
            saturated.append('thrust_min')
        elif thrust > limit:
            saturated.append('thrust_max')
        thrust = min(max(thrust, 0.0), limit)
        if x[13] <= self.model.mass_properties.dry_mass_kg:
            thrust = 0.0
            saturated.append('propellant')
        if self.config.controls.thrust_mode == 'pulses':
            command = thrust / (self.propulsion.pulse_thrust_N * self.propulsion.pulse_width_s)
        else:
            command = thrust / self.propulsion.thrust_max_N
        u = np.concatenate([[thrust], delta])
        return StepResult(u=u, thrust_command=float(command),
                          pseudo_controls=np.concatenate([z[0:3], [thrust]]),
                          pseudo_rates=np.concatenate(
                              [z_rate[0:3], [z_rate[3] * self.propulsion.thrust_max_N]]),
                          rate_command=omega_cmd, iterations=iterations, residual=residual,
                          saturated=tuple(saturated), cost=cost)

    def initial_state(self, iterations: int = 4) -> tuple[np.ndarray, np.ndarray]:
        """
        Trimmed initial 6-DOF state and control at t = 0.

        The c.g. state comes from the configuration (gamma from the altitude law's rate when
        the altitude is an output); the attitude is the c.g. level's (alpha*, beta*, sigma*)
        and the body rates are the attitude level's commanded rates, iterated to a fixed
        point, so the run starts on the laws without a transient.
        """
        init = self.config.initial
        mass = init.mass_kg or self.model.mass_properties.mass_kg
        speed = init.speed_m_s
        gamma = math.radians(init.flight_path_angle_deg)
        if 'altitude' in self.cg_outputs:
            climb = float(self.law_values(0.0)[self.law_slots['altitude'].start + 1])
            gamma = math.asin(max(-1.0, min(1.0, climb / speed)))
        flight = {'altitude_m': init.altitude_m,
                  'latitude_rad': math.radians(init.latitude_deg),
                  'longitude_rad': math.radians(init.longitude_deg), 'speed_m_s': speed,
                  'flight_path_rad': gamma, 'heading_rad': math.radians(init.heading_deg),
                  'mass_kg': mass}
        angles = np.zeros(3)
        rates = np.zeros(3)
        u = np.zeros(4)
        self._w_prev = self.initial_guess()
        for _ in range(iterations):
            x = self.model.state_from_flight(alpha_rad=angles[0], beta_rad=angles[1],
                                             bank_rad=angles[2], body_rates_rad_s=rates,
                                             **flight)
            self.reset()
            result = self.step(0.0, x, u)
            self._delta_prev = None
            angles = result.pseudo_controls[0:3]
            rates = result.rate_command
            u = result.u
        x = self.model.state_from_flight(alpha_rad=angles[0], beta_rad=angles[1],
                                         bank_rad=angles[2], body_rates_rad_s=rates, **flight)
        self.reset()
        self._delta_prev = np.array(u[1:4])
        if self.config.attitude.surface_force_time_constant_s > 0.0:
            self._surface = np.array(u[1:4])
        return x, u

    def law_values(self, t: float) -> np.ndarray:
        """Values and time derivatives of the laws at ``t`` [s] (the slots of ``law_slots``)."""
        return self._law_eval(t) if self._law_size else np.zeros(0)

    def desired(self, t_s: np.ndarray) -> dict[str, np.ndarray]:
        """Value of each imposed output's law (not the roll-rate law) at the times ``t_s``."""
        t_s = np.atleast_1d(np.asarray(t_s, dtype=float))
        values = np.array([self.law_values(t) for t in t_s]).reshape(t_s.size, -1)
        return {name: values[:, self.law_slots[name].start].copy() for name in self.law_names}

    def initial_guess(self) -> np.ndarray:
        """Return the first c.g. solve's start: alpha 10 deg, small throttle, no multipliers."""
        guess = np.zeros(self.n_unknowns)
        guess[0] = math.radians(10.0)
        guess[3] = 0.05
        return guess

    def reset(self) -> None:
        """Forget the previous step (deflection history, inclination direction)."""
        self._delta_prev = None
        self._direction = None

    def snapshot(self) -> dict[str, Any]:
        """
        Copy what one :meth:`step` carries into the next (to try a step and take it back).

        The previous solution and deflections, the inclination direction, the filtered surface
        forces and the c.g. level's last Jacobian: :meth:`restore` of a snapshot taken before
        a step makes the engine give, for any next step, what it would have given without it.
        """
        return {name: _copied(getattr(self, name)) for name in _CARRIED}

    def restore(self, snapshot: dict[str, Any]) -> None:
        """Return to the state of a :meth:`snapshot`."""
        for name in _CARRIED:
            setattr(self, name, _copied(snapshot[name]))


#: Attributes of InverseSimulation that one step leaves for the next.
_CARRIED = ('_w_prev', '_delta_prev', '_direction', '_surface', '_cg_jacobian', '_cg_seed')


def _copied(value: Any) -> Any:
    return value.copy() if isinstance(value, np.ndarray) else value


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


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of two 3-vectors (numpy.cross costs ten times more for one pair)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _roll_angle(x: Any, lat: Any, lon: Any) -> Any:
    """Euler roll chi of the body relative to local NED (symbolic)."""
    c_ne = dcm_NE(lat, lon)
    c_bn = matmul(dcm_from_quaternion(x[6:10]), c_ne.T)
    return ca.atan2(c_bn[1, 2], c_bn[2, 2])
