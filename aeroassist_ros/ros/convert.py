# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The one module that converts core-level numbers to ROS messages and back.

Everything that crosses the ROS boundary goes through here: time, named vectors, sampled
profiles, the vehicle state, and the change from the aerospace frames of the core to the ROS
frames of REP-103. The functions are pure (no node, no clock); incoming messages are checked,
and a NaN or an infinity raises a :class:`ValueError` naming the field.

Time
    The core uses float seconds; messages use ``builtin_interfaces/Time`` (int32 seconds plus
    uint32 nanoseconds) and bags integer nanoseconds. :func:`nanoseconds_from_seconds` rounds to
    the nearest nanosecond; a float second count is exact to the nanosecond only while
    ``|t| < 2**53 ns`` (about 104 days), which holds for simulation time starting at zero.

Frames (REP-103, REP-105)
    Core: body FRD (x forward, y right, z down), local NED, ECEF ``E``. ROS: body FLU
    (``base_link``: x forward, y left, z up), local ENU, and ECEF as the ``earth`` frame.
    ``FLU_FROM_FRD`` and ``ENU_FROM_NED`` are their own inverses. A pose orientation is the
    rotation taking child-frame (body FLU) components to parent-frame components, as a unit
    quaternion ``(x, y, z, w)``.

Messages (DESIGN.md section 2, "Messages")
    - named vector (controls, flight state) <-> ``sensor_msgs/JointState``: ``name``,
      ``position`` (the values, SI), ``velocity`` (their rates, optional), ``effort`` unused;
    - sampled profile ``{output: (t, values, rates)}`` <-> ``trajectory_msgs/JointTrajectory``:
      ``joint_names`` are the output names, one point per sample time with ``positions``,
      ``velocities`` and ``time_from_start``;
    - vehicle state -> ``nav_msgs/Odometry``: pose of body FLU in ECEF (``r_BE_E`` in m), twist
      of body FLU relative to ECEF in body FLU axes (Earth-relative velocity, angular velocity
      relative to the Earth);
    - ECEF position -> WGS-84 geodetic latitude, longitude, ellipsoidal height
      (:func:`geodetic_from_ecef`, and its inverse :func:`ecef_from_geodetic`) ->
      ``sensor_msgs/NavSatFix`` (degrees, metres), what NavSatFix means; the package's own
      outputs stay on its spherical Earth (geocentric latitude, altitude above the sphere, in
      ``state/flight``);
    - planned positions -> ``nav_msgs/Path`` of ECEF poses;
    - a node's status (level, message, named values) <-> ``diagnostic_msgs/DiagnosticArray``
      with one ``DiagnosticStatus`` named after the node; values are text (floats with 17
      significant digits, so they read back exactly).

Serialized messages (the per-step traffic of the lockstep)
    :class:`FixedLayoutCodec` (and :func:`joint_state_codec`, :func:`odometry_codec`,
    :func:`navsat_codec`, :func:`clock_codec`) give the CDR bytes of the messages above directly
    from the stamp and the values, for a run whose names and frame ids do not change; the
    bytes decode to the same messages as the object path (tests: rclpy, rosbags, mcap).
"""

from __future__ import annotations

import array
from collections.abc import Mapping, Sequence
import math
import struct
from typing import Any, NamedTuple

from builtin_interfaces.msg import Duration, Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Pose, PoseStamped, Quaternion, Vector3
from nav_msgs.msg import Odometry, Path
import numpy as np
from rosgraph_msgs.msg import Clock
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState, NavSatFix, NavSatStatus
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ..core.earth.constants import EARTH_ROTATION_RATE_RAD_S

__all__ = [
    'NS_PER_S', 'EARTH_FRAME', 'BODY_FRAME', 'FLU_FROM_FRD', 'ENU_FROM_NED',
    'nanoseconds_from_seconds', 'seconds_from_nanoseconds',
    'time_from_seconds', 'seconds_from_time', 'time_from_nanoseconds', 'nanoseconds_from_time',
    'duration_from_seconds', 'seconds_from_duration', 'clock_from_seconds',
    'flu_from_frd', 'frd_from_flu', 'enu_from_ned', 'ned_from_enu',
    'quaternion_from_dcm', 'dcm_from_quaternion', 'orientation_enu_from_ned',
    'NamedVector', 'joint_state_from_named', 'named_from_joint_state', 'vector_from_joint_state',
    'ProfileSeries', 'joint_trajectory_from_profile', 'profile_from_joint_trajectory',
    'VehicleState', 'odometry_from_state', 'state_from_odometry',
    'navsat_from_position', 'position_from_navsat', 'geodetic_from_ecef',
    'ecef_from_geodetic', 'WGS84_A_M', 'WGS84_F', 'WGS84_E2',
    'stamp_of_cdr', 'FixedLayoutCodec', 'JointStateCodec', 'joint_state_codec', 'clock_codec',
    'ODOMETRY_VALUES', 'odometry_values', 'odometry_values_of_state', 'odometry_codec',
    'NAVSAT_VALUES', 'navsat_values', 'navsat_codec',
    'path_from_positions', 'positions_from_path',
    'STATUS_LEVELS', 'NodeStatus', 'diagnostic_array_from_status', 'status_from_diagnostic_array',
]

#: Nanoseconds per second.
NS_PER_S = 1_000_000_000
#: Frame id of ECEF (REP-105 ``earth``).
EARTH_FRAME = 'earth'
#: Frame id of the vehicle body, FLU axes at the c.g. (REP-105 ``base_link``).
BODY_FRAME = 'base_link'
#: Takes body FRD components to body FLU components (and back: it is its own inverse).
FLU_FROM_FRD = np.diag([1.0, -1.0, -1.0])
#: Takes local NED components to local ENU components (and back).
ENU_FROM_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])

_INT32_MIN, _INT32_MAX = -2**31, 2**31 - 1
_STAMP_LE, _STAMP_BE = struct.Struct('<iI'), struct.Struct('>iI')
_FLU_SIGNS = np.array([1.0, -1.0, -1.0])
_EYE3 = np.eye(3)
#: Tolerance on the norm of an incoming quaternion and the orthonormality of a DCM.
_UNIT_TOLERANCE = 1e-6


# -- fixed-layout CDR (the per-step messages) ----------------------------------------------------

#: CDR encapsulation headers (OMG DDS-XTypes 7.6.3.1.2): plain CDR, little / big endian, with
#: the options (the last two bytes) zero, as written here.
_CDR_LE, _CDR_BE = b'\x00\x01\x00\x00', b'\x00\x00\x00\x00'
#: Sentinel stamp used to locate the stamp in a prototype's serialization.
_SENTINEL_SEC, _SENTINEL_NSEC = 0x5A3C1E2D, 0x2B3C4D5E


def stamp_of_cdr(data: bytes) -> int | None:
    """
    Integer nanoseconds of the leading ``builtin_interfaces/Time`` of a serialized message.

    Every stamped message (first field ``std_msgs/Header``) and ``rosgraph_msgs/Clock`` begin
    with the stamp, right after the 4-byte encapsulation header: int32 seconds, uint32
    nanoseconds. The header's first two bytes say the representation; the last two are
    options (end padding), which do not move the stamp. Returns None for data that is not
    plain CDR or too short.
    """
    if len(data) < 12:
        return None
    representation = data[:2]
    if representation == _CDR_LE[:2]:
        sec, nanosec = _STAMP_LE.unpack_from(data, 4)
    elif representation == _CDR_BE[:2]:
        sec, nanosec = _STAMP_BE.unpack_from(data, 4)
    else:
        return None
    return sec * NS_PER_S + nanosec


class FixedLayoutCodec:
    """
    Serializer of a message whose CDR bytes are fixed but for a stamp and a block of doubles.

    The per-step messages of the graph (``/clock``, the state vector, its views, the controls)
    keep their names and frame ids for a whole run; only the stamp and some float64 fields
    change. This codec serializes a prototype once with the middleware's own serializer
    (``rclpy.serialization``, i.e. exactly the bytes rclpy would publish), finds the stamp and
    the value block in it, and then encodes a message by joining the constant parts with the
    packed stamp and values (a few microseconds, against tens for building the message object
    and letting rclpy convert it); it decodes by checking the constant parts and reading the
    values in place. Publishers take the bytes (``Publisher.publish`` of serialized data) and
    ``raw=True`` subscriptions give them.

    Parameters
    ----------
    build
        ``build(values)`` -> the message with the float64 fields set to ``values`` (in the
        order they are serialized, contiguous), every other field at its run-constant value.
    size
        Number of values.

    Raises
    ------
    ValueError
        If the values are not one contiguous block of the serialization.

    """

    def __init__(self, build: Any, size: int) -> None:
        self.size = int(size)
        sentinel = 1.0 + np.arange(self.size, dtype='<f8') * 2.0**-20 + math.pi * 1e-3
        prototype = build(sentinel)
        self.msg_type = type(prototype)
        stamp = _stamp_field(prototype)
        stamp.sec, stamp.nanosec = _SENTINEL_SEC, _SENTINEL_NSEC
        data = _serialize_plain_cdr(prototype)
        stamp_bytes = _STAMP_LE.pack(_SENTINEL_SEC, _SENTINEL_NSEC)
        block = sentinel.tobytes()
        s_at = data.find(stamp_bytes)
        v_at = data.find(block) if self.size else len(data)
        if s_at != 4 or data.count(stamp_bytes) != 1 or v_at < 12 or (
                self.size and data.count(block) != 1):
            raise ValueError(f'{self.msg_type.__name__}: the {self.size} values are not one '
                             'contiguous float64 block after the stamp')
        self.length = len(data)
        self._head = data[:4]
        self._middle = data[12:v_at]
        self._tail = data[v_at + 8 * self.size:]
        self._values_at = v_at

    def encode(self, t_ns: int, values: Any) -> bytes:
        """Serialize the message stamped ``t_ns`` [ns] with ``values`` (``size`` floats)."""
        block = np.asarray(values, dtype='<f8')
        if block.shape != (self.size,):
            raise ValueError(f'{self.msg_type.__name__}: {block.shape} values for a block of '
                             f'{self.size}')
        sec, nanosec = _split(t_ns, 'stamp')
        return b''.join((self._head, _STAMP_LE.pack(sec, nanosec), self._middle,
                         block.tobytes(), self._tail))

    def decode(self, data: bytes) -> tuple[int, np.ndarray] | None:
        """
        ``(stamp [ns], values)`` of serialized ``data``, or None if its layout differs.

        None means the constant fields differ (other names, frame ids, a velocity array, a
        big-endian peer ...): the caller deserializes it the general way
        (:meth:`message`) and checks it there.
        """
        if (len(data) != self.length or data[:4] != self._head
                or data[12:self._values_at] != self._middle
                or data[self._values_at + 8 * self.size:] != self._tail):
            return None
        sec, nanosec = _STAMP_LE.unpack_from(data, 4)
        values = np.frombuffer(data, dtype='<f8', count=self.size, offset=self._values_at)
        return sec * NS_PER_S + nanosec, values.astype(float)

    def message(self, data: bytes) -> Any:
        """Deserialize ``data`` (any layout) into the message object, by the middleware."""
        from rclpy.serialization import deserialize_message
        return deserialize_message(data, self.msg_type)


def _serialize_plain_cdr(msg: Any) -> bytes:
    """
    Little-endian plain CDR of a message object, exact length, zero padding.

    By ``mcap_ros2``'s serializer, from the type's definition as rosbag2 stores it
    (:func:`aeroassist_ros.ros.nodes.recorder.message_definition`). rclpy's own
    ``serialize_message`` is not used for templates: its buffer carries uninitialized padding
    and trailing bytes.
    """
    from mcap_ros2._dynamic import serialize_dynamic

    from .nodes.recorder import message_definition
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
    if isinstance(msg, Clock):
        return msg.clock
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


# -- checks ---------------------------------------------------------------------------------------

def _finite_scalar(value: Any, field: str) -> float:
    number = float(value)
    if not math.isfinite(number):
        raise ValueError(f'{field} is {number!r}: not a finite number')
    return number


def _finite_array(values: Any, field: str, names: Sequence[str] | None = None,
                  shape: tuple[int, ...] | None = None) -> np.ndarray:
    data = np.asarray(values, dtype=float)
    if shape is not None and data.shape != shape:
        raise ValueError(f'{field}: expected shape {shape}, got {data.shape}')
    bad = np.flatnonzero(~np.isfinite(data.reshape(-1)))
    if bad.size:
        index = int(bad[0])
        label = f' ({names[index]})' if names is not None and index < len(names) else ''
        raise ValueError(f'{field}[{index}]{label} is {float(data.reshape(-1)[index])!r}: '
                         'not a finite number')
    return data


def _vector3(msg: Point | Vector3, field: str) -> np.ndarray:
    return np.array([_finite_scalar(msg.x, f'{field}.x'), _finite_scalar(msg.y, f'{field}.y'),
                     _finite_scalar(msg.z, f'{field}.z')])


# -- time -----------------------------------------------------------------------------------------

def nanoseconds_from_seconds(t_s: float) -> int:
    """
    Integer nanoseconds nearest to ``t_s`` seconds (bags and stamps use integer ns).

    Raises
    ------
    ValueError
        If ``t_s`` is NaN or infinite.

    """
    t = _finite_scalar(t_s, 'time [s]')
    whole = math.floor(t)
    nsec = round((t - whole) * NS_PER_S)  # t - floor(t) is exact in binary floating point
    return whole * NS_PER_S + nsec


def seconds_from_nanoseconds(t_ns: int) -> float:
    """Float seconds of an integer nanosecond count."""
    whole, nsec = divmod(int(t_ns), NS_PER_S)
    return whole + nsec * 1e-9


def _split(t_ns: int, what: str) -> tuple[int, int]:
    whole, nsec = divmod(int(t_ns), NS_PER_S)
    if not _INT32_MIN <= whole <= _INT32_MAX:
        raise ValueError(f'{what} {seconds_from_nanoseconds(t_ns)!r} s does not fit the int32 '
                         'seconds of builtin_interfaces')
    return whole, nsec


def time_from_nanoseconds(t_ns: int) -> Time:
    """``builtin_interfaces/Time`` of an integer nanosecond count (nanosec in [0, 1e9))."""
    sec, nanosec = _split(t_ns, 'time')
    return Time(sec=sec, nanosec=nanosec)


def time_from_seconds(t_s: float) -> Time:
    """``builtin_interfaces/Time`` nearest to ``t_s`` seconds."""
    return time_from_nanoseconds(nanoseconds_from_seconds(t_s))


def nanoseconds_from_time(stamp: Time) -> int:
    """Integer nanoseconds of a ``builtin_interfaces/Time``."""
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def seconds_from_time(stamp: Time) -> float:
    """Float seconds of a ``builtin_interfaces/Time``."""
    return seconds_from_nanoseconds(nanoseconds_from_time(stamp))


def duration_from_seconds(t_s: float) -> Duration:
    """``builtin_interfaces/Duration`` nearest to ``t_s`` seconds (negative allowed)."""
    sec, nanosec = _split(nanoseconds_from_seconds(t_s), 'duration')
    return Duration(sec=sec, nanosec=nanosec)


def seconds_from_duration(duration: Duration) -> float:
    """Float seconds of a ``builtin_interfaces/Duration``."""
    return seconds_from_nanoseconds(int(duration.sec) * NS_PER_S + int(duration.nanosec))


def clock_from_seconds(t_s: float) -> Clock:
    """``rosgraph_msgs/Clock`` at sim time ``t_s`` seconds."""
    return Clock(clock=time_from_seconds(t_s))


# -- frames ---------------------------------------------------------------------------------------

def flu_from_frd(v_frd: Any) -> np.ndarray:
    """Body FLU components of a vector (or of each row of an (n, 3) array) given in FRD."""
    return np.asarray(v_frd, dtype=float) @ FLU_FROM_FRD.T


def frd_from_flu(v_flu: Any) -> np.ndarray:
    """Body FRD components of a vector (or rows) given in FLU."""
    return np.asarray(v_flu, dtype=float) @ FLU_FROM_FRD.T


def enu_from_ned(v_ned: Any) -> np.ndarray:
    """Local ENU components of a vector (or rows) given in NED."""
    return np.asarray(v_ned, dtype=float) @ ENU_FROM_NED.T


def ned_from_enu(v_enu: Any) -> np.ndarray:
    """Local NED components of a vector (or rows) given in ENU."""
    return np.asarray(v_enu, dtype=float) @ ENU_FROM_NED.T


def _det3(m: np.ndarray) -> float:
    return float(m[0, 0] * (m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1])
                 - m[0, 1] * (m[1, 0] * m[2, 2] - m[1, 2] * m[2, 0])
                 + m[0, 2] * (m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0]))


def _check_rotation(dcm: Any, field: str) -> np.ndarray:
    matrix = _finite_array(dcm, field, shape=(3, 3))
    error = float(np.max(np.abs(matrix @ matrix.T - _EYE3)))
    if error > _UNIT_TOLERANCE or _det3(matrix) <= 0.0:
        raise ValueError(f'{field} is not a rotation matrix (|M M^T - I| = {error:.3g}, '
                         f'det = {np.linalg.det(matrix):.6g})')
    return matrix


def quaternion_from_dcm(dcm_PC: Any) -> np.ndarray:
    """
    Return the unit quaternion ``(x, y, z, w)`` (ROS order, w >= 0) of ``dcm_PC``.

    ``dcm_PC`` takes child-frame components to parent-frame components (``v_P = dcm_PC v_C``),
    which is what a ROS pose orientation of frame C in frame P means.
    """
    return _quaternion_of_rotation(_check_rotation(dcm_PC, 'rotation matrix'))


def _quaternion_of_rotation(m: np.ndarray) -> np.ndarray:
    """
    Shepperd's method: ``(x, y, z, w)``, w >= 0, of a rotation matrix (checked already).

    From the largest of 1 + trace and 1 + 2 m_ii - trace, so no division by a small number
    (Shepperd 1978); a few microseconds, where ``scipy.spatial.transform`` takes a hundred.
    """
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    choice = int(np.argmax([trace, m[0, 0], m[1, 1], m[2, 2]]))
    if choice == 0:
        w = math.sqrt(1.0 + trace) / 2.0
        q = [(m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w),
             (m[1, 0] - m[0, 1]) / (4 * w), w]
    else:
        i = choice - 1
        j, k = (i + 1) % 3, (i + 2) % 3
        big = math.sqrt(1.0 + 2.0 * m[i, i] - trace) / 2.0
        q = [0.0, 0.0, 0.0, (m[k, j] - m[j, k]) / (4 * big)]
        q[i] = big
        q[j] = (m[j, i] + m[i, j]) / (4 * big)
        q[k] = (m[k, i] + m[i, k]) / (4 * big)
    quaternion = np.array(q, dtype=float)
    quaternion /= math.sqrt(float(quaternion @ quaternion))
    return quaternion if quaternion[3] >= 0.0 else -quaternion


def dcm_from_quaternion(quaternion_xyzw: Any, field: str = 'quaternion') -> np.ndarray:
    """
    Rotation matrix ``dcm_PC`` of a unit quaternion ``(x, y, z, w)`` (see above).

    Raises
    ------
    ValueError
        If a component is not finite or the norm differs from 1 by more than 1e-6.

    """
    q = _finite_array(quaternion_xyzw, field, names=('x', 'y', 'z', 'w'), shape=(4,))
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > _UNIT_TOLERANCE:
        raise ValueError(f'{field} {tuple(q)} is not a unit quaternion (norm {norm!r})')
    return Rotation.from_quat(q / norm).as_matrix()


def _orientation_msg(quaternion_xyzw: np.ndarray) -> Quaternion:
    x, y, z, w = (float(c) for c in quaternion_xyzw)
    return Quaternion(x=x, y=y, z=z, w=w)


def _quaternion_of(msg: Quaternion) -> np.ndarray:
    return np.array([msg.x, msg.y, msg.z, msg.w], dtype=float)


def orientation_enu_from_ned(dcm_BN: Any) -> np.ndarray:
    """
    Quaternion ``(x, y, z, w)`` of the body FLU axes relative to local ENU.

    ``dcm_BN`` takes local NED components to body FRD components (core convention); the result
    is the ROS orientation of ``base_link`` in a local ENU frame.
    """
    dcm_BN = _check_rotation(dcm_BN, 'dcm_BN')
    return quaternion_from_dcm(ENU_FROM_NED @ dcm_BN.T @ FLU_FROM_FRD)


# -- named vectors <-> sensor_msgs/JointState -----------------------------------------------------

class NamedVector(NamedTuple):
    """A stamped set of named values (and optionally their rates), SI units."""

    stamp_s: float
    values: dict[str, float]
    rates: dict[str, float]


def joint_state_from_named(values: Mapping[str, float], rates: Mapping[str, float] | None = None,
                           *, stamp_s: float, frame_id: str = '') -> JointState:
    """
    ``sensor_msgs/JointState`` carrying named values (``position``) and rates (``velocity``).

    Parameters
    ----------
    values
        Output name -> value (SI: rad, m/s, 1 ...), in the order to publish.
    rates
        Output name -> time derivative (SI per second), for the same names; None for none.
    stamp_s
        Sim time the values refer to [s] (``header.stamp``).
    frame_id
        ``header.frame_id`` (empty: not tied to a frame).

    """
    names = list(values)
    msg = JointState()
    msg.header.stamp = time_from_seconds(stamp_s)
    msg.header.frame_id = frame_id
    msg.name = names
    msg.position = array.array('d', _finite_array([values[n] for n in names], 'values', names))
    if rates is not None:
        if set(rates) != set(names):
            raise ValueError(f'rates must name the same outputs as values: {sorted(names)} != '
                             f'{sorted(rates)}')
        msg.velocity = array.array('d', _finite_array([rates[n] for n in names], 'rates', names))
    return msg


def named_from_joint_state(msg: JointState, required: Sequence[str] = ()) -> NamedVector:
    """
    Stamp, values and rates of a ``sensor_msgs/JointState`` (the inverse of the above).

    Raises
    ------
    ValueError
        For a NaN or infinite value (naming the field and the output), duplicate or missing
        names, or arrays whose lengths do not match ``name``.

    """
    names = list(msg.name)
    if len(set(names)) != len(names):
        raise ValueError(f'JointState.name has duplicates: {names}')
    missing = [n for n in required if n not in names]
    if missing:
        raise ValueError(f'JointState lacks the outputs {missing} (has {names})')
    for field in ('position', 'velocity'):
        length = len(getattr(msg, field))
        if length not in (0, len(names)) or (field == 'position' and length != len(names)):
            raise ValueError(f'JointState.{field} has {length} entries for {len(names)} names')
    position = _finite_array(msg.position, 'JointState.position', names)
    velocity = _finite_array(msg.velocity, 'JointState.velocity', names)
    stamp_s = seconds_from_time(msg.header.stamp)
    return NamedVector(stamp_s, dict(zip(names, position.tolist())),
                       dict(zip(names, velocity.tolist())))


# -- sampled profiles <-> trajectory_msgs/JointTrajectory -----------------------------------------

def vector_from_joint_state(msg: JointState, names: Sequence[str], topic: str) -> np.ndarray:
    """
    Return the ``position`` values of a JointState named exactly ``names``, checked.

    Raises
    ------
    ValueError
        Naming ``topic``: the names differ from the expected ones, the counts differ, or a
        value is not finite (naming the entry).

    """
    if len(msg.name) != len(names) or list(msg.name) != list(names):
        raise ValueError(f'{topic}: names {list(msg.name)} differ from the contract '
                         f'{list(names)}')
    values = np.array(msg.position, dtype=float)
    if values.size != len(names) or not np.all(np.isfinite(values)):
        try:
            named_from_joint_state(msg)  # raises, naming the field and the entry
        except ValueError as error:
            raise ValueError(f'{topic}: {error}') from None
        raise ValueError(f'{topic}: {values.size} values for {len(names)} names')
    return values


class ProfileSeries(NamedTuple):
    """Samples of one output: times from the profile's origin [s], values and rates (SI)."""

    t_s: np.ndarray
    values: np.ndarray
    rates: np.ndarray | None


def joint_trajectory_from_profile(profile: Mapping[str, Any], *, stamp_s: float = 0.0,
                                  frame_id: str = '') -> JointTrajectory:
    """
    ``trajectory_msgs/JointTrajectory`` of a sampled profile.

    Parameters
    ----------
    profile
        Output name (``angle_of_attack``, ``bank_angle``, ``speed``, ``thrust`` ...) ->
        ``(t_s, values, rates)``: sample times from the profile's origin [s], values and rates
        (SI), 1-D arrays of one length; ``rates`` may be None for every output (no velocities).
        All outputs share the same sample times (one trajectory point per time).
    stamp_s
        Sim time of the profile's origin [s] (``header.stamp``); ``time_from_start`` of a point
        is its sample time.
    frame_id
        ``header.frame_id``.

    """
    names = list(profile)
    if not names:
        raise ValueError('profile has no outputs')
    series = {n: tuple(profile[n]) for n in names}
    for name, entry in series.items():
        if len(entry) != 3:
            raise ValueError(f'profile[{name!r}] must be (t_s, values, rates), got {len(entry)} '
                             'items')
    t_s = _finite_array(series[names[0]][0], f'profile[{names[0]!r}].t_s')
    if t_s.ndim != 1:
        raise ValueError(f'profile[{names[0]!r}].t_s must be 1-D, got shape {t_s.shape}')
    with_rates = [series[n][2] is not None for n in names]
    if any(with_rates) and not all(with_rates):
        raise ValueError('profile: give rates for every output or for none; missing for '
                         f'{[n for n, r in zip(names, with_rates) if not r]}')
    values = np.empty((len(names), t_s.size))
    rates = np.empty((len(names), t_s.size)) if with_rates[0] else None
    for i, name in enumerate(names):
        times, vals, rts = series[name]
        if not np.array_equal(np.asarray(times, dtype=float), t_s):
            raise ValueError(f'profile[{name!r}].t_s differs from the sample times of '
                             f'{names[0]!r}: all outputs must share one time grid')
        values[i] = _finite_array(vals, f'profile[{name!r}].values', shape=t_s.shape)
        if rates is not None:
            rates[i] = _finite_array(rts, f'profile[{name!r}].rates', shape=t_s.shape)
    msg = JointTrajectory()
    msg.header.stamp = time_from_seconds(stamp_s)
    msg.header.frame_id = frame_id
    msg.joint_names = names
    points = []
    for k in range(t_s.size):
        point = JointTrajectoryPoint()
        point.positions = array.array('d', values[:, k])
        if rates is not None:
            point.velocities = array.array('d', rates[:, k])
        point.time_from_start = duration_from_seconds(t_s[k])
        points.append(point)
    msg.points = points
    return msg


def profile_from_joint_trajectory(msg: JointTrajectory) -> dict[str, ProfileSeries]:
    """
    Extract the sampled profile of a ``trajectory_msgs/JointTrajectory`` (inverse of above).

    Raises
    ------
    ValueError
        For a NaN or infinite entry (naming the point, the field and the output), duplicate
        names, or points whose arrays do not match ``joint_names``.

    """
    names = list(msg.joint_names)
    if len(set(names)) != len(names):
        raise ValueError(f'JointTrajectory.joint_names has duplicates: {names}')
    n_points = len(msg.points)
    values = np.empty((len(names), n_points))
    has_rates = n_points > 0 and len(msg.points[0].velocities) > 0
    rates = np.empty((len(names), n_points)) if has_rates else None
    t_s = np.empty(n_points)
    for k, point in enumerate(msg.points):
        where = f'JointTrajectory.points[{k}]'
        if len(point.positions) != len(names):
            raise ValueError(f'{where}.positions has {len(point.positions)} entries for '
                             f'{len(names)} joint_names')
        values[:, k] = _finite_array(point.positions, f'{where}.positions', names)
        if rates is not None:
            if len(point.velocities) != len(names):
                raise ValueError(f'{where}.velocities has {len(point.velocities)} entries for '
                                 f'{len(names)} joint_names')
            rates[:, k] = _finite_array(point.velocities, f'{where}.velocities', names)
        elif len(point.velocities):
            raise ValueError(f'{where}.velocities is set but points[0].velocities is empty')
        t_s[k] = seconds_from_duration(point.time_from_start)
    return {name: ProfileSeries(t_s.copy(), values[i].copy(),
                                None if rates is None else rates[i].copy())
            for i, name in enumerate(names)}


# -- vehicle state <-> nav_msgs/Odometry ----------------------------------------------------------

class VehicleState(NamedTuple):
    """
    Kinematic state in the core's frames (what :func:`odometry_from_state` consumes).

    Attributes
    ----------
    t_s
        Sim time [s].
    r_BE_E
        Position of the c.g. B relative to the Earth centre, ECEF components [m].
    dcm_BE
        Direction-cosine matrix taking ECEF components to body FRD components.
    v_BE_B
        Earth-relative velocity of B, body FRD components [m/s].
    omega_BI_B
        Inertial angular velocity of the body (p, q, r), body FRD components [rad/s].

    """

    t_s: float
    r_BE_E: np.ndarray
    dcm_BE: np.ndarray
    v_BE_B: np.ndarray
    omega_BI_B: np.ndarray


def odometry_from_state(t_s: float, r_BE_E: Any, dcm_BE: Any, v_BE_B: Any, omega_BI_B: Any, *,
                        earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S,
                        frame_id: str = EARTH_FRAME,
                        child_frame_id: str = BODY_FRAME) -> Odometry:
    """
    ``nav_msgs/Odometry`` of the vehicle state (arguments as in :class:`VehicleState`).

    Pose: position ``r_BE_E`` [m] and orientation of body FLU relative to ECEF (the rotation
    taking FLU components to ECEF components). Twist, in body FLU axes (``child_frame_id``),
    relative to ECEF as nav_msgs specifies: linear = Earth-relative velocity, angular =
    ``omega_BE = omega_BI - omega_EI`` with the Earth's rate ``earth_rate_rad_s`` about z_E.
    Covariances are zero (simulation truth).
    """
    values = odometry_values(r_BE_E, dcm_BE, v_BE_B, omega_BI_B,
                             earth_rate_rad_s=earth_rate_rad_s)
    msg = _odometry_message(values, frame_id, child_frame_id)
    msg.header.stamp = time_from_seconds(t_s)
    return msg


#: Number of float64 values of a ``nav_msgs/Odometry`` (pose, its covariance, twist, its).
ODOMETRY_VALUES = 85


def odometry_values(r_BE_E: Any, dcm_BE: Any, v_BE_B: Any, omega_BI_B: Any, *,
                    earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S) -> np.ndarray:
    """
    Return the float64 fields of :func:`odometry_from_state`'s message, in serialization order.

    Position (3, m), orientation (x, y, z, w), pose covariance (36 zeros), linear and angular
    velocity (3 + 3, body FLU), twist covariance (36 zeros): the block of
    :func:`odometry_codec`.
    """
    r = _finite_array(r_BE_E, 'r_BE_E', shape=(3,))
    dcm = _check_rotation(dcm_BE, 'dcm_BE')
    v = _finite_array(v_BE_B, 'v_BE_B', shape=(3,))
    omega_BI = _finite_array(omega_BI_B, 'omega_BI_B', shape=(3,))
    omega_BE_B = omega_BI - dcm[:, 2] * float(earth_rate_rad_s)
    values = np.zeros(ODOMETRY_VALUES)
    values[0:3] = r
    values[3:7] = _quaternion_of_rotation(dcm.T @ FLU_FROM_FRD)
    values[43:46] = FLU_FROM_FRD @ v
    values[46:49] = FLU_FROM_FRD @ omega_BE_B
    return values


def odometry_values_of_state(x: np.ndarray, *,
                             earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S) -> np.ndarray:
    """
    :func:`odometry_values` of a core rigid-body state, the fast way (the dynamics node's).

    ``x`` = (r_BE_E [m], v_BE_E [m/s], q_BE scalar first, omega_BI_B [rad/s], mass [kg]) as
    integrated by the core, finite (the caller checks). The orientation comes straight from
    the quaternion: q_BE is, as a Hamilton quaternion, the rotation taking body FRD to ECEF
    components (Stevens & Lewis Eq. 1.8-16 gives its transpose), and FLU = FRD turned by pi
    about x, so the ROS quaternion (x, y, z, w) is (q0, q3, -q2, -q1), with w >= 0. Equal to
    the checked path to rounding (a test compares them).
    """
    from ..core.earth.attitude import dcm_from_quaternion as dcm_of_core_quaternion
    q = x[6:10] / math.sqrt(float(x[6:10] @ x[6:10]))
    dcm_BE = np.asarray(dcm_of_core_quaternion(q), dtype=float)
    values = np.zeros(ODOMETRY_VALUES)
    values[0:3] = x[0:3]
    sign = -1.0 if q[1] > 0.0 else 1.0  # w = -q1 must not be negative
    values[3:7] = (sign * q[0], sign * q[3], -sign * q[2], -sign * q[1])
    values[43:46] = (dcm_BE @ x[3:6]) * _FLU_SIGNS
    values[46:49] = (x[10:13] - dcm_BE[:, 2] * float(earth_rate_rad_s)) * _FLU_SIGNS
    return values


def _odometry_message(values: np.ndarray, frame_id: str, child_frame_id: str) -> Odometry:
    msg = Odometry()
    msg.header.frame_id = frame_id
    msg.child_frame_id = child_frame_id
    x = [float(v) for v in values]
    msg.pose.pose.position = Point(x=x[0], y=x[1], z=x[2])
    msg.pose.pose.orientation = Quaternion(x=x[3], y=x[4], z=x[5], w=x[6])
    msg.pose.covariance = array.array('d', x[7:43])
    msg.twist.twist.linear = Vector3(x=x[43], y=x[44], z=x[45])
    msg.twist.twist.angular = Vector3(x=x[46], y=x[47], z=x[48])
    msg.twist.covariance = array.array('d', x[49:85])
    return msg


def odometry_codec(frame_id: str = EARTH_FRAME,
                   child_frame_id: str = BODY_FRAME) -> FixedLayoutCodec:
    """Codec of :func:`odometry_from_state`'s messages: ``encode(t_ns, odometry_values(...))``."""
    return FixedLayoutCodec(lambda values: _odometry_message(values, frame_id, child_frame_id),
                            ODOMETRY_VALUES)


def state_from_odometry(msg: Odometry, *,
                        earth_rate_rad_s: float = EARTH_ROTATION_RATE_RAD_S) -> VehicleState:
    """
    Vehicle state in core frames from ``nav_msgs/Odometry`` (the inverse of the above).

    Raises
    ------
    ValueError
        For a NaN or infinite field (named, e.g. ``Odometry.twist.twist.linear.y``) or an
        orientation that is not a unit quaternion.

    """
    r = _vector3(msg.pose.pose.position, 'Odometry.pose.pose.position')
    dcm_EF = dcm_from_quaternion(_quaternion_of(msg.pose.pose.orientation),
                                 'Odometry.pose.pose.orientation')
    dcm_BE = FLU_FROM_FRD @ dcm_EF.T
    v_BE_B = FLU_FROM_FRD @ _vector3(msg.twist.twist.linear, 'Odometry.twist.twist.linear')
    omega_BE_B = FLU_FROM_FRD @ _vector3(msg.twist.twist.angular, 'Odometry.twist.twist.angular')
    omega_BI_B = omega_BE_B + dcm_BE @ np.array([0.0, 0.0, float(earth_rate_rad_s)])
    return VehicleState(seconds_from_time(msg.header.stamp), r, dcm_BE, v_BE_B, omega_BI_B)


# -- sensor_msgs/NavSatFix ------------------------------------------------------------------------

def navsat_from_position(t_s: float, latitude_rad: float, longitude_rad: float,
                         altitude_m: float, *, frame_id: str = BODY_FRAME) -> NavSatFix:
    """
    ``sensor_msgs/NavSatFix`` of a position given by latitude, longitude and altitude.

    Latitude and longitude are converted from radians to the message's degrees; the altitude
    is in metres. The graph gives it WGS-84 geodetic values (:func:`geodetic_from_ecef`), as
    NavSatFix means. Status ``STATUS_FIX``, covariance type unknown (simulation truth).
    """
    msg = _navsat_message(navsat_values(latitude_rad, longitude_rad, altitude_m), frame_id)
    msg.header.stamp = time_from_seconds(t_s)
    return msg


#: WGS-84 ellipsoid (NIMA TR8350.2, 3rd ed., 2000, table 3.1): semi-major axis [m] and
#: flattening [1]; the first eccentricity squared follows.
WGS84_A_M = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)


def geodetic_from_ecef(r_E_m: Any) -> tuple[float, float, float]:
    """
    WGS-84 geodetic latitude, longitude [rad] and ellipsoidal height [m] of an ECEF position.

    What a ``sensor_msgs/NavSatFix`` means (REP-145 / the message's definition). The package's
    own flight outputs stay on its spherical Earth (``state/flight``); this is only the
    message's view of the same ECEF position ``r_BE_E``.

    Parameters
    ----------
    r_E_m
        Position in ECEF (WGS-84 axes) [m], three components.

    Returns
    -------
    tuple
        ``(latitude_rad, longitude_rad, height_m)``.

    Notes
    -----
    Fixed-point iteration on the latitude, ``tan(phi) = z / (p (1 - e^2 N / (N + h)))`` with
    ``h = p cos(phi) + z sin(phi) - a^2 / N`` (exact for any latitude, poles included); from the
    geocentric start it converges to 1e-15 rad within six iterations for heights from the
    centre's neighbourhood to far beyond low orbits (Bowring 1976, Survey Review 23(181)).

    """
    x, y, z = (_finite_scalar(float(v), 'r_E_m') for v in r_E_m)
    p = math.hypot(x, y)
    longitude = math.atan2(y, x)
    latitude = math.atan2(z, p * (1.0 - WGS84_E2))
    height = 0.0
    for _ in range(8):
        sin_lat = math.sin(latitude)
        n = WGS84_A_M / math.sqrt(1.0 - WGS84_E2 * sin_lat * sin_lat)
        height = p * math.cos(latitude) + z * sin_lat - WGS84_A_M * WGS84_A_M / n
        new = math.atan2(z, p * (1.0 - WGS84_E2 * n / (n + height)))
        if new == latitude:
            break
        latitude = new
    return latitude, longitude, height


def ecef_from_geodetic(latitude_rad: float, longitude_rad: float, height_m: float) -> np.ndarray:
    """ECEF position [m] of WGS-84 geodetic coordinates (the inverse of geodetic_from_ecef)."""
    sin_lat = math.sin(latitude_rad)
    n = WGS84_A_M / math.sqrt(1.0 - WGS84_E2 * sin_lat * sin_lat)
    return np.array([(n + height_m) * math.cos(latitude_rad) * math.cos(longitude_rad),
                     (n + height_m) * math.cos(latitude_rad) * math.sin(longitude_rad),
                     (n * (1.0 - WGS84_E2) + height_m) * sin_lat])


#: Number of float64 values of a ``sensor_msgs/NavSatFix``.
NAVSAT_VALUES = 12


def navsat_values(latitude_rad: float, longitude_rad: float, altitude_m: float) -> np.ndarray:
    """Latitude, longitude (deg), altitude (m), covariance (9 zeros): :func:`navsat_codec`'s."""
    values = np.zeros(NAVSAT_VALUES)
    values[0] = math.degrees(_finite_scalar(latitude_rad, 'latitude_rad'))
    values[1] = math.degrees(_finite_scalar(longitude_rad, 'longitude_rad'))
    values[2] = _finite_scalar(altitude_m, 'altitude_m')
    return values


def _navsat_message(values: np.ndarray, frame_id: str) -> NavSatFix:
    msg = NavSatFix()
    msg.header.frame_id = frame_id
    msg.status.status = NavSatStatus.STATUS_FIX
    msg.latitude, msg.longitude, msg.altitude = (float(v) for v in values[:3])
    msg.position_covariance = array.array('d', values[3:].tolist())
    msg.position_covariance_type = NavSatFix.COVARIANCE_TYPE_UNKNOWN
    return msg


def navsat_codec(frame_id: str = BODY_FRAME) -> FixedLayoutCodec:
    """Codec of :func:`navsat_from_position`'s messages: ``encode(t_ns, navsat_values(...))``."""
    return FixedLayoutCodec(lambda values: _navsat_message(values, frame_id), NAVSAT_VALUES)


def position_from_navsat(msg: NavSatFix) -> tuple[float, float, float, float]:
    """``(t_s, latitude_rad, longitude_rad, altitude_m)`` of a ``sensor_msgs/NavSatFix``."""
    latitude = _finite_scalar(msg.latitude, 'NavSatFix.latitude')
    longitude = _finite_scalar(msg.longitude, 'NavSatFix.longitude')
    if abs(latitude) > 90.0:
        raise ValueError(f'NavSatFix.latitude {latitude!r} deg is outside [-90, 90]')
    return (seconds_from_time(msg.header.stamp), math.radians(latitude), math.radians(longitude),
            _finite_scalar(msg.altitude, 'NavSatFix.altitude'))


# -- nav_msgs/Path --------------------------------------------------------------------------------

def path_from_positions(t_s: Any, r_BE_E: Any, dcm_BE: Any | None = None, *,
                        stamp_s: float | None = None, frame_id: str = EARTH_FRAME) -> Path:
    """
    ``nav_msgs/Path`` of ECEF positions ``r_BE_E`` (n, 3) [m] at times ``t_s`` (n,) [s].

    Orientations are those of body FLU relative to ECEF from ``dcm_BE`` (n, 3, 3), or identity
    when None. ``header.stamp`` is ``stamp_s`` (default: the first time).
    """
    times = _finite_array(t_s, 't_s')
    if times.ndim != 1:
        raise ValueError(f't_s must be 1-D, got shape {times.shape}')
    positions = _finite_array(r_BE_E, 'r_BE_E', shape=(times.size, 3))
    msg = Path()
    start = stamp_s if stamp_s is not None else (float(times[0]) if times.size else 0.0)
    msg.header.stamp = time_from_seconds(start)
    msg.header.frame_id = frame_id
    poses = []
    for k in range(times.size):
        pose = PoseStamped()
        pose.header.stamp = time_from_seconds(times[k])
        pose.header.frame_id = frame_id
        x, y, z = (float(c) for c in positions[k])
        orientation = (Quaternion(w=1.0) if dcm_BE is None else _orientation_msg(
            quaternion_from_dcm(_check_rotation(dcm_BE[k], f'dcm_BE[{k}]').T @ FLU_FROM_FRD)))
        pose.pose = Pose(position=Point(x=x, y=y, z=z), orientation=orientation)
        poses.append(pose)
    msg.poses = poses
    return msg


def positions_from_path(msg: Path) -> tuple[np.ndarray, np.ndarray]:
    """``(t_s, r_BE_E)`` of a ``nav_msgs/Path``: times (n,) [s] and positions (n, 3) [m]."""
    times = np.array([seconds_from_time(p.header.stamp) for p in msg.poses])
    positions = np.array([_vector3(p.pose.position, f'Path.poses[{k}].pose.position')
                          for k, p in enumerate(msg.poses)]).reshape(-1, 3)
    return times, positions


# -- diagnostic_msgs/DiagnosticArray --------------------------------------------------------------

#: Level names of ``diagnostic_msgs/DiagnosticStatus`` and their values.
STATUS_LEVELS = {'OK': 0, 'WARN': 1, 'ERROR': 2, 'STALE': 3}
_LEVEL_NAMES = {value: name for name, value in STATUS_LEVELS.items()}


class NodeStatus(NamedTuple):
    """One node's status: sim time [s], name, level name, message and named values (text)."""

    stamp_s: float
    name: str
    level: str
    message: str
    values: dict[str, str]


def _status_text(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, (float, np.floating)):
        return format(float(value), '.17g')
    return str(value)


def diagnostic_array_from_status(name: str, level: str, message: str,
                                 values: Mapping[str, Any] | None = None, *, stamp_s: float,
                                 hardware_id: str = 'aeroassist_ros') -> DiagnosticArray:
    """
    ``diagnostic_msgs/DiagnosticArray`` holding one node's status.

    Parameters
    ----------
    name
        The node's name (``DiagnosticStatus.name``).
    level
        ``OK``, ``WARN``, ``ERROR`` or ``STALE``.
    message
        One line saying what the node is doing or what went wrong.
    values
        Named values (numbers in SI, strings, booleans), sent as text.
    stamp_s
        Sim time of the status [s] (``header.stamp``).
    hardware_id
        ``DiagnosticStatus.hardware_id``.

    """
    if level not in STATUS_LEVELS:
        raise ValueError(f'status level {level!r} is not one of {", ".join(STATUS_LEVELS)}')
    status = DiagnosticStatus(name=name, message=message, hardware_id=hardware_id,
                              level=bytes([STATUS_LEVELS[level]]))
    status.values = [KeyValue(key=str(k), value=_status_text(v))
                     for k, v in (values or {}).items()]
    msg = DiagnosticArray(status=[status])
    msg.header.stamp = time_from_seconds(stamp_s)
    return msg


def status_from_diagnostic_array(msg: Any) -> list[NodeStatus]:
    """
    Extract the statuses of a ``diagnostic_msgs/DiagnosticArray`` (inverse of the above).

    Also accepts the decoded messages of bag readers (whose ``level`` is an int).
    """
    stamp = seconds_from_nanoseconds(int(msg.header.stamp.sec) * NS_PER_S
                                     + int(msg.header.stamp.nanosec))
    out = []
    for status in msg.status:
        level = status.level
        number = level[0] if isinstance(level, (bytes, bytearray)) else int(level)
        out.append(NodeStatus(stamp, str(status.name), _LEVEL_NAMES.get(number, str(number)),
                              str(status.message),
                              {str(kv.key): str(kv.value) for kv in status.values}))
    return out
