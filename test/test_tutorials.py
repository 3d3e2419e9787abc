# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Every tutorial of the manual runs: each script of ``docs/manual/tutorials`` at its small size.

The manual shows these scripts as they are (``literalinclude``), so a tutorial that stops
working fails here. Each runs in a fresh interpreter, its files in a temporary folder. The first
Python lines of the README and of the manual's getting-started page run too.
"""

import os
from pathlib import Path
import re
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]
TUTORIALS = ROOT / 'docs' / 'manual' / 'tutorials'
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


#: Runs the first Python lines at a small size: their plans on the coarse mesh of the
#: first-plan tutorial (one start); everything else runs as it is written.
_SMALL_API = """
from aeroassist_ros import api
_plan = api.plan
COARSE = {'coarse_start': False, 'guess.starts': 1, 'transcription.intervals': 10,
          'transcription.degree': 5}
def plan(*args, changes=None, **kwargs):
    return _plan(*args, changes={**COARSE, **(changes or {})}, **kwargs)
api.plan = plan
"""


def _first_python_lines(path: Path) -> str:
    """Return the Python block of the section "The first Python lines" of a Markdown page."""
    text = path.read_text(encoding='utf-8')
    section = text.split('## The first Python lines', 1)[1].split('\n## ', 1)[0]
    blocks = re.findall(r'```python\n(.*?)```', section, re.S)
    assert len(blocks) == 1, path
    return blocks[0]


@pytest.mark.parametrize('page', ['README.md', 'docs/manual/getting-started.md'])
def test_the_first_python_lines_run(page, tmp_path):
    """The README's and the manual's first lines run as written (at a small size)."""
    code = _first_python_lines(ROOT / page)
    env = dict(os.environ, MPLBACKEND='Agg')
    result = subprocess.run([sys.executable, '-c', _SMALL_API + code], capture_output=True,
                            text=True, timeout=900, cwd=tmp_path, env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    assert (tmp_path / 'out' / 'case1' / 'report.md').is_file()
