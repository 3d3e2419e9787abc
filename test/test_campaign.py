# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""Monte Carlo campaigns: reproducible draws, Dask runs, failures recorded, resume, results."""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path
import subprocess
import sys

from aeroassist_ros import api, cli
from aeroassist_ros.analysis.campaign import write_campaign_results
from aeroassist_ros.core.config.params import ConfigError
from aeroassist_ros.core.mission.campaign import (campaign_statistics, load_campaign, read_runs,
                                                  run_campaign, run_one, RunSpec,
                                                  sample_overrides, wilson_interval)
import numpy as np
import pytest

BIN = Path(sys.executable).parent

CAMPAIGN = """
description: a test campaign of case 1
scenario: case1
overrides:
  inverse.duration_s: {duration}
dispersions:
  truth.density_scale: {{distribution: truncated_normal, mean: 1.0, sigma: 0.1, low: 0.9,
                         high: 1.1, unit: '1'}}
  truth.lift_scale: {{distribution: uniform, low: 0.97, high: 1.03, unit: '1'}}
  truth.drag_scale: {{distribution: normal, mean: 1.0, sigma: 0.02, unit: '1'}}
  truth.density_perturbation.sigma: {{distribution: uniform, low: 0.0, high: 0.03, unit: '1'}}
  truth.thrust_misalignment.yaw_deg: {{distribution: normal, mean: 0.0, sigma: 0.2, unit: deg}}
seeded: [truth.density_perturbation.seed]
success: {{heating_limits: false}}
timeout_s: {timeout}
"""


def _campaign(tmp_path, duration=0.5, timeout=600.0, name='short'):
    path = tmp_path / f'{name}.yaml'
    path.write_text(CAMPAIGN.format(duration=duration, timeout=timeout), encoding='utf-8')
    return load_campaign(str(path))


def _without_times(records):
    varying = ('wall_time_s', 'worker_pid', 'worker_peak_rss_MB')
    return [{k: v for k, v in r.items() if k not in varying} for r in records]


def _without_wall_times(result):
    """Return a campaign's settings, records, statistics and table, without wall times."""
    stats = {k: v for k, v in result.statistics.items() if k != 'run_wall_time_s'}
    table = {k: v for k, v in result.table.items() if k != 'wall_time_s'}
    return result.settings, _without_times(result.records), stats, table


def _cli_error(capsys, *argv):
    code = cli.main(list(argv))
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1, (code, err)
    return err[0]


def test_the_draws_depend_on_the_seed_and_the_index_alone(tmp_path):
    config = _campaign(tmp_path)
    first = [sample_overrides(config, 7, i) for i in range(50)]
    assert first == [sample_overrides(config, 7, i) for i in range(50)]
    assert first[3] == sample_overrides(config, 7, 3)  # whatever was drawn before
    assert first != [sample_overrides(config, 8, i) for i in range(50)]
    assert list(first[0]) == [*config.dispersions, 'truth.density_perturbation.seed']
    density = np.array([d['truth.density_scale'] for d in first])
    assert np.all((density >= 0.9) & (density <= 1.1))
    lift = np.array([d['truth.lift_scale'] for d in first])
    assert np.all((lift >= 0.97) & (lift <= 1.03))
    assert len({d['truth.density_perturbation.seed'] for d in first}) == 50


def test_the_declared_distributions_have_their_moments(tmp_path):
    config = _campaign(tmp_path)
    drag = np.array([sample_overrides(config, 1, i)['truth.drag_scale'] for i in range(4000)])
    assert drag.mean() == pytest.approx(1.0, abs=4 * 0.02 / math.sqrt(drag.size))
    assert drag.std() == pytest.approx(0.02, rel=0.05)


def test_a_bad_campaign_file_is_refused_by_name(tmp_path):
    path = tmp_path / 'bad.yaml'
    path.write_text('scenario: case1\ndispersions:\n  truth.lift_scal: {mean: 1.0}\n',
                    encoding='utf-8')
    with pytest.raises(ConfigError, match='lift_scal'):
        load_campaign(str(path))
    path.write_text('scenario: case1\ndispersions:\n  truth.lift_scale: '
                    '{distribution: uniform, low: 1.0, high: 0.9}\n', encoding='utf-8')
    with pytest.raises(ConfigError, match='low < high'):
        load_campaign(str(path))
    path.write_text('scenario: case1\nrunz: 3\n', encoding='utf-8')
    with pytest.raises(ConfigError, match='runz'):
        load_campaign(str(path))


def test_the_shipped_campaign_files_load_and_name_their_units():
    for name in ('case1', 'optimal_10deg'):
        config = load_campaign(name)
        assert config.name == name and config.dispersions
        assert all(d.unit for d in config.dispersions.values()), name
    dispersions = load_campaign('case1').dispersions
    for axis in ('pitch_deg', 'yaw_deg'):
        misalignment = dispersions[f'truth.thrust_misalignment.{axis}']
        assert misalignment.unit == 'deg' and 0.0 < misalignment.sigma <= 0.25


def test_wilson_interval_against_the_published_example():
    """Newcombe (1998), Stat. Med. 17, Table I: 81 of 263 gives 0.2553 .. 0.3662."""
    low, high = wilson_interval(81, 263)
    assert (low, high) == pytest.approx((0.2553, 0.3662), abs=5e-5)
    assert wilson_interval(0, 10)[0] == 0.0
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0, abs=1e-15)


def test_a_failed_or_timed_out_run_is_a_record_with_its_reason(tmp_path):
    config = _campaign(tmp_path, timeout=1e-6)
    spec = RunSpec(config.to_mapping(), 0, 1, sample_overrides(config, 1, 0))
    record = run_one(spec)
    assert record['status'] == 'failed' and record['reason'].startswith('timeout')
    broken = dict(config.to_mapping(), overrides={'inverse.duration_s': -1.0})
    record = run_one(RunSpec(broken, 1, 1, {}))
    assert record['status'] == 'failed'
    assert 'duration_s' in record['reason'] and record['index'] == 1


def test_a_closed_loop_runs_record_counts_its_re_plans(monkeypatch):
    """The runs table has the re-plans of a closed-loop pass (and 0 for an open-loop one)."""
    from aeroassist_ros.core.mission import campaign, optimal
    orbit = {'radius_error_m': -100.0, 'eccentricity': 1e-5, 'inclination_error_deg': 0.0,
             'apoapsis_altitude_m': 183e3, 'delta_v_m_s': 56.0, 'propellant_fraction': 0.2183}
    summaries = [{'propellant_fraction': 0.2179, 'max_tracking_error': {'speed': 0.02},
                  'inverse': {'max_heat_rate_W_cm2': 35.7, 'max_wall_temperature_K': 1649.0},
                  'exit_guidance': {'re_planned': orbit, 'open_loop': orbit}}]
    summaries.append({**summaries[0], 'replan': {'attempts': 16, 'failed': 2}})
    histories = {'t': np.zeros(1), 'state/altitude': np.zeros(1),
                 'state/inclination_change': np.zeros(1)}
    monkeypatch.setattr(campaign, 'plan_once', lambda scenario: None)
    config = load_campaign('optimal_10deg')
    outcomes = []
    for summary in summaries:
        def flown(scenario, progress, plan, summary=summary):
            return histories, summary
        monkeypatch.setattr(optimal, 'run_optimal_scenario', flown)
        record = run_one(RunSpec(config.to_mapping(), 0, 1, sample_overrides(config, 1, 0)))
        assert record['status'] == 'ok', record['reason']
        outcomes.append(record['outcome'])
    assert (outcomes[0]['replans'], outcomes[0]['replans_failed']) == (0, 0)
    assert (outcomes[1]['replans'], outcomes[1]['replans_failed']) == (16, 2)
    assert outcomes[1]['success'] and outcomes[1]['lands_in_target']


def test_a_small_campaign_on_a_local_cluster_of_two_processes(tmp_path):
    config = _campaign(tmp_path)
    seen = []
    environment = dict(os.environ)
    records = run_campaign(config, 6, 11, tmp_path / 'a', workers=2,
                           on_record=lambda r, done, total: seen.append((done, total)))
    # Dask's nanny sets OPENBLAS_NUM_THREADS=1 (and more) in this process: given back.
    assert dict(os.environ) == environment
    assert [r['index'] for r in records] == list(range(6))
    assert all(r['status'] == 'ok' for r in records), [r['reason'] for r in records]
    assert sorted(seen) == [(k, 6) for k in range(1, 7)]
    assert len({r['worker_pid'] for r in records}) == 2
    for r in records:  # each run flew the world it drew
        assert r['sampled'] == sample_overrides(config, 11, r['index'])
        assert r['fan']['t_s'][0] == 0.0
    # The same seed gives the same table, with another number of workers.
    again = run_campaign(config, 6, 11, tmp_path / 'b', workers=1, processes=False)
    assert _without_times(again) == _without_times(records)
    report = write_campaign_results(tmp_path / 'a')
    rows = (tmp_path / 'a' / 'runs.csv').read_text(encoding='utf-8').splitlines()
    assert len(rows) == 7 and rows[0].startswith('index,status,')
    stats = json.loads((tmp_path / 'a' / 'campaign.json').read_text())['statistics']
    assert stats['runs'] == stats['successes'] == 6
    assert stats['success_probability_95'] == pytest.approx(list(wilson_interval(6, 6)))
    assert (tmp_path / 'a' / 'figures' / 'campaign_fan.png').is_file()
    assert 'success probability' in report.read_text()


def _fails_at_one(spec):
    if spec.index == 1:
        raise RuntimeError('injected failure')
    return run_one(spec)


def test_a_failing_run_is_recorded_and_the_others_finish(tmp_path):
    config = _campaign(tmp_path)
    records = run_campaign(config, 3, 5, tmp_path / 'c', workers=2, processes=False,
                           run_function=_fails_at_one)
    assert [r['status'] for r in records] == ['ok', 'failed', 'ok']
    assert 'injected failure' in records[1]['reason']
    stats = campaign_statistics(records)
    assert stats['failed'] == 1 and stats['failures'] == {'1': records[1]['reason']}
    assert stats['success_probability'] == pytest.approx(2 / 3)


def test_an_interrupted_campaign_resumes_with_the_missing_runs_only(tmp_path):
    config = _campaign(tmp_path)
    out = tmp_path / 'd'
    first = run_campaign(config, 4, 2, out, workers=2, processes=False)
    (out / 'runs' / 'run_00002.json').unlink()  # the run that had not finished
    kept = {p.name: p.stat().st_mtime_ns for p in (out / 'runs').glob('*.json')}
    ran = []
    resumed = run_campaign(config, 4, 2, out, workers=1, processes=False,
                           on_record=lambda record, done, total: ran.append((record['index'],
                                                                             done, total)))
    assert ran == [(2, 4, 4)]
    assert {p.name: p.stat().st_mtime_ns for p in (out / 'runs').glob('*.json')
            if p.name in kept} == kept
    assert _without_times(resumed) == _without_times(first)
    with pytest.raises(ConfigError, match='other settings'):
        run_campaign(config, 4, 3, out, workers=1, processes=False)
    assert len(read_runs(out)) == 4


def test_the_command_runs_a_campaign_and_analyze_reads_it(tmp_path):
    _campaign(tmp_path, name='cli')
    out = tmp_path / 'e'
    done = subprocess.run([str(BIN / 'aeroassist'), 'campaign', str(tmp_path / 'cli.yaml'),
                           '--runs', '2', '--workers', '1', '--out', str(out)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert 'success probability 1.000' in done.stdout
    (out / 'report.md').unlink()
    analyzed = subprocess.run([str(BIN / 'aeroassist'), 'analyze', str(out), '--no-figures'],
                              capture_output=True, text=True, timeout=600)
    assert analyzed.returncode == 0, analyzed.stdout + analyzed.stderr
    assert (out / 'report.md').is_file()
    bad = subprocess.run([str(BIN / 'aeroassist'), 'campaign', 'no_such_campaign', '--runs', '1',
                          '--out', str(out)], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and 'no_such_campaign' in bad.stderr


def test_ctrl_c_stops_a_campaign_that_the_same_command_then_finishes(tmp_path):
    """SIGINT (Ctrl-C): exit 130, the finished runs kept; run again: only the others run."""
    import signal
    import time
    _campaign(tmp_path, name='interrupted')
    out = tmp_path / 'f'
    command = [str(BIN / 'aeroassist'), 'campaign', str(tmp_path / 'interrupted.yaml'),
               '--runs', '12', '--workers', '2', '--out', str(out), '--quiet']
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 300
    while len(list(out.glob('runs/run_*.json'))) < 2:
        assert process.poll() is None and time.monotonic() < deadline, process.stdout.read()
        time.sleep(0.2)
    process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=120)
    assert process.returncode == 130, output
    assert 'interrupted' in output
    kept = {p.name: p.read_bytes() for p in out.glob('runs/run_*.json')}
    assert 2 <= len(kept) < 12
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert len(read_runs(out)) == 12
    assert {name: (out / 'runs' / name).read_bytes() for name in kept} == kept


def test_the_api_campaign_equals_the_commands(tmp_path):
    """api.campaign and ``aeroassist campaign`` for the same inputs: the same runs and numbers."""
    _campaign(tmp_path, name='api')
    path = str(tmp_path / 'api.yaml')
    seen = []
    result = api.campaign(path, 2, tmp_path / 'api', seed=4, workers=1,
                          progress=lambda done, total, record: seen.append(
                              (done, total, None if record is None else record['index'])))
    assert cli.main(['campaign', path, '--runs', '2', '--seed', '4', '--workers', '1',
                     '--out', str(tmp_path / 'cli'), '--quiet']) == 0
    assert _without_wall_times(result) == _without_wall_times(api.load_campaign(tmp_path / 'cli'))
    assert result == api.load_campaign(tmp_path / 'api')
    assert seen[0] == (0, 2, None) and sorted(seen[1:]) == [(1, 2, 0), (2, 2, 1)]
    # What the two wrote: the same table and statistics.
    for folder in ('api', 'cli'):
        stats = json.loads((tmp_path / folder / 'campaign.json').read_text())['statistics']
        stats.pop('run_wall_time_s')
        assert stats == _without_wall_times(result)[2], folder
    tables = []
    for folder in ('api', 'cli'):
        with (tmp_path / folder / 'runs.csv').open(newline='', encoding='utf-8') as stream:
            rows = list(csv.reader(stream))
        wall = rows[0].index('wall_time_s')
        tables.append([row[:wall] + row[wall + 1:] for row in rows])
    assert tables[0] == tables[1] and len(tables[0]) == 3
    # The result object: statistics, the table by column, figures on demand.
    assert result.name == 'api' and result.scenario == 'case1' and result.seed == 4
    assert result.success_probability == 1.0 and result.failures == {}
    assert result.success_interval == pytest.approx(wilson_interval(2, 2))
    assert result.table['index'] == [0, 1]
    key = 'truth.thrust_misalignment.yaw_deg'
    assert result.table[key] == [sample_overrides(load_campaign(path), 4, i)[key]
                                 for i in range(2)]
    assert {'propellant_fraction', 'max_heat_rate_W_cm2'} <= set(result.percentiles)
    assert set(result.figures()) == {'campaign_histograms', 'campaign_fan'}
    assert sorted(p.name for p in (tmp_path / 'api' / 'figures').iterdir()) == \
        ['campaign_fan.png', 'campaign_histograms.png']
    report = (tmp_path / 'api' / 'report.md').read_text(encoding='utf-8')
    assert f'`aeroassist campaign {path} --runs 2 --seed 4 --workers 1 --out' in report
    with pytest.raises(api.AnalysisError, match='not a campaign folder'):
        api.load_campaign(tmp_path / 'nowhere')


def test_a_bad_campaign_argument_raises_the_commands_error(tmp_path, capsys):
    _campaign(tmp_path, name='bad')
    path = str(tmp_path / 'bad.yaml')
    out = str(tmp_path / 'out')
    for arguments, changes, argv in (
            ((path, 0, out), {}, ['--runs', '0']),
            ((path, 1, out), {'workers': 0}, ['--runs', '1', '--workers', '0']),
            ((path, 1, out), {'seed': -1}, ['--runs', '1', '--seed', '-1']),
            ((path, 1, out), {'formats': ('jpg',)}, ['--runs', '1', '--formats', 'jpg'])):
        with pytest.raises(api.ConfigError) as info:
            api.campaign(*arguments, **changes)
        line = _cli_error(capsys, 'campaign', path, *argv, '--out', out)
        assert line == f'aeroassist campaign: {info.value}'
    assert 'runs (--runs): must be at least 1' in str(
        pytest.raises(api.ConfigError, api.campaign, path, 0, out).value)
    with pytest.raises(api.ConfigError) as info:
        api.campaign('no_such_campaign', 1, out)
    line = _cli_error(capsys, 'campaign', 'no_such_campaign', '--runs', '1', '--out', out)
    assert line == f'aeroassist campaign: {info.value}' and 'no_such_campaign' in line
    with pytest.raises(api.ConfigError, match='give one of them'):
        api.campaign(path, 1, out, workers=2, scheduler='tcp://127.0.0.1:8786')
    with pytest.raises(api.ConfigError, match='whole number'):
        api.campaign(path, 2.5, out)
    assert not (tmp_path / 'out').exists()  # refused before anything was written
