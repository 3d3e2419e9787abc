# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Transcriptions: turn an :class:`~.ocp.OptimalControlProblem` into a nonlinear program.

Two methods are built from the same problem object:

* :class:`RadauCollocation` -- Legendre-Gauss-Radau (LGR) orthogonal collocation on a mesh of
  intervals, a fixed polynomial degree per interval (an h-method; one interval of high degree
  is the Radau pseudospectral method). Garg et al., "A unified framework for the numerical
  solution of optimal control problems using pseudospectral methods", Automatica 46 (2010);
  Betts, *Practical Methods for Optimal Control*, 2nd ed., section 4.5.
* :class:`MultipleShooting` -- direct multiple shooting with fixed-step classical Runge-Kutta
  (RK4) substeps per interval and piecewise-constant or piecewise-linear controls (Bock and
  Plitt 1984; Betts section 3.4).

Both work on the scaled variables ``z = (value - offset) / scale`` and normalised time
``tau = t / t_f`` in [0, 1], evaluate the dynamics with one CasADi function mapped over all
nodes (``Function.map``), and build the program in SX so IPOPT gets exact, sparse first and
second derivatives.
"""

from __future__ import annotations

from collections.abc import Sequence
import dataclasses
from typing import Any

import casadi as ca
import numpy as np

from .nlp import DiscreteProblem, NlpBuilder, sparse_dm, symbol_type
from .ocp import OptimalControlProblem
from ..config.params import Config, ConfigError, param


__all__ = ['DiscreteProblem', 'MultipleShooting', 'RadauCollocation', 'Transcription',
           'TranscriptionSettings', 'make_transcription', 'radau_matrices']


def radau_matrices(degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """
    Flipped Legendre-Gauss-Radau nodes, differentiation matrix and quadrature weights on [0, 1].

    Returns
    -------
    nodes
        ``degree + 1`` points: 0 (the non-collocated interval start) and the ``degree`` LGR
        roots in (0, 1], the last one being 1.
    differentiation
        ``(degree, degree + 1)`` matrix ``D[i, j] = l_j'(nodes[i + 1])`` of the Lagrange basis
        through all nodes, so ``D @ values`` is the polynomial's slope at the collocation points.
    weights
        ``degree`` Radau quadrature weights at the collocation points (exact for polynomials of
        degree ``2 degree - 2``; they sum to 1).

    """
    if degree < 1:
        raise ValueError(f'Radau degree must be >= 1, got {degree}')
    roots = np.array(ca.collocation_points(degree, 'radau'))
    nodes = np.concatenate([[0.0], roots])
    n = nodes.size
    differentiation = np.zeros((degree, n))
    for j in range(n):
        others = np.delete(nodes, j)
        basis = np.poly1d(others, r=True) / np.prod(nodes[j] - others)
        differentiation[:, j] = basis.deriv()(roots)
    weights = np.zeros(degree)
    for i in range(degree):
        others = np.delete(roots, i)
        basis = np.poly1d(others, r=True) / np.prod(roots[i] - others)
        integral = basis.integ()
        weights[i] = integral(1.0) - integral(0.0)
    return nodes, differentiation, weights


def _lagrange_eval(nodes: np.ndarray, values: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Evaluate the interpolating polynomial through ``(nodes, values[k])`` at ``x``."""
    out = np.zeros((x.size, values.shape[1]))
    for j in range(nodes.size):
        others = np.delete(nodes, j)
        basis = np.prod((x[:, None] - others[None, :]) / (nodes[j] - others[None, :]), axis=1)
        out += basis[:, None] * values[j][None, :]
    return out


class Transcription:
    """Base of the transcriptions: ``discretize(problem)`` returns a :class:`DiscreteProblem`."""

    name = 'transcription'

    def discretize(self, problem: OptimalControlProblem) -> DiscreteProblem:
        """Build the nonlinear program of ``problem``."""
        raise NotImplementedError

    @property
    def collocation_points(self) -> int:
        """Return the number of points where the dynamics are enforced (mesh size)."""
        raise NotImplementedError


def _mesh(intervals: int, mesh: Sequence[float] | None) -> np.ndarray:
    if mesh is None:
        if intervals < 1:
            raise ValueError(f'intervals must be >= 1, got {intervals}')
        return np.linspace(0.0, 1.0, intervals + 1)
    edges = np.asarray(mesh, dtype=float).reshape(-1)
    if edges.size < 2 or edges[0] != 0.0 or edges[-1] != 1.0 or np.any(np.diff(edges) <= 0):
        raise ValueError('mesh must be increasing fractions of the phase from 0 to 1, got '
                         f'{mesh!r}')
    return edges


def _interp_columns(tau: np.ndarray, knots: np.ndarray, values: np.ndarray) -> np.ndarray:
    if values.shape[1] == 0:
        return np.zeros((tau.size, 0))
    if knots.size == 1:
        return np.repeat(values, tau.size, axis=0)
    return np.column_stack([np.interp(tau, knots, values[:, k]) for k in range(values.shape[1])])


class RadauCollocation(Transcription):
    """
    Legendre-Gauss-Radau collocation, ``degree`` collocation points in each mesh interval.

    The states are polynomials of ``degree`` through the interval start and the LGR points (the
    last one is the interval end, so the state is continuous by construction); the controls are
    variables at the collocation points; path constraints and the Lagrange quadrature use the
    collocation points. ``intervals * degree`` is the number of collocation points.

    Parameters
    ----------
    intervals
        Number of equal mesh intervals (ignored when ``mesh`` is given).
    degree
        Collocation points per interval (state polynomial degree), >= 1.
    mesh
        Optional interval edges as fractions of the phase, from 0 to 1.
    symbolic
        ``'SX'`` (default: the whole program as one scalar expression graph, fastest here) or
        ``'MX'`` (the mapped dynamics stay function calls; less memory for very large meshes).

    """

    name = 'radau'

    def __init__(self, intervals: int = 50, degree: int = 3,
                 mesh: Sequence[float] | None = None, symbolic: str = 'SX') -> None:
        symbol_type(symbolic)
        self.symbolic = symbolic
        self.edges = _mesh(intervals, mesh)
        self.intervals = self.edges.size - 1
        if degree < 1:
            raise ValueError(f'Radau degree must be >= 1, got {degree}')
        self.degree = int(degree)

    def __repr__(self) -> str:
        return f'RadauCollocation(intervals={self.intervals}, degree={self.degree})'

    @property
    def collocation_points(self) -> int:
        """Return the number of collocation points, ``intervals * degree``."""
        return self.intervals * self.degree

    def discretize(self, problem: OptimalControlProblem) -> DiscreteProblem:
        """Build the LGR collocation program of ``problem``."""
        d, n_int = self.degree, self.intervals
        nodes, diff, weights = radau_matrices(d)
        h = np.diff(self.edges)
        n_col = n_int * d
        n_nodes = n_col + 1
        state_tau = np.concatenate([self.edges[k] + h[k] * nodes[:-1] for k in range(n_int)]
                                   + [[1.0]])
        control_tau = self._control_tau(state_tau)
        b = NlpBuilder(problem, n_nodes, len(control_tau), self.symbolic)
        p = problem
        U_col = self._collocated_controls(b, nodes)

        # Global differentiation matrix: slopes (per unit tau) at all collocation points.
        A = np.zeros((n_nodes, n_col))
        for k in range(n_int):
            A[k * d:k * d + d + 1, k * d:k * d + d] = diff.T / h[k]
        X_col = b.X[:, 1:]
        F = p.dynamics.map(n_col)(X_col, U_col, b.P, b.c)
        inv_scale = ca.DM(np.tile((1.0 / b.xs)[:, None], (1, n_col)))
        defects = b.Z @ sparse_dm(A) - b.tf * F * inv_scale
        # Defects are in scaled state units per unit tau; group them per state for reports.
        b.add('dynamics', defects, 0.0, 0.0, np.tile(b.xs, n_col))
        b.add_path(X_col, U_col)
        b.add_boundary()
        integral = b.kind(0)
        if p.has_lagrange:
            quad = np.concatenate([h[k] * weights for k in range(n_int)])
            L = p.lagrange.map(n_col)(X_col, U_col, b.P, b.c)
            integral = b.tf * ca.mtimes(L, ca.DM(quad))
        states_at = _collocated_states(self.edges, h, nodes, d)

        def controls_at(tau: np.ndarray, controls: np.ndarray,
                        parameters: np.ndarray) -> np.ndarray:
            return _interp_columns(np.asarray(tau, dtype=float).reshape(-1), control_tau,
                                   controls)

        return b.finish(repr(self), state_tau, control_tau, b.objective(integral), states_at,
                        controls_at)

    def _control_tau(self, state_tau: np.ndarray) -> np.ndarray:
        """Place the control variables at the collocation points, one each."""
        return state_tau[1:]

    def _collocated_controls(self, b: NlpBuilder, nodes: np.ndarray) -> Any:
        """Give the controls at the collocation points (here: the control variables)."""
        return b.U


def _collocated_states(edges: np.ndarray, h: np.ndarray, nodes: np.ndarray,
                       degree: int) -> Any:
    """
    Return the interpolator of collocated states: the Lagrange polynomial of each interval.

    ``states`` holds ``degree`` + 1 rows per interval (the interval's start and its
    collocation points, the next start shared); ``tau`` in [0, 1] is normalised time.
    """
    n_int = len(h)

    def states_at(tau: np.ndarray, states: np.ndarray, controls: np.ndarray,
                  parameters: np.ndarray, final_time: float,
                  constants: np.ndarray) -> np.ndarray:
        tau = np.clip(np.asarray(tau, dtype=float).reshape(-1), 0.0, 1.0)
        k = np.clip(np.searchsorted(edges, tau, side='right') - 1, 0, n_int - 1)
        out = np.zeros((tau.size, states.shape[1]))
        for interval in np.unique(k):
            mask = k == interval
            local = (tau[mask] - edges[interval]) / h[interval]
            block = states[interval * degree:interval * degree + degree + 1]
            out[mask] = _lagrange_eval(nodes, block, local)
        return out
    return states_at


class MultipleShooting(Transcription):
    """
    Direct multiple shooting: RK4 substeps per interval, states at the interval edges.

    Parameters
    ----------
    intervals
        Number of equal shooting intervals (ignored when ``mesh`` is given).
    substeps
        Classical Runge-Kutta steps per interval.
    control
        ``'constant'`` (one value per interval) or ``'linear'`` (values at the interval edges,
        linear in between, continuous).
    mesh
        Optional interval edges as fractions of the phase, from 0 to 1.
    symbolic
        ``'MX'`` (default: the RK4 step is one SX function called per interval, so its
        derivatives are generated once) or ``'SX'`` (everything inlined).

    Path constraints are imposed at the interval edges (with the control of the interval that
    starts there, and of the last interval at the end); the Lagrange integral is integrated as
    an extra quadrature state by the same RK4 steps.

    """

    name = 'multiple_shooting'

    def __init__(self, intervals: int = 100, substeps: int = 4, control: str = 'constant',
                 mesh: Sequence[float] | None = None, symbolic: str = 'MX') -> None:
        symbol_type(symbolic)
        self.symbolic = symbolic
        self.edges = _mesh(intervals, mesh)
        self.intervals = self.edges.size - 1
        if substeps < 1:
            raise ValueError(f'substeps must be >= 1, got {substeps}')
        if control not in ('constant', 'linear'):
            raise ValueError(f"control must be 'constant' or 'linear', got {control!r}")
        self.substeps = int(substeps)
        self.control = control

    def __repr__(self) -> str:
        return (f'MultipleShooting(intervals={self.intervals}, substeps={self.substeps}, '
                f'control={self.control!r})')

    @property
    def collocation_points(self) -> int:
        """Return the number of shooting intervals (where continuity is enforced)."""
        return self.intervals

    def step_function(self, problem: OptimalControlProblem) -> ca.Function:
        """``(x, u_start, u_end, p, c, dt) -> (x_end, integral of L)`` by RK4 substeps."""
        p = problem
        x = ca.SX.sym('x', p.nx)
        ua = ca.SX.sym('ua', p.nu)
        ub = ca.SX.sym('ub', p.nu)
        par = ca.SX.sym('p', p.npar)
        c = ca.SX.sym('c', p.nc)
        dt = ca.SX.sym('dt')
        m = self.substeps
        h = dt / m
        q = ca.SX(0)

        def rhs(xk: ca.SX, s: float) -> tuple[ca.SX, ca.SX]:
            u = ua + s * (ub - ua)
            return p.dynamics(xk, u, par, c), p.lagrange(xk, u, par, c)

        xk = x
        for i in range(m):
            s0, s1 = i / m, (i + 1) / m
            sm = 0.5 * (s0 + s1)
            k1, l1 = rhs(xk, s0)
            k2, l2 = rhs(xk + 0.5 * h * k1, sm)
            k3, l3 = rhs(xk + 0.5 * h * k2, sm)
            k4, l4 = rhs(xk + h * k3, s1)
            xk = xk + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            q = q + h / 6.0 * (l1 + 2 * l2 + 2 * l3 + l4)
        return ca.Function('rk4_step', [x, ua, ub, par, c, dt], [xk, q])

    def discretize(self, problem: OptimalControlProblem) -> DiscreteProblem:
        """Build the multiple-shooting program of ``problem``."""
        n = self.intervals
        h = np.diff(self.edges)
        n_controls = n if self.control == 'constant' else n + 1
        b = NlpBuilder(problem, n + 1, n_controls, self.symbolic)
        p = problem
        step = self.step_function(p)
        Ua = b.U[:, :n]
        Ub = Ua if self.control == 'constant' else b.U[:, 1:]
        dts = b.tf * ca.DM(h).T
        X_end, Q = step.map(n)(b.X[:, :n], Ua, Ub, b.P, b.c, dts)
        inv_scale = ca.DM(np.tile((1.0 / b.xs)[:, None], (1, n)))
        defects = (X_end - b.X[:, 1:]) * inv_scale
        b.add('dynamics', defects, 0.0, 0.0, np.tile(b.xs, n))
        U_nodes = ca.horzcat(Ua, Ub[:, -1]) if p.nu else b.kind(0, n + 1)
        b.add_path(b.X, U_nodes)
        b.add_boundary()
        integral = ca.sum2(Q) if p.has_lagrange else b.kind(0)
        edges = self.edges
        control_tau = edges[:-1] if self.control == 'constant' else edges
        linear = self.control == 'linear'

        def controls_at(tau: np.ndarray, controls: np.ndarray,
                        parameters: np.ndarray) -> np.ndarray:
            tau = np.asarray(tau, dtype=float).reshape(-1)
            if linear:
                return _interp_columns(tau, edges, controls)
            k = np.clip(np.searchsorted(edges, tau, side='right') - 1, 0, n - 1)
            return controls[k]

        def states_at(tau: np.ndarray, states: np.ndarray, controls: np.ndarray,
                      parameters: np.ndarray, final_time: float,
                      constants: np.ndarray) -> np.ndarray:
            # Re-integrate from the start node of each query's interval: the transcription's
            # own state. A partial step of a linear control ends at the control at the query.
            tau = np.clip(np.asarray(tau, dtype=float).reshape(-1), 0.0, 1.0)
            k = np.clip(np.searchsorted(edges, tau, side='right') - 1, 0, n - 1)
            u_start = controls[k]
            u_end = controls_at(tau, controls, parameters) if linear else u_start
            dt = (tau - edges[k]) * final_time
            x_end, _ = step.map(tau.size)(states[k].T, u_start.T, u_end.T, parameters,
                                          constants, dt[None, :])
            return np.asarray(x_end).T.reshape(tau.size, -1)

        return b.finish(repr(self), edges.copy(), control_tau.copy(), b.objective(integral),
                        states_at, controls_at)


@dataclasses.dataclass(frozen=True)
class TranscriptionSettings(Config):
    """Which transcription the planner uses and its mesh (declared configuration)."""

    method: str = param('radau', unit='1', choices=('radau', 'multiple_shooting'),
                        description='Transcription: LGR collocation or multiple shooting')
    intervals: int = param(50, unit='1', minimum=1, maximum=100000,
                           description='Number of equal mesh (or shooting) intervals')
    degree: int = param(3, unit='1', minimum=1, maximum=60,
                        description='Radau collocation points per interval')
    substeps: int = param(4, unit='1', minimum=1, maximum=1000,
                          description='RK4 steps per multiple-shooting interval')
    control: str = param('constant', unit='1', choices=('constant', 'linear'),
                         description='Control parametrisation of multiple shooting')
    symbolic: str = param('auto', unit='1', choices=('auto', 'SX', 'MX'),
                          description='Expression graph: auto = SX for Radau, MX for shooting')

    def check(self) -> None:
        """Meshes larger than about a million points are a typo, not a plan."""
        points = self.intervals * (self.degree if self.method == 'radau' else self.substeps)
        if points > 1_000_000:
            raise ConfigError(f'intervals x degree/substeps = {points} is too large')


def make_transcription(settings: TranscriptionSettings | None = None,
                       **overrides: Any) -> Transcription:
    """Transcription object from declared settings (keyword overrides are applied first)."""
    settings = settings or TranscriptionSettings()
    if overrides:
        settings = settings.with_overrides(overrides)
    if settings.method == 'radau':
        graph = 'SX' if settings.symbolic == 'auto' else settings.symbolic
        return RadauCollocation(settings.intervals, settings.degree, symbolic=graph)
    graph = 'MX' if settings.symbolic == 'auto' else settings.symbolic
    return MultipleShooting(settings.intervals, settings.substeps, settings.control,
                            symbolic=graph)
