# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Every tutorial of the manual runs: each script of ``docs/manual/tutorials`` at its small size.

The manual shows these scripts as they are (``literalinclude``), so a tutorial that stops
working fails here. Each runs in a fresh interpreter, its files in a temporary folder.
"""

import os
from pathlib import Path
import subprocess
import sys

import pytest

TUTORIALS = Path(__file__).resolve().parents[1] / 'docs' / 'manual' / 'tutorials'
SCRIPTS = sorted(TUTORIALS.glob('*.py'))


def test_every_tutorial_page_shows_a_script_and_every_script_has_a_page():
    pages = {p.stem: p.read_text(encoding='utf-8') for p in TUTORIALS.glob('*.md')}
    shown = {s.name for s in SCRIPTS if any(f'literalinclude}} {s.name}' in t
                                            for t in pages.values())}
    assert shown == {s.name for s in SCRIPTS} and len(pages) == len(SCRIPTS) >= 3


@pytest.mark.parametrize('script', SCRIPTS, ids=[s.stem for s in SCRIPTS])
def test_the_tutorial_runs(script, tmp_path):
    env = dict(os.environ, AEROASSIST_TUTORIAL_SMALL='1', AEROASSIST_TUTORIAL_OUT=str(tmp_path),
               MPLBACKEND='Agg')
    result = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                            timeout=900, cwd=tmp_path, env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.strip(), 'a tutorial prints what it shows'
