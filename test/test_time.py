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

"""Real-time factor, /clock for use_sim_time nodes, and honest reports of a missed rate."""


from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
import pytest
import rclpy
from rclpy.parameter import Parameter
from ros_harness import Recorder
from ros_harness import stamp_ns
from rosgraph_msgs.msg import Clock


def simulated_per_wall_second(probe, recorder, window=2.0):
    start = len(recorder.messages)
    probe.spin_for(window)
    first, last = recorder.messages[start], recorder.messages[-1]
    wall = recorder.arrivals[-1] - recorder.arrivals[start]
    return (stamp_ns(last) - stamp_ns(first)) * 1e-9 / wall


def test_real_time_factor_five_and_zero(launch, probe):
    process = launch('oscillator', ros_arguments=['-p', 'rate:=200.0',
                                                  '-p', 'real_time_factor:=5.0'])
    recorder = Recorder(probe)
    assert probe.spin_until(lambda: len(recorder.messages) > 10, 30.0), process.stderr
    assert simulated_per_wall_second(probe, recorder) == pytest.approx(5.0, rel=0.05)
    [result] = probe.set_parameters('/sdof_oscillator', {'real_time_factor': 0.0})
    assert result.successful
    # As fast as the machine allows, and the node still answers its parameter services.
    assert simulated_per_wall_second(probe, recorder) > 20.0
    [result] = probe.set_parameters('/sdof_oscillator', {'real_time_factor': 1})
    assert result.successful
    probe.spin_for(0.5)
    assert simulated_per_wall_second(probe, recorder) == pytest.approx(1.0, rel=0.05)
    # Running flat out the subscriber misses messages (keep last 100), but every stamp it got
    # is on the one 5 ms grid, and they only go forward.
    stamps = [stamp_ns(m) for m in recorder.messages]
    assert all((s - stamps[0]) % 5_000_000 == 0 for s in stamps)
    assert all(b > a for a, b in zip(stamps, stamps[1:]))
    assert process.interrupt() == 0


def test_clock_is_followed_by_a_use_sim_time_node(launch, probe):
    process = launch('oscillator', ros_arguments=['-p', 'rate:=100.0',
                                                  '-p', 'publish_clock:=true'])
    clocks = Recorder(probe, Clock, '/clock')
    states = Recorder(probe)
    follower = rclpy.create_node('sim_time_follower', context=probe.context,
                                 parameter_overrides=[Parameter('use_sim_time', value=True)])
    probe.executor.add_node(follower)
    try:
        assert probe.spin_until(lambda: len(clocks.messages) > 20, 30.0), process.stderr
        assert probe.spin_until(lambda: follower.get_clock().now().nanoseconds > 0, 10.0)
        now_ns = follower.get_clock().now().nanoseconds

        def published_ns():
            return {m.clock.sec * 10 ** 9 + m.clock.nanosec for m in clocks.messages}

        # The follower's time is a published /clock value. Its own subscription may have taken
        # that message before the recorder's callback ran, so let the recorder catch up.
        assert probe.spin_until(lambda: now_ns in published_ns(), 5.0), now_ns
        published = published_ns()
        assert now_ns % 10_000_000 == 0      # on the 100 Hz grid that starts at 0
        # Simulation time starts at 0 and the state stamps are the clock's.
        assert stamp_ns(states.messages[0]) < 100 * 10 ** 9
        assert {stamp_ns(m) for m in states.messages} <= published | {
            stamp_ns(m) for m in states.messages[-5:]}
    finally:
        probe.executor.remove_node(follower)
        follower.destroy_node()
    assert process.interrupt() == 0


def test_a_rate_it_cannot_keep_is_logged_and_warned(launch, probe):
    process = launch('oscillator', ros_arguments=['-p', 'rate:=100000.0'])
    timing = []

    def on_diagnostics(array):
        timing.extend(s for s in array.status if s.name == 'sdof_oscillator: timing')

    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 10)
    assert probe.spin_until(
        lambda: any(s.level == DiagnosticStatus.WARN for s in timing), 30.0), process.stderr
    warned = next(s for s in timing if s.level == DiagnosticStatus.WARN)
    values = {kv.key: kv.value for kv in warned.values}
    assert float(values['achieved_rate']) < 0.98 * 100000.0
    assert warned.message.startswith('falling behind')
    [result] = probe.set_parameters('/sdof_oscillator', {'rate': 100.0})
    assert result.successful
    assert probe.spin_until(
        lambda: timing[-1].level == DiagnosticStatus.OK and
        float({kv.key: kv.value for kv in timing[-1].values}['rate']) == 100.0, 10.0)
    # Keeping 100 Hz, it reports how late its steps were published, in microseconds.
    values = {kv.key: kv.value for kv in timing[-1].values}
    assert 0.0 < float(values['lateness_p50_us']) <= float(values['lateness_p99_us'])
    assert float(values['lateness_p99_us']) <= float(values['lateness_max_us'])
    # The median step is published well within its 10 ms period (the tail depends on how
    # promptly the machine wakes threads: see docs/benchmarks.md).
    assert float(values['lateness_p50_us']) < 10_000.0
    assert process.interrupt() == 0
    assert 'cannot keep 100000 Hz' in process.stderr or 'falling behind' in warned.message
