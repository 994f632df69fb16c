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
import time

import numpy as np

from sdof_ros.realtime.clock import Pacer

# The caller's lock is released between batches, so parameters and services are served even
# when the loop runs flat out (real_time_factor 0) or is catching up.
MAX_STEPS_PER_BATCH = 1000
# A backlog deeper than this much wall time is dropped: the simulation then runs slower than
# the wall clock (stamps stay uniform) instead of bursting to catch up.
MAX_LAG = 1.0  # s
BEHIND_RATIO = 0.98  # an achieved step rate below this share of the target is reported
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

    The object is not thread-safe: a caller sharing it between threads holds its own lock
    around every call, and releases it while it waits.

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

    Raises
    ------
    ValueError
        If rate_hz is not > 0.

    """

    def __init__(self, step, rate_hz, real_time_factor, now=time.monotonic, on_drop=None):
        self._step = step
        self._now = now
        self._on_drop = on_drop
        self._pacer = None  # made at the first paced restart: flat out has no deadlines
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
            If rate_hz is not > 0 or real_time_factor is < 0.

        """
        if not rate_hz > 0.0:
            raise ValueError(f'rate must be > 0 Hz, got {rate_hz!r}')
        if not real_time_factor >= 0.0:
            raise ValueError(f'real_time_factor must be >= 0, got {real_time_factor!r}')
        self._rate_hz = float(rate_hz)
        self._real_time_factor = float(real_time_factor)
        self._paced = self._real_time_factor > 0.0
        self.restart()

    def restart(self):
        """Count deadlines from now (the time paused or before is not caught up), new window."""
        if self._paced:
            period = 1.0 / self._rate_hz / self._real_time_factor
            if self._pacer is None:
                self._pacer = Pacer(period, now=self._now)
            else:
                self._pacer.restart(period)
            # A backlog of one step is never dropped: the current step always runs.
            # Rounded from the rate itself: MAX_LAG / period truncates 2999.9999 to 2999.
            self._backlog_limit = max(1, round(MAX_LAG * self._rate_hz * self._real_time_factor))
        self._window = (self._now(), self.steps_done, self.slipped_steps)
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

    def run_due(self):
        """
        Run the steps due now, dropping a backlog deeper than MAX_LAG.

        Returns
        -------
        int
            How many steps ran (at most MAX_STEPS_PER_BATCH).

        """
        if self.paused:
            return 0
        step = self._step
        if not self._paced:
            ran = 0
            while ran < MAX_STEPS_PER_BATCH and not self.paused:
                step()
                ran += 1
            self.steps_done += ran
            return ran
        pacer = self._pacer
        due = pacer.due()
        if due > self._backlog_limit:
            dropped = due - 1
            pacer.mark_done(dropped)
            self.slipped_steps += dropped
            if self._on_drop is not None:
                self._on_drop(dropped, dropped * pacer.period)
            due = 1
        elif due > MAX_STEPS_PER_BATCH:
            due = MAX_STEPS_PER_BATCH
        # Bound once per batch: the loop below is the per-step cost of the node.
        now, deadline, record = self._now, pacer.deadline, self._lateness.append
        for ahead in range(1, due + 1):
            step()
            record(now() - deadline(ahead))
            if self.paused:
                # The step stopped the stepping (a motion that diverged): the rest of the
                # batch is not run, nor counted.
                due = ahead
                break
        pacer.mark_done(due)
        self.steps_done += due
        return due

    def wait_time(self):
        """
        Return how long to wait before calling run_due again.

        Returns
        -------
        float
            Seconds until the next deadline (<= 0 when one has passed already), 0 when
            running flat out, PAUSED_POLL_PERIOD when paused.

        """
        if self.paused:
            return PAUSED_POLL_PERIOD
        if not self._paced:
            return 0.0
        return self._pacer.next_deadline() - self._now()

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
