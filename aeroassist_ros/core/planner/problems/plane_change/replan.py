# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Receding-horizon re-planning of the atmospheric pass from a measured state.

The re-plan problem (:func:`replan_problem`) is the plane-change problem
(:func:`~.problem.plane_change_problem`: the same states, controls, path constraints, exit
conditions, objective and constants) started from a state that is measured, not planned:

- every state at t = 0 is fixed: the point-mass state (V, gamma, psi_v, N, E, R, m) to the
  measured one, and the attitude (alpha, sigma) and its rates to the values of the law the
  vehicle flies at the switch, and the first attitude accelerations (the controls) to the law's.
  So the new plan starts with the commanded alpha and sigma continuous with continuous rates and
  accelerations (C2): the switch asks for no step of the body rates nor of the moments. The
  initial values enter as the bounds of the first node, inputs of the built program
  (:meth:`~...solve.OcpSolver.solve`), so the program is built once per run and a re-plan only
  runs IPOPT;
- no deorbit impulse and no entry conditions: the only static parameter is the heading of the
  circularization; the remaining pass duration is free;
- the objective is the propellant fraction of the whole manoeuvre, 1 - m_final / m_i (with the
  measured mass fixed, the same as the least propellant from now on).

:class:`Replanner` solves it warm-started from the previous plan (its states and controls from
the switch on, shifted to the new origin). A re-plan that IPOPT does not report converged raises
:class:`~...solve.PlannerError`; the closed loop then keeps the plan it flies
(:mod:`aeroassist_ros.core.mission.closed_loop`).
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

import casadi as ca
import numpy as np

from .problem import exit_conditions, PlaneChangeProblem
from .result import merge_times, pass_outputs
from ...ocp import InitialGuess, OptimalControlProblem, Variable
from ...solution import OcpSolution
from ...solve import OcpSolver
from ....config.params import Config, param

__all__ = ['DENSE_SPAN_S', 'DENSE_STEP_S', 'GuidanceSettings', 'HEATING_LIMITS',
           'RELAXATION_HEADROOM', 'Replanner', 'ReplanSolution', 'replan_problem']

#: The heating path constraints of the plane-change problem, in its order, and their limits.
HEATING_LIMITS = (('heat_rate', 'heat_rate_limit_W_m2'),
                  ('wall_temperature', 'wall_temperature_limit_K'))
#: Relative room above the initial value left to a relaxed heating limit [1].
RELAXATION_HEADROOM = 2e-3
#: Samples of the law before a switch are replaced by the law's values every
#: ``DENSE_STEP_S`` over the last ``DENSE_SPAN_S`` before it, and a re-plan is sampled as
#: densely over its first ``DENSE_SPAN_S``, so the spline through both sides has the law's
#: slope at the switch (:func:`~aeroassist_ros.core.mission.closed_loop.switched_laws`) [s].
DENSE_SPAN_S = 20.0
DENSE_STEP_S = 0.5


@dataclasses.dataclass(frozen=True)
class GuidanceSettings(Config):
    """Closed-loop guidance of an optimal scenario's pass (``guidance`` keys; default off)."""

    replan_period_s: float = param(
        0.0, unit='s', minimum=0.0, maximum=100_000.0,
        description='Sim time between receding-horizon re-plans of the atmospheric pass from '
                    'the measured state, counted from the window start (0: open loop, no '
                    're-plan)')
    replan_min_remaining_s: float = param(
        200.0, unit='s', minimum=0.0, maximum=100_000.0,
        description='No re-plan when the plan flown leaves the atmosphere in less than this')
    replan_max_iterations: int = param(
        200, unit='1', minimum=1, maximum=100_000,
        description='IPOPT iteration limit of one re-plan (beyond: failed, the plan is kept)')
    replan_max_wall_time_s: float = param(
        60.0, unit='s', minimum=0.01, maximum=3600.0,
        description='IPOPT wall-time limit of one re-plan (beyond: failed, the plan is kept; '
                    'in the node graph the lockstep waits this long more for a re-plan step)')
    replan_mu_init: float = param(
        1e-3, unit='1', minimum=1e-12, maximum=1.0,
        description='Initial barrier parameter of a re-plan (it starts near the previous '
                    'solution)')
    replan_symbolic: str = param(
        'SX', unit='1', choices=('SX', 'MX'),
        description='Expression graph of the re-plan program: SX takes seconds more to build '
                    '(once per run) and solves about 3 times faster than MX')
    replan_samples: int = param(
        241, unit='1', minimum=10, maximum=100_000,
        description='Samples of a re-planned pass in its profiles (plus its mesh edges)')
    replan_max_exit_delay_s: float = param(
        200.0, unit='s', minimum=0.0, maximum=100_000.0,
        description='A re-plan leaves the atmosphere at most this long after the open-loop '
                    'plan does (the inverse-simulated window keeps the open-loop length)')
    replan_max_exit_advance_s: float = param(
        200.0, unit='s', minimum=0.0, maximum=100_000.0,
        description='A re-plan leaves the atmosphere at most this long before the open-loop '
                    'plan does (the inverse-simulated window keeps the open-loop length)')
    density_estimate: bool = param(
        True, unit='',
        description='Re-plan in the planning atmosphere scaled by the density estimated from '
                    'the measured drag (false: the planning atmosphere as it is)')
    lift_estimate: bool = param(
        True, unit='',
        description='Re-plan with the lift coefficient of the planning vehicle scaled by the '
                    'ratio of the measured lift-to-drag ratio to the planned one (false: '
                    'the vehicle as it is)')
    density_time_constant_s: float = param(
        10.0, unit='s', minimum=0.1, maximum=10_000.0,
        description='Time constant of the first-order filters of the measured-to-planned drag '
                    'and lift-to-drag ratios (the density and lift estimates)')
    density_min_drag_m_s2: float = param(
        0.01, unit='m/s^2', minimum=0.0, maximum=100.0,
        description='The density and lift estimates take the steps whose planned drag '
                    'deceleration is at least this (above: too thin an atmosphere to measure)')

    @property
    def enabled(self) -> bool:
        """Tell whether the pass is re-planned."""
        return self.replan_period_s > 0.0

    @property
    def estimates(self) -> bool:
        """Tell whether the re-plans use a measured estimate (density or lift)."""
        return self.density_estimate or self.lift_estimate


def replan_problem(problem: PlaneChangeProblem) -> OptimalControlProblem:
    """
    Declare the re-plan problem of a plane-change problem (module docstring).

    Its states, controls, constants, dynamics, path constraints and regularisation are those
    of ``problem.ocp``; its static parameter is the circularization heading only, its initial
    state is free in the declaration (fixed per solve), its final time the remaining pass.
    """
    base = problem.ocp
    c = problem.config
    m_i = problem.initial_mass_kg
    heading = base.parameters[base.parameter_index('circularization_heading_rad')]
    zeros = ca.DM.zeros(base.npar - 1)

    def full(p: Any) -> Any:  # the base program's parameters: no deorbit impulse
        return ca.vertcat(zeros, p[0])

    final_mass, boundary = exit_conditions(0, problem.target_radius_m,
                                           problem.earth, problem.exhaust_velocity_m_s,
                                           problem.vehicle.mass.dry_mass_kg)
    return OptimalControlProblem(
        name='aeroassisted_plane_change_replan', states=base.states, controls=base.controls,
        parameters=[heading],
        dynamics=lambda x, u, p, k: base.dynamics(x, u, full(p), k),
        final_time=Variable('remaining_pass_s', 's', 1.0, c.phase_duration_max_s, 1000.0),
        constants=dict(zip(base.constant_names, base.constant_defaults.tolist())),
        final_state={'radius_m': problem.interface_radius_m,
                     'flight_path_angle_rad': (0.0, None)},
        path_constraints=base.path_constraints, boundary_constraints=boundary,
        mayer=lambda x0, xf, p, tf, k: 1.0 - final_mass(xf, p) / m_i,
        lagrange=lambda x, u, p, k: base.lagrange(x, u, full(p), k),
        objective_scale=base.objective_scale)


@dataclasses.dataclass
class ReplanSolution:
    """
    A solved re-plan: the pass from the switch on, on the plan's time axis.

    Attributes
    ----------
    solution
        The re-plan problem's solution (phase time 0 at the switch).
    start_s
        Time of the switch on the plan's axis (0 at the deorbit impulse) [s].
    profiles
        The pass's samples as the plan's profiles (``phase`` 1 only; see
        :data:`~.result.PROFILE_UNITS`; (L/D)max not computed: NaN).
    impulse_up_east_north_m_s
        Planned circularization impulse in the local axes at the apoapsis [m/s].
    propellant_fraction
        1 - m_final / m_i the plan predicts.

    """

    solution: OcpSolution
    start_s: float
    profiles: dict[str, np.ndarray]
    impulse_up_east_north_m_s: tuple[float, float, float]
    propellant_fraction: float

    @property
    def heading_rad(self) -> float:
        """Planned circularization heading [rad]."""
        return float(self.solution.parameters[0])


class Replanner:
    """
    Re-plans the pass of one plane-change problem from measured states (module docstring).

    The program is built once (the planner's transcription and IPOPT settings, with the
    iteration and wall-time limits and the initial barrier of ``settings``); each
    :meth:`solve` runs IPOPT only.

    Parameters
    ----------
    problem
        The plane-change problem of the plan (the planner's model of the world).
    transcription
        The transcription (the planner's: :meth:`~.planner.PlaneChangePlanner.transcription`).
    settings
        The guidance settings.
    constants
        The constants the plan was solved with (Delta i_f, limits, coast corrections).

    """

    def __init__(self, problem: PlaneChangeProblem, transcription: Any,
                 settings: GuidanceSettings, constants: dict[str, float]) -> None:
        started = time.perf_counter()
        self.problem = problem
        self.settings = settings
        self.ocp = replan_problem(problem)
        defaults = dict(zip(self.ocp.constant_names, self.ocp.constant_defaults.tolist()))
        self.constants = {name: float(constants.get(name, defaults[name]))
                          for name in self.ocp.constant_names}
        ipopt = problem.config.ipopt.with_overrides({
            'max_iterations': settings.replan_max_iterations,
            'max_wall_time_s': settings.replan_max_wall_time_s,
            'mu_init': settings.replan_mu_init})
        self.solver = OcpSolver(self.ocp, transcription, ipopt, name='replanner')
        #: The heating limits the last re-plan raised (:meth:`constants_for`).
        self.relaxed: list[str] = []
        #: Wall time of building the program and the IPOPT object [s].
        self.build_time_s = time.perf_counter() - started

    def guess(self, previous: OcpSolution, offset_s: float, heading_rad: float,
              samples: int = 201) -> InitialGuess:
        """
        Return the previous plan from ``offset_s`` [s] into its phase on, shifted to 0.

        Its remaining duration (at least 10 s), states and controls interpolated by its
        transcription, and its circularization heading.
        """
        remaining = max(previous.final_time_s - offset_s, 10.0)
        tau = np.linspace(0.0, remaining, samples)
        at = np.clip(offset_s + tau, 0.0, previous.final_time_s)
        return InitialGuess(time_s=tau, states=previous.states_at(at),
                            controls=previous.controls_at(at), final_time_s=remaining,
                            parameters=np.array([heading_rad]))

    def solve(self, start_s: float, initial_state: np.ndarray, guess: InitialGuess,
              initial_accelerations: np.ndarray | None = None,
              density_scale: float = 1.0,
              remaining_max_s: float | None = None,
              lift_scale: float = 1.0,
              remaining_min_s: float | None = None) -> ReplanSolution:
        """
        Re-plan the pass from ``initial_state`` at ``start_s`` on the plan's axis.

        Parameters
        ----------
        start_s
            Time of the switch on the plan's axis [s].
        initial_state
            The 11 states at the switch (:data:`~.problem.STATE_NAMES`, SI): the measured
            point-mass state and the attitude and rates of the law flown.
        guess
            Starting point (:meth:`guess`).
        initial_accelerations
            d2 alpha/dt2, d2 sigma/dt2 at the switch [rad/s^2] (the law flown's), fixed as the
            first controls, so the attitude is C2 across the switch; None: free.
        density_scale
            The factor on the planning atmosphere's density for this re-plan [1] (the
            estimate of the world's, :class:`~aeroassist_ros.core.mission.closed_loop.
            LoadEstimator`).
        remaining_max_s
            Upper bound of the remaining pass for this re-plan [s] (None: the problem's).
        lift_scale
            The factor on the planning vehicle's lift coefficient for this re-plan [1] (the
            lift estimate of the same estimator).
        remaining_min_s
            Lower bound of the remaining pass for this re-plan [s] (None: the problem's).

        Raises
        ------
        PlannerError
            When IPOPT does not converge (status, iterations and the last iterate attached).

        """
        x0 = np.asarray(initial_state, dtype=float)
        lower, upper = self.ocp.bounds('states')
        x0 = np.clip(x0, lower, upper)  # the law's rates may graze their bounds
        controls = None
        if initial_accelerations is not None:
            u_lo, u_hi = self.ocp.bounds('controls')
            controls = {i: float(np.clip(value, u_lo[i], u_hi[i]))
                        for i, value in enumerate(np.asarray(initial_accelerations)[:2])}
        constants = self.constants_for(x0, density_scale, lift_scale)
        solution = self.solver.solve(guess, constants, initial_state=x0,
                                     initial_controls=controls,
                                     final_time_max_s=remaining_max_s,
                                     final_time_min_s=remaining_min_s)
        return self.result(start_s, solution, constants)

    def constants_for(self, initial_state: np.ndarray, density_scale: float = 1.0,
                      lift_scale: float = 1.0) -> dict[str, float]:
        """
        Return the constants of a re-plan from ``initial_state`` with the estimates' scales.

        The heating limits are imposed ``heating_margin`` below the vehicle's. A vehicle that
        flew a plan in a world denser than that plan's model can start a re-plan above that
        margin: a program whose first collocation points (seconds later, the attitude fixed
        at the start) cannot get back under it has no solution, and IPOPT then spends its
        iterations in restoration. So a limit (less its margin) that the initial state exceeds
        in the re-plan's model is raised to the initial value plus :data:`RELAXATION_HEADROOM`
        for this re-plan,
        never beyond the vehicle's own limit (the margin used up, not exceeded);
        :attr:`relaxed` names the limits raised (empty: none). Only with the density estimate
        or the lift estimate (``density_estimate``, ``lift_estimate``), whose changing
        scales put starts over the margin: in the
        nominal world the raises ratchet up (each re-plan starts a little above the last
        one's bound), 1658 K against 1649 K measured over the 10 deg pass.
        """
        constants = dict(self.constants, density_scale=float(density_scale),
                         lift_scale=float(lift_scale))
        self.relaxed = []
        if not self.settings.estimates:
            return constants
        margin = 1.0 - self.problem.config.heating_margin
        start = self.heating(np.asarray(initial_state, dtype=float)[:, None], constants)
        for name, key in HEATING_LIMITS:
            limit = constants[key]
            value = float(start[key][0])  # the initial heat rate or temperature
            if value > margin * limit:
                constants[key] = min(value * (1.0 + RELAXATION_HEADROOM) / margin,
                                     limit / margin)
                self.relaxed.append(name)
        return constants

    def heating(self, states: np.ndarray, constants: dict[str, float]) -> dict[str, np.ndarray]:
        """
        Heat rate [W/m^2] and wall temperature [K] at ``states`` (11 x n), in the re-plan's model.

        Read back from the program's own path constraints (value / limit - (1 - margin)) with
        ``constants`` (their limits and density scale), keyed by the limits' constant names
        (:data:`HEATING_LIMITS`).
        """
        n = states.shape[1]
        values = np.asarray(self.ocp.path.map(n)(states, np.zeros((self.ocp.nu, n)),
                                                 np.zeros(self.ocp.npar),
                                                 self.ocp.constant_vector(constants)),
                            dtype=float)
        margin = 1.0 - self.problem.config.heating_margin
        return {key: (values[i] + margin) * constants[key]
                for i, (_, key) in enumerate(HEATING_LIMITS)}

    def result(self, start_s: float, solution: OcpSolution,
               constants: dict[str, float] | None = None) -> ReplanSolution:
        """
        Profiles, circularization and propellant of a solved re-plan.

        The heat rate and wall temperature of the profiles are the re-plan's own, in the
        planning atmosphere scaled by the ``density_scale`` of ``constants`` (the constants
        it was solved with; default :attr:`constants`).
        """
        problem = self.problem
        tf = solution.final_time_s
        # Dense after the switch: the law flown joins the law before it with its slope
        # (aeroassist_ros.core.mission.closed_loop).
        dense = np.arange(0.0, min(DENSE_SPAN_S, tf), DENSE_STEP_S)
        tau = merge_times(merge_times(np.linspace(0.0, tf, self.settings.replan_samples),
                                      solution.control_time_s), dense)
        samples = solution.states_at(tau)
        controls = problem.flight_controls(samples, solution.controls_at(tau))
        states = samples[:, :7]
        outputs = pass_outputs(problem, states, controls, False)
        heating = self.heating(samples.T, self.constants if constants is None else constants)
        outputs['heat_rate_W_cm2'] = heating['heat_rate_limit_W_m2'] / 1e4
        outputs['wall_temperature_K'] = heating['wall_temperature_limit_K']
        profiles = {'time_s': start_s + tau, 'phase': np.ones(tau.size),
                    'altitude_m': states[:, 5] - problem.earth.radius_m,
                    'speed_m_s': states[:, 0], 'flight_path_angle_rad': states[:, 1],
                    'heading_rad': states[:, 2], 'latitude_rad': states[:, 3],
                    'longitude_rad': np.angle(np.exp(1j * states[:, 4])),
                    'mass_kg': states[:, 6], 'angle_of_attack_rad': controls[:, 0],
                    'bank_angle_rad': controls[:, 1], 'thrust_N': controls[:, 2], **outputs}
        x_exit = solution.states[-1, :7]
        heading = float(solution.parameters[0])
        circ = problem.circularization(x_exit, heading)
        components = tuple(float(circ['impulse_m_s'] @ axis) for axis in circ['impulse_axes'])
        final_mass = float(x_exit[6]) * math.exp(-float(circ['impulse_magnitude_m_s'])
                                                 / problem.exhaust_velocity_m_s)
        return ReplanSolution(
            solution=solution, start_s=float(start_s), profiles=profiles,
            impulse_up_east_north_m_s=(components[0], components[1], components[2]),
            propellant_fraction=1.0 - final_mass / problem.initial_mass_kg)
