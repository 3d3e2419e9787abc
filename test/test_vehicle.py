# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The vehicle configuration: the reference spacecraft file, validation and error messages."""

import math
from pathlib import Path

from aeroassist_ros.core.config.params import ConfigError, load_yaml
from aeroassist_ros.core.models.interfaces import AerodynamicModel
from aeroassist_ros.core.models.vehicle import load_vehicle
from aeroassist_ros.core.models.vehicle_config import (load_vehicle_config, vehicle_path,
                                                       VehicleConfig)
import pytest
import yaml


def test_reference_spacecraft_has_the_values_of_fig_1():
    config = load_vehicle_config()
    assert config.name == 'reference_spacecraft'
    assert config.mass.mass_kg == 8562.0
    assert (config.mass.inertia_xx_kg_m2, config.mass.inertia_yy_kg_m2,
            config.mass.inertia_zz_kg_m2) == (10185.0, 45547.0, 48326.0)
    assert config.aerodynamics.reference_area_m2 == 26.62
    assert config.aerodynamics.overall_length_m == 8.62
    assert config.aerodynamics.span_m == 4.23
    assert config.propulsion.specific_impulse_s == 400.0
    assert config.propulsion.thrust_max_N == 89000.0
    assert config.heating.heat_rate_limit_W_cm2 == 50.0
    assert config.heating.wall_temperature_limit_K == 1666.0
    for surface in (config.control_surfaces.elevator, config.control_surfaces.aileron,
                    config.control_surfaces.rudder):
        assert surface.area_fraction == pytest.approx(0.08)  # "about 8% of S"
        low, high = surface.deflection_limits_rad
        assert low < 0.0 < high and surface.max_rate_rad_s > 0.0


def test_file_lists_every_declared_key_with_the_declared_default():
    """The shipped file is complete and agrees with the declarations (one source of truth)."""
    data = load_yaml(vehicle_path())
    declared = {p.name for p in VehicleConfig.declarations()}

    def flat(mapping, prefix=''):
        for key, value in mapping.items():
            if isinstance(value, dict):
                yield from flat(value, f'{prefix}{key}.')
            else:
                yield prefix + key
    assert set(flat(data)) == declared
    assert load_vehicle_config() == VehicleConfig()


def test_vehicle_bundles_configuration_and_aerodynamic_model():
    vehicle = load_vehicle()
    assert isinstance(vehicle.aerodynamics, AerodynamicModel)
    assert vehicle.aerodynamics.reference_area_m2 == 26.62
    assert vehicle.aerodynamics.moment_reference_length_m == 8.62
    assert vehicle.propulsion.exhaust_velocity_m_s == pytest.approx(400 * 9.80665)
    assert vehicle.name == 'reference_spacecraft'
    assert load_vehicle(vehicle_path()).config == vehicle.config  # by path as well as by name


def test_overrides_reach_the_model():
    warm = load_vehicle(overrides=['heating.emissivity=0.7'])
    assert warm.config.heating.emissivity == 0.7
    q = 4e5
    assert warm.aerodynamics.wall_temperature_K(q) == pytest.approx(
        (q / (0.7 * 5.670374419e-8)) ** 0.25)
    uncalibrated = load_vehicle(overrides={'aerodynamics.knudsen_reference_length_m': 8.62})
    assert uncalibrated.aerodynamics.knudsen_number(4.4023e-3) == pytest.approx(5.107e-4,
                                                                                rel=1e-3)


def _write(tmp_path: Path, edit) -> Path:
    data = load_yaml(vehicle_path())
    edit(data)
    path = tmp_path / 'vehicle.yaml'
    path.write_text(yaml.safe_dump(data), encoding='utf-8')
    return path


@pytest.mark.parametrize('edit, message', [
    (lambda d: d['aerodynamics'].update(refrence_area_m2=20.0),
     'unknown key aerodynamics.refrence_area_m2 (did you mean aerodynamics.reference_area_m2?)'),
    (lambda d: d['mass'].update(mass_kg=-5.0), 'mass.mass_kg: -5.0 is below the minimum 1.0'),
    (lambda d: d['propulsion'].update(thrust_max_N='a lot'),
     "propulsion.thrust_max_N: expected a number [N], got 'a lot'"),
    (lambda d: d['heating'].update(emissivity=1.5),
     'heating.emissivity: 1.5 is above the maximum'),
    (lambda d: d['control_surfaces']['rudder'].update(max_deflection_deg=-3.0),
     'control_surfaces.rudder.max_deflection_deg: -3.0 is below the minimum'),
    (lambda d: d['mass'].update(dry_mass_kg=9000.0), 'mass.dry_mass_kg: 9000.0 must be below'),
    (lambda d: d['aerodynamics'].update(reference_area_m2=40.0),
     'aerodynamics.reference_area_m2: 40.0 must lie between'),
    (lambda d: d['control_surfaces']['elevator'].update(chord_m=0.3),
     'control_surfaces: elevator'),
    (lambda d: d['geometry'].update(cg_from_nose_m=9.0), 'geometry.cg_from_nose_m: 9.0 is behind'),
    (lambda d: d.update(aerodynamics=[1, 2]), 'aerodynamics.: expected a mapping'),
])
def test_bad_file_names_the_field_and_the_reason(tmp_path, edit, message):
    path = _write(tmp_path, edit)
    with pytest.raises(ConfigError) as error:
        load_vehicle(path)
    assert str(path) in str(error.value)
    assert message in str(error.value)


def test_unknown_vehicle_and_unreadable_file(tmp_path):
    with pytest.raises(ConfigError, match="unknown vehicle 'no_such_craft'; known: "
                                          'reference_spacecraft'):
        load_vehicle('no_such_craft')
    broken = tmp_path / 'broken.yaml'
    broken.write_text('mass: [1, 2\n', encoding='utf-8')
    with pytest.raises(ConfigError, match='not valid YAML'):
        load_vehicle(broken)
    with pytest.raises(ConfigError, match='cannot read'):
        load_vehicle(tmp_path / 'missing.yaml')


def test_missing_table_file_is_reported(tmp_path):
    path = _write(tmp_path, lambda d: d['aerodynamics'].update(table_file='nope.csv'))
    with pytest.raises(ConfigError, match="aerodynamics.table_file: 'nope.csv' is neither"):
        load_vehicle(path)


def test_limits_in_si():
    heating = load_vehicle_config().heating
    assert heating.heat_rate_limit_W_m2 == 5e5
    assert heating.heat_rate_at_temperature_limit_W_m2 / 1e4 == pytest.approx(37.1, abs=0.05)
    elevator = load_vehicle_config().control_surfaces.elevator
    assert elevator.deflection_limits_rad == pytest.approx((-math.radians(30),
                                                            math.radians(30)))


def test_table_model_flies_table_1_at_every_condition():
    """``aerodynamics.model: table``: Table 1's printed values at any Mach and Knudsen number."""
    from aeroassist_ros.core.models.interfaces import ControlDeflections
    transition = load_vehicle().aerodynamics
    table = load_vehicle(overrides={'aerodynamics.model': 'table'}).aerodynamics
    # Table 1, alpha = 25 deg, beta = 0 (C_X, C_Z as printed).
    printed_cx, printed_cz = -0.048, -0.289
    for mach, knudsen in ((21.0, 5.1071e-4), (30.0, 1e-5), (12.0, 0.5)):
        c = table.coefficients(math.radians(25.0), 0.0, mach, knudsen, ControlDeflections())
        assert c.C_X == pytest.approx(printed_cx, abs=1e-9)
        assert c.C_Z == pytest.approx(printed_cz, abs=1e-9)
    # The transition model departs from the table away from its condition, the table does not.
    rarefied = transition.coefficients(math.radians(25.0), 0.0, 25.0, 0.1, ControlDeflections())
    assert abs(rarefied.C_Z - printed_cz) > 1e-3
    with pytest.raises(ConfigError, match='aerodynamics.model'):
        load_vehicle(overrides={'aerodynamics.model': 'newtonian'})
