# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The aeroassisted plane change as one optimal-control problem (the package docstring).

The names of its states, controls, parameters and constants; :func:`plane_change_problem`
declares the :class:`~..ocp.OptimalControlProblem` of a vehicle in an atmosphere, and
:class:`PlaneChangeProblem` keeps it with the models and the coasts above the interface.
"""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
import math
from typing import Any

import casadi as ca
import numpy as np

from .config import PlaneChangeConfig
from ...ocp import BoundaryConstraint, OptimalControlProblem, PathConstraint, Variable
from ...solve import PlannerError
from ....dynamics.common import flight_condition
from ....dynamics.point_mass import point_mass_rhs, POINT_MASS_STATES, PointMassModel
from ....dynamics.propagation import altitude_crossing, propagate, PropagatorConfig
from ....earth.constants import DEG
from ....earth.frames import DEFAULT_EARTH, Earth
from ....earth.kepler import apoapsis_state, coast_to_radius, relative_state, state_to_inertial
from ....models.aero.scaled import ScaledAerodynamics
from ....models.atmosphere.scaled import ScaledAtmosphere
from ....models.interfaces import AerodynamicModel, AtmosphereModel
from ....models.vehicle import Vehicle
from ....numerics.ops import ops_for


STATE_NAMES = ('speed_m_s', 'flight_path_angle_rad', 'heading_rad', 'latitude_rad',
               'longitude_rad', 'radius_m', 'mass_kg', 'angle_of_attack_rad', 'bank_angle_rad',
               'angle_of_attack_rate_rad_s', 'bank_angle_rate_rad_s')
CONTROL_NAMES = ('angle_of_attack_acceleration_rad_s2', 'bank_angle_acceleration_rad_s2',
                 'thrust_N')
#: The point-mass equations' own state and control (C8): the first seven states, and
#: (alpha, sigma, T) = (state 7, state 8, control 2).
FLIGHT_STATES = len(POINT_MASS_STATES)
FLIGHT_CONTROL_NAMES = ('angle_of_attack_rad', 'bank_angle_rad', 'thrust_N')
PARAMETER_NAMES = ('deorbit_up_m_s', 'deorbit_east_m_s', 'deorbit_north_m_s',
                   'circularization_heading_rad')
CONSTANT_NAMES = ('delta_i_rad', 'heat_rate_limit_W_m2', 'wall_temperature_limit_K',
                  'thrust_regularization', 'entry_speed_correction_m_s',
                  'entry_flight_path_correction_rad', 'entry_heading_correction_rad',
                  'entry_latitude_correction_rad', 'apoapsis_radius_correction_m',
                  'density_scale', 'lift_scale')
#: The coast corrections (drag above the interface), in CONSTANT_NAMES order.
CORRECTION_NAMES = CONSTANT_NAMES[4:9]
#: Index of the density scale k in the constants: the planning atmosphere's density times k
#: (1 for a plan; a re-plan's estimate of the world's, :mod:`...mission.closed_loop`).
DENSITY_SCALE = CONSTANT_NAMES.index('density_scale')
#: Index of the lift scale of the planning vehicle's C_L (1 for a plan; a re-plan's estimate).
LIFT_SCALE = CONSTANT_NAMES.index('lift_scale')
#: Small speed [m/s] that keeps |Delta v| differentiable at zero.
_IMPULSE_EPS_M_S = 1e-3


@dataclasses.dataclass
class PlaneChangeProblem:
    """
    The declared plane-change problem with the models and numeric helpers built from them.

    Attributes
    ----------
    ocp
        The :class:`~.ocp.OptimalControlProblem` (the atmospheric pass).
    config
        The settings it was built from.
    constants
        Default constants (Delta i_f, limits, regularisation) of this configuration.
    model
        The point-mass model (vehicle, atmosphere, Earth) used for the pass and the checks.
    aerodynamics
        The aerodynamic model the plan flies: the trimmed vehicle
        (:class:`~aeroassist_ros.core.models.aero.trim.TrimmedAerodynamics`) unless ``config.trim``
        is false.

    """

    ocp: OptimalControlProblem
    config: PlaneChangeConfig
    vehicle: Vehicle
    atmosphere: AtmosphereModel
    heating: Any
    earth: Earth
    model: PointMassModel
    aerodynamics: AerodynamicModel
    constants: dict[str, float]
    thrust_max_N: float
    initial_mass_kg: float
    exhaust_velocity_m_s: float
    orbit_radius_m: float
    target_radius_m: float
    interface_radius_m: float
    #: Numeric functions of (x, u): heat rate [W/m^2], wall temperature [K], L/D, Mach, Kn...
    diagnostics: ca.Function

    @staticmethod
    def flight_controls(states: np.ndarray, controls: np.ndarray) -> np.ndarray:
        """(alpha, sigma, T) rows of the point-mass equations from the program's samples."""
        states, controls = np.atleast_2d(states), np.atleast_2d(controls)
        return np.column_stack([states[:, FLIGHT_STATES], states[:, FLIGHT_STATES + 1],
                                controls[:, 2]])

    def heating_radiative_limit(self, wall_temperature_limit_K: float) -> float:
        """Heat rate [W/m^2] whose wall temperature is ``wall_temperature_limit_K`` (bisection)."""
        low, high = 0.0, 1e9
        for _ in range(200):
            mid = 0.5 * (low + high)
            low, high = (mid, high) if float(self.heating.wall_temperature_K(mid)) < \
                wall_temperature_limit_K else (low, mid)
        return high

    def constants_for(self, delta_i_deg: float, **others: float) -> dict[str, float]:
        """Constants with a new Delta i_f [deg] (and optionally other constants by name)."""
        out = dict(self.constants)
        out['delta_i_rad'] = float(delta_i_deg) * DEG
        out.update(others)
        return out

    # -- numeric boundary helpers (the same closed forms as the constraints) ----------------

    def deorbit_state(self, impulse_m_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Inertial position and velocity right after the deorbit impulse (t = 0 frame)."""
        return _deorbit(np.asarray(impulse_m_s, dtype=float), self.orbit_radius_m,
                        self.earth.mu_m3_s2)

    def entry(self, impulse_m_s: np.ndarray) -> tuple[np.ndarray, float]:
        """Earth-relative point-mass state at the interface (E = 0) and the coast time [s]."""
        r, v = self.deorbit_state(impulse_m_s)
        arc = coast_to_radius(r, v, self.interface_radius_m, -1, self.earth.mu_m3_s2)
        speed, gamma, heading, lat, _, radius = relative_state(arc.position_m,
                                                               arc.velocity_m_s, self.earth)
        mass = self.initial_mass_kg * math.exp(-_norm(impulse_m_s) / self.exhaust_velocity_m_s)
        x = np.array([speed, gamma, heading, lat, 0.0, radius, mass], dtype=float)
        return x, float(arc.time_of_flight_s)

    @property
    def coast_alpha_rad(self) -> float:
        """Angle of attack held on the coasts [rad]."""
        return self.config.coast_alpha_deg * DEG

    def coast_down(self, impulse_m_s: np.ndarray, alpha_rad: float, bank_rad: float,
                   output_step_s: float = 0.0) -> Any:
        """
        Propagate from the deorbit impulse (t = 0) to the interface, atmosphere on.

        Point-mass equations with the attitude held (``alpha_rad``, ``bank_rad``) and no
        thrust, stopped by the descending interface crossing; ``output_step_s`` > 0 samples it.
        """
        r, v = self.deorbit_state(impulse_m_s)
        mass = self.initial_mass_kg * math.exp(-_norm(impulse_m_s) / self.exhaust_velocity_m_s)
        x0 = np.array([*relative_state(r, v, self.earth), mass], dtype=float)
        period = 2.0 * math.pi * math.sqrt(self.orbit_radius_m ** 3 / self.earth.mu_m3_s2)
        h_ei = self.interface_radius_m - self.earth.radius_m
        return propagate(self.model, x0, (0.0, 2.0 * period), np.array([alpha_rad, bank_rad, 0.0]),
                         events=[altitude_crossing(h_ei, -1, True, 'interface')],
                         config=_coast_config(output_step_s))

    def coast_up(self, exit_state: np.ndarray, t_start_s: float, alpha_rad: float,
                 bank_rad: float, output_step_s: float = 0.0) -> Any:
        """Propagate from the end of the pass to the next apoapsis, atmosphere on, no thrust."""
        from ....dynamics.propagation import apoapsis
        period = 2.0 * math.pi * math.sqrt(self.target_radius_m ** 3 / self.earth.mu_m3_s2)
        return propagate(self.model, exit_state, (t_start_s, t_start_s + 2.0 * period),
                         np.array([alpha_rad, bank_rad, 0.0]),
                         events=[apoapsis(terminal=True, name='apoapsis')],
                         config=_coast_config(output_step_s))

    def coast_corrections(self, solution: Any) -> dict[str, float]:
        """
        Drag above the interface: propagated minus closed-form coast, for a solved pass.

        Entry: (V, gamma, psi_v, N) at the interface crossing of :meth:`coast_down` minus the
        Kepler values; exit: the apoapsis radius of :meth:`coast_up` minus the Kepler one. The
        coasts are flown at ``coast_alpha_deg`` and zero bank (as in the re-integration).
        """
        impulse = np.asarray(solution.parameters[:3], dtype=float)
        alpha = self.coast_alpha_rad
        down = self.coast_down(impulse, alpha, 0.0)
        if down.terminated_by != 'interface':
            raise PlannerError('coast correction: the deorbit coast never reaches the interface',
                               'coast', 0)
        kepler, _ = self.entry(impulse)
        entry = down.final_state[:4] - kepler[:4]
        entry[2] = math.remainder(entry[2], 2.0 * math.pi)
        exit_state = solution.states[-1, :FLIGHT_STATES]
        up = self.coast_up(exit_state, 0.0, alpha, 0.0)
        if up.terminated_by != 'apoapsis':
            raise PlannerError('coast correction: no apoapsis after the pass', 'coast', 0)
        r_a = float(up.final_state[5])
        kepler_r_a = float(self.circularization(exit_state, 0.0)['apoapsis_radius_m'])
        return dict(zip(CORRECTION_NAMES, [*map(float, entry), r_a - kepler_r_a]))

    def circularization(self, exit_state: np.ndarray, heading_rad: float
                        ) -> dict[str, Any]:
        """Apoapsis, impulse and final orbit for an exit state and a circularization heading."""
        return _circularization(np.asarray(exit_state, dtype=float), heading_rad,
                                self.target_radius_m, self.earth)


def _coast_config(output_step_s: float) -> PropagatorConfig:
    """Tight tolerances: the pass amplifies interface errors (1 mm/s gives about 1 km)."""
    return PropagatorConfig(relative_tolerance=1e-12, absolute_tolerance=1e-9,
                            output_step_s=output_step_s)


def _norm(v: Any) -> float:
    return float(np.sqrt(np.dot(v, v)))


def _deorbit(impulse: Any, radius_m: float, mu_m3_s2: float) -> tuple[Any, Any]:
    """Position and velocity at t = 0 (x up, y east, z north) after an impulse (up, e, n)."""
    xp = ops_for(impulse)
    speed = math.sqrt(mu_m3_s2 / radius_m)
    position = xp.vec(radius_m, 0.0, 0.0)
    velocity = xp.vec(xp.component(impulse, 0), speed + xp.component(impulse, 1),
                      xp.component(impulse, 2))
    return position, velocity


def _circularization(x: Any, heading: Any, target_radius_m: float, earth: Earth
                     ) -> dict[str, Any]:
    """
    Exit conic -> apoapsis -> impulse to the circular target orbit (numeric or symbolic).

    The circular velocity after the impulse is horizontal at the apoapsis with heading
    ``heading`` from local East toward North; its orbit normal has z component
    cos(heading) cos(N_a).
    """
    xp = ops_for(x, heading)
    position, velocity = state_to_inertial(x, earth)
    r_a, v_a, radius = apoapsis_state(position, velocity, earth.mu_m3_s2)
    up = r_a / radius
    east = xp.vec(-xp.component(r_a, 1), xp.component(r_a, 0), 0.0)
    east = east / xp.norm(east)
    north = xp.cross(up, east)
    circular = math.sqrt(earth.mu_m3_s2 / target_radius_m)
    v_new = circular * (xp.cos(heading) * east + xp.sin(heading) * north)
    impulse = v_new - v_a
    latitude = xp.arcsin(xp.component(up, 2))
    return {'apoapsis_radius_m': radius, 'apoapsis_position_m': r_a,
            'apoapsis_velocity_m_s': v_a, 'impulse_m_s': impulse,
            'impulse_magnitude_m_s': xp.sqrt(xp.dot(impulse, impulse)
                                             + _IMPULSE_EPS_M_S ** 2),
            'plane_cosine': xp.cos(heading) * xp.cos(latitude), 'apoapsis_latitude_rad': latitude,
            'impulse_axes': (up, east, north)}


def _limit(value: float, fallback: float) -> float:
    return value if value > 0.0 else fallback


def plane_change_problem(config: PlaneChangeConfig, vehicle: Vehicle, atmosphere: AtmosphereModel,
                         earth: Earth = DEFAULT_EARTH, heating: Any = None,
                         objective: Callable[..., Any] | None = None) -> PlaneChangeProblem:
    """
    Declare the aeroassisted plane change (module docstring) for a vehicle and an atmosphere.

    The states are the point-mass states (V, gamma, psi_v, N, E, R, m), the attitude
    (alpha, sigma) and its rates; the controls are the attitude accelerations and the thrust
    (d2 alpha/dt2, d2 sigma/dt2, T), linear between mesh edges, so the planned alpha(t) and
    sigma(t) have continuous rates and accelerations. The inverse simulation differentiates
    them twice (the body rates, then the moments): a piecewise-linear attitude asks for a step
    of the surfaces at every mesh edge (a spike of the deflections), a continuous rate with a
    piecewise-constant acceleration still for a step of the moments.

    Parameters
    ----------
    config
        Orbits, interface, limits, bounds and regularisation.
    vehicle
        Mass properties (initial and dry mass), propulsion (Isp, T_max) and the aerodynamic
        model (C_L, C_D at zero sideslip through :func:`~..eom.common.lift_drag_coefficients`),
        trimmed with its elevator when ``config.trim`` (the surface's deflection limits).
    atmosphere
        Any :class:`~aeroassist_ros.core.models.interfaces.AtmosphereModel` that works on
        CasADi SX.
    earth
        Spherical rotating Earth.
    heating
        Object with ``heat_rate_W_m2(rho, V, M, Kn, T_inf)`` and ``wall_temperature_K(q)``;
        default the vehicle's aerodynamic model.
    objective
        Optional Mayer term ``J(x0, xf, p, t_f, c)`` replacing the propellant fraction (the
        regularisation, when its weight is non-zero, is still added).

    """
    heat = heating if heating is not None else vehicle.aerodynamics
    aero: AerodynamicModel = vehicle.aerodynamics
    if config.trim:
        from ....models.aero.trim import TrimmedAerodynamics
        aero = TrimmedAerodynamics(vehicle.aerodynamics,
                                   vehicle.control_surfaces.elevator.deflection_limits_rad)
    c = config
    prop = vehicle.propulsion
    exhaust = prop.exhaust_velocity_m_s
    t_max = _limit(c.thrust_max_N, prop.thrust_max_N)
    m_i = vehicle.mass.mass_kg
    m_dry = vehicle.mass.dry_mass_kg
    r_e = earth.radius_m
    r_orbit = r_e + c.orbit_altitude_m
    r_target = r_e + c.target_altitude
    r_ei = r_e + c.interface_altitude_m
    q_max = _limit(c.heat_rate_limit_W_cm2, vehicle.heating.heat_rate_limit_W_cm2) * 1e4
    tw_max = _limit(c.wall_temperature_limit_K, vehicle.heating.wall_temperature_limit_K)
    model = PointMassModel(prop, aero, atmosphere, earth)

    states = [
        Variable('speed_m_s', 'm/s', 500.0, 12_000.0, 1000.0, 7000.0,
                 'Earth-relative speed V'),
        Variable('flight_path_angle_rad', 'rad', -0.5, 0.5, 0.02, 0.0, 'Flight-path angle'),
        Variable('heading_rad', 'rad', -2 * math.pi, 2 * math.pi, 0.2, 0.0,
                 'Heading psi_v from East toward North'),
        Variable('latitude_rad', 'rad', -1.4, 1.4, 0.2, 0.0, 'Latitude N'),
        Variable('longitude_rad', 'rad', -100.0, 100.0, 1.0, 0.0,
                 'Longitude E relative to the interface crossing'),
        # R <= R_EI: one atmospheric pass (no skip out above the interface and back).
        Variable('radius_m', 'm', r_e + c.minimum_altitude_m, r_ei, 10_000.0,
                 r_e + 90_000.0, 'Geocentric radius R'),
        Variable('mass_kg', 'kg', m_dry, m_i, 1000.0, m_i, 'Mass m'),
        Variable('angle_of_attack_rad', 'rad', c.alpha_min_deg * DEG, c.alpha_max_deg * DEG,
                 0.3, 0.3, 'Angle of attack alpha'),
        Variable('bank_angle_rad', 'rad', c.bank_min_deg * DEG, c.bank_max_deg * DEG, 1.0, 0.0,
                 'Bank angle sigma, positive right wing down'),
    ]
    alpha_rate, bank_rate = c.alpha_rate_max_deg_s * DEG, c.bank_rate_max_deg_s * DEG
    alpha_acc = c.alpha_acceleration_max_deg_s2 * DEG
    bank_acc = c.bank_acceleration_max_deg_s2 * DEG
    states += [
        Variable('angle_of_attack_rate_rad_s', 'rad/s', -alpha_rate, alpha_rate, alpha_rate,
                 0.0, 'Rate of the angle of attack d alpha / dt'),
        Variable('bank_angle_rate_rad_s', 'rad/s', -bank_rate, bank_rate, bank_rate, 0.0,
                 'Rate of the bank angle d sigma / dt'),
    ]
    controls = [
        Variable('angle_of_attack_acceleration_rad_s2', 'rad/s^2', -alpha_acc, alpha_acc,
                 alpha_acc, 0.0, 'd2 alpha / dt2'),
        Variable('bank_angle_acceleration_rad_s2', 'rad/s^2', -bank_acc, bank_acc, bank_acc,
                 0.0, 'd2 sigma / dt2'),
        Variable('thrust_N', 'N', 0.0, t_max, t_max, 0.0, 'Thrust T along body x'),
    ]
    dv = c.impulse_max_m_s
    parameters = [
        Variable('deorbit_up_m_s', 'm/s', -dv, dv, 10.0, 0.0, 'Deorbit impulse, radial'),
        Variable('deorbit_east_m_s', 'm/s', -dv, dv, 10.0, 0.0, 'Deorbit impulse, along track'),
        Variable('deorbit_north_m_s', 'm/s', -dv, dv, 10.0, 0.0, 'Deorbit impulse, normal'),
        Variable('circularization_heading_rad', 'rad', -0.5 * math.pi, 0.5 * math.pi, 0.2, 0.0,
                 'Heading of the circular velocity after the second impulse'),
    ]
    constants = {'delta_i_rad': c.delta_i_deg * DEG, 'heat_rate_limit_W_m2': q_max,
                 'wall_temperature_limit_K': tw_max,
                 'thrust_regularization': c.thrust_regularization,
                 **dict.fromkeys(CORRECTION_NAMES, 0.0), 'density_scale': 1.0,
                 'lift_scale': 1.0}
    margin = 1.0 - c.heating_margin

    def scaled(k: Any) -> AtmosphereModel:
        return ScaledAtmosphere(atmosphere, k[DENSITY_SCALE])

    def heat_rate(x: Any, k: Any) -> Any:
        cond = flight_condition(scaled(k), aero, x[5] - r_e, x[0])
        return heat.heat_rate_W_m2(cond.density_kg_m3, x[0], cond.mach, cond.knudsen,
                                   cond.temperature_K)

    def dynamics(x: Any, u: Any, p: Any, k: Any) -> Any:
        flight = ca.vertcat(x[FLIGHT_STATES], x[FLIGHT_STATES + 1], u[2])
        lifted = ScaledAerodynamics(aero, k[LIFT_SCALE])
        return ca.vertcat(point_mass_rhs(x[:FLIGHT_STATES], flight, prop, lifted, scaled(k),
                                         earth), x[FLIGHT_STATES + 2], x[FLIGHT_STATES + 3],
                          u[0], u[1])

    def entry_residual(x0: Any, p: Any) -> Any:
        r, v = _deorbit(p[0:3], r_orbit, earth.mu_m3_s2)
        arc = coast_to_radius(r, v, r_ei, -1, earth.mu_m3_s2)
        speed, gamma, heading, lat, _, _ = relative_state(arc.position_m, arc.velocity_m_s, earth)
        return speed, gamma, heading, lat

    def deorbit_mass(p: Any) -> Any:
        return m_i * ca.exp(-ca.sqrt(ca.sumsqr(p[0:3]) + _IMPULSE_EPS_M_S ** 2) / exhaust)

    final_mass, exit_boundary = exit_conditions(3, r_target, earth, exhaust, m_dry)

    entry_scales = (('speed', 0, 1.0, 'm/s'), ('flight_path_angle', 1, 1e-4, 'rad'),
                    ('heading', 2, 1e-4, 'rad'), ('latitude', 3, 1e-4, 'rad'))
    boundary = [
        BoundaryConstraint(f'entry_{name}', (lambda i: lambda x0, xf, p, tf, k:
                                             x0[i] - entry_residual(x0, p)[i] - k[4 + i])(index),
                           scale=scale, unit=unit)
        for name, index, scale, unit in entry_scales]
    boundary += [
        BoundaryConstraint('entry_mass', lambda x0, xf, p, tf, k: x0[6] - deorbit_mass(p),
                           scale=1.0, unit='kg'),
        *exit_boundary,
    ]
    path = [
        PathConstraint('heat_rate_W_m2',
                       lambda x, u, p, k: heat_rate(x, k) / k[1] - margin, upper=0.0,
                       scale=1e-2, unit='1'),
        PathConstraint('wall_temperature_K',
                       lambda x, u, p, k: heat.wall_temperature_K(heat_rate(x, k)) / k[2]
                       - margin, upper=0.0, scale=1e-2, unit='1'),
    ]

    def propellant_fraction(x0: Any, xf: Any, p: Any, tf: Any, k: Any) -> Any:
        return 1.0 - final_mass(xf, p) / m_i

    def regularization(x: Any, u: Any, p: Any, k: Any) -> Any:
        return k[3] * u[2] * u[2] / (t_max * exhaust * m_i)

    ocp = OptimalControlProblem(
        name='aeroassisted_plane_change', states=states, controls=controls,
        parameters=parameters, dynamics=dynamics,
        final_time=Variable('phase_duration_s', 's', c.phase_duration_min_s,
                            c.phase_duration_max_s, 1000.0),
        constants=constants,
        initial_state={'radius_m': r_ei, 'longitude_rad': 0.0},
        final_state={'radius_m': r_ei, 'flight_path_angle_rad': (0.0, None)},
        path_constraints=path, boundary_constraints=boundary,
        mayer=objective or propellant_fraction, lagrange=regularization,
        objective_scale=1e-2)

    x_sym, u_sym = ca.SX.sym('x', 7), ca.SX.sym('u', 3)  # C8 state and (alpha, sigma, T)
    cond = flight_condition(atmosphere, aero, x_sym[5] - r_e, x_sym[0])
    q_sym = heat.heat_rate_W_m2(cond.density_kg_m3, x_sym[0], cond.mach, cond.knudsen,
                                cond.temperature_K)
    diagnostics = ca.Function(
        'plane_change_diagnostics', [x_sym, u_sym],
        [q_sym, heat.wall_temperature_K(q_sym), cond.mach, cond.knudsen, cond.temperature_K,
         cond.dynamic_pressure_Pa],
        ['x', 'u'], ['heat_rate_W_m2', 'wall_temperature_K', 'mach', 'knudsen',
                     'temperature_K', 'dynamic_pressure_Pa'])
    return PlaneChangeProblem(
        ocp=ocp, config=config, vehicle=vehicle, atmosphere=atmosphere, heating=heat,
        earth=earth, model=model, aerodynamics=aero, constants=constants, thrust_max_N=t_max,
        initial_mass_kg=m_i,
        exhaust_velocity_m_s=exhaust, orbit_radius_m=r_orbit, target_radius_m=r_target,
        interface_radius_m=r_ei, diagnostics=diagnostics)


def exit_conditions(heading_index: int, target_radius_m: float, earth: Earth,
                    exhaust_velocity_m_s: float, dry_mass_kg: float
                    ) -> tuple[Callable[[Any, Any], Any], list[BoundaryConstraint]]:
    """
    Return the final mass ``m(x_f, p)`` and the exit boundary constraints of a pass.

    The exit state ``x_f`` (V, gamma, psi_v, N, E, R, m) coasts to its apoapsis, where the
    impulse into the circular target orbit (heading ``p[heading_index]`` of the static
    parameters ``p``) costs ``m = m_f exp(-|Delta v| / c)``. The constraints: that apoapsis
    on the target radius (plus the coast correction, constant 8), the final mass above
    ``dry_mass_kg``, the target inclination (cos Delta i_f, constant 0). Shared by the plan
    (heading ``p[3]``) and the re-plan (``p[0]``), numeric or symbolic.
    """
    def circularization(xf: Any, p: Any) -> dict[str, Any]:
        return _circularization(xf, p[heading_index], target_radius_m, earth)

    def final_mass(xf: Any, p: Any) -> Any:
        return xf[6] * ca.exp(-circularization(xf, p)['impulse_magnitude_m_s']
                              / exhaust_velocity_m_s)

    constraints = [
        BoundaryConstraint(
            'exit_apoapsis_radius',
            lambda x0, xf, p, tf, k: circularization(xf, p)['apoapsis_radius_m'] + k[8]
            - target_radius_m, scale=100.0, unit='m'),
        BoundaryConstraint('final_mass',
                           lambda x0, xf, p, tf, k: final_mass(xf, p) - dry_mass_kg,
                           lower=0.0, upper=math.inf, scale=10.0, unit='kg'),
        BoundaryConstraint(
            'target_inclination',
            lambda x0, xf, p, tf, k: circularization(xf, p)['plane_cosine'] - ca.cos(k[0]),
            scale=1e-4, unit='1'),
    ]
    return final_mass, constraints


def aero_forces(problem: PlaneChangeProblem, x: Any, alpha: Any) -> tuple[Any, Any]:
    """Lift and drag [N] at state ``x`` and angle of attack ``alpha``, the planned vehicle."""
    from ....dynamics.common import aerodynamic_coefficients, lift_drag_coefficients
    aero = problem.aerodynamics
    cond = flight_condition(problem.atmosphere, aero, x[5] - problem.earth.radius_m, x[0])
    c_l, c_d = lift_drag_coefficients(aerodynamic_coefficients(aero, cond, alpha, 0.0), alpha)
    qs = cond.dynamic_pressure_Pa * aero.reference_area_m2
    return qs * c_l, qs * c_d
