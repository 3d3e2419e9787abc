# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The bag player: record -> play -> record again gives the same contents, QoS and timing.

All nodes are real processes: the demo talker, the recorder, the player.
"""

from aeroassist_ros.bags.reader import BagReader
from aeroassist_ros.ros.nodes.demo import TALKER_TOPICS
from aeroassist_ros.ros.nodes.player import playback_offsets_s, PlayerConfig
import numpy as np
import pytest

pytestmark = pytest.mark.ros
RECORDER = 'aeroassist_ros.ros.nodes.recorder'


def _record_talker(node_processes, bag, topics, count, rate):
    recorder = node_processes.start(RECORDER, '-o', str(bag), *topics, name='recorder-a')
    talker = node_processes.start('aeroassist_ros.ros.nodes.demo', 'talker', '--count', str(count),
                                  '--rate', str(rate), '--wait-on', *topics, name='talker')
    assert talker.wait(60) == 0, talker.output()
    assert recorder.stop() == 0, recorder.output()


def _play_and_record(node_processes, bag, again, topics, *player_params):
    recorder = node_processes.start(RECORDER, '-o', str(again), *topics, name='recorder-b')
    player = node_processes.start('aeroassist_ros.ros.nodes.player', str(bag), '--ros-args', '-p',
                                  'min_subscribers:=1', *player_params, name='player')
    assert player.wait(60) == 0, player.output()
    assert recorder.stop() == 0, recorder.output()
    return player.output()


def _contents(bag, topics):
    with BagReader(bag) as reader:
        return ({t: [m.data for m in reader.messages([t], decode=False)] for t in topics},
                {t: [m.log_time_ns for m in reader.messages([t], decode=False)] for t in topics},
                reader.topics)


def test_record_play_record_gives_the_same_contents(node_processes, tmp_path):
    topics = list(TALKER_TOPICS)  # includes /clock: replayed as recorded
    first, second = tmp_path / 'first', tmp_path / 'second'
    _record_talker(node_processes, first, topics, 100, 200.0)
    out = _play_and_record(node_processes, first, second, topics)
    assert 'player: published 502 messages' in out
    data_a, times_a, info_a = _contents(first, topics)
    data_b, times_b, info_b = _contents(second, topics)
    for topic in topics:
        assert data_b[topic] == data_a[topic], topic  # the very same serialized bytes
        assert info_b[topic].type_name == info_a[topic].type_name
        durability = {p['durability'] for p in info_b[topic].offered_qos_profiles}
        assert durability == {'transient_local' if TALKER_TOPICS[topic][1] else 'volatile'}
        assert {p['reliability'] for p in info_b[topic].offered_qos_profiles} == {'reliable'}
    # Every message once, nothing reordered within a topic (the timing itself is checked on a
    # virtual clock below: wall-clock spans of real processes depend on the machine's load).
    assert sum(len(v) for v in data_b.values()) == 502
    assert all(times_b[t] == sorted(times_b[t]) for t in topics)


def test_player_publishes_clock_from_bag_time_and_plays_faster(node_processes, tmp_path):
    topics = ['/chatter', '/guidance/profile']
    first, second = tmp_path / 'first', tmp_path / 'second'
    _record_talker(node_processes, first, topics, 60, 100.0)
    _play_and_record(node_processes, first, second, [*topics, '/clock'], '-p', 'rate:=3.0',
                     '-p', 'clock_rate_hz:=50.0')
    data_a, times_a, _ = _contents(first, topics)
    data_b, _, info_b = _contents(second, topics)
    assert data_b == data_a
    with BagReader(second) as reader:
        clock = [m.message.clock.sec * 10**9 + m.message.clock.nanosec
                 for m in reader.messages(['/clock'])]
    start = min(t[0] for t in times_a.values())
    end = max(t[-1] for t in times_a.values())
    # Bag time, non-decreasing, within the bag, never more often than 50 ticks per bag second
    # (how many of them a loaded machine gets out is checked on a virtual clock below).
    assert clock == sorted(clock) and start <= clock[0] and clock[-1] <= end
    assert 1 <= len(clock) <= (end - start) / 20e6 + 2


class _VirtualTime:
    """
    time.monotonic / time.sleep of a virtual clock: sleeping advances it, nothing waits.

    A sleep lasts at least 1 ns, as a real one does (a zero sleep would otherwise spin).
    """

    def __init__(self):
        self.now = 0.0

    def monotonic(self):
        return self.now

    def sleep(self, seconds):
        assert seconds >= 0.0
        self.now += max(seconds, 1e-9)


class _FakePublisher:
    def __init__(self, topic, sink):
        self.topic_name, self.sink = topic, sink


class _FakeNode:
    def __init__(self):
        self.sink = []

    def create_publisher(self, kind, topic, qos):
        return _FakePublisher(topic, self.sink)

    def destroy_publisher(self, publisher):
        pass


def _write_bag(path, messages):
    """Write a bag of (topic, type, bytes, log time [ns]) in the given (any) order."""
    from aeroassist_ros.bags.writer import BagWriter
    with BagWriter(path) as writer:
        channels = {}
        for topic, type_name, data, t_ns in messages:
            if topic not in channels:
                channels[topic] = writer.add_topic(topic, type_name, [
                    {'reliability': 'reliable', 'durability': 'volatile'}])
            writer.write(channels[topic], data, t_ns, t_ns)


@pytest.mark.parametrize('rate', [1.0, 2.5, 0.0])
def test_player_order_content_and_schedule_on_a_virtual_clock(monkeypatch, tmp_path, rate, rng):
    """
    Messages leave in log-time order with their bytes, each at its offset / rate.

    The player's clock is replaced by a virtual one (sleep advances it), so the schedule is
    exact: the n-th message is published at start + (t_n - t_0) / rate, the generated /clock
    ticks every 1/clock_rate_hz of bag time, never ahead of the message it precedes.
    """
    from rclpy.serialization import serialize_message
    from std_msgs.msg import String
    from aeroassist_ros.ros import runtime
    from aeroassist_ros.ros.nodes import player as player_module
    t0 = 1_700_000_000 * 10**9
    stamps = sorted(int(t) for t in t0 + rng.uniform(0.0, 2e9, 60))
    topics = [('/a', '/b')[int(k)] for k in rng.integers(0, 2, len(stamps))]
    expected = [(topic, serialize_message(String(data=f'{topic} {k}')), t)
                for k, (topic, t) in enumerate(zip(topics, stamps))]
    shuffled = [expected[i] for i in rng.permutation(len(expected))]
    _write_bag(tmp_path / 'bag', [(topic, 'std_msgs/msg/String', data, t)
                                  for topic, data, t in shuffled])
    clock = _VirtualTime()
    monkeypatch.setattr(player_module, 'time', clock)
    published, ticks, events = [], [], []
    monkeypatch.setattr(runtime, 'publish_reliably', lambda publisher, data, timeout: (
        published.append((publisher.topic_name, data, clock.now)), events.append('message')))
    monkeypatch.setattr(player_module.Player, '_publish_clock', lambda self, t_ns: (
        ticks.append((t_ns, clock.now)), events.append(t_ns)))
    node = _FakeNode()
    played = player_module.Player(node, tmp_path / 'bag',
                                  PlayerConfig(rate=rate, clock_rate_hz=50.0))
    start = clock.now
    assert played.play() == len(expected)
    played.close()
    assert [(topic, data) for topic, data, _ in published] == [
        (topic, data) for topic, data, _ in expected]
    due = [start + ((t - stamps[0]) / 1e9 / rate if rate else 0.0) for t in stamps]
    np.testing.assert_allclose([when for *_, when in published], due, rtol=0, atol=1e-6)
    values = [t for t, _ in ticks]
    assert values == sorted(values) and stamps[0] <= values[0] and values[-1] <= stamps[-1]
    # A tick never announces a bag time later than the next message to be published.
    next_message = iter(stamps)
    pending = next(next_message)
    for event in events:
        if event == 'message':
            pending = next(next_message, None)
        else:
            assert pending is not None and event <= pending
    if rate:
        # Every 20 ms of bag time gets its tick: about 50 per bag second, none skipped.
        assert np.max(np.diff(values)) <= 20e6 + 1e3
        assert abs(len(ticks) - (stamps[-1] - stamps[0]) / 20e6) <= 2
    else:
        # As fast as possible: one tick per message that starts a new 20 ms of bag time.
        assert len(ticks) <= len(stamps)


def test_playback_offsets_and_config():
    offsets = playback_offsets_s([10, 10 + 2_000_000_000, 10 + 3_000_000_000], 2.0)
    assert offsets == [0.0, 1.0, 1.5]
    assert playback_offsets_s([5, 7], 0.0) == [0.0, 0.0]
    assert playback_offsets_s([], 1.0) == []
    with pytest.raises(ValueError, match='rate'):
        PlayerConfig(rate=-1.0)
