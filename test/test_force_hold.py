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

"""Force and impulse from other nodes, reset and pause, through a real sdof_oscillator."""

import math
import time

import pytest
from ros_harness import stamp_ns
from sdof_ros.realtime.force_hold import ExternalForce
from sdof_ros.realtime.force_hold import force_rejection
from sdof_ros.realtime.force_hold import HeldForce
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger

# Critically damped: m = 1, k = 100, c = 20 (omega_n = 10 rad/s, zeta = 1).
M, K, C = 1.0, 100.0, 20.0
RATE = 200.0


def test_held_force_times_out_and_screening_rules():
    held = HeldForce(timeout=0.5)
    assert held.value(10.0) == 0.0
    held.receive(3.0, now=10.0)
    assert held.value(10.4) == 3.0
    assert held.value(10.6) == 0.0
    forever = HeldForce(timeout=0.0)
    forever.receive(-2.0, now=0.0)
    assert forever.value(1e6) == -2.0
    assert force_rejection(1.0, 10.0) is None
    assert 'not finite' in force_rejection(math.nan, 10.0)
    assert 'exceeds force_limit' in force_rejection(-11.0, 10.0)


def test_external_force_screens_holds_and_sums_impulses():
    now = [10.0]
    external = ExternalForce(force_limit=10.0, timeout=0.5, now=lambda: now[0])
    assert external.receive_force(3.0) is None
    now[0] = 10.4
    assert external.force_now() == 3.0
    # A dropped message changes nothing: the held force stays, and its age too.
    assert 'not finite' in external.receive_force(math.nan)
    assert 'exceeds force_limit' in external.receive_force(11.0)
    assert external.force_now() == 3.0
    now[0] = 10.6
    assert external.force_now() == 0.0
    external.timeout = 0.0
    assert external.timeout == 0.0 and external.force_now() == 3.0
    assert external.receive_impulse(0.25) is None
    assert external.receive_impulse(0.5) is None
    assert 'exceeds force_limit' in external.receive_impulse(-20.0)
    assert external.pending_impulse == 0.75
    assert external.take_impulse() == 0.75
    assert external.pending_impulse == 0.0 and external.take_impulse() == 0.0


@pytest.fixture
def plant(launch, probe):
    process = launch('oscillator', ros_arguments=[
        '-p', f'mass:={M}', '-p', f'stiffness:={K}', '-p', f'damping:={C}',
        '-p', 'initial_position:=0.0', '-p', 'initial_velocity:=0.0', '-p', f'rate:={RATE}',
        '-p', 'force_timeout:=0.3'])
    states = []
    probe.node.create_subscription(JointState, '/sdof/state', states.append, 100)
    force = probe.node.create_publisher(Float64, '/sdof/force', 10)
    impulse = probe.node.create_publisher(Float64, '/sdof/impulse', 10)
    assert probe.spin_until(lambda: states and force.get_subscription_count() > 0
                            and impulse.get_subscription_count() > 0, 30.0), process.stderr
    yield process, states, force, impulse
    assert process.interrupt() == 0, process.stderr
    assert 'Traceback' not in process.stderr


def test_held_force_drives_the_exact_forced_response_then_times_out(plant, probe):
    process, states, force, _ = plant
    first = len(states)
    force.publish(Float64(data=5.0))
    assert probe.spin_until(lambda: any(s.effort[0] == 5.0 for s in states[first:]), 30.0)
    # Keep sending, as a controller does, for about 0.6 s.
    for _ in range(12):
        force.publish(Float64(data=5.0))
        probe.spin_for(0.05)
    # The first unbroken run of messages with the force held: were the machine so busy that
    # a gap between two sends outlasted force_timeout, the force went to zero in between.
    start = next(i for i in range(first, len(states)) if states[i].effort[0] == 5.0)
    end = next((i for i in range(start, len(states)) if states[i].effort[0] != 5.0),
               len(states))
    held = states[start:end]
    assert len(held) > 10
    # Over a run of messages with f = 5 N held, x - F/k follows the free critically damped
    # response: y(t) = (y0 + (v0 + wn y0) t) exp(-wn t), wn = 10 rad/s.
    start = held[0]
    y0, v0 = start.position[0] - 5.0 / K, start.velocity[0]
    for state in held[1:]:
        t = (stamp_ns(state) - stamp_ns(start)) * 1e-9  # ints first: 1e9 s stamps lose ns
        expected = 5.0 / K + (y0 + (v0 + 10.0 * y0) * t) * math.exp(-10.0 * t)
        assert state.position[0] == pytest.approx(expected, abs=1e-12)
    # With no more messages the force returns to zero force_timeout = 0.3 s after the node
    # got the last one: never sooner after it was sent, and not several timeouts later.
    last_sent = time.monotonic()
    force.publish(Float64(data=5.0))
    assert probe.spin_until(lambda: states[-1].effort[0] == 0.0, 30.0)
    assert 0.3 <= time.monotonic() - last_sent < 0.3 + 2.0


def test_bad_force_messages_are_dropped_with_a_warning(plant, probe):
    process, states, force, _ = plant

    def send_bad_forces():
        # Sent again until heard: a reader matched moments ago may miss the first ones.
        for value in (math.nan, math.inf, 1e12):
            force.publish(Float64(data=value))
        probe.spin_for(0.1)
        return 'dropped a message on sdof/force' in process.stderr

    assert any(send_bad_forces() for _ in range(50)), process.stderr
    count = len(states)
    assert probe.spin_until(lambda: len(states) > count + 20, 30.0)
    assert all(s.effort[0] == 0.0 and math.isfinite(s.position[0]) for s in states)


def test_impulse_is_a_velocity_jump_of_i_over_m(plant, probe):
    _, states, _, impulse = plant
    impulse.publish(Float64(data=0.25))
    assert probe.spin_until(lambda: any(s.velocity[0] != 0.0 for s in states), 30.0)
    kicked = next(s for s in states if s.velocity[0] != 0.0)
    # At rest at x = 0 before: the message at the kick has v = I/m and x = 0.
    assert kicked.velocity[0] == 0.25 / M and kicked.position[0] == 0.0


def quiet_for(probe, states, seconds):
    """Spin for `seconds`; return whether no message arrived meanwhile."""
    count = len(states)
    probe.spin_for(seconds)
    return len(states) == count


def test_reset_and_pause(plant, probe):
    _, states, _, impulse = plant
    impulse.publish(Float64(data=1.0))
    assert probe.spin_until(lambda: any(s.velocity[0] != 0.0 for s in states), 30.0)
    response = probe.call(Trigger, '/sdof/reset', Trigger.Request())
    assert response.success
    count = len(states)
    assert probe.spin_until(lambda: len(states) > count + 3, 30.0)
    assert states[-1].position[0] == 0.0 and states[-1].velocity[0] == 0.0

    assert probe.call(SetBool, '/sdof/pause', SetBool.Request(data=True)).success
    # Messages already in flight arrive; then, paused, the node sends none for 0.5 s.
    assert probe.spin_until(lambda: quiet_for(probe, states, 0.5), 30.0)
    paused_at = len(states)
    assert probe.call(SetBool, '/sdof/pause', SetBool.Request(data=False)).success
    assert probe.spin_until(lambda: len(states) > paused_at + 10, 30.0)
    # The stamps stay on the grid across the pause: simulation time stood still.
    stamps = [stamp_ns(s) for s in states]
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {5_000_000}
