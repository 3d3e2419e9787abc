# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
What the three graph nodes share: start-up, parameters, counted publishers, status, exit codes.

A graph node (``trajectory_planner``, ``inverse_simulation``, ``dynamics``) is a
:class:`GraphNode` driven by :func:`main`: rclpy is started without its signal handlers (SIGINT
and SIGTERM set a stop flag, :class:`~aeroassist_ros.ros.runtime.StopRequest`), the node's own
parameters are declared from its Config class (:class:`~aeroassist_ros.ros.runtime.
ConfigParameters`: type, range, unit and description; the dynamic ones validated again when
set later) and the scenario from the ``scenario`` and ``overrides`` parameters
(:func:`~aeroassist_ros.ros.runtime.declare_scenario`). Publishers come from the wire contract
(:mod:`.contract`) and count what they publish; the counts go into every status message
(``published/<topic>``, the topic's relative name; for ``status`` itself, the status messages
before the one carrying the count), so a bag can be checked against them.

Status (``status``, diagnostic_msgs/DiagnosticArray): one ``DiagnosticStatus`` named after the
node, with level ``OK``/``WARN``/``ERROR``, a message and values; published when something
happens and every ``status_period_s`` of wall time, and a last one when the node ends (with the
reason). Before its first status message a node waits until ``recorder_subscribers`` readers
(the recorders) are matched, so that a bag holds every status published. The same status
goes to ``/diagnostics`` (REP-107; keep-last, absolute whatever the namespace), named after
the node's fully qualified name (``/dynamics``, ``/sc1/dynamics``), for rqt_robot_monitor and
the diagnostic aggregator.

Exit codes: 0 done (for the planner and the inverse simulation also: stopped by a signal),
1 failure during the run (a core error, a bad message), 2 bad configuration (parameter,
scenario, override), 3 a peer missing or not answering in time, 128 + signal number when a
signal stopped the dynamics node (which owns the run) before the end.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Mapping, Sequence
import dataclasses
import signal
import sys
import time
import traceback
from typing import Any

from . import runtime
from .contract import (DIAGNOSTICS, diagnostics_qos, latched_qos, recording_copy, stream_qos,
                       TOPICS, view_qos)
from .convert import diagnostic_array_from_status
from .lockstep import LockstepConfig, LockstepError
from .messages import message_class
from ..core.config.params import Config, ConfigError, param

__all__ = ['EXIT_OK', 'EXIT_FAILED', 'EXIT_CONFIG', 'EXIT_TIMEOUT', 'GraphNodeConfig',
           'LockstepNodeConfig', 'WaitTimeout', 'GraphNode', 'main']

EXIT_OK, EXIT_FAILED, EXIT_CONFIG, EXIT_TIMEOUT = 0, 1, 2, 3
#: Longest wait at the end for the readers to acknowledge the last messages [s].
_ACK_TIMEOUT_S = 5.0


@dataclasses.dataclass(frozen=True)
class GraphNodeConfig(Config):
    """Parameters every node of the graph has (besides the scenario's)."""

    recorder_subscribers: int = param(
        1, unit='1', minimum=0, maximum=16,
        description='Readers (recorders) every published topic needs before the node publishes')
    status_period_s: float = param(
        1.0, unit='s', minimum=0.05, maximum=3600.0,
        description='Wall time between two periodic status messages')


@dataclasses.dataclass(frozen=True)
class LockstepNodeConfig(GraphNodeConfig):
    """Parameters of the two nodes in lockstep (dynamics, inverse simulation)."""

    lockstep: LockstepConfig = dataclasses.field(default_factory=LockstepConfig)


class WaitTimeout(TimeoutError):
    """An input the node needs (profile, initial state) did not arrive in time."""


class GraphNode:
    """
    A graph node: the rclpy node, its parameters, counted publishers and status reports.

    Parameters
    ----------
    name
        ROS node name (also the status name and the prefix of error messages).
    stop
        The process's stop flag.
    config_type
        The node's own parameters (a Config with ``recorder_subscribers`` and
        ``status_period_s``; the timeouts in a ``lockstep`` section when there is one).
    dynamic
        Keys of ``config_type`` that may be set while the node runs.

    """

    def __init__(self, name: str, stop: runtime.StopRequest, config_type: type[Config], *,
                 dynamic: Sequence[str] = ()) -> None:
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node

        self.name = name
        self.stop = stop
        self.node = Node(name)
        self.log = self.node.get_logger()
        self._publishers: dict[str, Any] = {}
        self._views: dict[str, Any] = {}
        self.published: dict[str, int] = {}
        self._executor = SingleThreadedExecutor(context=self.node.context)
        self._executor.add_node(self.node)
        self.status_publisher = self.publisher('status')
        from diagnostic_msgs.msg import DiagnosticArray
        self._diagnostics = self.node.create_publisher(DiagnosticArray, DIAGNOSTICS.name,
                                                       diagnostics_qos())
        self.params = runtime.ConfigParameters(self.node, config_type, dynamic=dynamic)
        self.scenario: Any = None
        self.sim_time_s = 0.0
        self.values: dict[str, Any] = {}
        self.final: tuple[str, str] = ('OK', 'finished')
        self._status_ready = False
        self._last_status = -float('inf')

    @property
    def config(self) -> Any:
        """Return the node's parameters (a Config), as last set."""
        return self.params.config

    def load_scenario(self) -> Any:
        """Declare the scenario parameters and load the scenario (ConfigError if invalid)."""
        self.scenario = runtime.declare_scenario(self.node)
        return self.scenario

    # -- publishing ---------------------------------------------------------------------------

    def publisher(self, topic: str) -> Any:
        """Create the publisher of a topic of the contract (its type and QoS)."""
        entry = TOPICS[topic]
        msg_type = message_class(entry.type_name)
        qos = latched_qos() if entry.qos == 'latched' else stream_qos()
        if entry.qos == 'view':
            # Observers get the keep-last view; the recorder the keep-all recording copy,
            # which the readiness waits and the counts are about.
            self._views[topic] = self.node.create_publisher(msg_type, topic, view_qos())
            publisher: Any = self.node.create_publisher(msg_type, recording_copy(topic), qos)
        else:
            publisher = self.node.create_publisher(msg_type, topic, qos)
        self._publishers[topic] = publisher
        self.published.setdefault(topic, 0)
        return publisher

    def publish(self, topic: str, msg: Any) -> None:
        """Publish on a topic made by :meth:`publisher`, never losing the message; count it."""
        runtime.publish_reliably(self._publishers[topic], msg, self._publish_timeout())
        view = self._views.get(topic)
        if view is not None:
            view.publish(msg)  # keep-last: never waits for an observer
        self.published[topic] += 1

    def count(self, topic: str, messages: int = 1) -> None:
        """Count messages published on ``topic`` by another object (the lockstep server)."""
        self.published[topic] = self.published.get(topic, 0) + messages

    def _publish_timeout(self) -> float:
        lockstep = getattr(self.config, 'lockstep', None)
        return lockstep.publish_timeout_s if lockstep is not None else 10.0

    def wait_for_readers(self, topics: Mapping[str, int], timeout_s: float | None = None) -> None:
        """
        Wait until each topic's publisher has its count of matched readers.

        Raises
        ------
        runtime.MatchTimeout
            Naming the topics still short of readers.

        """
        runtime.wait_for_matched(
            publishers={self._publishers[t]: n for t, n in topics.items()},
            timeout_s=self._startup_timeout() if timeout_s is None else timeout_s,
            stop=self.stop, what=f'{self.name}: readers')

    def _startup_timeout(self) -> float:
        lockstep = getattr(self.config, 'lockstep', None)
        if lockstep is not None:
            return lockstep.startup_timeout_s
        return float(getattr(self.config, 'startup_timeout_s', 60.0))

    # -- status ---------------------------------------------------------------------------------

    def report(self, level: str, message: str, **values: Any) -> None:
        """Publish a status now (values add to and update :attr:`values`)."""
        if not self._status_ready:
            self.wait_for_readers({'status': self.config.recorder_subscribers})
            self._status_ready = True
        self.values.update(values)
        counts = {f'published/{t.lstrip("/")}': n for t, n in self.published.items()}
        msg = diagnostic_array_from_status(self.name, level, message, {**self.values, **counts},
                                           stamp_s=self.sim_time_s)
        self.publish('status', msg)
        msg.status[0].name = self.node.get_fully_qualified_name()
        self._diagnostics.publish(msg)  # keep-last: a slow or absent monitor costs nothing
        self._last_status = time.monotonic()

    def status_due(self, now: float | None = None) -> bool:
        """
        Tell whether ``status_period_s`` of wall time passed since the last status.

        ``now`` is the ``time.monotonic()`` reading to compare (default: read it now).
        """
        now = time.monotonic() if now is None else now
        return now - self._last_status >= self.config.status_period_s

    def maybe_report(self, level: str, message: str, **values: Any) -> None:
        """:meth:`report` if ``status_period_s`` of wall time passed since the last one."""
        if self.status_due():
            self.report(level, message, **values)

    # -- waiting --------------------------------------------------------------------------------

    def spin_once(self, timeout_s: float) -> None:
        """Serve the node's callbacks (parameters, subscriptions) for up to ``timeout_s``."""
        if self.node.executor is not self._executor:
            self._executor.add_node(self.node)
        self._executor.spin_once(timeout_sec=timeout_s)

    def idle(self, period_s: float = 0.1) -> None:
        """
        Sleep ``period_s``, then serve the callbacks that became ready meanwhile.

        For a node with nothing to do while the lockstep runs: waiting in the executor would
        wake it at every ``/clock`` of its sim-time subscription (``use_sim_time``), about
        0.4 ms of CPU per step taken from the lockstep's two processes (measured on 2 cores);
        this way its clock is updated ``1 / period_s`` times per second of wall time.
        """
        time.sleep(period_s)
        for _ in range(4):  # a parameter request, the clock, a latched input, a service
            self.spin_once(0.0)

    def wait_latched(self, topic: str, timeout_s: float, what: str) -> Any | None:
        """
        Subscribe to a transient-local topic of the contract and wait for its message.

        Returns the message, or None when a stop was requested.

        Raises
        ------
        WaitTimeout
            After ``timeout_s`` [s], naming ``what`` was awaited and the publishers seen.

        """
        received: list[Any] = []
        subscription = self.node.create_subscription(
            message_class(TOPICS[topic].type_name), topic, received.append, latched_qos())
        deadline = time.monotonic() + timeout_s
        try:
            while not received:
                if self.stop.requested:
                    return None
                if time.monotonic() > deadline:
                    raise WaitTimeout(
                        f'no {topic} message ({what}) within {timeout_s:g} s '
                        f'({subscription.get_publisher_count()} publisher(s) matched)')
                self.spin_once(0.05)
            return received[-1]
        finally:
            self.node.destroy_subscription(subscription)

    # -- the end --------------------------------------------------------------------------------

    def finish(self) -> None:
        """Publish the last status (:attr:`final`) and wait until the readers have everything."""
        from rclpy.duration import Duration
        level, message = self.final
        try:
            if not self._status_ready:  # ending before it ever reported: do not wait long
                self.wait_for_readers({'status': self.config.recorder_subscribers},
                                      min(_ACK_TIMEOUT_S, self._startup_timeout()))
                self._status_ready = True
            self.report(level, message)
        except (runtime.MatchTimeout, runtime.PublishTimeout) as error:
            print(f'{self.name}: last status not published: {error}', file=sys.stderr)
        for topic, publisher in self._publishers.items():
            if not publisher.wait_for_all_acked(Duration(seconds=_ACK_TIMEOUT_S)):
                print(f'{self.name}: the readers of {topic} did not acknowledge everything '
                      f'within {_ACK_TIMEOUT_S:g} s', file=sys.stderr)

    def destroy(self) -> None:
        """Destroy the executor and the node."""
        self._executor.shutdown(timeout_sec=0.0)
        self.node.destroy_node()


def stop_exit_code(stop: runtime.StopRequest) -> int:
    """128 + the number of the signal that stopped the process (130 for SIGINT)."""
    try:
        return 128 + int(signal.Signals[str(stop.signal_name)])
    except KeyError:
        return 128 + int(signal.SIGTERM)


def main(name: str, body: Callable[[GraphNode], int], config_type: type[Config],
         argv: Sequence[str] | None, description: str, *, dynamic: Sequence[str] = ()) -> int:
    """
    Run a graph node: ``body(node)`` between start-up and shutdown; returns the exit code.

    ``body`` sets ``node.final`` (level, message) for the last status and returns the exit
    code; exceptions are turned into an error status, a one-line message on stderr naming the
    node, and the exit codes of the module docstring.
    """
    from rclpy.executors import ExternalShutdownException

    from .lockstep import LockstepTimeout

    ros_args, own = runtime.ros_argv(argv)
    parser = argparse.ArgumentParser(
        prog=name, description=description,
        epilog='Parameters (ROS, --ros-args -p NAME:=VALUE or --params-file FILE): '
               'scenario, overrides, every value of the scenario configuration, and the '
               'node parameters listed in docs/ros.md and config/nodes/' + name + '.yaml.')
    parser.parse_args(own)
    stop = runtime.StopRequest().install()
    runtime.init(ros_args)
    graph_node: GraphNode | None = None
    code = EXIT_FAILED
    try:
        graph_node = GraphNode(name, stop, config_type, dynamic=dynamic)
        code = body(graph_node)
    except ConfigError as error:
        code, text = EXIT_CONFIG, f'configuration error: {error}'
    except (LockstepTimeout, runtime.MatchTimeout, WaitTimeout, runtime.PublishTimeout) as error:
        code, text = EXIT_TIMEOUT, str(error)
    except (KeyboardInterrupt, ExternalShutdownException):
        code, text = EXIT_OK, f'stopped by {stop.signal_name or "SIGINT"}'
    except runtime.Stopped as error:
        code, text = EXIT_OK, str(error)
    except (LockstepError, ValueError, ArithmeticError, RuntimeError) as error:
        code, text = EXIT_FAILED, f'{type(error).__name__}: {error}'
    except Exception as error:  # noqa: BLE001 - unexpected: reported with its traceback
        traceback.print_exc()
        code, text = EXIT_FAILED, f'{type(error).__name__}: {error}'
    else:
        text = ''
    if text:
        print(f'{name}: {text}', file=sys.stderr, flush=True)
        if graph_node is not None:
            graph_node.final = ('OK' if code == EXIT_OK else 'ERROR', text)
    try:
        if graph_node is not None:
            graph_node.finish()
            graph_node.destroy()
    except Exception as error:  # noqa: BLE001 - the exit code says what happened already
        print(f'{name}: while shutting down: {type(error).__name__}: {error}', file=sys.stderr)
    finally:
        runtime.shutdown()
    return code
