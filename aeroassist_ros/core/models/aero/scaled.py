# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
A dispersed aerodynamic model: another model with its lift and drag coefficients scaled.

The body-axis force coefficients are rotated into stability axes (about body y by alpha:
``C_L = -C_Z cos(alpha) + C_X sin(alpha)``, ``C_D = -C_X cos(alpha) - C_Z sin(alpha)``, the
relations of :func:`~aeroassist_ros.core.dynamics.common.lift_drag_coefficients`), multiplied
by ``lift_scale`` and ``drag_scale`` and rotated back. The side force, the moments and the
heating are the base model's: a lift or drag error is what a truth model of the vehicle
disperses for guidance studies, and the moment error it may come with is left to the control
surfaces (the inverse simulation trims whatever moment the vehicle has).
"""

from __future__ import annotations

from typing import Any

from ..interfaces import AeroCoefficients, AerodynamicModel, ControlDeflections
from ...numerics.ops import is_symbolic, ops_for

__all__ = ['ScaledAerodynamics']


class ScaledAerodynamics:
    """
    ``base`` with C_L multiplied by ``lift_scale`` and C_D by ``drag_scale`` (module docstring).

    Each factor is a float > 0 [1] or a CasADi symbol (a constant of a program).

    Every other attribute (reference lengths and area, heating, wall temperature, ...) is the
    base model's.
    """

    def __init__(self, base: AerodynamicModel, lift_scale: Any = 1.0,
                 drag_scale: Any = 1.0) -> None:
        scales = []
        for name, value in (('lift_scale', lift_scale), ('drag_scale', drag_scale)):
            if is_symbolic(value):  # a constant of a program (a re-plan's estimate)
                scales.append(value)
                continue
            if not value > 0.0:
                raise ValueError(f'{name}: must be > 0, got {value!r}')
            scales.append(float(value))
        self.base = base
        self.lift_scale, self.drag_scale = scales

    def __getattr__(self, name: str) -> Any:
        if name == 'base':  # not set yet (copy, pickle): no recursion
            raise AttributeError(name)
        return getattr(self.base, name)

    def coefficients(self, alpha_rad: Any, beta_rad: Any, mach: Any, knudsen: Any,
                     controls: ControlDeflections = ControlDeflections(),
                     freestream_temperature_K: Any = 200.0) -> AeroCoefficients:
        """Return the base model's body-axis coefficients with C_L and C_D scaled (FRD, c.g.)."""
        c = self.base.coefficients(alpha_rad, beta_rad, mach, knudsen, controls,
                                   freestream_temperature_K)
        xp = ops_for(c.C_X, c.C_Z, alpha_rad)
        cos_a, sin_a = xp.cos(alpha_rad), xp.sin(alpha_rad)
        c_l = self.lift_scale * (-c.C_Z * cos_a + c.C_X * sin_a)
        c_d = self.drag_scale * (-c.C_X * cos_a - c.C_Z * sin_a)
        return c._replace(C_X=-c_d * cos_a + c_l * sin_a, C_Z=-c_l * cos_a - c_d * sin_a)
