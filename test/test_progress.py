# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Console progress: a bar on a terminal, a line now and then elsewhere, nothing when quiet."""

import io

from aeroassist_ros.progress import Progress
from conftest import aeroassist_cli


def test_quiet_prints_nothing():
    stream = io.StringIO()
    with Progress(100.0, 0.1, quiet=True, stream=stream) as progress:
        progress.phase('lockstep', total_s=100.0)
        progress.update(50.0)
        progress.write('a message')
    assert stream.getvalue() == ''


def test_not_a_terminal_prints_the_phase_then_a_line_per_period():
    stream = io.StringIO()  # not a terminal
    with Progress(stream=stream, period_s=0.0) as progress:
        assert not progress.terminal
        progress.phase('lockstep', total_s=100.0)
        progress.update(25.0)
        progress.update(50.0)
        progress.write('[supervisor] a message')
    lines = stream.getvalue().splitlines()
    assert lines[0] == '[aeroassist] lockstep'
    assert lines[1].startswith('[aeroassist] lockstep, t = 25.0 / 100.0 s (25 %)')
    assert lines[2].startswith('[aeroassist] lockstep, t = 50.0 / 100.0 s (50 %)')
    assert lines[3] == '[supervisor] a message'
    rare = io.StringIO()
    with Progress(stream=rare, period_s=3600.0) as progress:
        progress.phase('lockstep', total_s=100.0)
        for t in range(1, 100):
            progress.update(float(t))
    assert rare.getvalue().splitlines() == ['[aeroassist] lockstep']  # none within the period


def test_the_graph_run_console_follows_the_sim_time_of_the_dynamics_node():
    """Not a terminal: the run's own line carries the sim time the node reports, not 0."""
    from aeroassist_ros.ros.graph.run import _Sink
    log, stream = io.StringIO(), io.StringIO()
    with Progress(step_s=0.1, stream=stream, period_s=0.0) as progress:
        sink = _Sink(log, progress)
        sink.write('[dynamics] [INFO] t = 95.9 / 1636.8 s (6 %), 958 steps/s, real-time '
                   'factor 95.8, ETA 16 s\n')
        sink.write('[dynamics] [INFO] t = 818.4 / 1636.8 s (50 %), 990 steps/s, real-time '
                   'factor 99.0, ETA 8 s\n')
    lines = stream.getvalue().splitlines()
    assert lines[0] == '[aeroassist] lockstep'
    assert lines[1].startswith('[aeroassist] lockstep, t = 95.9 / 1636.8 s (6 %)'), lines
    assert lines[2].startswith('[aeroassist] lockstep, t = 818.4 / 1636.8 s (50 %)'), lines
    assert 'ETA' in lines[2] and 'steps/s' in lines[2]
    assert log.getvalue().count('[dynamics] [INFO] t = ') == 2  # the node's lines: graph.log


def test_a_terminal_draws_a_bar_with_sim_time_rate_and_eta():
    stream = io.StringIO()
    with Progress(step_s=0.1, stream=stream, terminal=True) as progress:
        progress.phase('lockstep', total_s=200.0)
        progress.update(100.0)
        progress.write('[supervisor] a message')
    text = stream.getvalue()
    assert 'lockstep' in text and '50%' in text and 't = 100.0/200.0 s' in text
    assert 'steps/s' in text and '[supervisor] a message' in text


def test_the_commands_have_quiet():
    for command in (['run', '--help'], ['plan', '--help']):
        result = aeroassist_cli(*command, timeout=60)
        assert result.returncode == 0 and '--quiet' in result.stdout, result.stderr


def test_a_detail_joins_the_line_until_the_next_phase():
    """The planner's IPOPT iteration is shown with its phase; a new phase clears it."""
    stream = io.StringIO()
    with Progress(stream=stream, period_s=0.0) as progress:
        progress.phase('planning (IPOPT)')
        progress.detail('final mesh: IPOPT iteration 12, objective 0.2179')
        assert progress.line().startswith(
            'planning (IPOPT), final mesh: IPOPT iteration 12, objective 0.2179, ')
        progress.phase('writing')
        assert progress.line().startswith('writing, ')
    bar = io.StringIO()
    with Progress(stream=bar, terminal=True) as progress:
        progress.phase('planning (IPOPT)')
        progress.detail('start: sustained glide: IPOPT iteration 3')
        progress.update(0.0)
    assert 'IPOPT iteration 3' in bar.getvalue()
