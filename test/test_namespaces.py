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

"""
What the launch files' namespace, params_file and record arguments rest on.

A launch Node with namespace:=robot and params_file:=F runs the executable with
`--ros-args -r __ns:=/robot --params-file F`; that is what these tests start.
"""

from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray
from sdof_ros.interface.bag_record import record_command
from sdof_ros.interface.bag_record import topics
from sensor_msgs.msg import JointState
import yaml

DEFAULT_PARAMS = Path(__file__).resolve().parents[1] / 'config' / 'default.yaml'


def test_default_params_match_nodes_in_any_namespace():
    assert set(yaml.safe_load(DEFAULT_PARAMS.read_text())) == {
        '/**/sdof_oscillator', '/**/sdof_diagnostics'}


def test_two_namespaces_with_one_params_file(launch, probe, tmp_path):
    params = yaml.safe_load(DEFAULT_PARAMS.read_text())
    params['/**/sdof_oscillator']['ros__parameters']['stiffness'] = 400.0
    params_file = tmp_path / 'params.yaml'
    params_file.write_text(yaml.safe_dump(params))
    states = {'/left': [], '/right': []}
    statuses = {}
    for namespace in states:
        probe.node.create_subscription(JointState, f'{namespace}/sdof/state',
                                       states[namespace].append, 10)

    def on_diagnostics(array):
        for status in array.status:
            if status.values:
                statuses[status.name] = {kv.key: kv.value for kv in status.values}

    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 10)
    for namespace in states:
        for executable in ('oscillator', 'diagnostics'):
            launch(executable, ros_arguments=['-r', f'__ns:={namespace}',
                                              '--params-file', str(params_file)])
    names = {f'sdof: {namespace}/sdof_oscillator' for namespace in states}
    assert probe.spin_until(lambda: all(states.values()) and names <= set(statuses), 30.0)
    for name in names:
        # target_node sdof_oscillator resolved in each diagnostics node's own namespace, and
        # the file's /**/ key reached the namespaced oscillator: k = 400, omega_n = 20 rad/s.
        assert statuses[name]['stiffness'] == '400.0'
        assert float(statuses[name]['natural_frequency']) == 20.0


def test_an_absolute_target_is_followed_from_another_namespace(launch, probe):
    statuses = {}

    def on_diagnostics(array):
        for status in array.status:
            if status.values:
                statuses[status.name] = {kv.key: kv.value for kv in status.values}

    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 10)
    launch('oscillator', ros_arguments=['-r', '__ns:=/robot', '-p', 'mass:=1.0',
                                        '-p', 'stiffness:=400.0'])
    diagnostics = launch('diagnostics', ros_arguments=[
        '-r', '__ns:=/watcher', '-p', 'target_node:=/robot/sdof_oscillator'])
    name = 'sdof: /robot/sdof_oscillator'
    assert probe.spin_until(lambda: name in statuses, 30.0), diagnostics.stderr
    assert float(statuses[name]['natural_frequency']) == 20.0


def test_record_command_names_every_package_topic():
    assert topics() == ['/sdof/state', '/sdof/force', '/sdof/impulse', '/sdof/regime',
                        '/diagnostics', '/clock']
    command = record_command(['left', '/right/'], 'both')
    assert command[:3] == ['ros2', 'bag', 'record']
    assert '/left/sdof/state' in command and '/right/sdof/regime' in command
    assert command.count('/diagnostics') == 1
    assert command[-2:] == ['--output', 'both']
    assert '--output' not in record_command()
