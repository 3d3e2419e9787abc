# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The ``optimal`` scenarios: plan the plane change, then inverse-simulate its atmospheric pass.

The planner (:class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangePlanner`) gives
the
minimum-propellant c.g. trajectory on the whole timeline (deorbit impulse at t = 0, coast,
atmospheric pass, coast, circularization impulse). The inverse simulation then finds the
controls (delta_T or nu_T, delta_e, delta_a, delta_r) that make the full 6-DOF vehicle fly the
optimal alpha(t), sigma(t) and V(t) (the paper's redundant problem: three outputs, four
controls, J = delta_r^2 + delta_a^2 + beta^2 locally minimum), over the part of the pass where
the surfaces have authority: from the first to the last time the planned dynamic pressure
reaches ``window_dynamic_pressure_Pa`` (every thrust arc must lie inside, or the scenario is
refused). Outside that window the vehicle coasts in near vacuum, where aerodynamic surfaces
cannot move the attitude (a real vehicle would use its reaction-control system, which neither
the paper nor this package models).

With ``guidance.replan_period_s`` > 0 the pass is flown closed loop: re-planned from the
measured state at that period (:mod:`aeroassist_ros.core.mission.closed_loop`); the summary
then has a ``replan`` entry (every attempt: id, time, IPOPT status, iterations, solve time) and
the histories ``replan/`` keys (:func:`replan_histories`), and the open-loop circularization of
``exit_guidance`` is the flown plan's.

Histories (:mod:`aeroassist_ros.core.mission.histories`) are on the paper's time axis (``t`` is the
inverse-simulation time plus the window start) and also carry the plan: ``plan/<name>`` for
every planner profile (``plan/time_s``, ``plan/altitude_m``, ``plan/angle_of_attack_rad``,
``plan/lift_to_drag``, ``plan/max_lift_to_drag``, ``plan/alpha_max_lift_to_drag_rad``, ...).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import dataclasses
import math
import time
from typing import Any

import numpy as np

from .histories import from_inverse_run
from .model import build_model, surface_limits
from .scenarios import ScenarioHeader
from .summary import final_orbit, summarize
from .truth import world_of
from ..config.params import Config, ConfigError, param, same_as
from ..earth.frames import DEFAULT_EARTH, Earth
from ..inverse.config import AttitudeGains, ControlSelection, CostConfig, InverseConfig
from ..inverse.run import run_inverse
from ..planner.problems.plane_change import (GuidanceSettings, load_plane_change_config,
                                             PlaneChangeConfig, PlaneChangePlanner)

__all__ = ['OptimalInverseSettings', 'OptimalScenario', 'REPLAN_PROFILE_KEYS', 'closed_loop',
           'closed_loop_guidance', 'inverse_config_for_plan', 'exit_guidance', 'pass_problem',
           'pass_summary', 'plan_for_scenario', 'plan_profiles', 'replan_histories',
           'guidance_of', 'replan_summary_of', 'run_optimal_scenario', 'window_of']

#: Planner profile -> inverse-simulation output (SI on both sides).
_PROFILE_OUTPUTS = {'angle_of_attack_rad': 'angle_of_attack', 'bank_angle_rad': 'bank_angle',
                    'speed_m_s': 'speed'}


@dataclasses.dataclass(frozen=True)
class OptimalInverseSettings(Config):
    """
    How the optimal trajectory is inverse-simulated.

    The keys it shares with an inverse problem (``step_s``, ``integration_substeps``,
    ``controls``, ``cost``, ``attitude``, ``compile``) are the inverse problem's own
    declarations (:class:`~aeroassist_ros.core.inverse.config.InverseConfig`), under the same
    names; the outputs and the initial state come from the plan.
    """

    step_s: float = same_as(InverseConfig, 'step_s')
    integration_substeps: int = same_as(InverseConfig, 'integration_substeps')
    controls: ControlSelection = dataclasses.field(default_factory=ControlSelection)
    window_dynamic_pressure_Pa: float = param(
        100.0, unit='Pa', minimum=0.1,
        description='The pass is inverse-simulated where the planned dynamic pressure exceeds '
                    'this (the surfaces have authority: at 10 Pa the planned alpha changes '
                    'faster than the surfaces can turn the vehicle); widened to contain every '
                    'thrust arc')
    max_duration_s: float = param(
        0.0, unit='s', minimum=0.0, maximum=100_000.0,
        description='Inverse-simulate at most this long from the window start (0: the whole '
                    'window; a shorter pass is for tests and quick looks)')
    speed_bandwidth_rad_s: float = param(
        0.2, unit='rad/s', minimum=0.0, maximum=100.0,
        description='Error-dynamics bandwidth of the speed output V_opt')
    attitude: AttitudeGains = dataclasses.field(default_factory=AttitudeGains)
    cost: CostConfig = dataclasses.field(default_factory=CostConfig)
    compile: bool = same_as(InverseConfig, 'compile')  # noqa: A003 (the key users set)


@dataclasses.dataclass(frozen=True)
class OptimalScenario(ScenarioHeader):
    """An optimal plane change: the planner's settings and the inverse simulation's."""

    KIND = 'optimal scenario'

    kind: str = param('optimal', unit='', choices=('optimal',), description='Scenario kind')
    planner: PlaneChangeConfig = dataclasses.field(default_factory=PlaneChangeConfig)
    inverse: OptimalInverseSettings = dataclasses.field(default_factory=OptimalInverseSettings)
    guidance: GuidanceSettings = dataclasses.field(default_factory=GuidanceSettings)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any] | None, source: str = '',
                     _path: str = '') -> OptimalScenario:
        """
        Build from a scenario mapping, its ``planner`` section over the planner settings file.

        The planner's settings come from one place, ``config/planner/plane_change.yaml``
        (:func:`~aeroassist_ros.core.planner.problems.plane_change.load_plane_change_config`,
        also read by ``aeroassist plan``); the scenario's ``planner:`` keys override them.
        """
        data = dict(mapping or {})
        base = load_plane_change_config().to_mapping()
        data['planner'] = _merged(base, data.get('planner') or {})
        return super().from_mapping(data, source, _path)


def _merged(base: Mapping[str, Any], top: Mapping[str, Any]) -> dict[str, Any]:
    """Nested mapping ``base`` with the values of ``top`` over it (sections merged key by key)."""
    out = dict(base)
    for key, value in top.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = _merged(out[key], value)
        else:
            out[key] = value
    return out


def window_of(profiles: dict[str, np.ndarray], threshold_Pa: float,
              minimum_Pa: float = 10.0) -> tuple[float, float]:
    """
    Return the inverse-simulation window: where the planned dynamic pressure is high enough.

    From the first to the last time the dynamic pressure reaches ``threshold_Pa``, widened to
    contain every thrust arc (the surfaces must orient the thrust); the dynamic pressure at
    the window's ends must still reach ``minimum_Pa``.

    Raises
    ------
    ConfigError
        When the dynamic pressure never reaches the threshold, or a thrust arc reaches into
        air thinner than ``minimum_Pa`` (the surfaces could not orient the thrust there).

    """
    t = profiles['time_s']
    pressure = profiles['dynamic_pressure_Pa']
    above = np.flatnonzero(pressure >= threshold_Pa)
    if above.size == 0:
        raise ConfigError(f'inverse.window_dynamic_pressure_Pa: the planned dynamic pressure '
                          f'never reaches {threshold_Pa:g} Pa (peak '
                          f'{float(np.max(pressure)):.3g} Pa)')
    first, last = int(above[0]), int(above[-1])
    thrusting = np.flatnonzero(profiles['thrust_N'] > 1.0)
    if thrusting.size:
        first, last = min(first, int(thrusting[0])), max(last, int(thrusting[-1]))
    for index in (first, last):
        if pressure[index] < minimum_Pa:
            raise ConfigError(f'inverse.window_dynamic_pressure_Pa: the plan thrusts at '
                              f'{t[index]:.1f} s where the dynamic pressure is only '
                              f'{pressure[index]:.3g} Pa (< {minimum_Pa:g} Pa): the surfaces '
                              'cannot orient the thrust there')
    return float(t[first]), float(t[last])


def plan_profiles(profiles: dict[str, np.ndarray], start_s: float,
                  end_s: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Return samples of alpha_opt, sigma_opt, V_opt on the window's time axis (0 at start)."""
    t = profiles['time_s']
    keep = (t >= start_s - 60.0) & (t <= end_s + 60.0) & (profiles['phase'] == 1)
    _, unique = np.unique(t[keep], return_index=True)
    times = t[keep][unique] - start_s
    out = {}
    for key, output in _PROFILE_OUTPUTS.items():
        values = profiles[key][keep][unique]
        if output == 'bank_angle':
            values = np.unwrap(values)
        out[output] = (times, values)
    return out


def inverse_config_for_plan(settings: OptimalInverseSettings, profiles: dict[str, np.ndarray],
                            start_s: float, end_s: float) -> InverseConfig:
    """Return the paper's redundant inverse problem for the window [start_s, end_s] of a plan."""
    t = profiles['time_s']

    def at(key: str) -> float:
        return float(np.interp(start_s, t, profiles[key]))
    initial = {'altitude_m': at('altitude_m'), 'speed_m_s': at('speed_m_s'),
               'latitude_deg': math.degrees(at('latitude_rad')),
               'longitude_deg': math.degrees(at('longitude_rad')),
               'heading_deg': math.degrees(at('heading_rad')),
               'flight_path_angle_deg': math.degrees(at('flight_path_angle_rad')),
               'mass_kg': at('mass_kg')}
    outputs: dict[str, dict[str, Any]] = {name: {'law': 'profile'}
                                          for name in _PROFILE_OUTPUTS.values()}
    outputs['speed']['bandwidth_rad_s'] = settings.speed_bandwidth_rad_s
    steps = max(1, int(math.floor((end_s - start_s) / settings.step_s)))
    if settings.max_duration_s > 0.0:
        steps = max(1, min(steps, int(math.floor(settings.max_duration_s / settings.step_s))))
    return InverseConfig.from_mapping({
        'duration_s': steps * settings.step_s, 'step_s': settings.step_s,
        'integration_substeps': settings.integration_substeps, 'initial': initial,
        'outputs': outputs, 'controls': settings.controls.to_mapping(),
        'cost': settings.cost.to_mapping(), 'attitude': settings.attitude.to_mapping(),
        'compile': settings.compile}, source='optimal scenario')


def pass_problem(settings: OptimalInverseSettings, profiles: dict[str, np.ndarray]
                 ) -> tuple[InverseConfig, dict[str, tuple[np.ndarray, np.ndarray]], float]:
    """
    Return the inverse problem of a plan's atmospheric pass: (config, profile samples, start_s).

    The window (:func:`window_of`), the paper's redundant problem on it
    (:func:`inverse_config_for_plan`) and the samples of alpha_opt, sigma_opt, V_opt on its time
    axis (:func:`plan_profiles`); ``start_s`` [s] is the window start on the plan's time axis.
    Shared by the core-only run and the graph's nodes, so both run the same problem.
    """
    start, end = window_of(profiles, settings.window_dynamic_pressure_Pa)
    config = inverse_config_for_plan(settings, profiles, start, end)
    return config, plan_profiles(profiles, start, end), start


def pass_summary(inner: dict[str, Any], start_s: float, duration_s: float,
                 window_dynamic_pressure_Pa: float, final_state: np.ndarray,
                 earth: Earth = DEFAULT_EARTH) -> dict[str, Any]:
    """
    Summarize the inverse-simulated pass: the ``inverse`` part of an optimal run's summary.

    ``inner`` is the pass's own summary (:func:`aeroassist_ros.core.mission.summary.summarize`),
    the
    window starts at ``start_s`` [s] on the plan's time axis and lasts ``duration_s`` [s];
    ``final_state`` is the 6-DOF state at its end (its orbit is the exit orbit). Shared by the
    core-only run and the node graph, so both summaries have the same keys.
    """
    return {
        'window_s': [start_s, start_s + duration_s],
        'window_dynamic_pressure_Pa': window_dynamic_pressure_Pa,
        'propellant_kg': inner['propellant_kg'],
        'control_extremes': inner['control_extremes'],
        'chattering_index': inner['chattering_index'],
        'saturated_steps': inner['saturated_steps'],
        'cost_integral': inner.get('cost_integral', 0.0),
        'max_heat_rate_W_cm2': inner['max_heat_rate_W_cm2'],
        'max_wall_temperature_K': inner['max_wall_temperature_K'],
        'exit_orbit': final_orbit(final_state, earth),
    }


def exit_guidance(scenario: Any, final_state: np.ndarray, final_time_s: float,
                  planned_impulse_up_east_north_m_s: Sequence[float],
                  problem: Any = None, truth_model: Any = None) -> dict[str, Any]:
    """
    Return the orbits the 6-DOF ends in after its pass: circularized open loop and re-planned.

    The ``exit_guidance`` part of an optimal run's summary (shared by the core-only run and
    the node graph): from the 6-DOF state at the end of the inverse-simulated window
    (``final_state``, 14 rigid-body states, at ``final_time_s`` on the plan's axis), the orbit
    after the planned circularization impulse applied at the apoapsis reached (``open_loop``)
    and after the circularization re-planned from that state (``re_planned``, two impulses:
    :mod:`~aeroassist_ros.core.planner.problems.plane_change.exit_guidance`), each with its
    whole-manoeuvre propellant fraction ``propellant_fraction`` (1 - final mass / initial
    mass), or ``{'error': why}`` when the exit state reaches no apoapsis (a pass cut short by
    ``inverse.max_duration_s``). The impulses burn at the truth's exhaust velocity. ``problem``
    is the planner's
    problem and ``truth_model`` the 6-DOF's equations (each built from the scenario when
    None).
    """
    from ..planner.problems.plane_change.exit_guidance import (
        open_loop_circularization, replan_circularization)
    from ..planner.problems.plane_change.problem import plane_change_problem
    from ..planner.solve import PlannerError
    from ..dynamics.rigid_body import point_mass_state_from_rigid_body
    config: OptimalScenario = scenario.config
    if problem is None:
        problem = plane_change_problem(config.planner, scenario.vehicle, scenario.atmosphere)
    if truth_model is None:
        truth_model, _ = world_of(scenario, build_model(scenario.vehicle, scenario.atmosphere))
    exhaust = truth_model.propulsion.exhaust_velocity_m_s
    x_exit = point_mass_state_from_rigid_body(np.asarray(final_state, dtype=float),
                                              problem.earth)
    up, east, north = (float(c) for c in planned_impulse_up_east_north_m_s)
    impulse = (up, east, north)
    delta_i = config.planner.delta_i_deg
    out: dict[str, Any] = {}
    for key, fly in (
            ('open_loop', lambda: open_loop_circularization(problem, impulse, x_exit,
                                                            final_time_s, delta_i, exhaust)),
            ('re_planned', lambda: replan_circularization(problem, x_exit, final_time_s,
                                                          delta_i, exhaust))):
        try:
            orbit = fly()
        except PlannerError as error:  # e.g. a pass cut short (inverse.max_duration_s)
            out[key] = {'error': str(error)}
            continue
        entry = orbit.as_dict()
        entry['propellant_fraction'] = 1.0 - orbit.final_mass_kg / problem.initial_mass_kg
        out[key] = entry
    return out


def plan_for_scenario(scenario: Any) -> Any:
    """
    Plan an optimal scenario's plane change: its planner settings, vehicle and atmosphere.

    Returns the :class:`~aeroassist_ros.core.planner.problems.plane_change.PlaneChangeResult`
    of ``planner.delta_i_deg``, re-integrated (the first half of :func:`run_optimal_scenario`).
    """
    config: OptimalScenario = scenario.config
    planner = PlaneChangePlanner(config.planner, scenario.vehicle, scenario.atmosphere)
    return planner.solve(config.planner.delta_i_deg)


def guidance_of(scenario: Any) -> GuidanceSettings | None:
    """
    Return a scenario's closed-loop guidance settings, or None when its pass is open loop.

    None for a scenario without ``guidance`` keys (not an optimal one) and for
    ``guidance.replan_period_s`` = 0 (what the three nodes ask).
    """
    settings = getattr(scenario.config, 'guidance', None)
    return settings if settings is not None and settings.enabled else None


def closed_loop(scenario: Any, plan: Any, profiles: dict[str, tuple[np.ndarray, np.ndarray]],
                start_s: float, inverse_config: InverseConfig) -> tuple[Any, Any]:
    """
    Return the closed-loop guidance of an optimal pass: (ClosedLoopGuidance, ClosedLoopPlanner).

    The schedule and the law flown start from the plan's window problem (``profiles``, the
    window start ``start_s`` on the plan's axis, ``inverse_config``); the re-planner is built
    on the plan's problem and the scenario's planner mesh (graph ``guidance.replan_symbolic``)
    (:mod:`aeroassist_ros.core.mission.closed_loop`). Shared by the core-only run and the
    trajectory_planner node.
    """
    from .closed_loop import ClosedLoopPlanner
    from ..planner.problems.plane_change import plane_change_transcription
    config: OptimalScenario = scenario.config
    guidance = closed_loop_guidance(config.guidance, plan.profiles, profiles, start_s,
                                    inverse_config)
    transcription = config.planner.transcription.with_overrides(
        {'symbolic': config.guidance.replan_symbolic})
    planner = ClosedLoopPlanner(plan, plane_change_transcription(transcription),
                                config.guidance, start_s)
    return guidance, planner


def closed_loop_guidance(settings: GuidanceSettings, plan_profiles: dict[str, np.ndarray],
                         profiles: dict[str, tuple[np.ndarray, np.ndarray]], start_s: float,
                         inverse_config: InverseConfig) -> Any:
    """
    Return the :class:`~.closed_loop.ClosedLoopGuidance` of a pass (the schedule, the law).

    ``plan_profiles`` are the open-loop plan's profiles, ``profiles`` its law samples on the
    window (:func:`pass_problem`); the inverse_simulation node builds it too.
    """
    from .closed_loop import ClosedLoopGuidance, exit_time_of
    steps = int(round(inverse_config.duration_s / inverse_config.step_s))
    return ClosedLoopGuidance(settings, profiles, exit_time_of(plan_profiles, start_s),
                              inverse_config.step_s, steps)


def replan_histories(records: Sequence[Mapping[str, Any]], plans: Mapping[int, Any],
                     start_s: float) -> dict[str, np.ndarray]:
    """
    Return the ``replan/`` histories of a closed-loop pass (empty when nothing was re-planned).

    ``records`` are the attempts (:meth:`~.closed_loop.ReplanRecord.as_dict`), ``plans`` the
    accepted re-plans' profiles by plan id. ``replan/record/<field>``: one value per attempt
    (``plan_id``, ``time_s`` on the plan's axis, ``accepted`` 1 or 0, ``iterations``,
    ``density_scale`` and ``lift_scale`` the estimates it was solved with);
    ``replan/<profile>``: the samples of every accepted re-plan, one after the other, with its
    id in ``replan/plan_id`` (the profiles :data:`REPLAN_PROFILE_KEYS`).
    """
    if not records:
        return {}
    out = {'replan/record/plan_id': np.array([r['plan_id'] for r in records], dtype=float),
           'replan/record/time_s': np.array([r['time_s'] + start_s for r in records]),
           'replan/record/accepted': np.array([float(r['accepted']) for r in records]),
           'replan/record/iterations': np.array([r['iterations'] for r in records],
                                                dtype=float),
           # A record of a planner that predates an estimate has none: 1, the model's.
           'replan/record/density_scale': np.array([r.get('density_scale', 1.0)
                                                    for r in records], dtype=float),
           'replan/record/lift_scale': np.array([r.get('lift_scale', 1.0) for r in records],
                                                dtype=float)}
    ids = sorted(plans)
    if ids:
        lengths = [np.asarray(plans[i]['time_s']).size for i in ids]
        out['replan/plan_id'] = np.repeat(np.array(ids, dtype=float), lengths)
        for key in REPLAN_PROFILE_KEYS:
            out[f'replan/{key}'] = np.concatenate([np.asarray(plans[i][key], dtype=float)
                                                   for i in ids])
    return out


#: The profiles of each accepted re-plan kept in the histories (``replan/<key>``).
REPLAN_PROFILE_KEYS = ('time_s', 'altitude_m', 'speed_m_s', 'angle_of_attack_rad',
                       'bank_angle_rad', 'thrust_N', 'inclination_change_rad',
                       'wall_temperature_K')


def run_optimal_scenario(scenario: Any, progress: Callable[[float, float], None] | None = None,
                         plan: Any = None) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """
    Plan (unless ``plan`` is given), inverse-simulate the pass; return (histories, summary).

    The summary is the planner's (``propellant_fraction`` of the whole maneuver, impulses,
    thrust arcs, heating, ``final_orbit`` of the planner's re-integration, the propulsive
    comparison) with the inverse simulation's figures under ``inverse`` (window, tracking
    errors, propellant of the pass in the 6-DOF, control extremes, chattering, cost) and the
    orbit the 6-DOF leaves the window on (``inverse.exit_orbit``).
    """
    started = time.perf_counter()
    config: OptimalScenario = scenario.config
    if plan is None:
        plan = plan_for_scenario(scenario)
    inverse_config, profiles, start = pass_problem(config.inverse, plan.profiles)
    model = build_model(scenario.vehicle, scenario.atmosphere)
    limits, rates = surface_limits(scenario.vehicle)
    truth_model, truth_state = world_of(scenario, model)
    hook: Callable[[int, float, np.ndarray], Any] | None = None
    if config.guidance.enabled:
        guidance, replanner = closed_loop(scenario, plan, profiles, start, inverse_config)

        def replan_step(k: int, t: float, x: np.ndarray) -> Any:
            replanner.observe(guidance, k, x)
            if not guidance.check(k):
                return None
            record, _ = replanner.replan(guidance, k, x)
            return guidance.laws if record.accepted else None
        hook = replan_step
    run = run_inverse(inverse_config, model, limits, rates, progress, profiles,
                      truth_model=truth_model, truth_initial_state=truth_state,
                      guidance=hook)
    histories = from_inverse_run(run, truth_model, scenario.vehicle)
    histories['t'] = histories['t'] + start
    histories['final_time'] = histories['final_time'] + start
    for key, values in plan.profiles.items():
        histories[f'plan/{key}'] = np.asarray(values)
    impulse = plan.impulses[1].up_east_north_m_s
    replan_summary = None
    if config.guidance.enabled:
        plans = {i: p.profiles for i, p in replanner.plans.items()}
        histories.update(replan_histories([r.as_dict() for r in guidance.records], plans,
                                          start))
        impulse = replanner.flown_impulse(guidance, impulse)
        replan_summary = replan_summary_of(guidance, impulse, replanner.replanner.build_time_s)
    inner = summarize(histories, scenario.name, wall_time_s=0.0, vehicle=scenario.vehicle,
                      saturation=run.saturation, step_s=inverse_config.step_s)
    summary = plan.summary()
    summary.update({
        'scenario': scenario.name, 'mode': 'core-only', 'kind': 'optimal',
        'description': config.description,
        'max_tracking_error': inner['max_tracking_error'],
        'steps': inner['steps'], 'sim_time_s': float(histories['final_time']),
        'wall_time_s': time.perf_counter() - started,
        'engine_time_s': run.engine_time_s,
        'engine_steps_per_s': len(run.t) / run.engine_time_s if run.engine_time_s else 0.0,
        'paper': config.paper.as_summary(),
        'inverse': pass_summary(inner, start, inverse_config.duration_s,
                                config.inverse.window_dynamic_pressure_Pa,
                                histories['final_state'], model.earth),
        'exit_guidance': exit_guidance(scenario, histories['final_state'],
                                       float(histories['final_time']),
                                       impulse, plan.problem, truth_model),
    })
    if replan_summary is not None:
        summary['replan'] = replan_summary
    return histories, summary


def replan_summary_of(guidance: Any, impulse: Sequence[float], build_time_s: float
                      ) -> dict[str, Any]:
    """
    Return the ``replan`` part of a closed-loop run's summary.

    The schedule's record (:meth:`~.closed_loop.ClosedLoopGuidance.summary`) with the flown
    plan's circularization impulse (``exit_guidance.open_loop`` applies it) and the wall time
    of building the re-plan program [s].
    """
    out = guidance.summary()
    out['flown_impulse_up_east_north_m_s'] = [float(c) for c in impulse]
    out['build_time_s'] = build_time_s
    return out
