# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Lockstep mechanics and run supervision, with a toy pair of nodes in separate processes.

The plant integrates x' = u with explicit Euler and owns sim time; the controller answers
u = -k x. The exact discrete solution x_k = x_0 (1 - k dt)^k is the reference.
"""

import io
import json
import signal
import sys
import threading

from aeroassist_ros.bags.reader import BagReader
from aeroassist_ros.ros.convert import nanoseconds_from_time
from aeroassist_ros.ros.graph import supervisor as sup
from aeroassist_ros.ros.nodes.demo import plant_solution
import numpy as np
import pytest
import yaml

pytestmark = pytest.mark.ros
DEMO = 'aeroassist_ros.ros.nodes.demo'
RECORDER = 'aeroassist_ros.ros.nodes.recorder'
DT_NS = 10_000_000
TOPICS = ('/state', '/controls', '/clock')


def _stamps(reader, topic):
    if topic == '/clock':
        return [nanoseconds_from_time(m.message.clock) for m in reader.messages([topic])]
    return [nanoseconds_from_time(m.message.header.stamp) for m in reader.messages([topic])]


def _values(reader, topic):
    return [(nanoseconds_from_time(m.message.header.stamp), tuple(m.message.name),
             tuple(m.message.position)) for m in reader.messages([topic])]


def _run_pair(node_processes, tmp_path, name, steps, *plant_args):
    bag = tmp_path / name
    recorder = node_processes.start(RECORDER, '-o', str(bag), *TOPICS, name=f'recorder-{name}')
    controller = node_processes.start(DEMO, 'controller', '--gain', '1.0', '--min-subscribers',
                                      '2', name=f'controller-{name}')
    result = tmp_path / f'{name}.json'
    plant = node_processes.start(DEMO, 'plant', '--steps', str(steps), '--dt', '0.01',
                                 '--min-subscribers', '2', '--clock-subscribers', '1',
                                 '--result', str(result), *plant_args, name=f'plant-{name}')
    return bag, result, recorder, controller, plant


def test_lockstep_runs_are_deterministic_and_drop_no_step(node_processes, tmp_path):
    steps = 400
    runs = []
    for name in ('a', 'b'):
        bag, result, recorder, controller, plant = _run_pair(node_processes, tmp_path, name,
                                                             steps)
        assert plant.wait(60) == 0, plant.output()
        assert controller.stop() == 0, controller.output()
        assert recorder.stop() == 0, recorder.output()
        runs.append((bag, json.loads(result.read_text())))
    (bag_a, res_a), (bag_b, res_b) = runs
    assert res_a['x'] == res_b['x'] and res_a['u'] == res_b['u']  # bit for bit
    np.testing.assert_allclose(res_a['x'], plant_solution(1.0, 1.0, 0.01, steps), rtol=1e-12)
    np.testing.assert_allclose(res_a['u'], -np.asarray(res_a['x']), rtol=0, atol=0)
    assert res_a['stale_replies'] == 0
    with BagReader(bag_a) as a, BagReader(bag_b) as b:
        assert a.complete and b.complete
        for topic in TOPICS:
            assert _stamps(a, topic) == [k * DT_NS for k in range(steps + 1)], topic
        for topic in ('/state', '/controls'):
            assert _values(a, topic) == _values(b, topic), topic
        assert [v[2][0] for v in _values(a, '/state')] == res_a['x']


def test_killing_the_controller_ends_the_run_with_a_timeout_error(
        node_processes, tmp_path, wait_for):
    bag, result, recorder, controller, plant = _run_pair(
        node_processes, tmp_path, 'kill', 1_000_000, '--log-every', '50', '--ros-args', '-p',
        'reply_timeout_s:=1.0', '-p', 'real_time_factor:=4.0')
    wait_for(lambda: 'step 150' in plant.output() or not plant.alive, 60, plant.output)
    controller.kill()
    assert plant.wait(15) == 3, plant.output()
    out = plant.output()
    assert 'plant: lockstep timeout: no reply on /controls for step' in out
    assert 'within 1 s' in out
    assert recorder.stop() == 0, recorder.output()
    with BagReader(bag) as reader:
        assert reader.complete
        states, controls = _stamps(reader, '/state'), _stamps(reader, '/controls')
    assert len(states) >= 150
    assert states == [k * DT_NS for k in range(len(states))]
    # The last state was never answered. (The reply sent just before the SIGKILL may not have
    # reached the recorder: a killed process cannot resend samples in flight.)
    assert controls == states[:len(controls)] and len(states) - len(controls) in (1, 2)
    steps_done = len(json.loads(result.read_text())['x'])
    assert steps_done == len(states) - 1


def _write_run(path, children):
    path.write_text(yaml.safe_dump({'children': children}))
    return path


def test_sigint_to_the_supervisor_stops_everything_cleanly(node_processes, tmp_path, wait_for):
    bag = tmp_path / 'bag'
    run = _write_run(tmp_path / 'run.yaml', [
        {'name': 'recorder', 'module': RECORDER, 'args': ['-o', str(bag), *TOPICS],
         'role': 'recorder', 'ready': {'node': 'recorder'}},
        {'name': 'controller', 'module': DEMO, 'args': ['controller', '--min-subscribers', '2'],
         'ready': {'node': 'controller', 'subscribes': ['/state'], 'publishes': ['/controls']}},
        {'name': 'plant', 'module': DEMO, 'role': 'main',
         'args': ['plant', '--steps', '1000000', '--min-subscribers', '2',
                  '--clock-subscribers', '1', '--log-every', '100', '--ros-args', '-p',
                  'real_time_factor:=5.0']},
    ])
    supervisor = node_processes.start('aeroassist_ros.ros.graph.supervisor', str(run),
                                      name='supervisor')
    wait_for(lambda: '[plant] ' in supervisor.output() and 'step 300' in supervisor.output()
             or not supervisor.alive, 60, supervisor.output)
    assert supervisor.stop(timeout=60) == 0, supervisor.output()
    out = supervisor.output()
    assert '[supervisor] ending the run: stopped by SIGINT' in out
    for name in ('recorder', 'controller', 'plant'):
        assert f"[supervisor] {name}: exited with code 0 after the supervisor's SIGINT" in out
    assert '[recorder] recorder: closed' in out
    # The recorder was stopped last: its closing line follows the others' last words.
    assert out.index('[recorder] recorder: closed') > out.index('[controller] controller:')
    with BagReader(bag) as reader:
        assert reader.complete
        states, controls = _stamps(reader, '/state'), _stamps(reader, '/controls')
    assert len(states) >= 300 and states == [k * DT_NS for k in range(len(states))]
    assert controls == states[:len(controls)] and len(states) - len(controls) in (0, 1)


def test_a_child_that_dies_ends_the_run_naming_it(node_processes, tmp_path):
    bag = tmp_path / 'bag'
    run = _write_run(tmp_path / 'run.yaml', [
        {'name': 'recorder', 'module': RECORDER, 'args': ['-o', str(bag), '--all'],
         'role': 'recorder', 'ready': {'node': 'recorder'}},
        {'name': 'crasher', 'command': [__import__('sys').executable, '-c',
                                        'import sys; print("about to fail"); sys.exit(4)']},
    ])
    supervisor = node_processes.start('aeroassist_ros.ros.graph.supervisor', str(run),
                                      name='supervisor')
    assert supervisor.wait(60) == 1, supervisor.output()
    out = supervisor.output()
    assert '[crasher] about to fail' in out
    assert '[supervisor] ending the run: crasher exited with code 4' in out
    assert "[supervisor] recorder: exited with code 0 after the supervisor's SIGINT" in out
    assert '[supervisor] run FAILED: crasher exited with code 4' in out
    with BagReader(bag) as reader:
        assert reader.complete


def test_run_files_and_specs_are_validated(tmp_path):
    with pytest.raises(sup.ConfigError, match='children'):
        sup.load_run(_write_run(tmp_path / 'empty.yaml', []))
    with pytest.raises(sup.ConfigError, match=r'children\[0\]: give a module or a command'):
        sup.load_run(_write_run(tmp_path / 'bad.yaml', [{'name': 'x'}]))
    with pytest.raises(sup.ConfigError, match='unique'):
        sup.Supervisor([sup.ChildSpec('a', ('true',)), sup.ChildSpec('a', ('true',))])
    with pytest.raises(sup.ConfigError, match="role 'boss'"):
        sup.Supervisor([sup.ChildSpec('a', ('true',), role='boss')])
    assert sup.ChildResult('a', -signal.SIGKILL, 'exited').describe() == 'killed by SIGKILL'


def test_terminate_sends_sigterm_to_every_running_child(wait_for):
    """What a second SIGINT to ``aeroassist run`` does: SIGTERM to every child, then a wait."""
    class NoStop:
        requested = False
        signal_name = None

    sleeper = (sys.executable, '-c', 'import time; time.sleep(120)')
    err = io.StringIO()
    supervisor = sup.Supervisor([sup.ChildSpec('a', sleeper), sup.ChildSpec('b', sleeper)],
                                out=io.StringIO(), err=err)
    outcome = []
    thread = threading.Thread(target=lambda: outcome.append(supervisor.run(NoStop())))
    thread.start()
    wait_for(lambda: '[supervisor] starting b' in err.getvalue(), 30.0, err.getvalue)
    supervisor.terminate(10.0)
    thread.join(30.0)
    assert not thread.is_alive() and len(outcome) == 1, err.getvalue()
    assert [c.returncode for c in outcome[0].children] == [-signal.SIGTERM] * 2
    assert 'killed by SIGTERM' in outcome[0].reason


def test_a_child_that_does_not_end_cleanly_is_named_in_the_reason(tmp_path):
    """The main child finishes, but another fails when stopped: the run fails and says who."""
    class NoStop:
        requested = False
        signal_name = None

    ready = tmp_path / 'ready'  # the failing child's handler is installed
    main = (sys.executable, '-c', 'import pathlib, time\n'
            f'while not pathlib.Path({str(ready)!r}).exists(): time.sleep(0.05)')
    failing = (sys.executable, '-c', 'import pathlib, signal, sys, time; '
               'signal.signal(signal.SIGINT, lambda *_: sys.exit(3)); '
               f'pathlib.Path({str(ready)!r}).touch(); time.sleep(60)')
    result = sup.Supervisor([sup.ChildSpec('b', failing), sup.ChildSpec('a', main, role='main')],
                            out=io.StringIO(), err=io.StringIO()).run(NoStop())
    assert not result.ok
    assert result.reason == "a finished, but b exited with code 3 after the supervisor's SIGINT"


@pytest.fixture
def ros_context():
    """Give the test process an rclpy context (in the session's isolated domain)."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    context = rclpy.context.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    yield context
    rclpy.try_shutdown(context=context)


def test_stale_replies_are_dropped_and_replies_from_the_future_rejected(ros_context):
    from aeroassist_ros.ros import lockstep
    from aeroassist_ros.ros.convert import time_from_nanoseconds
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    server_node = Node('server', context=ros_context)
    peer = Node('peer', context=ros_context)
    config = lockstep.LockstepConfig(reply_timeout_s=0.5, startup_timeout_s=20.0)
    server = lockstep.LockstepServer(server_node, {'/reply': JointState}, config)
    state = server.publisher('/request', JointState)
    reply_publisher = peer.create_publisher(JointState, '/reply', lockstep.lockstep_qos())
    peer.create_subscription(JointState, '/request', lambda msg: None, lockstep.lockstep_qos())
    server.start()

    def reply(t_ns):
        msg = JointState(name=['u'], position=[float(t_ns)])
        msg.header.stamp = time_from_nanoseconds(t_ns)
        reply_publisher.publish(msg)

    reply(0)  # stale for the step at 1 s
    reply(DT_NS * 100)
    replies = server.exchange(DT_NS * 100, [(state, JointState())])
    assert replies['/reply'].position[0] == DT_NS * 100
    assert server.stale_replies == 1
    reply(DT_NS * 300)
    with pytest.raises(lockstep.LockstepError, match='from the future'):
        server.exchange(DT_NS * 200, [(state, JointState())])
    with pytest.raises(lockstep.LockstepTimeout, match=r'no reply on /reply for step 1 .* '
                       r'within 0.5 s'):
        server.exchange(DT_NS * 400, [(state, JointState())])
    server.destroy()


def _take_into(subscription, out):
    from aeroassist_ros.ros.runtime import Inbox
    taken = Inbox.take(subscription)
    if taken is not None:
        out.append(taken[0])
    return bool(out)


def test_raw_lockstep_matches_stamps_in_place_and_checks_the_reply_stamp(ros_context):
    from aeroassist_ros.ros import convert as cv, lockstep, runtime
    from rclpy.node import Node
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState

    server_node = Node('raw_server', context=ros_context)
    peer = Node('raw_peer', context=ros_context)
    config = lockstep.LockstepConfig(reply_timeout_s=0.5, startup_timeout_s=20.0)
    server = lockstep.LockstepServer(server_node, {'/raw_reply': JointState}, config, raw=True)
    request = server.publisher('/raw_request', JointState)
    codec = cv.joint_state_codec(['u'])
    reply_publisher = peer.create_publisher(JointState, '/raw_reply', lockstep.lockstep_qos())
    # The peer reads the requests raw too; a request published as bytes arrives as those bytes.
    seen = peer.create_subscription(JointState, '/raw_request', lambda msg: None,
                                    lockstep.lockstep_qos(), raw=True)
    server.start()

    reply_publisher.publish(codec.encode(0, [0.0]))  # stale for the step below
    reply_publisher.publish(codec.encode(DT_NS * 100, [2.5]))
    sent = codec.encode(DT_NS * 100, [7.0])
    replies = server.exchange(DT_NS * 100, [(request, sent)])
    assert isinstance(replies['/raw_reply'], bytes)
    assert codec.values(replies['/raw_reply'], 'reply') == (DT_NS * 100, np.array([2.5]))
    assert server.stale_replies == 1
    taken = []
    assert runtime.wait_until(lambda: _take_into(seen, taken), 5.0)
    assert taken == [sent]
    # An object reply is matched the same way (its stamp read from the wire bytes).
    msg = deserialize_message(codec.encode(DT_NS * 300, [1.0]), JointState)
    reply_publisher.publish(msg)
    with pytest.raises(lockstep.LockstepError, match='from the future'):
        server.exchange(DT_NS * 200, [(request, sent)])
    server.destroy()

    client_node = Node('raw_client', context=ros_context)

    def late(data, stamp):
        return codec.encode(stamp + 1, [0.0])
    client = lockstep.LockstepClient(client_node, '/raw_request', JointState, '/raw_answer',
                                     JointState, late, config, raw=True)
    with pytest.raises(lockstep.LockstepError, match='is stamped'):
        client._answer(codec.encode(DT_NS, [1.0]))
    client.destroy()


def test_bytes_published_by_a_codec_read_like_the_object_published(ros_context):
    from aeroassist_ros.ros import convert as cv, lockstep, runtime
    from rclpy.node import Node
    from rclpy.serialization import deserialize_message
    from rosbags.typesys import get_typestore, Stores
    from sensor_msgs.msg import JointState

    node = Node('wire', context=ros_context)
    publisher = node.create_publisher(JointState, '/wire', lockstep.lockstep_qos())
    subscription = node.create_subscription(JointState, '/wire', lambda msg: None,
                                            lockstep.lockstep_qos(), raw=True)
    assert runtime.wait_until(lambda: publisher.get_subscription_count() == 1, 10.0)
    names = ['speed', 'altitude', 'heat_rate']
    values = [7160.0, 75e3, 5.5e5]
    msg = JointState(name=names, position=values)
    msg.header.stamp = cv.time_from_nanoseconds(DT_NS * 7)
    publisher.publish(msg)
    publisher.publish(cv.joint_state_codec(names).encode(DT_NS * 7, values))
    received = []
    assert runtime.wait_until(lambda: _take_into(subscription, received) and len(received) == 2,
                              10.0)
    from_object, from_codec = received
    assert len(from_object) == len(from_codec)
    assert deserialize_message(from_object, JointState) == deserialize_message(from_codec,
                                                                               JointState)
    store = get_typestore(Stores.LATEST)
    assert store.deserialize_cdr(from_codec, 'sensor_msgs/msg/JointState').name == names
