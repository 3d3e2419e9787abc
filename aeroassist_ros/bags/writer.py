# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The MCAP bag writer: bags in the layout of rosbag2's MCAP storage, written without rclpy.

Bags are written the way rosbag2's MCAP storage plugin writes them (rosbag2_storage_mcap,
rosbag2_cpp ``SequentialWriter`` and ``LocalMessageDefinitionSource``), so ``ros2 bag``,
Foxglove, PlotJuggler, ``rosbags`` and the ``mcap`` library read them:

- a bag directory ``<name>/`` holding ``<name>_0.mcap`` and ``metadata.yaml``
  (``rosbag2_bagfile_information``, version 9);
- MCAP profile ``ros2``; one schema per type, encoding ``ros2msg``, whose text is the type's
  full definition (:func:`~aeroassist_ros.bags.definitions.message_definition`);
- channels with message encoding ``cdr`` and metadata ``offered_qos_profiles`` (the publishers'
  QoS as rosbag2's YAML, :func:`offered_qos_yaml`) and ``topic_type_hash`` (RIHS01, from
  ``share/<pkg>/msg/<Type>.json``);
- messages with log time = reception time and publish time = source time, integer ns;
- a metadata record ``rosbag2`` whose ``serialized_metadata`` is the bag metadata as YAML, once
  when the bag opens and once when it closes.

Departures, on purpose: chunk CRCs are written (rosbag2 disables them; they let a reader check
a chunk of a crashed file), and the message ``sequence`` is the publisher's sequence number
(rosbag2 writes 0), so a gap shows a lost message.

A bag being written stays readable whatever happens: chunks go to the file as soon as they are
complete, and at least every ``flush_period_s`` the current chunk is finished and
``metadata.yaml`` rewritten, so after a SIGKILL every message older than that is in the file
(read it with :class:`~aeroassist_ros.bags.reader.BagReader`, or :func:`repair_bag` to close a
copy). The ``recorder`` node (:mod:`aeroassist_ros.ros.nodes.recorder`) feeds a
:class:`BagWriter` with the serialized messages it takes and closes it on SIGINT, SIGTERM and
on any exception.

A write the system refuses (a full disk, a quota, an I/O error) stops the bag: the file is cut
back to the last whole record (so every chunk written before stays readable), nothing more is
written to it, ``metadata.yaml`` gives the counts of what the file holds (written into the 64 KiB
that ``.space-reserve`` kept free in the bag directory while recording), and
:class:`BagWriteError` says so in one line (the recorder then exits with status 1).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
import dataclasses
import json
import os
from pathlib import Path
import re
import time
from typing import Any

from mcap.writer import CompressionType, Writer
import yaml

from .definitions import message_definition, type_hash
from .. import __version__
from ..core.config.params import Config, param

__all__ = ['BagWriterConfig', 'BagWriter', 'BagWriteError', 'TopicRecord', 'qos_profile_dict',
           'offered_qos_yaml', 'dump_yaml', 'repair_bag', 'METADATA_VERSION', 'NO_START_NS']

#: rosbag2 metadata version written (rosbag2_storage BagMetadata, Jazzy to Rolling).
METADATA_VERSION = 9
#: ``starting_time`` of a bag without messages (rosbag2 starts from nanoseconds::max()).
NO_START_NS = 2**63 - 1
#: Duration fields of an "infinite" QoS policy, as rmw reports RMW_DURATION_INFINITE.
_INFINITE_NS = 2**63 - 1


@dataclasses.dataclass(frozen=True)
class BagWriterConfig(Config):
    """How a bag is written: chunking, compression, flush period (the recorder's first values)."""

    KIND = 'bag writer configuration'

    chunk_size_bytes: int = param(
        786_432, unit='B', minimum=1024, maximum=2**31,
        description='Size at which an MCAP chunk is finished and written (rosbag2: 768 KiB)')
    flush_period_s: float = param(
        1.0, unit='s', minimum=0.01, maximum=3600.0,
        description='Longest time a recorded message waits in memory before reaching the file '
                    '(the current chunk is finished and metadata.yaml rewritten)')
    compression: str = param('none', unit='', choices=('none', 'zstd', 'lz4'),
                             description='Chunk compression (rosbag2 default: none)')


# -- QoS ----------------------------------------------------------------------------------------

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

    def __init__(self, bag_dir: str | os.PathLike[str], config: BagWriterConfig | None = None,
                 *, custom_data: Mapping[str, str] | None = None) -> None:
        self.config = config or BagWriterConfig()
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
        from .reader import BagReader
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
    from .reader import BagReader
    with BagReader(bag) as reader, BagWriter(output) as writer:
        channels = {name: writer.add_topic(name, info.type_name, info.offered_qos_profiles,
                                           info.type_hash)
                    for name, info in reader.topics.items()}
        for message in reader.messages(decode=False):
            writer.write(channels[message.topic], message.data, message.log_time_ns,
                         message.publish_time_ns, message.sequence)
    return writer
