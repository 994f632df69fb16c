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

"""Each built-in excitation driving a real sdof_oscillator, checked by a subscriber."""

import math

from closed_forms import forced_closed_form
from closed_forms import free_response
import numpy as np
import pytest
from ros_harness import stamp_ns
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

M, K, C = 1.0, 100.0, 1.0
X0, V0 = 0.01, -0.2
W = 2 * math.pi * 1.2


def harmonic(t):
    return forced_closed_form(M, K, C, [(1, 0.0, 2.0)], 0.0, W, 0.3, X0, V0)(t)


def constant(t):
    return forced_closed_form(M, K, C, [], 1.5, 0.0, 0.0, X0, V0)(t)


def square(t):
    terms = [(n, 0.0, 4 * 0.8 / (math.pi * n)) for n in (1, 3, 5)]
    return forced_closed_form(M, K, C, terms, 0.0, W, 0.0, X0, V0)(t)


def impulses(t):
    # 0.05 N*s at 0.0123 s and every 0.2 s after: a sum of shifted impulse responses.
    x = free_response(M, K, C, X0, V0)(t)
    for j in range(20):
        instant = 0.0123 + 0.2 * j
        x = x + np.where(t >= instant,
                         free_response(M, K, C, 0.0, 0.05 / M)(np.maximum(t - instant, 0)), 0)
    return x


CASES = {
    'harmonic': (['excitation.type:=harmonic', 'excitation.amplitude:=2.0',
                  'excitation.frequency:=1.2', 'excitation.phase:=0.3'], harmonic,
                 lambda t: 2.0 * np.sin(W * t + 0.3)),
    'constant': (['excitation.type:=constant', 'excitation.amplitude:=1.0',
                  'excitation.offset:=0.5'], constant, lambda t: 1.5 + 0 * t),
    'periodic': (['excitation.type:=periodic', 'excitation.amplitude:=0.8',
                  'excitation.frequency:=1.2', 'excitation.waveform:=square',
                  'excitation.harmonics:=3'], square, None),
    'impulse': (['excitation.type:=impulse', 'excitation.impulse:=0.05',
                 'excitation.start_time:=0.0123', 'excitation.period:=0.2'], impulses,
                lambda t: 0 * t),
}


@pytest.mark.parametrize('case', sorted(CASES))
def test_excitation_through_the_node(launch, probe, case):
    arguments, position, force = CASES[case]
    ros_arguments = ['-p', f'mass:={M}', '-p', f'stiffness:={K}', '-p', f'damping:={C}',
                     '-p', f'initial_position:={X0}', '-p', f'initial_velocity:={V0}',
                     '-p', 'rate:=200.0']
    for argument in arguments:
        ros_arguments += ['-p', argument]
    process = launch('oscillator', ros_arguments=ros_arguments)
    states = []
    probe.node.create_subscription(JointState, '/sdof/state', states.append, 100)
    # Well past the start, so the only message at (X0, V0) from here on is the reset one.
    assert probe.spin_until(lambda: len(states) >= 20, 30.0), process.stderr
    # Reset: excitation time 0 falls on a known message, the one carrying (X0, V0).
    assert probe.call(Trigger, '/sdof/reset', Trigger.Request()).success
    count = len(states)
    assert probe.spin_until(lambda: len(states) >= count + 300, 10.0)
    origin = next(i for i in range(count - 5, len(states))
                  if (states[i].position[0], states[i].velocity[0]) == (X0, V0))
    received = states[origin:]
    t = np.array([(stamp_ns(s) - stamp_ns(received[0])) * 1e-9 for s in received])
    x = np.array([s.position[0] for s in received])
    exact = position(t)
    assert np.max(np.abs(x - exact)) <= 1e-9 * np.max(np.abs(exact))
    if force is not None:
        effort = np.array([s.effort[0] for s in received])
        np.testing.assert_allclose(effort, force(t), rtol=0, atol=1e-9)
    assert process.interrupt() == 0


def test_bad_excitation_is_refused_and_can_be_switched_off(launch, probe):
    process = launch('oscillator', ros_arguments=[
        '-p', 'excitation.type:=harmonic', '-p', 'excitation.amplitude:=1.0'])
    states = []
    probe.node.create_subscription(JointState, '/sdof/state', states.append, 100)
    assert probe.spin_until(lambda: states, 30.0), process.stderr
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.type': 'chirp'})
    assert not result.successful and 'excitation.type must be' in result.reason
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.frequency': 0.0})
    assert not result.successful and 'needs a frequency > 0 Hz' in result.reason
    assert probe.get_parameters('/sdof_oscillator', ['excitation.frequency'])[
        'excitation.frequency'].double_value == 1.0
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.type': 'none'})
    assert result.successful, result.reason
    count = len(states)
    assert probe.spin_until(lambda: len(states) >= count + 10, 5.0)
    assert states[-1].effort[0] == 0.0
    assert process.interrupt() == 0
