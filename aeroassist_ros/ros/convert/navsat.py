# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Positions as ``sensor_msgs/NavSatFix``: WGS-84 geodetic coordinates of an ECEF position.

What a NavSatFix means (REP-145, the message's definition): geodetic latitude and longitude in
degrees and the height above the WGS-84 ellipsoid in metres (:func:`geodetic_from_ecef` and its
inverse :func:`ecef_from_geodetic`). The package's own outputs stay on its spherical Earth
(geocentric latitude, altitude above the sphere, in ``state/flight``).
"""

from __future__ import annotations

import array
import math
from typing import Any

import numpy as np
from sensor_msgs.msg import NavSatFix, NavSatStatus

from .checks import finite_scalar
from .codec import FixedLayoutCodec
from .frames import BODY_FRAME
from .stamps import seconds_from_time, time_from_seconds

__all__ = ['WGS84_A_M', 'WGS84_F', 'WGS84_E2', 'geodetic_from_ecef', 'ecef_from_geodetic',
           'NAVSAT_VALUES', 'navsat_values', 'navsat_from_position', 'navsat_codec',
           'position_from_navsat']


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
    x, y, z = (finite_scalar(float(v), 'r_E_m') for v in r_E_m)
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
    values[0] = math.degrees(finite_scalar(latitude_rad, 'latitude_rad'))
    values[1] = math.degrees(finite_scalar(longitude_rad, 'longitude_rad'))
    values[2] = finite_scalar(altitude_m, 'altitude_m')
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
    latitude = finite_scalar(msg.latitude, 'NavSatFix.latitude')
    longitude = finite_scalar(msg.longitude, 'NavSatFix.longitude')
    if abs(latitude) > 90.0:
        raise ValueError(f'NavSatFix.latitude {latitude!r} deg is outside [-90, 90]')
    return (seconds_from_time(msg.header.stamp), math.radians(latitude), math.radians(longitude),
            finite_scalar(msg.altitude, 'NavSatFix.altitude'))
