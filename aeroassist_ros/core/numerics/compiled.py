# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Compiled CasADi functions, cached on disk.

CasADi evaluates an SX function in a virtual machine; the inverse simulation's per-step
functions (thousands of instructions, B-spline look-ups) run several times faster as C. Each
function is generated as C, compiled once with the system C compiler into a shared library
named after a hash of the function's serialized form, and loaded with ``casadi.external``; the
next run (or process) with the same function loads the library without compiling.

Cache folder: ``$AEROASSIST_CACHE_DIR`` or ``~/.cache/aeroassist_ros``. Set
``AEROASSIST_COMPILE=0`` to disable (the SX functions are used as they are). When no compiler
is found or compiling fails, the SX function is used and a warning is issued once: compiling
changes the speed, never the numbers (the tests compare both).

Entries are published atomically: compiled into a temporary directory inside the cache folder,
then renamed onto the entry's name (``os.replace``), so two processes compiling the same
function at once both end with a whole library and a reader never sees a partial one. An entry
the loader refuses (a file damaged by an interrupted copy or a full disk) is detected when it
is loaded, removed and rebuilt once, with a warning naming it.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path
import shutil
import subprocess
import tempfile
import warnings

import casadi as ca

__all__ = ['cache_dir', 'compile_function', 'compilation_enabled']

_FLAGS = ('-fPIC', '-shared')
#: Functions above this many instructions compile with -O1 instead of -O2: gcc's -O2 time grows
#: faster than the speed it buys (measured: 33,000 instructions, -O1 11 s and 104 us per call,
#: -O2 19 s and 73 us, -O0 1.3 s and 224 us, CasADi's interpreter 407 us).
_LARGE = 15_000
_warned = False


def compilation_enabled() -> bool:
    """Tell whether compiling is on: not ``AEROASSIST_COMPILE=0`` and a C compiler found."""
    if os.environ.get('AEROASSIST_COMPILE', '1') == '0':
        return False
    return _compiler() is not None


def _compiler() -> str | None:
    return shutil.which(os.environ.get('CC', 'gcc')) or shutil.which('cc')


def cache_dir() -> Path:
    """Folder of the compiled libraries (created on demand)."""
    root = os.environ.get('AEROASSIST_CACHE_DIR')
    path = Path(root) if root else Path.home() / '.cache' / 'aeroassist_ros'
    path.mkdir(parents=True, exist_ok=True)
    return path


def compile_function(function: ca.Function) -> ca.Function:
    """
    Return the compiled version of ``function`` (same inputs, outputs, numbers) or itself.

    Parameters
    ----------
    function
        An SX or MX ``casadi.Function``.

    Returns
    -------
    casadi.Function
        Loaded from the cache, compiled first if needed; ``function`` itself when
        compilation is disabled or fails.

    """
    global _warned
    if not compilation_enabled():
        return function
    level = '-O1' if function.n_instructions() > _LARGE else '-O2'
    tag = ' '.join((level, *_FLAGS, getattr(ca, '__version__', '')))
    key = hashlib.sha256((function.serialize() + tag).encode())
    name = f'{function.name()}_{key.hexdigest()[:16]}'
    library = cache_dir() / f'{name}.so'
    for attempt in range(2):
        if not library.is_file():
            try:
                _build(function, name, library, level)
            except (OSError, subprocess.CalledProcessError, RuntimeError) as error:
                if not _warned:
                    warnings.warn(f'compiling {function.name()} failed ({error}); using the '
                                  'interpreted CasADi function (slower, same numbers)',
                                  RuntimeWarning, stacklevel=2)
                    _warned = True
                return function
        try:
            return ca.external(function.name(), str(library))
        except RuntimeError as error:
            if attempt:
                raise
            # A damaged entry (left by an interrupted copy or a full disk, or written by a
            # foreign tool): the loader refuses it. Rebuild it once, atomically as always.
            warnings.warn(f'compile cache entry {library} is damaged (the loader refused '
                          f'it: {type(error).__name__}); rebuilding it', RuntimeWarning,
                          stacklevel=2)
            library.unlink(missing_ok=True)
    raise AssertionError('unreachable')  # pragma: no cover


def _build(function: ca.Function, name: str, library: Path, level: str) -> None:
    compiler = _compiler()
    if compiler is None:
        raise RuntimeError('no C compiler')
    with tempfile.TemporaryDirectory(dir=library.parent) as work:
        source = Path(work) / f'{name}.c'
        generator = ca.CodeGenerator(source.name, {'with_header': False})
        generator.add(function)
        generator.generate(str(Path(work)) + os.sep)
        partial = Path(work) / library.name
        subprocess.run([compiler, level, *_FLAGS, '-o', str(partial), str(source), '-lm'],
                       check=True, capture_output=True, timeout=600)
        # Atomic publish: another process compiling the same function loses nothing.
        os.replace(partial, library)
