# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The manual builds without a warning, and its reference holds every declared topic and parameter.

The build is the one of ``make docs`` (Sphinx, warnings as errors) into a temporary folder; the
reference pages are generated from ``ros/contract.py`` and the configuration classes, so a
topic or parameter missing from them means the generation lost it. The checks read the tables
of the built pages row by row, each in its own section (a node's parameters in that node's
section, the topics in the topics table), and a test shows that they fail on a built page with
one row taken out.
"""

from html.parser import HTMLParser
from pathlib import Path
import re
import subprocess
import sys

from docutils.nodes import make_id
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


class _Tables(HTMLParser):
    """The body rows of every table of a page, under the id of the section holding it."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.sections: list[str] = []
        self.tables: list[tuple[tuple[str, ...], list[list[str]]]] = []
        self._row: list[str] | None = None
        self._cell: list[str] | None = None
        self._in_body = False

    def handle_starttag(self, tag, attrs):
        if tag == 'section':
            self.sections.append(dict(attrs).get('id') or '')
        elif tag == 'table':
            self.tables.append((tuple(self.sections), []))
        elif tag == 'tbody':
            self._in_body = True
        elif tag == 'tr' and self._in_body:
            self._row = []
        elif tag == 'td' and self._row is not None:
            self._cell = []

    def handle_endtag(self, tag):
        if tag == 'section' and self.sections:
            self.sections.pop()
        elif tag == 'tbody':
            self._in_body = False
        elif tag == 'tr' and self._row is not None:
            self.tables[-1][1].append(self._row)
            self._row = None
        elif tag == 'td' and self._cell is not None and self._row is not None:
            self._row.append(' '.join(''.join(self._cell).split()))
            self._cell = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)


def page_tables(page_html: str) -> list[tuple[tuple[str, ...], list[list[str]]]]:
    """Return every table of a page: (the ids of the sections holding it, its body rows)."""
    parser = _Tables()
    parser.feed(page_html)
    return parser.tables


def tables_in(tables: list, section: str) -> list[list[list[str]]]:
    """Return the body rows of the tables (:func:`page_tables`) inside section ``section``."""
    return [rows for sections, rows in tables if section in sections]


def first_column(tables: list, section: str) -> list[str]:
    """Return the first cells of the rows of the tables of a section, in order."""
    return [row[0] for rows in tables_in(tables, section) for row in rows if row]


def reference_extension():
    """Return the manual's reference extension (``docs/manual/_ext/aeroassist_reference.py``)."""
    folder = str(ROOT / 'docs' / 'manual' / '_ext')
    if folder not in sys.path:
        sys.path.insert(0, folder)
    import aeroassist_reference
    return aeroassist_reference


def node_sections() -> list[tuple[str, object]]:
    """(node name, configuration class) of every node module, as the reference builds them."""
    return [(name, config_class) for name, _, config_class, _ in
            reference_extension().node_configs()]


def missing_from_nodes_page(page_html: str) -> list[str]:
    """List what the built nodes page lacks: topics, actions, node parameters, graph keys."""
    from aeroassist_ros.ros import contract
    from aeroassist_ros.ros.graph.run import GraphConfig
    missing = []
    tables = page_tables(page_html)
    rows = [row for rows in tables_in(tables, 'topics') for row in rows]
    listed = {row[0]: row[1] for row in rows if len(row) > 1}
    for topic in [*contract.TOPICS.values(), contract.DIAGNOSTICS]:
        if listed.get(topic.name) != topic.type_name:
            missing.append(f'topic {topic.name} ({topic.type_name})')
    actions = first_column(tables, 'actions')
    missing += [f'action {name}' for name in contract.ACTIONS if name not in actions]
    for name, config_class in node_sections():
        listed_names = first_column(tables, make_id(f'node-{name}'))
        missing += [f'{name} parameter {d.name}' for d in config_class.declarations()
                    if d.name not in listed_names]
    everywhere = {row[0] for _, rows in tables for row in rows if row}
    missing += [f'graph key {d.name}' for d in GraphConfig.declarations('graph.')
                if d.name not in everywhere]
    return missing


def test_the_reference_holds_every_topic_and_every_node_parameter(built):
    page = (built / 'reference' / 'nodes.html').read_text(encoding='utf-8')
    assert missing_from_nodes_page(page) == []
    # Every executable node of the package has its section (setup.py's console scripts).
    from aeroassist_ros.ros import contract
    scripts = re.findall(r"'\w+ = (aeroassist_ros\.ros\.nodes\.\w+):main'",
                         (ROOT / 'setup.py').read_text(encoding='utf-8'))
    configs = reference_extension().node_configs()
    assert len(scripts) >= 5 and set(scripts) <= {module for _, module, _, _ in configs}
    assert set(contract.NODES) <= {name for name, _, _, _ in configs}


def test_the_check_fails_when_a_row_is_missing_from_the_built_reference(built):
    """The check above can fail: the same page with one row taken out is caught."""
    page = (built / 'reference' / 'nodes.html').read_text(encoding='utf-8')

    def without_row(text: str, section: str, cell: str) -> str:
        start = text.index(f'id="{section}"')
        row = re.compile(r'<tr[^>]*>(?:(?!</tr>).)*?<span class="pre">' + re.escape(cell) +
                         r'</span>.*?</tr>', re.S)
        match = row.search(text, start)
        assert match is not None, (section, cell)
        return text[:match.start()] + text[match.end():]

    dynamics = make_id('node-dynamics')
    assert missing_from_nodes_page(without_row(page, dynamics, 'lockstep.reply_timeout_s')) == \
        ['dynamics parameter lockstep.reply_timeout_s']
    # The same name in the inverse node's section does not stand in for the dynamics node's.
    assert 'lockstep.reply_timeout_s' in first_column(page_tables(page),
                                                      make_id('node-inverse-simulation'))
    assert missing_from_nodes_page(without_row(page, 'topics', 'state/flight')) == \
        ['topic state/flight (aeroassist_msgs/msg/FlightOutputs)']
    assert missing_from_nodes_page(without_row(page, 'actions', 'plan_plane_change')) == \
        ['action plan_plane_change']


def test_the_reference_holds_every_configuration_key_and_command(built):
    import html
    from aeroassist_ros.cli import build_parser
    from aeroassist_ros.core.mission.optimal import OptimalScenario
    from aeroassist_ros.core.mission.scenarios import InverseScenario
    from aeroassist_ros.core.models.vehicle_config import VehicleConfig
    from aeroassist_ros.core.planner.problems.plane_change import PlaneChangeConfig
    tables = page_tables((built / 'reference' / 'configuration.html').read_text(encoding='utf-8'))
    for section, config_class in (('vehicle-files', VehicleConfig),
                                  ('inverse-scenarios', InverseScenario),
                                  ('optimal-scenarios', OptimalScenario),
                                  ('planner-settings', PlaneChangeConfig)):
        assert first_column(tables, section) == [d.name for d in config_class.declarations()], \
            config_class.__name__

    def text(name: str) -> str:
        raw = (built / 'reference' / name).read_text(encoding='utf-8')
        return html.unescape(re.sub(r'<[^>]+>', '', raw))

    cli = text('cli.html')
    parser = build_parser()
    commands = [command for action in parser._actions  # noqa: SLF001 (argparse's sub-parsers)
                if action.dest == 'command' for command in action.choices]
    assert {'run', 'plan', 'analyze', 'compare', 'scenarios', 'showcase', 'sensitivity',
            'campaign'} <= set(commands)
    for command in commands:
        assert f'aeroassist {command}' in cli, command
    assert '--core-only' in cli and parser.prog == 'aeroassist'
    api = text('api.html')
    from aeroassist_ros import api as module
    for name in ('load_vehicle', 'load_scenario', 'plan', 'run', 'load_run', 'load_plan',
                 'Plan', 'Run'):
        assert f'aeroassist_ros.api.{name}' in api, name
        first = getattr(module, name).__doc__.strip().splitlines()[0].replace('`', '')
        assert first[:30] in api, name      # its docstring, rendered


def test_the_reference_generation_fails_when_a_declaration_is_dropped():
    """The table rows are the declarations, one each, in order."""
    from aeroassist_ros.ros.nodes.dynamics import DynamicsNodeConfig
    rows = reference_extension().declaration_rows(DynamicsNodeConfig, settable=('x',))
    names = [row[0] for row in rows]
    assert names == [d.name for d in DynamicsNodeConfig.declarations()]
    assert 'lockstep.reply_timeout_s' in names and all(len(r) == 7 for r in rows)


def test_the_node_graph_pages_topic_table_agrees_with_the_contract():
    """docs/ros.md describes every topic at length by hand: its names and types are the code's."""
    from aeroassist_ros.ros import contract
    text = (ROOT / 'docs' / 'ros.md').read_text(encoding='utf-8')
    table = text.split('| topic | type |', 1)[1].split('\n\n', 1)[0]
    rows = [[c.strip().strip('`') for c in line.strip('|').split('|')]
            for line in table.splitlines()[2:]]
    described = {row[0]: row[1] for row in rows}
    declared = {t.name: t.type_name for t in [*contract.TOPICS.values(), contract.DIAGNOSTICS]}
    assert described == declared


def _change_table_paths(page: Path) -> list[tuple[str, str]]:
    """(row, path) of every file or folder the "where do I change X" table of a page names."""
    text = page.read_text(encoding='utf-8')
    table = text.split('| To change |', 1)[1].split('\n\n', 1)[0]
    found = []
    for line in table.splitlines()[2:]:
        row = line.strip('|').split('|')[0].strip()
        for token in re.findall(r'`([^`\s]+)`', line):
            if '/' in token or token.endswith(('.py', '.yaml')):
                found.append((row, token))
    return found


@pytest.mark.parametrize('page', ['README.md', 'docs/architecture.md'])
def test_every_path_of_the_where_do_i_change_x_table_exists(page):
    """
    A path is the repository's or the package's; <name> and <node> stand for any file.

    A bare file name is one of the folder the row names before it (``ros/nodes/``,
    ``core/models/atmosphere/``, ``interfaces/aeroassist_msgs/``).
    """
    paths = _change_table_paths(ROOT / page)
    assert len({row for row, _ in paths}) >= 6
    missing = []
    for row, token in paths:
        pattern = re.sub(r'<\w+>', '*', token.rstrip('/'))
        folders = [ROOT, ROOT / 'aeroassist_ros', ROOT / 'aeroassist_ros' / 'ros' / 'nodes',
                   ROOT / 'aeroassist_ros' / 'core' / 'models' / 'atmosphere',
                   ROOT / 'interfaces' / 'aeroassist_msgs']
        if not any(list(folder.glob(pattern)) for folder in folders):
            missing.append(f'{row}: {token}')
    assert not missing, missing
