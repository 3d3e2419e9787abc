# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Console progress of the ``aeroassist`` commands: phase, sim time, steps/s, ETA.

:class:`Progress` draws a tqdm bar on a terminal; when the output is not a terminal (a log
file, CI, a pipe) it prints a plain line every ``period_s`` seconds of wall time instead, and
with ``quiet`` it prints nothing. The phases of a run are the ones a user waits through
(``starting nodes``, ``compiling and trimming``, ``lockstep``, ``reading the bag``, ``writing
the report``); :meth:`Progress.update` takes the simulated time done, and the rate and ETA
follow from it (tqdm's smoothed rate on a terminal, the mean since the phase began on lines).
Nothing here imports ROS or the numerical core.
"""

from __future__ import annotations

import sys
import threading
import time
from typing import Any, IO

__all__ = ['Progress', 'LINE_PERIOD_S']

#: Wall time between two progress lines when the output is not a terminal [s].
LINE_PERIOD_S = 5.0


class Progress:
    """
    Progress of one command (see the module docstring).

    Parameters
    ----------
    total_s
        Simulated time of the whole run [s] (None or 0 when unknown: no bar, no ETA).
    step_s
        Time step [s], for the steps/s figure (0: not shown).
    quiet
        Print nothing.
    stream
        Where to draw (default ``sys.stderr``).
    period_s
        Wall time between two plain lines [s] when ``stream`` is not a terminal.
    terminal
        Force the terminal (True) or plain-line (False) mode (default: ``stream.isatty()``).

    """

    def __init__(self, total_s: float | None = None, step_s: float = 0.0, *, quiet: bool = False,
                 stream: IO[str] | None = None, period_s: float = LINE_PERIOD_S,
                 terminal: bool | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.quiet = quiet
        self.total_s = float(total_s or 0.0)
        self.step_s = float(step_s)
        self.period_s = period_s
        isatty = getattr(self.stream, 'isatty', None)
        self.terminal = bool(isatty()) if terminal is None and isatty is not None else bool(
            terminal)
        self.phase_name = ''
        self.detail_text = ''
        self.done_s = 0.0
        self._phase_started = time.monotonic()
        self._phase_done_s = 0.0
        self._last_line = -float('inf')
        self._bar: Any = None
        self._counting = False
        self._lock = threading.RLock()
        self._ticker: threading.Thread | None = None
        self._stopped = threading.Event()

    # -- the display --------------------------------------------------------------------------

    def _open_bar(self) -> Any:
        if self._bar is None:
            from tqdm import tqdm
            with_total = bool(self.total_s) and self._counting
            self._bar = tqdm(
                total=self.total_s if with_total else None, file=self.stream,
                dynamic_ncols=True, leave=False, desc=self.phase_name or 'running',
                bar_format=('{desc}: {percentage:3.0f}%|{bar}| t = {n:.1f}/{total:.1f} s '
                            '[{elapsed}<{remaining}{postfix}]') if with_total else
                '{desc} [{elapsed}{postfix}]')
        return self._bar

    def _rate(self) -> float:
        elapsed = time.monotonic() - self._phase_started
        return (self.done_s - self._phase_done_s) / elapsed if elapsed > 0 else 0.0

    def line(self) -> str:
        """Describe the progress in one line: phase, sim time, steps/s, ETA."""
        parts = [self.phase_name or 'running']
        if self.detail_text:
            parts.append(self.detail_text)
        if self.total_s:
            parts.append(f't = {self.done_s:.1f} / {self.total_s:.1f} s '
                         f'({100.0 * self.done_s / self.total_s:.0f} %)')
        rate = self._rate()
        if self.step_s and rate > 0:
            parts.append(f'{rate / self.step_s:.0f} steps/s')
        if self.total_s and rate > 0 and self.done_s > self._phase_done_s:
            parts.append(f'ETA {(self.total_s - self.done_s) / rate:.0f} s')
        parts.append(f'{time.monotonic() - self._phase_started:.0f} s in this phase')
        return ', '.join(parts)

    # -- what the commands call -------------------------------------------------------------

    def phase(self, name: str, total_s: float | None = None) -> None:
        """
        Begin a phase; it is shown at once, whatever the mode.

        ``total_s`` [s]: the simulated time this phase goes through (a bar with a total and an
        ETA); without it the phase shows its elapsed time, refreshed every second on a
        terminal and every ``period_s`` in lines.
        """
        with self._lock:
            self.phase_name = name
            self.detail_text = ''
            self._counting = total_s is not None
            if total_s is not None:
                self.total_s = float(total_s)
            self._phase_started = time.monotonic()
            self._phase_done_s = self.done_s
            if self.quiet:
                return
            if self.terminal:
                self._close_bar()  # one bar per phase: its own total (or none) and clock
                self._open_bar().refresh()
            else:
                self._last_line = time.monotonic()
                self._print(f'[aeroassist] {name}')
            if self._ticker is None:
                self._ticker = threading.Thread(target=self._tick, daemon=True)
                self._ticker.start()

    def _tick(self) -> None:
        """Keep the elapsed time moving while nothing updates (compiling, planning)."""
        period = 1.0 if self.terminal else self.period_s
        while not self._stopped.wait(period):
            with self._lock:
                if self._counting and self.done_s > self._phase_done_s:
                    continue  # update() shows the progress
                if self._bar is not None:
                    self._bar.refresh()
                elif not self.terminal and time.monotonic() - self._last_line >= period:
                    self._last_line = time.monotonic()
                    self._print(f'[aeroassist] {self.line()}')

    def update(self, done_s: float) -> None:
        """Record the simulated time done [s]."""
        with self._lock:
            self.done_s = min(float(done_s), self.total_s) if self.total_s else float(done_s)
            if self.quiet:
                return
            rate = self._rate()
            if self.terminal:
                bar = self._open_bar()
                bar.n = self.done_s
                if self.step_s and rate > 0:
                    bar.set_postfix_str(f'{rate / self.step_s:.0f} steps/s', refresh=False)
                bar.refresh()
                return
            now = time.monotonic()
            if now - self._last_line >= self.period_s:
                self._last_line = now
                self._print(f'[aeroassist] {self.line()}')

    def detail(self, text: str) -> None:
        """
        Show ``text`` beside the phase until the next phase (e.g. the solver's iteration).

        On a terminal it is the bar's postfix, refreshed with the clock; elsewhere it is part of
        the periodic line (:meth:`line`). Nothing is printed for it on its own.
        """
        with self._lock:
            self.detail_text = text
            if self._bar is not None and not self.quiet:
                self._bar.set_postfix_str(text, refresh=False)

    def write(self, text: str) -> None:
        """Print a message line without breaking the bar (nothing when quiet)."""
        if self.quiet:
            return
        with self._lock:
            if self._bar is not None:
                self._bar.write(text, file=self.stream)
            else:
                self._print(text)

    def close(self) -> None:
        """Stop the clock and remove the bar (a terminal keeps the lines printed before it)."""
        self._stopped.set()
        if self._ticker is not None:
            self._ticker.join()
            self._ticker = None
        with self._lock:
            self._close_bar()
        self._stopped.clear()

    def _close_bar(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def _print(self, text: str) -> None:
        print(text, file=self.stream, flush=True)

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
