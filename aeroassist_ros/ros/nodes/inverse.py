# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ``inverse_simulation`` node: for each state, the controls of the next step.

It loads the scenario (parameters ``scenario`` and ``overrides``; an optimal scenario's
problem is derived from the plan on ``guidance/profile`` by
:func:`~aeroassist_ros.ros.problem.graph_problem`, as the core's ``run_optimal_scenario``
derives it) and builds its core objects exactly as
:func:`aeroassist_ros.core.inverse.run.run_inverse` does: the rigid-body model, the
:class:`~aeroassist_ros.core.inverse.engine.InverseSimulation` (with the samples of
``guidance/profile`` for the outputs whose law is ``profile``, i.e. the planner's), the trimmed
initial state and the roll-law gain. It publishes the trimmed state once on ``initial_state``
(latched; the dynamics node starts from it, so there is one source of the trim), then answers
every ``state/vector`` of the lockstep (:class:`~aeroassist_ros.ros.lockstep.LockstepClient`)
with ``controls`` stamped like the state: ``engine.step(t_k, x_k, u_(k-1), k, impulse_excess)``
with t_k = k dt from the step index in the state, so the numbers are those of the core-only
run. Off the critical path (while the dynamics node integrates) it publishes the step's
``guidance/commands`` and, with ``speculate``, computes the next step ahead on the state the
dynamics node will send (see :class:`InverseResponder`). The final state of the run (step =
number of steps) gets no reply.

Closed loop (``guidance.replan_period_s`` > 0): it follows the core's re-plan schedule
(:class:`~aeroassist_ros.core.mission.closed_loop.ClosedLoopGuidance`); at a re-plan step it
waits for that re-plan on ``guidance/profile`` (its ``plan_id``) before answering, then flies
it from that step on (a prediction made with the laws before is discarded).

Topics (see :mod:`.contract`):
subscribes ``guidance/profile`` (latched), ``state/vector``; publishes ``initial_state``
(latched), ``controls``, ``guidance/commands``, ``status``.
ROS parameters: ``scenario``, ``overrides`` and the scenario's values (see
:func:`~aeroassist_ros.ros.runtime.declare_scenario`), and :class:`InverseNodeConfig`;
``state_timeout_s`` and ``status_period_s`` may be set while it runs.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import dataclasses
import math
import sys
import time
from typing import Any

import numpy as np

from .. import convert, runtime
from ..contract import control_names, SATURATION_LIMITS
from ..lockstep import LockstepClient, LockstepError
from ..node import EXIT_OK, GraphNode, LockstepNodeConfig, main as node_main
from ..problem import graph_problem
from ...core.config.params import param
from ...core.dynamics.common import BufferedFunction
from ...core.inverse.engine import InverseSimulation, StepResult
from ...core.inverse.run import StepIntegrator, trimmed_engine
from ...core.mission.model import build_model, surface_limits

__all__ = ['InverseNodeConfig', 'InverseResponder', 'state_message', 'main']

NAME = 'inverse_simulation'


@dataclasses.dataclass(frozen=True)
class InverseNodeConfig(LockstepNodeConfig):
    """Parameters of the ``inverse_simulation`` node (besides the scenario's)."""

    KIND = 'inverse_simulation parameters'

    profile_timeout_s: float = param(
        600.0, unit='s', minimum=0.1, maximum=86400.0,
        description='Longest wait for guidance/profile when an output follows a profile law '
                    '(the planner may be solving)')
    state_timeout_s: float = param(
        60.0, unit='s', minimum=0.0, maximum=86400.0,
        description='Longest wait for the next state once the run started (the dynamics node '
                    'stopped or is stuck); 0: no limit. Raise it for slow real-time factors')
    speculate: bool = param(
        True, unit='',
        description="After answering a state, predict the next one with the dynamics node's "
                    'integrator and compute its controls while the dynamics node integrates; a '
                    'prediction that differs in any bit from the state received is discarded '
                    'and the controls computed from the state received, so the replies are the '
                    'same either way (only sooner)')


#: Parameters that may be set while the node runs.
DYNAMIC = ('state_timeout_s', 'status_period_s')


def state_message(x: np.ndarray, impulse_excess_Ns: float, step: int, t_ns: int) -> Any:
    """Return the ``VehicleState`` of a state (``state/vector``, ``initial_state``) at t_ns."""
    return convert.vehicle_state_message(x, impulse_excess_Ns, step, t_ns)


class InverseResponder:
    """
    The inverse simulation behind the lockstep: state message -> controls message.

    Parameters
    ----------
    engine
        The inverse simulation (trimmed: :meth:`InverseSimulation.initial_state` done).
    u0
        The trimmed initial control (the u_prev of step 0).
    model
        The rigid-body model (for the outputs of the roll-rate law's desired value).
    integrator
        The dynamics node's step integrator (:meth:`StepIntegrator.for_problem` of the same
        problem), to predict the next state (:meth:`speculate`); None: no prediction.

    Speculation: :meth:`speculate`, called once a step is answered (while the dynamics node
    integrates it), integrates the state just answered under its controls, exactly as the
    dynamics node will, and runs the engine's next step on the predicted state. When the next
    state arrives, the prediction is used only if all 16 values (state, impulse excess, step)
    are equal to the bit; otherwise the engine is restored to its state before the prediction
    (:meth:`InverseSimulation.restore`) and the step computed from the state received. The
    engine's step is a function of the state and of what the previous step left, so the
    replies are the same with or without speculation (a test feeds both perturbed and exact
    states and compares). After ``MISSES_TO_GIVE_UP`` misses in a row (a dynamics node whose
    states this integrator does not reproduce) it stops predicting: a miss costs a step of
    work for nothing.

    """

    #: Misses in a row after which :meth:`speculate` gives up.
    MISSES_TO_GIVE_UP = 10

    def __init__(self, engine: InverseSimulation, u0: np.ndarray, model: Any,
                 integrator: StepIntegrator | None = None,
                 switch: Callable[[int], bool] | None = None) -> None:
        self.engine = engine
        self.integrator = integrator
        #: Closed loop: ``switch(k)`` is called at every step before its controls and returns
        #: True when the laws changed at that step (a re-plan came: see ``_run``).
        self.switch = switch
        self.speculation_hits = 0
        self.speculation_misses = 0
        #: Set when speculation was given up (the reason, for the log and the status).
        self.speculation_given_up = ''
        self._misses_in_row = 0
        self._speculation: _Speculation | None = None
        self._excess = 0.0
        config = engine.config
        self.dt = config.step_s
        self.n_steps = int(round(config.duration_s / self.dt))
        self.pulsed = config.controls.thrust_mode == 'pulses'
        self.control_names = list(control_names(config.controls.thrust_mode))
        self.u = np.array(u0, dtype=float)
        self.next_step = 0
        #: Sim time of the step just answered [s].
        self.t_s = 0.0
        self.done = False
        self.engine_time_s = 0.0
        self.last: StepResult | None = None
        self.saturation = dict.fromkeys(SATURATION_LIMITS, 0)
        self._times = np.zeros(1)
        law = config.outputs.roll_rate_law
        self._roll_law = law.chi1_1_s if law.enabled else None
        self._outputs = BufferedFunction(model.outputs_function())
        self._roll = model.output_names.index('roll')
        self._sideslip = model.output_names.index('sideslip')
        #: The laws of ``guidance/commands`` (``desired_names``): the engine's, the roll law.
        self.desired_names = [*engine.law_names,
                              *(['roll_rate_law'] if self._roll_law is not None else [])]
        self._states = convert.vehicle_state_codec()
        self._controls = convert.vehicle_controls_codec(config.controls.thrust_mode)
        self._commands = convert.guidance_commands_codec(self.desired_names)
        self.t_ns = 0

    def compute(self, request: bytes, stamp_ns: int) -> bytes | None:
        """
        Answer a serialized ``state/vector`` with the serialized controls (None: final state).

        The reply is stamped ``stamp_ns``, the request's stamp.
        """
        try:
            _, values = self._states.values(request, 'state/vector')
        except ValueError as error:
            step = int(round(stamp_ns / (self.dt * 1e9)))
            raise ValueError(f'step {step} (t = {stamp_ns / 1e9:.3f} s): {error}') from None
        k = int(values[15])
        if k >= self.n_steps:
            self.done = True
            self.last = None
            return None
        if k != self.next_step:
            raise LockstepError(f'state/vector: step {k} received while step {self.next_step} '
                                'was expected')
        t = k * self.dt
        self._state = values[:14]
        self._excess = float(values[14])
        guess, self._speculation = self._speculation, None
        if self.switch is not None and self.switch(k) and guess is not None:
            self.engine.restore(guess.before)  # computed with the laws before the switch
            guess = None
        if guess is not None and guess.step == k and np.array_equal(guess.values, values):
            result = guess.result
            self.speculation_hits += 1
            self._misses_in_row = 0
        else:
            if guess is not None:
                self.engine.restore(guess.before)
                self.speculation_misses += 1
                self._misses_in_row += 1
                if self._misses_in_row >= self.MISSES_TO_GIVE_UP:
                    self.integrator = None
                    self.speculation_given_up = (
                        f'{self._misses_in_row} predicted states in a row differed from the '
                        f'states received (last at step {k}): no more prediction')
            tick = time.perf_counter()
            result = self.engine.step(t, self._state, self.u, k, self._excess)
            self.engine_time_s += time.perf_counter() - tick
        self.u = result.u
        self.last = result
        self.next_step = k + 1
        self.t_s = t
        self.t_ns = stamp_ns
        for name in result.saturated:
            if name in self.saturation:
                self.saturation[name] += 1
        reply = np.array([*result.u, result.thrust_command], dtype=float)
        if not np.all(np.isfinite(reply)):
            bad = int(np.flatnonzero(~np.isfinite(reply))[0])
            raise FloatingPointError(
                f'step {k} (t = {t:.3f} s): controls: the inverse simulation computed '
                f'VehicleControls.{self.control_names[bad]} = {reply[bad]!r}; not published')
        return self._controls.encode_controls(stamp_ns, reply)

    def speculate(self) -> None:
        """Predict the next state and compute its step ahead (see the class notes)."""
        k = self.next_step
        result = self.last
        if self.integrator is None or result is None or k >= self.n_steps:
            return
        tick = time.perf_counter()
        before = self.engine.snapshot()
        try:
            self.integrator.impulse_excess_Ns = self._excess
            x_next = self.integrator.step(self._state, result.u, (k - 1) * self.dt,
                                          result.thrust_command if self.pulsed else 0.0)
            excess = self.integrator.impulse_excess_Ns
            values = np.concatenate([x_next, [excess, float(k)]])
            guess = self.engine.step(k * self.dt, x_next, self.u, k, excess)
        except (ArithmeticError, ValueError, RuntimeError, np.linalg.LinAlgError):
            # The dynamics node will meet the same trouble, or send another state: either
            # way the step is computed when the state comes.
            self.engine.restore(before)
            return
        finally:
            self.engine_time_s += time.perf_counter() - tick
        self._speculation = _Speculation(k, values, guess, before)

    def commands(self) -> bytes:
        """Serialize the ``guidance/commands`` of the step just answered, stamped like it."""
        result = self.last
        assert result is not None
        self._times[0] = self.t_s
        laws = self.engine.desired(self._times)
        desired = [float(laws[name][0]) for name in self.engine.law_names]
        if self._roll_law is not None:
            y = self._outputs(self._state)
            desired.append(-self.engine.chi0_1_s * y[self._roll]
                           - self._roll_law * y[self._sideslip])
        saturated = [name in result.saturated for name in SATURATION_LIMITS]
        return self._commands.encode(self.t_ns, [*result.pseudo_controls, *result.rate_command],
                                     desired, result.cost, result.iterations, result.residual,
                                     saturated)


@dataclasses.dataclass(frozen=True)
class _Speculation:
    """A step computed ahead on a predicted state."""

    step: int
    #: The predicted ``state/vector`` values (14 states, impulse excess, step).
    values: np.ndarray
    result: StepResult
    #: The engine's state before the step (to take it back).
    before: dict[str, Any]


def _run(gn: GraphNode) -> int:
    from aeroassist_msgs.msg import VehicleControls, VehicleState
    scenario = gn.load_scenario()
    cfg = gn.config
    if scenario.kind != 'inverse':
        gn.log.info(f'{scenario.name}: waiting for the plan on guidance/profile')
    problem = graph_problem(gn, scenario, cfg.profile_timeout_s)
    if problem is None:
        gn.final = ('OK', f'stopped by {gn.stop.signal_name} before the profile came')
        return EXIT_OK
    config, profiles = problem.config, problem.profiles
    started = time.perf_counter()
    model = build_model(scenario.vehicle, scenario.atmosphere)
    limits, rates = surface_limits(scenario.vehicle)
    engine, x0, u0 = trimmed_engine(config, model, limits, rates, profiles)
    build_time = time.perf_counter() - started
    integrator = StepIntegrator.for_problem(config, model) if cfg.speculate else None
    switch, replans = _closed_loop(gn, scenario, problem, engine)
    responder = InverseResponder(engine, u0, model, integrator, switch)
    gn.publisher('initial_state')
    gn.publish('initial_state', state_message(x0, 0.0, 0, 0))
    gn.log.info(f'{scenario.name}: engine built and trimmed in {build_time:.2f} s; '
                f'{responder.n_steps} steps of {responder.dt} s')
    gn.publisher('guidance/commands')

    warned: list[bool] = []

    def after_reply(request: Any, reply: Any) -> None:
        gn.count('controls')
        gn.sim_time_s = responder.t_s
        gn.publish('guidance/commands', responder.commands())
        if gn.status_due():
            level, message, values = _progress(responder)
            gn.report(level, message, **values)
        if responder.speculation_given_up and not warned:
            warned.append(True)
            gn.log.warning(f'speculation: {responder.speculation_given_up}')
        responder.speculate()

    client = LockstepClient(gn.node, 'state/vector', VehicleState, 'controls', VehicleControls,
                            responder.compute, cfg.lockstep, stop=gn.stop,
                            after_reply=after_reply, raw=True)
    gn.published.setdefault('controls', 0)
    recorders = cfg.recorder_subscribers
    client.start(min_subscribers=1 + recorders)
    gn.wait_for_readers({'guidance/commands': recorders})
    gn.report('OK', f'ready: {responder.n_steps} steps', scenario=scenario.name,
              steps=responder.n_steps, build_time_s=build_time,
              time_offset_s=problem.time_offset_s)
    try:
        client.spin(until=lambda: responder.done, idle_timeout_s=cfg.state_timeout_s)
    finally:
        client.destroy()
        if replans is not None:
            replans.destroy()
    level, message, values = _progress(responder)
    gn.values.update(values)
    if responder.done:
        message = f'finished: {message}'
        gn.report(level, message)
    else:
        message = f'stopped by {gn.stop.signal_name} after {message}'
    while not gn.stop.requested:
        gn.idle(0.1)
        gn.maybe_report(level, message)
    gn.final = (level, message)
    return EXIT_OK


class _Replans:
    """The closed loop's re-plans as they come on ``guidance/profile`` (:func:`_closed_loop`)."""

    def __init__(self, gn: GraphNode, timeout_s: float) -> None:
        from trajectory_msgs.msg import JointTrajectory
        from ..contract import latched_qos
        self.gn = gn
        self.timeout_s = timeout_s
        self._arrived: list[Any] = []
        self.subscription = gn.node.create_subscription(
            JointTrajectory, 'guidance/profile', self._arrived.append, latched_qos())
        self._inbox = runtime.Inbox(gn.node, [self.subscription])
        gn.stop.on_request(self._inbox.wake)

    def wait(self, plan_id: int, step: int) -> tuple[int, float, Any] | None:
        """Wait for re-plan ``plan_id``: (id, valid from [s], profiles or None); None: a stop."""
        deadline = time.monotonic() + self.timeout_s
        while True:
            while self._arrived:
                received = convert.replan_of_trajectory(self._arrived.pop(0))
                if received[0] == plan_id:
                    return received
                if received[0] > plan_id:
                    raise LockstepError(f'guidance/profile: plan {received[0]} came while '
                                        f'plan {plan_id} was expected (step {step})')
            taken = runtime.Inbox.take(self.subscription)
            if taken is not None:
                self._arrived.append(taken[0])
                continue
            if self.gn.stop.requested:
                return None
            if time.monotonic() > deadline:
                raise LockstepError(f'no re-plan {plan_id} on guidance/profile for step {step} '
                                    f'within {self.timeout_s:g} s (the trajectory_planner has '
                                    'stopped or is stuck)')
            self._inbox.wait(0.1)

    def destroy(self) -> None:
        """Release the wait set and the subscription."""
        self._inbox.destroy()
        self.gn.node.destroy_subscription(self.subscription)


def _closed_loop(gn: GraphNode, scenario: Any, problem: Any, engine: InverseSimulation
                 ) -> tuple[Callable[[int], bool] | None, _Replans | None]:
    """
    Return the closed loop's switch of the laws (``InverseResponder.switch``) and its inbox.

    It follows the schedule of the core-only run
    (:class:`~aeroassist_ros.core.mission.closed_loop.ClosedLoopGuidance`, built from the same
    plan and window): at a re-plan step k it holds the reply until the trajectory_planner's
    re-plan of that step came on ``guidance/profile`` (sim time waits for it), then flies it
    from step k on (or keeps the laws when the re-plan failed).
    """
    from ...core.mission.optimal import closed_loop_guidance, guidance_of
    guidance_settings = guidance_of(scenario)
    if guidance_settings is None or problem.plan is None:
        return None, None
    from ...core.mission.closed_loop import exit_time_of, pass_samples, ReplanRecord
    start = problem.time_offset_s
    guidance = closed_loop_guidance(guidance_settings, problem.plan, problem.profiles, start,
                                    problem.config)
    replans = _Replans(gn, guidance_settings.replan_max_wall_time_s + 60.0)

    def switch(k: int) -> bool:
        if not guidance.check(k):
            return False
        plan_id = guidance.next_id
        received = replans.wait(plan_id, k)
        if received is None:
            raise runtime.Stopped(f'stopped by {gn.stop.signal_name} while waiting for re-plan '
                                  f'{plan_id} (step {k})')
        profiles = received[2]
        accepted = profiles is not None
        record = ReplanRecord(plan_id, k, k * guidance.step_s, 'received' if accepted
                              else 'failed', accepted, 0, 0.0, math.nan,
                              exit_time_of(profiles, start) if accepted else math.nan)
        guidance.apply(record, pass_samples(profiles, start) if accepted else None)
        if accepted:
            engine.set_profiles(guidance.laws)
        gn.log.info(f'step {k}: re-plan {plan_id} '
                    + ('flown from now on' if accepted else 'failed, the laws are kept'))
        return accepted
    return switch, replans


def _progress(responder: InverseResponder) -> tuple[str, str, dict[str, Any]]:
    """Level, message and values of the inverse simulation's status."""
    steps, engine_s = responder.next_step, responder.engine_time_s
    saturated = {k: v for k, v in responder.saturation.items() if v}
    level = 'WARN' if saturated else 'OK'
    text = f'{steps} of {responder.n_steps} steps answered'
    if saturated:
        text += ', saturated ' + ', '.join(f'{k} {v}x' for k, v in saturated.items())
    values: dict[str, Any] = {'step': steps, 'steps': responder.n_steps,
                              'engine_time_s': engine_s,
                              'engine_steps_per_s': steps / engine_s if engine_s else 0.0,
                              'speculation_hits': responder.speculation_hits,
                              'speculation_misses': responder.speculation_misses}
    if responder.speculation_given_up:
        values['speculation_given_up'] = responder.speculation_given_up
    values.update({f'saturated/{k}': v for k, v in responder.saturation.items()})
    return level, text, values


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``inverse_simulation`` executable; returns the exit code."""
    return node_main(NAME, _run, InverseNodeConfig, argv,
                     'Inverse simulation: answer each state of the lockstep with the controls '
                     'of the next step.', dynamic=DYNAMIC)


if __name__ == '__main__':
    sys.exit(main())
