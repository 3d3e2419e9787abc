# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Named, unit-tagged time series and the analysis layer's error.

A :class:`Series` is a name, a unit, times and values, SI as recorded; :meth:`Series.to`
converts for display (deg, km, kN, W/cm^2) with the linear factors of :func:`convert`, and
:data:`DISPLAY` gives each quantity's symbol and display unit. :class:`AnalysisError` is what
every module of :mod:`aeroassist_ros.analysis` raises for a run that cannot be read or lacks
what an analysis needs.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

__all__ = ['AnalysisError', 'DISPLAY', 'Series', 'convert', 'display_label']


class AnalysisError(ValueError):
    """A run cannot be read or does not hold what an analysis needs (the message says what)."""


#: Linear unit conversions (from, to) -> factor; 'to' = factor * 'from'.
_FACTORS: dict[tuple[str, str], float] = {
    ('rad', 'deg'): 180.0 / math.pi,
    ('rad/s', 'deg/s'): 180.0 / math.pi,
    ('m', 'km'): 1e-3,
    ('N', 'kN'): 1e-3,
    ('W/m^2', 'W/cm^2'): 1e-4,
    ('kg', 't'): 1e-3,
    ('1', '%'): 100.0,
    ('s', 'min'): 1.0 / 60.0,
    ('Pa', 'kPa'): 1e-3,
}


def convert(values: Any, from_unit: str, to_unit: str) -> np.ndarray:
    """
    Convert values between two units of :data:`_FACTORS` (or return them for equal units).

    Raises
    ------
    AnalysisError
        For a pair of units without a known conversion.

    """
    array = np.asarray(values, dtype=float)
    if from_unit == to_unit:
        return array
    if (from_unit, to_unit) in _FACTORS:
        return array * _FACTORS[from_unit, to_unit]
    if (to_unit, from_unit) in _FACTORS:
        return array / _FACTORS[to_unit, from_unit]
    raise AnalysisError(f'no conversion from {from_unit!r} to {to_unit!r}')


#: Display symbol (matplotlib mathtext) and display unit of each quantity name.
DISPLAY: dict[str, tuple[str, str]] = {
    'speed': ('$V$', 'm/s'),
    'altitude': ('$h$', 'km'),
    'radius': ('$R$', 'km'),
    'angle_of_attack': (r'$\alpha$', 'deg'),
    'sideslip': (r'$\beta$', 'deg'),
    'bank_angle': (r'$\sigma$', 'deg'),
    'roll': (r'$\chi$', 'deg'),
    'pitch': (r'$\theta$', 'deg'),
    'yaw': (r'$\psi$', 'deg'),
    'roll_rate': ('$p$', 'deg/s'),
    'pitch_rate': ('$q$', 'deg/s'),
    'yaw_rate': ('$r$', 'deg/s'),
    'roll_rate_law': ('$p$', 'deg/s'),
    'latitude': ('$N$', 'deg'),
    'longitude': ('$E$', 'deg'),
    'flight_path_angle': (r'$\gamma$', 'deg'),
    'heading': (r'$\psi_v$', 'deg'),
    'inclination_change': (r'$\Delta i$', 'deg'),
    'inclination_change_relative': (r'$\Delta i_{rel}$', 'deg'),
    'mass': ('$m$', 'kg'),
    'propellant_used': ('$m_p$', 'kg'),
    'thrust': ('$T$', 'kN'),
    'throttle': (r'$\delta_T$', '1'),
    'pulse_frequency': (r'$\nu_T$', 'Hz'),
    'elevator': (r'$\delta_e$', 'deg'),
    'aileron': (r'$\delta_a$', 'deg'),
    'rudder': (r'$\delta_r$', 'deg'),
    'heat_rate': (r'$\dot q$', 'W/cm^2'),
    'wall_temperature': ('$T_w$', 'K'),
    'lift_to_drag': ('$L/D$', '1'),
    'max_lift_to_drag': (r'$(L/D)_{max}$', '1'),
    'alpha_max_lift_to_drag': (r'$\alpha[(L/D)_{max}]$', 'deg'),
    'dynamic_pressure': (r'$\bar q$', 'Pa'),
    'mach': ('$M$', '1'),
    'knudsen': ('$Kn$', '1'),
    'cost': ('$J$', '1'),
}


def display_label(name: str, unit: str | None = None) -> str:
    """Axis label ``symbol [unit]`` of a quantity (its display unit unless one is given)."""
    symbol, default_unit = DISPLAY.get(name, (name.replace('_', ' '), ''))
    unit = default_unit if unit is None else unit
    shown = unit.replace('^2', '$^2$') if unit else ''
    return f'{symbol} [{shown}]' if shown and shown != '1' else symbol


@dataclasses.dataclass(frozen=True)
class Series:
    """
    One named time series: ``values[k]`` at ``t[k]`` [s], in ``unit``.

    Parameters
    ----------
    name
        Quantity name (``speed``, ``elevator``, ``heat_rate`` ...; see :data:`DISPLAY`).
    unit
        Unit of ``values`` (SI as recorded, or a display unit after :meth:`to`).
    t
        Times [s], shape (n,).
    values
        Values, shape (n,) or (n, k).
    key
        The histories key it was read from ('' for a derived series).

    """

    name: str
    unit: str
    t: np.ndarray
    values: np.ndarray
    key: str = ''

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        values = np.asarray(self.values, dtype=float)
        if t.ndim != 1 or values.ndim < 1 or values.shape[0] != t.shape[0]:
            raise AnalysisError(f'series {self.name!r}: {values.shape[0] if values.ndim else 0} '
                                f'values for {t.shape[0] if t.ndim else 0} times')
        object.__setattr__(self, 't', t)
        object.__setattr__(self, 'values', values)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def to(self, unit: str) -> Series:
        """Return the same series in another unit (:func:`convert`)."""
        return dataclasses.replace(self, unit=unit, values=convert(self.values, self.unit, unit))

    def display(self) -> Series:
        """Return the series in its display unit (:data:`DISPLAY`; unchanged if not listed)."""
        unit = DISPLAY.get(self.name, ('', self.unit))[1]
        try:
            return self.to(unit)
        except AnalysisError:
            return self

    @property
    def label(self) -> str:
        """Axis label in the series' own unit."""
        return display_label(self.name, self.unit)

    def at(self, t: Any) -> np.ndarray:
        """Values linearly interpolated at times ``t`` (held constant outside the series)."""
        if len(self) == 0:
            raise AnalysisError(f'series {self.name!r} is empty')
        return np.interp(np.asarray(t, dtype=float), self.t, self.values)

    def window(self, start_s: float, end_s: float) -> Series:
        """Return the samples with ``start_s <= t <= end_s``."""
        mask = (self.t >= start_s) & (self.t <= end_s)
        return dataclasses.replace(self, t=self.t[mask], values=self.values[mask])

    def finite(self) -> Series:
        """Return the samples with finite values (drops NaN gaps: (L/D)max in the coasts)."""
        mask = np.all(np.isfinite(self.values.reshape(len(self), -1)), axis=1)
        return dataclasses.replace(self, t=self.t[mask], values=self.values[mask])

    def max_abs(self) -> float:
        """Largest absolute value (0 for an empty series)."""
        return float(np.max(np.abs(self.values))) if len(self) else 0.0
