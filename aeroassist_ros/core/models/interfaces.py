# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The small interfaces the model families sit behind (atmosphere, aerodynamics, heating).

A user plugs in another vehicle or another atmosphere by providing an object with these methods;
the equations of motion, the planner and the inverse simulation use nothing else. Every method
takes floats, numpy arrays or CasADi symbols (see :mod:`aeroassist_ros.core.numerics.ops`) and
returns
the same kind.
"""

from __future__ import annotations

from typing import Any, NamedTuple, Protocol, runtime_checkable


class AtmosphereProperties(NamedTuple):
    """Free-stream properties at one altitude (SI)."""

    density_kg_m3: Any
    temperature_K: Any
    pressure_Pa: Any
    speed_of_sound_m_s: Any
    mean_free_path_m: Any
    #: Ratio of specific heats used for the speed of sound and the molecular speed ratio.
    ratio_of_specific_heats: Any


@runtime_checkable
class AtmosphereModel(Protocol):
    """Atmosphere as a function of geometric altitude above the spherical Earth."""

    def properties(self, altitude_m: Any) -> AtmosphereProperties:
        """Free-stream properties at ``altitude_m`` [m] (float, array or CasADi symbol)."""
        ...


class AeroCoefficients(NamedTuple):
    """
    Aerodynamic force and moment coefficients in body FRD axes, moments about the c.g.

    Force = q S (C_X, C_Y, C_Z); moment = q S l (C_mx, C_my, C_mz), with q the dynamic pressure,
    S the reference area and l the moment reference length of the model.
    """

    C_X: Any
    C_Y: Any
    C_Z: Any
    C_mx: Any
    C_my: Any
    C_mz: Any


class ControlDeflections(NamedTuple):
    """Control-surface deflections [rad]; sign conventions in the aerodynamics module."""

    elevator_rad: Any = 0.0
    aileron_rad: Any = 0.0
    rudder_rad: Any = 0.0


@runtime_checkable
class AerodynamicModel(Protocol):
    """Aerodynamic and aerothermodynamic model of one vehicle."""

    reference_area_m2: float
    moment_reference_length_m: float
    knudsen_reference_length_m: float

    def coefficients(self, alpha_rad: Any, beta_rad: Any, mach: Any, knudsen: Any,
                     controls: ControlDeflections = ControlDeflections(),
                     freestream_temperature_K: Any = 200.0) -> AeroCoefficients:
        """Return the total body-axis coefficients: clean body plus control-surface increments."""
        ...

    def heat_rate_W_m2(self, density_kg_m3: Any, speed_m_s: Any, mach: Any, knudsen: Any,
                       freestream_temperature_K: Any = 200.0) -> Any:
        """Stagnation-region convective heat-transfer rate [W/m^2]."""
        ...

    def wall_temperature_K(self, heat_rate_W_m2: Any) -> Any:
        """Radiative-equilibrium wall temperature [K] for a heat rate [W/m^2]."""
        ...
