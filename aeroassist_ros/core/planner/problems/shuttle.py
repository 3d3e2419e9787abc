# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Betts' Space Shuttle maximum-crossrange reentry: the planner's reference problem.

J. T. Betts, *Practical Methods for Optimal Control and Estimation Using Nonlinear
Programming*, 2nd ed., SIAM 2010, section 6.1 (the same data are in the dymos example "Space
Shuttle Reentry" and the JuMP tutorial "Space Shuttle Reentry Trajectory"). A glider of
weight 203,000 lb enters a non-rotating spherical Earth's exponential atmosphere at 260,000 ft
and 25,600 ft/s and must reach the terminal area (80,000 ft, 2,500 ft/s, flight-path angle
-5 deg) while maximising the final latitude, i.e. the crossrange, optionally with the wing
leading-edge heat rate limited to 70 BTU/ft^2/s. Betts reports a final latitude of
34.1412 deg (t_f = 2008.59 s) unconstrained and 30.6255 deg (t_f = 2198.67 s) with the limit.

The data are published in English units; they are converted here, with exact factors, to SI
(the project's internal units) and the heating correlation is evaluated in its native units
at the edge. The optimum (angles and times) does not depend on the unit system.

States ``x = (h, phi, theta, v, gamma, psi)``: altitude [m], longitude [rad], latitude [rad],
speed [m/s], flight-path angle [rad], azimuth (heading from north toward east) [rad]. Controls
``u = (alpha, beta)``: angle of attack and bank angle [rad].
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ..ocp import InitialGuess, OptimalControlProblem, PathConstraint, Variable
from ...config.params import Config, ConfigError, param
from ...numerics.ops import ops_for


__all__ = ['BETTS_FINAL_LATITUDE_DEG', 'BETTS_FINAL_TIME_S', 'ShuttleSettings', 'density_kg_m3',
           'dynamics', 'final_latitude_deg', 'heat_rate_W_m2', 'lift_drag_coefficients',
           'shuttle_guess', 'shuttle_problem']

#: Exact unit conversions (international foot, pound-force, IT British thermal unit).
FT_M = 0.3048
LBF_N = 4.4482216152605
SLUG_KG = LBF_N / FT_M
BTU_J = 1055.05585262
BTU_FT2_S_W_M2 = BTU_J / FT_M ** 2
DEG = math.pi / 180.0

# Betts, section 6.1, in the published English units.
EARTH_RADIUS_FT = 20_902_900.0
EARTH_MU_FT3_S2 = 0.14076539e17
DENSITY_SEA_LEVEL_SLUG_FT3 = 0.002378
DENSITY_SCALE_HEIGHT_FT = 23_800.0
WEIGHT_LBF = 203_000.0
WEIGHT_G0_FT_S2 = 32.174
REFERENCE_AREA_FT2 = 2690.0
#: C_L = a0 + a1 alpha_deg; C_D = b0 + b1 alpha_deg + b2 alpha_deg^2.
LIFT_COEFFICIENTS = (-0.20704, 0.029244)
DRAG_COEFFICIENTS = (0.07854, -0.61592e-2, 0.621408e-3)
#: q = q_a q_r [BTU/ft^2/s], q_a = c0 + c1 alpha_deg + c2 alpha_deg^2 + c3 alpha_deg^3,
#: q_r = 17700 sqrt(rho [slug/ft^3]) (1e-4 v [ft/s])^3.07.
HEATING_ALPHA_COEFFICIENTS = (1.0672181, -0.19213774e-1, 0.21286289e-3, -0.10117249e-5)
HEATING_FACTOR = 17700.0
HEATING_SPEED_FACTOR_S_FT = 1.0e-4
HEATING_SPEED_EXPONENT = 3.07

# The same in SI.
EARTH_RADIUS_M = EARTH_RADIUS_FT * FT_M
EARTH_MU_M3_S2 = EARTH_MU_FT3_S2 * FT_M ** 3
DENSITY_SEA_LEVEL_KG_M3 = DENSITY_SEA_LEVEL_SLUG_FT3 * SLUG_KG / FT_M ** 3
DENSITY_SCALE_HEIGHT_M = DENSITY_SCALE_HEIGHT_FT * FT_M
MASS_KG = WEIGHT_LBF / WEIGHT_G0_FT_S2 * SLUG_KG
REFERENCE_AREA_M2 = REFERENCE_AREA_FT2 * FT_M ** 2

#: Betts' boundary conditions (English units as published).
INITIAL_ALTITUDE_FT, INITIAL_SPEED_FT_S = 260_000.0, 25_600.0
INITIAL_FLIGHT_PATH_DEG, INITIAL_AZIMUTH_DEG = -1.0, 90.0
FINAL_ALTITUDE_FT, FINAL_SPEED_FT_S, FINAL_FLIGHT_PATH_DEG = 80_000.0, 2_500.0, -5.0

#: Betts' published optimum, section 6.1 (unconstrained / heat rate <= 70 BTU/ft^2/s).
BETTS_FINAL_LATITUDE_DEG = {'unconstrained': 34.1412, 'heat_limited': 30.6255}
BETTS_FINAL_TIME_S = {'unconstrained': 2008.59, 'heat_limited': 2198.67}

STATE_NAMES = ('altitude_m', 'longitude_rad', 'latitude_rad', 'speed_m_s',
               'flight_path_angle_rad', 'azimuth_rad')
CONTROL_NAMES = ('angle_of_attack_rad', 'bank_angle_rad')


def density_kg_m3(altitude_m: Any) -> Any:
    """Exponential atmosphere of Betts' problem, rho = rho0 exp(-h / h_r) [kg/m^3]."""
    xp = ops_for(altitude_m)
    return DENSITY_SEA_LEVEL_KG_M3 * xp.exp(-altitude_m / DENSITY_SCALE_HEIGHT_M)


def lift_drag_coefficients(alpha_rad: Any) -> tuple[Any, Any]:
    """Lift and drag coefficients, polynomials in the angle of attack in degrees (Betts)."""
    alpha_deg = alpha_rad / DEG
    a0, a1 = LIFT_COEFFICIENTS
    b0, b1, b2 = DRAG_COEFFICIENTS
    return a0 + a1 * alpha_deg, b0 + b1 * alpha_deg + b2 * alpha_deg ** 2


def heat_rate_W_m2(altitude_m: Any, speed_m_s: Any, alpha_rad: Any) -> Any:
    """
    Wing leading-edge heat rate q = q_a q_r of Betts' problem [W/m^2].

    The correlation is empirical in English units: rho in slug/ft^3, v in ft/s, q in
    BTU/ft^2/s; the conversions happen here.
    """
    xp = ops_for(altitude_m, speed_m_s, alpha_rad)
    alpha_deg = alpha_rad / DEG
    c0, c1, c2, c3 = HEATING_ALPHA_COEFFICIENTS
    q_a = c0 + alpha_deg * (c1 + alpha_deg * (c2 + alpha_deg * c3))
    rho_slug_ft3 = density_kg_m3(altitude_m) * FT_M ** 3 / SLUG_KG
    speed_ft_s = speed_m_s / FT_M
    q_r = HEATING_FACTOR * xp.sqrt(rho_slug_ft3) * (
        HEATING_SPEED_FACTOR_S_FT * speed_ft_s) ** HEATING_SPEED_EXPONENT
    return q_a * q_r * BTU_FT2_S_W_M2


def dynamics(x: Any, u: Any) -> Any:
    """
    Point-mass equations of a glider over a non-rotating spherical Earth (Betts eq. 6.1-6.6).

    Parameters
    ----------
    x
        ``(h [m], phi [rad], theta [rad], v [m/s], gamma [rad], psi [rad])``.
    u
        ``(alpha [rad], beta [rad])``.

    Returns
    -------
    Time derivative of ``x`` (same kind as the inputs: numpy array or CasADi column).

    """
    xp = ops_for(x, u)
    h, phi, theta, v, gamma, psi = (xp.component(x, i) for i in range(6))
    alpha, beta = xp.component(u, 0), xp.component(u, 1)
    del phi  # longitude does not enter the right-hand side
    r = EARTH_RADIUS_M + h
    g = EARTH_MU_M3_S2 / r ** 2
    c_l, c_d = lift_drag_coefficients(alpha)
    q_s = 0.5 * density_kg_m3(h) * v ** 2 * REFERENCE_AREA_M2
    lift, drag = q_s * c_l, q_s * c_d
    cos_gamma, cos_theta = xp.cos(gamma), xp.cos(theta)
    return xp.vec(
        v * xp.sin(gamma),
        v / r * cos_gamma * xp.sin(psi) / cos_theta,
        v / r * cos_gamma * xp.cos(psi),
        -drag / MASS_KG - g * xp.sin(gamma),
        lift / (MASS_KG * v) * xp.cos(beta) + cos_gamma * (v / r - g / v),
        lift * xp.sin(beta) / (MASS_KG * v * cos_gamma)
        + v / (r * cos_theta) * cos_gamma * xp.sin(psi) * xp.sin(theta),
    )


@dataclasses.dataclass(frozen=True)
class ShuttleSettings(Config):
    """Options of Betts' shuttle problem and of its documented starting guess."""

    limit_heat_rate: bool = param(False, unit='1',
                                  description='Impose the wing leading-edge heat-rate limit')
    heat_rate_limit_BTU_ft2_s: float = param(
        70.0, unit='BTU/ft^2/s', minimum=1.0, maximum=1000.0,
        description='Heat-rate limit q_U (Betts: 70); a constant of the problem')
    angle_of_attack_min_deg: float = param(-90.0, unit='deg', minimum=-90.0, maximum=90.0,
                                           description='Lower bound of alpha (Betts: -90)')
    angle_of_attack_max_deg: float = param(90.0, unit='deg', minimum=-90.0, maximum=90.0,
                                           description='Upper bound of alpha (Betts: 90)')
    bank_angle_min_deg: float = param(-89.0, unit='deg', minimum=-180.0, maximum=180.0,
                                      description='Lower bound of the bank angle (Betts: -89)')
    bank_angle_max_deg: float = param(1.0, unit='deg', minimum=-180.0, maximum=180.0,
                                      description='Upper bound of the bank angle (Betts: 1)')
    final_time_min_s: float = param(500.0, unit='s', minimum=1.0,
                                    description='Lower bound of the free final time')
    final_time_max_s: float = param(5000.0, unit='s', minimum=1.0,
                                    description='Upper bound of the free final time')
    guess_final_time_s: float = param(2000.0, unit='s', minimum=1.0,
                                      description='Initial guess of the final time')
    guess_final_latitude_deg: float = param(
        30.0, unit='deg', minimum=-89.0, maximum=89.0,
        description='Guessed final latitude (the straight-line guess needs an end value)')
    guess_final_longitude_deg: float = param(70.0, unit='deg', minimum=-180.0, maximum=360.0,
                                             description='Guessed final longitude')
    guess_final_azimuth_deg: float = param(10.0, unit='deg', minimum=-180.0, maximum=180.0,
                                           description='Guessed final azimuth')
    guess_angle_of_attack_deg: float = param(17.0, unit='deg', minimum=-90.0, maximum=90.0,
                                             description='Guessed (constant) angle of attack')
    guess_initial_bank_deg: float = param(-60.0, unit='deg', minimum=-180.0, maximum=180.0,
                                          description='Guessed bank angle at t = 0 (linear to 0)')

    def check(self) -> None:
        """Bounds in order and the guess inside them."""
        for low, high in (('angle_of_attack_min_deg', 'angle_of_attack_max_deg'),
                          ('bank_angle_min_deg', 'bank_angle_max_deg'),
                          ('final_time_min_s', 'final_time_max_s')):
            if getattr(self, low) >= getattr(self, high):
                raise ConfigError(f'{low} = {getattr(self, low)} must be below {high} = '
                                  f'{getattr(self, high)}')
        if not self.final_time_min_s <= self.guess_final_time_s <= self.final_time_max_s:
            raise ConfigError(f'guess_final_time_s = {self.guess_final_time_s} lies outside '
                              f'[{self.final_time_min_s}, {self.final_time_max_s}]')


def shuttle_problem(settings: ShuttleSettings | None = None) -> OptimalControlProblem:
    """
    Betts' maximum-crossrange problem as an :class:`OptimalControlProblem` (SI, scaled O(1)).

    The objective is ``-theta(t_f)`` (maximise the final latitude). With
    ``limit_heat_rate`` the heat rate is a path constraint ``q <= c[0]``, with ``c[0]`` the
    constant ``heat_rate_limit_W_m2`` (declared in both cases, so continuation can step it
    without rebuilding). Like every direct method, the limit holds at the constraint points
    (collocation points, shooting edges); between them the interpolated trajectory can exceed
    it slightly (about 0.3 % at 150 points). State bounds
    as in the dymos example: h >= 0, v >= 1 ft/s, |gamma|, |theta| <= 89 deg.
    """
    s = settings or ShuttleSettings()
    h_scale, v_scale = 1.0e5 * FT_M, 1.0e4 * FT_M
    states = [
        Variable('altitude_m', 'm', 0.0, math.inf, h_scale, description='Altitude h'),
        Variable('longitude_rad', 'rad', description='Longitude phi'),
        Variable('latitude_rad', 'rad', -89 * DEG, 89 * DEG, description='Latitude theta'),
        Variable('speed_m_s', 'm/s', 1.0 * FT_M, math.inf, v_scale, description='Speed v'),
        Variable('flight_path_angle_rad', 'rad', -89 * DEG, 89 * DEG,
                 description='Flight-path angle gamma'),
        Variable('azimuth_rad', 'rad', description='Azimuth psi, from north toward east'),
    ]
    controls = [
        Variable('angle_of_attack_rad', 'rad', s.angle_of_attack_min_deg * DEG,
                 s.angle_of_attack_max_deg * DEG, description='Angle of attack alpha'),
        Variable('bank_angle_rad', 'rad', s.bank_angle_min_deg * DEG, s.bank_angle_max_deg * DEG,
                 description='Bank angle beta'),
    ]
    limit_W_m2 = s.heat_rate_limit_BTU_ft2_s * BTU_FT2_S_W_M2
    path = []
    if s.limit_heat_rate:
        path.append(PathConstraint(
            'heat_rate_margin_W_m2', lambda x, u, p, c: heat_rate_W_m2(x[0], x[3], u[0]) - c[0],
            upper=0.0, scale=limit_W_m2, unit='W/m^2'))

    return OptimalControlProblem(
        name='shuttle_reentry', states=states, controls=controls,
        dynamics=lambda x, u, p, c: dynamics(x, u),
        final_time=Variable('final_time_s', 's', s.final_time_min_s, s.final_time_max_s,
                            1000.0),
        constants={'heat_rate_limit_W_m2': limit_W_m2},
        initial_state={'altitude_m': INITIAL_ALTITUDE_FT * FT_M, 'longitude_rad': 0.0,
                       'latitude_rad': 0.0, 'speed_m_s': INITIAL_SPEED_FT_S * FT_M,
                       'flight_path_angle_rad': INITIAL_FLIGHT_PATH_DEG * DEG,
                       'azimuth_rad': INITIAL_AZIMUTH_DEG * DEG},
        final_state={'altitude_m': FINAL_ALTITUDE_FT * FT_M,
                     'speed_m_s': FINAL_SPEED_FT_S * FT_M,
                     'flight_path_angle_rad': FINAL_FLIGHT_PATH_DEG * DEG},
        path_constraints=path, mayer=lambda x0, xf, p, tf, c: -xf[2])


def shuttle_guess(problem: OptimalControlProblem,
                  settings: ShuttleSettings | None = None) -> InitialGuess:
    """
    Build the documented starting guess: straight lines between the boundary states.

    Free final values (latitude, longitude, azimuth) and the controls come from the settings:
    constant angle of attack, bank angle linear from ``guess_initial_bank_deg`` to 0.
    """
    s = settings or ShuttleSettings()
    return InitialGuess.linear(
        problem, s.guess_final_time_s,
        final={'latitude_rad': s.guess_final_latitude_deg * DEG,
               'longitude_rad': s.guess_final_longitude_deg * DEG,
               'azimuth_rad': s.guess_final_azimuth_deg * DEG},
        controls={'angle_of_attack_rad': s.guess_angle_of_attack_deg * DEG,
                  'bank_angle_rad': (s.guess_initial_bank_deg * DEG, 0.0)})


def final_latitude_deg(solution: Any) -> float:
    """Return the final latitude of a shuttle solution [deg]."""
    return float(np.degrees(solution.state('latitude_rad')[-1]))
