# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The documented starting guess of the plane change (:func:`plane_change_guess`).

A Hohmann-like deorbit, a bank-modulated glide at the heat-limited altitude at the angle of
attack of (L/D)max, a wings-level climb with full thrust and a coast (:class:`GuessSettings`).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from .config import GuessSettings
from .problem import aero_forces, PlaneChangeProblem
from ...ocp import InitialGuess
from ....dynamics.common import BufferedFunction
from ....dynamics.propagation import altitude_crossing, custom_event, propagate, PropagatorConfig
from ....earth.constants import DEG
from ....earth.kepler import apoapsis_state, state_to_inertial


def max_lift_to_drag(problem: PlaneChangeProblem, x: np.ndarray,
                     alpha_grid_deg: np.ndarray | None = None) -> tuple[float, float]:
    """
    (L/D)max and its angle of attack [rad] at state ``x`` (zero sideslip, the planned vehicle).

    Uses the aerodynamic model's own ``max_lift_to_drag(M, Kn, T)`` when it has one, else a
    0.25-deg scan of the admissible angles of attack refined by a parabola through the best
    three points (any :class:`~aeroassist_ros.core.models.interfaces.AerodynamicModel`, the trimmed
    vehicle among them).
    """
    aero = problem.aerodynamics
    if hasattr(aero, 'max_lift_to_drag'):
        d = problem.diagnostics(x, np.zeros(3))
        mach, kn, temp = (float(d[i]) for i in (2, 3, 4))
        value, alpha = aero.max_lift_to_drag(max(mach, 1.0), kn, temp)
        return float(value), float(alpha)
    c = problem.config
    grid = np.radians(alpha_grid_deg if alpha_grid_deg is not None else
                      np.arange(max(c.alpha_min_deg, 0.0), c.alpha_max_deg + 1e-9, 0.25))
    lift, drag = aero_forces(problem, x, grid)
    ratio = np.asarray(lift) / np.asarray(drag)
    k = int(np.clip(np.argmax(ratio), 1, grid.size - 2))
    y0, y1, y2 = ratio[k - 1:k + 2]
    denom = y0 - 2 * y1 + y2
    shift = 0.5 * (y0 - y2) / denom if denom < 0 else 0.0
    h = grid[1] - grid[0]
    return float(y1 - 0.25 * (y0 - y2) * shift), float(grid[k] + shift * h)


def heat_limited_altitude(problem: PlaneChangeProblem, constants: dict[str, float],
                          low_m: float = 40_000.0) -> float:
    """
    Lowest altitude [m] at which circular-speed flight meets both heating limits (with margin).

    Bisection on the heat rate at the Earth-relative speed of a circular equatorial orbit at
    that altitude; the glide of the starting guess flies near it.
    """
    earth = problem.earth
    margin = 1.0 - problem.config.heating_margin
    q_limit = min(constants['heat_rate_limit_W_m2'],
                  problem.heating_radiative_limit(constants['wall_temperature_limit_K']))
    high = problem.config.interface_altitude_m

    def excess(h: float) -> float:
        r = earth.radius_m + h
        speed = math.sqrt(earth.mu_m3_s2 / r) - earth.rotation_rate_rad_s * r
        x = np.array([speed, 0.0, 0.0, 0.0, 0.0, r, problem.initial_mass_kg])
        return float(problem.diagnostics(x, np.zeros(3))[0]) - margin * q_limit

    low = low_m
    if excess(high) > 0.0:
        return high
    if excess(low) < 0.0:
        return low
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if excess(mid) > 0.0 else (low, mid)
    return high


def _inclination(problem: PlaneChangeProblem, x: np.ndarray) -> float:
    r, v = state_to_inertial(x, problem.earth)
    h = np.cross(r, v)
    return math.atan2(math.hypot(h[0], h[1]), h[2])


def plane_change_guess(problem: PlaneChangeProblem, constants: dict[str, float],
                       settings: GuessSettings | None = None) -> InitialGuess:
    """
    Build the documented starting guess: Hohmann-like deorbit, propagated bank-modulated glide.

    (The guessed alpha and sigma become the attitude states, their sampled rates and
    accelerations, clipped to their bounds, the rate states and the acceleration controls.)

    1. Deorbit: a retrograde along-track impulse that puts the vacuum perigee at
       ``settings.perigee_altitude_m`` (Hohmann half-ellipse); its interface state by the
       closed-form coast.
    2. Glide (point-mass equations, :func:`~aeroassist_ros.core.dynamics.propagation.propagate`):
       alpha at (L/D)max of the glide condition; the bank angle gives the vertical lift that
       holds the glide altitude (heat-limited altitude at circular speed plus
       ``glide_offset_m``) through a first-order flight-path-angle command, the rest of the
       lift turns the plane; thrust equal to the drag (``glide_thrust = sustain``) or none.
       Ends when the inertial inclination reaches Delta i_f (or after ``max_glide_s``).
    3. Exit: wings level, full thrust while the osculating apoapsis is below the target
       radius plus ``apoapsis_overshoot_m``, until the interface is crossed going up.

    The circularization heading is the one that reaches Delta i_f at the guessed apoapsis (or
    the coasting heading when the apoapsis latitude exceeds Delta i_f).
    """
    s = settings or problem.config.guess
    earth = problem.earth
    mu = earth.mu_m3_s2
    r0, r_p = problem.orbit_radius_m, earth.radius_m + s.perigee_altitude_m
    apo_speed = math.sqrt(2.0 * mu * r_p / (r0 * (r0 + r_p)))
    impulse = np.array([0.0, apo_speed - math.sqrt(mu / r0), 0.0])
    x_entry, _ = problem.entry(impulse)
    delta_i = constants['delta_i_rad']
    glide_h = heat_limited_altitude(problem, constants) + s.glide_offset_m
    x_glide = x_entry.copy()
    x_glide[5] = earth.radius_m + glide_h
    x_glide[1] = 0.0
    ld_max, alpha_g = max_lift_to_drag(problem, x_glide)
    t_max = problem.thrust_max_N
    w = earth.rotation_rate_rad_s

    x = ca.SX.sym('x', 7)
    lift, drag = aero_forces(problem, x, alpha_g)
    speed, gamma, heading, lat, radius, mass = x[0], x[1], x[2], x[3], x[5], x[6]
    g = mu / radius ** 2
    thrust_glide = drag if s.glide_thrust == 'sustain' else 0.0 * drag
    thrust_glide = ca.fmin(thrust_glide, t_max)
    gamma_cmd = ca.fmin(ca.fmax(-(radius - earth.radius_m - glide_h)
                                / (speed * s.altitude_time_constant_s), -0.05), 0.05)
    vertical = mass * (speed * (gamma_cmd - gamma) / s.flight_path_time_constant_s
                       + g * ca.cos(gamma) - speed ** 2 / radius * ca.cos(gamma)
                       - 2.0 * w * speed * ca.cos(heading) * ca.cos(lat)
                       - w * w * radius * ca.cos(lat) * (
                           ca.cos(gamma) * ca.cos(lat)
                           + ca.sin(gamma) * ca.sin(heading) * ca.sin(lat)))
    normal = ca.fmax(lift + thrust_glide * math.sin(alpha_g), 1e-6)
    bank = ca.acos(ca.fmin(ca.fmax(vertical / normal, -1.0), 1.0))
    glide_law = ca.Function('guess_glide', [x], [ca.vertcat(alpha_g, bank, thrust_glide)])
    position, velocity = state_to_inertial(x, earth)
    _, _, apo = apoapsis_state(position, velocity, mu)
    goal = problem.target_radius_m + s.apoapsis_overshoot_m
    thrust_exit = t_max * ca.fmin(ca.fmax((goal - apo) / 5_000.0, 0.0), 1.0)
    exit_law = ca.Function('guess_exit', [x], [ca.vertcat(alpha_g, 0.0, thrust_exit)])

    model = problem.model
    # A guess: loose tolerances, and the laws through CasADi's zero-copy buffers (us per call).
    config = PropagatorConfig(relative_tolerance=1e-6, absolute_tolerance=1e-4)
    glide_fast, exit_fast = BufferedFunction(glide_law), BufferedFunction(exit_law)
    floor = altitude_crossing(problem.config.minimum_altitude_m + 1_000.0, -1, True, 'floor')
    period = 2.0 * math.pi * math.sqrt(problem.orbit_radius_m ** 3 / mu)
    glide = propagate(
        model, x_entry, (0.0, s.max_glide_orbits * period), lambda t, y: glide_fast(y),
        events=[custom_event('inclination_reached',
                             lambda t, y: _inclination(problem, y) - delta_i, 1), floor],
        config=config)
    climb = propagate(
        model, glide.final_state, (glide.t[-1], glide.t[-1] + 10_000.0),
        lambda t, y: exit_fast(y),
        events=[altitude_crossing(problem.config.interface_altitude_m, 1, True, 'exit'), floor],
        config=config)
    time = np.concatenate([glide.t, climb.t[1:]])
    states = np.vstack([glide.states, climb.states[1:]])
    controls = np.vstack([glide.controls, climb.controls[1:]])
    if climb.terminated_by != 'exit':
        # Not a flyable guess, but still a start: close the gap to the interface linearly.
        states = states.copy()
        states[-1, 5] = problem.interface_radius_m
        states[-1, 1] = abs(states[-1, 1])
    keep = np.concatenate([[True], np.diff(time) > 1e-9])
    time, states, controls = time[keep], states[keep], controls[keep]
    sample_t = np.linspace(time[0], time[-1], s.samples)
    flight_s = np.column_stack([np.interp(sample_t, time, states[:, k]) for k in range(7)])
    attitude_s = np.column_stack([np.interp(sample_t, time, controls[:, k]) for k in range(2)])
    c = problem.config
    attitude_s[:, 0] = np.clip(attitude_s[:, 0], c.alpha_min_deg * DEG, c.alpha_max_deg * DEG)
    attitude_s[:, 1] = np.clip(attitude_s[:, 1], c.bank_min_deg * DEG, c.bank_max_deg * DEG)
    rate_bounds = (c.alpha_rate_max_deg_s * DEG, c.bank_rate_max_deg_s * DEG)
    acc_bounds = (c.alpha_acceleration_max_deg_s2 * DEG, c.bank_acceleration_max_deg_s2 * DEG)
    rates_s = np.column_stack([np.clip(np.gradient(attitude_s[:, k], sample_t), -rate_bounds[k],
                                       rate_bounds[k]) for k in range(2)])
    accelerations_s = np.column_stack([np.clip(np.gradient(rates_s[:, k], sample_t),
                                               -acc_bounds[k], acc_bounds[k]) for k in range(2)])
    states_s = np.column_stack([flight_s, attitude_s, rates_s])
    controls_s = np.column_stack([accelerations_s, np.interp(sample_t, time, controls[:, 2])])
    circ = problem.circularization(states[-1], 0.0)
    up, east, north = circ['impulse_axes']
    v_a = circ['apoapsis_velocity_m_s']
    coast_heading = math.atan2(float(v_a @ north), float(v_a @ east))
    ratio = math.cos(delta_i) / max(math.cos(float(circ['apoapsis_latitude_rad'])), 1e-9)
    circ_heading = math.copysign(math.acos(min(ratio, 1.0)), coast_heading) \
        if ratio <= 1.0 else coast_heading
    return InitialGuess(time_s=sample_t - sample_t[0], states=states_s, controls=controls_s,
                        final_time_s=float(sample_t[-1] - sample_t[0]),
                        parameters=np.concatenate([impulse, [circ_heading]]))
