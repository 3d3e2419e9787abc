# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The viewer layouts shipped in ``layouts/`` name real topics and real message fields.

Each layout (Foxglove JSON, PlotJuggler XML, RViz2 YAML) is parsed; every topic it references
must be a topic of the wire contract (:data:`aeroassist_ros.ros.contract.TOPICS`, absolute in a
bag of a graph run without namespace) or ``/tf`` / ``/tf_static``, and every field path it plots
must exist in that topic's message definition, read from the ``.msg`` files (the package's own
from ``interfaces/``, the others from the environment's ``share/<pkg>/msg/``): no ROS is run.
"""

from __future__ import annotations

import json
from pathlib import Path
import re
import xml.etree.ElementTree as ElementTree

from aeroassist_ros.core.config.resources import layouts_dir
from aeroassist_ros.ros import contract
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
LAYOUTS = ROOT / 'layouts'
FOXGLOVE = LAYOUTS / 'aeroassist_foxglove.json'
PLOTJUGGLER = LAYOUTS / 'aeroassist_plotjuggler.xml'
RVIZ = LAYOUTS / 'aeroassist.rviz'
#: The types these topics get with the package's own messages (issue 13). While the contract
#: still says JointState for one of them, its layouts are checked against the type here.
OWN_TYPES = {'state/vector': 'aeroassist_msgs/msg/VehicleState',
             'initial_state': 'aeroassist_msgs/msg/VehicleState',
             'controls': 'aeroassist_msgs/msg/VehicleControls',
             'guidance/commands': 'aeroassist_msgs/msg/GuidanceCommands'}
TF_TOPICS = {'/tf': 'tf2_msgs/msg/TFMessage', '/tf_static': 'tf2_msgs/msg/TFMessage'}
#: Frames the graph's transforms hold (earth ECEF, base_link body FLU, local_enu ENU).
FRAMES = {'earth', 'base_link', 'local_enu'}
_PRIMITIVES = {'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
               'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'}


def topic_types() -> dict[str, str]:
    """Absolute topic name -> message type of every topic a layout may name."""
    out = dict(TF_TOPICS)
    for name, topic in contract.TOPICS.items():
        type_name = topic.type_name
        if name in OWN_TYPES:
            if type_name != 'sensor_msgs/msg/JointState':  # switched: the two must agree
                assert type_name == OWN_TYPES[name], (name, type_name)
            type_name = OWN_TYPES[name]
        out['/' + name.lstrip('/')] = type_name
    return out


def _msg_file(type_name: str) -> Path:
    package, _, name = type_name.partition('/msg/')
    local = ROOT / 'interfaces' / package / 'msg' / f'{name}.msg'
    if local.is_file():
        return local
    fallback = ROOT / 'interfaces' / 'fallback' / package / 'msg' / f'{name}.msg'
    try:
        from ament_index_python.packages import get_package_share_directory
        shared = Path(get_package_share_directory(package)) / 'msg' / f'{name}.msg'
        if shared.is_file():
            return shared
    except (ImportError, LookupError, ValueError):
        pass
    if fallback.is_file():
        return fallback
    pytest.fail(f'no .msg file of {type_name}')


def message_fields(type_name: str) -> dict[str, tuple[str, bool]]:
    """Field name -> (type name or primitive, is an array) of a ``pkg/msg/Type`` definition."""
    package = type_name.split('/', 1)[0]
    fields: dict[str, tuple[str, bool]] = {}
    for line in _msg_file(type_name).read_text(encoding='utf-8').splitlines():
        line = line.split('#', 1)[0].strip()
        if not line:
            continue
        kind, name, *rest = line.split(None, 2)
        if '=' in name or (rest and rest[0].startswith('=')):
            continue  # a constant (TYPE NAME=VALUE)
        array = '[' in kind
        base = re.sub(r'\[.*\]', '', kind)
        base = re.sub(r'<=\d+', '', base)
        if base not in _PRIMITIVES:
            if base == 'Header':
                base = 'std_msgs/Header'
            if '/' not in base:
                base = f'{package}/{base}'
            pkg, _, short = base.partition('/')
            base = f'{pkg}/msg/{short.split("/")[-1]}'
        fields[name] = (base, array)
    return fields


def check_field_path(type_name: str, path: list[str]) -> None:
    """Fail unless ``path`` (field names, ``[i]`` indexes allowed) is a leaf of the type."""
    current = type_name
    for depth, part in enumerate(path):
        name, index = re.fullmatch(r'([A-Za-z_][A-Za-z0-9_]*)(\[\d+\])?', part).groups()
        fields = message_fields(current)
        assert name in fields, f'{type_name}: no field {".".join(path[:depth + 1])}'
        current, array = fields[name]
        assert bool(index) == array or not array, f'{type_name}: {part} is an array'
    assert current in _PRIMITIVES, f'{type_name}: {".".join(path)} is not a number ({current})'


def test_the_layouts_are_shipped_and_found():
    assert layouts_dir() == LAYOUTS
    for layout in (FOXGLOVE, PLOTJUGGLER, RVIZ):
        assert layout.is_file(), layout
    assert "_tree('layouts')" in (ROOT / 'setup.py').read_text(encoding='utf-8')


def test_the_field_parser_reads_the_definitions():
    assert message_fields('aeroassist_msgs/msg/VehicleControls')['elevator'] == ('float64', False)
    assert 'THRUST_PULSES' not in message_fields('aeroassist_msgs/msg/VehicleControls')
    check_field_path('nav_msgs/msg/Odometry', ['pose', 'pose', 'position', 'x'])
    check_field_path('tf2_msgs/msg/TFMessage', ['transforms[0]', 'transform', 'rotation', 'w'])
    with pytest.raises(AssertionError, match='no field'):
        check_field_path('aeroassist_msgs/msg/FlightOutputs', ['heat_flux'])


def test_the_foxglove_layout_plots_real_fields_and_follows_the_vehicle():
    types = topic_types()
    layout = json.loads(FOXGLOVE.read_text(encoding='utf-8'))
    assert {'configById', 'layout'} <= set(layout)
    panels = layout['configById']
    used = set(re.findall(r'"([A-Za-z0-9]+![A-Za-z0-9_]+)"', json.dumps(layout['layout'])))
    used |= set(re.findall(r'"([A-Za-z0-9]+![A-Za-z0-9_]+)"', json.dumps(panels.get(
        layout['layout'], {}))))
    assert used - {layout['layout']} <= set(panels), 'a layout names a panel it does not define'
    plotted: set[str] = set()
    for panel_id, config in panels.items():
        if panel_id.startswith('Plot!'):
            assert config['paths'], panel_id
            for entry in config['paths']:
                topic, *fields = entry['value'].split('.')
                assert topic in types, (panel_id, topic)
                check_field_path(types[topic], fields)
                plotted.add(entry['value'])
        elif panel_id.startswith('3D!'):
            assert config['followTf'] == 'base_link'
            assert {key.split(':', 1)[1] for key in config.get('transforms', {})} <= FRAMES
            for topic in config['topics']:
                assert topic in types, (panel_id, topic)
            assert config['topics']['/guidance/path']['visible']
    # The plots of issue 13: h, V, Delta i, alpha, sigma, thrust, the three surfaces, heat rate
    # and wall temperature against their limits.
    wanted = {'/state/flight.' + f for f in (
        'altitude', 'speed', 'inclination_change', 'angle_of_attack', 'bank_angle', 'heat_rate',
        'heat_rate_limit', 'wall_temperature', 'wall_temperature_limit')}
    wanted |= {'/controls.' + f for f in ('thrust', 'elevator', 'aileron', 'rudder')}
    assert wanted <= plotted, wanted - plotted


def _plotjuggler_series(name: str, types: dict[str, str]) -> tuple[str, list[str]]:
    """Split a PlotJuggler series ``/topic/field/...`` at the longest topic of the graph."""
    topic = max((t for t in types if name.startswith(t + '/')), key=len, default=None)
    assert topic is not None, f'{name}: no topic of the graph'
    return topic, name[len(topic) + 1:].split('/')


def test_the_plotjuggler_layout_plots_the_same_fields():
    types = topic_types()
    root = ElementTree.parse(PLOTJUGGLER).getroot()
    curves = [c.get('name') for c in root.iter('curve')]
    assert curves
    for name in curves:
        topic, fields = _plotjuggler_series(name, types)
        check_field_path(types[topic], fields)
    foxglove = json.loads(FOXGLOVE.read_text(encoding='utf-8'))['configById']
    fox = {entry['value'].replace('.', '/') for config in foxglove.values()
           for entry in config.get('paths', [])}
    assert set(curves) == fox
    for plugin in root.iter('plugin'):
        for element in plugin.iter():
            topics = element.get('selected_topics') or (
                element.get('value') if element.tag == 'selected_topics' else None)
            if topics:
                assert set(topics.split(';')) <= set(types), topics


def test_the_rviz_config_shows_tf_and_the_planned_path_in_earth():
    types = topic_types()
    config = yaml.safe_load(RVIZ.read_text(encoding='utf-8'))
    manager = config['Visualization Manager']
    assert manager['Global Options']['Fixed Frame'] in {'earth', 'local_enu'}
    displays = {d['Class']: d for d in manager['Displays']}
    assert displays['rviz_default_plugins/TF']['Enabled']
    kinds = {'rviz_default_plugins/Path': 'nav_msgs/msg/Path',
             'rviz_default_plugins/Odometry': 'nav_msgs/msg/Odometry'}
    for display in manager['Displays']:
        topic = display.get('Topic', {}).get('Value') if isinstance(display.get('Topic'),
                                                                    dict) else None
        if topic is None:
            continue
        assert topic in types, topic
        assert types[topic] == kinds[display['Class']], (topic, display['Class'])
        if types[topic] == 'nav_msgs/msg/Path':  # latched: transient local, as published
            assert display['Topic']['Durability Policy'] == 'Transient Local'
    assert displays['rviz_default_plugins/Path']['Topic']['Value'] == '/guidance/path'
    assert manager['Views']['Current']['Target Frame'] in FRAMES
    reference = displays.get('rviz_default_plugins/Grid', {}).get('Reference Frame')
    assert reference in FRAMES | {None}
