# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Declaration of an inverse problem: outputs with their time laws, free controls, cost, settings.

An inverse problem is declared, not coded (paper, Appendix B): a scenario file lists the desired
outputs y_DES(t) with their laws (:mod:`aeroassist_ros.core.inverse.laws`), the free controls and,
when
the problem is redundant (more free controls than outputs), the cost J(x, u) minimised at each
step. Angles are given in degrees at this edge (``initial_deg``); everything is converted to SI
when the problem is built.

Outputs (what each means and its relative degree with respect to the controls):

========================  ========  =================================================  =====
name                      unit      definition                                         r
========================  ========  =================================================  =====
``speed``                 m/s       Earth-relative speed V                             1
``altitude``              m         h = R - R_E                                        2
``latitude``              deg       geocentric latitude N                              2
``inclination_change``    deg       Delta i: inclination of the inertial orbit plane   1
``angle_of_attack``       deg       alpha                                              0 (*)
``sideslip``              deg       beta                                               0 (*)
``bank_angle``            deg       sigma (right wing down positive)                   0 (*)
``roll_rate_law``         rad/s     p = -chi_0 chi - chi_1 beta (paper eq. 2, see below)  (**)
========================  ========  =================================================  =====

(*) at the c.g. level these are pseudo-controls; the attitude level realises them with the
surfaces (relative degree 2 in the deflections). (**) imposed at the attitude level; chi_0 is
the paper's 2 sqrt(chi_1 (g/V - V/R)) evaluated at the initial condition.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from .laws import TimeLaw
from ..config.params import Config, ConfigError, param

__all__ = ['AngleLaw', 'AttitudeGains', 'ControlSelection', 'CostConfig', 'InitialCondition',
           'InverseConfig', 'InverseOutputs', 'LengthLaw', 'OUTPUT_UNITS', 'RollRateLaw',
           'SpeedLaw']

_LAW_NAMES = ('none', 'constant', 'blend', 'sine_cubed', 'profile')


def _law_class(name: str, suffix: str, unit: str, to_si: float, bandwidth: float) -> type:
    """Build the declared law section of one output kind (fields carry the unit suffix)."""
    def time_law(self: Any) -> TimeLaw | None:
        if self.law in ('none', 'profile'):
            return None
        return TimeLaw(law=self.law, initial=getattr(self, f'initial_{suffix}') * to_si,
                       final=getattr(self, f'final_{suffix}') * to_si,
                       amplitude=getattr(self, f'amplitude_{suffix}') * to_si,
                       period_s=self.period_s, start_s=self.start_s)

    fields = [
        ('law', str, param('none', unit='', choices=_LAW_NAMES,
                           description=('Time law of the output (none: not an output; '
                                        'profile: samples given at run time, e.g. by the '
                                        'planner)'))),
        (f'initial_{suffix}', float, param(0.0, unit=unit, description='Initial value y_i')),
        (f'final_{suffix}', float, param(0.0, unit=unit, description='Final value of a blend')),
        (f'amplitude_{suffix}', float,
         param(0.0, unit=unit, description='Amplitude of a sine_cubed law')),
        ('period_s', float, param(1.0, unit='s', minimum=1e-6, description='Duration t*')),
        ('start_s', float, param(0.0, unit='s', description='Start time of the law')),
        ('bandwidth_rad_s', float, param(
            bandwidth, unit='rad/s', minimum=0.0, maximum=100.0,
            description='Natural frequency of the imposed tracking-error dynamics')),
        ('damping', float, param(1.0, unit='1', minimum=0.1, maximum=10.0,
                                 description='Damping ratio of the tracking-error dynamics')),
    ]
    namespace = {'time_law': time_law, '__doc__': f'Time law of an output in {unit}.',
                 'enabled': property(lambda self: self.law != 'none')}
    return dataclasses.make_dataclass(name, fields, bases=(Config,), frozen=True,
                                      namespace=namespace)


SpeedLaw = _law_class('SpeedLaw', 'm_s', 'm/s', 1.0, 0.2)
LengthLaw = _law_class('LengthLaw', 'm', 'm', 1.0, 0.2)
AngleLaw = _law_class('AngleLaw', 'deg', 'deg', math.pi / 180.0, 0.2)

#: Output name -> unit of its configured values.
OUTPUT_UNITS = {'speed': 'm/s', 'altitude': 'm', 'latitude': 'deg',
                'inclination_change': 'deg', 'angle_of_attack': 'deg', 'sideslip': 'deg',
                'bank_angle': 'deg', 'roll_rate_law': 'rad/s'}


@dataclasses.dataclass(frozen=True)
class RollRateLaw(Config):
    """
    The paper's roll-rate condition (case 2, eq. 2), p_DES = -chi_0 chi - chi_1 beta here.

    chi_0 = 2 sqrt(chi_1 (g/V - V/R)) makes the roll/sideslip loop critically damped only when
    a positive roll makes the sideslip grow at (g/V - V/R) chi and the law opposes it; with the
    standard sideslip sign (Stevens & Lewis: positive when the wind comes from the right, which
    is what a right-wing-down roll produces) that is p = -chi_0 chi - chi_1 beta. The paper's
    printed +chi_1 beta corresponds to the opposite sideslip sign; with ours it would be an
    unstable law (sideslip time constant -sin(alpha)/chi_1).
    """

    enabled: bool = param(False, unit='', description='Impose the roll-rate law')
    chi1_1_s: float = param(30.0, unit='1/s', minimum=0.0,
                            description='Gain chi_1 on the sideslip (artificial dihedral)')


@dataclasses.dataclass(frozen=True)
class InverseOutputs(Config):
    """The desired outputs; an output whose law is ``none`` is not imposed."""

    speed: SpeedLaw = dataclasses.field(default_factory=SpeedLaw)  # type: ignore[valid-type]
    altitude: LengthLaw = dataclasses.field(default_factory=LengthLaw)  # type: ignore
    latitude: AngleLaw = dataclasses.field(default_factory=AngleLaw)  # type: ignore
    inclination_change: AngleLaw = dataclasses.field(default_factory=AngleLaw)  # type: ignore
    angle_of_attack: AngleLaw = dataclasses.field(default_factory=AngleLaw)  # type: ignore
    sideslip: AngleLaw = dataclasses.field(default_factory=AngleLaw)  # type: ignore
    bank_angle: AngleLaw = dataclasses.field(default_factory=AngleLaw)  # type: ignore
    roll_rate_law: RollRateLaw = dataclasses.field(default_factory=RollRateLaw)

    def active(self) -> list[str]:
        """Names of the imposed outputs, in declaration order."""
        names = [f.name for f in dataclasses.fields(self) if f.name != 'roll_rate_law'
                 and getattr(self, f.name).enabled]
        return names + (['roll_rate_law'] if self.roll_rate_law.enabled else [])


@dataclasses.dataclass(frozen=True)
class ControlSelection(Config):
    """Which controls are free (the others are held at zero deflection)."""

    thrust_mode: str = param('continuous', unit='', choices=('continuous', 'pulses'),
                             description='Thrust as a level delta_T or on-off pulses at nu_T')
    elevator: bool = param(True, unit='', description='Elevator delta_e is a free control')
    aileron: bool = param(True, unit='', description='Ailerons delta_a are a free control')
    rudder: bool = param(True, unit='', description='Rudder delta_r is a free control')

    def count(self) -> int:
        """Return the number of free controls n_c (thrust always counts)."""
        return 1 + int(self.elevator) + int(self.aileron) + int(self.rudder)


@dataclasses.dataclass(frozen=True)
class CostConfig(Config):
    """Cost J(x, u) minimised at each step of a redundant problem (paper eq. B4)."""

    aileron_weight_1_rad2: float = param(1.0, unit='1/rad^2', minimum=0.0,
                                         description='Weight of delta_a^2 in J')
    rudder_weight_1_rad2: float = param(1.0, unit='1/rad^2', minimum=0.0,
                                        description='Weight of delta_r^2 in J')
    sideslip_weight_1_rad2: float = param(1.0, unit='1/rad^2', minimum=0.0,
                                          description='Weight of beta^2 in J')
    regularization_1_rad2: float = param(
        1e-6, unit='1/rad^2', minimum=0.0,
        description='Small weight on every unknown, so that a flat J keeps a unique minimum')


@dataclasses.dataclass(frozen=True)
class AttitudeGains(Config):
    """Bandwidths of the attitude level (time-scale separation: faster than the c.g. level)."""

    angle_bandwidth_rad_s: float = param(
        0.5, unit='rad/s', minimum=1e-3, maximum=50.0,
        description='Gain K_theta from attitude-angle error to commanded angle rate')
    rate_bandwidth_rad_s: float = param(
        2.0, unit='rad/s', minimum=1e-3, maximum=100.0,
        description='Gain K_omega from body-rate error to commanded angular acceleration')
    surface_force_time_constant_s: float = param(
        20.0, unit='s', minimum=0.0, maximum=1000.0,
        description='Time constant of the low-pass filter on the deflections whose surface '
                    'forces the c.g. level accounts for (0: surface forces neglected there)')
    allocation_damping_1_s2: float = param(
        0.0, unit='1/s^2', minimum=0.0, maximum=10.0,
        description='Weight rho of the deflection change in the moment allocation: accepts a '
                    'moment error where a panel is ineffective (zero local incidence) instead '
                    'of large deflections; 0 for the reference vehicle, whose solve is clean')
    minimum_dynamic_pressure_Pa: float = param(
        1.0, unit='Pa', minimum=0.0,
        description='Below this dynamic pressure the surfaces have no authority and are held')


@dataclasses.dataclass(frozen=True)
class InitialCondition(Config):
    """Initial c.g. state; the attitude and body rates are trimmed by the engine."""

    altitude_m: float = param(75_000.0, unit='m', minimum=0.0, maximum=1.0e6,
                              description='Initial altitude h_i')
    speed_m_s: float = param(7315.0, unit='m/s', minimum=1.0, maximum=2.0e4,
                             description='Initial Earth-relative speed V_i')
    latitude_deg: float = param(0.0, unit='deg', minimum=-89.0, maximum=89.0,
                                description='Initial latitude N_i')
    longitude_deg: float = param(0.0, unit='deg', minimum=-360.0, maximum=360.0,
                                 description='Initial longitude E_i')
    heading_deg: float = param(0.0, unit='deg', minimum=-360.0, maximum=360.0,
                               description='Initial heading psi_v, from East toward North')
    flight_path_angle_deg: float = param(0.0, unit='deg', minimum=-89.0, maximum=89.0,
                                         description='Initial flight-path angle gamma_i')
    mass_kg: float = param(0.0, unit='kg', minimum=0.0,
                           description="Initial mass (0: the vehicle's m_i)")


@dataclasses.dataclass(frozen=True)
class InverseConfig(Config):
    """Everything that defines one inverse simulation."""

    KIND = 'inverse problem'

    duration_s: float = param(500.0, unit='s', minimum=1e-3, maximum=1.0e5,
                              description='Duration of the maneuver')
    step_s: float = param(0.1, unit='s', minimum=1e-4, maximum=10.0,
                          description='Inverse-simulation step (controls held over a step)')
    integration_substeps: int = param(
        4, unit='1', minimum=1, maximum=1000,
        description='Runge-Kutta 4 substeps per step of the verification integration')
    initial: InitialCondition = dataclasses.field(default_factory=InitialCondition)
    outputs: InverseOutputs = dataclasses.field(default_factory=InverseOutputs)
    controls: ControlSelection = dataclasses.field(default_factory=ControlSelection)
    cost: CostConfig = dataclasses.field(default_factory=CostConfig)
    attitude: AttitudeGains = dataclasses.field(default_factory=AttitudeGains)
    compile: bool = param(True, unit='',  # noqa: A003 (the configuration key users set)
                          description='Compile the per-step CasADi functions to C (cached on '
                                      'disk; same numbers, several times faster)')
    fused: bool = param(True, unit='',
                        description='Solve a step in one compiled call when it converges in two '
                                    'Newton iterations (redundant problems: the c.g.-level '
                                    'Newton-KKT iteration in one call, the attitude level in '
                                    'another; falls back to the iterative solvers)')
    newton_tolerance: float = param(1e-10, unit='1', minimum=1e-15, maximum=1e-2,
                                    description='Step-size tolerance of the per-step Newton solve')
    newton_max_iterations: int = param(20, unit='1', minimum=1, maximum=200,
                                       description='Newton iterations per step before failing')

    def check(self) -> None:
        """Check that outputs and free controls are compatible (planar: lateral axes locked)."""
        outputs = self.outputs.active()
        if not outputs:
            raise ConfigError('outputs: no output has a law (set outputs.<name>.law)')
        n_s, n_c = len(outputs), self.controls.count()
        if n_s > n_c:
            raise ConfigError(f'outputs: {n_s} outputs ({", ".join(outputs)}) but only {n_c} '
                              'free controls: the problem is over-determined')
        lateral = self.controls.aileron or self.controls.rudder
        if lateral and not (self.controls.aileron and self.controls.rudder):
            raise ConfigError('controls: aileron and rudder must be free together (or both '
                              'locked for a planar maneuver)')
        if not self.controls.elevator:
            raise ConfigError('controls.elevator: the elevator must be free (it sets alpha)')
        sideslip: Any = self.outputs.sideslip
        if self.outputs.roll_rate_law.enabled and sideslip.enabled:
            raise ConfigError('outputs: roll_rate_law and sideslip both fix the lateral '
                              'attitude; impose one of them')
        if not lateral:
            for name in ('latitude', 'inclination_change', 'sideslip', 'bank_angle'):
                if getattr(self.outputs, name).enabled:
                    raise ConfigError(f'outputs.{name}: a planar maneuver (aileron and rudder '
                                      'locked) cannot impose a lateral output')

    @property
    def redundancy(self) -> int:
        """n_c - n_s: 0 for a nominal problem, >= 1 for a redundant one."""
        return self.controls.count() - len(self.outputs.active())
