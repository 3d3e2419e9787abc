# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Serialized messages of fixed layout: the CDR bytes of the per-step traffic of the lockstep.

:class:`FixedLayoutCodec` (and :func:`joint_state_codec`, :func:`clock_codec`; the codecs of
the state, the controls, the flight outputs, the odometry, NavSatFix and ``/tf`` are beside
their messages) give the CDR bytes of a message directly from the stamp and the values, for a
run whose names and frame ids do not change; the bytes decode to the same messages as the
object path (tests: rclpy, rosbags, mcap). :func:`stamp_of_cdr` reads the stamp of any
serialized stamped message (the lockstep's matching, the recorder's log time).
"""

from __future__ import annotations

import array
from collections.abc import Sequence
import math
import struct
from typing import Any

from builtin_interfaces.msg import Time
import numpy as np
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from .stamps import nanoseconds_from_time, NS_PER_S, split_nanoseconds
from .vectors import vector_from_joint_state
from ...bags.definitions import message_definition

__all__ = ['stamp_of_cdr', 'FixedLayoutCodec', 'JointStateCodec', 'joint_state_codec',
           'clock_codec', 'serialize_plain_cdr', 'STAMP_SENTINEL']

_STAMP_LE, _STAMP_BE = struct.Struct('<iI'), struct.Struct('>iI')
#: CDR encapsulation headers (OMG DDS-XTypes 7.6.3.1.2): plain CDR, little / big endian, with
#: the options (the last two bytes) zero, as written here.
_CDR_LE, _CDR_BE = b'\x00\x01\x00\x00', b'\x00\x00\x00\x00'
#: Sentinel stamp used to locate the stamp in a prototype's serialization.
_SENTINEL_SEC, _SENTINEL_NSEC = 0x5A3C1E2D, 0x2B3C4D5E
#: ``(sec, nanosec)`` of the sentinel stamp (for the codecs of other layouts).
STAMP_SENTINEL = (_SENTINEL_SEC, _SENTINEL_NSEC)


def stamp_of_cdr(data: bytes, offset: int = 4) -> int | None:
    """
    Integer nanoseconds of the ``builtin_interfaces/Time`` at ``offset`` of a serialized message.

    Every stamped message (first field ``std_msgs/Header``) and ``rosgraph_msgs/Clock`` begin
    with the stamp, right after the 4-byte encapsulation header (``offset`` 4): int32
    seconds, uint32 nanoseconds. ``offset`` 8 reads the stamp of the first element of a
    leading sequence of stamped messages (``tf2_msgs/TFMessage``; None when the sequence is
    empty), :func:`aeroassist_ros.bags.definitions.stamp_offset`. The header's first two bytes
    say the representation; the last two are options (end padding), which do not move the
    stamp. Returns None for data that is not plain CDR or too short.
    """
    if len(data) < offset + 8:
        return None
    representation = data[:2]
    if representation == _CDR_LE[:2]:
        layout, endian = _STAMP_LE, '<'
    elif representation == _CDR_BE[:2]:
        layout, endian = _STAMP_BE, '>'
    else:
        return None
    if offset != 4 and struct.unpack_from(f'{endian}I', data, 4)[0] == 0:
        return None  # an empty sequence: no stamp
    sec, nanosec = layout.unpack_from(data, offset)
    return sec * NS_PER_S + nanosec


class FixedLayoutCodec:
    """
    Serializer of a message whose CDR bytes are fixed but for a stamp and a block of numbers.

    The per-step messages of the graph (``/clock``, the state vector, its views, the controls,
    ``/tf``) keep their names and frame ids for a whole run; only the stamp and some numeric
    fields change. This codec serializes a prototype once (the bytes rclpy would publish, with
    zero padding), finds the stamp and the value block in it, and then encodes a message by
    joining the constant parts with the packed stamp and values (a few microseconds, against
    tens for building the message object and letting rclpy convert it); it decodes by checking
    the constant parts and reading the values in place. Publishers take the bytes
    (``Publisher.publish`` of serialized data) and ``raw=True`` subscriptions give them.

    Parameters
    ----------
    build
        ``build(values)`` -> the message with its numeric fields set to ``values`` (in the
        order they are serialized, contiguous), every other field at its run-constant value;
        the last ``integers`` values are whole numbers, for uint64 fields.
    size
        Number of float64 values.
    integers
        Number of uint64 fields right after the float64 ones (e.g. the step index k of
        ``aeroassist_msgs/VehicleState``), given and returned as floats (exact below 2^53).

    Raises
    ------
    ValueError
        If the values are not one contiguous block of the serialization, or the stamp (the
        first ``builtin_interfaces/Time`` of the message) is not found once.

    """

    def __init__(self, build: Any, size: int, integers: int = 0) -> None:
        self.size = int(size)
        self.integers = int(integers)
        sentinel = 1.0 + np.arange(self.size, dtype='<f8') * 2.0**-20 + math.pi * 1e-3
        whole = (0x3A5C7E9B1D00 + np.arange(self.integers, dtype='<u8') * 0x10001)
        prototype = build(np.concatenate([sentinel, whole.astype(float)]))
        self.msg_type = type(prototype)
        stamp = _stamp_field(prototype)
        stamp.sec, stamp.nanosec = _SENTINEL_SEC, _SENTINEL_NSEC
        data = serialize_plain_cdr(prototype)
        stamp_bytes = _STAMP_LE.pack(_SENTINEL_SEC, _SENTINEL_NSEC)
        block = sentinel.tobytes() + whole.tobytes()
        count = self.size + self.integers
        s_at = data.find(stamp_bytes)
        v_at = data.find(block) if count else len(data)
        if s_at < 4 or data.count(stamp_bytes) != 1 or v_at < s_at + 8 or (
                count and data.count(block) != 1):
            raise ValueError(f'{self.msg_type.__name__}: the {count} values are not one '
                             'contiguous float64 block after the stamp'
                             + (' (then uint64)' if self.integers else ''))
        self.length = len(data)
        #: Offset of the stamp in the serialized message [bytes] (4: a leading stamp).
        self.stamp_at = s_at
        self._head = data[:s_at]
        self._middle = data[s_at + 8:v_at]
        self._tail = data[v_at + 8 * count:]
        self._values_at = v_at
        self._integers_at = v_at + 8 * self.size

    def encode(self, t_ns: int, values: Any) -> bytes:
        """
        Serialize the message stamped ``t_ns`` [ns] with ``values``.

        ``values``: ``size`` floats, then the ``integers`` whole numbers (non-negative).
        """
        block = np.asarray(values, dtype='<f8')
        if block.shape != (self.size + self.integers,):
            raise ValueError(f'{self.msg_type.__name__}: {block.shape} values for a block of '
                             f'{self.size + self.integers}')
        sec, nanosec = split_nanoseconds(t_ns, 'stamp')
        if not self.integers:
            return b''.join((self._head, _STAMP_LE.pack(sec, nanosec), self._middle,
                             block.tobytes(), self._tail))
        whole = block[self.size:]
        counts = whole.astype('<u8')
        if not np.array_equal(counts, whole):
            raise ValueError(f'{self.msg_type.__name__}: {whole.tolist()} are not whole '
                             'non-negative numbers (uint64 fields)')
        return b''.join((self._head, _STAMP_LE.pack(sec, nanosec), self._middle,
                         block[:self.size].tobytes(), counts.tobytes(), self._tail))

    def decode(self, data: bytes) -> tuple[int, np.ndarray] | None:
        """
        ``(stamp [ns], values)`` of serialized ``data``, or None if its layout differs.

        None means the constant fields differ (other names, frame ids, a velocity array, a
        big-endian peer, an integer of 2^53 or more ...): the caller deserializes it the
        general way (:meth:`message`) and checks it there.
        """
        at = self._values_at
        end = at + 8 * (self.size + self.integers)
        s_at = self.stamp_at
        if (len(data) != self.length or data[:s_at] != self._head
                or data[s_at + 8:at] != self._middle or data[end:] != self._tail):
            return None
        sec, nanosec = _STAMP_LE.unpack_from(data, s_at)
        values = np.frombuffer(data, dtype='<f8', count=self.size, offset=at)
        if not self.integers:
            return sec * NS_PER_S + nanosec, values.astype(float)
        counts = np.frombuffer(data, dtype='<u8', count=self.integers, offset=self._integers_at)
        if np.any(counts >= 2**53):
            return None
        return sec * NS_PER_S + nanosec, np.concatenate([values, counts.astype(float)])

    def message(self, data: bytes) -> Any:
        """Deserialize ``data`` (any layout) into the message object, by the middleware."""
        from rclpy.serialization import deserialize_message
        return deserialize_message(data, self.msg_type)


def serialize_plain_cdr(msg: Any) -> bytes:
    """
    Little-endian plain CDR of a message object, exact length, zero padding.

    By ``mcap_ros2``'s serializer, from the type's definition as rosbag2 stores it
    (:func:`aeroassist_ros.bags.definitions.message_definition`). rclpy's own
    ``serialize_message`` is not used for templates: its buffer carries uninitialized padding
    and trailing bytes.
    """
    from mcap_ros2._dynamic import serialize_dynamic

    module = type(msg).__module__.split('.')
    type_name = f'{module[0]}/{module[1]}/{type(msg).__name__}'
    encoding, text = message_definition(type_name)
    if encoding != 'ros2msg':
        raise ValueError(f'{type_name}: no .msg definition found (got {encoding})')
    return bytes(serialize_dynamic(type_name, text)[type_name](_plain(msg)))


def _plain(value: Any) -> Any:
    """Message object -> nested dicts and lists (what ``mcap_ros2`` serializes)."""
    if hasattr(value, 'get_fields_and_field_types'):
        return {name: _plain(getattr(value, name)) for name in value.get_fields_and_field_types()}
    if isinstance(value, (list, tuple, array.array, np.ndarray)):
        return [_plain(item) for item in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _stamp_field(msg: Any) -> Time:
    """Return the first ``builtin_interfaces/Time`` of a message (Clock, header, /tf's first)."""
    if isinstance(msg, Clock):
        return msg.clock
    if hasattr(msg, 'transforms'):  # tf2_msgs/TFMessage
        return msg.transforms[0].header.stamp
    return msg.header.stamp


class JointStateCodec(FixedLayoutCodec):
    """
    Codec of ``sensor_msgs/JointState`` with fixed names and only ``position`` values.

    :meth:`values` reads any JointState: the fixed layout in place, anything else (a peer
    that fills ``velocity``, pads differently, or is big-endian) through the middleware's
    deserializer, checked like :func:`vector_from_joint_state`.
    """

    def __init__(self, names: Sequence[str]) -> None:
        self.names = tuple(names)
        fixed = list(self.names)

        def build(values: np.ndarray) -> JointState:
            return JointState(name=fixed, position=array.array('d', values.tolist()))
        super().__init__(build, len(fixed))

    def values(self, data: bytes, topic: str) -> tuple[int, np.ndarray]:
        """
        ``(stamp [ns], values)`` of a serialized JointState, checked.

        Raises
        ------
        ValueError
            Naming ``topic``, when the names differ from the codec's or a value is not finite.

        """
        decoded = self.decode(data)
        if decoded is not None and np.all(np.isfinite(decoded[1])):
            return decoded
        msg = self.message(data)
        return (nanoseconds_from_time(msg.header.stamp),
                vector_from_joint_state(msg, self.names, topic))


def joint_state_codec(names: Sequence[str]) -> JointStateCodec:
    """Codec of ``sensor_msgs/JointState`` with these names and only ``position`` values."""
    return JointStateCodec(names)


def clock_codec() -> FixedLayoutCodec:
    """Codec of ``rosgraph_msgs/Clock`` (no values: ``encode(t_ns, ())``)."""
    return FixedLayoutCodec(lambda values: Clock(), 0)
