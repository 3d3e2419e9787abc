# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
First and second derivatives of the real models against central finite differences.

IPOPT runs on CasADi's exact gradients, Jacobians and Hessians of the models the planner and the
inverse simulation use: US76 (the B-spline with its refined knots around the layer bases), the
whole aerodynamic model (Table 1, the panel correction, the control surfaces, the extension
outside the table), the heating, the rigid-body and point-mass right-hand sides, and the
transcribed plane-change program. Each is checked here, in scaled variables (inputs by a typical
step, outputs by their value), with a step study: central differences at steps 1e-2 ... 1e-7
and the smallest error kept (truncation falls with the step, round-off grows), so a wrong
derivative (a missed chain-rule term, a kink, a branch that AD sees differently) fails while a
right one passes at its best step. CasADi has no complex type, so complex step is not used.

The vehicles are built from explicit configurations: both Knudsen reference lengths (the
calibrated 6.3 cm with Kn = 0.07 at 80 km, and the overall length 8.62 m with Kn = 5.11e-4
at 80 km), whatever the default vehicle file says.
"""

import math

from aeroassist_ros.core.dynamics.point_mass import point_mass_state, PointMassModel
from aeroassist_ros.core.dynamics.rigid_body import rigid_body_state_from_flight, RigidBodyModel
from aeroassist_ros.core.models.atmosphere import US76Atmosphere
from aeroassist_ros.core.models.interfaces import AtmosphereProperties
from aeroassist_ros.core.models.vehicle import load_vehicle
import casadi as ca
import numpy as np
import pytest

DEG = math.pi / 180.0
STEPS = (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
#: (Knudsen reference length [m], Kn of Table 1's condition at 80 km) of the two readings of
#: DESIGN.md 4.4: l_ref calibrated so that Kn(80 km) = 0.07, and the overall length L.
KNUDSEN_READINGS = {'calibrated': (0.06289, 0.07), 'overall_length': (8.62, 0.000511)}
#: US76 layer bases (U.S. Standard Atmosphere, 1976, NOAA/NASA/USAF, Table 4: geopotential
#: 11, 20, 32, 47, 51, 71, 84.852 km, converted to geometric altitude with r0 = 6356.766 km)
#: and the breaks of the upper temperature profile (86, 91, 110, 120 km geometric).
R0_KM = 6356.766
LAYER_BASES_M = tuple(1e3 * R0_KM * h / (R0_KM - h) for h in (11.0, 20.0, 32.0, 47.0, 51.0,
                                                              71.0, 84.852)) \
    + (91e3, 110e3, 120e3)


@pytest.fixture(scope='module', params=sorted(KNUDSEN_READINGS))
def vehicle(request):
    length, table_knudsen = KNUDSEN_READINGS[request.param]
    return load_vehicle(overrides={'aerodynamics.knudsen_reference_length_m': length,
                                   'aerodynamics.table_knudsen': table_knudsen})


def derivative_errors(function, x0, scale, weights):
    """
    Errors of the Jacobian and of the Hessian of ``weights . f`` against central differences.

    ``function`` maps an SX column (n) to an SX column (m). Inputs are scaled by ``scale``,
    outputs by their magnitude at ``x0``; for each input column the smallest error over
    :data:`STEPS` is kept, relative to the largest entry of the exact matrix (floor 1e-12).
    Returns (first-order error, second-order error).
    """
    x0, scale = np.asarray(x0, dtype=float), np.asarray(scale, dtype=float)
    z = ca.SX.sym('z', x0.size)
    y0 = np.asarray(ca.Function('f0', [z], [function(z)])(x0)).ravel()
    magnitude = np.maximum(np.abs(y0), 1e-12 * max(np.max(np.abs(y0)), 1e-300))
    scaled = function(ca.DM(x0) + ca.DM(scale) * z) / ca.DM(magnitude)
    value = ca.Function('g', [z], [scaled])
    jacobian = ca.Function('J', [z], [ca.jacobian(scaled, z)])
    lagrangian = ca.dot(ca.DM(weights), scaled)
    gradient = ca.Function('G', [z], [ca.gradient(lagrangian, z)])
    hessian = ca.Function('H', [z], [ca.hessian(lagrangian, z)[0]])
    zero = np.zeros(x0.size)
    exact_j = np.asarray(jacobian(zero))
    exact_h = np.asarray(hessian(zero))
    errors = []
    for exact, evaluate in ((exact_j, value), (exact_h, gradient)):
        floor = max(np.max(np.abs(exact)), 1e-12)
        worst = 0.0
        for j in range(x0.size):
            best = math.inf
            for h in STEPS:
                step = np.zeros(x0.size)
                step[j] = h
                fd = (np.asarray(evaluate(step)).ravel()
                      - np.asarray(evaluate(-step)).ravel()) / (2.0 * h)
                best = min(best, float(np.max(np.abs(fd - exact[:, j]))) / floor)
            worst = max(worst, best)
        errors.append(worst)
    return tuple(errors)


# -- US76 ---------------------------------------------------------------------------------------

def _atmosphere_vector(model):
    def function(h):
        props = model.properties(h[0])
        return ca.vertcat(*[props[i] for i in range(len(AtmosphereProperties._fields))])
    return function


@pytest.mark.parametrize('base', LAYER_BASES_M, ids=[f'{b / 1e3:.3f}km' for b in LAYER_BASES_M])
def test_us76_derivatives_through_the_layer_bases_and_refined_knots(base, rng):
    model = US76Atmosphere()
    function = _atmosphere_vector(model)
    # At the base, inside its refined-knot window (knots 50 m apart) and outside it.
    for offset in (0.0, 12.5, -37.0, 260.0, -900.0, 1700.0):
        first, second = derivative_errors(function, [base + offset], [100.0],
                                          rng.normal(size=6))
        assert first < 1e-6 and second < 1e-4, (base + offset, first, second)


def test_us76_derivatives_in_the_corridor_and_above_the_table(rng):
    model = US76Atmosphere()
    function = _atmosphere_vector(model)
    for altitude in (65e3, 75e3, 80e3, 95e3, 150e3, 180e3, 400e3, 999e3, 1001e3, 1200e3):
        first, second = derivative_errors(function, [altitude], [100.0], rng.normal(size=6))
        assert first < 1e-6 and second < 1e-4, (altitude, first, second)


# -- aerodynamics and heating ------------------------------------------------------------------

#: (alpha, beta [deg], Mach, Kn / Kn(80 km), elevator, aileron, rudder [deg], T [K]): inside
#: Table 1, next to its edges, outside (extension and blend), in the free-molecular and
#: continuum directions of Kn, with surfaces deflected.
AERO_POINTS = [
    (20.0, 3.0, 21.0, 1.0, 2.0, 1.0, -1.0, 198.6),
    (44.0, 9.5, 21.0, 1.0, 0.0, 0.0, 0.0, 198.6),
    (48.0, 12.0, 18.0, 0.5, -3.0, 2.0, 1.0, 190.0),
    (65.0, 4.0, 22.0, 10.0, 0.0, 0.0, 0.0, 210.0),
    (-60.0, -18.0, 15.0, 50.0, 10.0, 8.0, -6.0, 230.0),
    (5.0, 0.0, 28.0, 0.02, -20.0, 15.0, 12.0, 186.0),
]


@pytest.mark.parametrize('point', AERO_POINTS)
def test_aerodynamic_model_first_and_second_derivatives(vehicle, point, rng):
    x0, scale = _aero_input(vehicle, point)
    f = vehicle.aerodynamics.coefficient_function()

    def function(x):
        return f(*[x[i] for i in range(8)])
    first, second = derivative_errors(function, x0, scale, rng.normal(size=6))
    assert first < 1e-6 and second < 1e-4, (first, second)


def _aero_input(vehicle, point):
    table_knudsen = vehicle.config.aerodynamics.table_knudsen
    alpha, beta, mach, kn_ratio, de, da, dr, temperature = point
    x0 = np.array([alpha * DEG, beta * DEG, mach, kn_ratio * table_knudsen, de * DEG, da * DEG,
                   dr * DEG, temperature])
    scale = np.array([DEG, DEG, 0.5, 0.1 * kn_ratio * table_knudsen, DEG, DEG, DEG, 5.0])
    return x0, scale


#: Points on Table 1's edges: (point, axis that sits on an edge: 0 alpha, 1 beta, None both).
EDGE_POINTS = [((45.0, 5.0, 21.0, 1.0, 0.0, 0.0, 0.0, 198.6), 0),
               ((-45.0, -2.0, 25.0, 2.0, 5.0, -4.0, 3.0, 205.0), 0),
               ((20.0, 10.0, 21.0, 1.0, 2.0, 1.0, -1.0, 198.6), 1),
               ((-10.0, -10.0, 18.0, 0.5, 0.0, 3.0, 2.0, 190.0), 1),
               ((45.0, 10.0, 21.0, 1.0, 0.0, 0.0, 0.0, 198.6), None)]


@pytest.mark.parametrize('point, axis', EDGE_POINTS)
def test_aerodynamic_model_across_the_table_edges_is_c1(vehicle, point, axis, rng):
    """
    On Table 1's edges the model is C1, not C2 (the extension policy of ``aero/model.py``).

    The gradient is checked on the edge, the Hessian on each side of it (0.05 deg away), and
    the Jacobian's jump across the edge vanishes with the distance to it.
    """
    f = vehicle.aerodynamics.coefficient_function()

    def function(x):
        return f(*[x[i] for i in range(8)])
    x0, scale = _aero_input(vehicle, point)
    weights = rng.normal(size=6)
    first, _ = derivative_errors(function, x0, scale, weights)
    assert first < 1e-6, first
    if axis is None:
        return
    z = ca.SX.sym('z', 8)
    jacobian = ca.Function('J', [z], [ca.jacobian(function(z), z)])
    side = np.zeros(8)
    side[axis] = 0.05 * DEG
    for sign in (1.0, -1.0):
        _, second = derivative_errors(function, x0 + sign * side, scale, weights)
        assert second < 1e-4, (sign, second)
    # C1: the Jacobian's jump across the edge shrinks with the distance (a kink would not).
    jumps = [np.max(np.abs(np.asarray(jacobian(x0 + side * k)) - np.asarray(jacobian(
        x0 - side * k)))) for k in (1.0, 0.1)]
    assert jumps[1] < 0.2 * jumps[0] or jumps[0] < 1e-12, jumps


@pytest.mark.parametrize('altitude_km', [70.0, 80.0, 90.0, 110.0])
def test_heating_first_and_second_derivatives(vehicle, altitude_km, rng):
    model = vehicle.aerodynamics
    props = US76Atmosphere().properties(altitude_km * 1e3)
    kn = float(model.knudsen_number(props.mean_free_path_m))
    x0 = [props.density_kg_m3, 7300.0, 7300.0 / props.speed_of_sound_m_s, kn,
          props.temperature_K]
    scale = [0.01 * props.density_kg_m3, 10.0, 0.05, 0.01 * kn, 1.0]

    def function(x):
        q = model.heat_rate_W_m2(x[0], x[1], x[2], x[3], x[4])
        return ca.vertcat(q, model.wall_temperature_K(q))
    first, second = derivative_errors(function, x0, scale, rng.normal(size=2))
    assert first < 1e-6 and second < 1e-4, (first, second)


# -- equations of motion with the real models ----------------------------------------------------

@pytest.mark.parametrize('altitude_km', [72.0, 86.0, 120.0])
def test_point_mass_rhs_first_and_second_derivatives(vehicle, altitude_km, rng):
    model = PointMassModel(vehicle.propulsion, vehicle.aerodynamics, US76Atmosphere())
    x = point_mass_state(altitude_km * 1e3, 0.02, 0.3, 7250.0, -0.01, 0.2, 8000.0)
    u = [22 * DEG, 35 * DEG, 4e4]
    f = model.rhs_function()
    scale = np.concatenate([np.maximum(np.abs(x) * 1e-4, 1e-4), [DEG, DEG, 100.0]])

    def function(z):
        return f(z[:7], z[7:])
    first, second = derivative_errors(function, np.concatenate([x, u]), scale,
                                      rng.normal(size=7))
    assert first < 1e-6 and second < 1e-4, (first, second)


@pytest.mark.parametrize('altitude_km', [75.0, 90.0])
def test_rigid_body_rhs_first_and_second_derivatives(vehicle, altitude_km, rng):
    model = RigidBodyModel(vehicle.mass, vehicle.propulsion, vehicle.aerodynamics,
                           US76Atmosphere())
    x = rigid_body_state_from_flight(altitude_km * 1e3, 0.02, 0.3, 7250.0, -0.01, 0.2,
                                     22 * DEG, 2 * DEG, 30 * DEG, 8000.0, (0.01, -0.02, 0.005))
    u = [4e4, 2 * DEG, -1 * DEG, 3 * DEG]
    f = model.rhs_function()
    scale = np.concatenate([np.maximum(np.abs(x) * 1e-4, 1e-4), [100.0, DEG, DEG, DEG]])

    def function(z):
        return f(z[:14], z[14:])
    first, second = derivative_errors(function, np.concatenate([x, u]), scale,
                                      rng.normal(size=14))
    assert first < 1e-6 and second < 1e-4, (first, second)


def test_derivative_check_catches_a_wrong_derivative():
    """The checker itself fails a function whose AD differs from its values (a kink)."""
    first, _ = derivative_errors(lambda z: ca.vertcat(ca.fabs(z[0] - 1e-9), z[0] ** 2), [0.0],
                                 [1.0], np.ones(2))
    assert first > 1e-3


# -- the plane-change program at a real iterate ---------------------------------------------------

def test_plane_change_nlp_gradient_jacobian_and_lagrangian_hessian(rng):
    """
    At IPOPT's iterate after a few iterations from the documented guess, on a coarse mesh.

    Directional checks (random directions d, unit RMS in the scaled decision vector):
    grad f . d, J_g d and H_L d = d/dh grad L(w + h d), with L = f + lambda_g . g and IPOPT's
    own multipliers, against central differences with the step study.
    """
    from aeroassist_ros.core.planner.problems.plane_change import (PlaneChangeConfig,
                                                                   PlaneChangePlanner)
    from aeroassist_ros.core.planner.solve import PlannerError
    config = PlaneChangeConfig().with_overrides({
        'coarse_start': False, 'guess.starts': 1, 'transcription.intervals': 6,
        'transcription.degree': 4})
    planner = PlaneChangePlanner(config)
    solver = planner.solver(ipopt=config.ipopt.with_overrides({'max_iterations': 5}))
    constants = planner.problem.constants_for(5.0)
    guess = next(iter(planner.guesses(5.0, 1).values()))
    try:
        iterate = solver.solve(guess, constants)
    except PlannerError as error:
        iterate = error.iterate
    assert iterate is not None and iterate.iterations >= 1
    nlp = solver.nlp
    w0, lam = iterate.decision, iterate.multipliers_g
    assert np.all(np.isfinite(w0)) and np.all(np.isfinite(lam))
    c = solver.problem.constant_vector(constants)
    objective = ca.Function('f', [nlp.w, nlp.c], [nlp.objective])
    constraints = ca.Function('g', [nlp.w, nlp.c], [nlp.g])
    lagrangian = nlp.objective + ca.dot(ca.DM(lam), nlp.g)
    grad_l_expr = ca.gradient(lagrangian, nlp.w)
    gradient_f = ca.Function('df', [nlp.w, nlp.c], [ca.gradient(nlp.objective, nlp.w)])
    direction = type(nlp.w).sym('d', nlp.w.shape[0])
    jac_g_d = ca.Function('Jd', [nlp.w, nlp.c, direction],
                          [ca.jtimes(nlp.g, nlp.w, direction)])
    hess_d = ca.Function('Hd', [nlp.w, nlp.c, direction],
                         [ca.jtimes(grad_l_expr, nlp.w, direction)])
    grad_l = ca.Function('dL', [nlp.w, nlp.c], [grad_l_expr])

    def check(evaluate, exact):
        exact = np.asarray(exact, dtype=float).ravel()
        floor = max(float(np.max(np.abs(exact))), 1e-12)
        return min(float(np.max(np.abs(
            (np.asarray(evaluate(w0 + h * d)).ravel() - np.asarray(evaluate(w0 - h * d)).ravel())
            / (2 * h) - exact))) / floor for h in STEPS)
    for _ in range(3):
        d = rng.normal(size=w0.size)
        first = check(lambda w: objective(w, c), np.dot(np.asarray(gradient_f(w0, c)).ravel(), d))
        jacobian = check(lambda w: constraints(w, c), jac_g_d(w0, c, d))
        second = check(lambda w: grad_l(w, c), hess_d(w0, c, d))
        assert first < 1e-6 and jacobian < 1e-6 and second < 1e-4, (first, jacobian, second)
