# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
MCAP recorder: a library (:class:`BagWriter`, :class:`Recorder`) and the ``recorder`` node.

Bags are written the way rosbag2's MCAP storage plugin writes them (rosbag2_storage_mcap,
rosbag2_cpp ``SequentialWriter`` and ``LocalMessageDefinitionSource``), so ``ros2 bag``,
Foxglove, PlotJuggler, ``rosbags`` and the ``mcap`` library read them:

- a bag directory ``<name>/`` holding ``<name>_0.mcap`` and ``metadata.yaml``
  (``rosbag2_bagfile_information``, version 9);
- MCAP profile ``ros2``; one schema per type, encoding ``ros2msg``, whose text is the type's
  ``.msg`` file followed by each dependency's, depth first in sorted order, each introduced by
  a line of 80 ``=`` and ``MSG: <pkg>/<Type>`` (:func:`message_definition`);
- channels with message encoding ``cdr`` and metadata ``offered_qos_profiles`` (the publishers'
  QoS as rosbag2's YAML, :func:`offered_qos_yaml`) and ``topic_type_hash`` (RIHS01, from
  ``share/<pkg>/msg/<Type>.json``);
- messages with log time = reception time and publish time = source time, integer ns;
- a metadata record ``rosbag2`` whose ``serialized_metadata`` is the bag metadata as YAML, once
  when the bag opens and once when it closes.

Departures, on purpose: chunk CRCs are written (rosbag2 disables them; they let a reader check
a chunk of a crashed file), and the message ``sequence`` is the publisher's sequence number
(rosbag2 writes 0), so a gap shows a lost message.

A bag being written stays readable whatever happens: it is closed on SIGINT, SIGTERM and on any
exception; chunks go to the file as soon as they are complete, and at least every
``flush_period_s`` the current chunk is finished and ``metadata.yaml`` rewritten, so after a
SIGKILL every message older than that is in the file (read it with
:class:`aeroassist_ros.bags.reader.BagReader`, or :func:`repair_bag` to close a copy).

A write the system refuses (a full disk, a quota, an I/O error) stops the bag: the file is cut
back to the last whole record (so every chunk written before stays readable), nothing more is
written to it, ``metadata.yaml`` gives the counts of what the file holds (written into the 64 KiB
that ``.space-reserve`` kept free in the bag directory while recording), and
:class:`BagWriteError` says so in one line (the recorder then exits with status 1).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable, Mapping, Sequence
import dataclasses
import datetime
import importlib
import json
import os
from pathlib import Path
import re
import sys
import time
from typing import Any

from mcap.writer import CompressionType, Writer
import yaml

from ... import __version__
from ...core.config.params import Config, param

__all__ = ['RecorderConfig', 'BagWriter', 'BagWriteError', 'Recorder', 'TopicRecord',
           'message_definition', 'type_hash', 'qos_profile_dict', 'offered_qos_yaml', 'dump_yaml',
           'repair_bag', 'main']

#: rosbag2 metadata version written (rosbag2_storage BagMetadata, Jazzy to Rolling).
METADATA_VERSION = 9
#: Separator rosbag2 puts before each dependency of a message definition.
DEFINITION_SEPARATOR = '=' * 80 + '\n'
#: ``starting_time`` of a bag without messages (rosbag2 starts from nanoseconds::max()).
NO_START_NS = 2**63 - 1
#: Duration fields of an "infinite" QoS policy, as rmw reports RMW_DURATION_INFINITE.
_INFINITE_NS = 2**63 - 1

_PRIMITIVES = frozenset({'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16',
                         'uint16', 'int32', 'uint32', 'int64', 'uint64', 'string'})
# rosbag2's MSG_FIELD_TYPE_REGEX and IDL_FIELD_TYPE_REGEX (local_message_definition_source.cpp).
_MSG_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_IDL_INCLUDE = re.compile(r'(?:^|\n)#include\s+(?:"|<)([a-zA-Z0-9_/]+)\.idl(?:"|>)')
_ROS_NAME = r'[a-zA-Z][a-zA-Z0-9_]*'
_TYPE_NAME = re.compile(rf'^({_ROS_NAME})/(?:({_ROS_NAME})/)?({_ROS_NAME})$')
_MAX_DEFINITION_DEPTH = 50


@dataclasses.dataclass(frozen=True)
class RecorderConfig(Config):
    """Tunable values of the recorder (ROS parameters of the ``recorder`` node)."""

    KIND = 'recorder configuration'

    chunk_size_bytes: int = param(
        786_432, unit='B', minimum=1024, maximum=2**31,
        description='Size at which an MCAP chunk is finished and written (rosbag2: 768 KiB)')
    flush_period_s: float = param(
        1.0, unit='s', minimum=0.01, maximum=3600.0,
        description='Longest time a recorded message waits in memory before reaching the file '
                    '(the current chunk is finished and metadata.yaml rewritten)')
    compression: str = param('none', unit='', choices=('none', 'zstd', 'lz4'),
                             description='Chunk compression (rosbag2 default: none)')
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


# -- message definitions, type hashes, QoS -------------------------------------------------------

def _split_type(type_name: str) -> tuple[str, str, str]:
    match = _TYPE_NAME.match(type_name)
    if match is None:
        raise ValueError(f'invalid ROS type name {type_name!r} (expected pkg/msg/Type)')
    package, namespace, name = match.groups()
    return package, namespace or 'msg', name


def _share_dir(package: str) -> Path:
    from ament_index_python.packages import get_package_share_directory
    return Path(get_package_share_directory(package))


def _interface_file(type_name: str, suffix: str) -> Path:
    package, namespace, name = _split_type(type_name)
    return _share_dir(package) / namespace / f'{name}{suffix}'


def message_definition(type_name: str) -> tuple[str, str]:
    """
    Return ``(encoding, text)`` of a type's full definition, exactly as rosbag2 stores it.

    The ``.msg`` file of the type under ``share/<pkg>/msg/`` (found through the ament index,
    i.e. ``AMENT_PREFIX_PATH``), then for each dependency not yet written, depth first in sorted
    order: a newline, 80 ``=``, ``MSG: <dependency as written>`` and its text. Without a ``.msg``
    file the ``.idl`` files are used (encoding ``ros2idl``); a type that cannot be found gives
    ``('unknown', '')``, as in rosbag2.
    """
    seen: set[str] = set()
    texts: dict[str, str] = {}

    def load(name: str, suffix: str) -> str:
        key = name + suffix
        if key not in texts:
            path = _interface_file(name, suffix)
            try:
                texts[key] = path.read_text(encoding='utf-8')
            except FileNotFoundError:
                raise LookupError(f'{path} not found') from None
        return texts[key]

    def dependencies(name: str, text: str, suffix: str) -> list[str]:
        if suffix == '.idl':
            return sorted(set(_IDL_INCLUDE.findall(text)))
        package = _split_type(name)[0]
        found = set()
        for field_type in _MSG_FIELD_TYPE.findall(text):
            if field_type in _PRIMITIVES:
                continue
            found.add(field_type if '/' in field_type else f'{package}/{field_type}')
        return sorted(found)

    def append(name: str, suffix: str, depth: int) -> str:
        if depth <= 0:
            raise RecursionError(f'message definition of {type_name} nests too deeply')
        text = load(name, suffix)
        result = text
        for dependency in dependencies(name, text, suffix):
            if dependency in seen:
                continue
            seen.add(dependency)
            label = 'MSG: ' if suffix == '.msg' else 'IDL: '
            result += '\n' + DEFINITION_SEPARATOR + label + dependency + '\n'
            result += append(dependency, suffix, depth - 1)
        return result

    try:
        return 'ros2msg', append(type_name, '.msg', _MAX_DEFINITION_DEPTH)
    except ValueError:  # a type name rosbag2 would not understand either
        return 'unknown', ''
    except LookupError:  # no .msg file (or no package): rosbag2 falls back to .idl
        pass
    seen.clear()
    try:
        return 'ros2idl', (DEFINITION_SEPARATOR + 'IDL: ' + type_name + '\n'
                           + append(type_name, '.idl', _MAX_DEFINITION_DEPTH))
    except (LookupError, ValueError):
        return 'unknown', ''


def type_hash(type_name: str) -> str:
    """RIHS01 type hash of a type from its ``share/<pkg>/msg/<Type>.json`` ('' if unknown)."""
    try:
        data = json.loads(_interface_file(type_name, '.json').read_text(encoding='utf-8'))
    except (OSError, ValueError, LookupError):
        return ''
    for entry in data.get('type_hashes', []):
        if entry.get('type_name') == type_name:
            return str(entry.get('hash_string', ''))
    return ''


def _duration_dict(duration: Any) -> dict[str, int]:
    nanoseconds = getattr(duration, 'nanoseconds', duration)
    nanoseconds = _INFINITE_NS if nanoseconds is None else int(nanoseconds)
    return {'sec': nanoseconds // 1_000_000_000, 'nsec': nanoseconds % 1_000_000_000}


def _policy_name(policy: Any) -> str:
    name = getattr(policy, 'name', None)
    if name is None:
        return str(policy)
    return name.lower()


def qos_profile_dict(profile: Any) -> dict[str, Any]:
    """
    rosbag2's (version 9) description of an rclpy QoSProfile, as an ordered dict.

    Policies are named as rmw names them (``keep_last``, ``reliable``, ``transient_local``,
    ``automatic``, ``unknown`` ...), durations as ``{sec, nsec}`` (infinite:
    9223372036 s 854775807 ns, RMW_DURATION_INFINITE).
    """
    return {
        'history': _policy_name(profile.history),
        'depth': int(profile.depth),
        'reliability': _policy_name(profile.reliability),
        'durability': _policy_name(profile.durability),
        'deadline': _duration_dict(profile.deadline),
        'lifespan': _duration_dict(profile.lifespan),
        'liveliness': _policy_name(profile.liveliness),
        'liveliness_lease_duration': _duration_dict(profile.liveliness_lease_duration),
        'avoid_ros_namespace_conventions': bool(profile.avoid_ros_namespace_conventions),
    }


# -- YAML as rosbag2 (yaml-cpp) writes it ---------------------------------------------------------

_PLAIN = re.compile(r'[A-Za-z0-9_./\-]+')


def _scalar(value: Any) -> str:
    if value is None:
        return '~'
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    text = str(value)
    if _PLAIN.fullmatch(text) and yaml.safe_load(text) == text:
        return text
    return json.dumps(text)


def _emit(value: Any, column: int) -> list[str]:
    pad = ' ' * column
    lines: list[str] = []
    if isinstance(value, Mapping):
        for key, item in value.items():
            if isinstance(item, Mapping) and item:
                lines.append(f'{pad}{key}:')
                lines.extend(_emit(item, column + 2))
            elif isinstance(item, (list, tuple)) and item:
                lines.append(f'{pad}{key}:')
                lines.extend(_emit(item, column + 2))
            elif isinstance(item, (list, tuple)):
                lines.append(f'{pad}{key}: []')
            elif isinstance(item, Mapping):
                lines.append(f'{pad}{key}: ~')
            else:
                lines.append(f'{pad}{key}: {_scalar(item)}')
        return lines
    for item in value:
        if isinstance(item, (Mapping, list, tuple)) and item:
            inner = _emit(item, column + 2)
            lines.append(f'{pad}- {inner[0][column + 2:]}')
            lines.extend(inner[1:])
        else:
            lines.append(f'{pad}- {_scalar(item)}')
    return lines


def dump_yaml(value: Mapping[str, Any] | Sequence[Any]) -> str:
    """Block-style YAML of nested dicts/lists/scalars laid out as yaml-cpp (rosbag2) does it."""
    return '\n'.join(_emit(value, 0))


def offered_qos_yaml(profiles: Iterable[Any]) -> str:
    """Format the ``offered_qos_profiles`` channel metadata of rosbag2 (a YAML sequence)."""
    return dump_yaml([p if isinstance(p, Mapping) else qos_profile_dict(p) for p in profiles])


# -- the bag writer -------------------------------------------------------------------------------

class _UnbufferedFile:
    """
    Write-through file: every record the MCAP writer emits goes to the OS at once.

    A write that fails part-way is undone (the file is truncated back to where it started), so
    the file always ends on a whole record; :attr:`written` counts the bytes in the file.
    """

    def __init__(self, path: Path) -> None:
        self._raw = open(path, 'xb', buffering=0)
        self.written = 0

    def write(self, data: bytes) -> int:
        view = memoryview(data)
        try:
            while view:
                written = self._raw.write(view)
                view = view[written:]
        except OSError:
            self._raw.truncate(self.written)
            self._raw.seek(self.written)
            raise
        self.written += len(data)
        return len(data)

    def tell(self) -> int:
        return self._raw.tell()

    def flush(self) -> None:
        """Nothing is buffered here."""

    def fsync(self) -> None:
        os.fsync(self._raw.fileno())

    def close(self) -> None:
        self._raw.close()


@dataclasses.dataclass
class TopicRecord:
    """A topic of a bag being written, with its running statistics."""

    name: str
    type_name: str
    channel_id: int
    offered_qos_profiles: list[dict[str, Any]]
    type_hash: str
    message_count: int = 0


#: Bytes kept free in the bag directory while recording, for the final metadata.yaml.
_RESERVE_BYTES = 65536


class BagWriteError(OSError):
    """The system refused a write to the bag (full disk, quota, I/O error): the bag stopped."""


_COMPRESSION = {'none': CompressionType.NONE, 'zstd': CompressionType.ZSTD,
                'lz4': CompressionType.LZ4}


class BagWriter:
    """
    Writes one rosbag2-layout MCAP bag; close it (or use ``with``) to finish it.

    Parameters
    ----------
    bag_dir
        Directory to create (it must not exist, as with rosbag2); the file inside is
        ``<name>_0.mcap`` with ``<name>`` the directory's name.
    config
        Chunking, compression and flush period.
    custom_data
        String pairs stored as the metadata's ``custom_data`` (scenario, configuration ...).

    """

    def __init__(self, bag_dir: str | os.PathLike[str], config: RecorderConfig | None = None,
                 *, custom_data: Mapping[str, str] | None = None) -> None:
        self.config = config or RecorderConfig()
        self.bag_dir = Path(bag_dir)
        if self.bag_dir.exists():
            raise FileExistsError(f'bag directory {self.bag_dir} already exists; rosbag2 does not '
                                  'overwrite bags either')
        self.bag_dir.mkdir(parents=True)
        self.file_name = f'{self.bag_dir.name}_0.mcap'
        self.mcap_path = self.bag_dir / self.file_name
        self.custom_data = {str(k): str(v) for k, v in (custom_data or {}).items()}
        self.topics: dict[str, TopicRecord] = {}
        self._by_channel: dict[int, TopicRecord] = {}
        self._schemas: dict[str, int] = {}
        self.message_count = 0
        self.start_ns = NO_START_NS
        self.end_ns = 0
        self.closed = False
        #: The refused write that stopped the bag (None while it is healthy).
        self.failure: BagWriteError | None = None
        self._file = _UnbufferedFile(self.mcap_path)
        self._reserve = self.bag_dir / '.space-reserve'
        try:  # room kept for the last metadata.yaml should the disk fill up (freed then)
            self._reserve.write_bytes(bytes(_RESERVE_BYTES))
        except OSError:
            self._reserve.unlink(missing_ok=True)
        self._writer = Writer(self._file,  # type: ignore[arg-type]
                              chunk_size=self.config.chunk_size_bytes,
                              compression=_COMPRESSION[self.config.compression])
        self._writer.start(profile='ros2', library=f'aeroassist_ros {__version__} '
                           '(mcap-python, rosbag2 layout)')
        self._last_flush = time.monotonic()
        self._write_metadata_record()
        self.write_metadata_yaml()

    # -- topics and messages ----------------------------------------------------------------------

    def add_topic(self, name: str, type_name: str, offered_qos_profiles: Iterable[Any] = (),
                  topic_type_hash: str | None = None) -> int:
        """
        Create the channel of a topic (and the schema of its type); returns the channel id.

        ``offered_qos_profiles`` are rclpy QoSProfiles or rosbag2-style dicts; the type hash
        defaults to the one in the type's ``.json`` file.
        """
        if name in self.topics:
            return self.topics[name].channel_id
        schema_id = self._schemas.get(type_name)
        if schema_id is None:
            encoding, text = message_definition(type_name)
            schema_id = self._writer.register_schema(name=type_name, encoding=encoding,
                                                     data=text.encode('utf-8'))
            self._schemas[type_name] = schema_id
        profiles = [dict(p) if isinstance(p, Mapping) else qos_profile_dict(p)
                    for p in offered_qos_profiles]
        digest = type_hash(type_name) if topic_type_hash is None else topic_type_hash
        channel_id = self._writer.register_channel(
            topic=name, message_encoding='cdr', schema_id=schema_id,
            metadata={'offered_qos_profiles': offered_qos_yaml(profiles),
                      'topic_type_hash': digest})
        record = TopicRecord(name, type_name, channel_id, profiles, digest)
        self.topics[name] = record
        self._by_channel[channel_id] = record
        return channel_id

    def write(self, channel_id: int, data: bytes, log_time_ns: int, publish_time_ns: int,
              sequence: int = 0) -> None:
        """
        Append one serialized (CDR) message to a channel made by :meth:`add_topic`.

        Raises
        ------
        BagWriteError
            When the system refuses a write (see the module docstring); the bag is stopped.

        """
        if self.failure is not None:
            raise self.failure
        try:
            self._writer.add_message(channel_id=channel_id, log_time=log_time_ns, data=data,
                                     publish_time=publish_time_ns,
                                     sequence=sequence & 0xFFFFFFFF)
        except OSError as error:
            raise self._fail(error) from None
        self._by_channel[channel_id].message_count += 1
        self.message_count += 1
        if log_time_ns < self.start_ns:
            self.start_ns = log_time_ns
        if log_time_ns > self.end_ns:
            self.end_ns = log_time_ns

    def _fail(self, error: OSError) -> BagWriteError:
        """Stop the bag after a refused write; the counts become those of what the file holds."""
        from ...bags.reader import BagReader
        self._reserve.unlink(missing_ok=True)  # room for metadata.yaml
        per_topic = dict.fromkeys(self.topics, 0)
        start, end = NO_START_NS, 0
        with BagReader(self.mcap_path) as reader:  # every whole record (the file was cut back)
            for message in reader.messages(decode=False):
                per_topic[message.topic] = per_topic.get(message.topic, 0) + 1
                start, end = min(start, message.log_time_ns), max(end, message.log_time_ns)
        count = sum(per_topic.values())
        lost = self.message_count - count
        self.message_count, self.start_ns, self.end_ns = count, start, end
        for name, topic in self.topics.items():
            topic.message_count = per_topic.get(name, 0)
        reason = error.strerror or str(error)
        self.failure = BagWriteError(
            error.errno, f'{self.mcap_path}: {reason}: recording stopped; the {count} messages '
            f'written before are readable ({lost} not yet written are lost)')
        return self.failure

    def maybe_flush(self) -> bool:
        """:meth:`flush` if ``flush_period_s`` passed since the last one; True if it did."""
        if time.monotonic() - self._last_flush < self.config.flush_period_s:
            return False
        self.flush()
        return True

    def flush(self) -> None:
        """Finish the current chunk (written to the file) and rewrite ``metadata.yaml``."""
        if self.failure is not None:
            raise self.failure
        try:
            self._writer.flush()
            self.write_metadata_yaml()
        except OSError as error:
            raise self._fail(error) from None
        self._last_flush = time.monotonic()

    # -- metadata ---------------------------------------------------------------------------------

    def metadata(self) -> dict[str, Any]:
        """Return the rosbag2 BagMetadata (version 9) of the bag as an ordered dict."""
        duration = self.end_ns - self.start_ns if self.message_count else 0
        topics = [{'topic_metadata': {'name': t.name, 'type': t.type_name,
                                      'serialization_format': 'cdr',
                                      'offered_qos_profiles': t.offered_qos_profiles,
                                      'type_description_hash': t.type_hash},
                   'message_count': t.message_count} for t in self.topics.values()]
        return {
            'version': METADATA_VERSION,
            'storage_identifier': 'mcap',
            'duration': {'nanoseconds': duration},
            'starting_time': {'nanoseconds_since_epoch': self.start_ns},
            'message_count': self.message_count,
            'topics_with_message_count': topics,
            'compression_format': '',
            'compression_mode': '',
            'relative_file_paths': [self.file_name],
            'files': [{'path': self.file_name,
                       'starting_time': {'nanoseconds_since_epoch': self.start_ns},
                       'duration': {'nanoseconds': duration},
                       'message_count': self.message_count}],
            'custom_data': dict(self.custom_data) or None,
            'ros_distro': os.environ.get('ROS_DISTRO', ''),
        }

    def _write_metadata_record(self) -> None:
        self._writer.add_metadata('rosbag2', {'serialized_metadata': dump_yaml(self.metadata())})

    def write_metadata_yaml(self) -> None:
        """
        (Re)write ``metadata.yaml`` atomically with the current counts.

        When the disk is full and the bag stopped, the copy does not fit: the file is then
        rewritten in place, in the blocks it already holds (the new text is a few bytes longer
        at most); if even that fails the previous, whole, ``metadata.yaml`` stays.
        """
        text = dump_yaml({'rosbag2_bagfile_information': self.metadata()}) + '\n'
        temporary = self.bag_dir / '.metadata.yaml.tmp'
        target = self.bag_dir / 'metadata.yaml'
        try:
            temporary.write_text(text, encoding='utf-8')
        except OSError:
            temporary.unlink(missing_ok=True)  # the previous metadata.yaml stays whole
            if self.failure is None or not target.is_file():
                raise
            data = text.encode('utf-8')
            with open(target, 'r+b') as handle:
                old = handle.read()
                try:
                    handle.seek(0)
                    handle.write(data)
                    handle.truncate(len(data))
                except OSError:
                    handle.seek(0)
                    handle.write(old)  # the same blocks: fits again
                    handle.truncate(len(old))
                    raise
            return
        os.replace(temporary, target)

    # -- closing ----------------------------------------------------------------------------------

    def close(self) -> None:
        """
        Write the final metadata record, the summary and footer, and ``metadata.yaml``.

        A bag stopped by a refused write is closed as it stands (its file ends on the last
        whole record, read as an interrupted bag), and the refusal is not raised again.

        Raises
        ------
        BagWriteError
            When the system refuses the closing writes themselves (the bag is then left as
            described above).

        """
        if self.closed:
            return
        self.closed = True
        failed_before = self.failure is not None
        try:
            if not failed_before:
                self._writer.flush()
                self._write_metadata_record()
                self._writer.finish()
                self._file.fsync()
        except OSError as error:
            self._fail(error)
        finally:
            self._file.close()
            self._reserve.unlink(missing_ok=True)
            try:
                self.write_metadata_yaml()
            except OSError as error:
                if self.failure is None:
                    self._fail(error)
        if self.failure is not None and not failed_before:
            raise self.failure

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def repair_bag(bag: str | os.PathLike[str], output: str | os.PathLike[str]) -> BagWriter:
    """
    Copy every readable message of a bag (e.g. one whose recorder was killed) to a new bag.

    The copy at ``output`` is properly closed; returns its (closed) writer, with the counts.
    """
    from ...bags.reader import BagReader
    with BagReader(bag) as reader, BagWriter(output) as writer:
        channels = {name: writer.add_topic(name, info.type_name, info.offered_qos_profiles,
                                           info.type_hash)
                    for name, info in reader.topics.items()}
        for message in reader.messages(decode=False):
            writer.write(channels[message.topic], message.data, message.log_time_ns,
                         message.publish_time_ns, message.sequence)
    return writer


# -- the recorder ---------------------------------------------------------------------------------

def message_class(type_name: str) -> type:
    """Import the Python message class of ``pkg/msg/Type``."""
    package, namespace, name = _split_type(type_name)
    module = importlib.import_module(f'{package}.{namespace}')
    return getattr(module, name)


def _is_hidden(topic: str) -> bool:
    return any(part.startswith('_') for part in topic.split('/') if part)


def leading_stamp(type_name: str) -> bool:
    """
    Tell whether a type's first field is a ``std_msgs/Header`` or a ``builtin_interfaces/Time``.

    Such messages (Clock, JointState, Odometry, NavSatFix, Path, DiagnosticArray ...) start,
    after the CDR encapsulation header, with int32 seconds and uint32 nanoseconds.
    """
    encoding, text = message_definition(type_name)
    if encoding != 'ros2msg':
        return False
    for raw in text.split(DEFINITION_SEPARATOR, 1)[0].splitlines():
        line = raw.split('#', 1)[0].strip()
        if not line:
            continue
        if '=' in line:
            continue  # a constant (TYPE NAME=VALUE)
        return line.split()[0] in ('std_msgs/Header', 'Header', 'builtin_interfaces/Time')
    return False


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
        from ..contract import recording_copy, VIEWS
        from ..convert import stamp_of_cdr
        from ..runtime import Inbox
        self._stamp_of_cdr = stamp_of_cdr  # imported here: the module needs no message package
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
        self._pairs: list[tuple[Any, int, bool, bool]] = []  # sub, channel, clock?, stamped?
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
            stamped = self.config.time_source == 'header' and leading_stamp(type_name)

            def on_message(data: bytes, info: dict[str, Any], channel: int = channel,
                           is_clock: bool = is_clock, stamped: bool = stamped) -> None:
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
                stamped: bool = False) -> None:
        # A leading Header or Time has the layout of a Clock; data that is not plain CDR
        # (None) keeps the latest /clock.
        stamp = self._stamp_of_cdr(data) if is_clock or stamped else None
        if is_clock and stamp is not None:
            self._sim_now_ns = stamp
        if stamped:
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
