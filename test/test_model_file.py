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

"""sdof_oscillator reducing model files at start-up and at runtime."""

from pathlib import Path

import pytest
from rcl_interfaces.msg import ParameterEvent
from sensor_msgs.msg import JointState

MODELS = Path(__file__).resolve().parents[1] / 'config' / 'models'


def coefficients(probe):
    values = probe.get_parameters('/sdof_oscillator', ['mass', 'stiffness', 'damping'])
    return tuple(values[name].double_value for name in ('mass', 'stiffness', 'damping'))


def test_model_file_sets_the_coefficients_and_reloads_all_or_nothing(launch, probe, tmp_path):
    # A bare name is found among the installed examples; the file wins over -p mass.
    process = launch('oscillator', ros_arguments=[
        '-p', 'model_file:=springs_series_parallel.yaml', '-p', 'mass:=99.0'])
    states = []
    probe.node.create_subscription(JointState, '/sdof/state', states.append, 10)
    assert probe.spin_until(lambda: states, 30.0), process.stderr
    assert coefficients(probe) == pytest.approx((10.0, 2000.0, 20.0))

    events = []
    probe.node.create_subscription(ParameterEvent, '/parameter_events', events.append, 100)
    assert probe.spin_until(
        lambda: probe.node.count_publishers('/parameter_events') >= 2, 10.0)
    [result] = probe.set_parameters('/sdof_oscillator', {'model_file': str(MODELS / 'lever.yaml')})
    assert result.successful, result.reason
    # m = 0.02 + 2*0.3^2 + 1*0.5^2, k = 2000*0.2^2, c = 5*0.5^2
    assert coefficients(probe) == pytest.approx((0.45, 80.0, 1.25))
    # The new coefficients went out as parameter events, as the diagnostics node follows them.
    assert probe.spin_until(lambda: any(
        p.name == 'stiffness' and p.value.double_value == pytest.approx(80.0)
        for e in events if e.node == '/sdof_oscillator' for p in e.changed_parameters), 5.0)

    bad = tmp_path / 'bad.yaml'
    bad.write_text('elements:\n  - {type: mass, value: 1.0}\n  - {type: spring, valeu: 5.0}\n')
    [result] = probe.set_parameters('/sdof_oscillator', {'model_file': str(bad)})
    assert not result.successful
    assert result.reason.startswith(f'model_file: {bad}: element 1 (spring): ')
    assert coefficients(probe) == pytest.approx((0.45, 80.0, 1.25))
    value = probe.get_parameters('/sdof_oscillator', ['model_file'])['model_file']
    assert value.string_value == str(MODELS / 'lever.yaml')
    count = len(states)
    assert probe.spin_until(lambda: len(states) > count + 5, 5.0)  # still running
    assert process.interrupt() == 0


def test_unreadable_model_file_stops_start_up_with_one_line(launch, tmp_path):
    process = launch('oscillator', ros_arguments=['-p', f'model_file:={tmp_path}/none.yaml'])
    assert process.wait() == 2
    lines = process.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0] == (f'error: model_file: {tmp_path}/none.yaml: cannot read: No such file or '
                        'directory')
