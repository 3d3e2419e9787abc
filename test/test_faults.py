# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Faults a user meets, each with a one-line answer: a damaged cache, an unwritable folder.

(A non-finite value on the wire and a stopped node are in ``test_graph.py``, a full disk under
the recorder in ``test_recorder.py``, IPOPT's failures in ``test_plane_change.py``.)
"""

import json
import os
from pathlib import Path
import shutil
import subprocess
import sys

from conftest import aeroassist_cli
import pytest

_PROBE = """
import warnings
import casadi as ca
from aeroassist_ros.core.numerics.compiled import compile_function
warnings.simplefilter('always')
x = ca.SX.sym('x')
f = compile_function(ca.Function('fault_probe', [x], [x * x + 1.0]))
print(float(f(3.0)), f.class_name())
"""


def _probe(cache, **env):
    return subprocess.run([sys.executable, '-c', _PROBE], capture_output=True, text=True,
                          timeout=300, env=dict(os.environ, AEROASSIST_CACHE_DIR=str(cache),
                                                **env))


def _aeroassist(*args, cache=None):
    return aeroassist_cli(*args, timeout=600,
                          env=None if cache is None else {'AEROASSIST_CACHE_DIR': str(cache)})


def _damage(cache):
    entries = sorted(Path(cache).glob('*.so'))
    for entry in entries:
        entry.write_bytes(b'ELF')  # what an interrupted copy or a full disk leaves
    return entries


@pytest.mark.skipif(shutil.which('gcc') is None and shutil.which('cc') is None,
                    reason='no C compiler: nothing is compiled or cached')
def test_a_damaged_cache_entry_is_detected_and_rebuilt(tmp_path):
    cache = tmp_path / 'cache'
    first = _probe(cache)
    assert first.returncode == 0, first.stderr
    assert first.stdout.split() == ['10.0', 'External']
    assert len(_damage(cache)) == 1
    again = _probe(cache)
    assert again.returncode == 0, again.stderr
    assert again.stdout.split() == ['10.0', 'External']   # compiled again, not interpreted
    assert 'is damaged (the loader refused it' in again.stderr and 'rebuilding it' in again.stderr
    assert all(p.stat().st_size > 1000 for p in cache.glob('*.so'))
    third = _probe(cache)
    assert third.returncode == 0 and 'damaged' not in third.stderr


@pytest.mark.skipif(shutil.which('gcc') is None and shutil.which('cc') is None,
                    reason='no C compiler: nothing is compiled or cached')
def test_two_first_runs_at_once_leave_one_whole_entry(tmp_path):
    """Entries are compiled in a private temporary folder and renamed into place."""
    cache = tmp_path / 'cache'
    env = dict(os.environ, AEROASSIST_CACHE_DIR=str(cache))
    runs = [subprocess.Popen([sys.executable, '-c', _PROBE], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=env) for _ in range(3)]
    results = [(p.wait(300), *p.communicate()) for p in runs]
    for code, out, err in results:
        assert code == 0 and out.split() == ['10.0', 'External'], err
    assert [p.name for p in cache.iterdir()] == [next(cache.glob('fault_probe_*.so')).name]
    assert _probe(cache).stderr.count('damaged') == 0


@pytest.mark.skipif(shutil.which('gcc') is None and shutil.which('cc') is None,
                    reason='no C compiler: nothing is compiled or cached')
def test_a_core_only_run_rebuilds_a_damaged_cache(tmp_path):
    """The user's case: every cached library replaced by a few bytes, then a run."""
    session_cache = Path(os.environ['AEROASSIST_CACHE_DIR'])
    first = _aeroassist('run', 'case1', '--core-only', '--set', 'inverse.duration_s=1',
                        '--out', str(tmp_path / 'first'), '--quiet', '--no-report')
    assert first.returncode == 0, first.stderr
    cache = tmp_path / 'cache'
    shutil.copytree(session_cache, cache)
    assert _damage(cache)
    again = _aeroassist('run', 'case1', '--core-only', '--set', 'inverse.duration_s=1',
                        '--out', str(tmp_path / 'again'), '--quiet', '--no-report', cache=cache)
    assert again.returncode == 0, again.stderr
    assert 'Traceback' not in again.stderr and 'rebuilding it' in again.stderr
    one, two = (json.loads((tmp_path / d / 'summary.json').read_text())
                for d in ('first', 'again'))
    assert one['propellant_fraction'] == two['propellant_fraction']
    assert one['max_tracking_error'] == two['max_tracking_error']


def _unwritable_folders(tmp_path):
    blocker = tmp_path / 'a_file'
    blocker.write_text('not a folder')
    cases = [(blocker / 'out', 'Not a directory')]
    if os.geteuid() != 0:
        locked = tmp_path / 'locked'
        locked.mkdir()
        locked.chmod(0o555)
        cases += [(locked, 'Permission denied'), (locked / 'out', 'Permission denied')]
    return cases


@pytest.mark.parametrize('command', [
    ['run', 'case1', '--core-only'], ['run', 'case1'], ['plan', '--delta-i-deg', '5'],
    ['analyze', 'nowhere']])
def test_an_output_folder_that_cannot_be_written_is_refused_at_start(tmp_path, command):
    for folder, reason in _unwritable_folders(tmp_path):
        result = _aeroassist(*command, '--out', str(folder))
        assert result.returncode == 2, result.stderr
        lines = result.stderr.strip().splitlines()
        assert lines == [f'aeroassist {command[0]}: --out {folder}: cannot create or write the '
                         f'output folder ({reason})'], result.stderr
        assert result.stdout == ''


def test_a_read_only_output_folder_is_refused_at_start(tmp_path):
    """A folder that exists but takes no file (a read-only file system, root or not)."""
    target = tmp_path / 'ro'
    target.mkdir()
    mounted = os.geteuid() == 0 and subprocess.run(
        ['mount', '-t', 'tmpfs', '-o', 'ro,size=64k', 'tmpfs', str(target)],
        capture_output=True).returncode == 0
    if not mounted:
        if os.geteuid() == 0:
            pytest.skip('root without mount: permissions do not stop root')
        target.chmod(0o555)
    try:
        result = _aeroassist('run', 'case1', '--core-only', '--out', str(target))
    finally:
        if mounted:
            subprocess.run(['umount', str(target)], check=True)
    assert result.returncode == 2
    reason = 'Read-only file system' if mounted else 'Permission denied'
    assert result.stderr.strip() == (f'aeroassist run: --out {target}: cannot create or write '
                                     f'the output folder ({reason})')


def test_a_full_disk_at_the_end_of_a_core_only_run_is_one_line(tmp_path, monkeypatch, capsys):
    """The run is done but its files do not fit: exit 1, the file and the reason, no traceback."""
    import errno
    from aeroassist_ros import cli
    # runner binds write_histories by name when first imported: import it before the patch,
    # or a later test's run_scenario would still write through the patched function.
    from aeroassist_ros.core.mission import histories, runner  # noqa: F401

    def full(path, histories):
        Path(path).write_bytes(b'PK')  # what a full disk leaves of the file
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))
    # The function that writes the file, where it is defined (the API's save reads it there).
    monkeypatch.setattr(histories, 'write_histories', full)
    code = cli.main(['run', 'case1', '--core-only', '--set', 'inverse.duration_s=0.5',
                     '--out', str(tmp_path / 'out'), '--quiet', '--no-report'])
    assert code == 1
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [f'aeroassist run: cannot write {tmp_path / "out" / "histories.npz"}: '
                     'No space left on device']
    assert not (tmp_path / 'out' / 'histories.npz').exists()  # no half-written file left
