# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
General optimal-control planner: problem declaration, transcriptions, IPOPT solve.

The problem (:class:`~.ocp.OptimalControlProblem`) knows nothing about how it is discretized;
a transcription (:class:`~.transcription.RadauCollocation`,
:class:`~.transcription.MultipleShooting`) turns it into a nonlinear program, and
:class:`~.solve.OcpSolver` builds the CasADi/IPOPT solver once and solves it from any number of
initial guesses (:mod:`.strategies` adds multi-start and continuation). The result
(:class:`~.solution.OcpSolution`) carries the trajectory, the solver status and statistics, and
interpolates in time. A solve that does not converge raises :class:`~.solve.PlannerError`.

How the aeroassisted plane change (DESIGN.md section 5) maps onto this, as one phase: the
phase is the atmospheric arc (point-mass equations C8 with mass as a state, thrust level, angle
of attack and bank as controls, heat rate and wall temperature as path constraints); the
deorbit and circularization impulses are static parameters; the Kepler coasts from the
180 km circular orbit down to the phase start and from the phase end back up are evaluated
analytically inside boundary constraints (the state at the entry interface is a function of the
deorbit impulse, the orbit reached at exit must be circular at 180 km after the second
impulse); the propellant of the impulses (rocket equation) and of the burn (final mass) form
the Mayer term. The target inclination change and the heat limits are constants, so
:func:`~.strategies.continuation` can walk them and :func:`~.strategies.multi_start` can try
several entry steepnesses and thrust placements on one built solver.
"""

from .ocp import BoundaryConstraint, InitialGuess, OptimalControlProblem, PathConstraint, Variable
from .solution import OcpSolution
from .solve import IpoptSettings, OcpSolver, PlannerError, PlannerSettings, solve_ocp
from .strategies import Attempt, continuation, multi_start, MultiStartResult
from .transcription import (make_transcription, MultipleShooting, RadauCollocation,
                            TranscriptionSettings)

__all__ = [
    'Attempt', 'BoundaryConstraint', 'InitialGuess', 'IpoptSettings', 'MultipleShooting',
    'MultiStartResult', 'OcpSolution', 'OcpSolver', 'OptimalControlProblem', 'PathConstraint',
    'PlannerError', 'PlannerSettings', 'RadauCollocation', 'TranscriptionSettings', 'Variable',
    'continuation', 'make_transcription', 'multi_start', 'solve_ocp',
]
