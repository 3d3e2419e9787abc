# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
What both levels of the inverse-simulation engine share: the problem, the model and their sizes.

:class:`EngineBase` holds the declared problem, the rigid-body model and what is derived from
them once (the unknowns of the c.g. level, the free surfaces, the moment axes), and builds the
compiled per-step functions (:meth:`EngineBase._function`). The c.g. level (:mod:`.cg_level`)
and the attitude level (:mod:`.attitude_level`) build on it; :class:`~.engine.InverseSimulation`
combines the two (the method is described in :mod:`.engine`).
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from .config import InverseConfig
from ..dynamics.common import BufferedFunction
from ..dynamics.rigid_body import RigidBodyModel
from ..earth.attitude import dcm_from_quaternion, flight_angles
from ..earth.frames import dcm_NE, ecef_to_spherical, matmul
from ..numerics.compiled import compile_function


__all__ = ['EngineBase', 'InverseError', 'OUTPUT_SCALE']

#: Scale that turns each output's condition into an acceleration-like residual (convergence).
OUTPUT_SCALE = {'speed': 1.0, 'altitude': 1.0, 'latitude': 6.4e6, 'inclination_change': 7.5e3}


class InverseError(RuntimeError):
    """A step of the inverse simulation failed; the message names the step, time and residual."""


class EngineBase:
    """
    The declared problem and the model of one inverse simulation, and their derived sizes.

    Parameters are those of :class:`~.engine.InverseSimulation`.
    """

    # What one step leaves for the next, used by both levels (set by InverseSimulation).
    #: Surface deflections applied, low-pass filtered for the c.g. level's surface forces [rad].
    _surface: np.ndarray
    #: Deflections of the previous step [rad] (None before the first).
    _delta_prev: np.ndarray | None
    #: Roll-rate law of case 2: its chi0 term [1/s] (0 otherwise; set by the run).
    chi0_1_s: float

    def __init__(self, config: InverseConfig, model: RigidBodyModel,
                 deflection_limits_rad: tuple[tuple[float, float], ...],
                 deflection_rate_limits_rad_s: tuple[float, ...],
                 profiles: dict[str, tuple[np.ndarray, np.ndarray]] | None = None) -> None:
        if model.atmosphere is None or model.aerodynamics is None:
            raise ValueError('InverseSimulation: the model needs an atmosphere and '
                             'aerodynamics')
        self.config = config
        self.profiles = dict(profiles or {})
        self.model = model
        self.earth = model.earth
        self.propulsion = model.propulsion
        self.deflection_limits = np.array(deflection_limits_rad, dtype=float)
        self.rate_limits = np.array(deflection_rate_limits_rad_s, dtype=float)
        controls = config.controls
        self.planar = not (controls.aileron or controls.rudder)
        self.outputs = config.outputs.active()
        self.cg_outputs = [n for n in self.outputs if n in OUTPUT_SCALE]
        self.redundant = config.redundancy > 0
        self.sideslip_measured = config.outputs.roll_rate_law.enabled
        self.free_surfaces = [i for i, free in enumerate(
            (controls.elevator, controls.aileron, controls.rudder)) if free]
        # Unknowns of the c.g. level: alpha, beta, sigma, T/T_max and, when the cost needs them
        # (redundant problems: J contains delta_a, delta_r), the quasi-static trim deflections
        # of the lateral surfaces (the elevator is not in J and its trim is the attitude
        # level's business).
        self.trim_surfaces = [i for i in self.free_surfaces if i > 0] if self.redundant else []
        self.unknown_names = ['alpha', 'beta', 'sigma', 'throttle'] + [
            ('elevator', 'aileron', 'rudder')[i] for i in self.trim_surfaces]
        self.nz = len(self.unknown_names)
        self.rhs = model.rhs_function()
        self.rhs_eval = BufferedFunction(self.rhs)
        self._inertia_B = self._inertia()
        self._moment_axes = np.array([(1, 0, 2)[i] for i in self.free_surfaces], dtype=int)
        self._moment_cols = np.array(self.free_surfaces, dtype=int)
        self._sx: dict[str, ca.Function] = {}
        self._cg_jacobian = np.eye(1)
        self._cg_seed = np.zeros(1)

    def _function(self, name: str, args: list[Any], arg_names: list[str], outputs: list[Any],
                  output_names: list[str]) -> BufferedFunction:
        """Build, compile (when enabled, cached) and buffer one per-step CasADi function."""
        function = ca.Function(name, args, outputs, arg_names, output_names, {'cse': True})
        self._sx[name] = function
        if self.config.compile:
            function = compile_function(function)
        return BufferedFunction(function)

    def _inertia(self) -> np.ndarray:
        mp = self.model.mass_properties
        return np.array([mp.inertia_xx_kg_m2, mp.inertia_yy_kg_m2, mp.inertia_zz_kg_m2])

    def _attitude_angles(self, x: Any) -> tuple[Any, Any, Any]:
        r, v, quat = x[0:3], x[3:6], x[6:10]
        lat, lon, _ = ecef_to_spherical(r)
        c_ne = dcm_NE(lat, lon)
        c_bn = matmul(dcm_from_quaternion(quat), c_ne.T)
        angles = flight_angles(c_bn, matmul(c_ne, v))
        return angles.alpha_rad, angles.beta_rad, angles.bank_rad
