# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Solve a transcribed optimal-control problem with IPOPT (exact first and second derivatives).

:class:`OcpSolver` builds the nonlinear program and the CasADi ``nlpsol`` object once; each
:meth:`OcpSolver.solve` call then only runs IPOPT, from a new initial guess and/or with new
constants, which is what multi-start and continuation need. A solve that IPOPT does not report
as converged raises :class:`PlannerError` carrying IPOPT's return status; no partial result is
ever returned as if it were a solution.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
import dataclasses
import math
import time
from typing import Any

import casadi as ca
import numpy as np

from .ocp import function_name, InitialGuess, OptimalControlProblem
from .solution import OcpSolution
from .transcription import (DiscreteProblem, make_transcription, RadauCollocation, Transcription,
                            TranscriptionSettings)
from ..config.params import Config, param
from ..numerics.blas import pin_casadi_blas_threads


__all__ = ['IpoptSettings', 'IterationReport', 'OcpSolver', 'PlannerError', 'PlannerSettings',
           'solve_ocp']

#: IPOPT statuses that are always a converged solution.
CONVERGED = ('Solve_Succeeded',)
#: Converged to IPOPT's looser "acceptable" tolerances; accepted when the settings say so.
ACCEPTABLE = ('Solved_To_Acceptable_Level',)


@dataclasses.dataclass(frozen=True)
class IpoptSettings(Config):
    """IPOPT options of the planner (declared configuration; names follow IPOPT's options)."""

    tolerance: float = param(1e-8, unit='1', minimum=1e-14, maximum=1.0,
                             description='IPOPT tol: convergence tolerance (scaled NLP error)')
    constraint_tolerance: float = param(
        1e-8, unit='1', minimum=1e-14, maximum=1.0,
        description='IPOPT constr_viol_tol: largest acceptable scaled constraint violation')
    acceptable_tolerance: float = param(
        1e-6, unit='1', minimum=1e-14, maximum=1.0,
        description='IPOPT acceptable_tol: the looser tolerance of an "acceptable" solve')
    accept_acceptable: bool = param(
        True, unit='1',
        description='Treat Solved_To_Acceptable_Level as converged (status kept in the result)')
    max_iterations: int = param(1000, unit='1', minimum=0, maximum=1_000_000,
                                description='IPOPT max_iter')
    max_wall_time_s: float = param(600.0, unit='s', minimum=1e-3,
                                   description='IPOPT max_wall_time for one solve')
    print_level: int = param(0, unit='1', minimum=0, maximum=12,
                             description='IPOPT print_level (0 silent, 5 per-iteration log)')
    linear_solver: str = param('mumps', unit='1',
                               choices=('mumps', 'spral', 'ma27', 'ma57', 'ma77', 'ma86',
                                        'ma97'),
                               description='Sparse symmetric indefinite linear solver (the HSL '
                                           'ones need a separately installed library)')
    mu_strategy: str = param('adaptive', unit='1', choices=('adaptive', 'monotone'),
                             description='Barrier parameter update strategy')
    mu_init: float = param(0.1, unit='1', minimum=1e-12, maximum=1e3,
                           description='Initial barrier parameter')
    hessian: str = param('exact', unit='1', choices=('exact', 'limited-memory'),
                         description='Exact Lagrangian Hessian or L-BFGS approximation')
    nlp_scaling_method: str = param(
        'gradient-based', unit='1', choices=('gradient-based', 'none'),
        description='IPOPT automatic scaling on top of the declared variable scales')

    def ipopt_options(self) -> dict[str, Any]:
        """Return the ``nlpsol`` options dictionary."""
        return {
            'ipopt.tol': self.tolerance,
            'ipopt.constr_viol_tol': self.constraint_tolerance,
            'ipopt.acceptable_tol': self.acceptable_tolerance,
            'ipopt.max_iter': self.max_iterations,
            'ipopt.max_wall_time': self.max_wall_time_s,
            'ipopt.print_level': self.print_level,
            'ipopt.linear_solver': self.linear_solver,
            'ipopt.mu_strategy': self.mu_strategy,
            'ipopt.mu_init': self.mu_init,
            'ipopt.hessian_approximation': self.hessian,
            'ipopt.nlp_scaling_method': self.nlp_scaling_method,
            'ipopt.sb': 'yes',
            'print_time': False,
            'error_on_fail': False,
            # Trial points where a model returns NaN are rejected by IPOPT's line search; say
            # so only when a log is asked for.
            'show_eval_warnings': self.print_level > 0,
        }


@dataclasses.dataclass(frozen=True)
class PlannerSettings(Config):
    """All declared planner options: transcription and mesh, and IPOPT."""

    transcription: TranscriptionSettings = dataclasses.field(
        default_factory=TranscriptionSettings)
    ipopt: IpoptSettings = dataclasses.field(default_factory=IpoptSettings)


class PlannerError(RuntimeError):
    """
    IPOPT did not converge (or produced non-finite values).

    Attributes
    ----------
    status
        IPOPT's return status (``Infeasible_Problem_Detected``, ``Maximum_Iterations_Exceeded``,
        ``Restoration_Failed``, ...).
    iterations
        IPOPT iterations done.
    iterate
        The last iterate as an :class:`OcpSolution` with ``success=False``, for diagnosis only.

    """

    def __init__(self, message: str, status: str, iterations: int,
                 iterate: OcpSolution | None = None) -> None:
        super().__init__(message)
        self.status = status
        self.iterations = iterations
        self.iterate = iterate


GuessLike = InitialGuess | OcpSolution


@dataclasses.dataclass(frozen=True)
class IterationReport:
    """
    One IPOPT iteration, as reported to an ``on_iteration`` function of :meth:`OcpSolver.solve`.

    Attributes
    ----------
    iteration
        IPOPT's iteration counter (0 = the starting point) within this solve.
    objective
        The objective at the iterate, in the problem's units (the scaled objective times
        ``objective_scale``).
    constraint_violation
        Largest violation of a scaled constraint at the iterate (the NLP's ``g`` against its
        bounds), as in :attr:`OcpSolution.constraint_violation`.

    """

    iteration: int
    objective: float
    constraint_violation: float


class _IterationCallback(ca.Callback):
    """CasADi's ``iteration_callback`` of an nlpsol: forwards each iterate to a Python function."""

    def __init__(self, name: str, n_x: int, n_g: int, n_p: int,
                 handler: Callable[[Mapping[str, np.ndarray]], bool]) -> None:
        ca.Callback.__init__(self)
        self._sizes = {'x': n_x, 'lam_x': n_x, 'g': n_g, 'lam_g': n_g, 'lam_p': n_p, 'f': 1}
        self._handler = handler
        self.construct(name, {})

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return 'stop'

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        n = self._sizes.get(ca.nlpsol_out(i), 0)
        return ca.Sparsity.dense(n, 1) if n else ca.Sparsity(0, 0)

    def eval(self, arg: Any) -> list[Any]:  # noqa: A003 (the method CasADi calls)
        values = {ca.nlpsol_out(i): np.asarray(a, dtype=float).reshape(-1)
                  for i, a in enumerate(arg)}
        return [1 if self._handler(values) else 0]


class OcpSolver:
    """
    IPOPT solver of one problem under one transcription, built once and reusable.

    Parameters
    ----------
    problem
        The problem declaration.
    transcription
        :class:`~.transcription.RadauCollocation` (default, 50 intervals of degree 3) or
        :class:`~.transcription.MultipleShooting`.
    settings
        IPOPT options.
    ipopt_options
        Further ``nlpsol`` options over those of ``settings`` (e.g. IPOPT's warm-start ones).
    name
        Name of the CasADi solver function (default from the problem's name).

    Attributes
    ----------
    nlp
        The transcribed program (:class:`~.transcription.DiscreteProblem`).
    build_time_s, discretize_time_s
        Wall time of the whole build and of the transcription alone [s].

    """

    def __init__(self, problem: OptimalControlProblem,
                 transcription: Transcription | None = None,
                 settings: IpoptSettings | None = None, *,
                 ipopt_options: Mapping[str, Any] | None = None,
                 name: str | None = None) -> None:
        start = time.perf_counter()
        self.problem = problem
        self.transcription = transcription or RadauCollocation()
        self.settings = settings or IpoptSettings()
        self.nlp: DiscreteProblem = self.transcription.discretize(problem)
        self.discretize_time_s = time.perf_counter() - start
        nlp = self.nlp
        # The iteration hook is always installed (IPOPT's intermediate callback reads the
        # iterate, it changes no iterate); it calls the function given to the running solve.
        self._on_iteration: Callable[[IterationReport], Any] | None = None
        self._iteration = 0
        self._callback = _IterationCallback(
            function_name(f'planner {problem.name} iterations'), nlp.w.numel(), nlp.g.numel(),
            nlp.c.numel(), self._report_iteration)
        options = dict(self.settings.ipopt_options(), **(ipopt_options or {}),
                       iteration_callback=self._callback)
        pin_casadi_blas_threads()  # the same factorizations on every machine (numerics.blas)
        self._solver = ca.nlpsol(name or function_name(f'planner {problem.name}'), 'ipopt',
                                 {'x': nlp.w, 'f': nlp.objective, 'g': nlp.g, 'p': nlp.c},
                                 options)
        self.build_time_s = time.perf_counter() - start

    def _report_iteration(self, values: Mapping[str, np.ndarray]) -> bool:
        """Pass one iterate to the running solve's ``on_iteration``; True stops IPOPT."""
        iteration = self._iteration
        self._iteration += 1
        if self._on_iteration is None:
            return False
        nlp = self.nlp
        g = values['g']
        excess = np.maximum(np.maximum(nlp.lbg - g, g - nlp.ubg), 0.0) if g.size else g
        report = IterationReport(
            iteration=iteration,
            objective=float(values['f'][0]) * self.problem.objective_scale,
            constraint_violation=float(np.max(excess)) if excess.size else 0.0)
        return bool(self._on_iteration(report))

    @classmethod
    def from_settings(cls, problem: OptimalControlProblem,
                      settings: PlannerSettings | None = None) -> OcpSolver:
        """Build the solver from declared settings (e.g. loaded from YAML)."""
        settings = settings or PlannerSettings()
        return cls(problem, make_transcription(settings.transcription), settings.ipopt)

    def initial_point(self, guess: GuessLike) -> np.ndarray:
        """
        Return the scaled decision vector for ``guess``.

        A solution on the same nodes (same transcription and mesh) is reused exactly, any other
        solution is interpolated onto this transcription's nodes.
        """
        if isinstance(guess, OcpSolution):
            nlp = self.nlp
            if (guess.decision.size == nlp.w.numel() and guess.time_s.size == nlp.state_tau.size
                    and np.allclose(guess.time_s / guess.final_time_s, nlp.state_tau)
                    and np.allclose(guess.control_time_s / guess.final_time_s,
                                    nlp.control_tau)):
                return np.clip(guess.decision, nlp.lbw, nlp.ubw)
            guess = guess.as_guess()
        if not isinstance(guess, InitialGuess):
            raise ValueError(f'{self.problem.name}: guess must be an InitialGuess or an '
                             f'OcpSolution, got {type(guess).__name__}')
        return self.nlp.pack(guess)

    def solve(self, guess: GuessLike, constants: Mapping[str, float] | None = None,
              on_iteration: Callable[[IterationReport], Any] | None = None,
              initial_state: np.ndarray | None = None,
              initial_controls: Mapping[int, float] | None = None,
              final_time_max_s: float | None = None,
              final_time_min_s: float | None = None) -> OcpSolution:
        """
        Run IPOPT from ``guess`` with the given constants (defaults for those not named).

        ``on_iteration``, if given, is called with an :class:`IterationReport` at every IPOPT
        iteration (the starting point included); a true return value stops IPOPT at that
        iteration, which then raises :class:`PlannerError` with status
        ``User_Requested_Stop``. ``initial_state``, if given, fixes every state at t = 0 to
        these values (SI, state order) for this solve only: the bounds of the first node are
        inputs of the built program, so a new initial state needs no rebuild (re-planning from
        a measured state); ``initial_controls`` (control index -> value, SI) fixes controls of
        the first control sample the same way. ``final_time_max_s`` lowers the upper bound of
        a free final time for this solve only [s], ``final_time_min_s`` raises its lower bound
        (never above the upper one).

        Raises
        ------
        PlannerError
            When IPOPT's status is not a converged one; the error carries the status.
        ValueError
            For a guess that does not fit the problem or an unknown constant.

        """
        nlp = self.nlp
        lbw, ubw = nlp.lbw, nlp.ubw
        bounded = final_time_max_s is not None or final_time_min_s is not None
        if initial_state is not None or initial_controls or bounded:
            lbw, ubw = lbw.copy(), ubw.copy()
        if bounded and nlp.final_time_index >= 0:
            tf = self.problem.final_time
            k = nlp.final_time_index
            if final_time_max_s is not None:
                ubw[k] = max(lbw[k], min(ubw[k], (float(final_time_max_s) - tf.offset)
                                         / tf.scale))
            if final_time_min_s is not None:
                lbw[k] = min(ubw[k], max(lbw[k], (float(final_time_min_s) - tf.offset)
                                         / tf.scale))
        if initial_state is not None:
            xs, xo = self.problem.scales('states')
            first = nlp.state_index[0]
            lbw[first] = ubw[first] = (np.asarray(initial_state, dtype=float) - xo) / xs
        us, uo = self.problem.scales('controls')
        for index, value in (initial_controls or {}).items():
            position = nlp.control_index[0][index]
            lbw[position] = ubw[position] = (float(value) - uo[index]) / us[index]
        w0 = np.clip(self.initial_point(guess), lbw, ubw)
        c = self.problem.constant_vector(constants)
        args: dict[str, Any] = {'x0': w0, 'lbx': lbw, 'ubx': ubw, 'lbg': nlp.lbg,
                                'ubg': nlp.ubg, 'p': c}
        solution = self._run(args, c, on_iteration)
        status, iterations = solution.status, solution.iterations
        if not solution.success:
            worst = max(solution.violations.items(), key=lambda kv: kv[1], default=('none', 0.0))
            finite = np.all(np.isfinite(solution.decision)) and math.isfinite(solution.objective)
            reason = status if finite else f'{status}, non-finite values'
            raise PlannerError(
                f'{self.problem.name}: IPOPT did not converge ({reason}) after {iterations} '
                f'iterations with {nlp.transcription}; largest scaled constraint violation '
                f'{solution.constraint_violation:.3g} (worst: {worst[0]} {worst[1]:.3g})',
                status, iterations, solution)
        return solution

    def _run(self, args: Mapping[str, Any], constants: np.ndarray,
             on_iteration: Callable[[IterationReport], Any] | None) -> OcpSolution:
        """
        Run IPOPT on ``args`` (``nlpsol`` inputs), ``on_iteration`` receiving its iterations.

        Returns the solution with IPOPT's status, converged or not (the callers raise).
        """
        self._on_iteration, self._iteration = on_iteration, 0
        start = time.perf_counter()
        try:
            out = self._solver(**args)
        finally:
            self._on_iteration = None
        wall = time.perf_counter() - start
        stats = self._solver.stats()
        status = str(stats.get('return_status', 'unknown'))
        iterations = int(stats.get('iter_count', -1))
        return self._solution(out, constants, status, iterations, wall, stats)

    def _solution(self, out: Mapping[str, Any], constants: np.ndarray, status: str,
                  iterations: int, wall: float, stats: Mapping[str, Any]) -> OcpSolution:
        nlp, p = self.nlp, self.problem
        w = np.asarray(out['x'], dtype=float).reshape(-1)
        g = np.asarray(out['g'], dtype=float).reshape(-1)
        states, controls, parameters, final_time = nlp.unpack(w)
        excess_g = np.maximum(np.maximum(nlp.lbg - g, g - nlp.ubg), 0.0) if g.size else g
        excess_w = np.maximum(np.maximum(nlp.lbw - w, w - nlp.ubw), 0.0)
        violations = {name: float(np.max(excess_g[rows] * factor)) if excess_g[rows].size else
                      0.0 for name, rows, factor in nlp.groups}
        violations['variable bounds'] = float(np.max(excess_w)) if excess_w.size else 0.0
        largest = max(float(np.max(excess_g)) if excess_g.size else 0.0,
                      violations['variable bounds'])
        timings = {key: float(value) for key, value in stats.items()
                   if key.startswith('t_wall_') and isinstance(value, (int, float))}
        tf = final_time
        objective = float(out['f']) * p.objective_scale
        accepted = CONVERGED + (ACCEPTABLE if self.settings.accept_acceptable else ())
        success = (status in accepted and bool(np.all(np.isfinite(w)))
                   and math.isfinite(objective))
        return OcpSolution(
            problem_name=p.name, transcription=nlp.transcription, state_names=p.state_names,
            control_names=p.control_names, parameter_names=p.parameter_names,
            constant_names=p.constant_names, time_s=nlp.state_tau * tf, states=states,
            control_time_s=nlp.control_tau * tf, controls=controls, parameters=parameters,
            constants=constants.copy(), final_time_s=tf,
            objective=objective, status=status, success=success, iterations=iterations,
            solve_time_s=wall, build_time_s=self.build_time_s, constraint_violation=largest,
            violations=violations, timings=timings, decision=w,
            multipliers_x=np.asarray(out['lam_x'], dtype=float).reshape(-1),
            multipliers_g=np.asarray(out['lam_g'], dtype=float).reshape(-1),
            _states_at=nlp.interpolate_states, _controls_at=nlp.interpolate_controls)


def solve_ocp(problem: OptimalControlProblem, guess: GuessLike,
              transcription: Transcription | None = None,
              settings: IpoptSettings | None = None,
              constants: Mapping[str, float] | None = None) -> OcpSolution:
    """Build an :class:`OcpSolver` and solve once (see :meth:`OcpSolver.solve`)."""
    return OcpSolver(problem, transcription, settings).solve(guess, constants)
