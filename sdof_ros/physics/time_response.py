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

"""
Time-domain measures of the free motion: time constants, settling, bandwidth, growth.

All follow from the poles s of m s^2 + c s + k: a stable motion decays as exp(Re(s) t), an
unstable one grows as exp(Re(s) t).
"""

from dataclasses import dataclass
import math
from typing import Optional

from sdof_ros.physics.characteristics import ASYMPTOTICALLY_STABLE
from sdof_ros.physics.characteristics import OVERDAMPED

__all__ = ['SETTLING_FRACTION', 'TimeResponse', 'time_response']

# The settling time is when the envelope of the slowest pole has fallen to this fraction.
SETTLING_FRACTION = 0.02
# Above this damping ratio the half-power points of |H(i omega)| no longer both exist.
_HALF_POWER_LIMIT = math.sqrt(2.0 - math.sqrt(2.0)) / 2.0


@dataclass(frozen=True)
class TimeResponse:
    """
    Time-domain measures; None where they do not exist for the system.

    Parameters
    ----------
    time_constant : float or None
        s, 1 / (zeta omega_n) for an under- or critically damped system: the time the
        envelope takes to fall by e. For an overdamped one, the slower real pole's 1/|s|.
    time_constant_fast : float or None
        s, the faster real pole's 1/|s|, for an overdamped system only.
    settling_time : float or None
        s, ln(1 / SETTLING_FRACTION) time constants: when the slowest envelope is down to 2 %
        (about 4 / (zeta omega_n), the textbook rule).
    half_power_bandwidth : float or None
        rad/s, the width of |H(i omega)| between its half-power points, which both exist for
        0 < zeta < 0.3827; about 2 zeta omega_n for light damping.
    growth_rate : float or None
        1/s, the largest Re(s) of an unstable system (> 0).
    doubling_time : float or None
        s, ln 2 / growth_rate.

    """

    time_constant: Optional[float] = None
    time_constant_fast: Optional[float] = None
    settling_time: Optional[float] = None
    half_power_bandwidth: Optional[float] = None
    growth_rate: Optional[float] = None
    doubling_time: Optional[float] = None


def _half_power_bandwidth(natural_frequency, zeta):
    # The half-power points solve (1 - r^2)^2 + (2 zeta r)^2 = 8 zeta^2 (1 - zeta^2):
    # r^2 = 1 - 2 zeta^2 -+ 2 zeta sqrt(1 - zeta^2).
    root = 2.0 * zeta * math.sqrt(1.0 - zeta * zeta)
    low, high = 1.0 - 2.0 * zeta * zeta - root, 1.0 - 2.0 * zeta * zeta + root
    return natural_frequency * (math.sqrt(high) - math.sqrt(low))


def time_response(characteristics):
    """
    Return the time-domain measures of a characterised system.

    Parameters
    ----------
    characteristics : Characteristics
        From characterize().

    Returns
    -------
    TimeResponse
        Decay measures for an asymptotically stable system, growth measures for one with a
        pole in the right half-plane, None elsewhere.

    Examples
    --------
    >>> from sdof_ros.physics.characteristics import characterize
    >>> from sdof_ros.physics.system import SdofSystem
    >>> measures = time_response(characterize(SdofSystem(1.0, 100.0, 2.0)))
    >>> round(measures.time_constant, 12), round(measures.settling_time, 6)
    (1.0, 3.912023)

    """
    ch = characteristics
    growth = max(pole.real for pole in ch.poles)
    if growth > 0.0:
        return TimeResponse(growth_rate=growth, doubling_time=math.log(2.0) / growth)
    if ch.stability != ASYMPTOTICALLY_STABLE:
        return TimeResponse()
    decay_rates = sorted(-pole.real for pole in ch.poles)
    if not decay_rates[0] > 0.0:
        return TimeResponse()   # the slow pole underflowed to zero
    time_constant = 1.0 / decay_rates[0]
    fast = 1.0 / decay_rates[1] if ch.regime == OVERDAMPED else None
    zeta = ch.damping_ratio
    bandwidth = None
    if zeta is not None and 0.0 < zeta < _HALF_POWER_LIMIT:
        bandwidth = _half_power_bandwidth(ch.natural_frequency, zeta)
    return TimeResponse(
        time_constant=time_constant, time_constant_fast=fast,
        settling_time=math.log(1.0 / SETTLING_FRACTION) * time_constant,
        half_power_bandwidth=bandwidth)
