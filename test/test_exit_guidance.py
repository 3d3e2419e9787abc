# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""The circularization after the pass: open loop and re-planned, against Kepler's closed forms."""

from __future__ import annotations

import dataclasses
import math

from aeroassist_ros.core.dynamics.point_mass import PointMassModel
from aeroassist_ros.core.earth.kepler import local_axes, relative_state, state_to_inertial
from aeroassist_ros.core.models.atmosphere import build_atmosphere
from aeroassist_ros.core.models.vehicle import load_vehicle
from aeroassist_ros.core.planner.problems.plane_change import PlaneChangeConfig
from aeroassist_ros.core.planner.problems.plane_change.exit_guidance import (
    open_loop_circularization, replan_circularization)
from aeroassist_ros.core.planner.problems.plane_change.problem import plane_change_problem
import numpy as np
import pytest


@pytest.fixture(scope='module')
def vacuum_problem():
    """Return the plane-change problem with its coasts in vacuum (Kepler is then exact)."""
    vehicle = load_vehicle()
    problem = plane_change_problem(PlaneChangeConfig.from_mapping({'trim': False}), vehicle,
                                   build_atmosphere())
    return dataclasses.replace(problem, model=PointMassModel(vehicle.propulsion,
                                                             earth=problem.earth))


def _apoapsis_exit(problem, apoapsis_m, periapsis_m, inclination_deg):
    """Point-mass state at the apoapsis of an orbit (inclined, ascending node at x)."""
    mu = problem.earth.mu_m3_s2
    a = 0.5 * (apoapsis_m + periapsis_m)
    speed = math.sqrt(mu * (2.0 / apoapsis_m - 1.0 / a))
    i = math.radians(inclination_deg)
    r = np.array([0.0, apoapsis_m * math.cos(i), apoapsis_m * math.sin(i)])  # 90 deg past node
    v = speed * np.array([-1.0, 0.0, 0.0])
    return np.array([*relative_state(r, v, problem.earth), 8000.0]), speed


def test_a_coplanar_replan_is_the_hohmann_transfer(vacuum_problem):
    problem = vacuum_problem
    mu, r_t = problem.earth.mu_m3_s2, problem.target_radius_m
    r_a = r_t + 100e3
    x, v_a = _apoapsis_exit(problem, r_a, r_t - 100e3, 0.0)
    orbit = replan_circularization(problem, x, 0.0, 0.0)
    transfer = 0.5 * (r_a + r_t)
    dv1 = v_a - math.sqrt(mu * (2.0 / r_a - 1.0 / transfer))
    dv2 = math.sqrt(mu * (2.0 / r_t - 1.0 / transfer)) - math.sqrt(mu / r_t)
    assert orbit.impulses_m_s == pytest.approx((abs(dv1), abs(dv2)), abs=1e-4)
    assert abs(orbit.radius_error_m) < 1e-2
    assert orbit.eccentricity < 1e-9
    assert orbit.lands_in_target()


def test_an_exit_at_the_target_radius_needs_one_impulse_with_the_whole_plane_change(
        vacuum_problem):
    """Apoapsis = target radius: the first impulse circularizes and turns, the second is 0."""
    problem = vacuum_problem
    mu, r_t = problem.earth.mu_m3_s2, problem.target_radius_m
    x, v_a = _apoapsis_exit(problem, r_t, r_t - 150e3, 8.0)
    orbit = replan_circularization(problem, x, 0.0, 10.0)
    v_c = math.sqrt(mu / r_t)
    # 90 deg past the node (latitude 8 deg, heading 0) an orbit of 10 deg needs the heading
    # psi with cos(10 deg) = cos(psi) cos(8 deg): the velocity turns by psi about the vertical.
    turn = math.acos(math.cos(math.radians(10.0)) / math.cos(math.radians(8.0)))
    expected = math.sqrt(v_a ** 2 + v_c ** 2 - 2.0 * v_a * v_c * math.cos(turn))
    assert orbit.impulses_m_s[0] == pytest.approx(expected, rel=1e-6)
    assert orbit.impulses_m_s[1] < 1e-3
    assert orbit.inclination_deg == pytest.approx(10.0, abs=1e-9)
    assert orbit.lands_in_target()
    # The same impulse given open loop (in local up/east/north) lands too: it is the plan.
    open_loop = open_loop_circularization(problem, _planned_components(problem, x, 10.0), x,
                                          0.0, 10.0)
    assert open_loop.lands_in_target()
    assert open_loop.delta_v_m_s == pytest.approx(expected, rel=1e-6)


def _planned_components(problem, x, inclination_deg):
    """Up/east/north of the single impulse: circular, horizontal, heading for the inclination."""
    r, v = state_to_inertial(x, problem.earth)
    up, east, north = local_axes(r)
    latitude = math.asin(up[2])
    heading = math.acos(math.cos(math.radians(inclination_deg)) / math.cos(latitude))
    heading = math.copysign(heading, float(v @ north))
    target = math.sqrt(problem.earth.mu_m3_s2 / np.linalg.norm(r)) * (
        math.cos(heading) * east + math.sin(heading) * north)
    dv = target - v
    return tuple(float(dv @ axis) for axis in (up, east, north))


def test_open_loop_misses_by_the_apoapsis_error(vacuum_problem):
    """The planned impulse at an apoapsis 20 km too high leaves the orbit 20 km too high."""
    problem = vacuum_problem
    r_t = problem.target_radius_m
    x_plan, _ = _apoapsis_exit(problem, r_t, r_t - 150e3, 10.0)
    impulse = _planned_components(problem, x_plan, 10.0)
    x_high, _ = _apoapsis_exit(problem, r_t + 20e3, r_t - 150e3, 10.0)
    orbit = open_loop_circularization(problem, impulse, x_high, 0.0, 10.0)
    assert not orbit.lands_in_target()
    assert orbit.apoapsis_altitude_m == pytest.approx(r_t + 20e3 - problem.earth.radius_m,
                                                      abs=1.0)
    assert orbit.radius_error_m > 5e3
    replanned = replan_circularization(problem, x_high, 0.0, 10.0)
    assert replanned.lands_in_target()
    assert replanned.delta_v_m_s > orbit.delta_v_m_s
