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
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
import dataclasses
import math
from typing import Any

import casadi as ca
import numpy as np

from ..ocp import BoundaryConstraint, InitialGuess, OptimalControlProblem, PathConstraint, Variable
from ..solve import IpoptSettings, OcpSolver, PlannerError
from ..transcription import TranscriptionSettings
from ...config.params import Config, ConfigError, param
from ...dynamics.common import BufferedFunction, flight_condition
from ...dynamics.point_mass import point_mass_rhs, POINT_MASS_STATES, PointMassModel
from ...dynamics.propagation import altitude_crossing, custom_event, propagate, PropagatorConfig
from ...earth.constants import DEG
from ...earth.frames import DEFAULT_EARTH, Earth
from ...earth.kepler import apoapsis_state, coast_to_radius, relative_state, state_to_inertial
from ...models.interfaces import AerodynamicModel, AtmosphereModel
from ...models.vehicle import Vehicle
from ...numerics.ops import ops_for

__all__ = ['CONSTANT_NAMES', 'CONTROL_NAMES', 'FLIGHT_CONTROL_NAMES', 'FLIGHT_STATES',
           'GUESS_VARIANTS', 'GuessSettings', 'PARAMETER_NAMES', 'PlaneChangeConfig',
           'PlaneChangePlanner', 'PlaneChangeProblem', 'PlaneChangeUnreachable', 'STATE_NAMES',
           'WarmStartSolver', 'heat_limited_altitude', 'load_plane_change_config',
           'max_lift_to_drag', 'plane_change_guess', 'plane_change_problem']

STATE_NAMES = ('speed_m_s', 'flight_path_angle_rad', 'heading_rad', 'latitude_rad',
               'longitude_rad', 'radius_m', 'mass_kg', 'angle_of_attack_rad', 'bank_angle_rad',
               'angle_of_attack_rate_rad_s', 'bank_angle_rate_rad_s')
CONTROL_NAMES = ('angle_of_attack_acceleration_rad_s2', 'bank_angle_acceleration_rad_s2',
                 'thrust_N')
#: The point-mass equations' own state and control (C8): the first seven states, and
#: (alpha, sigma, T) = (state 7, state 8, control 2).
FLIGHT_STATES = len(POINT_MASS_STATES)
FLIGHT_CONTROL_NAMES = ('angle_of_attack_rad', 'bank_angle_rad', 'thrust_N')
PARAMETER_NAMES = ('deorbit_up_m_s', 'deorbit_east_m_s', 'deorbit_north_m_s',
                   'circularization_heading_rad')
CONSTANT_NAMES = ('delta_i_rad', 'heat_rate_limit_W_m2', 'wall_temperature_limit_K',
                  'thrust_regularization', 'entry_speed_correction_m_s',
                  'entry_flight_path_correction_rad', 'entry_heading_correction_rad',
                  'entry_latitude_correction_rad', 'apoapsis_radius_correction_m')
#: The coast corrections (drag above the interface), in CONSTANT_NAMES order.
CORRECTION_NAMES = CONSTANT_NAMES[4:]
#: Small speed [m/s] that keeps |Delta v| differentiable at zero.
_IMPULSE_EPS_M_S = 1e-3


class PlaneChangeUnreachable(PlannerError):
    """The requested plane change has no feasible trajectory under the limits (or none found)."""


@dataclasses.dataclass(frozen=True)
class GuessSettings(Config):
    """
    The documented starting guess (:func:`plane_change_guess`).

    A Hohmann-like deorbit to ``perigee_altitude_m``, then a propagated, bank-modulated glide
    at the heat-limited altitude (plus ``glide_offset_m``) at the angle of attack of (L/D)max,
    until the inclination reaches Delta i_f, then a wings-level climb with full thrust until the
    osculating apoapsis reaches the target radius, then a coast to the interface.
    """

    perigee_altitude_m: float = param(
        78_000.0, unit='m', minimum=0.0, maximum=200_000.0,
        description='Vacuum perigee altitude of the guessed deorbit ellipse')
    glide_offset_m: float = param(
        1_000.0, unit='m', minimum=-20_000.0, maximum=30_000.0,
        description='Guessed glide altitude above the heat-limited altitude at circular speed')
    glide_thrust: str = param(
        'sustain', unit='1', choices=('sustain', 'none'),
        description='Thrust during the guessed glide: equal to the drag, or none (burn at exit)')
    altitude_time_constant_s: float = param(
        150.0, unit='s', minimum=1.0, description='Altitude-hold time constant of the glide')
    flight_path_time_constant_s: float = param(
        40.0, unit='s', minimum=1.0, description='Flight-path-angle time constant of the glide')
    max_glide_orbits: float = param(
        0.3, unit='1', minimum=0.01, maximum=10.0,
        description='Longest guessed glide as a fraction of the initial orbital period (a '
                    'lateral force turns the plane only near the node: di/dt ~ cos u)')
    apoapsis_overshoot_m: float = param(
        5_000.0, unit='m', minimum=0.0,
        description='Exit burn target above the target radius (drag lowers it on the climb)')
    samples: int = param(301, unit='1', minimum=10, maximum=100_000,
                         description='Samples of the guessed trajectory handed to the solver')
    starts: int = param(
        2, unit='1', minimum=1, maximum=8,
        description='Multi-start: number of guess variants tried (see PlaneChangePlanner)')


@dataclasses.dataclass(frozen=True)
class PlaneChangeConfig(Config):
    """Declared settings of the aeroassisted plane change (YAML: config/planner/)."""

    KIND = 'plane-change planner settings'

    delta_i_deg: float = param(10.0, unit='deg', minimum=0.01, maximum=90.0,
                               description='Target inclination change Delta i_f')
    orbit_altitude_m: float = param(180_000.0, unit='m', minimum=100_000.0,
                                    maximum=5_000_000.0,
                                    description='Altitude of the initial circular orbit')
    target_altitude_m: float = param(
        0.0, unit='m', minimum=0.0, maximum=5_000_000.0,
        description='Altitude of the target circular orbit (0: the initial altitude)')
    interface_altitude_m: float = param(
        120_000.0, unit='m', minimum=60_000.0, maximum=1_000_000.0,
        description='Atmospheric interface: Kepler coasts above, point-mass flight below')
    heat_rate_limit_W_cm2: float = param(
        0.0, unit='W/cm^2', minimum=0.0,
        description='Heat-transfer-rate limit (0: the vehicle heating.heat_rate_limit_W_cm2)')
    wall_temperature_limit_K: float = param(
        0.0, unit='K', minimum=0.0,
        description='Wall-temperature limit (0: the vehicle heating.wall_temperature_limit_K)')
    heating_margin: float = param(
        0.01, unit='1', minimum=0.0, maximum=0.5,
        description='Fraction below both limits imposed at the collocation points')
    alpha_min_deg: float = param(-10.0, unit='deg', minimum=-90.0, maximum=90.0,
                                 description='Lowest angle of attack')
    alpha_max_deg: float = param(45.0, unit='deg', minimum=-90.0, maximum=90.0,
                                 description='Highest angle of attack')
    bank_min_deg: float = param(-180.0, unit='deg', minimum=-360.0, maximum=360.0,
                                description='Lowest bank angle (positive right wing down)')
    bank_max_deg: float = param(180.0, unit='deg', minimum=-360.0, maximum=360.0,
                                description='Highest bank angle')
    alpha_rate_max_deg_s: float = param(
        1.0, unit='deg/s', minimum=1e-3, maximum=100.0,
        description='Largest |d alpha / dt| of the plan (alpha and its rate are states, its '
                    'acceleration a control linear between mesh edges)')
    bank_rate_max_deg_s: float = param(
        3.0, unit='deg/s', minimum=1e-3, maximum=100.0,
        description='Largest |d sigma / dt| of the plan (sigma and its rate are states)')
    alpha_acceleration_max_deg_s2: float = param(
        0.05, unit='deg/s^2', minimum=1e-5, maximum=100.0,
        description='Largest |d2 alpha / dt2| of the plan (continuous: the pitching moment the '
                    'inverse simulation asks of the elevator has no step at the mesh edges)')
    bank_acceleration_max_deg_s2: float = param(
        0.2, unit='deg/s^2', minimum=1e-5, maximum=100.0,
        description='Largest |d2 sigma / dt2| of the plan (continuous, as for alpha)')
    trim: bool = param(
        True, unit='1',
        description='Plan with the trimmed vehicle: lift and drag at the elevator that zeroes '
                    'the pitching moment at each (alpha, M, Kn) (DESIGN.md 4.13); false: the '
                    'clean body, no deflection')
    thrust_max_N: float = param(0.0, unit='N', minimum=0.0,
                                description='Highest thrust (0: propulsion.thrust_max_N)')
    impulse_max_m_s: float = param(3_000.0, unit='m/s', minimum=1.0,
                                   description='Bound of each impulse component')
    minimum_altitude_m: float = param(30_000.0, unit='m', minimum=0.0,
                                      description='Lowest altitude of the pass (state bound)')
    phase_duration_min_s: float = param(50.0, unit='s', minimum=1.0,
                                        description='Shortest atmospheric pass')
    phase_duration_max_s: float = param(50_000.0, unit='s', minimum=1.0,
                                        description='Longest atmospheric pass')
    thrust_regularization: float = param(
        0.0, unit='1', minimum=0.0, maximum=10.0,
        description='Weight w of w * integral T^2 / (T_max c m_i) dt added to the objective')
    coast_refinements: int = param(
        3, unit='1', minimum=0, maximum=10,
        description='Re-solves that make the Kepler coasts consistent with the drag above the '
                    'interface (0: pure Kepler coasts)')
    coast_alpha_deg: float = param(
        0.0, unit='deg', minimum=-90.0, maximum=90.0,
        description='Angle of attack held on the coasts above the interface (drag there)')
    coast_tolerance_m_s: float = param(
        1e-4, unit='m/s', minimum=0.0,
        description='Stop the coast refinement when the entry-speed correction changes less')
    mesh_refinements: int = param(
        2, unit='1', minimum=0, maximum=5,
        description='When the re-integrated plan misses the target orbit or a heating limit, '
                    're-solve on a mesh with twice the intervals, warm-started, at most this '
                    'many times (the open-loop pass amplifies a collocation error of 1e-4 m/s '
                    'at its start to a kilometre at its end)')
    transcription: TranscriptionSettings = dataclasses.field(
        default_factory=lambda: TranscriptionSettings(intervals=15, degree=6, control='linear'))
    coarse_start: bool = param(
        True, unit='1',
        description='Run the multi-start on coarse_transcription, then refine the best on the '
                    'transcription (much cheaper per start)')
    coarse_transcription: TranscriptionSettings = dataclasses.field(
        default_factory=lambda: TranscriptionSettings(intervals=8, degree=5, control='linear'))
    coarse_max_iterations: int = param(
        150, unit='1', minimum=1, maximum=100_000,
        description='IPOPT iteration limit of one coarse start (a wandering start is dropped)')
    coarse_tolerance: float = param(
        1e-6, unit='1', minimum=1e-14, maximum=1.0,
        description='IPOPT tol and constr_viol_tol of the coarse starts (they only seed the '
                    'final mesh, which is solved to ipopt.tolerance)')
    ipopt: IpoptSettings = dataclasses.field(
        default_factory=lambda: IpoptSettings(tolerance=1e-8, max_iterations=500))
    guess: GuessSettings = dataclasses.field(default_factory=GuessSettings)

    def check(self) -> None:
        """Bounds in order, interface below the orbits."""
        for low, high in (('alpha_min_deg', 'alpha_max_deg'), ('bank_min_deg', 'bank_max_deg'),
                          ('phase_duration_min_s', 'phase_duration_max_s'),
                          ('minimum_altitude_m', 'interface_altitude_m')):
            if getattr(self, low) >= getattr(self, high):
                raise ConfigError(f'{low} = {getattr(self, low)} must be below {high} = '
                                  f'{getattr(self, high)}')
        for name in ('orbit_altitude_m', 'target_altitude_m'):
            value = getattr(self, name)
            if value and value <= self.interface_altitude_m:
                raise ConfigError(f'{name} = {value} must be above interface_altitude_m = '
                                  f'{self.interface_altitude_m}')

    @property
    def target_altitude(self) -> float:
        """Altitude of the target orbit [m]."""
        return self.target_altitude_m or self.orbit_altitude_m


def load_plane_change_config(path: str | None = None,
                             overrides: Mapping[str, Any] | list[str] | None = None
                             ) -> PlaneChangeConfig:
    """
    Read ``config/planner/plane_change.yaml`` (or ``path``) and apply dotted overrides.

    Raises
    ------
    ConfigError
        Naming the file or the override, the dotted key and the reason.

    """
    from ...config.resources import config_dir
    source = path if path is not None else str(config_dir() / 'planner' / 'plane_change.yaml')
    config = PlaneChangeConfig.from_yaml(source)
    if overrides:
        config = config.with_overrides(overrides)
    return config


@dataclasses.dataclass
class PlaneChangeProblem:
    """
    The declared plane-change problem with the models and numeric helpers built from them.

    Attributes
    ----------
    ocp
        The :class:`~.ocp.OptimalControlProblem` (the atmospheric pass).
    config
        The settings it was built from.
    constants
        Default constants (Delta i_f, limits, regularisation) of this configuration.
    model
        The point-mass model (vehicle, atmosphere, Earth) used for the pass and the checks.
    aerodynamics
        The aerodynamic model the plan flies: the trimmed vehicle
        (:class:`~aeroassist_ros.core.models.aero.trim.TrimmedAerodynamics`) unless ``config.trim``
        is false.

    """

    ocp: OptimalControlProblem
    config: PlaneChangeConfig
    vehicle: Vehicle
    atmosphere: AtmosphereModel
    heating: Any
    earth: Earth
    model: PointMassModel
    aerodynamics: AerodynamicModel
    constants: dict[str, float]
    thrust_max_N: float
    initial_mass_kg: float
    exhaust_velocity_m_s: float
    orbit_radius_m: float
    target_radius_m: float
    interface_radius_m: float
    #: Numeric functions of (x, u): heat rate [W/m^2], wall temperature [K], L/D, Mach, Kn...
    diagnostics: ca.Function

    @staticmethod
    def flight_controls(states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """(alpha, sigma, T) rows of the point-mass equations from the program's samples."""
        states, controls = np.atleast_2d(states), np.atleast_2d(controls)
        return np.column_stack([states[:, FLIGHT_STATES], states[:, FLIGHT_STATES + 1],
                                controls[:, 2]])

    def heating_radiative_limit(self, wall_temperature_limit_K: float) -> float:
        """Heat rate [W/m^2] whose wall temperature is ``wall_temperature_limit_K`` (bisection)."""
        low, high = 0.0, 1e9
        for _ in range(200):
            mid = 0.5 * (low + high)
            low, high = (mid, high) if float(self.heating.wall_temperature_K(mid)) < \
                wall_temperature_limit_K else (low, mid)
        return high

    def constants_for(self, delta_i_deg: float, **others: float) -> dict[str, float]:
        """Constants with a new Delta i_f [deg] (and optionally other constants by name)."""
        out = dict(self.constants)
        out['delta_i_rad'] = float(delta_i_deg) * DEG
        out.update(others)
        return out

    # -- numeric boundary helpers (the same closed forms as the constraints) ----------------

    def deorbit_state(self, impulse_m_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Inertial position and velocity right after the deorbit impulse (t = 0 frame)."""
        return _deorbit(np.asarray(impulse_m_s, dtype=float), self.orbit_radius_m,
                        self.earth.mu_m3_s2)

    def entry(self, impulse_m_s: np.ndarray) -> tuple[np.ndarray, float]:
        """Earth-relative point-mass state at the interface (E = 0) and the coast time [s]."""
        r, v = self.deorbit_state(impulse_m_s)
        arc = coast_to_radius(r, v, self.interface_radius_m, -1, self.earth.mu_m3_s2)
        speed, gamma, heading, lat, _, radius = relative_state(arc.position_m,
                                                               arc.velocity_m_s, self.earth)
        mass = self.initial_mass_kg * math.exp(-_norm(impulse_m_s) / self.exhaust_velocity_m_s)
        x = np.array([speed, gamma, heading, lat, 0.0, radius, mass], dtype=float)
        return x, float(arc.time_of_flight_s)

    @property
    def coast_alpha_rad(self) -> float:
        """Angle of attack held on the coasts [rad]."""
        return self.config.coast_alpha_deg * DEG

    def coast_down(self, impulse_m_s: np.ndarray, alpha_rad: float, bank_rad: float,
                   output_step_s: float = 0.0) -> Any:
        """
        Propagate from the deorbit impulse (t = 0) to the interface, atmosphere on.

        Point-mass equations with the attitude held (``alpha_rad``, ``bank_rad``) and no
        thrust, stopped by the descending interface crossing; ``output_step_s`` > 0 samples it.
        """
        r, v = self.deorbit_state(impulse_m_s)
        mass = self.initial_mass_kg * math.exp(-_norm(impulse_m_s) / self.exhaust_velocity_m_s)
        x0 = np.array([*relative_state(r, v, self.earth), mass], dtype=float)
        period = 2.0 * math.pi * math.sqrt(self.orbit_radius_m ** 3 / self.earth.mu_m3_s2)
        h_ei = self.interface_radius_m - self.earth.radius_m
        return propagate(self.model, x0, (0.0, 2.0 * period), np.array([alpha_rad, bank_rad, 0.0]),
                         events=[altitude_crossing(h_ei, -1, True, 'interface')],
                         config=_coast_config(output_step_s))

    def coast_up(self, exit_state: np.ndarray, t_start_s: float, alpha_rad: float,
                 bank_rad: float, output_step_s: float = 0.0) -> Any:
        """Propagate from the end of the pass to the next apoapsis, atmosphere on, no thrust."""
        from ...dynamics.propagation import apoapsis
        period = 2.0 * math.pi * math.sqrt(self.target_radius_m ** 3 / self.earth.mu_m3_s2)
        return propagate(self.model, exit_state, (t_start_s, t_start_s + 2.0 * period),
                         np.array([alpha_rad, bank_rad, 0.0]),
                         events=[apoapsis(terminal=True, name='apoapsis')],
                         config=_coast_config(output_step_s))

    def coast_corrections(self, solution: Any) -> dict[str, float]:
        """
        Drag above the interface: propagated minus closed-form coast, for a solved pass.

        Entry: (V, gamma, psi_v, N) at the interface crossing of :meth:`coast_down` minus the
        Kepler values; exit: the apoapsis radius of :meth:`coast_up` minus the Kepler one. The
        coasts are flown at ``coast_alpha_deg`` and zero bank (as in the re-integration).
        """
        impulse = np.asarray(solution.parameters[:3], dtype=float)
        alpha = self.coast_alpha_rad
        down = self.coast_down(impulse, alpha, 0.0)
        if down.terminated_by != 'interface':
            raise PlannerError('coast correction: the deorbit coast never reaches the interface',
                               'coast', 0)
        kepler, _ = self.entry(impulse)
        entry = down.final_state[:4] - kepler[:4]
        entry[2] = math.remainder(entry[2], 2.0 * math.pi)
        exit_state = solution.states[-1, :FLIGHT_STATES]
        up = self.coast_up(exit_state, 0.0, alpha, 0.0)
        if up.terminated_by != 'apoapsis':
            raise PlannerError('coast correction: no apoapsis after the pass', 'coast', 0)
        r_a = float(up.final_state[5])
        kepler_r_a = float(self.circularization(exit_state, 0.0)['apoapsis_radius_m'])
        return dict(zip(CORRECTION_NAMES, [*map(float, entry), r_a - kepler_r_a]))

    def circularization(self, exit_state: np.ndarray, heading_rad: float
                        ) -> dict[str, Any]:
        """Apoapsis, impulse and final orbit for an exit state and a circularization heading."""
        return _circularization(np.asarray(exit_state, dtype=float), heading_rad,
                                self.target_radius_m, self.earth)


def _coast_config(output_step_s: float) -> PropagatorConfig:
    """Tight tolerances: the pass amplifies interface errors (1 mm/s gives about 1 km)."""
    return PropagatorConfig(relative_tolerance=1e-12, absolute_tolerance=1e-9,
                            output_step_s=output_step_s)


def _norm(v: Any) -> float:
    return float(np.sqrt(np.dot(v, v)))


def _deorbit(impulse: Any, radius_m: float, mu_m3_s2: float) -> tuple[Any, Any]:
    """Position and velocity at t = 0 (x up, y east, z north) after an impulse (up, e, n)."""
    xp = ops_for(impulse)
    speed = math.sqrt(mu_m3_s2 / radius_m)
    position = xp.vec(radius_m, 0.0, 0.0)
    velocity = xp.vec(xp.component(impulse, 0), speed + xp.component(impulse, 1),
                      xp.component(impulse, 2))
    return position, velocity


def _circularization(x: Any, heading: Any, target_radius_m: float, earth: Earth
                     ) -> dict[str, Any]:
    """
    Exit conic -> apoapsis -> impulse to the circular target orbit (numeric or symbolic).

    The circular velocity after the impulse is horizontal at the apoapsis with heading
    ``heading`` from local East toward North; its orbit normal has z component
    cos(heading) cos(N_a).
    """
    xp = ops_for(x, heading)
    position, velocity = state_to_inertial(x, earth)
    r_a, v_a, radius = apoapsis_state(position, velocity, earth.mu_m3_s2)
    up = r_a / radius
    east = xp.vec(-xp.component(r_a, 1), xp.component(r_a, 0), 0.0)
    east = east / xp.norm(east)
    north = xp.cross(up, east)
    circular = math.sqrt(earth.mu_m3_s2 / target_radius_m)
    v_new = circular * (xp.cos(heading) * east + xp.sin(heading) * north)
    impulse = v_new - v_a
    latitude = xp.arcsin(xp.component(up, 2))
    return {'apoapsis_radius_m': radius, 'apoapsis_position_m': r_a,
            'apoapsis_velocity_m_s': v_a, 'impulse_m_s': impulse,
            'impulse_magnitude_m_s': xp.sqrt(xp.dot(impulse, impulse)
                                             + _IMPULSE_EPS_M_S ** 2),
            'plane_cosine': xp.cos(heading) * xp.cos(latitude), 'apoapsis_latitude_rad': latitude,
            'impulse_axes': (up, east, north)}


def _limit(value: float, fallback: float) -> float:
    return value if value > 0.0 else fallback


def plane_change_problem(config: PlaneChangeConfig, vehicle: Vehicle, atmosphere: AtmosphereModel,
                         earth: Earth = DEFAULT_EARTH, heating: Any = None,
                         objective: Callable[..., Any] | None = None) -> PlaneChangeProblem:
    """
    Declare the aeroassisted plane change (module docstring) for a vehicle and an atmosphere.

    The states are the point-mass states (V, gamma, psi_v, N, E, R, m), the attitude
    (alpha, sigma) and its rates; the controls are the attitude accelerations and the thrust
    (d2 alpha/dt2, d2 sigma/dt2, T), linear between mesh edges, so the planned alpha(t) and
    sigma(t) have continuous rates and accelerations. The inverse simulation differentiates
    them twice (the body rates, then the moments): a piecewise-linear attitude asks for a step
    of the surfaces at every mesh edge (a spike of the deflections), a continuous rate with a
    piecewise-constant acceleration still for a step of the moments.

    Parameters
    ----------
    config
        Orbits, interface, limits, bounds and regularisation.
    vehicle
        Mass properties (initial and dry mass), propulsion (Isp, T_max) and the aerodynamic
        model (C_L, C_D at zero sideslip through :func:`~..eom.common.lift_drag_coefficients`),
        trimmed with its elevator when ``config.trim`` (the surface's deflection limits).
    atmosphere
        Any :class:`~aeroassist_ros.core.models.interfaces.AtmosphereModel` that works on CasADi SX.
    earth
        Spherical rotating Earth.
    heating
        Object with ``heat_rate_W_m2(rho, V, M, Kn, T_inf)`` and ``wall_temperature_K(q)``;
        default the vehicle's aerodynamic model.
    objective
        Optional Mayer term ``J(x0, xf, p, t_f, c)`` replacing the propellant fraction (the
        regularisation, when its weight is non-zero, is still added).

    """
    heat = heating if heating is not None else vehicle.aerodynamics
    aero: AerodynamicModel = vehicle.aerodynamics
    if config.trim:
        from ...models.aero.trim import TrimmedAerodynamics
        aero = TrimmedAerodynamics(vehicle.aerodynamics,
                                   vehicle.control_surfaces.elevator.deflection_limits_rad)
    c = config
    prop = vehicle.propulsion
    exhaust = prop.exhaust_velocity_m_s
    t_max = _limit(c.thrust_max_N, prop.thrust_max_N)
    m_i = vehicle.mass.mass_kg
    m_dry = vehicle.mass.dry_mass_kg
    r_e = earth.radius_m
    r_orbit = r_e + c.orbit_altitude_m
    r_target = r_e + c.target_altitude
    r_ei = r_e + c.interface_altitude_m
    q_max = _limit(c.heat_rate_limit_W_cm2, vehicle.heating.heat_rate_limit_W_cm2) * 1e4
    tw_max = _limit(c.wall_temperature_limit_K, vehicle.heating.wall_temperature_limit_K)
    model = PointMassModel(prop, aero, atmosphere, earth)

    states = [
        Variable('speed_m_s', 'm/s', 500.0, 12_000.0, 1000.0, 7000.0,
                 'Earth-relative speed V'),
        Variable('flight_path_angle_rad', 'rad', -0.5, 0.5, 0.02, 0.0, 'Flight-path angle'),
        Variable('heading_rad', 'rad', -2 * math.pi, 2 * math.pi, 0.2, 0.0,
                 'Heading psi_v from East toward North'),
        Variable('latitude_rad', 'rad', -1.4, 1.4, 0.2, 0.0, 'Latitude N'),
        Variable('longitude_rad', 'rad', -100.0, 100.0, 1.0, 0.0,
                 'Longitude E relative to the interface crossing'),
        # R <= R_EI: one atmospheric pass (no skip out above the interface and back).
        Variable('radius_m', 'm', r_e + c.minimum_altitude_m, r_ei, 10_000.0,
                 r_e + 90_000.0, 'Geocentric radius R'),
        Variable('mass_kg', 'kg', m_dry, m_i, 1000.0, m_i, 'Mass m'),
        Variable('angle_of_attack_rad', 'rad', c.alpha_min_deg * DEG, c.alpha_max_deg * DEG,
                 0.3, 0.3, 'Angle of attack alpha'),
        Variable('bank_angle_rad', 'rad', c.bank_min_deg * DEG, c.bank_max_deg * DEG, 1.0, 0.0,
                 'Bank angle sigma, positive right wing down'),
    ]
    alpha_rate, bank_rate = c.alpha_rate_max_deg_s * DEG, c.bank_rate_max_deg_s * DEG
    alpha_acc = c.alpha_acceleration_max_deg_s2 * DEG
    bank_acc = c.bank_acceleration_max_deg_s2 * DEG
    states += [
        Variable('angle_of_attack_rate_rad_s', 'rad/s', -alpha_rate, alpha_rate, alpha_rate,
                 0.0, 'Rate of the angle of attack d alpha / dt'),
        Variable('bank_angle_rate_rad_s', 'rad/s', -bank_rate, bank_rate, bank_rate, 0.0,
                 'Rate of the bank angle d sigma / dt'),
    ]
    controls = [
        Variable('angle_of_attack_acceleration_rad_s2', 'rad/s^2', -alpha_acc, alpha_acc,
                 alpha_acc, 0.0, 'd2 alpha / dt2'),
        Variable('bank_angle_acceleration_rad_s2', 'rad/s^2', -bank_acc, bank_acc, bank_acc,
                 0.0, 'd2 sigma / dt2'),
        Variable('thrust_N', 'N', 0.0, t_max, t_max, 0.0, 'Thrust T along body x'),
    ]
    dv = c.impulse_max_m_s
    parameters = [
        Variable('deorbit_up_m_s', 'm/s', -dv, dv, 10.0, 0.0, 'Deorbit impulse, radial'),
        Variable('deorbit_east_m_s', 'm/s', -dv, dv, 10.0, 0.0, 'Deorbit impulse, along track'),
        Variable('deorbit_north_m_s', 'm/s', -dv, dv, 10.0, 0.0, 'Deorbit impulse, normal'),
        Variable('circularization_heading_rad', 'rad', -0.5 * math.pi, 0.5 * math.pi, 0.2, 0.0,
                 'Heading of the circular velocity after the second impulse'),
    ]
    constants = {'delta_i_rad': c.delta_i_deg * DEG, 'heat_rate_limit_W_m2': q_max,
                 'wall_temperature_limit_K': tw_max,
                 'thrust_regularization': c.thrust_regularization,
                 **dict.fromkeys(CORRECTION_NAMES, 0.0)}
    margin = 1.0 - c.heating_margin

    def heat_rate(x: Any) -> Any:
        cond = flight_condition(atmosphere, aero, x[5] - r_e, x[0])
        return heat.heat_rate_W_m2(cond.density_kg_m3, x[0], cond.mach, cond.knudsen,
                                   cond.temperature_K)

    def dynamics(x: Any, u: Any, p: Any, k: Any) -> Any:
        flight = ca.vertcat(x[FLIGHT_STATES], x[FLIGHT_STATES + 1], u[2])
        return ca.vertcat(point_mass_rhs(x[:FLIGHT_STATES], flight, prop, aero, atmosphere,
                                         earth), x[FLIGHT_STATES + 2], x[FLIGHT_STATES + 3],
                          u[0], u[1])

    def entry_residual(x0: Any, p: Any) -> Any:
        r, v = _deorbit(p[0:3], r_orbit, earth.mu_m3_s2)
        arc = coast_to_radius(r, v, r_ei, -1, earth.mu_m3_s2)
        speed, gamma, heading, lat, _, _ = relative_state(arc.position_m, arc.velocity_m_s, earth)
        return speed, gamma, heading, lat

    def deorbit_mass(p: Any) -> Any:
        return m_i * ca.exp(-ca.sqrt(ca.sumsqr(p[0:3]) + _IMPULSE_EPS_M_S ** 2) / exhaust)

    def final_mass(xf: Any, p: Any) -> Any:
        circ = _circularization(xf, p[3], r_target, earth)
        return xf[6] * ca.exp(-circ['impulse_magnitude_m_s'] / exhaust)

    entry_scales = (('speed', 0, 1.0, 'm/s'), ('flight_path_angle', 1, 1e-4, 'rad'),
                    ('heading', 2, 1e-4, 'rad'), ('latitude', 3, 1e-4, 'rad'))
    boundary = [
        BoundaryConstraint(f'entry_{name}', (lambda i: lambda x0, xf, p, tf, k:
                                             x0[i] - entry_residual(x0, p)[i] - k[4 + i])(index),
                           scale=scale, unit=unit)
        for name, index, scale, unit in entry_scales]
    boundary += [
        BoundaryConstraint('entry_mass', lambda x0, xf, p, tf, k: x0[6] - deorbit_mass(p),
                           scale=1.0, unit='kg'),
        BoundaryConstraint(
            'exit_apoapsis_radius',
            lambda x0, xf, p, tf, k: _circularization(xf, p[3], r_target, earth)[
                'apoapsis_radius_m'] + k[8] - r_target, scale=100.0, unit='m'),
        BoundaryConstraint('final_mass', lambda x0, xf, p, tf, k: final_mass(xf, p) - m_dry,
                           lower=0.0, upper=math.inf, scale=10.0, unit='kg'),
        BoundaryConstraint(
            'target_inclination',
            lambda x0, xf, p, tf, k: _circularization(xf, p[3], r_target, earth)[
                'plane_cosine'] - ca.cos(k[0]), scale=1e-4, unit='1'),
    ]
    path = [
        PathConstraint('heat_rate_W_m2',
                       lambda x, u, p, k: heat_rate(x) / k[1] - margin, upper=0.0, scale=1e-2,
                       unit='1'),
        PathConstraint('wall_temperature_K',
                       lambda x, u, p, k: heat.wall_temperature_K(heat_rate(x)) / k[2] - margin,
                       upper=0.0, scale=1e-2, unit='1'),
    ]

    def propellant_fraction(x0: Any, xf: Any, p: Any, tf: Any, k: Any) -> Any:
        return 1.0 - final_mass(xf, p) / m_i

    def regularization(x: Any, u: Any, p: Any, k: Any) -> Any:
        return k[3] * u[2] * u[2] / (t_max * exhaust * m_i)

    ocp = OptimalControlProblem(
        name='aeroassisted_plane_change', states=states, controls=controls,
        parameters=parameters, dynamics=dynamics,
        final_time=Variable('phase_duration_s', 's', c.phase_duration_min_s,
                            c.phase_duration_max_s, 1000.0),
        constants=constants,
        initial_state={'radius_m': r_ei, 'longitude_rad': 0.0},
        final_state={'radius_m': r_ei, 'flight_path_angle_rad': (0.0, None)},
        path_constraints=path, boundary_constraints=boundary,
        mayer=objective or propellant_fraction, lagrange=regularization,
        objective_scale=1e-2)

    x_sym, u_sym = ca.SX.sym('x', 7), ca.SX.sym('u', 3)  # C8 state and (alpha, sigma, T)
    cond = flight_condition(atmosphere, aero, x_sym[5] - r_e, x_sym[0])
    q_sym = heat.heat_rate_W_m2(cond.density_kg_m3, x_sym[0], cond.mach, cond.knudsen,
                                cond.temperature_K)
    diagnostics = ca.Function(
        'plane_change_diagnostics', [x_sym, u_sym],
        [q_sym, heat.wall_temperature_K(q_sym), cond.mach, cond.knudsen, cond.temperature_K,
         cond.dynamic_pressure_Pa],
        ['x', 'u'], ['heat_rate_W_m2', 'wall_temperature_K', 'mach', 'knudsen',
                     'temperature_K', 'dynamic_pressure_Pa'])
    return PlaneChangeProblem(
        ocp=ocp, config=config, vehicle=vehicle, atmosphere=atmosphere, heating=heat,
        earth=earth, model=model, aerodynamics=aero, constants=constants, thrust_max_N=t_max,
        initial_mass_kg=m_i,
        exhaust_velocity_m_s=exhaust, orbit_radius_m=r_orbit, target_radius_m=r_target,
        interface_radius_m=r_ei, diagnostics=diagnostics)


# -- starting guess ------------------------------------------------------------------------------

def _aero_forces(problem: PlaneChangeProblem, x: Any, alpha: Any) -> tuple[Any, Any]:
    """Lift and drag [N] at state ``x`` and angle of attack ``alpha``, the planned vehicle."""
    from ...dynamics.common import aerodynamic_coefficients, lift_drag_coefficients
    aero = problem.aerodynamics
    cond = flight_condition(problem.atmosphere, aero, x[5] - problem.earth.radius_m, x[0])
    c_l, c_d = lift_drag_coefficients(aerodynamic_coefficients(aero, cond, alpha, 0.0), alpha)
    qs = cond.dynamic_pressure_Pa * aero.reference_area_m2
    return qs * c_l, qs * c_d


def max_lift_to_drag(problem: PlaneChangeProblem, x: np.ndarray,
                     alpha_grid_deg: np.ndarray | None = None) -> tuple[float, float]:
    """
    (L/D)max and its angle of attack [rad] at state ``x`` (zero sideslip, the planned vehicle).

    Uses the aerodynamic model's own ``max_lift_to_drag(M, Kn, T)`` when it has one, else a
    0.25-deg scan of the admissible angles of attack refined by a parabola through the best
    three points (any :class:`~aeroassist_ros.core.models.interfaces.AerodynamicModel`, the trimmed
    vehicle among them).
    """
    aero = problem.aerodynamics
    if hasattr(aero, 'max_lift_to_drag'):
        d = problem.diagnostics(x, np.zeros(3))
        mach, kn, temp = (float(d[i]) for i in (2, 3, 4))
        value, alpha = aero.max_lift_to_drag(max(mach, 1.0), kn, temp)
        return float(value), float(alpha)
    c = problem.config
    grid = np.radians(alpha_grid_deg if alpha_grid_deg is not None else
                      np.arange(max(c.alpha_min_deg, 0.0), c.alpha_max_deg + 1e-9, 0.25))
    lift, drag = _aero_forces(problem, x, grid)
    ratio = np.asarray(lift) / np.asarray(drag)
    k = int(np.clip(np.argmax(ratio), 1, grid.size - 2))
    y0, y1, y2 = ratio[k - 1:k + 2]
    denom = y0 - 2 * y1 + y2
    shift = 0.5 * (y0 - y2) / denom if denom < 0 else 0.0
    h = grid[1] - grid[0]
    return float(y1 - 0.25 * (y0 - y2) * shift), float(grid[k] + shift * h)


def heat_limited_altitude(problem: PlaneChangeProblem, constants: dict[str, float],
                          low_m: float = 40_000.0) -> float:
    """
    Lowest altitude [m] at which circular-speed flight meets both heating limits (with margin).

    Bisection on the heat rate at the Earth-relative speed of a circular equatorial orbit at
    that altitude; the glide of the starting guess flies near it.
    """
    earth = problem.earth
    margin = 1.0 - problem.config.heating_margin
    q_limit = min(constants['heat_rate_limit_W_m2'],
                  problem.heating_radiative_limit(constants['wall_temperature_limit_K']))
    high = problem.config.interface_altitude_m

    def excess(h: float) -> float:
        r = earth.radius_m + h
        speed = math.sqrt(earth.mu_m3_s2 / r) - earth.rotation_rate_rad_s * r
        x = np.array([speed, 0.0, 0.0, 0.0, 0.0, r, problem.initial_mass_kg])
        return float(problem.diagnostics(x, np.zeros(3))[0]) - margin * q_limit

    low = low_m
    if excess(high) > 0.0:
        return high
    if excess(low) < 0.0:
        return low
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if excess(mid) > 0.0 else (low, mid)
    return high


def _inclination(problem: PlaneChangeProblem, x: np.ndarray) -> float:
    r, v = state_to_inertial(x, problem.earth)
    h = np.cross(r, v)
    return math.atan2(math.hypot(h[0], h[1]), h[2])


def plane_change_guess(problem: PlaneChangeProblem, constants: dict[str, float],
                       settings: GuessSettings | None = None) -> InitialGuess:
    """
    Build the documented starting guess: Hohmann-like deorbit, propagated bank-modulated glide.

    (The guessed alpha and sigma become the attitude states, their sampled rates and
    accelerations, clipped to their bounds, the rate states and the acceleration controls.)

    1. Deorbit: a retrograde along-track impulse that puts the vacuum perigee at
       ``settings.perigee_altitude_m`` (Hohmann half-ellipse); its interface state by the
       closed-form coast.
    2. Glide (point-mass equations, :func:`~aeroassist_ros.core.dynamics.propagation.propagate`):
       alpha at (L/D)max of the glide condition; the bank angle gives the vertical lift that
       holds the glide altitude (heat-limited altitude at circular speed plus
       ``glide_offset_m``) through a first-order flight-path-angle command, the rest of the
       lift turns the plane; thrust equal to the drag (``glide_thrust = sustain``) or none.
       Ends when the inertial inclination reaches Delta i_f (or after ``max_glide_s``).
    3. Exit: wings level, full thrust while the osculating apoapsis is below the target
       radius plus ``apoapsis_overshoot_m``, until the interface is crossed going up.

    The circularization heading is the one that reaches Delta i_f at the guessed apoapsis (or
    the coasting heading when the apoapsis latitude exceeds Delta i_f).
    """
    s = settings or problem.config.guess
    earth = problem.earth
    mu = earth.mu_m3_s2
    r0, r_p = problem.orbit_radius_m, earth.radius_m + s.perigee_altitude_m
    apo_speed = math.sqrt(2.0 * mu * r_p / (r0 * (r0 + r_p)))
    impulse = np.array([0.0, apo_speed - math.sqrt(mu / r0), 0.0])
    x_entry, _ = problem.entry(impulse)
    delta_i = constants['delta_i_rad']
    glide_h = heat_limited_altitude(problem, constants) + s.glide_offset_m
    x_glide = x_entry.copy()
    x_glide[5] = earth.radius_m + glide_h
    x_glide[1] = 0.0
    ld_max, alpha_g = max_lift_to_drag(problem, x_glide)
    t_max = problem.thrust_max_N
    w = earth.rotation_rate_rad_s

    x = ca.SX.sym('x', 7)
    lift, drag = _aero_forces(problem, x, alpha_g)
    speed, gamma, heading, lat, radius, mass = x[0], x[1], x[2], x[3], x[5], x[6]
    g = mu / radius ** 2
    thrust_glide = drag if s.glide_thrust == 'sustain' else 0.0 * drag
    thrust_glide = ca.fmin(thrust_glide, t_max)
    gamma_cmd = ca.fmin(ca.fmax(-(radius - earth.radius_m - glide_h)
                                / (speed * s.altitude_time_constant_s), -0.05), 0.05)
    vertical = mass * (speed * (gamma_cmd - gamma) / s.flight_path_time_constant_s
                       + g * ca.cos(gamma) - speed ** 2 / radius * ca.cos(gamma)
                       - 2.0 * w * speed * ca.cos(heading) * ca.cos(lat)
                       - w * w * radius * ca.cos(lat) * (
                           ca.cos(gamma) * ca.cos(lat)
                           + ca.sin(gamma) * ca.sin(heading) * ca.sin(lat)))
    normal = ca.fmax(lift + thrust_glide * math.sin(alpha_g), 1e-6)
    bank = ca.acos(ca.fmin(ca.fmax(vertical / normal, -1.0), 1.0))
    glide_law = ca.Function('guess_glide', [x], [ca.vertcat(alpha_g, bank, thrust_glide)])
    position, velocity = state_to_inertial(x, earth)
    _, _, apo = apoapsis_state(position, velocity, mu)
    goal = problem.target_radius_m + s.apoapsis_overshoot_m
    thrust_exit = t_max * ca.fmin(ca.fmax((goal - apo) / 5_000.0, 0.0), 1.0)
    exit_law = ca.Function('guess_exit', [x], [ca.vertcat(alpha_g, 0.0, thrust_exit)])

    model = problem.model
    # A guess: loose tolerances, and the laws through CasADi's zero-copy buffers (us per call).
    config = PropagatorConfig(relative_tolerance=1e-6, absolute_tolerance=1e-4)
    glide_fast, exit_fast = BufferedFunction(glide_law), BufferedFunction(exit_law)
    floor = altitude_crossing(problem.config.minimum_altitude_m + 1_000.0, -1, True, 'floor')
    period = 2.0 * math.pi * math.sqrt(problem.orbit_radius_m ** 3 / mu)
    glide = propagate(
        model, x_entry, (0.0, s.max_glide_orbits * period), lambda t, y: glide_fast(y),
        events=[custom_event('inclination_reached',
                             lambda t, y: _inclination(problem, y) - delta_i, 1), floor],
        config=config)
    climb = propagate(
        model, glide.final_state, (glide.t[-1], glide.t[-1] + 10_000.0),
        lambda t, y: exit_fast(y),
        events=[altitude_crossing(problem.config.interface_altitude_m, 1, True, 'exit'), floor],
        config=config)
    time = np.concatenate([glide.t, climb.t[1:]])
    states = np.vstack([glide.states, climb.states[1:]])
    controls = np.vstack([glide.controls, climb.controls[1:]])
    if climb.terminated_by != 'exit':
        # Not a flyable guess, but still a start: close the gap to the interface linearly.
        states = states.copy()
        states[-1, 5] = problem.interface_radius_m
        states[-1, 1] = abs(states[-1, 1])
    keep = np.concatenate([[True], np.diff(time) > 1e-9])
    time, states, controls = time[keep], states[keep], controls[keep]
    sample_t = np.linspace(time[0], time[-1], s.samples)
    flight_s = np.column_stack([np.interp(sample_t, time, states[:, k]) for k in range(7)])
    attitude_s = np.column_stack([np.interp(sample_t, time, controls[:, k]) for k in range(2)])
    c = problem.config
    attitude_s[:, 0] = np.clip(attitude_s[:, 0], c.alpha_min_deg * DEG, c.alpha_max_deg * DEG)
    attitude_s[:, 1] = np.clip(attitude_s[:, 1], c.bank_min_deg * DEG, c.bank_max_deg * DEG)
    rate_bounds = (c.alpha_rate_max_deg_s * DEG, c.bank_rate_max_deg_s * DEG)
    acc_bounds = (c.alpha_acceleration_max_deg_s2 * DEG, c.bank_acceleration_max_deg_s2 * DEG)
    rates_s = np.column_stack([np.clip(np.gradient(attitude_s[:, k], sample_t), -rate_bounds[k],
                                       rate_bounds[k]) for k in range(2)])
    accelerations_s = np.column_stack([np.clip(np.gradient(rates_s[:, k], sample_t),
                                               -acc_bounds[k], acc_bounds[k]) for k in range(2)])
    states_s = np.column_stack([flight_s, attitude_s, rates_s])
    controls_s = np.column_stack([accelerations_s, np.interp(sample_t, time, controls[:, 2])])
    circ = problem.circularization(states[-1], 0.0)
    up, east, north = circ['impulse_axes']
    v_a = circ['apoapsis_velocity_m_s']
    coast_heading = math.atan2(float(v_a @ north), float(v_a @ east))
    ratio = math.cos(delta_i) / max(math.cos(float(circ['apoapsis_latitude_rad'])), 1e-9)
    circ_heading = math.copysign(math.acos(min(ratio, 1.0)), coast_heading) \
        if ratio <= 1.0 else coast_heading
    return InitialGuess(time_s=sample_t - sample_t[0], states=states_s, controls=controls_s,
                        final_time_s=float(sample_t[-1] - sample_t[0]),
                        parameters=np.concatenate([impulse, [circ_heading]]))


# -- the planner ---------------------------------------------------------------------------------

class WarmStartSolver(OcpSolver):
    """
    :class:`~.solve.OcpSolver` for re-solves after a small change of the constants.

    IPOPT starts from a solution's primal point **and** multipliers with a small initial
    barrier parameter (``warm_start_init_point``; Wachter and Biegler 2006, section 3.6), so a
    re-solve after a millimetre-per-second coast correction takes a few iterations instead of
    a cold barrier start. Only for guesses that are solutions on the same transcription.
    """

    def __init__(self, problem: OptimalControlProblem, transcription: Any,
                 settings: IpoptSettings, mu_init: float = 1e-6) -> None:
        import time as _time
        start = _time.perf_counter()
        self.problem = problem
        self.transcription = transcription
        self.settings = settings
        self.nlp = transcription.discretize(problem)
        self.discretize_time_s = _time.perf_counter() - start
        options = settings.ipopt_options()
        options.update({'ipopt.warm_start_init_point': 'yes', 'ipopt.mu_init': mu_init,
                        'ipopt.warm_start_bound_push': 1e-9,
                        'ipopt.warm_start_mult_bound_push': 1e-9,
                        'ipopt.warm_start_slack_bound_push': 1e-9})
        nlp = self.nlp
        self._solver = ca.nlpsol('planner_warm_restart', 'ipopt',
                                 {'x': nlp.w, 'f': nlp.objective, 'g': nlp.g, 'p': nlp.c},
                                 options)
        self.build_time_s = _time.perf_counter() - start

    def solve(self, guess: Any, constants: Mapping[str, float] | None = None) -> Any:
        """Re-solve from ``guess`` (an OcpSolution of this transcription) and its multipliers."""
        nlp = self.nlp
        w0 = self.initial_point(guess)
        if w0 is not guess.decision and guess.decision.size != w0.size:
            raise ValueError('WarmStartSolver: the guess is not a solution of this program')
        c = self.problem.constant_vector(constants)
        import time as _time
        start = _time.perf_counter()
        out = self._solver(x0=w0, lam_x0=guess.multipliers_x, lam_g0=guess.multipliers_g,
                           lbx=nlp.lbw, ubx=nlp.ubw, lbg=nlp.lbg, ubg=nlp.ubg, p=c)
        wall = _time.perf_counter() - start
        stats = self._solver.stats()
        status = str(stats.get('return_status', 'unknown'))
        iterations = int(stats.get('iter_count', -1))
        solution = self._solution(out, c, status, iterations, wall, stats)
        if not solution.success:
            raise PlannerError(f'{self.problem.name}: warm re-solve did not converge ({status}) '
                               f'after {iterations} iterations', status, iterations, solution)
        return solution


#: The documented family of starting guesses of the multi-start, in the order they are tried
#: (``guess.starts`` takes the first ones): overrides of :class:`GuessSettings`.
GUESS_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ('sustained glide', {'glide_thrust': 'sustain'}),
    ('unpowered glide', {'glide_thrust': 'none'}),
    ('unpowered glide, 3 km higher', {'glide_thrust': 'none', 'glide_offset_m': 4e3}),
    ('sustained glide, steeper deorbit', {'glide_thrust': 'sustain', 'perigee_altitude_m': 70e3}),
    ('unpowered glide, steep deorbit', {'glide_thrust': 'none', 'perigee_altitude_m': 60e3}),
    ('sustained glide, short', {'glide_thrust': 'sustain', 'max_glide_orbits': 0.15}),
    ('sustained glide, 3 km higher', {'glide_thrust': 'sustain', 'glide_offset_m': 4e3}),
    ('unpowered glide, long', {'glide_thrust': 'none', 'max_glide_orbits': 0.45}),
)


class PlaneChangePlanner:
    """
    Plans aeroassisted plane changes for one vehicle, atmosphere and configuration.

    The problem is declared once and the CasADi/IPOPT solver built once per transcription
    setting (on first use, then cached in this object: no module-level state, so several
    planners may live in one process, e.g. in a ROS node); every solve only runs IPOPT, with
    Delta i_f and the limits as constants of the program.

    Parameters
    ----------
    config
        Settings (default: :class:`PlaneChangeConfig` defaults).
    vehicle
        Default: the reference spacecraft (``config/vehicles/reference_spacecraft.yaml``).
    atmosphere
        Default: :class:`~aeroassist_ros.core.models.atmosphere.US76Atmosphere`.
    earth, heating, objective
        See :func:`plane_change_problem`.

    Notes
    -----
    Local optima (DESIGN.md 4.12): :meth:`solve` runs a multi-start over the first
    ``guess.starts`` entries of :data:`GUESS_VARIANTS` (sustained or unpowered glide, deorbit
    steepness, glide altitude and length) on the one built solver, keeps the least propellant
    and reports every start (the spread); :meth:`sweep` walks Delta i_f by continuation.
    Regularisation: with ``thrust_regularization`` w > 0 the best solution is re-solved with
    w = 0 from it and both propellant fractions are reported.

    """

    def __init__(self, config: PlaneChangeConfig | None = None, vehicle: Vehicle | None = None,
                 atmosphere: AtmosphereModel | None = None, earth: Earth = DEFAULT_EARTH,
                 heating: Any = None, objective: Callable[..., Any] | None = None) -> None:
        if vehicle is None:
            from ...models.vehicle import load_vehicle
            vehicle = load_vehicle()
        if atmosphere is None:
            from ...models.atmosphere import build_atmosphere
            atmosphere = build_atmosphere()
        self.config = config or PlaneChangeConfig()
        self.problem = plane_change_problem(self.config, vehicle, atmosphere, earth, heating,
                                            objective)
        self._solvers: dict[tuple[Any, Any], Any] = {}
        #: Diagnostics of the last solve: entry-speed correction changes, refinement iterations.
        self.last_coast_changes: list[float] = []
        self.last_refine_iterations: list[int] = []

    # -- building ---------------------------------------------------------------------------

    def transcription(self, settings: TranscriptionSettings | None = None) -> Any:
        """
        Return the transcription of ``settings`` (default: the configuration's).

        ``radau``: :class:`~.radau_linear.LinearControlRadau` (controls linear between the mesh
        edges); ``multiple_shooting``: :class:`~.transcription.MultipleShooting` with linear
        controls (the same control parametrization). ``symbolic = auto`` means MX for both:
        an SX graph of this aerodynamic model takes seconds to build and is not faster to
        evaluate.
        """
        from ..radau_linear import LinearControlRadau
        from ..transcription import MultipleShooting
        s = settings or self.config.transcription
        if s.method == 'multiple_shooting' and s.control != 'linear':
            raise ConfigError('transcription.control: the plane-change planner needs linear '
                              f'controls (the parametrization it re-integrates), got '
                              f'{s.control!r}')
        graph = 'MX' if s.symbolic == 'auto' else s.symbolic
        if s.method == 'radau':
            return LinearControlRadau(s.intervals, s.degree, symbolic=graph)
        return MultipleShooting(s.intervals, s.substeps, 'linear', symbolic=graph)

    def solver(self, settings: TranscriptionSettings | None = None,
               ipopt: IpoptSettings | None = None) -> Any:
        """Return the built :class:`~.solve.OcpSolver` of a transcription setting (cached)."""
        key = (settings or self.config.transcription, ipopt or self.config.ipopt)
        if key not in self._solvers:
            self._solvers[key] = OcpSolver(self.problem.ocp, self.transcription(key[0]), key[1])
        return self._solvers[key]

    def coarse_solver(self) -> Any:
        """Return the solver of the coarse multi-start (looser tolerance, iteration cap)."""
        c = self.config
        return self.solver(c.coarse_transcription, c.ipopt.with_overrides({
            'max_iterations': c.coarse_max_iterations, 'tolerance': c.coarse_tolerance,
            'constraint_tolerance': c.coarse_tolerance}))

    def guesses(self, delta_i_deg: float, starts: int | None = None) -> dict[str, InitialGuess]:
        """Return the documented starting guesses: the first ``starts`` guess variants."""
        count = starts if starts is not None else self.config.guess.starts
        constants = self.problem.constants_for(delta_i_deg)
        out: dict[str, InitialGuess] = {}
        for label, overrides in GUESS_VARIANTS[:max(1, count)]:
            settings = self.config.guess.with_overrides(overrides)
            out[label] = plane_change_guess(self.problem, constants, settings)
        return out

    # -- solving ----------------------------------------------------------------------------

    def solve(self, delta_i_deg: float | None = None, *, starts: int | None = None,
              warm_start: Any = None, validate: bool = True,
              transcription: TranscriptionSettings | None = None) -> Any:
        """
        Plan the plane change to ``delta_i_deg`` (default: the configuration's Delta i_f).

        Parameters
        ----------
        delta_i_deg
            Target inclination change [deg].
        starts
            Number of multi-start guesses (default ``guess.starts``); ignored with a
            ``warm_start``.
        warm_start
            An :class:`~.solution.OcpSolution` (or a result holding one) to start from instead
            of the documented guesses (continuation).
        validate
            Re-integrate the plan with the independent propagator
            (:func:`~.plane_change_result.reintegrate`).
        transcription
            Transcription settings (default: the configuration's).

        Returns
        -------
        PlaneChangeResult
            The whole timeline, the check and the propulsive comparison.

        Raises
        ------
        PlaneChangeUnreachable
            No start converged: the message says the target may not be reachable under the
            limits, with every start's IPOPT status (never a partial result).

        """
        import time as _time
        from .plane_change_result import assemble_result, reintegrate
        start_time = _time.perf_counter()
        delta_i = self.config.delta_i_deg if delta_i_deg is None else float(delta_i_deg)
        if not 0.0 < delta_i < 90.0:
            raise ValueError(f'delta_i_deg: {delta_i} must lie in (0, 90) deg')
        constants = self.problem.constants_for(delta_i)
        solver = self.solver(transcription)
        coarse = warm_start is None and self.config.coarse_start
        stage = self.coarse_solver() if coarse else solver
        if warm_start is not None:
            initial = getattr(warm_start, 'solution', warm_start)
            candidates: dict[str, Any] = {'warm start': initial}
            previous = getattr(warm_start, 'constants', None)
            if previous:  # a previous result: start from its coast corrections
                constants.update({name: previous[name] for name in CORRECTION_NAMES})
        else:
            candidates = self.guesses(delta_i, starts)
        timings = {'setup_s': _time.perf_counter() - start_time}
        attempts: dict[str, Any] = {}
        iterations: dict[str, int] = {}
        best, best_label, errors = None, '', []
        ipopt_time = 0.0
        for label, guess in candidates.items():
            try:
                solution = stage.solve(guess, constants)
            except PlannerError as error:
                attempts[label] = error.status
                iterations[f'start: {label}'] = error.iterations
                errors.append((label, error))
                if error.iterate is not None:
                    ipopt_time += error.iterate.solve_time_s
                continue
            iterations[f'start: {label}'] = solution.iterations
            ipopt_time += solution.solve_time_s
            attempts[label] = float(solution.objective)
            if best is None or solution.objective < best.objective:
                best, best_label = solution, label
        if best is None:
            raise self._unreachable(delta_i, constants, errors)
        timings['starts_s'] = _time.perf_counter() - start_time - sum(timings.values())
        if coarse:
            if self.config.coast_refinements:
                constants.update(self.problem.coast_corrections(best))
            try:
                best = solver.solve(best, constants)
            except PlannerError as error:
                raise self._unreachable(delta_i, constants, [('fine mesh', error)]) from error
            ipopt_time += best.solve_time_s
            iterations['final mesh'] = best.iterations
            timings['fine_s'] = _time.perf_counter() - start_time - sum(timings.values())
        best, constants, ipopt_time = self._refine_coasts(solver, best, constants, ipopt_time)
        for k, n in enumerate(self.last_refine_iterations):
            iterations[f'coast refinement {k + 1}'] = n
        unregularized: float | None = None
        if constants['thrust_regularization'] > 0.0:
            try:
                polished = solver.solve(best, {**constants, 'thrust_regularization': 0.0})
                ipopt_time += polished.solve_time_s
                unregularized = float(polished.objective)
            except PlannerError:
                unregularized = None
        timings['refine_s'] = _time.perf_counter() - start_time - sum(timings.values())
        planned = _time.perf_counter() - start_time
        settings = transcription or self.config.transcription
        refinements: list[dict[str, Any]] = []
        while True:
            result = assemble_result(self.problem, best, constants, attempts=attempts,
                                     best_start=best_label, unregularized=unregularized,
                                     wall_time_s=0.0, solve_time_s=ipopt_time)
            timings['assemble_s'] = _time.perf_counter() - start_time - sum(timings.values())
            if unregularized is None and constants['thrust_regularization'] == 0.0:
                result.propellant_fraction_unregularized = result.propellant_fraction
            if not validate:
                break
            result.reintegration = check = reintegrate(result)
            timings['validate_s'] = _time.perf_counter() - start_time - sum(timings.values())
            if check.lands_in_target and check.limits_respected:
                break
            if len(refinements) >= self.config.mesh_refinements:
                break
            # The mesh is too coarse for the open-loop pass: twice the intervals, warm-started.
            refinements.append({'intervals': settings.intervals,
                                'radius_error_m': check.radius_error_m,
                                'eccentricity': check.eccentricity,
                                'inclination_error_deg': check.inclination_error_deg,
                                'limits_respected': check.limits_respected})
            settings = settings.with_overrides({'intervals': 2 * settings.intervals})
            solver = self.solver(settings)
            try:
                best = solver.solve(best, constants)
            except PlannerError:
                break
            ipopt_time += best.solve_time_s
            iterations[f'mesh {settings.intervals}'] = best.iterations
            best, constants, ipopt_time = self._refine_coasts(solver, best, constants,
                                                              ipopt_time)
            timings['mesh_refinement_s'] = (_time.perf_counter() - start_time
                                            - sum(timings.values()))
        result.mesh_refinements = refinements
        result.intervals = settings.intervals
        result.wall_time_s = _time.perf_counter() - start_time
        result.planning_time_s = planned
        result.timings = timings
        result.iterations = iterations
        return result

    def _warm_solver(self, solver: Any) -> WarmStartSolver:
        """Return the warm-restart twin of a built solver (cached with it)."""
        key = ('warm', id(solver))
        if key not in self._solvers:
            self._solvers[key] = WarmStartSolver(self.problem.ocp, solver.transcription,
                                                 solver.settings)
        return self._solvers[key]

    def _refine_coasts(self, solver: Any, solution: Any, constants: dict[str, float],
                       ipopt_time: float) -> tuple[Any, dict[str, float], float]:
        """
        Make the Kepler coasts consistent with the atmosphere above the interface.

        Fixed-point iteration: propagate the coasts of the current solution (atmosphere on),
        put the differences to the closed form into the constants, re-solve warm-started;
        stop when the entry-speed correction changes by less than
        ``coast_tolerance_m_s`` (at most ``coast_refinements`` re-solves). The open-loop pass
        amplifies an interface error of 1 mm/s to about 1 km at the exit (measured), which is
        why the plan and the propagator must agree this closely.
        """
        tol = self.config.coast_tolerance_m_s
        self.last_coast_changes = []
        self.last_refine_iterations = []
        for _ in range(self.config.coast_refinements):
            corrections = self.problem.coast_corrections(solution)
            change = abs(corrections['entry_speed_correction_m_s']
                         - constants['entry_speed_correction_m_s'])
            change_r = abs(corrections['apoapsis_radius_correction_m']
                           - constants['apoapsis_radius_correction_m'])
            self.last_coast_changes.append(change)
            if change < tol and change_r < 1.0:
                break
            constants = {**constants, **corrections}
            try:
                solution = self._warm_solver(solver).solve(solution, constants)
            except PlannerError:  # fall back to a plain (barrier from scratch) re-solve
                solution = solver.solve(solution, constants)
            ipopt_time += solution.solve_time_s
            self.last_refine_iterations.append(solution.iterations)
        return solution, constants, ipopt_time

    def sweep(self, delta_i_deg: list[float] | np.ndarray, validate: bool = False,
              starts: int | None = None) -> list[Any]:
        """
        Solve a series of Delta i_f by continuation: each warm-started from the previous.

        The first value uses the multi-start; a step whose warm start fails is retried with
        the multi-start (cold), so a failure of the continuation never hides a solution.
        Raises :class:`PlaneChangeUnreachable` at the first unreachable value.
        """
        results: list[Any] = []
        previous = None
        for value in delta_i_deg:
            result = None
            if previous is not None:
                try:
                    result = self.solve(float(value), warm_start=previous, validate=validate)
                except PlaneChangeUnreachable:
                    result = None
            if result is None:
                result = self.solve(float(value), starts=starts, validate=validate)
            results.append(result)
            previous = result
        return results

    def _unreachable(self, delta_i: float, constants: dict[str, float],
                     errors: list[tuple[str, PlannerError]]) -> PlaneChangeUnreachable:
        p = self.problem
        statuses = '; '.join(f'{label}: {error.status} after {error.iterations} iterations'
                             for label, error in errors)
        last = errors[-1][1]
        worst = ''
        if last.iterate is not None and last.iterate.violations:
            name, value = max(last.iterate.violations.items(), key=lambda kv: kv[1])
            worst = f' Largest violation at the last iterate: {name} ({value:.3g}).'
        message = (
            f'Delta i_f = {delta_i:g} deg is not reachable by {p.vehicle.name} under the limits, '
            f'or no feasible trajectory was found: propellant down to the dry mass '
            f'{p.vehicle.mass.dry_mass_kg:g} kg (at most '
            f'{1 - p.vehicle.mass.dry_mass_kg / p.initial_mass_kg:.3f} of the initial mass), '
            f'heat rate <= {constants["heat_rate_limit_W_m2"] / 1e4:g} W/cm^2, wall '
            f'temperature <= {constants["wall_temperature_limit_K"]:g} K, thrust <= '
            f'{p.thrust_max_N:g} N, impulses <= {p.config.impulse_max_m_s:g} m/s per axis. '
            f'IPOPT: {statuses}.{worst}')
        return PlaneChangeUnreachable(message, last.status, last.iterations, last.iterate)
