# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The ROS 2 linters of ament_python packages (flake8, pep257, copyright) and the type checker."""

from pathlib import Path
import re
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ['aeroassist_ros', 'test', 'bench', 'launch', 'setup.py', 'requirements', 'docs']
pytestmark = pytest.mark.lint


def _python_files() -> list[Path]:
    files: list[Path] = []
    for entry in SOURCES:
        path = ROOT / entry
        files.extend([path] if path.is_file() else sorted(path.rglob('*.py')))
    return files


def _run(tool: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(Path(sys.executable).with_name(tool)), *args], cwd=ROOT,
                          capture_output=True, text=True, timeout=600)


def test_flake8():
    """ament_flake8: the ROS configuration (99 columns, google import order, quotes, ...)."""
    result = _run('ament_flake8', *[e for e in SOURCES if (ROOT / e).exists()])
    assert result.returncode == 0, result.stdout + result.stderr


def test_pep257():
    """ament_pep257: docstring conventions of ROS 2 packages."""
    result = _run('ament_pep257', *[e for e in SOURCES if (ROOT / e).exists()])
    assert result.returncode == 0, result.stdout + result.stderr


def test_copyright_and_license_header():
    """Every Python file names the copyright holder and the SPDX license in its first lines."""
    missing = []
    for path in _python_files():
        head = path.read_text(encoding='utf-8').splitlines()[:3]
        if not (any(re.match(r'# Copyright 20\d\d aeroassist_ros maintainers', h) for h in head)
                and '# SPDX-License-Identifier: Apache-2.0' in head):
            missing.append(str(path.relative_to(ROOT)))
    assert not missing, f'files without the copyright/license header: {missing}'


def test_license_matches_package_xml():
    assert '<license>Apache-2.0</license>' in (ROOT / 'package.xml').read_text()
    assert (ROOT / 'LICENSE').is_file()


def test_mypy_core():
    """
    The numerical core and the Python API type-check.

    Third-party libraries without stubs are not followed.
    """
    result = subprocess.run(
        [sys.executable, '-m', 'mypy', '--ignore-missing-imports', '--no-error-summary',
         '--follow-imports=silent', 'aeroassist_ros/core', 'aeroassist_ros/api.py',
         'aeroassist_ros/__init__.py'],
        cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
