# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The attitude level of the inverse simulation (the method: :mod:`.engine`).

From the commanded angles and their rates, the exact kinematics give the commanded body rates,
Euler's equations the moments to produce, and a Newton solve of the aerodynamic moment model
the surface deflections. :class:`AttitudeLevel` is one half of
:class:`~.engine.InverseSimulation`.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from .base import EngineBase
from ..dynamics.common import BufferedFunction
from ..dynamics.rigid_body import rigid_body_loads
from ..earth.attitude import dcm_from_quaternion, quaternion_rates
from ..earth.frames import cross3, dcm_NE, earth_rate_E, ecef_to_spherical, matmul
from ..numerics.compiled import compile_function
from ..numerics.ops import CA


__all__ = ['AttitudeLevel']


class AttitudeLevel(EngineBase):
    """The attitude level: builds its functions and solves the moments at each step."""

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
        moment_req = inertia * omega_dot_cmd + cross3(omega, inertia * omega)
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


def _roll_angle(x: Any, lat: Any, lon: Any) -> Any:
    """Euler roll chi of the body relative to local NED (symbolic)."""
    c_ne = dcm_NE(lat, lon)
    c_bn = matmul(dcm_from_quaternion(x[6:10]), c_ne.T)
    return ca.atan2(c_bn[1, 2], c_bn[2, 2])
