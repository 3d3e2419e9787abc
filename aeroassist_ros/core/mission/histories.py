# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Time histories of a run: one dictionary of named arrays, written as ``histories.npz``.

The same dictionary comes from a core-only run (:func:`from_inverse_run`) and from a bag
(:mod:`aeroassist_ros.analysis`), so the summary and the figures are computed the same way
for both. Format of ``histories.npz`` (numpy ``savez_compressed``, read with
:func:`read_histories` or ``numpy.load``):

``t``
    Step times t_k [s], shape (n,).
``state/<name>``
    The rigid-body model's outputs at t_k (SI, radians): ``speed``, ``angle_of_attack``,
    ``sideslip``, ``roll``, ``pitch``, ``yaw``, ``roll_rate``, ``pitch_rate``, ``yaw_rate``,
    ``latitude``, ``longitude``, ``radius``, ``mass``, ``flight_path_angle``, ``heading``,
    ``bank_angle``, ``inclination_change``, ``altitude``, ``dynamic_pressure``, ``mach``,
    ``knudsen``, ... and ``state/x`` the internal state (n, 14).
``control/<name>``
    Controls held over [t_k, t_k+1): ``thrust`` [N] (mean over the step), ``elevator``,
    ``aileron``, ``rudder`` [rad], ``throttle`` [1] or ``pulse_frequency`` [Hz].
``command/<name>``
    c.g.-level commands: ``angle_of_attack``, ``sideslip``, ``bank_angle`` [rad], ``thrust``
    [N].
``desired/<output>``, ``achieved/<output>``
    Each imposed output's law and its value in the 6-DOF integration (SI).
``derived/<name>``
    ``heat_rate`` [W/m^2], ``wall_temperature`` [K] (:mod:`aeroassist_ros.core.dynamics.outputs`),
    ``lift_to_drag`` [1], ``cost`` [1], ``newton_iterations`` [1].
``final_state``
    Internal state at the end of the run, shape (14,), and ``final_time`` [s].
``__units__``, ``__format__``
    JSON text: unit of every key; format version.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..dynamics.outputs import heating_along

__all__ = ['FORMAT_VERSION', 'from_inverse_run', 'read_histories', 'write_histories']

FORMAT_VERSION = 1

_ANGLE_OUTPUTS = {'angle_of_attack', 'sideslip', 'roll', 'pitch', 'yaw', 'latitude',
                  'longitude', 'flight_path_angle', 'heading', 'bank_angle',
                  'inclination_change', 'inclination_change_relative'}
_OUTPUT_UNITS = {'speed': 'm/s', 'radius': 'm', 'altitude': 'm', 'mass': 'kg',
                 'roll_rate': 'rad/s', 'pitch_rate': 'rad/s', 'yaw_rate': 'rad/s',
                 'relative_roll_rate': 'rad/s', 'relative_pitch_rate': 'rad/s',
                 'relative_yaw_rate': 'rad/s', 'dynamic_pressure': 'Pa', 'mach': '1',
                 'knudsen': '1', 'roll_rate_law': 'rad/s'}


def output_unit(name: str) -> str:
    """SI unit of a model output or imposed output."""
    return 'rad' if name in _ANGLE_OUTPUTS else _OUTPUT_UNITS.get(name, '1')


def from_inverse_run(run: Any, model: Any, vehicle: Any) -> dict[str, np.ndarray]:
    """Histories of a core-only :class:`~aeroassist_ros.core.inverse.InverseRun`."""
    out: dict[str, np.ndarray] = {'t': run.t}
    for name, values in run.outputs.items():
        out[f'state/{name}'] = values
    out['state/x'] = run.states[:len(run.t)]
    names = ('thrust', 'elevator', 'aileron', 'rudder')
    for i, name in enumerate(names):
        out[f'control/{name}'] = run.controls[:, i]
    pulsed = run.config.controls.thrust_mode == 'pulses'
    out['control/pulse_frequency' if pulsed else 'control/throttle'] = run.thrust_command
    for i, name in enumerate(('angle_of_attack', 'sideslip', 'bank_angle', 'thrust')):
        out[f'command/{name}'] = run.pseudo_controls[:, i]
    for name in run.desired:
        out[f'desired/{name}'] = run.desired[name]
        out[f'achieved/{name}'] = run.achieved[name]
    heat, wall = heating_along(vehicle, model.atmosphere, run.outputs['altitude'],
                               run.outputs['speed'])
    out['derived/heat_rate'] = heat
    out['derived/wall_temperature'] = wall
    out['derived/cost'] = run.costs
    out['derived/newton_iterations'] = run.iterations.astype(float)
    out['final_state'] = run.states[-1]
    out['final_time'] = np.array(run.t[-1] + run.config.step_s if run.t.size else 0.0)
    return out


def units_of(histories: dict[str, np.ndarray]) -> dict[str, str]:
    """Return the unit of every key of a histories dictionary."""
    units: dict[str, str] = {}
    for key in histories:
        group, _, name = key.partition('/')
        if key in ('t', 'final_time'):
            units[key] = 's'
        elif key in ('state/x', 'final_state'):
            units[key] = 'SI (rigid-body internal state)'
        elif group in ('state', 'desired', 'achieved', 'command'):
            units[key] = 'N' if name == 'thrust' else output_unit(name)
        elif group == 'control':
            units[key] = {'thrust': 'N', 'throttle': '1', 'pulse_frequency': 'Hz'}.get(name,
                                                                                       'rad')
        else:
            units[key] = {'heat_rate': 'W/m^2', 'wall_temperature': 'K'}.get(name, '1')
    return units


def write_histories(path: str | Path, histories: dict[str, np.ndarray]) -> Path:
    """Write ``histories.npz`` (see the module docstring) and return its path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    payload = {k: np.asarray(v) for k, v in histories.items()}
    payload['__units__'] = np.array(json.dumps(units_of(histories)))
    payload['__format__'] = np.array(FORMAT_VERSION)
    np.savez_compressed(path, **payload)  # type: ignore[arg-type]
    return path


def read_histories(path: str | Path) -> dict[str, np.ndarray]:
    """Read a ``histories.npz``; raise ValueError naming the file for another format."""
    with np.load(Path(path), allow_pickle=False) as data:
        if '__format__' not in data or int(data['__format__']) != FORMAT_VERSION:
            raise ValueError(f'{path}: not an aeroassist_ros histories file (format '
                             f'{FORMAT_VERSION})')
        return {k: data[k] for k in data.files if not k.startswith('__')}
