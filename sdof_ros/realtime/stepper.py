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

"""The paced stepping loop: deadlines, the backlog policy and the timing statistics."""

from dataclasses import dataclass
import math
import threading
import time

import numpy as np

# The caller's lock is released between batches, so parameters and services are served even
# when the loop runs flat out (real_time_factor 0) or is catching up.
MAX_STEPS_PER_BATCH = 1000
# A backlog deeper than this much wall time is dropped: the simulation then runs slower than
# the wall clock (stamps stay uniform) instead of bursting to catch up.
MAX_LAG = 1.0  # s
BEHIND_RATIO = 0.98  # an achieved step rate below this share of the target is reported
CATCH_UP_STEPS = 10  # a batch of more late steps than this is reported (on_catch_up)
PAUSED_POLL_PERIOD = 0.02  # s


@dataclass(frozen=True)
class TimingReport:
    """
    How the stepping kept its pace over one statistics window.

    Parameters
    ----------
    rate_hz : float
        Simulation steps per simulated second.
    real_time_factor : float
        Simulated seconds per wall second asked for; 0 runs flat out.
    achieved_rate : float
        Steps run per wall second over the window.
    slipped_steps : int
        Steps dropped from the backlog since the stepping started (not only in the window).
    paused : bool
        Whether the stepping is paused.
    behind : bool
        Whether the pace was missed in the window: steps were dropped, or fewer than
        BEHIND_RATIO of the target rate were run. Never true when paused or flat out.
    lateness_s : list of float
        For each paced step of the window, its wall time after its deadline (s). The report
        owns the list.

    """

    rate_hz: float
    real_time_factor: float
    achieved_rate: float
    slipped_steps: int
    paused: bool
    behind: bool
    lateness_s: list

    @property
    def target_rate(self):
        """Return the steps per wall second asked for, rate_hz x real_time_factor."""
        return self.rate_hz * self.real_time_factor

    @property
    def achieved_real_time_factor(self):
        """Return the simulated seconds run per wall second over the window."""
        return self.achieved_rate / self.rate_hz

    def lateness_percentiles_us(self):
        """
        Return the median, 99th percentile and maximum lateness of the window.

        Returns
        -------
        tuple of float or None
            (p50, p99, max) in microseconds, or None when no paced step ran in the window.

        """
        if not self.lateness_s:
            return None
        p50, p99 = np.percentile(self.lateness_s, [50, 99]) * 1e6
        return float(p50), float(p99), max(self.lateness_s) * 1e6


class Stepper:
    """
    Runs a step function on the deadlines of a rate, against an injectable monotonic clock.

    Deadline k is start + k / (rate_hz x real_time_factor), so lateness never accumulates:
    steps whose deadlines have passed are caught up in batches of at most MAX_STEPS_PER_BATCH,
    unless the backlog is more than MAX_LAG seconds of wall time deep; then all but the
    current step are dropped (counted in slipped_steps) and the loop goes on from the latest
    deadline. A real_time_factor of 0 runs batches of MAX_STEPS_PER_BATCH steps flat out.

    run_due holds the lock it is given while it steps, and releases it between batches; a
    caller sharing the stepper between threads holds the same lock around its other calls.

    Parameters
    ----------
    step : callable
        Called with no argument to run one step (integrate and publish).
    rate_hz : float
        Simulation steps per simulated second, > 0.
    real_time_factor : float
        Simulated seconds per wall second, >= 0; 0 runs flat out.
    now : callable, optional
        The monotonic clock, in seconds; time.monotonic by default.
    on_drop : callable, optional
        Called as on_drop(dropped_steps, backlog_s) when a backlog is dropped.
    lock : threading.Lock, optional
        Held by run_due around its batch (the step function's state is the caller's); a
        lock of its own by default.
    on_catch_up : callable, optional
        Called as on_catch_up(steps) after a paced batch of more than CATCH_UP_STEPS late
        steps. Both callbacks are called with the lock held.

    Raises
    ------
    ValueError
        If rate_hz is not > 0 and finite, or real_time_factor not >= 0 and finite.

    """

    def __init__(self, step, rate_hz, real_time_factor, now=time.monotonic, on_drop=None,
                 lock=None, on_catch_up=None):
        self._step = step
        self._now = now
        self._on_drop = on_drop
        self._lock = threading.Lock() if lock is None else lock
        self._on_catch_up = on_catch_up
        self.paused = False
        self.steps_done = 0
        self.slipped_steps = 0
        self.set_pacing(rate_hz, real_time_factor)

    @property
    def rate_hz(self):
        """Return the simulation steps per simulated second."""
        return self._rate_hz

    @property
    def real_time_factor(self):
        """Return the simulated seconds per wall second; 0 runs flat out."""
        return self._real_time_factor

    @property
    def paced(self):
        """Return whether steps wait for their deadlines (real_time_factor > 0)."""
        return self._paced

    @property
    def period(self):
        """Return the wall-clock seconds between deadlines; inf when running flat out."""
        return self._period

    def set_pacing(self, rate_hz, real_time_factor):
        """
        Take a new rate and real-time factor, and restart the deadlines from now.

        Parameters
        ----------
        rate_hz : float
            Simulation steps per simulated second, > 0.
        real_time_factor : float
            Simulated seconds per wall second, >= 0; 0 runs flat out.

        Raises
        ------
        ValueError
            If rate_hz is not > 0 and finite, or real_time_factor not >= 0 and finite.

        """
        if not 0.0 < rate_hz < math.inf:
            raise ValueError(f'rate must be > 0 Hz and finite, got {rate_hz!r}')
        if not 0.0 <= real_time_factor < math.inf:
            raise ValueError(f'real_time_factor must be >= 0 and finite, got {real_time_factor!r}')
        self._rate_hz = float(rate_hz)
        self._real_time_factor = float(real_time_factor)
        self._paced = self._real_time_factor > 0.0
        self._period = 1.0 / self._rate_hz / self._real_time_factor if self._paced else math.inf
        # A backlog of one step is never dropped: the current step always runs.
        # Rounded from the rate itself: MAX_LAG / period truncates 2999.9999 to 2999.
        self._backlog_limit = max(1, round(MAX_LAG * self._rate_hz * self._real_time_factor))
        self.restart()

    def restart(self):
        """Count deadlines from now (the time paused or before is not caught up), new window."""
        now = self._now()
        self._start = now
        self._deadlines_met = 0
        self._next_deadline = now + self._period
        self._window = (now, self.steps_done, self.slipped_steps)
        self._lateness = []

    def set_paused(self, paused):
        """
        Stop or resume stepping.

        Parameters
        ----------
        paused : bool
            True stops running steps; False resumes on a fresh grid of deadlines, so the
            paused time is not caught up.

        """
        if self.paused and not paused:
            self.restart()
        self.paused = bool(paused)

    def next_deadline(self):
        """
        Return the deadline of the next step not yet run.

        Returns
        -------
        float
            start + k x period for that step k, monotonic s; inf when running flat out.

        """
        return self._next_deadline

    def due(self, now):
        """
        Return how many deadlines have passed and are not yet run.

        Parameters
        ----------
        now : float
            The monotonic time, s.

        Returns
        -------
        int
            The count of deadlines k (start + k x period) at or before now, less
            those run; never negative; 0 when paused or running flat out.

        """
        if self.paused or not self._paced:
            return 0
        start, period = self._start, self._period
        passed = int((now - start) // period)
        # The quotient may round either way; settle on the deadlines themselves, so that a
        # caller woken exactly at a deadline finds that step due.
        if start + (passed + 1) * period <= now:
            passed += 1
        elif start + passed * period > now:
            passed -= 1
        return max(0, passed - self._deadlines_met)

    def run_due(self):
        """
        Run the steps due now, dropping a backlog deeper than MAX_LAG.

        The whole of a wake-up in one call: at 1 kHz each wake-up runs on a cold cache, where
        every further Python call costs microseconds.

        Returns
        -------
        ran : int
            How many steps ran (at most MAX_STEPS_PER_BATCH).
        wait : float
            Seconds until the next deadline (<= 0 when one has passed already), 0 when
            running flat out, PAUSED_POLL_PERIOD when paused.

        """
        lock = self._lock
        # Taken by hand rather than in a with statement, a third cheaper (0.2 against 0.3 us).
        lock.acquire()
        try:
            if self.paused:
                return 0, PAUSED_POLL_PERIOD
            step = self._step
            if not self._paced:
                ran = 0
                while ran < MAX_STEPS_PER_BATCH and not self.paused:
                    step()
                    ran += 1
                self.steps_done += ran
                return ran, (PAUSED_POLL_PERIOD if self.paused else 0.0)
            clock = self._now
            now = clock()
            deadline = self._next_deadline
            if now < deadline:
                return 0, deadline - now
            period = self._period
            if now < deadline + period:
                # One step due, the common case: run as the batch below runs it, in a third of
                # the bytecode.
                step()
                now = clock()
                self._lateness.append(now - deadline)
                self.steps_done += 1
                met = self._deadlines_met = self._deadlines_met + 1
                self._next_deadline = deadline = self._start + (met + 1) * period
                return 1, (PAUSED_POLL_PERIOD if self.paused else deadline - now)
            return self._run_batch(self.due(now))
        finally:
            lock.release()

    def _run_batch(self, due):
        # Called with due >= 1 (a deadline has passed), so the loop sets now.
        start, period, met = self._start, self._period, self._deadlines_met
        if due > self._backlog_limit:
            dropped = due - 1
            met += dropped
            self.slipped_steps += dropped
            if self._on_drop is not None:
                self._on_drop(dropped, dropped * period)
            due = 1
        elif due > MAX_STEPS_PER_BATCH:
            due = MAX_STEPS_PER_BATCH
        step, clock, record = self._step, self._now, self._lateness.append
        for k in range(met + 1, met + due + 1):
            step()
            now = clock()
            record(now - (start + k * period))
            if self.paused:
                # The step stopped the stepping (a motion that diverged): the rest of the
                # batch is not run, nor counted.
                due = k - met
                break
        met += due
        self._deadlines_met = met
        self.steps_done += due
        # Each deadline from the grid itself, not a running sum, so none drifts.
        self._next_deadline = deadline = start + (met + 1) * period
        if due > CATCH_UP_STEPS and self._on_catch_up is not None:
            self._on_catch_up(due)
        return due, (PAUSED_POLL_PERIOD if self.paused else deadline - now)

    def end_window(self):
        """
        Close the statistics window and open the next one.

        Cheap enough to call under the caller's lock: the percentiles are left to the report.

        Returns
        -------
        TimingReport
            The window since the previous call, or since the last restart.

        """
        now = self._now()
        since, steps_before, slipped_before = self._window
        self._window = (now, self.steps_done, self.slipped_steps)
        lateness, self._lateness = self._lateness, []
        achieved = (self.steps_done - steps_before) / (now - since) if now > since else 0.0
        target = self._rate_hz * self._real_time_factor
        behind = target > 0.0 and not self.paused and (
            self.slipped_steps > slipped_before or achieved < BEHIND_RATIO * target)
        return TimingReport(
            rate_hz=self._rate_hz, real_time_factor=self._real_time_factor,
            achieved_rate=achieved, slipped_steps=self.slipped_steps, paused=self.paused,
            behind=behind, lateness_s=lateness)
