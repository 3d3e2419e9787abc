# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The node graph: real nodes in separate processes, checked against the core-only run.

``aeroassist run`` starts the recorder, trajectory_planner, inverse_simulation and dynamics as
separate processes talking over DDS in the session's own ROS domain. The tests check that the
graph gives the core-only numbers (bit for bit for the states and controls: same operations in
the same order), that the bag holds every message the nodes say they published with no gap in
sim time, that three independent readers read it identically, and that a killed node, a stuck
node, SIGINT to the launcher and bad parameters all end with a clear message and a readable
bag. Short runs (20 s of sim time) keep the suite fast.
"""

import json
import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time
import types

from aeroassist_ros.bags.histories import read_graph_bag
from aeroassist_ros.bags.reader import BagReader
from aeroassist_ros.core.config.params import ConfigError, load_yaml
from aeroassist_ros.core.mission.histories import read_histories
from aeroassist_ros.core.mission.runner import run_scenario
from aeroassist_ros.core.mission.scenarios import list_scenarios, load_scenario
from aeroassist_ros.ros import contract
from aeroassist_ros.ros.convert import VEHICLE_CONTROLS_FIELDS, VEHICLE_STATE_FIELDS
from aeroassist_ros.ros.graph.run import NODE_CONFIGS, split_overrides
from conftest import aeroassist_cli, assert_histories_equal
import numpy as np
import pytest

pytestmark = pytest.mark.ros
ROOT = Path(__file__).resolve().parents[1]
SHORT = 'inverse.duration_s=20'
#: A truth model with every kind of error (core/mission/truth.py).
TRUTH = ['truth.density_scale=1.1', 'truth.density_perturbation.sigma=0.05',
         'truth.lift_scale=0.97', 'truth.drag_scale=1.02', 'truth.specific_impulse_scale=0.98',
         'truth.mass_error_kg=20', 'truth.initial_state_errors.speed_m_s=0.5',
         'truth.initial_state_errors.heading_deg=0.01', 'truth.thrust_misalignment.pitch_deg=0.2',
         'truth.thrust_misalignment.yaw_deg=-0.1']
DT_NS = 100_000_000
STEPS = 200
#: Topics published once per step (and once more for the final state, for the dynamics').
PER_STEP = {'/state/vector': STEPS + 1, '/clock': STEPS + 1, '/state/flight': STEPS + 1,
            '/state/odometry': STEPS + 1, '/state/navsat': STEPS + 1, '/controls': STEPS,
            '/guidance/commands': STEPS, '/tf': STEPS + 1}


_aeroassist = aeroassist_cli


@pytest.fixture(scope='module')
def runs(tmp_path_factory):
    """
    Graph and core-only runs of case1 and case1_onoff (20 s), shared by the tests.

    case1_onoff flies a 5 % denser atmosphere (the scenario key ``atmosphere``), so that its
    graph run equals its core-only run only if every node builds the scenario's atmosphere;
    case1 flies a world that is not its model (the key ``truth``: every kind of error), so that
    its graph run equals its core-only run only if the dynamics node, and it alone, flies the
    truth.
    """
    out = {}
    overrides = {'case1': [SHORT, *TRUTH], 'case1_onoff': [SHORT, 'atmosphere.density_scale=1.05']}
    for name in ('case1', 'case1_onoff'):
        base = tmp_path_factory.mktemp(name)
        sets = [arg for item in overrides[name] for arg in ('--set', item)]
        graph = _aeroassist('run', name, *sets, '--out', str(base / 'graph'), '--quiet')
        assert graph.returncode == 0, graph.stdout + graph.stderr
        run_scenario(name, base / 'core', overrides[name])
        out[name] = base
    return out


@pytest.mark.parametrize('name', ['case1', 'case1_onoff'])
def test_graph_histories_equal_the_core_only_run(runs, name):
    graph = read_histories(runs[name] / 'graph' / 'histories.npz')
    core = read_histories(runs[name] / 'core' / 'histories.npz')
    assert graph['t'].size == core['t'].size == STEPS
    assert_histories_equal(graph, core)
    if name == 'case1_onoff':
        assert np.max(core['control/pulse_frequency']) > 0.0  # pulses were integrated
    summary = json.loads((runs[name] / 'graph' / 'summary.json').read_text())
    reference = json.loads((runs[name] / 'core' / 'summary.json').read_text())
    assert summary['mode'] == 'graph' and summary['completed'] is True
    assert summary['propellant_fraction'] == reference['propellant_fraction']
    assert summary['max_tracking_error'] == reference['max_tracking_error']
    assert summary['saturated_steps'] == reference['saturated_steps']
    assert Path(summary['bag']) == runs[name] / 'graph' / 'bag'
    assert set(summary['nodes']) == set(contract.NODES)
    for node, entry in summary['nodes'].items():
        assert entry['returncode'] == 0, (node, entry)
        assert 0 < entry['peak_rss_MB'] < 300, (node, entry)


def test_the_bag_holds_every_message_published_without_gaps(runs):
    bag = runs['case1'] / 'graph' / 'bag'
    graph_bag = read_graph_bag(bag)
    assert graph_bag.complete
    published: dict[str, int] = {}
    for node in contract.NODES[1:]:
        status = graph_bag.statuses[node]
        for key, value in status.values.items():
            if key.startswith('published/'):
                topic = '/' + key[len('published/'):]
                published[topic] = published.get(topic, 0) + int(value)
        published['/status'] += 1  # the last status counts the ones before it
    counts = graph_bag.counts
    for topic, expected in PER_STEP.items():
        assert counts[topic] == expected == published[topic], topic
    assert counts == published
    assert set(counts) == set(contract.recorded_topics()) - {'/guidance/path'}
    with BagReader(bag) as reader:
        for topic in PER_STEP:
            messages = reader.read([topic])
            stamps = [_stamp(m.message) for m in messages]
            assert stamps == [k * DT_NS for k in range(PER_STEP[topic])], topic
            # log time = the header stamp (sim time); one publisher: no sequence gap
            assert [m.log_time_ns for m in messages] == stamps, topic
            sequences = [m.sequence for m in messages]
            assert sequences == list(range(sequences[0], sequences[0] + len(messages))), topic


def _stamp(msg):
    if hasattr(msg, 'transforms'):  # tf2_msgs/TFMessage: its transform's
        msg = msg.transforms[0]
    stamp = msg.clock if hasattr(msg, 'clock') else msg.header.stamp
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def _values(msg, fields):
    """Return the float64 ``fields`` of a decoded typed message, as an array."""
    return np.array([getattr(msg, name) for name in fields], dtype=float)


def test_the_bag_reads_back_identically_with_three_readers(runs):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import get_types_from_msg, get_typestore, Stores

    from aeroassist_msgs.msg import (FlightOutputs, GuidanceCommands, VehicleControls,
                                     VehicleState)

    bag = runs['case1_onoff'] / 'graph' / 'bag'
    # The typed messages, field by field (every field but the header, in order).
    fields = {topic: [name for name in kind.get_fields_and_field_types() if name != 'header']
              for topic, kind in (('/state/vector', VehicleState), ('/controls', VehicleControls),
                                  ('/state/flight', FlightOutputs),
                                  ('/guidance/commands', GuidanceCommands))}
    topics = tuple(fields)

    def plain(value):
        return [plain(v) for v in value] if isinstance(value, (list, tuple, np.ndarray)) \
            else value

    def rows(messages):
        out = {}
        for topic, msg in messages:
            if topic not in topics:
                continue
            values = tuple((name, plain(getattr(msg, name))) for name in fields[topic])
            out.setdefault(topic, []).append((_stamp(msg), values))
        return out

    with BagReader(bag) as reader:
        ours = rows((m.topic, m.message) for m in reader.messages())
        counts = {t: i.message_count for t, i in reader.topics.items()}
        mcap_path = reader.mcap_path
    with open(mcap_path, 'rb') as f:  # 1. mcap + mcap_ros2
        mcap = rows((channel.topic, msg) for _, channel, _, msg in
                    make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages())
    store = get_typestore(Stores.EMPTY)  # 2. rosbags, from the definitions stored in the bag
    with Reader(bag) as rosbags_reader:
        definitions = {}
        for connection in rosbags_reader.connections:
            definitions.update(get_types_from_msg(connection.msgdef.data, connection.msgtype))
        store.register(definitions)
        decoded = [(connection.topic, store.deserialize_cdr(raw, connection.msgtype))
                   for connection, _, raw in rosbags_reader.messages()]
        assert {c.topic: c.msgcount for c in rosbags_reader.connections} == counts
    theirs = rows(decoded)
    assert set(ours) == set(topics)
    for topic in topics:
        assert mcap[topic] == ours[topic] == theirs[topic], topic
    assert len(ours['/state/vector']) == STEPS + 1


def test_the_state_views_in_the_bag_are_the_state_vector(runs):
    """Odometry, NavSatFix and the flight vector (serialized by codecs) match state/vector."""
    from aeroassist_ros.core.earth.attitude import dcm_from_quaternion
    from scipy.spatial.transform import Rotation

    by_topic = {}
    with BagReader(runs['case1'] / 'graph' / 'bag') as reader:
        for m in reader.messages(['/state/vector', '/state/odometry', '/state/navsat',
                                  '/state/flight']):
            by_topic.setdefault(m.topic, {})[_stamp(m.message)] = m.message
    states = by_topic['/state/vector']
    assert set(states) == set(by_topic['/state/odometry']) == set(by_topic['/state/navsat'])
    for stamp in sorted(states)[::37]:
        x = np.array([getattr(states[stamp], name) for name in VEHICLE_STATE_FIELDS[:14]])
        odometry = by_topic['/state/odometry'][stamp]
        assert (odometry.header.frame_id, odometry.child_frame_id) == ('earth', 'base_link')
        p = odometry.pose.pose.position
        assert [p.x, p.y, p.z] == list(x[0:3])
        dcm_BE = np.asarray(dcm_from_quaternion(x[6:10] / np.linalg.norm(x[6:10])))
        q = odometry.pose.pose.orientation
        flu_in_earth = Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix()
        # FLU x = FRD x; FLU z = -FRD z (REP-103), in ECEF components.
        np.testing.assert_allclose(flu_in_earth[:, 0], dcm_BE[0], atol=1e-12)
        np.testing.assert_allclose(flu_in_earth[:, 2], -dcm_BE[2], atol=1e-12)
        v_B = dcm_BE @ x[3:6]
        linear = odometry.twist.twist.linear
        np.testing.assert_allclose([linear.x, linear.y, linear.z], v_B * [1, -1, -1],
                                   rtol=1e-12, atol=1e-9)
        flight = by_topic['/state/flight'][stamp]
        # aeroassist_msgs/FlightOutputs: the outputs by field name, with the vehicle's limits.
        from aeroassist_ros.ros.convert import FLIGHT_OUTPUT_FIELDS
        values = {name: getattr(flight, name) for name in FLIGHT_OUTPUT_FIELDS}
        assert (flight.heat_rate_limit, flight.wall_temperature_limit) == (50e4, 1666.0)
        assert 0 < flight.heat_rate < flight.heat_rate_limit and flight.header.frame_id == 'earth'
        navsat = by_topic['/state/navsat'][stamp]
        # NavSatFix is WGS-84 geodetic (the closed-form inverse gives the ECEF position back);
        # state/flight keeps the spherical Earth's geocentric values (same longitude).
        from aeroassist_ros.ros.convert import ecef_from_geodetic
        np.testing.assert_allclose(ecef_from_geodetic(np.radians(navsat.latitude),
                                                      np.radians(navsat.longitude),
                                                      navsat.altitude), x[0:3], rtol=0, atol=1e-6)
        assert navsat.longitude == pytest.approx(np.degrees(values['longitude']), abs=1e-12)
        assert values['latitude'] == pytest.approx(np.arctan2(x[2], np.hypot(x[0], x[1])),
                                                   abs=1e-12)
        assert values['altitude'] == pytest.approx(np.linalg.norm(x[0:3]) - 6371e3, abs=1e-6)
        assert values['speed'] == pytest.approx(np.linalg.norm(x[3:6]), rel=1e-12)


def test_tf_in_the_bag_is_the_state_vector(runs):
    """
    /tf: earth -> base_link at every state, position bit for bit, attitude q_BE with FLU.

    /tf_static: one earth -> local_enu, at the sub-vehicle point on the sphere of the state at
    step 0 (the state flown: the trimmed initial state with the truth's errors).
    """
    from aeroassist_ros.core.earth.attitude import dcm_from_quaternion
    from aeroassist_ros.core.earth.constants import EARTH_RADIUS_M
    from scipy.spatial.transform import Rotation

    by_topic = {}
    with BagReader(runs['case1'] / 'graph' / 'bag') as reader:
        info = reader.topics
        for m in reader.messages(['/state/vector', '/tf', '/tf_static']):
            by_topic.setdefault(m.topic, []).append(m)
    assert info['/tf'].type_name == info['/tf_static'].type_name == 'tf2_msgs/msg/TFMessage'
    assert info['/tf_static'].offered_qos_profiles[0]['durability'] == 'transient_local'
    states = {_stamp(m.message): m.message for m in by_topic['/state/vector']}
    transforms = {_stamp(m.message): m for m in by_topic['/tf']}
    assert set(transforms) == set(states)
    flu_from_frd = np.diag([1.0, -1.0, -1.0])  # pi about body x (REP-103)
    for stamp, state in states.items():
        (transform,) = transforms[stamp].message.transforms
        assert transforms[stamp].log_time_ns == stamp  # the recorder dates /tf by its stamp
        assert (transform.header.frame_id, transform.child_frame_id) == ('earth', 'base_link')
        t = transform.transform.translation
        assert _values(t, 'xyz').tobytes() == _values(state, VEHICLE_STATE_FIELDS[0:3]).tobytes()
        q_BE = _values(state, VEHICLE_STATE_FIELDS[6:10])
        dcm_BE = np.asarray(dcm_from_quaternion(q_BE / np.linalg.norm(q_BE)))  # ECEF -> FRD
        q = transform.transform.rotation
        assert q.w >= 0.0
        np.testing.assert_allclose(Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix(),
                                   dcm_BE.T @ flu_from_frd, rtol=0, atol=1e-12)
    (static,) = by_topic['/tf_static']
    (enu,) = static.message.transforms
    assert (enu.header.frame_id, enu.child_frame_id) == ('earth', 'local_enu')
    r0 = _values(states[0], VEHICLE_STATE_FIELDS[0:3])  # the state flown at step 0
    up = r0 / np.linalg.norm(r0)
    origin = _values(enu.transform.translation, 'xyz')
    np.testing.assert_allclose(origin, EARTH_RADIUS_M * up, rtol=1e-15, atol=1e-8)
    q = enu.transform.rotation
    ecef_from_enu = Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix()
    east = np.cross([0.0, 0.0, 1.0], up)
    np.testing.assert_allclose(ecef_from_enu, np.column_stack(
        [east / np.linalg.norm(east), np.cross(up, east / np.linalg.norm(east)), up]),
        atol=1e-12)


@pytest.mark.parametrize('name, redundant', [('case1_onoff', False), ('case3_redundant', True)])
def test_speculation_gives_the_replies_of_a_plain_responder(name, redundant):
    """Hits and misses (disturbed states) give the bytes a responder without prediction gives."""
    from aeroassist_ros.core.inverse.run import StepIntegrator, trimmed_engine
    from aeroassist_ros.core.mission.model import build_model, surface_limits
    from aeroassist_ros.ros.convert import vehicle_controls_codec, vehicle_state_codec
    from aeroassist_ros.ros.nodes.inverse import InverseResponder

    scenario = load_scenario(name, ['inverse.duration_s=4'])
    config = scenario.config.inverse
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    responders = []
    for speculating in (False, True):
        engine, x0, u0 = trimmed_engine(config, model, limits, rates)
        integrator = StepIntegrator.for_problem(config, model) if speculating else None
        responders.append(InverseResponder(engine, u0, model, integrator))
    plain, speculative = responders
    assert speculative.engine.redundant == redundant
    dynamics = StepIntegrator.for_problem(config, model)
    states = vehicle_state_codec()
    controls = vehicle_controls_codec(config.controls.thrust_mode)
    x = x0
    for k in range(plain.n_steps + 1):
        if k % 7 == 3:  # a disturbance the prediction cannot know: the next step is a miss
            x = x.copy()
            x[3] += 1e-3
        data = states.encode(k * DT_NS, [*x, dynamics.impulse_excess_Ns, float(k)])
        replies = [r.compute(data, k * DT_NS) for r in responders]
        assert replies[0] == replies[1], k
        if replies[0] is None:
            break
        assert plain.commands() == speculative.commands(), k
        speculative.speculate()
        _, u = controls.values(replies[0], 'controls')
        x = dynamics.step(x, u[:4], k * plain.dt, u[4] if plain.pulsed else 0.0)
    assert speculative.done and plain.done
    assert speculative.speculation_misses == len(range(3, plain.n_steps, 7))
    assert speculative.speculation_hits == plain.n_steps - 1 - speculative.speculation_misses
    assert not speculative.speculation_given_up


def test_speculation_gives_up_on_states_it_never_predicts():
    from aeroassist_ros.core.inverse.run import StepIntegrator, trimmed_engine
    from aeroassist_ros.core.mission.model import build_model, surface_limits
    from aeroassist_ros.ros.convert import vehicle_controls_codec, vehicle_state_codec
    from aeroassist_ros.ros.nodes.inverse import InverseResponder

    scenario = load_scenario('case1', ['inverse.duration_s=3'])
    config = scenario.config.inverse
    model = build_model(scenario.vehicle)
    limits, rates = surface_limits(scenario.vehicle)
    engine, x, u0 = trimmed_engine(config, model, limits, rates)
    dynamics = StepIntegrator.for_problem(config, model)
    responder = InverseResponder(engine, u0, model, StepIntegrator.for_problem(config, model))
    states = vehicle_state_codec()
    controls = vehicle_controls_codec(config.controls.thrust_mode)
    for k in range(responder.n_steps):
        reply = responder.compute(states.encode(k * DT_NS, [*x, 0.0, float(k)]), k * DT_NS)
        responder.speculate()
        _, u = controls.values(reply, 'controls')
        x = dynamics.step(x, u[:4], k * responder.dt)
        x[2] += 1e-6  # a dynamics the prediction does not know
    limit = InverseResponder.MISSES_TO_GIVE_UP
    assert responder.speculation_misses == limit and responder.integrator is None
    assert f'{limit} predicted states in a row differed' in responder.speculation_given_up


def test_a_bad_override_is_reported_before_any_node_starts(tmp_path):
    for item, words in (('inverse.step_s=-1', ['inverse.step_s', 'below the minimum']),
                        ('dynamics.lockstep.real_time_factor=-2',
                         ['lockstep.real_time_factor', '-2', 'below the minimum']),
                        ('inverse.no_such_key=1', ['unknown key', 'no_such_key'])):
        result = _aeroassist('run', 'case1', '--set', item, '--out', str(tmp_path / 'x'))
        assert result.returncode == 2, result.stdout + result.stderr
        for word in words:
            assert word in result.stderr, (item, result.stderr)
        assert 'starting' not in result.stderr
        assert not (tmp_path / 'x' / 'bag').exists()


def test_override_keys_go_to_the_scenario_the_nodes_or_the_run():
    scenario, nodes, graph = split_overrides([
        'inverse.duration_s=5', 'dynamics.lockstep.reply_timeout_s=1.5',
        'recorder.compression=zstd', 'graph.stop_timeout_s=3', 'vehicle_overrides.x=1'])
    assert scenario == ['inverse.duration_s=5', 'vehicle_overrides.x=1']
    assert nodes == {'dynamics': {'lockstep.reply_timeout_s': 1.5},
                     'recorder': {'compression': 'zstd'}}
    assert graph.stop_timeout_s == 3.0
    with pytest.raises(ConfigError, match='compression'):
        split_overrides(['recorder.compression=gzip'])


# -- failures: a private ROS domain each (a killed node stays listed for seconds) ------------

class _Launcher:
    """``aeroassist run`` in the background, its output in a file."""

    def __init__(self, tmp_path, env, *args):
        self.out = tmp_path / 'out'
        self.log_path = tmp_path / 'launcher.log'
        self._log = open(self.log_path, 'wb')
        self.proc = subprocess.Popen(
            [sys.executable, '-m', 'aeroassist_ros.cli', 'run', 'case1', '--out', str(self.out),
             '--set', 'dynamics.lockstep.real_time_factor=40', *args],
            stdout=self._log, stderr=subprocess.STDOUT, env=dict(os.environ, **env))

    def output(self):
        return self.log_path.read_text(encoding='utf-8', errors='replace')

    def pid_of(self, node):
        for line in self.output().splitlines():
            if line.startswith(f'[supervisor] starting {node} (pid '):
                return int(line.split('(pid ')[1].split(')')[0])
        raise AssertionError(f'no pid for {node}:\n{self.output()}')

    def wait(self, timeout=90):
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            pytest.fail(f'aeroassist run still running after {timeout} s:\n{self.output()}')
        finally:
            self._log.close()


def _running(launcher, wait_for, sim_time_s=20.0):
    def progressed():
        # The dynamics node's progress lines (about one a second) are in graph.log; the
        # console has the run's own, every few seconds.
        log = launcher.out / 'graph.log'
        text = log.read_text(encoding='utf-8', errors='replace') if log.is_file() else ''
        for line in text.splitlines():
            if line.startswith('[dynamics] [INFO] t = '):
                if float(line.split('t = ')[1].split()[0]) >= sim_time_s:
                    return True
        return launcher.proc.poll() is not None
    wait_for(progressed, 90, launcher.output)
    assert launcher.proc.poll() is None, launcher.output()


def _assert_readable_partial_bag(out):
    with BagReader(out / 'bag') as reader:
        assert reader.complete
        stamps = [_stamp(m.message) for m in reader.messages(['/state/vector'])]
    assert 10 < len(stamps) < 5001
    assert stamps == [k * DT_NS for k in range(len(stamps))]
    histories = read_histories(out / 'histories.npz')
    assert histories['t'].size in (len(stamps) - 1, len(stamps) - 2)
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['completed'] is False and summary['mode'] == 'graph'
    return summary


def test_sigint_to_the_launcher_ends_the_run_cleanly(tmp_path, private_domain, wait_for):
    launcher = _Launcher(tmp_path, private_domain)
    _running(launcher, wait_for)
    launcher.proc.send_signal(signal.SIGINT)
    assert launcher.wait() == 130, launcher.output()
    out = launcher.output()
    assert '[supervisor] ending the run: stopped by SIGINT' in out
    assert 'aeroassist run: stopped by SIGINT; the bag' in out
    assert 'is closed and readable' in out
    assert 'dynamics: stopped by SIGINT at step' in out
    for node in ('recorder', 'trajectory_planner', 'inverse_simulation'):
        assert f"[supervisor] {node}: exited with code 0 after the supervisor's SIGINT" in out
    _assert_readable_partial_bag(launcher.out)


def test_sigterm_to_a_node_ends_the_run_cleanly_naming_it(tmp_path, wait_for):
    launcher = _Launcher(tmp_path, {})
    _running(launcher, wait_for)
    os.kill(launcher.pid_of('inverse_simulation'), signal.SIGTERM)
    assert launcher.wait() == 1, launcher.output()
    out = launcher.output()
    assert '[supervisor] ending the run: inverse_simulation exited with code 0' in out
    assert "dynamics: exited with code 130 after the supervisor's SIGINT" in out
    assert 'the graph run failed: inverse_simulation exited with code 0' in out
    summary = _assert_readable_partial_bag(launcher.out)
    assert summary['nodes']['inverse_simulation']['message'].startswith('stopped by SIGTERM')


def test_killing_the_dynamics_node_ends_the_run_naming_it(tmp_path, private_domain, wait_for):
    launcher = _Launcher(tmp_path, private_domain)
    _running(launcher, wait_for)
    os.kill(launcher.pid_of('dynamics'), signal.SIGKILL)
    assert launcher.wait() == 1, launcher.output()
    out = launcher.output()
    assert '[supervisor] ending the run: dynamics killed by SIGKILL' in out
    assert 'aeroassist run: the graph run failed: dynamics killed by SIGKILL' in out
    assert 'is closed and readable' in out
    _assert_readable_partial_bag(launcher.out)
    from conftest import fastdds_shm_clean
    fastdds_shm_clean()


def test_a_stuck_inverse_simulation_times_out_naming_it(tmp_path, private_domain, wait_for):
    launcher = _Launcher(tmp_path, private_domain, '--set',
                         'dynamics.lockstep.reply_timeout_s=1.0')
    _running(launcher, wait_for)
    inverse = launcher.pid_of('inverse_simulation')
    os.kill(inverse, signal.SIGSTOP)
    try:
        wait_for(lambda: 'did not answer in time' in launcher.output()
                 or launcher.proc.poll() is not None, 60, launcher.output)
    finally:
        os.kill(inverse, signal.SIGCONT)
    assert launcher.wait() == 1, launcher.output()
    out = launcher.output()
    assert ('dynamics: inverse_simulation did not answer in time: no reply on controls for '
            'step') in out
    assert 'within 1 s' in out
    assert 'the graph run failed: dynamics exited with code 3' in out
    summary = _assert_readable_partial_bag(launcher.out)
    assert summary['nodes']['dynamics']['level'] == 'ERROR'


# -- faults injected into a node: executables that wrap the real ones --------------------------

FAULT_STEP = 30
_INJECTIONS = {
    # The inverse simulation answers step FAULT_STEP with a NaN elevator (its own check is
    # bypassed: the reply is re-encoded after compute), as a foreign or broken node would.
    'nan_reply': ('inverse_simulation', """
import numpy as np
from aeroassist_ros.ros.nodes.inverse import InverseResponder
_compute = InverseResponder.compute
def compute(self, request, stamp_ns):
    reply = _compute(self, request, stamp_ns)
    if reply is not None and self.next_step - 1 == FAULT_STEP:
        values = np.array([*self.u, self.last.thrust_command])
        values[1] = np.nan
        reply = self._controls.encode_controls(stamp_ns, values)
    return reply
InverseResponder.compute = compute
"""),
    # The dynamics node publishes the state of step FAULT_STEP with an infinite component.
    'inf_state': ('dynamics', """
import numpy as np
from aeroassist_ros.ros.convert import vehicle
_encode = vehicle.VehicleStateCodec.encode_state
def faulty(self, t_ns, x, impulse_excess_Ns, step):
    if step == FAULT_STEP:
        x = np.array(x, dtype=float)
        x[4] = np.inf
    return _encode(self, t_ns, x, impulse_excess_Ns, step)
vehicle.VehicleStateCodec.encode_state = faulty
"""),
    # The recorder's disk fills after 400 kB (partial write, then ENOSPC).
    'disk_full': ('recorder', """
import errno, os
from aeroassist_ros.bags import writer as _rec
class _SmallDisk:
    def __init__(self, raw):
        self._raw, self.room = raw, 400_000
    def write(self, view):
        if self.room <= 0:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        written = self._raw.write(view[:self.room])
        self.room -= written
        return written
    def __getattr__(self, name):
        return getattr(self._raw, name)
_opened = _rec._UnbufferedFile.__init__
def _small(self, path):
    _opened(self, path)
    self._raw = _SmallDisk(self._raw)
_rec._UnbufferedFile.__init__ = _small
"""),
}


def _executables(folder, fault):
    """Write the four nodes' executables (``AEROASSIST_GRAPH_EXECUTABLES``), one with a fault."""
    from aeroassist_ros.ros.graph.run import _MODULES
    folder.mkdir()
    faulty_node, patch = _INJECTIONS[fault]
    for node, module in _MODULES.items():
        body = f'FAULT_STEP = {FAULT_STEP}\n' + (patch if node == faulty_node else '')
        script = folder / node
        script.write_text(f'#!{sys.executable}\nimport sys\n{body}\n'
                          f'import {module} as node\nsys.exit(node.main())\n')
        script.chmod(0o755)
    return str(folder)


@pytest.mark.parametrize('fault, node, message', [
    ('nan_reply', 'dynamics',
     f'dynamics: ValueError: step {FAULT_STEP} (t = {FAULT_STEP / 10:.3f} s): controls: '
     'VehicleControls.elevator is nan: not a finite number'),
    ('inf_state', 'inverse_simulation',
     f'inverse_simulation: ValueError: step {FAULT_STEP} (t = {FAULT_STEP / 10:.3f} s): '
     'state/vector: VehicleState.v_be_e_y is inf: not a finite number'),
])
def test_a_non_finite_value_on_the_wire_ends_the_run_naming_topic_step_and_field(
        tmp_path, private_domain, fault, node, message):
    env = dict(private_domain, AEROASSIST_GRAPH_EXECUTABLES=_executables(tmp_path / 'bin', fault))
    launcher = _Launcher(tmp_path, env)
    assert launcher.wait() == 1, launcher.output()
    out = launcher.output()
    assert message in out, out
    assert f'the graph run failed: {node} exited with code 1' in out
    assert 'is closed and readable' in out
    assert 'Traceback' not in out
    # Nothing recorded before the fault is lost: every state up to the faulty step, in order,
    # and every reply before it, finite.
    with BagReader(launcher.out / 'bag') as reader:
        assert reader.complete
        states = [(_stamp(m.message), _values(m.message, VEHICLE_STATE_FIELDS))
                  for m in reader.messages(['/state/vector'])]
        controls = [(_stamp(m.message), _values(m.message, VEHICLE_CONTROLS_FIELDS))
                    for m in reader.messages(['/controls'])]
    assert [t for t, _ in states] == [k * DT_NS for k in range(FAULT_STEP + 1)]
    assert all(np.all(np.isfinite(v)) for _, v in states[:FAULT_STEP])
    assert [t for t, _ in controls][:FAULT_STEP] == [k * DT_NS for k in range(FAULT_STEP)]
    assert all(np.all(np.isfinite(v)) for _, v in controls[:FAULT_STEP])
    histories = read_histories(launcher.out / 'histories.npz')
    assert np.all(np.isfinite(histories['state/x'])) and histories['t'].size >= FAULT_STEP - 1
    summary = json.loads((launcher.out / 'summary.json').read_text())
    assert summary['completed'] is False


@pytest.mark.parametrize('disk', ['injected', 'tmpfs'])
def test_a_full_disk_under_the_recorder_ends_the_run_keeping_what_was_written(
        tmp_path, private_domain, disk):
    """
    ENOSPC while recording: the recorder stops, the run ends naming it, the bag is readable.

    ``injected``: the recorder's file refuses writes after 400 kB. ``tmpfs``: the whole output
    folder is a 1 MB tmpfs (root only), so the histories and the summary do not fit either.
    """
    env = dict(private_domain)
    if disk == 'injected':
        env['AEROASSIST_GRAPH_EXECUTABLES'] = _executables(tmp_path / 'bin', 'disk_full')
    else:
        (tmp_path / 'out').mkdir()
        if os.geteuid() != 0 or subprocess.run(
                ['mount', '-t', 'tmpfs', '-o', 'size=1m', 'tmpfs', str(tmp_path / 'out')],
                capture_output=True).returncode != 0:
            pytest.skip('mounting a tmpfs needs root')
    try:
        # Small chunks: what reaches the file before the disk fills does not depend on timing.
        launcher = _Launcher(tmp_path, env, '--set', 'recorder.chunk_size_bytes=16384')
        code = launcher.wait()
        out = launcher.output()
        assert code == 1, out
        assert 'Traceback' not in out
        # The disk may fill while the graph is still starting (a loaded machine).
        assert re.search(r'the graph run failed: recorder exited with code 1'
                         r'( during start-up)? \(recorder: ', out), out
        assert 'No space left on device: recording stopped; the ' in out
        assert 'messages written before are readable' in out
        assert 'is closed and readable' in out
        if disk == 'tmpfs':  # what did not fit is named; what did is whole
            assert 'could not write ' in out or (launcher.out / 'summary.json').is_file()
        with BagReader(launcher.out / 'bag') as reader:
            assert not reader.complete
            stamps = [_stamp(m.message) for m in reader.messages(['/state/vector'])]
            count = sum(1 for _ in reader.messages())
        metadata = load_yaml(launcher.out / 'bag' / 'metadata.yaml')
        assert metadata['rosbag2_bagfile_information']['message_count'] == count
        # Everything recorded before the disk filled is there, from the first step, in order.
        assert len(stamps) > 10 and stamps == [k * DT_NS for k in range(len(stamps))]
    finally:
        if disk == 'tmpfs':
            subprocess.run(['umount', str(tmp_path / 'out')], check=True)


# -- parameters ---------------------------------------------------------------------------------

def test_a_node_refuses_a_bad_parameter_at_start_and_on_a_later_set(node_processes, wait_for):
    for value, words in (
            ('inverse.cost.aileron_weight_1_rad2:=-1.0',  # one-sided range: the Config's reason
             ['inverse.cost.aileron_weight_1_rad2: -1.0 is below the minimum 0.0 [1/rad^2]']),
            ('inverse.step_s:=-1.0',  # two-sided range: refused by rclpy, range and unit added
             ['inverse.step_s', 'out of range', 'range [0.0001, 10]', '[s]']),
            ('lockstep.real_time_factor:=-1.0', ['lockstep.real_time_factor', 'out of range']),
            ('lockstep.reply_timeout_s:=2', ['lockstep.reply_timeout_s', "type 'INTEGER'"])):
        bad = node_processes.start('aeroassist_ros.ros.nodes.dynamics', '--ros-args', '-p',
                                   'scenario:=case1', '-p', value, name='bad')
        assert bad.wait(60) == 2, bad.output()
        assert 'dynamics: configuration error: ROS parameters of dynamics' in bad.output()
        for word in words:
            assert word in bad.output(), (word, bad.output())

    node = node_processes.start('aeroassist_ros.ros.nodes.dynamics', '--ros-args', '-p',
                                'scenario:=case1', '-p', 'recorder_subscribers:=0',
                                name='dynamics')
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    from rclpy.signals import SignalHandlerOptions

    context = rclpy.context.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    try:
        client_node = Node('parameter_client', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(client_node)
        client = AsyncParameterClient(client_node, 'dynamics')
        assert client.wait_for_services(timeout_sec=30.0), node.output()

        def call(future):
            deadline = time.monotonic() + 20.0
            while not future.done() and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.1)
            assert future.done(), node.output()
            return future.result()

        results = call(client.set_parameters([
            Parameter('lockstep.real_time_factor', value=-1.0),
            Parameter('inverse.step_s', value=0.05),
            Parameter('progress_period_s', value=5000.0),
            Parameter('lockstep.real_time_factor', value=2.5)])).results
        assert not results[0].successful and 'out of range' in results[0].reason
        assert not results[1].successful and 'read-only' in results[1].reason
        assert not results[2].successful and 'progress_period_s' in results[2].reason
        assert results[3].successful, results[3].reason
        values = call(client.get_parameters(['lockstep.real_time_factor',
                                             'inverse.step_s'])).values
        assert [values[0].double_value, values[1].double_value] == [2.5, 0.1]
        executor.shutdown(timeout_sec=0.0)
        client_node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    assert node.stop() == 130, node.output()  # stopped before its run started


def _flat(mapping, prefix=''):
    for key, value in mapping.items():
        if isinstance(value, dict):
            yield from _flat(value, f'{prefix}{key}.')
        else:
            yield prefix + key, value


def test_node_parameter_files_declare_valid_values():
    names = {f'/**/{node}' for node in contract.NODES}
    for node in contract.NODES:
        data = load_yaml(ROOT / 'config' / 'nodes' / f'{node}.yaml')
        assert set(data) == {f'/**/{node}'} and set(data) <= names
        values = dict(_flat(data[f'/**/{node}']['ros__parameters']))
        own = {p.name for p in NODE_CONFIGS[node].declarations()}
        extra = set(values) - own
        assert extra <= {'scenario', 'use_sim_time'}, (node, extra)
        config = NODE_CONFIGS[node]().with_overrides({k: v for k, v in values.items()
                                                      if k in own}, source=node)
        assert config.flat() == {**NODE_CONFIGS[node]().flat(),
                                 **{k: v for k, v in values.items() if k in own}}
        if 'scenario' in values:
            load_scenario(values['scenario'])
    scenarios = {name for name, _ in list_scenarios()}
    graph_files = {p.stem for p in (ROOT / 'config' / 'graph').glob('*.yaml')}
    assert scenarios <= graph_files, ('every scenario has its ROS parameter file '
                                      f'config/graph/<scenario>.yaml: {scenarios - graph_files}')
    for path in sorted((ROOT / 'config' / 'graph').glob('*.yaml')):
        values = load_yaml(path)['/**']['ros__parameters']
        assert values['scenario'] == path.stem and path.stem in scenarios
        load_scenario(values['scenario'], values.get('overrides'))


def test_the_contract_names_what_the_analysis_reads():
    from aeroassist_ros.bags import histories
    assert set(histories.ACHIEVED_OUTPUT) <= {
        'speed', 'altitude', 'latitude', 'inclination_change', 'angle_of_attack', 'sideslip',
        'bank_angle', 'roll_rate_law'}
    for topic in ('state/vector', 'state/flight', 'controls', 'guidance/commands', 'status',
                  'guidance/profile'):
        assert topic in contract.TOPICS
    assert contract.recorded_topics('ns')[1] == '/ns/state/vector'
    assert contract.recorded_topics()[0] == '/clock'
    assert contract.STATE_VECTOR_NAMES[-2:] == ('impulse_excess', 'step')


def test_the_compiled_heating_equals_the_core_heating():
    from aeroassist_ros.core.dynamics.common import BufferedFunction
    from aeroassist_ros.core.dynamics.outputs import heating_along, heating_function
    from aeroassist_ros.core.mission.model import build_model

    scenario = load_scenario('case1')
    model = build_model(scenario.vehicle)
    function = BufferedFunction(heating_function(scenario.vehicle, model.atmosphere))
    altitude = np.linspace(40e3, 200e3, 50)
    speed = np.linspace(3000.0, 8000.0, 50)
    heat, wall = heating_along(scenario.vehicle, model.atmosphere, altitude, speed)
    got = np.array([np.concatenate(function(h, v)) for h, v in zip(altitude, speed)])
    np.testing.assert_allclose(got[:, 0], heat, rtol=1e-10)
    np.testing.assert_allclose(got[:, 1], wall, rtol=1e-10)


# -- the launch file (ROS 2 launch is not installable here: stand-in modules) -----------------

class _Action:
    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


class _LaunchConfiguration:
    def __init__(self, name):
        self.name = name

    def perform(self, context):
        return context.launch_configurations[self.name]


def _stub_launch(monkeypatch):
    modules = {
        'launch': {'LaunchDescription': _Action},
        'launch.actions': {n: type(n, (_Action,), {}) for n in (
            'DeclareLaunchArgument', 'EmitEvent', 'OpaqueFunction', 'SetEnvironmentVariable')},
        'launch.events': {'Shutdown': type('Shutdown', (_Action,), {})},
        'launch.substitutions': {'LaunchConfiguration': _LaunchConfiguration},
        'launch_ros': {}, 'launch_ros.actions': {'Node': type('Node', (_Action,), {})}}
    for name, attributes in modules.items():
        module = types.ModuleType(name)
        module.__dict__.update(attributes)
        monkeypatch.setitem(sys.modules, name, module)


def test_the_launch_file_starts_the_graph_with_the_recorder(monkeypatch):
    import importlib.util
    _stub_launch(monkeypatch)
    monkeypatch.delenv('FASTDDS_DEFAULT_PROFILES_FILE', raising=False)
    monkeypatch.delenv('FASTRTPS_DEFAULT_PROFILES_FILE', raising=False)
    share = str(ROOT)  # the source tree has the layout of share/aeroassist_ros
    looked_up = []
    monkeypatch.setattr('ament_index_python.packages.get_package_share_directory',
                        lambda package: looked_up.append(package) or share)
    spec = importlib.util.spec_from_file_location('aeroassist_launch',
                                                  ROOT / 'launch' / 'aeroassist.launch.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    actions = description.args[0]
    arguments = {a.args[0]: a.kwargs['default_value'] for a in actions
                 if type(a).__name__ == 'DeclareLaunchArgument'}
    assert arguments == {'scenario': 'case3_nominal', 'overrides': '', 'bag': 'bag',
                         'real_time_factor': '0.0', 'namespace': '', 'use_sim_time': 'true'}
    env = [a.args for a in actions if type(a).__name__ == 'SetEnvironmentVariable']
    assert env == [('FASTDDS_DEFAULT_PROFILES_FILE', str(ROOT / 'config' / 'fastdds.xml'))]
    opaque = next(a for a in actions if type(a).__name__ == 'OpaqueFunction')
    context = types.SimpleNamespace(launch_configurations={
        'scenario': 'case1', 'overrides': 'inverse.duration_s=20', 'bag': 'b',
        'real_time_factor': '2', 'namespace': '', 'use_sim_time': 'true'})
    nodes = opaque.kwargs['function'](context)
    # Every installed file is found through the ament index, under this package's name.
    assert looked_up and set(looked_up) == {'aeroassist_ros'}
    setup = (ROOT / 'setup.py').read_text()
    assert [n.kwargs['name'] for n in nodes] == list(contract.NODES)
    for node in nodes:
        kwargs = node.kwargs
        assert kwargs['package'] == 'aeroassist_ros'
        assert f"'{kwargs['executable']} = aeroassist_ros." in setup  # a console script
        files = [p for p in kwargs['parameters'] if isinstance(p, str)]
        assert files[0] == str(ROOT / 'config' / 'nodes' / f'{kwargs["name"]}.yaml')
        assert all(Path(f).is_file() for f in files)
        if kwargs['name'] != 'recorder':
            assert files[1] == str(ROOT / 'config' / 'graph' / 'case1.yaml')
            values = kwargs['parameters'][-1]
            assert values['scenario'] == 'case1'
            assert values['overrides'] == ['inverse.duration_s=20']
    recorder, dynamics = nodes[0].kwargs, nodes[3].kwargs
    assert recorder['arguments'][:2] == ['-o', 'b']
    assert set(contract.recorded_topics()) <= set(recorder['arguments'])
    assert dynamics['parameters'][-1]['lockstep.real_time_factor'] == 2.0
    shutdown = dynamics['on_exit'][0]
    assert type(shutdown.kwargs['event']).__name__ == 'Shutdown'
    for node in nodes:  # the root namespace: no remapping
        assert not node.kwargs['ros_arguments']
    for node in nodes[1:3]:
        assert node.kwargs['parameters'][-1]['use_sim_time'] is True
    # namespace:=/sc1 puts every node there, /clock included; the recorder records it all.
    context.launch_configurations.update(namespace='sc1', use_sim_time='false')
    nodes = opaque.kwargs['function'](context)
    for node in nodes:
        assert node.kwargs['ros_arguments'] == ['-r', '__ns:=/sc1', '-r', '/clock:=/sc1/clock',
                                                '-r', '/tf:=/sc1/tf',
                                                '-r', '/tf_static:=/sc1/tf_static']
    assert set(contract.recorded_topics('/sc1')) <= set(nodes[0].kwargs['arguments'])
    for node in nodes[1:3]:
        assert node.kwargs['parameters'][-1]['use_sim_time'] is False


def test_the_nodes_the_launch_file_describes_run_the_graph(monkeypatch, tmp_path,
                                                           private_domain, node_processes):
    """
    Start exactly the processes of the launch description, as ROS 2 launch would, and fly.

    ROS 2 launch is not installable here, so each ``Node`` action of the description (built
    with the stand-in modules) is turned into its command line the way launch_ros does:
    ``lib/aeroassist_ros/<executable> <arguments> --ros-args -r __node:=<name>
    --params-file <each file>`` and the dictionary as one more parameters file; the
    environment actions are applied, and the shutdown on the dynamics node's exit is the
    SIGINT the others get. The run must finish and leave a complete bag of every step.
    """
    import importlib.util
    from aeroassist_ros.bags.writer import dump_yaml
    _stub_launch(monkeypatch)
    monkeypatch.delenv('FASTDDS_DEFAULT_PROFILES_FILE', raising=False)
    monkeypatch.delenv('FASTRTPS_DEFAULT_PROFILES_FILE', raising=False)
    monkeypatch.setattr('ament_index_python.packages.get_package_share_directory',
                        lambda package: str(ROOT))
    spec = importlib.util.spec_from_file_location('aeroassist_launch_run',
                                                  ROOT / 'launch' / 'aeroassist.launch.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    actions = module.generate_launch_description().args[0]
    env = dict(private_domain)
    for action in actions:
        if type(action).__name__ == 'SetEnvironmentVariable':
            env[action.args[0]] = action.args[1]
    opaque = next(a for a in actions if type(a).__name__ == 'OpaqueFunction')
    bag = tmp_path / 'bag'
    context = types.SimpleNamespace(launch_configurations={
        'scenario': 'case1', 'overrides': 'inverse.duration_s=5', 'bag': str(bag),
        'real_time_factor': '0', 'namespace': '', 'use_sim_time': 'true'})
    started = {}
    for node in opaque.kwargs['function'](context):
        kwargs = node.kwargs
        files = [p for p in kwargs['parameters'] if isinstance(p, str)]
        for extra in [p for p in kwargs['parameters'] if isinstance(p, dict)]:
            path = tmp_path / f'{kwargs["name"]}.params.yaml'
            path.write_text(dump_yaml({f'/**/{kwargs["name"]}': {'ros__parameters': extra}})
                            + '\n', encoding='utf-8')
            files.append(str(path))
        executable = Path(sys.executable).with_name(kwargs['executable'])
        assert executable.is_file(), executable  # the console script pip installed
        argv = [*kwargs.get('arguments', []), '--ros-args', '-r', f'__node:={kwargs["name"]}',
                *kwargs.get('ros_arguments', []),
                *[a for f in files for a in ('--params-file', f)]]
        started[kwargs['name']] = (node_processes.start(str(executable), *argv,
                                                        name=kwargs['name'], env=env), kwargs)
    dynamics, dynamics_kwargs = started['dynamics']
    assert dynamics.wait(120) == 0, dynamics.output()
    assert type(dynamics_kwargs['on_exit'][0].kwargs['event']).__name__ == 'Shutdown'
    for name in ('trajectory_planner', 'inverse_simulation', 'recorder'):
        process = started[name][0]
        assert process.stop(30) == 0, process.output()
    with BagReader(bag) as reader:
        assert reader.complete
        stamps = [_stamp(m.message) for m in reader.messages(['/state/vector'])]
    assert stamps == [k * DT_NS for k in range(51)]


def test_an_optimal_plan_crosses_the_wire_bit_for_bit():
    """The plan the planner node publishes is the plan the other nodes rebuild, exactly."""
    from aeroassist_ros.ros.convert import joint_trajectory_from_profile
    from aeroassist_ros.ros.nodes.planner import plan_profile
    from aeroassist_ros.ros.problem import plan_of_profile
    from rclpy.serialization import deserialize_message, serialize_message
    from trajectory_msgs.msg import JointTrajectory

    rng = np.random.default_rng(5)
    time_s = np.cumsum(rng.uniform(0.01, 3.0, 400)) + 0.123456789123  # not whole nanoseconds
    plan = {key: rng.normal(size=time_s.size) for key in contract.PLAN_JOINTS.values()}
    plan.update(time_s=time_s, max_lift_to_drag=np.full(time_s.size, np.nan))
    msg = joint_trajectory_from_profile(plan_profile(plan), stamp_s=0.0)
    back = plan_of_profile(deserialize_message(serialize_message(msg), JointTrajectory))
    assert set(back) == set(contract.PLAN_JOINTS.values())  # (L/D)max (NaN) is not sent
    for key, values in back.items():
        if key == 'heat_rate_W_cm2':  # W/cm^2 -> W/m^2 on the wire and back
            np.testing.assert_allclose(values, plan[key], rtol=1e-15)
        else:
            np.testing.assert_array_equal(values, plan[key], err_msg=key)
    durations = [p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in msg.points]
    assert not np.array_equal(durations, time_s)  # what the exact `time` joint is for
    with pytest.raises(ValueError, match='lacks the plan profiles'):
        contract.plan_from_joints({'time': time_s})


def test_the_api_reads_a_graph_bag_into_the_run_of_its_directory(runs):
    """``api.load_run`` of the bag alone gives the histories the graph run wrote (same keys)."""
    from aeroassist_ros import api
    directory = runs['case1'] / 'graph'
    from_bag = api.load_run(directory / 'bag')
    written = read_histories(directory / 'histories.npz')
    assert set(written) <= set(from_bag.histories)
    for key, values in written.items():
        np.testing.assert_array_equal(from_bag.histories[key], values, err_msg=key)
    assert from_bag.propellant_fraction == pytest.approx(
        json.loads((directory / 'summary.json').read_text())['propellant_fraction'], rel=1e-12)
