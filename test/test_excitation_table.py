# Copyright 2026 The sdof_ros authors
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""excitation.table: where a table is found, and sdof_oscillator refusing bad ones."""

import os
from pathlib import Path

import pytest
from ros_harness import stamp_ns
from sdof_ros.interface.model_files import resolve_model_path
from sdof_ros.interface.model_files import resolve_table_path
from sdof_ros.interface.parameters import load_excitation_table
from sdof_ros.physics.force_table import ForceTableError
from sensor_msgs.msg import JointState

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / 'config' / 'tables' / 'triangle_pulse.csv'


@pytest.fixture
def installed(tmp_path, monkeypatch):
    """Return the share directory of an install found through the ament index, first."""
    prefix = tmp_path / 'prefix'
    index = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
    index.mkdir(parents=True)
    (index / 'sdof_ros').write_text('')
    share = prefix / 'share' / 'sdof_ros'
    for folder, name in (('tables', EXAMPLE.name), ('models', 'lever.yaml')):
        (share / 'config' / folder).mkdir(parents=True)
        source = ROOT / 'config' / folder / name
        (share / 'config' / folder / name).write_text(source.read_text())
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
    monkeypatch.chdir(tmp_path)
    return share


def test_a_bare_name_is_an_installed_example_in_its_own_folder(installed):
    assert resolve_table_path(EXAMPLE.name) == str(installed / 'config' / 'tables' / EXAMPLE.name)
    assert resolve_model_path('lever.yaml') == str(installed / 'config' / 'models' / 'lever.yaml')
    # Each kind of file is looked up only among its own examples.
    assert resolve_table_path('lever.yaml') == 'lever.yaml'
    assert resolve_model_path(EXAMPLE.name) == EXAMPLE.name


def test_a_path_that_exists_wins_and_a_missing_one_is_left_for_the_loader(installed, tmp_path):
    local = tmp_path / EXAMPLE.name
    local.write_text('t,force\n0,5\n1,5\n')
    assert resolve_table_path(EXAMPLE.name) == EXAMPLE.name  # relative to the working directory
    assert load_excitation_table(EXAMPLE.name).forces.tolist() == [5.0, 5.0]
    assert resolve_table_path('~/none.csv') == os.path.expanduser('~/none.csv')
    assert resolve_table_path(str(tmp_path / 'none.csv')) == str(tmp_path / 'none.csv')
    with pytest.raises(ForceTableError, match=f'^{tmp_path}/none.csv: cannot read: '):
        load_excitation_table(str(tmp_path / 'none.csv'))
    assert load_excitation_table('') is None


def test_the_installed_example_is_the_triangle_the_readme_describes():
    table = load_excitation_table(str(EXAMPLE))
    assert table.times.tolist() == [0.0, 0.1, 0.2]
    assert table.forces.tolist() == [0.0, 1.0, 0.0]


def _write(directory, name, rows):
    path = directory / name
    path.write_text('t,force\n' + ''.join(f'{t},{f}\n' for t, f in rows))
    return path


def test_a_bad_table_at_runtime_is_refused_and_changes_nothing(launch, probe, tmp_path):
    one = _write(tmp_path, 'one.csv', [(0.0, 1.0), (100.0, 1.0)])  # 1 N for 100 s
    five = _write(tmp_path, 'five.csv', [(0.0, 5.0), (100.0, 5.0)])
    process = launch('oscillator', ros_arguments=[
        '-p', 'excitation.type:=table', '-p', f'excitation.table:={one}',
        '-p', 'excitation.amplitude:=1.0', '-p', 'rate:=200.0'])
    states = []
    probe.node.create_subscription(JointState, '/sdof/state', states.append, 100)
    assert probe.spin_until(lambda: len(states) > 5, 30.0), process.stderr
    assert states[-1].effort[0] == 1.0

    decreasing = _write(tmp_path, 'decreasing.csv', [(0.0, 1.0), (0.2, 2.0), (0.1, 0.0)])
    empty = tmp_path / 'empty.csv'
    empty.write_text('')
    refused = {
        str(decreasing): f'excitation.table: {decreasing}: line 4: t = 0.1 is not after the '
                         'previous t = 0.2',
        str(empty): f'excitation.table: {empty}: empty: no header line with t and force',
        str(tmp_path / 'none.csv'): f'excitation.table: {tmp_path}/none.csv: cannot read: No '
                                    'such file or directory',
        '': 'excitation: a table excitation needs a table (excitation.table), got none',
    }
    for value, reason in refused.items():
        [result] = probe.set_parameters('/sdof_oscillator', {'excitation.table': value})
        assert not result.successful and result.reason == reason
    # A good table in a set that fails as a whole (it overflows one step) is not kept either.
    [result] = probe.set_parameters('/sdof_oscillator', {
        'excitation.table': str(five), 'mass': 1e-10, 'stiffness': 1e290}, atomically=True)
    assert not result.successful and 'overflow' in result.reason
    values = probe.get_parameters('/sdof_oscillator', ['excitation.table', 'mass'])
    assert values['excitation.table'].string_value == str(one)
    assert values['mass'].double_value == 1.0

    # Rebuilding the excitation takes the table in use: one.csv, twice.
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.amplitude': 2.0})
    assert result.successful, result.reason
    assert probe.spin_until(lambda: states[-1].effort[0] == 2.0, 10.0)
    count = len(states)
    assert probe.spin_until(lambda: len(states) > count + 10, 10.0)
    assert {s.effort[0] for s in states[count:]} == {2.0}
    # Running all along on its own grid: no reset, no gap in the stamps.
    stamps = [stamp_ns(s) for s in states]
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {5_000_000}
    assert process.interrupt() == 0


def test_a_table_is_read_again_when_set_and_when_the_type_becomes_table(
        launch, probe, tmp_path):
    table = _write(tmp_path, 'edited.csv', [(0.0, 1.0), (100.0, 1.0)])
    process = launch('oscillator', ros_arguments=[
        '-p', 'excitation.type:=table', '-p', f'excitation.table:={table}',
        '-p', 'excitation.amplitude:=1.0'])
    states = []
    probe.node.create_subscription(JointState, '/sdof/state', states.append, 100)
    assert probe.spin_until(lambda: states and states[-1].effort[0] == 1.0, 30.0), (
        process.stderr)
    # The file is edited; nothing reads it until one of the two is set.
    _write(tmp_path, 'edited.csv', [(0.0, 3.0), (100.0, 3.0)])
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.offset': 0.5})
    assert result.successful
    assert probe.spin_until(lambda: states[-1].effort[0] == 1.5, 10.0)
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.table': str(table)})
    assert result.successful
    assert probe.spin_until(lambda: states[-1].effort[0] == 3.5, 10.0)
    _write(tmp_path, 'edited.csv', [(0.0, 4.0), (100.0, 4.0)])
    for kind, effort in (('harmonic', None), ('table', 4.5)):
        [result] = probe.set_parameters('/sdof_oscillator', {'excitation.type': kind})
        assert result.successful, result.reason
    assert probe.spin_until(lambda: states[-1].effort[0] == effort, 10.0)
    assert process.interrupt() == 0


@pytest.mark.parametrize('parameters, line', [
    (['excitation.type:=table', 'excitation.table:={directory}/bad.csv'],
     'error: excitation.table: {directory}/bad.csv: line 3: force = inf is not finite'),
    (['excitation.table:={directory}/none.csv'],
     'error: excitation.table: {directory}/none.csv: cannot read: No such file or directory'),
    (['excitation.type:=table'],
     'error: excitation: a table excitation needs a table (excitation.table), got none'),
])
def test_a_bad_table_at_start_up_stops_the_node_with_one_line(launch, tmp_path, parameters,
                                                              line):
    _write(tmp_path, 'bad.csv', [(0.0, 1.0), (0.1, 'inf')])
    ros_arguments = []
    for parameter in parameters:
        ros_arguments += ['-p', parameter.format(directory=tmp_path)]
    process = launch('oscillator', ros_arguments=ros_arguments)
    assert process.wait() == 2
    lines = process.stderr.strip().splitlines()
    assert lines == [line.format(directory=tmp_path)]
