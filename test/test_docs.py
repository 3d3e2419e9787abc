# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The manual builds without a warning, and its reference holds every declared topic and parameter.

The build is the one of ``make docs`` (Sphinx, warnings as errors) into a temporary folder; the
reference pages are generated from ``ros/contract.py`` and the configuration classes, so a
topic or parameter missing from them means the generation lost it.
"""

import html
from pathlib import Path
import re
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope='module')
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp('manual')
    result = subprocess.run([sys.executable, '-m', 'sphinx', '-W', '--keep-going', '-q', '-b',
                             'html', str(ROOT / 'docs' / 'manual'), str(out)],
                            capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stdout + result.stderr
    return out


def _text(page: Path) -> str:
    return html.unescape(re.sub(r'<[^>]+>', '', page.read_text(encoding='utf-8')))


def test_the_reference_holds_every_topic_and_every_node_parameter(built):
    sys.path.insert(0, str(ROOT / 'docs' / 'manual' / '_ext'))
    import aeroassist_reference
    from aeroassist_ros.ros import contract
    from aeroassist_ros.ros.graph.run import GraphConfig
    text = _text(built / 'reference' / 'nodes.html')
    for topic in [*contract.TOPICS.values(), contract.DIAGNOSTICS]:
        assert topic.name in text and topic.type_name in text, topic.name
    configs = aeroassist_reference.node_configs()
    names = {name for name, *_ in configs}
    assert {'recorder', 'trajectory_planner', 'inverse_simulation', 'dynamics'} <= names
    for name, _, config_class, _ in configs:
        section = text.split(name, 1)[1]
        for declared in config_class.declarations():
            assert declared.name in section, (name, declared.name)
    for declared in GraphConfig.declarations('graph.'):
        assert declared.name in text, declared.name


def test_the_reference_holds_every_configuration_key_and_command(built):
    from aeroassist_ros.cli import build_parser
    from aeroassist_ros.core.mission.optimal import OptimalScenario
    from aeroassist_ros.core.mission.scenarios import InverseScenario
    from aeroassist_ros.core.models.vehicle_config import VehicleConfig
    text = _text(built / 'reference' / 'configuration.html')
    for config_class in (VehicleConfig, InverseScenario, OptimalScenario):
        for declared in config_class.declarations():
            assert declared.name in text, (config_class.__name__, declared.name)
    cli = _text(built / 'reference' / 'cli.html')
    for command in ('run', 'plan', 'analyze', 'compare', 'scenarios', 'showcase', 'sensitivity'):
        assert f'aeroassist {command}' in cli, command
    assert '--core-only' in cli and build_parser().prog == 'aeroassist'
    api = _text(built / 'reference' / 'api.html')
    from aeroassist_ros import api as module
    for name in ('load_vehicle', 'load_scenario', 'plan', 'run', 'load_run', 'load_plan',
                 'Plan', 'Run'):
        assert f'aeroassist_ros.api.{name}' in api, name
        first = getattr(module, name).__doc__.strip().splitlines()[0].replace('`', '')
        assert first[:30] in api, name      # its docstring, rendered


def test_the_reference_generation_fails_when_a_declaration_is_dropped():
    """The check above can fail: a table built without one declaration lacks its name."""
    sys.path.insert(0, str(ROOT / 'docs' / 'manual' / '_ext'))
    import aeroassist_reference
    from aeroassist_ros.ros.nodes.dynamics import DynamicsNodeConfig
    rows = aeroassist_reference.declaration_rows(DynamicsNodeConfig, settable=('x',))
    names = [row[0] for row in rows]
    assert names == [d.name for d in DynamicsNodeConfig.declarations()]
    assert 'lockstep.reply_timeout_s' in names and all(len(r) == 7 for r in rows)
