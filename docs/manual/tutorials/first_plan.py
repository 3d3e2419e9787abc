# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Tutorial: plan the optimal aeroassisted plane change and look at the result.

Run it with ``.venv/bin/python docs/manual/tutorials/first_plan.py``. The test suite runs it
with ``AEROASSIST_TUTORIAL_SMALL=1`` (a coarse mesh, one start) and its files in a temporary
folder (``AEROASSIST_TUTORIAL_OUT``).
"""

import os
from pathlib import Path

from aeroassist_ros import api

SMALL = os.environ.get('AEROASSIST_TUTORIAL_SMALL') == '1'
OUT = Path(os.environ.get('AEROASSIST_TUTORIAL_OUT', 'out/tutorials')) / 'first_plan'

# 1. The planner's settings: config/planner/plane_change.yaml, changed with Python values.
#    A coarse mesh and a single start plan in a few seconds; the defaults are the README's.
coarse = {'coarse_start': False, 'guess': {'starts': 1},
          'transcription': {'intervals': 10, 'degree': 5}} if SMALL else {}

# 2. Plan Delta i = 5 deg for the reference spacecraft: deorbit impulse, coast, atmospheric
#    pass under alpha(t), sigma(t), T(t), coast, circularization impulse; re-integrated by an
#    independent propagator to check that it lands in the target orbit.
plan = api.plan(5.0, vehicle='reference_spacecraft', **coarse)
print(f'm_p/m_i = {plan.propellant_fraction:.4f} aeroassisted, '
      f'{plan.propulsive_fraction:.4f} all-propulsive')
for impulse in plan.impulses:
    print(f'{impulse.name:16s} t = {impulse.time_s:7.1f} s, '
          f'|dv| = {impulse.magnitude_m_s:.1f} m/s')
for arc in plan.thrust_arcs:
    print(f'thrust arc {arc.start_s:.0f}-{arc.end_s:.0f} s, mean {arc.mean_thrust_N / 1e3:.2f} kN')
check = plan.reintegration
print(f'lands in the target orbit: {check.lands_in_target} (a - r = {check.radius_error_m:.0f} m)')

# 3. Profiles are arrays on the paper's time axis (0 at the deorbit impulse), with units.
altitude = plan.profile('altitude_m')
print(f'lowest altitude {altitude.values.min() / 1e3:.1f} km ({altitude.unit} in the profile)')
heat = plan.profile('heat_rate').to('W/m^2')
print(f'peak heat rate {heat.values.max():.3g} {heat.unit}')

# 4. Another vehicle: the same plan with a better-radiating wall.
vehicle = api.load_vehicle(heating={'emissivity': 0.9})
warmer = api.plan(5.0, vehicle=vehicle, **coarse)
print(f'emissivity 0.9: m_p/m_i = {warmer.propellant_fraction:.4f}')

# 5. Figures on demand, and the files of `aeroassist plan` (read back with api.load_plan).
for stem, figure in plan.figures().items():
    OUT.mkdir(parents=True, exist_ok=True)
    figure.savefig(OUT / f'{stem}.png')
saved = plan.save(OUT)
assert api.load_plan(saved.source).impulses == plan.impulses
print(f'wrote {OUT}')
