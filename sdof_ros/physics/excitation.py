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
Built-in excitation: constant, harmonic, periodic (Fourier series) and impulse forces.

Every continuous excitation here is a constant plus a Fourier series in
theta = 2 pi frequency (t - start_time) + phase, switched on at start_time:

    f(t) = offset + sum_n (a_n cos(n theta) + b_n sin(n theta))   for t >= start_time, else 0

which is the output of a linear exosystem (one rotation per harmonic), so the integrator can
advance it exactly with the plant. Impulses are velocity jumps at start_time + j * period.
"""

from dataclasses import dataclass
import math
from typing import Tuple

__all__ = ['EXCITATION_TYPES', 'Excitation', 'NO_EXCITATION', 'WAVEFORMS']

EXCITATION_TYPES = ('none', 'constant', 'harmonic', 'periodic', 'impulse')
WAVEFORMS = ('square', 'triangle', 'sawtooth')


@dataclass(frozen=True)
class Excitation:
    """
    A built-in excitation; forces in N (N*m for an angular coordinate), times in s.

    Before start_time the force is zero; from start_time on, with
    theta = 2 pi frequency (t - start_time) + phase, it is, by kind:

    - 'none': zero.
    - 'constant': amplitude + offset.
    - 'harmonic': offset + amplitude sin(theta).
    - 'periodic': offset + the waveform of the given amplitude, with `harmonics` Fourier
      terms, or the explicit fourier_cosine / fourier_sine coefficients a_1.., b_1.. (N)
      when any is non-zero.
    - 'impulse': offset, plus `impulse` N*s at start_time, every `period` s if > 0.

    Parameters
    ----------
    kind : str
        One of EXCITATION_TYPES.
    amplitude : float
        N (N*m); the peak of a harmonic or periodic waveform.
    frequency : float
        Fundamental in Hz; > 0 for 'harmonic' and 'periodic'.
    phase : float
        rad, added to theta.
    offset : float
        Constant force in N (N*m) added from start_time on.
    start_time : float
        s; the excitation is zero before it.
    waveform : str
        One of WAVEFORMS, for 'periodic'.
    harmonics : int
        How many non-zero Fourier terms of the waveform to keep.
    fourier_cosine, fourier_sine : tuple of float
        Explicit a_n and b_n in N (N*m), n = 1, 2, ...; they replace the waveform when any
        is non-zero.
    impulse : float
        N*s (N*m*s) per kick, for 'impulse'.
    period : float
        s between kicks; 0 kicks once, at start_time.

    Raises
    ------
    ValueError
        If kind or waveform is unknown, or a 'harmonic' or 'periodic' excitation has no
        positive frequency.

    Examples
    --------
    >>> square = Excitation('periodic', amplitude=1.0, frequency=2.0, harmonics=2)
    >>> [(n, round(b, 4)) for n, _, b in square.fourier_terms()]
    [(1, 1.2732), (3, 0.4244)]
    >>> round(square.force(0.125), 4)
    0.8488

    """

    kind: str = 'none'
    amplitude: float = 0.0
    frequency: float = 0.0
    phase: float = 0.0
    offset: float = 0.0
    start_time: float = 0.0
    waveform: str = 'square'
    harmonics: int = 1
    fourier_cosine: Tuple[float, ...] = ()
    fourier_sine: Tuple[float, ...] = ()
    impulse: float = 0.0
    period: float = 0.0

    def __post_init__(self):
        if self.kind not in EXCITATION_TYPES:
            raise ValueError(f'excitation type must be one of {", ".join(EXCITATION_TYPES)}, '
                             f'got {self.kind!r}')
        if self.waveform not in WAVEFORMS:
            raise ValueError(f'waveform must be one of {", ".join(WAVEFORMS)}, '
                             f'got {self.waveform!r}')
        if self.kind in ('harmonic', 'periodic') and not self.frequency > 0.0:
            raise ValueError(f'a {self.kind} excitation needs a frequency > 0 Hz, '
                             f'got {self.frequency!r}')

    @property
    def constant(self):
        """Return the constant part of the force from start_time on, in N (N*m)."""
        if self.kind == 'none':
            return 0.0
        if self.kind == 'constant':
            return self.amplitude + self.offset
        return self.offset

    @property
    def angular_frequency(self):
        """Return the fundamental, 2 pi frequency, in rad/s."""
        return 2.0 * math.pi * self.frequency

    def fourier_terms(self):
        """
        Return the Fourier series of the continuous part of the force.

        Returns
        -------
        list of (int, float, float)
            (n, a_n, b_n) per harmonic n with a non-zero coefficient: the cosine and sine
            coefficients in N (N*m) of cos(n theta) and sin(n theta). Empty for the kinds
            without a series.

        """
        if self.kind == 'harmonic':
            return [(1, 0.0, self.amplitude)]
        if self.kind != 'periodic':
            return []
        if any(self.fourier_cosine) or any(self.fourier_sine):
            count = max(len(self.fourier_cosine), len(self.fourier_sine))
            cosine = list(self.fourier_cosine) + [0.0] * (count - len(self.fourier_cosine))
            sine = list(self.fourier_sine) + [0.0] * (count - len(self.fourier_sine))
            return [(n + 1, a, b) for n, (a, b) in enumerate(zip(cosine, sine)) if a or b]
        return _waveform_terms(self.waveform, self.amplitude, self.harmonics)

    def force(self, t):
        """
        Return the continuous force at a time, by its closed form (impulses excluded).

        Parameters
        ----------
        t : float
            Time in s, on the excitation's clock.

        Returns
        -------
        float
            The force in N (N*m); zero before start_time.

        """
        if self.kind == 'none' or t < self.start_time:
            return 0.0
        theta = self.angular_frequency * (t - self.start_time) + self.phase
        return self.constant + sum(a * math.cos(n * theta) + b * math.sin(n * theta)
                                   for n, a, b in self.fourier_terms())

    def next_event_after(self, t):
        """
        Return the first instant after a time where the excitation switches on or kicks.

        Parameters
        ----------
        t : float
            Time in s.

        Returns
        -------
        float
            The instant in s, strictly after t; inf if nothing happens any more.

        """
        if self.kind == 'none':
            return math.inf
        if t < self.start_time:
            return self.start_time
        if self.kind != 'impulse' or self.impulse == 0.0 or self.period <= 0.0:
            return math.inf
        j = math.floor((t - self.start_time) / self.period) + 1
        instant = self.start_time + j * self.period
        while instant <= t:  # rounding in the division
            j += 1
            instant = self.start_time + j * self.period
        return instant

    def impulse_times(self, after, up_to):
        """
        Return the impulse instants in a half-open interval of time.

        Parameters
        ----------
        after, up_to : float
            The interval (after, up_to], in s.

        Returns
        -------
        list of float
            The instants t in s with after < t <= up_to, in increasing order.

        """
        if self.kind != 'impulse' or self.impulse == 0.0 or up_to < self.start_time:
            return []
        if self.period <= 0.0:
            return [self.start_time] if after < self.start_time <= up_to else []
        first = max(0, math.floor((after - self.start_time) / self.period))
        times = []
        j = first
        while True:
            t = self.start_time + j * self.period
            if t > up_to:
                return times
            if t > after:
                times.append(t)
            j += 1


def _waveform_terms(waveform, amplitude, harmonics):
    """Return the first `harmonics` non-zero Fourier terms of a waveform of peak amplitude."""
    terms = []
    n = 1
    while len(terms) < harmonics:
        if waveform == 'square':      # (4A/pi) sum over odd n of sin(n theta)/n
            if n % 2:
                terms.append((n, 0.0, 4.0 * amplitude / (math.pi * n)))
        elif waveform == 'triangle':  # (8A/pi^2) sum over odd n of (-1)^((n-1)/2) sin/n^2
            if n % 2:
                sign = -1.0 if (n // 2) % 2 else 1.0
                terms.append((n, 0.0, sign * 8.0 * amplitude / (math.pi * n) ** 2))
        else:                          # sawtooth: (2A/pi) sum of (-1)^(n+1) sin(n theta)/n
            sign = 1.0 if n % 2 else -1.0
            terms.append((n, 0.0, sign * 2.0 * amplitude / (math.pi * n)))
        n += 1
    return terms


NO_EXCITATION = Excitation()
