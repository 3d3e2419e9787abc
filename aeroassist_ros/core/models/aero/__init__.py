# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Aerodynamics and aerothermodynamics of the spacecraft in the transition regime.

The model (DESIGN.md 4.4-4.8), implemented in this package's modules:

- body coefficients: Table 1 of the paper (M = 21, Kn = 0.07) interpolated by a cubic B-spline
  in alpha and beta, exact at its grid points, exactly even/odd in beta
  (:mod:`.table`);
- their variation with Knudsen and Mach number: the local-inclination (panel) model of a
  documented reference geometry (:mod:`.panels`) with the paper's bridging formula between
  the free-molecular coefficients of Appendix A and modified Newtonian continuum pressure
  (:mod:`.rarefied`), as a correction that vanishes at the table's condition;
- outside the table (|alpha| > 45 deg, |beta| > 10 deg): continued from the table edge with its
  slope and the panel model's shape, C^1 continuous (:mod:`.model`);
- control surfaces: elevator, a pair of ailerons and a rudder as deflecting two-faced plates of
  the panel model (8% of S each by default: elevator, aileron pair, rudder);
- heating: stagnation-region heat-transfer rate bridged between the free-molecular value and
  the Sutton-Graves continuum correlation; radiative-equilibrium wall temperature
  (:mod:`.heating`).

Axes and signs. Body FRD axes (x forward, y right, z down), moments about the c.g., coefficients
``F = q S (C_X, C_Y, C_Z)``, ``M = q S l (C_mx, C_my, C_mz)`` with **l = 8.62 m (the overall
length L) for all three moments** (the paper has a single reference length l).
C_mx > 0 rolls right wing down, C_my > 0 pitches nose up, C_mz > 0 yaws nose right.
C_Z < 0 at positive alpha is an upward (lifting) force. Control deflections (Stevens & Lewis,
*Aircraft Control and Simulation*, 3rd ed., Sec. 2.3):

- elevator delta_e > 0: trailing edge down -> negative pitching moment (dC_my/d delta_e < 0);
- aileron delta_a > 0: right aileron trailing edge down, left up -> negative rolling moment
  (dC_mx/d delta_a < 0);
- rudder delta_r > 0: trailing edge left -> negative yawing moment (dC_mz/d delta_r < 0).

Every public function takes floats, numpy arrays or CasADi symbols; the numeric path evaluates
the same compiled ``casadi.Function`` as the symbolic one.
"""

from __future__ import annotations

from .heating import (continuum_heat_transfer_coefficient, heat_rate_W_m2,
                      radiative_heat_rate_W_m2, sutton_graves_heat_rate_W_m2, wall_temperature_K)
from .model import (lift_to_drag_ratio, TransitionAerodynamics, wind_axes_coefficients,
                    WindCoefficients)
from .panels import build_reference_geometry, Panel, ReferenceGeometry, SurfaceGeometry
from .rarefied import (bridge, bridging_weight, continuum_pressure_coefficient,
                       fm_heat_transfer_coefficient, fm_pressure_coefficient, fm_shear_coefficient,
                       speed_ratio, stagnation_pressure_coefficient)
from .table import AeroTable, COEFFICIENT_NAMES, load_table
from ..interfaces import AeroCoefficients, ControlDeflections

__all__ = ['COEFFICIENT_NAMES', 'AeroCoefficients', 'AeroTable', 'ControlDeflections', 'Panel',
           'ReferenceGeometry', 'SurfaceGeometry', 'TransitionAerodynamics', 'WindCoefficients',
           'bridge', 'bridging_weight', 'build_reference_geometry',
           'continuum_heat_transfer_coefficient', 'continuum_pressure_coefficient',
           'fm_heat_transfer_coefficient', 'fm_pressure_coefficient', 'fm_shear_coefficient',
           'heat_rate_W_m2', 'lift_to_drag_ratio', 'load_table', 'radiative_heat_rate_W_m2',
           'speed_ratio', 'stagnation_pressure_coefficient', 'sutton_graves_heat_rate_W_m2',
           'wall_temperature_K', 'wind_axes_coefficients']
