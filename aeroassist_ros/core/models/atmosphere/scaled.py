# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
A what-if atmosphere: another model with its density scaled by a constant factor.

``rho' = k rho`` at every altitude, with the temperature and the composition of the base model
kept, so that (ideal gas) ``p' = k p``, the mean free path ``lambda' = lambda / k`` (it is
inversely proportional to the number density) and the speed of sound and gamma are unchanged.
That is the usual way to fly a vehicle through an atmosphere denser or thinner than the model it
was planned in (a uniform density dispersion; e.g. k = 1.1 for "10 % denser").
"""

from __future__ import annotations

from typing import Any

from ..interfaces import AtmosphereModel, AtmosphereProperties
from ...numerics.ops import is_symbolic

__all__ = ['ScaledAtmosphere']


class ScaledAtmosphere:
    """
    ``base`` with its density (and pressure) multiplied by ``density_scale``.

    Parameters
    ----------
    base
        The atmosphere whose density is scaled (any :class:`AtmosphereModel`).
    density_scale
        The factor k > 0 [1], or a CasADi symbol (a constant of a program).

    """

    def __init__(self, base: AtmosphereModel, density_scale: Any) -> None:
        if is_symbolic(density_scale):  # a constant of a program (the re-plan's estimate)
            self.density_scale = density_scale
        else:
            if not density_scale > 0.0:
                raise ValueError(f'density_scale: must be > 0, got {density_scale!r}')
            self.density_scale = float(density_scale)
        self.base = base

    def properties(self, altitude_m: Any) -> AtmosphereProperties:
        """Free-stream properties at ``altitude_m`` [m] (float, array or CasADi symbol)."""
        props = self.base.properties(altitude_m)
        k = self.density_scale
        return props._replace(density_kg_m3=k * props.density_kg_m3,
                              pressure_Pa=k * props.pressure_Pa,
                              mean_free_path_m=props.mean_free_path_m / k)
