# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Table 1 of the paper as a smooth interpolant of (alpha, beta).

The data file ``core/models/aero/data/table1_m21_kn007.csv`` holds the printed values at M = 21, Kn
= 0.07
as true coefficients (the paper prints C_mx x 10, C_my x 10^3, C_mz x 10^3), body FRD axes,
moments about the c.g., for alpha in [-45, 45] deg (13 values) and beta = 0, 5, 10 deg.

Sideslip symmetry of a vehicle symmetric about its x-z plane: C_Y, C_mx, C_mz are odd in beta and
C_X, C_Z, C_my even. The beta >= 0 columns are mirrored to beta = -10 ... 10 deg before the
spline is built; the spline problem is then itself symmetric, so the interpolant is exactly
even/odd (checked in the tests), and exact at every grid point.

The interpolant is one vector-valued cubic B-spline (``casadi.interpolant(..., 'bspline')``)
returning all six coefficients at once; it evaluates numerically and symbolically (SX and MX) with
exact derivatives. Its arguments are in **radians**.
"""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from ...config.resources import data_path

__all__ = ['COEFFICIENT_NAMES', 'EVEN_IN_BETA', 'AeroTable', 'load_table']

#: Column order of the table and of every coefficient vector of this package.
COEFFICIENT_NAMES = ('C_X', 'C_Y', 'C_Z', 'C_mx', 'C_my', 'C_mz')
#: True for the coefficients that are even in beta (the others are odd).
EVEN_IN_BETA = (True, False, True, False, True, False)


@dataclasses.dataclass(frozen=True)
class AeroTable:
    """
    A body-axis coefficient table on a rectangular (alpha, beta) grid and its B-spline.

    Attributes
    ----------
    alpha_grid_rad, beta_grid_rad
        Grid after mirroring (beta symmetric about zero) [rad].
    values
        Array (n_alpha, n_beta, 6) of the coefficients in :data:`COEFFICIENT_NAMES` order.
    interpolant
        ``casadi.Function`` from the column ``[alpha_rad; beta_rad]`` to the six coefficients.
    source
        File the data came from.

    """

    alpha_grid_rad: np.ndarray
    beta_grid_rad: np.ndarray
    values: np.ndarray
    interpolant: ca.Function
    source: str

    @property
    def alpha_range_rad(self) -> tuple[float, float]:
        """Lowest and highest tabulated alpha [rad]."""
        return float(self.alpha_grid_rad[0]), float(self.alpha_grid_rad[-1])

    @property
    def beta_range_rad(self) -> tuple[float, float]:
        """Lowest and highest tabulated beta [rad] (after mirroring)."""
        return float(self.beta_grid_rad[0]), float(self.beta_grid_rad[-1])

    def __call__(self, alpha_rad: Any, beta_rad: Any) -> Any:
        """
        Return the six coefficients at (alpha, beta) [rad], inside the table.

        Floats give a numpy array of 6; CasADi symbols give a 6x1 expression. Outside the grid
        the spline extrapolates: callers clamp (see :mod:`.model`).
        """
        if isinstance(alpha_rad, (ca.SX, ca.MX)) or isinstance(beta_rad, (ca.SX, ca.MX)):
            return self.interpolant(ca.vertcat(alpha_rad, beta_rad))
        return np.array(self.interpolant(ca.vertcat(float(alpha_rad), float(beta_rad)))).ravel()


def _read_rows(path: Path) -> list[dict[str, float]]:
    rows: list[dict[str, float]] = []
    with path.open(encoding='utf-8') as stream:
        lines = [line for line in stream if line.strip() and not line.startswith('#')]
    reader = csv.DictReader(lines)
    expected = ['alpha_deg', 'beta_deg', *COEFFICIENT_NAMES]
    if reader.fieldnames != expected:
        raise ValueError(f'{path}: columns {reader.fieldnames}, expected {expected}')
    for number, row in enumerate(reader, start=2):
        try:
            rows.append({k: float(v) for k, v in row.items()})
        except (TypeError, ValueError):
            raise ValueError(f'{path}: data row {number} is not numeric: {row}') from None
    return rows


def load_table(name_or_path: str | Path = 'table1_m21_kn007.csv',
               column_factors: tuple[float, ...] = (1.0,) * 6) -> AeroTable:
    """
    Read a coefficient table (a file name in ``core/data`` or a path) and build its spline.

    The file has columns ``alpha_deg, beta_deg, C_X, C_Y, C_Z, C_mx, C_my, C_mz`` (true values,
    ``#`` comment lines allowed) on a full rectangular grid with beta >= 0 including beta = 0.
    ``column_factors`` multiply the six coefficient columns as read (a reading of the scale).

    Raises
    ------
    ValueError
        If the grid is not rectangular, has duplicates, lacks beta = 0, or an odd coefficient
        is not zero at beta = 0.

    """
    path = Path(name_or_path)
    if not path.is_file():
        path = data_path(str(name_or_path))
    rows = _read_rows(path)
    alphas = sorted({r['alpha_deg'] for r in rows})
    betas = sorted({r['beta_deg'] for r in rows})
    if len(rows) != len(alphas) * len(betas):
        raise ValueError(f'{path}: {len(rows)} rows do not fill a {len(alphas)} x {len(betas)} '
                         'alpha-beta grid (missing or duplicate points)')
    if betas[0] != 0.0:
        raise ValueError(f'{path}: beta must start at 0 (found {betas[0]} deg); negative '
                         'sideslip follows by symmetry')
    grid = np.full((len(alphas), len(betas), 6), np.nan)
    for r in rows:
        grid[alphas.index(r['alpha_deg']), betas.index(r['beta_deg'])] = [
            r[k] * f for k, f in zip(COEFFICIENT_NAMES, column_factors)]
    odd = [not e for e in EVEN_IN_BETA]
    if np.any(grid[:, 0, odd] != 0.0):
        raise ValueError(f'{path}: C_Y, C_mx and C_mz must be 0 at beta = 0 (odd in beta)')
    sign = np.where(EVEN_IN_BETA, 1.0, -1.0)
    mirrored = np.concatenate([grid[:, :0:-1, :] * sign, grid], axis=1)
    beta_full = [-b for b in betas[:0:-1]] + betas
    alpha_rad = np.radians(alphas)
    beta_rad = np.radians(beta_full)
    # casadi wants the output index fastest, then alpha, then beta.
    flat = mirrored.transpose(1, 0, 2).reshape(-1)
    spline = ca.interpolant('aero_table', 'bspline', [alpha_rad.tolist(), beta_rad.tolist()],
                            flat.tolist())
    return AeroTable(alpha_rad, beta_rad, mirrored, spline, str(path))
