# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
The Python API (:mod:`aeroassist_ros.api`) against the command line for the same inputs.

A plan and a run made through the API equal what ``aeroassist plan`` and ``aeroassist run
--core-only`` write for the same inputs (and the run equals the core runner's, the path the
command took before it became a layer over the API); a bad argument raises the error the
command reports, with the same message; the API imports no ROS module and ``import
aeroassist_ros`` imports nothing heavy.
"""

import json
import math
from pathlib import Path
import subprocess
import sys
import tempfile

from aeroassist_ros import api, cli
from aeroassist_ros.core.mission.histories import read_histories
from aeroassist_ros.core.mission.runner import run_scenario
from aeroassist_ros.core.planner.problems.plane_change import write_plan
import numpy as np
import pytest

#: A short case 1 (200 steps of 0.1 s) and a coarse plan (one start, 10 x 5 mesh).
SHORT_RUN = {'inverse': {'duration_s': 20.0}}
SHORT_SET = ['--set', 'inverse.duration_s=20.0']
COARSE_PLAN = {'coarse_start': False, 'guess': {'starts': 1},
               'transcription': {'intervals': 10, 'degree': 5}}
COARSE_SET = ['--set', 'coarse_start=false', '--set', 'guess.starts=1',
              '--set', 'transcription.intervals=10', '--set', 'transcription.degree=5']
#: Summary keys that are wall-clock measurements (differ between two runs of the same input).
TIMINGS = {'wall_time_s', 'solve_time_s', 'build_time_s', 'planning_time_s', 'stage_times_s',
           'engine_time_s', 'engine_steps_per_s', 'discretize_time_s'}


def _without_timings(value):
    if isinstance(value, dict):
        return {k: _without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [_without_timings(v) for v in value]
    return value


def _json(value):
    """Return the value as summary.json holds it (written by the plan writer, read back)."""
    with tempfile.TemporaryDirectory() as folder:
        write_plan(folder, value, {})
        return json.loads((Path(folder) / 'summary.json').read_text())


def _cli_error(capsys, *argv, code=2):
    """Run the command ``argv``: it must exit with ``code`` and one line on stderr (returned)."""
    exit_code = cli.main(list(argv))
    err = capsys.readouterr().err.strip().splitlines()
    assert exit_code == code and len(err) == 1, (exit_code, err)
    return err[0]


#: Planner settings under which IPOPT stops after two iterations: no feasible plan.
STOPPED = {'ipopt': {'max_iterations': 2}, 'mesh_refinements': 0}
STOPPED_SET = ['ipopt.max_iterations=2', 'mesh_refinements=0']


# -- without ROS, and light ---------------------------------------------------------------------

_PROBE = """
import importlib.abc, sys
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('rclpy', 'rosidl_runtime_py', 'std_msgs', 'sensor_msgs'):
            raise ImportError('imported ROS module ' + name)
import aeroassist_ros
assert 'numpy' not in sys.modules and 'casadi' not in sys.modules, 'import aeroassist_ros is heavy'
sys.meta_path.insert(0, Block())
from aeroassist_ros import plan, run, load_vehicle
from aeroassist_ros import api
assert plan is api.plan and run is api.run and load_vehicle is api.load_vehicle
print(api.load_vehicle().name)
"""


def test_the_api_imports_without_ros_and_the_package_import_stays_light():
    result = subprocess.run([sys.executable, '-c', _PROBE], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().splitlines()[-1] == 'reference_spacecraft'


# -- vehicles and scenarios with Python values --------------------------------------------------

def test_changes_as_sections_dotted_keys_and_strings_are_the_same_change():
    by_section = api.load_vehicle(heating={'emissivity': 0.9}, mass={'dry_mass_kg': 8000.0})
    by_key = api.load_vehicle(changes={'heating.emissivity': 0.9, 'mass.dry_mass_kg': 8000.0})
    assert by_section.config == by_key.config
    assert by_section.heating.emissivity == 0.9 and by_section.mass.dry_mass_kg == 8000.0
    changed = api.change_vehicle(api.load_vehicle(), heating={'emissivity': 0.9})
    assert changed.heating.emissivity == 0.9
    scenario = api.load_scenario('case1', inverse={'duration_s': 20.0, 'step_s': 0.05},
                                 vehicle_overrides={'propulsion': {'pulse_width_s': 0.01}})
    # What --set gives for the same values (the command's strings).
    from aeroassist_ros.core.mission.scenarios import load_scenario
    reference = load_scenario('case1', ['inverse.duration_s=20.0', 'inverse.step_s=0.05',
                                        'vehicle_overrides.propulsion.pulse_width_s=0.01'])
    assert scenario.config == reference.config
    assert scenario.vehicle.config == reference.vehicle.config
    again = api.change_scenario(scenario, atmosphere={'density_scale': 1.05})
    assert again.config.atmosphere.density_scale == 1.05
    assert again.config.inverse.step_s == 0.05       # the earlier changes stay
    assert again.vehicle.propulsion.pulse_width_s == 0.01


def test_a_vehicle_object_is_flown_as_given():
    vehicle = api.load_vehicle('reference_spacecraft_rarefied')
    scenario = api.load_scenario('case1', vehicle=vehicle)
    assert scenario.vehicle is vehicle
    by_name = api.load_scenario('case1', vehicle='reference_spacecraft_rarefied')
    assert by_name.vehicle.config == vehicle.config
    assert api.change_scenario(scenario, inverse={'duration_s': 5.0}).vehicle is vehicle


# -- the same errors as the command -------------------------------------------------------------

def test_a_bad_scenario_change_raises_the_commands_error(capsys, tmp_path):
    with pytest.raises(api.ConfigError) as info:
        api.run('case1', inverse={'step_s': -1})
    line = _cli_error(capsys, 'run', 'case1', '--core-only', '--out', str(tmp_path / 'a'),
                      '--set', 'inverse.step_s=-1')
    assert line == f'aeroassist run: {info.value}'
    assert 'inverse.step_s: -1 is below the minimum' in line
    with pytest.raises(api.ConfigError) as info:
        api.load_scenario('case1', inverse={'step_sz': 0.1})
    line = _cli_error(capsys, 'run', 'case1', '--core-only', '--out', str(tmp_path / 'b'),
                      '--set', 'inverse.step_sz=0.1')
    assert line == f'aeroassist run: {info.value}' and 'did you mean inverse.step_s' in line
    with pytest.raises(api.ConfigError) as info:
        api.run('case9')
    line = _cli_error(capsys, 'run', 'case9', '--core-only', '--out', str(tmp_path / 'c'))
    assert line == f'aeroassist run: {info.value}' and "unknown scenario 'case9'" in line
    with pytest.raises(api.ConfigError, match='a key must be a non-empty string'):
        api.load_scenario('case1', {3: 1.0})


def test_a_bad_planner_setting_or_vehicle_raises_the_commands_error(capsys, tmp_path):
    with pytest.raises(api.ConfigError) as info:
        api.plan(5.0, heating_margn=0.1)
    line = _cli_error(capsys, 'plan', '--delta-i-deg', '5', '--out', str(tmp_path / 'a'),
                      '--set', 'heating_margn=0.1')
    assert line == f'aeroassist plan: {info.value}' and 'heating_margin' in line
    with pytest.raises(api.ConfigError) as info:
        api.plan(5.0, vehicle='no_such_vehicle')
    line = _cli_error(capsys, 'plan', '--delta-i-deg', '5', '--out', str(tmp_path / 'b'),
                      '--vehicle', 'no_such_vehicle')
    assert line == f'aeroassist plan: {info.value}'
    with pytest.raises(api.ConfigError) as info:
        api.load_vehicle(heating={'emissivity': 2.0})
    assert 'heating.emissivity' in str(info.value) and 'above the maximum' in str(info.value)


def test_no_feasible_plan_raises_the_commands_error(capsys, tmp_path):
    """IPOPT stopped after two iterations: PlaneChangeUnreachable, the command's exit 3."""
    with pytest.raises(api.PlaneChangeUnreachable) as info:
        api.plan(5.0, **{**COARSE_PLAN, **STOPPED})
    assert isinstance(info.value, api.PlannerError)
    line = _cli_error(capsys, 'plan', '--delta-i-deg', '5', '--quiet', '--out',
                      str(tmp_path / 'plan'), *COARSE_SET,
                      *[arg for item in STOPPED_SET for arg in ('--set', item)], code=3)
    assert line == f'aeroassist plan: {info.value}'
    assert 'Maximum_Iterations_Exceeded' in line


def test_a_failed_step_or_plan_of_a_run_raises_the_commands_error(capsys, tmp_path):
    """The core-only command reports the API's error in one line: exit 1, or 3 for no plan."""
    stalled = {'inverse': {'duration_s': 1.0, 'newton_max_iterations': 1,
                           'newton_tolerance': 1e-15}}
    with pytest.raises(api.InverseError) as info:
        api.run('case1', stalled)
    assert 'step 0 (t = 0.000 s): c.g. level did not converge' in str(info.value)
    assert 'np.float64' not in str(info.value)
    line = _cli_error(capsys, 'run', 'case1', '--core-only', '--quiet', '--out',
                      str(tmp_path / 'a'), '--set', 'inverse.duration_s=1',
                      '--set', 'inverse.newton_max_iterations=1',
                      '--set', 'inverse.newton_tolerance=1e-15', code=1)
    assert line == f'aeroassist run: {info.value}'
    with pytest.raises(api.PlaneChangeUnreachable) as info:
        api.run('optimal_5deg', planner={**COARSE_PLAN, **STOPPED})
    sets = [arg for item in COARSE_SET[1::2] + STOPPED_SET for arg in ('--set', f'planner.{item}')]
    line = _cli_error(capsys, 'run', 'optimal_5deg', '--core-only', '--quiet', '--out',
                      str(tmp_path / 'b'), *sets, code=3)
    assert line == f'aeroassist run: {info.value}'


def test_a_run_that_cannot_be_read_raises_the_analyze_commands_error(capsys, tmp_path):
    empty = tmp_path / 'empty'
    empty.mkdir()
    for path, reason in ((tmp_path / 'nowhere', 'no such file or directory'),
                         (empty, 'is empty: expected a run directory')):
        with pytest.raises(api.AnalysisError) as info:
            api.load_run(path)
        line = _cli_error(capsys, 'analyze', str(path), '--out', str(tmp_path / 'report'))
        assert line == f'aeroassist analyze: {info.value}'
        assert line.startswith(f'aeroassist analyze: {path}') and reason in line


# -- a run through the API is the command's run -------------------------------------------------

@pytest.fixture(scope='module')
def short_runs(tmp_path_factory):
    """case1 for 20 s: through the API, the command and the core runner."""
    root = tmp_path_factory.mktemp('api_runs')
    run = api.run('case1', SHORT_RUN)
    assert cli.main(['run', 'case1', '--core-only', '--quiet', '--out', str(root / 'cli'),
                     *SHORT_SET]) == 0
    run_scenario('case1', root / 'core', ['inverse.duration_s=20.0'])
    return run, root


def test_the_api_run_equals_the_commands_and_the_core_runners(short_runs):
    run, root = short_runs
    for folder in ('cli', 'core'):
        histories = read_histories(root / folder / 'histories.npz')
        assert set(histories) == set(run.histories), folder
        for key, values in histories.items():
            np.testing.assert_array_equal(run.histories[key], values, err_msg=f'{folder} {key}')
        summary = json.loads((root / folder / 'summary.json').read_text())
        assert _without_timings(_json(run.summary)) == _without_timings(summary), folder
    assert run.histories['t'].size == 200
    assert run.summary['overrides'] == ['inverse.duration_s=20.0']
    assert run.propellant_fraction == run.summary['propellant_fraction'] > 0.0
    assert set(run.tracking_errors) == {'speed', 'altitude', 'sideslip', 'bank_angle'}
    speed = run.series('state/speed')
    assert speed.unit == 'm/s' and speed.values.shape == run.histories['t'].shape


def test_a_saved_run_reads_back_into_the_same_run_with_figures_and_report(short_runs, tmp_path):
    run, root = short_runs
    saved = run.save(tmp_path / 'run')
    assert saved.source == tmp_path / 'run'
    read = api.load_run(tmp_path / 'run')
    assert read.scenario is not None and read.scenario.config == run.scenario.config
    assert read.summary == _json(run.summary)
    for key, values in run.histories.items():
        np.testing.assert_array_equal(read.histories[key], values, err_msg=key)
    figures = read.figures()
    assert 'fig2_case1' in figures
    report = saved.report()
    assert report == tmp_path / 'run' / 'report.md'
    text = report.read_text()
    assert '`inverse.duration_s=20.0`' in text
    with pytest.raises(ValueError, match='give out_dir'):
        run.report()
    with pytest.raises(api.AnalysisError):
        api.load_run(tmp_path / 'nothing_here')


# -- a plan through the API is the command's plan -----------------------------------------------

@pytest.fixture(scope='module')
def coarse_plans(tmp_path_factory):
    """Plan 5 deg on a coarse mesh, through the API and through ``aeroassist plan``."""
    root = tmp_path_factory.mktemp('api_plans')
    plan = api.plan(5.0, **COARSE_PLAN)
    assert cli.main(['plan', '--delta-i-deg', '5', '--quiet', '--out', str(root / 'cli'),
                     *COARSE_SET]) == 0
    return plan, root / 'cli'


def test_the_api_plan_equals_the_commands(coarse_plans):
    plan, folder = coarse_plans
    summary = json.loads((folder / 'summary.json').read_text())
    assert _without_timings(_json(plan.summary)) == _without_timings(summary)
    with np.load(folder / 'profiles.npz') as profiles:
        assert set(profiles.files) == set(plan.profiles)
        for key in profiles.files:
            np.testing.assert_array_equal(plan.profiles[key], profiles[key], err_msg=key)


def test_the_api_sweep_equals_the_commands_and_bad_angles_raise_its_error(capsys, tmp_path):
    """api.sweep and ``aeroassist plan --sweep``: the same plans, the same refusal."""
    plans = api.sweep([2.0, 3.0], check=False, **COARSE_PLAN)
    assert [p.summary['delta_i_target_deg'] for p in plans] == pytest.approx([2.0, 3.0],
                                                                             abs=1e-12)
    assert [p.summary['config']['delta_i_deg'] for p in plans] == [2.0, 3.0]
    code = cli.main(['plan', '--sweep', '2,3', '--no-check', '--quiet', '--out',
                     str(tmp_path / 'sweep'), *COARSE_SET])
    capsys.readouterr()
    assert code == 0
    rows = (tmp_path / 'sweep' / 'sweep.csv').read_text().splitlines()[1:]
    assert [float(r.split(',')[1]) for r in rows] == [
        float(f'{p.propellant_fraction:.6g}') for p in plans]
    with pytest.raises(api.ConfigError) as info:
        api.sweep([3.0, 2.0])
    assert 'two increasing angles' in str(info.value)
    assert _cli_error(capsys, 'plan', '--sweep', '3,2', '--out', str(tmp_path / 'bad')) == \
        f'aeroassist plan: --sweep: {info.value}'


def test_the_plan_result_object(coarse_plans):
    plan, folder = coarse_plans
    assert plan.result is not None and plan.delta_i_deg == 5.0
    # Invariants of the result, not its numbers: the impulses are the rocket equation's
    # propellant, the mass budget closes, the all-propulsive reference costs more.
    c = plan.result.problem.exhaust_velocity_m_s
    m_i = plan.result.problem.initial_mass_kg
    deorbit, circularization = plan.impulses
    assert deorbit.name == 'deorbit' and deorbit.time_s == 0.0
    assert math.isclose(deorbit.propellant_kg,
                        m_i * (1 - math.exp(-deorbit.magnitude_m_s / c)), rel_tol=1e-12)
    assert math.isclose(np.linalg.norm(deorbit.up_east_north_m_s), deorbit.magnitude_m_s,
                        rel_tol=1e-12)
    burned = (sum(i.propellant_kg for i in plan.impulses)
              + sum(a.propellant_kg for a in plan.thrust_arcs))
    assert math.isclose(burned / m_i, plan.propellant_fraction, rel_tol=2e-3)
    assert plan.propellant_fraction < plan.propulsive_fraction
    assert plan.lands and plan.reintegration.lands_in_target
    altitude = plan.profile('altitude_m')
    assert altitude.unit == 'm' and altitude.values.size == plan.profiles['time_s'].size
    heat = plan.profile('heat_rate')       # the name without its unit: the same profile
    assert heat.unit == 'W/cm^2'
    np.testing.assert_allclose(heat.to('W/m^2').values, 1e4 * plan.profiles['heat_rate_W_cm2'])
    assert plan.units['heat_rate_W_cm2'] == 'W/cm^2'
    # The same plan read from the command's folder: the same impulses, arcs and check.
    read = api.load_plan(folder)
    assert read.result is None and read.source == folder
    assert read.impulses == plan.impulses and read.thrust_arcs == plan.thrust_arcs
    assert read.reintegration.as_dict() == plan.reintegration.as_dict()
    assert 'fig5a_optimal_5deg' in read.figures()
    with pytest.raises(api.AnalysisError, match='not a plan folder'):
        api.load_plan(Path(folder).parent / 'nowhere')
