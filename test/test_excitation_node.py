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
from force_references import at_stamps
from force_references import lsim_response
from force_references import sine_pieces_response
from force_references import sweep_force
from force_references import sweep_pieces
from force_references import TableForce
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


# With /clock published the simulation starts its time at 0, so a message's stamp is its
# excitation time and any message checks on its own: no need to catch the first one.
CLOCKED = ['-p', 'publish_clock:=true', '-p', 'rate:=200.0', '-p', 'real_time_factor:=4.0',
           '-p', f'mass:={M}', '-p', f'stiffness:={K}', '-p', f'damping:={C}',
           '-p', f'initial_position:={X0}', '-p', f'initial_velocity:={V0}']


def _start_clocked(launch, probe, *parameters):
    ros_arguments = list(CLOCKED)
    for parameter in parameters:
        ros_arguments += ['-p', parameter]
    process = launch('oscillator', ros_arguments=ros_arguments)
    states = []
    probe.node.create_subscription(JointState, '/sdof/state', states.append, 1000)
    return process, states


def _until(probe, process, states, seconds):
    """Spin until a message stamped at or after seconds has come; generous for a busy host."""
    assert probe.spin_until(lambda: states and stamp_ns(states[-1]) >= seconds * 1e9, 60.0), (
        process.stderr)


def _columns(states):
    t = np.array([stamp_ns(s) * 1e-9 for s in states])
    return (t, np.array([s.position[0] for s in states]),
            np.array([s.effort[0] for s in states]))


def test_a_table_through_the_node_matches_lsim(launch, probe, tmp_path):
    # Corners between the node's 5 ms stamps (on lsim's 1 ms grid): the node splits its
    # steps at them; the table ends at 0.4 N and the force drops to the offset there.
    table = tmp_path / 'push.csv'
    table.write_text('t,force\n0.0,0.0\n0.037,1.5\n0.101,-0.8\n0.303,0.4\n')
    process, states = _start_clocked(
        launch, probe, 'excitation.type:=table', f'excitation.table:={table}',
        'excitation.amplitude:=2.0', 'excitation.offset:=0.25', 'excitation.start_time:=0.2')
    _until(probe, process, states, 1.2)
    t, x, effort = _columns(states)
    force = TableForce([0.0, 0.037, 0.101, 0.303], [0.0, 1.5, -0.8, 0.4], 2.0, 0.25, 0.2)
    grid, reference, _ = lsim_response(M, K, C, X0, V0, force, t[-1], 1e-3)
    exact = at_stamps(grid, reference, t)
    assert np.max(np.abs(x - exact)) <= 1e-9 * np.max(np.abs(exact))
    np.testing.assert_allclose(effort, force(t), rtol=0, atol=1e-12)
    assert process.interrupt() == 0


def test_base_motion_through_the_node_follows_a_change_of_stiffness(launch, probe):
    y, frequency, phase = 0.02, 1.2, 0.3
    process, states = _start_clocked(
        launch, probe, 'excitation.type:=base', f'excitation.amplitude:={y}',
        f'excitation.frequency:={frequency}', f'excitation.phase:={phase}')
    _until(probe, process, states, 0.5)
    [result] = probe.set_parameters('/sdof_oscillator', {'stiffness': 150.0})
    assert result.successful, result.reason

    def support_force(k, t):  # c dy/dt + k y
        theta = W * t + phase
        return C * y * W * np.cos(theta) + k * y * np.sin(theta)

    def stiffer(state):
        t = stamp_ns(state) * 1e-9
        return abs(state.effort[0] - support_force(150.0, t)) <= 1e-9

    # Messages published before the change may still be queued here: wait for the new force.
    assert probe.spin_until(lambda: any(stiffer(s) for s in states[-50:]), 30.0)
    count = len(states)
    assert probe.spin_until(lambda: len(states) >= count + 50, 30.0)
    t, x, effort = _columns(states)

    before = np.abs(effort - support_force(K, t)) <= 1e-9
    after = np.abs(effort - support_force(150.0, t)) <= 1e-9
    assert np.all(before | after)
    switch = int(np.argmax(after))  # the first message of the stiffer system
    assert switch > 0 and before[:switch].all() and after[switch:].all()
    # Before: the closed form of the absolute q. After: the stiffer system's, from the state
    # of the last message before it (the node switches between two steps).
    exact = forced_closed_form(M, K, C, [(1, C * y * W, K * y)], 0.0, W, phase, X0, V0)(
        t[:switch])
    assert np.max(np.abs(x[:switch] - exact)) <= 1e-9 * np.max(np.abs(exact))
    last = states[switch - 1]
    t0 = t[switch - 1]
    exact = forced_closed_form(M, 150.0, C, [(1, C * y * W, 150.0 * y)], 0.0, W,
                               W * t0 + phase, last.position[0], last.velocity[0])(
        t[switch - 1:] - t0)
    assert np.max(np.abs(x[switch - 1:] - exact)) <= 1e-9 * np.max(np.abs(exact))
    assert process.interrupt() == 0


def test_an_unbalance_through_the_node(launch, probe):
    mu, e, frequency = 0.05, 0.02, 1.5
    w = 2 * math.pi * frequency
    process, states = _start_clocked(
        launch, probe, 'excitation.type:=unbalance', f'excitation.unbalance_mass:={mu}',
        f'excitation.eccentricity:={e}', f'excitation.frequency:={frequency}',
        'excitation.offset:=0.3')
    _until(probe, process, states, 1.2)
    t, x, effort = _columns(states)
    exact = forced_closed_form(M, K, C, [(1, 0.0, mu * e * w * w)], 0.3, w, 0.0, X0, V0)(t)
    assert np.max(np.abs(x - exact)) <= 1e-9 * np.max(np.abs(exact))
    np.testing.assert_allclose(effort, 0.3 + mu * e * w * w * np.sin(w * t), rtol=0,
                               atol=1e-12)
    assert process.interrupt() == 0


def test_a_sweep_through_the_node_switches_between_stamps(launch, probe):
    # Switches at 0.1 + j * 0.4013 s, none on a 5 ms stamp: each splits a step.
    frequencies = [1.0, 2.0, 4.0]
    process, states = _start_clocked(
        launch, probe, 'excitation.type:=sweep', 'excitation.amplitude:=2.0',
        'excitation.phase:=0.3', 'excitation.start_time:=0.1', 'excitation.sweep_start:=1.0',
        'excitation.sweep_stop:=4.0', 'excitation.sweep_steps:=3',
        'excitation.sweep_dwell:=0.4013')
    _until(probe, process, states, 1.6)
    t, x, effort = _columns(states)
    pieces = sweep_pieces(2.0, 0.0, 0.3, 0.1, frequencies, 0.4013)
    exact = sine_pieces_response(M, K, C, X0, V0, pieces)(t)
    assert np.max(np.abs(x - exact)) <= 1e-9 * np.max(np.abs(exact))
    np.testing.assert_allclose(effort, sweep_force(2.0, 0.0, 0.3, 0.1, frequencies, 0.4013)(t),
                               rtol=0, atol=1e-11)
    assert process.interrupt() == 0
