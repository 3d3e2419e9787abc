# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Minimum-propellant aeroassisted plane change as one optimal-control problem.

Paper, section "Optimal Change of the Orbit Plane Angle"; DESIGN.md sections 4.1, 4.2, 4.8, 4.9,
4.12 and 5.

The mission: from a circular equatorial prograde orbit (180 km by default) to a circular orbit of
the same radius whose inertial plane is inclined by Delta i_f, with

1. a **deorbit impulse** Delta v_1 at t = 0 (three components, the optimiser chooses them),
2. a Kepler **coast** down to the atmospheric interface h_EI (closed form, :mod:`.kepler`),
3. the **atmospheric pass** between two crossings of h_EI, flown with the point-mass equations
   (C8, :mod:`aeroassist_ros.core.dynamics.point_mass`) under the pseudo-controls alpha(t),
   sigma(t), T(t), with the heat-transfer rate and the wall temperature limited,
4. a Kepler **coast** up to the apoapsis of the exit orbit, which must lie on the target radius,
5. a **circularization impulse** Delta v_2 at that apoapsis, into the circular orbit of
   inclination Delta i_f (its direction is a decision variable: the out-of-plane part finishes
   the plane change).

The final time of the atmospheric pass is free. Objective: the propellant fraction
``m_p / m_i = 1 - m_f / m_i`` with ``m_f = m(t_f) exp(-|Delta v_2| / c)`` and
``m(0) = m_i exp(-|Delta v_1| / c)``: the impulses by the rocket equation and the burn,
``integral of T / c dt``, through the mass state. Optionally plus a thrust regularisation
``w integral of T^2 / (T_max c m_i) dt`` (a full-throttle burn then costs ``1 + w`` times its
propellant; :class:`PlaneChangePlanner` reports the propellant with and without it).

How it maps onto :class:`~.ocp.OptimalControlProblem` (one phase = the atmospheric pass):

* states (V, gamma, psi_v, N, E, R, m) of C8, controls (alpha, sigma, T);
* static parameters: the deorbit impulse in local up/east/north axes at t = 0, and the heading
  of the circular velocity after the second impulse (measured from local East toward North);
* boundary conditions: the pass starts where the post-impulse conic crosses h_EI going down
  (Earth-relative V, gamma, psi_v, N from the closed-form coast; E(0) = 0 by the symmetry of a
  spherical Earth and an axisymmetric atmosphere, restored on the paper's time axis by
  :mod:`.plane_change_result`), with the post-impulse mass; it ends at h_EI going up, with the
  apoapsis of the exit conic on the target radius and the target inclination reached by the
  circularization impulse (``cos(phi) cos(N_a) = cos(Delta i_f)``);
* path constraints: heat rate <= (1 - margin) q_max and wall temperature <= (1 - margin)
  T_w,max at the collocation points; the margin covers the interpolation between them (the
  re-integrated trajectory is checked against the limits themselves at every integrator step);
* constants (changed without rebuilding, for continuation and the sweep): Delta i_f, the two
  limits and the regularisation weight.

General: the vehicle (aerodynamic model, propulsion, masses), the atmosphere, the heating model
(any object with ``heat_rate_W_m2`` and ``wall_temperature_K`` of
:class:`~aeroassist_ros.core.models.interfaces.AerodynamicModel`), the orbits and the objective are
inputs; nothing refers to the reference spacecraft.

The documented starting guess (:func:`plane_change_guess`), the multi-start over guess families
and the continuation in Delta i_f live in :class:`PlaneChangePlanner`; the full-timeline
result, its re-integration check and the summary in :mod:`.plane_change_result`.

Modules, by job: :mod:`.config` (the declared settings), :mod:`.problem` (the optimal-control
problem and its coasts), :mod:`.guess` (the starting guess), :mod:`.planner` (warm starts,
multi-start, coast corrections), :mod:`.result` (the whole manoeuvre on the paper's time axis,
its re-integration and summary). This package is their one door.
"""

from __future__ import annotations

from .config import GuessSettings, load_plane_change_config, PlaneChangeConfig
from .guess import heat_limited_altitude, max_lift_to_drag, plane_change_guess
from .planner import (GUESS_VARIANTS, plane_change_transcription, PlaneChangePlanner,
                      PlaneChangeUnreachable, WarmStartSolver)
from .problem import (aero_forces, CONSTANT_NAMES, CONTROL_NAMES, CORRECTION_NAMES,
                      FLIGHT_CONTROL_NAMES, FLIGHT_STATES, PARAMETER_NAMES, plane_change_problem,
                      PlaneChangeProblem, STATE_NAMES)
from .replan import GuidanceSettings, replan_problem, Replanner, ReplanSolution
from .result import (Impulse, PlaneChangeResult, PROFILE_UNITS, ReintegrationCheck, ThrustArc,
                     write_plan)

__all__ = ['CONSTANT_NAMES', 'CONTROL_NAMES', 'CORRECTION_NAMES', 'FLIGHT_CONTROL_NAMES',
           'FLIGHT_STATES', 'GUESS_VARIANTS', 'GuessSettings', 'GuidanceSettings', 'Impulse',
           'PARAMETER_NAMES', 'PROFILE_UNITS', 'PlaneChangeConfig', 'PlaneChangePlanner',
           'PlaneChangeProblem', 'PlaneChangeResult', 'PlaneChangeUnreachable',
           'ReintegrationCheck', 'Replanner', 'ReplanSolution', 'STATE_NAMES', 'ThrustArc',
           'WarmStartSolver', 'aero_forces', 'heat_limited_altitude', 'load_plane_change_config',
           'max_lift_to_drag', 'plane_change_guess', 'plane_change_problem',
           'plane_change_transcription', 'replan_problem', 'write_plan']
