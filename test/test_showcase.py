# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
``aeroassist showcase``: both vehicle readings side by side, and the paper's statement on them.

The paper: "(C_L/C_D)max and alpha[(C_L/C_D)max] do not practically change in the considered
synergistic phase" (75-90 km). With Kn = lambda / L (the default vehicle) they do not; with the
calibrated Kn(80 km) = 0.07 (the rarefied variant) (L/D)max falls by more than half.
"""

from aeroassist_ros.cli import main
from aeroassist_ros.core.mission.showcase import format_showcase, showcase, VARIANTS
import pytest


@pytest.fixture(scope='module')
def data():
    return showcase()


def test_both_vehicles_are_shown(data, capsys):
    assert set(data['variants']) == set(VARIANTS)
    text = format_showcase(data)
    for name in VARIANTS:
        assert f'{name}: transition-regime aerodynamics' in text
    assert main(['showcase']) == 0
    assert 'reference_spacecraft_rarefied' in capsys.readouterr().out


def test_lift_to_drag_is_flat_through_the_pass_only_with_the_papers_knudsen_number(data):
    literal = [row['ld_max'] for row in data['variants']['reference_spacecraft']]
    rarefied = [row['ld_max'] for row in data['variants']['reference_spacecraft_rarefied']]
    assert max(literal) - min(literal) < 0.02 * max(literal)
    alpha = [row['alpha_at_ld_max_deg'] for row in data['variants']['reference_spacecraft']]
    assert max(alpha) - min(alpha) < 0.5
    assert min(rarefied) < 0.5 * max(rarefied)
    # Both readings meet at Table 1's condition (80 km), where the correction vanishes.
    at_80 = {name: rows[1] for name, rows in data['variants'].items()}
    assert at_80['reference_spacecraft']['altitude_km'] == 80.0
    assert at_80['reference_spacecraft']['ld_max'] == pytest.approx(
        at_80['reference_spacecraft_rarefied']['ld_max'], rel=2e-3)
