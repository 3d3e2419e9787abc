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

from .attitude_level import AttitudeLevel
from .cg_level import CgLevel
from .config import InverseConfig
from ..dynamics.common import BufferedFunction
from ..dynamics.rigid_body import RigidBodyModel
from ..earth.attitude import dcm_from_quaternion
from ..numerics.compiled import compile_function

__all__ = ['InverseSimulation', 'StepResult']

#: Largest second Newton step of the fused c.g. solve that is accepted without iterating.
_FUSED_ACCEPT = 1e-6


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


class InverseSimulation(CgLevel, AttitudeLevel):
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
        super().__init__(config, model, deflection_limits_rad, deflection_rate_limits_rad_s,
                         profiles)
        self._build_cg_level()
        self._build_attitude_level()
        # One call per step for nominal problems; the redundant problem's KKT system makes that
        # call large (its compile time grows past a minute), so its c.g. level is one call of
        # its own (the Newton-KKT iteration unrolled around the compiled functions, see
        # CgLevel._build_cg_unrolled) and its attitude level another.
        self._fused = self._build_fused() if config.fused and not self.redundant else None
        # The attitude half alone is small: the redundant problem uses it after its KKT solve.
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

    # -- public API -----------------------------------------------------------------------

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
