# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The vehicle file: mass properties, propulsion, aerodynamics, geometry, control surfaces, heating.

Every value is declared once in the dataclasses below. :class:`VehicleConfig` composes the
sections (YAML top-level keys ``mass``, ``propulsion``, ``aerodynamics``, ``geometry``,
``control_surfaces``, ``heating``); :func:`load_vehicle_config` reads a file of
``config/vehicles/`` (the reference spacecraft of the paper's Fig. 1 is
``reference_spacecraft.yaml``). The models built from it are in :mod:`.vehicle`.
"""

from __future__ import annotations

from collections.abc import Mapping
import dataclasses
from pathlib import Path
from typing import Any

from ..config.params import Config, ConfigError, param
from ..config.resources import config_dir, data_path
from ..earth.constants import (DEG, STANDARD_GRAVITY_M_S2, STEFAN_BOLTZMANN_W_M2_K4,
                               W_PER_M2_PER_W_PER_CM2)


@dataclasses.dataclass(frozen=True)
class MassProperties(Config):
    """Initial mass and principal moments of inertia about the c.g., body FRD axes (Fig. 1)."""

    mass_kg: float = param(8562.0, unit='kg', minimum=1.0, description='Initial (wet) mass m_i')
    dry_mass_kg: float = param(
        3000.0, unit='kg', minimum=1.0,
        description='Mass below which no propellant is left (thrust is cut off)')
    inertia_xx_kg_m2: float = param(10185.0, unit='kg m^2', minimum=1e-6,
                                    description='Principal moment of inertia I_xx')
    inertia_yy_kg_m2: float = param(45547.0, unit='kg m^2', minimum=1e-6,
                                    description='Principal moment of inertia I_yy')
    inertia_zz_kg_m2: float = param(48326.0, unit='kg m^2', minimum=1e-6,
                                    description='Principal moment of inertia I_zz')

    def check(self) -> None:
        """Check the dry mass is below the initial mass and the triangle inequality."""
        if self.dry_mass_kg >= self.mass_kg:
            raise ConfigError(f'dry_mass_kg: {self.dry_mass_kg} must be below mass_kg '
                              f'{self.mass_kg}')
        ixx, iyy, izz = self.inertia_xx_kg_m2, self.inertia_yy_kg_m2, self.inertia_zz_kg_m2
        if ixx + iyy < izz or iyy + izz < ixx or izz + ixx < iyy:
            raise ConfigError('inertia_*: principal moments violate the triangle inequality '
                              f'({ixx}, {iyy}, {izz})')


@dataclasses.dataclass(frozen=True)
class Propulsion(Config):
    """Rocket engine along body x (DESIGN.md 4.9): continuous level or on-off pulses."""

    specific_impulse_s: float = param(400.0, unit='s', minimum=1.0,
                                      description='Specific impulse Isp (c = Isp g0)')
    thrust_max_N: float = param(89_000.0, unit='N', minimum=0.0,
                                description='Maximum thrust T_max (throttle 1)')
    pulse_thrust_N: float = param(89_000.0, unit='N', minimum=0.0,
                                  description='Thrust level T0 of an on-off pulse')
    pulse_width_s: float = param(0.02, unit='s', minimum=1e-4, maximum=100.0,
                                 description='Duration of one on-off pulse')
    max_pulse_frequency_Hz: float = param(
        50.0, unit='Hz', minimum=0.0,
        description='Highest burning frequency nu_T (pulse width times frequency <= 1)')

    @property
    def exhaust_velocity_m_s(self) -> float:
        """Effective exhaust velocity c = Isp g0 [m/s]."""
        return self.specific_impulse_s * STANDARD_GRAVITY_M_S2

    def check(self) -> None:
        """Check that the pulse train fits in time: width times maximum frequency <= 1."""
        if self.pulse_width_s * self.max_pulse_frequency_Hz > 1.0 + 1e-12:
            raise ConfigError(
                f'pulse_width_s * max_pulse_frequency_Hz = '
                f'{self.pulse_width_s * self.max_pulse_frequency_Hz:g} exceeds 1')


@dataclasses.dataclass(frozen=True)
class Aerodynamics(Config):
    """
    Reference quantities, free-molecular surface parameters and the Table 1 database.

    See :mod:`aeroassist_ros.core.models.aero` for the model. The defaults are the paper's
    Fig. 1 and Table 1 read literally (DESIGN.md 4.4): Kn = lambda / L with the overall length
    L = 8.62 m, and Table 1 placed at that Knudsen number at 80 km. ``model`` picks the
    aerodynamic model: ``transition`` (default) corrects Table 1 for the flight's Mach and
    Knudsen numbers with the bridged panel model; ``table`` flies Table 1 (and the control
    surfaces) at the table's condition at every altitude, the paper's statement that the
    coefficients "do not practically change" taken as the model.
    """

    model: str = param('transition', unit='1', choices=('transition', 'table'),
                       description='Aerodynamic model: transition (Table 1 corrected for Mach and '
                                   'Knudsen) or table (Table 1 at its condition everywhere)')
    reference_area_m2: float = param(26.62, unit='m^2', minimum=1e-6,
                                     description='Reference (planform) area S')
    overall_length_m: float = param(8.62, unit='m', minimum=1e-6,
                                    description='Overall length L')
    span_m: float = param(4.23, unit='m', minimum=1e-6, description='Wing span b')
    moment_reference_length_m: float = param(
        8.62, unit='m', minimum=1e-6,
        description='Reference length l of all three moment coefficients (M = q S l C_m)')
    knudsen_reference_length_m: float = param(
        8.62, unit='m', minimum=1e-9,
        description='Length l_ref of Kn = lambda / l_ref (the paper: the overall length L; '
                    'the rarefied variant calibrates 0.0629 m so that Kn(80 km) = 0.07)')
    ratio_of_specific_heats: float = param(
        1.4, unit='1', minimum=1.01, maximum=5.0 / 3.0,
        description='Ratio of specific heats of the free stream (speed ratio, C_p,max)')
    wall_temperature_K: float = param(
        1000.0, unit='K', minimum=1.0,
        description='Wall temperature T_w of the free-molecular coefficients')
    normal_momentum_accommodation: float = param(
        1.0, unit='1', minimum=0.0, maximum=1.0,
        description='Normal-momentum accommodation sigma_n (alpha_n of Appendix A)')
    tangential_momentum_accommodation: float = param(
        1.0, unit='1', minimum=0.0, maximum=1.0,
        description='Tangential-momentum accommodation sigma_t (alpha_t of Appendix A)')
    energy_accommodation: float = param(
        1.0, unit='1', minimum=0.0, maximum=1.0,
        description='Thermal accommodation of translational energy alpha_e (Appendix A)')
    internal_energy_accommodation: float = param(
        1.0, unit='1', minimum=0.0, maximum=1.0,
        description='Accommodation of internal energy alpha_e^B (Appendix A)')
    continuum_skin_friction: float = param(
        0.0, unit='1', minimum=0.0, maximum=0.1,
        description='Continuum shear / (q cos eta) on every wetted panel')
    table_file: str = param('table1_m21_kn007.csv', unit='',
                            description='Body coefficient table: file in core/data or a path')
    table_rolling_moment_factor: float = param(
        0.01, unit='1', minimum=0.0, maximum=1.0,
        description='Factor on the C_mx column of the table file (stored as printed / 10, '
                    'per the printed header): 0.01 reads the column as C_mx x 10^3 like C_my '
                    'and C_mz (see README, "Table 1 rolling moment"); 1 keeps the header')
    table_mach: float = param(21.0, unit='1', minimum=1.0,
                              description='Mach number of the table (reference condition)')
    table_knudsen: float = param(
        0.00051071, unit='1', minimum=0.0,
        description='Knudsen number of the table (reference condition: Kn(80 km) with l_ref)')
    table_freestream_temperature_K: float = param(
        198.64, unit='K', minimum=1.0,
        description='Free-stream temperature of the reference condition (US76, 80 km)')
    extension_blend_deg: float = param(
        5.0, unit='deg', minimum=0.01, maximum=90.0,
        description='Outside the table: angle over which the table slope gives way to the '
                    'panel model')

    def check(self) -> None:
        """Check that the table file exists (a file name in core/data, or a path)."""
        if Path(self.table_file).is_file():
            return
        try:
            data_path(self.table_file)
        except FileNotFoundError:
            raise ConfigError(f'table_file: {self.table_file!r} is neither a file in core/data '
                              'nor an existing path') from None


@dataclasses.dataclass(frozen=True)
class Geometry(Config):
    """
    Reference panel geometry (see :mod:`.aero.panels`): a flat-bottomed lifting body.

    Planform: trapezoid of the overall length and span with the reference area. The c.g. station
    is at the panel model's aerodynamic centre for alpha = 10-45 deg at M = 21, Kn = 0.07, so
    that the stand-in geometry is nearly neutral in pitch like Table 1.
    """

    nose_height_m: float = param(0.35, unit='m', minimum=0.0,
                                 description='Roof ridge height above the flat bottom at the nose')
    base_height_m: float = param(1.6, unit='m', minimum=1e-3,
                                 description='Roof ridge height above the flat bottom at the base')
    cg_from_nose_m: float = param(5.45, unit='m', minimum=0.0,
                                  description='Station of the c.g. aft of the nose')
    cg_above_bottom_m: float = param(0.4, unit='m', minimum=0.0,
                                     description='Height of the c.g. above the flat bottom')
    fin_area_m2: float = param(2.0, unit='m^2', minimum=1e-3,
                               description='Area of one face of the fixed vertical fin')


@dataclasses.dataclass(frozen=True)
class _Surface(Config):
    """Fields shared by the control surfaces (defaults overridden per surface)."""

    area_fraction: float = param(0.08, unit='1', minimum=1e-4, maximum=0.5,
                                 description='Area of the surface over the reference area S')
    chord_m: float = param(1.05, unit='m', minimum=1e-3,
                           description='Chord from hinge line to trailing edge')
    min_deflection_deg: float = param(-30.0, unit='deg', minimum=-90.0, maximum=0.0,
                                      description='Lowest deflection')
    max_deflection_deg: float = param(30.0, unit='deg', minimum=0.0, maximum=90.0,
                                      description='Highest deflection')
    max_rate_deg_s: float = param(20.0, unit='deg/s', minimum=1e-3,
                                  description='Highest deflection rate')

    @property
    def deflection_limits_rad(self) -> tuple[float, float]:
        """(lowest, highest) deflection [rad]."""
        return self.min_deflection_deg * DEG, self.max_deflection_deg * DEG

    @property
    def max_rate_rad_s(self) -> float:
        """Highest deflection rate [rad/s]."""
        return self.max_rate_deg_s * DEG


@dataclasses.dataclass(frozen=True)
class Elevator(_Surface):
    """Elevator (body flap at the bottom trailing edge); positive trailing edge down."""


@dataclasses.dataclass(frozen=True)
class Ailerons(_Surface):
    """The pair of ailerons; positive = right trailing edge down, left up."""

    area_fraction: float = param(0.08, unit='1', minimum=1e-4, maximum=0.5,
                                 description='Area of the PAIR over S (each aileron has half)')


@dataclasses.dataclass(frozen=True)
class Rudder(_Surface):
    """Rudder on the trailing edge of the vertical fin; positive trailing edge left."""


@dataclasses.dataclass(frozen=True)
class ControlSurfaces(Config):
    """Elevator, ailerons and rudder: areas, chords, deflection limits and rates (paper: ~8% S)."""

    elevator: Elevator = dataclasses.field(default_factory=Elevator)
    aileron: Ailerons = dataclasses.field(default_factory=Ailerons)
    rudder: Rudder = dataclasses.field(default_factory=Rudder)


@dataclasses.dataclass(frozen=True)
class Heating(Config):
    """
    Stagnation-region heating and its limits (DESIGN.md 4.8).

    The paper gives no nose radius or emissivity; R_N = 1 m and epsilon = 0.85 are defaults.
    """

    nose_radius_m: float = param(1.0, unit='m', minimum=1e-3,
                                 description='Effective nose radius R_N of the Sutton-Graves law')
    sutton_graves_constant: float = param(
        1.7415e-4, unit='kg^0.5/m', minimum=0.0,
        description='k of q = k sqrt(rho / R_N) V^3 (Earth air, SI)')
    emissivity: float = param(0.85, unit='1', minimum=1e-3, maximum=1.0,
                              description='Surface emissivity of the radiative equilibrium')
    heat_rate_limit_W_cm2: float = param(50.0, unit='W/cm^2', minimum=0.0,
                                         description='Highest admissible heat-transfer rate')
    wall_temperature_limit_K: float = param(1666.0, unit='K', minimum=0.0,
                                            description='Highest admissible wall temperature')

    @property
    def heat_rate_limit_W_m2(self) -> float:
        """Heat-rate limit [W/m^2]."""
        return self.heat_rate_limit_W_cm2 * W_PER_M2_PER_W_PER_CM2

    @property
    def heat_rate_at_temperature_limit_W_m2(self) -> float:
        """Heat rate whose radiative-equilibrium wall temperature is the limit [W/m^2]."""
        return self.emissivity * STEFAN_BOLTZMANN_W_M2_K4 * self.wall_temperature_limit_K ** 4

    @property
    def binding_heat_rate_limit_W_m2(self) -> float:
        """Return the lower of the two limits, expressed as a heat rate [W/m^2]."""
        return min(self.heat_rate_limit_W_m2, self.heat_rate_at_temperature_limit_W_m2)


def vehicle_path(name: str = 'reference_spacecraft') -> Path:
    """Path of ``config/vehicles/<name>.yaml``; ``name`` may also be a path to a YAML file."""
    candidate = Path(name)
    if candidate.suffix in ('.yaml', '.yml'):
        return candidate
    path = config_dir() / 'vehicles' / f'{name}.yaml'
    if not path.is_file():
        known = sorted(p.stem for p in (config_dir() / 'vehicles').glob('*.yaml'))
        raise ConfigError(f'unknown vehicle {name!r}; known: {", ".join(known)}')
    return path


@dataclasses.dataclass(frozen=True)
class VehicleConfig(Config):
    """The whole vehicle description, as in ``config/vehicles/<name>.yaml``."""

    KIND = 'vehicle'

    name: str = param('reference_spacecraft', unit='', description='Short name of the vehicle')
    description: str = param('Reference spacecraft of the paper (Fig. 1, Table 1)', unit='',
                             description='One line shown in listings')
    mass: MassProperties = dataclasses.field(default_factory=MassProperties)
    propulsion: Propulsion = dataclasses.field(default_factory=Propulsion)
    aerodynamics: Aerodynamics = dataclasses.field(default_factory=Aerodynamics)
    geometry: Geometry = dataclasses.field(default_factory=Geometry)
    control_surfaces: ControlSurfaces = dataclasses.field(default_factory=ControlSurfaces)
    heating: Heating = dataclasses.field(default_factory=Heating)

    def check(self) -> None:
        """Check that the reference geometry can be built (planform, c.g., surfaces)."""
        aero, geo = self.aerodynamics, self.geometry
        if geo.cg_from_nose_m > aero.overall_length_m:
            raise ConfigError(f'geometry.cg_from_nose_m: {geo.cg_from_nose_m} is behind the base '
                              f'(aerodynamics.overall_length_m = {aero.overall_length_m})')
        lo, hi = 0.5 * aero.overall_length_m * aero.span_m, aero.overall_length_m * aero.span_m
        if not lo <= aero.reference_area_m2 <= hi:
            raise ConfigError(
                f'aerodynamics.reference_area_m2: {aero.reference_area_m2} must lie between '
                f'L b / 2 = {lo:g} and L b = {hi:g} (trapezoidal planform of the reference '
                'geometry)')
        surfaces = self.control_surfaces
        e_span = surfaces.elevator.area_fraction * aero.reference_area_m2 / \
            surfaces.elevator.chord_m
        a_span = 0.5 * surfaces.aileron.area_fraction * aero.reference_area_m2 / \
            surfaces.aileron.chord_m
        if e_span / 2 + a_span > aero.span_m / 2 + 1e-9:
            raise ConfigError(
                f'control_surfaces: elevator span {e_span:.3f} m plus two aileron spans '
                f'{a_span:.3f} m exceed aerodynamics.span_m = {aero.span_m} (increase the '
                'chords or reduce the area fractions)')


def load_vehicle_config(name_or_path: str | Path = 'reference_spacecraft',
                        overrides: Mapping[str, Any] | list[str] | None = None) -> VehicleConfig:
    """
    Read and validate ``config/vehicles/<name>.yaml`` (or a YAML path), with dotted overrides.

    Raises
    ------
    ConfigError
        Naming the file, the dotted key and the reason (unknown key, wrong type, out of range,
        inconsistent geometry).

    """
    config = VehicleConfig.from_yaml(vehicle_path(str(name_or_path)))
    if overrides:
        config = config.with_overrides(overrides)
    return config
