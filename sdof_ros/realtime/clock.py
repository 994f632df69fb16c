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

"""Simulation time on a uniform grid, and drift-free pacing of it against a wall clock."""

from fractions import Fraction
import time

NANOSECONDS_PER_SECOND = 10 ** 9


class SimulationClock:
    """
    Time stamps t_k = t_0 + k / rate, in integer nanoseconds.

    The grid is computed from k, never by adding dt to a running sum, so the stamps stay
    uniform however long the node runs: each is the exact grid time rounded to the nanosecond.
    A change of rate starts a new grid at the current stamp.

    Parameters
    ----------
    start_ns : int
        The stamp of step 0, ns.
    rate_hz : float
        Steps per simulated second, > 0.

    Raises
    ------
    ValueError
        If rate_hz is not > 0.

    """

    def __init__(self, start_ns, rate_hz):
        self._origin_ns = int(start_ns)
        self.steps = 0
        self.set_rate(rate_hz)

    @property
    def rate_hz(self):
        """Return the grid rate in Hz."""
        return float(self._rate)

    @property
    def period(self):
        """Return the grid step in seconds."""
        return float(1 / self._rate)

    def set_rate(self, rate_hz):
        """
        Start a new grid at the current stamp with another rate.

        Parameters
        ----------
        rate_hz : float
            Steps per simulated second, > 0.

        Raises
        ------
        ValueError
            If rate_hz is not > 0.

        """
        rate = Fraction(rate_hz)
        if rate <= 0:
            raise ValueError(f'rate must be > 0 Hz, got {rate_hz!r}')
        if getattr(self, '_rate', None) is not None:
            self._origin_ns = self.stamp_ns()
            self.steps = 0
        self._rate = rate
        self._ns_numerator = NANOSECONDS_PER_SECOND * rate.denominator
        self._ns_denominator = rate.numerator

    def stamp_ns(self, steps=None):
        """
        Return the stamp of a step.

        Parameters
        ----------
        steps : int, optional
            The step k on the current grid; the current step by default.

        Returns
        -------
        int
            t_0 + k / rate, rounded half up to the nanosecond.

        """
        k = self.steps if steps is None else steps
        # Round half up in integers: exact for any k, unlike float arithmetic past 2**53 ns.
        offset = (2 * k * self._ns_numerator + self._ns_denominator) // (2 * self._ns_denominator)
        return self._origin_ns + offset

    def advance(self):
        """
        Move to the next step.

        Returns
        -------
        int
            Its stamp, ns.

        """
        self.steps += 1
        return self.stamp_ns()


class Pacer:
    """
    Deadlines for a periodic loop, against a monotonic clock, without drift.

    Deadline k is start + k * period, so a late step does not push the later ones back: the
    caller runs every step whose deadline has passed (catching up), then waits for the next.

    Parameters
    ----------
    period : float
        Wall-clock seconds between deadlines, > 0.
    now : callable, optional
        The monotonic clock, in seconds; time.monotonic by default.

    Raises
    ------
    ValueError
        If period is not > 0.

    """

    def __init__(self, period, now=time.monotonic):
        self._now = now
        self.restart(period)

    @property
    def period(self):
        """Return the wall-clock period between deadlines, in seconds."""
        return self._period

    def restart(self, period):
        """
        Start counting deadlines from now with a (new) period.

        Parameters
        ----------
        period : float
            Wall-clock seconds between deadlines, > 0.

        Raises
        ------
        ValueError
            If period is not > 0.

        """
        if not period > 0.0:
            raise ValueError(f'period must be > 0 s, got {period!r}')
        self._period = period
        self._start = self._now()
        self.deadlines_met = 0

    def due(self):
        """
        Return how many deadlines have passed and are not yet run.

        Returns
        -------
        int
            The count of deadlines k (as deadline() computes them) at or before now, less
            those marked done; never negative.

        """
        now = self._now()
        start, period = self._start, self._period
        passed = int((now - start) // period)
        # The quotient may round either way; settle on the deadlines themselves, so that a
        # caller woken exactly at next_deadline() finds that step due.
        if start + (passed + 1) * period <= now:
            passed += 1
        elif start + passed * period > now:
            passed -= 1
        return max(0, passed - self.deadlines_met)

    def mark_done(self, count=1):
        """
        Record that due steps have been run.

        Parameters
        ----------
        count : int, optional
            How many; one by default.

        """
        self.deadlines_met += count

    def deadline(self, ahead=1):
        """
        Return the deadline of a step not yet run.

        Parameters
        ----------
        ahead : int, optional
            Which: 1 (the default) is the step after the last one run.

        Returns
        -------
        float
            Its monotonic time, s.

        """
        return self._start + (self.deadlines_met + ahead) * self._period

    def next_deadline(self):
        """
        Return the deadline of the next step not yet run.

        Returns
        -------
        float
            Its monotonic time, s.

        """
        return self._start + (self.deadlines_met + 1) * self._period
