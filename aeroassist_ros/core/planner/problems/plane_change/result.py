# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The optimal plane change on the paper's time axis, its independent check and its summary.

:func:`assemble_result` turns a solved atmospheric pass (:mod:`.plane_change`) into the whole
timeline, t = 0 at the deorbit impulse:

``[0, t_EI]`` coast (closed-form Kepler time; sampled by propagating the point-mass equations
in vacuum), ``[t_EI, t_EI + t_f]`` the atmospheric pass (the collocation solution; its
longitude shifted by the coast's), ``[t_EI + t_f, t_c]`` coast to the apoapsis, and the
circularization impulse at ``t_c``.

:func:`reintegrate` is the validation: the optimal alpha(t), sigma(t), T(t) (piecewise linear,
exactly as in the program) and the two impulses, flown open loop by the independent
propagator (:func:`~aeroassist_ros.core.dynamics.propagation.propagate`, scipy DOP853) with the
atmosphere on over the **whole** timeline (also above the interface, where the plan neglects
it): the deorbit impulse at t = 0, the pass started by the interface-crossing event, a coast
to the apoapsis event, the circularization impulse applied there in the local up/east/north
axes it was planned in. It reports the final orbit (semi-major axis, eccentricity,
inclination) and the heat rate and wall temperature sampled every
``check_step_s`` seconds of the re-integrated pass (not only at the collocation points).

Profile file (``profiles.npz``, written by :meth:`PlaneChangeResult.write`): one array per
name, all sampled at ``time_s`` [s] on the paper's axis; SI units and radians unless the name
says otherwise. See :data:`PROFILE_UNITS`.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from .guess import max_lift_to_drag
from .problem import aero_forces, PlaneChangeProblem
from ..propulsive import propulsive_plane_change, PropulsiveComparison
from ...solution import OcpSolution
from ....dynamics.point_mass import POINT_MASS_STATES, PointMassModel
from ....dynamics.propagation import propagate, PropagatorConfig
from ....earth.kepler import local_axes, relative_state, state_to_inertial
from ....earth.orbits import orbital_elements


#: Point-mass states (C8) at the head of the program's state vector (the attitude follows).
_FLIGHT = len(POINT_MASS_STATES)

__all__ = ['Impulse', 'PlaneChangeResult', 'PROFILE_UNITS', 'ReintegrationCheck', 'ThrustArc',
           'assemble_result', 'merge_times', 'pass_outputs', 'reintegrate', 'write_plan']

#: Names and units of the arrays of ``profiles.npz``.
PROFILE_UNITS: dict[str, str] = {
    'time_s': 's (0 at the deorbit impulse)',
    'phase': '0 coast down, 1 atmospheric pass, 2 coast up, 3 after circularization',
    'altitude_m': 'm', 'speed_m_s': 'm/s (Earth-relative V)',
    'flight_path_angle_rad': 'rad', 'heading_rad': 'rad (from East toward North)',
    'latitude_rad': 'rad (N)', 'longitude_rad': 'rad (E, Earth-fixed)', 'mass_kg': 'kg',
    'angle_of_attack_rad': 'rad', 'bank_angle_rad': 'rad (positive right wing down)',
    'thrust_N': 'N', 'inclination_change_rad': 'rad (inertial orbit plane)',
    'inclination_change_relative_rad': 'rad (plane of r and the Earth-relative velocity)',
    'heat_rate_W_cm2': 'W/cm^2', 'wall_temperature_K': 'K', 'lift_to_drag': '1 (C_L/C_D)',
    'max_lift_to_drag': '1 ((C_L/C_D)max at the local M, Kn; NaN in the coasts)',
    'alpha_max_lift_to_drag_rad': 'rad (alpha at (C_L/C_D)max; NaN in the coasts)',
    'mach': '1', 'knudsen': '1', 'dynamic_pressure_Pa': 'Pa',
}


@dataclasses.dataclass(frozen=True)
class Impulse:
    """An impulsive burn: time [s], components in local up/east/north axes [m/s], propellant."""

    name: str
    time_s: float
    up_east_north_m_s: tuple[float, float, float]
    magnitude_m_s: float
    propellant_kg: float


@dataclasses.dataclass(frozen=True)
class ThrustArc:
    """A continuous burn of the pass (thrust above the threshold): times, mean thrust."""

    start_s: float
    end_s: float
    mean_thrust_N: float
    peak_thrust_N: float
    propellant_kg: float


@dataclasses.dataclass(frozen=True)
class ReintegrationCheck:
    """Open-loop re-integration of the plan by the independent propagator (module doc)."""

    semi_major_axis_m: float
    eccentricity: float
    inclination_deg: float
    radius_error_m: float
    inclination_error_deg: float
    periapsis_radius_m: float
    apoapsis_radius_m: float
    entry_time_s: float
    circularization_time_s: float
    final_mass_kg: float
    max_heat_rate_W_cm2: float
    max_wall_temperature_K: float
    heat_rate_limit_W_cm2: float
    wall_temperature_limit_K: float
    radius_tolerance_m: float
    eccentricity_tolerance: float
    inclination_tolerance_deg: float
    samples: int
    #: Empty when the flight reached the circularization; else why it did not (e.g. the
    #: open-loop pass diverged into the ground), and the orbit values are NaN.
    message: str = ''

    @property
    def lands_in_target(self) -> bool:
        """Radius, eccentricity and inclination within the tolerances."""
        return (not self.message and abs(self.radius_error_m) <= self.radius_tolerance_m
                and self.eccentricity <= self.eccentricity_tolerance
                and abs(self.inclination_error_deg) <= self.inclination_tolerance_deg)

    @property
    def limits_respected(self) -> bool:
        """Heat rate and wall temperature at or below their limits at every sample."""
        return (not self.message and self.max_heat_rate_W_cm2 <= self.heat_rate_limit_W_cm2
                and self.max_wall_temperature_K <= self.wall_temperature_limit_K)

    def as_dict(self) -> dict[str, Any]:
        """Plain-Python form for JSON."""
        out = dataclasses.asdict(self)
        out['lands_in_target'] = self.lands_in_target
        out['limits_respected'] = self.limits_respected
        return out


@dataclasses.dataclass
class PlaneChangeResult:
    """
    A solved aeroassisted plane change: the whole timeline, the check and the comparison.

    Attributes
    ----------
    delta_i_deg
        Target inclination change.
    solution
        The optimal-control solution of the atmospheric pass (phase time from 0).
    propellant_fraction
        m_p / m_i of the plan (impulses by the rocket equation plus the burn).
    propellant_fraction_unregularized
        The same after re-solving with the thrust regularisation switched off (equal to
        ``propellant_fraction`` when no regularisation was used; None if that solve failed).
    attempts
        Multi-start record: label -> objective (or the IPOPT status of a failed start).
    profiles
        Named arrays on the paper's time axis (:data:`PROFILE_UNITS`).
    reintegration
        The independent check, or None when it was not run.

    """

    delta_i_deg: float
    problem: PlaneChangeProblem
    solution: OcpSolution
    constants: dict[str, float]
    entry_time_s: float
    exit_time_s: float
    circularization_time_s: float
    impulses: tuple[Impulse, Impulse]
    thrust_arcs: tuple[ThrustArc, ...]
    propellant_fraction: float
    propellant_fraction_unregularized: float | None
    profiles: dict[str, np.ndarray]
    propulsive: PropulsiveComparison
    attempts: dict[str, Any]
    best_start: str
    solve_time_s: float
    build_time_s: float
    wall_time_s: float
    reintegration: ReintegrationCheck | None = None
    #: Wall time until the plan was solved (before profiles and the check) [s].
    planning_time_s: float = 0.0
    #: Wall time per stage of :meth:`~.plane_change.PlaneChangePlanner.solve` [s].
    timings: dict[str, float] = dataclasses.field(default_factory=dict)
    #: IPOPT iterations per solve of the planning call (starts, final mesh, refinements).
    iterations: dict[str, int] = dataclasses.field(default_factory=dict)
    #: Mesh intervals of the final solve, and the meshes that were refined because their
    #: re-integration missed the target orbit or a heating limit (intervals, misses).
    intervals: int = 0
    mesh_refinements: list[dict[str, Any]] = dataclasses.field(default_factory=list)

    @property
    def final_mass_kg(self) -> float:
        """Mass after the circularization impulse [kg]."""
        return self.problem.initial_mass_kg * (1.0 - self.propellant_fraction)

    def summary(self) -> dict[str, Any]:
        """Summary with the DESIGN.md section 7 keys (SI unless the name says otherwise)."""
        check = self.reintegration
        profiles = self.profiles
        pass_mask = profiles['phase'] == 1
        spread = [v for v in self.attempts.values() if isinstance(v, float)]
        orbit = ({'radius_m': check.semi_major_axis_m, 'eccentricity': check.eccentricity,
                  'inclination_deg': check.inclination_deg} if check is not None else None)
        sol = self.solution
        return {
            'scenario': f'optimal_plane_change_{self.delta_i_deg:g}deg',
            'delta_i_target_deg': self.delta_i_deg,
            'propellant_fraction': self.propellant_fraction,
            'propellant_fraction_unregularized': self.propellant_fraction_unregularized,
            'thrust_regularization': self.constants['thrust_regularization'],
            'final_mass_kg': self.final_mass_kg,
            'delta_i_final_deg': float(np.degrees(profiles['inclination_change_rad'][-1])),
            'max_heat_rate_W_cm2': float(np.max(profiles['heat_rate_W_cm2'][pass_mask])),
            'max_wall_temperature_K': float(np.max(profiles['wall_temperature_K'][pass_mask])),
            'heat_rate_limit_W_cm2': self.constants['heat_rate_limit_W_m2'] / 1e4,
            'wall_temperature_limit_K': self.constants['wall_temperature_limit_K'],
            'final_orbit': orbit,
            'impulses': [dataclasses.asdict(i) for i in self.impulses],
            'thrust_arcs': [dataclasses.asdict(a) for a in self.thrust_arcs],
            'timeline_s': {'deorbit': 0.0, 'interface_entry': self.entry_time_s,
                           'interface_exit': self.exit_time_s,
                           'circularization': self.circularization_time_s},
            'min_altitude_m': float(np.min(profiles['altitude_m'][pass_mask])),
            'ipopt': {'status': sol.status, 'iterations': sum(self.iterations.values())
                      if self.iterations else sol.iterations,
                      'iterations_by_solve': dict(self.iterations),
                      'transcription': sol.transcription,
                      'constraint_violation': sol.constraint_violation},
            'multistart': {'best': self.best_start, 'attempts': self.attempts,
                           'propellant_fraction_spread': (max(spread) - min(spread))
                           if spread else None},
            'sim_time_s': self.circularization_time_s, 'steps': int(profiles['time_s'].size),
            'solve_time_s': self.solve_time_s, 'build_time_s': self.build_time_s,
            'planning_time_s': self.planning_time_s, 'wall_time_s': self.wall_time_s,
            'stage_times_s': dict(self.timings),
            'mesh': {'intervals': self.intervals, 'refinements': list(self.mesh_refinements)},
            'trimmed': bool(self.problem.config.trim),
            'reintegration': check.as_dict() if check is not None else None,
            'propulsive_comparison': self.propulsive.as_dict(),
            'propellant_saving_vs_propulsive': (self.propulsive.best.propellant_fraction
                                                - self.propellant_fraction),
        }

    def write(self, out_dir: str | Path, extra: dict[str, Any] | None = None
              ) -> tuple[Path, Path]:
        """Write ``summary.json`` (plus ``extra`` keys) and ``profiles.npz`` into ``out_dir``."""
        return write_plan(out_dir, {**self.summary(), **(extra or {})}, self.profiles)


def write_plan(out_dir: str | os.PathLike[str], summary: dict[str, Any],
               profiles: dict[str, np.ndarray]) -> tuple[Path, Path]:
    """
    Write a plan folder: ``summary.json`` (JSON, NaN as null) and ``profiles.npz``.

    The folder of ``aeroassist plan`` (:func:`~aeroassist_ros.api.load_plan` reads it back).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary_path = out / 'summary.json'
    summary_path.write_text(json.dumps(_plain(summary), indent=2) + '\n', encoding='utf-8')
    profiles_path = out / 'profiles.npz'
    np.savez(profiles_path, **profiles)  # type: ignore[arg-type]
    return summary_path, profiles_path


def _plain(value: Any) -> Any:
    """JSON-ready copy (numpy scalars and arrays to Python, NaN/inf to None)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.floating, float)):
        number = float(value)
        return number if math.isfinite(number) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def _merge_times(a: np.ndarray, b: np.ndarray, spacing_s: float = 1e-6) -> np.ndarray:
    """Sorted union of two time grids without points closer than ``spacing_s``."""
    merged = np.union1d(a, b)
    keep = np.concatenate([[True], np.diff(merged) > spacing_s])
    return merged[keep]


def _thrust_arcs(time_s: np.ndarray, thrust_N: np.ndarray, threshold_N: float,
                 exhaust_m_s: float) -> tuple[ThrustArc, ...]:
    """Contiguous stretches of thrust above ``threshold_N`` of a densely sampled profile."""
    on = thrust_N > threshold_N
    arcs = []
    k = 0
    while k < on.size:
        if not on[k]:
            k += 1
            continue
        j = k
        while j + 1 < on.size and on[j + 1]:
            j += 1
        t, T = time_s[k:j + 1], thrust_N[k:j + 1]
        impulse = float(np.trapezoid(T, t)) if t.size > 1 else 0.0
        duration = float(t[-1] - t[0])
        arcs.append(ThrustArc(float(t[0]), float(t[-1]),
                              impulse / duration if duration > 0 else float(T[0]),
                              float(T.max()), impulse / exhaust_m_s))
        k = j + 1
    return tuple(arcs)


def _vacuum_samples(problem: PlaneChangeProblem, x0: np.ndarray, t0: float, t1: float,
                    step_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Point-mass states of a vacuum coast from ``t0`` to ``t1`` (Earth-relative)."""
    model = PointMassModel(problem.vehicle.propulsion, earth=problem.earth)
    count = max(int(math.ceil((t1 - t0) / step_s)), 2)
    samples = np.linspace(t0, t1, count + 1)
    res = propagate(model, x0, (t0, t1), np.zeros(3), t_eval=samples,
                    config=PropagatorConfig(relative_tolerance=1e-11, absolute_tolerance=1e-8))
    return res.t, res.states


def _relative_at(r: np.ndarray, v: np.ndarray, mass: float, problem: PlaneChangeProblem
                 ) -> np.ndarray:
    return np.array([*relative_state(r, v, problem.earth), mass], dtype=float)


def _diagnostics(problem: PlaneChangeProblem, states: np.ndarray, controls: np.ndarray
                 ) -> np.ndarray:
    """Rows: heat rate, wall temperature, Mach, Kn, T_inf, dynamic pressure at the samples."""
    outs = problem.diagnostics.map(states.shape[0])(states.T, controls.T)
    return np.vstack([np.asarray(o, dtype=float).ravel() for o in outs])


def _outputs(problem: PlaneChangeProblem, states: np.ndarray, controls: np.ndarray,
             ld_max: bool) -> dict[str, np.ndarray]:
    """Heating, L/D, (L/D)max, inclinations along samples (numeric)."""
    n = states.shape[0]
    diag = _diagnostics(problem, states, controls)
    lift, drag = aero_forces(problem, states.T, controls[:, 0])
    incl, incl_rel = np.zeros(n), np.zeros(n)
    for k, x in enumerate(states):
        r, v = state_to_inertial(x, problem.earth)
        h = np.cross(r, v)
        incl[k] = math.atan2(math.hypot(h[0], h[1]), h[2])
        v_rel = v - np.cross([0.0, 0.0, problem.earth.rotation_rate_rad_s], r)
        h = np.cross(r, v_rel)
        incl_rel[k] = math.atan2(math.hypot(h[0], h[1]), h[2])
    out = {'heat_rate_W_cm2': diag[0] / 1e4, 'wall_temperature_K': diag[1], 'mach': diag[2],
           'knudsen': diag[3], 'dynamic_pressure_Pa': diag[5],
           'lift_to_drag': np.asarray(lift).ravel() / np.asarray(drag).ravel(),
           'inclination_change_rad': incl, 'inclination_change_relative_rad': incl_rel}
    ld = np.full(n, np.nan)
    alpha_ld = np.full(n, np.nan)
    if ld_max:
        for k in range(n):
            ld[k], alpha_ld[k] = max_lift_to_drag(problem, states[k])
    out['max_lift_to_drag'] = ld
    out['alpha_max_lift_to_drag_rad'] = alpha_ld
    return out


def assemble_result(problem: PlaneChangeProblem, solution: OcpSolution,
                    constants: dict[str, float], *, attempts: dict[str, Any], best_start: str,
                    unregularized: float | None, wall_time_s: float, solve_time_s: float,
                    pass_samples: int = 241, coast_step_s: float = 20.0,
                    thrust_threshold_N: float = 100.0) -> PlaneChangeResult:
    """
    Build the full-timeline result of a solved pass (module docstring); no re-integration.

    Parameters
    ----------
    problem, solution, constants
        The problem, its solution and the constants it was solved with.
    attempts, best_start, unregularized, wall_time_s, solve_time_s
        Multi-start record, the winning start, the unregularised propellant fraction, the
        wall time of the whole planning call and the IPOPT time of all its solves [s].
    pass_samples
        Samples of the atmospheric pass in the profiles ((L/D)max is computed at each).
    coast_step_s
        Sample spacing of the coasts [s].
    thrust_threshold_N
        Thrust above which the pass counts as burning (thrust arcs).

    """
    p = solution.parameters
    impulse_1 = np.asarray(p[:3], dtype=float)
    m_i = problem.initial_mass_kg
    exhaust = problem.exhaust_velocity_m_s
    mass_1 = m_i * math.exp(-float(np.linalg.norm(impulse_1)) / exhaust)
    coast_alpha = problem.coast_alpha_rad
    down = problem.coast_down(impulse_1, coast_alpha, 0.0, coast_step_s)
    t_down, x_down = down.t, down.states
    coast_1 = float(t_down[-1])
    lon_shift = float(x_down[-1, 4])

    tf = solution.final_time_s
    tau = _merge_times(np.linspace(0.0, tf, pass_samples), solution.control_time_s)
    samples = solution.states_at(tau)
    u_pass = problem.flight_controls(samples, solution.controls_at(tau))
    x_pass = samples[:, :_FLIGHT].copy()
    x_pass[:, 4] += lon_shift
    t_pass = coast_1 + tau

    x_exit = solution.states[-1, :_FLIGHT]
    circ = problem.circularization(x_exit, float(p[3]))
    t_exit = coast_1 + tf
    x_exit_shifted = x_exit.copy()
    x_exit_shifted[4] += lon_shift
    up_arc = problem.coast_up(x_exit_shifted, t_exit, coast_alpha, 0.0, coast_step_s)
    t_up, x_up = up_arc.t, up_arc.states
    t_circ = float(t_up[-1])

    # After the impulse (planned local components at the propagated apoapsis): the new orbit.
    r_c, v_c = state_to_inertial(x_up[-1], problem.earth)
    up, east, north = local_axes(r_c)
    d_up, d_east, d_north = (float(circ['impulse_m_s'] @ axis) for axis in
                             circ['impulse_axes'])
    v_new = v_c + d_up * up + d_east * east + d_north * north
    mass_2 = float(x_exit[6]) * math.exp(-float(circ['impulse_magnitude_m_s']) / exhaust)
    x_final = _relative_at(r_c, v_new, mass_2, problem)
    t_after, x_after = _vacuum_samples(problem, x_final, t_circ, t_circ + 600.0, coast_step_s)

    hold_down = np.tile([coast_alpha, 0.0, 0.0], (t_down.size, 1))
    hold_up = np.tile([coast_alpha, 0.0, 0.0], (t_up.size, 1))
    hold_after = np.tile([coast_alpha, 0.0, 0.0], (t_after.size, 1))
    # Junctions: the interface crossings belong to the pass; at t_c the sample after the
    # impulse is kept (the time axis is strictly increasing).
    time = np.concatenate([t_down[:-1], t_pass, t_up[1:-1], t_after])
    states = np.vstack([x_down[:-1], x_pass, x_up[1:-1], x_after])
    controls = np.vstack([hold_down[:-1], u_pass, hold_up[1:-1], hold_after])
    phase = np.concatenate([np.zeros(t_down.size - 1), np.ones(t_pass.size),
                            np.full(t_up.size - 2, 2.0), np.full(t_after.size, 3.0)])
    in_pass = phase == 1
    outputs = _outputs(problem, states, controls, False)
    ld_pass = _outputs(problem, x_pass, u_pass, True)
    for key in ('max_lift_to_drag', 'alpha_max_lift_to_drag_rad'):
        outputs[key][in_pass] = ld_pass[key]
    profiles = {'time_s': time, 'phase': phase,
                'altitude_m': states[:, 5] - problem.earth.radius_m,
                'speed_m_s': states[:, 0], 'flight_path_angle_rad': states[:, 1],
                'heading_rad': states[:, 2], 'latitude_rad': states[:, 3],
                'longitude_rad': np.angle(np.exp(1j * states[:, 4])), 'mass_kg': states[:, 6],
                'angle_of_attack_rad': controls[:, 0], 'bank_angle_rad': controls[:, 1],
                'thrust_N': controls[:, 2], **outputs}
    # Thrust arcs from a dense sampling of the (piecewise-linear) thrust.
    dense = _merge_times(np.linspace(0.0, tf, 4001), solution.control_time_s)
    arcs = _thrust_arcs(coast_1 + dense, solution.controls_at(dense)[:, 2], thrust_threshold_N,
                        exhaust)
    impulses = (
        Impulse('deorbit', 0.0, (float(impulse_1[0]), float(impulse_1[1]), float(impulse_1[2])),
                float(np.linalg.norm(impulse_1)), m_i - mass_1),
        Impulse('circularization', t_circ, (d_up, d_east, d_north),
                float(circ['impulse_magnitude_m_s']), float(x_exit[6]) - mass_2))
    propellant = 1.0 - mass_2 / m_i
    propulsive = propulsive_plane_change(
        float(np.degrees(constants['delta_i_rad'])), problem.orbit_radius_m,
        problem.earth.mu_m3_s2, problem.vehicle.propulsion.specific_impulse_s)
    return PlaneChangeResult(
        delta_i_deg=float(np.degrees(constants['delta_i_rad'])), problem=problem,
        solution=solution, constants=dict(constants), entry_time_s=coast_1,
        exit_time_s=t_exit, circularization_time_s=t_circ, impulses=impulses,
        thrust_arcs=arcs, propellant_fraction=propellant,
        propellant_fraction_unregularized=unregularized, profiles=profiles,
        propulsive=propulsive, attempts=attempts, best_start=best_start,
        solve_time_s=solve_time_s, build_time_s=solution.build_time_s,
        wall_time_s=wall_time_s)


def reintegrate(result: PlaneChangeResult, check_step_s: float = 1.0,
                radius_tolerance_m: float = 1000.0, eccentricity_tolerance: float = 1e-3,
                inclination_tolerance_deg: float = 0.01,
                config: PropagatorConfig | None = None) -> ReintegrationCheck:
    """
    Fly the plan open loop with the independent propagator, atmosphere on (module docstring).

    Parameters
    ----------
    result
        The plan.
    check_step_s
        Spacing [s] of the heat-rate and wall-temperature samples of the re-integrated pass.
    radius_tolerance_m, eccentricity_tolerance, inclination_tolerance_deg
        What "lands in the target orbit" means (the issue's 1 km, 1e-3, 0.01 deg).
    config
        Integrator settings (default DOP853, rtol 1e-11, atol 1e-8).

    """
    problem = result.problem
    model = problem.model
    solution = result.solution
    cfg = config or PropagatorConfig(relative_tolerance=1e-11, absolute_tolerance=1e-8)
    impulse_1 = np.asarray(solution.parameters[:3], dtype=float)
    exhaust = problem.exhaust_velocity_m_s
    down = problem.coast_down(impulse_1, problem.coast_alpha_rad, 0.0)
    if down.terminated_by != 'interface':
        raise RuntimeError(f're-integration: the coast never reached the interface '
                           f'({down.message})')
    t_entry = float(down.t[-1])
    tf = solution.final_time_s
    samples = t_entry + np.union1d(np.arange(0.0, tf, check_step_s), [tf])

    def flight_controls(t: float, x: np.ndarray) -> np.ndarray:
        tau = np.array([t - t_entry])
        return problem.flight_controls(solution.states_at(tau), solution.controls_at(tau))[0]
    flown = propagate(model, down.final_state, (t_entry, t_entry + tf), flight_controls,
                      config=cfg, t_eval=samples)
    diag = _diagnostics(problem, flown.states, flown.controls)

    def failed(message: str) -> ReintegrationCheck:
        nan = math.nan
        return ReintegrationCheck(
            nan, nan, nan, nan, nan, nan, nan, t_entry, nan, float(flown.states[-1, 6]),
            float(np.max(diag[0])) / 1e4, float(np.max(diag[1])),
            result.constants['heat_rate_limit_W_m2'] / 1e4,
            result.constants['wall_temperature_limit_K'], radius_tolerance_m,
            eccentricity_tolerance, inclination_tolerance_deg, int(flown.t.size), message)

    if not flown.success:
        return failed(f'the open-loop pass did not complete: {flown.message}')
    up = problem.coast_up(flown.final_state, float(flown.t[-1]), problem.coast_alpha_rad, 0.0)
    if up.terminated_by != 'apoapsis':
        return failed(f'no apoapsis after the pass: {up.message}')
    x_a = up.final_state
    r_a, v_a = state_to_inertial(x_a, problem.earth)
    axes = local_axes(r_a)
    planned = result.impulses[1].up_east_north_m_s
    v_new = v_a + sum(c * axis for c, axis in zip(planned, axes))
    mass = float(x_a[6]) * math.exp(-result.impulses[1].magnitude_m_s / exhaust)
    elements = orbital_elements(r_a, v_new, problem.earth.mu_m3_s2)
    a, e = elements.semi_major_axis_m, elements.eccentricity
    incl = math.degrees(elements.inclination_rad)
    return ReintegrationCheck(
        semi_major_axis_m=a, eccentricity=e, inclination_deg=incl,
        radius_error_m=a - problem.target_radius_m,
        inclination_error_deg=incl - result.delta_i_deg,
        periapsis_radius_m=a * (1 - e), apoapsis_radius_m=a * (1 + e),
        entry_time_s=t_entry, circularization_time_s=float(up.t[-1]), final_mass_kg=mass,
        max_heat_rate_W_cm2=float(np.max(diag[0])) / 1e4,
        max_wall_temperature_K=float(np.max(diag[1])),
        heat_rate_limit_W_cm2=result.constants['heat_rate_limit_W_m2'] / 1e4,
        wall_temperature_limit_K=result.constants['wall_temperature_limit_K'],
        radius_tolerance_m=radius_tolerance_m, eccentricity_tolerance=eccentricity_tolerance,
        inclination_tolerance_deg=inclination_tolerance_deg, samples=int(samples.size))


def pass_outputs(problem: PlaneChangeProblem, states: np.ndarray, controls: np.ndarray,
                 ld_max: bool = False) -> dict[str, np.ndarray]:
    """
    Heating, Mach, Kn, dynamic pressure, L/D and inclinations at point-mass samples.

    ``states`` (n, 7) and ``controls`` (n, 3: alpha, sigma, T) SI; the profile keys of
    :data:`PROFILE_UNITS` (``max_lift_to_drag`` NaN unless ``ld_max``).
    """
    return _outputs(problem, states, controls, ld_max)


def merge_times(a: np.ndarray, b: np.ndarray, spacing_s: float = 1e-6) -> np.ndarray:
    """Sorted union of two time grids without points closer than ``spacing_s`` [s]."""
    return _merge_times(a, b, spacing_s)
