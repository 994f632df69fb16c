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

"""oscillator_group: several full oscillator nodes in one process, stepped by one thread."""

from pathlib import Path

from closed_forms import free_response
import pytest
from ros_harness import Recorder
from ros_harness import stamp_ns

ROOT = Path(__file__).resolve().parents[1]
FOUR_REGIMES = str(ROOT / 'config' / 'four_regimes.yaml')
DAMPING = {'undamped': 0.0, 'underdamped': 2.0, 'critical': 20.0, 'overdamped': 60.0}


def thread_names(pid):
    return [path.read_text().strip() for path in Path(f'/proc/{pid}/task').glob('*/comm')]


def test_four_regimes_in_one_process_each_its_own_node_and_motion(launch, probe):
    process = launch('oscillator_group', '--namespaces', *DAMPING,
                     ros_arguments=['--params-file', FOUR_REGIMES])
    states = {name: Recorder(probe, topic=f'/{name}/sdof/state') for name in DAMPING}
    assert probe.spin_until(lambda: all(len(r.messages) > 30 for r in states.values()), 30.0), \
        process.stderr
    for name, damping in DAMPING.items():
        [value] = probe.get_parameters(f'/{name}/sdof_oscillator', ['damping']).values()
        assert value.double_value == damping
        messages = states[name].messages
        first = messages[0]
        x = free_response(1.0, 100.0, damping, first.position[0], first.velocity[0])
        for message in messages[1:]:
            t = (stamp_ns(message) - stamp_ns(first)) * 1e-9
            assert message.position[0] == pytest.approx(float(x(t)), abs=1e-9), (name, t)
    # One stepping thread for the four, not one each.
    assert thread_names(process.process.pid).count('sdof_stepper') == 1
    # A parameter of one is that one's alone; the others go on as they were.
    [result] = probe.set_parameters('/underdamped/sdof_oscillator', {'rate': 200.0})
    assert result.successful, result.reason
    count = len(states['underdamped'].messages)
    assert probe.spin_until(lambda: len(states['underdamped'].messages) > count + 20, 30.0)
    stamps = [stamp_ns(m) for m in states['underdamped'].messages[-10:]]
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {5_000_000}
    for name in ('undamped', 'critical', 'overdamped'):
        stamps = [stamp_ns(m) for m in states[name].messages[-10:]]
        assert {b - a for a, b in zip(stamps, stamps[1:])} == {10_000_000}, name
    assert process.interrupt() == 0
    assert 'Traceback' not in process.stderr, process.stderr


def test_without_namespaces_it_says_what_to_give(launch):
    process = launch('oscillator_group')
    assert process.wait(timeout=30.0) == 2
    assert 'give --namespaces or --count' in process.stderr
