# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The package's Python API: objects in, results out, no ROS.

What the ``aeroassist`` command does, for a script or a notebook::

    from aeroassist_ros import api

    vehicle = api.load_vehicle('reference_spacecraft', heating={'emissivity': 0.9})
    plan = api.plan(10.0, vehicle=vehicle)
    plan.propellant_fraction, plan.impulses, plan.reintegration.lands_in_target
    plan.profile('altitude_m')              # a Series: name, unit, times [s], values

    run = api.run('case1', inverse={'duration_s': 50.0})
    run.summary['propellant_fraction'], run.histories['state/speed']
    run.save('out/case1').report()          # histories.npz, summary.json, report.md

    again = api.load_run('out/case1')       # a run directory or a bag: the same Run

    mc = api.campaign('case1', runs=20, out_dir='out/campaign_case1', seed=1, workers=2)
    mc.success_probability, mc.success_interval    # with its Wilson 95 % interval
    mc.percentiles['propellant_fraction'], mc.table['truth.density_scale']
    mc.figures()                            # histograms, fan, orbit errors: stem -> Figure

Changes are Python values, given as nested mappings or keyword sections (``inverse={'step_s':
0.05}``) or as dotted keys (``changes={'inverse.step_s': 0.05}``); they are validated by the
declarations of :mod:`aeroassist_ros.core.config.params`, exactly as ``--set`` is. Errors are the
command's: :class:`ConfigError` for a bad input (the command's exit code 2),
:class:`PlaneChangeUnreachable` and :class:`PlannerError` when no plan is found (exit 3),
:class:`InverseError` when a step of the inverse simulation fails, :class:`AnalysisError` for
a run or bag that cannot be read or drawn. ``aeroassist run --core-only``, ``aeroassist plan``
and ``aeroassist campaign`` are thin layers over :func:`run`, :func:`plan` and
:func:`campaign`.

Layer: above ``core``, ``bags`` and ``analysis``; it never imports ``ros`` (the node graph is
``aeroassist run`` without ``--core-only``), and importing it imports no ROS module.

Why one module: it is the one namespace a script imports (``from aeroassist_ros import api``)
and the one page of the manual's reference; every function is a thin layer over ``core`` and
``analysis`` and every result class (:class:`Plan`, :class:`Run`, :class:`Campaign`) only
accessors over files those layers write, sharing the same changes, errors and folders.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import dataclasses
import functools
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from .analysis.series import AnalysisError, Series
from .core.config.params import ConfigError, dotted_keys, format_assignments
from .core.inverse.base import InverseError
from .core.mission.campaign import CampaignConfig
from .core.mission.scenarios import list_scenarios, Scenario
from .core.models.vehicle import Vehicle
from .core.planner.problems.plane_change import (Impulse, PlaneChangeConfig, PlaneChangeResult,
                                                 PlaneChangeUnreachable, PROFILE_UNITS,
                                                 ReintegrationCheck, ThrustArc)
from .core.planner.solve import IterationReport, PlannerError

__all__ = ['AnalysisError', 'Campaign', 'CampaignConfig', 'ConfigError', 'DEFAULT_SCENARIO',
           'DEFAULT_VEHICLE', 'InverseError', 'IterationReport', 'Plan', 'PlaneChangeUnreachable',
           'PlannerError', 'Run', 'Scenario', 'Series', 'Vehicle', 'campaign', 'change_scenario',
           'change_vehicle', 'list_scenarios', 'load_campaign', 'load_plan', 'load_run',
           'load_scenario', 'load_vehicle', 'plan', 'planner_settings', 'run', 'sweep',
           'sweep_angles']

#: Scenario of :func:`run` without one (the main job, as ``aeroassist run``).
DEFAULT_SCENARIO = 'optimal_10deg'
#: Vehicle of :func:`load_vehicle` and :func:`plan` without one.
DEFAULT_VEHICLE = 'reference_spacecraft'

Changes = Mapping[str, Any] | None
Progress = Callable[[float, float], None] | None


# -- vehicles and scenarios -------------------------------------------------------------------

def load_vehicle(name: str | os.PathLike[str] = DEFAULT_VEHICLE, changes: Changes = None,
                 **sections: Any) -> Vehicle:
    """
    Load a vehicle file (a name in ``config/vehicles/`` or a YAML path) with changes.

    Parameters
    ----------
    name
        Vehicle name or path.
    changes
        Dotted keys or nested mappings of the vehicle file (``{'heating.emissivity': 0.9}``).
    **sections
        The same as keyword sections: ``heating={'emissivity': 0.9}``,
        ``mass={'dry_mass_kg': 9000.0}`` (keys and units as declared in
        :mod:`aeroassist_ros.core.models.vehicle_config`).

    Raises
    ------
    ConfigError
        Unknown vehicle or key, wrong type, out-of-range or inconsistent value (the message
        names the file, the key and the reason).

    """
    from .core.models.vehicle import load_vehicle as load
    return load(os.fspath(name), dotted_keys(changes, sections) or None)


def change_vehicle(vehicle: Vehicle, changes: Changes = None, **sections: Any) -> Vehicle:
    """Return a copy of ``vehicle`` with changes (as in :func:`load_vehicle`), revalidated."""
    from .core.models.vehicle import vehicle_from_config
    items = dotted_keys(changes, sections)
    return vehicle_from_config(vehicle.config.with_overrides(items)) if items else vehicle


def load_scenario(name: str | os.PathLike[str] = DEFAULT_SCENARIO, changes: Changes = None, *,
                  vehicle: Vehicle | str | None = None, **sections: Any) -> Scenario:
    """
    Load a scenario (a name of ``aeroassist scenarios`` or a YAML path) with changes.

    Parameters
    ----------
    name
        Scenario name or path.
    changes
        Dotted keys or nested mappings of the scenario file (``{'inverse.duration_s': 50.0}``);
        ``vehicle_overrides`` holds changes of the vehicle file (``{'vehicle_overrides':
        {'propulsion': {'pulse_width_s': 0.01}}}``), as ``aeroassist run --set``.
    vehicle
        The vehicle to fly: a name or path (the scenario key ``vehicle``, as ``--vehicle``), or a
        :class:`Vehicle` object (e.g. from :func:`load_vehicle`), used as it is.
    **sections
        Changes as keyword sections: ``inverse={'step_s': 0.05}``, ``atmosphere={'density_scale':
        1.05}``, ``planner={'delta_i_deg': 8.0}``.

    Raises
    ------
    ConfigError
        Unknown scenario or key, or an invalid value; the message names it (as the command's).

    """
    from .core.mission.scenarios import load_scenario as load
    items = dotted_keys(changes, sections)
    if isinstance(vehicle, (str, os.PathLike)):
        items = {'vehicle': os.fspath(vehicle), **items}
    scenario = load(os.fspath(name), items)
    if isinstance(vehicle, Vehicle):
        scenario = dataclasses.replace(scenario, vehicle=vehicle)
    return scenario


def change_scenario(scenario: Scenario, changes: Changes = None, **sections: Any) -> Scenario:
    """
    Return ``scenario`` loaded again with more changes (as in :func:`load_scenario`).

    The changes it was loaded with stay, the new ones go over them; a vehicle given as an object
    stays unless the changes name another (``vehicle`` or ``vehicle_overrides.*`` keys).
    """
    items = dotted_keys(changes, sections)
    if not items:
        return scenario
    changed = load_scenario(scenario.path, {**scenario.changes, **items})
    if any(key == 'vehicle' or key.startswith('vehicle_overrides.') for key in items):
        return changed
    return dataclasses.replace(changed, vehicle=scenario.vehicle)


def planner_settings(settings: PlaneChangeConfig | str | os.PathLike[str] | None = None,
                     changes: Changes = None, **sections: Any) -> PlaneChangeConfig:
    """
    Return the plane-change planner's settings with changes.

    ``settings``: a :class:`PlaneChangeConfig`, a YAML path, or None for
    ``config/planner/plane_change.yaml`` (what ``aeroassist plan`` and the optimal scenarios
    read). Changes: dotted keys or sections (``transcription={'intervals': 10}``).

    Raises
    ------
    ConfigError
        Unknown key or invalid value (named).

    """
    from .core.planner.problems.plane_change import load_plane_change_config
    items = dotted_keys(changes, sections)
    if isinstance(settings, PlaneChangeConfig):
        return settings.with_overrides(items) if items else settings
    return load_plane_change_config(None if settings is None else os.fspath(settings),
                                    items or None)


# -- plans --------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Plan:
    """
    A planned aeroassisted plane change: summary, profiles with units, impulses, arcs, check.

    Made by :func:`plan` (then :attr:`result` holds the planner's full
    :class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangeResult`) or read by
    :func:`load_plan` from a folder of ``aeroassist plan`` (``summary.json``, ``profiles.npz``;
    :attr:`result` is None).

    Attributes
    ----------
    summary
        What ``summary.json`` holds (``PlaneChangeResult.summary()`` plus the settings used,
        ``config``; SI unless the key names another unit).
    profiles
        The arrays of ``profiles.npz`` on the paper's time axis (``time_s``, 0 at the deorbit
        impulse); units in :attr:`units`.
    result
        The planner's result object, when planned in this process.
    source
        The folder it was saved to or read from, else None.

    """

    summary: dict[str, Any]
    profiles: dict[str, np.ndarray]
    result: PlaneChangeResult | None = None
    source: Path | None = None

    @property
    def delta_i_deg(self) -> float:
        """Target inclination change Delta i_f [deg]."""
        return float(self.summary['delta_i_target_deg'])

    @property
    def propellant_fraction(self) -> float:
        """Propellant of the whole manoeuvre over the initial mass, m_p / m_i [1]."""
        return float(self.summary['propellant_fraction'])

    @property
    def propulsive_fraction(self) -> float:
        """m_p / m_i of the best all-propulsive plane change to the same orbit [1]."""
        return float(self.summary['propulsive_comparison']['propellant_fraction'])

    @property
    def impulses(self) -> tuple[Impulse, ...]:
        """Return the deorbit and circularization impulses: time [s], local up/east/north [m/s]."""
        if self.result is not None:
            return self.result.impulses
        return tuple(Impulse(**{**item, 'up_east_north_m_s': tuple(item['up_east_north_m_s'])})
                     for item in self.summary['impulses'])

    @property
    def thrust_arcs(self) -> tuple[ThrustArc, ...]:
        """Return the burns of the atmospheric pass: start, end [s], mean and peak thrust [N]."""
        if self.result is not None:
            return self.result.thrust_arcs
        return tuple(ThrustArc(**item) for item in self.summary['thrust_arcs'])

    @property
    def reintegration(self) -> ReintegrationCheck | None:
        """Return the independent re-integration of the plan, or None when it was not run."""
        if self.result is not None:
            return self.result.reintegration
        check = self.summary.get('reintegration')
        if check is None:
            return None
        names = {f.name for f in dataclasses.fields(ReintegrationCheck)}
        values: dict[str, Any] = {k: (math.nan if v is None else v)
                                  for k, v in check.items() if k in names}
        return ReintegrationCheck(**values)

    @property
    def lands(self) -> bool:
        """Whether the re-integrated plan lands in the target orbit within the heating limits."""
        check = self.reintegration
        return bool(check is not None and check.lands_in_target and check.limits_respected)

    @property
    def units(self) -> dict[str, str]:
        """Return the unit (and meaning) of every profile (:data:`PROFILE_UNITS`)."""
        return {name: PROFILE_UNITS.get(name, '') for name in self.profiles}

    @functools.cached_property
    def data(self) -> Any:
        """Return the plan as a :class:`~aeroassist_ros.analysis.run_data.RunData` (``plan/*``)."""
        from .analysis.loading import plan_as_run
        from .analysis.run_data import RunData
        return RunData.from_loaded(plan_as_run(self.profiles, self.summary, self.source))

    def profile(self, name: str) -> Series:
        """
        Return one profile as a :class:`Series` (name, unit, times [s], values).

        ``name``: a key of :attr:`profiles` (``altitude_m``, ``heat_rate_W_cm2``) or the same
        without its unit (``altitude``, ``heat_rate``); the unit is the one the key names
        (convert with :meth:`Series.to`, e.g. ``.to('W/m^2')``).
        """
        return self.data.plan(name)

    def figures(self, style: Any = None) -> dict[str, Any]:
        """Draw the plan's figures, the paper's Fig. 5 among them: file stem -> Figure."""
        from .analysis.figures import DEFAULT_STYLE, figures_for_runs
        return figures_for_runs([self.data], style or DEFAULT_STYLE)

    def save(self, out_dir: str | os.PathLike[str]) -> Plan:
        """Write ``summary.json`` and ``profiles.npz`` into ``out_dir``; return it from there."""
        from .core.planner.problems.plane_change import write_plan
        write_plan(out_dir, self.summary, self.profiles)
        return dataclasses.replace(self, source=Path(out_dir))


def plan(delta_i_deg: float | None = None, *, vehicle: Vehicle | str = DEFAULT_VEHICLE,
         settings: PlaneChangeConfig | str | os.PathLike[str] | None = None,
         changes: Changes = None, check: bool = True,
         on_iteration: Callable[[str, IterationReport], Any] | None = None,
         **sections: Any) -> Plan:
    """
    Plan the minimum-propellant aeroassisted plane change (``aeroassist plan``).

    Parameters
    ----------
    delta_i_deg
        Target inclination change Delta i_f [deg]; None: the settings' ``delta_i_deg``.
    vehicle
        A :class:`Vehicle` or a vehicle name or path.
    settings, changes, **sections
        The planner settings and their changes (:func:`planner_settings`), e.g.
        ``transcription={'intervals': 10, 'degree': 5}``.
    check
        Re-integrate the plan with the independent propagator (and refine the mesh while it
        misses the target orbit); ``False`` is ``aeroassist plan --no-check``.
    on_iteration
        Called at every IPOPT iteration with the solve's name and its
        :class:`~aeroassist_ros.core.planner.solve.IterationReport` (iteration, objective,
        constraint violation); a true return value stops that solve.

    Raises
    ------
    ConfigError
        A bad setting, vehicle or angle (named).
    PlaneChangeUnreachable, PlannerError
        No feasible plan (the message says why, with IPOPT's status).

    """
    from .core.planner.problems.plane_change import PlaneChangePlanner
    config = planner_settings(settings, changes, **sections)
    if delta_i_deg is not None:
        config = config.with_overrides({'delta_i_deg': delta_i_deg}, source='delta_i_deg')
    if not isinstance(vehicle, Vehicle):
        vehicle = load_vehicle(vehicle)
    result = PlaneChangePlanner(config, vehicle).solve(config.delta_i_deg, validate=check,
                                                       on_iteration=on_iteration)
    return _plan_of(result, config)


def sweep_angles(delta_i_deg: Sequence[float]) -> list[float]:
    """
    Check the angles of a sweep [deg]: at least two, increasing; return them as floats.

    Raises
    ------
    ConfigError
        Saying so, with the angles given.

    """
    values = [float(v) for v in delta_i_deg]
    if len(values) < 2 or any(b <= a for a, b in zip(values, values[1:])):
        raise ConfigError(f'delta_i_deg: give at least two increasing angles, got {values}')
    return values


def sweep(delta_i_deg: Sequence[float], *, vehicle: Vehicle | str = DEFAULT_VEHICLE,
          settings: PlaneChangeConfig | str | os.PathLike[str] | None = None,
          changes: Changes = None, check: bool = True, **sections: Any) -> list[Plan]:
    """
    Plan a series of Delta i_f by continuation (``aeroassist plan --sweep``), one Plan each.

    The first angle is planned with the multi-start, each next one warm-started from the one
    before (a failed warm start is retried cold). ``delta_i_deg`` [deg]: at least two,
    increasing. The other arguments are those of :func:`plan`; ``check`` re-integrates every
    plan (no mesh refinement: the sweep's own continuation is the remedy it uses).

    Raises
    ------
    ConfigError
        Fewer than two angles, angles not increasing, or a bad setting or vehicle (named).
    PlaneChangeUnreachable, PlannerError
        At the first angle with no feasible plan.

    """
    from .core.planner.problems.plane_change import PlaneChangePlanner
    values = sweep_angles(delta_i_deg)
    config = planner_settings(settings, changes, **sections)
    if not isinstance(vehicle, Vehicle):
        vehicle = load_vehicle(vehicle)
    results = PlaneChangePlanner(config, vehicle).sweep(values, validate=check)
    return [_plan_of(result, config.with_overrides({'delta_i_deg': value}, source='delta_i_deg'))
            for result, value in zip(results, values)]


def load_plan(path: str | os.PathLike[str]) -> Plan:
    """
    Read a folder of ``aeroassist plan`` (``summary.json``, ``profiles.npz``) into a Plan.

    Raises
    ------
    AnalysisError
        No readable plan there (the message names what is missing).

    """
    folder = Path(path)
    try:
        summary = json.loads((folder / 'summary.json').read_text(encoding='utf-8'))
        with np.load(folder / 'profiles.npz', allow_pickle=False) as data:
            profiles = {k: np.asarray(data[k]) for k in data.files}
    except (OSError, ValueError) as error:
        raise AnalysisError(f'{folder}: not a plan folder (summary.json and profiles.npz): '
                            f'{error}') from None
    return Plan(summary, profiles, None, folder)


def _plan_of(result: PlaneChangeResult, config: PlaneChangeConfig) -> Plan:
    summary = {**result.summary(), 'config': config.to_mapping()}
    return Plan(summary, dict(result.profiles), result)


# -- runs ---------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Run:
    """
    One run of a scenario: histories, summary, and its figures and report on demand.

    Made by :func:`run` (through the core, the numbers of the node graph bit for bit) or read
    by :func:`load_run` from a run directory of ``aeroassist run`` or a bag.

    Attributes
    ----------
    summary
        What ``summary.json`` holds (propellant fraction, tracking errors, heating, ...).
    histories
        Named arrays (:mod:`aeroassist_ros.core.mission.histories`: ``t`` [s], ``state/*``,
        ``control/*``, ``desired/*``, ``plan/*`` ...); units in :attr:`units`.
    scenario
        The scenario run, or None when a read run's scenario is not known here.
    plan
        The plan of an optimal scenario run in this process, else None (a read run still has
        the planner's profiles under ``plan/`` in :attr:`histories`).
    source
        The folder it was saved to, or the run directory or bag it was read from.
    read_warnings
        What was met while reading (a truncated bag ...).

    """

    summary: dict[str, Any]
    histories: dict[str, np.ndarray]
    scenario: Scenario | None = None
    plan: Plan | None = None
    source: Path | None = None
    read_warnings: tuple[str, ...] = ()
    #: The RunData a read run was read into (reused by :attr:`data`, nothing rebuilt).
    read_data: Any = dataclasses.field(default=None, repr=False, compare=False)

    @property
    def propellant_fraction(self) -> float:
        """m_p / m_i of the run [1] (an optimal scenario's: the whole planned manoeuvre)."""
        return float(self.summary['propellant_fraction'])

    @property
    def tracking_errors(self) -> dict[str, float]:
        """Return the largest absolute tracking error of each imposed output over the run (SI)."""
        return dict(self.summary.get('max_tracking_error', {}))

    @property
    def units(self) -> dict[str, str]:
        """Return the unit of every key of :attr:`histories`."""
        return self.data.units

    @functools.cached_property
    def data(self) -> Any:
        """Return the run as an :class:`~aeroassist_ros.analysis.run_data.RunData`."""
        from .analysis.run_data import RunData
        if self.read_data is not None:
            return self.read_data
        return RunData(self.histories, self.summary, source=self.source,
                       read_warnings=self.read_warnings, loaded_scenario=self.scenario)

    def series(self, key: str) -> Series:
        """Return one history as a :class:`Series` (``state/speed``, ``control/thrust`` ...)."""
        return self.data.series(key)

    def figures(self, style: Any = None) -> dict[str, Any]:
        """Draw the run's figures: its scenario's paper figure, heating, tracking."""
        from .analysis.figures import DEFAULT_STYLE, figures_for_runs
        return figures_for_runs([self.data], style or DEFAULT_STYLE)

    def save(self, out_dir: str | os.PathLike[str]) -> Run:
        """
        Write ``histories.npz`` and ``summary.json`` into ``out_dir``; return the run from there.

        The files of ``aeroassist run --core-only --out DIR`` (``aeroassist analyze`` reads them).
        """
        from .core.mission.histories import write_histories
        from .core.mission.runner import write_summary
        out = Path(out_dir)
        write_histories(out / 'histories.npz', self.histories)
        write_summary(out / 'summary.json', self.summary)
        return dataclasses.replace(self, source=out, read_data=None)

    def report(self, out_dir: str | os.PathLike[str] | None = None,
               formats: Sequence[str] = ('png',)) -> Path:
        """
        Write ``report.md`` and its figures into ``out_dir`` (default: :attr:`source`).

        The report of ``aeroassist run``: the scenario, its parameters, the results beside the
        paper's, the tracking errors against their tolerances, the checks, the figures.

        Raises
        ------
        ValueError
            Neither ``out_dir`` nor :attr:`source` is known.
        AnalysisError
            A run that cannot be drawn.

        """
        from .analysis.report import write_report
        if out_dir is None and self.source is None:
            raise ValueError('Run.report: give out_dir (the run was not saved)')
        out = Path(out_dir) if out_dir is not None else self.source
        assert out is not None
        return write_report([self.data], out, formats, command=f'aeroassist analyze {out}')


def run(scenario: Scenario | str | os.PathLike[str] = DEFAULT_SCENARIO, changes: Changes = None,
        *, vehicle: Vehicle | str | None = None, progress: Progress = None,
        **sections: Any) -> Run:
    """
    Run a scenario through the core (``aeroassist run --core-only``): no ROS, no files.

    Parameters
    ----------
    scenario
        A :class:`Scenario` (:func:`load_scenario`) or a scenario name or path.
    changes, vehicle, **sections
        Changes of the scenario, as in :func:`load_scenario` (over those it was loaded with).
    progress
        Called as ``progress(t, duration)`` [s] during the inverse simulation.

    Returns
    -------
    Run
        Histories and summary; an optimal scenario's :attr:`Run.plan` too.

    Raises
    ------
    ConfigError
        A bad scenario or change (named).
    PlaneChangeUnreachable, PlannerError
        An optimal scenario without a feasible plan.
    InverseError
        A step of the inverse simulation failed (named with its time and residual).

    """
    from .core.mission.optimal import plan_for_scenario, run_optimal_scenario
    from .core.mission.runner import run_inverse_scenario
    if isinstance(scenario, Scenario):
        scenario = change_scenario(scenario, changes, **sections)
        if vehicle is not None:
            scenario = (dataclasses.replace(scenario, vehicle=vehicle)
                        if isinstance(vehicle, Vehicle)
                        else change_scenario(scenario, {'vehicle': os.fspath(vehicle)}))
    else:
        scenario = load_scenario(scenario, changes, vehicle=vehicle, **sections)
    planned = None
    if scenario.kind == 'optimal':
        result = plan_for_scenario(scenario)
        planned = _plan_of(result, scenario.config.planner)
        histories, summary = run_optimal_scenario(scenario, progress, plan=result)
    else:
        histories, summary = run_inverse_scenario(scenario, progress)
    summary['overrides'] = format_assignments(scenario.changes)
    return Run(summary, histories, scenario, planned)


def load_run(path: str | os.PathLike[str], prefer: str = 'histories') -> Run:
    """
    Read a run directory of ``aeroassist run``, a bag or a ``histories.npz`` into a Run.

    A bag's histories are those of the core run (the graph's are bit-identical); without a
    ``summary.json`` the summary is computed from them. ``prefer``: ``histories`` or ``bag``,
    what to read when a run directory holds both.

    Raises
    ------
    AnalysisError
        Nothing readable at ``path`` (the message lists what was looked for).

    """
    from .analysis.run_data import RunData
    data = RunData.load(path, prefer)
    scenario = data.scenario_config()
    return Run(data.summary, data.histories, scenario, None, data.source,
               tuple(data.read_warnings), data)


# -- campaigns ----------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Campaign:
    """
    A Monte Carlo campaign: its runs table, its statistics, and its figures on demand.

    Made by :func:`campaign` (which runs, or resumes, the campaign into its folder) or read by
    :func:`load_campaign` from a folder of ``aeroassist campaign``; both read the folder's
    files, so the two are equal for the same inputs.

    Attributes
    ----------
    settings
        What ``campaign_settings.json`` holds: ``campaign`` (the campaign file: scenario,
        fixed ``overrides``, ``dispersions`` each with its distribution and unit, ``seeded``
        keys, ``success`` criteria, ``timeout_s`` [s]) and the campaign ``seed``.
    records
        One record per run recorded in the folder, failed ones included, by index
        (:func:`~aeroassist_ros.core.mission.campaign.run_one`): ``index``, ``sampled`` (the
        dispersed values, each in its key's unit), ``status`` (``ok`` or ``failed``),
        ``reason`` (why it failed), ``outcome`` (final orbit errors [m, deg], eccentricity [1],
        propellant fraction m_p / m_i [1], peak heat rate [W/cm^2] and wall temperature [K],
        their margins, ``success``), ``wall_time_s`` [s], and ``fan`` (decimated time [s],
        altitude [m] and Delta i [rad], for the figures).
    statistics
        The statistics of ``campaign.json``
        (:func:`~aeroassist_ros.core.mission.campaign.campaign_statistics`): ``runs``,
        ``finished``, ``failed``, ``successes``, ``success_probability`` and its Wilson 95 %
        interval ``success_probability_95``, ``failures`` (reason by index), ``percentiles``
        (p5, p50, p95, min, max of every outcome figure over the finished runs, in the
        figure's unit), ``run_wall_time_s``.
    source
        The campaign folder.

    """

    settings: dict[str, Any]
    records: tuple[dict[str, Any], ...]
    statistics: dict[str, Any]
    source: Path

    @property
    def name(self) -> str:
        """Return the stem of the campaign's file, its name."""
        return str(self.settings['campaign']['name'])

    @property
    def scenario(self) -> str:
        """Return the scenario every run flies."""
        return str(self.settings['campaign']['scenario'])

    @property
    def seed(self) -> int:
        """Return the campaign's seed: run ``i`` draws from ``SeedSequence([seed, i])``."""
        return int(self.settings['seed'])

    @property
    def success_probability(self) -> float:
        """Successes over runs [1] (a failed run counts as unsuccessful); NaN without runs."""
        return float(self.statistics['success_probability'])

    @property
    def success_interval(self) -> tuple[float, float]:
        """Return the Wilson 95 % interval of the success probability [1]."""
        low, high = self.statistics['success_probability_95']
        return float(low), float(high)

    @property
    def percentiles(self) -> dict[str, dict[str, float]]:
        """Return p5, p50, p95, min and max of each outcome figure, in its unit (finished runs)."""
        return dict(self.statistics['percentiles'])

    @property
    def failures(self) -> dict[int, str]:
        """Return the reason each failed run failed, by run index."""
        return {int(index): reason for index, reason in self.statistics['failures'].items()}

    @functools.cached_property
    def table(self) -> dict[str, list[Any]]:
        """
        Return the table of runs, column by column: the columns of ``runs.csv``.

        ``index``, ``status``, every sampled key (in its unit), every outcome figure (SI
        unless the name says otherwise), ``wall_time_s`` [s], ``reason``; one value per run
        in index order, ``''`` where a run has none (a failed run's outcome).
        ``pandas.DataFrame(campaign.table)`` is the table as a data frame.
        """
        from .analysis.campaign import campaign_table
        header, rows = campaign_table(self.records)
        return {column: [row[k] for row in rows] for k, column in enumerate(header)}

    def figures(self, style: Any = None) -> dict[str, Any]:
        """
        Draw the campaign's figures: file stem -> Figure (those ``aeroassist campaign`` writes).

        ``campaign_histograms`` (propellant, peak wall temperature and heat rate against the
        limits, final radius errors), ``campaign_fan`` (altitude and Delta i of every run
        against time) and, for an optimal scenario, ``campaign_orbit_errors``.
        """
        from .analysis.campaign import campaign_figures, campaign_limits
        from .analysis.figures import DEFAULT_STYLE
        return campaign_figures(self.records, campaign_limits(self.settings),
                                style or DEFAULT_STYLE)

    def report(self, formats: Sequence[str] = ('png',), figures: bool = True) -> Path:
        """
        Write the folder's ``runs.csv``, ``campaign.json``, figures and ``report.md`` again.

        What ``aeroassist analyze DIR`` does for a campaign folder; returns ``report.md``.
        """
        from .analysis.campaign import write_campaign_results
        return write_campaign_results(self.source, formats, figures,
                                      command=f'aeroassist analyze {self.source}')


#: Called as ``progress(done, total, record)``: once when the runs start (``record`` None,
#: ``done`` the runs kept from an earlier start), then after every run with its record.
CampaignProgress = Callable[[int, int, dict[str, Any] | None], Any] | None


def _whole_number(name: str, value: Any, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ConfigError(f'{name}: expected a whole number, got {value!r}')
    if value < minimum:
        raise ConfigError(f'{name}: must be at least {minimum}, got {value}')
    return int(value)


def campaign(name: str | os.PathLike[str] | CampaignConfig, runs: int,
             out_dir: str | os.PathLike[str], *, seed: int = 0, workers: int | None = None,
             scheduler: str | None = None, progress: CampaignProgress = None,
             formats: Sequence[str] = ('png',), figures: bool = True,
             command: str | None = None) -> Campaign:
    """
    Run (or resume) a Monte Carlo campaign on Dask (``aeroassist campaign``); return its results.

    Each run flies the campaign's scenario through the core in a world drawn from its
    dispersions (:mod:`aeroassist_ros.core.mission.campaign`); then the folder's table,
    statistics, figures and report are written (:mod:`aeroassist_ros.analysis.campaign`).
    ``aeroassist campaign`` is a thin layer over this function.

    Parameters
    ----------
    name
        The campaign file: a name in ``config/campaigns/`` or a YAML path, or a loaded
        :class:`~aeroassist_ros.core.mission.campaign.CampaignConfig`.
    runs
        Number of runs, indices 0 .. runs - 1 (>= 1).
    out_dir
        The campaign folder (``--out``): ``runs/`` (one record per run, written as each run
        ends), ``runs.csv``, ``campaign.json``, ``figures/``, ``report.md``. Runs already
        recorded there by the same campaign and seed are kept and not run again.
    seed
        Campaign seed (>= 0): run ``i`` draws its values from ``SeedSequence([seed, i])``
        alone, whatever the workers.
    workers
        Single-threaded worker processes of a local cluster on 127.0.0.1 (>= 1; default 2).
    scheduler
        Address of an existing Dask scheduler instead (``tcp://host:8786``; e.g. one of
        ``dask-jobqueue`` on SLURM or PBS); not with ``workers``.
    progress
        Called as ``progress(done, total, record)`` [runs]: once before the runs start
        (``record`` None, ``done`` the runs kept in the folder), then as each run ends.
    formats, figures
        Figure file formats (``('png', 'svg')``); ``figures=False`` writes none.
    command
        The command line ``report.md`` names as its origin; None: the equivalent
        ``aeroassist campaign`` command (none for a ``CampaignConfig``).

    Returns
    -------
    Campaign
        The folder's runs and statistics (equal to :func:`load_campaign` of ``out_dir``).

    Raises
    ------
    ConfigError
        A bad argument, an unknown or invalid campaign file (a dispersed key its scenario does
        not have), an output folder that cannot be written, or a folder that holds a campaign
        with other settings; the message names it, as the command's (exit code 2).
    KeyboardInterrupt
        Interrupted: the finished runs stay in ``out_dir/runs`` (call again to finish).

    """
    from .analysis.campaign import write_campaign_results
    from .core.config.resources import writable_directory
    from .core.mission.campaign import load_campaign as load_file, read_runs, run_campaign
    runs = _whole_number('runs (--runs)', runs, 1)
    seed = _whole_number('seed (--seed)', seed, 0)
    if scheduler is not None and workers is not None:
        raise ConfigError('workers (--workers) and scheduler (--scheduler): give one of them, '
                          'a local cluster or an existing scheduler')
    if scheduler is not None and not str(scheduler).strip():
        raise ConfigError('scheduler (--scheduler): expected an address, got an empty one')
    workers = 2 if workers is None else _whole_number('workers (--workers)', workers, 1)
    formats = tuple(formats)
    unknown = [f for f in formats if f not in ('png', 'svg', 'pdf')]
    if unknown or (figures and not formats):
        raise ConfigError(f'formats (--formats): {list(formats)!r}: use png, svg and/or pdf')
    config = name if isinstance(name, CampaignConfig) else load_file(os.fspath(name))
    out = writable_directory(out_dir)
    if command is None:
        command = '' if isinstance(name, CampaignConfig) else (
            f'aeroassist campaign {os.fspath(name)} --runs {runs} --seed {seed} '
            + (f'--scheduler {scheduler}' if scheduler else f'--workers {workers}')
            + f' --out {os.fspath(out_dir)}')
    if progress is not None:
        progress(len([r for r in read_runs(out) if r['index'] < runs]), runs, None)
    run_campaign(config, runs, seed, out, workers=workers, scheduler=scheduler,
                 on_record=(None if progress is None else
                            lambda record, done, total: progress(done, total, record)))
    write_campaign_results(out, formats, figures, command=command)
    return load_campaign(out)


def load_campaign(path: str | os.PathLike[str]) -> Campaign:
    """
    Read a campaign folder (of ``aeroassist campaign`` or :func:`campaign`) into a Campaign.

    The statistics are computed from the run records found (the same as ``campaign.json``
    when the folder is complete).

    Raises
    ------
    AnalysisError
        ``path`` is not a campaign folder (it has no ``campaign_settings.json``).

    """
    from .analysis.campaign import is_campaign_dir
    from .core.mission.campaign import campaign_statistics, read_runs
    folder = Path(path)
    if not is_campaign_dir(folder):
        raise AnalysisError(f'{folder}: not a campaign folder (no campaign_settings.json)')
    settings = json.loads((folder / 'campaign_settings.json').read_text(encoding='utf-8'))
    records = tuple(read_runs(folder))
    return Campaign(settings, records, campaign_statistics(records), folder)
