# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Tutorial: run one of the paper's manoeuvres through the core and analyse it.

Run it with ``.venv/bin/python docs/manual/tutorials/first_run.py``. The test suite runs it
with ``AEROASSIST_TUTORIAL_SMALL=1`` (20 s of the 500 s manoeuvre) and its files in a temporary
folder (``AEROASSIST_TUTORIAL_OUT``).
"""

import os
from pathlib import Path

from aeroassist_ros import api

SMALL = os.environ.get('AEROASSIST_TUTORIAL_SMALL') == '1'
OUT = Path(os.environ.get('AEROASSIST_TUTORIAL_OUT', 'out/tutorials')) / 'first_run'
DURATION_S = 20.0 if SMALL else 500.0

# 1. A scenario: the paper's case 1 (V 7315 -> 7460 m/s, h 75 -> 80 km in 500 s).
scenario = api.load_scenario('case1', inverse={'duration_s': DURATION_S})
print(scenario.config.description)
print('outputs imposed:', ', '.join(scenario.config.inverse.outputs.active()))

# 2. Run it through the core: the inverse simulation finds the controls, an independent 6-DOF
#    integration flies them. The histories are arrays with units; the summary has the figures.
run = api.run(scenario)
print(f'm_p/m_i = {run.propellant_fraction:.4f} after {run.histories["t"][-1]:.1f} s')
for output, error in run.tracking_errors.items():
    print(f'largest {output} tracking error {error:.3g} {run.units[f"state/{output}"]}')
speed = run.series('state/speed')
print(f'speed {speed.values[0]:.1f} -> {speed.values[-1]:.1f} {speed.unit}')

# 3. Change it with Python values: on-off thrust pulses of 10 ms, in 5 % denser air.
pulsed = api.run('case1_onoff', inverse={'duration_s': DURATION_S},
                 atmosphere={'density_scale': 1.05},
                 vehicle_overrides={'propulsion': {'pulse_width_s': 0.01}})
print(f'pulsed, denser air: m_p/m_i = {pulsed.propellant_fraction:.4f}')

# 4. Save it as `aeroassist run --core-only` does, write its report, read it back.
saved = run.save(OUT)
print('report:', saved.report())
again = api.load_run(OUT)
assert again.propellant_fraction == run.propellant_fraction
