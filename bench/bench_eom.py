# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Time the equations of motion: numeric (numpy) right-hand side against compiled casadi.Function.

For the point-mass (C8) and rigid-body (6-DOF) equations, in vacuum and with the US76 atmosphere
and the vehicle's aerodynamic model, prints the median over several runs of the time of one
numpy RHS evaluation, one casadi.Function RHS evaluation called with numpy arguments (with and
without conversion of the result to numpy) and through its zero-copy buffer
(:class:`~aeroassist_ros.core.dynamics.BufferedFunction`), one buffered Jacobian and one buffered
RK4
step, then the throughput of
:func:`~aeroassist_ros.core.dynamics.propagation.propagate` (``python bench/bench_eom.py``).
"""

import statistics
import time
from typing import Callable

from aeroassist_ros.core.dynamics import (BufferedFunction, point_mass_state, PointMassModel,
                                          RigidBodyModel)
from aeroassist_ros.core.dynamics.propagation import discrete_step_function, propagate
from aeroassist_ros.core.models.atmosphere import US76Atmosphere
from aeroassist_ros.core.models.vehicle import load_vehicle
import numpy as np

RUNS = 7
CALLS = 500


def median_call_time_s(func: Callable[[], object], calls: int = CALLS, runs: int = RUNS) -> float:
    """Median over ``runs`` of the mean time of one call [s], after one warm-up call."""
    func()
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        for _ in range(calls):
            func()
        times.append((time.perf_counter() - start) / calls)
    return statistics.median(times)


def median_run_time_s(func: Callable[[], object], runs: int = 3) -> float:
    """Median wall time [s] of ``runs`` calls of ``func``."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        func()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    """Print the timings."""
    vehicle = load_vehicle()
    atmosphere = US76Atmosphere()
    x_pm = point_mass_state(75e3, 0.05, 0.1, 7200.0, -0.001, 0.2, 8562.0)
    u_pm = np.array([0.3, 0.4, 2e4])
    u_rb = np.array([2e4, 0.02, 0.0, 0.01])
    print(f'median of {RUNS} runs; one call = mean over {CALLS} calls')
    for environment in ('vacuum', 'US76 + vehicle aero'):
        air = environment != 'vacuum'
        models = {
            'point mass (7 states)': (PointMassModel(
                vehicle.propulsion, vehicle.aerodynamics if air else None,
                atmosphere if air else None), x_pm, u_pm),
            'rigid body (14 states)': (RigidBodyModel(
                vehicle.mass, vehicle.propulsion, vehicle.aerodynamics if air else None,
                atmosphere if air else None), None, u_rb),
        }
        for name, (model, x, u) in models.items():
            if x is None:
                x = model.state_from_flight(75e3, 0.05, 0.1, 7200.0, -0.001, 0.2, 0.3, 0.0, 0.4,
                                            8562.0, rates_relative_to_ned=True)
            start = time.perf_counter()
            f = model.rhs_function()
            build_s = time.perf_counter() - start
            fast = model.rhs_evaluator()
            fast_jac = model.jacobian_evaluator()
            fast_step = BufferedFunction(discrete_step_function(model, 0.01))
            t_np = median_call_time_s(lambda: model.rhs(x, u), calls=100)
            t_ca = median_call_time_s(lambda: f(x, u))
            t_ca_np = median_call_time_s(lambda: f(x, u).full().ravel())
            t_buf = median_call_time_s(lambda: fast(x, u))
            t_jac = median_call_time_s(lambda: fast_jac(x, u))
            t_step = median_call_time_s(lambda: fast_step(x, u))
            print(f'{environment} | {name}:\n'
                  f'    numpy RHS {t_np * 1e6:7.1f} us | casadi.Function RHS called with numpy '
                  f'{t_ca * 1e6:5.1f} us ({t_ca_np * 1e6:5.1f} us with .full()) | buffered '
                  f'(BufferedFunction) RHS {t_buf * 1e6:5.1f} us\n'
                  f'    buffered Jacobian (xdot, A, B) {t_jac * 1e6:6.1f} us | buffered RK4 step '
                  f'{t_step * 1e6:6.1f} us | SX build of the RHS {build_s * 1e3:.1f} ms')

    model = RigidBodyModel(vehicle.mass, vehicle.propulsion, vehicle.aerodynamics, atmosphere)
    x6 = model.state_from_flight(75e3, 0.05, 0.1, 7200.0, -0.001, 0.2, 0.3, 0.0, 0.4, 8562.0,
                                 rates_relative_to_ned=True)
    result = propagate(model, x6, (0.0, 10.0), u_rb)
    wall = median_run_time_s(lambda: propagate(model, x6, (0.0, 10.0), u_rb))
    print(f'propagate rigid body, US76 + aero, 10 s, DOP853 rtol 1e-10: {wall * 1e3:.0f} ms, '
          f'{result.t.size - 1} steps ({(result.t.size - 1) / wall:.0f} steps/s), '
          f'{result.rhs_evaluations} RHS calls ({result.rhs_evaluations / wall:.0f} /s)')
    step = BufferedFunction(discrete_step_function(model, 0.01))

    def march(n: int = 1000) -> None:
        y = x6
        for _ in range(n):
            y = step(y, u_rb)
    wall = median_run_time_s(march)
    print(f'rigid body, US76 + aero: buffered RK4 step function marched 1000 steps of 0.01 s: '
          f'{1000 / wall:.0f} steps/s')


if __name__ == '__main__':
    main()
