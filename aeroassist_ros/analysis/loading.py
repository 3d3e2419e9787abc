# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Reading runs from disk: run directories, ``histories.npz``, plan folders and bags.

What is read is a :class:`LoadedRun` (histories, summary, scenario name, where it came from,
warnings); :class:`~.run_data.RunData` is built from it (:meth:`~.run_data.RunData.load`).
Where a run comes from (:func:`read_run`):

* a run directory of ``aeroassist run``: ``histories.npz`` + ``summary.json``, or a ``bag/``
  folder + ``summary.json``;
* a bag (rosbag2 directory with ``metadata.yaml``, or a ``.mcap`` file), converted by
  :func:`aeroassist_ros.bags.histories.read_graph_bag` (through
  :mod:`aeroassist_ros.bags.reader`, no ROS);
* a ``histories.npz`` file;
* a plan directory of ``aeroassist plan`` (``summary.json`` + ``profiles.npz``): the planner's
  profiles only, under ``plan/`` keys, with an empty step axis.

A graph run's folder holds its node parameters (``parameters.yaml``): its scenario overrides
are read from there when the summary does not record them.
"""

from __future__ import annotations

from collections.abc import Mapping
import dataclasses
import json
import os
from pathlib import Path
from typing import Any
import warnings

import numpy as np
import yaml

from .series import AnalysisError
from ..bags.histories import read_graph_bag
from ..bags.reader import BagReader
from ..core.mission.histories import read_histories

__all__ = ['LoadedRun', 'find_runs', 'plan_as_run', 'read_bag', 'read_histories_file',
           'read_plan', 'read_run']


@dataclasses.dataclass
class LoadedRun:
    """
    What was read of one run, before it becomes a :class:`~.run_data.RunData`.

    Parameters
    ----------
    histories
        The histories dictionary (:mod:`aeroassist_ros.core.mission.histories`).
    summary
        The run's ``summary.json`` (empty when there is none).
    scenario
        Scenario name ('' when unknown).
    source
        Where the run was read from.
    overrides
        The scenario overrides of a graph run (its ``parameters.yaml``), None when not known
        there.
    read_warnings
        Warnings met while reading (a truncated bag ...).
    saturation
        Steps at each control limit, recorded in a bag (for a summary computed from it).
    summary_missing
        No summary was found: it is to be computed from the histories.

    """

    histories: dict[str, np.ndarray]
    summary: dict[str, Any]
    scenario: str
    source: Path | None
    overrides: list[str] | None = None
    read_warnings: list[str] = dataclasses.field(default_factory=list)
    saturation: dict[str, int] = dataclasses.field(default_factory=dict)
    summary_missing: bool = False


def read_run(path: str | os.PathLike[str], prefer: str = 'histories') -> LoadedRun:
    """
    Read a run directory, a bag (directory or ``.mcap``) or a ``histories.npz``.

    Parameters
    ----------
    path
        See the module docstring.
    prefer
        ``histories`` or ``bag``: what to read when a run directory holds both.

    Raises
    ------
    AnalysisError
        Nothing readable at ``path`` (the message lists what was looked for).

    """
    path = Path(path)
    if not path.exists():
        raise AnalysisError(f'{path}: no such file or directory')
    if path.is_file():
        if path.suffix == '.npz':
            return read_histories_file(path, _read_summary(path.parent))
        if path.suffix == '.mcap':
            return read_bag(path)
        if path.name == 'summary.json':
            return read_run(path.parent, prefer)
        raise AnalysisError(f'{path}: not a run (expected a histories.npz, a .mcap bag or a '
                            'run directory)')
    kind = _run_kind(path)
    if kind is None:
        raise AnalysisError(_nothing_found(path))
    summary = _read_summary(path)
    if kind == 'plan':
        return read_plan(path / 'profiles.npz', summary, source=path)
    if kind == 'run' and (path / 'histories.npz').is_file() and not (
            prefer == 'bag' and _is_bag(path / 'bag')):
        loaded = read_histories_file(path / 'histories.npz', summary, source=path)
    elif kind == 'run':
        loaded = read_bag(path / 'bag', summary, source=path)
    else:  # a bare bag; inside a graph run's folder its parameters are beside it
        loaded = read_bag(path, summary)
        path = path.parent
    if 'overrides' not in loaded.summary:
        loaded.overrides = _graph_overrides(path)
    return loaded


def read_histories_file(file: str | os.PathLike[str], summary: Mapping[str, Any] | None = None,
                        source: str | os.PathLike[str] | None = None) -> LoadedRun:
    """
    Read a ``histories.npz`` (:func:`aeroassist_ros.core.mission.histories.read_histories`).

    Raises
    ------
    AnalysisError
        An unreadable file.

    """
    file = Path(file)
    try:
        histories = read_histories(file)
    except (OSError, ValueError) as error:
        raise AnalysisError(f'{file}: cannot read the histories ({error})') from None
    merged = dict(summary or {})
    return LoadedRun(histories, merged, str(merged.get('scenario', '')), Path(source or file))


def read_plan(profiles: str | os.PathLike[str], summary: Mapping[str, Any] | None = None,
              source: str | os.PathLike[str] | None = None) -> LoadedRun:
    """
    Read a planner result alone: its ``profiles.npz`` as ``plan/<name>`` keys, no steps.

    The scenario name is the summary's; a plan of ``aeroassist plan`` names none, so it is
    called ``optimal_<X>deg`` after its target Δi (the optimal scenarios' names).

    Raises
    ------
    AnalysisError
        An unreadable file.

    """
    file = Path(profiles)
    try:
        with np.load(file, allow_pickle=False) as data:
            arrays = {k: np.asarray(data[k]) for k in data.files}
    except (OSError, ValueError) as error:
        raise AnalysisError(f'{file}: cannot read the planner profiles ({error})') from None
    return plan_as_run(arrays, summary, source or file)


def plan_as_run(profiles: Mapping[str, Any], summary: Mapping[str, Any] | None = None,
                source: str | os.PathLike[str] | None = None) -> LoadedRun:
    """
    Return a plan's profiles (``profiles.npz`` names and units) as a run: ``plan/*``, no steps.

    What :func:`read_plan` reads from a file, for profiles held in memory (a plan made in this
    process); the scenario is named as there.
    """
    histories = {f'plan/{k}': np.asarray(v) for k, v in profiles.items()}
    histories['t'] = np.zeros(0)
    merged = dict(summary or {})
    scenario = str(merged.get('scenario', ''))
    target = merged.get('delta_i_target_deg')
    if (not scenario or scenario.startswith('optimal_plane_change')) and target is not None:
        scenario = f'optimal_{float(target):g}deg'
    merged.setdefault('kind', 'optimal')
    return LoadedRun(histories, merged, scenario, Path(source) if source is not None else None)


def read_bag(path: str | os.PathLike[str], summary: Mapping[str, Any] | None = None,
             source: str | os.PathLike[str] | None = None) -> LoadedRun:
    """
    Read a bag of the node graph (:func:`aeroassist_ros.bags.histories.read_graph_bag`).

    The scenario name is the summary's, else the bag metadata's ``custom_data`` entry
    ``scenario`` (written by ``aeroassist run``). Without a summary the run's summary is to be
    computed from the histories (:attr:`LoadedRun.summary_missing`). A bag whose writer did not
    close it (killed, or cut short) is read up to its last complete chunk, with a warning, also
    kept in :attr:`LoadedRun.read_warnings`.

    Raises
    ------
    AnalysisError
        An unreadable file, or a bag without the graph's topics (the message says which).

    """
    notes: list[str] = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        try:
            bag = read_graph_bag(path)
            custom = _bag_custom_data(path)
        except (OSError, KeyError, ValueError, EOFError) as error:
            raise AnalysisError(f'{path}: not readable as a bag of the node graph '
                                f'({error})') from None
    notes += [str(w.message) for w in caught]
    if not bag.complete:
        notes.append(f'bag {path} was not closed by its writer (cut short or still being '
                     f'written): read the {len(bag.histories["t"])} steps recorded before '
                     'the cut')
        warnings.warn(notes[-1], stacklevel=2)
    merged = dict(summary or {})
    scenario = str(merged.get('scenario') or custom.get('scenario', ''))
    return LoadedRun(bag.histories, merged, scenario, Path(source or path), read_warnings=notes,
                     saturation=dict(bag.saturation), summary_missing=not merged)


def find_runs(path: str | os.PathLike[str]) -> list[Path]:
    """
    Find the runs at ``path``: itself when it is a run or bag, else its sub-folders that are.

    Raises
    ------
    AnalysisError
        Nothing found (an empty directory, a folder without runs, a missing path).

    """
    path = Path(path)
    if not path.exists():
        raise AnalysisError(f'{path}: no such file or directory')
    if path.is_file() or _run_kind(path) is not None:
        return [path]
    found = sorted(p for p in path.iterdir() if p.is_dir() and _run_kind(p) is not None)
    found += sorted(p for p in path.glob('*.mcap'))
    if not found:
        raise AnalysisError(_nothing_found(path))
    return found


def _is_bag(path: Path) -> bool:
    return path.is_dir() and ((path / 'metadata.yaml').is_file() or any(path.glob('*.mcap')))


def _run_kind(path: Path) -> str | None:
    """``run`` (run directory), ``bag`` (bag directory), ``plan`` (plan directory) or None."""
    if (path / 'histories.npz').is_file() or (
            (path / 'summary.json').is_file() and _is_bag(path / 'bag')):
        return 'run'
    if _is_bag(path / 'bag'):
        return 'run'
    if _is_bag(path):
        return 'bag'
    if (path / 'profiles.npz').is_file():
        return 'plan'
    return None


def _nothing_found(path: Path) -> str:
    state = 'is empty' if not any(path.iterdir()) else 'holds no run'
    return (f'{path} {state}: expected a run directory (histories.npz and summary.json, or a '
            'bag/ folder), a bag directory (metadata.yaml and a .mcap file), a .mcap file, a '
            'plan directory (profiles.npz), or a folder of those')


def _read_summary(directory: Path) -> dict[str, Any] | None:
    file = directory / 'summary.json'
    if not file.is_file():
        return None
    try:
        data = json.loads(file.read_text(encoding='utf-8'))
    except (OSError, ValueError) as error:
        raise AnalysisError(f'{file}: not readable JSON ({error})') from None
    if not isinstance(data, dict):
        raise AnalysisError(f'{file}: a summary must be a JSON object')
    return data


def _graph_overrides(run_dir: Path) -> list[str] | None:
    """Return the scenario overrides of a graph run (its ``parameters.yaml``), or None."""
    file = run_dir / 'parameters.yaml'
    if not file.is_file():
        return None
    try:
        data = yaml.safe_load(file.read_text(encoding='utf-8')) or {}
    except (OSError, yaml.YAMLError):
        return None
    for section in data.values() if isinstance(data, dict) else ():
        values = section.get('ros__parameters', {}) if isinstance(section, dict) else {}
        if 'scenario' in values:
            return [str(v) for v in values.get('overrides', [])]
    return None


def _bag_custom_data(path: str | os.PathLike[str]) -> dict[str, str]:
    """Return the ``custom_data`` of a bag's metadata (metadata.yaml, else the MCAP record)."""
    with BagReader(path) as reader:
        metadata = reader.metadata
        if not metadata:
            records = reader.metadata_records('rosbag2')
            if records:
                text = records[-1].get('serialized_metadata', '')
                metadata = (yaml.safe_load(text) or {}) if text else {}
                metadata = metadata.get('rosbag2_bagfile_information', metadata)
    custom = (metadata or {}).get('custom_data') or {}
    return {str(k): str(v) for k, v in custom.items()} if isinstance(custom, dict) else {}
