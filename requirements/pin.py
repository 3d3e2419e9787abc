# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Print a lock file from a ``pip install --dry-run --report`` JSON report (``make lock``)."""

import json
import platform
import sys


def main(report_path: str, distro: str, source: str) -> None:
    """Print one ``name[extras]==version`` line per package the report would install."""
    with open(report_path, encoding='utf-8') as stream:
        report = json.load(stream)
    python = '.'.join(platform.python_version_tuple()[:2])
    print(f'# Pinned by `make lock ROS_DISTRO={distro}` from {source} (CPython {python}). '
          'Do not edit by hand.')
    lines = []
    for item in report['install']:
        name, version = item['metadata']['name'], item['metadata']['version']
        extras = item.get('requested_extras') or []
        lines.append(f'{name}[{",".join(sorted(extras))}]=={version}' if extras
                     else f'{name}=={version}')
    for line in sorted(lines, key=str.lower):
        print(line)


if __name__ == '__main__':
    main(*sys.argv[1:4])
