# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Inverse simulation (paper Appendix B): declared problems, the engine and the core-only run.

See :mod:`aeroassist_ros.core.inverse.engine` for the method; its two levels are
:mod:`.cg_level` and :mod:`.attitude_level` on the shared :mod:`.base`. :mod:`.laws` holds the
time laws of the outputs, :mod:`.pulses` the on-off thrust pulses, :mod:`.run` the core-only run.
"""

from .base import InverseError
from .config import InverseConfig
from .engine import InverseSimulation, StepResult
from .run import chattering_index, InverseRun, run_inverse, StepIntegrator

__all__ = ['InverseConfig', 'InverseError', 'InverseRun', 'InverseSimulation', 'StepIntegrator',
           'StepResult', 'chattering_index', 'run_inverse']
