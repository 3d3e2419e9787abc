# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The command works by itself and runs never collide.

- ``aeroassist`` and the node executables of the virtual environment run with nothing exported
  (no ``AMENT_PREFIX_PATH``, ``RMW_IMPLEMENTATION``, ``ROS_DOMAIN_ID``): they set up what rclpy
  needs from their own interpreter (:func:`aeroassist_ros.ros.ros_environment`).
- Three graph runs started together in the default environment each give the histories of the
  same run alone, bit for bit (each takes a free ROS domain, :mod:`aeroassist_ros.ros.isolation`).
- A second run in a domain and namespace that a run holds is refused with a one-line error.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
import subprocess
import sys
import tempfile
import time

from aeroassist_ros.core.mission.histories import read_histories
from aeroassist_ros.ros import ros_environment
from aeroassist_ros.ros.isolation import claim_run, DomainBusy
import numpy as np
import pytest

BIN = Path(sys.executable).parent
SHORT = ('--set', 'inverse.duration_s=3')
#: What a new shell on the machine does not have (the test session sets some of them).
UNSET = ('AMENT_PREFIX_PATH', 'RMW_IMPLEMENTATION', 'ROS_DOMAIN_ID',
         'ROS_AUTOMATIC_DISCOVERY_RANGE', 'AEROASSIST_GRAPH_EXECUTABLES',
         'FASTDDS_DEFAULT_PROFILES_FILE', 'LD_LIBRARY_PATH', 'PYTHONPATH',
         '_ROS_WHEELS_BOOTSTRAP_COMPLETE')


def _default_environment(**extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in UNSET}
    env.update(extra)
    return env


def _start(out: Path, env: dict[str, str], *args: str) -> subprocess.Popen[str]:
    return subprocess.Popen([str(BIN / 'aeroassist'), 'run', 'case1', *SHORT, '--out', str(out),
                             '--quiet', '--no-report', *args], env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT)


def _finish(proc: subprocess.Popen[str], timeout: float = 300) -> str:
    try:
        output, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        output, _ = proc.communicate()
        pytest.fail(f'run did not finish in {timeout} s: {output}{_log_of(proc)}')
    assert proc.returncode == 0, output + _log_of(proc)
    return output


def _log_of(proc: subprocess.Popen[str]) -> str:
    """Return the run's graph.log (what each node said, how it ended) for a failure's message."""
    log = Path(proc.args[proc.args.index('--out') + 1]) / 'graph.log'
    return f'\n{log}:\n{log.read_text()[-6000:]}' if log.is_file() else f'\n(no {log})'


def _assert_same_histories(a: Path, b: Path) -> None:
    first, second = read_histories(a / 'histories.npz'), read_histories(b / 'histories.npz')
    assert set(first) == set(second)
    assert first['t'].size == 30
    for key in first:
        np.testing.assert_array_equal(first[key], second[key], err_msg=key)


def test_ros_environment_puts_the_interpreter_prefix_first(tmp_path):
    prefix = tmp_path / 'venv'
    (prefix / 'share' / 'ament_index').mkdir(parents=True)
    env: dict[str, str] = {}
    assert ros_environment(env, str(prefix)) == {'AMENT_PREFIX_PATH': str(prefix)}
    env = {'AMENT_PREFIX_PATH': f'/opt/ros/jazzy{os.pathsep}{prefix}'}
    ros_environment(env, str(prefix))
    assert env['AMENT_PREFIX_PATH'] == f'{prefix}{os.pathsep}/opt/ros/jazzy'
    assert ros_environment(env, str(prefix)) == {}  # already first
    assert ros_environment({}, str(tmp_path)) == {}  # not an ament prefix


@pytest.mark.ros
def test_the_venv_executables_need_nothing_exported(tmp_path, private_domain):
    """`.venv/bin/aeroassist run` with the venv's node executables, in a bare environment."""
    env = _default_environment(AEROASSIST_GRAPH_EXECUTABLES=str(BIN), **private_domain)
    output = _finish(_start(tmp_path / 'run', env))
    assert 'AMENT_PREFIX_PATH' not in output
    assert (tmp_path / 'run' / 'histories.npz').is_file()


@pytest.mark.ros
@pytest.mark.slow
def test_three_runs_started_together_each_equal_the_run_alone(tmp_path):
    env = _default_environment()
    _finish(_start(tmp_path / 'alone', env))
    together = [_start(tmp_path / f'run{i}', env) for i in range(3)]
    outputs = [_finish(proc) for proc in together]
    assert len(outputs) == 3
    for i in range(3):
        _assert_same_histories(tmp_path / 'alone', tmp_path / f'run{i}')
    summaries = [json.loads((tmp_path / f'run{i}' / 'summary.json').read_text())
                 for i in range(3)]
    assert len({s['ros_domain_id'] for s in summaries}) == 3


def test_a_held_domain_and_namespace_is_refused_and_a_free_one_taken(monkeypatch, tmp_path):
    monkeypatch.setattr(tempfile, 'tempdir', str(tmp_path))  # lock files of this test only
    env = {'ROS_DOMAIN_ID': '77'}
    first = claim_run('/isolation_test', env)
    try:
        with pytest.raises(DomainBusy, match='ROS_DOMAIN_ID 77 in namespace /isolation_test'):
            claim_run('/isolation_test', dict(env))
        other = claim_run('/isolation_test_2', dict(env))  # another namespace: side by side
        other.release()
    finally:
        first.release()
    again = claim_run('/isolation_test', dict(env))
    again.release()
    auto: dict[str, str] = {}
    held = claim_run('', auto, candidates=[78, 79])
    try:
        assert auto['ROS_DOMAIN_ID'] in ('78', '79')
        assert auto['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
        second: dict[str, str] = {}
        both = claim_run('', second, candidates=[78, 79])
        assert {auto['ROS_DOMAIN_ID'], second['ROS_DOMAIN_ID']} == {'78', '79'}
        with pytest.raises(DomainBusy, match='no free ROS domain'):
            claim_run('', {}, candidates=[78, 79])
        both.release()
    finally:
        held.release()


def test_the_recorder_resolves_its_topics_in_its_namespace(tmp_path):
    """Relative names and remapped ones resolve as the node's own publishers' would."""
    import rclpy
    from rclpy.node import Node
    from aeroassist_ros.bags.writer import BagWriter
    from aeroassist_ros.ros.nodes.recorder import Recorder

    ros_environment()
    context = rclpy.context.Context()
    rclpy.init(args=['--ros-args', '-r', '__ns:=/sc1', '-r', '/clock:=/sc1/clock'],
               context=context)
    try:
        node = Node('recorder', context=context)
        writer = BagWriter(tmp_path / 'bag')
        recorder = Recorder(node, writer, topics=['state/vector', '/clock', '/other/x'])
        assert recorder.wanted == {'/sc1/state/vector', '/sc1/clock', '/other/x'}
        assert recorder.clock_topic == '/sc1/clock'
        writer.close()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)


@pytest.mark.ros
@pytest.mark.slow
def test_two_namespaced_graphs_side_by_side_in_one_domain_record_every_topic(
        tmp_path, private_domain):
    from aeroassist_ros.bags.reader import BagReader
    from aeroassist_ros.core.mission.runner import run_scenario
    from aeroassist_ros.ros.contract import recorded_topics

    env = dict(os.environ, **private_domain)
    runs = {ns: _start(tmp_path / ns, env, '--namespace', ns) for ns in ('sc1', 'sc2')}
    for proc in runs.values():
        _finish(proc)
    run_scenario('case1', tmp_path / 'core', [SHORT[1]])
    _assert_same_histories(tmp_path / 'sc1', tmp_path / 'sc2')
    core = read_histories(tmp_path / 'core' / 'histories.npz')
    graph = read_histories(tmp_path / 'sc1' / 'histories.npz')
    for key in [k for k in core if k.startswith(('state/', 'control/'))]:
        np.testing.assert_array_equal(graph[key], core[key], err_msg=key)  # as test_graph
    for ns in runs:
        summary = json.loads((tmp_path / ns / 'summary.json').read_text())
        assert summary['namespace'] == f'/{ns}' and summary['completed'] is True
        assert summary['ros_domain_id'] == int(private_domain['ROS_DOMAIN_ID'])
        with BagReader(tmp_path / ns / 'bag') as reader:
            counts = {topic: info.message_count for topic, info in reader.topics.items()}
        # /clock, /tf and /tf_static are remapped into the namespace
        expected = {f'/{ns}{t}' if t in ('/clock', '/tf', '/tf_static') else t
                    for t in recorded_topics(f'/{ns}')}
        # every topic of the graph in its namespace (guidance/path: optimal scenarios only)
        assert set(counts) == expected - {f'/{ns}/guidance/path'}
        for topic in ('state/vector', 'clock', 'state/odometry', 'state/navsat',
                      'state/flight', 'tf'):
            assert counts[f'/{ns}/{topic}'] == 31, topic
        assert counts[f'/{ns}/tf_static'] == 1
        for topic in ('controls', 'guidance/commands'):
            assert counts[f'/{ns}/{topic}'] == 30, topic


@pytest.mark.ros
def test_every_graph_node_reports_on_diagnostics(tmp_path, private_domain):
    """REP-107: /diagnostics carries each node's status, named by its fully qualified name."""
    import threading

    from diagnostic_msgs.msg import DiagnosticArray
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from aeroassist_ros.ros.contract import diagnostics_qos

    ros_environment()
    context = rclpy.context.Context()
    rclpy.init(context=context, domain_id=int(private_domain['ROS_DOMAIN_ID']))
    seen: dict[str, set[int]] = {}
    try:
        node = Node('diagnostics_monitor', context=context)
        node.create_subscription(
            DiagnosticArray, '/diagnostics',
            lambda msg: [seen.setdefault(s.name, set()).add(s.level[0]) for s in msg.status],
            diagnostics_qos())
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        done = threading.Event()
        spinner = threading.Thread(target=lambda: [executor.spin_once(timeout_sec=0.05)
                                                   for _ in iter(done.is_set, True)])
        spinner.start()
        try:
            # 60 s of flight (not the 3 s of the others): the dynamics node, the lockstep's
            # server, ends first; a 0.1 s lockstep can end before discovery has matched it.
            _finish(_start(tmp_path / 'run', dict(os.environ, **private_domain),
                           '--namespace', 'diag', '--set', 'inverse.duration_s=60'))
            deadline = time.monotonic() + 5.0
            while len(seen) < 3 and time.monotonic() < deadline:
                time.sleep(0.05)
        finally:
            done.set()
            spinner.join()
        node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
    for name in ('trajectory_planner', 'inverse_simulation', 'dynamics'):
        assert 0 in seen.get(f'/diag/{name}', set()), seen  # level OK at least once


@pytest.mark.ros
@pytest.mark.slow
def test_a_stalled_observer_on_every_view_costs_the_run_nothing(tmp_path, private_domain):
    """A hung subscriber (reliable, keep-all, SIGSTOPped once matched) on every view."""
    from aeroassist_ros.bags.reader import BagReader
    from aeroassist_ros.ros.contract import VIEWS

    env = dict(os.environ, **private_domain)
    bench = Path(__file__).resolve().parents[1] / 'bench' / 'bench_observer.py'
    observer = subprocess.Popen([sys.executable, str(bench), '--stall', *VIEWS], env=env,
                                stdout=subprocess.PIPE, text=True)
    try:
        run = subprocess.Popen(
            [str(BIN / 'aeroassist'), 'run', 'case1', '--set', 'inverse.duration_s=200',
             '--out', str(tmp_path / 'run'), '--quiet', '--no-report'], env=env, text=True,
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        _finish(run)
        assert observer.poll() is None  # it was there, hung, the whole run
        assert observer.stdout is not None
        assert observer.stdout.readline().startswith(f'stalled on {len(VIEWS)} topics')
    finally:
        observer.kill()  # stopped: only SIGKILL ends it
        observer.wait(10)
    summary = json.loads((tmp_path / 'run' / 'summary.json').read_text())
    assert summary['completed'] and summary['bag_complete']
    with BagReader(tmp_path / 'run' / 'bag') as reader:
        counts = {topic: info.message_count for topic, info in reader.topics.items()}
    for topic in ('/state/odometry', '/state/navsat', '/state/flight', '/state/vector', '/tf'):
        assert counts[topic] == 2001, topic  # the recorder got every message
    assert counts['/guidance/commands'] == counts['/controls'] == 2000
