# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The package's architecture (README, "Architecture"): layers, no import circles, one door per room.

The rules, checked on the package's own ``import`` statements (module level and inside
functions; those under ``if TYPE_CHECKING:`` are only for the type checker and are left out):

- no import circle between the package's modules;
- the layers: ``core`` imports nothing of the package outside ``core``; ``bags`` (bags without
  ROS) imports neither ``ros``, ``analysis`` nor any ROS module (it may look message
  definitions up in the ament index, a file layout: ``ament_index_python``); ``analysis``
  imports neither ``ros`` nor any ROS module; ``ros`` does not import ``analysis`` (a run reads
  its bag back through ``bags``); ``api`` (the Python API) imports neither ``ros`` nor any ROS
  module, and no layer below it imports it; the commands and the CLI sit on top;
- no node imports another node (``ros/nodes/*``);
- no private name (``_x``) imported from another module;
- no module over 600 lines without a paragraph ``Why one module:`` in its docstring.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable, Mapping
from pathlib import Path

import aeroassist_ros

PACKAGE = 'aeroassist_ros'
ROOT = Path(aeroassist_ros.__file__).resolve().parent
#: Top-level modules of ROS 2 (client library, message and launch packages, bag storage).
ROS_MODULES = ('rclpy', 'rosidl_runtime_py', 'rosidl_parser', 'ament_index_python', 'std_msgs',
               'geometry_msgs', 'sensor_msgs', 'nav_msgs', 'trajectory_msgs', 'rosgraph_msgs',
               'diagnostic_msgs', 'visualization_msgs', 'builtin_interfaces', 'rcl_interfaces',
               'tf2_msgs', 'rosbag2_py', 'launch', 'launch_ros')
#: Layer -> the package's layers it must not import.
FORBIDDEN = {
    'core': ('ros', 'bags', 'analysis', 'api', 'commands', 'cli', 'progress'),
    'bags': ('ros', 'analysis', 'api', 'commands', 'cli'),
    'analysis': ('ros', 'api', 'commands', 'cli'),
    'ros': ('analysis', 'api', 'commands', 'cli'),
    # The Python API sits on core, bags and analysis, beside ros (never importing it).
    'api': ('ros', 'commands', 'cli', 'progress'),
}
#: Layers that must not import ROS modules, and the ones each may use all the same.
WITHOUT_ROS = {'core': (), 'bags': ('ament_index_python',), 'analysis': (), 'api': ()}
LONG_MODULE_LINES = 600


def package_sources(root: Path = ROOT) -> dict[str, str]:
    """Return the source of every module of the package by dotted name (packages: .__init__)."""
    sources = {}
    for path in sorted(root.rglob('*.py')):
        parts = list(path.relative_to(root.parent).with_suffix('').parts)
        if parts[-1] == '__init__':
            parts = parts[:-1]
            sources['.'.join(parts) + '.__init__'] = path.read_text(encoding='utf-8')
        else:
            sources['.'.join(parts)] = path.read_text(encoding='utf-8')
    return sources


def _module_name(key: str) -> tuple[str, list[str]]:
    """(dotted module name, its package parts) of a key of :func:`package_sources`."""
    if key.endswith('.__init__'):
        name = key[:-len('.__init__')]
        return name, name.split('.')
    return key, key.split('.')[:-1]


def _type_checking_nodes(tree: ast.AST) -> set[int]:
    """Return the ids of the import nodes inside ``if TYPE_CHECKING:`` blocks."""
    skipped: set[int] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and 'TYPE_CHECKING' in ast.unparse(node.test):
            for inner in node.body:
                skipped.update(id(n) for n in ast.walk(inner))
    return skipped


def imports_of(sources: Mapping[str, str]) -> dict[str, list[tuple[str, str]]]:
    """
    Every import of every module: module -> [(imported module, imported name or '')].

    Relative imports are resolved; ``from pkg import sub`` of a submodule is an import of the
    submodule.
    """
    names = {_module_name(k)[0] for k in sources}
    out: dict[str, list[tuple[str, str]]] = {}
    for key, text in sources.items():
        module, package = _module_name(key)
        tree = ast.parse(text)
        skipped = _type_checking_nodes(tree)
        found: list[tuple[str, str]] = []
        for node in ast.walk(tree):
            if id(node) in skipped:
                continue
            if isinstance(node, ast.Import):
                found.extend((alias.name, '') for alias in node.names)
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package[:len(package) - node.level + 1]
                    target = '.'.join(base + ([node.module] if node.module else []))
                else:
                    target = node.module or ''
                for alias in node.names:
                    sub = f'{target}.{alias.name}'
                    found.append((sub, '') if sub in names else (target, alias.name))
        out[module] = found
    return out


def import_graph(sources: Mapping[str, str]) -> dict[str, set[str]]:
    """Return the package's own import graph: module -> the package's modules it imports."""
    names = {_module_name(k)[0] for k in sources}
    graph: dict[str, set[str]] = {}
    for module, found in imports_of(sources).items():
        targets = set()
        for target, _ in found:
            while target and target not in names:
                target = target.rpartition('.')[0]
            if target and target != module and target != PACKAGE:
                targets.add(target)
        graph[module] = targets
    return graph


def circles(graph: Mapping[str, set[str]]) -> list[list[str]]:
    """Return the strongly connected components of more than one module (Tarjan), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _layer(module: str) -> str:
    parts = module.split('.')
    return parts[1] if len(parts) > 1 else ''


def layer_violations(sources: Mapping[str, str]) -> list[str]:
    """List the imports that break the layer rules (module docstring), as readable lines."""
    problems = []
    for module, found in imports_of(sources).items():
        layer = _layer(module)
        for target, _ in found:
            top = target.split('.')[0]
            if top == PACKAGE and _layer(target) in FORBIDDEN.get(layer, ()):
                problems.append(f'{module} imports {target} (layer {layer} must not import '
                                f'{_layer(target)})')
            if layer in WITHOUT_ROS and top in ROS_MODULES and top not in WITHOUT_ROS[layer]:
                problems.append(f'{module} imports the ROS module {target}')
            if (module.startswith(f'{PACKAGE}.ros.nodes.')
                    and target.startswith(f'{PACKAGE}.ros.nodes.') and target != module):
                problems.append(f'node {module} imports node {target}')
    return sorted(set(problems))


def private_imports(sources: Mapping[str, str]) -> list[str]:
    """List the private names imported from another module of the package."""
    problems = []
    for module, found in imports_of(sources).items():
        for target, name in found:
            if (target.startswith(PACKAGE) and name.startswith('_')
                    and not (name.startswith('__') and name.endswith('__'))):
                problems.append(f'{module} imports {target}.{name}')
    return sorted(problems)


def long_modules(sources: Mapping[str, str], limit: int = LONG_MODULE_LINES) -> list[str]:
    """List the modules over ``limit`` lines whose docstring does not say why (see above)."""
    problems = []
    for key, text in sources.items():
        lines = len(text.splitlines())
        docstring = ast.get_docstring(ast.parse(text)) or ''
        if lines > limit and 'Why one module:' not in docstring:
            problems.append(f'{_module_name(key)[0]} ({lines} lines)')
    return sorted(problems)


def _format(items: Iterable[object]) -> str:
    return '\n'.join(str(i) for i in items)


# -- the package ------------------------------------------------------------------------------

SOURCES = package_sources()


def test_the_walk_sees_every_layer():
    layers = {_layer(_module_name(k)[0]) for k in SOURCES}
    assert {'core', 'bags', 'ros', 'analysis', 'api', 'commands'} <= layers
    assert f'{PACKAGE}.ros.nodes.dynamics' in {_module_name(k)[0] for k in SOURCES}


def test_no_import_circle_inside_the_package():
    found = circles(import_graph(SOURCES))
    assert not found, 'import circles:\n' + _format(found)


def test_layers_import_only_what_they_may():
    found = layer_violations(SOURCES)
    assert not found, _format(found)


def test_no_private_name_is_imported_from_another_module():
    found = private_imports(SOURCES)
    assert not found, _format(found)


def test_no_long_module_without_a_reason():
    found = long_modules(SOURCES)
    assert not found, f'over {LONG_MODULE_LINES} lines without "Why one module:":\n' + \
        _format(found)


# -- the checks themselves fail on what they must catch ------------------------------------------

_BAD = {
    f'{PACKAGE}.__init__': '',
    f'{PACKAGE}.core.__init__': '',
    f'{PACKAGE}.core.a': 'from . import b\n',
    f'{PACKAGE}.core.b': 'def f():\n    from .a import g\n',
    f'{PACKAGE}.core.c': 'from ..ros.convert import x\nfrom .a import _hidden\n',
    f'{PACKAGE}.core.d': 'from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n'
                         '    from ..ros import convert\n',
    f'{PACKAGE}.bags.__init__': '',
    f'{PACKAGE}.bags.reader': 'import rclpy\n',
    f'{PACKAGE}.ros.__init__': '',
    f'{PACKAGE}.ros.convert': 'x = 1\n',
    f'{PACKAGE}.ros.nodes.__init__': '',
    f'{PACKAGE}.ros.nodes.one': 'from .two import main\n',
    f'{PACKAGE}.ros.nodes.two': 'def main():\n    pass\n',
    f'{PACKAGE}.api': 'def run():\n    from .ros.graph import run\n',
    f'{PACKAGE}.analysis.__init__': '',
    f'{PACKAGE}.analysis.report': 'from ..api import run\n',
}


def test_the_checks_catch_a_circle_a_layer_break_a_node_import_and_a_private_name():
    assert circles(import_graph(_BAD)) == [[f'{PACKAGE}.core.a', f'{PACKAGE}.core.b']]
    found = layer_violations(_BAD)
    assert any('core.c imports aeroassist_ros.ros.convert' in p for p in found)
    assert any('bags.reader imports the ROS module rclpy' in p for p in found)
    assert any('node aeroassist_ros.ros.nodes.one imports node' in p for p in found)
    # The API never reaches the node graph, and nothing below it reaches up to it.
    assert any('api imports aeroassist_ros.ros.graph' in p for p in found)
    assert any('analysis.report imports aeroassist_ros.api' in p for p in found)
    # An import only for the type checker is not a layer break.
    assert not any('core.d' in p for p in found)
    assert private_imports(_BAD) == [f'{PACKAGE}.core.c imports {PACKAGE}.core.a._hidden']
    long_text = '"""Short."""\n' + 'x = 1\n' * 700
    assert long_modules({f'{PACKAGE}.core.e': long_text}) == [f'{PACKAGE}.core.e (701 lines)']
    assert not long_modules({f'{PACKAGE}.core.e': '"""\nWhy one module: it is.\n"""\n' +
                             'x = 1\n' * 700})
