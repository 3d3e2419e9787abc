# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Configuration of the plane-change planner: the mission, the limits, the mesh and the guess.

Declared once (:class:`PlaneChangeConfig`, :class:`GuessSettings`), read from
``config/planner/plane_change.yaml`` by :func:`load_plane_change_config`.
"""

from __future__ import annotations

from collections.abc import Mapping
import dataclasses
from typing import Any


from ...solve import IpoptSettings
from ...transcription import TranscriptionSettings
from ....config.params import Config, ConfigError, param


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
    from ....config.resources import config_dir
    source = path if path is not None else str(config_dir() / 'planner' / 'plane_change.yaml')
    config = PlaneChangeConfig.from_yaml(source)
    if overrides:
        config = config.with_overrides(overrides)
    return config
