# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The results of a graph run: its bag read back into histories and a summary, or the error.

:func:`conclude` reads the bag without ROS
(:func:`aeroassist_ros.bags.histories.read_graph_bag`) into the histories of a core-only run,
lays the summary out as the core-only one (:func:`aeroassist_ros.core.mission.summary.summarize`,
and for an optimal scenario the plan's summary with the pass's figures), writes both, and raises
:class:`GraphRunError` naming what fell short (a failed node, a stop, a file not written).
"""

from __future__ import annotations

from collections.abc import Mapping
import json
from pathlib import Path
import signal
import sys
import time
from typing import Any

from .supervisor import RunResult
from ..contract import plan_from_joints
from ...bags.histories import read_graph_bag
from ...core.mission.optimal import (exit_guidance, pass_problem, pass_summary,
                                     replan_histories)
from ...core.mission.scenarios import Scenario
from ...core.mission.summary import summarize

__all__ = ['GraphRunError', 'conclude', 'node_report', 'optimal_problem', 'optimal_summary',
           'replan_history', 'replan_summary', 'status_number']


class GraphRunError(SystemExit):
    """
    The graph run did not finish; the message names the node and the reason.

    A ``SystemExit``, so that ``aeroassist run`` exits with :attr:`exit_code` (1, or 128 + the
    signal for a run stopped by SIGINT or SIGTERM) without a traceback; the message is printed
    on stderr when the error is raised.
    """

    def __init__(self, message: str, exit_code: int = 1) -> None:
        super().__init__(exit_code)
        self.message = message
        self.exit_code = exit_code
        print(message, file=sys.stderr, flush=True)

    def __str__(self) -> str:
        return self.message


def node_report(result: RunResult, statuses: Mapping[str, Any]) -> dict[str, Any]:
    nodes: dict[str, Any] = {}
    for child in result.children:
        status = statuses.get(child.name)
        entry: dict[str, Any] = {'exit': child.describe(), 'returncode': child.returncode,
                                 'peak_rss_MB': round(child.peak_rss_bytes / 2**20, 1)}
        if status is not None:
            entry.update(level=status.level, message=status.message)
        nodes[child.name] = entry
    return nodes


def status_number(status: Any, key: str) -> float | None:
    """Return the value ``key`` of a node's last status as a number (None: absent or not one)."""
    try:
        return float(status.values[key]) if status is not None else None
    except (KeyError, ValueError):
        return None


def optimal_problem(scenario: Scenario, profile: Mapping[str, Any]
                    ) -> tuple[Any, float, dict[str, Any]]:
    """Rebuild the inverse problem, window start and plan of an optimal run from its profile."""
    if not profile:
        raise GraphRunError(f'aeroassist run: {scenario.name}: the bag has no guidance/profile '
                            '(the planner did not publish its plan)')
    plan = plan_from_joints(profile)
    config, _, start = pass_problem(scenario.config.inverse, plan)
    return config, start, plan


def optimal_summary(inner: dict[str, Any], planner: Any, start: float, config: Any,
                    histories: dict[str, Any], scenario: Scenario) -> dict[str, Any]:
    """
    Lay the summary of an optimal run out as the core-only one (``run_optimal_scenario``).

    The planner's summary (from its status), updated with the inverse simulation's figures
    of the pass and the graph's keys.
    """
    plan = json.loads(planner.values['plan_summary']) if planner is not None and \
        'plan_summary' in planner.values else {}
    summary = {**inner, **plan}
    summary.update({key: inner[key] for key in (
        'scenario', 'max_tracking_error', 'steps', 'sim_time_s', 'wall_time_s', 'mode', 'kind',
        'description', 'engine_time_s', 'engine_steps_per_s', 'paper', 'bag', 'bag_messages',
        'bag_complete', 'real_time_factor', 'lockstep_steps_per_s', 'completed', 'run',
        'nodes', 'thrust_mode', 'step_s', 'outputs', 'redundancy')})
    summary.update({key: inner[key] for key in ('ros_domain_id', 'namespace') if key in inner})
    summary['inverse'] = pass_summary(inner, start, config.duration_s,
                                      scenario.config.inverse.window_dynamic_pressure_Pa,
                                      histories['final_state'])
    replan = replan_summary(planner)
    if not plan:
        summary['plan'] = 'the planner status carried no plan summary'
    else:
        impulse = plan['impulses'][1]['up_east_north_m_s']
        if replan is not None:
            impulse = replan['flown_impulse_up_east_north_m_s']
        summary['exit_guidance'] = exit_guidance(
            scenario, histories['final_state'], float(histories['final_time']), impulse)
    if replan is not None:
        summary['replan'] = replan
    return summary


def replan_summary(planner: Any) -> dict[str, Any] | None:
    """Return the closed loop's ``replan`` summary from the trajectory_planner's status."""
    if planner is None or 'replan_summary' not in planner.values:
        return None
    return json.loads(planner.values['replan_summary'])


def replan_history(planner: Any, replans: list[dict[str, Any]], start_s: float
                   ) -> dict[str, Any]:
    """Return the ``replan/`` histories of a closed-loop graph run, as the core-only run."""
    summary = replan_summary(planner)
    if summary is None:
        return {}
    plans = {}
    for joints in replans:
        rest = {k: v for k, v in joints.items()
                if k not in ('plan_id', 'time_from_start', 'valid_from_ns')}
        if rest:
            plans[int(joints['plan_id'][0])] = plan_from_joints(rest)
    return replan_histories(summary['records'], plans, start_s)


def conclude(scenario: Scenario, out_dir: Path, bag_dir: Path, result: RunResult,
             stopped_by: str | None, started: float, sink: Any, write_histories: Any,
             write_summary: Any, overrides: list[str],
             where: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """
    Read the run's bag into histories and a summary, write them; raise when the run fell short.

    ``sink`` is the run's log (the recorder's last error, a failure to write ``graph.log``).
    Returns the summary of a completed run whose files were written; otherwise raises
    :class:`GraphRunError` saying what the bag holds and what was written (exit code 128 + the
    signal for a run stopped by one).
    """
    failure = None if result.ok else f'the graph run failed: {result.reason}'
    recorder_error = sink.last_error_of('recorder') if 'recorder' in result.reason else None
    if failure and recorder_error:
        failure += f' ({recorder_error})'
    if not bag_dir.is_dir():
        raise GraphRunError(f'aeroassist run: {failure or result.reason}; no bag was written '
                            f'(see {out_dir / "graph.log"})')
    try:
        graph_bag = read_graph_bag(bag_dir, str((where or {}).get('namespace', '')))
    except ValueError as error:
        raise GraphRunError(f'aeroassist run: {failure or "the run gave no steps"}; the bag '
                            f'{bag_dir} has no usable steps ({error}); see '
                            f'{out_dir / "graph.log"}') from None
    histories = graph_bag.histories
    statuses = graph_bag.statuses
    dynamics = statuses.get('dynamics')
    inverse = statuses.get('inverse_simulation')
    if scenario.kind == 'inverse':
        config, start = scenario.config.inverse, 0.0
    else:
        config, start, plan = optimal_problem(scenario, graph_bag.profile)
        histories['t'] = histories['t'] + start
        histories['final_time'] = histories['final_time'] + start
        for key, values in plan.items():  # the plan, as the core-only run keeps it
            histories[f'plan/{key}'] = values
        histories.update(replan_history(statuses.get('trajectory_planner'),
                                        graph_bag.replans, start))
    steps_expected = int(round(config.duration_s / config.step_s))
    completed = result.ok and histories['t'].size == steps_expected
    engine_time = status_number(inverse, 'engine_time_s') or 0.0
    paper = scenario.config.paper
    extra = {
        'mode': 'graph',
        'kind': scenario.kind,
        'description': scenario.config.description,
        'outputs': list(config.outputs.active()),
        'redundancy': config.redundancy,
        'thrust_mode': config.controls.thrust_mode,
        'step_s': config.step_s,
        'engine_time_s': engine_time,
        'engine_steps_per_s': histories['t'].size / engine_time if engine_time else 0.0,
        'paper': paper.as_summary(),
        'bag': str(bag_dir),
        'bag_messages': sum(graph_bag.counts.values()),
        'bag_complete': graph_bag.complete,
        'real_time_factor': status_number(dynamics, 'real_time_factor') or 0.0,
        'lockstep_steps_per_s': status_number(dynamics, 'steps_per_s') or 0.0,
        'completed': completed,
        'run': result.reason,
        'nodes': node_report(result, statuses),
        **(where or {}),
    }
    summary = summarize(histories, scenario.name, wall_time_s=time.perf_counter() - started,
                        vehicle=scenario.vehicle, saturation=graph_bag.saturation,
                        step_s=config.step_s, extra=extra)
    if scenario.kind != 'inverse':
        summary = optimal_summary(summary, statuses.get('trajectory_planner'), start, config,
                                  histories, scenario)
    summary['overrides'] = overrides
    unwritten = []
    for path, write in ((out_dir / 'histories.npz', write_histories),
                        (out_dir / 'summary.json', write_summary)):
        try:
            write(path, summary if path.suffix == '.json' else histories)
        except OSError as error:  # a full disk: no partial file, and say so
            path.unlink(missing_ok=True)
            unwritten.append(f'{path.name} ({error.strerror or error})')
    if sink.log_error is not None:
        unwritten.append(f'the end of graph.log ({sink.log_error.strerror or sink.log_error})')
    if completed and not unwritten:
        return summary
    done = f'{histories["t"].size} of {steps_expected} steps'
    errors = [f'{n}: {s.message}' for n, s in statuses.items() if s.level == 'ERROR']
    detail = f' ({"; ".join(errors)})' if errors else ''
    outputs = (f'could not write {", ".join(unwritten)} in {out_dir}' if unwritten else
               f'summary and histories of the steps done in {out_dir}')
    readable = (f'the bag {bag_dir} is closed and readable ({extra["bag_messages"]} messages, '
                f'{done}); {outputs}')
    if completed:
        raise GraphRunError(f'aeroassist run: the run finished but {outputs}; the bag {bag_dir} '
                            'is closed and readable')
    if stopped_by is not None:
        code = 128 + int(getattr(signal, stopped_by, signal.SIGTERM))
        raise GraphRunError(f'aeroassist run: stopped by {stopped_by}; {readable}', code)
    reason = failure or f'the run ended early: {result.reason}'
    raise GraphRunError(f'aeroassist run: {reason}{detail}; {readable}')
