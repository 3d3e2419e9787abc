# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Time laws of the desired outputs (paper eqs. 1 and 2) with their exact time derivatives.

A law is a smooth function y(t) written once with CasADi symbols; its derivatives up to the third
come from CasADi's algorithmic differentiation, so the inverse simulation gets exact feed-forward
terms for outputs of relative degree up to three without hand-written derivatives.

Laws
----
``constant``
    y = y_i.
``blend`` (paper eq. 1)
    y = y_i + (y_f - y_i) f(t - t_0), with f(t) = t/t* - sin(2 pi t/t*)/(2 pi) on [0, t*],
    f = 0 before and f = 1 after: C2 at both ends (f' and f'' vanish there).
``sine_cubed`` (paper eq. 2, as read in DESIGN.md 4.11)
    y = y_i + A sin^3(pi (t - t_0)/t*) on [0, t*], y_i outside: C2 at both ends.

"""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
import math

import casadi as ca
import numpy as np

from ..config.params import Config, ConfigError, param

__all__ = ['LAWS', 'TimeLaw', 'blend_fraction', 'law_expression', 'profile_expression']

#: Number of time derivatives every law provides (value plus three derivatives).
DERIVATIVES = 3


def blend_fraction(tau: ca.SX) -> ca.SX:
    """
    Blending function f of the paper, of the normalised time tau = t / t*.

    Parameters
    ----------
    tau
        Normalised time (CasADi expression); clamped to [0, 1].

    Returns
    -------
    casadi.SX
        f(tau) = tau - sin(2 pi tau) / (2 pi), 0 for tau < 0 and 1 for tau > 1.

    """
    clamped = ca.fmin(ca.fmax(tau, 0.0), 1.0)
    return clamped - ca.sin(2.0 * math.pi * clamped) / (2.0 * math.pi)


def _sine_cubed(tau: ca.SX) -> ca.SX:
    inside = ca.logic_and(tau >= 0.0, tau <= 1.0)
    return ca.if_else(inside, ca.sin(math.pi * tau) ** 3, 0.0)


def _constant(law: TimeLaw, t: ca.SX) -> ca.SX:
    return law.initial + 0.0 * t


def _blend(law: TimeLaw, t: ca.SX) -> ca.SX:
    return law.initial + (law.final - law.initial) * blend_fraction((t - law.start_s)
                                                                    / law.period_s)


def _sine_cubed_law(law: TimeLaw, t: ca.SX) -> ca.SX:
    return law.initial + law.amplitude * _sine_cubed((t - law.start_s) / law.period_s)


#: Law name -> builder of the CasADi expression y(t).
LAWS: dict[str, Callable[[TimeLaw, ca.SX], ca.SX]] = {
    'constant': _constant,
    'blend': _blend,
    'sine_cubed': _sine_cubed_law,
}


@dataclasses.dataclass(frozen=True)
class TimeLaw(Config):
    """
    Declared time law of one output, in the output's SI unit (rad for angles).

    Scenario files give angles in degrees through the scenario loader; here everything is SI.
    """

    law: str = param('constant', unit='', choices=tuple(LAWS),
                     description='Shape of the law: constant, blend (eq. 1) or sine_cubed (eq. 2)')
    initial: float = param(0.0, unit='SI', description='Value y_i at and before the start')
    final: float = param(0.0, unit='SI', description='Final value y_f of a blend law')
    amplitude: float = param(0.0, unit='SI', description='Amplitude of a sine_cubed law')
    period_s: float = param(1.0, unit='s', minimum=1e-6, description='Duration t* of the law')
    start_s: float = param(0.0, unit='s', description='Start time t_0 of the law')

    def check(self) -> None:
        """Refuse parameters that the chosen law ignores but that were clearly meant for it."""
        if self.law == 'constant' and (self.final != 0.0 or self.amplitude != 0.0):
            raise ConfigError('law: a constant law uses only initial (final/amplitude set)')


def law_expression(law: TimeLaw, t: ca.SX) -> ca.SX:
    """Return the expression of ``law`` as a function of the time symbol ``t`` [s]."""
    return LAWS[law.law](law, t)


def profile_expression(t_s: np.ndarray, values: np.ndarray, t: ca.SX,
                       name: str = 'profile') -> ca.SX:
    """
    Return the expression of a sampled law: the cubic B-spline through (t_s, values).

    Held flat outside the samples; C2 inside, exact at the samples.

    Parameters
    ----------
    t_s
        Strictly increasing sample times [s], at least 4.
    values
        Sample values (SI).
    t
        Time symbol.
    name
        Name of the interpolant (for messages).

    Raises
    ------
    ValueError
        For fewer than 4 samples, non-increasing times or non-finite values.

    """
    t_s = np.asarray(t_s, dtype=float).ravel()
    values = np.asarray(values, dtype=float).ravel()
    if t_s.size < 4 or t_s.size != values.size:
        raise ValueError(f'profile {name}: need at least 4 samples with one time each, got '
                         f'{t_s.size} times and {values.size} values')
    if not (np.all(np.isfinite(t_s)) and np.all(np.isfinite(values))):
        raise ValueError(f'profile {name}: times and values must be finite')
    if np.any(np.diff(t_s) <= 0.0):
        raise ValueError(f'profile {name}: sample times must increase strictly')
    spline = ca.interpolant(name, 'bspline', [t_s.tolist()], values.tolist())
    return spline(ca.fmin(ca.fmax(t, float(t_s[0])), float(t_s[-1])))


def law_function(law: TimeLaw, name: str = 'law') -> ca.Function:
    """
    Return the function t -> [y, y', y'', y'''] of a law (exact derivatives by AD).

    Parameters
    ----------
    law
        The declared law.
    name
        Name of the CasADi function.

    Returns
    -------
    casadi.Function
        One input (time [s]), one 4-vector output (value and three time derivatives).

    """
    t = ca.SX.sym('t')
    terms = [law_expression(law, t)]
    for _ in range(DERIVATIVES):
        terms.append(ca.jacobian(terms[-1], t))
    return ca.Function(name, [t], [ca.vertcat(*terms)], ['t'], ['derivatives'])


def evaluate(law: TimeLaw, t_s: float | np.ndarray) -> np.ndarray:
    """Value and three derivatives of ``law`` at time(s) ``t_s``; shape (4,) or (4, n)."""
    fun = law_function(law)
    values = np.asarray(fun(np.atleast_1d(np.asarray(t_s, dtype=float))[None, :]))
    return values[:, 0] if np.ndim(t_s) == 0 else values
