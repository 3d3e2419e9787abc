# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ``dynamics`` node: integrates the 6-DOF equations under the received controls; owns sim time.

It loads the scenario (parameters ``scenario`` and ``overrides``; for an optimal scenario the
problem comes from the plan on ``guidance/profile``, see
:func:`~aeroassist_ros.ros.nodes.inverse.graph_problem`), builds the rigid-body model
and the step integrator exactly as :func:`aeroassist_ros.core.inverse.run.run_inverse` does
(:class:`~aeroassist_ros.core.inverse.run.StepIntegrator`: Runge-Kutta 4 with the scenario's
substeps, on-off pulses integrated pulse by pulse), takes the trimmed initial state from
``initial_state`` (published by the inverse simulation) and runs the lockstep of DESIGN.md
section 2 as its :class:`~aeroassist_ros.ros.lockstep.LockstepServer`. For each step k = 0 .. n:

1. publish ``state/vector`` (x_k, the pulses' impulse excess, k), stamp t_k, then ``/clock`` = t_k;
2. while the inverse simulation computes, publish the other views of x_k: ``state/flight``
   (every model output, heat rate, wall temperature), ``state/odometry``, ``state/navsat``;
3. wait for ``controls`` stamped t_k (a missing reply ends the run after
   ``lockstep.reply_timeout_s`` with an error naming the inverse simulation), then integrate
   to t_(k+1) = (k + 1) dt.

The state at t_n (the end of the run) is published and gets no reply. Pacing: with
``lockstep.real_time_factor`` > 0 the steps follow the wall clock (settable while running).
Progress is logged every ``progress_period_s`` of wall time.

Topics (see :mod:`.contract`):
subscribes ``initial_state`` (latched), ``controls``; publishes ``/clock``,
``state/vector``, ``state/flight``, ``state/odometry``, ``state/navsat``, ``status``.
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

from .inverse import graph_problem
from .. import convert
from ..contract import control_names, FLIGHT_EXTRA_NAMES, STATE_VECTOR_NAMES
from ..lockstep import LockstepServer, LockstepTimeout
from ..node import EXIT_OK, GraphNode, LockstepNodeConfig, main as node_main, stop_exit_code
from ...core.config.params import param
from ...core.dynamics.common import BufferedFunction
from ...core.inverse.run import StepIntegrator
from ...core.mission.model import build_model
from ...core.numerics.compiled import compile_function

__all__ = ['DynamicsNodeConfig', 'StateViews', 'heating_function', 'main']

NAME = 'dynamics'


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
    The views of a state published beside ``state/vector``: flight vector, odometry, NavSatFix.

    Serialized by fixed-layout codecs (:class:`~aeroassist_ros.ros.convert.FixedLayoutCodec`):
    the bytes are those rclpy would publish for the messages of
    :func:`~aeroassist_ros.ros.convert.odometry_from_state` and
    :func:`~aeroassist_ros.ros.convert.navsat_from_position` (a test decodes and compares them).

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
        self.names = [*model.output_names, *FLIGHT_EXTRA_NAMES]
        # Compiled like the engine's functions: same numbers, a few times faster.
        self._outputs = BufferedFunction(compile_function(model.outputs_function()))
        self._heating = BufferedFunction(compile_function(heating_function(vehicle,
                                                                           model.atmosphere)))
        index = model.output_names.index
        self._i = {name: index(name) for name in ('altitude', 'speed', 'latitude', 'longitude')}
        self._earth_rate = model.earth.rotation_rate_rad_s
        self._flight = convert.joint_state_codec(self.names)
        self._odometry = convert.odometry_codec()
        self._navsat = convert.navsat_codec()
        self._flight_values = np.zeros(len(self.names))
        self._n_outputs = len(model.output_names)

    def messages(self, x: np.ndarray, t_ns: int) -> tuple[bytes, bytes, bytes]:
        """Serialize (state/flight, state/odometry, state/navsat) of state ``x``, stamped t_ns."""
        y = self._outputs(x)
        i = self._i
        altitude = y[i['altitude']]
        heat, wall = self._heating(altitude, y[i['speed']])
        values = self._flight_values
        values[:self._n_outputs] = y
        values[self._n_outputs] = float(heat[0])
        values[self._n_outputs + 1] = float(wall[0])
        flight = self._flight.encode(t_ns, values)
        odometry = self._odometry.encode(t_ns, convert.odometry_values_of_state(
            x, earth_rate_rad_s=self._earth_rate))
        # NavSatFix: WGS-84 geodetic coordinates of the ECEF position (state/flight keeps the
        # spherical Earth's latitude, longitude and altitude).
        navsat = self._navsat.encode(t_ns, convert.navsat_values(
            *convert.geodetic_from_ecef(x[0:3])))
        return flight, odometry, navsat


def heating_function(vehicle: Any, atmosphere: Any) -> Any:
    """
    ``casadi.Function`` (altitude [m], speed [m/s]) -> (heat rate [W/m^2], wall temperature [K]).

    The symbolic twin of :func:`aeroassist_ros.core.mission.histories.heating_along` (same atmosphere,
    Mach number floored at 1, Knudsen number, vehicle heating model): a few microseconds per
    state where the numpy path takes a hundred; the two agree to about 1e-11 (a test checks).
    """
    import casadi as ca
    altitude, speed = ca.SX.sym('altitude'), ca.SX.sym('speed')
    props = atmosphere.properties(altitude)
    aero = vehicle.aerodynamics
    mach = ca.fmax(speed / props.speed_of_sound_m_s, 1.0)
    knudsen = props.mean_free_path_m / aero.knudsen_reference_length_m
    heat = aero.heat_rate_W_m2(props.density_kg_m3, speed, mach, knudsen, props.temperature_K)
    return ca.Function('stagnation_heating', [altitude, speed],
                       [heat, aero.wall_temperature_K(heat)], ['altitude', 'speed'],
                       ['heat_rate', 'wall_temperature'])


class _Timing:
    """Wall time spent in each part of the loop [s]."""

    def __init__(self) -> None:
        self.integrate = self.views = self.request = self.wait = 0.0


def _run(gn: GraphNode) -> int:
    from sensor_msgs.msg import JointState
    scenario = gn.load_scenario()
    cfg = gn.config
    problem = graph_problem(gn, scenario, cfg.initial_state_timeout_s)
    if problem is None:
        gn.final = ('OK', f'stopped by {gn.stop.signal_name} before the run started')
        return stop_exit_code(gn.stop)
    config = problem.config
    model = build_model(scenario.vehicle)
    dt = config.step_s
    n_steps = int(round(config.duration_s / dt))
    dt_ns = convert.nanoseconds_from_seconds(dt)
    pulsed = config.controls.thrust_mode == 'pulses'
    integrator = StepIntegrator.for_problem(config, model)
    views = StateViews(model, scenario.vehicle)
    controls = convert.joint_state_codec(control_names(config.controls.thrust_mode))
    state_codec = convert.joint_state_codec(STATE_VECTOR_NAMES)
    state_values = np.zeros(len(STATE_VECTOR_NAMES))

    gn.log.info(f'{scenario.name}: waiting for initial_state from inverse_simulation')
    initial = gn.wait_latched('initial_state', cfg.initial_state_timeout_s,
                              'the trimmed initial state from inverse_simulation')
    if initial is None:
        gn.final = ('OK', f'stopped by {gn.stop.signal_name} before the run started')
        return stop_exit_code(gn.stop)
    x = convert.vector_from_joint_state(initial, STATE_VECTOR_NAMES, 'initial_state')[:14].copy()

    server = LockstepServer(gn.node, {'controls': JointState}, cfg.lockstep, stop=gn.stop,
                            raw=True)
    gn.params.on_change(lambda new: setattr(server, 'config', new.lockstep))
    state_publisher = server.publisher('state/vector', JointState)
    for topic in ('state/flight', 'state/odometry', 'state/navsat'):
        gn.publisher(topic)
    recorders = cfg.recorder_subscribers
    try:
        server.start({state_publisher.topic_name: 1 + recorders,
                      server.clock_publisher.topic_name: recorders})
        gn.wait_for_readers({'state/flight': recorders, 'state/odometry': recorders,
                             'state/navsat': recorders})
        gn.report('OK', f'running {n_steps} steps of {dt} s', scenario=scenario.name,
                  steps=n_steps, step_s=dt, time_offset_s=problem.time_offset_s)
        timing = _Timing()
        started = time.perf_counter()
        last_progress = time.monotonic()
        k = 0
        for k in range(n_steps + 1):
            t = k * dt
            t_ns = k * dt_ns
            gn.sim_time_s = t
            tick = time.perf_counter()
            state_values[:14] = x
            state_values[14] = integrator.impulse_excess_Ns
            state_values[15] = k
            server.request(t_ns, [(state_publisher, state_codec.encode(t_ns, state_values))])
            gn.count('/clock')
            gn.count('state/vector')
            tock = time.perf_counter()
            timing.request += tock - tick
            for topic, msg in zip(('state/flight', 'state/odometry', 'state/navsat'),
                                  views.messages(x, t_ns)):
                gn.publish(topic, msg)
            tick = time.perf_counter()
            timing.views += tick - tock
            now = time.monotonic()
            if gn.config.progress_period_s and now - last_progress >= gn.config.progress_period_s:
                last_progress = now
                gn.log.info(_progress_line(k, n_steps, dt, time.perf_counter() - started))
            if now - gn._last_status >= gn.config.status_period_s:
                gn.report('OK', f'step {k} of {n_steps}',
                          **_values(k, dt, time.perf_counter() - started, timing))
            if k == n_steps:
                break
            tick = time.perf_counter()
            replies = server.collect(t_ns)
            tock = time.perf_counter()
            timing.wait += tock - tick
            if replies is None:
                break
            try:
                _, reply = controls.values(replies['controls'], 'controls')
            except ValueError as error:
                raise ValueError(f'step {k} (t = {t:.3f} s): {error}') from None
            x = integrator.step(x, reply[:4], t, reply[4] if pulsed else 0.0)
            if not np.all(np.isfinite(x)):
                bad = int(np.flatnonzero(~np.isfinite(x))[0])
                raise FloatingPointError(
                    f'step {k + 1} (t = {t + dt:.3f} s): state/vector: the 6-DOF state '
                    f'integrated from step {k} is not finite: position[{bad}] '
                    f'({STATE_VECTOR_NAMES[bad]}) is {x[bad]!r}')
            timing.integrate += time.perf_counter() - tock
    except LockstepTimeout as error:
        raise LockstepTimeout(f'inverse_simulation did not answer in time: {error}') from None
    finally:
        server.destroy()
    wall = time.perf_counter() - started
    values = _values(k, dt, wall, timing)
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
