# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Sphinx directives that generate the manual's reference tables from the code, at build time.

Nothing here is copied by hand: the topics come from :data:`aeroassist_ros.ros.contract.TOPICS`
(and :data:`~aeroassist_ros.ros.contract.DIAGNOSTICS`), the actions from
:data:`~aeroassist_ros.ros.contract.ACTIONS`, every node's parameters from the
configuration class its module declares (a :class:`~aeroassist_ros.core.config.params.Config`
subclass defined in ``aeroassist_ros.ros.nodes.<module>``; settable while running: the
module's ``DYNAMIC``; where ``config/nodes/<node>.yaml`` gives another value, both), the
configuration files' keys from their classes' declarations, and the command line from its
argument parser.

Directives: ``aeroassist-topics``, ``aeroassist-actions``, ``aeroassist-node-parameters``
(every node, one section each), ``aeroassist-config DOTTED.CLASS`` (option ``:prefix:``) and
``aeroassist-cli``.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from typing import Any

from docutils import nodes
from docutils.parsers.rst import directives
from sphinx.util.docutils import SphinxDirective

#: What each QoS name of the contract means (aeroassist_ros.ros.contract's module docstring).
QOS_TEXT = {'stream': 'reliable, volatile, keep-all',
            'latched': 'reliable, transient local, keep-last 1',
            'view': 'reliable, volatile, keep-last {depth} (observers; the recorder reads the '
                    'keep-all copy _record/<name>)',
            'diagnostics': 'reliable, volatile, keep-last 10 (not recorded)'}


def _cell(content: Any, literal: bool = False) -> nodes.entry:
    entry = nodes.entry()
    text = str(content)
    entry += nodes.paragraph('', '', nodes.literal(text, text) if literal else nodes.Text(text))
    return entry


def table(headers: list[str], rows: list[list[Any]], literal_columns: tuple[int, ...] = (0,)
          ) -> nodes.table:
    """Return a docutils table of ``rows`` under ``headers`` (first column as code)."""
    group = nodes.tgroup(cols=len(headers))
    for _ in headers:
        group += nodes.colspec(colwidth=1)
    head = nodes.thead()
    row = nodes.row()
    for header in headers:
        row += _cell(header)
    head += row
    group += head
    body = nodes.tbody()
    for values in rows:
        row = nodes.row()
        for index, value in enumerate(values):
            row += _cell(value, index in literal_columns)
        body += row
    group += body
    out = nodes.table()
    out += group
    return out


def _value_text(value: Any) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, tuple):
        return '[' + ', '.join(f'{v:g}' for v in value) + ']'
    if isinstance(value, float):
        return f'{value:g}'
    return str(value) if value != '' else "''"


def node_file_values(node: str) -> dict[str, Any]:
    """
    Return the parameters ``config/nodes/<node>.yaml`` gives a node, by dotted name ({} if none).

    The graph run and the launch file start each node with its file, so where a value there
    differs from the declared default the reference shows both.
    """
    from aeroassist_ros.core.config.params import dotted_keys, load_yaml
    from aeroassist_ros.core.config.resources import config_dir
    path = config_dir() / 'nodes' / f'{node}.yaml'
    if not path.is_file():
        return {}
    document = load_yaml(path) or {}
    values: dict[str, Any] = {}
    for key, section in document.items():
        if str(key).split('/')[-1] == node and isinstance(section, dict):
            values.update(dotted_keys(section.get('ros__parameters') or {}, {}))
    return values


def declaration_rows(config_class: Any, prefix: str = '', settable: tuple[str, ...] | None = None,
                     file_values: dict[str, Any] | None = None) -> list[list[str]]:
    """
    Rows (key, type, default, unit, range[, settable], description) of a Config class.

    ``file_values``: the values a node's parameter file gives (:func:`node_file_values`); a
    default they change reads ``2 (node file: 5)``.
    """
    rows = []
    for declared in config_class.declarations(prefix):
        kind = 'list' if declared.kind is tuple else declared.kind.__name__
        default = _value_text(declared.default)
        if file_values and declared.name in file_values:
            given = _value_text(file_values[declared.name])
            if given != default:
                default = f'{default} (node file: {given})'
        row = [declared.name, kind, default, declared.unit or '-', declared.range_text()]
        if settable is not None:
            row.append('yes' if declared.name in settable else 'no')
        rows.append(row + [declared.description])
    return rows


def node_configs() -> list[tuple[str, str, Any, tuple[str, ...]]]:
    """Every node module's (node name, module, configuration class, settable parameters)."""
    import aeroassist_ros.ros.nodes as package
    from aeroassist_ros.core.config.params import Config
    found = []
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda i: i.name):
        module = importlib.import_module(f'{package.__name__}.{info.name}')
        classes = [c for _, c in inspect.getmembers(module, inspect.isclass)
                   if issubclass(c, Config) and c.__module__ == module.__name__]
        for config_class in classes:
            found.append((str(getattr(module, 'NAME', info.name)), module.__name__,
                          config_class, tuple(getattr(module, 'DYNAMIC', ()))))
    return found


class TopicsDirective(SphinxDirective):
    """The graph's topics: name, type, QoS, publisher, content (from ros/contract.py)."""

    def run(self) -> list[nodes.Node]:
        from aeroassist_ros.ros import contract
        rows = []
        for topic in [*contract.TOPICS.values(), contract.DIAGNOSTICS]:
            qos = QOS_TEXT.get(topic.qos, topic.qos).format(depth=contract.VIEW_DEPTH)
            rows.append([topic.name, topic.type_name, qos, topic.publisher, topic.description])
        return [table(['topic', 'type', 'QoS', 'publisher', 'content, units, frames'], rows,
                      (0, 1))]


class ActionsDirective(SphinxDirective):
    """The graph nodes' actions: name, type, server, what it does (from ros/contract.py)."""

    def run(self) -> list[nodes.Node]:
        from aeroassist_ros.ros import contract
        rows = [[a.name, a.type_name, a.server, a.description]
                for a in contract.ACTIONS.values()]
        return [table(['action', 'type', 'server', 'goal, feedback, result'], rows, (0, 1))]


class NodeParametersDirective(SphinxDirective):
    """One section per node with its parameters (declared in its configuration class)."""

    def run(self) -> list[nodes.Node]:
        out: list[nodes.Node] = []
        for name, module, config_class, settable in node_configs():
            section = nodes.section(ids=[nodes.make_id(f'node-{name}')])
            section += nodes.title(text=name)
            doc = (inspect.getdoc(config_class) or '').split('\n\n')[0].replace('\n', ' ')
            section += nodes.paragraph(text=f'{doc} Declared in {module}.'
                                       f'{config_class.__name__}.')
            section += table(['parameter', 'type', 'default', 'unit', 'range',
                              'settable while running', 'description'],
                             declaration_rows(config_class, settable=settable,
                                              file_values=node_file_values(name)))
            out.append(section)
        return out


class ConfigDirective(SphinxDirective):
    """The declared keys of one configuration class (a file or a section of one)."""

    required_arguments = 1
    option_spec = {'prefix': directives.unchanged}

    def run(self) -> list[nodes.Node]:
        module, _, name = self.arguments[0].rpartition('.')
        config_class = getattr(importlib.import_module(module), name)
        rows = declaration_rows(config_class, self.options.get('prefix', ''))
        return [table(['key', 'type', 'default', 'unit', 'range', 'description'], rows)]


class CliDirective(SphinxDirective):
    """``aeroassist --help`` and the help of every sub-command (from the argument parser)."""

    def run(self) -> list[nodes.Node]:
        import argparse

        from aeroassist_ros.cli import build_parser
        parser = build_parser()
        out: list[nodes.Node] = [nodes.literal_block(text=parser.format_help())]
        for action in parser._actions:  # noqa: SLF001 (argparse keeps its sub-parsers there)
            if isinstance(action, argparse._SubParsersAction):  # noqa: SLF001
                for command, sub in action.choices.items():
                    section = nodes.section(ids=[nodes.make_id(f'cli-{command}')])
                    section += nodes.title(text=f'aeroassist {command}')
                    section += nodes.literal_block(text=sub.format_help())
                    out.append(section)
        return out


def setup(app: Any) -> dict[str, Any]:
    """Register the directives."""
    app.add_directive('aeroassist-topics', TopicsDirective)
    app.add_directive('aeroassist-actions', ActionsDirective)
    app.add_directive('aeroassist-node-parameters', NodeParametersDirective)
    app.add_directive('aeroassist-config', ConfigDirective)
    app.add_directive('aeroassist-cli', CliDirective)
    return {'parallel_read_safe': True, 'parallel_write_safe': True}
