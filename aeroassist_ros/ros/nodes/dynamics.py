# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ``dynamics`` node: integrates the 6-DOF equations under the received controls; owns sim time.

It loads the scenario (parameters ``scenario`` and ``overrides``; for an optimal scenario the
problem comes from the plan on ``guidance/profile``, see
:func:`~aeroassist_ros.ros.problem.graph_problem`), builds the rigid-body model of the
scenario's world (its ``truth``: :func:`aeroassist_ros.core.mission.truth.world_of`, the
planning model unless the truth differs; the other nodes never see it) and the step
integrator exactly as :func:`aeroassist_ros.core.inverse.run.run_inverse` does
(:class:`~aeroassist_ros.core.inverse.run.StepIntegrator`: Runge-Kutta 4 with the scenario's
substeps, on-off pulses integrated pulse by pulse), takes the trimmed initial state from
``initial_state`` (published by the inverse simulation; the truth's initial errors applied)
and runs the lockstep of DESIGN.md
section 2 as its :class:`~aeroassist_ros.ros.lockstep.LockstepServer`. For each step k = 0 .. n:

1. publish ``state/vector`` (x_k, the pulses' impulse excess, k), stamp t_k, then ``/clock`` = t_k;
2. while the inverse simulation computes, publish the other views of x_k: ``state/flight``
   (every model output, heat rate, wall temperature:
   :class:`~aeroassist_ros.core.dynamics.outputs.FlightOutputs`), ``state/odometry``,
   ``state/navsat`` and ``/tf`` (``earth`` -> ``base_link``);
3. wait for ``controls`` stamped t_k (a missing reply ends the run after
   ``lockstep.reply_timeout_s`` with an error naming the inverse simulation), then integrate
   to t_(k+1) = (k + 1) dt.

With closed-loop guidance (``guidance.replan_period_s`` > 0) the trajectory_planner reads
``state/vector`` too (the first step waits for it) and the inverse simulation answers a re-plan
step only once its plan came, so the reply timeout is longer by
``guidance.replan_max_wall_time_s`` + 30 s. The state at t_n (the end of the run) is published
and gets no reply. Pacing: with
``lockstep.real_time_factor`` > 0 the steps follow the wall clock (settable while running).
Progress is logged every ``progress_period_s`` of wall time. The run's steps are the methods of
:class:`DynamicsRun`.

Before the first step it publishes ``/tf_static`` once (``earth`` -> ``local_enu``, the ENU
frame at the initial state's sub-vehicle point: :mod:`aeroassist_ros.ros.convert.transforms`).

Topics (see :mod:`.contract`):
subscribes ``initial_state`` (latched), ``controls``; publishes ``/clock``,
``state/vector``, ``state/flight``, ``state/odometry``, ``state/navsat``, ``/tf``,
``/tf_static``, ``status``.
ROS parameters: ``scenario``, ``overrides`` and the scenario's values (see
:func:`~aeroassist_ros.ros.runtime.declare_scenario`), and :class:`DynamicsNodeConfig`;
``lockstep.real_time_factor``, ``lockstep.reply_timeout_s``, ``progress_period_s`` and
``status_period_s`` may be set while it runs.
"""

from __future__ import annotations

from collections.abc import Sequence
import dataclasses
import sys
import time
from typing import Any

import numpy as np

from .. import convert
from ..contract import STATE_VECTOR_NAMES
from ..lockstep import LockstepServer, LockstepTimeout
from ..node import EXIT_OK, GraphNode, LockstepNodeConfig, main as node_main, stop_exit_code
from ..problem import graph_problem, GraphProblem
from ...core.config.params import param
from ...core.dynamics.outputs import FlightOutputs
from ...core.inverse.run import StepIntegrator
from ...core.mission.model import build_model
from ...core.mission.optimal import guidance_of
from ...core.mission.truth import world_of

__all__ = ['DynamicsNodeConfig', 'DynamicsRun', 'StateViews', 'main']

NAME = 'dynamics'
#: The views of a state published beside ``state/vector``, in order.
VIEW_TOPICS = ('state/flight', 'state/odometry', 'state/navsat', '/tf')


@dataclasses.dataclass(frozen=True)
class DynamicsNodeConfig(LockstepNodeConfig):
    """Parameters of the ``dynamics`` node (besides the scenario's)."""

    KIND = 'dynamics parameters'

    initial_state_timeout_s: float = param(
        600.0, unit='s', minimum=0.1, maximum=86400.0,
        description='Longest wait for initial_state (the inverse simulation builds and trims '
                    'its engine first; a first run also compiles it)')
    progress_period_s: float = param(
        1.0, unit='s', minimum=0.0, maximum=3600.0,
        description='Wall time between two progress lines (0: none)')


#: Parameters that may be set while the node runs.
DYNAMIC = ('lockstep.real_time_factor', 'lockstep.reply_timeout_s', 'progress_period_s',
           'status_period_s')


class StateViews:
    """
    The views of a state beside ``state/vector``: flight vector, odometry, NavSatFix, ``/tf``.

    Serialized by fixed-layout codecs (:class:`~aeroassist_ros.ros.convert.FixedLayoutCodec`):
    the bytes are those rclpy would publish for the messages of
    :func:`~aeroassist_ros.ros.convert.odometry_from_state`,
    :func:`~aeroassist_ros.ros.convert.navsat_from_position` and
    :func:`~aeroassist_ros.ros.convert.transform_message` (a test decodes and compares them).
    The ``/tf`` transform ``earth`` -> ``base_link`` is the odometry's pose: the position
    r_BE_E as integrated, the orientation of body FLU in ECEF.

    Parameters
    ----------
    model
        The rigid-body model (its outputs, Earth).
    vehicle
        The vehicle (its heating model).

    """

    def __init__(self, model: Any, vehicle: Any) -> None:
        self.model = model
        self.vehicle = vehicle
        self._flight_outputs = FlightOutputs(model, vehicle)
        self.names = list(self._flight_outputs.names)
        self._earth_rate = model.earth.rotation_rate_rad_s
        heating = vehicle.heating
        self._flight = convert.flight_outputs_codec(self.names, heating.heat_rate_limit_W_m2,
                                                    heating.wall_temperature_limit_K)
        self._odometry = convert.odometry_codec()
        self._navsat = convert.navsat_codec()
        self._tf = convert.tf_codec()

    def messages(self, x: np.ndarray, t_ns: int) -> tuple[bytes, bytes, bytes, bytes]:
        """Serialize (state/flight, state/odometry, state/navsat, /tf) of ``x``, stamped t_ns."""
        flight = self._flight.encode_outputs(t_ns, self._flight_outputs(x))
        pose_twist = convert.odometry_values_of_state(x, earth_rate_rad_s=self._earth_rate)
        odometry = self._odometry.encode(t_ns, pose_twist)
        # NavSatFix: WGS-84 geodetic coordinates of the ECEF position (state/flight keeps the
        # spherical Earth's latitude, longitude and altitude).
        navsat = self._navsat.encode(t_ns, convert.navsat_values(
            *convert.geodetic_from_ecef(x[0:3])))
        tf = self._tf.encode(t_ns, pose_twist[:convert.TRANSFORM_VALUES])
        return flight, odometry, navsat, tf

    def static_transform(self, x0: np.ndarray) -> Any:
        """``/tf_static`` of a run from ``x0``: ``earth`` -> ``local_enu`` (stamp 0)."""
        return convert.local_enu_transform(x0[0:3], self.model.earth.radius_m)


class _Timing:
    """Wall time spent in each part of the loop [s]."""

    def __init__(self) -> None:
        self.integrate = self.views = self.request = self.wait = 0.0


class DynamicsRun:
    """
    One run of the dynamics node, in named steps (see the module docstring for the protocol).

    :meth:`wait_initial_state`, then :meth:`run` (the lockstep: for each step
    :meth:`_request`, :meth:`_report`, :meth:`_integrate`), then :meth:`finish`.

    Parameters
    ----------
    gn
        The graph node (parameters, publishers, status).
    scenario
        The loaded scenario (its name and vehicle).
    problem
        The inverse problem of the run (its step, duration, thrust mode, substeps).

    """

    def __init__(self, gn: GraphNode, scenario: Any, problem: GraphProblem) -> None:
        self.gn = gn
        self.scenario = scenario
        self.problem = problem
        config = problem.config
        # The world flown: the scenario's truth (the planning model unless ``truth`` differs).
        model, self.truth_initial_state = world_of(
            scenario, build_model(scenario.vehicle, scenario.atmosphere))
        #: Step [s] and number of steps of the run.
        self.dt = config.step_s
        self.n_steps = int(round(config.duration_s / self.dt))
        self.dt_ns = convert.nanoseconds_from_seconds(self.dt)
        self.pulsed = config.controls.thrust_mode == 'pulses'
        self.integrator = StepIntegrator.for_problem(config, model)
        self.views = StateViews(model, scenario.vehicle)
        self.controls = convert.vehicle_controls_codec(config.controls.thrust_mode)
        self.state_codec = convert.vehicle_state_codec()
        self.timing = _Timing()
        #: The step reached (the last state published).
        self.step = 0
        self._started = 0.0
        self._last_progress = 0.0

    @property
    def _replanning(self) -> bool:
        return guidance_of(self.scenario) is not None

    def _lockstep(self, config: Any) -> Any:
        """
        Return the lockstep settings of the run: closed loop, a reply may wait for a re-plan.

        At a re-plan step the inverse simulation answers once the trajectory_planner's plan
        came (sim time waits for it), so every reply may take ``guidance.replan_max_wall_time_s``
        longer (this node does not follow the plans, so it cannot tell the re-plan steps).
        """
        if not self._replanning:
            return config
        extra = self.scenario.config.guidance.replan_max_wall_time_s + 30.0
        return config.with_overrides({'reply_timeout_s': config.reply_timeout_s + extra})

    def wait_initial_state(self) -> np.ndarray | None:
        """Wait for the trimmed state on ``initial_state``; its 14 states (None on a stop)."""
        gn = self.gn
        gn.log.info(f'{self.scenario.name}: waiting for initial_state from inverse_simulation')
        initial = gn.wait_latched('initial_state', gn.config.initial_state_timeout_s,
                                  'the trimmed initial state from inverse_simulation')
        if initial is None:
            return None
        x0 = convert.values_of_vehicle_state(initial, 'initial_state')[:14].copy()
        return x0 if self.truth_initial_state is None else self.truth_initial_state(x0)

    def run(self, x: np.ndarray) -> None:
        """Run the lockstep from state ``x`` until the end, a stop or a missing reply."""
        from aeroassist_msgs.msg import VehicleControls, VehicleState
        gn, cfg = self.gn, self.gn.config
        server = LockstepServer(gn.node, {'controls': VehicleControls},
                                self._lockstep(cfg.lockstep), stop=gn.stop, raw=True)
        gn.params.on_change(lambda new: setattr(server, 'config', self._lockstep(new.lockstep)))
        state_publisher = server.publisher('state/vector', VehicleState)
        for topic in (*VIEW_TOPICS, '/tf_static'):
            gn.publisher(topic)
        recorders = cfg.recorder_subscribers
        try:
            # Closed loop: the trajectory_planner re-plans from the states too.
            planners = 1 if self._replanning else 0
            server.start({state_publisher.topic_name: 1 + planners + recorders,
                          server.clock_publisher.topic_name: recorders})
            gn.wait_for_readers(dict.fromkeys((*VIEW_TOPICS, '/tf_static'), recorders))
            gn.publish('/tf_static', self.views.static_transform(x))
            gn.report('OK', f'running {self.n_steps} steps of {self.dt} s',
                      scenario=self.scenario.name, steps=self.n_steps, step_s=self.dt,
                      time_offset_s=self.problem.time_offset_s)
            self.timing = _Timing()
            self._started = time.perf_counter()
            self._last_progress = time.monotonic()
            for k in range(self.n_steps + 1):
                self.step = k
                self._request(server, state_publisher, k, x)
                self._report(k)
                if k == self.n_steps:
                    break
                x = self._integrate(server, k, x)
                if x is None:
                    break
        except LockstepTimeout as error:
            raise LockstepTimeout(f'inverse_simulation did not answer in time: {error}') from None
        finally:
            server.destroy()

    def _request(self, server: LockstepServer, state_publisher: Any, k: int,
                 x: np.ndarray) -> None:
        """Publish ``state/vector`` and ``/clock`` of step k, then the views of its state."""
        gn, timing = self.gn, self.timing
        t_ns = k * self.dt_ns
        gn.sim_time_s = k * self.dt
        tick = time.perf_counter()
        state = self.state_codec.encode_state(t_ns, x, self.integrator.impulse_excess_Ns, k)
        server.request(t_ns, [(state_publisher, state)])
        gn.count('/clock')
        gn.count('state/vector')
        tock = time.perf_counter()
        timing.request += tock - tick
        for topic, msg in zip(VIEW_TOPICS, self.views.messages(x, t_ns)):
            gn.publish(topic, msg)
        timing.views += time.perf_counter() - tock

    def _report(self, k: int) -> None:
        """Log the progress every ``progress_period_s`` and the status when it is due."""
        gn = self.gn
        now = time.monotonic()
        period = gn.config.progress_period_s
        if period and now - self._last_progress >= period:
            self._last_progress = now
            gn.log.info(_progress_line(k, self.n_steps, self.dt,
                                       time.perf_counter() - self._started))
        if gn.status_due(now):
            gn.report('OK', f'step {k} of {self.n_steps}', **self.values(k))

    def _integrate(self, server: LockstepServer, k: int, x: np.ndarray) -> np.ndarray | None:
        """Wait for the controls of step k and integrate to step k + 1 (None on a stop)."""
        timing = self.timing
        t = k * self.dt
        tick = time.perf_counter()
        replies = server.collect(k * self.dt_ns)
        tock = time.perf_counter()
        timing.wait += tock - tick
        if replies is None:
            return None
        try:
            _, reply = self.controls.values(replies['controls'], 'controls')
        except ValueError as error:
            raise ValueError(f'step {k} (t = {t:.3f} s): {error}') from None
        x = self.integrator.step(x, reply[:4], t, reply[4] if self.pulsed else 0.0)
        if not np.all(np.isfinite(x)):
            bad = int(np.flatnonzero(~np.isfinite(x))[0])
            raise FloatingPointError(
                f'step {k + 1} (t = {t + self.dt:.3f} s): state/vector: the 6-DOF state '
                f'integrated from step {k} is not finite: VehicleState.'
                f'{convert.VEHICLE_STATE_FIELDS[bad]} ({STATE_VECTOR_NAMES[bad]}) is '
                f'{x[bad]!r}')
        timing.integrate += time.perf_counter() - tock
        return x

    def values(self, k: int) -> dict[str, Any]:
        """Status values at step k: sim and wall time, rates, time in each part of the loop."""
        return _values(k, self.dt, time.perf_counter() - self._started, self.timing)

    def finish(self) -> int:
        """Set the node's final status after :meth:`run`; return the exit code."""
        gn, k, n_steps, dt = self.gn, self.step, self.n_steps, self.dt
        wall = time.perf_counter() - self._started
        values = _values(k, dt, wall, self.timing)
        gn.values.update(values)
        if gn.stop.requested and k < n_steps:
            gn.final = ('WARN', f'stopped by {gn.stop.signal_name} at step {k} of {n_steps} '
                                f'(t = {k * dt:.3f} s)')
            print(f'{NAME}: {gn.final[1]}', file=sys.stderr, flush=True)
            return stop_exit_code(gn.stop)
        gn.final = ('OK', f'finished: {n_steps} steps, {n_steps * dt:.3f} s simulated in '
                          f'{wall:.2f} s ({values["steps_per_s"]:.0f} steps/s, real-time factor '
                          f'{values["real_time_factor"]:.1f})')
        gn.log.info(gn.final[1])
        return EXIT_OK


def _run(gn: GraphNode) -> int:
    scenario = gn.load_scenario()
    problem = graph_problem(gn, scenario, gn.config.initial_state_timeout_s)
    if problem is None:
        return _stopped_before_the_run(gn)
    run = DynamicsRun(gn, scenario, problem)
    x0 = run.wait_initial_state()
    if x0 is None:
        return _stopped_before_the_run(gn)
    run.run(x0)
    return run.finish()


def _stopped_before_the_run(gn: GraphNode) -> int:
    gn.final = ('OK', f'stopped by {gn.stop.signal_name} before the run started')
    return stop_exit_code(gn.stop)


def _progress_line(k: int, n_steps: int, dt: float, wall_s: float) -> str:
    rate = k / wall_s if wall_s > 0 else 0.0
    eta = f', ETA {(n_steps - k) / rate:.0f} s' if rate > 0 else ''
    return (f't = {k * dt:.1f} / {n_steps * dt:.1f} s ({100.0 * k / n_steps:.0f} %), '
            f'{rate:.0f} steps/s, real-time factor {rate * dt:.1f}{eta}')


def _values(k: int, dt: float, wall_s: float, timing: _Timing) -> dict[str, Any]:
    rate = k / wall_s if wall_s > 0 else 0.0
    return {'step': k, 'sim_time_s': k * dt, 'wall_time_s': wall_s, 'steps_per_s': rate,
            'real_time_factor': rate * dt, 'integrate_time_s': timing.integrate,
            'views_time_s': timing.views, 'request_time_s': timing.request,
            'wait_time_s': timing.wait}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``dynamics`` executable; returns the exit code."""
    return node_main(NAME, _run, DynamicsNodeConfig, argv,
                     '6-DOF dynamics: integrate under the received controls and own sim time '
                     '(lockstep server).', dynamic=DYNAMIC)


if __name__ == '__main__':
    sys.exit(main())
