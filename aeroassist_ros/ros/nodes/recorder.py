# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ``recorder`` node: records topics of the ROS graph into an MCAP bag in the rosbag2 layout.

:class:`Recorder` subscribes to the selected topics as their publishers appear (with the
publishers' reliability and durability), takes the serialized messages directly (no executor,
see :class:`~aeroassist_ros.ros.runtime.Inbox`) and hands them to a
:class:`~aeroassist_ros.bags.writer.BagWriter`, which writes the bag the way rosbag2 does (layout,
crash safety and the behaviour on a full disk: see :mod:`aeroassist_ros.bags.writer`). The bag
is closed on SIGINT, SIGTERM and on any exception; a write the system refuses ends the recorder
with status 1 and a one-line message.

ROS parameters: :class:`RecorderConfig`. Command line: ``recorder [topics] [-a] [-o BAG] ...``
(``recorder --help``).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
import dataclasses
import datetime
import re
import sys
import time
from typing import Any

from ..contract import recording_copy, VIEWS
from ..convert import stamp_of_cdr
from ..messages import message_class
from ..runtime import Inbox
from ...bags.definitions import stamp_offset, type_hash
from ...bags.writer import BagWriteError, BagWriter, BagWriterConfig
from ...core.config.params import param

__all__ = ['RecorderConfig', 'Recorder', 'default_bag_name', 'main']


@dataclasses.dataclass(frozen=True)
class RecorderConfig(BagWriterConfig):
    """Tunable values of the recorder (ROS parameters of the ``recorder`` node)."""

    KIND = 'recorder configuration'

    discovery_period_s: float = param(
        0.2, unit='s', minimum=0.01, maximum=60.0,
        description='Period of the search for new topics and publishers')
    history: str = param(
        'keep_all', unit='', choices=('keep_all', 'keep_last'),
        description='History of the recorder subscriptions (keep_all: a slow recorder holds '
                    'back reliable publishers instead of losing messages)')
    depth: int = param(1000, unit='1', minimum=1, maximum=1_000_000,
                       description='Queue depth when history is keep_last')
    batch_size: int = param(
        2000, unit='1', minimum=1, maximum=1_000_000,
        description='Most messages taken from one topic before looking at the others')
    gather_period_s: float = param(
        0.002, unit='s', minimum=0.0, maximum=1.0,
        description='Least time between two rounds of takes: messages gather in the '
                    "subscriptions' queues meanwhile, so the recorder wakes once per batch "
                    'instead of once per message and leaves the CPU to the nodes it records '
                    '(0: take each message as it comes)')
    stop_drain_s: float = param(
        0.2, unit='s', minimum=0.0, maximum=60.0,
        description='After a stop request, keep recording until no message came for this long')
    time_source: str = param(
        'receive', unit='', choices=('receive', 'sim', 'header'),
        description='Log time of a message: its reception time, the latest /clock (sim), or '
                    'the header stamp of stamped messages and the latest /clock of the others '
                    '(header: exact sim time even when the recorder lags)')
    include_hidden: bool = param(False, unit='',
                                 description='Also record hidden topics (a part starting with _)')


def _is_hidden(topic: str) -> bool:
    return any(part.startswith('_') for part in topic.split('/') if part)


class Recorder:
    """
    Records topics of the ROS graph seen by ``node`` into a :class:`BagWriter`.

    Parameters
    ----------
    node
        The node that owns the subscriptions (not spun by an executor: messages are taken
        directly, see :class:`aeroassist_ros.ros.runtime.Inbox`).
    writer
        Bag to write.
    topics
        Topic names to record (each as soon as it has a publisher).
    record_all
        Also record every other topic that has a publisher, except hidden ones and those
        matching ``exclude`` (regular expressions, full match).
    from_copies
        Record the graph's views (:data:`~aeroassist_ros.ros.contract.VIEWS`) among
        ``topics`` from their keep-all recording copies, under the views' names.

    """

    def __init__(self, node: Any, writer: BagWriter, *, topics: Sequence[str] = (),
                 record_all: bool = False, exclude: Sequence[str] = (),
                 from_copies: bool = False) -> None:
        self.node = node
        self.writer = writer
        self.config = writer.config
        self.clock_topic = self._full_name('/clock')
        self.wanted = {self._full_name(t) for t in topics}
        # The graph's views are recorded from their keep-all recording copies, under the
        # views' names (see aeroassist_ros.ros.contract): copy's full name -> view's.
        self.copies = {self._full_name(recording_copy(v)): self._full_name(v) for v in VIEWS
                       if self._full_name(v) in self.wanted} if from_copies else {}
        self.wanted = (self.wanted - set(self.copies.values())) | set(self.copies)
        self.record_all = record_all
        self.exclude = [re.compile(e) for e in exclude]
        self._pairs: list[tuple[Any, int, bool, int | None]] = []  # sub, channel, clock?, stamp at
        self._inbox = Inbox(node, [])
        self._skipped: set[str] = set()
        self._sim_now_ns = 0
        self._last_discovery = -1e9
        self.log = node.get_logger()

    def _full_name(self, topic: str) -> str:
        """Resolve ``topic`` as the node's own publishers would: namespace and remapping."""
        return str(self.node.resolve_topic_name(topic))

    def _selected(self, topic: str) -> bool:
        if topic in self.wanted:
            return True
        if topic == self.clock_topic and self.config.time_source in ('sim', 'header'):
            return True
        if not self.record_all:
            return False
        if _is_hidden(topic) and not self.config.include_hidden:
            return False
        return not any(e.fullmatch(topic) for e in self.exclude)

    def discover(self) -> list[str]:
        """Subscribe to selected topics that now have publishers; returns the new ones."""
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
        self._last_discovery = time.monotonic()
        added = []
        for topic, types in self.node.get_topic_names_and_types():
            if self.record_all and topic in self.copies.values():
                continue  # recorded from its copy
            name = self.copies.get(topic, topic)
            if name in self.writer.topics or topic in self._skipped or not self._selected(topic):
                continue
            publishers = self.node.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            type_name = types[0]
            if len(types) > 1:
                self.log.warning(f'{topic} has several types {types}; recording {type_name}')
            try:
                msg_type = message_class(type_name)
            except (ImportError, AttributeError, ValueError) as error:
                self.log.error(f'cannot record {topic}: type {type_name} unavailable ({error})')
                self._skipped.add(topic)
                continue
            offered = [p.qos_profile for p in publishers if p.topic_type == type_name]
            reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
            latched = all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered)
            keep_all = self.config.history == 'keep_all'
            qos = QoSProfile(
                history=HistoryPolicy.KEEP_ALL if keep_all else HistoryPolicy.KEEP_LAST,
                depth=self.config.depth,
                reliability=ReliabilityPolicy.RELIABLE if reliable else
                ReliabilityPolicy.BEST_EFFORT,
                durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else
                DurabilityPolicy.VOLATILE)
            hashes = {str(p.topic_type_hash) for p in publishers if p.topic_type == type_name}
            digest = type_hash(type_name) or (hashes.pop() if len(hashes) == 1 else '')
            channel = self.writer.add_topic(name, type_name, offered, digest)
            is_clock = topic == self.clock_topic
            # The offset of the stamp that dates the message (None: none, or not wanted).
            stamped = stamp_offset(type_name) if self.config.time_source == 'header' else None

            def on_message(data: bytes, info: dict[str, Any], channel: int = channel,
                           is_clock: bool = is_clock, stamped: int | None = stamped) -> None:
                self._record(channel, is_clock, data, info, stamped)

            subscription = self.node.create_subscription(msg_type, topic, on_message, qos,
                                                         raw=True)
            self._pairs.append((subscription, channel, is_clock, stamped))
            self._inbox.add(subscription)
            added.append(topic)
            source = f' from {topic}' if name != topic else ''
            self.log.info(f'recording {name}{source} ({type_name}, '
                          f'{"reliable" if reliable else "best effort"}'
                          f'{", transient local" if latched else ""})')
        return added

    def _record(self, channel: int, is_clock: bool, data: bytes, info: dict[str, Any],
                stamped: int | None = None) -> None:
        # A leading Header or Time has the layout of a Clock (offset 4), /tf its first
        # transform's (offset 8); data that is not plain CDR (None) keeps the latest /clock.
        stamp = (stamp_of_cdr(data) if is_clock else
                 stamp_of_cdr(data, stamped) if stamped is not None else None)
        if is_clock and stamp is not None:
            self._sim_now_ns = stamp
        if stamped is not None:
            log_ns = self._sim_now_ns if stamp is None else stamp
        elif self.config.time_source == 'receive':
            log_ns = info['received_timestamp']
        else:
            log_ns = self._sim_now_ns
        self.writer.write(channel, data, log_ns, info['source_timestamp'],
                          info.get('publication_sequence_number') or 0)

    def spin_once(self, timeout_s: float) -> int:
        """Wait up to ``timeout_s`` for messages, record what is there; returns the count."""
        if time.monotonic() - self._last_discovery >= self.config.discovery_period_s:
            self.discover()
        self._inbox.wait(timeout_s)
        count = 0
        batch = self.config.batch_size
        record = self._record
        taker = self._inbox.taker
        for subscription, channel, is_clock, stamped in self._pairs:
            take = taker(subscription)
            for _ in range(batch):
                taken = take()
                if taken is None:
                    break
                record(channel, is_clock, taken[0], taken[1], stamped)
                count += 1
        self.writer.maybe_flush()
        return count

    def run(self, stop: Any, *, max_messages: int | None = None,
            max_duration_s: float | None = None) -> None:
        """Record until ``stop.requested`` (or a limit), then drain in-flight messages."""
        stop.on_request(self._inbox.wake)
        started = time.monotonic()
        wait_s = min(0.05, self.config.discovery_period_s)
        gather_s = self.config.gather_period_s
        while not stop.requested:
            round_started = time.monotonic()
            self.spin_once(wait_s)
            rest = gather_s - (time.monotonic() - round_started)
            if rest > 0.0 and not stop.requested:
                time.sleep(rest)
            if max_messages is not None and self.writer.message_count >= max_messages:
                break
            if max_duration_s is not None and time.monotonic() - started >= max_duration_s:
                break
        self.drain()

    def drain(self) -> None:
        """Record until no message arrived for ``stop_drain_s``."""
        quiet_since = time.monotonic()
        while time.monotonic() - quiet_since < self.config.stop_drain_s:
            if self.spin_once(min(0.02, self.config.stop_drain_s)):
                quiet_since = time.monotonic()

    def close(self) -> None:
        """Destroy the subscriptions and close the bag."""
        try:
            for subscription, *_ in self._pairs:
                self.node.destroy_subscription(subscription)
            self._inbox.destroy()
        finally:
            self.writer.close()


def default_bag_name() -> str:
    """rosbag2's default bag name, ``rosbag2_YYYY_MM_DD-HH_MM_SS`` (local time)."""
    return datetime.datetime.now().strftime('rosbag2_%Y_%m_%d-%H_%M_%S')


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='recorder', description='Record ROS 2 topics to an MCAP bag in the rosbag2 layout. '
        'Tunable values are ROS parameters (--ros-args -p flush_period_s:=0.5 ...).')
    parser.add_argument('topics', nargs='*', help='topics to record')
    parser.add_argument('-a', '--all', action='store_true', help='record every topic')
    parser.add_argument('-o', '--output', help='bag directory to create (default: rosbag2_<date>)')
    parser.add_argument('-x', '--exclude', action='append', default=[],
                        help='regular expression of topics not to record with --all '
                        '(default: /parameter_events)')
    parser.add_argument('--custom', action='append', default=[], metavar='KEY=VALUE',
                        help='custom_data entry of the bag metadata')
    parser.add_argument('--max-messages', type=int, help='stop after this many messages')
    parser.add_argument('--max-duration', type=float, metavar='SECONDS',
                        help='stop after this long')
    parser.add_argument('--node-name', default='recorder', help='name of the ROS node')
    parser.add_argument('--from-copies', action='store_true',
                        help="record the graph's observer views from their keep-all recording "
                        "copies (_record/<view>), under the views' names")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``recorder`` executable; returns the exit code."""
    from rclpy.node import Node

    from .. import runtime

    ros_args, own = runtime.ros_argv(argv)
    args = _parser().parse_args(own)
    if not args.topics and not args.all:
        print('recorder: give topics to record or --all', file=sys.stderr)
        return 2
    custom = {}
    for item in args.custom:
        key, sep, value = item.partition('=')
        if not sep:
            print(f'recorder: --custom expects KEY=VALUE, got {item!r}', file=sys.stderr)
            return 2
        custom[key] = value
    stop = runtime.StopRequest().install()
    runtime.init(ros_args)
    writer: BagWriter | None = None
    recorder: Recorder | None = None
    code = 1
    try:
        node = Node(args.node_name, start_parameter_services=False)
        config = runtime.declare_config(node, RecorderConfig)
        writer = BagWriter(args.output or default_bag_name(), config, custom_data=custom)
        recorder = Recorder(node, writer, topics=args.topics, record_all=args.all,
                            exclude=args.exclude or ['/parameter_events'],
                            from_copies=args.from_copies)
        node.get_logger().info(f'writing {writer.mcap_path}')
        recorder.run(stop, max_messages=args.max_messages, max_duration_s=args.max_duration)
        code = 0
    except BagWriteError as error:
        print(f'recorder: {error.strerror}', file=sys.stderr, flush=True)
    except Exception as error:  # noqa: BLE001 - reported, and the bag is still closed below
        print(f'recorder: {type(error).__name__}: {error}', file=sys.stderr)
    finally:
        try:
            if recorder is not None:
                recorder.close()
            elif writer is not None:
                writer.close()
        except BagWriteError as error:
            print(f'recorder: {error.strerror}', file=sys.stderr, flush=True)
            code = 1
        if writer is not None:
            print(f'recorder: closed {writer.bag_dir} with {writer.message_count} messages on '
                  f'{len(writer.topics)} topics', file=sys.stderr, flush=True)
        runtime.shutdown()
    return code


if __name__ == '__main__':
    sys.exit(main())
