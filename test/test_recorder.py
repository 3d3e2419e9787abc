# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The MCAP recorder: rosbag2 layout, four independent readers, stop signals, crash recovery.

Real nodes in separate processes: the demo talker publishes a known sequence
(:func:`aeroassist_ros.ros.nodes.demo.talker_messages`) and the recorder records it in another
process; the bag is then read back with ``mcap`` + ``mcap_ros2``, ``rosbags``, our analysis
reader and ``rclpy.serialization``, and compared with what was published.
"""

import errno
import json
import os
from pathlib import Path
import signal
import sys

from aeroassist_ros.bags import writer as bag_writer
from aeroassist_ros.bags.definitions import message_definition
from aeroassist_ros.bags.reader import BagReader
from aeroassist_ros.bags.writer import BagWriter, repair_bag
from aeroassist_ros.ros.messages import message_class
from aeroassist_ros.ros.nodes import recorder as rec
from aeroassist_ros.ros.nodes.demo import talker_messages, TALKER_TOPICS
from mcap.exceptions import EndOfFile
from mcap.reader import make_reader
from mcap.records import Message
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
import pytest
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from std_msgs.msg import String
import yaml

pytestmark = pytest.mark.ros
SHARE = Path(sys.prefix) / 'share'
RECORDER = 'aeroassist_ros.ros.nodes.recorder'
TALKER = 'aeroassist_ros.ros.nodes.demo'


def _floats(values):
    return [float(v) for v in values]


def fields(topic, msg):
    """Extract comparable content from any reader's representation (same field names)."""
    if topic == '/clock':
        return (msg.clock.sec, msg.clock.nanosec)
    if topic == '/chatter':
        return msg.data
    stamp = (msg.header.stamp.sec, msg.header.stamp.nanosec, msg.header.frame_id)
    if topic == '/state/odometry':
        p, q, tw = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist
        return stamp + (msg.child_frame_id, p.x, p.y, p.z, q.x, q.y, q.z, q.w, tw.linear.x,
                        tw.linear.y, tw.linear.z, tw.angular.x, tw.angular.y, tw.angular.z,
                        tuple(_floats(msg.pose.covariance)))
    if topic == '/state/navsat':
        return stamp + (msg.status.status, msg.latitude, msg.longitude, msg.altitude,
                        msg.position_covariance_type)
    if topic == '/controls':
        return stamp + (tuple(msg.name), tuple(_floats(msg.position)),
                        tuple(_floats(msg.velocity)))
    if topic == '/guidance/profile':
        return stamp + (tuple(msg.joint_names), tuple(
            (tuple(_floats(p.positions)), tuple(_floats(p.velocities)), p.time_from_start.sec,
             p.time_from_start.nanosec) for p in msg.points))
    if topic == '/guidance/path':
        return stamp + tuple((p.header.stamp.sec, p.pose.position.x, p.pose.position.y,
                              p.pose.orientation.w) for p in msg.poses)
    raise KeyError(topic)


def expected_by_topic(count):
    out = {topic: [] for topic in TALKER_TOPICS}
    for topic, msg in talker_messages(count):
        out[topic].append(msg)
    return out


def record_talker(node_processes, tmp_path, count, *recorder_args, talker_args=()):
    """Record the talker with the recorder (both real processes); returns the bag directory."""
    bag = tmp_path / 'bag'
    recorder = node_processes.start(RECORDER, '-o', str(bag), *recorder_args, name='recorder')
    talker = node_processes.start(TALKER, 'talker', '--count', str(count), *talker_args,
                                  name='talker')
    assert talker.wait(60) == 0, talker.output()
    assert recorder.stop() == 0, recorder.output()
    return bag


def test_bag_reads_back_identically_with_four_readers(node_processes, tmp_path):
    count = 200
    bag = record_talker(node_processes, tmp_path, count, '--all', '--custom', 'scenario=demo')
    expected = expected_by_topic(count)
    names = {'/guidance/profile', '/guidance/path', '/clock', '/state/odometry',
             '/state/navsat', '/controls', '/chatter'}
    assert sorted(p.name for p in bag.iterdir()) == ['bag_0.mcap', 'metadata.yaml']

    # 1. Our reader (mcap + mcap_ros2), and rclpy.serialization on the raw bytes.
    with BagReader(bag) as reader:
        assert reader.complete and reader.profile == 'ros2'
        topics = reader.topics
        assert names <= set(topics)
        ours = {t: list(reader.messages([t])) for t in names}
        records = reader.metadata_records('rosbag2')
    for topic in names:
        msgs = ours[topic]
        want = expected[topic]
        assert len(msgs) == len(want), topic
        cls = message_class(TALKER_TOPICS[topic][0])
        for got, exp in zip(msgs, want):
            assert fields(topic, got.message) == fields(topic, exp)
            assert fields(topic, deserialize_message(got.data, cls)) == fields(topic, exp)
            assert 0 < got.publish_time_ns <= got.log_time_ns
        assert [m.sequence for m in msgs] == list(range(1, len(msgs) + 1))  # none lost
        info = topics[topic]
        assert (info.type_name, info.message_count) == (TALKER_TOPICS[topic][0], len(want))
        assert (info.message_encoding, info.schema_encoding) == ('cdr', 'ros2msg')
        hash_file = SHARE.joinpath(*info.type_name.split('/')).with_suffix('.json')
        hashes = json.loads(hash_file.read_text())['type_hashes']
        assert info.type_hash == hashes[0]['hash_string'] and info.type_hash.startswith('RIHS01_')
        (offered,) = info.offered_qos_profiles
        assert offered['reliability'] == 'reliable'
        assert offered['durability'] == ('transient_local' if TALKER_TOPICS[topic][1]
                                         else 'volatile')
        assert offered['deadline'] == {'sec': 9223372036, 'nsec': 854775807}

    # 2. The mcap library with the mcap_ros2 decoder factory, in log-time order.
    with open(bag / 'bag_0.mcap', 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == 'ros2'
        by_topic = {t: [] for t in names}
        times = []
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            times.append(message.log_time)
            if channel.topic in names:
                by_topic[channel.topic].append(fields(channel.topic, decoded))
        assert times == sorted(times)
    for topic in names:
        assert by_topic[topic] == [fields(topic, m) for m in expected[topic]], topic

    # 3. rosbags, from metadata.yaml and the definitions stored in the bag.
    store = get_typestore(Stores.EMPTY)
    with RosbagsReader(bag) as reader:
        types = {}
        for connection in reader.connections:
            types.update(get_types_from_msg(connection.msgdef.data, connection.msgtype))
        store.register(types)
        got = {t: [] for t in names}
        stamps = {t: [] for t in names}
        for connection, timestamp, raw in reader.messages():
            if connection.topic in names:
                got[connection.topic].append(
                    fields(connection.topic, store.deserialize_cdr(raw, connection.msgtype)))
                stamps[connection.topic].append(timestamp)
        assert reader.message_count == sum(i.message_count for i in topics.values())
    for topic in names:
        assert got[topic] == [fields(topic, m) for m in expected[topic]], topic
        assert stamps[topic] == [m.log_time_ns for m in ours[topic]]

    # metadata.yaml (rosbag2 version 9) and the final rosbag2 metadata record agree.
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert meta['version'] == 9 and meta['storage_identifier'] == 'mcap'
    assert meta['relative_file_paths'] == ['bag_0.mcap']
    assert meta['custom_data'] == {'scenario': 'demo'}
    all_times = [m.log_time_ns for msgs in ours.values() for m in msgs]
    assert meta['message_count'] == sum(i.message_count for i in topics.values())
    assert meta['starting_time']['nanoseconds_since_epoch'] <= min(all_times)
    assert meta['files'][0]['message_count'] == meta['message_count']
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in meta['topics_with_message_count']}
    assert all(counts[t] == len(expected[t]) for t in names)
    assert len(records) == 2  # provisional (at open) and final (at close), as rosbag2
    assert yaml.safe_load(records[0]['serialized_metadata'])['message_count'] == 0
    assert yaml.safe_load(records[-1]['serialized_metadata']) == meta


def test_sigterm_closes_the_bag_and_a_topic_list_selects_topics(
        node_processes, tmp_path, wait_for):
    bag = tmp_path / 'bag'
    recorder = node_processes.start(RECORDER, '-o', str(bag), '/chatter', 'clock',
                                    name='recorder')
    talker = node_processes.start(TALKER, 'talker', '--count', '50', '--linger', '--wait-on',
                                  '/chatter', '/clock', name='talker')
    wait_for(lambda: 'talker: published' in talker.output() or not talker.alive, 60,
             talker.output)
    assert 'talker: published' in talker.output(), talker.output()
    assert recorder.stop(signum=signal.SIGTERM) == 0, recorder.output()
    with BagReader(bag) as reader:
        assert reader.complete
        assert set(reader.topics) == {'/chatter', '/clock'}
        assert [m.message.data for m in reader.messages(['/chatter'])] == [
            f'step {k} \u03b1=0.3' for k in range(50)]
        assert reader.topics['/clock'].message_count == 50


def test_sigkill_leaves_the_completed_chunks_readable(node_processes, tmp_path, wait_for):
    bag = tmp_path / 'bag'
    recorder = node_processes.start(RECORDER, '-o', str(bag), '/chatter', '--ros-args', '-p',
                                    'flush_period_s:=0.2', '-p', 'chunk_size_bytes:=2048',
                                    name='recorder')
    talker = node_processes.start(TALKER, 'talker', '--count', '5000', '--rate', '400',
                                  '--wait-on', '/chatter', name='talker')

    def recorded():
        meta = yaml.safe_load((bag / 'metadata.yaml').read_text()) if (
            bag / 'metadata.yaml').is_file() else None
        return meta and meta['rosbag2_bagfile_information']['message_count'] >= 300

    wait_for(recorded, 60, lambda: recorder.output() + talker.output())
    recorder.kill()
    talker.kill()
    mcap_file = bag / 'bag_0.mcap'
    expected = [f'step {k} \u03b1=0.3' for k in range(5000)]

    # The mcap library's stream reader reads every record up to the end of the killed file.
    streamed = []
    with open(mcap_file, 'rb') as f:
        with pytest.raises(EndOfFile):
            for record in StreamReader(f).records:
                if isinstance(record, Message):
                    streamed.append(deserialize_message(record.data, String).data)
    assert len(streamed) >= 300
    assert streamed == expected[:len(streamed)]

    with BagReader(bag) as reader:
        assert not reader.complete
        assert [m.message.data for m in reader.messages()] == streamed
    meta = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert 300 <= meta['message_count'] <= len(streamed)

    # A file cut inside a record: every complete record before the cut is still read.
    cut = tmp_path / 'cut.mcap'
    data = mcap_file.read_bytes()
    cut.write_bytes(data[:len(data) - 700])
    with BagReader(cut) as reader:
        partial = [m.message.data for m in reader.messages()]
    assert 0 < len(partial) <= len(streamed) and partial == expected[:len(partial)]

    # repair_bag writes a complete copy that rosbags reads.
    repaired = repair_bag(bag, tmp_path / 'repaired')
    assert repaired.message_count == len(streamed)
    with RosbagsReader(tmp_path / 'repaired') as reader:
        assert reader.message_count == len(streamed)


def test_bag_writer_closes_the_bag_on_an_exception(tmp_path):
    bag = tmp_path / 'crash'
    with pytest.raises(RuntimeError, match='boom'):
        with BagWriter(bag) as writer:
            channel = writer.add_topic('/chatter', 'std_msgs/msg/String',
                                       [QoSProfile(depth=10)])
            for k in range(3):
                writer.write(channel, serialize_message(String(data=f'm{k}')), 10 + k, 5 + k, k)
            raise RuntimeError('boom')
    with BagReader(bag) as reader:
        assert reader.complete
        assert [(m.message.data, m.log_time_ns, m.publish_time_ns) for m in reader.messages()] \
            == [('m0', 10, 5), ('m1', 11, 6), ('m2', 12, 7)]
    with RosbagsReader(bag) as reader:
        assert reader.message_count == 3 and reader.duration == 3
    with pytest.raises(FileExistsError, match='already exists'):
        BagWriter(bag)


class _SmallDisk:
    """A raw file on a disk with ``room`` bytes left: partial writes, then ENOSPC."""

    def __init__(self, raw, room):
        self._raw, self.room = raw, room

    def write(self, view):
        if self.room <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        part = view[:self.room]
        written = self._raw.write(part)
        self.room -= written
        return written

    def __getattr__(self, name):
        return getattr(self._raw, name)


@pytest.mark.parametrize('room', [20_000, 'close'])
def test_a_full_disk_stops_the_bag_and_keeps_what_was_written(tmp_path, monkeypatch, room):
    """
    A full disk part-way through a chunk (or in the closing writes) stops the bag cleanly.

    One clear error, a bag cut back to its last whole record, every message of the chunks
    written before readable, in order, with counts in metadata.yaml that match the file.
    """
    bag = tmp_path / 'full'
    disks = []
    opened = bag_writer._UnbufferedFile.__init__

    def small_disk(self, path):
        opened(self, path)
        self._raw = _SmallDisk(self._raw, 10**9 if room == 'close' else room)
        disks.append(self._raw)
    monkeypatch.setattr(bag_writer._UnbufferedFile, '__init__', small_disk)
    writer = BagWriter(bag, rec.RecorderConfig(chunk_size_bytes=4096))
    channel = writer.add_topic('/chatter', 'std_msgs/msg/String', [QoSProfile(depth=10)])
    sent = [serialize_message(String(data=f'message {k:05d} ' + 'x' * 100)) for k in range(600)]
    error = None
    if room == 'close':
        for k, data in enumerate(sent):
            writer.write(channel, data, 1000 + k, 1000 + k, k)
        disks[0].room = 3000  # the last chunk fits, the summary and footer do not
        with pytest.raises(bag_writer.BagWriteError) as caught:
            writer.close()
        error = caught.value
    else:
        with pytest.raises(bag_writer.BagWriteError) as caught:
            for k, data in enumerate(sent):
                writer.write(channel, data, 1000 + k, 1000 + k, k)
        error = caught.value
        with pytest.raises(bag_writer.BagWriteError):  # stopped: nothing more goes to the file
            writer.write(channel, sent[0], 5000, 5000, 0)
        writer.close()  # closes what there is; the refusal was already reported
    assert error.errno == errno.ENOSPC
    kept = writer.message_count
    assert str(error.strerror) == (f'{writer.mcap_path}: No space left on device: recording '
                                   f'stopped; the {kept} messages written before are readable '
                                   f'({error.strerror.split("(")[-1]}')
    assert (kept == len(sent)) if room == 'close' else (0 < kept < len(sent))
    with BagReader(bag) as reader:
        assert not reader.complete
        got = [(m.data, m.log_time_ns) for m in reader.messages(decode=False)]
    assert got == [(data, 1000 + k) for k, data in enumerate(sent[:kept])]
    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['message_count'] == kept
    assert metadata['topics_with_message_count'][0]['message_count'] == kept


def test_message_definition_is_laid_out_as_rosbag2_does():
    text = {name: (SHARE / f'{name}.msg').read_text() for name in (
        'sensor_msgs/msg/JointState', 'std_msgs/msg/Header', 'builtin_interfaces/msg/Time')}
    separator = '=' * 80 + '\n'
    assert message_definition('sensor_msgs/msg/JointState') == ('ros2msg', (
        text['sensor_msgs/msg/JointState'] + '\n' + separator + 'MSG: std_msgs/Header\n'
        + text['std_msgs/msg/Header'] + '\n' + separator + 'MSG: builtin_interfaces/Time\n'
        + text['builtin_interfaces/msg/Time']))
    assert message_definition('std_msgs/msg/String') == (
        'ros2msg', (SHARE / 'std_msgs/msg/String.msg').read_text())
    encoding, odometry = message_definition('nav_msgs/msg/Odometry')
    headers = [line for line in odometry.splitlines() if line.startswith('MSG: ')]
    # Depth first in sorted order, each type once; same-package names get the package prefix.
    assert headers == ['MSG: geometry_msgs/PoseWithCovariance', 'MSG: geometry_msgs/Pose',
                       'MSG: geometry_msgs/Point', 'MSG: geometry_msgs/Quaternion',
                       'MSG: geometry_msgs/TwistWithCovariance', 'MSG: geometry_msgs/Twist',
                       'MSG: geometry_msgs/Vector3', 'MSG: std_msgs/Header',
                       'MSG: builtin_interfaces/Time']
    assert message_definition('no_such_msgs/msg/Nothing') == ('unknown', '')


def test_offered_qos_yaml_is_rosbag2s():
    profile = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL,
                         deadline=Duration(seconds=1, nanoseconds=500_000_000))
    assert bag_writer.offered_qos_yaml([profile]) == '\n'.join([
        '- history: keep_last', '  depth: 10', '  reliability: reliable',
        '  durability: transient_local', '  deadline:', '    sec: 1', '    nsec: 500000000',
        '  lifespan:', '    sec: 0', '    nsec: 0', '  liveliness: system_default',
        '  liveliness_lease_duration:', '    sec: 0', '    nsec: 0',
        '  avoid_ros_namespace_conventions: false'])
    assert yaml.safe_load(bag_writer.dump_yaml({'a': '', 'b': [], 'c': {}, 'd': 'true',
                                                'e': [1, 2],
                                                'f': [{'g': 1, 'h': {'i': 'x y'}}]})) == {
        'a': '', 'b': [], 'c': None, 'd': 'true', 'e': [1, 2], 'f': [{'g': 1, 'h': {'i': 'x y'}}]}


def test_sim_time_source_reads_the_clock_message():
    # The recorder reads stamps with convert.stamp_of_cdr.
    from aeroassist_ros.ros.convert import clock_from_seconds, stamp_of_cdr
    assert stamp_of_cdr(serialize_message(clock_from_seconds(12.5))) == 12_500_000_000
    assert stamp_of_cdr(serialize_message(clock_from_seconds(-0.25))) == -250_000_000


def test_sim_time_source_logs_messages_at_the_latest_clock(node_processes, tmp_path):
    bag = record_talker(node_processes, tmp_path, 50, '/chatter', '/clock', '--ros-args', '-p',
                        'time_source:=sim', talker_args=('--wait-on', '/chatter', '/clock'))
    step_ns = 10_000_000  # the talker's sim-time step
    with BagReader(bag) as reader:
        clocks = [m.message.clock.sec * 10**9 + m.message.clock.nanosec
                  for m in reader.messages(['/clock'])]
        chatter = [m.log_time_ns for m in reader.messages(['/chatter'])]
        clock_logs = [m.log_time_ns for m in reader.messages(['/clock'])]
    assert clocks == [k * step_ns for k in range(50)]
    assert clock_logs == clocks  # a /clock message is logged at its own time
    # Every other message is logged at a sim time the clock has reached, in order.
    assert chatter == sorted(chatter) and set(chatter) <= set(clocks) | {0}


def test_recorder_rejects_a_bad_parameter_naming_it(node_processes, tmp_path):
    recorder = node_processes.start(RECORDER, '-a', '-o', str(tmp_path / 'bag'), '--ros-args',
                                    '-p', 'flush_period_s:=0.0', name='recorder')
    assert recorder.wait(30) == 1
    assert 'flush_period_s out of range' in recorder.output()  # the declared range


def test_config_rejects_bad_values():
    with pytest.raises(ValueError, match='flush_period_s'):
        rec.RecorderConfig(flush_period_s=0.0)
    with pytest.raises(ValueError, match='compression'):
        rec.RecorderConfig(compression='bz2')
    assert rec.RecorderConfig().chunk_size_bytes == 768 * 1024  # mcap C++ / rosbag2 default
