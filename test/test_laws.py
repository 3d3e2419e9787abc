# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Time laws of the desired outputs against their closed forms (paper eqs. 1 and 2)."""

import math

from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.inverse.laws import evaluate, TimeLaw
import numpy as np
import pytest

T_STAR = 500.0


def test_blend_matches_paper_f_and_its_derivatives():
    law = TimeLaw(law='blend', initial=7315.0, final=7460.0, period_s=T_STAR)
    t = np.linspace(1.0, T_STAR - 1.0, 37)
    y, dy, d2y, d3y = evaluate(law, t)
    tau = t / T_STAR
    w = 2 * math.pi / T_STAR
    f = tau - np.sin(2 * math.pi * tau) / (2 * math.pi)
    np.testing.assert_allclose(y, 7315.0 + 145.0 * f, rtol=1e-14)
    np.testing.assert_allclose(dy, 145.0 * (1 - np.cos(w * t)) / T_STAR, rtol=1e-12)
    np.testing.assert_allclose(d2y, 145.0 * w * np.sin(w * t) / T_STAR, atol=1e-15)
    np.testing.assert_allclose(d3y, 145.0 * w**2 * np.cos(w * t) / T_STAR, atol=1e-16)


def test_blend_end_points_and_continuity():
    law = TimeLaw(law='blend', initial=75e3, final=80e3, period_s=T_STAR)
    start, half, end = (evaluate(law, x) for x in (0.0, T_STAR / 2, T_STAR))
    assert start[0] == pytest.approx(75e3) and end[0] == pytest.approx(80e3)
    assert half[0] == pytest.approx(77.5e3)
    assert abs(start[1]) < 1e-12 and abs(end[1]) < 1e-12 and abs(end[2]) < 1e-9
    after = evaluate(law, np.array([T_STAR + 1.0, 2 * T_STAR]))
    np.testing.assert_allclose(after[0], 80e3)
    np.testing.assert_allclose(after[1:], 0.0)


def test_sine_cubed_latitude_law():
    n_max = math.radians(1.0)
    law = TimeLaw(law='sine_cubed', amplitude=n_max, period_s=2000.0)
    t = np.linspace(10.0, 1990.0, 25)
    y, dy, _, _ = evaluate(law, t)
    s = np.sin(math.pi * t / 2000.0)
    np.testing.assert_allclose(y, n_max * s**3, rtol=1e-13)
    np.testing.assert_allclose(
        dy, n_max * 3 * s**2 * np.cos(math.pi * t / 2000.0) * math.pi / 2000.0, rtol=1e-12,
        atol=1e-20)
    assert evaluate(law, 1000.0)[0] == pytest.approx(n_max)
    assert evaluate(law, 2500.0)[0] == 0.0


def test_constant_law_refuses_unused_parameters():
    assert evaluate(TimeLaw(initial=3.0), 12.0)[0] == 3.0
    with pytest.raises(ConfigError, match='constant law uses only initial'):
        TimeLaw(law='constant', final=1.0)
    with pytest.raises(ConfigError, match="law: 'ramp' is not one of"):
        TimeLaw(law='ramp')
