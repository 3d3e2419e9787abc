# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Build the interface packages of ``interfaces/`` into a prefix (the virtual environment).

``make setup`` runs it after installing the pinned ROS 2 wheels: ``aeroassist_msgs`` is
generated with rosidl (ament_cmake, CMake + Ninja) and installed into the prefix, after
``tf2_msgs`` (``interfaces/fallback/tf2_msgs``, TFMessage from its definition) where the
environment has no ``tf2_msgs`` of its own (the PyPI wheels ship none; with a ROS installation
the system's is used). A package whose sources have not changed since it was built is not built
again (a hash of its files is kept in ``share/<package>/``).

It works around the two defects of the PyPI wheels: their missing build dependencies are pinned
in ``requirements/<distro>.lock``; and their CMake export files
(``share/*/cmake/export_*__rosidl_generator_pyExport.cmake``) name the wheel builder's Python and
numpy include directories, which this script rewrites to the prefix's own interpreter before
every build (pip reinstalls them with every upgrade of a message wheel).

Usage: ``python interfaces/build.py [--prefix PREFIX] [--jobs N] [--force]`` with the prefix's
Python (default prefix: ``sys.prefix``).
"""

from __future__ import annotations

import argparse
import hashlib
import os
from pathlib import Path
import re
import shutil
import subprocess
import sys
import sysconfig
import time

HERE = Path(__file__).resolve().parent
#: The packages, in dependency order: (name, source folder, built only where missing).
PACKAGES = (('tf2_msgs', HERE / 'fallback' / 'tf2_msgs', True),
            ('aeroassist_msgs', HERE / 'aeroassist_msgs', False))
#: Name of the file, in ``share/<package>/``, holding the hash of the sources built.
HASH_FILE = '.aeroassist-source-hash'
_EXPORT_GLOB = 'share/*/cmake/export_*__rosidl_generator_pyExport.cmake'
_INCLUDE_LIST = re.compile(r'(INTERFACE_INCLUDE_DIRECTORIES\s+")([^"]*)(")')


class BuildError(RuntimeError):
    """An interface package could not be built (the message names the package and the step)."""


def python_include_dirs() -> tuple[str, str]:
    """Return the include directories of this interpreter and of its numpy (C API headers)."""
    import numpy
    include = sysconfig.get_paths()['include']
    if not (Path(include) / 'Python.h').is_file():
        raise BuildError(f'{include}/Python.h not found: the interface packages need the '
                         'Python headers (Debian: apt-get install python3-dev; pyenv and '
                         'python.org builds have them)')
    return include, numpy.get_include()


def fix_export_files(prefix: Path) -> int:
    """
    Point the message wheels' Python export targets at this interpreter's include directories.

    Each ``INTERFACE_INCLUDE_DIRECTORIES`` entry ending in ``include/pythonX.Y`` becomes this
    interpreter's include directory, each ending in ``numpy/_core/include`` (or
    ``numpy/core/include``) this numpy's. Idempotent. Returns the number of files changed.
    """
    python_include, numpy_include = python_include_dirs()

    def local(entry: str) -> str:
        if re.search(r'/include/python3\.\d+$', entry):
            return python_include
        if re.search(r'/numpy/(_core|core)/include$', entry):
            return numpy_include
        return entry

    changed = 0
    for path in sorted(prefix.glob(_EXPORT_GLOB)):
        text = path.read_text(encoding='utf-8')
        new = _INCLUDE_LIST.sub(
            lambda m: m.group(1) + ';'.join(local(e) for e in m.group(2).split(';'))
            + m.group(3), text)
        if new != text:
            path.write_text(new, encoding='utf-8')
            changed += 1
    return changed


def source_hash(source: Path) -> str:
    """SHA-256 of a package's files (names and contents), the Python version and this script."""
    digest = hashlib.sha256(sys.version.encode())
    digest.update(Path(__file__).read_bytes())
    for path in sorted(p for p in source.rglob('*') if p.is_file()):
        digest.update(str(path.relative_to(source)).encode() + b'\0' + path.read_bytes())
    return digest.hexdigest()


def _ament_prefixes(prefix: Path) -> list[Path]:
    extra = [Path(p) for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    return [prefix, *(p for p in extra if p != prefix)]


def installed_elsewhere(name: str, prefix: Path) -> Path | None:
    """Return the prefix holding package ``name`` that this script did not build, if any."""
    for root in _ament_prefixes(prefix):
        if (root / 'share' / 'ament_index' / 'resource_index' / 'packages' / name).is_file() \
                and not (root / 'share' / name / HASH_FILE).is_file():
            return root
    return None


def build_package(name: str, source: Path, prefix: Path, jobs: int) -> float:
    """Configure, build and install one package into ``prefix``; return the wall time [s]."""
    build_dir = prefix / '.interfaces-build' / name
    build_dir.mkdir(parents=True, exist_ok=True)
    bin_dir = Path(sys.executable).parent
    prefixes = os.pathsep.join(str(p) for p in _ament_prefixes(prefix))
    env = dict(os.environ, AMENT_PREFIX_PATH=prefixes, CMAKE_PREFIX_PATH=prefixes,
               PATH=f'{bin_dir}{os.pathsep}{os.environ.get("PATH", "")}')
    cmake = shutil.which('cmake', path=env['PATH'])
    if cmake is None:
        raise BuildError('cmake not found (it is pinned in requirements/<distro>.lock)')
    python = bin_dir / Path(sys.executable).name
    steps = (
        [cmake, '-S', str(source), '-B', str(build_dir), '-G', 'Ninja',
         '-DBUILD_TESTING=OFF', f'-DCMAKE_INSTALL_PREFIX={prefix}',
         f'-DPython3_EXECUTABLE={python}', '-DCMAKE_POLICY_VERSION_MINIMUM=3.10',
         '-Wno-dev'],
        [cmake, '--build', str(build_dir), '--parallel', str(jobs)],
        [cmake, '--install', str(build_dir)],
    )
    start = time.perf_counter()
    for step, command in zip(('configure', 'build', 'install'), steps):
        done = subprocess.run(command, env=env, capture_output=True, text=True)
        if done.returncode != 0:
            log = (done.stdout + done.stderr)[-6000:]
            raise BuildError(f'{name}: {step} failed (exit {done.returncode}):\n{log}')
    (prefix / 'share' / name / HASH_FILE).write_text(source_hash(source) + '\n')
    return time.perf_counter() - start


def build_all(prefix: Path, jobs: int, force: bool = False, quiet: bool = False) -> dict:
    """
    Build every package of :data:`PACKAGES` that needs it; return name -> what was done.

    The values are ``'built in X s'``, ``'up to date'`` or ``'provided by <prefix>'``.
    """
    fixed = fix_export_files(prefix)
    done: dict[str, str] = {}
    if fixed and not quiet:
        print(f'interfaces: {fixed} CMake export files of the message wheels pointed at '
              f'{sys.executable}')
    for name, source, only_if_missing in PACKAGES:
        elsewhere = installed_elsewhere(name, prefix) if only_if_missing else None
        if elsewhere is not None:
            done[name] = f'provided by {elsewhere}'
            continue
        stamp = prefix / 'share' / name / HASH_FILE
        if not force and stamp.is_file() and stamp.read_text().strip() == source_hash(source):
            done[name] = 'up to date'
            continue
        if not quiet:
            print(f'interfaces: building {name} into {prefix} ...', flush=True)
        done[name] = f'built in {build_package(name, source, prefix, jobs):.1f} s'
    if not quiet:
        print('interfaces: ' + ', '.join(f'{k} {v}' for k, v in done.items()))
    return done


def main(argv: list[str] | None = None) -> int:
    """Command line: build the interface packages into ``--prefix`` (exit 1 on failure)."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0].strip())
    parser.add_argument('--prefix', type=Path, default=Path(sys.prefix),
                        help="install prefix (default: this Python's prefix, the venv)")
    parser.add_argument('--jobs', type=int, default=os.cpu_count() or 1,
                        help='parallel build jobs (default: the CPU count)')
    parser.add_argument('--force', action='store_true', help='build even when up to date')
    parser.add_argument('--quiet', action='store_true', help='print nothing but errors')
    args = parser.parse_args(argv)
    try:
        build_all(args.prefix.resolve(), max(1, args.jobs), args.force, args.quiet)
    except BuildError as error:
        print(f'interfaces/build.py: error: {error}', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
