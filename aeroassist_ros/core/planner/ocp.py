# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Declaration of an optimal-control problem, independent of any transcription or solver.

A problem is one phase on t in [0, t_f] (t_f fixed or free)::

    minimise    M(x(0), x(t_f), p, t_f, c) + integral_0^t_f L(x, u, p, c) dt
    subject to  dx/dt = f(x, u, p, c)
                x_lo <= x(t) <= x_hi,   u_lo <= u(t) <= u_hi,   p_lo <= p <= p_hi
                g_lo <= g(x, u, p, c) <= g_hi                  (path constraints)
                b_lo <= b(x(0), x(t_f), p, t_f, c) <= b_hi    (boundary conditions)
                fixed or ranged values of x(0) and x(t_f)

with x the states, u the controls, p the static (decision) parameters (e.g. impulsive
velocity changes) and c the constants: named values that are not optimised but can be changed
between solves without rebuilding the solver (a heat-rate limit, a target inclination change),
which is what continuation steps through. A problem declared without constants calls its
functions without the ``c`` argument: ``f(x, u, p)``, ``g(x, u, p)``, ``b(x0, xf, p, t_f)``,
``M(x0, xf, p, t_f)``, ``L(x, u, p)``.

Each function is a :class:`casadi.Function` with those inputs or a Python function of CasADi SX
column vectors returning an expression (or a list of scalars). Every variable carries a unit and
a scale: the transcriptions optimise ``z = (value - offset) / scale``, so choose scales that make
the values O(1) (Betts, *Practical Methods for Optimal Control*, 2nd ed., section 4.8).

The time origin is 0; the dynamics are autonomous (a time-dependent model can carry time as a
state with derivative 1).

Why one module: the declarations (variables, path and boundary constraints, initial guesses)
and the problem that validates them and stacks them into the functions the transcriptions
evaluate are one data structure; split, each half would be read only with the other open.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import dataclasses
import math
import re
from typing import Any, Union

import casadi as ca
import numpy as np


__all__ = ['BoundaryConstraint', 'InitialGuess', 'OptimalControlProblem', 'PathConstraint',
           'Variable']

#: A fixed value or an inclusive (lower, upper) range; None in a range means unbounded.
BoundSpec = Union[float, tuple[Union[float, None], Union[float, None]]]
ModelFunction = Union[ca.Function, Callable[..., Any]]


@dataclasses.dataclass(frozen=True)
class Variable:
    """
    A state, control, static parameter or the final time.

    Parameters
    ----------
    name
        Identifier, unique within its kind (``altitude_m`` style: meaning and unit).
    unit
        Unit symbol, SI (``'m'``, ``'rad'``, ``'m/s'``, ``'1'``).
    lower, upper
        Inclusive bounds, ``-inf``/``inf`` when unbounded.
    scale, offset
        The optimiser works on ``(value - offset) / scale``; ``scale > 0``.
    description
        One sentence for documentation.

    """

    name: str
    unit: str = '1'
    lower: float = -math.inf
    upper: float = math.inf
    scale: float = 1.0
    offset: float = 0.0
    description: str = ''

    def __post_init__(self) -> None:
        if not self.name or not isinstance(self.name, str):
            raise ValueError(f'variable name must be a non-empty string, got {self.name!r}')
        for field in ('lower', 'upper', 'scale', 'offset'):
            value = getattr(self, field)
            if not isinstance(value, (int, float)) or math.isnan(value):
                raise ValueError(f'{self.name}.{field}: expected a number, got {value!r}')
            object.__setattr__(self, field, float(value))
        if self.lower > self.upper:
            raise ValueError(f'{self.name}: lower bound {self.lower} exceeds upper bound '
                             f'{self.upper}')
        if not (self.scale > 0.0 and math.isfinite(self.scale)):
            raise ValueError(f'{self.name}.scale: must be positive and finite, got {self.scale}')
        if not math.isfinite(self.offset):
            raise ValueError(f'{self.name}.offset: must be finite, got {self.offset}')


@dataclasses.dataclass(frozen=True)
class PathConstraint:
    """
    Constraint ``lower <= g(x, u, p[, c]) <= upper`` imposed along the trajectory.

    Parameters
    ----------
    name
        Identifier used in reports (``heat_rate_W_m2``).
    function
        ``g(x, u, p)`` or, in a problem with constants, ``g(x, u, p, c)``; scalar or vector.
    lower, upper
        Bounds, scalars or one per component; ``-inf``/``inf`` for one-sided constraints.
    scale
        Divides the constraint in the nonlinear program (choose the typical magnitude).
    unit
        Unit of ``g``.

    """

    name: str
    function: ModelFunction
    lower: Any = -math.inf
    upper: Any = math.inf
    scale: float = 1.0
    unit: str = '1'


@dataclasses.dataclass(frozen=True)
class BoundaryConstraint:
    """
    Event constraint ``lower <= b(x(0), x(t_f), p, t_f[, c]) <= upper``.

    Boundary conditions that involve static parameters live here, e.g. the circular-orbit
    condition after a circularization impulse that is a parameter, or the state at the end of
    an analytic Kepler coast. Fixed initial or final values of single states are better given
    as ``initial_state``/``final_state`` of the problem (they become variable bounds).
    """

    name: str
    function: ModelFunction
    lower: Any = 0.0
    upper: Any = 0.0
    scale: float = 1.0
    unit: str = '1'


def _bound_pair(spec: BoundSpec, where: str) -> tuple[float, float]:
    if isinstance(spec, tuple):
        if len(spec) != 2:
            raise ValueError(f'{where}: expected a value or a (lower, upper) pair, got {spec!r}')
        lower = -math.inf if spec[0] is None else float(spec[0])
        upper = math.inf if spec[1] is None else float(spec[1])
    elif isinstance(spec, (int, float)) and not isinstance(spec, bool):
        lower = upper = float(spec)
    else:
        raise ValueError(f'{where}: expected a number or a (lower, upper) pair, got {spec!r}')
    if math.isnan(lower) or math.isnan(upper) or lower > upper:
        raise ValueError(f'{where}: invalid range [{lower}, {upper}]')
    return lower, upper


def _unique(variables: Sequence[Variable], kind: str) -> tuple[Variable, ...]:
    out = tuple(variables)
    for v in out:
        if not isinstance(v, Variable):
            raise ValueError(f'{kind}: expected Variable objects, got {v!r}')
    names = [v.name for v in out]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValueError(f'{kind}: duplicate names {", ".join(duplicates)}')
    return out


def _as_column(value: Any, where: str) -> ca.SX:
    if isinstance(value, (list, tuple)):
        value = ca.vertcat(*value) if value else ca.SX(0, 1)
    if isinstance(value, (int, float)):
        value = ca.SX(value)
    if isinstance(value, np.ndarray):
        value = ca.SX(ca.DM(value))
    if not isinstance(value, (ca.SX, ca.MX, ca.DM)):
        raise ValueError(f'{where}: must return a CasADi expression or a list of them, got '
                         f'{type(value).__name__}')
    if value.shape[1] != 1:
        if value.shape[0] == 1:
            value = value.T
        else:
            raise ValueError(f'{where}: must return a column vector, got shape {value.shape}')
    return ca.SX(value) if isinstance(value, ca.DM) else value


def function_name(text: str) -> str:
    """Return a valid CasADi function name made of the letters and digits of ``text``."""
    name = '_'.join(re.findall(r'[A-Za-z0-9]+', text)) or 'f'
    return name if name[0].isalpha() else 'f_' + name


def _wrap(function: ModelFunction, inputs: list[ca.SX], n_plain: int, where: str,
          size: int | None = None) -> ca.Function:
    """
    Wrap a user function into a casadi.Function of ``inputs`` (the last one the constants).

    ``n_plain`` is the number of arguments when the problem has no constants. A casadi.Function
    may take either ``n_plain`` or all inputs; a Python function takes ``n_plain`` arguments when
    the constant vector is empty and all of them otherwise.
    """
    has_constants = inputs[-1].numel() > 0
    args = inputs if has_constants else inputs[:n_plain]
    if isinstance(function, ca.Function):
        if function.n_in() not in (n_plain, len(inputs)):
            raise ValueError(f'{where}: casadi.Function must take {n_plain} or {len(inputs)} '
                             f'inputs, it takes {function.n_in()}')
        call_args = inputs[:function.n_in()]
        for k, (arg, expected) in enumerate(zip(call_args, inputs)):
            shape = function.size_in(k)
            if shape[0] * shape[1] != expected.numel():
                raise ValueError(f'{where}: input {k} ({function.name_in(k)}) has size {shape}, '
                                 f'expected {expected.numel()}')
        out = function(*[a.reshape(function.size_in(k)) for k, a in enumerate(call_args)])
        out = out[0] if isinstance(out, (list, tuple)) else out
        expr = _as_column(ca.reshape(out, -1, 1), where)
    elif callable(function):
        try:
            value = function(*args)
        except Exception as error:  # the message names the failing user function
            raise ValueError(f'{where}: evaluating on CasADi symbols failed: '
                             f'{type(error).__name__}: {error}') from error
        expr = _as_column(value, where)
    else:
        raise ValueError(f'{where}: expected a casadi.Function or a callable, got {function!r}')
    if size is not None and expr.numel() != size:
        raise ValueError(f'{where}: returns {expr.numel()} values, expected {size}')
    try:
        return ca.Function(function_name(where), inputs, [expr])
    except RuntimeError as error:  # free symbols: the function closes over foreign symbols
        raise ValueError(f'{where}: depends on symbols that are not its inputs '
                         f'({str(error).splitlines()[-1].strip()})') from None


class OptimalControlProblem:
    """
    A single-phase optimal-control problem (see the module docstring for its form).

    Parameters
    ----------
    states, controls
        The state and control variables, in the order of the vectors ``x`` and ``u``.
    dynamics
        ``f(x, u, p[, c])`` returning ``dx/dt`` (``len(states)`` values), in the units of the
        states per second.
    final_time
        A float for a fixed final time [s], or a :class:`Variable` (unit ``'s'``) for a free one.
    parameters : sequence of Variable
        Static decision parameters ``p`` (constant over the phase).
    constants
        Names and default values of the constants ``c`` (see module docstring).
    initial_state, final_state
        Fixed value or (lower, upper) range of named states at t = 0 and t = t_f.
    path_constraints, boundary_constraints
        See :class:`PathConstraint` and :class:`BoundaryConstraint`.
    mayer, lagrange
        Endpoint cost ``M(x0, xf, p, t_f[, c])`` and integrand ``L(x, u, p[, c])``; at least one.
    objective_scale
        The nonlinear program minimises ``J / objective_scale``.
    name
        Name used in messages and reports.

    """

    def __init__(self, *, states: Sequence[Variable], controls: Sequence[Variable],
                 dynamics: ModelFunction, final_time: float | Variable,
                 parameters: Sequence[Variable] = (),
                 constants: Mapping[str, float] | None = None,
                 initial_state: Mapping[str, BoundSpec] | None = None,
                 final_state: Mapping[str, BoundSpec] | None = None,
                 path_constraints: Sequence[PathConstraint] = (),
                 boundary_constraints: Sequence[BoundaryConstraint] = (),
                 mayer: ModelFunction | None = None, lagrange: ModelFunction | None = None,
                 objective_scale: float = 1.0, name: str = 'ocp') -> None:
        self.name = name
        self.states = _unique(states, f'{name}: states')
        self.controls = _unique(controls, f'{name}: controls')
        self.parameters = _unique(parameters, f'{name}: parameters')
        if not self.states:
            raise ValueError(f'{name}: at least one state is required')
        constants = dict(constants or {})
        for key, value in constants.items():
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f'{name}: constant {key}: expected a finite number, got '
                                 f'{value!r}')
        self.constant_names = tuple(constants)
        self.constant_defaults = np.array([float(v) for v in constants.values()])
        if not (isinstance(objective_scale, (int, float)) and objective_scale > 0
                and math.isfinite(objective_scale)):
            raise ValueError(f'{name}: objective_scale must be positive, got {objective_scale!r}')
        self.objective_scale = float(objective_scale)

        if isinstance(final_time, Variable):
            if final_time.lower < 0.0:
                raise ValueError(f'{name}: final_time.lower must be >= 0, got '
                                 f'{final_time.lower}')
            self.final_time = final_time
        elif isinstance(final_time, (int, float)) and final_time > 0 and math.isfinite(
                final_time):
            value = float(final_time)
            self.final_time = Variable('final_time_s', 's', value, value, value)
        else:
            raise ValueError(f'{name}: final_time must be a positive number or a Variable, got '
                             f'{final_time!r}')

        self.initial_lower, self.initial_upper = self._endpoint(initial_state, 'initial_state')
        self.final_lower, self.final_upper = self._endpoint(final_state, 'final_state')

        x = ca.SX.sym('x', self.nx)
        u = ca.SX.sym('u', self.nu)
        p = ca.SX.sym('p', self.npar)
        c = ca.SX.sym('c', self.nc)
        x0 = ca.SX.sym('x0', self.nx)
        xf = ca.SX.sym('xf', self.nx)
        tf = ca.SX.sym('tf')
        self.dynamics = _wrap(dynamics, [x, u, p, c], 3, f'{name}: dynamics', self.nx)

        self.path_constraints = tuple(path_constraints)
        self.boundary_constraints = tuple(boundary_constraints)
        path_fns = [_wrap(pc.function, [x, u, p, c], 3, f'{name}: path constraint {pc.name}')
                    for pc in self.path_constraints]
        boundary_fns = [_wrap(bc.function, [x0, xf, p, tf, c], 4,
                              f'{name}: boundary constraint {bc.name}')
                        for bc in self.boundary_constraints]
        #: All path constraints stacked in one function, with their bounds and scales.
        self.path = self._stack('path', path_fns, [x, u, p, c])
        self.path_sizes = tuple(fn.size1_out(0) for fn in path_fns)
        self.path_lower, self.path_upper, self.path_scale = self._limits(
            self.path_constraints, self.path_sizes)
        self.boundary = self._stack('boundary', boundary_fns, [x0, xf, p, tf, c])
        self.boundary_sizes = tuple(fn.size1_out(0) for fn in boundary_fns)
        self.boundary_lower, self.boundary_upper, self.boundary_scale = self._limits(
            self.boundary_constraints, self.boundary_sizes)

        if mayer is None and lagrange is None:
            raise ValueError(f'{name}: give a mayer and/or a lagrange objective term')
        self.has_lagrange = lagrange is not None
        self.mayer = (_wrap(mayer, [x0, xf, p, tf, c], 4, f'{name}: mayer', 1)
                      if mayer is not None else ca.Function('mayer', [x0, xf, p, tf, c],
                                                            [ca.SX(0)]))
        self.lagrange = (_wrap(lagrange, [x, u, p, c], 3, f'{name}: lagrange', 1)
                         if lagrange is not None else ca.Function('lagrange', [x, u, p, c],
                                                                  [ca.SX(0)]))

    # -- sizes and names ----------------------------------------------------------------------

    @property
    def nx(self) -> int:
        """Return the number of states."""
        return len(self.states)

    @property
    def nu(self) -> int:
        """Return the number of controls."""
        return len(self.controls)

    @property
    def npar(self) -> int:
        """Return the number of static parameters."""
        return len(self.parameters)

    @property
    def nc(self) -> int:
        """Return the number of constants."""
        return len(self.constant_names)

    @property
    def free_final_time(self) -> bool:
        """Tell whether the final time is a decision variable."""
        return self.final_time.lower < self.final_time.upper

    @property
    def state_names(self) -> tuple[str, ...]:
        """Return the state names in vector order."""
        return tuple(v.name for v in self.states)

    @property
    def control_names(self) -> tuple[str, ...]:
        """Return the control names in vector order."""
        return tuple(v.name for v in self.controls)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Return the static parameter names in vector order."""
        return tuple(v.name for v in self.parameters)

    def state_index(self, name: str) -> int:
        """Position of state ``name`` in ``x``; ValueError naming the known ones otherwise."""
        return self._index(self.state_names, name, 'state')

    def control_index(self, name: str) -> int:
        """Position of control ``name`` in ``u``."""
        return self._index(self.control_names, name, 'control')

    def parameter_index(self, name: str) -> int:
        """Position of static parameter ``name`` in ``p``."""
        return self._index(self.parameter_names, name, 'parameter')

    def constant_vector(self, values: Mapping[str, float] | None = None) -> np.ndarray:
        """Return the constants ``c``: defaults overridden by ``values`` (unknown names: error)."""
        out = self.constant_defaults.copy()
        for key, value in (values or {}).items():
            k = self._index(self.constant_names, key, 'constant')
            if not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f'{self.name}: constant {key}: expected a finite number, got '
                                 f'{value!r}')
            out[k] = float(value)
        return out

    def parameter_vector(self, values: Mapping[str, float] | Sequence[float] | None) -> np.ndarray:
        """Return static parameters from a name mapping or a sequence in vector order."""
        if values is None:
            return np.array([_default_value(v) for v in self.parameters])
        if isinstance(values, Mapping):
            out = np.array([_default_value(v) for v in self.parameters])
            for key, value in values.items():
                out[self.parameter_index(key)] = float(value)
            return out
        out = np.asarray(values, dtype=float).reshape(-1)
        if out.size != self.npar:
            raise ValueError(f'{self.name}: expected {self.npar} parameter values, got {out.size}')
        return out

    # -- scaling helpers used by the transcriptions --------------------------------------------

    def scales(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """Scale and offset arrays of ``'states'``, ``'controls'`` or ``'parameters'``."""
        variables = getattr(self, kind)
        return (np.array([v.scale for v in variables]), np.array([v.offset for v in variables]))

    def bounds(self, kind: str) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bound arrays of ``'states'``, ``'controls'`` or ``'parameters'``."""
        variables = getattr(self, kind)
        return (np.array([v.lower for v in variables]), np.array([v.upper for v in variables]))

    # -- internals ----------------------------------------------------------------------------

    def _index(self, names: tuple[str, ...], name: str, kind: str) -> int:
        try:
            return names.index(name)
        except ValueError:
            known = ', '.join(names) or 'none'
            raise ValueError(f'{self.name}: unknown {kind} {name!r} (known: {known})') from None

    def _endpoint(self, spec: Mapping[str, BoundSpec] | None,
                  where: str) -> tuple[np.ndarray, np.ndarray]:
        lower, upper = self.bounds('states')
        for key, value in (spec or {}).items():
            k = self.state_index(key)
            lo, hi = _bound_pair(value, f'{self.name}: {where}.{key}')
            lo, hi = max(lo, lower[k]), min(hi, upper[k])
            if lo > hi:
                raise ValueError(f'{self.name}: {where}.{key} = {value!r} lies outside the '
                                 f'state bounds [{lower[k]}, {upper[k]}]')
            lower[k], upper[k] = lo, hi
        return lower, upper

    @staticmethod
    def _stack(label: str, functions: list[ca.Function], inputs: list[ca.SX]) -> ca.Function:
        outputs = [fn(*inputs) for fn in functions]
        expr = ca.vertcat(*outputs) if outputs else ca.SX(0, 1)
        return ca.Function(label, inputs, [expr])

    def _limits(self, declared: Sequence[PathConstraint | BoundaryConstraint],
                sizes: Sequence[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        lower: list[float] = []
        upper: list[float] = []
        scale: list[float] = []
        for item, size in zip(declared, sizes):
            lo = np.broadcast_to(np.asarray(item.lower, dtype=float), (size,))
            hi = np.broadcast_to(np.asarray(item.upper, dtype=float), (size,))
            if np.any(np.isnan(lo)) or np.any(np.isnan(hi)) or np.any(lo > hi):
                raise ValueError(f'{self.name}: constraint {item.name}: invalid bounds '
                                 f'[{item.lower}, {item.upper}]')
            if not (item.scale > 0 and math.isfinite(item.scale)):
                raise ValueError(f'{self.name}: constraint {item.name}: scale must be positive, '
                                 f'got {item.scale}')
            lower.extend(lo)
            upper.extend(hi)
            scale.extend([item.scale] * size)
        return np.array(lower), np.array(upper), np.array(scale)


def _default_value(variable: Variable) -> float:
    """Guess a variable without one: the middle of finite bounds, else 0 clipped into them."""
    if math.isfinite(variable.lower) and math.isfinite(variable.upper):
        return 0.5 * (variable.lower + variable.upper)
    return float(np.clip(0.0, variable.lower, variable.upper))


@dataclasses.dataclass(frozen=True)
class InitialGuess:
    """
    Initial guess of a trajectory: samples in time, final time and static parameters.

    Transcriptions map the sample times linearly onto [0, t_f] (the samples need not use the
    guessed final time) and interpolate linearly between samples.

    Parameters
    ----------
    time_s
        Increasing sample times [s] (at least two).
    states, controls
        Sample values, shape ``(len(time_s), nx)`` and ``(len(time_s), nu)``, SI.
    final_time_s
        Guessed final time [s].
    parameters : array
        Guessed static parameters in vector order.

    """

    time_s: np.ndarray
    states: np.ndarray
    controls: np.ndarray
    final_time_s: float
    parameters: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        time = np.asarray(self.time_s, dtype=float).reshape(-1)
        if time.size < 2 or np.any(np.diff(time) <= 0) or not np.all(np.isfinite(time)):
            raise ValueError('initial guess: time_s must hold at least two increasing finite '
                             'values')
        states = np.asarray(self.states, dtype=float)
        controls = np.asarray(self.controls, dtype=float)
        states = states.reshape(time.size, -1) if states.size else np.zeros((time.size, 0))
        controls = controls.reshape(time.size, -1) if controls.size else np.zeros(
            (time.size, 0))
        if states.shape[0] != time.size or controls.shape[0] != time.size:
            raise ValueError(f'initial guess: states {states.shape} and controls '
                             f'{controls.shape} must have one row per time sample '
                             f'({time.size})')
        for label, array in (('states', states), ('controls', controls)):
            if not np.all(np.isfinite(array)):
                raise ValueError(f'initial guess: {label} contain non-finite values')
        if not (math.isfinite(self.final_time_s) and self.final_time_s > 0):
            raise ValueError(f'initial guess: final_time_s must be positive, got '
                             f'{self.final_time_s!r}')
        object.__setattr__(self, 'time_s', time)
        object.__setattr__(self, 'states', states)
        object.__setattr__(self, 'controls', controls)
        object.__setattr__(self, 'final_time_s', float(self.final_time_s))
        object.__setattr__(self, 'parameters',
                           np.asarray(self.parameters, dtype=float).reshape(-1))

    def sample(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """States and controls at normalised times ``tau`` in [0, 1], rows per time."""
        span = (self.time_s - self.time_s[0]) / (self.time_s[-1] - self.time_s[0])
        tau = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)

        def interp(values: np.ndarray) -> np.ndarray:
            return np.column_stack([np.interp(tau, span, values[:, k])
                                    for k in range(values.shape[1])]) if values.shape[1] else \
                np.zeros((tau.size, 0))

        return interp(self.states), interp(self.controls)

    def check(self, problem: OptimalControlProblem) -> None:
        """Raise ValueError if the guess does not fit the problem's dimensions."""
        for label, have, want in (('states', self.states.shape[1], problem.nx),
                                  ('controls', self.controls.shape[1], problem.nu),
                                  ('parameters', self.parameters.size, problem.npar)):
            if have != want:
                raise ValueError(f'{problem.name}: initial guess has {have} {label}, the problem '
                                 f'has {want}')

    @classmethod
    def linear(cls, problem: OptimalControlProblem, final_time_s: float,
               initial: Mapping[str, float] | None = None,
               final: Mapping[str, float] | None = None,
               controls: Mapping[str, float | tuple[float, float]] | None = None,
               parameters: Mapping[str, float] | Sequence[float] | None = None) -> InitialGuess:
        """
        Straight-line guess between the boundary states.

        A state's end value is taken from ``initial``/``final`` when given, else from the
        problem when it fixes it (or the middle of a finite range). Controls are constant or
        linear between a ``(start, end)`` pair; unnamed controls and parameters take the middle
        of their bounds (0 when unbounded).
        """
        ends = []
        for label, given, lower, upper in (
                ('initial', initial or {}, problem.initial_lower, problem.initial_upper),
                ('final', final or {}, problem.final_lower, problem.final_upper)):
            values = np.empty(problem.nx)
            for k, var in enumerate(problem.states):
                if var.name in given:
                    values[k] = float(given[var.name])
                elif math.isfinite(lower[k]) and math.isfinite(upper[k]):
                    values[k] = 0.5 * (lower[k] + upper[k])
                else:
                    raise ValueError(f'{problem.name}: linear guess needs the {label} value of '
                                     f'state {var.name} (pass {label}={{{var.name!r}: ...}})')
            for key in given:
                problem.state_index(key)
            ends.append(values)
        u_ends = np.array([[_default_value(v)] * 2 for v in problem.controls]).reshape(
            problem.nu, 2)
        for key, value in (controls or {}).items():
            k = problem.control_index(key)
            u_ends[k] = value if isinstance(value, tuple) else (value, value)
        time = np.array([0.0, float(final_time_s)])
        return cls(time_s=time, states=np.vstack(ends), controls=u_ends.T,
                   final_time_s=float(final_time_s),
                   parameters=problem.parameter_vector(parameters))

    @classmethod
    def from_function(cls, function: Callable[[float], tuple[Sequence[float], Sequence[float]]],
                      final_time_s: float, samples: int = 101,
                      parameters: Sequence[float] = ()) -> InitialGuess:
        """Sample ``function(t) -> (x, u)`` at ``samples`` times on [0, final_time_s]."""
        if samples < 2:
            raise ValueError(f'initial guess: samples must be >= 2, got {samples}')
        time = np.linspace(0.0, float(final_time_s), int(samples))
        pairs = [function(t) for t in time]
        states = np.array([np.asarray(x, dtype=float).reshape(-1) for x, _ in pairs])
        controls = np.array([np.asarray(u, dtype=float).reshape(-1) for _, u in pairs])
        return cls(time_s=time, states=states, controls=controls,
                   final_time_s=float(final_time_s), parameters=np.asarray(parameters))
