# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Declared configuration: defaults, validation, YAML, overrides and error messages."""

import dataclasses

from aeroassist_ros.core.config.params import Config, ConfigError, param, same_as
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


def test_same_as_shares_one_declaration():
    """A value two sections need is declared once: same default, unit, range and description."""
    @dataclasses.dataclass(frozen=True)
    class Settings(Config):
        mode: str = same_as(Engine, 'mode')
        hinge_m: tuple[float, ...] = same_as(Engine, 'hinge_m')

    shared = {p.name: p for p in Settings.declarations()}
    original = {p.name: p for p in Engine.declarations()}
    for name in ('mode', 'hinge_m'):
        assert dataclasses.replace(shared[name]) == original[name]
    assert Settings().hinge_m == Engine().hinge_m
    with pytest.raises(ConfigError, match='mode'):
        Settings(mode='rocket')
    with pytest.raises(TypeError, match='no value'):
        same_as(Craft, 'engine')


def test_optimal_and_inverse_scenarios_share_their_declarations(tmp_path, monkeypatch):
    """
    Optimal scenarios declare nothing twice.

    Their inverse keys are the inverse problem's (one declaration each), and their planner
    settings come from config/planner/plane_change.yaml, as for ``aeroassist plan``.
    """
    import shutil
    from aeroassist_ros.core.config.resources import config_dir
    from aeroassist_ros.core.inverse.config import InverseConfig
    from aeroassist_ros.core.mission.optimal import OptimalInverseSettings
    from aeroassist_ros.core.mission.scenarios import load_scenario
    inverse = {p.name: p for p in InverseConfig.declarations()}
    optimal = {p.name: p for p in OptimalInverseSettings.declarations()}
    for name in ('step_s', 'integration_substeps', 'controls.thrust_mode', 'compile',
                 'cost.aileron_weight_1_rad2'):
        assert optimal[name] == inverse[name]
    with pytest.raises(ConfigError, match='did you mean inverse.controls.thrust_mode'):
        load_scenario('optimal_10deg', ['inverse.thrust_mode=pulses'])
    # A changed planner file reaches the optimal scenario; the scenario's own keys win.
    copy = tmp_path / 'config'
    shutil.copytree(config_dir(), copy)
    planner_file = copy / 'planner' / 'plane_change.yaml'
    text = planner_file.read_text()
    assert '  intervals: 15\n' in text
    planner_file.write_text(text.replace('  intervals: 15\n', '  intervals: 12\n', 1))
    monkeypatch.setenv('AEROASSIST_CONFIG_DIR', str(copy))
    scenario = load_scenario('optimal_5deg')
    assert scenario.config.planner.transcription.intervals == 12
    assert scenario.config.planner.delta_i_deg == 5.0
    scenario = load_scenario('optimal_5deg', ['planner.transcription.intervals=20'])
    assert scenario.config.planner.transcription.intervals == 20
