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

"""A built-in excitation driving a real sdof_oscillator, checked by a subscriber."""

import math

from closed_forms import forced_closed_form
import pytest
from ros_harness import stamp_ns
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

M, K, C = 1.0, 100.0, 1.0
X0, V0 = 0.01, -0.2
AMPLITUDE, FREQUENCY, PHASE = 2.0, 1.2, 0.3


def test_harmonic_excitation_through_the_node(launch, probe):
    process = launch('oscillator', ros_arguments=[
        '-p', f'mass:={M}', '-p', f'stiffness:={K}', '-p', f'damping:={C}',
        '-p', f'initial_position:={X0}', '-p', f'initial_velocity:={V0}', '-p', 'rate:=200.0',
        '-p', 'excitation.type:=harmonic', '-p', f'excitation.amplitude:={AMPLITUDE}',
        '-p', f'excitation.frequency:={FREQUENCY}', '-p', f'excitation.phase:={PHASE}'])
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
    w = 2 * math.pi * FREQUENCY
    exact = forced_closed_form(M, K, C, [(1, 0.0, AMPLITUDE)], 0.0, w, PHASE, X0, V0)
    for state in states[origin:]:
        t = (stamp_ns(state) - stamp_ns(states[origin])) * 1e-9
        assert state.position[0] == pytest.approx(float(exact(t)), abs=1e-9 * 0.05)
        assert state.effort[0] == pytest.approx(AMPLITUDE * math.sin(w * t + PHASE), abs=1e-9)

    # A bad excitation is refused whole and changes nothing.
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.type': 'chirp'})
    assert not result.successful and 'excitation.type must be' in result.reason
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.frequency': 0.0})
    assert not result.successful and 'needs a frequency > 0 Hz' in result.reason
    # Switching it off at runtime: from then on the effort is zero.
    [result] = probe.set_parameters('/sdof_oscillator', {'excitation.type': 'none'})
    assert result.successful, result.reason
    count = len(states)
    assert probe.spin_until(lambda: len(states) >= count + 10, 5.0)
    assert states[-1].effort[0] == 0.0
    assert process.interrupt() == 0
