# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Time the atmosphere models: one numeric properties() call and one CasADi Function evaluation.

Prints the median over several runs of the time per call (``python bench/bench_atmosphere.py``).
"""

import statistics
import time
from typing import Callable

from aeroassist_ros.core.models.atmosphere import (atmosphere_function, ExponentialAtmosphere,
                                                   US76Atmosphere)
import casadi as ca
import numpy as np

RUNS = 7
CALLS = 2000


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


def main() -> None:
    """Print the timings."""
    start = time.perf_counter()
    us76 = US76Atmosphere()
    build_s = time.perf_counter() - start
    start = time.perf_counter()
    US76Atmosphere()  # same configuration: the cached table and spline are reused
    reuse_s = time.perf_counter() - start
    exponential = ExponentialAtmosphere.betts_shuttle()
    altitudes = np.linspace(0.0, 1.0e6, 1000)
    print(f'US76 first construction (imports ussa1976, tabulates {len(us76.knots_m)} knots, '
          f'fits the spline): {build_s * 1e3:.1f} ms; again (cached): {reuse_s * 1e6:.1f} us')
    for name, model in (('US76', us76), ('exponential', exponential)):
        numeric = median_call_time_s(lambda: model.properties(85_000.0))
        vector = median_call_time_s(lambda: model.properties(altitudes), calls=200)
        sx = atmosphere_function(model, ca.SX)
        mx = atmosphere_function(model, ca.MX)
        t_sx = median_call_time_s(lambda: sx(85_000.0))
        t_mx = median_call_time_s(lambda: mx(85_000.0))
        h = ca.SX.sym('h')
        jac = ca.Function('d_properties', [h], [ca.jacobian(ca.vertcat(*sx(h)), h)])
        t_jac = median_call_time_s(lambda: jac(85_000.0))
        print(f'{name:12s} numeric properties(float): {numeric * 1e6:6.2f} us | '
              f'numpy array of 1000: {vector * 1e6:7.1f} us ({vector * 1e3:.2f} us/point) | '
              f'CasADi SX Function: {t_sx * 1e6:6.2f} us, MX: {t_mx * 1e6:6.2f} us, '
              f'SX Jacobian: {t_jac * 1e6:6.2f} us')


if __name__ == '__main__':
    main()
