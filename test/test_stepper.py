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

"""The stepping loop against a fake clock: keeping up, falling behind, catching up, dropping."""

import threading

import pytest

from sdof_ros.realtime.stepper import BEHIND_RATIO
from sdof_ros.realtime.stepper import CATCH_UP_STEPS
from sdof_ros.realtime.stepper import MAX_LAG
from sdof_ros.realtime.stepper import MAX_STEPS_PER_BATCH
from sdof_ros.realtime.stepper import PAUSED_POLL_PERIOD
from sdof_ros.realtime.stepper import Stepper


class FakeMonotonic:
    """A monotonic clock that moves only when told to, in seconds."""

    def __init__(self, start=1000.0):
        self.now = start

    def __call__(self):
        return self.now


class Plant:
    """A step function that counts steps and can make each one cost wall time."""

    def __init__(self, clock, step_cost=0.0):
        self.clock = clock
        self.step_cost = step_cost  # s of fake wall time each step takes
        self.steps = 0

    def __call__(self):
        self.steps += 1
        self.clock.now += self.step_cost


def make(rate_hz, real_time_factor=1.0, step_cost=0.0):
    clock = FakeMonotonic()
    plant = Plant(clock, step_cost)
    drops = []
    stepper = Stepper(plant, rate_hz, real_time_factor, now=clock,
                      on_drop=lambda steps, seconds: drops.append((steps, seconds)))
    stepper.restart()
    return stepper, clock, plant, drops


def run_for(stepper, clock, seconds):
    """Drive the stepper as the node's thread does, waking exactly at each deadline."""
    end = clock.now + seconds
    while clock.now < end:
        ran, wait = stepper.run_due()
        clock.now += max(wait, 0.0)


def test_keeping_up_runs_one_step_per_deadline_and_reports_ok():
    stepper, clock, plant, drops = make(100.0)
    ran, wait = stepper.run_due()
    assert ran == 0 and wait == pytest.approx(0.01)  # no deadline has passed yet
    run_for(stepper, clock, 2.0)
    assert plant.steps == stepper.steps_done == pytest.approx(200, abs=1)
    report = stepper.end_window()
    assert not report.behind and not report.paused and drops == []
    assert report.slipped_steps == 0
    assert report.achieved_rate == pytest.approx(100.0, rel=0.01)
    assert report.target_rate == 100.0
    assert report.achieved_real_time_factor == pytest.approx(1.0, rel=0.01)
    # Woken exactly at each deadline, every step is on time.
    p50, p99, worst = report.lateness_percentiles_us()
    assert worst == pytest.approx(0.0, abs=1e-6)
    assert p50 <= p99 <= worst
    # The next window starts where this one ended.
    assert stepper.end_window().lateness_percentiles_us() is None


def test_a_short_stall_is_caught_up_in_batches_without_slipping():
    rate_hz = 10_000.0
    stepper, clock, plant, drops = make(rate_hz)
    stall_s = MAX_LAG / 2
    backlog = round(stall_s * rate_hz)
    assert backlog > 2 * MAX_STEPS_PER_BATCH  # so it takes several batches
    clock.now += stall_s + 0.5 / rate_hz
    batches = []
    while (due := stepper.run_due())[0] > 0:
        batches.append(due[0])
    # Every late step runs, none in a batch of more than MAX_STEPS_PER_BATCH.
    assert sum(batches) == backlog and max(batches) == MAX_STEPS_PER_BATCH
    assert stepper.slipped_steps == 0 and drops == []
    # The deadlines stay on the grid: the next one is the one after the stall.
    assert due[1] == pytest.approx(0.5 / rate_hz)
    # The first late step was published stall_s after its deadline.
    report = stepper.end_window()
    assert report.lateness_percentiles_us()[2] == pytest.approx(stall_s * 1e6, rel=1e-3)


def test_a_backlog_deeper_than_max_lag_is_dropped_and_reported():
    # 2 s at 100 Hz is 200 steps: fewer than a batch, yet more than MAX_LAG of wall time.
    rate_hz = 100.0
    stepper, clock, plant, drops = make(rate_hz)
    clock.now += 1.5 / rate_hz
    assert stepper.run_due()[0] == 1
    clock.now += 2.0  # frozen: 200 deadlines pass
    assert stepper.run_due()[0] == 1  # only the current step runs
    assert plant.steps == 2
    dropped = round(2.0 * rate_hz) - 1
    assert stepper.slipped_steps == dropped
    assert drops == [(dropped, pytest.approx(dropped / rate_hz))]
    # Then the loop goes on from the latest deadline, on the same grid.
    assert stepper.run_due() == (0, pytest.approx(0.5 / rate_hz))
    report = stepper.end_window()
    assert report.behind and report.slipped_steps == dropped
    # Back in pace, the next full window is OK, and the count of slipped steps stays.
    run_for(stepper, clock, 1.0)
    report = stepper.end_window()
    assert not report.behind and report.slipped_steps == dropped


@pytest.mark.parametrize('rate_hz', [100.0, 10_000.0])
def test_the_backlog_limit_is_max_lag_of_wall_time(rate_hz):
    period = 1.0 / rate_hz
    limit = round(MAX_LAG * rate_hz)
    # A backlog of exactly MAX_LAG is caught up; one step more is dropped.
    stepper, clock, plant, drops = make(rate_hz)
    clock.now += limit * period + period / 2
    while stepper.run_due()[0] > 0:
        pass
    assert plant.steps == limit and stepper.slipped_steps == 0
    stepper, clock, plant, drops = make(rate_hz)
    clock.now += (limit + 1) * period + period / 2
    assert stepper.run_due()[0] == 1
    assert stepper.slipped_steps == limit


def test_real_time_factor_scales_the_wall_period_and_the_backlog_limit():
    stepper, clock, plant, drops = make(100.0, real_time_factor=4.0)
    run_for(stepper, clock, 1.0)
    assert plant.steps == pytest.approx(400, abs=1)
    report = stepper.end_window()
    assert report.target_rate == 400.0 and not report.behind
    assert report.achieved_real_time_factor == pytest.approx(4.0, rel=0.01)
    # 1.5 s of wall time is 600 steps: more than MAX_LAG, so dropped.
    clock.now += 1.5
    assert stepper.run_due()[0] == 1 and stepper.slipped_steps > 0


def test_steps_slower_than_the_period_fall_behind_then_drop_the_backlog():
    rate_hz = 100.0
    # Each step takes 12 ms of a 10 ms period: the backlog grows by 1/6 s per second.
    stepper, clock, plant, drops = make(rate_hz, step_cost=0.012)
    run_for(stepper, clock, 1.0)
    report = stepper.end_window()
    assert report.behind and report.slipped_steps == 0
    assert report.achieved_rate < BEHIND_RATIO * rate_hz
    assert report.achieved_rate == pytest.approx(1 / 0.012, rel=0.02)
    p50, p99, worst = report.lateness_percentiles_us()
    assert 0.0 < p50 <= p99 <= worst
    # The lateness grows until the backlog passes MAX_LAG, some 6 s in: then it is dropped.
    run_for(stepper, clock, 8.0)
    assert drops and stepper.slipped_steps > 0
    assert stepper.end_window().behind


def test_flat_out_runs_full_batches_without_waiting_or_warning():
    stepper, clock, plant, drops = make(100.0, real_time_factor=0.0, step_cost=1e-3)
    assert not stepper.paced
    assert stepper.run_due() == (MAX_STEPS_PER_BATCH, 0.0)
    report = stepper.end_window()
    # No target, so never behind; no deadlines, so no lateness.
    assert not report.behind and report.target_rate == 0.0
    assert report.lateness_percentiles_us() is None


def test_pause_stops_stepping_and_resumes_on_a_fresh_grid():
    rate_hz = 100.0
    stepper, clock, plant, drops = make(rate_hz)
    run_for(stepper, clock, 0.1)
    stepper.set_paused(True)
    clock.now += 5.0
    assert stepper.run_due() == (0, PAUSED_POLL_PERIOD)
    report = stepper.end_window()
    assert report.paused and not report.behind
    steps = plant.steps
    stepper.set_paused(False)
    # The paused time is neither caught up nor dropped.
    assert stepper.run_due() == (0, pytest.approx(1 / rate_hz))
    run_for(stepper, clock, 1.0)
    assert plant.steps == pytest.approx(steps + rate_hz, abs=1)
    assert stepper.slipped_steps == 0 and drops == []


def test_a_rate_change_restarts_the_deadlines_and_the_window():
    stepper, clock, plant, drops = make(100.0)
    run_for(stepper, clock, 0.5)
    clock.now += 0.3  # late when the change comes: that backlog belongs to the old rate
    stepper.set_pacing(1000.0, 1.0)
    assert stepper.run_due() == (0, pytest.approx(1e-3))
    run_for(stepper, clock, 1.0)
    report = stepper.end_window()
    assert report.rate_hz == 1000.0 and not report.behind
    assert report.achieved_rate == pytest.approx(1000.0, rel=0.01)
    with pytest.raises(ValueError):
        stepper.set_pacing(0.0, 1.0)
    with pytest.raises(ValueError):
        stepper.set_pacing(100.0, -1.0)
    for rate_hz, real_time_factor in ((float('inf'), 1.0), (100.0, float('inf')),
                                      (float('nan'), 1.0), (100.0, float('nan'))):
        with pytest.raises(ValueError):
            stepper.set_pacing(rate_hz, real_time_factor)
    # A refused pacing keeps the one in force.
    assert stepper.rate_hz == 1000.0 and stepper.real_time_factor == 1.0


@pytest.mark.parametrize('real_time_factor', [1.0, 0.0])
def test_a_step_that_pauses_the_stepping_ends_its_batch(real_time_factor):
    clock = FakeMonotonic()
    plant = Plant(clock)
    steppers = []

    def step():
        plant()
        if plant.steps == 3:
            steppers[0].set_paused(True)   # as the oscillator does when the motion diverges

    stepper = Stepper(step, 100.0, real_time_factor, now=clock)
    steppers.append(stepper)
    stepper.restart()
    clock.now += 0.5   # 50 steps due when paced
    # Paused: the caller polls again rather than waiting for a deadline.
    assert stepper.run_due() == (3, PAUSED_POLL_PERIOD)
    assert plant.steps == stepper.steps_done == 3
    assert stepper.run_due() == (0, PAUSED_POLL_PERIOD)
    assert len(stepper.end_window().lateness_s) == (3 if real_time_factor else 0)


def test_late_steps_are_caught_up_on_the_grid_without_drift():
    stepper, clock, plant, drops = make(100.0)
    assert stepper.next_deadline() == pytest.approx(1000.01)
    clock.now = 1000.0101
    assert stepper.run_due() == (1, pytest.approx(0.0099))
    # Stalled for 55 ms: five steps are due at once, and the next deadline stays on the grid.
    clock.now = 1000.0651
    assert stepper.due(clock.now) == 5
    assert stepper.run_due() == (5, pytest.approx(0.0049))
    assert stepper.next_deadline() == pytest.approx(1000.07)
    # Each was late by the time from its own deadline.
    assert stepper.end_window().lateness_s == pytest.approx(
        [0.0001, 0.0451, 0.0351, 0.0251, 0.0151, 0.0051])


@pytest.mark.parametrize('rate_hz', [100.0, 1000.0, 3.0, 7919.0])
def test_a_loop_woken_at_the_next_deadline_finds_that_step_due(rate_hz):
    # (now - start) // period alone can round below k at deadline k, e.g. at 1000.01 s for
    # start 1000 s and period 10 ms; a loop woken there would find nothing due, and no wait.
    stepper, clock, plant, drops = make(rate_hz)
    for k in range(1, 1001):
        clock.now = stepper.next_deadline() - 1e-9
        # Just before a deadline nothing is due, however the subtraction rounds.
        assert stepper.due(clock.now) == 0
        assert stepper.run_due()[0] == 0
        clock.now = stepper.next_deadline()
        assert stepper.due(clock.now) == 1
        assert stepper.run_due()[0] == 1
    assert plant.steps == 1000
    # Two deadlines at once take the general count, which agrees.
    clock.now = stepper.next_deadline() + 1.5 / rate_hz
    assert stepper.due(clock.now) == 2 and stepper.run_due()[0] == 2


def test_flat_out_has_no_deadlines():
    stepper, clock, plant, drops = make(100.0, real_time_factor=0.0)
    assert stepper.next_deadline() == float('inf')
    assert stepper.period == float('inf')
    clock.now += 10.0
    assert stepper.due(clock.now) == 0


def test_steps_run_under_the_lock_and_a_long_catch_up_is_reported():
    clock = FakeMonotonic()
    lock = threading.Lock()
    held, caught_up = [], []

    def step():
        held.append(lock.locked())

    stepper = Stepper(step, 100.0, 1.0, now=clock, lock=lock, on_catch_up=caught_up.append)
    clock.now += 1.5 / 100.0
    assert stepper.run_due()[0] == 1
    # A burst of exactly CATCH_UP_STEPS is not reported; one more step is.
    for late_steps in (CATCH_UP_STEPS, CATCH_UP_STEPS + 1):
        clock.now += late_steps / 100.0
        assert stepper.run_due()[0] == late_steps
    assert caught_up == [CATCH_UP_STEPS + 1]
    assert held and all(held)
    assert not lock.locked()   # released between batches


def test_a_single_due_step_that_pauses_the_stepping_says_to_poll():
    # One step due takes run_due's short path: it counts the step and, paused by it, asks to
    # be polled rather than to wait for the next deadline.
    clock = FakeMonotonic()
    steppers = []

    def step():
        steppers[0].set_paused(True)

    stepper = Stepper(step, 100.0, 1.0, now=clock)
    steppers.append(stepper)
    clock.now += 1.5 / 100.0
    assert stepper.run_due() == (1, PAUSED_POLL_PERIOD)
    assert stepper.steps_done == 1 and len(stepper.end_window().lateness_s) == 1


def test_a_dropped_backlog_is_reported_under_the_lock_and_is_no_catch_up():
    clock = FakeMonotonic()
    lock = threading.Lock()
    drops, caught_up = [], []
    stepper = Stepper(lambda: None, 100.0, 1.0, now=clock, lock=lock,
                      on_drop=lambda steps, seconds: drops.append(lock.locked()),
                      on_catch_up=caught_up.append)
    clock.now += 2.0   # 200 steps: past MAX_LAG, so all but the current one are dropped
    assert stepper.run_due()[0] == 1
    assert drops == [True] and caught_up == []


def test_flat_out_batches_are_no_catch_up():
    caught_up = []
    stepper = Stepper(lambda: None, 100.0, 0.0, now=FakeMonotonic(),
                      on_catch_up=caught_up.append)
    assert stepper.run_due()[0] == MAX_STEPS_PER_BATCH
    assert caught_up == []
