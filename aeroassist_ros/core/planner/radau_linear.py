# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Radau collocation with continuous, piecewise-linear controls on the mesh edges.

:class:`~.transcription.RadauCollocation` gives every collocation point its own control
value; between the points the control is not defined by the program, so an open-loop
re-integration has to invent an interpolation, and bounds hold only at the points (a cubic
through bang-bang thrust values dips below zero between them). Here the controls are variables
at the mesh edges and linear inside each interval (the same parametrization as
:class:`~.transcription.MultipleShooting` with ``control='linear'``):

* bounds at the edges hold on the whole interval;
* the collocation points use the interpolated values, so the program's trajectory is the
  collocation solution of exactly the control that a propagator replays
  (:meth:`~.solution.OcpSolution.controls_at` interpolates linearly between the edges);
* integrands linear in the control (the mass flow T / c) are integrated exactly by the Radau
  quadrature.

Garg et al., Automatica 46 (2010) for the collocation; the control parametrization follows
Betts, *Practical Methods for Optimal Control*, 2nd ed., section 4.7 (linear control
interpolation).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .nlp import NlpBuilder, sparse_dm
from .transcription import RadauCollocation

__all__ = ['LinearControlRadau']


class LinearControlRadau(RadauCollocation):
    """
    LGR collocation (``degree`` points per interval) with controls linear between mesh edges.

    Parameters are those of :class:`~.transcription.RadauCollocation`; the program has
    ``intervals + 1`` control samples (at the edges) instead of ``intervals * degree``.
    """

    name = 'radau_linear_controls'

    def __repr__(self) -> str:
        return f'LinearControlRadau(intervals={self.intervals}, degree={self.degree})'

    def _control_tau(self, state_tau: np.ndarray) -> np.ndarray:
        """Place the control variables at the interval edges."""
        return self.edges.copy()

    def _collocated_controls(self, b: NlpBuilder, nodes: np.ndarray) -> Any:
        """Interpolate the edge controls linearly to the collocation points."""
        d, n_int = self.degree, self.intervals
        n_col = n_int * d
        weights_u = np.zeros((n_int + 1, n_col))
        for k in range(n_int):
            for j in range(d):
                s = nodes[j + 1]
                weights_u[k, k * d + j] = 1.0 - s
                weights_u[k + 1, k * d + j] = s
        return b.U @ sparse_dm(weights_u) if b.problem.nu else b.kind(0, n_col)
