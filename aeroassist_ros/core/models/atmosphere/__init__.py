# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Atmosphere models (DESIGN.md section 4.3) and the one place an atmosphere is built.

Every model implements :class:`~aeroassist_ros.core.models.interfaces.AtmosphereModel`:
``properties(h)`` takes a geometric altitude [m] as a float, a numpy array or a CasADi SX/MX/DM
expression and returns :class:`~aeroassist_ros.core.models.interfaces.AtmosphereProperties` of
the same kind. The families:

- :mod:`.us76` -- the US Standard Atmosphere 1976 (the default; with its corrections and its
  interpolation documented there);
- :mod:`.exponential` -- rho0 exp(-h / H) (Betts' Space Shuttle benchmark);
- :mod:`.scaled` -- any of them with its density scaled by a constant factor (what-if runs).

:func:`build_atmosphere` builds the one selected by an :class:`AtmosphereConfig` (the scenario
key ``atmosphere``: ``atmosphere.model``, ``atmosphere.density_scale`` and the family's own
settings); nothing else in the package constructs an atmosphere for a run.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import casadi as ca

from .exponential import (BETTS_SHUTTLE_DENSITY_KG_M3, BETTS_SHUTTLE_SCALE_HEIGHT_M,
                          ExponentialAtmosphere, ExponentialConfig)
from .scaled import ScaledAtmosphere
from .us76 import (EXTRAPOLATION_CEILING_M, us76_knots, US76_MAX_ALTITUDE_M,
                   US76_MIN_ALTITUDE_M, us76_table, US76Atmosphere, US76Config, US76Table)
from ..interfaces import AtmosphereModel, AtmosphereProperties
from ...config.params import Config, param

__all__ = [
    'AtmosphereConfig', 'BETTS_SHUTTLE_DENSITY_KG_M3', 'BETTS_SHUTTLE_SCALE_HEIGHT_M',
    'EXTRAPOLATION_CEILING_M', 'ExponentialAtmosphere', 'ExponentialConfig', 'ScaledAtmosphere',
    'US76_MAX_ALTITUDE_M', 'US76_MIN_ALTITUDE_M', 'US76Atmosphere', 'US76Config', 'US76Table',
    'atmosphere_function', 'build_atmosphere', 'us76_knots', 'us76_table',
]


@dataclasses.dataclass(frozen=True)
class AtmosphereConfig(Config):
    """Choice of atmosphere model and its parameters (YAML key ``atmosphere``)."""

    KIND = 'atmosphere'

    model: str = param('us76', unit='1', choices=('us76', 'exponential'),
                       description='Atmosphere model: US Standard Atmosphere 1976 or exponential')
    density_scale: float = param(
        1.0, unit='1', minimum=1e-3, maximum=1e3,
        description='Factor on the density (and pressure) of the model at every altitude; 1 = '
                    'the model itself (what-if runs: 1.1 = 10 % denser)')
    us76: US76Config = dataclasses.field(default_factory=US76Config)
    exponential: ExponentialConfig = dataclasses.field(default_factory=ExponentialConfig)


def build_atmosphere(config: AtmosphereConfig | None = None) -> AtmosphereModel:
    """
    Build the atmosphere selected by ``config`` (default: US76 with its default settings).

    ``config.model`` picks the family; a ``density_scale`` other than 1 wraps it in a
    :class:`ScaledAtmosphere`. US76 tables are cached per configuration, so building the
    default twice costs nothing.
    """
    config = AtmosphereConfig() if config is None else config
    base: AtmosphereModel
    if config.model == 'us76':
        base = US76Atmosphere(config.us76)
    else:
        base = ExponentialAtmosphere.from_config(config.exponential)
    if config.density_scale != 1.0:
        return ScaledAtmosphere(base, config.density_scale)
    return base


def atmosphere_function(model: AtmosphereModel, symbol: Any = ca.SX,
                        name: str = 'atmosphere') -> ca.Function:
    """
    Build the CasADi Function ``altitude_m -> (density_kg_m3, temperature_K, ...)``.

    Works for any :class:`AtmosphereModel`. Outputs are named like the fields of
    :class:`AtmosphereProperties`; ``symbol`` is ``ca.SX`` or ``ca.MX``.
    """
    h = symbol.sym('altitude_m')
    props = model.properties(h)
    return ca.Function(name, [h], list(props), ['altitude_m'], list(AtmosphereProperties._fields))
