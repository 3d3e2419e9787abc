# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Declared configuration: defaults, validation, YAML, overrides and error messages."""

import dataclasses

from aeroassist_ros.core.config.params import Config, ConfigError, param
import pytest


@dataclasses.dataclass(frozen=True)
class Engine(Config):
    isp_s: float = param(400.0, unit='s', minimum=1.0, description='Specific impulse')
    mode: str = param('continuous', unit='', choices=('continuous', 'pulses'),
                      description='Thrust mode')
    enabled: bool = param(True, unit='', description='Engine on')
    hinge_m: tuple[float, ...] = param((1.0, 0.0, 0.5), unit='m', length=3,
                                       description='A position')


@dataclasses.dataclass(frozen=True)
class Craft(Config):
    KIND = 'craft'
    mass_kg: float = param(8562.0, unit='kg', minimum=1.0, maximum=1e6, description='Mass')
    count: int = param(3, unit='1', minimum=0, description='Some count')
    engine: Engine = dataclasses.field(default_factory=Engine)


def test_defaults_and_declarations():
    craft = Craft()
    assert craft.mass_kg == 8562.0 and craft.engine.isp_s == 400.0
    names = [p.name for p in Craft.declarations()]
    assert names == ['mass_kg', 'count', 'engine.isp_s', 'engine.mode', 'engine.enabled',
                     'engine.hinge_m']
    decl = {p.name: p for p in Craft.declarations()}
    assert decl['mass_kg'].unit == 'kg' and decl['mass_kg'].range_text() == '[1, 1e+06]'
    assert decl['engine.mode'].range_text() == 'one of continuous, pulses'


def test_mapping_round_trip_and_flat():
    craft = Craft.from_mapping({'mass_kg': 9000, 'engine': {'mode': 'pulses'}})
    assert craft.mass_kg == 9000.0 and isinstance(craft.mass_kg, float)
    assert Craft.from_mapping(craft.to_mapping()) == craft
    assert craft.flat()['engine.mode'] == 'pulses'
    assert craft.flat()['engine.hinge_m'] == [1.0, 0.0, 0.5]


@pytest.mark.parametrize('mapping, message', [
    ({'mass_kg': -1}, 'mass_kg: -1 is below the minimum 1.0 [kg]'),
    ({'mass_kg': 'heavy'}, "mass_kg: expected a number [kg], got 'heavy'"),
    ({'mass_kg': float('nan')}, 'mass_kg: must be finite'),
    ({'count': 2.5}, 'count: expected an integer'),
    ({'masss_kg': 1}, 'unknown key masss_kg (did you mean mass_kg?)'),
    ({'engine': {'mode': 'warp'}}, "engine.mode: 'warp' is not one of continuous, pulses"),
    ({'engine': {'enabled': 'yes'}}, 'engine.enabled: expected true or false'),
    ({'engine': {'hinge_m': [1, 2]}}, 'engine.hinge_m: expected 3 numbers, got 2'),
    ({'engine': 5}, 'engine.: expected a mapping'),
])
def test_bad_values_name_field_and_reason(mapping, message):
    with pytest.raises(ConfigError) as error:
        Craft.from_mapping(mapping, source='craft.yaml')
    assert str(error.value).startswith('craft.yaml: ')
    assert message in str(error.value)


def test_direct_construction_is_validated():
    with pytest.raises(ConfigError, match='isp_s: 0.5 is below the minimum'):
        Engine(isp_s=0.5)


def test_overrides_parse_yaml_scalars():
    craft = Craft().with_overrides(['mass_kg=1e4', 'engine.enabled=false',
                                    'engine.hinge_m=[0, 0, 1]'])
    assert craft.mass_kg == 1e4 and craft.engine.enabled is False
    assert craft.engine.hinge_m == (0.0, 0.0, 1.0)
    with pytest.raises(ConfigError, match='unknown key engine.ispp_s'):
        Craft().with_overrides(['engine.ispp_s=3'])
    with pytest.raises(ConfigError, match='expected KEY=VALUE'):
        Craft().with_overrides(['mass_kg'])
    with pytest.raises(ConfigError, match='mass_kg: 2000000.0 is above the maximum'):
        Craft().with_overrides({'mass_kg': 2e6})


def test_yaml_file_errors_name_the_file(tmp_path):
    path = tmp_path / 'bad.yaml'
    path.write_text('craft:\n  mass_kg: [1\n')
    with pytest.raises(ConfigError, match='bad.yaml: not valid YAML'):
        Craft.from_yaml(path, key='craft')
    path.write_text('craft:\n  mass_kg: 0\n')
    with pytest.raises(ConfigError, match=r'bad.yaml: mass_kg: 0 is below'):
        Craft.from_yaml(path, key='craft')
    with pytest.raises(ConfigError, match='cannot read'):
        Craft.from_yaml(tmp_path / 'missing.yaml')


def test_yaml_numbers_follow_yaml_1_2(tmp_path):
    """Read ``1e4`` as a number (PyYAML alone reads it as a string)."""
    path = tmp_path / 'craft.yaml'
    path.write_text('craft:\n  mass_kg: 1e4\n  engine:\n    isp_s: 3.5E+2\n')
    craft = Craft.from_yaml(path, key='craft')
    assert craft.mass_kg == 1e4 and craft.engine.isp_s == 350.0
