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

"""One thread that steps one or several paced loops, sleeping until the earliest deadline."""

import ctypes
import sys
import threading
import time

__all__ = ['SHORT_WAIT', 'SteppingThread', 'SWITCH_INTERVAL', 'Wake']

# Python hands the GIL to a waiting thread only after this long (5 ms by default). The stepping
# thread must not wait that long behind an executor callback at its deadline.
SWITCH_INTERVAL = 1e-4  # s
# Waits this short are a sleep rather than a Wake: a lock taken with a timeout costs more CPU
# per wait than a sleep (19-21 us against 13-16 us in a 10 kHz loop here,
# benchmarks/bench_sleep.py), and at 1 kHz and above every wait is this short. A set() then
# takes effect when the sleep ends, at most this late.
SHORT_WAIT = 0.002  # s


class Wake:
    """
    A wake-up call for a sleeping thread: set() ends its current or next wait().

    threading.Event does the same through a Condition in Python code, which at 10 kHz costs a
    few percent of a core; this is one lock taken with a timeout, in C. A wait() taken by a
    set() consumes it, and several set() before a wait() wake it once.
    """

    def __init__(self):
        self._asleep = threading.Lock()
        self._asleep.acquire()

    def set(self):  # noqa: A003 - the name of threading.Event's, which this replaces
        """Wake the waiting thread now, or its next wait() at once."""
        try:
            self._asleep.release()
        except RuntimeError:
            pass   # already set

    def wait(self, timeout):
        """
        Sleep until set() or for timeout seconds, whichever comes first.

        Parameters
        ----------
        timeout : float
            The longest sleep, in s.

        Returns
        -------
        bool
            True if woken by set().

        """
        return self._asleep.acquire(timeout=min(max(timeout, 0.0), threading.TIMEOUT_MAX))


class SteppingThread:
    """
    A thread that steps its members in turn, then sleeps until the earliest of their deadlines.

    One thread serves one oscillator, or several in one process (each a node of its own, at
    any rates): a thread each would cost a wake-up and a GIL hand-over each per step. A member
    offers three methods, all called on this thread:

    - ``begin_stepping()``: once, before the first step;
    - ``step_due()``: run what is due, return (steps run, seconds until its next deadline,
      0 when it runs flat out), as ``Stepper.run_due`` does;
    - ``stepping_failed(error)``: the exception step_due raised; the thread then ends.

    Parameters
    ----------
    members : sequence
        The stepped objects.
    name : str, optional
        The thread's name (as /proc and debuggers show it).

    """

    def __init__(self, members, name='sdof_stepper'):
        self._members = list(members)
        self._name = name
        # Set by a member whenever its pacing changes, so a thread asleep until an old
        # deadline wakes at once (from a short sleep, at its end: at most SHORT_WAIT later).
        self.wake = Wake()
        self._stopping = False  # a flag, not an Event: read at every wake-up
        self._thread = None
        self._previous_switch_interval = None

    @property
    def stopping(self):
        """Return whether stop() was called."""
        return self._stopping

    def start(self):
        """Start the thread, once (later calls do nothing); the switch interval goes down."""
        if self._thread is not None:
            return
        self._previous_switch_interval = sys.getswitchinterval()
        sys.setswitchinterval(SWITCH_INTERVAL)
        self._thread = threading.Thread(target=self._run, name=self._name, daemon=True)
        self._thread.start()

    def stop(self):
        """Stop the thread, wait for it and restore the switch interval (again: no-op)."""
        self._stopping = True
        self.wake.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join()
        if self._previous_switch_interval is not None:
            sys.setswitchinterval(self._previous_switch_interval)
            self._previous_switch_interval = None

    def _run(self):
        _name_os_thread(self._name)
        members = self._members
        failing = [None]  # the member whose call raised

        def step_all():
            wait = float('inf')
            for member in members:
                failing[0] = member
                wait = min(wait, member.step_due()[1])
            return None, wait

        # Bound once: at 1 kHz every pass of the loop below runs on a cold cache, where each
        # attribute and call costs a microsecond or more.
        step_due = members[0].step_due if len(members) == 1 else step_all
        sleep, wake = time.sleep, self.wake.wait
        try:
            for member in members:
                failing[0] = member
                member.begin_stepping()
            while not self._stopping:
                ran, wait = step_due()
                if wait > SHORT_WAIT:
                    wake(wait)
                else:
                    # 0 when flat out: lets the executor thread have the GIL.
                    sleep(wait if wait > 0.0 else 0.0)
        except Exception as error:  # noqa: B902 - whatever stops the stepping must be told
            failing[0].stepping_failed(error)


def _name_os_thread(name):
    """Give the calling thread its name in the OS too, where `top -H` and /proc show it."""
    # Python 3.11 names its threads for Python only. PR_SET_NAME (15), at most 15 bytes.
    try:
        # The process's own symbols include the C library's prctl.
        ctypes.CDLL(None).prctl(15, name.encode()[:15], 0, 0, 0)
    except (OSError, AttributeError, TypeError):
        pass   # not Linux: the Python name is enough
