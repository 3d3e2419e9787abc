# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
After the atmospheric pass: the circularization flown from the measured exit state.

The plan ends with one impulse at the apoapsis of the exit orbit (its local up/east/north
components, :class:`~.result.Impulse`). A real vehicle leaves the atmosphere on a slightly
different orbit (1 mm/s at the interface is about 0.7 km at the apoapsis; a world that is not
the model gives tens of kilometres and degrees), so what it reaches depends on what guidance
does after the exit:

- :func:`open_loop_circularization` applies the planned impulse at the apoapsis actually
  reached: the orbit a vehicle without exit guidance ends in;
- :func:`replan_circularization` re-plans the circularization from the measured exit state:
  two impulses, the first at the apoapsis reached (radius r_a) onto the transfer ellipse whose
  other apsis is the target radius r_t (a Hohmann half-ellipse, lowering or raising), the second
  there into the circular target orbit with the target inclination; how the plane change is
  split between the two (the heading after the first impulse) minimizes |dv1| + |dv2| on the
  Kepler transfer. The transfer is then flown (point-mass equations, atmosphere on) to the
  other apsis and the second impulse computed from the state reached there (circular speed at
  the radius reached, horizontal, heading for the target inclination). When r_a = r_t the
  optimum puts the whole plane change into the first impulse and the second vanishes: the
  plan's own single impulse.

Both coast from the exit state to the apoapsis with the atmosphere on, like the plan
(:meth:`~.problem.PlaneChangeProblem.coast_up`), and report the orbit after the last impulse
(:class:`ExitOrbit`). The guidance is the planner's model of the world (its vehicle and
atmosphere); the propellant is burnt at the exhaust velocity given (the truth's, when the
world differs from the model).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from .problem import PlaneChangeProblem
from ...solve import PlannerError
from ....dynamics.propagation import apoapsis, periapsis, propagate, PropagatorConfig
from ....earth.kepler import local_axes, relative_state, state_to_inertial
from ....earth.orbits import orbital_elements

__all__ = ['ExitOrbit', 'open_loop_circularization', 'replan_circularization']


@dataclasses.dataclass(frozen=True)
class ExitOrbit:
    """
    The orbit after the circularization, and what it cost.

    Attributes
    ----------
    strategy
        ``open loop`` (the planned impulse) or ``re-planned`` (two impulses from the exit).
    apoapsis_altitude_m
        Altitude of the apoapsis the exit orbit reached [m] (over the spherical Earth).
    impulses_m_s
        Magnitudes of the impulses applied [m/s].
    final_mass_kg
        Mass after the last impulse [kg].
    semi_major_axis_m, eccentricity, inclination_deg
        The final orbit (inertial elements).
    radius_error_m, inclination_error_deg
        Semi-major axis minus the target radius [m]; inclination minus the target [deg].
    circularization_time_s
        Time of the last impulse on the axis of the exit time given [s].

    """

    strategy: str
    apoapsis_altitude_m: float
    impulses_m_s: tuple[float, ...]
    final_mass_kg: float
    semi_major_axis_m: float
    eccentricity: float
    inclination_deg: float
    radius_error_m: float
    inclination_error_deg: float
    circularization_time_s: float

    @property
    def delta_v_m_s(self) -> float:
        """Sum of the impulse magnitudes [m/s]."""
        return float(sum(self.impulses_m_s))

    def lands_in_target(self, radius_tolerance_m: float = 1000.0,
                        eccentricity_tolerance: float = 1e-3,
                        inclination_tolerance_deg: float = 0.01) -> bool:
        """Tell whether radius, eccentricity and inclination are within the tolerances."""
        return (abs(self.radius_error_m) <= radius_tolerance_m
                and self.eccentricity <= eccentricity_tolerance
                and abs(self.inclination_error_deg) <= inclination_tolerance_deg)

    def as_dict(self) -> dict[str, Any]:
        """Plain-Python form for JSON (with ``delta_v_m_s`` and ``lands_in_target``)."""
        out = dataclasses.asdict(self)
        out['impulses_m_s'] = list(self.impulses_m_s)
        out['delta_v_m_s'] = self.delta_v_m_s
        out['lands_in_target'] = self.lands_in_target()
        return out


def _coast_to_apoapsis(problem: PlaneChangeProblem, exit_state: np.ndarray, t_exit_s: float
                       ) -> tuple[np.ndarray, float]:
    """Point-mass state at the apoapsis after the exit, and its time (atmosphere on)."""
    up = problem.coast_up(np.asarray(exit_state, dtype=float)[:7], t_exit_s,
                          problem.coast_alpha_rad, 0.0)
    if up.terminated_by != 'apoapsis':
        raise PlannerError(f'exit guidance: no apoapsis after the exit ({up.message})',
                           'coast', 0)
    return up.final_state, float(up.t[-1])


def _final_orbit(problem: PlaneChangeProblem, strategy: str, apoapsis_radius_m: float,
                 impulses: list[float], mass_kg: float, r: np.ndarray, v: np.ndarray,
                 delta_i_deg: float, t_s: float) -> ExitOrbit:
    elements = orbital_elements(r, v, problem.earth.mu_m3_s2)
    incl = math.degrees(elements.inclination_rad)
    return ExitOrbit(
        strategy=strategy, apoapsis_altitude_m=apoapsis_radius_m - problem.earth.radius_m,
        impulses_m_s=tuple(impulses), final_mass_kg=mass_kg,
        semi_major_axis_m=float(elements.semi_major_axis_m),
        eccentricity=float(elements.eccentricity), inclination_deg=incl,
        radius_error_m=float(elements.semi_major_axis_m) - problem.target_radius_m,
        inclination_error_deg=incl - delta_i_deg, circularization_time_s=t_s)


def open_loop_circularization(problem: PlaneChangeProblem,
                              impulse_up_east_north_m_s: tuple[float, float, float],
                              exit_state: np.ndarray, t_exit_s: float, delta_i_deg: float,
                              exhaust_velocity_m_s: float | None = None) -> ExitOrbit:
    """
    Apply the plan's circularization impulse at the apoapsis the exit state reaches.

    Parameters
    ----------
    problem
        The planner's problem (target radius, models, coast attitude).
    impulse_up_east_north_m_s
        The planned impulse: its local up, east and north components at the apoapsis [m/s]
        (:attr:`~.result.Impulse.up_east_north_m_s` of the plan's circularization).
    exit_state
        Earth-relative point-mass state (V, gamma, psi_v, N, E, R, m) at the exit [SI].
    t_exit_s
        Its time [s] (any axis; the result's times are on it).
    delta_i_deg
        Target inclination [deg].
    exhaust_velocity_m_s
        Exhaust velocity of the engine that burns [m/s] (default: the plan's vehicle).

    """
    exhaust = exhaust_velocity_m_s or problem.exhaust_velocity_m_s
    x_a, t_a = _coast_to_apoapsis(problem, exit_state, t_exit_s)
    r_a, v_a = state_to_inertial(x_a, problem.earth)
    v_new = v_a + sum(c * axis for c, axis in zip(impulse_up_east_north_m_s, local_axes(r_a)))
    dv = float(np.linalg.norm(v_new - v_a))
    mass = float(x_a[6]) * math.exp(-dv / exhaust)
    return _final_orbit(problem, 'open loop', float(np.linalg.norm(r_a)), [dv], mass, r_a,
                        v_new, delta_i_deg, t_a)


def _circular_velocity(r: np.ndarray, v_arrival: np.ndarray, radius_m: float,
                       inclination_rad: float, mu_m3_s2: float) -> np.ndarray:
    """
    Circular velocity at ``r`` on an orbit of inclination ``inclination_rad``.

    Horizontal, speed sqrt(mu / radius_m); of the two headings with cos(i) = cos(psi) cos(N)
    (N the latitude of ``r``) the one nearer the arrival's; psi = 0 where |N| > i (the
    inclination then is |N|, the nearest reachable).
    """
    up, east, north = local_axes(r)
    latitude = math.asin(float(np.clip(up[2], -1.0, 1.0)))
    ratio = min(1.0, math.cos(inclination_rad) / max(math.cos(latitude), 1e-12))
    heading = math.acos(ratio)
    arrival_north = float(v_arrival @ north)
    if arrival_north < 0.0:
        heading = -heading
    direction = math.cos(heading) * east + math.sin(heading) * north
    return math.sqrt(mu_m3_s2 / radius_m) * direction


def _transfer_cost(heading_rad: float, r_a: np.ndarray, v_a: np.ndarray, r_target_m: float,
                   inclination_rad: float, mu: float) -> tuple[float, float, np.ndarray]:
    """Kepler |dv1|, |dv2| and the velocity after dv1 of the transfer with ``heading_rad``."""
    up, east, north = local_axes(r_a)
    radius = float(np.linalg.norm(r_a))
    direction = math.cos(heading_rad) * east + math.sin(heading_rad) * north
    v_1 = math.sqrt(2.0 * mu * r_target_m / (radius * (radius + r_target_m))) * direction
    # Half an ellipse later: the antipodal point at the target radius, velocity reversed.
    r_2 = -r_target_m * up
    v_2 = -math.sqrt(2.0 * mu * radius / (r_target_m * (radius + r_target_m))) * direction
    dv_2 = _circular_velocity(r_2, v_2, r_target_m, inclination_rad, mu) - v_2
    return float(np.linalg.norm(v_1 - v_a)), float(np.linalg.norm(dv_2)), v_1


def replan_circularization(problem: PlaneChangeProblem, exit_state: np.ndarray,
                           t_exit_s: float, delta_i_deg: float,
                           exhaust_velocity_m_s: float | None = None) -> ExitOrbit:
    """
    Re-plan and fly the circularization from the measured exit state (module docstring).

    Parameters
    ----------
    problem
        The planner's problem (target radius, models, coast attitude).
    exit_state
        Earth-relative point-mass state (V, gamma, psi_v, N, E, R, m) at the exit [SI].
    t_exit_s
        Its time [s].
    delta_i_deg
        Target inclination (the plane change from the equatorial orbit) [deg].
    exhaust_velocity_m_s
        Exhaust velocity of the engine that burns [m/s] (default: the plan's vehicle).

    Raises
    ------
    PlannerError
        When the exit orbit has no apoapsis or the transfer never reaches its other apsis.

    """
    exhaust = exhaust_velocity_m_s or problem.exhaust_velocity_m_s
    mu, r_t = problem.earth.mu_m3_s2, problem.target_radius_m
    inclination = math.radians(delta_i_deg)
    x_a, t_a = _coast_to_apoapsis(problem, exit_state, t_exit_s)
    r_a, v_a = state_to_inertial(x_a, problem.earth)
    _, east, north = local_axes(r_a)
    arrival_heading = math.atan2(float(v_a @ north), float(v_a @ east))
    best = minimize_scalar(
        lambda psi: sum(_transfer_cost(psi, r_a, v_a, r_t, inclination, mu)[:2]),
        bounds=(arrival_heading - 0.5 * math.pi, arrival_heading + 0.5 * math.pi),
        method='bounded', options={'xatol': 1e-10})
    dv_1, _, v_1 = _transfer_cost(float(best.x), r_a, v_a, r_t, inclination, mu)
    mass_1 = float(x_a[6]) * math.exp(-dv_1 / exhaust)
    # Fly the transfer to its other apsis, then the second impulse from the state reached.
    x_1 = np.array([*relative_state(r_a, v_1, problem.earth), mass_1], dtype=float)
    radius_a = float(np.linalg.norm(r_a))
    event = periapsis(True, 'apsis') if r_t < radius_a else apoapsis(True, 'apsis')
    period = 2.0 * math.pi * math.sqrt((0.5 * (radius_a + r_t)) ** 3 / mu)
    # It starts at an apsis of the other kind: the event fires at the next one only.
    transfer = propagate(problem.model, x_1, (t_a, t_a + period),
                         np.array([problem.coast_alpha_rad, 0.0, 0.0]),
                         events=[event], config=PropagatorConfig(
                             relative_tolerance=1e-12, absolute_tolerance=1e-9))
    if transfer.terminated_by != 'apsis':
        raise PlannerError('exit guidance: the transfer never reached its other apsis '
                           f'({transfer.message})', 'coast', 0)
    r_2, v_2 = state_to_inertial(transfer.final_state, problem.earth)
    radius_2 = float(np.linalg.norm(r_2))
    v_new = _circular_velocity(r_2, v_2, radius_2, inclination, mu)
    dv_2 = float(np.linalg.norm(v_new - v_2))
    mass_2 = float(transfer.final_state[6]) * math.exp(-dv_2 / exhaust)
    return _final_orbit(problem, 're-planned', radius_a, [dv_1, dv_2], mass_2, r_2, v_new,
                        delta_i_deg, float(transfer.t[-1]))
