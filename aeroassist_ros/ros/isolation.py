# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Runs that never collide: a free ROS domain per run, and a lock per (domain, namespace).

A graph's nodes answer any message on their topics, so two graphs that share a ROS domain and a
namespace answer each other's steps. :func:`claim_run` gives an ``aeroassist run``:

- when ``ROS_DOMAIN_ID`` is not set (the default environment), a domain id of its own: the
  first of :data:`AUTO_DOMAINS` whose lock file no other process holds (the test suite takes
  the same lock files, so runs and tests never share a domain either), with discovery limited
  to this machine (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, unless set), so that a run on
  another machine that took the same id is not seen either;
- when ``ROS_DOMAIN_ID`` is set (the user chose the domain, e.g. to attach RViz), that domain,
  and a lock on (domain, namespace): a second run in the same domain and namespace on this
  machine is refused with a one-line error instead of corrupting both runs; give it another
  ``--namespace`` to run side by side.

Locks are ``fcntl`` locks on files in the temporary directory, released by the kernel when the
process ends however it ends (no stale lock after a crash or SIGKILL).
"""

from __future__ import annotations

from collections.abc import Iterable, MutableMapping
import fcntl
import os
from pathlib import Path
import re
import tempfile
from typing import IO

__all__ = ['AUTO_DOMAINS', 'DomainBusy', 'RunClaim', 'lock_file', 'lock_domain', 'claim_run']

#: Domain ids an ``aeroassist run`` takes when ``ROS_DOMAIN_ID`` is not set, in order (101 and
#: below: the ids whose Fast DDS ports stay under Linux's ephemeral port range).
AUTO_DOMAINS = tuple(range(101, 0, -1))


class DomainBusy(RuntimeError):
    """Another run holds the domain and namespace asked for (the message says what to do)."""


def lock_file(name: str) -> IO[str] | None:
    """Take the exclusive lock of ``<tmp>/aeroassist_ros-<name>.lock``; None if it is held."""
    handle = open(Path(tempfile.gettempdir()) / f'aeroassist_ros-{name}.lock', 'a+')
    try:
        fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        handle.close()
        return None
    handle.seek(0)
    handle.truncate()
    handle.write(f'{os.getpid()}\n')
    handle.flush()
    return handle


def _holder(name: str) -> str:
    try:
        pid = (Path(tempfile.gettempdir()) / f'aeroassist_ros-{name}.lock').read_text().strip()
    except OSError:
        return ''
    return f' (pid {pid})' if pid else ''


def lock_domain(domain: int) -> IO[str] | None:
    """Take the lock of a ROS domain id (the one the test suite uses too); None if held."""
    return lock_file(f'domain-{domain}')


class RunClaim:
    """The domain (and namespace) a run holds, with its locks; :meth:`release` frees them."""

    def __init__(self, domain: int, namespace: str, automatic: bool,
                 locks: Iterable[IO[str]]) -> None:
        self.domain = domain
        self.namespace = namespace
        self.automatic = automatic
        self._locks = list(locks)

    def release(self) -> None:
        """Release the locks (also released by the kernel when the process ends)."""
        for lock in self._locks:
            lock.close()
        self._locks = []


def claim_run(namespace: str = '', environ: MutableMapping[str, str] | None = None,
              candidates: Iterable[int] = AUTO_DOMAINS) -> RunClaim:
    """
    Choose and lock the ROS domain of a run; set ``ROS_DOMAIN_ID`` (and discovery) in environ.

    Parameters
    ----------
    namespace
        The run's namespace ('' for the root).
    environ
        Environment to read and update (default ``os.environ``: the run's processes inherit it).
    candidates
        Domain ids to try when ``ROS_DOMAIN_ID`` is not set.

    Raises
    ------
    DomainBusy
        When every candidate domain is held, or another run holds the given domain and
        namespace.

    """
    environ = os.environ if environ is None else environ
    key = re.sub(r'[^A-Za-z0-9_]', '_', namespace.strip('/')) or 'root'
    given = environ.get('ROS_DOMAIN_ID', '').strip()
    if given:
        domain = int(given)
        lock = lock_file(f'run-{domain}-{key}')
        if lock is None:
            where = f'namespace {namespace}' if namespace.strip('/') else 'the root namespace'
            raise DomainBusy(f'another aeroassist run{_holder(f"run-{domain}-{key}")} uses '
                             f'ROS_DOMAIN_ID {domain} in {where}: unset ROS_DOMAIN_ID (each run '
                             'then gets a free domain), set another, or give --namespace')
        return RunClaim(domain, namespace, False, [lock])
    for domain in candidates:
        lock = lock_domain(domain)
        if lock is not None:
            environ['ROS_DOMAIN_ID'] = str(domain)
            environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
            return RunClaim(domain, namespace, True, [lock])
    raise DomainBusy('no free ROS domain id for the run (every one is held by another run or '
                     'test session): set ROS_DOMAIN_ID and give --namespace')
