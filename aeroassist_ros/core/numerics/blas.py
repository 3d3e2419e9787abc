# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The same plan on every machine: CasADi's BLAS on one thread.

IPOPT factors its KKT systems with MUMPS, which calls the OpenBLAS that the CasADi wheels bundle
(``libcasadi-tp-openblas``). OpenBLAS splits a product over as many threads as it was started
with (the number of cores, or ``OPENBLAS_NUM_THREADS``), and the split changes the order of the
sums: the same 10 deg plan ends 7e-5 s apart with one thread and with two (measured), enough to
make two runs of the same scenario differ, a graph run from its core-only run, or a campaign run
(Dask's workers start with ``OPENBLAS_NUM_THREADS=1``) from the same case run alone.

:func:`pin_casadi_blas_threads` sets that OpenBLAS to one thread before IPOPT is built, in
every process (:class:`~aeroassist_ros.core.planner.solve.OcpSolver` calls it), so the numbers
depend neither on the machine's cores nor on the environment. A second thread buys nothing
measurable here: a cold 10 deg plan took the same time (within the 20 % noise of four runs)
with one and with two. A CasADi without that library (a build linked to another BLAS) is left
as it is; :func:`casadi_blas_threads` then returns None.
"""

from __future__ import annotations

import ctypes
import functools
from pathlib import Path

import casadi as ca

__all__ = ['casadi_blas_threads', 'pin_casadi_blas_threads']

#: The OpenBLAS of the CasADi wheels (its soname, in the casadi package folder).
_LIBRARY = 'libcasadi-tp-openblas.so.0'


@functools.lru_cache(maxsize=1)
def _openblas() -> ctypes.CDLL | None:
    path = Path(ca.__file__).parent / _LIBRARY
    if not path.is_file():
        return None
    try:
        library = ctypes.CDLL(str(path))
        library.openblas_set_num_threads.argtypes = [ctypes.c_int]
        library.openblas_get_num_threads.restype = ctypes.c_int
    except (OSError, AttributeError):
        return None
    return library


def pin_casadi_blas_threads() -> int | None:
    """
    Run CasADi's bundled OpenBLAS on one thread (module docs); idempotent, cheap.

    Returns
    -------
    int or None
        The thread count now in force (1), or None when this CasADi has no bundled OpenBLAS.

    """
    library = _openblas()
    if library is None:
        return None
    library.openblas_set_num_threads(1)
    return int(library.openblas_get_num_threads())


def casadi_blas_threads() -> int | None:
    """Threads CasADi's bundled OpenBLAS uses now, or None without that library."""
    library = _openblas()
    return None if library is None else int(library.openblas_get_num_threads())
