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

"""Uniform stamps and drift-free pacing."""

import pytest

from sdof_ros.realtime.clock import Pacer
from sdof_ros.realtime.clock import SimulationClock


def test_stamps_are_exactly_uniform_for_a_round_rate():
    clock = SimulationClock(start_ns=1_700_000_000_123_456_789, rate_hz=1000.0)
    stamps = [clock.stamp_ns()] + [clock.advance() for _ in range(100000)]
    assert stamps[0] == 1_700_000_000_123_456_789
    assert {b - a for a, b in zip(stamps, stamps[1:])} == {1_000_000}


def test_stamps_follow_the_exact_grid_for_a_rate_that_does_not_divide_a_second():
    clock = SimulationClock(start_ns=0, rate_hz=3.0)
    # t_k = k / 3 s, rounded to the nearest ns: 333333333, 666666667, 1000000000, ...
    assert [clock.advance() for _ in range(3)] == [333_333_333, 666_666_667, 1_000_000_000]
    # After 3e9 steps (31 years at 3 Hz) still exactly k/3 s: no accumulated sum.
    assert clock.stamp_ns(3_000_000_001) == 1_000_000_000_333_333_333


def test_rate_change_starts_a_new_grid_at_the_current_stamp():
    clock = SimulationClock(start_ns=0, rate_hz=100.0)
    for _ in range(7):
        clock.advance()
    clock.set_rate(1000.0)
    assert clock.stamp_ns() == 70_000_000
    assert clock.advance() == 71_000_000
    with pytest.raises(ValueError):
        clock.set_rate(0.0)


class FakeMonotonic:

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_pacer_catches_up_late_steps_without_drift():
    now = FakeMonotonic()
    pacer = Pacer(0.01, now=now)
    assert pacer.due() == 0
    assert pacer.next_deadline() == pytest.approx(100.01)
    now.now = 100.0101
    assert pacer.due() == 1
    pacer.mark_done()
    # Stalled for 55 ms: five steps are due at once, and the next deadline stays on the grid.
    now.now = 100.0651
    assert pacer.due() == 5
    pacer.mark_done(5)
    assert pacer.next_deadline() == pytest.approx(100.07)
    assert pacer.deadline(3) == pytest.approx(100.09)
    assert pacer.period == 0.01


def test_a_loop_woken_at_the_next_deadline_finds_that_step_due():
    # (now - start) // period alone can round below k at deadline k, e.g. at 1000.01 s for
    # start 1000 s and period 10 ms; a loop woken there would find nothing due, and no wait.
    now = FakeMonotonic()
    pacer = Pacer(0.01, now=now)
    for _ in range(1000):
        now.now = pacer.next_deadline()
        assert pacer.due() == 1
        pacer.mark_done()
        # Between two deadlines nothing is due, however the subtraction rounds.
        now.now = pacer.next_deadline() - 1e-9
        assert pacer.due() == 0
