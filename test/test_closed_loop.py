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

"""A PD controller in another process closes the loop through sdof/force."""

import math

import numpy as np
import pytest
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

M, K, C = 1.0, 100.0, 1.0
RATE = 50.0
KP, KD, REFERENCE = 300.0, 20.0, 0.05


def transition(dt):
    """Return Phi, Gamma of the underdamped plant over dt, in closed form."""
    sigma = C / (2 * M)
    wd = math.sqrt(K / M - sigma ** 2)
    e, cos, sin = math.exp(-sigma * dt), math.cos(wd * dt), math.sin(wd * dt)
    phi = e * np.array([[cos + sigma / wd * sin, sin / wd],
                        [-(K / M) / wd * sin, cos - sigma / wd * sin]])
    # Gamma = A^-1 (Phi - I) B with A^-1 = [[-c/k, -m/k], [1, 0]], B = [0, 1/m].
    gamma = np.array([(1 - phi[1, 1] - C * phi[0, 1] / M) / K, phi[0, 1] / M])
    return phi, gamma


def control(position, velocity):
    return -KP * (position - REFERENCE) - KD * velocity


def test_pd_loop_settles_as_the_delayed_closed_loop_predicts(launch, probe):
    process = launch('oscillator', ros_arguments=[
        '-p', f'mass:={M}', '-p', f'stiffness:={K}', '-p', f'damping:={C}',
        '-p', f'rate:={RATE}', '-p', 'initial_position:=0.0', '-p', 'force_timeout:=1.0'])
    states = []
    force = probe.node.create_publisher(Float64, '/sdof/force', 10)

    def on_state(message):
        states.append(message)
        force.publish(Float64(data=control(message.position[0], message.velocity[0])))

    probe.node.create_subscription(JointState, '/sdof/state', on_state, 10)
    assert probe.spin_until(lambda: len(states) >= 4 * RATE, 30.0), process.stderr
    assert process.interrupt() == 0

    x = np.array([[s.position[0], s.velocity[0]] for s in states])
    effort = np.array([s.effort[0] for s in states])
    phi, gamma = transition(1.0 / RATE)
    # The plant: every step is the exact zero-order-hold response to the effort it reports.
    predicted = x[:-1] @ phi.T + gamma[None, :] * effort[:-1, None]
    np.testing.assert_allclose(x[1:], predicted, rtol=0, atol=1e-12)
    # The loop: the force held from t_k+1 is the controller's answer to message k (one step
    # of delay) when it arrives in time, else an earlier answer still held: never anything
    # else. How many arrive in time depends on the machine, so no share of them is asked.
    first = int(np.argmax(effort != 0.0))
    answers = np.array([control(*row) for row in x[first - 1:-1]])
    on_time = np.isclose(effort[first:], answers, rtol=0, atol=1e-12)
    for k in np.flatnonzero(~on_time):
        assert np.any(np.isclose(answers[:k], effort[first + k], rtol=0, atol=1e-12)), k
    assert on_time.any()
    # Closed loop with the delay: z = (x_k, f_k), x_k+1 = Phi x_k + Gamma f_k,
    # f_k+1 = -Kp (q_k - r) - Kd v_k. Its poles, and the static gain Kp r / (k + Kp).
    closed = np.zeros((3, 3))
    closed[:2, :2], closed[:2, 2] = phi, gamma
    closed[2, :2] = [-KP, -KD]
    radius = max(abs(np.linalg.eigvals(closed)))
    assert radius < 1.0
    settled = KP * REFERENCE / (K + KP)
    print(f'spectral radius {radius:.4f}, forces on time {on_time.mean():.3f}')
    if on_time.all():
        z = np.array([x[first, 0], x[first, 1], effort[first]])
        for k in range(first + 1, len(x)):
            z = closed @ z + np.array([0.0, 0.0, KP * REFERENCE])
            assert x[k] == pytest.approx(z[:2], abs=1e-9)
    # After about 4 s (200 steps at a spectral radius below 1) it has settled there.
    assert radius ** (len(x) - 1 - first) < 1e-6
    assert x[-1, 0] == pytest.approx(settled, rel=1e-4)
