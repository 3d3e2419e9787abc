# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Tutorial: the paper's results, reproduced and set beside its values.

Runs the paper's prescribed manoeuvres (cases 1 to 3) through the core and plans the optimal
5 and 10 deg plane changes, then prints each result beside what the paper reports (the
scenario files' ``paper:`` sections). In full it takes some minutes (the first run compiles
each case's functions); the test suite runs it with ``AEROASSIST_TUTORIAL_SMALL=1``: the two
case-1 variants for 20 s and one coarse 5 deg plan.
"""

import os

from aeroassist_ros import api

SMALL = os.environ.get('AEROASSIST_TUTORIAL_SMALL') == '1'
CASES = (['case1', 'case1_onoff'] if SMALL else
         ['case1', 'case1_onoff', 'case2', 'case3_nominal', 'case3_redundant'])
PLANS = [5.0] if SMALL else [5.0, 10.0]
SHORT = {'inverse': {'duration_s': 20.0}} if SMALL else {}
COARSE = ({'coarse_start': False, 'guess': {'starts': 1},
           'transcription': {'intervals': 10, 'degree': 5}} if SMALL else {})


def paper_text(value: float) -> str:
    """Return the paper's value as printed (-1: the paper gives none)."""
    return f'{value:.2f}' if value >= 0 else 'not given'


print(f'{"scenario":16s} {"m_p/m_i":>8s} {"paper":>10s}  largest tracking errors (SI)')
for name in CASES:
    run = api.run(name, SHORT)
    paper = run.scenario.config.paper
    errors = ', '.join(f'{k} {v:.2g}' for k, v in run.tracking_errors.items())
    print(f'{name:16s} {run.propellant_fraction:8.4f} '
          f'{paper_text(paper.propellant_fraction):>10s}  {errors}')

# The optimal plane changes: the scenarios optimal_5deg and optimal_10deg plan with these
# settings, then inverse-simulate the pass (`api.run('optimal_10deg')`, a few minutes).
for delta_i_deg in PLANS:
    plan = api.plan(delta_i_deg, **COARSE)
    paper = api.load_scenario(f'optimal_{delta_i_deg:g}deg').config.paper
    print(f'optimal {delta_i_deg:g} deg: m_p/m_i {plan.propellant_fraction:.4f} (paper '
          f'{paper_text(paper.propellant_fraction)}), all-propulsive '
          f'{plan.propulsive_fraction:.4f} (paper {paper_text(paper.propulsive_fraction)}), '
          f'lands: {plan.lands}')
