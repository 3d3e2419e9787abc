# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Equations of motion: point mass (the paper's C8) and rigid body 6-DOF (C1-C7).

Both are written once against :mod:`aeroassist_ros.core.numerics.ops`, so the same code gives a
numeric
right-hand side (numpy) and CasADi expressions; :class:`PointMassModel` and
:class:`RigidBodyModel` bundle one vehicle and environment and build the ``casadi.Function``
objects (right-hand side, Jacobians, outputs); :class:`BufferedFunction` evaluates any of them
numerically in a few microseconds. State and control layouts are in the docstrings of
:mod:`.point_mass` and :mod:`.rigid_body`.
"""

from .common import (BufferedFunction, EquationSet, flight_condition, FlightCondition,
                     lift_drag_coefficients, PAPER_SYMBOLS)
from .point_mass import (POINT_MASS_CONTROLS, point_mass_rhs, point_mass_state, POINT_MASS_STATES,
                         PointMassModel)
from .rigid_body import (paper_state_from_rigid_body, PAPER_STATE_NAMES,
                         point_mass_state_from_rigid_body, RIGID_BODY_CONTROLS, rigid_body_rhs,
                         rigid_body_state_from_flight, rigid_body_state_from_paper,
                         RIGID_BODY_STATES, RigidBodyModel, RigidBodySettings)

__all__ = [
    'BufferedFunction', 'EquationSet', 'FlightCondition', 'flight_condition',
    'lift_drag_coefficients',
    'PAPER_SYMBOLS', 'POINT_MASS_CONTROLS', 'POINT_MASS_STATES', 'point_mass_rhs',
    'point_mass_state', 'PointMassModel', 'PAPER_STATE_NAMES', 'paper_state_from_rigid_body',
    'point_mass_state_from_rigid_body', 'RIGID_BODY_CONTROLS', 'RIGID_BODY_STATES',
    'rigid_body_rhs', 'rigid_body_state_from_flight', 'rigid_body_state_from_paper',
    'RigidBodyModel', 'RigidBodySettings',
]
