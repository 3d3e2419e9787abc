# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The model a run flies: the vehicle's rigid-body equations in the scenario's atmosphere.

Both the core-only runs (:mod:`.runner`, :mod:`.optimal`) and the nodes of the graph build their
model here, so the two fly the same equations; the atmosphere is the scenario's (key
``atmosphere``, built once by :func:`~aeroassist_ros.core.models.atmosphere.build_atmosphere`
when the scenario is loaded).
"""

from __future__ import annotations

from ..dynamics.rigid_body import RigidBodyModel
from ..models.atmosphere import build_atmosphere
from ..models.interfaces import AtmosphereModel
from ..models.vehicle import Vehicle

__all__ = ['build_model', 'surface_limits']


def build_model(vehicle: Vehicle, atmosphere: AtmosphereModel | None = None) -> RigidBodyModel:
    """
    Rigid-body equations (paper Eqs. C1-C7) of ``vehicle`` in ``atmosphere``.

    ``atmosphere`` is the scenario's (``Scenario.atmosphere``); None gives the default model
    (US Standard Atmosphere 1976).
    """
    return RigidBodyModel(vehicle.mass, vehicle.propulsion, vehicle.aerodynamics,
                          build_atmosphere() if atmosphere is None else atmosphere)


def surface_limits(
        vehicle: Vehicle) -> tuple[tuple[tuple[float, float], ...], tuple[float, ...]]:
    """Return (deflection limits, rate limits) of elevator, aileron, rudder [rad, rad/s]."""
    cs = vehicle.control_surfaces
    surfaces = (cs.elevator, cs.aileron, cs.rudder)
    return (tuple(s.deflection_limits_rad for s in surfaces),
            tuple(s.max_rate_rad_s for s in surfaces))
