# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The flight outputs at the boundary: ``aeroassist_msgs/msg/FlightOutputs`` (topic state/flight).

The core's flight vector (:class:`aeroassist_ros.core.dynamics.outputs.FlightOutputs`: the
rigid-body model's outputs then heat rate and wall temperature, by name) goes into the message's
fields of the same names (SI, radians), followed by the vehicle's heating limits. The message's
fields are named like the core's outputs, so nothing is renamed; a model output the message has
no field for is refused, and a field the model does not give (a model without atmosphere has no
Mach or Knudsen number) is NaN.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from aeroassist_msgs.msg import FlightOutputs
import numpy as np

from .codec import FixedLayoutCodec
from .frames import EARTH_FRAME

__all__ = ['FLIGHT_OUTPUT_FIELDS', 'FLIGHT_LIMIT_FIELDS', 'FlightOutputsCodec',
           'flight_outputs_codec']

#: The run-constant fields at the end of the message: the vehicle's heating limits.
FLIGHT_LIMIT_FIELDS = ('heat_rate_limit', 'wall_temperature_limit')
#: The message's float64 fields in the order they are serialized (outputs, then the limits).
FLIGHT_OUTPUT_FIELDS = tuple(name for name, kind in
                             FlightOutputs.get_fields_and_field_types().items()
                             if kind == 'double')


class FlightOutputsCodec(FixedLayoutCodec):
    """
    Codec of ``FlightOutputs`` from the core's flight vector (named values, SI).

    Parameters
    ----------
    names
        Names of the flight vector's values, in order (``FlightOutputs.names`` of the core).
    heat_rate_limit_W_m2, wall_temperature_limit_K
        The vehicle's limits [W/m^2], [K], published in every message.

    Raises
    ------
    ValueError
        For a name that is not a field of the message.

    """

    def __init__(self, names: Sequence[str], heat_rate_limit_W_m2: float,
                 wall_temperature_limit_K: float) -> None:
        outputs = FLIGHT_OUTPUT_FIELDS[:-len(FLIGHT_LIMIT_FIELDS)]
        unknown = [name for name in names if name not in outputs]
        if unknown:
            raise ValueError(f'flight outputs {unknown} have no field in '
                             f'aeroassist_msgs/msg/FlightOutputs (fields: {list(outputs)})')
        self.names = tuple(names)
        position = {name: i for i, name in enumerate(self.names)}
        #: For each output field, the index of its value in the flight vector (-1: NaN).
        self._take = np.array([position.get(name, -1) for name in outputs])
        self._row = np.full(len(FLIGHT_OUTPUT_FIELDS), np.nan)
        self._row[len(outputs):] = (float(heat_rate_limit_W_m2), float(wall_temperature_limit_K))
        self._given = self._take >= 0
        #: The flight vector is the message's field order (the core's order: a slice copy).
        self._in_order = self.names == outputs
        super().__init__(_flight_message, len(FLIGHT_OUTPUT_FIELDS))

    def encode_outputs(self, t_ns: int, values: Any) -> bytes:
        """Serialize the flight vector ``values`` (in ``names`` order) stamped ``t_ns`` [ns]."""
        row = self._row
        if self._in_order:
            row[:self._take.size] = values
        else:
            row[:self._take.size][self._given] = np.asarray(values, dtype=float)[
                self._take[self._given]]
        return self.encode(t_ns, row)


def _flight_message(values: np.ndarray) -> Any:
    msg = FlightOutputs()
    msg.header.frame_id = EARTH_FRAME
    for name, value in zip(FLIGHT_OUTPUT_FIELDS, values.tolist()):
        setattr(msg, name, value)
    return msg


def flight_outputs_codec(names: Sequence[str], heat_rate_limit_W_m2: float,
                         wall_temperature_limit_K: float) -> FlightOutputsCodec:
    """Codec of ``aeroassist_msgs/msg/FlightOutputs`` (see :class:`FlightOutputsCodec`)."""
    return FlightOutputsCodec(names, heat_rate_limit_W_m2, wall_temperature_limit_K)
