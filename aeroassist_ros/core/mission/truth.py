# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The truth model: the world the vehicle flies when it is not the model it was planned in.

A scenario's ``truth`` section (:class:`TruthModel`) perturbs what the 6-DOF integration flies
(the dynamics node in the graph, :class:`~aeroassist_ros.core.inverse.run.StepIntegrator` in the
core) and nothing else: the planner and the inverse simulation keep the scenario's own vehicle
and atmosphere (their model of the world), and see the truth only through the measured state.
Every key defaults to "no error", and a nominal truth builds exactly the planning model, so a
scenario without ``truth`` flies bit-identically to before.

What can differ (each a key of :class:`TruthModel`):

- the density: a constant factor (``density_scale``) and a seeded altitude-correlated
  perturbation (``density_perturbation``,
  :class:`~aeroassist_ros.core.models.atmosphere.perturbed.PerturbedAtmosphere`);
- the aerodynamics: lift and drag coefficient factors (``lift_scale``, ``drag_scale``,
  :class:`~aeroassist_ros.core.models.aero.scaled.ScaledAerodynamics`);
- the propulsion: a specific-impulse factor (``specific_impulse_scale``: the same commanded
  thrust burns more or less propellant) and a thrust misalignment (``thrust_misalignment``,
  :class:`ThrustMisalignment`: the engine's thrust direction in the body turned by small pitch
  and yaw angles, its line still through the c.g.);
- the initial state the 6-DOF starts from (``initial_state_errors``: altitude, speed,
  flight-path angle and heading errors, the aerodynamic angles and the bank kept) and its mass
  (``mass_error_kg``).

The errors are applied at the start of the simulated window: the initial state of an inverse
scenario, the first state of the inverse-simulated pass of an optimal one.
"""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
import math
from typing import Any

import numpy as np

from ..config.params import Config, param
from ..dynamics.rigid_body import rigid_body_state_from_flight, RigidBodyModel
from ..models.aero.scaled import ScaledAerodynamics
from ..models.atmosphere.perturbed import PerturbedAtmosphere
from ..models.atmosphere.scaled import ScaledAtmosphere
from ..models.interfaces import AerodynamicModel, AtmosphereModel
from ..models.vehicle import Vehicle

__all__ = ['DensityPerturbation', 'InitialStateErrors', 'ThrustMisalignment', 'TruthModel',
           'build_truth_model', 'thrust_direction_B', 'truth_atmosphere', 'truth_initial_state',
           'world_of']


@dataclasses.dataclass(frozen=True)
class DensityPerturbation(Config):
    """Seeded altitude-correlated density perturbation of the truth (``exp(sigma g(h))``)."""

    KIND = 'density perturbation'

    sigma: float = param(0.0, unit='1', minimum=0.0, maximum=1.0,
                         description='Log-density 1-sigma (about the relative density '
                                     'dispersion); 0 = no perturbation')
    correlation_length_m: float = param(
        10_000.0, unit='m', minimum=100.0, maximum=1e6,
        description='Altitude correlation length of the perturbation (squared-exponential '
                    'covariance)')
    modes: int = param(64, unit='1', minimum=1, maximum=4096,
                       description='Number of random Fourier modes of the draw')
    seed: int = param(0, unit='1', minimum=0, maximum=2 ** 63 - 1,
                      description='Seed of the draw (same seed, same density profile)')


@dataclasses.dataclass(frozen=True)
class InitialStateErrors(Config):
    """Errors of the state the 6-DOF starts from (aerodynamic angles and bank kept)."""

    KIND = 'initial state errors'

    altitude_m: float = param(0.0, unit='m', minimum=-50_000.0, maximum=50_000.0,
                              description='Altitude error (radial displacement)')
    speed_m_s: float = param(0.0, unit='m/s', minimum=-1000.0, maximum=1000.0,
                             description='Earth-relative speed error')
    flight_path_angle_deg: float = param(0.0, unit='deg', minimum=-10.0, maximum=10.0,
                                         description='Flight-path angle error')
    heading_deg: float = param(0.0, unit='deg', minimum=-10.0, maximum=10.0,
                               description='Heading error (from East toward North)')

    @property
    def nonzero(self) -> bool:
        """Tell whether any error is non-zero."""
        return any(getattr(self, f.name) != 0.0 for f in dataclasses.fields(self))


@dataclasses.dataclass(frozen=True)
class ThrustMisalignment(Config):
    """
    The engine's thrust direction in the body, turned from body x by two small angles.

    The direction flown is ``d_B = R_z(yaw) R_y(pitch) (1, 0, 0) = (cos(pitch) cos(yaw),
    cos(pitch) sin(yaw), -sin(pitch))`` in body FRD axes (:func:`thrust_direction_B`;
    ``R_y``, ``R_z`` the right-handed rotations about body y and z): a positive pitch tilts the
    thrust toward -z_B (up, as a nose-up pitch turns body x), a positive yaw toward +y_B
    (right). The thrust magnitude is the commanded one: its axial part is
    ``T cos(pitch) cos(yaw)``, the rest is across body x.

    The misaligned line of thrust still passes through the c.g.: the misalignment is an
    angular error of the engine about the c.g. and adds no moment: at the same state and
    controls the rotational equations are the nominal world's, bit for bit, and only the
    force differs. The vehicle file declares no nozzle station, and the moment of a
    thrust line offset from the c.g. (``T`` times the offset; for a nozzle 3 m behind the c.g.,
    0.2 deg of misalignment at 89 kN gives about 0.9 kN m) would be another error, not this
    one. The impulses of the exit guidance (the circularization after the pass) are not
    misaligned: they are not flown by the 6-DOF.
    """

    KIND = 'thrust misalignment'

    pitch_deg: float = param(0.0, unit='deg', minimum=-10.0, maximum=10.0,
                             description='Rotation of the thrust direction about body y '
                                         '(positive: toward -z_B, up)')
    yaw_deg: float = param(0.0, unit='deg', minimum=-10.0, maximum=10.0,
                           description='Rotation of the thrust direction about body z, after '
                                       'the pitch (positive: toward +y_B, right)')

    @property
    def nonzero(self) -> bool:
        """Tell whether either angle is non-zero."""
        return self.pitch_deg != 0.0 or self.yaw_deg != 0.0


def thrust_direction_B(misalignment: ThrustMisalignment) -> tuple[float, float, float]:
    """
    Return the unit thrust direction in body FRD axes of a misalignment [1].

    ``R_z(yaw) R_y(pitch) (1, 0, 0)`` (:class:`ThrustMisalignment`); ``(1.0, 0.0, -0.0)`` for
    zero angles, which :func:`build_truth_model` never passes on (a truth without misalignment
    keeps the thrust ``(T, 0, 0)`` as the planning model has it).
    """
    pitch, yaw = math.radians(misalignment.pitch_deg), math.radians(misalignment.yaw_deg)
    return (math.cos(yaw) * math.cos(pitch), math.sin(yaw) * math.cos(pitch), -math.sin(pitch))


@dataclasses.dataclass(frozen=True)
class TruthModel(Config):
    """
    How the world the 6-DOF flies differs from the planning model (scenario key ``truth``).

    Applied on top of the scenario's vehicle and atmosphere (module docstring); every default
    is "no error".
    """

    KIND = 'truth model'

    density_scale: float = param(
        1.0, unit='1', minimum=1e-3, maximum=1e3,
        description='Factor on the truth density at every altitude (1.15 = 15 % denser than '
                    'the planning atmosphere)')
    density_perturbation: DensityPerturbation = dataclasses.field(
        default_factory=DensityPerturbation)
    lift_scale: float = param(1.0, unit='1', minimum=0.1, maximum=10.0,
                              description='Factor on the truth lift coefficient C_L')
    drag_scale: float = param(1.0, unit='1', minimum=0.1, maximum=10.0,
                              description='Factor on the truth drag coefficient C_D')
    specific_impulse_scale: float = param(
        1.0, unit='1', minimum=0.1, maximum=10.0,
        description='Factor on the truth specific impulse (propellant burnt per unit thrust)')
    thrust_misalignment: ThrustMisalignment = dataclasses.field(
        default_factory=ThrustMisalignment)
    mass_error_kg: float = param(
        0.0, unit='kg', minimum=-1e5, maximum=1e5,
        description='Truth mass minus the model mass at the start of the simulated window')
    initial_state_errors: InitialStateErrors = dataclasses.field(
        default_factory=InitialStateErrors)

    @property
    def nominal(self) -> bool:
        """Tell whether the truth is the planning model (no key differs from its default)."""
        return self == TruthModel()


def truth_atmosphere(truth: TruthModel, atmosphere: AtmosphereModel) -> AtmosphereModel:
    """Return the truth atmosphere: ``atmosphere`` scaled and perturbed as ``truth`` says."""
    out = atmosphere
    if truth.density_scale != 1.0:
        out = ScaledAtmosphere(out, truth.density_scale)
    perturbation = truth.density_perturbation
    if perturbation.sigma > 0.0:
        out = PerturbedAtmosphere(out, perturbation.sigma, perturbation.correlation_length_m,
                                  perturbation.seed, perturbation.modes)
    return out


def build_truth_model(truth: TruthModel, vehicle: Vehicle, atmosphere: AtmosphereModel,
                      planning_model: RigidBodyModel | None = None) -> RigidBodyModel:
    """
    Return the truth's rigid-body equations (paper Eqs. C1-C7): ``vehicle`` in ``atmosphere``.

    With a nominal ``truth`` the result is ``planning_model`` itself when given (the same
    object: nothing is rebuilt or recompiled), else the planning model built afresh. A thrust
    misalignment sets the model's ``thrust_direction_B`` (:func:`thrust_direction_B`); without
    one it stays None (thrust along body x, as in the planning model).
    """
    if truth.nominal and planning_model is not None:
        return planning_model
    aerodynamics: AerodynamicModel = vehicle.aerodynamics
    if truth.lift_scale != 1.0 or truth.drag_scale != 1.0:
        aerodynamics = ScaledAerodynamics(aerodynamics, truth.lift_scale, truth.drag_scale)
    propulsion = vehicle.propulsion
    if truth.specific_impulse_scale != 1.0:
        propulsion = dataclasses.replace(
            propulsion, specific_impulse_s=propulsion.specific_impulse_s
            * truth.specific_impulse_scale)
    direction = (thrust_direction_B(truth.thrust_misalignment)
                 if truth.thrust_misalignment.nonzero else None)
    return RigidBodyModel(vehicle.mass, propulsion, aerodynamics,
                          truth_atmosphere(truth, atmosphere), thrust_direction_B=direction)


def truth_initial_state(truth: TruthModel, x0: np.ndarray, model: RigidBodyModel) -> np.ndarray:
    """
    Return the state the truth starts from: ``x0`` (14 rigid-body states) with the initial errors.

    Altitude, speed, flight-path angle and heading are moved by
    ``truth.initial_state_errors`` with latitude, longitude, the aerodynamic angles (alpha,
    beta), the bank angle and the inertial body rates kept; ``mass_error_kg`` is added to the
    mass. Without errors ``x0`` is returned unchanged (the same values, bit for bit).
    """
    errors = truth.initial_state_errors
    x = np.array(x0, dtype=float)
    if errors.nonzero:
        out = model.outputs_along(x[None, :])
        value = {name: float(out[name][0]) for name in (
            'altitude', 'latitude', 'longitude', 'speed', 'flight_path_angle', 'heading',
            'angle_of_attack', 'sideslip', 'bank_angle')}
        x = rigid_body_state_from_flight(
            value['altitude'] + errors.altitude_m, value['latitude'], value['longitude'],
            value['speed'] + errors.speed_m_s,
            value['flight_path_angle'] + math.radians(errors.flight_path_angle_deg),
            value['heading'] + math.radians(errors.heading_deg),
            value['angle_of_attack'], value['sideslip'], value['bank_angle'], float(x[13]),
            body_rates_rad_s=x[10:13], earth=model.earth)
    if truth.mass_error_kg != 0.0:
        x[13] += truth.mass_error_kg
    return x


def world_of(scenario: Any, planning_model: RigidBodyModel
             ) -> tuple[RigidBodyModel, Callable[[np.ndarray], np.ndarray] | None]:
    """
    Return what a scenario's 6-DOF flies: (truth model, initial-state map or None).

    The two arguments of :func:`~aeroassist_ros.core.inverse.run.run_inverse` that make the
    world differ from ``planning_model`` (the scenario's vehicle in ``scenario.atmosphere``);
    for a nominal ``truth`` they are ``(planning_model, None)``. The graph's dynamics node
    builds its model with the same call, so both fly the same world.
    """
    truth: TruthModel = scenario.config.truth
    model = build_truth_model(truth, scenario.vehicle, scenario.atmosphere, planning_model)
    if truth.initial_state_errors.nonzero or truth.mass_error_kg != 0.0:
        return model, lambda x0: truth_initial_state(truth, x0, model)
    return model, None
