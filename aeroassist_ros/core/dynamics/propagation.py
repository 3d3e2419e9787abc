# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Integration of the equations of motion in time, with control inputs and events.

:func:`propagate` integrates a :class:`~aeroassist_ros.core.dynamics.PointMassModel` or
:class:`~aeroassist_ros.core.dynamics.RigidBodyModel` with :func:`scipy.integrate.solve_ivp`,
calling
the compiled ``casadi.Function`` right-hand side through its zero-copy buffer
(:class:`~aeroassist_ros.core.dynamics.BufferedFunction`, a few microseconds per call) or the numpy
code, under controls given as a
constant vector, a :class:`PiecewiseConstantControls` table (the integration restarts at every
switch, so no step straddles a discontinuity) or a callable ``u(t, x)``. Events
(:func:`altitude_crossing`, :func:`apoapsis`, :func:`periapsis`, :func:`mass_below`,
:func:`custom_event`) are located by the integrator's root finder; a terminal event stops the run.
The result holds the time, the states, the controls and the model's outputs (the paper's
variables) as named arrays.

:func:`discrete_step_function` builds the fixed-step map x_k = h(x_{k-1}, u_k) of the paper's
Eq. (B2) as one ``casadi.Function`` (classical Runge-Kutta 4), with exact Jacobians, for the
inverse simulation.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import dataclasses
import math
from typing import Any, Union

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from .common import BufferedFunction, EquationSet, PAPER_SYMBOLS
from ..config.params import Config, param

__all__ = ['PropagatorConfig', 'PiecewiseConstantControls', 'Event', 'EventRecord',
           'PropagationResult', 'propagate', 'altitude_crossing', 'apoapsis', 'periapsis',
           'mass_below', 'custom_event', 'discrete_step_function']

METHODS = ('DOP853', 'RK45', 'RK23', 'Radau', 'BDF', 'LSODA')
_IMPLICIT = ('Radau', 'BDF', 'LSODA')


@dataclasses.dataclass(frozen=True)
class PropagatorConfig(Config):
    """Integrator settings of :func:`propagate`."""

    KIND = 'propagator settings'

    method: str = param('DOP853', unit='', choices=METHODS,
                        description='scipy.integrate.solve_ivp method (Radau, BDF and LSODA use '
                                    'the exact CasADi Jacobian)')
    relative_tolerance: float = param(1e-10, unit='1', minimum=1e-14, maximum=1e-1,
                                      description='Relative error tolerance per step')
    absolute_tolerance: float = param(
        1e-8, unit='SI', minimum=1e-16, maximum=1.0,
        description='Absolute error tolerance per step, applied to every state in its SI unit')
    max_step_s: float = param(0.0, unit='s', minimum=0.0,
                              description='Largest integration step (0: no limit)')
    output_step_s: float = param(
        0.0, unit='s', minimum=0.0,
        description='Spacing of the returned samples from the dense output (0: the steps)')
    rhs: str = param('casadi', unit='', choices=('casadi', 'numpy'),
                     description='Right-hand side: buffered casadi.Function or numpy code')


class PiecewiseConstantControls:
    """
    Controls held constant between switching times (zero-order hold).

    Parameters
    ----------
    times_s
        Increasing switching times t_0 < t_1 < ... [s].
    values
        Array of shape (len(times_s), nu): u_k holds on [t_k, t_{k+1}); u_0 also before t_0 and
        the last row after the last time.

    """

    def __init__(self, times_s: Sequence[float] | np.ndarray, values: Any) -> None:
        self.times_s = np.asarray(times_s, dtype=float).ravel()
        rows = np.asarray(values, dtype=float)
        self.values = rows.reshape(len(self.times_s), -1) if rows.ndim < 2 else rows
        if self.times_s.size == 0:
            raise ValueError('PiecewiseConstantControls: times_s is empty')
        if self.values.shape[0] != self.times_s.size:
            raise ValueError(f'PiecewiseConstantControls: {self.values.shape[0]} rows of values '
                             f'for {self.times_s.size} times')
        if np.any(np.diff(self.times_s) <= 0.0):
            raise ValueError('PiecewiseConstantControls: times_s must be strictly increasing')
        if not (np.all(np.isfinite(self.times_s)) and np.all(np.isfinite(self.values))):
            raise ValueError('PiecewiseConstantControls: times and values must be finite')

    def __call__(self, t_s: float, x: Any = None) -> np.ndarray:
        """Return the control held at time ``t_s`` [s]."""
        k = int(np.searchsorted(self.times_s, t_s, side='right')) - 1
        return self.values[min(max(k, 0), self.values.shape[0] - 1)]

    def switches_in(self, t_start: float, t_end: float) -> list[float]:
        """Return the switching times strictly between ``t_start`` and ``t_end``."""
        return [float(t) for t in self.times_s if t_start < t < t_end]


ControlLaw = Callable[[float, np.ndarray], Any]
Controls = Union[ControlLaw, PiecewiseConstantControls, Sequence[float], np.ndarray]


@dataclasses.dataclass(frozen=True)
class Event:
    """
    A zero crossing of ``function(model, t, x)`` located during the integration.

    ``direction`` +1 fires only when the function increases through zero, -1 only when it
    decreases, 0 both ways; a ``terminal`` event stops the propagation.
    """

    name: str
    function: Callable[[EquationSet, float, np.ndarray], float]
    direction: int = 0
    terminal: bool = False

    def __post_init__(self) -> None:
        if self.direction not in (-1, 0, 1):
            raise ValueError(f'event {self.name}: direction must be -1, 0 or +1, '
                             f'got {self.direction!r}')


def altitude_crossing(altitude_m: float, direction: int = -1, terminal: bool = True,
                      name: str | None = None) -> Event:
    """Event at altitude ``altitude_m`` [m]: direction -1 descending, +1 climbing, 0 either."""
    if not math.isfinite(altitude_m):
        raise ValueError(f'altitude_crossing: altitude_m must be finite, got {altitude_m}')
    return Event(name or f'altitude_{altitude_m:g}_m',
                 lambda model, t, x: float(model.altitude(x)) - altitude_m, direction, terminal)


def apoapsis(terminal: bool = False, name: str = 'apoapsis') -> Event:
    """Event where the radial speed dR/dt falls through zero (a local maximum of R)."""
    return Event(name, lambda model, t, x: float(model.radial_speed(x)), -1, terminal)


def periapsis(terminal: bool = False, name: str = 'periapsis') -> Event:
    """Event where the radial speed dR/dt rises through zero (a local minimum of R)."""
    return Event(name, lambda model, t, x: float(model.radial_speed(x)), 1, terminal)


def mass_below(mass_kg: float, terminal: bool = True, name: str = 'mass_below') -> Event:
    """Event where the mass falls below ``mass_kg`` [kg] (e.g. the dry mass: no propellant)."""
    def value(model: EquationSet, t: float, x: np.ndarray) -> float:
        return float(x[model.state_names.index('mass')]) - mass_kg
    return Event(name, value, -1, terminal)


def custom_event(name: str, function: Callable[[float, np.ndarray], float],
                 direction: int = 0, terminal: bool = True) -> Event:
    """Event (by default a stop condition) at a zero crossing of ``function(t, x)``."""
    return Event(name, lambda model, t, x: float(function(t, x)), direction, terminal)


@dataclasses.dataclass
class EventRecord:
    """Times [s] and states (one row each) at which an event fired."""

    t: np.ndarray
    states: np.ndarray


@dataclasses.dataclass
class PropagationResult:
    """
    A propagated trajectory.

    ``t`` has shape (n,), ``states`` (n, nx), ``controls`` (n, nu); ``outputs`` maps the model's
    output names (the paper's variables, SI and radians) to arrays of shape (n,). ``result[key]``
    looks ``key`` up among outputs, states and controls, also by paper symbol (``'V'``,
    ``'alpha'``, ``'delta_i'``, ...).
    """

    t: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    outputs: dict[str, np.ndarray]
    state_names: tuple[str, ...]
    control_names: tuple[str, ...]
    events: dict[str, EventRecord]
    terminated_by: str | None
    success: bool
    message: str
    rhs_evaluations: int

    def __getitem__(self, key: str) -> np.ndarray:
        """Return the named output, state or control history."""
        name = key if key in self.outputs or key in self.state_names or \
            key in self.control_names else PAPER_SYMBOLS.get(key, key)
        if name in self.outputs:
            return self.outputs[name]
        if name in self.state_names:
            return self.states[:, self.state_names.index(name)]
        if name in self.control_names:
            return self.controls[:, self.control_names.index(name)]
        known = sorted(set(self.outputs) | set(self.state_names) | set(self.control_names))
        raise KeyError(f'{key!r} is not an output, state or control; known: {", ".join(known)}')

    @property
    def final_state(self) -> np.ndarray:
        """Return the state at the last time."""
        return self.states[-1]


def _control_law(model: EquationSet, controls: Controls) -> tuple[ControlLaw, Any]:
    """Return (u(t, x), piecewise table or None) for any accepted form of ``controls``."""
    if isinstance(controls, PiecewiseConstantControls):
        if controls.values.shape[1] != model.nu:
            raise ValueError(f'{model.name}: controls have {controls.values.shape[1]} columns, '
                             f'expected {model.nu} ({", ".join(model.control_names)})')
        return controls, controls
    if callable(controls):
        law: ControlLaw = controls

        def checked(t: float, x: np.ndarray) -> np.ndarray:
            return model.check_control(law(t, x))
        return checked, None
    constant = model.check_control(controls)
    return (lambda t, x: constant), None


def _event_function(event: Event, model: EquationSet, t_start: float, x_start: np.ndarray
                    ) -> Callable[[float, np.ndarray], float]:
    """Wrap ``event`` for solve_ivp; a function exactly zero at the start does not fire there."""
    def g(t: float, x: np.ndarray) -> float:
        value = event.function(model, t, x)
        if value == 0.0 and t == t_start and np.array_equal(x, x_start):
            return 1e-300 * (event.direction if event.direction else 1)
        return value
    g.terminal = event.terminal  # type: ignore[attr-defined]
    g.direction = event.direction  # type: ignore[attr-defined]
    return g


def _held(u: np.ndarray) -> ControlLaw:
    """Return the control law that holds ``u``."""
    return lambda t, x: u


def _state_jacobian(jacobian: BufferedFunction, law: ControlLaw
                    ) -> Callable[[float, np.ndarray], np.ndarray]:
    """Return df/dx(t, x) for solve_ivp from the model's Jacobian evaluator."""
    def jac(t: float, y: np.ndarray) -> np.ndarray:
        return jacobian(y, law(t, y))[1]
    return jac


def propagate(model: EquationSet, x0: Any, t_span: tuple[float, float], controls: Controls,
              events: Sequence[Event] = (), config: PropagatorConfig = PropagatorConfig(),
              t_eval: Sequence[float] | np.ndarray | None = None) -> PropagationResult:
    """
    Integrate ``model`` from ``x0`` over ``t_span`` under ``controls``.

    Parameters
    ----------
    model
        An equation set (point mass or rigid body).
    x0
        Initial state in the model's layout.
    t_span
        (t_start, t_end) [s], t_end > t_start.
    controls
        A constant control vector, a :class:`PiecewiseConstantControls` table or a callable
        ``u(t, x)`` returning the control vector.
    events
        Events to locate; the first terminal one stops the run.
    config
        Integrator settings (method, tolerances, output sampling).
    t_eval
        Sample times [s] inside ``t_span`` (overrides ``config.output_step_s``).

    Returns
    -------
    PropagationResult
        Samples (by default the integrator's steps, plus the stopping point), the events and
        the model's outputs along the samples; a control law is evaluated again at the samples
        to fill ``controls``. A failed integration returns what was integrated with
        ``success`` False and the reason in ``message``.

    Notes
    -----
    With Radau, BDF or LSODA the exact Jacobian df/dx is passed; under a control law u(t, x)
    it omits the dependence of u on x (it only drives the Newton iterations).

    """
    x_start = model.check_state(x0)
    t_start, t_end = float(t_span[0]), float(t_span[1])
    if not (math.isfinite(t_start) and math.isfinite(t_end)) or t_end <= t_start:
        raise ValueError(f'propagate: t_span must be finite with t_end > t_start, got {t_span}')
    law, table = _control_law(model, controls)
    names = [e.name for e in events]
    if len(set(names)) != len(names):
        raise ValueError(f'propagate: event names must be unique, got {names}')

    rhs_xu: Callable[[np.ndarray, np.ndarray], np.ndarray] = (
        model.rhs_evaluator() if config.rhs == 'casadi' else model.rhs)
    jacobian = model.jacobian_evaluator() if config.method in _IMPLICIT else None

    if t_eval is not None:
        samples = np.asarray(t_eval, dtype=float).ravel()
        if np.any(np.diff(samples) <= 0) or samples.size and (
                samples[0] < t_start or samples[-1] > t_end):
            raise ValueError('propagate: t_eval must be increasing and inside t_span')
    elif config.output_step_s > 0.0:
        count = int(math.floor((t_end - t_start) / config.output_step_s + 1e-9))
        samples = t_start + config.output_step_s * np.arange(count + 1)
    else:
        samples = None

    bounds = [t_start] + (table.switches_in(t_start, t_end) if table is not None else []) + [
        t_end]
    t_out: list[np.ndarray] = []
    x_out: list[np.ndarray] = []
    fired: dict[str, tuple[list[float], list[np.ndarray]]] = {n: ([], []) for n in names}
    terminated_by: str | None = None
    success, message, evaluations = True, 'reached the end of t_span', 0
    x = x_start
    for a, b in zip(bounds[:-1], bounds[1:]):
        seg_law = law if table is None else _held(table(0.5 * (a + b)))

        def rhs(t: float, y: np.ndarray) -> np.ndarray:
            return rhs_xu(y, seg_law(t, y))

        options: dict[str, Any] = {'method': config.method, 'rtol': config.relative_tolerance,
                                   'atol': config.absolute_tolerance,
                                   'dense_output': samples is not None}
        if jacobian is not None:
            options['jac'] = _state_jacobian(jacobian, seg_law)
        if config.max_step_s > 0.0:
            options['max_step'] = config.max_step_s
        sol = solve_ivp(rhs, (a, b), x, events=[_event_function(e, model, a, x) for e in events]
                        or None, **options)
        evaluations += int(sol.nfev)
        for name, te, ye in zip(names, sol.t_events or [], sol.y_events or []):
            fired[name][0].extend(float(v) for v in te)
            fired[name][1].extend(np.asarray(row, dtype=float) for row in ye)
        t_stop = float(sol.t[-1])
        if samples is None:
            seg_t, seg_x = sol.t, sol.y.T
        else:
            inside = samples[(samples >= a) & (samples <= t_stop)]
            seg_t = inside if inside.size and inside[-1] == t_stop else np.append(inside, t_stop)
            seg_x = sol.sol(seg_t).T if seg_t.size > 1 else sol.y[:, -1:].T
            seg_x[-1] = sol.y[:, -1]
        if t_out:
            keep = seg_t > t_out[-1][-1]
            seg_t, seg_x = seg_t[keep], seg_x[keep]
        t_out.append(np.asarray(seg_t, dtype=float))
        x_out.append(np.asarray(seg_x, dtype=float))
        x = sol.y[:, -1].copy()
        if sol.status == -1:
            success, message = False, f'integration failed at t = {t_stop:.6g} s: {sol.message}'
            break
        if sol.status == 1:
            for name, event in zip(names, events):
                if event.terminal and fired[name][0] and fired[name][0][-1] == t_stop:
                    terminated_by = name
                    break
            message = f'stopped by event {terminated_by} at t = {t_stop:.6g} s'
            break

    t_all = np.concatenate(t_out)
    states = np.concatenate(x_out, axis=0)
    u_all = np.array([law(t, xs) for t, xs in zip(t_all, states)]).reshape(len(t_all), model.nu)
    records = {n: EventRecord(np.array(ts), np.array(xs).reshape(len(ts), model.nx))
               for n, (ts, xs) in fired.items()}
    return PropagationResult(t=t_all, states=states, controls=u_all,
                             outputs=model.outputs_along(states), state_names=model.state_names,
                             control_names=model.control_names, events=records,
                             terminated_by=terminated_by, success=success, message=message,
                             rhs_evaluations=evaluations)


def discrete_step_function(model: EquationSet, step_s: float | None,
                           substeps: int = 1) -> ca.Function:
    """
    Fixed-step map ``x_next = h(x, u)`` over ``step_s`` [s] with u held (paper Eq. B2).

    Classical 4th-order Runge-Kutta in ``substeps`` equal sub-steps, built from the model's
    SX right-hand side: a ``casadi.Function`` ``<name>_rk4(x, u) -> x_next`` whose Jacobians
    (``.jacobian()``, ``ca.jacobian``) are exact. With ``step_s=None`` the step length is a
    third input: ``<name>_rk4(x, u, h) -> x_next`` (used to integrate between pulse edges).
    """
    if step_s is not None and not (math.isfinite(step_s) and step_s > 0.0):
        raise ValueError(f'discrete_step_function: step_s must be positive, got {step_s}')
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f'discrete_step_function: substeps must be a positive integer, '
                         f'got {substeps}')
    f = model.rhs_function()
    x = ca.SX.sym('x', model.nx)
    u = ca.SX.sym('u', model.nu)
    length = ca.SX.sym('h') if step_s is None else step_s
    h = length / int(substeps)
    y = x
    for _ in range(int(substeps)):
        k1 = f(y, u)
        k2 = f(y + 0.5 * h * k1, u)
        k3 = f(y + 0.5 * h * k2, u)
        k4 = f(y + h * k3, u)
        y = y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    if step_s is None:
        return ca.Function(f'{model.name}_rk4', [x, u, length], [y], ['x', 'u', 'h'],
                           ['x_next'])
    return ca.Function(f'{model.name}_rk4', [x, u], [y], ['x', 'u'], ['x_next'])
