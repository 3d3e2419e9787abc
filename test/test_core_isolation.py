# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The core never imports ROS: import every core module with the ROS modules blocked."""

from pathlib import Path
import pkgutil
import subprocess
import sys

import aeroassist_ros.core

BLOCKED = ('rclpy', 'rosidl_runtime_py', 'ament_index_python', 'std_msgs', 'geometry_msgs',
           'sensor_msgs', 'nav_msgs', 'trajectory_msgs', 'rosgraph_msgs', 'diagnostic_msgs',
           'visualization_msgs', 'builtin_interfaces', 'rosbag2_py', 'launch', 'launch_ros')

_PROBE = """
import importlib, importlib.abc, pkgutil, sys
BLOCKED = {blocked!r}
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in BLOCKED:
            raise ImportError('core imported ROS module ' + name)
        return None
sys.meta_path.insert(0, Block())
import aeroassist_ros.core as core
names = [m.name for m in pkgutil.walk_packages(core.__path__, 'aeroassist_ros.core.')]
for name in names:
    importlib.import_module(name)
leaked = sorted(m for m in sys.modules if m.split('.')[0] in BLOCKED)
assert not leaked, leaked
print(len(names))
"""


def test_every_core_module_imports_without_ros():
    expected = len(list(pkgutil.walk_packages(aeroassist_ros.core.__path__,
                                              'aeroassist_ros.core.')))
    result = subprocess.run([sys.executable, '-c', _PROBE.format(blocked=BLOCKED)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert int(result.stdout.strip().splitlines()[-1]) == expected
    # The walk reaches every module file of the core, subpackages included (a walk that stopped
    # at the top level would leave the models, equations and planner unchecked).
    root = Path(aeroassist_ros.core.__file__).parent
    files = {'.'.join(('aeroassist_ros.core', *p.relative_to(root).with_suffix('').parts))
             for p in root.rglob('*.py') if p.name != '__init__.py'}
    files |= {'.'.join(('aeroassist_ros.core', *p.parent.relative_to(root).parts))
              for p in root.rglob('__init__.py') if p.parent != root}
    assert expected == len(files)
    assert {'aeroassist_ros.core.models.aero.rarefied', 'aeroassist_ros.core.dynamics.point_mass',
            'aeroassist_ros.core.planner.problems.plane_change'} <= files


def test_probe_detects_a_ros_import():
    """The blocker itself works: importing rclpy under it fails."""
    probe = _PROBE.format(blocked=BLOCKED) + '\nimport rclpy\n'
    result = subprocess.run([sys.executable, '-c', probe], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode != 0
    assert 'core imported ROS module rclpy' in result.stderr
