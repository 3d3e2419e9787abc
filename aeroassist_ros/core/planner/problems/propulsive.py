# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
All-propulsive plane change between circular orbits of one radius: the reference to beat.

What is considered (impulsive burns, rocket equation with c = Isp g0 per burn; the propellant
fraction of a sequence of burns is ``1 - exp(-sum |Delta v| / c)``):

* **single impulse** at a node: Delta v = 2 V sin(Delta i / 2), V = sqrt(mu / r) the inertial
  circular speed (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed.,
  section 6.4);
* **two impulses**, the plane change split between the two nodes (theta and Delta i - theta):
  2 V (sin(theta/2) + sin((Delta i - theta)/2)) >= 2 V sin(Delta i / 2) for every split (sin
  is concave), so it never beats the single impulse; it is evaluated and reported as such (any
  other two-impulse sequence leaves the orbit non-circular or at another radius);
* **three impulses** (bi-elliptic plane change): raise the apoapsis to r_b with a burn that
  also turns the plane by theta_1, turn by Delta i - 2 theta_1 at the apoapsis where the speed
  is low, and come back with the mirror burn (Vallado section 6.4, "combined maneuvers";
  Edelbaum 1967). The total is minimised over r_b (up to ``max_apoapsis_ratio`` r) and
  theta_1 (a log grid of r_b, then a local refinement). With all of the plane change at the
  apoapsis it beats the single impulse only above about 38.9 deg; with the plane change split
  between the burns it is better at every angle, by a little: combined with a plane change the
  apoapsis raise costs only to second order (sqrt(a^2 + b^2) ~ b + a^2 / 2b) while the apoapsis
  burn saves to first order. Measured by this function: 0.08 % of propellant at 5 deg, 0.3 %
  at 10 deg, 2 % at 30 deg, with r_b / r = 1.004, 1.017, 1.18.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.optimize import minimize, minimize_scalar

from ...earth.constants import STANDARD_GRAVITY_M_S2

__all__ = ['PropulsiveComparison', 'PropulsiveManeuver', 'propulsive_plane_change']


@dataclasses.dataclass(frozen=True)
class PropulsiveManeuver:
    """One impulsive sequence: the burns [m/s], their sum and the propellant fraction."""

    name: str
    impulses_m_s: tuple[float, ...]
    total_delta_v_m_s: float
    propellant_fraction: float
    #: Apoapsis radius of the transfer [m] (three impulses), else the orbit radius.
    apoapsis_radius_m: float
    #: Plane change done by each burn [deg].
    plane_change_deg: tuple[float, ...]

    def as_dict(self) -> dict[str, object]:
        """Plain-Python form for JSON."""
        return dataclasses.asdict(self)


@dataclasses.dataclass(frozen=True)
class PropulsiveComparison:
    """The sequences considered and the best of them."""

    delta_i_deg: float
    single: PropulsiveManeuver
    two_impulse: PropulsiveManeuver
    three_impulse: PropulsiveManeuver

    @property
    def best(self) -> PropulsiveManeuver:
        """Return the sequence with the least propellant."""
        return min((self.single, self.two_impulse, self.three_impulse),
                   key=lambda m: m.propellant_fraction)

    def as_dict(self) -> dict[str, object]:
        """Plain-Python form for JSON (DESIGN.md section 7 summary)."""
        return {'delta_i_deg': self.delta_i_deg, 'best': self.best.name,
                'propellant_fraction': self.best.propellant_fraction,
                'single': self.single.as_dict(), 'two_impulse': self.two_impulse.as_dict(),
                'three_impulse': self.three_impulse.as_dict()}


def _fraction(delta_v: float, exhaust: float) -> float:
    return 1.0 - math.exp(-delta_v / exhaust)


def _three_impulse_delta_v(r: float, r_b: float, theta_1: float, delta_i: float,
                           mu: float) -> tuple[float, float]:
    v_c = math.sqrt(mu / r)
    v_p = math.sqrt(2.0 * mu * r_b / (r * (r + r_b)))
    v_a = v_p * r / r_b
    first = math.sqrt(max(v_c * v_c + v_p * v_p - 2.0 * v_c * v_p * math.cos(theta_1), 0.0))
    middle = 2.0 * v_a * math.sin(0.5 * abs(delta_i - 2.0 * theta_1))
    return first, middle


def propulsive_plane_change(delta_i_deg: float, radius_m: float, mu_m3_s2: float,
                            specific_impulse_s: float,
                            max_apoapsis_ratio: float = 60.0) -> PropulsiveComparison:
    """
    Propellant of the all-propulsive plane change by one, two and three impulses.

    Parameters
    ----------
    delta_i_deg
        Inclination change [deg], in [0, 180).
    radius_m
        Radius of the circular orbit (start and end) [m].
    mu_m3_s2
        Gravitational parameter.
    specific_impulse_s
        Specific impulse [s] (c = Isp g0).
    max_apoapsis_ratio
        Largest r_b / r searched for the bi-elliptic sequence.

    """
    if not 0.0 <= delta_i_deg < 180.0:
        raise ValueError(f'delta_i_deg: {delta_i_deg} must lie in [0, 180)')
    if radius_m <= 0 or mu_m3_s2 <= 0 or specific_impulse_s <= 0:
        raise ValueError('radius_m, mu_m3_s2 and specific_impulse_s must be positive')
    exhaust = specific_impulse_s * STANDARD_GRAVITY_M_S2
    delta_i = math.radians(delta_i_deg)
    speed = math.sqrt(mu_m3_s2 / radius_m)
    one = 2.0 * speed * math.sin(0.5 * delta_i)
    single = PropulsiveManeuver('single impulse', (one,), one, _fraction(one, exhaust),
                                radius_m, (delta_i_deg,))
    half = 2.0 * speed * math.sin(0.25 * delta_i)
    two = PropulsiveManeuver('two impulses, half the plane change at each node', (half, half),
                             2 * half, _fraction(2 * half, exhaust), radius_m,
                             (0.5 * delta_i_deg, 0.5 * delta_i_deg))

    def total(z: np.ndarray) -> float:
        r_b = radius_m * (1.0 + float(z[0]) ** 2)
        theta_1 = 0.5 * delta_i * float(np.clip(z[1], 0.0, 1.0))
        first, middle = _three_impulse_delta_v(radius_m, r_b, theta_1, delta_i, mu_m3_s2)
        return 2.0 * first + middle

    # Global search on a log grid of r_b (theta_1 by a bounded scalar search at each), then a
    # local refinement of both: the sum has a degenerate local minimum at r_b = r.
    upper = math.sqrt(max_apoapsis_ratio - 1.0)
    best_z, best_value = np.array([0.0, 0.0]), math.inf
    for ratio in np.geomspace(1.0 + 1e-4, max_apoapsis_ratio, 160):
        z0 = math.sqrt(ratio - 1.0)
        inner = minimize_scalar(lambda f: total(np.array([z0, f])), bounds=(0.0, 1.0),
                                method='bounded', options={'xatol': 1e-6})
        if inner.fun < best_value:
            best_z, best_value = np.array([z0, float(inner.x)]), float(inner.fun)
    result = minimize(total, best_z, method='L-BFGS-B', bounds=[(0.0, upper), (0.0, 1.0)])
    if result.fun < best_value:
        best_z = result.x
    r_b = radius_m * (1.0 + best_z[0] ** 2)
    theta_1 = 0.5 * delta_i * float(best_z[1])
    first, middle = _three_impulse_delta_v(radius_m, r_b, theta_1, delta_i, mu_m3_s2)
    three = PropulsiveManeuver(
        'three impulses (bi-elliptic, plane change split)', (first, middle, first),
        2 * first + middle, _fraction(2 * first + middle, exhaust), float(r_b),
        (math.degrees(theta_1), math.degrees(delta_i - 2 * theta_1), math.degrees(theta_1)))
    return PropulsiveComparison(float(delta_i_deg), single, two, three)
