# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
``aeroassist run``: the node graph of a scenario in separate processes, recorded, summarized.

:func:`run_graph` validates the scenario and every ``--set`` first (nothing starts on a bad
value), then starts and supervises (:class:`~aeroassist_ros.ros.graph.supervisor.Supervisor`) the
recorder, ``trajectory_planner``, ``inverse_simulation`` and ``dynamics``, each a process of
its own talking over DDS, each checked for readiness (its node in the graph with its status
publisher) within ``graph.startup_timeout_s``. The dynamics node owns the run: when it
finishes, the others are stopped in reverse order, the recorder last, so the bag holds every
message published. A node that dies, fails or stops answering (the lockstep timeouts) ends the
run with a message naming it; SIGINT or SIGTERM ends it cleanly; in every case the bag is
closed and readable. The bag is then read back without ROS
(:func:`aeroassist_ros.bags.histories.read_graph_bag`) into the histories of a core-only
run, and the summary is computed from them by
:func:`aeroassist_ros.core.mission.summary.summarize`.

``--set`` keys: ``<node>.<parameter>`` sets a node's parameter (``dynamics.lockstep.
real_time_factor=1``, ``recorder.compression=zstd``; nodes ``recorder``,
``trajectory_planner``, ``inverse_simulation``, ``dynamics``), ``graph.<key>`` a setting of
the run itself (:class:`GraphConfig`), anything else the scenario (as ``--core-only``).

Output folder ``DIR``: ``bag/`` (rosbag2 layout, MCAP), ``summary.json`` (the core-only keys
plus ``mode: graph``, ``bag``, ``real_time_factor``, ``lockstep_steps_per_s``, ``nodes``:
each node's exit, peak memory and last status), ``histories.npz``, ``parameters.yaml`` (the
ROS parameters given to the nodes), ``graph.log`` (every line of the run).

Isolation (:mod:`.isolation`): a run in the default environment (``ROS_DOMAIN_ID`` not set)
takes a free ROS domain of its own, so any number of runs on one machine never hear each other;
with ``ROS_DOMAIN_ID`` set, the run uses that domain, and ``namespace`` (``aeroassist run
--namespace /sc1``) puts the whole graph in a namespace (every node, its topics, and ``/clock``
remapped to ``<namespace>/clock``) so that several runs share one domain side by side. The
output folder is locked too: a second run into the same ``--out`` is refused.

Children are ``python -m aeroassist_ros.ros.<module>`` with this interpreter, or, when
``AEROASSIST_GRAPH_EXECUTABLES`` names a folder (e.g. ``install/aeroassist_ros/lib/
aeroassist_ros`` of a colcon workspace), the executables found there.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
import dataclasses
import hashlib
import os
from pathlib import Path
import re
import shutil
import signal
import sys
import threading
import time
from typing import Any, IO

from .results import conclude, GraphRunError
from .supervisor import ChildSpec, ReadySpec, RunResult, Supervisor, SupervisorConfig
from ..contract import NODES, recorded_topics
from ..isolation import claim_run, DomainBusy, lock_file
from ..nodes.dynamics import DynamicsNodeConfig
from ..nodes.inverse import InverseNodeConfig
from ..nodes.planner import PlannerNodeConfig
from ..nodes.recorder import RecorderConfig
from ...bags.writer import dump_yaml
from ...core.config.params import Config, ConfigError, param, parse_assignments
from ...core.config.resources import config_dir
from ...core.mission.scenarios import load_scenario, Scenario

__all__ = ['GraphConfig', 'NODE_CONFIGS', 'GraphRunError', 'split_overrides', 'run_graph',
           'graph_children', 'dds_environment', 'normalize_namespace', 'namespace_arguments']

#: Node -> the Config of its own parameters (``--set <node>.<key>=<value>``).
NODE_CONFIGS: dict[str, type[Config]] = {
    'recorder': RecorderConfig, 'trajectory_planner': PlannerNodeConfig,
    'inverse_simulation': InverseNodeConfig, 'dynamics': DynamicsNodeConfig}
#: Node -> module of its executable.
_MODULES = {'recorder': 'aeroassist_ros.ros.nodes.recorder',
            'trajectory_planner': 'aeroassist_ros.ros.nodes.planner',
            'inverse_simulation': 'aeroassist_ros.ros.nodes.inverse',
            'dynamics': 'aeroassist_ros.ros.nodes.dynamics'}
#: Environment of the children: plain one-line log messages.
_CHILD_ENV = {'RCUTILS_CONSOLE_OUTPUT_FORMAT': '[{severity}] {message}',
              'RCUTILS_COLORIZED_OUTPUT': '0'}


@dataclasses.dataclass(frozen=True)
class GraphConfig(Config):
    """Settings of a graph run itself (``--set graph.<key>=<value>``)."""

    KIND = 'graph run settings'

    startup_timeout_s: float = param(
        120.0, unit='s', minimum=1.0, maximum=3600.0,
        description='Longest wait for a started node to appear with its status publisher')
    stop_timeout_s: float = param(
        10.0, unit='s', minimum=0.1, maximum=600.0,
        description='Wait after each stop signal (SIGINT, then SIGTERM) before the next one')


def split_overrides(overrides: Sequence[str] | None
                    ) -> tuple[list[str], dict[str, dict[str, Any]], GraphConfig]:
    """
    Split ``--set`` items into (scenario items, node parameters by node, graph settings).

    Node parameters and graph settings are validated here (before anything starts).

    Raises
    ------
    ConfigError
        Naming the key, the value and the reason.

    """
    scenario_items: list[str] = []
    nodes: dict[str, dict[str, Any]] = {}
    graph: dict[str, Any] = {}
    for item in overrides or []:
        head = item.partition('=')[0].strip().split('.', 1)[0]
        if head in NODE_CONFIGS or head == 'graph':
            key, value = next(iter(parse_assignments([item], '--set').items()))
            rest = key.split('.', 1)[1] if '.' in key else ''
            (graph if head == 'graph' else nodes.setdefault(head, {}))[rest] = value
        else:
            scenario_items.append(item)
    for node, items in nodes.items():
        # Validated, and in the declared types (a ROS double parameter refuses 40 for 40.0).
        checked = NODE_CONFIGS[node]().with_overrides(items, source=f'--set {node}.*').flat()
        nodes[node] = {key: checked[key] for key in items}
    config = GraphConfig().with_overrides(graph, source='--set graph.*') if graph \
        else GraphConfig()
    return scenario_items, nodes, config


def normalize_namespace(namespace: str | None) -> str:
    """
    Return ``namespace`` as an absolute ROS namespace (``/a/b``), or '' for the root.

    Raises
    ------
    ConfigError
        When it is not a valid ROS namespace (parts of letters, digits and underscores, not
        starting with a digit).

    """
    text = (namespace or '').strip().strip('/')
    if not text:
        return ''
    if not re.fullmatch(r'[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*', text):
        raise ConfigError(f'--namespace: {namespace!r} is not a ROS namespace (parts of '
                          'letters, digits and underscores separated by /, not starting with '
                          'a digit)')
    return f'/{text}'


def namespace_arguments(namespace: str) -> list[str]:
    """
    ``--ros-args`` items that put a node in ``namespace`` ([] for '').

    ``/clock``, ``/tf`` and ``/tf_static`` included: two graphs side by side each have their
    own sim time and their own ``earth`` -> ``base_link``.
    """
    if not namespace:
        return []
    return ['-r', f'__ns:={namespace}',
            *[item for topic in ('clock', 'tf', 'tf_static')
              for item in ('-r', f'/{topic}:={namespace}/{topic}')]]


def _executable(node: str) -> tuple[str, ...]:
    folder = os.environ.get('AEROASSIST_GRAPH_EXECUTABLES')
    if folder:
        return (str(Path(folder) / node),)
    return (sys.executable, '-m', _MODULES[node])


def graph_children(bag_dir: Path, parameters_file: Path, scenario: Scenario,
                   namespace: str = '') -> list[ChildSpec]:
    """List the four children of a graph run, in start order (recorder first)."""
    nodes_dir = config_dir() / 'nodes'
    graph_file = config_dir() / 'graph' / f'{scenario.name}.yaml'

    def ros_args(node: str) -> list[str]:
        files = [nodes_dir / f'{node}.yaml']
        if graph_file.is_file():
            files.append(graph_file)
        files.append(parameters_file)
        return ['--ros-args', *[a for f in files for a in ('--params-file', str(f))],
                *namespace_arguments(namespace)]

    env = tuple(_CHILD_ENV.items())
    node_namespace = namespace or '/'
    recorder = ChildSpec(
        'recorder', (*_executable('recorder'), '-o', str(bag_dir), *recorded_topics(namespace),
                     '--from-copies', '--custom', f'scenario={scenario.name}',
                     *ros_args('recorder')),
        role='recorder', ready=ReadySpec('recorder', namespace=node_namespace), env=env)
    children = [recorder]
    for node in NODES[1:]:
        # Started together once the recorder is up (their inputs come through transient-local
        # topics and waits with timeouts, so their order does not matter), each checked for
        # readiness: in the graph with its status publisher.
        children.append(ChildSpec(node, (*_executable(node), *ros_args(node)),
                                  role='main' if node == 'dynamics' else 'node',
                                  ready=ReadySpec(node, publishes=(f'{namespace}/status',),
                                                  namespace=node_namespace), env=env,
                                  wait_ready=False))
    return children


def dds_environment() -> dict[str, str]:
    """
    Environment variables that give the graph's processes our Fast DDS profile.

    ``FASTDDS_DEFAULT_PROFILES_FILE`` = ``config/fastdds.xml`` (fast discovery, 5 s lease,
    50 ms heartbeats), unless the user set a profile file already.
    """
    if os.environ.get('FASTDDS_DEFAULT_PROFILES_FILE') or os.environ.get(
            'FASTRTPS_DEFAULT_PROFILES_FILE'):
        return {}
    return {'FASTDDS_DEFAULT_PROFILES_FILE': str(config_dir() / 'fastdds.xml')}


def _parameters(scenario: str, scenario_items: list[str],
                nodes: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """Build the ``ros__parameters`` file of a run: scenario and overrides, node values."""
    common: dict[str, Any] = {'scenario': scenario}
    if scenario_items:
        common['overrides'] = list(scenario_items)
    out: dict[str, Any] = {}
    for node in NODES:
        values = dict(common) if node != 'recorder' else {}
        values.update(nodes.get(node, {}))
        if values:
            out[f'/**/{node}'] = {'ros__parameters': values}
    return out


#: A node's progress line (dynamics_node): ``[dynamics] [INFO] t = 12.3 / 500.0 s (2 %), ...``.
_PROGRESS_LINE = re.compile(r'\[dynamics\] \[INFO\] t = ([0-9.]+) / ([0-9.]+) s')
#: A node's routine log line (kept in graph.log only).
_INFO_LINE = re.compile(r'\[\w+\] \[(INFO|DEBUG)\] ')


class _Sink:
    """
    Where the run's lines go: every line to ``graph.log``; to the console through ``progress``.

    The console gets the supervisor's lines, the nodes' warnings, errors and other messages,
    and the progress: the dynamics node's progress lines give the sim time to ``progress``,
    which draws the bar on a terminal and elsewhere prints its line (sim time, steps/s, ETA)
    every :data:`~aeroassist_ros.progress.LINE_PERIOD_S`. The nodes' routine INFO lines and
    their own progress lines stay in ``graph.log``.
    """

    def __init__(self, log: IO[str], progress: Any) -> None:
        self._log, self.progress = log, progress
        self._lock = threading.Lock()
        self.lines: list[str] = []
        #: Why graph.log stopped (a full disk), None while it is written.
        self.log_error: OSError | None = None

    def write(self, text: str) -> int:
        with self._lock:
            self._write_log(text)
            lines = text.splitlines()
            self.lines.extend(lines)
            del self.lines[:-200]
            for line in lines:
                self._console(line)
        return len(text)

    def _console(self, line: str) -> None:
        progress = self.progress
        if progress.quiet:
            return
        match = _PROGRESS_LINE.match(line)
        if match is not None:
            if progress.phase_name != 'lockstep':
                progress.phase('lockstep', total_s=float(match.group(2)))
            # The bar (a terminal) or a line every period_s (elsewhere) with the sim time,
            # steps/s and ETA; graph.log keeps the node's own lines.
            progress.update(float(match.group(1)))
            return
        if _INFO_LINE.match(line):
            if 'solving the plane change' in line:
                progress.phase('planning (IPOPT)')
            elif 'engine built and trimmed' in line and progress.phase_name != 'lockstep':
                progress.phase('lockstep starting')
            return
        if progress.terminal and line.startswith('[supervisor] ') and (
                line.startswith('[supervisor] starting ') or line.endswith(' is ready')):
            return  # routine: graph.log has it; the bar says the nodes are starting
        progress.write(line)

    def _write_log(self, text: str) -> None:
        if self.log_error is not None:
            return
        try:
            self._log.write(text)
        except OSError as error:  # the run goes on; the message says the log is incomplete
            self.log_error = error

    def flush(self) -> None:
        with self._lock:
            if self.log_error is None:
                try:
                    self._log.flush()
                except OSError as error:
                    self.log_error = error

    def last_error_of(self, node: str) -> str | None:
        """Return the last line a child printed about its failure (``[node] node: ...``)."""
        prefix = f'[{node}] {node}: '
        for line in reversed(self.lines):
            if line.startswith(prefix) and not line.startswith(prefix + 'closed '):
                return line[len(f'[{node}] '):]
        return None


def _prepare_bag_dir(bag_dir: Path, say: Any) -> None:
    if not bag_dir.exists():
        return
    if (bag_dir / 'metadata.yaml').is_file() or any(bag_dir.glob('*.mcap')):
        say(f'replacing the previous bag {bag_dir}')
        shutil.rmtree(bag_dir)
        return
    raise ConfigError(f'{bag_dir} exists and is not a bag: choose another --out')


def run_graph(scenario: str, out: str | os.PathLike[str], overrides: Sequence[str] | None = None,
              *, quiet: bool = False, namespace: str = '') -> dict[str, Any]:
    """
    Run a scenario through the node graph (see the module docstring); return the summary.

    Parameters
    ----------
    scenario
        Scenario name or YAML path.
    out
        Output folder (created): ``bag/``, ``summary.json``, ``histories.npz`` ...
    overrides
        ``KEY=VALUE`` items: scenario keys, ``<node>.<parameter>`` or ``graph.<key>``.
    quiet
        Print nothing while running (everything still goes to ``graph.log``).
    namespace
        ROS namespace of the whole graph ('' for the root; see the module docstring).

    Raises
    ------
    ConfigError
        For an unknown scenario, a bad override or namespace, before any node starts.
    GraphRunError
        When the run did not finish (a node died, failed, timed out, or a stop signal); the
        bag, and the summary and histories of the steps done, are still written.

    """
    started = time.perf_counter()
    scenario_items, node_items, graph_config = split_overrides(overrides)
    loaded = load_scenario(scenario, scenario_items)
    namespace = normalize_namespace(namespace)
    name = str(Path(scenario).resolve()) if Path(scenario).suffix in ('.yaml', '.yml') \
        else scenario
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    out_key = hashlib.sha256(str(out_dir.resolve()).encode()).hexdigest()[:16]
    out_lock = lock_file(f'out-{out_key}')
    if out_lock is None:
        raise GraphRunError(f'aeroassist run: another run is writing to {out_dir}: choose '
                            'another --out')
    saved = {k: os.environ.get(k) for k in ('ROS_DOMAIN_ID', 'ROS_AUTOMATIC_DISCOVERY_RANGE')}
    try:
        claim = claim_run(namespace)
    except DomainBusy as error:
        out_lock.close()
        raise GraphRunError(f'aeroassist run: {error}') from None
    try:
        return _run_claimed(loaded, name, out_dir, scenario_items, node_items, graph_config,
                            overrides, namespace, claim, started, quiet)
    finally:
        claim.release()
        out_lock.close()
        for key, value in saved.items():  # the free domain was this run's only
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def _run_claimed(loaded: Scenario, name: str, out_dir: Path, scenario_items: list[str],
                 node_items: dict[str, dict[str, Any]], graph_config: GraphConfig,
                 overrides: Sequence[str] | None, namespace: str, claim: Any, started: float,
                 quiet: bool) -> dict[str, Any]:
    """Run the graph once its domain and output folder are held (see :func:`run_graph`)."""
    from .. import runtime
    from ...core.mission.histories import write_histories
    from ...core.mission.runner import write_summary

    from ...progress import Progress

    bag_dir = out_dir / 'bag'
    inverse = loaded.config.inverse
    progress = Progress(inverse.duration_s if loaded.kind == 'inverse' else None,
                        inverse.step_s, quiet=quiet)

    def say(text: str) -> None:
        progress.write(f'[aeroassist] {text}')

    _prepare_bag_dir(bag_dir, say)
    parameters_file = out_dir / 'parameters.yaml'
    parameters_file.write_text(dump_yaml(_parameters(name, scenario_items, node_items)) + '\n',
                               encoding='utf-8')
    env_log = os.environ.setdefault('ROS_LOG_DIR', str((out_dir / 'ros-log').resolve()))
    os.environ.update(dds_environment())  # the children inherit it; so does our own node
    children = graph_children(bag_dir, parameters_file, loaded, namespace)
    supervisor_config = SupervisorConfig(startup_timeout_s=graph_config.startup_timeout_s,
                                         stop_timeout_s=graph_config.stop_timeout_s)
    say(f'{loaded.name}: {loaded.config.description}')
    chosen = 'a free domain taken for this run' if claim.automatic else 'as set'
    say(f'graph of {len(children)} processes, bag {bag_dir}, log {out_dir / "graph.log"} '
        f'(ROS_DOMAIN_ID {claim.domain}, {chosen}; namespace {namespace or "/"}; ROS logs '
        f'{env_log})')
    say(f'to watch it: ROS_DOMAIN_ID={claim.domain} ros2 topic echo '
        f'{namespace}/state/odometry' + (
            ' (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST)' if claim.automatic else ''))
    log = open(out_dir / 'graph.log', 'w', encoding='utf-8')
    sink = _Sink(log, progress)
    progress.phase('starting the nodes (a first run compiles the engine)')
    try:
        result, stopped_by = _supervise(children, supervisor_config, sink, runtime, namespace)
    finally:
        progress.close()
        try:
            log.close()
        except OSError as error:  # a full disk: the log's end is lost, the run's result is not
            sink.log_error = sink.log_error or error
    say(f'run {"finished" if result.ok else "ended"}: {result.reason}; reading the bag')
    return conclude(loaded, out_dir, bag_dir, result, stopped_by, started, sink,
                    write_histories, write_summary, list(overrides or []),
                    {'ros_domain_id': claim.domain, 'namespace': namespace or '/'})


def _supervise(children: list[ChildSpec], config: SupervisorConfig, sink: _Sink,
               runtime: Any, namespace: str = '') -> tuple[RunResult, str | None]:
    """Run the supervisor with our own SIGINT/SIGTERM handling; (result, stopping signal)."""
    stop = runtime.StopRequest()
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    stop.install()
    own_context = False
    try:
        try:
            runtime.init([])
            own_context = True
        except RuntimeError:
            pass  # rclpy already initialized in this process
        supervisor = Supervisor(children, config, out=sink, err=sink,  # type: ignore[arg-type]
                                namespace=namespace)
        try:
            result = supervisor.run(stop)
        except KeyboardInterrupt:  # a second SIGINT: do not wait for the orderly stop
            supervisor.terminate(config.stop_timeout_s)
            raise GraphRunError('aeroassist run: interrupted twice; the nodes were sent SIGTERM '
                                '(the recorder closes the bag on SIGTERM)', 130) from None
    finally:
        if own_context:
            runtime.shutdown()
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    return result, stop.signal_name
