# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The optimal-control builder on problems with analytic solutions, under both transcriptions."""

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.planner import (BoundaryConstraint, continuation, InitialGuess,
                                         IpoptSettings, make_transcription, multi_start,
                                         MultipleShooting, OcpSolver, OptimalControlProblem,
                                         PathConstraint, PlannerError, PlannerSettings,
                                         RadauCollocation, solve_ocp, TranscriptionSettings,
                                         Variable)
from aeroassist_ros.core.planner.transcription import radau_matrices
import casadi as ca
import numpy as np
import pytest

TRANSCRIPTIONS = {
    'radau': lambda: RadauCollocation(intervals=20, degree=3),
    'radau_mx': lambda: RadauCollocation(intervals=20, degree=3, symbolic='MX'),
    'shooting_constant': lambda: MultipleShooting(intervals=40, substeps=2),
    'shooting_linear': lambda: MultipleShooting(intervals=40, substeps=2, control='linear'),
    'shooting_sx': lambda: MultipleShooting(intervals=40, substeps=2, control='linear',
                                            symbolic='SX'),
}


def double_integrator(**kwargs):
    """Build x' = v, v' = u (SI), the workhorse of the analytic tests."""
    states = [Variable('position_m', 'm'), Variable('speed_m_s', 'm/s')]
    controls = [kwargs.pop('control', Variable('acceleration_m_s2', 'm/s^2'))]
    return OptimalControlProblem(states=states, controls=controls,
                                 dynamics=lambda x, u, p, *c: ca.vertcat(x[1], u[0]), **kwargs)


# -- Radau matrices --------------------------------------------------------------------------

@pytest.mark.parametrize('degree', [1, 2, 3, 5, 8])
def test_radau_quadrature_and_differentiation_are_exact_on_polynomials(degree):
    nodes, diff, weights = radau_matrices(degree)
    assert nodes[0] == 0.0 and nodes[-1] == pytest.approx(1.0)
    for k in range(2 * degree - 1):  # Radau quadrature: exact to degree 2d - 2
        assert weights @ nodes[1:] ** k == pytest.approx(1.0 / (k + 1), rel=1e-12)
    for k in range(degree + 1):  # the derivative of the interpolant of degree d
        expected = k * nodes[1:] ** (k - 1) if k else np.zeros(degree)
        np.testing.assert_allclose(diff @ nodes ** k, expected, atol=1e-10)


# -- minimum energy: x(t) = 3t^2 - 2t^3, u = 6 - 12 t, J = 6 (Bryson & Ho, section 2.7) -------

@pytest.mark.parametrize('name', sorted(set(TRANSCRIPTIONS) - {'shooting_constant'}))
def test_minimum_energy_transfer_matches_the_analytic_solution(name):
    problem = double_integrator(final_time=1.0,
                                initial_state={'position_m': 0.0, 'speed_m_s': 0.0},
                                final_state={'position_m': 1.0, 'speed_m_s': 0.0},
                                lagrange=lambda x, u, p: 0.5 * u[0] ** 2)
    solution = solve_ocp(problem, InitialGuess.linear(problem, 1.0), TRANSCRIPTIONS[name]())
    assert solution.success and solution.status == 'Solve_Succeeded'
    # Cubic states and linear controls are represented exactly by both transcriptions.
    assert solution.objective == pytest.approx(6.0, rel=1e-8)
    t = np.array([0.13, 0.5, 0.71, 0.999])
    np.testing.assert_allclose(solution.states_at(t)[:, 0], 3 * t ** 2 - 2 * t ** 3, atol=1e-8)
    np.testing.assert_allclose(solution.states_at(t)[:, 1], 6 * t - 6 * t ** 2, atol=1e-8)
    inner = t[(t >= solution.control_time_s[0]) & (t <= solution.control_time_s[-1])]
    np.testing.assert_allclose(solution.controls_at(inner)[:, 0], 6 - 12 * inner, atol=1e-7)
    assert solution.constraint_violation < 1e-8


def test_piecewise_constant_shooting_converges_to_the_analytic_cost():
    problem = double_integrator(final_time=1.0,
                                initial_state={'position_m': 0.0, 'speed_m_s': 0.0},
                                final_state={'position_m': 1.0, 'speed_m_s': 0.0},
                                lagrange=lambda x, u, p: 0.5 * u[0] ** 2)
    guess = InitialGuess.linear(problem, 1.0)
    errors = [solve_ocp(problem, guess, MultipleShooting(n, 1)).objective - 6.0
              for n in (10, 20, 40)]
    assert all(e > 0 for e in errors)  # a restricted control space costs more
    # Piecewise-constant controls: the cost error falls as 1/N^2.
    assert errors[0] / errors[1] == pytest.approx(4.0, rel=0.05)
    assert errors[1] / errors[2] == pytest.approx(4.0, rel=0.05)


# -- minimum time with |u| <= 1: bang-bang, t_f = 2, switch at t = 1 ---------------------------

def minimum_time_problem():
    """Rest to rest over 1 m in least time with |u| <= 1 m/s^2: t_f = 2 s (bang-bang)."""
    return double_integrator(
        control=Variable('acceleration_m_s2', 'm/s^2', -1.0, 1.0),
        final_time=Variable('final_time_s', 's', 0.1, 10.0, 1.0),
        initial_state={'position_m': 0.0, 'speed_m_s': 0.0},
        final_state={'position_m': 1.0, 'speed_m_s': 0.0},
        mayer=lambda x0, xf, p, tf: tf)


@pytest.mark.parametrize('name', ['radau', 'shooting_constant'])
def test_minimum_time_is_bang_bang_with_free_final_time(name):
    # The switch falls on a mesh edge (even number of equal intervals), where both
    # transcriptions represent a discontinuous control exactly.
    problem = minimum_time_problem()
    guess = InitialGuess.linear(problem, 3.0)
    solution = solve_ocp(problem, guess, TRANSCRIPTIONS[name]())
    assert solution.final_time_s == pytest.approx(2.0, rel=1e-6)
    assert solution.objective == pytest.approx(2.0, rel=1e-6)
    u = solution.controls_at(np.array([0.2, 0.8, 1.2, 1.8]))[:, 0]
    np.testing.assert_allclose(u, [1.0, 1.0, -1.0, -1.0], atol=1e-4)


def test_final_time_bounds_of_one_solve_hold_for_that_solve_only():
    """Minimum time (optimum 2 s) under a lower bound of 3 s, an upper one of 2.5 s, none."""
    problem = minimum_time_problem()
    solver = OcpSolver(problem, TRANSCRIPTIONS['radau']())
    guess = InitialGuess.linear(problem, 3.0)
    assert solver.solve(guess, final_time_min_s=3.0).final_time_s == pytest.approx(3.0)
    assert solver.solve(guess, final_time_max_s=2.5).final_time_s == pytest.approx(2.0)
    with pytest.raises(PlannerError):
        solver.solve(guess, final_time_max_s=1.5)  # shorter than the fastest transfer
    assert solver.solve(guess).final_time_s == pytest.approx(2.0, rel=1e-6)


# -- a static parameter in a boundary condition, no control: a vertical throw -----------------

def test_static_parameter_in_boundary_condition():
    """Smallest launch speed p to reach height 1 under unit gravity: p = sqrt(2) at t = p."""
    problem = OptimalControlProblem(
        states=[Variable('height_m', 'm'), Variable('speed_m_s', 'm/s')], controls=[],
        parameters=[Variable('launch_speed_m_s', 'm/s', 0.0, 10.0)],
        dynamics=lambda x, u, p: ca.vertcat(x[1], -1.0),
        final_time=Variable('final_time_s', 's', 0.1, 10.0),
        initial_state={'height_m': 0.0}, final_state={'height_m': 1.0},
        boundary_constraints=[BoundaryConstraint(
            'launch', lambda x0, xf, p, tf: x0[1] - p[0], unit='m/s')],
        mayer=lambda x0, xf, p, tf: p[0])
    guess = InitialGuess.linear(problem, 1.0, initial={'speed_m_s': 2.0},
                                final={'speed_m_s': 0.0}, parameters={'launch_speed_m_s': 2.0})
    for transcription in (RadauCollocation(10, 3), MultipleShooting(10, 2)):
        solution = solve_ocp(problem, guess, transcription)
        assert solution.parameter('launch_speed_m_s') == pytest.approx(math.sqrt(2), rel=1e-6)
        assert solution.final_time_s == pytest.approx(math.sqrt(2), rel=1e-5)
        assert solution.violations['launch'] < 1e-8


# -- a state path constraint and continuation in a constant -----------------------------------

def bryson_ho_problem():
    """Bryson & Ho section 3.11: x <= l with l a constant; J = 4 / (9 l) for l <= 1/6."""
    return double_integrator(
        final_time=1.0, constants={'limit_m': 1.0 / 9.0},
        initial_state={'position_m': 0.0, 'speed_m_s': 1.0},
        final_state={'position_m': 0.0, 'speed_m_s': -1.0},
        path_constraints=[PathConstraint('position_limit', lambda x, u, p, c: x[0] - c[0],
                                         upper=0.0, unit='m')],
        lagrange=lambda x, u, p, c: 0.5 * u[0] ** 2)


@pytest.mark.parametrize('name', ['radau', 'shooting_linear'])
def test_state_constrained_problem_matches_bryson_ho(name):
    problem = bryson_ho_problem()
    transcription = (RadauCollocation(45, 3) if name == 'radau'
                     else MultipleShooting(90, 2, 'linear'))
    solution = solve_ocp(problem, InitialGuess.linear(problem, 1.0), transcription)
    assert solution.objective == pytest.approx(4.0, rel=2e-3)
    assert np.max(solution.states[:, 0]) <= 1.0 / 9.0 + 1e-8
    # The constrained arc is [3l, 1 - 3l] = [1/3, 2/3] with x = l and u = 0 on it.
    np.testing.assert_allclose(solution.states_at(np.array([0.4, 0.5, 0.6]))[:, 0], 1.0 / 9.0,
                               atol=1e-4)


def test_continuation_steps_a_constant_without_rebuilding():
    problem = bryson_ho_problem()
    solver = OcpSolver(problem, RadauCollocation(45, 3))
    limits = [1.0 / 6.0, 1.0 / 8.0, 1.0 / 10.0, 1.0 / 12.0]
    solutions = continuation(solver, 'limit_m', limits, InitialGuess.linear(problem, 1.0))
    assert len(solutions) == len(limits)
    for limit, solution in zip(limits, solutions):
        assert solution.constants[0] == limit
        assert solution.objective == pytest.approx(4.0 / (9.0 * limit), rel=3e-3)
    assert all(s.build_time_s == solver.build_time_s for s in solutions)


# -- multi-start keeps the better of two local optima -----------------------------------------

def two_optima_problem():
    """
    Build x' = u, x(0) = 0, t_f = 1, J = integral u^2 / 2 + 10 (x_f^2 - 1)^2 + x_f / 2.

    For a given x_f the cheapest control is u = x_f, so J(x_f) = x_f^2 / 2 + 10 (x_f^2 - 1)^2
    + x_f / 2, with local minima at the roots of 40 x^3 - 39 x + 1/2 near -1 and +1.
    """
    return OptimalControlProblem(
        name='two optima: a double well', states=[Variable('x_m', 'm')],
        controls=[Variable('u_m_s', 'm/s')],
        dynamics=lambda x, u, p: u, final_time=1.0, initial_state={'x_m': 0.0},
        lagrange=lambda x, u, p: 0.5 * u[0] ** 2,
        mayer=lambda x0, xf, p, tf: 10 * (xf[0] ** 2 - 1) ** 2 + 0.5 * xf[0])


def test_multi_start_keeps_the_best_local_optimum():
    problem = two_optima_problem()
    roots = np.sort(np.roots([40.0, 0.0, -39.0, 0.5]).real)
    cost = lambda x: 0.5 * x ** 2 + 10 * (x ** 2 - 1) ** 2 + 0.5 * x  # noqa: E731
    solver = OcpSolver(problem, RadauCollocation(5, 2))
    guesses = {'toward +1': InitialGuess.linear(problem, 1.0, final={'x_m': 1.0}),
               'toward -1': InitialGuess.linear(problem, 1.0, final={'x_m': -1.0})}
    result = multi_start(solver, guesses)
    found = {a.label: a.solution.state('x_m')[-1] for a in result.attempts}
    assert found['toward +1'] == pytest.approx(roots[2], rel=1e-7)
    assert found['toward -1'] == pytest.approx(roots[0], rel=1e-7)
    assert result.best_label == 'toward -1'
    assert result.best.objective == pytest.approx(cost(roots[0]), rel=1e-7)
    assert cost(roots[0]) < cost(roots[2])


# -- failures are errors carrying IPOPT's status ----------------------------------------------

def infeasible_problem():
    """Reach x = 5 in 1 s at speed at most 1: no solution."""
    return OptimalControlProblem(
        states=[Variable('x_m', 'm')], controls=[Variable('u_m_s', 'm/s', -1.0, 1.0)],
        dynamics=lambda x, u, p: u, final_time=1.0, initial_state={'x_m': 0.0},
        final_state={'x_m': 5.0}, lagrange=lambda x, u, p: u[0] ** 2)


def test_infeasible_problem_raises_planner_error_with_status():
    problem = infeasible_problem()
    with pytest.raises(PlannerError) as caught:
        solve_ocp(problem, InitialGuess.linear(problem, 1.0), RadauCollocation(10, 3))
    error = caught.value
    assert error.status == 'Infeasible_Problem_Detected'
    assert 'Infeasible_Problem_Detected' in str(error)
    assert error.iterate is not None and not error.iterate.success
    assert error.iterate.violations['dynamics'] > 1e-3 or \
        error.iterate.violations['variable bounds'] > 1e-3


def test_iteration_limit_raises_planner_error():
    problem = bryson_ho_problem()
    solver = OcpSolver(problem, RadauCollocation(20, 3), IpoptSettings(max_iterations=2))
    with pytest.raises(PlannerError) as caught:
        solver.solve(InitialGuess.linear(problem, 1.0))
    assert caught.value.status == 'Maximum_Iterations_Exceeded'
    assert caught.value.iterations == 2


def test_multi_start_with_no_converged_start_raises():
    problem = infeasible_problem()
    solver = OcpSolver(problem, RadauCollocation(5, 2))
    with pytest.raises(PlannerError, match='no start converged'):
        multi_start(solver, [InitialGuess.linear(problem, 1.0)] * 2)


# -- reuse of solutions and of casadi.Function models -----------------------------------------

def test_solution_seeds_another_transcription():
    problem = bryson_ho_problem()
    first = solve_ocp(problem, InitialGuess.linear(problem, 1.0), RadauCollocation(30, 3))
    second = solve_ocp(problem, first, MultipleShooting(60, 2, 'linear'))
    assert second.objective == pytest.approx(first.objective, rel=3e-3)
    assert second.iterations < first.iterations


def test_casadi_function_dynamics_are_accepted():
    x, u, p = ca.SX.sym('x', 2), ca.SX.sym('u'), ca.SX.sym('p', 0)
    f = ca.Function('f', [x, u, p], [ca.vertcat(x[1], u)])
    problem = OptimalControlProblem(
        states=[Variable('x', 'm'), Variable('v', 'm/s')], controls=[Variable('u', 'm/s^2')],
        dynamics=f, final_time=1.0, initial_state={'x': 0.0, 'v': 0.0},
        final_state={'x': 1.0, 'v': 0.0}, lagrange=lambda x, u, p: 0.5 * u[0] ** 2)
    solution = solve_ocp(problem, InitialGuess.linear(problem, 1.0), RadauCollocation(4, 3))
    assert solution.objective == pytest.approx(6.0, rel=1e-9)


def test_guess_from_function_and_arrays():
    problem = double_integrator(final_time=1.0,
                                initial_state={'position_m': 0.0, 'speed_m_s': 0.0},
                                final_state={'position_m': 1.0, 'speed_m_s': 0.0},
                                lagrange=lambda x, u, p: 0.5 * u[0] ** 2)
    guess = InitialGuess.from_function(lambda t: ([3 * t ** 2 - 2 * t ** 3, 6 * t - 6 * t ** 2],
                                                  [6 - 12 * t]), 1.0, samples=201)
    solution = solve_ocp(problem, guess, RadauCollocation(10, 3))
    assert solution.objective == pytest.approx(6.0, rel=1e-9)
    assert solution.iterations <= 2


# -- bad input is named -----------------------------------------------------------------------

def test_bad_declarations_name_the_problem():
    with pytest.raises(ValueError, match='lower bound 2.0 exceeds upper bound 1.0'):
        Variable('x', lower=2.0, upper=1.0)
    with pytest.raises(ValueError, match='scale'):
        Variable('x', scale=0.0)
    with pytest.raises(ValueError, match="unknown state 'z'"):
        double_integrator(final_time=1.0, initial_state={'z': 0.0},
                          lagrange=lambda x, u, p: u[0] ** 2)
    with pytest.raises(ValueError, match='dynamics: returns 1 values, expected 2'):
        OptimalControlProblem(states=[Variable('a'), Variable('b')], controls=[Variable('u')],
                              dynamics=lambda x, u, p: u, final_time=1.0,
                              lagrange=lambda x, u, p: u[0] ** 2)
    with pytest.raises(ValueError, match='mayer and/or a lagrange'):
        double_integrator(final_time=1.0)
    with pytest.raises(ValueError, match='outside the state bounds'):
        OptimalControlProblem(states=[Variable('a', lower=0.0)], controls=[],
                              dynamics=lambda x, u, p: x, final_time=1.0,
                              initial_state={'a': -1.0}, mayer=lambda x0, xf, p, tf: xf[0])
    foreign = ca.SX.sym('foreign')
    with pytest.raises(ValueError, match='depends on symbols that are not its inputs'):
        OptimalControlProblem(states=[Variable('a')], controls=[],
                              dynamics=lambda x, u, p: x * foreign, final_time=1.0,
                              mayer=lambda x0, xf, p, tf: xf[0])
    with pytest.raises(ValueError, match='evaluating on CasADi symbols failed'):
        OptimalControlProblem(states=[Variable('a')], controls=[],
                              dynamics=lambda x, u, p: x[5], final_time=1.0,
                              mayer=lambda x0, xf, p, tf: xf[0])


def test_bad_guess_and_constants_are_named():
    problem = bryson_ho_problem()
    solver = OcpSolver(problem, RadauCollocation(5, 2))
    wrong = InitialGuess(time_s=[0.0, 1.0], states=np.zeros((2, 3)), controls=np.zeros((2, 1)),
                         final_time_s=1.0)
    with pytest.raises(ValueError, match='initial guess has 3 states, the problem has 2'):
        solver.solve(wrong)
    with pytest.raises(ValueError, match="unknown constant 'limit'"):
        solver.solve(InitialGuess.linear(problem, 1.0), constants={'limit': 0.1})
    with pytest.raises(ValueError, match='increasing'):
        InitialGuess(time_s=[1.0, 0.0], states=np.zeros((2, 2)), controls=np.zeros((2, 1)),
                     final_time_s=1.0)
    with pytest.raises(ValueError, match='needs the final value of state position_m'):
        InitialGuess.linear(double_integrator(final_time=1.0, lagrange=lambda x, u, p: u[0]),
                            1.0, initial={'position_m': 0.0, 'speed_m_s': 0.0})


def test_settings_are_declared_and_validated():
    with pytest.raises(ConfigError, match='linear_solver'):
        IpoptSettings(linear_solver='magic')
    with pytest.raises(ConfigError, match='tolerance'):
        IpoptSettings(tolerance=-1.0)
    names = {p.name for p in IpoptSettings.declarations()}
    assert {'tolerance', 'max_iterations', 'linear_solver', 'hessian'} <= names
    assert isinstance(make_transcription(TranscriptionSettings(method='multiple_shooting')),
                      MultipleShooting)
    radau = make_transcription(intervals=10, degree=4)
    assert isinstance(radau, RadauCollocation) and radau.collocation_points == 40
    with pytest.raises(ConfigError, match='method'):
        TranscriptionSettings(method='euler')
    settings = PlannerSettings.from_mapping(
        {'transcription': {'method': 'multiple_shooting', 'intervals': 20, 'control': 'linear'},
         'ipopt': {'tolerance': 1e-9}})
    with pytest.raises(ConfigError, match='transcription.intervals'):
        PlannerSettings.from_mapping({'transcription': {'intervals': 0}})
    problem = bryson_ho_problem()
    solver = OcpSolver.from_settings(problem, settings)
    assert isinstance(solver.transcription, MultipleShooting)
    assert solver.settings.tolerance == 1e-9
    solution = solver.solve(InitialGuess.linear(problem, 1.0))
    assert solution.objective == pytest.approx(4.0, rel=2e-2)


def test_ipopt_runs_on_one_blas_thread_whatever_the_environment():
    """
    A solver pins CasADi's OpenBLAS to one thread (core.numerics.blas), even when started with 2.

    With two threads the 10 deg plan ends 7e-5 s from its one-thread twin: the pin is what
    makes a graph run, its core-only run and a campaign run (Dask's workers start with one
    thread) give the same plan.
    """
    import os
    import subprocess
    import sys
    script = ('from aeroassist_ros.core.numerics.blas import casadi_blas_threads\n'
              'before = casadi_blas_threads()\n'
              'import test_planner_ocp as t\n'
              'from aeroassist_ros.core.planner.solve import OcpSolver\n'
              'OcpSolver(t.double_integrator(final_time=1.0, lagrange=lambda x, u, p: u[0] ** 2),'
              ' t.TRANSCRIPTIONS["radau"]())\n'
              'print(before, casadi_blas_threads())\n')
    env = dict(os.environ, OPENBLAS_NUM_THREADS='2',
               PYTHONPATH=os.pathsep.join([os.path.dirname(__file__),
                                           os.environ.get('PYTHONPATH', '')]))
    done = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True,
                          env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    before, after = done.stdout.split()
    if before == 'None':
        pytest.skip('this CasADi has no bundled OpenBLAS')
    assert (before, after) == ('2', '1')
