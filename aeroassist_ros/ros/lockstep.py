# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The lockstep protocol (DESIGN.md section 2, "Sim time and lockstep").

The node that owns simulation time (the dynamics node) runs a :class:`LockstepServer`: for each
step k it publishes its request messages stamped t_k (the state) and ``/clock`` at t_k, then
waits until every reply topic (the controls) has delivered a message whose ``header.stamp`` is
exactly t_k, and only then integrates to t_(k+1). Its peers run a :class:`LockstepClient`: for
each request they compute a reply and stamp it with the request's stamp. Stamps are integer
nanoseconds, so matching is exact; replies with an older stamp are stale and dropped, a reply
from the future is a protocol error.

So a run is deterministic (the same inputs give the same messages, whatever the load) and never
drops a step: all lockstep topics are reliable with keep-all history, and a publish that a slow
reader (e.g. the recorder) holds back is retried rather than lost. An optional real-time factor
paces the steps for live viewing. A peer that stops answering is detected by
``reply_timeout_s``: :meth:`LockstepServer.exchange` raises :class:`LockstepTimeout` naming the
topic and the step, and the run ends (the supervisor then closes the bag).

Both sides wait on their subscriptions with a dedicated wait set
(:class:`aeroassist_ros.ros.runtime.Inbox`), not an executor, and serve the node's other
callbacks (parameters, latched inputs) between steps with ``spin_once(timeout_sec=0)``.
With ``raw=True`` the lockstep messages cross as serialized CDR: requests and replies are
``bytes`` (a :class:`~aeroassist_ros.ros.convert.FixedLayoutCodec` encodes and decodes them in
microseconds), matched by the stamp read in place
(:func:`~aeroassist_ros.ros.convert.stamp_of_cdr`); the ``/clock`` is always published
serialized. Readers see the same messages either way.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import dataclasses
import time
from typing import Any

from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from . import runtime
from .convert import (clock_codec, nanoseconds_from_time, NS_PER_S, seconds_from_nanoseconds,
                      stamp_of_cdr)
from ..core.config.params import Config, param

__all__ = ['LockstepConfig', 'LockstepError', 'LockstepTimeout', 'LockstepServer',
           'LockstepClient', 'lockstep_qos']


@dataclasses.dataclass(frozen=True)
class LockstepConfig(Config):
    """Timeouts and pacing of the lockstep protocol (ROS parameters of lockstep nodes)."""

    KIND = 'lockstep configuration'

    reply_timeout_s: float = param(
        2.0, unit='s', minimum=1e-3, maximum=3600.0,
        description='Longest wait for the replies of one step before the run is ended')
    startup_timeout_s: float = param(
        30.0, unit='s', minimum=0.1, maximum=3600.0,
        description='Longest wait for the peers to match before the first step')
    publish_timeout_s: float = param(
        10.0, unit='s', minimum=1e-3, maximum=3600.0,
        description='Longest wait for a reliable reader (e.g. the recorder) to accept a message')
    real_time_factor: float = param(
        0.0, unit='1', minimum=0.0, maximum=1e9,
        description='Sim seconds per wall second (0: as fast as possible)')
    service_period_s: float = param(
        0.1, unit='s', minimum=1e-3, maximum=60.0,
        description="Period at which the node's other callbacks are served between steps")


class LockstepError(RuntimeError):
    """The lockstep protocol was violated (a reply from the future, a missing peer ...)."""


class LockstepTimeout(LockstepError, TimeoutError):
    """A peer did not answer a step in time."""


def lockstep_qos() -> QoSProfile:
    """Return the QoS of lockstep topics: reliable, volatile, keep-all (nothing dropped)."""
    return QoSProfile(history=HistoryPolicy.KEEP_ALL, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


class _Serving:
    """Serve a node's executor callbacks now and then (parameters, latched inputs)."""

    def __init__(self, node: Node, period_s: float) -> None:
        self._executor = SingleThreadedExecutor(context=node.context)
        self._executor.add_node(node)
        self._period_s = period_s
        self._last = time.monotonic()

    def maybe(self) -> None:
        now = time.monotonic()
        if now - self._last >= self._period_s:
            self._last = now
            self._executor.spin_once(timeout_sec=0.0)

    def shutdown(self) -> None:
        self._executor.shutdown(timeout_sec=0.0)


class LockstepServer:
    """
    The sim-time owner's side of the protocol.

    Parameters
    ----------
    node
        Node that owns the publishers and subscriptions.
    replies
        Reply topic -> message type (with a ``header.stamp``); every step waits for one reply
        per topic stamped with the step's time.
    config
        Timeouts and pacing.
    stop
        Stop flag polled while waiting (a stop ends :meth:`exchange` with None).
    clock_topic
        Topic of the ``rosgraph_msgs/Clock`` published at every step.
    raw
        Take the replies serialized: :meth:`collect` returns their CDR ``bytes``.

    """

    def __init__(self, node: Node, replies: Mapping[str, type],
                 config: LockstepConfig | None = None, *,
                 stop: runtime.StopRequest | None = None, clock_topic: str = '/clock',
                 raw: bool = False) -> None:
        self.node = node
        self.config = config or LockstepConfig()
        self.stop = stop or runtime.StopRequest()
        self.raw = raw
        self.clock_publisher = node.create_publisher(Clock, clock_topic, lockstep_qos())
        self._clock = clock_codec()
        self._publishers: dict[str, Publisher] = {}
        self._replies: dict[str, Any] = {}
        self._latest: dict[str, Any] = {}
        for topic, msg_type in replies.items():
            self._replies[topic] = node.create_subscription(
                msg_type, topic, lambda msg, topic=topic: self._offer(topic, msg),
                lockstep_qos(), raw=raw)
        self._inbox = runtime.Inbox(node, self._replies.values())
        self.stop.on_request(self._inbox.wake)
        self._serving = _Serving(node, self.config.service_period_s)
        self.steps = 0
        self.stale_replies = 0
        self._wall_start: float | None = None
        self._sim_start_ns = 0
        self._requested_ns: int | None = None
        self._requested_at = 0.0
        self._paced_factor = 0.0

    def publisher(self, topic: str, msg_type: type) -> Publisher:
        """Create a lockstep publisher of request messages (state) on ``topic``."""
        publisher: Publisher = self.node.create_publisher(msg_type, topic, lockstep_qos())
        self._publishers[publisher.topic_name] = publisher
        return publisher

    def start(self, min_subscribers: Mapping[str, int] | None = None) -> None:
        """
        Wait until the peers are matched.

        Every reply topic needs a publisher, and each request topic (and ``/clock``) its
        minimum number of subscribers (default 1 for request topics, 0 for the clock).

        Raises
        ------
        runtime.MatchTimeout
            After ``startup_timeout_s``, naming the topics still short of peers.

        """
        wanted = dict.fromkeys(self._publishers.values(), 1)
        wanted[self.clock_publisher] = 0
        by_name = {**{p.topic_name: p for p in self._publishers.values()},
                   self.clock_publisher.topic_name: self.clock_publisher}
        for topic, count in (min_subscribers or {}).items():
            name = topic if topic.startswith('/') else '/' + topic
            if name not in by_name:
                raise LockstepError(f'min_subscribers names {topic}, which this server does not '
                                    f'publish (it publishes {sorted(by_name)})')
            wanted[by_name[name]] = count
        runtime.wait_for_matched(publishers=wanted,
                                 subscriptions=dict.fromkeys(self._replies.values(), 1),
                                 timeout_s=self.config.startup_timeout_s, stop=self.stop,
                                 what='lockstep peers')

    def _offer(self, topic: str, msg: Any) -> None:
        self._latest.setdefault(topic, []).append(msg)

    def _pace(self, t_ns: int) -> None:
        factor = self.config.real_time_factor
        if factor <= 0.0:
            self._wall_start = None
            return
        if self._wall_start is None or factor != self._paced_factor:
            # (Re)anchor the pacing: at the first paced step and when the factor is changed.
            self._wall_start, self._sim_start_ns = time.monotonic(), t_ns
            self._paced_factor = factor
            return
        due = self._wall_start + (t_ns - self._sim_start_ns) / NS_PER_S / factor
        while not self.stop.requested:
            delay = due - time.monotonic()
            if delay <= 0.0:
                return
            time.sleep(min(delay, 0.05))
            self._serving.maybe()  # parameter requests (e.g. a new factor) while paced

    def exchange(self, t_ns: int, messages: Sequence[tuple[Publisher, Any]]
                 ) -> dict[str, Any] | None:
        """
        Run step t_ns: publish ``messages`` and the clock, return the replies stamped t_ns.

        The caller stamps its messages with t_ns (``header.stamp``; messages may be objects
        or serialized ``bytes``). Returns reply topic -> message (``bytes`` when ``raw``), or
        None when a stop was requested while waiting. Same as :meth:`request`
        followed by :meth:`collect`; a caller with work to do while its peers compute (the
        dynamics node publishes the state's other views) calls the two itself.

        Raises
        ------
        LockstepTimeout
            When a reply topic has no reply for t_ns within ``reply_timeout_s`` (for the first
            step: ``startup_timeout_s``, as the peers may still be matching their readers).
        LockstepError
            When a reply carries a later stamp than the step's.

        """
        self.request(t_ns, messages)
        return self.collect(t_ns)

    def request(self, t_ns: int, messages: Sequence[tuple[Publisher, Any]]) -> None:
        """
        Start step t_ns: pace it (real-time factor), publish the requests and ``/clock``.

        Raises
        ------
        runtime.PublishTimeout
            When a reliable reader does not accept a message within ``publish_timeout_s``.

        """
        self._pace(t_ns)
        timeout = self.config.publish_timeout_s
        # The requests first: the peers start computing while the clock goes out.
        for publisher, msg in messages:
            runtime.publish_reliably(publisher, msg, timeout)
        runtime.publish_reliably(self.clock_publisher, self._clock.encode(t_ns, ()), timeout)
        self._requested_ns = t_ns
        self._requested_at = time.monotonic()

    def collect(self, t_ns: int) -> dict[str, Any] | None:
        """
        Wait for the replies of step t_ns (started by :meth:`request`); None on a stop.

        The timeout runs from the :meth:`request` of the step. Raises as :meth:`exchange`.
        """
        replies: dict[str, Any] = {}
        # The first step also waits for peers that are still matching their own readers.
        limit = self.config.startup_timeout_s if self.steps == 0 else self.config.reply_timeout_s
        started = self._requested_at if self._requested_ns == t_ns else time.monotonic()
        deadline = started + limit
        while len(replies) < len(self._replies):
            for topic, subscription in self._replies.items():
                if topic in replies:
                    continue
                reply = self._match(topic, subscription, t_ns)
                if reply is not None:
                    replies[topic] = reply
            if len(replies) == len(self._replies):
                break
            if self.stop.requested:
                return None
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                missing = sorted(set(self._replies) - set(replies))
                counts = ', '.join(f'{t} has {self._replies[t].get_publisher_count()} '
                                   'publisher(s)' for t in missing)
                raise LockstepTimeout(
                    f'no reply on {", ".join(missing)} for step {self.steps} '
                    f'(t = {seconds_from_nanoseconds(t_ns):.9g} s) within {limit:g} s '
                    f'({counts}): the node answering it has '
                    'stopped or is stuck')
            self._inbox.wait(min(remaining, 0.1))
        self.steps += 1
        self._serving.maybe()
        return replies

    def _match(self, topic: str, subscription: Any, t_ns: int) -> Any | None:
        queued = self._latest.get(topic, [])
        while True:
            if queued:
                msg = queued.pop(0)
            else:
                taken = runtime.Inbox.take(subscription)
                if taken is None:
                    return None
                msg = taken[0]
            got = self._stamp(topic, msg)
            if got == t_ns:
                return msg
            if got > t_ns:
                raise LockstepError(f'{topic}: reply stamped {seconds_from_nanoseconds(got)} s '
                                    f'while waiting for step t = '
                                    f'{seconds_from_nanoseconds(t_ns)} s (from the future)')
            self.stale_replies += 1

    def _stamp(self, topic: str, msg: Any) -> int:
        if not self.raw:
            return nanoseconds_from_time(msg.header.stamp)
        stamp = stamp_of_cdr(msg)
        if stamp is None:
            raise LockstepError(f'{topic}: a reply that is not CDR-serialized ({len(msg)} '
                                'bytes)')
        return stamp

    def destroy(self) -> None:
        """Release the wait set and the executor (the node is the caller's)."""
        self._inbox.destroy()
        self._serving.shutdown()


class LockstepClient:
    """
    A peer's side: answer every request with a reply stamped like the request.

    Parameters
    ----------
    node
        Node that owns the subscription and the publisher.
    request_topic, request_type
        Where the server's requests (the state) come from.
    reply_topic, reply_type
        Where the replies (the controls) go.
    compute
        Function request message -> reply message; the client stamps the reply. It may return
        None for a request that needs no reply (e.g. the final state of a run). With ``raw``:
        ``compute(request_bytes, stamp_ns)`` -> the reply's CDR ``bytes``, stamped
        ``stamp_ns`` by ``compute`` (the client checks it), or None.
    config, stop
        As for :class:`LockstepServer`.
    after_reply
        Called as ``after_reply(request, reply)`` once the reply is published: work off the
        critical path (the server integrates meanwhile), e.g. publishing diagnostics.
    raw
        Take the requests and publish the replies serialized (see the module notes).

    """

    def __init__(self, node: Node, request_topic: str, request_type: type, reply_topic: str,
                 reply_type: type, compute: Callable[..., Any],
                 config: LockstepConfig | None = None, *,
                 stop: runtime.StopRequest | None = None,
                 after_reply: Callable[[Any, Any], None] | None = None,
                 raw: bool = False) -> None:
        self.node = node
        self.config = config or LockstepConfig()
        self.stop = stop or runtime.StopRequest()
        self.compute = compute
        self.after_reply = after_reply
        self.raw = raw
        self.reply_publisher: Publisher = node.create_publisher(reply_type, reply_topic,
                                                                lockstep_qos())
        self.request_subscription = node.create_subscription(
            request_type, request_topic, self._answer, lockstep_qos(), raw=raw)
        self._inbox = runtime.Inbox(node, [self.request_subscription])
        self.stop.on_request(self._inbox.wake)
        self._serving = _Serving(node, self.config.service_period_s)
        self.answered = 0
        self.requests = 0

    def start(self, min_subscribers: int = 1) -> None:
        """
        Wait until the server is matched (it publishes requests and reads replies).

        ``min_subscribers`` counts the readers of the replies (the server, plus e.g. the
        recorder).
        """
        runtime.wait_for_matched(publishers={self.reply_publisher: min_subscribers},
                                 subscriptions={self.request_subscription: 1},
                                 timeout_s=self.config.startup_timeout_s, stop=self.stop,
                                 what='lockstep server')

    def _answer(self, request: Any) -> None:
        self.requests += 1
        if self.raw:
            stamp = stamp_of_cdr(request)
            if stamp is None:
                raise LockstepError(f'{self.request_subscription.topic_name}: a request that '
                                    f'is not CDR-serialized ({len(request)} bytes)')
            reply = self.compute(request, stamp)
            if reply is None:
                return
            if stamp_of_cdr(reply) != stamp:
                raise LockstepError(f'{self.reply_publisher.topic_name}: the reply to the '
                                    f'request stamped {stamp} ns is stamped '
                                    f'{stamp_of_cdr(reply)}')
        else:
            reply = self.compute(request)
            if reply is None:
                return
            reply.header.stamp = request.header.stamp
        runtime.publish_reliably(self.reply_publisher, reply, self.config.publish_timeout_s)
        self.answered += 1
        if self.after_reply is not None:
            self.after_reply(request, reply)

    def spin(self, until: Callable[[], bool] | None = None, *,
             idle_timeout_s: float = 0.0) -> None:
        """
        Answer requests until a stop is requested (or ``until()`` holds).

        Raises
        ------
        LockstepTimeout
            When ``idle_timeout_s`` > 0 and, after a first request, no request came for that
            long (the server stopped or is stuck).

        """
        last = time.monotonic()
        while not self.stop.requested and (until is None or not until()):
            self._inbox.wait(0.1)
            while True:
                taken = runtime.Inbox.take(self.request_subscription)
                if taken is None:
                    break
                self._answer(taken[0])
                last = time.monotonic()
            self._serving.maybe()
            idle = time.monotonic() - last
            if idle_timeout_s > 0.0 and self.requests and idle > idle_timeout_s:
                raise LockstepTimeout(
                    f'no request on {self.request_subscription.topic_name} for '
                    f'{idle_timeout_s:g} s after request {self.requests} '
                    f'({self.request_subscription.get_publisher_count()} publisher(s)): the '
                    'node sending them has stopped or is stuck')

    def destroy(self) -> None:
        """Release the wait set and the executor (the node is the caller's)."""
        self._inbox.destroy()
        self._serving.shutdown()
