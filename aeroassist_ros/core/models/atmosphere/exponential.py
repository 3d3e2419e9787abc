# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The exponential atmosphere.

rho = rho0 exp(-h / H) at all altitudes, with constant temperature, molar mass and gamma; used for
Betts' Space Shuttle reentry benchmark (J. T. Betts, *Practical Methods for Optimal Control and
Estimation Using Nonlinear Programming*, 2nd ed., SIAM 2010, section 6.1: rho0 = 0.002378
slug/ft^3, H = 23 800 ft), see :meth:`ExponentialAtmosphere.betts_shuttle`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .us76 import (AIR_GAMMA, COLLISION_DIAMETER_M, GAS_CONSTANT_J_MOL_K,
                   SEA_LEVEL_MOLAR_MASS_KG_MOL)
from ..interfaces import AtmosphereProperties
from ...config.params import Config, param
from ...earth.constants import BOLTZMANN_J_K
from ...numerics.ops import ops_for

__all__ = ['BETTS_SHUTTLE_DENSITY_KG_M3', 'BETTS_SHUTTLE_SCALE_HEIGHT_M', 'ExponentialAtmosphere',
           'ExponentialConfig', 'FOOT_M', 'SLUG_KG']

#: Exact unit conversions (international foot, slug = lbf s^2/ft).
FOOT_M = 0.3048
SLUG_KG = 14.593902937206364
#: Betts' Space Shuttle reentry atmosphere (Betts 2010, section 6.1), converted to SI.
BETTS_SHUTTLE_DENSITY_KG_M3 = 0.002378 * SLUG_KG / FOOT_M**3
BETTS_SHUTTLE_SCALE_HEIGHT_M = 23_800.0 * FOOT_M


@dataclasses.dataclass(frozen=True)
class ExponentialConfig(Config):
    """Parameters of :class:`ExponentialAtmosphere` (defaults: Betts' Space Shuttle problem)."""

    rho0_kg_m3: float = param(
        BETTS_SHUTTLE_DENSITY_KG_M3, unit='kg/m^3', minimum=1e-300,
        description='Density at zero altitude (Betts: 0.002378 slug/ft^3)')
    scale_height_m: float = param(
        BETTS_SHUTTLE_SCALE_HEIGHT_M, unit='m', minimum=1.0,
        description='Density scale height H in rho0 exp(-h/H) (Betts: 23800 ft)')
    temperature_K: float = param(
        288.15, unit='K', minimum=1.0, description='Constant temperature')
    molar_mass_kg_mol: float = param(
        SEA_LEVEL_MOLAR_MASS_KG_MOL, unit='kg/mol', minimum=1e-4, maximum=1.0,
        description='Constant mean molar mass (US76 M0 by default)')
    ratio_of_specific_heats: float = param(
        AIR_GAMMA, unit='1', minimum=1.0001, maximum=1.6667,
        description='Constant ratio of specific heats gamma')


class ExponentialAtmosphere:
    """
    Exponential density law rho = rho0 exp(-h / H) with constant temperature and composition.

    Parameters
    ----------
    rho0_kg_m3
        Density at zero altitude [kg/m^3].
    scale_height_m
        Density scale height H [m].
    temperature_K
        Constant temperature [K] (for pressure, speed of sound and mean free path).
    molar_mass_kg_mol
        Constant mean molar mass [kg/mol].
    ratio_of_specific_heats
        Constant gamma; the speed of sound is sqrt(gamma R* T / M).

    Notes
    -----
    Valid at every altitude (the law is the model). Pressure p = rho R* T / M; mean free path
    lambda = sqrt(2) k T / (2 pi sigma^2 p) with the US76 collision diameter sigma = 3.65e-10 m.
    Betts' Space Shuttle values: :meth:`betts_shuttle`.

    """

    def __init__(self, rho0_kg_m3: float, scale_height_m: float, temperature_K: float = 288.15,
                 molar_mass_kg_mol: float = SEA_LEVEL_MOLAR_MASS_KG_MOL,
                 ratio_of_specific_heats: float = AIR_GAMMA) -> None:
        self.config = ExponentialConfig(
            rho0_kg_m3=rho0_kg_m3, scale_height_m=scale_height_m, temperature_K=temperature_K,
            molar_mass_kg_mol=molar_mass_kg_mol, ratio_of_specific_heats=ratio_of_specific_heats)
        c = self.config
        self._specific_gas_constant = GAS_CONSTANT_J_MOL_K / c.molar_mass_kg_mol
        self._speed_of_sound = math.sqrt(
            c.ratio_of_specific_heats * self._specific_gas_constant * c.temperature_K)
        # lambda = sqrt(2) k T / (2 pi sigma^2 p) = _mfp_density / rho
        self._mfp_density = math.sqrt(2.0) * BOLTZMANN_J_K / (
            2.0 * math.pi * COLLISION_DIAMETER_M**2 * self._specific_gas_constant)

    @classmethod
    def from_config(cls, config: ExponentialConfig) -> ExponentialAtmosphere:
        """Build from an :class:`ExponentialConfig`."""
        return cls(**dataclasses.asdict(config))

    @classmethod
    def betts_shuttle(cls) -> ExponentialAtmosphere:
        """Betts' Space Shuttle reentry atmosphere: 0.002378 slug/ft^3, H = 23 800 ft (SI)."""
        return cls(BETTS_SHUTTLE_DENSITY_KG_M3, BETTS_SHUTTLE_SCALE_HEIGHT_M)

    def properties(self, altitude_m: Any) -> AtmosphereProperties:
        """Free-stream properties at altitude ``altitude_m`` [m] (float, array or CasADi)."""
        xp = ops_for(altitude_m)
        if not xp.symbolic:
            altitude_m = np.asarray(altitude_m, dtype=float) if np.ndim(altitude_m) else \
                float(altitude_m)
            if not np.all(np.isfinite(altitude_m)):
                raise ValueError(f'altitude_m: must be finite, got {altitude_m!r}')
        c = self.config
        density = c.rho0_kg_m3 * xp.exp(-altitude_m / c.scale_height_m)
        zero = 0.0 * altitude_m  # gives the constants the kind and shape of the input
        return AtmosphereProperties(
            density_kg_m3=density, temperature_K=zero + c.temperature_K,
            pressure_Pa=density * (self._specific_gas_constant * c.temperature_K),
            speed_of_sound_m_s=zero + self._speed_of_sound,
            mean_free_path_m=self._mfp_density / density,
            ratio_of_specific_heats=zero + c.ratio_of_specific_heats)
