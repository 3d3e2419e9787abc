# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Speed of the aerodynamic model, and the aerothermal figures along the paper's altitudes.

Prints the median time of one evaluation of the full coefficients (Table 1 body with the Kn/M
correction plus the three control surfaces): numerically through
``TransitionAerodynamics.coefficients`` with floats, per point for an array, through the
``casadi.Function`` (called from Python), and of its Jacobian. Then, for V = 7315 m/s (the
paper's case 1) at 75, 80, 85 and 90 km of the US Standard Atmosphere 1976 (``ussa1976``
directly): Mach and Knudsen numbers, heat-transfer rate, radiative-equilibrium wall temperature,
(L/D)max and its angle of attack.

Run: ``.venv/bin/python bench/bench_aerodynamics.py``.
"""

import math
import statistics
import time

from aeroassist_ros.core.models.aero.heating import sutton_graves_heat_rate_W_m2
from aeroassist_ros.core.models.interfaces import ControlDeflections
from aeroassist_ros.core.models.vehicle import load_vehicle
import casadi as ca
import numpy as np

REPEATS = 7
#: Universal gas constant of US76 [J/(mol K)] and the Avogadro constant [1/mol].
GAS_CONSTANT = 8.31432
AVOGADRO = 6.02214076e23


def median_seconds(call, number: int) -> float:
    """Median over REPEATS runs of the mean time of ``number`` calls [s]."""
    runs = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(number):
            call()
        runs.append((time.perf_counter() - start) / number)
    return statistics.median(runs)


def speed() -> None:
    start = time.perf_counter()
    model = load_vehicle().aerodynamics
    function = model.coefficient_function()
    model.coefficients(0.3, 0.0, 21.0, 0.07)  # builds the numeric evaluator
    print(f'load + build: {time.perf_counter() - start:.3f} s '
          f'({function.n_instructions()} SX instructions)')
    controls = ControlDeflections(0.05, -0.02, 0.03)
    args = (0.35, 0.02, 25.0, 0.1, 0.05, -0.02, 0.03, 200.0)
    numeric = median_seconds(lambda: model.coefficients(0.35, 0.02, 25.0, 0.1, controls, 200.0),
                             5000)
    print(f'numeric coefficients(), floats:          {numeric * 1e6:8.2f} us')
    alpha = np.linspace(0.0, 0.8, 1000)
    arrays = median_seconds(lambda: model.coefficients(alpha, 0.02, 25.0, 0.1, controls, 200.0),
                            20)
    print(f'numeric coefficients(), 1000-array:      {arrays * 1e6 / alpha.size:8.2f} us/point')
    called = median_seconds(lambda: function(*args), 5000)
    print(f'casadi.Function call from Python:        {called * 1e6:8.2f} us')
    x = [ca.SX.sym(n) for n in ('a', 'b', 'm', 'k', 'de', 'da', 'dr', 't')]
    jacobian = ca.Function('coefficient_jacobian', x, [ca.jacobian(function(*x), ca.vertcat(*x))])
    jac = median_seconds(lambda: jacobian(*args), 2000)
    print(f'Jacobian (6x8) Function call:            {jac * 1e6:8.2f} us')
    ld = median_seconds(lambda: model.max_lift_to_drag(25.0, 0.1, 200.0), 20)
    print(f'numeric max_lift_to_drag():              {ld * 1e3:8.2f} ms')


def flight_conditions(speed_m_s: float = 7315.0) -> None:
    try:
        import ussa1976
    except ImportError:  # pragma: no cover - the package is a dependency
        print('ussa1976 not installed: flight-condition table skipped')
        return
    model = load_vehicle().aerodynamics
    altitudes = np.array([75e3, 80e3, 85e3, 90e3])
    data = ussa1976.compute(z=altitudes)
    rho, temperature = data['rho'].values, data['t'].values
    mean_free_path, number = data['mfp'].values, data['n_tot'].values
    molar_mass = rho / number * AVOGADRO
    gamma = load_vehicle().config.aerodynamics.ratio_of_specific_heats
    sound = np.sqrt(gamma * GAS_CONSTANT * temperature / molar_mass)
    print(f'\nV = {speed_m_s:.0f} m/s, US76 (ussa1976); heat rate limit 50 W/cm^2, wall '
          'temperature limit 1666 K (37.1 W/cm^2 at emissivity 0.85)')
    print(' h [km]   Mach     Kn   q [W/cm^2] (Sutton-Graves)  T_w [K]  (L/D)max  alpha* [deg]')
    for i, h in enumerate(altitudes):
        mach = speed_m_s / sound[i]
        kn = model.knudsen_number(mean_free_path[i])
        q = model.heat_rate_W_m2(rho[i], speed_m_s, mach, kn, temperature[i])
        sg = sutton_graves_heat_rate_W_m2(rho[i], speed_m_s)
        ld, alpha = model.max_lift_to_drag(mach, kn, temperature[i])
        print(f'{h / 1e3:7.0f} {mach:6.2f} {kn:7.4f} {q / 1e4:9.1f}   ({sg / 1e4:6.1f})'
              f'          {model.wall_temperature_K(q):7.0f} {ld:9.3f} {math.degrees(alpha):9.2f}')
    ld, alpha = model.max_lift_to_drag(21.0, 0.07, 198.64)
    print(f'Table 1 condition (M = 21, Kn = 0.07): (L/D)max = {ld:.3f} at alpha = '
          f'{math.degrees(alpha):.2f} deg')


if __name__ == '__main__':
    speed()
    flight_conditions()
