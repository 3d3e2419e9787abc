# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Process plumbing shared by the package's node executables.

- :class:`StopRequest` turns SIGINT and SIGTERM into a flag that the node loops poll, so every
  node ends the same way whatever the signal (a second SIGINT forces a KeyboardInterrupt).
  :func:`init` starts rclpy without its own signal handlers for that reason.
- :func:`wait_for_matched` waits, with a timeout and never a fixed sleep, until publishers and
  subscriptions are matched (a recreated participant can take seconds to match).
- :func:`publish_reliably` retries a publish that Fast DDS refused because a reliable reader
  has not acknowledged enough samples yet (back-pressure), instead of losing the message.
- :class:`Inbox` waits on a few subscriptions with a dedicated wait set and takes messages
  directly: it avoids rebuilding the executor's wait set for every message, which is what
  limits rclpy executors to a few thousand messages per second. rclpy has no public wait-set
  API, so :func:`_rcl_wait_set` is the package's one use of rclpy's C extension (the same
  ``WaitSet`` signature in rclpy 7.x, Jazzy, and 9.x, Kilted; the test suite runs it on both).
- :func:`declare_config` declares a core :class:`~aeroassist_ros.core.config.params.Config` as ROS
  parameters (one per declared value, with unit, range and description) and builds it back
  from their values; :class:`ConfigParameters` also validates later sets of its dynamic ones.
- :func:`declare_scenario` declares the scenario of a graph node (name, overrides and every
  value of its configuration) and loads it through the core.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
import signal
import sys
import time
from types import FrameType
from typing import Any, TypeVar

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor, \
    SetParametersResult
import rclpy
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.guard_condition import GuardCondition
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.publisher import Publisher
from rclpy.signals import SignalHandlerOptions
from rclpy.subscription import Subscription

from . import ros_environment
from ..core.config.params import Config, ConfigError

__all__ = ['StopRequest', 'Stopped', 'MatchTimeout', 'PublishTimeout', 'init', 'shutdown',
           'wait_until', 'wait_for_matched', 'publish_reliably', 'Inbox', 'declare_config',
           'ConfigParameters', 'declare_scenario', 'ros_argv']

C = TypeVar('C', bound=Config)
_NS_PER_S = 1_000_000_000


class MatchTimeout(TimeoutError):
    """Publishers or subscriptions did not match their peers in time (names the topics)."""


class PublishTimeout(TimeoutError):
    """A reliable reader did not accept a message in time (names the topic)."""


class Stopped(Exception):
    """A stop signal ended a wait deep in a node's work; the message says what it stopped."""


class StopRequest:
    """
    SIGINT/SIGTERM as a flag: ``requested`` and the ``signal_name`` that set it.

    :meth:`install` replaces the handlers of both signals; a second SIGINT raises
    KeyboardInterrupt for a user who does not want to wait for a clean stop.
    """

    def __init__(self) -> None:
        self.signal_name: str | None = None
        self._callbacks: list[Callable[[], None]] = []

    @property
    def requested(self) -> bool:
        """Tell whether a stop signal arrived (or :meth:`request` was called)."""
        return self.signal_name is not None

    def request(self, reason: str = 'request') -> None:
        """Ask the loops to stop, as a signal would."""
        if self.signal_name is None:
            self.signal_name = reason
        for callback in list(self._callbacks):
            callback()

    def on_request(self, callback: Callable[[], None]) -> None:
        """Call ``callback`` (e.g. a guard-condition trigger) when a stop is requested."""
        self._callbacks.append(callback)

    def install(self) -> StopRequest:
        """Install the handlers for SIGINT and SIGTERM; returns ``self``."""
        signal.signal(signal.SIGINT, self._handle)
        signal.signal(signal.SIGTERM, self._handle)
        return self

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        name = signal.Signals(signum).name
        if self.signal_name is not None and signum == signal.SIGINT:
            raise KeyboardInterrupt
        self.request(name)


def ros_argv(argv: Sequence[str] | None) -> tuple[list[str], list[str]]:
    """Split a command line into (arguments for rclpy, the node's own arguments)."""
    full = list(sys.argv if argv is None else [sys.argv[0], *argv])
    return full, rclpy.utilities.remove_ros_args(full)[1:]


def init(args: Sequence[str] | None = None) -> rclpy.context.Context:
    """
    Initialize rclpy for a node process, without rclpy's signal handlers (see StopRequest).

    The environment rclpy needs comes from this interpreter first (:func:`ros_environment`).
    """
    ros_environment()
    rclpy.init(args=list(args) if args is not None else None,
               signal_handler_options=SignalHandlerOptions.NO)
    return rclpy.get_default_context()


def shutdown() -> None:
    """Shut rclpy down if it is still up (for ``finally`` blocks)."""
    rclpy.try_shutdown()


def wait_until(condition: Callable[[], bool], timeout_s: float, *, period_s: float = 0.01,
               stop: StopRequest | None = None) -> bool:
    """Poll ``condition`` until it holds (True) or ``timeout_s`` passes or a stop (False)."""
    deadline = time.monotonic() + timeout_s
    while True:
        if condition():
            return True
        if time.monotonic() >= deadline or (stop is not None and stop.requested):
            return False
        time.sleep(period_s)


def wait_for_matched(*, publishers: Mapping[Publisher, int] | None = None,
                     subscriptions: Mapping[Subscription, int] | None = None,
                     timeout_s: float, stop: StopRequest | None = None,
                     what: str = 'peers') -> None:
    """
    Wait until each publisher has at least N matched subscriptions and vice versa.

    Raises
    ------
    MatchTimeout
        After ``timeout_s`` [s], naming every topic short of its count.

    """
    publishers = dict(publishers or {})
    subscriptions = dict(subscriptions or {})

    def missing() -> list[str]:
        out = [f'{p.topic_name} has {p.get_subscription_count()} of {n} subscriber(s)'
               for p, n in publishers.items() if p.get_subscription_count() < n]
        out += [f'{s.topic_name} has {s.get_publisher_count()} of {n} publisher(s)'
                for s, n in subscriptions.items() if s.get_publisher_count() < n]
        return out

    if not wait_until(lambda: not missing(), timeout_s, stop=stop):
        if stop is not None and stop.requested:
            return
        raise MatchTimeout(f'{what} not matched within {timeout_s:g} s: '
                           + '; '.join(missing()))


def publish_reliably(publisher: Publisher, msg: Any, timeout_s: float) -> None:
    """
    Publish, retrying while a reliable reader holds back acknowledgements (back-pressure).

    Fast DDS refuses a sample ("cannot publish data") when the writer's history is full of
    samples a reliable reader has not acknowledged yet; the message was not sent, so sending it
    again is safe and loses nothing.

    Raises
    ------
    PublishTimeout
        When the readers do not catch up within ``timeout_s`` [s].

    """
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            publisher.publish(msg)
            return
        except RuntimeError as error:  # rclpy's RCLError (a RuntimeError in rclpy 7 and 9)
            if 'cannot publish' not in str(error) or time.monotonic() >= deadline:
                raise PublishTimeout(f'{publisher.topic_name}: a reliable subscriber did not '
                                     f'accept the message within {timeout_s:g} s ({error})'
                                     ) from None
            time.sleep(0.0005)


def _rcl_wait_set(context: rclpy.context.Context, subscriptions: int, guards: int) -> Any:
    """
    Create an rcl wait set for ``subscriptions`` subscriptions and ``guards`` guard conditions.

    The one place that uses rclpy's C extension (no public wait-set API in rclpy 7.x or 9.x;
    rclpy's executors build theirs the same way). A ``RuntimeError`` names the rclpy version
    if a later release changes it.
    """
    handle = context.handle
    if handle is None:
        raise RuntimeError('rclpy context not initialized')
    try:
        from rclpy.impl.implementation_singleton import rclpy_implementation
        return rclpy_implementation.WaitSet(subscriptions, guards, 0, 0, 0, 0, handle)
    except (ImportError, AttributeError, TypeError) as error:
        from importlib.metadata import version
        raise RuntimeError(f'rclpy {version("ros-rclpy")}: its wait set is not the one of rclpy '
                           f'7.x/9.x that Inbox uses ({error})') from None


class Inbox:
    """
    Dedicated wait set over a few subscriptions, with direct takes.

    Messages taken here bypass the subscriptions' callbacks. ``wake()`` (thread- and
    signal-safe) makes a pending :meth:`wait` return early.
    """

    def __init__(self, node: Node, subscriptions: Iterable[Subscription]) -> None:
        self._node = node
        self._subscriptions = list(subscriptions)
        self._guard = GuardCondition(None, None, context=node.context)
        self._wait_set = self._new_wait_set()
        self._destroyed = False

    def _new_wait_set(self) -> Any:
        return _rcl_wait_set(self._node.context, len(self._subscriptions), 1)

    @property
    def subscriptions(self) -> list[Subscription]:
        """List the subscriptions waited on."""
        return list(self._subscriptions)

    def add(self, subscription: Subscription) -> None:
        """Wait on one more subscription."""
        self._subscriptions.append(subscription)
        self._wait_set = self._new_wait_set()

    def wake(self) -> None:
        """Make a pending or the next :meth:`wait` return at once (no-op once destroyed)."""
        if not self._destroyed:
            self._guard.trigger()

    def wait(self, timeout_s: float) -> None:
        """Block until a subscription has data, :meth:`wake` is called, or ``timeout_s``."""
        wait_set = self._wait_set
        wait_set.clear_entities()
        for subscription in self._subscriptions:
            wait_set.add_subscription(subscription.handle)
        wait_set.add_guard_condition(self._guard.handle)
        wait_set.wait(max(0, int(timeout_s * _NS_PER_S)))

    @staticmethod
    def take(subscription: Subscription) -> tuple[Any, Any] | None:
        """
        One message and its info (``source_timestamp``, ``received_timestamp``, ...) or None.

        For a ``raw=True`` subscription the message is the serialized CDR bytes.
        """
        return subscription.handle.take_message(subscription.msg_type, subscription.raw)

    @staticmethod
    def taker(subscription: Subscription) -> Callable[[], tuple[Any, Any] | None]:
        """Return a function that does :meth:`take` of ``subscription`` (for tight loops)."""
        take = subscription.handle.take_message
        msg_type, raw = subscription.msg_type, subscription.raw
        return lambda: take(msg_type, raw)  # type: ignore[no-any-return]

    def destroy(self) -> None:
        """Release the wait set and the guard condition."""
        self._destroyed = True
        self._wait_set.destroy_when_not_in_use()
        self._guard.destroy()


def _descriptor(declared: Any, read_only: bool = True) -> ParameterDescriptor:
    unit = f' [{declared.unit}]' if declared.unit and declared.unit != '1' else ''
    descriptor = ParameterDescriptor(description=f'{declared.description}{unit}',
                                     additional_constraints=f'range {declared.range_text()}',
                                     read_only=read_only)
    if declared.minimum is not None and declared.maximum is not None:
        if declared.kind is int:
            descriptor.integer_range = [IntegerRange(from_value=int(declared.minimum),
                                                     to_value=int(declared.maximum))]
        elif declared.kind is float:
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=float(declared.minimum), to_value=float(declared.maximum))]
    return descriptor


def _to_ros(declared: Any, value: Any) -> Any:
    return [float(v) for v in value] if declared.kind is tuple else value


def _from_ros(declared: Any, value: Any) -> Any:
    return tuple(value) if declared.kind is tuple else value


def _declare(node: Node, name: str, declared: Any, default: Any, read_only: bool) -> Any:
    """
    Declare one parameter and return its value, checked by the declaration.

    rclpy refuses a value of the wrong type, or out of a two-sided range, while declaring; the
    ConfigError raised instead names the parameter, the reason and the declared range and unit.
    """
    where = f'ROS parameters of {node.get_name()}'
    expected = (f'expects {declared.kind.__name__} [{declared.unit or "-"}], range '
                f'{declared.range_text()}')
    try:
        parameter = node.declare_parameter(name, _to_ros(declared, default),
                                           _descriptor(declared, read_only))
    except (InvalidParameterTypeException, InvalidParameterValueException) as error:
        raise ConfigError(f'{where}: {name}: {error} ({expected})') from None
    value = _from_ros(declared, parameter.value)
    try:
        return declared.coerce(value)
    except ConfigError as error:
        prefix = name[:len(name) - len(declared.name)]
        raise ConfigError(f'{where}: {prefix}{error} ({expected})') from None


def _nested(flat: Mapping[str, Any]) -> dict[str, Any]:
    nested: dict[str, Any] = {}
    for key, value in flat.items():
        node_map = nested
        *parents, leaf = key.split('.')
        for part in parents:
            node_map = node_map.setdefault(part, {})
        node_map[leaf] = value
    return nested


def declare_config(node: Node, config_type: type[C], prefix: str = '', *,
                   dynamic: Iterable[str] = (), defaults: C | None = None) -> C:
    """
    Declare every value of ``config_type`` as a ROS parameter and build it.

    Parameter names are the dotted keys (``prefix`` + ``section.field``); values given with
    ``--ros-args -p`` or a parameters file override the declared defaults, and the result is
    validated by the Config class (a ConfigError names the parameter, the reason, the range and
    the unit). Parameters are read-only except those named in ``dynamic`` (keys without the
    prefix), which :class:`ConfigParameters` validates when they are set later. ``defaults``
    (an instance) replaces the declared defaults.
    """
    flat: dict[str, Any] = {}
    dynamic = set(dynamic)
    start = defaults.flat() if defaults is not None else {}
    for declared in config_type.declarations():
        default = start.get(declared.name, declared.default)
        flat[declared.name] = _declare(node, prefix + declared.name, declared, default,
                                       declared.name not in dynamic)
    return config_type.from_mapping(_nested(flat), source=f'ROS parameters of {node.get_name()}')


class ConfigParameters:
    """
    A Config declared as ROS parameters, kept up to date when its dynamic parameters are set.

    A set of a dynamic parameter builds the new Config with the new value; a ConfigError (out
    of range, wrong choice, failed cross-check) refuses the set with its message as the reason.
    Read-only parameters are refused by rclpy itself ("Trying to set a read-only parameter").

    Parameters
    ----------
    node, config_type, prefix, dynamic, defaults
        As for :func:`declare_config`.
    on_change
        Called with the new Config after an accepted set.

    """

    def __init__(self, node: Node, config_type: type[C], prefix: str = '', *,
                 dynamic: Iterable[str] = (), defaults: C | None = None,
                 on_change: Callable[[Any], None] | None = None) -> None:
        self.node = node
        self.prefix = prefix
        self.dynamic = frozenset(dynamic)
        self.config: Any = declare_config(node, config_type, prefix, dynamic=self.dynamic,
                                          defaults=defaults)
        self._listeners = [on_change] if on_change is not None else []
        node.add_on_set_parameters_callback(self._on_set)

    def on_change(self, callback: Callable[[Any], None]) -> None:
        """Call ``callback(config)`` after every accepted set."""
        self._listeners.append(callback)

    def _on_set(self, parameters: list[Any]) -> SetParametersResult:
        mine = {p.name[len(self.prefix):]: p.value for p in parameters
                if p.name.startswith(self.prefix) and p.name[len(self.prefix):] in self.dynamic}
        if not mine:
            return SetParametersResult(successful=True)
        try:
            config = self.config.with_overrides(mine, source=f'set on {self.node.get_name()}')
        except ConfigError as error:
            return SetParametersResult(successful=False, reason=str(error))
        self.config = config
        for listener in self._listeners:
            listener(config)
        return SetParametersResult(successful=True)


#: Scenario keys that are descriptions, not values (not declared as parameters).
_SCENARIO_TEXT = ('kind', 'description')


def declare_scenario(node: Node, default: str = 'case3_nominal') -> Any:
    """
    Declare the scenario parameters of a graph node and load the scenario they select.

    ``scenario`` (name or YAML path) and ``overrides`` (``KEY=VALUE`` strings, the ``--set``
    of ``aeroassist run``) select and modify it, exactly as
    :func:`aeroassist_ros.core.mission.scenarios.load_scenario`; then every value of the scenario's
    configuration (``inverse.step_s`` ...) is declared as a read-only parameter whose default
    is the loaded value, so ``ros2 param get`` shows what the node uses, and a value given with
    ``-p`` or a parameters file takes precedence (it is one more override).

    Returns
    -------
    Scenario
        The loaded scenario (:class:`aeroassist_ros.core.mission.scenarios.Scenario`).

    Raises
    ------
    ConfigError
        Naming the parameter or the override, and the reason.

    """
    from ..core.config.params import parse_assignments
    from ..core.mission.scenarios import load_scenario

    where = f'ROS parameters of {node.get_name()}'
    name: Any = node.declare_parameter('scenario', default, ParameterDescriptor(
        description='Scenario: a name in config/scenarios or a YAML path',
        read_only=True)).value
    overrides_descriptor = ParameterDescriptor(
        description='Overrides KEY=VALUE of the scenario (dotted keys, vehicle_overrides.* for '
                    'the vehicle), as --set of aeroassist run', read_only=True)
    given: Any = node.declare_parameter('overrides', Parameter.Type.STRING_ARRAY,
                                        overrides_descriptor).value
    overrides = list(given or [])
    try:
        scenario = load_scenario(str(name), overrides)
    except ConfigError as error:
        raise ConfigError(f'{where}: scenario {name!r}, overrides {overrides}: {error}'
                          ) from None
    values = scenario.config.flat()
    changed: dict[str, Any] = {}
    for declared in type(scenario.config).declarations():
        if declared.name in _SCENARIO_TEXT or declared.name.startswith('paper.'):
            continue
        value = _declare(node, declared.name, declared, values[declared.name], True)
        if value != values[declared.name]:
            changed[declared.name] = value
    if changed:
        merged = parse_assignments(overrides, 'overrides')
        merged.update(changed)
        try:
            scenario = load_scenario(str(name), merged)
        except ConfigError as error:
            raise ConfigError(f'{where}: {error}') from None
    return scenario
