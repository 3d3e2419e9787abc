# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
``aeroassist sensitivity [--delta-i-deg X ...] [--out DIR] [--set KEY=VALUE ...]``.

The optimum's sensitivity to the modelling choices the paper leaves open
(:mod:`aeroassist_ros.core.mission.sensitivity`): the Knudsen reference length, the nose
radius, the emissivity, which heating limits bind and the reading of Table 1's rolling moment,
each changed alone from the default vehicle, for each Delta i_f (default 5 and 10 deg).
Writes into DIR (default ``sensitivity``):

``sensitivity.csv``
    One row per (Delta i_f, case): ``delta_i_deg``, ``factor``, ``case``,
    ``propellant_fraction``, ``change`` (against the baseline of that Delta i_f),
    ``lands_in_target``, ``limits_respected``, ``min_altitude_km``, ``max_heat_rate_W_cm2``,
    ``max_wall_temperature_K``, ``error``.
``sensitivity.md``
    The same as a Markdown table.
``tornado.png``
    Change of m_p/m_i per case, one panel per Delta i_f (a tornado chart).

``--set`` takes planner settings (``config/planner/plane_change.yaml`` keys), e.g. a coarser
mesh for a quick look. Exit codes: 0 written, 2 bad input, 3 a baseline plan not found.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path
import sys
from typing import Any

__all__ = ['add_parser', 'run', 'write_table']

_COLUMNS = ('delta_i_deg', 'factor', 'case', 'propellant_fraction', 'change', 'lands_in_target',
            'limits_respected', 'min_altitude_km', 'max_heat_rate_W_cm2',
            'max_wall_temperature_K', 'error')


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Declare ``sensitivity`` and its arguments on the ``aeroassist`` sub-parsers."""
    parser = subparsers.add_parser(
        'sensitivity', help="the optimum's sensitivity to the modelling choices the paper "
        'leaves open (table and tornado chart)',
        description=__doc__.splitlines()[1] if __doc__ else None)
    parser.add_argument('--delta-i-deg', type=float, nargs='+', default=[5.0, 10.0],
                        help='target inclination changes [deg] (default 5 10)')
    parser.add_argument('--out', type=Path, default=Path('sensitivity'),
                        help='output directory (default sensitivity/)')
    parser.add_argument('--set', dest='overrides', action='append', default=[],
                        metavar='KEY=VALUE', help='override a planner setting, repeatable')
    parser.add_argument('--vehicle', default='reference_spacecraft',
                        help='baseline vehicle name in config/vehicles or a YAML path')
    parser.add_argument('--factors', nargs='+', default=None, metavar='FACTOR',
                        help='only the cases of these factors (e.g. "nose radius")')
    parser.set_defaults(command_run=run)
    return parser


def write_table(rows: list[dict[str, Any]], out: Path) -> tuple[Path, Path]:
    """Write ``sensitivity.csv`` and ``sensitivity.md`` of the study's rows into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = out / 'sensitivity.csv', out / 'sensitivity.md'
    with open(csv_path, 'w', encoding='utf-8', newline='') as handle:
        writer = csv.DictWriter(handle, fieldnames=_COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({key: row[key] for key in _COLUMNS})
    lines = ['| Delta i_f | factor | case | m_p/m_i | change | lands | limits | lowest h [km] '
             '| q max [W/cm^2] | T_w max [K] |', '|---|---|---|---|---|---|---|---|---|---|']
    for row in rows:
        fraction = (f"{row['propellant_fraction']:.4f}" if row['propellant_fraction'] ==
                    row['propellant_fraction'] else 'no plan')
        lines.append(f"| {row['delta_i_deg']:g} deg | {row['factor']} | {row['case']} | "
                     f"{fraction} | {row['change']:+.4f} | {row['lands_in_target']} | "
                     f"{row['limits_respected']} | {row['min_altitude_km']:.1f} | "
                     f"{row['max_heat_rate_W_cm2']:.1f} | {row['max_wall_temperature_K']:.0f} |")
    md_path.write_text('\n'.join(lines) + '\n', encoding='utf-8')
    return csv_path, md_path


def run(args: argparse.Namespace) -> int:
    """Run the study, write the table and the tornado chart, print the table."""
    from ..analysis.figures import figure_tornado, save_figure
    from ..core.config.params import ConfigError
    from ..core.mission.sensitivity import SENSITIVITY_CASES, sensitivity_study
    from ..core.planner.problems.plane_change import (load_plane_change_config,
                                                      PlaneChangeUnreachable)
    try:
        config = load_plane_change_config(None, list(args.overrides))
    except ConfigError as error:
        print(f'aeroassist sensitivity: {error}', file=sys.stderr)
        return 2
    cases = SENSITIVITY_CASES
    if args.factors:
        known = {case.factor for case in cases}
        unknown = [f for f in args.factors if f not in known]
        if unknown:
            print(f'aeroassist sensitivity: --factors: unknown {unknown}; known: '
                  f'{sorted(known)}', file=sys.stderr)
            return 2
        cases = tuple(case for case in cases if case.factor in args.factors)
    try:
        rows = sensitivity_study(args.delta_i_deg, cases, config, args.vehicle,
                                 progress=lambda line: print(f'  planning {line}',
                                                             file=sys.stderr, flush=True))
    except PlaneChangeUnreachable as error:
        print(f'aeroassist sensitivity: baseline: {error}', file=sys.stderr)
        return 3
    csv_path, md_path = write_table(rows, args.out)
    save_figure(figure_tornado(rows), args.out, 'tornado', ('png',))
    print(md_path.read_text(encoding='utf-8'), end='')
    print(f'wrote {csv_path}, {md_path} and {args.out / "tornado.png"}')
    return 0
