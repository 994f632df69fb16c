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


def force_rejection(value, limit):
    """Return why a force or impulse message must be dropped, or None to accept it."""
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
    """

    def __init__(self, timeout):
        self.timeout = timeout
        self._value = 0.0
        self._received = None

    def receive(self, value, now):
        """Hold a new force (N or N*m) received at monotonic time now (s)."""
        self._value = float(value)
        self._received = now

    def value(self, now):
        """Return the force in effect at monotonic time now."""
        if self._received is None:
            return 0.0
        if self.timeout > 0.0 and now - self._received > self.timeout:
            return 0.0
        return self._value
