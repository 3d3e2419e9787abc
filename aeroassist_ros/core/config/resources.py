# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Where the package's configuration files are, in a source tree or in an install.

The core does not use ament_index (it runs without ROS). It looks, in order, at the directory named
by ``AEROASSIST_CONFIG_DIR``, then at ``config/`` of a source checkout, then at
``share/aeroassist_ros/config`` of the install prefix that holds this module (pip, colcon).
"""

from __future__ import annotations

import os
from pathlib import Path
import sys
import tempfile

PACKAGE = 'aeroassist_ros'
_MARKER = 'vehicles'


def config_dir() -> Path:
    """
    Directory holding ``vehicles/``, ``scenarios/`` and the node YAML files.

    Raises
    ------
    FileNotFoundError
        When no candidate holds a ``vehicles/`` folder; the message lists where it looked.

    """
    candidates: list[Path] = []
    override = os.environ.get('AEROASSIST_CONFIG_DIR')
    if override:
        candidates.append(Path(override))
    here = Path(__file__).resolve()
    for ancestor in here.parents:
        candidates.append(ancestor / 'config')
        candidates.append(ancestor / 'share' / PACKAGE / 'config')
    candidates.append(Path(sys.prefix) / 'share' / PACKAGE / 'config')
    for candidate in candidates:
        if (candidate / _MARKER).is_dir():
            return candidate
    looked = ', '.join(str(c) for c in candidates[:4]) + ', ...'
    raise FileNotFoundError(f'{PACKAGE} configuration not found (looked in {looked}); '
                            "set AEROASSIST_CONFIG_DIR to the package's config/ folder")


def layouts_dir() -> Path:
    """
    Directory of the viewer layouts (Foxglove, PlotJuggler, RViz2): ``layouts/``.

    ``layouts/`` of a source checkout, else ``share/aeroassist_ros/layouts`` of the install
    prefix that holds this module (what ``ros2 pkg prefix --share aeroassist_ros`` and the
    ament index give for an install).

    Raises
    ------
    FileNotFoundError
        When neither holds the RViz2 configuration ``aeroassist.rviz``.

    """
    here = Path(__file__).resolve()
    candidates = [c for ancestor in here.parents
                  for c in (ancestor / 'layouts', ancestor / 'share' / PACKAGE / 'layouts')]
    candidates.append(Path(sys.prefix) / 'share' / PACKAGE / 'layouts')
    for candidate in candidates:
        if (candidate / 'aeroassist.rviz').is_file():
            return candidate
    raise FileNotFoundError(f'{PACKAGE} layouts not found (looked in '
                            f'{", ".join(str(c) for c in candidates[:4])}, ...)')


def data_path(name: str) -> Path:
    """Path of a data file shipped inside the core package (``core/models/aero/data/<name>``)."""
    path = Path(__file__).resolve().parents[1] / 'models' / 'aero' / 'data' / name
    if not path.is_file():
        raise FileNotFoundError(f'{PACKAGE} data file {name} missing at {path}')
    return path


def writable_directory(path: str | os.PathLike[str], option: str = '--out') -> Path:
    """
    Create ``path`` (and its parents) if needed and check that files can be written in it.

    Called before a run starts, so that an output folder that cannot be created or written is
    refused in one line instead of failing after the work is done.

    Raises
    ------
    ConfigError
        Naming the option, the folder and the system's reason.

    """
    from .params import ConfigError
    folder = Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        handle, probe = tempfile.mkstemp(prefix='.aeroassist-write-test-', dir=folder)
        os.close(handle)
        os.unlink(probe)
    except OSError as error:
        reason = error.strerror or type(error).__name__
        raise ConfigError(f'{option} {folder}: cannot create or write the output folder '
                          f'({reason})') from None
    return folder
