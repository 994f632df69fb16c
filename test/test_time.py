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

import bisect
import os
import re
import signal
import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
import pytest
import rclpy
from rclpy.parameter import Parameter
from ros_harness import Recorder
from ros_harness import stamp_ns
from rosgraph_msgs.msg import Clock


def simulated_per_wall_second(recorder, start, window):
    """
    Return simulated seconds per wall second over the last `window` s of arrivals.

    Only messages from index `start` on count; None until they span the window.
    """
    if len(recorder.arrivals) - start < 2:
        return None
    last = len(recorder.arrivals) - 1
    first = max(start, bisect.bisect_left(recorder.arrivals, recorder.arrivals[last] - window))
    wall = recorder.arrivals[last] - recorder.arrivals[first]
    if wall < 0.9 * window:
        return None
    simulated = (stamp_ns(recorder.messages[last]) - stamp_ns(recorder.messages[first])) * 1e-9
    return simulated / wall


def settles(probe, recorder, expected, rel=0.05, window=2.0, timeout=30.0):
    """
    Wait until simulated time runs `expected` x wall time over a window of arrivals.

    A window at a time, until one matches: a machine busy with something else delays some
    arrivals, which says nothing about the pacing.
    """
    start = len(recorder.messages)

    def matches():
        ratio = simulated_per_wall_second(recorder, start, window)
        return ratio is not None and ratio == pytest.approx(expected, rel=rel)

    return probe.spin_until(matches, timeout)


def test_real_time_factor_five_and_zero(launch, probe):
    process = launch('oscillator', ros_arguments=['-p', 'rate:=200.0',
                                                  '-p', 'real_time_factor:=5.0'])
    recorder = Recorder(probe)
    assert probe.spin_until(lambda: len(recorder.messages) > 10, 30.0), process.stderr
    assert settles(probe, recorder, 5.0), process.stderr
    [result] = probe.set_parameters('/sdof_oscillator', {'real_time_factor': 0.0})
    assert result.successful
    # As fast as the machine allows, and the node still answers its parameter services.
    start = len(recorder.messages)
    assert probe.spin_until(
        lambda: (simulated_per_wall_second(recorder, start, 1.0) or 0.0) > 20.0, 30.0)
    [result] = probe.set_parameters('/sdof_oscillator', {'real_time_factor': 1})
    assert result.successful
    assert settles(probe, recorder, 1.0), process.stderr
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


def timing_values(status):
    return {kv.key: kv.value for kv in status.values}


def test_a_rate_it_cannot_keep_is_logged_and_warned(launch, probe):
    rate_hz = 100.0
    process = launch('oscillator', ros_arguments=['-p', f'rate:={rate_hz}'])
    recorder = Recorder(probe)
    timing = []

    def on_diagnostics(array):
        timing.extend(s for s in array.status if s.name == 'sdof_oscillator: timing')

    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 10)
    assert probe.spin_until(lambda: timing and len(recorder.messages) > 10, 30.0), \
        process.stderr
    # Stopped for longer than the backlog the node catches up (MAX_LAG, 1 s), it cannot keep
    # its rate whatever the machine: a deterministic way to make it fall behind.
    before = len(timing)
    os.kill(process.process.pid, signal.SIGSTOP)
    try:
        probe.spin_for(2.5)
    finally:
        os.kill(process.process.pid, signal.SIGCONT)

    def warned_with_slipped_steps():
        return any(s.level == DiagnosticStatus.WARN and s.message.startswith('falling behind')
                   and int(timing_values(s)['slipped_steps']) > 0 for s in timing[before:])

    assert probe.spin_until(warned_with_slipped_steps, 30.0), (timing[before:], process.stderr)
    assert probe.spin_until(lambda: f'cannot keep {rate_hz:g} Hz' in process.stderr, 10.0), \
        process.stderr
    count = len(recorder.messages)
    assert probe.spin_until(lambda: len(recorder.messages) > count + 20, 30.0)
    # The stamps go on along the one 10 ms grid: simulation time skips nothing.
    stamps = [stamp_ns(m) for m in recorder.messages]
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {10_000_000}
    # The backlog of some 250 steps was dropped, not burst out: after the freeze the messages
    # come at about the rate again (a burst would bring all 250 within milliseconds).
    arrivals = recorder.arrivals
    resumed = next(i for i in range(1, len(arrivals)) if arrivals[i] - arrivals[i - 1] > 2.0)
    soon_after = [t for t in arrivals[resumed:] if t - arrivals[resumed] < 0.5]
    assert len(soon_after) < 150, len(soon_after)
    slipped = max(int(timing_values(s)['slipped_steps']) for s in timing[before:])
    assert slipped >= 100, slipped
    # And once it keeps its pace again it says so.
    assert probe.spin_until(lambda: timing[-1].level == DiagnosticStatus.OK, 30.0), \
        timing[before:]
    [result] = probe.set_parameters('/sdof_oscillator', {'rate': 200.0})
    assert result.successful

    def keeping_200_hz():
        values = timing_values(timing[-1])
        return (timing[-1].level == DiagnosticStatus.OK and float(values['rate']) == 200.0
                and 'lateness_p50_us' in values)

    assert probe.spin_until(keeping_200_hz, 30.0), timing[-3:]
    # Keeping 200 Hz, it reports how late its steps were published, in microseconds.
    values = timing_values(timing[-1])
    assert 0.0 < float(values['lateness_p50_us']) <= float(values['lateness_p99_us'])
    assert float(values['lateness_p99_us']) <= float(values['lateness_max_us'])
    assert process.interrupt() == 0
    assert 'Traceback' not in process.stderr, process.stderr


def _catch_up_warnings(stderr):
    # rclpy's console format: [WARN] [<seconds since the epoch>] [<node>]: <message>.
    return [float(match.group(1)) for match in
            re.finditer(r'\[WARN\] \[(\d+\.\d+)\] \[sdof_oscillator\]: caught up', stderr)]


def test_a_late_burst_is_warned_at_most_once_a_period(launch, probe):
    from sdof_ros.nodes.oscillator import CATCH_UP_WARNING_PERIOD
    from sdof_ros.realtime.stepper import CATCH_UP_STEPS
    rate_hz = 100.0
    process = launch('oscillator', ros_arguments=['-p', f'rate:={rate_hz}'])
    recorder = Recorder(probe)
    assert probe.spin_until(lambda: len(recorder.messages) > 10, 30.0), process.stderr

    def stop_for(seconds):
        # 0.3 s at 100 Hz: 30 steps late, more than CATCH_UP_STEPS and less than the
        # backlog dropped (MAX_LAG, 1 s), so they are caught up in one burst when it goes on.
        assert seconds * rate_hz > CATCH_UP_STEPS
        os.kill(process.process.pid, signal.SIGSTOP)
        try:
            probe.spin_for(seconds)
        finally:
            os.kill(process.process.pid, signal.SIGCONT)

    stop_for(0.3)
    assert probe.spin_until(lambda: _catch_up_warnings(process.stderr), 30.0), process.stderr
    stop_for(0.3)   # a second burst, most likely within the period: not said again
    first = _catch_up_warnings(process.stderr)[0]
    assert probe.spin_until(lambda: time.time() > first + CATCH_UP_WARNING_PERIOD + 0.5, 30.0)
    stop_for(0.3)   # a burst a period after the last warning is said again
    assert probe.spin_until(lambda: len(_catch_up_warnings(process.stderr)) >= 2, 30.0), \
        process.stderr
    said = _catch_up_warnings(process.stderr)
    assert all(later - earlier >= CATCH_UP_WARNING_PERIOD - 0.01
               for earlier, later in zip(said, said[1:])), said
