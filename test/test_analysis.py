# Copyright 2026 aeroassist_ros maintainers
# SPDX-License-Identifier: Apache-2.0
"""
Analysis: unit-tagged series, derived quantities, the paper's figures, the report, the CLI.

Runs are short core-only runs (20 s of each inverse maneuver) written to temporary folders by
the same :func:`~aeroassist_ros.core.mission.runner.run_scenario` as
``aeroassist run --core-only``.
Derived quantities are checked against independent computations (the mass equation C6, L/D
recovered from the recorded motion against the aerodynamic model, (L/D)max as an upper bound);
figures are rendered and their text checked for overlaps; bad input gets a clear error.
"""

import importlib.util
import json
import math
import sys
import warnings

from aeroassist_ros import cli
from aeroassist_ros.analysis import figures as F
from aeroassist_ros.analysis.checks import check_run, ReportConfig
from aeroassist_ros.analysis.comparison import comparison_rows, paper_rows
from aeroassist_ros.analysis.loading import find_runs
from aeroassist_ros.analysis.report import write_report
from aeroassist_ros.analysis.run_data import RunData
from aeroassist_ros.analysis.series import AnalysisError, Series
from aeroassist_ros.core.earth.constants import STANDARD_GRAVITY_M_S2
from aeroassist_ros.core.mission.histories import read_histories
from aeroassist_ros.core.mission.runner import run_scenario
import numpy as np
import pytest

SCENARIOS = ('case1', 'case1_onoff', 'case2', 'case3_nominal', 'case3_redundant')
SHORT = ['inverse.duration_s=20']
HAVE_BAG_HISTORIES = importlib.util.find_spec('aeroassist_ros.bags.histories') is not None


@pytest.fixture(scope='module')
def run_dirs(tmp_path_factory):
    """Each inverse scenario run for 20 s through the core, in its own run folder."""
    root = tmp_path_factory.mktemp('runs')
    for name in SCENARIOS:
        run_scenario(name, root / name, SHORT)
    return root


@pytest.fixture(scope='module')
def runs(run_dirs):
    return {name: RunData.load(run_dirs / name) for name in SCENARIOS}


def text_overlaps(fig):
    """
    Find text of a rendered figure that overlaps other text or sticks out of the figure.

    Returns pairs of overlapping visible texts (axis and tick labels, titles, legend entries)
    and ``('outside', text)`` entries for texts cut by the figure's edge.
    """
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = []

    def add(artist, owner):
        if artist.get_visible() and artist.get_text().strip():
            box = artist.get_window_extent(renderer)
            if box.width > 0 and box.height > 0:
                boxes.append((box.expanded(0.98, 0.9), owner, artist.get_text()))

    if fig._suptitle is not None:
        add(fig._suptitle, 'suptitle')
    for legend in fig.legends:
        for text in legend.get_texts():
            add(text, 'legend')
    for index, ax in enumerate(fig.axes):
        if not ax.get_visible():
            continue
        for axis_name in ('x', 'y'):
            axis = getattr(ax, f'{axis_name}axis')
            add(axis.label, f'{index}-{axis_name}label')
            low, high = sorted(axis.get_view_interval())
            span = high - low
            for tick in axis.get_major_ticks():  # only the ticks drawn: inside the view
                if low - 1e-9 * span <= tick.get_loc() <= high + 1e-9 * span:
                    add(tick.label1, f'{index}-{axis_name}tick')
                    add(tick.label2, f'{index}-{axis_name}tick')
        add(ax.title, f'{index}-title')
    width, height = fig.canvas.get_width_height()
    out = [('outside', text) for box, _, text in boxes
           if box.x0 < -1 or box.y0 < -1 or box.x1 > width + 1 or box.y1 > height + 1]
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            (a, oa, ta), (b, ob, tb) = boxes[i], boxes[j]
            if a.overlaps(b):
                out.append((oa, ta, ob, tb))
    return out


# -- series ---------------------------------------------------------------------------------


def test_series_converts_units_and_rejects_bad_input():
    s = Series('angle_of_attack', 'rad', np.array([0.0, 1.0]), np.array([math.pi / 2, -math.pi]))
    assert np.allclose(s.to('deg').values, [90.0, -180.0])
    assert s.display().unit == 'deg'
    assert np.allclose(Series('heat_rate', 'W/m^2', [0.0], [5e5]).to('W/cm^2').values, [50.0])
    assert np.allclose(s.to('deg').to('rad').values, s.values)
    with pytest.raises(AnalysisError, match="no conversion from 'rad' to 'K'"):
        s.to('K')
    with pytest.raises(AnalysisError, match='3 values for 2 times'):
        Series('speed', 'm/s', [0.0, 1.0], [1.0, 2.0, 3.0])


def test_run_data_returns_exactly_what_was_recorded(run_dirs, runs):
    recorded = read_histories(run_dirs / 'case2' / 'histories.npz')
    run = runs['case2']
    assert set(run.histories) == set(recorded)
    for key, value in recorded.items():
        assert np.array_equal(run.histories[key], value), key
    assert run.summary == json.loads((run_dirs / 'case2' / 'summary.json').read_text())
    speed = run.state('speed')
    assert speed.unit == 'm/s' and np.array_equal(speed.values, recorded['state/speed'])
    assert np.array_equal(speed.t, recorded['t'])
    assert run.control('elevator').unit == 'rad' and run.control('thrust').unit == 'N'
    assert run.thrust_mode == 'continuous' and runs['case1_onoff'].thrust_mode == 'pulses'
    assert run.control('throttle').unit == '1'
    assert runs['case1_onoff'].control('pulse_frequency').unit == 'Hz'
    assert set(run.imposed_outputs()) == {'speed', 'altitude', 'latitude', 'roll_rate_law'}
    error = run.tracking_error('altitude')
    assert np.array_equal(error.values, recorded['achieved/altitude'] - recorded[
        'desired/altitude'])
    assert run.tracking_errors() == pytest.approx(run.summary['max_tracking_error'])
    assert run.scenario == 'case2' and run.paper['figure'] == 'Fig. 3'
    # The run's --set values are recorded in its summary and read back with it.
    assert run.overrides == list(SHORT) and run.kind == 'inverse'


def test_missing_keys_get_errors_naming_them(runs):
    with pytest.raises(AnalysisError, match="no 'state/nonsense'.*speed"):
        runs['case1'].state('nonsense')
    with pytest.raises(AnalysisError, match='no planner profile'):
        runs['case1'].plan('altitude')
    with pytest.raises(AnalysisError, match='no time axis'):
        RunData({'state/speed': np.zeros(3)})
    with pytest.raises(AnalysisError, match='state/speed has 2 samples for 3 times'):
        RunData({'t': np.zeros(3), 'state/speed': np.zeros(2)})


def test_propellant_used_follows_the_mass_equation(runs):
    # C6: m' = -T / c with c = Isp g0; the thrust is held over each step.
    for name in ('case1', 'case3_nominal'):
        run = runs[name]
        exhaust = run.vehicle.propulsion.specific_impulse_s * STANDARD_GRAVITY_M_S2
        thrust = run.control('thrust').values
        dt = np.diff(run.t)
        expected = np.concatenate([[0.0], np.cumsum(thrust[:-1] * dt / exhaust)])
        used = run.propellant_used()
        assert used.unit == 'kg'
        assert np.allclose(used.values, expected, rtol=1e-9, atol=1e-9)
        final = (run.initial_mass_kg - run.final_mass_kg) / run.initial_mass_kg
        assert run.propellant_fraction == pytest.approx(final, rel=1e-12)


def test_lift_to_drag_from_the_motion_matches_the_aerodynamic_model(runs):
    # Two independent routes to L/D: the model at the recorded angles and flow condition, and
    # the aerodynamic force recovered from the recorded translational motion (finite
    # differences over a step: error of order dt^2).
    for name in ('case1', 'case2'):
        run = runs[name]
        model = run.lift_to_drag('model')
        forces = run.lift_to_drag('forces')
        assert len(forces) == len(model)
        midpoint = 0.5 * (model.values[1:] + model.values[:-1])
        relative = np.abs(forces.values[:-1] - midpoint) / np.abs(midpoint)
        assert np.median(relative) < 1e-3, name
        assert np.max(relative) < 1e-2, name
    with pytest.raises(AnalysisError, match='on-off thrust'):
        runs['case1_onoff'].lift_to_drag('forces')
    with pytest.raises(AnalysisError, match='source'):
        runs['case1'].lift_to_drag('wind tunnel')


def test_efficiency_never_exceeds_its_maximum(runs):
    for name in ('case1', 'case2', 'case3_redundant'):
        run = runs[name]
        ld = run.lift_to_drag('model').values
        ld_max, alpha = run.max_lift_to_drag(samples=len(run.t))
        assert np.all(ld <= ld_max.values + 1e-9), name
        assert np.all((alpha.to('deg').values > 0) & (alpha.to('deg').values < 45)), name


def test_heating_recomputed_from_the_states_equals_the_recorded_one(runs):
    run = runs['case3_nominal']
    stripped = RunData({k: v for k, v in run.histories.items() if not k.startswith('derived/')},
                       run.summary)
    assert np.allclose(stripped.heat_rate().values, run.heat_rate().values, rtol=1e-12)
    assert np.allclose(stripped.wall_temperature().values, run.wall_temperature().values,
                       rtol=1e-12)
    limits = run.heat_limits()
    assert limits['heat_rate_W_cm2'] == 50.0 and limits['wall_temperature_K'] == 1666.0
    assert run.delta_i().to('deg').values[-1] == pytest.approx(
        math.degrees(run.histories['state/inclination_change'][-1]))


def test_dataframe_export_is_optional(runs, monkeypatch):
    run = runs['case1']
    if importlib.util.find_spec('pandas') is not None:
        frame = run.to_dataframe()
        assert frame.shape[0] == len(run.t)
        assert np.array_equal(frame['state/speed [m/s]'].to_numpy(), run.state('speed').values)
    monkeypatch.setitem(sys.modules, 'pandas', None)
    with pytest.raises(AnalysisError, match='needs pandas'):
        run.to_dataframe()


# -- finding runs and bad input -------------------------------------------------------------


def test_empty_directory_and_missing_paths_get_clear_errors(tmp_path, capsys):
    with pytest.raises(AnalysisError, match='is empty: expected a run directory'):
        RunData.load(tmp_path)
    with pytest.raises(AnalysisError, match='is empty'):
        find_runs(tmp_path)
    (tmp_path / 'notes.txt').write_text('nothing here')
    with pytest.raises(AnalysisError, match='holds no run'):
        find_runs(tmp_path)
    with pytest.raises(AnalysisError, match='no such file or directory'):
        RunData.load(tmp_path / 'absent')
    assert cli.main(['analyze', str(tmp_path), '--out', str(tmp_path / 'out')]) == 2
    assert 'holds no run' in capsys.readouterr().err


def test_a_folder_of_runs_is_found(run_dirs):
    found = find_runs(run_dirs)
    assert [p.name for p in found] == sorted(SCENARIOS)


def test_a_figure_refuses_a_run_of_another_scenario(runs):
    with pytest.raises(AnalysisError, match=r'Fig\. 3 is drawn from a run of case2; run '
                                            r"'case1'.* belongs to Fig\. 2"):
        F.figure_case2(runs['case1'])
    with pytest.raises(AnalysisError, match='Fig. 4'):
        F.figure_case3([runs['case3_nominal'], runs['case2']])
    with pytest.raises(AnalysisError, match='Fig. 5'):
        F.figure_optimal(runs['case3_nominal'])
    anonymous = RunData({'t': np.zeros(2), 'state/speed': np.zeros(2)})
    with pytest.raises(AnalysisError, match='lacks state/altitude'):
        F.figure_case1(anonymous)


# -- figures --------------------------------------------------------------------------------


def test_figures_of_every_scenario_render_without_overlapping_text(runs, tmp_path):
    figures = F.figures_for_runs(list(runs.values()))
    assert set(figures) == {f'{stem}{extra}' for stem in ('fig2_case1', 'fig3_case2',
                                                          'fig4_case3')
                            for extra in ('', '_heating', '_tracking')}
    panels = {'fig2_case1': 6, 'fig3_case2': 10, 'fig4_case3': 8}
    for stem, fig in figures.items():
        assert text_overlaps(fig) == [], stem
        if stem in panels:
            data_axes = [ax for ax in fig.axes if ax.get_visible() and ax.get_lines()]
            assert len(data_axes) >= panels[stem], stem
        formats = ('png', 'svg') if stem == 'fig2_case1' else ('png',)
        paths = F.save_figure(fig, tmp_path, stem, formats)
        assert [p.suffix[1:] for p in paths] == list(formats)
        assert paths[0].read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
        if stem == 'fig2_case1':
            assert b'<svg' in paths[1].read_bytes()[:500]
    # Both thrust modes are overlaid in Fig. 2, nominal and redundant in Fig. 4.
    legend = [t.get_text() for t in figures['fig2_case1'].legends[0].get_texts()]
    assert any('on-off' in t for t in legend) and any('continuous' in t for t in legend)
    legend = [t.get_text() for t in figures['fig4_case3'].legends[0].get_texts()]
    assert any('redundant' in t for t in legend) and any('nominal' in t for t in legend)


def test_limits_are_drawn_near_the_data_and_named_when_far(runs):
    fig = F.figure_heating(runs['case2'])
    heat_ax = fig.axes[0]
    limits = sorted(line.get_ydata()[0] for line in heat_ax.get_lines()
                    if line.get_gid() == 'limit')
    assert limits == pytest.approx([37.1305, 50.0], rel=1e-4)
    fig = F.figure_case2(runs['case2'])
    # Surface deflections of about a degree: the +-30 deg limits are named, not drawn.
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert any('limit ±30 deg off scale' in label for label in labels)
    wide = F.figure_case2(runs['case2'], F.FigureStyle(limit_view_factor=1e6))
    drawn = np.round([line.get_ydata()[0] for ax in wide.axes for line in ax.get_lines()
                      if line.get_gid() == 'limit'], 9).tolist()
    assert drawn.count(30.0) == 3 and drawn.count(-30.0) == 3  # delta_e, delta_a, delta_r


def _plan_profiles(suffixed):
    """Make a synthetic optimal plane change on the paper's time axis (shapes only)."""
    t = np.linspace(0.0, 4000.0, 401)
    phase = np.select([t < 1300, t <= 2700, t < 3800], [0, 1, 2], 3).astype(float)
    pulse = np.exp(-((t - 2000.0) / 400.0) ** 2)
    profiles = {'time': t, 'phase': phase, 'mass': 8562.0 - 1000.0 * (t > 2000),
                'altitude': 180e3 - 95e3 * pulse, 'speed': 7322 + 150 * pulse,
                'angle_of_attack': np.radians(20.0) * pulse,
                'bank_angle': np.radians(80.0) * pulse,
                'thrust': np.where((t > 1984) & (t < 2131), 21.8e3, 0.0),
                'inclination_change': np.radians(5.0) * np.clip((t - 1300) / 1400, 0, 1),
                'heat_rate': 3.5e5 * pulse, 'wall_temperature': 1650.0 * pulse ** 0.25,
                'lift_to_drag': 1.0 * pulse,
                'max_lift_to_drag': np.where(phase == 1, 1.1, np.nan),
                'alpha_max_lift_to_drag': np.where(phase == 1, np.radians(23.0), np.nan)}
    if not suffixed:
        profiles['t'] = profiles.pop('time')
        return profiles
    units = {'time': '_s', 'mass': '_kg', 'altitude': '_m', 'speed': '_m_s',
             'angle_of_attack': '_rad',
             'bank_angle': '_rad', 'thrust': '_N', 'inclination_change': '_rad',
             'heat_rate': '_W_cm2', 'wall_temperature': '_K',
             'alpha_max_lift_to_drag': '_rad'}
    out = {f'{k}{units.get(k, "")}': v for k, v in profiles.items()}
    out['heat_rate_W_cm2'] = out['heat_rate_W_cm2'] / 1e4
    return out


@pytest.mark.parametrize('suffixed', [True, False])
def test_optimal_figure_from_planner_profiles(tmp_path, suffixed):
    profiles = _plan_profiles(suffixed)
    if suffixed:  # a plan folder of `aeroassist plan`: summary.json + profiles.npz
        np.savez(tmp_path / 'profiles.npz', **profiles)
        (tmp_path / 'summary.json').write_text(json.dumps(
            {'scenario': 'optimal_plane_change_5deg', 'delta_i_target_deg': 5.0,
             'propellant_fraction': 0.12}))
        run = RunData.load(tmp_path)
        assert run.scenario == 'optimal_5deg' and run.kind == 'optimal'
        assert run.plan('heat_rate').unit == 'W/cm^2'
    else:  # SI profiles beside an inverse simulation's histories: plan/t, plan/<name>
        run = RunData({'t': np.zeros(0), **{f'plan/{k}': v for k, v in profiles.items()}},
                      {'scenario': 'optimal_5deg', 'kind': 'optimal'})
        assert run.plan('heat_rate').unit == 'W/m^2'
    assert run.plan('heat_rate').to('W/cm^2').max_abs() == pytest.approx(35.0)
    assert run.plan_phase_window(1) == pytest.approx((1300.0, 2700.0))
    fig = F.figure_optimal(run)
    assert 'Fig. 5a' in fig._suptitle.get_text()
    assert text_overlaps(fig) == []
    checks = {c.name: c.status for c in check_run(run)}
    assert checks['heat rate within its limit'] == 'PASS'
    assert checks['wall temperature within its limit'] == 'PASS'
    path = write_report([run], tmp_path / 'report')
    assert (tmp_path / 'report' / 'figures' / 'fig5a_optimal_5deg.png').is_file()
    assert 'fig5a_optimal_5deg.png' in path.read_text()


def test_sweep_crossover_and_file_formats(tmp_path):
    x = np.array([0.0, 1.0, 2.0, 3.0, 4.0, 6.0])
    aero, prop = 0.03 + 0.02 * x, 0.035 * x  # cross at exactly 2 deg
    assert F.crossover(x, aero, prop) == pytest.approx([2.0])
    assert F.crossover(x, aero + 1.0, prop) == []
    fig = F.figure_sweep(x, aero, prop)
    assert any('crossover' in t.get_text() for t in fig.axes[0].texts)
    assert text_overlaps(fig) == []
    rows = [{'delta_i_deg': a, 'aeroassisted_fraction': b, 'propulsive_fraction': c}
            for a, b, c in zip(x, aero, prop)]
    (tmp_path / 'sweep.json').write_text(json.dumps(rows[::-1]))
    (tmp_path / 'sweep.csv').write_text('delta_i_deg,aeroassisted_fraction,propulsive_fraction\n'
                                        + ''.join(f'{a},{b},{c}\n' for a, b, c in
                                                  zip(x, aero, prop)))
    for name in ('sweep.json', 'sweep.csv'):
        data = F.read_sweep(tmp_path / name)
        assert np.allclose(data['delta_i_deg'], x) and np.allclose(data['propulsive_fraction'],
                                                                   prop)
    (tmp_path / 'bad.csv').write_text('delta_i_deg,aeroassisted_fraction\n1,0.1\n')
    with pytest.raises(AnalysisError, match='missing column.*propulsive_fraction'):
        F.read_sweep(tmp_path / 'bad.csv')
    with pytest.raises(AnalysisError, match='one length'):
        F.figure_sweep(x, aero[:-1], prop)


# -- report and commands --------------------------------------------------------------------


def test_report_has_the_paper_values_tracking_checks_and_figures(runs, tmp_path):
    chosen = [runs['case3_nominal'], runs['case3_redundant']]
    path = write_report(chosen, tmp_path, formats=('png',))
    text = path.read_text()
    assert '## case3_nominal' in text and '## case3_redundant' in text
    rows = {row[0]: row for row in paper_rows(runs['case3_nominal'])}
    assert rows['propellant fraction m_p/m_i'][2] == '0.2200'  # config/scenarios, paper:
    assert 'final Δi' in rows
    assert '| V | ' in text and 'PASS' in text and '### Checks' in text
    assert 'Comparisons' in text and 'case3_nominal (A) vs case3_redundant (B)' in text
    for line in text.splitlines():
        if line.startswith('!['):
            assert (tmp_path / line.split('(')[1].rstrip(')')).is_file()
    statuses = {c.name: c.status for c in check_run(runs['case3_nominal'])}
    assert statuses['tracking of V'] == 'PASS' and statuses['tracking of Δi'] == 'PASS'
    # The prescribed 75 km cruise is hotter than the wall-temperature limit (the radiative
    # equilibrium of 43 W/cm^2 is 1730 K > 1666 K): reported, not a constraint.
    assert statuses['wall temperature within its limit'] == 'INFO'
    strict = ReportConfig(speed_tolerance_m_s=1e-9)
    assert {c.name: c.status for c in check_run(runs['case3_nominal'], strict)}[
        'tracking of V'] == 'FAIL'


def test_comparison_of_nominal_and_redundant(runs):
    a, b = runs['case3_nominal'], runs['case3_redundant']
    rows = {r.quantity: r for r in comparison_rows(a, b)}
    assert rows['propellant fraction m_p/m_i'].a == pytest.approx(a.propellant_fraction)
    rudder = rows['max |B − A| of rudder over t'].b
    direct = np.max(np.abs(np.degrees(b.control('rudder').values - a.control('rudder').values)))
    assert rudder == pytest.approx(direct)  # same time grid: no interpolation
    same = {r.quantity: r for r in comparison_rows(a, a)}
    assert all(r.b == 0.0 for q, r in same.items() if q.startswith('max |B − A|'))


def test_analyze_and_compare_commands(run_dirs, tmp_path, capsys):
    out = tmp_path / 'analysis'
    assert cli.main(['analyze', str(run_dirs / 'case1'), str(run_dirs / 'case1_onoff'),
                     '--out', str(out), '--formats', 'png']) == 0
    printed = capsys.readouterr().out
    assert 'report:' in printed and 'case1_onoff' in printed
    assert (out / 'report.md').is_file() and (out / 'figures' / 'fig2_case1.png').is_file()
    assert cli.main(['compare', str(run_dirs / 'case1'), str(run_dirs / 'case1_onoff')]) == 0
    table = capsys.readouterr().out
    assert 'propellant fraction m_p/m_i' in table and 'max |B − A| of elevator' in table
    assert cli.main(['compare', str(run_dirs), str(run_dirs / 'case1')]) == 2
    assert 'compare takes one run' in capsys.readouterr().err
    assert cli.main(['analyze', str(run_dirs / 'case2'), '--out', str(out), '--formats',
                     'gif']) == 2


# -- bags -----------------------------------------------------------------------------------

needs_bag_histories = pytest.mark.skipif(
    not HAVE_BAG_HISTORIES, reason='aeroassist_ros.bags.histories (histories_from_bag, the '
                                   'bag-to-histories converter) is not in the tree yet')
JOINT_STATE = 'sensor_msgs/msg/JointState'


def write_graph_bag(histories, bag_dir, scenario, chunk_size=786_432, typed=True):
    """
    Write the histories of a core run as the node graph records them (notes/topics contract).

    ``state/vector`` at t_0 .. t_n (the last is the final state), ``controls``,
    ``state/flight`` and ``guidance/commands`` at the steps t_0 .. t_n-1; stamps in integer
    ns; the recorder's own writer (rosbag2 layout) with ``custom_data`` scenario. ``typed``:
    the aeroassist_msgs messages of today's graph; otherwise every topic a
    ``sensor_msgs/JointState``, as bags recorded before the interface package have them.
    """
    from aeroassist_ros.bags.definitions import float64_fields, message_definition
    from aeroassist_ros.bags.writer import BagWriter
    from aeroassist_ros.core.dynamics.rigid_body import RIGID_BODY_STATES
    from aeroassist_ros.ros.nodes.recorder import RecorderConfig
    from mcap_ros2._dynamic import serialize_dynamic
    t = histories['t']
    n = len(t)
    times = np.append(t, float(histories['final_time']))
    states = np.vstack([histories['state/x'], histories['final_state']])
    flight = [k for k in histories if k.startswith('state/') and k != 'state/x']
    flight_names = [k[6:] for k in flight] + ['heat_rate', 'wall_temperature']
    flight_rows = np.column_stack([histories[k] for k in flight]
                                  + [histories['derived/heat_rate'],
                                     histories['derived/wall_temperature']])
    control_keys = [k for k in histories if k.startswith('control/')]
    command_keys = [k for k in histories if k.startswith(('command/', 'desired/'))]
    command_names = command_keys + ['cost', 'newton_iterations']
    command_rows = np.column_stack([histories[k] for k in command_keys]
                                   + [histories['derived/cost'],
                                      histories['derived/newton_iterations']])
    types = dict.fromkeys(('state/vector', 'controls', 'state/flight', 'guidance/commands'),
                          JOINT_STATE)
    if typed:
        types = {'state/vector': 'aeroassist_msgs/msg/VehicleState',
                 'controls': 'aeroassist_msgs/msg/VehicleControls',
                 'state/flight': 'aeroassist_msgs/msg/FlightOutputs',
                 'guidance/commands': 'aeroassist_msgs/msg/GuidanceCommands'}
    definitions = {topic: message_definition(kind)[1] for topic, kind in types.items()}
    encoders = {topic: serialize_dynamic(kind, definitions[topic])[kind]
                for topic, kind in types.items()}

    def typed_message(topic, names, values):
        """Return the typed message of the JointState ``names`` and ``values``, as a dict."""
        value = dict(zip(names, (float(v) for v in values)))
        fields = float64_fields(definitions[topic])
        if topic == 'state/vector':
            return {**dict(zip(fields, values[:-1])), 'step': int(values[-1])}
        if topic == 'controls':
            return {'thrust_mode': 1 if 'pulse_frequency' in value else 0,
                    **{name: value.get(name, 0.0) for name in fields}}
        if topic == 'state/flight':
            return {name: value.get(name, math.nan) for name in fields}
        laws = [name[8:] for name in names if name.startswith('desired/')]
        return {**{name: value.get(f'command/{name}', 0.0) for name in fields},
                'desired_names': laws, 'desired': [value[f'desired/{law}'] for law in laws],
                'cost': value['cost'], 'residual': 0.0,
                'newton_iterations': int(value['newton_iterations'])}

    with BagWriter(bag_dir, RecorderConfig(chunk_size_bytes=chunk_size),
                   custom_data={'scenario': scenario}) as bag:
        channels = {name: bag.add_topic(f'/{name}', types[name]) for name in types}

        def put(topic, k, names, values):
            stamp = int(round(times[k] * 1e9))
            header = {'stamp': {'sec': stamp // 10**9, 'nanosec': stamp % 10**9},
                      'frame_id': ''}
            if typed:
                message = {'header': header, **typed_message(topic, names, values)}
            else:
                message = {'header': header, 'name': list(names),
                           'position': [float(v) for v in values], 'velocity': [],
                           'effort': []}
            bag.write(channels[topic], encoders[topic](message), stamp + k % 7, stamp + k % 7)

        for k in range(n + 1):
            put('state/vector', k, [*RIGID_BODY_STATES, 'impulse_excess', 'step'],
                [*states[k], 0.0, float(k)])
            if k < n:
                put('controls', k, [c[8:] for c in control_keys],
                    [histories[c][k] for c in control_keys])
                put('state/flight', k, flight_names, flight_rows[k])
                put('guidance/commands', k, command_names, command_rows[k])
    return bag_dir


@pytest.fixture(scope='module', params=['typed', 'joint_state'])
def bag_dir(run_dirs, tmp_path_factory, request):
    """Write a bag of case1 as the graph records it now (typed) and did before (JointState)."""
    histories = read_histories(run_dirs / 'case1' / 'histories.npz')
    return write_graph_bag(histories, tmp_path_factory.mktemp('bags') / 'case1_bag', 'case1',
                           chunk_size=4096, typed=request.param == 'typed')


@needs_bag_histories
def test_bag_reads_back_exactly_what_was_recorded(run_dirs, bag_dir):
    recorded = read_histories(run_dirs / 'case1' / 'histories.npz')
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        run = RunData.load(bag_dir)
    assert caught == [] and run.read_warnings == []
    assert run.scenario == 'case1'
    for key, value in recorded.items():
        assert key in run.histories, key
        if key in ('t', 'final_time'):  # stamps are integer nanoseconds in a bag
            assert np.allclose(run.histories[key], value, rtol=0.0, atol=1e-9), key
        else:
            assert np.array_equal(run.histories[key], value), key
    # No summary.json beside a bare bag: computed from the histories, as the core run's was.
    core = json.loads((run_dirs / 'case1' / 'summary.json').read_text())
    assert run.summary['mode'] == 'bag'
    assert run.propellant_fraction == pytest.approx(core['propellant_fraction'], rel=1e-12)
    assert run.tracking_errors() == pytest.approx(core['max_tracking_error'], rel=1e-12)
    fig = F.figure_case1(run)
    assert text_overlaps(fig) == []
    mcap = next(bag_dir.glob('*.mcap'))
    assert RunData.load(mcap).scenario == 'case1'  # a bare .mcap: the metadata record


@needs_bag_histories
def test_a_truncated_bag_keeps_the_steps_before_the_cut_with_a_warning(
        run_dirs, bag_dir, tmp_path):
    recorded = read_histories(run_dirs / 'case1' / 'histories.npz')
    mcap = next(bag_dir.glob('*.mcap'))
    cut = tmp_path / 'cut'
    cut.mkdir()
    data = mcap.read_bytes()
    (cut / mcap.name).write_bytes(data[:int(0.6 * len(data))])
    with pytest.warns(UserWarning, match='not closed by its writer'):
        run = RunData.load(cut / mcap.name)
    steps = len(run.t)
    assert 0 < steps < len(recorded['t'])
    assert any('not closed' in note for note in run.read_warnings)
    for key in ('state/speed', 'control/elevator', 'desired/altitude', 'state/x'):
        assert np.array_equal(run.histories[key], recorded[key][:steps]), key
    assert np.array_equal(run.histories['final_state'], recorded['state/x'][steps])
    statuses = {c.name: c.status for c in check_run(run)}
    assert statuses['reading'] == 'WARN'
    assert statuses['run reaches the scenario duration'] == 'FAIL'


@needs_bag_histories
def test_a_bag_of_another_scenario_or_without_the_graph_is_refused(bag_dir, tmp_path, capsys):
    run = RunData.load(bag_dir)
    with pytest.raises(AnalysisError, match="run 'case1'.* belongs to Fig. 2"):
        F.figure_case3(run)
    assert cli.main(['analyze', str(bag_dir), '--scenario', 'case3_nominal', '--out',
                     str(tmp_path / 'out')]) == 2
    assert "is a run of 'case1', not of 'case3_nominal'" in capsys.readouterr().err
    from aeroassist_ros.bags.writer import BagWriter
    with BagWriter(tmp_path / 'empty_bag') as bag:
        bag.add_topic('/chatter', JOINT_STATE)
    with pytest.raises(AnalysisError, match='not readable as a bag of the node graph'):
        RunData.load(tmp_path / 'empty_bag')
    (tmp_path / 'garbage.mcap').write_bytes(b'not a bag at all')
    with pytest.raises(AnalysisError, match='bad magic'):
        RunData.load(tmp_path / 'garbage.mcap')
