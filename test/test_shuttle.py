# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Betts' Space Shuttle maximum-crossrange reentry under both transcriptions (Betts, sec. 6.1)."""

import functools
import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.planner import (continuation, MultipleShooting, OcpSolver, PlannerError,
                                         RadauCollocation)
from aeroassist_ros.core.planner.problems import shuttle
from aeroassist_ros.core.planner.problems.shuttle import final_latitude_deg, ShuttleSettings
import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

CASES = ('unconstrained', 'heat_limited')
TRANSCRIPTIONS = {
    'radau': lambda: RadauCollocation(intervals=50, degree=3),
    'shooting': lambda: MultipleShooting(intervals=150, substeps=2, control='linear'),
}
BTU_FT2_S = shuttle.BTU_FT2_S_W_M2
#: The published optimum, typed here from the book (not imported from the code it checks):
#: J. T. Betts, Practical Methods for Optimal Control and Estimation Using Nonlinear
#: Programming, 2nd ed., SIAM, 2010, section 6.1 (Examples 6.1 and 6.2: maximum crossrange,
#: then with the heat rate <= 70 BTU/ft^2/s): final latitude [deg] and final time [s].
BETTS_FINAL_LATITUDE_DEG = {'unconstrained': 34.1412, 'heat_limited': 30.6255}
BETTS_FINAL_TIME_S = {'unconstrained': 2008.59, 'heat_limited': 2198.67}


@functools.lru_cache(maxsize=None)
def solved(case, transcription):
    """Solve one case with one transcription from the documented guess (cached per module)."""
    settings = ShuttleSettings(limit_heat_rate=case == 'heat_limited')
    problem = shuttle.shuttle_problem(settings)
    solver = OcpSolver(problem, TRANSCRIPTIONS[transcription]())
    return solver.solve(shuttle.shuttle_guess(problem, settings))


def random_points(count, seed=1):
    """States and controls spread over the flight envelope (SI)."""
    rng = np.random.default_rng(seed)
    x = np.column_stack([
        rng.uniform(80_000, 260_000, count) * shuttle.FT_M, rng.uniform(0.0, 1.5, count),
        rng.uniform(-0.6, 0.6, count), rng.uniform(2_500, 25_600, count) * shuttle.FT_M,
        rng.uniform(-0.2, 0.1, count), rng.uniform(-1.5, 1.5, count)])
    u = np.column_stack([rng.uniform(0.0, 0.6, count), rng.uniform(-1.5, 0.0, count)])
    return x, u


# -- model data ------------------------------------------------------------------------------

def test_si_constants_reproduce_independent_values():
    """The unit conversions are checked against facts that do not come from Betts' table."""
    # Betts' sea-level density, 0.002378 slug/ft^3, is the US Standard Atmosphere's 1.225 kg/m^3.
    assert shuttle.DENSITY_SEA_LEVEL_KG_M3 == pytest.approx(1.225, rel=1e-3)
    # Surface gravity of Betts' Earth lies within the range of real sea-level gravity.
    assert 9.78 < shuttle.EARTH_MU_M3_S2 / shuttle.EARTH_RADIUS_M ** 2 < 9.84
    # The radius is the mean Earth radius (6371 km) to 0.01 %.
    assert shuttle.EARTH_RADIUS_M == pytest.approx(6_371_000.0, rel=1e-4)
    # 203,000 lb of weight is 92,079 kg of mass.
    assert shuttle.MASS_KG == pytest.approx(203_000 * 0.45359237, rel=1e-4)
    # 1 BTU/ft^2/s = 1.1357 W/cm^2.
    assert BTU_FT2_S / 1e4 == pytest.approx(1.1357, rel=1e-4)


def test_heat_rate_matches_the_correlation_in_english_units():
    h_ft, v_ft_s, alpha_deg = 150_000.0, 20_000.0, 30.0
    q_a = 1.0672181 - 0.19213774e-1 * alpha_deg + 0.21286289e-3 * alpha_deg ** 2 \
        - 0.10117249e-5 * alpha_deg ** 3
    q_r = 17700 * math.sqrt(0.002378 * math.exp(-h_ft / 23800)) * (1e-4 * v_ft_s) ** 3.07
    q = shuttle.heat_rate_W_m2(h_ft * shuttle.FT_M, v_ft_s * shuttle.FT_M,
                               math.radians(alpha_deg))
    assert q / BTU_FT2_S == pytest.approx(q_a * q_r, rel=1e-12)


def test_numeric_and_symbolic_dynamics_agree_and_jacobian_matches_finite_differences():
    problem = shuttle.shuttle_problem()
    x_sym, u_sym = ca.SX.sym('x', 6), ca.SX.sym('u', 2)
    jac = ca.Function('dynamics_jacobian', [x_sym, u_sym], [ca.jacobian(
        problem.dynamics(x_sym, u_sym, ca.SX(0, 1), problem.constant_defaults),
        ca.vertcat(x_sym, u_sym))])
    xs, us = random_points(20)
    for x, u in zip(xs, us):
        numeric = shuttle.dynamics(x, u)
        symbolic = np.asarray(problem.dynamics(x, u, [], problem.constant_defaults)).ravel()
        np.testing.assert_allclose(symbolic, numeric, rtol=1e-12, atol=1e-12)
        z = np.concatenate([x, u])
        steps = 1e-6 * np.maximum(np.abs(z), 1.0)
        fd = np.column_stack([
            (shuttle.dynamics(*np.split(z + e, [6])) - shuttle.dynamics(*np.split(z - e, [6])))
            / (2 * e[k]) for k, e in enumerate(np.diag(steps))])
        exact = np.asarray(jac(x, u))
        np.testing.assert_allclose(exact, fd, rtol=1e-5, atol=1e-9 * np.abs(exact).max())


# -- Betts' results --------------------------------------------------------------------------

@pytest.mark.parametrize('transcription', sorted(TRANSCRIPTIONS))
@pytest.mark.parametrize('case', CASES)
def test_final_latitude_and_time_match_betts(case, transcription):
    solution = solved(case, transcription)
    assert solution.success
    assert final_latitude_deg(solution) == pytest.approx(BETTS_FINAL_LATITUDE_DEG[case],
                                                         rel=1e-3)
    assert solution.final_time_s == pytest.approx(BETTS_FINAL_TIME_S[case], rel=1e-3)
    assert solution.objective == pytest.approx(-math.radians(final_latitude_deg(solution)))
    final = solution.final_state
    assert final['altitude_m'] == pytest.approx(80_000 * shuttle.FT_M, rel=1e-9)
    assert final['speed_m_s'] == pytest.approx(2_500 * shuttle.FT_M, rel=1e-9)
    assert final['flight_path_angle_rad'] == pytest.approx(math.radians(-5.0), rel=1e-9)


@pytest.mark.parametrize('case', CASES)
def test_transcriptions_agree(case):
    radau, shooting = solved(case, 'radau'), solved(case, 'shooting')
    assert final_latitude_deg(radau) == pytest.approx(final_latitude_deg(shooting), rel=1e-3)
    assert radau.final_time_s == pytest.approx(shooting.final_time_s, rel=1e-3)
    t = np.linspace(0.0, min(radau.final_time_s, shooting.final_time_s), 50)
    altitude_gap = radau.states_at(t)[:, 0] - shooting.states_at(t)[:, 0]
    assert np.max(np.abs(altitude_gap)) < 0.01 * (260_000 - 80_000) * shuttle.FT_M


def test_heat_rate_limit_is_active_and_respected():
    limit = 70.0
    for transcription in TRANSCRIPTIONS:
        solution = solved('heat_limited', transcription)
        # Constraint points: Radau collocation points, shooting edges.
        states = solution.states[1:] if transcription == 'radau' else solution.states
        alpha = solution.controls_at(solution.time_s[1:] if transcription == 'radau'
                                     else solution.time_s)[:, 0]
        q = shuttle.heat_rate_W_m2(states[:, 0], states[:, 3], alpha) / BTU_FT2_S
        assert np.max(q) <= limit * (1 + 1e-6)
        assert np.max(q) >= limit * (1 - 1e-4)
    free = solved('unconstrained', 'radau')
    q_free = shuttle.heat_rate_W_m2(free.states[1:, 0], free.states[1:, 3],
                                    free.controls[:, 0]) / BTU_FT2_S
    assert np.max(q_free) > 2 * limit


@pytest.mark.parametrize('transcription', sorted(TRANSCRIPTIONS))
@pytest.mark.parametrize('case', CASES)
def test_controls_fly_the_trajectory_when_integrated(case, transcription):
    """Integrating the ODE accurately under the interpolated controls reaches the target."""
    solution = solved(case, transcription)
    flight = solve_ivp(lambda t, x: shuttle.dynamics(x, solution.controls_at(t)[0]),
                       (0.0, solution.final_time_s), solution.states[0], method='DOP853',
                       rtol=1e-9, atol=1e-9)
    assert flight.success
    final = flight.y[:, -1]
    assert abs(final[0] / shuttle.FT_M - 80_000) < 0.01 * (260_000 - 80_000)
    assert abs(final[3] / shuttle.FT_M - 2_500) < 0.01 * (25_600 - 2_500)
    assert math.degrees(final[2]) == pytest.approx(final_latitude_deg(solution), rel=1e-3)


def test_continuation_in_the_heat_rate_limit_reaches_betts():
    settings = ShuttleSettings(limit_heat_rate=True)
    problem = shuttle.shuttle_problem(settings)
    solver = OcpSolver(problem, RadauCollocation(intervals=50, degree=3))
    limits = [150.0, 100.0, 70.0]
    solutions = continuation(solver, 'heat_rate_limit_W_m2', [q * BTU_FT2_S for q in limits],
                             shuttle.shuttle_guess(problem, settings))
    latitudes = [final_latitude_deg(s) for s in solutions]
    # A tighter limit can only cost crossrange, and 70 BTU/ft^2/s is Betts' case.
    assert latitudes[0] > latitudes[1] > latitudes[2]
    assert latitudes[0] <= BETTS_FINAL_LATITUDE_DEG['unconstrained'] * (1 + 1e-4)
    assert latitudes[2] == pytest.approx(BETTS_FINAL_LATITUDE_DEG['heat_limited'], rel=1e-3)


def test_settings_are_validated():
    with pytest.raises(ConfigError, match='bank_angle_min_deg'):
        ShuttleSettings(bank_angle_min_deg=10.0, bank_angle_max_deg=1.0)
    with pytest.raises(ConfigError, match='guess_final_time_s'):
        ShuttleSettings(guess_final_time_s=9000.0)


def test_every_ipopt_iteration_is_reported_and_a_request_stops_the_solve():
    """``on_iteration`` sees every iterate; True stops IPOPT; reporting changes no iterate."""
    problem = shuttle.shuttle_problem()
    solver = OcpSolver(problem, RadauCollocation(intervals=20, degree=3))
    guess = shuttle.shuttle_guess(problem)
    reports = []
    solution = solver.solve(guess, on_iteration=reports.append)
    assert [r.iteration for r in reports] == list(range(solution.iterations + 1))
    assert reports[-1].objective == pytest.approx(solution.objective, rel=1e-12)
    assert reports[-1].constraint_violation == pytest.approx(solution.constraint_violation,
                                                             abs=1e-12)
    assert reports[0].constraint_violation > 1e3 * reports[-1].constraint_violation
    np.testing.assert_array_equal(solver.solve(guess).decision, solution.decision)
    with pytest.raises(PlannerError) as stopped:
        solver.solve(guess, on_iteration=lambda report: report.iteration >= 3)
    assert stopped.value.status == 'User_Requested_Stop'
    assert stopped.value.iterations == 3
