# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The interface packages (``interfaces/``): built into the venv, and readable by every tool.

``aeroassist_msgs`` (and ``tf2_msgs`` where the environment lacks it) are built by ``make
setup`` (``interfaces/build.py``). The generated types must round-trip through rclpy's
serialization, and a bag holding them must be read by ``mcap_ros2`` and ``rosbags`` from the
definitions stored in the bag alone; ``tf2_msgs/msg/TFMessage`` must carry upstream's type hash
(so it interoperates with real ROS nodes). The build script's work-around of the wheels' CMake
export files is checked on a synthetic file.
"""

import importlib.util
import math
from pathlib import Path
import sys

from aeroassist_ros.bags.definitions import message_definition, type_hash
from aeroassist_ros.bags.reader import BagReader
from aeroassist_ros.bags.writer import BagWriter
from aeroassist_ros.ros.messages import message_class
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import pytest
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import get_types_from_msg, get_typestore, Stores

#: Distribution-dependent (generated for each ROS 2 distribution): run on Kilted too.
pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[1]
INTERFACES = ROOT / 'interfaces'
#: The type hash of ``tf2_msgs/msg/TFMessage`` in ROS 2 Jazzy and Kilted (REP-2011 RIHS01).
TF_MESSAGE_HASH = 'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087'
MESSAGES = ('VehicleState', 'VehicleControls', 'FlightOutputs', 'GuidanceCommands',
            'PlanSummary')


def _build_module():
    spec = importlib.util.spec_from_file_location('interfaces_build', INTERFACES / 'build.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _filled(msg_type, seed):
    """Return a message with every primitive field set to a distinct value (seed-dependent)."""
    msg = msg_type()
    for k, (name, kind) in enumerate(msg.get_fields_and_field_types().items()):
        value = seed + k
        if kind == 'double':
            setattr(msg, name, value + 0.25 + math.pi * 1e-9)
        elif kind in ('uint8', 'uint32', 'uint64'):
            setattr(msg, name, (value % 2) if name == 'thrust_mode' else value)
        elif kind == 'boolean':
            setattr(msg, name, bool(value % 2))
        elif kind == 'string':
            setattr(msg, name, f'text {value}')
        elif kind == 'sequence<string>':
            setattr(msg, name, [f'speed{value}', 'altitude'])
        elif kind == 'sequence<double>':
            setattr(msg, name, [value * 0.5, -value * 1.5])
        elif kind == 'std_msgs/Header':
            msg.header.stamp.sec, msg.header.stamp.nanosec = value, 123456789
            msg.header.frame_id = 'earth'
    return msg


def _plain(msg, like):
    """Any reader's message -> nested tuples, field by field of the rclpy message ``like``."""
    if hasattr(like, 'get_fields_and_field_types'):
        return tuple((name, _plain(getattr(msg, name), getattr(like, name)))
                     for name in like.get_fields_and_field_types())
    if isinstance(like, (list, tuple)) and like and hasattr(like[0], 'get_fields_and_field_types'):
        return tuple(_plain(m, l) for m, l in zip(msg, like, strict=True))
    if isinstance(like, (list, tuple)) or type(like).__name__ in ('array', 'ndarray'):
        return tuple(v.item() if hasattr(v, 'item') else v for v in msg)
    return msg.item() if hasattr(msg, 'item') else msg


def test_the_packages_are_installed_in_the_environment():
    for package in ('aeroassist_msgs', 'tf2_msgs'):
        index = Path(sys.prefix) / 'share' / 'ament_index' / 'resource_index' / 'packages'
        assert (index / package).is_file() or importlib.util.find_spec(package), package
    for name in MESSAGES:
        assert message_class(f'aeroassist_msgs/msg/{name}').__name__ == name
    from aeroassist_msgs.action import PlanPlaneChange
    assert {'delta_i_final', 'vehicle', 'intervals', 'max_iterations', 'starts',
            'heat_rate_limit', 'wall_temperature_limit'} <= set(
                PlanPlaneChange.Goal.get_fields_and_field_types())
    assert {'iteration', 'objective', 'constraint_violation'} <= set(
        PlanPlaneChange.Feedback.get_fields_and_field_types())
    assert PlanPlaneChange.Result.get_fields_and_field_types()['profile'] == \
        'trajectory_msgs/JointTrajectory'


def test_tf_message_has_the_upstream_type_hash():
    """The TFMessage built from its definition is the very type of ROS 2's tf2_msgs."""
    assert type_hash('tf2_msgs/msg/TFMessage') == TF_MESSAGE_HASH
    encoding, text = message_definition('tf2_msgs/msg/TFMessage')
    assert encoding == 'ros2msg' and 'MSG: geometry_msgs/TransformStamped' in text


def test_every_message_field_has_a_comment_with_a_unit_or_meaning():
    """Named fields with units and frames in their comments: no field without a comment."""
    for path in sorted((INTERFACES / 'aeroassist_msgs').rglob('*.msg')) + sorted(
            (INTERFACES / 'aeroassist_msgs').rglob('*.action')):
        commented = False
        for line in path.read_text().splitlines():
            stripped = line.strip()
            if not stripped or stripped == '---':
                commented = False
                continue
            if stripped.startswith('#'):
                commented = True
                continue
            assert commented, f'{path.name}: field {stripped!r} has no comment above it'


@pytest.mark.parametrize('name', MESSAGES)
def test_generated_types_round_trip_through_rclpy(name):
    msg_type = message_class(f'aeroassist_msgs/msg/{name}')
    msg = _filled(msg_type, 3)
    assert deserialize_message(serialize_message(msg), msg_type) == msg


def test_generated_types_round_trip_through_a_bag_read_by_mcap_ros2_and_rosbags(tmp_path):
    """The bag stores the definitions; mcap_ros2 and rosbags decode from them alone."""
    bag = tmp_path / 'bag'
    sent = {f'/{name}': [_filled(message_class(f'aeroassist_msgs/msg/{name}'), seed)
                         for seed in (1, 40)] for name in MESSAGES}
    from tf2_msgs.msg import TFMessage
    from geometry_msgs.msg import TransformStamped
    transform = TransformStamped()
    transform.header.frame_id, transform.child_frame_id = 'earth', 'base_link'
    transform.transform.translation.x = 6.55e6
    transform.transform.rotation.w = 1.0
    sent['/tf'] = [TFMessage(transforms=[transform])]
    with BagWriter(bag) as writer:
        for topic, messages in sent.items():
            type_name = ('tf2_msgs/msg/TFMessage' if topic == '/tf'
                         else f'aeroassist_msgs/msg/{topic[1:]}')
            channel = writer.add_topic(topic, type_name, [QoSProfile(depth=10)])
            for k, msg in enumerate(messages):
                writer.write(channel, serialize_message(msg), 10 + k, 10 + k, k)
    expected = {topic: [_plain(m, m) for m in messages] for topic, messages in sent.items()}

    with open(bag / 'bag_0.mcap', 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        got = {topic: [] for topic in sent}
        for _schema, channel, _message, decoded in reader.iter_decoded_messages():
            got[channel.topic].append(
                _plain(decoded, sent[channel.topic][len(got[channel.topic])]))
    assert got == expected

    store = get_typestore(Stores.EMPTY)
    with RosbagsReader(bag) as reader:
        types = {}
        for connection in reader.connections:
            types.update(get_types_from_msg(connection.msgdef.data, connection.msgtype))
        store.register(types)
        got = {topic: [] for topic in sent}
        for connection, _timestamp, raw in reader.messages():
            got[connection.topic].append(_plain(store.deserialize_cdr(
                raw, connection.msgtype), sent[connection.topic][len(got[connection.topic])]))
    assert got == expected

    with BagReader(bag) as reader:
        hashes = {info.name: info.type_hash for info in reader.topics.values()}
    assert hashes['/tf'] == TF_MESSAGE_HASH
    assert all(h.startswith('RIHS01_') for h in hashes.values())


def test_build_script_points_the_export_files_at_this_interpreter(tmp_path):
    """Defect 2 of the wheels: the builder's include paths are replaced, idempotently."""
    build = _build_module()
    python_include, numpy_include = build.python_include_dirs()
    cmake = tmp_path / 'share' / 'pkg' / 'cmake'
    cmake.mkdir(parents=True)
    export = cmake / 'export_pkg__rosidl_generator_pyExport.cmake'
    export.write_text(
        'set_target_properties(pkg::pkg__rosidl_generator_py PROPERTIES\n'
        '  INTERFACE_INCLUDE_DIRECTORIES "/opt/python/cp312-cp312/include/python3.12;'
        '/opt/python/cp312-cp312/lib/python3.12/site-packages/numpy/_core/include;'
        '${_IMPORT_PREFIX}/include/pkg"\n)\n')
    assert build.fix_export_files(tmp_path) == 1
    text = export.read_text()
    assert f'"{python_include};{numpy_include};${{_IMPORT_PREFIX}}/include/pkg"' in text
    assert '/opt/python' not in text
    assert build.fix_export_files(tmp_path) == 0
    for path in Path(sys.prefix).glob(build._EXPORT_GLOB):
        assert '/opt/python/' not in path.read_text(), path


def test_build_script_uses_a_tf2_msgs_of_the_environment_and_skips_up_to_date(tmp_path):
    """tf2_msgs is built only where missing; a package built from unchanged sources is kept."""
    build = _build_module()
    system = tmp_path / 'opt' / 'ros'
    (system / 'share' / 'ament_index' / 'resource_index' / 'packages').mkdir(parents=True)
    (system / 'share' / 'ament_index' / 'resource_index' / 'packages' / 'tf2_msgs').touch()
    prefix = tmp_path / 'venv'
    assert build.installed_elsewhere('tf2_msgs', prefix) is None
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv('AMENT_PREFIX_PATH', str(system))
        assert build.installed_elsewhere('tf2_msgs', prefix) == system
    installed = Path(sys.prefix) / 'share' / 'aeroassist_msgs' / build.HASH_FILE
    assert installed.read_text().strip() == build.source_hash(INTERFACES / 'aeroassist_msgs')
    assert build.build_all(Path(sys.prefix), 1, quiet=True)['aeroassist_msgs'] == 'up to date'
