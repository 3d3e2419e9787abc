# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Read rosbag2-style MCAP bags without ROS: the ``mcap`` library and ``mcap_ros2`` decoding.

A bag is a directory ``<name>/`` holding ``<name>_0.mcap`` and ``metadata.yaml`` (the rosbag2
layout written by :mod:`aeroassist_ros.bags.writer` and by ``ros2 bag record -s mcap``), or a bare
``.mcap`` file. Nothing here imports rclpy or message packages: messages are decoded from
the ``ros2msg`` schemas stored in the file, so a bag reads on any machine.

A file whose writer was killed has no summary and may end inside a record. :class:`BagReader`
then reads every complete record up to the last one (``complete`` is False): with chunked
recording that is every chunk finished before the end, so a crash loses at most the last
chunk.

Times are integer nanoseconds (``log_time_ns`` when recorded, ``publish_time_ns`` when sent).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
import dataclasses
import io
import os
from pathlib import Path
import struct
from typing import Any, BinaryIO

from mcap.exceptions import EndOfFile
from mcap.opcode import Opcode
from mcap.reader import SeekingReader
from mcap.records import Channel, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap_ros2.decoder import DecoderFactory
import yaml

__all__ = ['BagMessage', 'BagReader', 'TopicInfo', 'mcap_path_of', 'read_bag']

MCAP_MAGIC = b'\x89MCAP0\r\n'
_RECORD_HEADER = struct.Struct('<BQ')


@dataclasses.dataclass(frozen=True)
class TopicInfo:
    """One channel of a bag."""

    name: str
    #: ROS type name, e.g. ``sensor_msgs/msg/JointState``.
    type_name: str
    message_count: int
    #: ``cdr`` for ROS 2.
    message_encoding: str
    #: ``ros2msg`` for ROS 2 message definitions.
    schema_encoding: str
    #: QoS profiles the publishers offered when recording started (rosbag2's
    #: ``offered_qos_profiles``, parsed): dicts with ``history``, ``depth``, ``reliability``,
    #: ``durability``, ``deadline`` ...
    offered_qos_profiles: list[dict[str, Any]]
    #: RIHS01 type hash (``topic_type_hash``), empty when unknown.
    type_hash: str
    #: The message definition stored in the bag (the schema's text), empty when none.
    definition: str = ''


@dataclasses.dataclass(frozen=True)
class BagMessage:
    """One recorded message; ``message`` is the decoded object (None when not decoded)."""

    topic: str
    type_name: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    data: bytes
    message: Any = None


def mcap_path_of(path: str | os.PathLike[str]) -> Path:
    """
    Find the ``.mcap`` file of a bag directory (from its metadata.yaml) or of a file path.

    Raises
    ------
    FileNotFoundError
        When the path does not exist or a bag directory holds no ``.mcap`` file.

    """
    path = Path(path)
    if path.is_file():
        return path
    if not path.is_dir():
        raise FileNotFoundError(f'no bag at {path}')
    metadata = _load_metadata_yaml(path)
    for name in metadata.get('relative_file_paths', []) if metadata else []:
        candidate = path / Path(name).name
        if candidate.is_file():
            return candidate
    found = sorted(path.glob('*.mcap'))
    if not found:
        raise FileNotFoundError(f'bag directory {path} holds no .mcap file')
    return found[0]


def _load_metadata_yaml(bag_dir: Path) -> dict[str, Any] | None:
    file = bag_dir / 'metadata.yaml'
    if not file.is_file():
        return None
    data = yaml.safe_load(file.read_text(encoding='utf-8')) or {}
    return data.get('rosbag2_bagfile_information')


def _complete_prefix(stream: BinaryIO, size: int) -> tuple[int, bool]:
    """Length of the file prefix made of whole records, and whether a footer ends the file."""
    stream.seek(0)
    if stream.read(len(MCAP_MAGIC)) != MCAP_MAGIC:
        raise ValueError('not an MCAP file (bad magic)')
    position = len(MCAP_MAGIC)
    while position + _RECORD_HEADER.size <= size:
        stream.seek(position)
        opcode, length = _RECORD_HEADER.unpack(stream.read(_RECORD_HEADER.size))
        end = position + _RECORD_HEADER.size + length
        if end > size:
            break
        position = end
        if opcode == Opcode.FOOTER:
            stream.seek(position)
            return position, stream.read(len(MCAP_MAGIC)) == MCAP_MAGIC
    return position, False


class _Prefix(io.RawIOBase):
    """Read-only view of the first ``limit`` bytes of a stream."""

    def __init__(self, stream: BinaryIO, limit: int) -> None:
        self._stream, self._limit, self._position = stream, limit, 0
        stream.seek(0)

    def readable(self) -> bool:
        return True

    def readinto(self, buffer: Any) -> int:
        count = min(len(buffer), self._limit - self._position)
        if count <= 0:
            return 0
        data = self._stream.read(count)
        buffer[:len(data)] = data
        self._position += len(data)
        return len(data)


class BagReader:
    """
    Reader of one bag (directory or ``.mcap`` file); use as a context manager.

    Parameters
    ----------
    path
        Bag directory or ``.mcap`` file.

    Attributes
    ----------
    mcap_path
        The ``.mcap`` file read.
    metadata
        ``rosbag2_bagfile_information`` of ``metadata.yaml`` (None without one).
    complete
        True when the file has its summary and footer (closed properly); False for a file whose
        writer was interrupted, of which every complete record is read.
    profile, library
        From the MCAP header (``ros2`` for ROS 2 bags).

    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.mcap_path = mcap_path_of(path)
        self.metadata = _load_metadata_yaml(self.mcap_path.parent)
        self._file: BinaryIO = open(self.mcap_path, 'rb')
        try:
            size = os.fstat(self._file.fileno()).st_size
            prefix, complete = _complete_prefix(self._file, size)
            self.complete = complete
            self._prefix = prefix
            self._factory = DecoderFactory()
            self._schemas: dict[int, Schema] = {}
            self._channels: dict[int, Channel] = {}
            self._counts: dict[int, int] = {}
            self._recovered: list[tuple[int, int, Message]] | None = None
            self._metadata_records: list[tuple[str, dict[str, str]]] = []
            if complete:
                self._index_complete()
            else:
                self._index_recovered()
        except BaseException:
            self._file.close()
            raise

    # -- opening --------------------------------------------------------------------------------

    def _index_complete(self) -> None:
        self._file.seek(0)
        reader = SeekingReader(self._file)
        header = reader.get_header()
        self.profile, self.library = header.profile, header.library
        summary = reader.get_summary()
        if summary is None:  # a footer without a summary section: read it as a stream
            self.complete = False
            self._index_recovered()
            return
        self._schemas = dict(summary.schemas)
        self._channels = dict(summary.channels)
        self._counts = dict(summary.statistics.channel_message_counts) if summary.statistics \
            else {}
        self._metadata_records = [(m.name, dict(m.metadata)) for m in reader.iter_metadata()]

    def _index_recovered(self) -> None:
        stream = StreamReader(io.BufferedReader(_Prefix(self._file, self._prefix)))
        self.profile, self.library = '', ''
        messages: list[tuple[int, int, Message]] = []
        try:
            for record in stream.records:
                if isinstance(record, Header):
                    self.profile, self.library = record.profile, record.library
                elif isinstance(record, Schema):
                    self._schemas[record.id] = record
                elif isinstance(record, Channel):
                    self._channels[record.id] = record
                elif isinstance(record, Metadata):
                    self._metadata_records.append((record.name, dict(record.metadata)))
                elif isinstance(record, Message):
                    messages.append((record.log_time, len(messages), record))
                    self._counts[record.channel_id] = self._counts.get(record.channel_id, 0) + 1
        except EndOfFile:
            pass  # the prefix ends on a record boundary
        messages.sort(key=lambda item: (item[0], item[1]))
        self._recovered = messages

    # -- queries --------------------------------------------------------------------------------

    @property
    def topics(self) -> dict[str, TopicInfo]:
        """Topic name -> :class:`TopicInfo`, in channel order."""
        out: dict[str, TopicInfo] = {}
        for channel_id, channel in sorted(self._channels.items()):
            schema = self._schemas.get(channel.schema_id)
            qos_text = channel.metadata.get('offered_qos_profiles', '')
            out[channel.topic] = TopicInfo(
                name=channel.topic, type_name=schema.name if schema else '',
                message_count=self._counts.get(channel_id, 0),
                message_encoding=channel.message_encoding,
                schema_encoding=schema.encoding if schema else '',
                offered_qos_profiles=list(yaml.safe_load(qos_text) or []) if qos_text else [],
                type_hash=channel.metadata.get('topic_type_hash', ''),
                definition=schema.data.decode('utf-8', 'replace') if schema else '')
        return out

    @property
    def message_count(self) -> int:
        """Count the messages in the bag (its readable part)."""
        return sum(self._counts.values())

    def schema_text(self, type_name: str) -> str:
        """Return the stored message definition (``ros2msg`` text) of a type."""
        for schema in self._schemas.values():
            if schema.name == type_name:
                return schema.data.decode('utf-8')
        raise KeyError(f'no schema for {type_name} in {self.mcap_path}')

    def metadata_records(self, name: str | None = None) -> list[dict[str, str]]:
        """
        Key-value maps of the MCAP metadata records (only those called ``name`` if given).

        rosbag2 writes records called ``rosbag2`` whose ``serialized_metadata`` is the bag's
        metadata as YAML; the last one is the final state.
        """
        return [data for key, data in self._metadata_records if name is None or key == name]

    def messages(self, topics: Iterable[str] | None = None, *, decode: bool = True,
                 in_order: bool = True) -> Iterator[BagMessage]:
        """
        Messages in log-time order (ties in file order), optionally only of ``topics``.

        ``in_order=False`` gives them in file order instead (the order they were written),
        which is faster (no merge of the chunks by log time) for a reader that orders them
        itself, e.g. by their header stamps.
        """
        wanted = None if topics is None else set(topics)
        decoders: dict[int, Any] = {}
        for message in self._raw_messages(wanted, in_order):
            channel = self._channels[message.channel_id]
            schema = self._schemas.get(channel.schema_id)
            decoded = None
            if decode:
                decoder = decoders.get(message.channel_id)
                if decoder is None:
                    decoder = self._factory.decoder_for(channel.message_encoding, schema)
                    if decoder is None:
                        raise ValueError(f'cannot decode topic {channel.topic}: encoding '
                                         f'{channel.message_encoding!r}, schema '
                                         f'{schema.encoding if schema else None!r}')
                    decoders[message.channel_id] = decoder
                decoded = decoder(message.data)
            yield BagMessage(topic=channel.topic, type_name=schema.name if schema else '',
                             log_time_ns=message.log_time, publish_time_ns=message.publish_time,
                             sequence=message.sequence, data=bytes(message.data),
                             message=decoded)

    def _raw_messages(self, wanted: set[str] | None, in_order: bool = True
                      ) -> Iterator[Message]:
        if self._recovered is not None:
            for _, _, message in self._recovered:
                if wanted is None or self._channels[message.channel_id].topic in wanted:
                    yield message
            return
        self._file.seek(0)
        reader = SeekingReader(self._file)
        for _, _, message in reader.iter_messages(topics=None if wanted is None else
                                                  sorted(wanted), log_time_order=in_order):
            yield message

    def read(self, topics: Iterable[str] | None = None, *,
             decode: bool = True) -> list[BagMessage]:
        """All messages (see :meth:`messages`) as a list."""
        return list(self.messages(topics, decode=decode))

    # -- context ----------------------------------------------------------------------------------

    def close(self) -> None:
        """Close the file."""
        self._file.close()

    def __enter__(self) -> BagReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_bag(path: str | os.PathLike[str], topics: Iterable[str] | None = None, *,
             decode: bool = True) -> list[BagMessage]:
    """All messages of a bag (directory or ``.mcap`` file) in log-time order."""
    with BagReader(path) as reader:
        return reader.read(topics, decode=decode)
