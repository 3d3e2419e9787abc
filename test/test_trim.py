# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The trimmed planning model (DESIGN.md 4.13): the plan's lift and drag are the trimmed vehicle's.

The trim deflection of the table must zero the full model's pitching moment (checked against
an independent root search with scipy's brentq on the vehicle's own model, not against the
table's Newton iteration), the planned pass must fly at C_my ~ 0 (the 6-DOF trim of the
inverse simulation), and the trimmed coefficients must differ from the clean body's exactly by
the elevator's increment.
"""

from aeroassist_ros.core.earth.constants import DEG
from aeroassist_ros.core.models.aero.trim import TrimmedAerodynamics
from aeroassist_ros.core.models.interfaces import ControlDeflections
from aeroassist_ros.core.models.vehicle import load_vehicle
from aeroassist_ros.core.planner.problems.plane_change import PlaneChangeConfig, PlaneChangePlanner
import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

#: One elevator degree changes C_my by about 6e-4 at alpha = 20 deg (Table 1 has C_my of a few
#: 1e-4): a residual of 1e-5 is a few hundredths of a degree.
_RESIDUAL = 1e-5


@pytest.fixture(scope='module', params=['reference_spacecraft', 'reference_spacecraft_rarefied'])
def trimmed(request):
    vehicle = load_vehicle(request.param)
    limits = vehicle.control_surfaces.elevator.deflection_limits_rad
    return vehicle, TrimmedAerodynamics(vehicle.aerodynamics, limits)


def _pitching_moment(aero, alpha, mach, knudsen, elevator, temperature=198.64):
    return float(aero.coefficients(alpha, 0.0, mach, knudsen, ControlDeflections(elevator),
                                   temperature).C_my)


@pytest.mark.parametrize('alpha_deg', [5.0, 12.5, 20.6, 27.3, 34.0, 41.0])
@pytest.mark.parametrize('knudsen', [3e-4, 2.7e-3, 0.05])
def test_trim_deflection_zeroes_the_pitching_moment(trimmed, alpha_deg, knudsen):
    vehicle, trim = trimmed
    low, high = vehicle.control_surfaces.elevator.deflection_limits_rad
    alpha, mach = alpha_deg * DEG, 25.3
    reference = brentq(lambda d: _pitching_moment(vehicle.aerodynamics, alpha, mach, knudsen, d),
                       -10.0 * DEG, 10.0 * DEG, xtol=1e-12)
    assert low < reference < high
    table = trim.trim_elevator_rad(alpha, mach, knudsen)
    assert table == pytest.approx(reference, abs=0.02 * DEG)
    # The moment left is what a few hundredths of a degree of elevator give.
    authority = abs(_pitching_moment(vehicle.aerodynamics, alpha, mach, knudsen, reference + DEG)
                    - _pitching_moment(vehicle.aerodynamics, alpha, mach, knudsen, reference))
    residual = abs(_pitching_moment(vehicle.aerodynamics, alpha, mach, knudsen, table))
    assert residual < 0.03 * authority


def test_trimmed_coefficients_are_the_base_model_at_the_trim_deflection(trimmed):
    vehicle, trim = trimmed
    alpha, mach, knudsen, temperature = 0.4, 24.0, 1e-3, 250.0
    delta = trim.trim_elevator_rad(alpha, mach, knudsen)
    ours = trim.coefficients(alpha, 0.0, mach, knudsen, ControlDeflections(), temperature)
    base = vehicle.aerodynamics.coefficients(alpha, 0.0, mach, knudsen,
                                             ControlDeflections(delta), temperature)
    np.testing.assert_allclose(np.asarray(ours, dtype=float), np.asarray(base, dtype=float),
                               rtol=0, atol=1e-15)
    clean = vehicle.aerodynamics.coefficients(alpha, 0.0, mach, knudsen, ControlDeflections(),
                                              temperature)
    assert abs(float(clean.C_my)) > 10 * abs(float(ours.C_my))
    # Symbolic and numeric paths agree (the planner uses the symbolic one).
    x = ca.MX.sym('x', 3)
    sym = ca.Function('c', [x], [ca.vertcat(*trim.coefficients(
        x[0], 0.0, x[1], x[2], ControlDeflections(), temperature))])
    np.testing.assert_allclose(np.asarray(sym([alpha, mach, knudsen])).ravel(),
                               np.asarray(ours, dtype=float), rtol=1e-12, atol=1e-15)


def test_the_planned_pass_is_trimmed():
    """Along the plan (coarse test mesh), the full model's C_my at the planned flight is ~0."""
    vehicle = load_vehicle()
    config = PlaneChangeConfig().with_overrides({
        'coarse_start': False, 'guess.starts': 1, 'transcription.intervals': 10,
        'transcription.degree': 5})
    planner = PlaneChangePlanner(config, vehicle)
    result = planner.solve(5.0, validate=False)
    profiles = result.profiles
    in_pass = (profiles['phase'] == 1) & (profiles['dynamic_pressure_Pa'] > 100.0)
    alpha = profiles['angle_of_attack_rad'][in_pass]
    mach, knudsen = profiles['mach'][in_pass], profiles['knudsen'][in_pass]
    trim = planner.problem.aerodynamics
    delta = trim.trim_elevator_rad(alpha, mach, knudsen)
    coefficients = vehicle.aerodynamics.coefficients(
        alpha, 0.0 * alpha, mach, knudsen, ControlDeflections(delta, 0.0 * alpha, 0.0 * alpha),
        trim.freestream_temperature_K + 0.0 * alpha)
    assert np.max(np.abs(np.asarray(coefficients.C_my))) < _RESIDUAL
    # Untrimmed, the same flight has a pitching moment the trim removes.
    clean = vehicle.aerodynamics.coefficients(
        alpha, 0.0 * alpha, mach, knudsen, ControlDeflections(0.0 * alpha, 0.0 * alpha,
                                                              0.0 * alpha),
        trim.freestream_temperature_K + 0.0 * alpha)
    assert np.max(np.abs(np.asarray(clean.C_my))) > 10 * _RESIDUAL
    assert np.all(np.isfinite(delta))
