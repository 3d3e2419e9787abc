# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Shared fixtures: an isolated ROS 2 environment per test session, node processes, waits.

Before any test runs, the session gets its own compile cache (``AEROASSIST_CACHE_DIR`` in a
temporary directory, removed at the end, shared by every test and node process of the session;
``AEROASSIST_TEST_CACHE_DIR=DIR`` keeps one between sessions instead: the user's own cache is
never read or written by the tests), its own ``ROS_DOMAIN_ID`` (derived from the pid and
reserved with a lock file, so parallel sessions on one machine never share a domain; always
<= 232 as Fast DDS requires), a ``ROS_LOG_DIR`` in a temporary directory, discovery limited to
this machine, and the virtual environment as the ament prefix. Processes started from the tests
inherit it.

Fixtures:

- ``rng``: a numpy generator seeded from the test's own id, so a test draws the same samples
  whatever runs before it (no module-level generators);
- ``wait_for(condition, timeout, message)``: poll until ``condition()`` is true, else fail with
  ``message`` (never a fixed sleep);
- ``node_processes``: start a Python module as a node process (``start('pkg.mod', *args)``),
  read its merged output, signal, stop or kill it; everything still running at the end of the
  test is stopped (SIGINT, then SIGKILL), and the shared-memory segments that killed processes
  leave behind are removed with Fast DDS's own cleaner (:func:`fastdds_shm_clean`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from typing import Any, IO
import zlib

from aeroassist_ros.ros.isolation import lock_domain
import numpy as np
import pytest


def _test_domains() -> list[int]:
    """
    Domain ids tests may take: 141-232 and 1-99 (100-140 are left for interactive work).

    ``AEROASSIST_TEST_DOMAINS`` (e.g. ``80-119`` or ``10-19,30``) narrows them, for machines
    where other work uses fixed ids without taking the lock files.
    """
    spec = os.environ.get('AEROASSIST_TEST_DOMAINS', '').strip()
    if not spec:
        return list(range(141, 233)) + list(range(1, 100))
    domains: list[int] = []
    for item in spec.split(','):
        low, _, high = item.strip().partition('-')
        domains += range(int(low), int(high or low) + 1)
    if not domains or not all(0 <= d <= 232 for d in domains):
        raise pytest.UsageError(f'AEROASSIST_TEST_DOMAINS={spec!r}: ids must be in 0-232')
    return domains


_TEST_DOMAINS = _test_domains()
_session: dict[str, Any] = {}


def _reserve_domain_id() -> int:
    start = os.getpid() % len(_TEST_DOMAINS)
    for offset in range(len(_TEST_DOMAINS)):
        domain = _TEST_DOMAINS[(start + offset) % len(_TEST_DOMAINS)]
        lock = lock_domain(domain)
        if lock is not None:
            _session['domain_lock'] = lock  # held for the whole session
            return domain
    return _TEST_DOMAINS[start]


@pytest.fixture
def private_domain():
    """Reserve another ROS domain id for one test (a killed node stays listed for seconds)."""
    taken = int(os.environ['ROS_DOMAIN_ID'])
    # From the top of each range, away from where the sessions' picks start.
    order = ([*range(232, 140, -1), *range(99, 0, -1)]
             if not os.environ.get('AEROASSIST_TEST_DOMAINS') else _TEST_DOMAINS[::-1])
    for domain in order:
        if domain == taken:
            continue
        lock = lock_domain(domain)
        if lock is None:
            continue
        yield {'ROS_DOMAIN_ID': str(domain)}
        lock.close()
        return
    pytest.skip('no free ROS domain id')


def pytest_configure(config: pytest.Config) -> None:
    """Isolate the session's ROS 2 traffic and logs before any node starts."""
    if 'domain_id' in _session:
        return
    _session['domain_id'] = _reserve_domain_id()
    _session['log_dir'] = tempfile.mkdtemp(prefix='aeroassist_ros-log-')
    kept = os.environ.get('AEROASSIST_TEST_CACHE_DIR')
    if kept:
        Path(kept).mkdir(parents=True, exist_ok=True)
        os.environ['AEROASSIST_CACHE_DIR'] = kept
    else:
        _session['cache_dir'] = tempfile.mkdtemp(prefix='aeroassist_ros-cache-')
        os.environ['AEROASSIST_CACHE_DIR'] = _session['cache_dir']
    os.environ['ROS_DOMAIN_ID'] = str(_session['domain_id'])
    os.environ['ROS_LOG_DIR'] = _session['log_dir']
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    os.environ.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ['PYTHONUNBUFFERED'] = '1'


def pytest_unconfigure(config: pytest.Config) -> None:
    """Remove the session's log directory and release its domain id."""
    shutil.rmtree(_session.pop('log_dir', ''), ignore_errors=True)
    if 'cache_dir' in _session:
        shutil.rmtree(_session.pop('cache_dir'), ignore_errors=True)
    lock = _session.pop('domain_lock', None)
    if lock is not None:
        lock.close()


def wait_until(condition: Callable[[], Any], timeout: float, message: str = '',
               period: float = 0.02) -> Any:
    """Poll ``condition`` until it returns a true value (returned) or fail after ``timeout``."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            detail = message() if callable(message) else message
            pytest.fail(f'timed out after {timeout} s waiting for {detail or condition}')
        time.sleep(period)


def aeroassist_cli(*args: str, env: dict[str, str] | None = None, timeout: float = 240.0
                   ) -> subprocess.CompletedProcess[str]:
    """Run ``python -m aeroassist_ros.cli ARGS`` in this environment plus ``env``; captured."""
    return subprocess.run([sys.executable, '-m', 'aeroassist_ros.cli', *args],
                          capture_output=True, text=True, timeout=timeout,
                          env=dict(os.environ, **(env or {})))


def assert_histories_equal(graph: dict[str, np.ndarray], core: dict[str, np.ndarray],
                           unsent: str | None = None) -> None:
    """
    Assert that a graph run's histories are its core-only run's, key by key.

    The same operations in the same order give the same bits, except: stamps are whole
    nanoseconds on the wire (``t``, ``final_time`` to 1e-9 s); the dynamics node evaluates the
    heating model compiled (the same formulas, to 1e-10); a plan's heat rate crosses the wire
    in W/m^2 (1e-15). Keys of the core's that start with ``unsent`` may be missing from the
    graph's (the plan profiles that are NaN somewhere are not sent).
    """
    for key in core:
        if unsent is not None and key.startswith(unsent) and key not in graph:
            continue
        assert key in graph, key
        if key in ('t', 'final_time'):
            np.testing.assert_allclose(graph[key], core[key], rtol=0, atol=1e-9)
        elif key.startswith('derived/') and key.endswith(('heat_rate', 'wall_temperature')):
            np.testing.assert_allclose(graph[key], core[key], rtol=1e-10)
        elif key == 'plan/heat_rate_W_cm2':
            np.testing.assert_allclose(graph[key], core[key], rtol=1e-15)
        else:
            np.testing.assert_array_equal(graph[key], core[key], err_msg=key)


@pytest.fixture
def rng(request: pytest.FixtureRequest) -> np.random.Generator:
    """Return a generator seeded from the test's node id (same samples in any order or subset)."""
    return np.random.default_rng(zlib.crc32(request.node.nodeid.encode()))


@pytest.fixture
def wait_for() -> Callable[..., Any]:
    """Poll a condition until it holds, with a timeout (see :func:`wait_until`)."""
    return wait_until


def fastdds_shm_clean() -> bool:
    """
    Remove shared-memory segments and ports of dead processes, as ``fastdds shm clean`` does.

    Fast DDS's own tool (``tools/fastdds/shm/clean.py`` of the install) is run directly: the
    ``fastdds`` front end also imports its discovery tools, which need psutil. Only segments
    whose lock no live process holds are removed. Returns False when the tool is unavailable.
    """
    tools = Path(sys.prefix) / 'tools' / 'fastdds'
    if not (tools / 'shm' / 'clean.py').is_file():
        return False
    script = ('import sys; sys.path.insert(0, sys.argv[1]); '
              'from shm.clean import Clean; Clean().run(False)')
    result = subprocess.run([sys.executable, '-c', script, str(tools)], capture_output=True,
                            text=True, timeout=60)
    return result.returncode == 0


class NodeProcess:
    """A node process started by :class:`NodeProcesses`, its output in a log file."""

    def __init__(self, name: str, argv: Sequence[str], log_path: Path, cwd: Path,
                 env: dict[str, str]) -> None:
        self.name = name
        self.argv = list(argv)
        self.log_path = log_path
        self._log: IO[bytes] = open(log_path, 'wb')
        self.proc = subprocess.Popen(self.argv, cwd=cwd, env=env, stdout=self._log,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        self.killed = False

    @property
    def pid(self) -> int:
        return self.proc.pid

    @property
    def alive(self) -> bool:
        return self.proc.poll() is None

    @property
    def returncode(self) -> int | None:
        return self.proc.poll()

    def output(self) -> str:
        """Everything the process printed so far (stdout and stderr merged)."""
        return self.log_path.read_text(encoding='utf-8', errors='replace')

    def send_signal(self, signum: int) -> None:
        if self.alive:
            self.proc.send_signal(signum)

    def wait(self, timeout: float) -> int:
        """Exit code after the process ends; fails the test (with its output) on timeout."""
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            pytest.fail(f'{self.name} still running after {timeout} s:\n{self.output()[-4000:]}')

    def stop(self, timeout: float = 15.0, signum: int = signal.SIGINT) -> int:
        """Send ``signum`` (SIGINT) and wait for the exit code."""
        self.send_signal(signum)
        return self.wait(timeout)

    def kill(self) -> None:
        """SIGKILL (leaves shared-memory segments behind, cleaned at teardown)."""
        if self.alive:
            self.proc.kill()
            self.killed = True
        self.proc.wait(10)

    def close(self) -> None:
        if self.alive:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(5)
            except subprocess.TimeoutExpired:
                self.kill()
        self._log.close()

    def __repr__(self) -> str:
        return f'NodeProcess({self.name}, pid={self.pid}, returncode={self.returncode})'


class NodeProcesses:
    """Factory of node processes for one test (``node_processes`` fixture)."""

    def __init__(self, directory: Path) -> None:
        self.directory = directory
        self.started: list[NodeProcess] = []

    def start(self, module: str, *args: str, name: str | None = None,
              env: dict[str, str] | None = None, cwd: Path | None = None) -> NodeProcess:
        """Run ``python -m module args...`` (a script path ending in .py, or an executable)."""
        if os.path.isabs(module) and not module.endswith('.py'):
            command = [module]  # an installed executable (console script)
        else:
            command = [sys.executable, *(['-m', module] if not module.endswith('.py')
                                         else [module])]
        name = name or module.rsplit('.', 1)[-1]
        log = self.directory / f'{name}-{len(self.started)}.log'
        process = NodeProcess(name, [*command, *args], log,
                              cwd or self.directory, dict(os.environ, **(env or {})))
        self.started.append(process)
        return process

    def close(self) -> None:
        for process in reversed(self.started):
            process.close()
        if any(p.killed for p in self.started):
            fastdds_shm_clean()


@pytest.fixture
def node_processes(tmp_path: Path) -> NodeProcesses:
    """Start node processes for a test; they are stopped at its end."""
    processes = NodeProcesses(tmp_path)
    yield processes
    processes.close()
