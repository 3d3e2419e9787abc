# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Core-only run of a scenario: no ROS, same numbers as the node graph.

:func:`run_scenario` loads a scenario, runs it through the core and writes ``summary.json``
and ``histories.npz`` (format in :mod:`aeroassist_ros.core.mission.histories`) into the output
folder.
"""

from __future__ import annotations

from collections.abc import Callable
import json
from pathlib import Path
import time
from typing import Any

import numpy as np

from .histories import from_inverse_run, write_histories
from .model import build_model, surface_limits
from .optimal import run_optimal_scenario
from .scenarios import load_scenario, Scenario
from .summary import summarize
from .truth import world_of
from ..inverse.run import run_inverse

__all__ = ['run_scenario', 'run_inverse_scenario', 'write_summary']


def run_inverse_scenario(scenario: Scenario,
                         progress: Callable[[float, float], None] | None = None
                         ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Run an ``inverse`` scenario; return (histories, summary)."""
    started = time.perf_counter()
    model = build_model(scenario.vehicle, scenario.atmosphere)
    limits, rates = surface_limits(scenario.vehicle)
    config = scenario.config.inverse
    truth_model, truth_state = world_of(scenario, model)
    run = run_inverse(config, model, limits, rates, progress, truth_model=truth_model,
                      truth_initial_state=truth_state)
    histories = from_inverse_run(run, truth_model, scenario.vehicle)
    paper = scenario.config.paper
    extra = {
        'mode': 'core-only',
        'kind': 'inverse',
        'description': scenario.config.description,
        'outputs': list(config.outputs.active()),
        'redundancy': config.redundancy,
        'thrust_mode': config.controls.thrust_mode,
        'step_s': config.step_s,
        'engine_time_s': run.engine_time_s,
        'engine_steps_per_s': len(run.t) / run.engine_time_s if run.engine_time_s else 0.0,
        'pulses': run.pulses,
        'paper': paper.as_summary(),
    }
    summary = summarize(histories, scenario.name, wall_time_s=time.perf_counter() - started,
                        vehicle=scenario.vehicle, saturation=run.saturation,
                        step_s=config.step_s, extra=extra)
    return histories, summary


def write_summary(path: str | Path, summary: dict[str, Any]) -> Path:
    """Write ``summary.json`` (pretty-printed, keys in insertion order)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(summary, indent=2, allow_nan=False) + '\n', encoding='utf-8')
    return path


def run_scenario(name: str, out_dir: str | Path, overrides: list[str] | None = None,
                 progress: Callable[[float, float], None] | None = None) -> dict[str, Any]:
    """
    Run scenario ``name`` through the core and write ``summary.json`` and ``histories.npz``.

    Raises
    ------
    ConfigError
        For an unknown scenario or an invalid override (the message names it).
    InverseError
        When a step of the inverse simulation fails (names the step, time and residual).

    """
    scenario = load_scenario(name, overrides)
    if scenario.kind != 'inverse':
        histories, summary = run_optimal_scenario(scenario, progress)
    else:
        histories, summary = run_inverse_scenario(scenario, progress)
    summary['overrides'] = list(overrides or [])
    out = Path(out_dir)
    write_histories(out / 'histories.npz', histories)
    write_summary(out / 'summary.json', summary)
    return summary
