# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
What the point-mass and rigid-body equations share.

The flight condition, the aerodynamic forces, and the base class that turns a right-hand side
written against ``xp`` into ``casadi.Function`` objects.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import casadi as ca
import numpy as np

from ..models.interfaces import (AeroCoefficients, AerodynamicModel, AtmosphereModel,
                                 ControlDeflections)
from ..numerics.ops import ops_for

__all__ = ['FlightCondition', 'flight_condition', 'aerodynamic_coefficients',
           'lift_drag_coefficients', 'EquationSet', 'BufferedFunction']

#: Paper symbols (Appendix C, DESIGN.md) of the output names used by both equation sets.
PAPER_SYMBOLS: dict[str, str] = {
    'V': 'speed', 'alpha': 'angle_of_attack', 'beta': 'sideslip', 'chi': 'roll',
    'theta': 'pitch', 'psi': 'yaw', 'p': 'roll_rate', 'q': 'pitch_rate', 'r': 'yaw_rate',
    'N': 'latitude', 'E': 'longitude', 'R': 'radius', 'm': 'mass', 'gamma': 'flight_path_angle',
    'psi_v': 'heading', 'sigma': 'bank_angle', 'delta_i': 'inclination_change', 'h': 'altitude',
    'T': 'thrust', 'delta_e': 'elevator', 'delta_a': 'aileron', 'delta_r': 'rudder',
}


class FlightCondition(NamedTuple):
    """Free-stream condition of the vehicle (SI)."""

    dynamic_pressure_Pa: Any
    mach: Any
    knudsen: Any
    density_kg_m3: Any
    temperature_K: Any


def flight_condition(atmosphere: AtmosphereModel, aerodynamics: AerodynamicModel,
                     altitude_m: Any, speed_m_s: Any) -> FlightCondition:
    """
    Dynamic pressure q = rho V^2 / 2, Mach V / a and Knudsen lambda / l_ref at one point.

    ``speed_m_s`` is the Earth-relative (air-relative: the atmosphere turns with the Earth)
    speed; l_ref is ``aerodynamics.knudsen_reference_length_m`` (DESIGN.md section 4.4).
    Numeric or symbolic.
    """
    props = atmosphere.properties(altitude_m)
    return FlightCondition(0.5 * props.density_kg_m3 * speed_m_s * speed_m_s,
                           speed_m_s / props.speed_of_sound_m_s,
                           props.mean_free_path_m / aerodynamics.knudsen_reference_length_m,
                           props.density_kg_m3, props.temperature_K)


def aerodynamic_coefficients(aerodynamics: AerodynamicModel, condition: FlightCondition,
                             alpha_rad: Any, beta_rad: Any,
                             controls: ControlDeflections = ControlDeflections()
                             ) -> AeroCoefficients:
    """Body-axis coefficients of the model at a flight condition (numeric or symbolic)."""
    return aerodynamics.coefficients(alpha_rad, beta_rad, condition.mach, condition.knudsen,
                                     controls, condition.temperature_K)


def lift_drag_coefficients(coefficients: AeroCoefficients, alpha_rad: Any) -> tuple[Any, Any]:
    """
    Lift and drag coefficients (C_L, C_D) from body-axis C_X, C_Z at zero sideslip.

    C_L = -C_Z cos(alpha) + C_X sin(alpha), C_D = -C_X cos(alpha) - C_Z sin(alpha) (body FRD,
    lift along -z of the wind axes, drag along -x). Numeric or symbolic.
    """
    xp = ops_for(coefficients.C_X, coefficients.C_Z, alpha_rad)
    ca_, sa = xp.cos(alpha_rad), xp.sin(alpha_rad)
    return (-coefficients.C_Z * ca_ + coefficients.C_X * sa,
            -coefficients.C_X * ca_ - coefficients.C_Z * sa)


class BufferedFunction:
    """
    Fast numeric evaluation of a ``casadi.Function`` through its zero-copy buffer.

    Calling a ``casadi.Function`` with numpy arguments costs about 25 us, nearly all of it in
    converting numpy to ``DM``; this wrapper writes the arguments into preallocated arrays bound
    to the function's evaluation buffer (``Function.buffer()``) and costs a few microseconds.
    Outputs are densified and returned as new numpy arrays: vectors (column outputs) 1-D,
    matrices 2-D. Not re-entrant: one instance per thread.

    Parameters
    ----------
    function
        Any casadi.Function with dense inputs (SX or MX).

    """

    def __init__(self, function: ca.Function) -> None:
        kind = ca.SX if function.is_a('SXFunction') else ca.MX
        symbols: list[Any] = [kind.sym(function.name_in(i), function.sparsity_in(i))
                              for i in range(function.n_in())]
        for i in range(function.n_in()):
            if not function.sparsity_in(i).is_dense():
                raise ValueError(f'BufferedFunction: input {function.name_in(i)} of '
                                 f'{function.name()} is sparse')
        outputs = function.call(symbols)
        self.function = ca.Function(function.name() + '_dense', symbols,
                                    [ca.densify(o) for o in outputs],
                                    function.name_in(), function.name_out())
        self._in = [np.zeros(self.function.nnz_in(i)) for i in range(self.function.n_in())]
        self._out = [np.zeros(self.function.nnz_out(i)) for i in range(self.function.n_out())]
        self._shapes = [(self.function.size1_out(i), self.function.size2_out(i))
                        for i in range(self.function.n_out())]
        self._vector = [cols == 1 for _, cols in self._shapes]
        self._single = len(self._out) == 1
        self._buffer, self._trigger = self.function.buffer()
        # The binding takes the buffer alone and reads its size (its stub wants a size too).
        for i, array in enumerate(self._in):
            self._buffer.set_arg(i, memoryview(array))  # type: ignore[call-arg, arg-type]
        for i, array in enumerate(self._out):
            self._buffer.set_res(i, memoryview(array))  # type: ignore[call-arg, arg-type]

    def __call__(self, *args: Any) -> Any:
        """Return the output (one) or a tuple of outputs for numeric arguments."""
        for buffer, arg in zip(self._in, args):
            if isinstance(arg, np.ndarray) and arg.ndim == 1:
                buffer[:] = arg
            else:
                buffer[:] = np.ravel(arg, order='F')
        self._trigger()
        if self._single:
            return self._out[0].copy() if self._vector[0] else self._reshaped(0)
        return tuple(out.copy() if vector else self._reshaped(i)
                     for i, (out, vector) in enumerate(zip(self._out, self._vector)))

    @property
    def failed(self) -> bool:
        """
        Tell whether the last call stopped with an error, e.g. a singular linear system.

        CasADi then stops the evaluation without raising: the outputs are those of an earlier
        call, not of this one.
        """
        return bool(self._buffer.ret())

    def _reshaped(self, i: int) -> np.ndarray:
        return self._out[i].reshape(self._shapes[i], order='F').copy()


class EquationSet:
    """
    Base of the equation sets: names, sizes and cached ``casadi.Function`` builders.

    A subclass defines :attr:`state_names`, :attr:`control_names`, :attr:`output_names`,
    :meth:`rhs` and :meth:`output_vector`, each written once against ``xp`` (numeric with numpy
    arrays, symbolic with CasADi SX), plus :meth:`altitude` and :meth:`radial_speed` for events.
    """

    #: Name of each state element, in order.
    state_names: tuple[str, ...] = ()
    #: Name of each control element, in order.
    control_names: tuple[str, ...] = ()
    #: Name of each element of :meth:`output_vector`.
    output_names: tuple[str, ...] = ()
    #: Short name used in casadi.Function names.
    name: str = 'eom'

    def __init__(self) -> None:
        self._functions: dict[str, Any] = {}

    @property
    def nx(self) -> int:
        """Return the number of states."""
        return len(self.state_names)

    @property
    def nu(self) -> int:
        """Return the number of controls."""
        return len(self.control_names)

    # -- to be provided by subclasses ----------------------------------------------------------

    def rhs(self, x: Any, u: Any) -> Any:
        """Return dx/dt for state ``x`` and control ``u`` (numeric or symbolic)."""
        raise NotImplementedError

    def output_vector(self, x: Any) -> Any:
        """Return the outputs, in :attr:`output_names` order (numeric or symbolic)."""
        raise NotImplementedError

    def altitude(self, x: Any) -> Any:
        """Return the altitude [m] above the spherical Earth (numeric or symbolic)."""
        raise NotImplementedError

    def radial_speed(self, x: Any) -> Any:
        """Return dR/dt [m/s], zero at apoapsis and periapsis (numeric or symbolic)."""
        raise NotImplementedError

    # -- derived -------------------------------------------------------------------------------

    def outputs(self, x: Any) -> dict[str, Any]:
        """Return the outputs as a mapping name -> value (numeric: floats)."""
        y = self.output_vector(_as_vector(x))
        if isinstance(y, np.ndarray):
            return {name: float(value) for name, value in zip(self.output_names, y)}
        return {name: y[i] for i, name in enumerate(self.output_names)}

    def _symbols(self) -> tuple[ca.SX, ca.SX]:
        return ca.SX.sym('x', self.nx), ca.SX.sym('u', self.nu)

    def rhs_function(self) -> ca.Function:
        """``casadi.Function`` ``<name>_rhs(x, u) -> xdot`` (SX; cached)."""
        if 'rhs' not in self._functions:
            x, u = self._symbols()
            self._functions['rhs'] = ca.Function(
                f'{self.name}_rhs', [x, u], [self.rhs(x, u)], ['x', 'u'], ['xdot'])
        return self._functions['rhs']

    def jacobian_function(self) -> ca.Function:
        """``casadi.Function`` ``<name>_jac(x, u) -> (xdot, A = dxdot/dx, B = dxdot/du)``."""
        if 'jac' not in self._functions:
            x, u = self._symbols()
            xdot = self.rhs(x, u)
            self._functions['jac'] = ca.Function(
                f'{self.name}_jac', [x, u], [xdot, ca.jacobian(xdot, x), ca.jacobian(xdot, u)],
                ['x', 'u'], ['xdot', 'A', 'B'])
        return self._functions['jac']

    def rhs_evaluator(self) -> BufferedFunction:
        """Fast numeric ``xdot = f(x, u)`` (1-D arrays) from :meth:`rhs_function` (cached)."""
        if 'rhs_buffered' not in self._functions:
            self._functions['rhs_buffered'] = BufferedFunction(self.rhs_function())
        return self._functions['rhs_buffered']

    def jacobian_evaluator(self) -> BufferedFunction:
        """Fast numeric ``(xdot, A, B) = f(x, u)`` from :meth:`jacobian_function` (cached)."""
        if 'jac_buffered' not in self._functions:
            self._functions['jac_buffered'] = BufferedFunction(self.jacobian_function())
        return self._functions['jac_buffered']

    def outputs_function(self) -> ca.Function:
        """``casadi.Function`` ``<name>_outputs(x) -> y`` in :attr:`output_names` order."""
        if 'outputs' not in self._functions:
            x, _ = self._symbols()
            self._functions['outputs'] = ca.Function(
                f'{self.name}_outputs', [x], [self.output_vector(x)], ['x'], ['y'])
        return self._functions['outputs']

    def outputs_along(self, states: np.ndarray) -> dict[str, np.ndarray]:
        """Return the outputs of each row of ``states`` (shape (n, nx)) as named arrays."""
        states = np.atleast_2d(np.asarray(states, dtype=float))
        if states.shape[1] != self.nx:
            raise ValueError(f'{self.name}: states have {states.shape[1]} columns, '
                             f'expected {self.nx} ({", ".join(self.state_names)})')
        if states.shape[0] == 0:
            return {name: np.zeros(0) for name in self.output_names}
        y = self.outputs_function().map(states.shape[0])(states.T).full()
        return {name: y[i].copy() for i, name in enumerate(self.output_names)}

    def check_state(self, x: Any) -> np.ndarray:
        """Return ``x`` as a float array of the right size, or raise ValueError naming it."""
        array = np.asarray(x, dtype=float).ravel()
        if array.size != self.nx:
            raise ValueError(f'{self.name}: state has {array.size} elements, expected {self.nx} '
                             f'({", ".join(self.state_names)})')
        if not np.all(np.isfinite(array)):
            bad = [n for n, v in zip(self.state_names, array) if not np.isfinite(v)]
            raise ValueError(f'{self.name}: state is not finite in {", ".join(bad)}')
        return array

    def check_control(self, u: Any) -> np.ndarray:
        """Return ``u`` as a float array of the right size, or raise ValueError naming it."""
        array = np.asarray(u, dtype=float).ravel()
        if array.size != self.nu:
            raise ValueError(f'{self.name}: control has {array.size} elements, expected '
                             f'{self.nu} ({", ".join(self.control_names)})')
        if not np.all(np.isfinite(array)):
            bad = [n for n, v in zip(self.control_names, array) if not np.isfinite(v)]
            raise ValueError(f'{self.name}: control is not finite in {", ".join(bad)}')
        return array


def _as_vector(x: Any) -> Any:
    """Numeric input as a float array; CasADi input unchanged."""
    if isinstance(x, (ca.SX, ca.MX, ca.DM)):
        return x
    return np.asarray(x, dtype=float).ravel()
