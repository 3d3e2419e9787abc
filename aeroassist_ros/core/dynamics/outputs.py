# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The flight outputs of a state: the equations' outputs and the stagnation heating, written once.

:func:`stagnation_heating` is written against :mod:`aeroassist_ros.core.numerics.ops`, like the
other models: numerically (:func:`heating_along`, the histories of a core-only run) and
symbolically (:func:`heating_function`, the ``casadi.Function`` the graph's dynamics node
compiles) it is the same code. The heating of a point: the atmosphere at the altitude, the Mach
number floored at 1, the Knudsen number on the vehicle's reference length, then the vehicle's
heating model (stagnation heat rate and radiative-equilibrium wall temperature).
:class:`FlightOutputs` evaluates everything a state's ``state/flight`` carries, the rigid-body
model's outputs followed by :data:`HEATING_OUTPUTS`.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from .common import BufferedFunction, flight_condition
from ..models.interfaces import AerodynamicModel, AtmosphereModel
from ..numerics.compiled import compile_function
from ..numerics.ops import ops_for

__all__ = ['HEATING_OUTPUTS', 'FlightOutputs', 'heating_along', 'heating_function',
           'stagnation_heating']

#: Names of the heating outputs, after the model's outputs in a flight vector.
HEATING_OUTPUTS = ('heat_rate', 'wall_temperature')


def stagnation_heating(atmosphere: AtmosphereModel, aerodynamics: AerodynamicModel,
                       altitude_m: Any, speed_m_s: Any) -> tuple[Any, Any]:
    """
    Stagnation heat rate [W/m^2] and radiative-equilibrium wall temperature [K] at a point.

    ``speed_m_s`` is the Earth-relative (air-relative) speed; the Mach number is floored at 1
    (the heating models are hypersonic). Numeric (floats, arrays) or symbolic (CasADi).
    """
    xp = ops_for(altitude_m, speed_m_s)
    condition = flight_condition(atmosphere, aerodynamics, altitude_m, speed_m_s)
    mach = xp.fmax(condition.mach, 1.0)
    heat = aerodynamics.heat_rate_W_m2(condition.density_kg_m3, speed_m_s, mach,
                                       condition.knudsen, condition.temperature_K)
    return heat, aerodynamics.wall_temperature_K(heat)


def heating_along(vehicle: Any, atmosphere: AtmosphereModel, altitude_m: np.ndarray,
                  speed_m_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Stagnation heat rate [W/m^2] and radiative-equilibrium wall temperature [K] along a path."""
    altitude = np.asarray(altitude_m, dtype=float)
    speed = np.asarray(speed_m_s, dtype=float)
    if altitude.size == 0:
        return np.zeros(0), np.zeros(0)
    heat, wall = stagnation_heating(atmosphere, vehicle.aerodynamics, altitude, speed)
    return np.asarray(heat, dtype=float), np.asarray(wall, dtype=float)


def heating_function(vehicle: Any, atmosphere: AtmosphereModel) -> ca.Function:
    """
    ``casadi.Function`` (altitude [m], speed [m/s]) -> (heat rate [W/m^2], wall temperature [K]).

    :func:`stagnation_heating` symbolically: a few microseconds per state where the numpy path
    takes a hundred; the two agree to about 1e-11 (a test checks).
    """
    altitude, speed = ca.SX.sym('altitude'), ca.SX.sym('speed')
    heat, wall = stagnation_heating(atmosphere, vehicle.aerodynamics, altitude, speed)
    return ca.Function('stagnation_heating', [altitude, speed], [heat, wall],
                       ['altitude', 'speed'], ['heat_rate', 'wall_temperature'])


class FlightOutputs:
    """
    The flight vector of a state: the model's outputs, then heat rate and wall temperature.

    Compiled like the inverse engine's functions (same numbers, a few times faster); one call
    costs a few microseconds. Not re-entrant (one instance per thread).

    Parameters
    ----------
    model
        The rigid-body model (its outputs and atmosphere).
    vehicle
        The vehicle (its heating model).

    """

    def __init__(self, model: Any, vehicle: Any) -> None:
        #: Names of the flight vector's values, in order.
        self.names = (*model.output_names, *HEATING_OUTPUTS)
        self._outputs = BufferedFunction(compile_function(model.outputs_function()))
        self._heating = BufferedFunction(compile_function(heating_function(vehicle,
                                                                           model.atmosphere)))
        self._altitude = model.output_names.index('altitude')
        self._speed = model.output_names.index('speed')
        self._n_outputs = len(model.output_names)
        self._values = np.zeros(len(self.names))

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Return the flight vector of rigid-body state ``x`` (SI; reused by the next call)."""
        y = self._outputs(x)
        heat, wall = self._heating(y[self._altitude], y[self._speed])
        values = self._values
        values[:self._n_outputs] = y
        values[self._n_outputs] = float(heat[0])
        values[self._n_outputs + 1] = float(wall[0])
        return values
