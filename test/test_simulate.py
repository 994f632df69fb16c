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

SIMULATE = str(Path(sys.executable).parent / 'simulate')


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


@pytest.mark.parametrize('arguments, message', [
    (['--duration', '1', '--output', '-'], 'give a model file, or --mass and --stiffness'),
    (['--mass', '-1', '--stiffness', '1', '--duration', '1', '--output', '-'],
     'mass must be > 0'),
    (['missing.yaml', '--duration', '1', '--output', '-'], 'missing.yaml: cannot read'),
    (['--mass', '1', '--stiffness', '1', '--duration', '1', '--rate', '0', '--output', '-'],
     '--rate must be > 0'),
    (['--mass', '1', '--stiffness', '1', '--duration', '1', '--excitation', 'harmonic',
      '--frequency', '0', '--output', '-'], 'needs a frequency > 0 Hz'),
])
def test_bad_input_gives_one_line_and_exit_1(arguments, message):
    result = run(*arguments)
    assert result.returncode == 1
    assert result.stderr.strip().count('\n') == 0 and message in result.stderr
