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

"""The stepping thread: its wake-up call, and members stepped in turn until stop()."""

import math
import sys
import threading
import time

import pytest

from sdof_ros.realtime.stepping_thread import SHORT_WAIT
from sdof_ros.realtime.stepping_thread import SteppingThread
from sdof_ros.realtime.stepping_thread import SWITCH_INTERVAL
from sdof_ros.realtime.stepping_thread import Wake

# Bounds for what must happen at once, generous for a loaded machine: none is a figure.
PROMPTLY = 10.0  # s


def test_a_wake_set_before_the_wait_ends_it_at_once_and_only_once():
    """set() is kept for the next wait(), several count as one, and a wait takes it."""
    wake = Wake()
    assert wake.wait(0.0) is False
    wake.set()
    wake.set()
    assert wake.wait(PROMPTLY) is True
    assert wake.wait(0.001) is False   # the two set() calls woke one wait


def test_a_wake_ends_a_long_wait_from_another_thread():
    """A thread asleep for an hour is woken by set() from another."""
    wake = Wake()
    woken = []
    sleeper = threading.Thread(target=lambda: woken.append(wake.wait(3600.0)))
    sleeper.start()
    wake.set()
    sleeper.join(PROMPTLY)
    assert not sleeper.is_alive()
    assert woken == [True]


def test_a_wait_without_end_is_allowed():
    """An infinite timeout (no member has a deadline) is bounded, not an OverflowError."""
    wake = Wake()
    wake.set()
    assert wake.wait(math.inf) is True


class Member:
    """A stepped object that counts its calls and waits `wait` s between them."""

    def __init__(self, wait, failing_after=None, first_waits=()):
        self.wait = wait
        self._first_waits = list(first_waits)  # the waits of its first calls, then `wait`
        self.calls = 0
        self.began = threading.Event()
        self.called = threading.Event()
        self.failure = None
        self.failed = threading.Event()
        self._failing_after = failing_after

    def begin_stepping(self):
        self.began.set()

    def step_due(self):
        self.calls += 1
        self.called.set()
        if self._failing_after is not None and self.calls > self._failing_after:
            raise ValueError('stepped too far')
        return 1, (self._first_waits.pop(0) if self._first_waits else self.wait)

    def stepping_failed(self, error):
        self.failure = error
        self.failed.set()


def test_every_member_is_stepped_and_stop_wakes_the_thread_and_restores_the_interval():
    """Members begin, are stepped, and a thread asleep until a far deadline stops at once."""
    before = sys.getswitchinterval()
    members = [Member(wait=3600.0), Member(wait=1800.0)]
    thread = SteppingThread(members)
    thread.start()
    assert sys.getswitchinterval() == pytest.approx(SWITCH_INTERVAL)
    for member in members:
        assert member.called.wait(PROMPTLY)
        assert member.began.is_set()
    thread.stop()
    assert thread.stopping
    assert sys.getswitchinterval() == before
    assert all(member.calls == 1 for member in members)   # asleep until stop(), no sooner


def test_a_wake_makes_the_thread_ask_its_members_again():
    """After wake.set(), the members' step_due is called again before their deadline."""
    member = Member(wait=3600.0)
    thread = SteppingThread([member])
    thread.start()
    try:
        assert member.called.wait(PROMPTLY)
        member.called.clear()
        thread.wake.set()
        assert member.called.wait(PROMPTLY)
        assert member.calls == 2
    finally:
        thread.stop()


def test_an_exception_in_a_member_is_handed_to_it_and_ends_the_thread():
    """What step_due raises reaches stepping_failed, and the thread ends."""
    member = Member(wait=0.0, failing_after=3)
    thread = SteppingThread([member])
    thread.start()
    try:
        assert member.failed.wait(PROMPTLY)
        assert isinstance(member.failure, ValueError)
        assert member.calls == 4
    finally:
        thread.stop()


def test_a_short_wait_is_a_sleep_that_keeps_a_wake_for_the_next_long_one():
    """A set() is never lost: one made while the thread's waits are short ends a long one."""
    # Set before the thread runs, so with no timing assumption: the first wait is at most
    # SHORT_WAIT, a sleep that leaves the wake-up call for the long wait after it.
    member = Member(wait=3600.0, first_waits=[SHORT_WAIT / 2])
    thread = SteppingThread([member])
    thread.wake.set()
    thread.start()
    try:
        # Called after the sleep, then after the long wait that the kept set() ended.
        end = time.monotonic() + PROMPTLY
        while member.calls < 3 and time.monotonic() < end:
            time.sleep(0.01)
        assert member.calls == 3
    finally:
        thread.stop()
