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

"""External force from other nodes: zero-order hold with a timeout, and message screening."""

import math
import time


def force_rejection(value, limit):
    """
    Return why a force or impulse message must be dropped, or None to accept it.

    Parameters
    ----------
    value : float
        The force (N or N*m) or impulse (N*s or N*m*s) received.
    limit : float
        The largest magnitude accepted, force_limit.

    Returns
    -------
    str or None
        The reason, for a log line, or None when the value is finite and within the limit.

    """
    if not math.isfinite(value):
        return f'not finite ({value!r})'
    if abs(value) > limit:
        return f'|{value!r}| exceeds force_limit {limit!r}'
    return None


class HeldForce:
    """
    The last force received, held until a newer one or until it is older than a timeout.

    The timeout returns the force to zero when its publisher stops, so a controller that dies
    does not leave its last command on the plant. A timeout of 0 holds for ever.

    Parameters
    ----------
    timeout : float
        Seconds a force is held after it is received; 0 holds it for ever.

    """

    def __init__(self, timeout):
        self.timeout = timeout
        self._value = 0.0
        self._received = None

    def receive(self, value, now):
        """
        Hold a new force.

        Parameters
        ----------
        value : float
            The force, N or N*m.
        now : float
            The monotonic time it was received, s.

        """
        self._value = float(value)
        self._received = now

    def value(self, now):
        """
        Return the force in effect at a time.

        Parameters
        ----------
        now : float
            Monotonic time, s.

        Returns
        -------
        float
            The last force received, or 0.0 when none was or it timed out.

        """
        if self._received is None:
            return 0.0
        if self.timeout > 0.0 and now - self._received > self.timeout:
            return 0.0
        return self._value


class ExternalForce(HeldForce):
    """
    What other nodes push on the plant: the held force and the impulses not yet applied.

    Every message is screened first (force_rejection); one that is dropped changes nothing.
    Not thread-safe: a caller sharing it between threads holds its own lock around each call.

    Parameters
    ----------
    force_limit : float
        The largest force or impulse magnitude accepted.
    timeout : float
        Seconds a force is held after it is received; 0 holds it for ever.
    now : callable, optional
        The monotonic clock, in seconds; time.monotonic by default.

    """

    def __init__(self, force_limit, timeout, now=time.monotonic):
        super().__init__(timeout)
        self.force_limit = force_limit
        self.pending_impulse = 0.0  # N*s or N*m*s received since the last step boundary
        self._now = now

    def receive_force(self, value):
        """
        Hold a force received now, unless it is screened out.

        Parameters
        ----------
        value : float
            The force, N or N*m.

        Returns
        -------
        str or None
            Why the message was dropped, or None when the force is held.

        """
        reason = force_rejection(value, self.force_limit)
        if reason is None:
            self.receive(value, self._now())
        return reason

    def receive_impulse(self, value):
        """
        Add an impulse to those pending, unless it is screened out.

        Parameters
        ----------
        value : float
            The impulse, N*s or N*m*s.

        Returns
        -------
        str or None
            Why the message was dropped, or None when the impulse is pending.

        """
        reason = force_rejection(value, self.force_limit)
        if reason is not None:
            return reason
        total = self.pending_impulse + value
        # Each within the limit, those of one step could still sum past it (and past the
        # largest double).
        if not abs(total) <= self.force_limit:
            return (f'the impulses of this step would sum to {total:g}, beyond force_limit '
                    f'{self.force_limit:g}')
        self.pending_impulse = total
        return None

    def take_impulse(self):
        """
        Return the impulses pending, and clear them.

        Returns
        -------
        float
            Their sum, N*s or N*m*s.

        """
        impulse, self.pending_impulse = self.pending_impulse, 0.0
        return impulse

    def force_now(self):
        """
        Return the force in effect now.

        Returns
        -------
        float
            The held force, or 0.0 when none was received or it timed out.

        """
        # This runs once per step: a plant with no force sent to it does not read the clock.
        if self._received is None:
            return 0.0
        return self.value(self._now())
