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

"""The simulate executable: CSV and rosbag2 output, checked against closed forms."""

import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from closed_forms import forced_closed_form
from closed_forms import free_response
from force_references import lsim_response
from force_references import sine_pieces_response
from force_references import sweep_force
from force_references import sweep_pieces
from force_references import TableForce
import numpy as np
import pytest

from sdof_ros.interface.parameters import command_line_options
from sdof_ros.interface.parameters import OFFLINE_PARAMETERS
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.tools.simulate import parameter_values
from sdof_ros.tools.simulate import parser

SIMULATE = str(Path(sys.executable).parent / 'simulate')
SPECS = {spec.name: spec for spec in OSCILLATOR_PARAMETERS}
DEFAULTS = {spec.name: spec.default for spec in OSCILLATOR_PARAMETERS}


def run(*arguments):
    return subprocess.run([SIMULATE, *arguments], capture_output=True, text=True, timeout=120)


def test_csv_matches_the_closed_form_and_the_energy_balances(tmp_path):
    out = tmp_path / 'response.csv'
    m, k, c, amplitude, frequency = 2.0, 50.0, 0.4, 3.0, 0.8
    result = run('--mass', str(m), '--stiffness', str(k), '--damping', str(c),
                 '--initial-position', '0.05', '--excitation', 'harmonic',
                 '--amplitude', str(amplitude), '--frequency', str(frequency),
                 '--duration', '100', '--rate', '1000', '--output', str(out))
    assert result.returncode == 0, result.stderr
    assert 'steps/s' in result.stderr
    data = np.genfromtxt(out, delimiter=',', names=True)
    assert len(data) == 100_001
    t = data['t']
    exact = forced_closed_form(m, k, c, [(1, 0.0, amplitude)], 0.0, 2 * math.pi * frequency,
                               0.0, 0.05, 0.0)(t)
    assert np.max(np.abs(data['x'] - exact)) <= 1e-9 * np.max(np.abs(exact))
    np.testing.assert_allclose(data['f'], amplitude * np.sin(2 * math.pi * frequency * t),
                               atol=1e-9)
    np.testing.assert_allclose(data['a'], (data['f'] - c * data['v'] - k * data['x']) / m,
                               rtol=1e-12, atol=1e-12)
    initial = 0.5 * k * 0.05 ** 2
    balance = data['kinetic'] + data['potential'] + data['dissipated'] - data['input_work']
    scale = max(initial, np.max(data['dissipated']), np.max(np.abs(data['input_work'])))
    assert np.max(np.abs(balance - initial)) <= 1e-9 * scale


def test_bag_holds_the_joint_states_the_node_would_publish(tmp_path):
    from rosbags.highlevel import AnyReader
    bag = tmp_path / 'lever_bag'
    result = run('lever.yaml', '--initial-position', '0.1', '--duration', '5', '--rate', '200',
                 '--joint-name', 'lever', '--output', str(bag))
    assert result.returncode == 0, result.stderr
    assert list(bag.glob('*.mcap')), list(bag.iterdir())
    with AnyReader([bag]) as reader:
        [connection] = [c for c in reader.connections if c.topic == '/sdof/state']
        assert connection.msgtype == 'sensor_msgs/msg/JointState'
        messages = [reader.deserialize(raw, connection.msgtype)
                    for _, _, raw in reader.messages(connections=[connection])]
    assert len(messages) == 1001
    stamps = [m.header.stamp.sec * 10 ** 9 + m.header.stamp.nanosec for m in messages]
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {5_000_000}
    assert all(list(m.name) == ['lever'] for m in messages)
    # lever.yaml: m = 0.45 kg*m^2, k = 80 N*m/rad, c = 1.25 N*m*s/rad; free from q = 0.1 rad.
    exact = free_response(0.45, 80.0, 1.25, 0.1, 0.0)(np.array(stamps) * 1e-9)
    positions = np.array([m.position[0] for m in messages])
    assert np.max(np.abs(positions - exact)) <= 1e-9 * 0.1


def test_without_options_it_runs_the_nodes_default_oscillator(tmp_path):
    out = tmp_path / 'free.csv'
    result = run('--duration', '1', '--output', str(out))
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(out, delimiter=',', names=True)
    assert len(data) == round(DEFAULTS['rate']) + 1
    exact = free_response(DEFAULTS['mass'], DEFAULTS['stiffness'], DEFAULTS['damping'],
                          DEFAULTS['initial_position'], DEFAULTS['initial_velocity'])(data['t'])
    assert np.max(np.abs(data['x'] - exact)) <= 1e-9 * abs(DEFAULTS['initial_position'])


def test_every_offline_parameter_is_an_option_with_the_nodes_default_and_text():
    actions = {action.dest: action for action in parser()._actions}
    for spec in OFFLINE_PARAMETERS:
        action = actions[spec.name]
        assert action.option_strings == list(command_line_options(spec))
        assert action.default == spec.default
        assert spec.description in action.help and spec.describe_rule() in action.help
    options = parser().parse_args(['--duration', '1', '--output', '-'])
    assert parameter_values(options) == {spec.name: spec.default for spec in OFFLINE_PARAMETERS}


@pytest.mark.parametrize('short, full, text', [
    ('--excitation', '--excitation-type', 'periodic'),
    ('--amplitude', '--excitation-amplitude', '2.5'),
    ('--frequency', '--excitation-frequency', '3'),
    ('--phase', '--excitation-phase', '0.25'),
    ('--offset', '--excitation-offset', '-1'),
    ('--start-time', '--excitation-start-time', '0.5'),
    ('--waveform', '--excitation-waveform', 'sawtooth'),
    ('--harmonics', '--excitation-harmonics', '7'),
    ('--fourier-cosine', '--excitation-fourier-cosine', '1,0.5'),
    ('--fourier-sine', '--excitation-fourier-sine', '0,,2'),
    ('--impulse', '--excitation-impulse', '0.2'),
    ('--period', '--excitation-period', '0.7'),
    ('--table', '--excitation-table', 'triangle_pulse.csv'),
    ('--repeat', '--excitation-repeat', 'true'),
    ('--unbalance-mass', '--excitation-unbalance-mass', '0.1'),
    ('--eccentricity', '--excitation-eccentricity', '0.02'),
    ('--sweep-start', '--excitation-sweep-start', '2'),
    ('--sweep-stop', '--excitation-sweep-stop', '20'),
    ('--sweep-steps', '--excitation-sweep-steps', '4'),
    ('--sweep-dwell', '--excitation-sweep-dwell', '3'),
])
def test_the_old_spellings_set_the_same_parameter(short, full, text):
    common = ['--duration', '1', '--output', '-']
    by_short = vars(parser().parse_args([short, text, *common]))
    by_full = vars(parser().parse_args([full, text, *common]))
    assert by_short == by_full
    [spec] = [spec for spec in OFFLINE_PARAMETERS if full in command_line_options(spec)]
    assert short in command_line_options(spec)
    assert by_full[spec.name] == spec.from_text(text) != spec.default


def test_a_model_file_wins_over_mass_stiffness_and_damping():
    with_coefficients = run('lever.yaml', '--mass', '5', '--stiffness', '1', '--damping', '0',
                            '--duration', '1', '--output', '-')
    alone = run('lever.yaml', '--duration', '1', '--output', '-')
    assert with_coefficients.returncode == alone.returncode == 0, with_coefficients.stderr
    assert with_coefficients.stdout == alone.stdout


@pytest.mark.parametrize('option, text, name, value', [
    ('--harmonics', '101', 'excitation.harmonics', 101),
    ('--mass', '-1', 'mass', -1.0),
    ('--mass', 'abc', 'mass', 'abc'),
    ('--rate', '0', 'rate', 0.0),
    ('--rate', '1e6', 'rate', 1e6),
    ('--damping', 'nan', 'damping', math.nan),
    ('--excitation', 'sine', 'excitation.type', 'sine'),
    ('--fourier-sine', ','.join(['1'] * 101), 'excitation.fourier_sine', [1.0] * 101),
    ('--joint-name', ' ', 'joint_name', ' '),
    ('--repeat', 'yes', 'excitation.repeat', 'yes'),
    ('--sweep-steps', '0', 'excitation.sweep_steps', 0),
    ('--sweep-start', '0', 'excitation.sweep_start', 0.0),
    ('--eccentricity', '-0.1', 'excitation.eccentricity', -0.1),
])
def test_a_rejected_option_gives_the_nodes_reason_and_exit_1(option, text, name, value):
    result = run(option, text, '--duration', '1', '--output', '-')
    assert result.returncode == 1
    assert result.stdout == ''
    assert result.stderr.strip() == f'error: {SPECS[name].check(value)}'


@pytest.mark.parametrize('arguments, message', [
    (['lever.yaml', '--mass', '-1', '--duration', '1', '--output', '-'], 'mass must be'),
    (['missing.yaml', '--duration', '1', '--output', '-'], 'missing.yaml: cannot read'),
    (['--duration', '0', '--output', '-'], '--duration must be finite and > 0 s'),
    (['--duration', 'inf', '--output', '-'], '--duration must be finite and > 0 s'),
    (['--excitation', 'harmonic', '--frequency', '0', '--duration', '1', '--output', '-'],
     'needs a frequency > 0 Hz'),
    (['--mass', '1e-10', '--stiffness', '1e290', '--rate', '0.1', '--duration', '10',
      '--output', '-'], 'overflow one step'),
])
def test_bad_input_gives_one_line_and_exit_1(arguments, message):
    result = run(*arguments)
    assert result.returncode == 1
    assert result.stderr.strip().count('\n') == 0 and message in result.stderr


def _csv(result, out):
    assert result.returncode == 0, result.stderr
    return np.genfromtxt(out, delimiter=',', names=True)


@pytest.mark.parametrize('repeat', [False, True])
def test_a_table_matches_lsim_of_the_piecewise_linear_force(tmp_path, repeat):
    # Corners off the 10 ms output grid but on lsim's 1 ms one: the force is exact between
    # the samples simulate writes. The table ends at a non-zero force, so it jumps there.
    table = tmp_path / 'push.csv'
    table.write_text('t,force\n0.0,0.5\n0.037,1.5\n0.101,-0.8\n0.303,0.4\n')
    out = tmp_path / 'table.csv'
    m, k, c, x0, v0, amplitude, offset, start = 2.0, 50.0, 0.4, 0.01, -0.1, 3.0, 0.25, 0.2
    result = run('--mass', str(m), '--stiffness', str(k), '--damping', str(c),
                 '--initial-position', str(x0), '--initial-velocity', str(v0),
                 '--excitation', 'table', '--table', str(table), '--repeat', str(repeat).lower(),
                 '--amplitude', str(amplitude), '--offset', str(offset), '--start-time',
                 str(start), '--rate', '100', '--duration', '3', '--output', str(out))
    data = _csv(result, out)
    force = TableForce([0.0, 0.037, 0.101, 0.303], [0.5, 1.5, -0.8, 0.4], amplitude, offset,
                       start, repeat)
    grid, x, _ = lsim_response(m, k, c, x0, v0, force, 3.0, 1e-3)
    exact = x[::10]
    assert np.max(np.abs(data['x'] - exact)) <= 1e-9 * np.max(np.abs(exact))
    np.testing.assert_allclose(data['f'], force(data['t']), rtol=0, atol=1e-12)
    # Repeated, the 3 s hold about ten periods; otherwise the force is the offset after it.
    assert (data['f'][-1] == offset) != repeat


def test_a_bare_table_name_finds_the_installed_example(tmp_path):
    # An install with the package's config/tables, found through the ament index: the one
    # that make or colcon would make, without reinstalling this tree.
    prefix = tmp_path / 'prefix'
    index = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
    index.mkdir(parents=True)
    (index / 'sdof_ros').write_text('')
    tables = prefix / 'share' / 'sdof_ros' / 'config' / 'tables'
    tables.mkdir(parents=True)
    example = Path(__file__).resolve().parents[1] / 'config' / 'tables' / 'triangle_pulse.csv'
    (tables / example.name).write_text(example.read_text())
    environment = {**os.environ, 'AMENT_PREFIX_PATH': str(prefix)}
    common = ['--excitation', 'table', '--amplitude', '2', '--duration', '1', '--output', '-']
    by_name = subprocess.run([SIMULATE, '--table', example.name, *common], cwd=tmp_path,
                             env=environment, capture_output=True, text=True, timeout=120)
    by_path = run('--table', str(example), *common)
    assert by_name.returncode == by_path.returncode == 0, by_name.stderr
    assert by_name.stdout == by_path.stdout
    # The triangle: 0 at 0 s, 1 N at 0.1 s, 0 at 0.2 s, scaled by the amplitude.
    rows = np.genfromtxt(by_path.stdout.splitlines(), delimiter=',', names=True)
    np.testing.assert_allclose(rows['f'][:22], np.interp(rows['t'][:22], [0, 0.1, 0.2],
                                                         [0, 2, 0]), atol=1e-12)


def test_base_motion_and_unbalance_match_their_closed_forms(tmp_path):
    m, k, c, x0, v0 = 1.5, 80.0, 0.9, 0.02, 0.1
    frequency, phase = 1.7, 0.4
    w = 2 * math.pi * frequency
    common = ['--mass', str(m), '--stiffness', str(k), '--damping', str(c),
              '--initial-position', str(x0), '--initial-velocity', str(v0), '--frequency',
              str(frequency), '--phase', str(phase), '--rate', '500', '--duration', '10']
    # The support y = Y sin(theta) pushes through the spring and the damper: c Y w cos + k Y sin.
    y = 0.03
    data = _csv(run(*common, '--excitation', 'base', '--amplitude', str(y), '--output',
                    str(tmp_path / 'base.csv')), tmp_path / 'base.csv')
    exact = forced_closed_form(m, k, c, [(1, c * y * w, k * y)], 0.0, w, phase, x0, v0)(
        data['t'])
    assert np.max(np.abs(data['x'] - exact)) <= 1e-9 * np.max(np.abs(exact))
    theta = w * data['t'] + phase
    np.testing.assert_allclose(data['f'], c * y * w * np.cos(theta) + k * y * np.sin(theta),
                               rtol=0, atol=1e-11)
    # The rotating unbalance: m_u e w^2 sin(theta); the amplitude option plays no part.
    mu, e = 0.2, 0.015
    data = _csv(run(*common, '--excitation', 'unbalance', '--unbalance-mass', str(mu),
                    '--eccentricity', str(e), '--amplitude', '99', '--offset', '0.3',
                    '--output', str(tmp_path / 'unbalance.csv')), tmp_path / 'unbalance.csv')
    exact = forced_closed_form(m, k, c, [(1, 0.0, mu * e * w * w)], 0.3, w, phase, x0, v0)(
        data['t'])
    assert np.max(np.abs(data['x'] - exact)) <= 1e-9 * np.max(np.abs(exact))
    np.testing.assert_allclose(data['f'], 0.3 + mu * e * w * w * np.sin(theta), rtol=0,
                               atol=1e-12)


def test_a_sweep_steps_through_log_spaced_frequencies_exactly(tmp_path):
    m, k, c, x0, v0 = 1.0, 100.0, 1.0, 0.01, 0.0
    amplitude, offset, phase, start, dwell = 2.0, 0.1, 0.3, 0.25, 1.0137
    out = tmp_path / 'sweep.csv'
    data = _csv(run('--mass', str(m), '--stiffness', str(k), '--damping', str(c),
                    '--initial-position', str(x0), '--excitation', 'sweep', '--amplitude',
                    str(amplitude), '--offset', str(offset), '--phase', str(phase),
                    '--start-time', str(start), '--sweep-start', '0.5', '--sweep-stop', '4.5',
                    '--sweep-steps', '5', '--sweep-dwell', str(dwell), '--rate', '200',
                    '--duration', '7', '--output', str(out)), out)
    # 0.5 * 3^(j/2): 0.5, 0.866, 1.5, 2.598, 4.5 Hz, each a sine from the phase at its switch.
    frequencies = [0.5 * 3 ** (j / 2) for j in range(5)]
    pieces = sweep_pieces(amplitude, offset, phase, start, frequencies, dwell)
    exact = sine_pieces_response(m, k, c, x0, v0, pieces)(data['t'])
    assert np.max(np.abs(data['x'] - exact)) <= 1e-9 * np.max(np.abs(exact))
    force = sweep_force(amplitude, offset, phase, start, frequencies, dwell)
    np.testing.assert_allclose(data['f'], force(data['t']), rtol=0, atol=1e-11)
    assert data['f'][-1] == offset  # the free decay after the last dwell


@pytest.mark.parametrize('text, reason', [
    ('t,force\n0.0,1.0\n0.2,2.0\n0.1,0.0\n', 'line 4: t = 0.1 is not after the previous t = 0.2'),
    ('t,force\n0.0,1.0\n0.1,nan\n', 'line 3: force = nan is not finite'),
    ('', 'empty: no header line with t and force'),
    ('time,force\n0,1\n', "line 1: no column 't' in the header"),
])
def test_a_bad_table_gives_one_line_with_the_file_and_exit_1(tmp_path, text, reason):
    table = tmp_path / 'bad.csv'
    table.write_text(text)
    result = run('--excitation', 'table', '--table', str(table), '--duration', '1',
                 '--output', '-')
    assert result.returncode == 1 and result.stdout == ''
    assert result.stderr.strip().count('\n') == 0
    assert result.stderr.startswith(f'error: {table}: {reason}'), result.stderr


def test_a_table_type_without_a_table_or_with_a_missing_one_exits_1(tmp_path):
    result = run('--excitation', 'table', '--duration', '1', '--output', '-')
    assert result.returncode == 1
    assert result.stderr.strip() == ('error: excitation: a table excitation needs a table '
                                     '(excitation.table), got none')
    missing = tmp_path / 'missing.csv'
    result = run('--excitation', 'table', '--table', str(missing), '--duration', '1',
                 '--output', '-')
    assert result.returncode == 1
    assert result.stderr.strip() == f'error: {missing}: cannot read: No such file or directory'


def test_npz_and_mat_hold_the_csv_columns(tmp_path):
    from scipy.io import loadmat
    common = ['--mass', '2', '--stiffness', '50', '--damping', '0.4', '--excitation', 'impulse',
              '--impulse', '0.3', '--period', '0.2345', '--start-time', '0.05', '--rate', '200',
              '--duration', '3']
    results = {suffix: run(*common, '--output', str(tmp_path / f'out{suffix}'))
               for suffix in ('.csv', '.npz', '.mat')}
    assert all(result.returncode == 0 for result in results.values()), results
    data = np.genfromtxt(tmp_path / 'out.csv', delimiter=',', names=True)
    assert len(data) == 601
    with np.load(tmp_path / 'out.npz') as npz:
        assert list(npz.keys()) == list(data.dtype.names)
        for name in data.dtype.names:
            np.testing.assert_allclose(npz[name], data[name], rtol=1e-14, atol=0, err_msg=name)
    mat = loadmat(tmp_path / 'out.mat')
    for name in data.dtype.names:
        assert mat[name].shape == (601, 1)
        np.testing.assert_allclose(mat[name][:, 0], data[name], rtol=1e-14, atol=0,
                                   err_msg=name)
    # No temporary file is left beside them.
    assert sorted(p.name for p in tmp_path.iterdir()) == ['out.csv', 'out.mat', 'out.npz']


@pytest.mark.parametrize('output, limit', [('big.npz', '20,000,000'), ('big.mat', '20,000,000'),
                                           ('big.csv', '100,000,000'), ('-', '100,000,000'),
                                           ('big_bag', '100,000,000')])
def test_an_output_beyond_its_size_limit_is_refused(tmp_path, output, limit):
    target = output if output == '-' else str(tmp_path / output)
    result = run('--rate', '1000', '--duration', '1e6', '--output', target)
    assert result.returncode == 1 and result.stdout == ''
    assert result.stderr.strip().count('\n') == 0
    assert result.stderr.startswith('error: --duration x --rate is 1,000,000,000 steps, more '
                                    f'than the {limit}'), result.stderr
    assert list(tmp_path.iterdir()) == []
    text = ' '.join(parser().format_help().split())
    assert '20,000,000 to .npz or .mat' in text and '100,000,000 steps' in text


def test_an_interrupted_csv_holds_whole_rows_and_exits_130(tmp_path):
    out = tmp_path / 'long.csv'
    # 1e8 steps: far more than CSV can take in the time of a test.
    process = subprocess.Popen([SIMULATE, '--excitation', 'harmonic', '--amplitude', '1',
                                '--rate', '1000', '--duration', '1e5', '--output', str(out)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60.0
        while (not out.exists() or out.stat().st_size < 10_000) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert process.poll() is None, process.communicate()
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, stderr
    assert 'Traceback' not in stderr and 'interrupted by SIGINT' in stderr
    text = out.read_text()
    assert text.endswith('\n')
    data = np.genfromtxt(out, delimiter=',', names=True)
    assert data.dtype.names == ('t', 'x', 'v', 'a', 'f', 'kinetic', 'potential', 'dissipated',
                                'input_work')
    assert len(data) >= 1000 and np.all(np.isfinite(data.view((float, 9))))
    np.testing.assert_array_equal(data['t'], np.arange(len(data)) * (1.0 / 1000.0))
    assert f'holds the {len(data)} rows' in stderr


def test_sigterm_leaves_an_npz_with_the_rows_computed(tmp_path, monkeypatch, capsys):
    from sdof_ros.tools import simulate
    calls = []
    fill = simulate.BlockResponse.fill

    def fill_then_signal(self, out):
        calls.append(len(out))
        if len(calls) == 3:
            os.kill(os.getpid(), signal.SIGTERM)   # noted, then the third chunk finishes
        return fill(self, out)

    monkeypatch.setattr(simulate.BlockResponse, 'fill', fill_then_signal)
    out = tmp_path / 'stopped.npz'
    status = simulate.main(['--rate', '1000', '--duration', '1000', '--output', str(out)])
    assert status == 143
    assert 'interrupted by SIGTERM' in capsys.readouterr().err
    with np.load(out) as npz:
        assert len(npz['t']) == 3 * simulate.CHUNK_ROWS
        np.testing.assert_array_equal(npz['t'], np.arange(3 * simulate.CHUNK_ROWS) * 1e-3)
    assert [p.name for p in tmp_path.iterdir()] == ['stopped.npz']
