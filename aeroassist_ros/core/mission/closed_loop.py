# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Closed-loop guidance of an optimal pass: receding-horizon re-plans from the measured state.

With ``guidance.replan_period_s`` > 0 the pass is re-planned at the steps k_j = round(j P / dt)
(j = 1, 2, ...; P the period, sim time counted from the window start) while the plan flown
leaves the atmosphere at least ``guidance.replan_min_remaining_s`` later. A re-plan at step k
starts from the 6-DOF state at t_k (the measured point-mass state and mass) and from the
attitude of the law flown (alpha, sigma and their rates at t_k), solved on the planner's model
(:mod:`aeroassist_ros.core.planner.problems.plane_change.replan`); the inverse simulation flies
it from step k on (the same step: sim time waits for the re-plan). Re-plan j gets plan id j; a
re-plan that does not converge keeps the plan flown and is recorded with its IPOPT status.

The law flown after a switch (:func:`switched_laws`): the law before the switch (its samples,
and its values every ``DENSE_STEP_S`` over the ``DENSE_SPAN_S`` before t_k), then the samples
of the new plan from t_k on (as dense after t_k), through one cubic B-spline (as every profile
law). alpha and sigma: the new plan starts at the law's values, rates and accelerations, so the
law is continuous across t_k with its rate and acceleration (no jump). V: the new plan
starts at the measured speed, so the samples before the switch are shifted by the speed error at
t_k: the speed error is reset to zero at each switch (the error feedback then starts again from
zero, a step of the commanded thrust of the speed bandwidth times the error and mass).

:class:`ClosedLoopGuidance` is the schedule and the law flown, shared by the core-only run and
the graph's nodes (each holds one and calls :meth:`ClosedLoopGuidance.check` once per step, so
they agree on every re-plan step); :class:`ClosedLoopPlanner` adds the re-planning (the
core-only run and the trajectory_planner node).
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

import casadi as ca
import numpy as np

from ..dynamics.rigid_body import point_mass_state_from_rigid_body, rigid_body_loads
from ..earth.attitude import aerodynamic_angles, dcm_from_quaternion
from ..inverse.laws import profile_expression
from ..planner.problems.plane_change.problem import aero_forces, PlaneChangeProblem
from ..planner.problems.plane_change.replan import (DENSE_SPAN_S, DENSE_STEP_S,
                                                    GuidanceSettings, Replanner, ReplanSolution)
from ..planner.solve import PlannerError

__all__ = ['ClosedLoopGuidance', 'ClosedLoopPlanner', 'DENSE_SPAN_S', 'DENSE_STEP_S',
           'LoadEstimator', 'ReplanRecord', 'SWITCH_GAP_S', 'exit_time_of', 'law_along',
           'law_at', 'load_ratio_function', 'pass_samples', 'switched_laws']

#: The samples before the dense span (:data:`DENSE_SPAN_S`, :data:`DENSE_STEP_S` of the
#: re-plan module) closer than this to it are dropped [s].
SWITCH_GAP_S = 1.0
#: The laws a re-plan changes: output -> the plan profile it follows.
LAW_PROFILES = {'angle_of_attack': 'angle_of_attack_rad', 'bank_angle': 'bank_angle_rad',
                'speed': 'speed_m_s'}


@dataclasses.dataclass(frozen=True)
class ReplanRecord:
    """
    One re-plan attempt.

    Attributes
    ----------
    plan_id
        j of the j-th re-plan (the open-loop plan is 0).
    step, time_s
        The step k and its sim time t_k from the window start [s].
    status
        IPOPT's return status.
    accepted
        Converged: flown from t_k on; else the plan flown is kept.
    iterations, solve_time_s
        IPOPT iterations and the wall time of the solve [s].
    propellant_fraction
        1 - m_final / m_i the re-plan predicts (NaN when not accepted).
    exit_time_s
        Its planned interface exit, sim time from the window start [s] (NaN when not
        accepted).
    density_scale
        The factor on the planning atmosphere's density the re-plan was solved with (the
        density estimate at t_k; 1 without it) [1].
    relaxed
        The heating limits raised to the initial state's values for this re-plan
        (:meth:`~...planner.problems.plane_change.replan.Replanner.constants_for`).
    lift_scale
        The factor on the planning vehicle's lift coefficient the re-plan was solved with
        (the lift estimate at t_k; 1 without it) [1].

    """

    plan_id: int
    step: int
    time_s: float
    status: str
    accepted: bool
    iterations: int
    solve_time_s: float
    propellant_fraction: float = math.nan
    exit_time_s: float = math.nan
    density_scale: float = 1.0
    relaxed: tuple[str, ...] = ()
    lift_scale: float = 1.0

    def as_dict(self) -> dict[str, Any]:
        """Plain-Python form for JSON (None where a value is NaN)."""
        return {key: None if isinstance(value, float) and math.isnan(value)
                else list(value) if isinstance(value, tuple) else value
                for key, value in dataclasses.asdict(self).items()}


def law_at(samples: tuple[np.ndarray, np.ndarray], t_s: float) -> tuple[float, float, float]:
    """Value and first and second derivatives at ``t_s`` of the profile law of ``samples``."""
    values = law_along(samples, np.array([t_s]))
    return float(values[0, 0]), float(values[1, 0]), float(values[2, 0])


def law_along(samples: tuple[np.ndarray, np.ndarray], t_s: np.ndarray) -> np.ndarray:
    """Rows: value, first and second derivatives of the profile law of ``samples`` at ``t_s``."""
    t = ca.SX.sym('t')
    law = profile_expression(samples[0], samples[1], t)
    rate = ca.jacobian(law, t)
    function = ca.Function('law_along', [t], [ca.vertcat(law, rate, ca.jacobian(rate, t))])
    times = np.atleast_1d(np.asarray(t_s, dtype=float))
    return np.asarray(function.map(times.size)(times[None, :]), dtype=float)


def switched_laws(laws: dict[str, tuple[np.ndarray, np.ndarray]],
                  new: dict[str, tuple[np.ndarray, np.ndarray]], t_switch_s: float
                  ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """
    Return the law samples flown after a switch at ``t_switch_s`` (module docstring).

    ``laws`` are the samples flown before, ``new`` the new plan's from ``t_switch_s`` on
    (output -> (t [s], values), the window's time axis).
    """
    out = dict(laws)
    dense = t_switch_s - DENSE_SPAN_S + DENSE_STEP_S * np.arange(
        int(round(DENSE_SPAN_S / DENSE_STEP_S)))
    for name, (t_new, v_new) in new.items():
        t_old, v_old = laws[name]
        keep = t_old < dense[0] - SWITCH_GAP_S
        times = np.concatenate([t_old[keep], dense])
        old = np.concatenate([v_old[keep], law_along(laws[name], dense)[0]])
        if name == 'speed':
            old = old + (float(v_new[0]) - law_at(laws[name], t_switch_s)[0])
        out[name] = (np.concatenate([times, t_new]), np.concatenate([old, v_new]))
    return out


def pass_samples(profiles: dict[str, np.ndarray], start_s: float
                 ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Return a re-plan's alpha, sigma, V samples on the window axis (``start_s`` its start)."""
    t = np.asarray(profiles['time_s'], dtype=float)
    return {name: (t - start_s, np.asarray(profiles[key], dtype=float))
            for name, key in LAW_PROFILES.items()}


def exit_time_of(profiles: dict[str, np.ndarray], start_s: float) -> float:
    """Planned interface exit of a plan's profiles on the window axis (``start_s``) [s]."""
    t = np.asarray(profiles['time_s'], dtype=float)
    return float(np.max(t[np.asarray(profiles['phase']) == 1])) - start_s


def load_ratio_function(problem: PlaneChangeProblem) -> ca.Function:
    """
    Return ``(x_0, x_1, dt) -> (D_m / D_p, D_p / m, (L/D)_m / (L/D)_p, (L/D)_p, D_m)``.

    The measured (m) and planned (p) drag ratio, planned drag deceleration [m/s^2], ratio of the
    lift-to-drag ratios, planned lift-to-drag ratio, measured drag [N].

    ``x_0``, ``x_1``: the 14 rigid-body states at the ends of a step of ``dt`` [s]. The mean
    acceleration (v_1 - v_0) / dt, ECEF, less the vacuum one at the step's midpoint (gravity,
    Coriolis and centrifugal terms, and the thrust along body x that the mass flow gives,
    T = -dm/dt c with the planner's exhaust velocity c) is the aerodynamic acceleration; its
    component against the Earth-relative velocity times the mass is the measured drag, the
    magnitude of the rest the measured lift (the side force of a flight at zero sideslip is
    nil). The planned lift and drag are the planning model's (trimmed vehicle, planning
    atmosphere) at the midpoint's altitude, speed and angle of attack. The drag ratio is the
    density of the world relative to the planning atmosphere's, times the drag coefficient's
    (the estimate cannot tell them apart, as no drag-based estimate can); the ratio of the
    lift-to-drag ratios is the world's lift coefficient relative to the model's, whatever the
    density (the lift-to-drag estimate of entry guidance; with a drag-coefficient error, the
    C_L ratio over the C_D ratio, whose C_D part the drag ratio then carries). The midpoint
    rule is second order in dt: at dt = 0.1 s its error is far below the drag of the thinnest
    air the estimate takes.
    """
    x_0, x_1, dt = ca.SX.sym('x_0', 14), ca.SX.sym('x_1', 14), ca.SX.sym('dt')
    r = 0.5 * (x_0[0:3] + x_1[0:3])
    v = 0.5 * (x_0[3:6] + x_1[3:6])
    quaternion = 0.5 * (x_0[6:10] + x_1[6:10])
    dcm_BE = dcm_from_quaternion(quaternion / ca.norm_2(quaternion))
    mass = 0.5 * (x_0[13] + x_1[13])
    thrust = (x_0[13] - x_1[13]) / dt * problem.exhaust_velocity_m_s
    vacuum, _ = rigid_body_loads(r, v, dcm_BE, mass, ca.vertcat(thrust, 0.0, 0.0, 0.0),
                                 earth=problem.earth)
    aerodynamic = (x_1[3:6] - x_0[3:6]) / dt - vacuum
    speed = ca.norm_2(v)
    along = ca.dot(aerodynamic, v) / speed
    drag = -mass * along
    lift = mass * ca.norm_2(aerodynamic - along * v / speed)
    _, alpha, _ = aerodynamic_angles(dcm_BE @ v)
    state = ca.vertcat(speed, 0.0, 0.0, 0.0, 0.0, ca.norm_2(r), mass)
    planned_lift, planned_drag = aero_forces(problem, state, alpha)
    planned_lift_to_drag = ca.fabs(planned_lift) / planned_drag
    return ca.Function('load_ratios', [x_0, x_1, dt],
                       [drag / planned_drag, planned_drag / mass,
                        (lift / drag) / planned_lift_to_drag, planned_lift_to_drag, drag],
                       ['x_0', 'x_1', 'dt'], ['ratio', 'planned_drag_m_s2', 'lift_ratio',
                                              'planned_lift_to_drag', 'drag_N'])


class LoadEstimator:
    """
    The world's density and lift relative to the planning model's, from the measured loads.

    Each step the drag ratio and the lift-to-drag ratio of :func:`load_ratio_function` over
    the step just flown are filtered (first order, time constant ``density_time_constant_s``;
    the first step taken sets the estimates) when the planned drag deceleration is at least
    ``density_min_drag_m_s2`` (thinner air is not measured); the lift-to-drag ratio also
    needs a planned L/D of at least :data:`MIN_LIFT_TO_DRAG` and a positive measured drag (a
    small planned lift would blow the ratio up). The estimates start at 1, stay
    within [0.5, 2] and are held when no step is taken. A re-plan scales the planning
    atmosphere's density by :attr:`scale` (``density_estimate``: a density bias, as drag-based
    entry guidance does) and the planning vehicle's lift coefficient by :attr:`lift_scale`
    (``lift_estimate``) for the rest of the pass, so that its heating constraints hold in the
    world flown and not only in the model. Fed with the states of the 6-DOF, in order; a
    missing step (not k + 1) restarts the difference.
    """

    #: Bounds of the estimates [1].
    BOUNDS = (0.5, 2.0)
    #: Smallest planned lift-to-drag ratio of a lift sample [1].
    MIN_LIFT_TO_DRAG = 0.1

    def __init__(self, problem: PlaneChangeProblem, settings: GuidanceSettings,
                 step_s: float) -> None:
        self.settings = settings
        self.step_s = float(step_s)
        self.function = load_ratio_function(problem)
        #: The density estimate [1], the lift-coefficient estimate [1], the steps each took.
        self.scale = 1.0
        self.lift_scale = 1.0
        self.samples = 0
        self.lift_samples = 0
        self._previous: tuple[int, np.ndarray] | None = None

    def observe(self, step: int, x: np.ndarray) -> float:
        """Take the state ``x`` (14 rigid-body states) of step ``step``; return the density."""
        x = np.asarray(x, dtype=float)
        previous, self._previous = self._previous, (step, x)
        if previous is None or previous[0] != step - 1:
            return self.scale
        ratio, drag, lift, planned_lift_to_drag, measured_drag = (
            float(v) for v in self.function(previous[1], x, self.step_s))
        if not (drag >= self.settings.density_min_drag_m_s2 and math.isfinite(ratio)):
            return self.scale
        low, high = self.BOUNDS
        gain = min(1.0, self.step_s / self.settings.density_time_constant_s)
        self.scale = _filtered(self.scale, min(max(ratio, low), high), gain, self.samples)
        self.samples += 1
        if (planned_lift_to_drag >= self.MIN_LIFT_TO_DRAG and measured_drag > 0.0
                and math.isfinite(lift)):
            self.lift_scale = _filtered(self.lift_scale, min(max(lift, low), high), gain,
                                        self.lift_samples)
            self.lift_samples += 1
        return self.scale


def _filtered(estimate: float, sample: float, gain: float, samples: int) -> float:
    """First-order filter step: the first sample sets the estimate."""
    return sample if samples == 0 else estimate + gain * (sample - estimate)


class ClosedLoopGuidance:
    """
    The re-plan schedule and the law flown, for one pass (module docstring).

    Parameters
    ----------
    settings
        The guidance settings.
    laws
        The samples of the open-loop plan's laws (output -> (t [s], values), window axis).
    exit_time_s
        The open-loop plan's interface exit on the window axis [s].
    step_s, steps
        The inverse simulation's step and number of steps.

    """

    def __init__(self, settings: GuidanceSettings,
                 laws: dict[str, tuple[np.ndarray, np.ndarray]], exit_time_s: float,
                 step_s: float, steps: int) -> None:
        self.settings = settings
        self.laws = dict(laws)
        self.exit_time_s = float(exit_time_s)
        #: The open-loop plan's exit [s] (window axis): a re-plan's exit is bounded after it.
        self.open_loop_exit_time_s = float(exit_time_s)
        self.step_s = step_s
        self.steps = steps
        #: Id of the plan flown (0: the open-loop plan) and of the next re-plan attempt.
        self.plan_id = 0
        self.next_id = 1
        self.records: list[ReplanRecord] = []

    def _scheduled_step(self) -> int:
        return int(round(self.next_id * self.settings.replan_period_s / self.step_s))

    def check(self, step: int) -> bool:
        """
        Tell whether step ``step`` is a re-plan step; call once per step, in order.

        True at the scheduled steps (the period, from the window start) while the plan flown
        leaves the atmosphere at least ``replan_min_remaining_s`` after the step.
        """
        if not self.settings.enabled or step >= self.steps or step != self._scheduled_step():
            return False
        remaining = self.exit_time_s - step * self.step_s
        if remaining < self.settings.replan_min_remaining_s:
            self.next_id = 1 << 62  # no more re-plans: the pass ends on the plan flown
            return False
        return True

    def attitude_at(self, t_s: float) -> tuple[np.ndarray, np.ndarray]:
        """
        Return the law flown at ``t_s``: (alpha, sigma and their rates), their accelerations.

        [rad], [rad/s] and [rad/s^2]: the re-plan's initial attitude states and first controls.
        """
        alpha, alpha_rate, alpha_acc = law_at(self.laws['angle_of_attack'], t_s)
        sigma, sigma_rate, sigma_acc = law_at(self.laws['bank_angle'], t_s)
        return (np.array([alpha, sigma, alpha_rate, sigma_rate]),
                np.array([alpha_acc, sigma_acc]))

    def apply(self, record: ReplanRecord,
              samples: dict[str, tuple[np.ndarray, np.ndarray]] | None) -> None:
        """
        Take the outcome of the re-plan due now: fly ``samples`` from its time on (accepted).

        ``samples`` are the new plan's (:func:`pass_samples`), None for a failed re-plan.
        """
        self.records.append(record)
        self.next_id = record.plan_id + 1
        if record.accepted and samples is not None:
            self.laws = switched_laws(self.laws, samples, record.time_s)
            self.plan_id = record.plan_id
            self.exit_time_s = record.exit_time_s

    def summary(self) -> dict[str, Any]:
        """Return the ``replan`` part of an optimal run's summary."""
        times = [r.solve_time_s for r in self.records]
        accepted = [r for r in self.records if r.accepted]
        return {
            'enabled': self.settings.enabled,
            'period_s': self.settings.replan_period_s,
            'min_remaining_s': self.settings.replan_min_remaining_s,
            'attempts': len(self.records), 'accepted': len(accepted),
            'failed': len(self.records) - len(accepted),
            'flown_plan_id': self.plan_id,
            'solve_time_median_s': float(np.median(times)) if times else None,
            'solve_time_max_s': float(np.max(times)) if times else None,
            'iterations_median': float(np.median([r.iterations for r in self.records]))
            if self.records else None,
            'records': [r.as_dict() for r in self.records],
        }


class ClosedLoopPlanner:
    """
    The re-planning side of the closed loop: the planner's model, the warm starts.

    Parameters
    ----------
    plan
        The open-loop plan (a
        :class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangeResult`).
    transcription
        The planner's transcription (of ``planner.transcription()``).
    settings
        The guidance settings.
    start_s
        The window start on the plan's axis [s].

    """

    def __init__(self, plan: Any, transcription: Any, settings: GuidanceSettings,
                 start_s: float) -> None:
        self.replanner = Replanner(plan.problem, transcription, settings, plan.constants)
        self.start_s = float(start_s)
        #: The density and lift estimates (built at the first :meth:`observe`, from the step).
        self.estimator: LoadEstimator | None = None
        self.earth = plan.problem.earth
        self._previous = plan.solution
        self._origin_s = float(plan.entry_time_s)
        self._heading = float(plan.solution.parameters[
            list(plan.solution.parameter_names).index('circularization_heading_rad')])
        #: The accepted re-plans by plan id.
        self.plans: dict[int, ReplanSolution] = {}

    def flown_impulse(self, guidance: ClosedLoopGuidance, open_loop: Any) -> Any:
        """Return the plan flown's circularization impulse: ``open_loop`` until a re-plan is."""
        flown = self.plans.get(guidance.plan_id)
        return open_loop if flown is None else flown.impulse_up_east_north_m_s

    def observe(self, guidance: ClosedLoopGuidance, step: int, x: np.ndarray) -> None:
        """Take the 6-DOF state ``x`` of every step ``step`` (the density and lift estimates)."""
        if not guidance.settings.estimates:
            return
        if self.estimator is None:
            self.estimator = LoadEstimator(self.replanner.problem, guidance.settings,
                                           guidance.step_s)
        self.estimator.observe(step, x)

    def replan(self, guidance: ClosedLoopGuidance, step: int, x: np.ndarray
               ) -> tuple[ReplanRecord, ReplanSolution | None]:
        """
        Re-plan at ``step`` from the 6-DOF state ``x`` (14 rigid-body states) and apply it.

        Returns the record and the re-plan (None when it failed); ``guidance`` flies it.
        """
        t_s = step * guidance.step_s
        t_plan = self.start_s + t_s
        measured = point_mass_state_from_rigid_body(np.asarray(x, dtype=float), self.earth)
        attitude, accelerations = guidance.attitude_at(t_s)
        initial = np.concatenate([measured, attitude])
        guess = self.replanner.guess(self._previous, t_plan - self._origin_s, self._heading)
        plan_id = guidance.next_id
        settings = guidance.settings
        scale = (self.estimator.scale if self.estimator is not None and settings.density_estimate
                 else 1.0)
        lift_scale = (self.estimator.lift_scale
                      if self.estimator is not None and settings.lift_estimate else 1.0)
        started = time.perf_counter()
        try:
            exit_s = guidance.open_loop_exit_time_s - t_s
            solved = self.replanner.solve(
                t_plan, initial, guess, accelerations, density_scale=scale,
                lift_scale=lift_scale,
                remaining_max_s=exit_s + settings.replan_max_exit_delay_s,
                remaining_min_s=max(1.0, exit_s - settings.replan_max_exit_advance_s))
        except PlannerError as error:
            iterate = error.iterate
            record = ReplanRecord(plan_id, step, t_s, error.status, False, error.iterations,
                                  iterate.solve_time_s if iterate is not None
                                  else time.perf_counter() - started, density_scale=scale,
                                  relaxed=tuple(self.replanner.relaxed), lift_scale=lift_scale)
            guidance.apply(record, None)
            return record, None
        solution = solved.solution
        record = ReplanRecord(plan_id, step, t_s, solution.status, True, solution.iterations,
                              solution.solve_time_s, solved.propellant_fraction,
                              exit_time_of(solved.profiles, self.start_s), scale,
                              tuple(self.replanner.relaxed), lift_scale)
        guidance.apply(record, pass_samples(solved.profiles, self.start_s))
        self._previous, self._origin_s, self._heading = solution, t_plan, solved.heading_rad
        self.plans[plan_id] = solved
        return record, solved
