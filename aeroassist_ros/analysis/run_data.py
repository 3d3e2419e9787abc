# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
One run's data: scenario name, summary and histories, with unit-tagged accessors.

A run is read once into a :class:`RunData` (:meth:`RunData.load`, through :mod:`.loading`):
its scenario name, its summary (``summary.json``) and its histories dictionary (the format of
:mod:`aeroassist_ros.core.mission.histories`, the same for a core-only run and for a bag).
Everything the figures and reports show is taken from it as a :class:`~.series.Series` (name,
unit, times, values), SI as recorded.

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
scenario's vehicle model and atmosphere along the recorded states (:mod:`.derived`).

Why one module: it holds one class with one job, the access to one run's data (some 50 short
accessors sharing one cache), a little over the package's 600-line guide; reading runs is in
:mod:`.loading`, the physics recomputed from the states in :mod:`.derived`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
import dataclasses
import os
from pathlib import Path
from typing import Any

import numpy as np

from .derived import (freestream_temperature_K, lift_to_drag_from_motion,
                      max_lift_to_drag_along, model_lift_to_drag)
from .loading import find_runs, LoadedRun, read_bag, read_plan, read_run
from .series import AnalysisError, Series
from ..core.dynamics.outputs import heating_along
from ..core.dynamics.rigid_body import RIGID_BODY_STATES
from ..core.mission.histories import output_unit, units_of
from ..core.models.atmosphere import build_atmosphere
from ..core.models.interfaces import AtmosphereModel, ControlDeflections

__all__ = ['RunData', 'load_runs']

#: Unit of a planner profile name suffix (the planner's ``profiles.npz`` names).
_SUFFIX_UNITS = (('_W_cm2', 'W/cm^2'), ('_m_s', 'm/s'), ('_rad', 'rad'), ('_kg', 'kg'),
                 ('_Pa', 'Pa'), ('_K', 'K'), ('_N', 'N'), ('_m', 'm'), ('_s', 's'))
_PLAN_SI = {'heat_rate': 'W/m^2', 'wall_temperature': 'K', 'lift_to_drag': '1',
            'max_lift_to_drag': '1', 'alpha_max_lift_to_drag': 'rad', 'phase': '1',
            'thrust': 'N', 't': 's'}
#: Units of the thrust controls (the other controls are deflections [rad]).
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
    loaded_scenario
        The run's loaded :class:`~aeroassist_ros.core.mission.scenarios.Scenario`, when the
        caller has it (a run made in this process): used as it is instead of being rebuilt
        from the name and the overrides (so a vehicle given as an object is the one reported).

    Raises
    ------
    AnalysisError
        When ``histories`` has no time axis ``t`` or its arrays disagree in length with it.

    """

    def __init__(self, histories: Mapping[str, np.ndarray],
                 summary: Mapping[str, Any] | None = None, scenario: str | None = None,
                 source: str | os.PathLike[str] | None = None,
                 overrides: list[str] | None = None,
                 read_warnings: Iterable[str] = (), loaded_scenario: Any = None) -> None:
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
        if loaded_scenario is not None:
            self._cache['scenario'] = loaded_scenario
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

    # -- reading ------------------------------------------------------------------------------

    @classmethod
    def load(cls, path: str | os.PathLike[str], prefer: str = 'histories') -> RunData:
        """
        Read a run directory, a bag (directory or ``.mcap``) or a ``histories.npz``.

        Parameters
        ----------
        path
            See :mod:`.loading`.
        prefer
            ``histories`` or ``bag``: what to read when a run directory holds both.

        Raises
        ------
        AnalysisError
            Nothing readable at ``path`` (the message lists what was looked for).

        """
        return cls.from_loaded(read_run(path, prefer))

    @classmethod
    def from_plan(cls, profiles: str | os.PathLike[str], summary: Mapping[str, Any] | None = None,
                  source: str | os.PathLike[str] | None = None) -> RunData:
        """Read a planner result alone (:func:`~.loading.read_plan`): ``plan/*``, no steps."""
        return cls.from_loaded(read_plan(profiles, summary, source))

    @classmethod
    def from_bag(cls, path: str | os.PathLike[str], summary: Mapping[str, Any] | None = None,
                 source: str | os.PathLike[str] | None = None) -> RunData:
        """
        Read a bag of the node graph (:func:`~.loading.read_bag`).

        Without a summary the run's summary is computed from the histories
        (:func:`aeroassist_ros.core.mission.summary.summarize`).
        """
        return cls.from_loaded(read_bag(path, summary, source))

    @classmethod
    def from_loaded(cls, loaded: LoadedRun) -> RunData:
        """Build the run of what :mod:`.loading` read (its summary computed when missing)."""
        run = cls(loaded.histories, loaded.summary, scenario=loaded.scenario,
                  source=loaded.source, overrides=loaded.overrides,
                  read_warnings=loaded.read_warnings)
        if loaded.summary_missing and len(run.t):
            run.summary = run._summary_from_histories(loaded.saturation)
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
            for suffix, unit in _SUFFIX_UNITS:   # a profiles.npz name: the unit it names
                if name.endswith(suffix):
                    return f'plan/{name}', unit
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

    @property
    def atmosphere(self) -> AtmosphereModel:
        """
        Return the atmosphere the run flew: its scenario's, else the default one (US76).

        The scenario's is built once when it is loaded (its ``atmosphere`` key); for an unknown
        scenario :func:`~aeroassist_ros.core.models.atmosphere.build_atmosphere` builds the
        default once per run.
        """
        if 'atmosphere' not in self._cache:
            scenario = self.scenario_config()
            self._cache['atmosphere'] = scenario.atmosphere if scenario is not None else \
                build_atmosphere()
        return self._cache['atmosphere']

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
        if final is not None and final.shape == (len(RIGID_BODY_STATES),):
            return float(final[RIGID_BODY_STATES.index('mass')])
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
            self._cache['heating'] = heating_along(
                self.vehicle, self.atmosphere, self.state('altitude').values,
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

    def lift_to_drag(self, source: str = 'auto') -> Series:
        """
        Aerodynamic efficiency L/D along the run (the paper's Fig. 5 "efficiency").

        Parameters
        ----------
        source
            ``model``: the vehicle's aerodynamic model (with the control deflections) at the
            recorded alpha, beta, Mach, Knudsen and the run's free-stream temperature
            (:func:`~.derived.model_lift_to_drag`); ``forces``: the aerodynamic force recovered
            from the recorded translational motion (:func:`~.derived.lift_to_drag_from_motion`,
            values at the step midpoints), an independent check of the model; ``auto``:
            recorded ``derived/lift_to_drag`` or ``state/lift_to_drag``, else ``model``, else
            the planner profile.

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
            surfaces = [self.control(n).values if self.has(f'control/{n}') else 0.0
                        for n in ('elevator', 'aileron', 'rudder')]
            self._cache['ld_model'] = model_lift_to_drag(
                self.vehicle.aerodynamics, self.state('angle_of_attack').values,
                self.state('mach').values, self.state('knudsen').values,
                freestream_temperature_K(self.atmosphere, self.state('altitude').values),
                self.state('sideslip').values, ControlDeflections(*surfaces))
        return Series('lift_to_drag', '1', self.t, self._cache['ld_model'])

    def _lift_to_drag_from_forces(self) -> Series:
        """
        L/D from the recorded rigid-body states ``state/x`` (and ``final_state``).

        On-off thrust without the pulse impulse excess cannot be separated from the aerodynamic
        force at the step scale: an AnalysisError says so.
        """
        if not self.has('state/x'):
            raise AnalysisError(f'run {self.scenario}: L/D from forces needs the internal '
                                'state history state/x')
        if self.thrust_mode == 'pulses' and not self.has('state/impulse_excess'):
            raise AnalysisError(f'run {self.scenario}: on-off thrust: L/D from forces needs the '
                                'pulse impulse excess (state/impulse_excess, recorded in bags); '
                                "use source='model'")
        states = np.asarray(self.histories['state/x'], dtype=float)
        t = self.t
        final = self.histories.get('final_state')
        if final is not None and final.shape == (len(RIGID_BODY_STATES),) and \
                'final_time' in self.histories:
            states = np.vstack([states, final])
            t = np.append(t, float(self.histories['final_time']))
        if states.shape[0] < 2:
            raise AnalysisError(f'run {self.scenario}: L/D from forces needs two states')
        t_mid, ratio = lift_to_drag_from_motion(
            t, states, self.control('thrust').values if self.has('control/thrust') else None,
            self.state('impulse_excess').values if self.has('state/impulse_excess') else None)
        return Series('lift_to_drag', '1', t_mid, ratio, key='state/x')

    def max_lift_to_drag(self, samples: int = 200) -> tuple[Series, Series]:
        """
        (L/D)max and the angle of attack where it occurs [rad], along the run.

        The planner's profiles when present (``plan/max_lift_to_drag``,
        ``plan/alpha_max_lift_to_drag``), else the vehicle's model at the recorded Mach,
        Knudsen and free-stream temperature at ``samples`` steps, interpolated
        (:func:`~.derived.max_lift_to_drag_along`).
        """
        if not self.has('state/mach') and self.has_plan_profile('max_lift_to_drag'):
            return (self.plan('max_lift_to_drag'), self.plan('alpha_max_lift_to_drag'))
        if 'ld_max' not in self._cache:
            if len(self.t) == 0:
                raise AnalysisError(f'run {self.scenario}: no samples')
            self._cache['ld_max'] = max_lift_to_drag_along(
                self.vehicle.aerodynamics, self.t, self.state('mach').values,
                self.state('knudsen').values,
                freestream_temperature_K(self.atmosphere, self.state('altitude').values),
                samples)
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


def load_runs(paths: Iterable[str | os.PathLike[str]]) -> list[RunData]:
    """Read every run at each path (:func:`~.loading.find_runs`) with :meth:`RunData.load`."""
    runs: list[RunData] = []
    for path in paths:
        runs.extend(RunData.load(p) for p in find_runs(path))
    return runs
