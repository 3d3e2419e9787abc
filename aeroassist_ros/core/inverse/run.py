# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Core-only run of an inverse problem: engine steps plus the independent 6-DOF integration.

At each step the engine computes the controls from the current state; the full rigid-body
equations are then integrated over the step under those controls (Runge-Kutta 4 with
``integration_substeps`` sub-steps; on-off thrust integrated pulse by pulse, splitting the
step at every pulse edge). The achieved outputs are those of this integration, never the
engine's own prediction, so the recorded tracking errors verify the controls. The ROS graph
runs the same loop, with the integration in the dynamics node.
"""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
import math
import time
from typing import Any

import numpy as np

from .config import InverseConfig
from .engine import InverseSimulation
from .pulses import PulseTrain
from ..dynamics.common import BufferedFunction
from ..dynamics.propagation import discrete_step_function
from ..dynamics.rigid_body import RigidBodyModel
from ..models.interfaces import AtmosphereModel
from ..numerics.compiled import compile_function

__all__ = ['InverseRun', 'StepIntegrator', 'trimmed_engine', 'run_inverse', 'chattering_index']

#: Output name -> index in the rigid-body model's outputs (for the achieved values).
_ACHIEVED = {'speed': 'speed', 'altitude': 'altitude', 'latitude': 'latitude',
             'inclination_change': 'inclination_change', 'angle_of_attack': 'angle_of_attack',
             'sideslip': 'sideslip', 'bank_angle': 'bank_angle', 'roll_rate_law': 'roll_rate'}


@dataclasses.dataclass
class InverseRun:
    """
    Time histories and figures of one inverse simulation (SI, radians).

    Arrays have one row per step start t_k (``t``), plus the final state for ``states``.
    """

    config: InverseConfig
    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    thrust_command: np.ndarray
    pseudo_controls: np.ndarray
    rate_commands: np.ndarray
    desired: dict[str, np.ndarray]
    achieved: dict[str, np.ndarray]
    outputs: dict[str, np.ndarray]
    iterations: np.ndarray
    residuals: np.ndarray
    costs: np.ndarray
    saturation: dict[str, int]
    wall_time_s: float
    engine_time_s: float
    pulses: int

    @property
    def tracking_errors(self) -> dict[str, float]:
        """Largest |achieved - desired| of each output over the run (SI)."""
        return {name: float(np.max(np.abs(self.achieved[name] - self.desired[name])))
                for name in self.desired}


class StepIntegrator:
    """
    Integrates the rigid-body equations over one control step, continuous or pulsed thrust.

    Parameters
    ----------
    model
        The rigid-body equations.
    step_s
        Control step [s].
    substeps
        Runge-Kutta 4 substeps per step (per pulse segment, proportionally, at least one).
    pulses
        The pulse generator for on-off thrust, or None for a continuous level.

    """

    def __init__(self, model: RigidBodyModel, step_s: float, substeps: int,
                 pulses: PulseTrain | None = None) -> None:
        self.step_s = step_s
        self.substeps = substeps
        self.pulses = pulses
        # Compiled to C like the engine's functions (same numbers, about 4x faster).
        self._fixed = BufferedFunction(compile_function(
            discrete_step_function(model, step_s, substeps)))
        self._variable = BufferedFunction(compile_function(discrete_step_function(model, None, 1)))
        #: Impulse delivered by the pulses in excess of the commanded mean thrust [N s]:
        #: integral of (T_pulse - T_mean) dt since the start, a bounded sawtooth.
        self.impulse_excess_Ns = 0.0

    @classmethod
    def for_problem(cls, config: InverseConfig, model: RigidBodyModel) -> StepIntegrator:
        """Build the integrator of a declared problem: its step, substeps and thrust mode."""
        propulsion = model.propulsion
        pulses = (PulseTrain(propulsion.pulse_thrust_N, propulsion.pulse_width_s)
                  if config.controls.thrust_mode == 'pulses' else None)
        return cls(model, config.step_s, config.integration_substeps, pulses)

    def step(self, x: np.ndarray, u: np.ndarray, t_s: float,
             pulse_frequency_Hz: float = 0.0) -> np.ndarray:
        """State at t_s + step_s from ``x`` at t_s under ``u`` (thrust u[0] or pulses)."""
        if self.pulses is None:
            return np.asarray(self._fixed(x, u)).ravel()
        segments = self.pulses.segments(t_s, t_s + self.step_s, pulse_frequency_Hz)
        self.impulse_excess_Ns += sum((t_to - t_from) * (thrust - u[0])
                                      for t_from, t_to, thrust in segments)
        y = np.asarray(x, dtype=float)
        for t_from, t_to, thrust in segments:
            length = t_to - t_from
            if length <= 0.0:
                continue
            pieces = max(1, math.ceil(self.substeps * length / self.step_s - 1e-9))
            useg = np.array([thrust, u[1], u[2], u[3]])
            for _ in range(pieces):
                y = np.asarray(self._variable(y, useg, length / pieces)).ravel()
        return y


def chattering_index(values: np.ndarray, span: float) -> float:
    """
    Step-to-step oscillation of a control history, as a fraction of the control's span.

    RMS(u_{k+1} - 2 u_k + u_{k-1}) / (4 span): the amplitude of the component that reverses
    at every step (for u_k = c + a (-1)^k it is a / span), about dt^2 |u''| / (4 span) for a
    smooth history. ``span`` is the control's full range (deflection limits, T_max, ...).
    """
    values = np.asarray(values, dtype=float)
    if values.size < 3 or not span > 0.0:
        return 0.0
    return float(np.sqrt(np.mean(np.diff(values, 2) ** 2)) / (4.0 * span))


def trimmed_engine(config: InverseConfig, model: RigidBodyModel,
                   deflection_limits_rad: tuple[tuple[float, float], ...],
                   deflection_rate_limits_rad_s: tuple[float, ...],
                   profiles: dict[str, tuple[np.ndarray, np.ndarray]] | None = None
                   ) -> tuple[InverseSimulation, np.ndarray, np.ndarray]:
    """
    Build the inverse simulation of ``config``, trimmed, with the roll-law gain set (eq. 2).

    Returns ``(engine, x0, u0)``: the engine after :meth:`InverseSimulation.initial_state`,
    the trimmed initial 6-DOF state and control. Arguments as for :func:`run_inverse`.
    """
    engine = InverseSimulation(config, model, deflection_limits_rad,
                               deflection_rate_limits_rad_s, profiles)
    atmosphere: AtmosphereModel = model.atmosphere  # type: ignore[assignment]
    x0, u0 = engine.initial_state()
    engine.chi0_1_s = roll_law_gain(config, model, x0, atmosphere)
    return engine, x0, u0


def run_inverse(config: InverseConfig, model: RigidBodyModel,
                deflection_limits_rad: tuple[tuple[float, float], ...],
                deflection_rate_limits_rad_s: tuple[float, ...],
                progress: Callable[[float, float], None] | None = None,
                profiles: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
                truth_model: RigidBodyModel | None = None,
                truth_initial_state: Callable[[np.ndarray], np.ndarray] | None = None,
                guidance: Callable[[int, float, np.ndarray], Any] | None = None
                ) -> InverseRun:
    """
    Run the inverse simulation of ``config`` through the core (no ROS).

    Parameters
    ----------
    config
        The declared inverse problem.
    model
        Rigid-body equations of the vehicle in its atmosphere.
    deflection_limits_rad, deflection_rate_limits_rad_s
        Surface limits (elevator, aileron, rudder).
    progress
        Called as progress(t, duration) about every 2 % of the run.
    profiles
        Samples of the outputs whose law is ``profile`` (see InverseSimulation).
    truth_model
        The equations the 6-DOF integration flies when the world is not ``model`` (the
        scenario's truth, :mod:`aeroassist_ros.core.mission.truth`); None: ``model``. The
        engine keeps ``model`` and sees the truth only through the state; the achieved
        outputs are the truth's.
    truth_initial_state
        Maps the trimmed initial state to the one the truth starts from (initial-state and
        mass errors); None: the trimmed state.
    guidance
        Closed-loop guidance: called as ``guidance(k, t_k, x_k)`` at every step before the
        engine's step; new samples of the profile laws it returns (not None) are flown from
        that step on (:meth:`~.engine.InverseSimulation.set_profiles`), and the desired
        outputs recorded are those of the laws flown at each step. None: the laws do not
        change (open loop).

    Returns
    -------
    InverseRun
        Histories, tracking errors and timings.

    """
    started = time.perf_counter()
    engine, x, u = trimmed_engine(config, model, deflection_limits_rad,
                                  deflection_rate_limits_rad_s, profiles)
    dt = config.step_s
    n_steps = int(round(config.duration_s / dt))
    pulsed = config.controls.thrust_mode == 'pulses'
    world = model if truth_model is None else truth_model
    integrator = StepIntegrator.for_problem(config, world)
    if truth_initial_state is not None:
        x = truth_initial_state(x)

    states = np.zeros((n_steps + 1, 14))
    controls = np.zeros((n_steps, 4))
    command = np.zeros(n_steps)
    pseudo = np.zeros((n_steps, 4))
    rates = np.zeros((n_steps, 3))
    iterations = np.zeros(n_steps, dtype=int)
    residuals = np.zeros(n_steps)
    costs = np.zeros(n_steps)
    saturation: dict[str, int] = {}
    engine_time = 0.0
    report_every = max(1, n_steps // 50)
    law_rows = (np.zeros((n_steps, engine.law_values(0.0).size)) if guidance is not None
                else None)
    for k in range(n_steps):
        t = k * dt
        states[k] = x
        if guidance is not None and law_rows is not None:
            laws = guidance(k, t, x)
            if laws is not None:
                engine.set_profiles(laws)
            law_rows[k] = engine.law_values(t)
        tick = time.perf_counter()
        result = engine.step(t, x, u, k, integrator.impulse_excess_Ns)
        engine_time += time.perf_counter() - tick
        u = result.u
        controls[k] = u
        command[k] = result.thrust_command
        pseudo[k] = result.pseudo_controls
        rates[k] = result.rate_command
        iterations[k] = result.iterations
        residuals[k] = result.residual
        costs[k] = result.cost
        for name in result.saturated:
            saturation[name] = saturation.get(name, 0) + 1
        x = integrator.step(x, u, t, result.thrust_command if pulsed else 0.0)
        if not np.all(np.isfinite(x)):
            raise FloatingPointError(f'step {k} (t = {t:.3f} s): the 6-DOF state is not finite')
        if progress is not None and k % report_every == 0:
            progress(t, config.duration_s)
    states[n_steps] = x
    t_all = np.arange(n_steps) * dt
    outputs = world.outputs_along(states[:n_steps])
    desired = desired_outputs(engine, t_all, outputs, law_rows)
    achieved = {name: outputs[_ACHIEVED[name]] for name in desired}
    return InverseRun(config=config, t=t_all, states=states, controls=controls,
                      thrust_command=command, pseudo_controls=pseudo, rate_commands=rates,
                      desired=desired, achieved=achieved, outputs=outputs,
                      iterations=iterations, residuals=residuals, costs=costs,
                      saturation=saturation, wall_time_s=time.perf_counter() - started,
                      engine_time_s=engine_time,
                      pulses=integrator.pulses.pulses if integrator.pulses else 0)


def roll_law_gain(config: InverseConfig, model: RigidBodyModel, x0: np.ndarray,
                  atmosphere: AtmosphereModel) -> float:
    """
    Return the paper's chi_0 = 2 sqrt(chi_1 (g/V - V/R)) at the initial state [1/s] (eq. 2).

    g = mu / R^2 and V the Earth-relative speed; 0 when the roll-rate law is off.
    """
    law = config.outputs.roll_rate_law
    if not law.enabled:
        return 0.0
    radius = float(np.linalg.norm(x0[0:3]))
    speed = float(np.linalg.norm(x0[3:6]))
    gravity = model.earth.mu_m3_s2 / radius ** 2
    inner = law.chi1_1_s * (gravity / speed - speed / radius)
    if inner < 0.0:
        raise ValueError(f'roll_rate_law: chi_1 (g/V - V/R) = {inner:.3e} < 0 at the initial '
                         'state (faster than circular): chi_0 is not real')
    return 2.0 * math.sqrt(inner)


def desired_outputs(engine: InverseSimulation, t_s: np.ndarray,
                    outputs: dict[str, np.ndarray],
                    law_rows: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """
    Desired value of each imposed output at the times ``t_s`` (the roll-rate law from x).

    ``law_rows``, if given, are the laws' values at each of the times (one row per time, the
    slots of ``engine.law_slots``: the laws flown then); else the engine's laws now.
    """
    if law_rows is None:
        desired = engine.desired(t_s)
    else:
        desired = {name: law_rows[:, engine.law_slots[name].start].copy()
                   for name in engine.law_names}
    if engine.config.outputs.roll_rate_law.enabled:
        chi1 = engine.config.outputs.roll_rate_law.chi1_1_s
        desired['roll_rate_law'] = (-engine.chi0_1_s * outputs['roll']
                                    - chi1 * outputs['sideslip'])
    return {name: desired[name] for name in engine.config.outputs.active()}
