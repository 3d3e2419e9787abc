# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The nonlinear program a transcription produces, and the builder both transcriptions share.

:class:`DiscreteProblem` is the program (decision vector, constraints with their bounds and
report groups, objective, and how to read a trajectory back from a solution);
:class:`NlpBuilder` lays out the scaled decision vector of an
:class:`~.ocp.OptimalControlProblem` on a set of state and control nodes and collects the
constraints (:mod:`.transcription` uses it for Radau collocation and multiple shooting).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import dataclasses
from typing import Any

import casadi as ca
import numpy as np

from .ocp import InitialGuess, OptimalControlProblem

__all__ = ['DiscreteProblem', 'NlpBuilder', 'Symbolic', 'sparse_dm', 'symbol_type']

#: A CasADi SX or MX expression (``Any``: the CasADi stubs do not mix the two).
Symbolic = Any


def symbol_type(symbolic: str) -> Any:
    """Return ``ca.SX`` or ``ca.MX`` for ``'SX'`` or ``'MX'`` (ValueError otherwise)."""
    if symbolic not in ('SX', 'MX'):
        raise ValueError(f"symbolic must be 'SX' or 'MX', got {symbolic!r}")
    return ca.SX if symbolic == 'SX' else ca.MX


@dataclasses.dataclass
class DiscreteProblem:
    """
    The nonlinear program of one problem under one transcription (scaled variables).

    ``minimise J(w; c) subject to lbw <= w <= ubw, lbg <= g(w; c) <= ubg`` with ``c`` the
    constants. ``groups`` names slices of ``g`` with the factor that turns their scaled value
    back into the constraint's unit (per component), for violation reports.
    """

    problem: OptimalControlProblem
    transcription: str
    w: Symbolic
    c: Symbolic
    objective: Symbolic
    g: Symbolic
    lbw: np.ndarray
    ubw: np.ndarray
    lbg: np.ndarray
    ubg: np.ndarray
    groups: list[tuple[str, slice, np.ndarray]]
    #: Normalised times of the state nodes and of the control samples.
    state_tau: np.ndarray
    control_tau: np.ndarray
    #: Positions in ``w`` of the scaled states (nodes, nx), controls (samples, nu), parameters,
    #: and of the scaled final time (-1 when fixed).
    state_index: np.ndarray
    control_index: np.ndarray
    parameter_index: np.ndarray
    final_time_index: int
    #: ``(tau, states_nodes, controls, parameters, t_f, c) -> states at tau``.
    interpolate_states: Callable[..., np.ndarray]
    #: ``(tau, controls, parameters) -> controls at tau``.
    interpolate_controls: Callable[..., np.ndarray]

    @property
    def size(self) -> tuple[int, int]:
        """Return the number of variables and of constraints."""
        return self.w.numel(), self.g.numel()

    def pack(self, guess: InitialGuess) -> np.ndarray:
        """Scaled decision vector from an initial guess (clipped into the variable bounds)."""
        p = self.problem
        guess.check(p)
        w0 = np.zeros(self.w.numel())
        xs, xo = p.scales('states')
        us, uo = p.scales('controls')
        ps, po = p.scales('parameters')
        states, _ = guess.sample(self.state_tau)
        _, controls = guess.sample(self.control_tau)
        w0[self.state_index] = (states - xo) / xs
        if p.nu:
            w0[self.control_index] = (controls - uo) / us
        if p.npar:
            w0[self.parameter_index] = (guess.parameters - po) / ps
        if self.final_time_index >= 0:
            tf = p.final_time
            w0[self.final_time_index] = (guess.final_time_s - tf.offset) / tf.scale
        return np.clip(w0, self.lbw, self.ubw)

    def unpack(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """Physical states (nodes, nx), controls (samples, nu), parameters and final time."""
        p = self.problem
        w = np.asarray(w, dtype=float).reshape(-1)
        xs, xo = p.scales('states')
        us, uo = p.scales('controls')
        ps, po = p.scales('parameters')
        states = xo + xs * w[self.state_index]
        controls = uo + us * w[self.control_index] if p.nu else np.zeros(
            (self.control_tau.size, 0))
        parameters = po + ps * w[self.parameter_index] if p.npar else np.zeros(0)
        tf = p.final_time
        final_time = (tf.offset + tf.scale * float(w[self.final_time_index])
                      if self.final_time_index >= 0 else tf.lower)
        return states, controls, parameters, final_time


class NlpBuilder:
    """Decision-vector layout and the pieces common to both transcriptions."""

    def __init__(self, problem: OptimalControlProblem, n_nodes: int, n_controls: int,
                 symbolic: str) -> None:
        self.problem = p = problem
        self.kind = kind = symbol_type(symbolic)
        self.Z = kind.sym('Z', p.nx, n_nodes)
        self.V = kind.sym('V', p.nu, n_controls)
        self.Q = kind.sym('Q', p.npar)
        self.free_tf = p.free_final_time
        self.T = kind.sym('T', 1 if self.free_tf else 0)
        self.c = kind.sym('c', p.nc)
        self.w = ca.vertcat(ca.vec(self.Z), ca.vec(self.V), self.Q, self.T)
        nz, nv = p.nx * n_nodes, p.nu * n_controls
        self.state_index = np.arange(nz).reshape(n_nodes, p.nx)
        self.control_index = nz + np.arange(nv).reshape(n_controls, p.nu)
        self.parameter_index = nz + nv + np.arange(p.npar)
        self.final_time_index = nz + nv + p.npar if self.free_tf else -1

        self.xs, self.xo = p.scales('states')
        self.us, self.uo = p.scales('controls')
        ps, po = p.scales('parameters')
        self.X = self._physical(self.Z, self.xs, self.xo)
        self.U = self._physical(self.V, self.us, self.uo)
        self.P = po + ps * self.Q if p.npar else kind(0, 1)
        tf = p.final_time
        self.tf = tf.offset + tf.scale * self.T if self.free_tf else kind(tf.lower)

        lbw, ubw = [], []
        x_lo, x_hi = p.bounds('states')
        z_lo, z_hi = (x_lo - self.xo) / self.xs, (x_hi - self.xo) / self.xs
        zl = np.tile(z_lo, (n_nodes, 1))
        zh = np.tile(z_hi, (n_nodes, 1))
        zl[0], zh[0] = (p.initial_lower - self.xo) / self.xs, (p.initial_upper - self.xo) / self.xs
        zl[-1], zh[-1] = (p.final_lower - self.xo) / self.xs, (p.final_upper - self.xo) / self.xs
        lbw.append(zl.reshape(-1))
        ubw.append(zh.reshape(-1))
        u_lo, u_hi = p.bounds('controls')
        lbw.append(np.tile((u_lo - self.uo) / self.us, n_controls))
        ubw.append(np.tile((u_hi - self.uo) / self.us, n_controls))
        p_lo, p_hi = p.bounds('parameters')
        lbw.append((p_lo - po) / ps)
        ubw.append((p_hi - po) / ps)
        if self.free_tf:
            lbw.append(np.array([(tf.lower - tf.offset) / tf.scale]))
            ubw.append(np.array([(tf.upper - tf.offset) / tf.scale]))
        self.lbw = np.concatenate(lbw)
        self.ubw = np.concatenate(ubw)

        self.g: list[Symbolic] = []
        self.lbg: list[np.ndarray] = []
        self.ubg: list[np.ndarray] = []
        self.groups: list[tuple[str, slice, np.ndarray]] = []
        self._count = 0

    @staticmethod
    def _physical(z: Symbolic, scale: np.ndarray, offset: np.ndarray) -> Symbolic:
        if z.numel() == 0:
            return z
        n = z.shape[1]
        return ca.DM(np.tile(offset[:, None], (1, n))) + ca.diag(ca.DM(scale)) @ z

    def add(self, name: str, expr: Symbolic, lower: np.ndarray | float,
            upper: np.ndarray | float, unit_factor: np.ndarray) -> None:
        """Append scaled constraints ``lower <= expr <= upper`` (all flattened column-major)."""
        flat = ca.vec(expr)
        n = flat.numel()
        if n == 0:
            return
        self.g.append(flat)
        self.lbg.append(np.broadcast_to(lower, (n,)).astype(float))
        self.ubg.append(np.broadcast_to(upper, (n,)).astype(float))
        self.groups.append((name, slice(self._count, self._count + n),
                            np.broadcast_to(unit_factor, (n,)).astype(float)))
        self._count += n

    def add_declared(self, declared: Sequence[Any], sizes: Sequence[int], values: Symbolic,
                     lower: np.ndarray, upper: np.ndarray, scale: np.ndarray) -> None:
        """
        Add stacked declared constraints, one report group per declaration.

        ``values`` has one row per stacked component and one column per evaluation point;
        the column-major flattening keeps the components of one point together.
        """
        n = values.shape[1]
        offset = 0
        for item, size in zip(declared, sizes):
            rows = slice(offset, offset + size)
            s = scale[rows]
            self.add(item.name, values[rows, :] / ca.DM(np.tile(s[:, None], (1, n))),
                     np.tile(lower[rows] / s, n), np.tile(upper[rows] / s, n), np.tile(s, n))
            offset += size

    def add_path(self, X: Symbolic, U: Symbolic) -> None:
        """Path constraints at the columns of ``X``, ``U``."""
        p = self.problem
        if p.path_sizes:
            self.add_declared(p.path_constraints, p.path_sizes,
                              p.path.map(X.shape[1])(X, U, self.P, self.c),
                              p.path_lower, p.path_upper, p.path_scale)

    def add_boundary(self) -> None:
        """Boundary conditions on the first and last state nodes."""
        p = self.problem
        if p.boundary_sizes:
            self.add_declared(p.boundary_constraints, p.boundary_sizes,
                              p.boundary(self.X[:, 0], self.X[:, -1], self.P, self.tf, self.c),
                              p.boundary_lower, p.boundary_upper, p.boundary_scale)

    def objective(self, integral: Symbolic) -> Symbolic:
        """Scaled objective: Mayer term plus the Lagrange integral."""
        p = self.problem
        mayer = p.mayer(self.X[:, 0], self.X[:, -1], self.P, self.tf, self.c)
        return (mayer + integral) / p.objective_scale

    def finish(self, name: str, state_tau: np.ndarray, control_tau: np.ndarray,
               objective: Symbolic, interpolate_states: Callable[..., np.ndarray],
               interpolate_controls: Callable[..., np.ndarray]) -> DiscreteProblem:
        """Assemble the :class:`DiscreteProblem`."""
        return DiscreteProblem(
            problem=self.problem, transcription=name, w=self.w, c=self.c, objective=objective,
            g=ca.vertcat(*self.g) if self.g else self.kind(0, 1),
            lbw=self.lbw, ubw=self.ubw,
            lbg=np.concatenate(self.lbg) if self.lbg else np.zeros(0),
            ubg=np.concatenate(self.ubg) if self.ubg else np.zeros(0),
            groups=self.groups, state_tau=state_tau, control_tau=control_tau,
            state_index=self.state_index, control_index=self.control_index,
            parameter_index=self.parameter_index, final_time_index=self.final_time_index,
            interpolate_states=interpolate_states, interpolate_controls=interpolate_controls)


def sparse_dm(matrix: np.ndarray) -> ca.DM:
    """Sparse DM holding the nonzeros of a dense numpy matrix."""
    rows, cols = np.nonzero(matrix)
    return ca.DM.triplet(rows.tolist(), cols.tolist(), ca.DM(matrix[rows, cols]),
                         matrix.shape[0], matrix.shape[1])
