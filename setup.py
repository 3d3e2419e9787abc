# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Build script of the ament_python package ``aeroassist_ros``."""

from pathlib import Path

from setuptools import find_packages, setup

PACKAGE = 'aeroassist_ros'
HERE = Path(__file__).resolve().parent


def _tree(folder: str) -> list[tuple[str, list[str]]]:
    """Map every file under ``folder`` to ``share/<package>/<folder>/...`` for ``data_files``."""
    entries: dict[str, list[str]] = {}
    for path in sorted((HERE / folder).rglob('*')):
        if path.is_file() and '__pycache__' not in path.parts:
            rel = path.relative_to(HERE)
            entries.setdefault(str(Path('share', PACKAGE, rel.parent)), []).append(str(rel))
    return sorted(entries.items())


setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test', 'test.*', 'bench']),
    package_data={f'{PACKAGE}.core.models.aero': ['data/*.csv', 'data/*.npz']},
    data_files=[
        ('share/ament_index/resource_index/packages', [f'resource/{PACKAGE}']),
        (f'share/{PACKAGE}', ['package.xml']),
        *_tree('config'),
        *_tree('launch'),
        *_tree('layouts'),
    ],
    install_requires=['setuptools'],
    # colcon test runs pytest only for a package that declares it (else unittest, which finds
    # none of the pytest tests: Python 3.12 fails on that, 3.11 passed with nothing run).
    extras_require={'test': ['pytest']},
    zip_safe=False,
    maintainer='aeroassist_ros maintainers',
    maintainer_email='maintainers@aeroassist-ros.example',
    description='Aeroassisted orbit plane change: planning, inverse simulation, 6-DOF dynamics.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'aeroassist = aeroassist_ros.cli:main',
            'recorder = aeroassist_ros.ros.nodes.recorder:main',
            'player = aeroassist_ros.ros.nodes.player:main',
            'trajectory_planner = aeroassist_ros.ros.nodes.planner:main',
            'inverse_simulation = aeroassist_ros.ros.nodes.inverse:main',
            'dynamics = aeroassist_ros.ros.nodes.dynamics:main',
        ],
    },
)
