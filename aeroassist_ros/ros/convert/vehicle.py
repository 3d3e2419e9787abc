# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The lockstep's messages: ``aeroassist_msgs/VehicleState`` and ``aeroassist_msgs/VehicleControls``.

``VehicleState`` (topics ``state/vector`` and ``initial_state``) carries the core's rigid-body
state x (14 float64 in the core's order, :data:`~aeroassist_ros.core.dynamics.rigid_body.
RIGID_BODY_STATES`: r_BE_E [m, ECEF], v_BE_E [m/s, ECEF axes], q_BE [1, ECEF -> body FRD, scalar
first], omega_BI_B [rad/s, body FRD], mass [kg]), the pulse train's impulse excess [N s] and the
step index k (uint64): the 16 values of the lockstep request, as a float array whose last entry
is k. The body axes stay FRD here, as in the core: the message is the core's state, lossless;
the FLU views are ``state/odometry`` and ``/tf``.

``VehicleControls`` (topic ``controls``) carries the core's control vector u = (thrust [N],
elevator, aileron, rudder [rad]) and the thrust command (throttle [1] or pulse frequency [Hz],
by ``thrust_mode``); the field the mode does not use is 0.

Both are serialized by fixed-layout codecs (bit-exact float64; the step as uint64) and read back
in place, any other layout through rclpy's deserializer with every field checked.
"""

from __future__ import annotations

import math
import struct
from typing import Any

from aeroassist_msgs.msg import VehicleControls, VehicleState
import numpy as np

from .codec import FixedLayoutCodec
from .frames import BODY_FRAME, EARTH_FRAME
from .stamps import nanoseconds_from_time, NS_PER_S, split_nanoseconds, time_from_nanoseconds

__all__ = ['VEHICLE_STATE_FIELDS', 'VEHICLE_CONTROLS_FIELDS', 'VehicleStateCodec',
           'vehicle_state_codec', 'vehicle_state_message', 'values_of_vehicle_state',
           'VehicleControlsCodec', 'vehicle_controls_codec', 'THRUST_MODES']

#: The float64 fields of ``VehicleState`` in serialization order: the 14 rigid-body states (the
#: core's order), then ``impulse_excess``; ``step`` (uint64) follows them.
VEHICLE_STATE_FIELDS = tuple(name for name, kind in
                             VehicleState.get_fields_and_field_types().items()
                             if kind == 'double')
#: The float64 fields of ``VehicleControls`` in serialization order.
VEHICLE_CONTROLS_FIELDS = tuple(name for name, kind in
                                VehicleControls.get_fields_and_field_types().items()
                                if kind == 'double')
#: The core's thrust mode -> ``VehicleControls.thrust_mode``.
THRUST_MODES = {'continuous': VehicleControls.THRUST_CONTINUOUS,
                'pulses': VehicleControls.THRUST_PULSES}
_STEP = struct.Struct('<dQ')
_U64 = struct.Struct('<Q')
_STAMP = struct.Struct('<iI')
_STATE_SIZE = 14


def _state_message(values: np.ndarray) -> VehicleState:
    msg = VehicleState()
    msg.header.frame_id = EARTH_FRAME
    for name, value in zip(VEHICLE_STATE_FIELDS, values[:-1].tolist()):
        setattr(msg, name, value)
    msg.step = int(values[-1])
    return msg


def vehicle_state_message(x: Any, impulse_excess_Ns: float, step: int,
                          t_ns: int) -> VehicleState:
    """
    ``VehicleState`` of core state ``x`` (14 values), impulse excess [N s], step k, at t_ns [ns].

    Raises
    ------
    ValueError
        For a state that does not have 14 values or a negative step.

    """
    x = np.asarray(x, dtype=float)
    if x.shape != (_STATE_SIZE,) or int(step) < 0:
        raise ValueError(f'VehicleState: a state of shape {x.shape} and step {step} (expected '
                         f'({_STATE_SIZE},) and k >= 0)')
    msg = _state_message(np.array([*x, impulse_excess_Ns, float(step)]))
    msg.header.stamp = time_from_nanoseconds(t_ns)
    return msg


def values_of_vehicle_state(msg: Any, topic: str) -> np.ndarray:
    """
    Return the 16 values (x, impulse excess, k) of a ``VehicleState`` object, checked.

    Raises
    ------
    ValueError
        Naming ``topic`` and the field, for a value that is not finite.

    """
    values = np.array([getattr(msg, name) for name in VEHICLE_STATE_FIELDS] + [msg.step],
                      dtype=float)
    for name, value in zip(VEHICLE_STATE_FIELDS, values.tolist()):
        if not math.isfinite(value):
            raise ValueError(f'{topic}: VehicleState.{name} is {value!r}: not a finite number')
    return values


class VehicleStateCodec(FixedLayoutCodec):
    """
    Codec of ``VehicleState`` (``state/vector``, ``initial_state``): 15 float64 then the step.

    :meth:`encode_state` serializes (x, impulse excess, k); :meth:`values` reads the 16 values
    of any serialized ``VehicleState`` (the fixed layout in place, anything else through the
    middleware's deserializer), checked.
    """

    def __init__(self) -> None:
        super().__init__(_state_message, len(VEHICLE_STATE_FIELDS), integers=1)
        if VEHICLE_STATE_FIELDS[_STATE_SIZE:] != ('impulse_excess',) or self.stamp_at != 4:
            raise ValueError(f'aeroassist_msgs/VehicleState: float64 fields '
                             f'{VEHICLE_STATE_FIELDS} (expected 14 states and impulse_excess)')

    def encode_state(self, t_ns: int, x: np.ndarray, impulse_excess_Ns: float,
                     step: int) -> bytes:
        """Serialize state ``x`` (14 float64), impulse excess [N s] and step k, stamped t_ns."""
        block = np.ascontiguousarray(x, dtype='<f8')
        if block.shape != (_STATE_SIZE,):
            raise ValueError(f'VehicleState: a state of shape {block.shape}')
        sec, nanosec = split_nanoseconds(t_ns, 'stamp')
        return b''.join((self._head, _STAMP.pack(sec, nanosec), self._middle, block.tobytes(),
                         _STEP.pack(impulse_excess_Ns, step), self._tail))

    def values(self, data: bytes, topic: str) -> tuple[int, np.ndarray]:
        """
        ``(stamp [ns], 16 values)`` of a serialized ``VehicleState``, checked.

        Raises
        ------
        ValueError
            Naming ``topic`` and the field, for a value that is not finite.

        """
        at = self._values_at
        if (len(data) == self.length and data[:4] == self._head
                and data[12:at] == self._middle and data[at + 128:] == self._tail):
            # The fixed layout, read in place: 15 float64, then the uint64 step.
            values = np.empty(16)
            values[:15] = np.frombuffer(data, dtype='<f8', count=15, offset=at)
            step = _U64.unpack_from(data, at + 120)[0]
            values[15] = step
            sec, nanosec = _STAMP.unpack_from(data, 4)
            if step < 2**53 and np.isfinite(values[:15]).all():
                return sec * NS_PER_S + nanosec, values
        msg = self.message(data)
        return nanoseconds_from_time(msg.header.stamp), values_of_vehicle_state(msg, topic)


def vehicle_state_codec() -> VehicleStateCodec:
    """Codec of ``aeroassist_msgs/VehicleState`` (see :class:`VehicleStateCodec`)."""
    return VehicleStateCodec()


class VehicleControlsCodec(FixedLayoutCodec):
    """
    Codec of ``VehicleControls`` from the core's controls (``controls``, the lockstep reply).

    :meth:`encode_controls` serializes the five values (thrust N, elevator, aileron, rudder rad,
    throttle or pulse frequency); :meth:`values` reads them back from any serialized
    ``VehicleControls`` of that mode, checked.

    Parameters
    ----------
    thrust_mode
        The run's thrust mode, ``continuous`` (the fifth value is the throttle [1]) or
        ``pulses`` (the pulse frequency [Hz]).

    """

    def __init__(self, thrust_mode: str) -> None:
        if thrust_mode not in THRUST_MODES:
            raise ValueError(f'thrust mode {thrust_mode!r}: expected one of {list(THRUST_MODES)}')
        self.thrust_mode = THRUST_MODES[thrust_mode]
        command = 'pulse_frequency' if thrust_mode == 'pulses' else 'throttle'
        #: The names of the five values, in order (those of the ``control/*`` histories).
        self.names = ('thrust', 'elevator', 'aileron', 'rudder', command)
        #: Field index in :data:`VEHICLE_CONTROLS_FIELDS` of each of the five values.
        self._take = np.array([VEHICLE_CONTROLS_FIELDS.index(n) for n in self.names])
        self._row = np.zeros(len(VEHICLE_CONTROLS_FIELDS))
        mode = self.thrust_mode

        def build(values: np.ndarray) -> VehicleControls:
            msg = VehicleControls()
            msg.header.frame_id = BODY_FRAME
            msg.thrust_mode = mode
            for name, value in zip(VEHICLE_CONTROLS_FIELDS, values.tolist()):
                setattr(msg, name, value)
            return msg
        super().__init__(build, len(VEHICLE_CONTROLS_FIELDS))
        if self.size != 6 or self.stamp_at != 4:
            raise ValueError(f'aeroassist_msgs/VehicleControls: float64 fields '
                             f'{VEHICLE_CONTROLS_FIELDS} (expected 6, after the header)')

    def encode_controls(self, t_ns: int, values: Any) -> bytes:
        """Serialize the five control values (see the class notes) stamped ``t_ns`` [ns]."""
        row = self._row
        row[self._take] = values
        return self.encode(t_ns, row)

    def values(self, data: bytes, topic: str) -> tuple[int, np.ndarray]:
        """
        ``(stamp [ns], the five values)`` of a serialized ``VehicleControls``, checked.

        Raises
        ------
        ValueError
            Naming ``topic`` and the field, for a value that is not finite or another thrust
            mode.

        """
        at = self._values_at
        if (len(data) == self.length and data[:4] == self._head
                and data[12:at] == self._middle and data[at + 48:] == self._tail):
            # The fixed layout (this thrust mode), read in place.
            values = np.frombuffer(data, dtype='<f8', count=6, offset=at)[self._take]
            if np.isfinite(values).all():
                sec, nanosec = _STAMP.unpack_from(data, 4)
                return sec * NS_PER_S + nanosec, values
        msg = self.message(data)
        if msg.thrust_mode != self.thrust_mode:
            raise ValueError(f'{topic}: VehicleControls.thrust_mode is {msg.thrust_mode}, the '
                             f'run flies {self.thrust_mode} ({self.names[-1]})')
        values = np.array([getattr(msg, name) for name in self.names], dtype=float)
        for name, value in zip(self.names, values.tolist()):
            if not math.isfinite(value):
                raise ValueError(f'{topic}: VehicleControls.{name} is {value!r}: not a finite '
                                 'number')
        return nanoseconds_from_time(msg.header.stamp), values


def vehicle_controls_codec(thrust_mode: str) -> VehicleControlsCodec:
    """Codec of ``aeroassist_msgs/VehicleControls`` (see :class:`VehicleControlsCodec`)."""
    return VehicleControlsCodec(thrust_mode)
