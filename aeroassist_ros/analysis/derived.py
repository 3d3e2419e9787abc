# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Physics recomputed from recorded states: free-stream temperature, L/D and (L/D)max.

Arrays in, arrays out (SI); :class:`~.run_data.RunData` chooses between a recorded history and
these and wraps the result as a :class:`~.series.Series`. The models are the core's: the
run's atmosphere (:attr:`~.run_data.RunData.atmosphere`), the aerodynamic model of the run's
vehicle, and for the force balance the rigid-body loads and state layout of
:mod:`aeroassist_ros.core.dynamics.rigid_body`. The heating of a state is the
core's too (:func:`aeroassist_ros.core.dynamics.outputs.heating_along`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .series import AnalysisError
from ..core.dynamics.rigid_body import rigid_body_loads, RIGID_BODY_STATES
from ..core.earth.attitude import dcm_from_quaternion
from ..core.earth.frames import DEFAULT_EARTH, Earth
from ..core.models.aero import TransitionAerodynamics
from ..core.models.interfaces import AtmosphereModel, ControlDeflections

__all__ = ['freestream_temperature_K', 'lift_to_drag_from_motion', 'max_lift_to_drag_along',
           'model_lift_to_drag']

#: Columns of the rigid-body state (position, velocity, attitude quaternion, mass).
_R_BE_E = [RIGID_BODY_STATES.index(n) for n in ('r_x_E', 'r_y_E', 'r_z_E')]
_V_BE_E = [RIGID_BODY_STATES.index(n) for n in ('v_x_E', 'v_y_E', 'v_z_E')]
_Q_BE = [RIGID_BODY_STATES.index(n) for n in ('q0_BE', 'q1_BE', 'q2_BE', 'q3_BE')]
_MASS = RIGID_BODY_STATES.index('mass')


def freestream_temperature_K(atmosphere: AtmosphereModel, altitude_m: Any) -> np.ndarray:
    """Free-stream temperature [K] at geometric altitudes ``altitude_m`` [m]."""
    return np.asarray(atmosphere.properties(altitude_m).temperature_K, dtype=float)


def model_lift_to_drag(aerodynamics: TransitionAerodynamics, alpha_rad: Any, mach: Any,
                       knudsen: Any, temperature_K: Any, beta_rad: Any,
                       deflections: ControlDeflections = ControlDeflections()) -> np.ndarray:
    """
    L/D of the aerodynamic model along a path (Mach held at 1 or more, the model's range).

    Angles of attack and sideslip [rad], free-stream Mach, Knudsen and temperature [K], and
    the control deflections [rad] (scalars or arrays of the path's length).
    """
    return np.asarray(aerodynamics.lift_to_drag(alpha_rad, np.maximum(mach, 1.0), knudsen,
                                                temperature_K, beta_rad, deflections),
                      dtype=float)


def max_lift_to_drag_along(aerodynamics: TransitionAerodynamics, t_s: np.ndarray,
                           mach: np.ndarray, knudsen: np.ndarray, temperature_K: np.ndarray,
                           samples: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """
    (L/D)max and the angle of attack where it occurs [rad] at each time of ``t_s`` [s].

    The model is evaluated at ``samples`` evenly spaced samples (Mach held at 1 or more) and
    interpolated linearly: both vary slowly (the paper notes they hardly change in the
    synergistic phase).

    Raises
    ------
    AnalysisError
        No samples.

    """
    n = len(t_s)
    if n == 0:
        raise AnalysisError('(L/D)max: no samples')
    index = np.unique(np.linspace(0, n - 1, min(samples, n)).round().astype(int))
    value, alpha = aerodynamics.max_lift_to_drag(np.maximum(mach[index], 1.0), knudsen[index],
                                                 temperature_K[index])
    tk = t_s[index]
    return (np.interp(t_s, tk, np.asarray(value, dtype=float)),
            np.interp(t_s, tk, np.asarray(alpha, dtype=float)))


def lift_to_drag_from_motion(t_s: np.ndarray, states: np.ndarray, thrust_N: np.ndarray | None,
                             impulse_excess_N_s: np.ndarray | None = None,
                             earth: Earth = DEFAULT_EARTH) -> tuple[np.ndarray, np.ndarray]:
    """
    L/D from the recorded motion: the specific force minus gravity and thrust.

    Over each step [t_k, t_k+1] the mean ECEF acceleration (v_k+1 - v_k) / dt minus the
    acceleration the rigid-body equations give without aerodynamic force
    (:func:`~aeroassist_ros.core.dynamics.rigid_body.rigid_body_loads` in vacuum: gravity,
    Coriolis and centrifugal terms and the thrust along body x, at the step's midpoint state) is
    the aerodynamic specific force f_a. Drag is -f_a along the Earth-relative (air-relative)
    velocity, lift its component along the projection of -z_B normal to the velocity (Stevens &
    Lewis, wind axes).

    Parameters
    ----------
    t_s
        Times of the states [s], shape (n,), n >= 2.
    states
        Rigid-body states (:data:`~aeroassist_ros.core.dynamics.rigid_body.RIGID_BODY_STATES`),
        shape (n, 14).
    thrust_N
        Thrust held over each step [N] (at least n - 1 values), None for none.
    impulse_excess_N_s
        The pulse impulse excess of on-off thrust at each step [N s] (its change over a step
        is added to the step's thrust), None for none.
    earth
        Earth model.

    Returns
    -------
    tuple
        Step midpoints [s] and L/D there, shape (n - 1,).

    Raises
    ------
    AnalysisError
        Fewer than two states.

    """
    steps = states.shape[0] - 1
    if steps < 1:
        raise AnalysisError('L/D from forces needs two states')
    dt = np.diff(t_s)[:, None]
    thrust = np.asarray(thrust_N, dtype=float)[:steps] if thrust_N is not None else \
        np.zeros(steps)
    if impulse_excess_N_s is not None:
        excess = np.asarray(impulse_excess_N_s, dtype=float)
        extra = np.diff(excess)[:steps] / dt[:len(np.diff(excess)), 0] if excess.size > 1 \
            else np.zeros(0)
        thrust = thrust + np.pad(extra, (0, steps - extra.size))
    r_BE_E, v_BE_E = states[:, _R_BE_E], states[:, _V_BE_E]
    r_mid = 0.5 * (r_BE_E[1:] + r_BE_E[:-1])
    v_mid = 0.5 * (v_BE_E[1:] + v_BE_E[:-1])
    accel = (v_BE_E[1:] - v_BE_E[:-1]) / dt
    mass = 0.5 * (states[1:, _MASS] + states[:-1, _MASS])
    dcm = np.stack([np.asarray(dcm_from_quaternion(q), dtype=float) for q in states[:, _Q_BE]])
    dcm_mid = 0.5 * (dcm[:-1] + dcm[1:])
    no_aero = np.stack([
        rigid_body_loads(r_mid[k], v_mid[k], dcm_mid[k], mass[k],
                         np.array([thrust[k], 0.0, 0.0, 0.0]), earth=earth)[0]
        for k in range(steps)]).reshape(steps, 3)
    aero = accel - no_aero
    v_hat = v_mid / np.linalg.norm(v_mid, axis=1)[:, None]
    drag = -np.sum(aero * v_hat, axis=1)
    body_z = dcm_mid[:, 2, :]
    lift_dir = -(body_z - np.sum(body_z * v_hat, axis=1)[:, None] * v_hat)
    lift_dir /= np.linalg.norm(lift_dir, axis=1)[:, None]
    lift = np.sum(aero * lift_dir, axis=1)
    with np.errstate(divide='ignore', invalid='ignore'):
        ratio = lift / drag
    return 0.5 * (t_s[1:] + t_s[:-1]), ratio
