# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The vehicle: a validated vehicle file (:mod:`.vehicle_config`) and the models built from it.

:func:`load_vehicle` reads ``config/vehicles/<name>.yaml`` and builds its aerodynamic model
(:class:`~.aero.TransitionAerodynamics`; the file's ``aerodynamics.model`` chooses its variant);
:class:`Vehicle` bundles the two.
"""

from __future__ import annotations

from collections.abc import Mapping
import dataclasses
from pathlib import Path
from typing import Any

from .aero import TransitionAerodynamics
from .vehicle_config import (ControlSurfaces, Heating, load_vehicle_config, MassProperties,
                             Propulsion, VehicleConfig)

__all__ = ['Vehicle', 'load_vehicle', 'vehicle_from_config']


@dataclasses.dataclass(frozen=True)
class Vehicle:
    """
    A validated vehicle configuration and its aerodynamic model.

    Attributes
    ----------
    config
        The configuration.
    aerodynamics
        Its :class:`~.aerodynamics.TransitionAerodynamics` (implements
        :class:`~.interfaces.AerodynamicModel`).

    """

    config: VehicleConfig
    aerodynamics: TransitionAerodynamics

    @property
    def name(self) -> str:
        """Short name of the vehicle."""
        return self.config.name

    @property
    def mass(self) -> MassProperties:
        """Mass properties section."""
        return self.config.mass

    @property
    def propulsion(self) -> Propulsion:
        """Propulsion section."""
        return self.config.propulsion

    @property
    def heating(self) -> Heating:
        """Heating section (limits)."""
        return self.config.heating

    @property
    def control_surfaces(self) -> ControlSurfaces:
        """Control-surface section (limits and rates)."""
        return self.config.control_surfaces


def load_vehicle(name_or_path: str | Path = 'reference_spacecraft',
                 overrides: Mapping[str, Any] | list[str] | None = None) -> Vehicle:
    """
    Load a vehicle by name (``config/vehicles/<name>.yaml``) or path and build its model.

    Parameters
    ----------
    name_or_path
        Vehicle name or path to a YAML file.
    overrides
        Optional dotted-key overrides (``{'heating.emissivity': 0.8}`` or
        ``['heating.emissivity=0.8']``).

    """
    return vehicle_from_config(load_vehicle_config(name_or_path, overrides))


def vehicle_from_config(config: VehicleConfig) -> Vehicle:
    """Bundle a configuration with its aerodynamic model."""
    return Vehicle(config, TransitionAerodynamics(config))
