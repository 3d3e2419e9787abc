# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
``aeroassist compare A B``: a table of the differences between two runs or bags.

A and B are anything ``aeroassist analyze`` reads (one run each), e.g. ``case3_nominal`` vs
``case3_redundant`` or ``case1`` (continuous thrust) vs ``case1_onoff``. The table
(:func:`aeroassist_ros.analysis.comparison.comparison_rows`): propellant, final Δi, peak heat
rate and wall temperature, the largest tracking error of each imposed output, each control's
extremes, and the largest |B - A| over time of each control and of α, β, σ, in display units.

Exit codes: 0 printed, 2 a path that holds no run, or several.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
from pathlib import Path
import sys
from typing import Any

__all__ = ['add_parser', 'run']


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Declare ``compare`` and its arguments on the ``aeroassist`` sub-parser collection."""
    parser = subparsers.add_parser(
        'compare', help='print a table of the differences between two runs or bags',
        description=__doc__.splitlines()[1] if __doc__ else None)
    parser.add_argument('a', type=Path, metavar='BAG_A', help='first run (A)')
    parser.add_argument('b', type=Path, metavar='BAG_B', help='second run (B)')
    parser.add_argument('--markdown', action='store_true', help='print a Markdown table')
    parser.add_argument('--json', action='store_true', help='print the rows as JSON')
    parser.set_defaults(command_run=run)
    return parser


def run(args: argparse.Namespace) -> int:
    """Read both runs and print their comparison."""
    from ..analysis.comparison import comparison_rows, format_comparison
    from ..analysis.loading import find_runs
    from .. import api
    from ..analysis.series import AnalysisError
    try:
        runs = []
        for path in (args.a, args.b):
            found = find_runs(path)
            if len(found) != 1:
                raise AnalysisError(f'{path}: holds {len(found)} runs; compare takes one run '
                                    'for each of A and B')
            runs.append(api.load_run(found[0]).data)  # the Python API's reader and errors
        rows = comparison_rows(*runs)
    except AnalysisError as error:
        print(f'aeroassist compare: {error}', file=sys.stderr)
        return 2
    a, b = runs
    if args.json:
        def plain(value: float) -> float | None:
            return value if math.isfinite(value) else None
        print(json.dumps({'a': str(args.a), 'b': str(args.b), 'rows': [
            {**{k: (plain(v) if isinstance(v, float) else v)
                for k, v in dataclasses.asdict(r).items()}, 'difference': plain(r.difference)}
            for r in rows]}, indent=2))
        return 0
    print(f'A: {a.label()} ({args.a})\nB: {b.label()} ({args.b})\n')
    print(format_comparison(a, b, rows, markdown=args.markdown))
    return 0
