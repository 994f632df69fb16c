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

"""sdof_oscillator in its own process, seen by a test node over DDS."""

import bisect
import math
import sys

import pytest
from rcl_interfaces.msg import ParameterType
import rclpy
from rclpy.context import Context
from ros_harness import Recorder
from ros_harness import stamp_ns
from sdof_ros.nodes.oscillator import Oscillator
from sdof_ros.realtime.stepping_thread import SWITCH_INTERVAL
from std_srvs.srv import Trigger

MASS, STIFFNESS, DAMPING = 2.0, 50.0, 1.0
RATE = 200.0
PERIOD_NS = 5_000_000


def propagate(m, k, c, x0, v0, t):
    """Return the closed-form free response (x, v) of an underdamped system after t seconds."""
    sigma = c / (2 * m)
    wd = math.sqrt(k / m - sigma ** 2)
    e = math.exp(-sigma * t)
    cos, sin = math.cos(wd * t), math.sin(wd * t)
    x = e * (x0 * cos + (v0 + sigma * x0) / wd * sin)
    v = e * (v0 * cos - (wd * x0 + sigma * (v0 + sigma * x0) / wd) * sin)
    return x, v


@pytest.fixture
def oscillator(launch, probe):
    process = launch('oscillator', ros_arguments=[
        '-p', f'mass:={MASS}', '-p', f'stiffness:={STIFFNESS}', '-p', f'damping:={DAMPING}',
        '-p', 'initial_position:=0.2', '-p', f'rate:={RATE}', '-p', 'joint_name:=spring'])
    recorder = Recorder(probe)
    assert probe.spin_until(lambda: len(recorder.messages) >= 5, 30.0), process.stderr
    yield process, recorder
    assert process.interrupt() == 0, process.stderr
    assert 'Traceback' not in process.stderr, process.stderr


def assert_free_motion(messages, m, k, c, tolerance=1e-9):
    """Each message follows from the first by the closed form (stamps give the time)."""
    first = messages[0]
    x0, v0 = first.position[0], first.velocity[0]
    amplitude = math.hypot(x0, v0 / math.sqrt(k / m))
    for message in messages[1:]:
        t = (stamp_ns(message) - stamp_ns(first)) * 1e-9
        x, v = propagate(m, k, c, x0, v0, t)
        assert abs(message.position[0] - x) <= tolerance * amplitude, (t, message.position[0], x)
        assert abs(message.velocity[0] - v) <= tolerance * amplitude * math.sqrt(k / m)


def explained(messages, m, k, c, tolerance=1e-9):
    """Return how many leading messages follow from the first by the closed form."""
    for count in range(2, len(messages) + 1):
        try:
            assert_free_motion(messages[:count], m, k, c, tolerance)
        except AssertionError:
            return count - 1
    return len(messages)


def arrival_rate(recorder, start, window=2.0):
    """Return messages per wall second over the last `window` s of arrivals from `start` on."""
    last = len(recorder.arrivals) - 1
    if last <= start:
        return None
    first = max(start, bisect.bisect_left(recorder.arrivals, recorder.arrivals[last] - window))
    elapsed = recorder.arrivals[last] - recorder.arrivals[first]
    return (last - first) / elapsed if elapsed >= 0.9 * window else None


def test_publishes_at_the_rate_with_uniform_stamps_and_exact_motion(oscillator, probe):
    process, recorder = oscillator
    start = len(recorder.messages)

    def at_the_rate():
        # A window at a time until one matches: a busy machine delays some arrivals.
        achieved = arrival_rate(recorder, start)
        return achieved is not None and achieved == pytest.approx(RATE, rel=0.05)

    assert probe.spin_until(at_the_rate, 30.0), arrival_rate(recorder, start)
    stamps = [stamp_ns(m) for m in recorder.messages]
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {PERIOD_NS}
    assert all(m.name == ['spring'] and list(m.effort) == [0.0] for m in recorder.messages)
    assert_free_motion(recorder.messages, MASS, STIFFNESS, DAMPING)


def test_rejected_parameters_keep_old_values_and_state(oscillator, probe):
    process, recorder = oscillator
    for value in (-1.0, 0, math.nan, 'heavy'):
        [result] = probe.set_parameters('/sdof_oscillator', {'mass': value})
        assert not result.successful
        assert result.reason.startswith('mass must be a finite number > 0 (kg or kg*m^2), got')
        assert repr(value) in result.reason
    # All or nothing: the valid damping in a rejected atomic set is not applied either.
    [result] = probe.set_parameters('/sdof_oscillator', {'damping': 9.0, 'mass': -3.0},
                                    atomically=True)
    assert not result.successful and 'mass' in result.reason
    values = probe.get_parameters('/sdof_oscillator', ['mass', 'damping'])
    assert values['mass'].double_value == MASS
    assert values['damping'].double_value == DAMPING
    count = len(recorder.messages)
    assert probe.spin_until(lambda: len(recorder.messages) >= count + 20, 30.0)
    # The motion never saw other coefficients: one closed form from the first message to now.
    assert_free_motion(recorder.messages, MASS, STIFFNESS, DAMPING)
    assert 'mass must be a finite number' in process.stderr  # logged for the operator too


def test_integer_value_for_a_double_is_accepted_and_state_is_kept(oscillator, probe):
    process, recorder = oscillator
    sent_at = len(recorder.messages)   # all computed before the change
    [result] = probe.set_parameters('/sdof_oscillator', {'mass': 3})
    assert result.successful, result.reason
    value = probe.get_parameters('/sdof_oscillator', ['mass'])['mass']
    assert value.type == ParameterType.PARAMETER_DOUBLE and value.double_value == 3.0
    answered_at = len(recorder.messages)
    assert probe.spin_until(lambda: len(recorder.messages) >= answered_at + 40, 30.0)
    # Position and velocity carry over the change: no jump between consecutive messages
    # larger than one step of motion allows.
    positions = [m.position[0] for m in recorder.messages]
    steps = [abs(b - a) for a, b in zip(positions, positions[1:])]
    max_speed = max(abs(m.velocity[0]) for m in recorder.messages)
    assert max(steps) <= max_speed * PERIOD_NS * 1e-9 * 1.01
    # The old mass explains the motion up to the step of the change, the new one from there
    # on. Which step that was is read from the motion: states computed before the answer may
    # still be on their way when it comes, as many as the probe lags behind the stream.
    messages = list(recorder.messages)
    old = explained(messages, MASS, STIFFNESS, DAMPING)
    assert sent_at <= old < len(messages) - 30
    assert_free_motion(messages[old - 1:], 3.0, STIFFNESS, DAMPING)


def test_bad_start_up_parameter_stops_with_one_line_reason(launch):
    process = launch('oscillator', ros_arguments=['-p', 'rate:=-5.0'])
    assert process.wait() == 2
    lines = process.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith('error: rate must be a finite number > 0 and <= 100000 (Hz)')


def test_rate_change_and_reset_to_the_initial_condition(launch, probe):
    process = launch('oscillator', ros_arguments=[
        '-p', 'initial_position:=0.3', '-p', 'initial_velocity:=-0.2', '-p', 'rate:=100.0'])
    recorder = Recorder(probe)
    assert probe.spin_until(lambda: len(recorder.messages) >= 5, 30.0), process.stderr
    [result] = probe.set_parameters('/sdof_oscillator', {'rate': 400})
    assert result.successful, result.reason
    count = len(recorder.messages)
    assert probe.spin_until(lambda: len(recorder.messages) >= count + 40, 30.0)
    stamps = [stamp_ns(m) for m in recorder.messages]
    # 10 ms steps, then 2.5 ms steps from the stamp where the rate changed: one grid each.
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {10_000_000, 2_500_000}
    assert stamps[-1] - stamps[-2] == 2_500_000

    # Messages from here on are of the motion, away from the initial condition, until reset.
    before_reset = len(recorder.messages)
    assert probe.call(Trigger, '/sdof/reset', Trigger.Request()).success
    count = len(recorder.messages)
    assert probe.spin_until(lambda: len(recorder.messages) >= count + 10, 30.0)
    restarts = [m for m in recorder.messages[before_reset:]
                if (m.position[0], m.velocity[0]) == (0.3, -0.2)]
    assert len(restarts) == 1  # exactly the initial condition, at one stamp
    assert process.interrupt() == 0


def test_joint_name_changes_at_runtime(oscillator, probe):
    _, recorder = oscillator
    [result] = probe.set_parameters('/sdof_oscillator', {'joint_name': 'renamed joint ü'})
    assert result.successful, result.reason
    assert probe.spin_until(lambda: recorder.messages[-1].name == ['renamed joint ü'], 30.0)
    renamed = next(i for i, m in enumerate(recorder.messages) if m.name == ['renamed joint ü'])
    # The motion goes on across the rename: one stamp grid, and the closed form throughout.
    stamps = [stamp_ns(m) for m in recorder.messages]
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {PERIOD_NS}
    assert_free_motion(recorder.messages[renamed - 3:], MASS, STIFFNESS, DAMPING)


def test_the_gil_switch_interval_is_shortened_only_while_stepping():
    # In this process, not over DDS: the interval is a property of the process.
    default = sys.getswitchinterval()
    context = Context()
    rclpy.init(context=context)
    try:
        node = Oscillator(context=context)
        try:
            assert sys.getswitchinterval() == default  # a node that does not step: untouched
            node.start()
            # Python keeps the interval in whole microseconds.
            assert sys.getswitchinterval() == pytest.approx(SWITCH_INTERVAL, abs=1e-6)
            node.stop()
            assert sys.getswitchinterval() == pytest.approx(default, abs=1e-6)
        finally:
            node.stop()
            node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
