# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Named, unit-tagged time series of one run, built on its histories dictionary.

A run is read once into a :class:`RunData`: its scenario name, its summary (``summary.json``)
and its histories dictionary (the format of :mod:`aeroassist_ros.core.mission.histories`, the same
for a core-only run and for a bag). Everything the figures and reports show is taken from it
as a :class:`Series` (name, unit, times, values), SI as recorded; :meth:`Series.to` converts for
display (deg, km, kN, W/cm^2).

Where a run comes from (:meth:`RunData.load`):

* a run directory of ``aeroassist run``: ``histories.npz`` + ``summary.json``, or a ``bag/``
  folder + ``summary.json``;
* a bag (rosbag2 directory with ``metadata.yaml``, or a ``.mcap`` file), converted by
  :func:`aeroassist_ros.analysis.histories.histories_from_bag`;
* a ``histories.npz`` file;
* a plan directory of ``aeroassist plan`` (``summary.json`` + ``profiles.npz``): the planner's
  profiles only, under ``plan/`` keys (below), with an empty step axis.

Optimal plane changes add the planner's profiles on their own time axis (the paper's axis, t = 0
at the deorbit impulse) under ``plan/`` keys: ``plan/t`` [s] and ``plan/<name>`` in SI with the
names of ``state/*`` (``altitude``, ``speed``, ``angle_of_attack``, ``bank_angle``, ``thrust``,
``inclination_change``, ``mass``, ``heat_rate`` [W/m^2], ``wall_temperature`` [K],
``lift_to_drag``, ``max_lift_to_drag``, ``alpha_max_lift_to_drag`` [rad], ``phase``). The
planner's own ``profiles.npz`` names (``plan/time_s``, ``plan/altitude_m``,
``plan/heat_rate_W_cm2``, ...) are accepted too: the unit is read from the suffix.

Derived quantities (:meth:`RunData.delta_i`, :meth:`RunData.lift_to_drag`,
:meth:`RunData.max_lift_to_drag`, :meth:`RunData.propellant_used`, :meth:`RunData.heat_rate`,
:meth:`RunData.wall_temperature`) come from the histories when recorded there, else from the
scenario's vehicle model along the recorded states.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
import dataclasses
import json
import math
import os
from pathlib import Path
from typing import Any
import warnings

import numpy as np
import yaml

from ..core.mission.histories import output_unit, read_histories, units_of

__all__ = ['AnalysisError', 'DISPLAY', 'RunData', 'Series', 'convert', 'display_label',
           'find_runs', 'load_runs']


class AnalysisError(ValueError):
    """A run cannot be read or does not hold what an analysis needs (the message says what)."""


#: Linear unit conversions (from, to) -> factor; 'to' = factor * 'from'.
_FACTORS: dict[tuple[str, str], float] = {
    ('rad', 'deg'): 180.0 / math.pi,
    ('rad/s', 'deg/s'): 180.0 / math.pi,
    ('m', 'km'): 1e-3,
    ('N', 'kN'): 1e-3,
    ('W/m^2', 'W/cm^2'): 1e-4,
    ('kg', 't'): 1e-3,
    ('1', '%'): 100.0,
    ('s', 'min'): 1.0 / 60.0,
    ('Pa', 'kPa'): 1e-3,
}


def convert(values: Any, from_unit: str, to_unit: str) -> np.ndarray:
    """
    Convert values between two units of :data:`_FACTORS` (or return them for equal units).

    Raises
    ------
    AnalysisError
        For a pair of units without a known conversion.

    """
    array = np.asarray(values, dtype=float)
    if from_unit == to_unit:
        return array
    if (from_unit, to_unit) in _FACTORS:
        return array * _FACTORS[from_unit, to_unit]
    if (to_unit, from_unit) in _FACTORS:
        return array / _FACTORS[to_unit, from_unit]
    raise AnalysisError(f'no conversion from {from_unit!r} to {to_unit!r}')


#: Display symbol (matplotlib mathtext) and display unit of each quantity name.
DISPLAY: dict[str, tuple[str, str]] = {
    'speed': ('$V$', 'm/s'),
    'altitude': ('$h$', 'km'),
    'radius': ('$R$', 'km'),
    'angle_of_attack': (r'$\alpha$', 'deg'),
    'sideslip': (r'$\beta$', 'deg'),
    'bank_angle': (r'$\sigma$', 'deg'),
    'roll': (r'$\chi$', 'deg'),
    'pitch': (r'$\theta$', 'deg'),
    'yaw': (r'$\psi$', 'deg'),
    'roll_rate': ('$p$', 'deg/s'),
    'pitch_rate': ('$q$', 'deg/s'),
    'yaw_rate': ('$r$', 'deg/s'),
    'roll_rate_law': ('$p$', 'deg/s'),
    'latitude': ('$N$', 'deg'),
    'longitude': ('$E$', 'deg'),
    'flight_path_angle': (r'$\gamma$', 'deg'),
    'heading': (r'$\psi_v$', 'deg'),
    'inclination_change': (r'$\Delta i$', 'deg'),
    'inclination_change_relative': (r'$\Delta i_{rel}$', 'deg'),
    'mass': ('$m$', 'kg'),
    'propellant_used': ('$m_p$', 'kg'),
    'thrust': ('$T$', 'kN'),
    'throttle': (r'$\delta_T$', '1'),
    'pulse_frequency': (r'$\nu_T$', 'Hz'),
    'elevator': (r'$\delta_e$', 'deg'),
    'aileron': (r'$\delta_a$', 'deg'),
    'rudder': (r'$\delta_r$', 'deg'),
    'heat_rate': (r'$\dot q$', 'W/cm^2'),
    'wall_temperature': ('$T_w$', 'K'),
    'lift_to_drag': ('$L/D$', '1'),
    'max_lift_to_drag': (r'$(L/D)_{max}$', '1'),
    'alpha_max_lift_to_drag': (r'$\alpha[(L/D)_{max}]$', 'deg'),
    'dynamic_pressure': (r'$\bar q$', 'Pa'),
    'mach': ('$M$', '1'),
    'knudsen': ('$Kn$', '1'),
    'cost': ('$J$', '1'),
}


def display_label(name: str, unit: str | None = None) -> str:
    """Axis label ``symbol [unit]`` of a quantity (its display unit unless one is given)."""
    symbol, default_unit = DISPLAY.get(name, (name.replace('_', ' '), ''))
    unit = default_unit if unit is None else unit
    shown = unit.replace('^2', '$^2$') if unit else ''
    return f'{symbol} [{shown}]' if shown and shown != '1' else symbol


@dataclasses.dataclass(frozen=True)
class Series:
    """
    One named time series: ``values[k]`` at ``t[k]`` [s], in ``unit``.

    Parameters
    ----------
    name
        Quantity name (``speed``, ``elevator``, ``heat_rate`` ...; see :data:`DISPLAY`).
    unit
        Unit of ``values`` (SI as recorded, or a display unit after :meth:`to`).
    t
        Times [s], shape (n,).
    values
        Values, shape (n,) or (n, k).
    key
        The histories key it was read from ('' for a derived series).

    """

    name: str
    unit: str
    t: np.ndarray
    values: np.ndarray
    key: str = ''

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        values = np.asarray(self.values, dtype=float)
        if t.ndim != 1 or values.ndim < 1 or values.shape[0] != t.shape[0]:
            raise AnalysisError(f'series {self.name!r}: {values.shape[0] if values.ndim else 0} '
                                f'values for {t.shape[0] if t.ndim else 0} times')
        object.__setattr__(self, 't', t)
        object.__setattr__(self, 'values', values)

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def to(self, unit: str) -> Series:
        """Return the same series in another unit (:func:`convert`)."""
        return dataclasses.replace(self, unit=unit, values=convert(self.values, self.unit, unit))

    def display(self) -> Series:
        """Return the series in its display unit (:data:`DISPLAY`; unchanged if not listed)."""
        unit = DISPLAY.get(self.name, ('', self.unit))[1]
        try:
            return self.to(unit)
        except AnalysisError:
            return self

    @property
    def label(self) -> str:
        """Axis label in the series' own unit."""
        return display_label(self.name, self.unit)

    def at(self, t: Any) -> np.ndarray:
        """Values linearly interpolated at times ``t`` (held constant outside the series)."""
        if len(self) == 0:
            raise AnalysisError(f'series {self.name!r} is empty')
        return np.interp(np.asarray(t, dtype=float), self.t, self.values)

    def window(self, start_s: float, end_s: float) -> Series:
        """Return the samples with ``start_s <= t <= end_s``."""
        mask = (self.t >= start_s) & (self.t <= end_s)
        return dataclasses.replace(self, t=self.t[mask], values=self.values[mask])

    def finite(self) -> Series:
        """Return the samples with finite values (drops NaN gaps: (L/D)max in the coasts)."""
        mask = np.all(np.isfinite(self.values.reshape(len(self), -1)), axis=1)
        return dataclasses.replace(self, t=self.t[mask], values=self.values[mask])

    def max_abs(self) -> float:
        """Largest |value| (0 for an empty series)."""
        return float(np.max(np.abs(self.values))) if len(self) else 0.0


#: Unit of a planner profile name suffix (the planner's ``profiles.npz`` names).
_SUFFIX_UNITS = (('_W_cm2', 'W/cm^2'), ('_m_s', 'm/s'), ('_rad', 'rad'), ('_kg', 'kg'),
                 ('_Pa', 'Pa'), ('_K', 'K'), ('_N', 'N'), ('_m', 'm'), ('_s', 's'))
_PLAN_SI = {'heat_rate': 'W/m^2', 'wall_temperature': 'K', 'lift_to_drag': '1',
            'max_lift_to_drag': '1', 'alpha_max_lift_to_drag': 'rad', 'phase': '1',
            'thrust': 'N', 't': 's'}
#: Tolerances of the tracking checks are in :mod:`.report`; names of the imposed outputs.
_CONTROL_UNITS = {'thrust': 'N', 'throttle': '1', 'pulse_frequency': 'Hz'}


class RunData:
    """
    One run: scenario name, summary and histories, with unit-tagged accessors.

    Parameters
    ----------
    histories
        The histories dictionary (:mod:`aeroassist_ros.core.mission.histories`); at least ``t``.
    summary
        The run's summary (``summary.json``), empty when unknown.
    scenario
        Scenario name (default: ``summary['scenario']``, else '').
    source
        Where the run was read from (for messages and the report).
    overrides
        The ``--set`` overrides the run was made with (default: ``summary['overrides']``);
        used to rebuild its scenario configuration and vehicle.
    read_warnings
        Warnings met while reading (a truncated bag ...), shown in the report.

    Raises
    ------
    AnalysisError
        When ``histories`` has no time axis ``t`` or its arrays disagree in length with it.

    """

    def __init__(self, histories: Mapping[str, np.ndarray],
                 summary: Mapping[str, Any] | None = None, scenario: str | None = None,
                 source: str | os.PathLike[str] | None = None,
                 overrides: list[str] | None = None,
                 read_warnings: Iterable[str] = ()) -> None:
        self.histories = {k: np.asarray(v) for k, v in histories.items()}
        self.summary: dict[str, Any] = dict(summary or {})
        self.scenario = scenario if scenario is not None else str(self.summary.get('scenario',
                                                                                   ''))
        self.source = Path(source) if source is not None else None
        self.overrides = list(overrides if overrides is not None else
                              self.summary.get('overrides', []) or [])
        #: Whether the run's ``--set`` overrides are known (given, or in the summary).
        self.overrides_known = overrides is not None or 'overrides' in self.summary
        self.read_warnings = list(read_warnings)
        self._cache: dict[str, Any] = {}
        where = f' ({self.source})' if self.source else ''
        if 't' not in self.histories:
            raise AnalysisError(f'run{where}: the histories have no time axis "t"')
        n = self.histories['t'].shape[0] if self.histories['t'].ndim else 0
        for key, value in self.histories.items():
            group = key.partition('/')[0]
            if group in ('state', 'control', 'command', 'desired', 'achieved', 'derived') and (
                    value.ndim == 0 or value.shape[0] != n):
                raise AnalysisError(f'run{where}: {key} has {value.shape[0] if value.ndim else 0}'
                                    f' samples for {n} times')

    def __repr__(self) -> str:
        return (f'RunData(scenario={self.scenario!r}, steps={len(self.t)}, '
                f'source={str(self.source) if self.source else None!r})')

    # -- loading ------------------------------------------------------------------------------

    @classmethod
    def load(cls, path: str | os.PathLike[str], prefer: str = 'histories') -> RunData:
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
                return cls._from_npz(path, _read_summary(path.parent))
            if path.suffix == '.mcap':
                return cls.from_bag(path)
            if path.name == 'summary.json':
                return cls.load(path.parent, prefer)
            raise AnalysisError(f'{path}: not a run (expected a histories.npz, a .mcap bag or a '
                                'run directory)')
        kind = _run_kind(path)
        if kind is None:
            raise AnalysisError(_nothing_found(path))
        summary = _read_summary(path)
        if kind == 'plan':
            return cls.from_plan(path / 'profiles.npz', summary, source=path)
        if kind == 'run' and (path / 'histories.npz').is_file() and not (
                prefer == 'bag' and _is_bag(path / 'bag')):
            run = cls._from_npz(path / 'histories.npz', summary, source=path)
        elif kind == 'run':
            run = cls.from_bag(path / 'bag', summary, source=path)
        else:  # a bare bag; inside a graph run's folder its parameters are beside it
            run = cls.from_bag(path, summary)
            path = path.parent
        graph_overrides = _graph_overrides(path)
        if graph_overrides is not None and not run.overrides_known:
            run.overrides, run.overrides_known = graph_overrides, True
            run._cache.clear()
            if run.summary.get('mode') == 'bag' and summary is None:  # computed here: redo
                run.summary = run._summary_from_histories(run.summary.get('saturated_steps')
                                                          or {})
        return run

    @classmethod
    def _from_npz(cls, file: Path, summary: dict[str, Any] | None,
                  source: Path | None = None) -> RunData:
        try:
            histories = read_histories(file)
        except (OSError, ValueError) as error:
            raise AnalysisError(f'{file}: cannot read the histories ({error})') from None
        return cls(histories, summary, source=source or file)

    @classmethod
    def from_plan(cls, profiles: str | os.PathLike[str], summary: Mapping[str, Any] | None = None,
                  source: str | os.PathLike[str] | None = None) -> RunData:
        """
        Read a planner result alone: its ``profiles.npz`` as ``plan/<name>`` keys, no steps.

        The scenario name is the summary's; a plan of ``aeroassist plan`` names none, so it is
        called ``optimal_<X>deg`` after its target Δi (the optimal scenarios' names).
        """
        file = Path(profiles)
        try:
            with np.load(file, allow_pickle=False) as data:
                histories = {f'plan/{k}': np.asarray(data[k]) for k in data.files}
        except (OSError, ValueError) as error:
            raise AnalysisError(f'{file}: cannot read the planner profiles ({error})') from None
        histories['t'] = np.zeros(0)
        merged = dict(summary or {})
        scenario = str(merged.get('scenario', ''))
        target = merged.get('delta_i_target_deg')
        if (not scenario or scenario.startswith('optimal_plane_change')) and target is not None:
            scenario = f'optimal_{float(target):g}deg'
        merged.setdefault('kind', 'optimal')
        return cls(histories, merged, scenario=scenario, source=source or file)

    @classmethod
    def from_bag(cls, path: str | os.PathLike[str], summary: Mapping[str, Any] | None = None,
                 source: str | os.PathLike[str] | None = None) -> RunData:
        """
        Read a bag of the node graph (:func:`aeroassist_ros.analysis.histories.read_graph_bag`).

        The scenario name is the summary's, else the bag metadata's ``custom_data`` entry
        ``scenario`` (written by ``aeroassist run``). Without a ``summary.json`` beside the bag
        the summary is computed from the histories (:func:`aeroassist_ros.core.mission.summary.
        summarize`). A bag whose writer did not close it (killed, or cut short) is read up to
        its last complete chunk, with a warning, also kept in :attr:`read_warnings`.

        Raises
        ------
        AnalysisError
            An unreadable file, or a bag without the graph's topics (the message says which).

        """
        try:
            from .histories import read_graph_bag
        except ImportError as error:
            raise AnalysisError(f'{path}: reading bags needs aeroassist_ros.analysis.histories '
                                f'({error})') from None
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
        run = cls(bag.histories, merged, scenario=scenario, source=source or path,
                  read_warnings=notes)
        if not merged and len(run.t):
            run.summary = run._summary_from_histories(bag.saturation)
        return run

    def _summary_from_histories(self, saturation: Mapping[str, int]) -> dict[str, Any]:
        from ..core.mission.summary import summarize
        scenario = self.scenario_config()
        extra: dict[str, Any] = {'mode': 'bag', 'kind': self.kind,
                                 'thrust_mode': self.thrust_mode}
        if scenario is not None:
            extra['description'] = scenario.config.description
        return summarize(self.histories, self.scenario, wall_time_s=0.0, vehicle=self.vehicle,
                         saturation=dict(saturation), extra=extra)

    # -- raw access ---------------------------------------------------------------------------

    @property
    def t(self) -> np.ndarray:
        """Step times t_k [s]."""
        return self.histories['t']

    @property
    def units(self) -> dict[str, str]:
        """Return the unit of every histories key."""
        if 'units' not in self._cache:
            self._cache['units'] = units_of(self.histories)
        return dict(self._cache['units'])

    def has(self, key: str) -> bool:
        """Whether the histories hold ``key`` with at least one sample."""
        value = self.histories.get(key)
        return value is not None and value.ndim > 0 and value.shape[0] > 0

    def names(self, group: str) -> list[str]:
        """Names under a group (``state``, ``control``, ``desired`` ...), in histories order."""
        prefix = f'{group}/'
        return [k[len(prefix):] for k in self.histories if k.startswith(prefix)]

    def series(self, key: str) -> Series:
        """
        Return the histories entry ``key`` as a :class:`Series` on ``t``.

        Raises
        ------
        AnalysisError
            When the run has no ``key`` (the message lists the keys of its group).

        """
        if key not in self.histories:
            group = key.partition('/')[0]
            known = ', '.join(self.names(group)) or 'none'
            raise AnalysisError(f'run {self.scenario or self.source}: no {key!r} in the '
                                f'histories ({group}/: {known})')
        group, _, name = key.partition('/')
        if group == 'control':
            unit = _CONTROL_UNITS.get(name, 'rad')
        elif group in ('state', 'desired', 'achieved', 'command'):
            unit = 'N' if name == 'thrust' else output_unit(name)
        else:
            unit = self.units.get(key, '1')
        return Series(name, unit, self.t, self.histories[key], key=key)

    def state(self, name: str) -> Series:
        """Model output ``name`` of the 6-DOF integration (``state/<name>``)."""
        return self.series(f'state/{name}')

    def control(self, name: str) -> Series:
        """Control ``name`` held over [t_k, t_k+1) (``control/<name>``)."""
        return self.series(f'control/{name}')

    def command(self, name: str) -> Series:
        """c.g.-level command ``name`` (``command/<name>``)."""
        return self.series(f'command/{name}')

    def desired(self, name: str) -> Series:
        """Imposed law of output ``name`` (``desired/<name>``)."""
        return self.series(f'desired/{name}')

    def achieved(self, name: str) -> Series:
        """Value of imposed output ``name`` in the integration (``achieved/<name>``)."""
        return self.series(f'achieved/{name}')

    def states(self) -> dict[str, Series]:
        """Every model output (``state/*`` except the internal vector ``x``)."""
        return {n: self.state(n) for n in self.names('state') if n != 'x'}

    def controls(self) -> dict[str, Series]:
        """Every control."""
        return {n: self.control(n) for n in self.names('control')}

    def imposed_outputs(self) -> list[str]:
        """Names of the imposed outputs (those with a ``desired/`` law)."""
        return self.names('desired')

    def profiles(self) -> dict[str, Series]:
        """Return the imposed laws ``desired/*`` and the planner profiles ``plan/*``."""
        out = {f'desired/{n}': self.desired(n) for n in self.imposed_outputs()}
        for name in self.plan_names():
            out[f'plan/{name}'] = self.plan(name)
        return out

    def tracking_error(self, name: str) -> Series:
        """Return achieved - desired of imposed output ``name`` (SI)."""
        achieved, desired = self.achieved(name), self.desired(name)
        return dataclasses.replace(achieved, values=achieved.values - desired.values,
                                   key=f'achieved/{name} - desired/{name}')

    def tracking_errors(self) -> dict[str, float]:
        """Largest |achieved - desired| of every imposed output (SI)."""
        return {n: self.tracking_error(n).max_abs() for n in self.imposed_outputs()
                if self.has(f'achieved/{n}')}

    # -- planner profiles ---------------------------------------------------------------------

    def _plan_key(self, name: str) -> tuple[str, str] | None:
        if name in ('t', 'time'):
            for key in ('plan/t', 'plan/time_s'):
                if key in self.histories:
                    return key, 's'
            return None
        if f'plan/{name}' in self.histories:
            return f'plan/{name}', _PLAN_SI.get(name) or (
                'N' if name == 'thrust' else output_unit(name))
        for suffix, unit in _SUFFIX_UNITS:
            if f'plan/{name}{suffix}' in self.histories:
                return f'plan/{name}{suffix}', unit
        return None

    @property
    def has_plan(self) -> bool:
        """Whether the run holds planner profiles (``plan/*`` with a time axis)."""
        return self._plan_key('t') is not None

    def plan_names(self) -> list[str]:
        """Names of the planner profiles (suffixes stripped), without the time axis."""
        out = []
        for key in self.histories:
            if not key.startswith('plan/') or key in ('plan/t', 'plan/time_s'):
                continue
            name = key[len('plan/'):]
            for suffix, _ in _SUFFIX_UNITS:
                if name.endswith(suffix) and self._plan_key(name[:-len(suffix)]) == (
                        key, dict(_SUFFIX_UNITS)[suffix]):
                    name = name[:-len(suffix)]
                    break
            out.append(name)
        return out

    def has_plan_profile(self, name: str) -> bool:
        """Whether the planner profile ``name`` is present."""
        return self.has_plan and self._plan_key(name) is not None

    def plan(self, name: str) -> Series:
        """
        Planner profile ``name`` on the planner's time axis (module docstring).

        Raises
        ------
        AnalysisError
            Without planner profiles, or without ``name`` among them.

        """
        time_key = self._plan_key('t')
        found = self._plan_key(name)
        if time_key is None or found is None:
            known = ', '.join(self.plan_names()) or 'none'
            raise AnalysisError(f'run {self.scenario or self.source}: no planner profile '
                                f'{name!r} (plan/: {known})')
        key, unit = found
        return Series(name, unit, self.histories[time_key[0]], self.histories[key], key=key)

    def plan_phase_window(self, phase: int = 1) -> tuple[float, float] | None:
        """(start, end) [s] of a planner phase (1 = atmospheric pass), None when unknown."""
        if not self.has_plan_profile('phase'):
            return None
        phase_series = self.plan('phase')
        times = phase_series.t[np.round(phase_series.values) == phase]
        return (float(times[0]), float(times[-1])) if times.size else None

    # -- scenario and vehicle -----------------------------------------------------------------

    def scenario_config(self) -> Any:
        """
        Return the loaded :class:`~aeroassist_ros.core.mission.scenarios.Scenario`, or None.

        Loaded with the run's overrides; None when the scenario is unknown here.
        """
        if 'scenario' not in self._cache:
            from ..core.config.params import ConfigError
            from ..core.mission.scenarios import load_scenario
            loaded = None
            if self.scenario:
                try:
                    loaded = load_scenario(self.scenario, self.overrides or None)
                except ConfigError:
                    loaded = None
            self._cache['scenario'] = loaded
        return self._cache['scenario']

    @property
    def vehicle(self) -> Any:
        """Return the scenario's vehicle; the reference spacecraft for an unknown scenario."""
        if 'vehicle' not in self._cache:
            scenario = self.scenario_config()
            if scenario is not None:
                self._cache['vehicle'] = scenario.vehicle
            else:
                from ..core.models.vehicle import load_vehicle
                self._cache['vehicle'] = load_vehicle()
        return self._cache['vehicle']

    @property
    def kind(self) -> str:
        """``inverse`` or ``optimal`` (summary, scenario, or guessed from planner profiles)."""
        kind = self.summary.get('kind')
        if not kind:
            scenario = self.scenario_config()
            kind = scenario.kind if scenario is not None else (
                'optimal' if self.has_plan else 'inverse')
        return str(kind)

    @property
    def paper(self) -> dict[str, Any]:
        """
        Return what the paper reports for the scenario.

        ``figure``, ``propellant_fraction``, ``note``: from the scenario file, else from the
        summary; empty when unknown.
        """
        scenario = self.scenario_config()
        if scenario is not None and hasattr(scenario.config, 'paper'):
            paper = scenario.config.paper
            return {'figure': paper.figure, 'note': paper.note,
                    'propellant_fraction': paper.propellant_fraction
                    if paper.propellant_fraction >= 0 else None}
        return dict(self.summary.get('paper') or {})

    @property
    def thrust_mode(self) -> str:
        """``continuous`` (throttle δT), ``pulses`` (frequency ν_T) or '' (no thrust control)."""
        if self.has('control/pulse_frequency'):
            return 'pulses'
        if self.has('control/throttle'):
            return 'continuous'
        return str(self.summary.get('thrust_mode', ''))

    def label(self) -> str:
        """Short legend label: the scenario name (and the thrust mode for case 1)."""
        name = self.scenario or (self.source.name if self.source else 'run')
        return name

    # -- derived quantities -------------------------------------------------------------------

    def delta_i(self, relative: bool = False) -> Series:
        """
        Inclination change Δi [rad] of the inertial orbit plane (DESIGN.md 4.2).

        ``relative=True``: of the plane of r and the Earth-relative velocity. From the 6-DOF
        states, else from the planner profile. Display in degrees with ``.to('deg')``.
        """
        name = 'inclination_change_relative' if relative else 'inclination_change'
        if self.has(f'state/{name}'):
            return self.state(name)
        if self.has_plan_profile(name):
            return self.plan(name)
        raise AnalysisError(f'run {self.scenario}: no {name} history')

    def propellant_used(self) -> Series:
        """Propellant used since the start, m_0 - m(t) [kg]."""
        mass = self.state('mass')
        if not len(mass):
            raise AnalysisError(f'run {self.scenario}: empty mass history')
        return Series('propellant_used', 'kg', mass.t, mass.values[0] - mass.values,
                      key='state/mass')

    @property
    def initial_mass_kg(self) -> float:
        """Mass at the first sample [kg] (a plan alone: the vehicle's initial mass m_i)."""
        if self.has('state/mass'):
            return float(self.state('mass').values[0])
        return float(self.vehicle.mass.mass_kg)

    @property
    def final_mass_kg(self) -> float:
        """
        Return the mass at the end of the run [kg].

        ``final_state`` when recorded, else the last sample; a plan alone: its last mass,
        after the circularization impulse.
        """
        final = self.histories.get('final_state')
        if final is not None and final.shape == (14,):
            return float(final[13])
        if self.has('state/mass'):
            return float(self.state('mass').values[-1])
        if self.has_plan_profile('mass'):
            return float(self.plan('mass').values[-1])
        raise AnalysisError(f'run {self.scenario}: no mass history')

    @property
    def propellant_fraction(self) -> float:
        """m_p / m_i of the run (the summary's when given, else from the mass history)."""
        if 'propellant_fraction' in self.summary:
            return float(self.summary['propellant_fraction'])
        m0 = self.initial_mass_kg
        return (m0 - self.final_mass_kg) / m0

    def _heating(self) -> tuple[np.ndarray, np.ndarray]:
        if 'heating' not in self._cache:
            from ..core.models.atmosphere import US76Atmosphere
            from ..core.mission.histories import heating_along
            self._cache['heating'] = heating_along(
                self.vehicle, US76Atmosphere(), self.state('altitude').values,
                self.state('speed').values)
        return self._cache['heating']

    def heat_rate(self) -> Series:
        """Stagnation heat-transfer rate [W/m^2]: recorded, else the vehicle's model."""
        if self.has('derived/heat_rate'):
            return self.series('derived/heat_rate')
        if self.has('state/altitude'):
            return Series('heat_rate', 'W/m^2', self.t, self._heating()[0])
        if self.has_plan_profile('heat_rate'):
            return self.plan('heat_rate')
        raise AnalysisError(f'run {self.scenario}: no heat-rate history')

    def wall_temperature(self) -> Series:
        """Radiative-equilibrium wall temperature [K]: recorded, else the vehicle's model."""
        if self.has('derived/wall_temperature'):
            return self.series('derived/wall_temperature')
        if self.has('state/altitude'):
            return Series('wall_temperature', 'K', self.t, self._heating()[1])
        if self.has_plan_profile('wall_temperature'):
            return self.plan('wall_temperature')
        raise AnalysisError(f'run {self.scenario}: no wall-temperature history')

    def heat_limits(self) -> dict[str, float]:
        """
        Return the heating limits (the summary's, else the vehicle's).

        Heat-rate limit [W/cm^2], wall-temperature limit [K] and the heat rate at which the
        wall temperature reaches its limit [W/cm^2].
        """
        limits = self.summary.get('heat_limits')
        if limits:
            return {k: float(v) for k, v in limits.items()}
        heating = self.vehicle.heating
        return {'heat_rate_W_cm2': heating.heat_rate_limit_W_cm2,
                'wall_temperature_K': heating.wall_temperature_limit_K,
                'heat_rate_at_wall_temperature_limit_W_cm2':
                    heating.heat_rate_at_temperature_limit_W_m2 / 1e4}

    def _freestream_temperature(self) -> np.ndarray:
        from ..core.models.atmosphere import US76Atmosphere
        return np.asarray(US76Atmosphere().properties(self.state('altitude').values
                                                      ).temperature_K, dtype=float)

    def lift_to_drag(self, source: str = 'auto') -> Series:
        """
        Aerodynamic efficiency L/D along the run (the paper's Fig. 5 "efficiency").

        Parameters
        ----------
        source
            ``model``: the vehicle's aerodynamic model (with the control deflections) at the
            recorded alpha, beta, Mach, Knudsen and US76 free-stream temperature; ``forces``:
            the aerodynamic force recovered from the recorded translational motion
            (:meth:`_lift_to_drag_from_forces`), an independent check of the model;
            ``auto``: recorded ``derived/lift_to_drag`` or ``state/lift_to_drag``, else
            ``model``, else the planner profile.

        Raises
        ------
        AnalysisError
            Unknown ``source``, or the histories lack what it needs.

        """
        if source not in ('auto', 'model', 'forces'):
            raise AnalysisError(f'lift_to_drag: source {source!r} is not auto, model or forces')
        if source == 'auto':
            for key in ('derived/lift_to_drag', 'state/lift_to_drag'):
                if self.has(key):
                    return dataclasses.replace(self.series(key), name='lift_to_drag')
            if not self.has('state/angle_of_attack') and self.has_plan_profile('lift_to_drag'):
                return self.plan('lift_to_drag')
            source = 'model'
        if source == 'forces':
            return self._lift_to_drag_from_forces()
        if 'ld_model' not in self._cache:
            from ..core.models.interfaces import ControlDeflections
            surfaces = [self.control(n).values if self.has(f'control/{n}') else 0.0
                        for n in ('elevator', 'aileron', 'rudder')]
            aero = self.vehicle.aerodynamics
            values = aero.lift_to_drag(
                self.state('angle_of_attack').values, np.maximum(self.state('mach').values, 1.0),
                self.state('knudsen').values, self._freestream_temperature(),
                self.state('sideslip').values, ControlDeflections(*surfaces))
            self._cache['ld_model'] = np.asarray(values, dtype=float)
        return Series('lift_to_drag', '1', self.t, self._cache['ld_model'])

    def _lift_to_drag_from_forces(self) -> Series:
        """
        L/D from the recorded motion: the specific force minus gravity and thrust.

        Over each step [t_k, t_k+1] the mean ECEF acceleration (v_k+1 - v_k) / dt, plus
        gravity (mu r / |r|^3), Coriolis and centrifugal terms at the midpoint, minus the
        thrust (along body x, the step's mean, plus the step's pulse impulse excess when
        recorded as ``state/impulse_excess``), is the aerodynamic specific force f_a. Drag is
        -f_a along the Earth-relative (air-relative) velocity, lift its component along the
        projection of -z_B normal to the velocity (Stevens & Lewis, wind axes). Values at the
        step midpoints. On-off thrust without the impulse excess cannot be separated from the
        aerodynamic force at the step scale: an AnalysisError says so.
        """
        from ..core.earth.attitude import dcm_from_quaternion
        from ..core.earth.frames import DEFAULT_EARTH
        if not self.has('state/x'):
            raise AnalysisError(f'run {self.scenario}: L/D from forces needs the internal '
                                'state history state/x')
        if self.thrust_mode == 'pulses' and not self.has('state/impulse_excess'):
            raise AnalysisError(f'run {self.scenario}: on-off thrust: L/D from forces needs the '
                                'pulse impulse excess (state/impulse_excess, recorded in bags); '
                                "use source='model'")
        x = np.asarray(self.histories['state/x'], dtype=float)
        t = self.t
        final = self.histories.get('final_state')
        if final is not None and final.shape == (14,) and 'final_time' in self.histories:
            x = np.vstack([x, final])
            t = np.append(t, float(self.histories['final_time']))
        if x.shape[0] < 2:
            raise AnalysisError(f'run {self.scenario}: L/D from forces needs two states')
        dt = np.diff(t)[:, None]
        r_mid = 0.5 * (x[1:, 0:3] + x[:-1, 0:3])
        v_mid = 0.5 * (x[1:, 3:6] + x[:-1, 3:6])
        accel = (x[1:, 3:6] - x[:-1, 3:6]) / dt
        earth = DEFAULT_EARTH
        w = np.array([0.0, 0.0, earth.rotation_rate_rad_s])
        radius = np.linalg.norm(r_mid, axis=1)[:, None]
        specific = (accel + earth.mu_m3_s2 * r_mid / radius ** 3 + 2.0 * np.cross(w, v_mid)
                    + np.cross(w, np.cross(w, r_mid)))
        steps = x.shape[0] - 1
        thrust = self.control('thrust').values[:steps] if self.has('control/thrust') else \
            np.zeros(steps)
        if self.has('state/impulse_excess'):
            excess = self.state('impulse_excess').values
            extra = np.diff(excess)[:steps] / dt[:len(np.diff(excess)), 0] if excess.size > 1 \
                else np.zeros(0)
            thrust = thrust + np.pad(extra, (0, steps - extra.size))
        mass = 0.5 * (x[1:, 13] + x[:-1, 13])
        dcm_0 = np.stack([np.asarray(dcm_from_quaternion(q), dtype=float) for q in x[:-1, 6:10]])
        dcm_1 = np.stack([np.asarray(dcm_from_quaternion(q), dtype=float) for q in x[1:, 6:10]])
        dcm = 0.5 * (dcm_0 + dcm_1)
        body_x, body_z = dcm[:, 0, :], dcm[:, 2, :]
        aero = specific - (thrust / mass)[:, None] * body_x
        v_hat = v_mid / np.linalg.norm(v_mid, axis=1)[:, None]
        drag = -np.sum(aero * v_hat, axis=1)
        lift_dir = -(body_z - np.sum(body_z * v_hat, axis=1)[:, None] * v_hat)
        lift_dir /= np.linalg.norm(lift_dir, axis=1)[:, None]
        lift = np.sum(aero * lift_dir, axis=1)
        with np.errstate(divide='ignore', invalid='ignore'):
            ratio = lift / drag
        return Series('lift_to_drag', '1', 0.5 * (t[1:] + t[:-1]), ratio, key='state/x')

    def max_lift_to_drag(self, samples: int = 200) -> tuple[Series, Series]:
        """
        (L/D)max and the angle of attack where it occurs [rad], along the run.

        The planner's profiles when present (``plan/max_lift_to_drag``,
        ``plan/alpha_max_lift_to_drag``), else the vehicle's model at the recorded Mach,
        Knudsen and free-stream temperature, evaluated at ``samples`` evenly spaced steps and
        interpolated linearly (both vary slowly: the paper notes they hardly change in the
        synergistic phase).
        """
        if not self.has('state/mach') and self.has_plan_profile('max_lift_to_drag'):
            return (self.plan('max_lift_to_drag'), self.plan('alpha_max_lift_to_drag'))
        if 'ld_max' not in self._cache:
            n = len(self.t)
            if n == 0:
                raise AnalysisError(f'run {self.scenario}: no samples')
            index = np.unique(np.linspace(0, n - 1, min(samples, n)).round().astype(int))
            mach = np.maximum(self.state('mach').values[index], 1.0)
            knudsen = self.state('knudsen').values[index]
            temperature = self._freestream_temperature()[index]
            value, alpha = self.vehicle.aerodynamics.max_lift_to_drag(mach, knudsen, temperature)
            tk = self.t[index]
            self._cache['ld_max'] = (np.interp(self.t, tk, np.asarray(value, dtype=float)),
                                     np.interp(self.t, tk, np.asarray(alpha, dtype=float)))
        value, alpha = self._cache['ld_max']
        return (Series('max_lift_to_drag', '1', self.t, value),
                Series('alpha_max_lift_to_drag', 'rad', self.t, alpha))

    # -- export -------------------------------------------------------------------------------

    def to_dataframe(self, groups: Iterable[str] = ('state', 'control', 'command', 'desired',
                                                    'achieved', 'derived')) -> Any:
        """
        Return the per-step histories as a pandas DataFrame indexed by ``t`` [s].

        Columns are ``<group>/<name> [unit]`` (SI as recorded); the internal state vector is
        left out. pandas is optional: it is imported here.

        Raises
        ------
        AnalysisError
            When pandas is not installed.

        """
        try:
            import pandas
        except ImportError:
            raise AnalysisError('to_dataframe needs pandas, which is not installed '
                                '(pip install pandas); the Series accessors need only '
                                'numpy') from None
        wanted = tuple(groups)
        columns = {}
        for key in self.histories:
            group = key.partition('/')[0]
            if group in wanted and key != 'state/x' and self.histories[key].ndim == 1:
                columns[f'{key} [{self.series(key).unit}]'] = self.histories[key]
        frame = pandas.DataFrame(columns, index=pandas.Index(self.t, name='t [s]'))
        return frame


# -- finding runs ---------------------------------------------------------------------------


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
    from ..bags.reader import BagReader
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


def load_runs(paths: Iterable[str | os.PathLike[str]]) -> list[RunData]:
    """Read every run at each path (:func:`find_runs`) with :meth:`RunData.load`."""
    runs: list[RunData] = []
    for path in paths:
        runs.extend(RunData.load(p) for p in find_runs(path))
    return runs
