# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Bag player: republishes a bag's messages with their original timing, QoS and ``/clock``.

For machines without rosbag2 (``ros2 bag play``). Messages are published as recorded (the
serialized bytes, never decoded), in log-time order, each at its original offset from the first
message divided by ``rate`` (``rate = 0``: as fast as the subscribers take them). Each topic is
offered with the QoS its publishers offered when it was recorded (reliability and durability,
so latched topics such as ``guidance/profile`` stay transient local), with keep-last history of
``depth``.

``/clock``: when the bag holds a ``/clock`` topic (a simulation's sim time) it is replayed like
any other topic; otherwise, with ``clock_rate_hz > 0``, the player publishes
``rosgraph_msgs/Clock`` with the bag time being played, at that rate of bag time, so nodes with
``use_sim_time`` follow the bag.

Before playing, the player can wait until every topic has ``min_subscribers`` subscribers (e.g. a
recorder); at the end it waits until reliable subscribers acknowledged everything, so nothing is
lost when it exits.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable, Sequence
import dataclasses
import sys
import time
from typing import Any

from ...core.config.params import Config, param

__all__ = ['PlayerConfig', 'Player', 'playback_offsets_s', 'main']


@dataclasses.dataclass(frozen=True)
class PlayerConfig(Config):
    """Tunable values of the player (ROS parameters of the ``player`` node)."""

    KIND = 'player configuration'

    rate: float = param(1.0, unit='1', minimum=0.0, maximum=1e6,
                        description='Playback speed factor (0: as fast as possible)')
    clock_rate_hz: float = param(
        100.0, unit='Hz', minimum=0.0, maximum=1e4,
        description='Rate of the generated /clock per second of bag time, when the bag has '
                    'no /clock topic (0: none)')
    depth: int = param(1000, unit='1', minimum=1, maximum=1_000_000,
                       description='History depth of the publishers')
    min_subscribers: int = param(0, unit='1', minimum=0, maximum=1000,
                                 description='Subscribers every topic needs before playing')
    start_timeout_s: float = param(30.0, unit='s', minimum=0.0, maximum=3600.0,
                                   description='Longest wait for those subscribers')
    publish_timeout_s: float = param(
        10.0, unit='s', minimum=1e-3, maximum=3600.0,
        description='Longest wait for a reliable subscriber to accept a message')
    ack_timeout_s: float = param(
        10.0, unit='s', minimum=0.0, maximum=3600.0,
        description='Longest wait at the end for reliable subscribers to acknowledge all')


def playback_offsets_s(log_times_ns: Sequence[int], rate: float) -> list[float]:
    """
    Wall-clock offsets [s] from the start at which messages logged at ``log_times_ns`` play.

    ``rate`` is the speed factor; 0 plays everything at once (offsets 0).
    """
    if not log_times_ns:
        return []
    if rate <= 0.0:
        return [0.0] * len(log_times_ns)
    first = log_times_ns[0]
    return [(t - first) / 1e9 / rate for t in log_times_ns]


def _qos_for(offered: Iterable[dict[str, Any]], depth: int) -> Any:
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    offered = list(offered)
    reliable = all(p.get('reliability') == 'reliable' for p in offered) if offered else True
    latched = bool(offered) and all(p.get('durability') == 'transient_local' for p in offered)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


class Player:
    """
    Plays one bag on ``node`` (see the module docstring).

    Parameters
    ----------
    node
        Node that owns the publishers.
    bag
        Bag directory or ``.mcap`` file.
    config
        Rate, clock, QoS depth, waits.
    topics
        Topics to play (default: all of the bag's).
    stop
        Stop flag (a stop ends :meth:`play` early).

    """

    def __init__(self, node: Any, bag: Any, config: PlayerConfig | None = None, *,
                 topics: Sequence[str] | None = None, stop: Any = None) -> None:
        from rosgraph_msgs.msg import Clock

        from ..messages import message_class
        from ..runtime import StopRequest
        from ...bags.reader import BagReader

        self.node = node
        self.config = config or PlayerConfig()
        self.stop = stop or StopRequest()
        self.reader = BagReader(bag)
        available = self.reader.topics
        wanted = list(available) if topics is None else [t if t.startswith('/') else '/' + t
                                                         for t in topics]
        unknown = [t for t in wanted if t not in available]
        if unknown:
            raise ValueError(f'topics {unknown} are not in the bag (it has {sorted(available)})')
        self.topics = wanted
        self.publishers = {}
        for topic in wanted:
            info = available[topic]
            self.publishers[topic] = node.create_publisher(
                message_class(info.type_name), topic,
                _qos_for(info.offered_qos_profiles, self.config.depth))
        self.clock_publisher = None
        if '/clock' not in available and self.config.clock_rate_hz > 0.0:
            from rclpy.qos import QoSProfile, ReliabilityPolicy
            self.clock_publisher = node.create_publisher(
                Clock, '/clock', QoSProfile(depth=self.config.depth,
                                            reliability=ReliabilityPolicy.RELIABLE))
        self._clock_type = Clock
        self.played = 0

    def wait_for_subscribers(self) -> None:
        """Wait until every topic has ``min_subscribers`` (raises runtime.MatchTimeout)."""
        from ..runtime import wait_for_matched
        count = self.config.min_subscribers
        if count <= 0:
            return
        publishers = dict.fromkeys(self.publishers.values(), count)
        if self.clock_publisher is not None:
            publishers[self.clock_publisher] = count
        wait_for_matched(publishers=publishers, timeout_s=self.config.start_timeout_s,
                         stop=self.stop, what='player topics')

    def _publish_clock(self, t_ns: int) -> None:
        from ..convert import time_from_nanoseconds
        from ..runtime import publish_reliably
        assert self.clock_publisher is not None
        publish_reliably(self.clock_publisher, self._clock_type(clock=time_from_nanoseconds(t_ns)),
                         self.config.publish_timeout_s)

    def play(self) -> int:
        """Publish the messages with their timing; returns how many were published."""
        from ..runtime import publish_reliably
        rate = self.config.rate
        tick_ns = int(1e9 / self.config.clock_rate_hz) if self.clock_publisher else 0
        first_ns: int | None = None
        next_tick_ns = 0
        wall_start = time.monotonic()
        timeout = self.config.publish_timeout_s
        for message in self.reader.messages(self.topics, decode=False):
            if self.stop.requested:
                break
            if first_ns is None:
                first_ns = next_tick_ns = message.log_time_ns
            if rate > 0.0:
                due = wall_start + (message.log_time_ns - first_ns) / 1e9 / rate
                while True:
                    now = time.monotonic()
                    if now >= due or self.stop.requested:
                        break
                    if tick_ns:
                        bag_now = first_ns + int((now - wall_start) * rate * 1e9)
                        if bag_now >= next_tick_ns:
                            self._publish_clock(min(bag_now, message.log_time_ns))
                            next_tick_ns = bag_now + tick_ns
                        tick_wall = wall_start + (next_tick_ns - first_ns) / 1e9 / rate
                        time.sleep(max(0.0, min(due, tick_wall) - now))
                    else:
                        time.sleep(due - now)
            if tick_ns and message.log_time_ns >= next_tick_ns:
                self._publish_clock(message.log_time_ns)
                next_tick_ns = message.log_time_ns + tick_ns
            publish_reliably(self.publishers[message.topic], message.data, timeout)
            self.played += 1
        return self.played

    def wait_for_acknowledgements(self) -> bool:
        """Wait until reliable subscribers acknowledged everything; False if some did not."""
        from rclpy.duration import Duration
        everyone = list(self.publishers.values())
        if self.clock_publisher is not None:
            everyone.append(self.clock_publisher)
        timeout = Duration(seconds=self.config.ack_timeout_s)
        return all(p.wait_for_all_acked(timeout) for p in everyone)

    def close(self) -> None:
        """Destroy the publishers and close the bag."""
        for publisher in self.publishers.values():
            self.node.destroy_publisher(publisher)
        if self.clock_publisher is not None:
            self.node.destroy_publisher(self.clock_publisher)
        self.reader.close()


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``player`` executable; returns the exit code."""
    from rclpy.node import Node

    from .. import runtime

    ros_args, own = runtime.ros_argv(argv)
    parser = argparse.ArgumentParser(
        prog='player', description='Play an MCAP bag (rosbag2 layout) with its timing, QoS and '
        '/clock. Tunable values are ROS parameters (--ros-args -p rate:=2.0 ...).')
    parser.add_argument('bag', help='bag directory or .mcap file')
    parser.add_argument('--topics', nargs='+', help='topics to play (default: all)')
    parser.add_argument('--linger', action='store_true',
                        help='stay alive after playing (latched topics stay available)')
    parser.add_argument('--node-name', default='player')
    args = parser.parse_args(own)
    stop = runtime.StopRequest().install()
    runtime.init(ros_args)
    player = None
    try:
        node = Node(args.node_name, start_parameter_services=False)
        config = runtime.declare_config(node, PlayerConfig)
        player = Player(node, args.bag, config, topics=args.topics, stop=stop)
        player.wait_for_subscribers()
        started = time.monotonic()
        count = player.play()
        acked = player.wait_for_acknowledgements()
        print(f'player: published {count} messages in {time.monotonic() - started:.3f} s'
              + ('' if acked else ' (some subscribers did not acknowledge all)'), flush=True)
        while args.linger and not stop.requested:
            time.sleep(0.05)
        return 0 if acked else 1
    except (ValueError, FileNotFoundError, runtime.MatchTimeout, runtime.PublishTimeout) as error:
        print(f'player: {error}', file=sys.stderr)
        return 1
    finally:
        if player is not None:
            player.close()
        runtime.shutdown()


if __name__ == '__main__':
    sys.exit(main())
