# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Run supervision: start node processes, check readiness, relay logs, stop them in order.

A run is a list of :class:`ChildSpec` (a module or a command each). The :class:`Supervisor`
starts them in the given order, and after each one it waits, through the ROS graph, until the
child is ready (its node is visible, and it publishes and subscribes what its
:class:`ReadySpec` lists), so that e.g. the recorder is up before the nodes it records; a child
with ``wait_ready=False`` lets the next one start at once, its readiness being checked with the
next waited-for child's (or at the end of the start-up), which saves the DDS discovery time of a
strictly sequential start. It relays every line the children print, prefixed with ``[name]``
(the supervisor's own messages, including each child's pid, with ``[supervisor]``).

The run ends when the ``main`` child exits with code 0 (finished), when any child exits
otherwise (a failure; the message names the child and its exit code or signal), when a child is
not ready within ``startup_timeout_s``, or on SIGINT/SIGTERM to the supervisor. Then the
nodes are stopped together, then the recorder(s), so that everything the others published is
recorded: SIGINT, then SIGTERM, then SIGKILL to those still running, each after
``stop_timeout_s``. The exit status of every child is reported; a run whose main child
finished still fails when another child then ends with a non-zero status (its reason names
that child and how it ended).

Children run in their own session (a Ctrl-C in the terminal reaches only the supervisor, which
stops them in order) and, on Linux, receive SIGTERM if the supervisor itself dies.

Command line: ``python -m aeroassist_ros.ros.graph.supervisor RUN.yaml`` with::

    children:
      - name: recorder
        module: aeroassist_ros.ros.nodes.recorder     # or: command: [executable, args...]
        args: [-o, bag, --all]
        role: recorder                          # recorder | main | node (default)
        ready: {node: recorder}
      - name: plant
        module: aeroassist_ros.ros.nodes.demo
        args: [plant, --steps, '1000']
        role: main
        ready: {node: plant, publishes: [/state], subscribes: [/controls]}
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
import ctypes
import dataclasses
import os
from pathlib import Path
import signal
import subprocess
import sys
import threading
import time
from typing import Any, IO

from ...core.config.params import Config, ConfigError, load_yaml, param

__all__ = ['SupervisorConfig', 'ReadySpec', 'ChildSpec', 'ChildResult', 'RunResult',
           'Supervisor', 'load_run', 'main']

ROLES = ('node', 'main', 'recorder')
#: Period of the resident-memory samples of the children [s].
_SAMPLE_PERIOD_S = 0.25


@dataclasses.dataclass(frozen=True)
class SupervisorConfig(Config):
    """Timeouts of the supervisor."""

    KIND = 'supervisor configuration'

    startup_timeout_s: float = param(
        60.0, unit='s', minimum=0.1, maximum=3600.0,
        description='Longest wait for a started child to be ready')
    stop_timeout_s: float = param(
        10.0, unit='s', minimum=0.1, maximum=600.0,
        description='Wait after each stop signal (SIGINT, SIGTERM) before the next one')
    poll_period_s: float = param(0.05, unit='s', minimum=0.001, maximum=10.0,
                                 description='Period of the checks on the children')


@dataclasses.dataclass(frozen=True)
class ReadySpec:
    """
    When a child counts as ready: its node is in the graph with these endpoints.

    ``namespace`` is the node's (``/`` for the root); topic names are absolute (fully
    qualified), so two runs in different namespaces of one domain are told apart.
    """

    node: str
    publishes: tuple[str, ...] = ()
    subscribes: tuple[str, ...] = ()
    namespace: str = '/'


@dataclasses.dataclass(frozen=True)
class ChildSpec:
    """One child process of a run."""

    name: str
    argv: tuple[str, ...]
    role: str = 'node'
    ready: ReadySpec | None = None
    env: tuple[tuple[str, str], ...] = ()
    #: Wait until this child is ready before starting the next one (False: start the next at
    #: once and check this one's readiness with the others').
    wait_ready: bool = True

    @classmethod
    def module(cls, name: str, module: str, *args: str, **kwargs: Any) -> ChildSpec:
        """Child that runs ``python -m module args`` with this interpreter."""
        return cls(name, (sys.executable, '-m', module, *args), **kwargs)


@dataclasses.dataclass(frozen=True)
class ChildResult:
    """How a child ended."""

    name: str
    returncode: int | None
    #: 'exited' (by itself), 'stopped' (by the supervisor's signal), 'killed' (SIGKILL).
    how: str
    #: Largest resident set size seen (the kernel's VmHWM, sampled while it ran) [B].
    peak_rss_bytes: int = 0
    #: Process id.
    pid: int = 0

    def describe(self) -> str:
        """Say how the child ended, e.g. ``exited with code 0``, ``killed by SIGKILL``."""
        code = self.returncode
        if code is None:
            return 'still running'
        status = (f'killed by {signal.Signals(-code).name}' if code < 0
                  else f'exited with code {code}')
        return status if self.how == 'exited' else f"{status} after the supervisor's {self.how}"


@dataclasses.dataclass
class RunResult:
    """Outcome of a run: ``ok``, the ``reason`` it ended, and every child's result."""

    ok: bool
    reason: str
    children: list[ChildResult]

    @property
    def exit_code(self) -> int:
        """Exit code of the supervisor: 0 when the run ended cleanly, 1 otherwise."""
        return 0 if self.ok else 1


def _die_with_parent() -> None:  # pragma: no cover - runs in the child before exec
    try:
        libc = ctypes.CDLL('libc.so.6', use_errno=True)
        libc.prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


class _Child:
    def __init__(self, spec: ChildSpec, out: IO[str], err: IO[str], lock: threading.Lock):
        self.spec = spec
        env = dict(os.environ, PYTHONUNBUFFERED='1', **dict(spec.env))
        self.proc = subprocess.Popen(
            list(spec.argv), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, env=env, start_new_session=True,
            preexec_fn=_die_with_parent if sys.platform.startswith('linux') else None)
        self.how = 'exited'
        self.peak_rss_bytes = 0
        self._threads = [threading.Thread(target=self._relay, args=(stream, sink, lock),
                                          daemon=True)
                         for stream, sink in ((self.proc.stdout, out), (self.proc.stderr, err))]
        for thread in self._threads:
            thread.start()

    def _relay(self, stream: IO[bytes], sink: IO[str], lock: threading.Lock) -> None:
        for raw in iter(stream.readline, b''):
            line = raw.decode('utf-8', errors='replace').rstrip('\n')
            with lock:
                sink.write(f'[{self.spec.name}] {line}\n')
                sink.flush()
        stream.close()

    def join_output(self, timeout_s: float) -> None:
        for thread in self._threads:
            thread.join(timeout_s)

    def sample(self) -> None:
        """Update the peak resident set size from ``/proc/<pid>/status`` (Linux)."""
        try:
            with open(f'/proc/{self.proc.pid}/status', encoding='ascii') as status:
                for line in status:
                    if line.startswith('VmHWM:'):
                        self.peak_rss_bytes = max(self.peak_rss_bytes,
                                                  int(line.split()[1]) * 1024)
                        return
        except (OSError, ValueError, IndexError):
            pass  # gone, or not Linux

    def result(self) -> ChildResult:
        return ChildResult(self.spec.name, self.proc.poll(), self.how, self.peak_rss_bytes,
                           self.proc.pid)


class Supervisor:
    """
    Start, watch and stop the children of one run (see the module docstring).

    Parameters
    ----------
    children
        The children, in start order.
    config
        Timeouts.
    out, err
        Where the children's stdout and stderr lines (and the supervisor's messages) go.
    namespace
        Namespace of the supervisor's own node (the one that watches the graph).

    """

    def __init__(self, children: Sequence[ChildSpec], config: SupervisorConfig | None = None,
                 *, out: IO[str] | None = None, err: IO[str] | None = None,
                 namespace: str = '') -> None:
        names = [c.name for c in children]
        if len(set(names)) != len(names):
            raise ConfigError(f'child names must be unique: {names}')
        for child in children:
            if child.role not in ROLES:
                raise ConfigError(f'{child.name}: role {child.role!r} is not one of '
                                  f'{", ".join(ROLES)}')
        self.specs = list(children)
        self.config = config or SupervisorConfig()
        self.out = out or sys.stdout
        self.err = err or sys.stderr
        self._lock = threading.Lock()
        self._children: list[_Child] = []
        self._node: Any = None
        self._namespace = namespace

    def say(self, text: str) -> None:
        """Print a supervisor message."""
        with self._lock:
            self.err.write(f'[supervisor] {text}\n')
            self.err.flush()

    # -- readiness ------------------------------------------------------------------------------

    def _graph_node(self) -> Any:
        if self._node is None:
            from rclpy.node import Node
            self._node = Node('supervisor', namespace=self._namespace,
                              start_parameter_services=False)
        return self._node

    def missing(self, ready: ReadySpec) -> list[str]:
        """List what the ROS graph still lacks for ``ready`` to hold (empty when ready)."""
        node = self._graph_node()
        namespace = ready.namespace or '/'
        full = f'{namespace.rstrip("/")}/{ready.node}'
        if (ready.node, namespace) not in set(node.get_node_names_and_namespaces()):
            return [f'node {full} not in the graph']

        def ours(info: Any) -> bool:
            return bool(info.node_name == ready.node and info.node_namespace == namespace)

        out = []
        for topic in ready.publishes:
            if not any(ours(i) for i in node.get_publishers_info_by_topic(topic)):
                out.append(f'{full} does not publish {topic} yet')
        for topic in ready.subscribes:
            if not any(ours(i) for i in node.get_subscriptions_info_by_topic(topic)):
                out.append(f'{full} does not subscribe to {topic} yet')
        return out

    # -- the run --------------------------------------------------------------------------------

    def run(self, stop: Any) -> RunResult:
        """Start the children, watch them until the run ends, stop them; return the outcome."""
        reason, ok = '', True
        try:
            reason, ok = self._start_all(stop)
            if not reason:
                reason, ok = self._watch(stop)
        except Exception as error:  # noqa: BLE001 - any failure still stops the children
            reason, ok = f'supervisor error: {type(error).__name__}: {error}', False
        finally:
            self.say(f'ending the run: {reason}')
            self._stop_all()
        results = [c.result() for c in self._children]
        for result in results:
            self.say(f'{result.name}: {result.describe()}')
        unclean = [f'{r.name} {r.describe()}' for r in results if r.returncode != 0]
        if ok and unclean and not stop.requested:  # ended as it should, a child did not
            reason = f'{reason}, but {"; ".join(unclean)}'
        return RunResult(ok and not unclean, reason, results)

    def _died(self) -> tuple[str, bool] | None:
        for child in self._children:
            code = child.proc.poll()
            if code is None:
                continue
            if child.spec.role == 'main' and code == 0:
                return f'{child.spec.name} finished', True
            return f'{child.spec.name} {child.result().describe()}', False
        return None

    def _start_all(self, stop: Any) -> tuple[str, bool]:
        pending: list[tuple[_Child, float]] = []
        for spec in self.specs:
            if stop.requested:
                return f'stopped by {stop.signal_name} during start-up', True
            child = _Child(spec, self.out, self.err, self._lock)
            self._children.append(child)
            self.say(f'starting {spec.name} (pid {child.proc.pid}): {" ".join(spec.argv)}')
            if spec.ready is None:
                continue
            pending.append((child, time.monotonic() + self.config.startup_timeout_s))
            if spec.wait_ready:
                ended = self._await_ready(pending, stop)
                if ended is not None:
                    return ended
                pending = []
        ended = self._await_ready(pending, stop)
        return ended if ended is not None else ('', True)

    def _await_ready(self, pending: list[tuple[_Child, float]],
                     stop: Any) -> tuple[str, bool] | None:
        """Wait until the pending children are ready; the run's end (reason, ok) otherwise."""
        pending = list(pending)
        while pending:
            ended = self._died()
            if ended is not None:
                # A main child that finished while others were still checked is not a failure.
                return ended if ended[1] else (ended[0] + ' during start-up', False)
            if stop.requested:
                return f'stopped by {stop.signal_name} during start-up', True
            for entry in list(pending):
                child, deadline = entry
                assert child.spec.ready is not None
                lacking = self.missing(child.spec.ready)
                if not lacking:
                    self.say(f'{child.spec.name} is ready')
                    pending.remove(entry)
                elif time.monotonic() > deadline:
                    return (f'{child.spec.name} not ready within '
                            f'{self.config.startup_timeout_s:g} s: ' + '; '.join(lacking)), False
            if pending:
                time.sleep(self.config.poll_period_s)
        return None

    def _watch(self, stop: Any) -> tuple[str, bool]:
        sampled = 0.0
        while True:
            if time.monotonic() - sampled >= _SAMPLE_PERIOD_S:
                sampled = time.monotonic()
                for child in self._children:
                    child.sample()
            ended = self._died()
            if ended is not None:
                return ended
            if stop.requested:
                return f'stopped by {stop.signal_name}', True
            time.sleep(self.config.poll_period_s)

    def terminate(self, timeout_s: float) -> None:
        """
        Send SIGTERM to every child still running, then wait up to ``timeout_s`` [s] for each.

        For a caller that cannot wait for the orderly stop of :meth:`run` (a second SIGINT).
        """
        for child in self._children:
            if child.proc.poll() is None:
                child.proc.send_signal(signal.SIGTERM)
        for child in self._children:
            child.proc.wait(timeout_s)

    def _stop_all(self) -> None:
        # The nodes together (each exits in about a second: stopping them one after the other
        # cost the main job seconds), then the recorder(s), so that everything the nodes
        # published is recorded.
        nodes = [c for c in reversed(self._children) if c.spec.role != 'recorder']
        recorders = [c for c in reversed(self._children) if c.spec.role == 'recorder']
        for group in (nodes, recorders):
            self._stop(group)
            for child in group:
                child.join_output(2.0)  # its last lines before the next group's
        if self._node is not None:
            self._node.destroy_node()
            self._node = None

    def _stop(self, children: list[_Child]) -> None:
        """Stop children together: SIGINT, then SIGTERM, then SIGKILL to those still running."""
        for child in children:
            child.sample()
        for signum, how in ((signal.SIGINT, 'SIGINT'), (signal.SIGTERM, 'SIGTERM'),
                            (signal.SIGKILL, 'SIGKILL')):
            running = [c for c in children if c.proc.poll() is None]
            if not running:
                return
            for child in running:
                child.how = how
                child.proc.send_signal(signum)
            deadline = time.monotonic() + self.config.stop_timeout_s
            for child in running:
                try:
                    child.proc.wait(max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    self.say(f'{child.spec.name} did not stop after {how}')


def load_run(path: str | os.PathLike[str]) -> list[ChildSpec]:
    """
    Children of a run from a YAML file (see the module docstring).

    Raises
    ------
    ConfigError
        Naming the file and the entry for a missing or malformed field.

    """
    data = load_yaml(Path(path))
    entries = data.get('children') if isinstance(data, dict) else None
    if not isinstance(entries, list) or not entries:
        raise ConfigError(f'{path}: expected a non-empty list "children"')
    children = []
    for index, entry in enumerate(entries):
        where = f'{path}: children[{index}]'
        if not isinstance(entry, dict) or 'name' not in entry:
            raise ConfigError(f'{where}: expected a mapping with a name')
        args = [str(a) for a in entry.get('args', [])]
        if 'module' in entry:
            argv = (sys.executable, '-m', str(entry['module']), *args)
        elif 'command' in entry:
            argv = (*[str(c) for c in entry['command']], *args)
        else:
            raise ConfigError(f'{where}: give a module or a command')
        ready = entry.get('ready')
        spec_ready = None if ready is None else ReadySpec(
            str(ready['node']), tuple(ready.get('publishes', ())),
            tuple(ready.get('subscribes', ())), str(ready.get('namespace', '/')))
        env = tuple((str(k), str(v)) for k, v in (entry.get('env') or {}).items())
        children.append(ChildSpec(str(entry['name']), argv, str(entry.get('role', 'node')),
                                  spec_ready, env))
    return children


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point ``python -m aeroassist_ros.ros.graph.supervisor RUN.yaml``; the exit code."""
    from .. import runtime

    parser = argparse.ArgumentParser(prog='supervisor', description='Run and supervise nodes.')
    parser.add_argument('run', type=Path, help='YAML file listing the children')
    parser.add_argument('--startup-timeout', type=float, default=None, metavar='SECONDS')
    args = parser.parse_args(argv)
    try:
        children = load_run(args.run)
        overrides = {} if args.startup_timeout is None else {
            'startup_timeout_s': args.startup_timeout}
        config = SupervisorConfig.from_mapping(overrides, source='command line')
    except ConfigError as error:
        print(f'supervisor: {error}', file=sys.stderr)
        return 2
    stop = runtime.StopRequest().install()
    runtime.init([])
    try:
        result = Supervisor(children, config).run(stop)
    finally:
        runtime.shutdown()
    print(f'[supervisor] run {"ok" if result.ok else "FAILED"}: {result.reason}',
          file=sys.stderr, flush=True)
    return result.exit_code


if __name__ == '__main__':
    sys.exit(main())
