# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Benchmark of Monte Carlo campaigns on Dask: runs per minute, scaling, memory, overhead.

Runs the same small campaign (case 1, ``--duration`` s of flight per run, ``--runs`` runs) on a
LocalCluster of 1 worker and then of 2 workers (each in a fresh campaign folder, the compiled
functions built once beforehand), and prints for each: the campaign wall time, runs per minute,
the peak resident memory of each worker process, and the scheduler overhead per run: campaign
wall time x workers minus the sum of the runs' own wall times, per run, as a fraction of the
mean run (what Dask and the result files cost beside the runs). Then the scaling, runs per
minute with 2 workers over 1 (the ideal on 2 free cores is 2). The cluster (1 or 2 worker
processes on 127.0.0.1) is started before and closed after each campaign, timed apart: a
campaign pays it once, whatever its size. All figures come from one invocation; on a loaded
machine the scaling drops (the runs share the cores).

Usage: ``.venv/bin/python bench/bench_campaign.py [--runs 8] [--duration 600]``
"""

import argparse
from pathlib import Path
import statistics
import tempfile
import time

CAMPAIGN = """
description: benchmark campaign of case 1
scenario: case1
overrides:
  inverse.duration_s: {duration}
dispersions:
  truth.density_scale: {{distribution: truncated_normal, mean: 1.0, sigma: 0.05, low: 0.9,
                         high: 1.1, unit: '1'}}
  truth.lift_scale: {{distribution: normal, mean: 1.0, sigma: 0.02, unit: '1'}}
seeded: []
success: {{heating_limits: false}}
"""


def main() -> None:
    """Run the campaign with 1 and 2 workers and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--runs', type=int, default=8)
    parser.add_argument('--duration', type=float, default=600.0,
                        help='simulated time of a run [s] (case 1)')
    args = parser.parse_args()
    from aeroassist_ros.core.mission.campaign import (load_campaign, local_cluster, run_campaign,
                                                      run_one, RunSpec, sample_overrides)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / 'bench.yaml'
        path.write_text(CAMPAIGN.format(duration=args.duration), encoding='utf-8')
        config = load_campaign(str(path))
        run_one(RunSpec(config.to_mapping(), 0, 0, sample_overrides(config, 0, 0)))  # compile
        rates = {}
        for workers in (1, 2):
            out = Path(tmp) / f'w{workers}'
            # The cluster is started and closed around the campaign, so that the overhead per
            # run is what Dask and the result files cost per run, not the cluster's start-up.
            started = time.perf_counter()
            cluster = local_cluster(workers)
            startup = time.perf_counter() - started
            try:
                started = time.perf_counter()
                records = run_campaign(config, args.runs, 1, out,
                                       scheduler=cluster.scheduler_address)
                wall = time.perf_counter() - started
            finally:
                started = time.perf_counter()
                cluster.close()
                shutdown = time.perf_counter() - started
            run_times = [r['wall_time_s'] for r in records]
            overhead = (wall * workers - sum(run_times)) / len(records)
            rates[workers] = 60.0 * len(records) / wall
            memory: dict[int, float] = {}
            for r in records:
                memory[r['worker_pid']] = max(memory.get(r['worker_pid'], 0.0),
                                              r['worker_peak_rss_MB'])
            failed = sum(r['status'] != 'ok' for r in records)
            print(f'{workers} worker(s): {len(records)} runs ({failed} failed) in {wall:.1f} s '
                  f'= {rates[workers]:.2f} runs/min; run {statistics.median(run_times):.2f} s '
                  f'median; overhead {overhead:.2f} s/run = '
                  f'{overhead / statistics.mean(run_times):.1%} of a run; peak RSS per worker '
                  + ', '.join(f'{mb:.0f} MB' for mb in memory.values())
                  + f'; cluster start {startup:.1f} s, close {shutdown:.1f} s (once per '
                  'campaign, not counted above)')
            print('  run wall times [s], by index: '
                  + ', '.join(f'{r["wall_time_s"]:.2f}' for r in sorted(
                      records, key=lambda r: r['index'])))
        print(f'scaling, 2 workers over 1: {rates[2] / rates[1]:.2f}x '
              f'({rates[2]:.2f} vs {rates[1]:.2f} runs/min)')


if __name__ == '__main__':
    main()
