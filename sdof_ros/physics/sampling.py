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
Whether a step rate resolves the motion: samples per period of the fastest frequency.

The fastest frequency is the damped frequency of complex poles (for real poles the fastest
|s|), or the excitation's highest harmonic if that is faster. Below two samples per period the
published signal aliases (Nyquist); below about twenty a plot of it no longer looks smooth.
"""

from dataclasses import dataclass
import math
from typing import Optional

__all__ = ['ALIASING_SAMPLES_PER_PERIOD', 'COARSE_SAMPLES_PER_PERIOD', 'Sampling',
           'fastest_frequency', 'sampling']

COARSE_SAMPLES_PER_PERIOD = 20.0
ALIASING_SAMPLES_PER_PERIOD = 2.0


@dataclass(frozen=True)
class Sampling:
    """
    How finely a rate samples the fastest frequency; None without a frequency.

    Parameters
    ----------
    fastest_frequency : float or None
        rad/s.
    samples_per_period : float or None
        rate over fastest_frequency / (2 pi).
    nyquist_ratio : float or None
        The fastest frequency over the Nyquist frequency rate / 2: above 1 it aliases.

    """

    fastest_frequency: Optional[float]
    samples_per_period: Optional[float]
    nyquist_ratio: Optional[float]

    @property
    def aliasing(self):
        """Return True below ALIASING_SAMPLES_PER_PERIOD samples per period."""
        return (self.samples_per_period is not None
                and self.samples_per_period < ALIASING_SAMPLES_PER_PERIOD)

    @property
    def coarse(self):
        """Return True below COARSE_SAMPLES_PER_PERIOD samples per period."""
        return (self.samples_per_period is not None
                and self.samples_per_period < COARSE_SAMPLES_PER_PERIOD)


def _excitation_frequency(excitation):
    """Return the excitation's highest angular frequency (rad/s), or None."""
    if excitation is None:
        return None
    omega = 2.0 * math.pi * excitation.frequency
    if excitation.kind in ('harmonic', 'base', 'unbalance'):
        return omega if omega > 0.0 else None
    if excitation.kind == 'periodic':
        harmonics = [n for n, _, _ in excitation.fourier_terms()]
        return max(harmonics) * omega if harmonics and omega > 0.0 else None
    if excitation.kind == 'sweep':
        return 2.0 * math.pi * max(excitation.sweep_start, excitation.sweep_stop)
    return None


def fastest_frequency(characteristics, excitation=None):
    """
    Return the fastest angular frequency (rad/s) of the motion, or None if it has none.

    Parameters
    ----------
    characteristics : Characteristics
        From characterize().
    excitation : Excitation, optional
        The built-in excitation, whose highest harmonic counts too.

    Returns
    -------
    float or None

    """
    candidates = [_excitation_frequency(excitation)]
    if characteristics.damped_frequency is not None:
        candidates.append(characteristics.damped_frequency)
    else:
        candidates.append(max(abs(pole) for pole in characteristics.poles))
    candidates = [value for value in candidates if value]
    return max(candidates) if candidates else None


def sampling(characteristics, rate_hz, excitation=None):
    """
    Return how finely rate_hz samples the motion of a system under its excitation.

    Parameters
    ----------
    characteristics : Characteristics
        From characterize().
    rate_hz : float
        Steps (and samples) per second, > 0.
    excitation : Excitation, optional
        The built-in excitation.

    Returns
    -------
    Sampling

    Examples
    --------
    >>> from sdof_ros.physics.characteristics import characterize
    >>> from sdof_ros.physics.system import SdofSystem
    >>> adequacy = sampling(characterize(SdofSystem(1.0, (2 * math.pi) ** 2, 0.0)), 100.0)
    >>> round(adequacy.samples_per_period, 9), round(adequacy.nyquist_ratio, 9)
    (100.0, 0.02)

    """
    fastest = fastest_frequency(characteristics, excitation)
    if fastest is None:
        return Sampling(None, None, None)
    return Sampling(fastest, 2.0 * math.pi * rate_hz / fastest, fastest / (math.pi * rate_hz))
