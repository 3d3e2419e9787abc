# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Monte Carlo campaigns: many runs of one scenario in dispersed worlds, on Dask.

A campaign file (``config/campaigns/<name>.yaml``, :class:`CampaignConfig`) names a scenario,
the changes every run gets (``overrides``) and the dispersions: for each perturbed scenario key
(usually a ``truth.*`` key, :mod:`.truth`, so that only the world differs from the model) a
distribution (:class:`Dispersion`: normal, uniform or truncated normal, with its unit), and the
keys that get a fresh integer seed per run (``seeded``: the density perturbation's draw).

Reproducibility: run ``i`` of a campaign with seed ``s`` draws its values from
``numpy.random.default_rng(numpy.random.SeedSequence([s, i]))``, in the order the dispersions
are declared, so it depends on (s, i) alone: not on the number of workers, the order the runs
finish in, or which runs were already done when a campaign resumes.

Each run goes through the core (:func:`run_one`: bit-identical to the node graph, so no DDS per
run); an optimal scenario's plan does not depend on the truth, so each worker process plans it
once and reuses it (:func:`plan_once`). A run that raises, or runs longer than its timeout, is a
failure with its reason; the campaign goes on. Every finished run is written at once
(``runs/run_NNNNN.json``, atomically, and a small ``.npz`` of its altitude and Delta i for the
fan figure); a campaign started again in the same folder runs only the missing indices
(:func:`run_campaign`). The table and the statistics (:func:`campaign_statistics`) are built from
those files.

Execution: a Dask ``distributed.LocalCluster`` of ``workers`` single-threaded processes bound to
127.0.0.1 (the default), or an existing scheduler by address (``scheduler``: e.g. one started by
``dask-jobqueue`` on SLURM or PBS, or ``dask scheduler`` plus ``dask worker`` on several hosts;
the workers need this package installed and the same configuration files).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
import contextlib
import dataclasses
import json
import math
import os
from pathlib import Path
import tempfile
import time
import traceback
from typing import Any

import numpy as np

from ..config.params import Config, ConfigError, load_yaml, param
from ..config.resources import config_dir

__all__ = ['CampaignConfig', 'Dispersion', 'RunSpec', 'SuccessCriteria', 'campaign_path',
           'campaign_statistics', 'load_campaign', 'local_cluster', 'plan_once', 'read_runs',
           'run_campaign', 'run_one', 'sample_overrides', 'wilson_interval']

#: Version of the files of a campaign folder (``campaign.json``, ``runs/*.json``).
FORMAT = 1


@dataclasses.dataclass(frozen=True)
class Dispersion(Config):
    """The distribution of one dispersed scenario key (in the unit of that key)."""

    KIND = 'dispersion'

    distribution: str = param('normal', unit='', choices=('normal', 'uniform', 'truncated_normal'),
                              description='normal (mean, sigma), uniform (low, high) or '
                                          'truncated_normal (mean, sigma, low, high)')
    mean: float = param(0.0, unit='key', description='Mean (normal, truncated normal)')
    sigma: float = param(0.0, unit='key', minimum=0.0,
                         description='Standard deviation before truncation (normal, truncated)')
    low: float = param(0.0, unit='key', description='Lower bound (uniform, truncated normal)')
    high: float = param(0.0, unit='key', description='Upper bound (uniform, truncated normal)')
    unit: str = param('', unit='', description='Unit of the values, as the key declares it')

    def check(self) -> None:
        """Check that bounded distributions have low < high."""
        if self.distribution != 'normal' and not self.low < self.high:
            raise ConfigError(f'{self.distribution}: needs low < high, got low = {self.low!r}, '
                              f'high = {self.high!r}')

    def sample(self, rng: np.random.Generator) -> float:
        """Draw one value with ``rng``."""
        if self.distribution == 'normal':
            return float(rng.normal(self.mean, self.sigma))
        if self.distribution == 'uniform':
            return float(rng.uniform(self.low, self.high))
        if self.sigma == 0.0:
            return float(min(max(self.mean, self.low), self.high))
        from scipy.stats import truncnorm
        a, b = (self.low - self.mean) / self.sigma, (self.high - self.mean) / self.sigma
        return float(truncnorm.rvs(a, b, loc=self.mean, scale=self.sigma, random_state=rng))


@dataclasses.dataclass(frozen=True)
class SuccessCriteria(Config):
    """What counts as a successful run: the orbit reached and the limits held."""

    KIND = 'success criteria'

    radius_tolerance_m: float = param(1000.0, unit='m', minimum=0.0,
                                      description='|semi-major axis - target radius| at most')
    eccentricity_tolerance: float = param(1e-3, unit='1', minimum=0.0,
                                          description='Final eccentricity at most')
    inclination_tolerance_deg: float = param(0.01, unit='deg', minimum=0.0,
                                             description='|inclination - target| at most')
    heating_limits: bool = param(True, unit='',
                                 description='The 6-DOF peak heat rate and wall temperature '
                                             'within the vehicle limits')


@dataclasses.dataclass(frozen=True)
class CampaignConfig:
    """A campaign file: its scenario, fixed changes, dispersions and success criteria."""

    name: str
    scenario: str
    description: str
    overrides: dict[str, Any]
    dispersions: dict[str, Dispersion]
    seeded: tuple[str, ...]
    success: SuccessCriteria
    timeout_s: float

    def to_mapping(self) -> dict[str, Any]:
        """Return the plain form (written to ``campaign.json``, compared on resume)."""
        return {'name': self.name, 'scenario': self.scenario, 'description': self.description,
                'overrides': dict(self.overrides),
                'dispersions': {k: d.to_mapping() for k, d in self.dispersions.items()},
                'seeded': list(self.seeded), 'success': self.success.to_mapping(),
                'timeout_s': self.timeout_s}


def campaign_path(name: str) -> Path:
    """Path of campaign ``name`` (``config/campaigns/<name>.yaml``) or of a YAML path."""
    candidate = Path(name)
    if candidate.suffix in ('.yaml', '.yml'):
        if not candidate.is_file():
            raise ConfigError(f'campaign file {candidate} not found')
        return candidate
    path = config_dir() / 'campaigns' / f'{name}.yaml'
    if not path.is_file():
        known = sorted(p.stem for p in (config_dir() / 'campaigns').glob('*.yaml'))
        raise ConfigError(f'no campaign file for {name!r} (config/campaigns/{name}.yaml); '
                          f'known: {", ".join(known)}; or give a YAML path')
    return path


_CAMPAIGN_KEYS = ('description', 'scenario', 'overrides', 'dispersions', 'seeded', 'success',
                  'timeout_s')


def load_campaign(name: str) -> CampaignConfig:
    """
    Load and validate a campaign file; every dispersed key is checked against its scenario.

    Raises
    ------
    ConfigError
        Unknown key of the file, a bad distribution, or a dispersed or fixed key that the
        scenario does not have (the message names it).

    """
    from .scenarios import load_scenario
    path = campaign_path(name)
    data = load_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(f'{path}: a campaign file must be a mapping')
    unknown = sorted(set(data) - set(_CAMPAIGN_KEYS))
    if unknown:
        raise ConfigError(f'{path}: unknown key(s) {", ".join(unknown)}; a campaign file has '
                          f'{", ".join(_CAMPAIGN_KEYS)}')
    if 'scenario' not in data:
        raise ConfigError(f'{path}: scenario: missing (the scenario every run flies)')
    dispersions = {}
    for key, entry in (data.get('dispersions') or {}).items():
        dispersions[str(key)] = Dispersion.from_mapping(entry, source=f'{path}: dispersions.{key}')
    seeded = tuple(str(k) for k in data.get('seeded') or ())
    timeout = float(data.get('timeout_s', 1800.0))
    if not timeout > 0.0:
        raise ConfigError(f'{path}: timeout_s: must be > 0, got {timeout!r}')
    config = CampaignConfig(
        name=path.stem, scenario=str(data['scenario']),
        description=str(data.get('description', '')),
        overrides=dict(data.get('overrides') or {}), dispersions=dispersions, seeded=seeded,
        success=SuccessCriteria.from_mapping(data.get('success'), source=f'{path}: success'),
        timeout_s=timeout)
    # Every key the runs will change must be one of the scenario's (checked once, here).
    probe = {**config.overrides, **{k: d.mean if d.distribution != 'uniform' else d.low
                                    for k, d in dispersions.items()},
             **dict.fromkeys(seeded, 1)}
    try:
        load_scenario(config.scenario, probe)
    except ConfigError as error:
        raise ConfigError(f'{path}: {error}') from None
    return config


def sample_overrides(config: CampaignConfig, seed: int, index: int) -> dict[str, Any]:
    """
    Return the dispersed values of run ``index`` of a campaign with ``seed`` (module docstring).

    Dispersions in declaration order, then one integer in [0, 2**31) per ``seeded`` key.
    """
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))
    values: dict[str, Any] = {key: d.sample(rng) for key, d in config.dispersions.items()}
    for key in config.seeded:
        values[key] = int(rng.integers(0, 2 ** 31))
    return values


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """Everything a worker needs for one run (plain values: it travels to the worker)."""

    campaign: dict[str, Any]
    index: int
    seed: int
    sampled: dict[str, Any]
    cache_dir: str = ''


#: Plans made in this process: key -> PlaneChangeResult (one per worker process).
_PLANS: dict[str, Any] = {}


def plan_once(scenario: Any) -> Any:
    """
    Return the plan of an optimal scenario, made once per process and planner input.

    The key is everything the plan depends on (the planner settings, the vehicle and the
    planning atmosphere), never the truth: runs of a campaign that differ only in their world
    share it.
    """
    from .optimal import plan_for_scenario
    config = scenario.config
    key = repr((config.planner, scenario.vehicle.config, config.atmosphere))
    if key not in _PLANS:
        _PLANS[key] = plan_for_scenario(scenario)
    return _PLANS[key]


class _Timeout(Exception):
    """A run took longer than the campaign's ``timeout_s``."""


def _decimated(t: np.ndarray, values: np.ndarray, count: int = 400) -> np.ndarray:
    step = max(1, int(math.ceil(t.size / count)))
    return np.asarray(values)[::step]


def run_one(spec: RunSpec) -> dict[str, Any]:
    """
    Run one dispersed run through the core; return its record (never raises).

    The record: ``index``, ``seed``, ``sampled`` (the dispersed values), ``status`` (``ok`` or
    ``failed``), ``reason`` (why it failed), ``outcome`` (:func:`_outcome`), ``wall_time_s``,
    ``fan`` (decimated time [s], altitude [m] and Delta i [rad], for the figures), and the
    worker's ``worker_pid`` and peak resident memory so far ``worker_peak_rss_MB``.
    """
    from .optimal import run_optimal_scenario
    from .runner import run_inverse_scenario
    from .scenarios import load_scenario
    if spec.cache_dir:
        os.environ.setdefault('AEROASSIST_CACHE_DIR', spec.cache_dir)
    started = time.perf_counter()
    campaign = spec.campaign
    timeout = float(campaign['timeout_s'])

    def watchdog(t: float, duration: float) -> None:
        if time.perf_counter() - started > timeout:
            raise _Timeout(f'timed out after {timeout:g} s at t = {t:.1f} s of {duration:.1f} s')
    record: dict[str, Any] = {'format': FORMAT, 'index': spec.index, 'seed': spec.seed,
                              'sampled': dict(spec.sampled)}
    try:
        scenario = load_scenario(campaign['scenario'], {**campaign['overrides'], **spec.sampled})
        if scenario.kind == 'inverse':
            histories, summary = run_inverse_scenario(scenario, watchdog)
        else:
            histories, summary = run_optimal_scenario(scenario, watchdog,
                                                      plan=plan_once(scenario))
        record['status'], record['reason'] = 'ok', ''
        record['outcome'] = _outcome(summary, scenario, SuccessCriteria.from_mapping(
            campaign['success']))
        t = np.asarray(histories['t'])
        record['fan'] = {'t_s': _decimated(t, t).tolist(),
                         'altitude_m': _decimated(t, histories['state/altitude']).tolist(),
                         'inclination_change_rad': _decimated(
                             t, histories['state/inclination_change']).tolist()}
    except _Timeout as error:
        record.update(status='failed', reason=f'timeout: {error}', outcome={}, fan={})
    except Exception as error:  # noqa: B902 (a campaign records every failure and goes on)
        last = traceback.extract_tb(error.__traceback__)[-1]
        record.update(status='failed', outcome={}, fan={},
                      reason=f'{type(error).__name__}: {error} ({Path(last.filename).name}:'
                             f'{last.lineno})')
    record['wall_time_s'] = time.perf_counter() - started
    record['worker_pid'] = os.getpid()
    import resource
    record['worker_peak_rss_MB'] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return record


def _outcome(summary: Mapping[str, Any], scenario: Any,
             success: SuccessCriteria) -> dict[str, Any]:
    """Figures of a finished run: orbit errors, propellant, heating margins, re-plans, success."""
    heating = scenario.vehicle.heating
    flown = summary.get('inverse', summary)
    heat = float(flown['max_heat_rate_W_cm2'])
    wall = float(flown['max_wall_temperature_K'])
    out: dict[str, Any] = {
        'max_heat_rate_W_cm2': heat, 'max_wall_temperature_K': wall,
        'heat_rate_margin': 1.0 - heat / heating.heat_rate_limit_W_cm2,
        'wall_temperature_margin_K': heating.wall_temperature_limit_K - wall,
        'max_speed_error_m_s': float(summary.get('max_tracking_error', {}).get('speed', 0.0)),
    }
    limits_held = heat <= heating.heat_rate_limit_W_cm2 and \
        wall <= heating.wall_temperature_limit_K
    orbits = summary.get('exit_guidance')
    if orbits:
        replanned, open_loop = orbits['re_planned'], orbits['open_loop']
        lands = (abs(replanned['radius_error_m']) <= success.radius_tolerance_m
                 and replanned['eccentricity'] <= success.eccentricity_tolerance
                 and abs(replanned['inclination_error_deg']) <= success.inclination_tolerance_deg)
        out.update({
            'propellant_fraction': replanned['propellant_fraction'],
            'propellant_fraction_planned': summary['propellant_fraction'],
            'radius_error_m': replanned['radius_error_m'],
            'eccentricity': replanned['eccentricity'],
            'inclination_error_deg': replanned['inclination_error_deg'],
            'exit_apoapsis_altitude_m': replanned['apoapsis_altitude_m'],
            'circularization_delta_v_m_s': replanned['delta_v_m_s'],
            'open_loop_radius_error_m': open_loop['radius_error_m'],
            'open_loop_inclination_error_deg': open_loop['inclination_error_deg'],
            'lands_in_target': lands})
        # Closed-loop guidance (guidance.replan_period_s): the re-plans made during the pass
        # and those that failed (the plan flown kept); 0 for an open-loop pass.
        replan = summary.get('replan') or {}
        out['replans'] = int(replan.get('attempts', 0))
        out['replans_failed'] = int(replan.get('failed', 0))
    else:  # a prescribed (inverse) maneuver: no target orbit
        lands = True
        out['propellant_fraction'] = summary['propellant_fraction']
    out['limits_held'] = limits_held
    out['success'] = bool(lands and (limits_held or not success.heating_limits))
    return out


def _write_json(path: Path, data: Mapping[str, Any]) -> None:
    """Write JSON atomically (a temporary file renamed over the target)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f'.{path.name}.')
    try:
        with os.fdopen(fd, 'w', encoding='utf-8') as stream:
            json.dump(data, stream, indent=1, allow_nan=True)
            stream.write('\n')
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_runs(out_dir: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """Return the records of the finished runs of a campaign folder, by index."""
    records = []
    for path in sorted((Path(out_dir) / 'runs').glob('run_*.json')):
        records.append(json.loads(path.read_text(encoding='utf-8')))
    return sorted(records, key=lambda r: r['index'])


def run_campaign(config: CampaignConfig, runs: int, seed: int, out_dir: str | os.PathLike[str],
                 workers: int = 2, scheduler: str | None = None,
                 on_record: Callable[[dict[str, Any], int, int], None] | None = None,
                 run_function: Callable[[RunSpec], dict[str, Any]] = run_one,
                 processes: bool = True) -> list[dict[str, Any]]:
    """
    Run (or resume) a campaign into ``out_dir``; return every record, by index.

    Parameters
    ----------
    config
        The campaign.
    runs, seed
        Number of runs (indices 0 .. runs - 1) and the campaign seed.
    out_dir
        The campaign folder: ``campaign.json`` (settings) and ``runs/`` (one record per run).
        Runs already recorded there are kept and not run again, if the folder's settings are
        the same (else :class:`ConfigError`).
    workers
        Worker processes of the local cluster (ignored with ``scheduler``).
    scheduler
        Address of an existing Dask scheduler (``tcp://host:8786``), or None for a
        ``LocalCluster`` on 127.0.0.1.
    on_record
        Called as ``on_record(record, done, total)`` when a run finishes (progress).
    run_function
        What runs one :class:`RunSpec` (default :func:`run_one`; a test may inject a failure).
    processes
        Local cluster of processes (default) or of threads in this process.

    """
    out = Path(out_dir)
    settings: dict[str, Any] = {'format': FORMAT, 'campaign': config.to_mapping(),
                                'seed': int(seed)}
    settings_path = out / 'campaign_settings.json'
    if settings_path.is_file():
        previous = json.loads(settings_path.read_text(encoding='utf-8'))
        if previous != json.loads(json.dumps(settings)):
            raise ConfigError(f'{out}: holds a campaign with other settings (campaign file or '
                              'seed); resume it with the same ones, or use another --out')
    _write_json(settings_path, settings)
    done = {r['index'] for r in read_runs(out) if r['index'] < runs}
    todo = [i for i in range(runs) if i not in done]
    cache = os.environ.get('AEROASSIST_CACHE_DIR', '')
    specs = [RunSpec(settings['campaign'], i, int(seed), sample_overrides(config, seed, i),
                     cache) for i in todo]
    count = len(done)
    if specs:
        with _environment_kept():
            _run_on_dask(specs, runs, count, out, workers, scheduler, on_record, run_function,
                         processes)
    return [r for r in read_runs(out) if r['index'] < runs]


@contextlib.contextmanager
def _environment_kept() -> Iterator[None]:
    """
    Give ``os.environ`` back as it was: Dask's nanny sets OMP/MKL/OPENBLAS_NUM_THREADS=1 in it.

    The nanny writes ``distributed.nanny.pre-spawn-environ`` into the calling process's own
    environment before it spawns a worker, and leaves it there; a graph run or any child process
    started later from the same Python session would inherit it.
    """
    saved = dict(os.environ)
    try:
        yield
    finally:
        for key in set(os.environ) - set(saved):
            del os.environ[key]
        os.environ.update(saved)


def local_cluster(workers: int, processes: bool = True) -> Any:
    """
    Start the campaigns' Dask ``LocalCluster``: ``workers`` single-threaded workers, no dashboard.

    Processes talk over TCP on the loopback only (127.0.0.1); threads run in this process (no
    network). The caller closes it.
    """
    from dask.distributed import LocalCluster
    where = {'host': '127.0.0.1'} if processes else {}
    return LocalCluster(n_workers=max(1, int(workers)), threads_per_worker=1,
                        processes=processes, dashboard_address=None, **where)


def _run_on_dask(specs: list[RunSpec], runs: int, count: int, out: Path, workers: int,
                 scheduler: str | None, on_record: Callable[..., Any] | None,
                 run_function: Callable[[RunSpec], dict[str, Any]], processes: bool) -> None:
    """Run ``specs`` on a local cluster or ``scheduler``, writing each record (run_campaign)."""
    from dask.distributed import as_completed, Client
    if scheduler:
        client, cluster = Client(scheduler), None
    else:
        cluster = local_cluster(workers, processes)
        client = Client(cluster)
    try:
        futures = client.map(run_function, specs, pure=False)
        for future in as_completed(futures):
            try:
                record = future.result()
            except Exception as error:  # noqa: B902 (a lost worker fails its run only)
                spec = specs[futures.index(future)]
                record = {'format': FORMAT, 'index': spec.index, 'seed': spec.seed,
                          'sampled': spec.sampled, 'status': 'failed', 'outcome': {},
                          'fan': {}, 'reason': f'{type(error).__name__}: {error}',
                          'wall_time_s': math.nan}
            _write_json(out / 'runs' / f'run_{record["index"]:05d}.json', record)
            count += 1
            if on_record is not None:
                on_record(record, count, runs)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def wilson_interval(successes: int, trials: int, z: float = 1.959963984540054
                    ) -> tuple[float, float]:
    """
    Return the Wilson score interval of a binomial proportion (95 % by default).

    Wilson, "Probable inference, the law of succession, and statistical inference", JASA 22
    (1927); good coverage also for proportions near 0 or 1 and small samples.
    """
    if trials <= 0:
        return (0.0, 1.0)
    p = successes / trials
    denominator = 1.0 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    return (max(0.0, centre - half), min(1.0, centre + half))


#: Outcome figures summarized by percentiles in ``campaign.json``.
PERCENTILE_KEYS = ('propellant_fraction', 'heat_rate_margin', 'wall_temperature_margin_K',
                   'max_heat_rate_W_cm2', 'max_wall_temperature_K', 'radius_error_m',
                   'inclination_error_deg', 'open_loop_radius_error_m',
                   'open_loop_inclination_error_deg', 'circularization_delta_v_m_s',
                   'max_speed_error_m_s')


def campaign_statistics(records: Sequence[Mapping[str, Any]],
                        percentiles: Sequence[float] = (5.0, 50.0, 95.0)) -> dict[str, Any]:
    """
    Return the statistics of a campaign's records (the body of ``campaign.json``).

    Success probability with its Wilson 95 % interval (failed runs count as unsuccessful),
    failures with their reasons, and percentiles of every outcome figure over the runs that
    finished.
    """
    finished = [r for r in records if r.get('status') == 'ok']
    successes = sum(bool(r['outcome'].get('success')) for r in finished)
    low, high = wilson_interval(successes, len(records))
    stats: dict[str, Any] = {
        'runs': len(records), 'finished': len(finished),
        'failed': len(records) - len(finished), 'successes': successes,
        'success_probability': successes / len(records) if records else math.nan,
        'success_probability_95': [low, high],
        'failures': {str(r['index']): r.get('reason', '') for r in records
                     if r.get('status') != 'ok'},
        'percentiles': {}}
    for key in PERCENTILE_KEYS:
        values = np.array([r['outcome'][key] for r in finished if key in r['outcome']],
                          dtype=float)
        if values.size:
            stats['percentiles'][key] = {f'p{p:g}': float(np.percentile(values, p))
                                         for p in percentiles}
            stats['percentiles'][key].update(min=float(values.min()), max=float(values.max()))
    times = np.array([r['wall_time_s'] for r in records if r.get('status') == 'ok'],
                     dtype=float)
    stats['run_wall_time_s'] = ({'median': float(np.median(times)), 'max': float(times.max())}
                                if times.size else {})
    return stats
