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

"""Simulation time on a uniform grid, in integer nanoseconds."""

from fractions import Fraction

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
        # A whole number of ns a step (1 kHz, 10 kHz...) needs no rounding; else None.
        whole, remainder = divmod(self._ns_numerator, self._ns_denominator)
        self._period_ns = None if remainder else whole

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
        if self._period_ns is not None:
            return self._origin_ns + k * self._period_ns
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
        k = self.steps = self.steps + 1
        if self._period_ns is not None:
            # As stamp_ns(k) gives it, without the call: this runs at every step.
            return self._origin_ns + k * self._period_ns
        return self.stamp_ns(k)
