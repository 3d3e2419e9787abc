# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Sensitivity of the optimal plane change to the modelling choices the paper leaves open.

The paper gives the vehicle's mass, inertia, area, length and span, Table 1 and the heating
limits, but not: the length of its Knudsen number in practice (DESIGN.md 4.4: the overall length
as written, or a length calibrated so that Kn(80 km) = 0.07), the nose radius and emissivity of
its heating model (4.8), which limits bind, and how Table 1's rolling-moment column is scaled
(printed "C_mx x 10"). :func:`sensitivity_study` re-plans the optimum with each choice changed
alone (:data:`SENSITIVITY_CASES`) and reports m_p/m_i beside the baseline's.

Each case is warm-started from the baseline plan of the same Delta i_f (the cold multi-start is
the fallback), so a study of ten cases costs about ten plans. The rolling moment enters only the
attitude level of the inverse simulation, not the point-mass plan: its row is computed like the
others and shows no change (where it matters, the aileron deflections of the inverse simulation,
is described in the README).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import dataclasses
import math
from typing import Any

from ..models.vehicle import load_vehicle
from ..planner.problems.plane_change import (PlaneChangeConfig, PlaneChangePlanner,
                                             PlaneChangeUnreachable)
from ..planner.solve import PlannerError

__all__ = ['SENSITIVITY_CASES', 'SensitivityCase', 'sensitivity_study']


@dataclasses.dataclass(frozen=True)
class SensitivityCase:
    """One modelling choice changed alone: which factor, the value, and how it is set."""

    factor: str
    label: str
    vehicle: str | None = None
    vehicle_overrides: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    planner_overrides: Mapping[str, Any] = dataclasses.field(default_factory=dict)


#: The choices of the study (the issue's list); the baseline is the default vehicle file with
#: both heating limits, nose radius 1 m, emissivity 0.85, C_mx read as x 10^3.
SENSITIVITY_CASES: tuple[SensitivityCase, ...] = (
    SensitivityCase('Knudsen reference length', 'l_ref = 6.3 cm (rarefied vehicle)',
                    vehicle='reference_spacecraft_rarefied'),
    SensitivityCase('nose radius', 'R_N = 0.5 m',
                    vehicle_overrides={'heating.nose_radius_m': 0.5}),
    SensitivityCase('nose radius', 'R_N = 2 m',
                    vehicle_overrides={'heating.nose_radius_m': 2.0}),
    SensitivityCase('emissivity', 'epsilon = 0.80', vehicle_overrides={'heating.emissivity': 0.8}),
    SensitivityCase('emissivity', 'epsilon = 0.90', vehicle_overrides={'heating.emissivity': 0.9}),
    SensitivityCase('heating limits', 'heat rate only (no wall-temperature limit)',
                    planner_overrides={'wall_temperature_limit_K': 1e5}),
    SensitivityCase('heating limits', 'none', planner_overrides={
        'wall_temperature_limit_K': 1e5, 'heat_rate_limit_W_cm2': 1e6}),
    SensitivityCase('Table 1 rolling moment', 'C_mx x 10 as printed',
                    vehicle_overrides={'aerodynamics.table_rolling_moment_factor': 1.0}),
)


def _row(delta_i: float, case: SensitivityCase | None, result: Any, baseline: float | None,
         error: str = '') -> dict[str, Any]:
    fraction = math.nan if result is None else float(result.propellant_fraction)
    check = getattr(result, 'reintegration', None)
    summary = result.summary() if result is not None else {}
    return {
        'delta_i_deg': delta_i,
        'factor': 'baseline' if case is None else case.factor,
        'case': 'paper reading (default vehicle)' if case is None else case.label,
        'propellant_fraction': fraction,
        'change': (fraction - baseline) if baseline is not None else 0.0,
        'lands_in_target': bool(check.lands_in_target) if check is not None else False,
        'limits_respected': bool(check.limits_respected) if check is not None else False,
        'min_altitude_km': summary.get('min_altitude_m', math.nan) / 1e3,
        'max_heat_rate_W_cm2': summary.get('max_heat_rate_W_cm2', math.nan),
        'max_wall_temperature_K': summary.get('max_wall_temperature_K', math.nan),
        'error': error,
    }


def sensitivity_study(delta_i_deg: Sequence[float],
                      cases: Sequence[SensitivityCase] = SENSITIVITY_CASES,
                      config: PlaneChangeConfig | None = None,
                      vehicle: str = 'reference_spacecraft',
                      progress: Callable[[str], None] | None = None) -> list[dict[str, Any]]:
    """
    Re-plan the optimum of each Delta i_f with each modelling choice changed alone.

    Parameters
    ----------
    delta_i_deg
        Target inclination changes [deg].
    cases
        The choices to change (default :data:`SENSITIVITY_CASES`).
    config
        Planner settings of every plan (default: the declared defaults).
    vehicle
        The baseline vehicle file.
    progress
        Called with a line of text before each plan.

    Returns
    -------
    list of dict
        One row per (Delta i_f, case), the baseline first: ``propellant_fraction``, ``change``
        (against the baseline of the same Delta i_f), ``lands_in_target``,
        ``limits_respected``, ``min_altitude_km``, ``max_heat_rate_W_cm2``,
        ``max_wall_temperature_K`` and ``error`` (the planner's message where no plan was
        found; the fraction is then NaN).

    """
    config = config or PlaneChangeConfig()
    say = progress or (lambda line: None)
    rows: list[dict[str, Any]] = []
    for delta_i in delta_i_deg:
        say(f'{delta_i:g} deg: baseline')
        base = PlaneChangePlanner(config, load_vehicle(vehicle)).solve(float(delta_i))
        rows.append(_row(float(delta_i), None, base, None))
        for case in cases:
            say(f'{delta_i:g} deg: {case.factor}: {case.label}')
            planner = PlaneChangePlanner(
                config.with_overrides(dict(case.planner_overrides)) if case.planner_overrides
                else config,
                load_vehicle(case.vehicle or vehicle,
                             overrides=dict(case.vehicle_overrides) or None))
            result, error = None, ''
            try:
                result = planner.solve(float(delta_i), warm_start=base)
            except (PlaneChangeUnreachable, PlannerError):
                try:
                    result = planner.solve(float(delta_i))
                except PlaneChangeUnreachable as failure:
                    error = str(failure)
            rows.append(_row(float(delta_i), case, result, base.propellant_fraction, error))
    return rows
