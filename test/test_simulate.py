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
from pathlib import Path
import subprocess
import sys

from closed_forms import forced_closed_form
from closed_forms import free_response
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
