# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The plane-change planner: warm-started re-solves, multi-start and the coast corrections.

:class:`PlaneChangePlanner` builds the transcriptions of one problem once and solves it for any
Delta i_f (:meth:`PlaneChangePlanner.solve`, :meth:`PlaneChangePlanner.sweep`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from .config import PlaneChangeConfig
from .guess import plane_change_guess
from .problem import CORRECTION_NAMES, plane_change_problem
from .result import assemble_result, reintegrate
from ...ocp import InitialGuess, OptimalControlProblem
from ...solve import IpoptSettings, IterationReport, OcpSolver, PlannerError
from ...transcription import TranscriptionSettings
from ....config.params import ConfigError
from ....earth.frames import DEFAULT_EARTH, Earth
from ....models.interfaces import AtmosphereModel
from ....models.vehicle import Vehicle


class PlaneChangeUnreachable(PlannerError):
    """The requested plane change has no feasible trajectory under the limits (or none found)."""


class WarmStartSolver(OcpSolver):
    """
    :class:`~.solve.OcpSolver` for re-solves after a small change of the constants.

    IPOPT starts from a solution's primal point **and** multipliers with a small initial
    barrier parameter (``warm_start_init_point``; Wachter and Biegler 2006, section 3.6), so a
    re-solve after a millimetre-per-second coast correction takes a few iterations instead of
    a cold barrier start. Only for guesses that are solutions on the same transcription.
    """

    def __init__(self, problem: OptimalControlProblem, transcription: Any,
                 settings: IpoptSettings, mu_init: float = 1e-6) -> None:
        super().__init__(problem, transcription, settings, name='planner_warm_restart',
                         ipopt_options={'ipopt.warm_start_init_point': 'yes',
                                        'ipopt.mu_init': mu_init,
                                        'ipopt.warm_start_bound_push': 1e-9,
                                        'ipopt.warm_start_mult_bound_push': 1e-9,
                                        'ipopt.warm_start_slack_bound_push': 1e-9})

    def solve(self, guess: Any, constants: Mapping[str, float] | None = None,
              on_iteration: Callable[[IterationReport], Any] | None = None,
              initial_state: np.ndarray | None = None,
              initial_controls: Mapping[int, float] | None = None,
              final_time_max_s: float | None = None,
              final_time_min_s: float | None = None) -> Any:
        """Re-solve from ``guess`` (an OcpSolution of this transcription) and its multipliers."""
        if (initial_state is not None or initial_controls or final_time_max_s is not None
                or final_time_min_s is not None):
            raise ValueError('WarmStartSolver: a re-solve keeps the bounds of the program (no '
                             'initial_state, initial_controls, final_time_max_s or '
                             'final_time_min_s)')
        nlp = self.nlp
        w0 = self.initial_point(guess)
        if w0 is not guess.decision and guess.decision.size != w0.size:
            raise ValueError('WarmStartSolver: the guess is not a solution of this program')
        c = self.problem.constant_vector(constants)
        solution = self._run({'x0': w0, 'lam_x0': guess.multipliers_x,
                              'lam_g0': guess.multipliers_g, 'lbx': nlp.lbw, 'ubx': nlp.ubw,
                              'lbg': nlp.lbg, 'ubg': nlp.ubg, 'p': c}, c, on_iteration)
        if not solution.success:
            raise PlannerError(f'{self.problem.name}: warm re-solve did not converge '
                               f'({solution.status}) after {solution.iterations} iterations',
                               solution.status, solution.iterations, solution)
        return solution


def plane_change_transcription(s: TranscriptionSettings) -> Any:
    """Return the transcription of ``s`` (see :meth:`PlaneChangePlanner.transcription`)."""
    from ...radau_linear import LinearControlRadau
    from ...transcription import MultipleShooting
    if s.method == 'multiple_shooting' and s.control != 'linear':
        raise ConfigError('transcription.control: the plane-change planner needs linear '
                          f'controls (the parametrization it re-integrates), got '
                          f'{s.control!r}')
    graph = 'MX' if s.symbolic == 'auto' else s.symbolic
    if s.method == 'radau':
        return LinearControlRadau(s.intervals, s.degree, symbolic=graph)
    return MultipleShooting(s.intervals, s.substeps, 'linear', symbolic=graph)


#: The documented family of starting guesses of the multi-start, in the order they are tried
#: (``guess.starts`` takes the first ones): overrides of :class:`GuessSettings`.
GUESS_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ('sustained glide', {'glide_thrust': 'sustain'}),
    ('unpowered glide', {'glide_thrust': 'none'}),
    ('unpowered glide, 3 km higher', {'glide_thrust': 'none', 'glide_offset_m': 4e3}),
    ('sustained glide, steeper deorbit', {'glide_thrust': 'sustain', 'perigee_altitude_m': 70e3}),
    ('unpowered glide, steep deorbit', {'glide_thrust': 'none', 'perigee_altitude_m': 60e3}),
    ('sustained glide, short', {'glide_thrust': 'sustain', 'max_glide_orbits': 0.15}),
    ('sustained glide, 3 km higher', {'glide_thrust': 'sustain', 'glide_offset_m': 4e3}),
    ('unpowered glide, long', {'glide_thrust': 'none', 'max_glide_orbits': 0.45}),
)


class PlaneChangePlanner:
    """
    Plans aeroassisted plane changes for one vehicle, atmosphere and configuration.

    The problem is declared once and the CasADi/IPOPT solver built once per transcription
    setting (on first use, then cached in this object: no module-level state, so several
    planners may live in one process, e.g. in a ROS node); every solve only runs IPOPT, with
    Delta i_f and the limits as constants of the program.

    Parameters
    ----------
    config
        Settings (default: :class:`PlaneChangeConfig` defaults).
    vehicle
        Default: the reference spacecraft (``config/vehicles/reference_spacecraft.yaml``).
    atmosphere
        Default: :class:`~aeroassist_ros.core.models.atmosphere.US76Atmosphere`.
    earth, heating, objective
        See :func:`plane_change_problem`.

    Notes
    -----
    Local optima (DESIGN.md 4.12): :meth:`solve` runs a multi-start over the first
    ``guess.starts`` entries of :data:`GUESS_VARIANTS` (sustained or unpowered glide, deorbit
    steepness, glide altitude and length) on the one built solver, keeps the least propellant
    and reports every start (the spread); :meth:`sweep` walks Delta i_f by continuation.
    Regularisation: with ``thrust_regularization`` w > 0 the best solution is re-solved with
    w = 0 from it and both propellant fractions are reported.

    """

    def __init__(self, config: PlaneChangeConfig | None = None, vehicle: Vehicle | None = None,
                 atmosphere: AtmosphereModel | None = None, earth: Earth = DEFAULT_EARTH,
                 heating: Any = None, objective: Callable[..., Any] | None = None) -> None:
        if vehicle is None:
            from ....models.vehicle import load_vehicle
            vehicle = load_vehicle()
        if atmosphere is None:
            from ....models.atmosphere import build_atmosphere
            atmosphere = build_atmosphere()
        self.config = config or PlaneChangeConfig()
        self.problem = plane_change_problem(self.config, vehicle, atmosphere, earth, heating,
                                            objective)
        self._solvers: dict[tuple[Any, Any], Any] = {}
        #: Diagnostics of the last solve: entry-speed correction changes, refinement iterations.
        self.last_coast_changes: list[float] = []
        self.last_refine_iterations: list[int] = []

    # -- building ---------------------------------------------------------------------------

    def transcription(self, settings: TranscriptionSettings | None = None) -> Any:
        """
        Return the transcription of ``settings`` (default: the configuration's).

        ``radau``: :class:`~.radau_linear.LinearControlRadau` (controls linear between the mesh
        edges); ``multiple_shooting``: :class:`~.transcription.MultipleShooting` with linear
        controls (the same control parametrization). ``symbolic = auto`` means MX for both:
        an SX graph of this aerodynamic model takes seconds to build and is not faster to
        evaluate.
        """
        return plane_change_transcription(settings or self.config.transcription)

    def solver(self, settings: TranscriptionSettings | None = None,
               ipopt: IpoptSettings | None = None) -> Any:
        """Return the built :class:`~.solve.OcpSolver` of a transcription setting (cached)."""
        key = (settings or self.config.transcription, ipopt or self.config.ipopt)
        if key not in self._solvers:
            self._solvers[key] = OcpSolver(self.problem.ocp, self.transcription(key[0]), key[1])
        return self._solvers[key]

    def coarse_solver(self) -> Any:
        """Return the solver of the coarse multi-start (looser tolerance, iteration cap)."""
        c = self.config
        return self.solver(c.coarse_transcription, c.ipopt.with_overrides({
            'max_iterations': c.coarse_max_iterations, 'tolerance': c.coarse_tolerance,
            'constraint_tolerance': c.coarse_tolerance}))

    def guesses(self, delta_i_deg: float, starts: int | None = None) -> dict[str, InitialGuess]:
        """Return the documented starting guesses: the first ``starts`` guess variants."""
        count = starts if starts is not None else self.config.guess.starts
        constants = self.problem.constants_for(delta_i_deg)
        out: dict[str, InitialGuess] = {}
        for label, overrides in GUESS_VARIANTS[:max(1, count)]:
            settings = self.config.guess.with_overrides(overrides)
            out[label] = plane_change_guess(self.problem, constants, settings)
        return out

    # -- solving ----------------------------------------------------------------------------

    def solve(self, delta_i_deg: float | None = None, *, starts: int | None = None,
              warm_start: Any = None, validate: bool = True,
              transcription: TranscriptionSettings | None = None,
              on_iteration: Callable[[str, IterationReport], Any] | None = None) -> Any:
        """
        Plan the plane change to ``delta_i_deg`` (default: the configuration's Delta i_f).

        Parameters
        ----------
        delta_i_deg
            Target inclination change [deg].
        starts
            Number of multi-start guesses (default ``guess.starts``); ignored with a
            ``warm_start``.
        warm_start
            An :class:`~.solution.OcpSolution` (or a result holding one) to start from instead
            of the documented guesses (continuation).
        validate
            Re-integrate the plan with the independent propagator
            (:func:`~.result.reintegrate`).
        transcription
            Transcription settings (default: the configuration's).
        on_iteration
            Called at every IPOPT iteration of every solve of the plan with the solve's name
            (``start: <guess>``, ``final mesh``, ``coast refinement <k>``, ``mesh <n>``,
            ``unregularized``) and its :class:`~...solve.IterationReport`; a true return value
            stops that solve (a stopped start counts as failed, a stopped later solve ends the
            plan with :class:`PlaneChangeUnreachable`).

        Returns
        -------
        PlaneChangeResult
            The whole timeline, the check and the propulsive comparison.

        Raises
        ------
        PlaneChangeUnreachable
            No start converged: the message says the target may not be reachable under the
            limits, with every start's IPOPT status (never a partial result).

        """
        import time as _time
        start_time = _time.perf_counter()
        delta_i = self.config.delta_i_deg if delta_i_deg is None else float(delta_i_deg)
        if not 0.0 < delta_i < 90.0:
            raise ValueError(f'delta_i_deg: {delta_i} must lie in (0, 90) deg')
        constants = self.problem.constants_for(delta_i)
        solver = self.solver(transcription)
        coarse = warm_start is None and self.config.coarse_start
        stage = self.coarse_solver() if coarse else solver
        if warm_start is not None:
            initial = getattr(warm_start, 'solution', warm_start)
            candidates: dict[str, Any] = {'warm start': initial}
            previous = getattr(warm_start, 'constants', None)
            if previous:  # a previous result: start from its coast corrections
                constants.update({name: previous[name] for name in CORRECTION_NAMES})
        else:
            candidates = self.guesses(delta_i, starts)
        timings = {'setup_s': _time.perf_counter() - start_time}
        attempts: dict[str, Any] = {}
        iterations: dict[str, int] = {}
        best, best_label, errors = None, '', []
        ipopt_time = 0.0
        for label, guess in candidates.items():
            try:
                solution = stage.solve(guess, constants, _named(on_iteration, f'start: {label}'))
            except PlannerError as error:
                attempts[label] = error.status
                iterations[f'start: {label}'] = error.iterations
                errors.append((label, error))
                if error.iterate is not None:
                    ipopt_time += error.iterate.solve_time_s
                continue
            iterations[f'start: {label}'] = solution.iterations
            ipopt_time += solution.solve_time_s
            attempts[label] = float(solution.objective)
            if best is None or solution.objective < best.objective:
                best, best_label = solution, label
        if best is None:
            raise self._unreachable(delta_i, constants, errors)
        timings['starts_s'] = _time.perf_counter() - start_time - sum(timings.values())
        if coarse:
            if self.config.coast_refinements:
                constants.update(self.problem.coast_corrections(best))
            try:
                best = solver.solve(best, constants, _named(on_iteration, 'final mesh'))
            except PlannerError as error:
                raise self._unreachable(delta_i, constants, [('fine mesh', error)]) from error
            ipopt_time += best.solve_time_s
            iterations['final mesh'] = best.iterations
            timings['fine_s'] = _time.perf_counter() - start_time - sum(timings.values())
        best, constants, ipopt_time = self._refine_coasts(solver, best, constants, ipopt_time,
                                                          on_iteration)
        for k, n in enumerate(self.last_refine_iterations):
            iterations[f'coast refinement {k + 1}'] = n
        unregularized: float | None = None
        if constants['thrust_regularization'] > 0.0:
            try:
                polished = solver.solve(best, {**constants, 'thrust_regularization': 0.0},
                                        _named(on_iteration, 'unregularized'))
                ipopt_time += polished.solve_time_s
                unregularized = float(polished.objective)
            except PlannerError:
                unregularized = None
        timings['refine_s'] = _time.perf_counter() - start_time - sum(timings.values())
        planned = _time.perf_counter() - start_time
        settings = transcription or self.config.transcription
        refinements: list[dict[str, Any]] = []
        while True:
            result = assemble_result(self.problem, best, constants, attempts=attempts,
                                     best_start=best_label, unregularized=unregularized,
                                     wall_time_s=0.0, solve_time_s=ipopt_time)
            timings['assemble_s'] = _time.perf_counter() - start_time - sum(timings.values())
            if unregularized is None and constants['thrust_regularization'] == 0.0:
                result.propellant_fraction_unregularized = result.propellant_fraction
            if not validate:
                break
            result.reintegration = check = reintegrate(result)
            timings['validate_s'] = _time.perf_counter() - start_time - sum(timings.values())
            if check.lands_in_target and check.limits_respected:
                break
            if len(refinements) >= self.config.mesh_refinements:
                break
            # The mesh is too coarse for the open-loop pass: twice the intervals, warm-started.
            refinements.append({'intervals': settings.intervals,
                                'radius_error_m': check.radius_error_m,
                                'eccentricity': check.eccentricity,
                                'inclination_error_deg': check.inclination_error_deg,
                                'limits_respected': check.limits_respected})
            settings = settings.with_overrides({'intervals': 2 * settings.intervals})
            solver = self.solver(settings)
            try:
                best = solver.solve(best, constants,
                                    _named(on_iteration, f'mesh {settings.intervals}'))
            except PlannerError:
                break
            ipopt_time += best.solve_time_s
            iterations[f'mesh {settings.intervals}'] = best.iterations
            best, constants, ipopt_time = self._refine_coasts(solver, best, constants,
                                                              ipopt_time, on_iteration)
            timings['mesh_refinement_s'] = (_time.perf_counter() - start_time
                                            - sum(timings.values()))
        result.mesh_refinements = refinements
        result.intervals = settings.intervals
        result.wall_time_s = _time.perf_counter() - start_time
        result.planning_time_s = planned
        result.timings = timings
        result.iterations = iterations
        return result

    def _warm_solver(self, solver: Any) -> WarmStartSolver:
        """Return the warm-restart twin of a built solver (cached with it)."""
        key = ('warm', id(solver))
        if key not in self._solvers:
            self._solvers[key] = WarmStartSolver(self.problem.ocp, solver.transcription,
                                                 solver.settings)
        return self._solvers[key]

    def _refine_coasts(self, solver: Any, solution: Any, constants: dict[str, float],
                       ipopt_time: float,
                       on_iteration: Callable[[str, IterationReport], Any] | None = None
                       ) -> tuple[Any, dict[str, float], float]:
        """
        Make the Kepler coasts consistent with the atmosphere above the interface.

        Fixed-point iteration: propagate the coasts of the current solution (atmosphere on),
        put the differences to the closed form into the constants, re-solve warm-started;
        stop when the entry-speed correction changes by less than
        ``coast_tolerance_m_s`` (at most ``coast_refinements`` re-solves). The open-loop pass
        amplifies an interface error of 1 mm/s to about 1 km at the exit (measured), which is
        why the plan and the propagator must agree this closely.
        """
        tol = self.config.coast_tolerance_m_s
        self.last_coast_changes = []
        self.last_refine_iterations = []
        for k in range(self.config.coast_refinements):
            corrections = self.problem.coast_corrections(solution)
            change = abs(corrections['entry_speed_correction_m_s']
                         - constants['entry_speed_correction_m_s'])
            change_r = abs(corrections['apoapsis_radius_correction_m']
                           - constants['apoapsis_radius_correction_m'])
            self.last_coast_changes.append(change)
            if change < tol and change_r < 1.0:
                break
            constants = {**constants, **corrections}
            report = _named(on_iteration, f'coast refinement {k + 1}')
            try:
                solution = self._warm_solver(solver).solve(solution, constants, report)
            except PlannerError:  # fall back to a plain (barrier from scratch) re-solve
                solution = solver.solve(solution, constants, report)
            ipopt_time += solution.solve_time_s
            self.last_refine_iterations.append(solution.iterations)
        return solution, constants, ipopt_time

    def sweep(self, delta_i_deg: list[float] | np.ndarray, validate: bool = False,
              starts: int | None = None) -> list[Any]:
        """
        Solve a series of Delta i_f by continuation: each warm-started from the previous.

        The first value uses the multi-start; a step whose warm start fails is retried with
        the multi-start (cold), so a failure of the continuation never hides a solution.
        Raises :class:`PlaneChangeUnreachable` at the first unreachable value.
        """
        results: list[Any] = []
        previous = None
        for value in delta_i_deg:
            result = None
            if previous is not None:
                try:
                    result = self.solve(float(value), warm_start=previous, validate=validate)
                except PlaneChangeUnreachable:
                    result = None
            if result is None:
                result = self.solve(float(value), starts=starts, validate=validate)
            results.append(result)
            previous = result
        return results

    def _unreachable(self, delta_i: float, constants: dict[str, float],
                     errors: list[tuple[str, PlannerError]]) -> PlaneChangeUnreachable:
        p = self.problem
        statuses = '; '.join(f'{label}: {error.status} after {error.iterations} iterations'
                             for label, error in errors)
        last = errors[-1][1]
        worst = ''
        if last.iterate is not None and last.iterate.violations:
            name, value = max(last.iterate.violations.items(), key=lambda kv: kv[1])
            worst = f' Largest violation at the last iterate: {name} ({value:.3g}).'
        message = (
            f'Delta i_f = {delta_i:g} deg is not reachable by {p.vehicle.name} under the limits, '
            f'or no feasible trajectory was found: propellant down to the dry mass '
            f'{p.vehicle.mass.dry_mass_kg:g} kg (at most '
            f'{1 - p.vehicle.mass.dry_mass_kg / p.initial_mass_kg:.3f} of the initial mass), '
            f'heat rate <= {constants["heat_rate_limit_W_m2"] / 1e4:g} W/cm^2, wall '
            f'temperature <= {constants["wall_temperature_limit_K"]:g} K, thrust <= '
            f'{p.thrust_max_N:g} N, impulses <= {p.config.impulse_max_m_s:g} m/s per axis. '
            f'IPOPT: {statuses}.{worst}')
        return PlaneChangeUnreachable(message, last.status, last.iterations, last.iterate)


def _named(on_iteration: Callable[[str, IterationReport], Any] | None,
           name: str) -> Callable[[IterationReport], Any] | None:
    """Return the ``on_iteration`` of one solve: the plan's reporter with its name, or None."""
    if on_iteration is None:
        return None
    return lambda report: on_iteration(name, report)
