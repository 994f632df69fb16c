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
        """Start a new grid at the current stamp with another rate."""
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
        """Return the stamp of step k (default: the current step), in ns."""
        k = self.steps if steps is None else steps
        # Round half up in integers: exact for any k, unlike float arithmetic past 2**53 ns.
        offset = (2 * k * self._ns_numerator + self._ns_denominator) // (2 * self._ns_denominator)
        return self._origin_ns + offset

    def advance(self):
        """Move to the next step and return its stamp in ns."""
        self.steps += 1
        return self.stamp_ns()


class Pacer:
    """
    Deadlines for a periodic loop, against a monotonic clock, without drift.

    Deadline k is start + k * period, so a late step does not push the later ones back: the
    caller runs every step whose deadline has passed (catching up), then waits for the next.
    """

    def __init__(self, period, now=time.monotonic):
        self._now = now
        self.restart(period)

    @property
    def period(self):
        """Return the wall-clock period between deadlines, in seconds."""
        return self._period

    def restart(self, period):
        """Start counting deadlines from now with a (new) period in seconds."""
        if not period > 0.0:
            raise ValueError(f'period must be > 0 s, got {period!r}')
        self._period = period
        self._start = self._now()
        self.deadlines_met = 0

    def due(self):
        """Return how many deadlines have passed and are not yet run."""
        elapsed = self._now() - self._start
        return max(0, int(elapsed // self._period) - self.deadlines_met)

    def mark_done(self, count=1):
        """Record that count due steps have been run."""
        self.deadlines_met += count

    def deadline(self, ahead=1):
        """Return the monotonic time of the step `ahead` steps after the last one run."""
        return self._start + (self.deadlines_met + ahead) * self._period

    def next_deadline(self):
        """Return the monotonic time of the next step not yet run."""
        return self._start + (self.deadlines_met + 1) * self._period
