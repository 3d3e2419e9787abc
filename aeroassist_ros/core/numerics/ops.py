# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
One source for numeric and symbolic models: the math namespace a model function is given.

Model functions (atmosphere, aerodynamics, equations of motion) are written once against a small
namespace of operations, ``xp``, and run either numerically (``xp = NP``: numpy/scipy, on floats
and arrays) or symbolically (``xp = CA``: CasADi SX/MX, to build ``casadi.Function`` objects with
exact derivatives for the planner and the inverse simulation). :func:`ops_for` picks the namespace
from the arguments, so ``f(x)`` works with a float, an array or a CasADi symbol.

Vectors are 1-D numpy arrays numerically and column vectors symbolically; :meth:`vec` and
:meth:`stack` build them, :meth:`component` indexes them, in both cases.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
import scipy.special

__all__ = ['CA', 'NP', 'Ops', 'ops_for', 'is_symbolic']


class Ops:
    """Numeric namespace: numpy and scipy functions under common names."""

    symbolic = False

    sin = staticmethod(np.sin)
    cos = staticmethod(np.cos)
    tan = staticmethod(np.tan)
    arcsin = staticmethod(np.arcsin)
    arccos = staticmethod(np.arccos)
    arctan = staticmethod(np.arctan)
    arctan2 = staticmethod(np.arctan2)
    sqrt = staticmethod(np.sqrt)
    exp = staticmethod(np.exp)
    log = staticmethod(np.log)
    tanh = staticmethod(np.tanh)
    erf = staticmethod(scipy.special.erf)
    fabs = staticmethod(np.abs)
    fmin = staticmethod(np.minimum)
    fmax = staticmethod(np.maximum)
    pi = np.pi

    @staticmethod
    def where(condition: Any, if_true: Any, if_false: Any) -> Any:
        """Elementwise ``if_true if condition else if_false`` (both branches evaluated)."""
        return np.where(condition, if_true, if_false)

    @staticmethod
    def vec(*items: Any) -> Any:
        """Vector from scalars."""
        return np.array(items, dtype=float) if all(np.ndim(i) == 0 for i in items) else \
            np.stack(np.broadcast_arrays(*items))

    @staticmethod
    def stack(parts: list[Any]) -> Any:
        """Concatenate vectors into one vector."""
        return np.concatenate([np.atleast_1d(p) for p in parts])

    @staticmethod
    def matrix(rows: list[list[Any]]) -> Any:
        """Matrix from a list of rows of scalars."""
        return np.array(rows, dtype=float)

    @staticmethod
    def component(v: Any, i: int) -> Any:
        """Element ``i`` of a vector."""
        return v[i]

    @staticmethod
    def dot(a: Any, b: Any) -> Any:
        """Inner product of two 3-vectors."""
        return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

    @staticmethod
    def cross(a: Any, b: Any) -> Any:
        """Cross product of two 3-vectors."""
        return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                         a[0] * b[1] - a[1] * b[0]])

    @staticmethod
    def matvec(m: Any, v: Any) -> Any:
        """Matrix times vector."""
        return m @ v

    @staticmethod
    def transpose(m: Any) -> Any:
        """Matrix transpose."""
        return m.T

    def norm(self, v: Any) -> Any:
        """Euclidean norm of a 3-vector."""
        return self.sqrt(self.dot(v, v))


class CasadiOps(Ops):
    """Symbolic namespace: CasADi functions under the same names (SX, MX or DM arguments)."""

    symbolic = True

    sin = staticmethod(ca.sin)
    cos = staticmethod(ca.cos)
    tan = staticmethod(ca.tan)
    arcsin = staticmethod(ca.asin)
    arccos = staticmethod(ca.acos)
    arctan = staticmethod(ca.atan)
    arctan2 = staticmethod(ca.atan2)
    sqrt = staticmethod(ca.sqrt)
    exp = staticmethod(ca.exp)
    log = staticmethod(ca.log)
    tanh = staticmethod(ca.tanh)
    erf = staticmethod(ca.erf)
    fabs = staticmethod(ca.fabs)
    fmin = staticmethod(ca.fmin)
    fmax = staticmethod(ca.fmax)

    @staticmethod
    def where(condition: Any, if_true: Any, if_false: Any) -> Any:
        """``if_true if condition else if_false``, differentiable in both branches."""
        return ca.if_else(condition, if_true, if_false)

    @staticmethod
    def vec(*items: Any) -> Any:
        """Column vector from scalars."""
        return ca.vertcat(*items)

    @staticmethod
    def stack(parts: list[Any]) -> Any:
        """Concatenate column vectors."""
        return ca.vertcat(*parts)

    @staticmethod
    def matrix(rows: list[list[Any]]) -> Any:
        """Matrix from a list of rows of scalars."""
        return ca.vertcat(*[ca.horzcat(*row) for row in rows])

    @staticmethod
    def cross(a: Any, b: Any) -> Any:
        """Cross product of two 3-vectors."""
        return ca.vertcat(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                          a[0] * b[1] - a[1] * b[0])

    @staticmethod
    def matvec(m: Any, v: Any) -> Any:
        """Matrix times vector."""
        return ca.mtimes(m, v)

    @staticmethod
    def transpose(m: Any) -> Any:
        """Matrix transpose."""
        return m.T


NP = Ops()
CA = CasadiOps()

_SYMBOLIC_TYPES = (ca.SX, ca.MX, ca.DM)


def is_symbolic(value: Any) -> bool:
    """Tell whether ``value`` is a CasADi matrix (SX, MX or DM)."""
    return isinstance(value, _SYMBOLIC_TYPES)


def ops_for(*args: Any) -> Ops:
    """:data:`CA` if any argument is a CasADi matrix, else :data:`NP`."""
    return CA if any(isinstance(a, _SYMBOLIC_TYPES) for a in args) else NP
