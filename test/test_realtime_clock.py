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

"""Uniform stamps on the simulation clock."""

from fractions import Fraction

from hypothesis import given
from hypothesis import strategies as st
import pytest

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


# Rates of a whole number of ns a step, which take the clock's shortcut, and any other.
rates_hz = st.one_of(st.sampled_from([1.0, 250.0, 1000.0, 2000.0, 10_000.0, 1e9]),
                     st.floats(1e-3, 1e7))


@given(start_ns=st.integers(0, 2 ** 63), rate_hz=rates_hz, first_step=st.integers(0, 2 ** 40))
def test_each_step_is_stamped_as_the_grid_rounds_it(start_ns, rate_hz, first_step):
    # 1024 Hz (976562.5 ns) and most drawn floats take the rounding instead.
    # advance() has a shortcut of its own for speed: it must agree with stamp_ns(k), and both
    # with t_0 + k / rate rounded half up, worked out here in exact fractions.
    clock = SimulationClock(start_ns, rate_hz)
    clock.steps = first_step
    for _ in range(5):
        stamp = clock.advance()
        exact = Fraction(clock.steps) * 10 ** 9 / Fraction(rate_hz)
        assert stamp == clock.stamp_ns(clock.steps) == start_ns + int(exact + Fraction(1, 2))
