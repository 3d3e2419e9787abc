# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ROS 2 package is correct: package.xml, ament_python layout, colcon build/test, install tree.

ROS 2 itself (ros2cli, launch) is not installed here, so these tests check what `ros2 run` and
`ros2 launch` rely on: executables in ``lib/<package>/``, the ament index marker, ``package.xml``
and ``config/`` (and ``launch/``) under ``share/<package>/``.
"""

import json
import os
from pathlib import Path
import shutil
import subprocess
import sys

from catkin_pkg.package import parse_package
import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = 'aeroassist_ros'
BIN = Path(sys.executable).parent
pytestmark = pytest.mark.packaging
#: Set in the nested ``colcon test`` run so it does not build the package again.
NESTED = 'AEROASSIST_NESTED_COLCON_TEST'


def test_package_xml_is_valid_format_3():
    package = parse_package(str(ROOT / 'package.xml'))
    package.validate()
    assert package.package_format == 3
    assert package.name == PACKAGE
    assert package.get_build_type() == 'ament_python'
    exec_deps = {d.name for d in package.exec_depends}
    assert {'rclpy', 'std_msgs', 'nav_msgs', 'sensor_msgs', 'trajectory_msgs',
            'rosgraph_msgs'} <= exec_deps
    assert {'ament_flake8', 'ament_pep257', 'python3-pytest'} <= {
        d.name for d in package.test_depends}


def test_ament_python_layout():
    assert (ROOT / 'resource' / PACKAGE).is_file()
    assert (ROOT / PACKAGE / '__init__.py').is_file()
    cfg = (ROOT / 'setup.cfg').read_text()
    assert 'script_dir=$base/lib/aeroassist_ros' in cfg
    assert 'install_scripts=$base/lib/aeroassist_ros' in cfg


def _installed_entry_points() -> list[str]:
    from importlib.metadata import distribution
    return sorted(ep.name for ep in distribution(PACKAGE).entry_points
                  if ep.group == 'console_scripts')


@pytest.mark.skipif(os.environ.get(NESTED) == '1', reason='inside the nested colcon test')
def test_colcon_build_and_test_in_a_scratch_workspace(tmp_path):
    """`colcon build` installs where `ros2 run` looks; `colcon test` runs our tests and passes."""
    src = tmp_path / 'ws' / 'src'
    src.mkdir(parents=True)
    shutil.copytree(ROOT, src / PACKAGE, ignore=shutil.ignore_patterns(
        '.venv', '.venv-*', '.lock-venv*', '.git', 'out', 'build', 'install', 'log',
        '*.egg-info', '__pycache__'))
    ws = tmp_path / 'ws'
    # The underlay is the venv without the interface packages built into it by make setup (a
    # ROS installation has no aeroassist_msgs): a copy of its ament index without them.
    underlay = _underlay_without(tmp_path / 'underlay', ('aeroassist_msgs', 'tf2_msgs'))
    env = dict(os.environ, AMENT_PREFIX_PATH=str(underlay), CMAKE_PREFIX_PATH=str(underlay),
               PATH=f'{BIN}{os.pathsep}{os.environ.get("PATH", "")}',
               COLCON_HOME=str(tmp_path / 'ch'))
    # tf2_msgs from its definition where the environment lacks it (the README's command).
    base_paths = ['src', f'src/{PACKAGE}/interfaces']
    if not (BIN.parent / 'share' / 'ament_index' / 'resource_index' / 'packages' /
            'tf2_msgs').is_file() or (BIN.parent / 'share' / 'tf2_msgs' /
                                      '.aeroassist-source-hash').is_file():
        base_paths.append(f'src/{PACKAGE}/interfaces/fallback/tf2_msgs')
    build = subprocess.run([str(BIN / 'colcon'), 'build', '--base-paths', *base_paths,
                            '--cmake-args', '-DBUILD_TESTING=OFF',
                            f'-DPython3_EXECUTABLE={sys.executable}'],
                           cwd=ws, env=env, capture_output=True, text=True, timeout=900)
    assert build.returncode == 0, build.stdout + build.stderr
    # Both packages, in dependency order: the interfaces before the Python package.
    order = [line.split()[-1] for line in build.stdout.splitlines()
             if line.startswith('Starting >>>')]
    assert order.index('aeroassist_msgs') < order.index(PACKAGE), build.stdout
    assert ('tf2_msgs' in order) == (len(base_paths) == 3), build.stdout
    msgs = ws / 'install' / 'aeroassist_msgs'
    assert (msgs / 'share' / 'aeroassist_msgs' / 'msg' / 'VehicleState.msg').is_file()
    assert (msgs / 'share' / 'aeroassist_msgs' / 'action' / 'PlanPlaneChange.action').is_file()
    assert next((msgs / 'lib').glob('python3*/site-packages/aeroassist_msgs/msg/__init__.py'))
    prefix = ws / 'install' / PACKAGE
    for name in _installed_entry_points():
        exe = prefix / 'lib' / PACKAGE / name
        assert exe.is_file() and os.access(exe, os.X_OK), f'{name} not in lib/{PACKAGE}/'
    share = prefix / 'share' / PACKAGE
    assert (share / 'package.xml').is_file()
    assert (prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE).is_file()
    for rel in sorted(p.relative_to(ROOT) for p in (ROOT / 'config').rglob('*') if p.is_file()):
        assert (share / rel).is_file(), f'{rel} not installed under share/{PACKAGE}/'
    for rel in sorted(p.relative_to(ROOT) for p in (ROOT / 'launch').rglob('*.py')):
        assert (share / rel).is_file(), f'{rel} not installed under share/{PACKAGE}/'
    for rel in sorted(p.relative_to(ROOT) for p in (ROOT / 'layouts').iterdir()):
        assert (share / rel).is_file(), f'{rel} not installed under share/{PACKAGE}/'

    # The installed executable runs from the install tree (as `ros2 run` would start it).
    installed = sorted(p for p in (ws / 'install').iterdir() if (p / 'share').is_dir())
    sites = [str(s) for p in installed for s in (p / 'lib').glob('python3*/site-packages')]
    libs = [str(p / 'lib') for p in installed]
    # What `source install/setup.bash` sets: the workspace's prefixes before the underlay.
    run_env = dict(env, PYTHONPATH=os.pathsep.join(sites), AEROASSIST_CONFIG_DIR='',
                   AMENT_PREFIX_PATH=os.pathsep.join([*map(str, installed), str(underlay)]),
                   LD_LIBRARY_PATH=os.pathsep.join(
                       [*libs, os.environ.get('LD_LIBRARY_PATH', '')]))
    listing = subprocess.run([str(prefix / 'lib' / PACKAGE / 'aeroassist'), 'scenarios'],
                             cwd=tmp_path, env=run_env, capture_output=True, text=True,
                             timeout=120)
    assert listing.returncode == 0, listing.stderr
    probe = subprocess.run(
        [sys.executable, '-c',
         'import aeroassist_ros.core.config.resources as r; print(r.config_dir())'],
        cwd=tmp_path, env=run_env, capture_output=True, text=True, timeout=120)
    assert probe.returncode == 0, probe.stderr
    assert Path(probe.stdout.strip()) == share / 'config'

    # The installed node executables start the graph: a 1 s run of case1 whose nodes are
    # lib/aeroassist_ros/{recorder,trajectory_planner,inverse_simulation,dynamics}.
    out = tmp_path / 'graph'
    graph = subprocess.run(
        [str(prefix / 'lib' / PACKAGE / 'aeroassist'), 'run', 'case1', '--set',
         'inverse.duration_s=1', '--out', str(out), '--quiet'], cwd=tmp_path,
        env=dict(run_env, AEROASSIST_GRAPH_EXECUTABLES=str(prefix / 'lib' / PACKAGE)),
        capture_output=True, text=True, timeout=300)
    assert graph.returncode == 0, graph.stdout + graph.stderr
    log = (out / 'graph.log').read_text()
    for node in ('recorder', 'trajectory_planner', 'inverse_simulation', 'dynamics'):
        assert f'): {prefix / "lib" / PACKAGE / node} ' in log, log
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['mode'] == 'graph' and summary['steps'] == 10 and summary['completed']

    # colcon test runs the package's own tests from the workspace (a quick subset) and passes.
    test_env = dict(env, **{NESTED: '1'})
    tested = subprocess.run(
        [str(BIN / 'colcon'), 'test', '--base-paths', 'src', '--return-code-on-test-failure',
         '--pytest-args', '-q', '-p', 'no:cacheprovider', '-k', 'test_params or isolation'],
        cwd=ws, env=test_env, capture_output=True, text=True, timeout=600)
    assert tested.returncode == 0, tested.stdout + tested.stderr
    results = subprocess.run([str(BIN / 'colcon'), 'test-result', '--all'], cwd=ws, env=env,
                             capture_output=True, text=True, timeout=120)
    assert results.returncode == 0, results.stdout
    assert '0 errors, 0 failures' in results.stdout


def _underlay_without(root: Path, packages: tuple[str, ...]) -> Path:
    """Make an ament prefix mirroring the venv without ``packages`` (symlinks, no copies)."""
    venv = BIN.parent
    (root / 'share' / 'ament_index').mkdir(parents=True)
    for entry in (venv / 'share').iterdir():
        if entry.name not in (*packages, 'ament_index'):
            (root / 'share' / entry.name).symlink_to(entry)
    for kind in (venv / 'share' / 'ament_index' / 'resource_index').iterdir():
        target = root / 'share' / 'ament_index' / 'resource_index' / kind.name
        target.mkdir(parents=True)
        for marker in kind.iterdir():
            if marker.name not in packages:
                (target / marker.name).symlink_to(marker)
    for name in ('lib', 'include', 'bin'):
        (root / name).symlink_to(venv / name)
    return root


def test_pip_install_puts_data_files_and_scripts_in_the_prefix(tmp_path):
    """A non-editable `pip install .` installs console scripts and share/ (DESIGN.md 3)."""
    target = tmp_path / 'prefix'
    result = subprocess.run(
        # --ignore-installed: never uninstall the package from the running environment.
        [sys.executable, '-m', 'pip', 'install', '--quiet', '--no-deps', '--no-build-isolation',
         '--ignore-installed', '--prefix', str(target), str(ROOT)],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert (target / 'bin' / 'aeroassist').is_file()
    share = target / 'share' / PACKAGE
    assert (share / 'package.xml').is_file()
    assert (target / 'share' / 'ament_index' / 'resource_index' / 'packages' / PACKAGE).is_file()
    assert any((share / 'config' / 'vehicles').glob('*.yaml'))
    for layout in (ROOT / 'layouts').iterdir():
        assert (share / 'layouts' / layout.name).is_file(), f'{layout.name} not installed'


#: Python libraries imported by the package -> their rosdep key (rosdistro rosdep/python.yaml
#: and base.yaml), None for a library without one (the README gives its pip line).
PYTHON_KEYS = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'yaml': 'python3-yaml',
               'matplotlib': 'python3-matplotlib', 'tqdm': 'python3-tqdm',
               'casadi': 'casadi-pip', 'mcap': 'mcap-ros2-support',
               'mcap_ros2': 'mcap-ros2-support', 'ussa1976': None, 'dask': None}
#: Optional libraries, imported only by a function that says how to install them.
OPTIONAL = {'pandas'}
#: ROS packages that are not installed from PyPI here (ros2launch), imported by the launch file.
LAUNCH_PACKAGES = {'launch', 'launch_ros'}


def _imported_modules() -> set[str]:
    import ast
    names: set[str] = set()
    for path in [*(ROOT / PACKAGE).rglob('*.py'), *(ROOT / 'launch').rglob('*.py')]:
        for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
            if isinstance(node, ast.Import):
                names.update(alias.name.split('.')[0] for alias in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split('.')[0])
    return names - {PACKAGE}


def test_package_xml_declares_every_imported_ros_package_and_no_other():
    """The exec dependencies are the ROS packages imported, and rosdep keys of the libraries."""
    index = Path(sys.prefix) / 'share' / 'ament_index' / 'resource_index' / 'packages'
    imported = _imported_modules()
    ros_imported = {n for n in imported if (index / n).is_file()} | (imported & LAUNCH_PACKAGES)
    assert {'rclpy', 'std_msgs', 'rcl_interfaces', 'builtin_interfaces'} <= ros_imported
    package = parse_package(str(ROOT / 'package.xml'))
    declared = {d.name for d in package.exec_depends}
    keys = {key for key in PYTHON_KEYS.values() if key}
    declared_ros = declared - keys
    assert declared_ros == ros_imported, (
        f'declared, not imported: {sorted(declared_ros - ros_imported)}; imported, not '
        f'declared: {sorted(ros_imported - declared_ros)}')
    libraries = {n for n in imported - ros_imported if n in PYTHON_KEYS}
    assert {PYTHON_KEYS[n] for n in libraries if PYTHON_KEYS[n]} == declared & keys
    unknown = {n for n in imported - ros_imported - set(PYTHON_KEYS) - OPTIONAL
               if n not in sys.stdlib_module_names and n != '__future__'}
    assert not unknown, f'imports without a dependency in package.xml: {sorted(unknown)}'
    # The set-up notes: the README's front door and the manual's development page.
    readme = ((ROOT / 'README.md').read_text(encoding='utf-8')
              + (ROOT / 'docs' / 'manual' / 'development.md').read_text(encoding='utf-8'))
    for name in (n for n in libraries if PYTHON_KEYS[n] is None):
        assert f'pip install {name}' in readme, f'README gives no pip line for {name}'
