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
Built-in excitations: constant, harmonic, periodic, impulse, table, base, unbalance, sweep.

Every continuous excitation here is, between its events, the output of a linear exosystem,
so the integrator can advance it exactly with the plant:

- a constant plus a Fourier series in theta = 2 pi frequency (t - start_time) + phase
  (constant, harmonic, periodic, base, unbalance; one rotation per harmonic),
- a straight line between the samples of a table (table; a value and a slope),
- a sine whose rate is constant within each dwell of a sweep (sweep).

Everything is switched on at start_time and zero before. The events, at which the step is
split, are start_time, the impulses (velocity jumps at start_time + j * period), the samples
of a table and the switches of a sweep; :meth:`Excitation.next_event_after` announces them.
At an event the force is the one that acts after it (right-continuous), except at the last
sample of a table that does not repeat, where it is still that sample's value.
"""

from dataclasses import dataclass
import math
import numbers
from typing import Optional
from typing import Tuple

import numpy as np

from sdof_ros.physics.force_table import ForceTable

__all__ = ['EXCITATION_TYPES', 'Excitation', 'NO_EXCITATION', 'WAVEFORMS']

EXCITATION_TYPES = ('none', 'constant', 'harmonic', 'periodic', 'impulse', 'table', 'base',
                    'unbalance', 'sweep')
WAVEFORMS = ('square', 'triangle', 'sawtooth')
_HARMONIC_KINDS = ('harmonic', 'periodic', 'base', 'unbalance')
# Floor-and-correct searches move at most this far from their first guess: further means the
# times are beyond what a double resolves (t / period > 2^52), where no answer is exact.
_MAX_CORRECTIONS = 4
# A sweep keeps its frequencies in memory; beyond this many it is a mistake, not a sweep.
_MAX_SWEEP_STEPS = 1_000_000


@dataclass(frozen=True)
class Excitation:
    """
    A built-in excitation; forces in N (N*m for an angular coordinate), times in s.

    Before start_time the force is zero; from start_time on, with
    theta = 2 pi frequency (t - start_time) + phase, it is offset plus, by kind:

    - 'none': zero (and no offset).
    - 'constant': amplitude.
    - 'harmonic': amplitude sin(theta).
    - 'periodic': the waveform of the given amplitude, with `harmonics` Fourier terms, or the
      explicit fourier_cosine / fourier_sine coefficients a_1.., b_1.. (N) when any is
      non-zero.
    - 'impulse': nothing continuous; `impulse` N*s at start_time, every `period` s if > 0.
    - 'table': amplitude * table(t - start_time): the table's times count from start_time;
      linear between samples (first-order hold); zero before the first sample and after the
      last. With repeat, the samples t_0..t_N repeat with period T = t_N - t_0 from t_0 on:
      f(t_0 + j T + s) = f(t_0 + s) for j >= 0 and 0 <= s < T (at the seam the first
      sample's value holds; f_N only shapes the last segment).
    - 'base': the support moves as y = amplitude sin(theta) (m or rad) from start_time on, and
      the mass feels c dy/dt + k y = c Y w cos(theta) + k Y sin(theta), w = 2 pi frequency:
      a harmonic whose coefficients depend on the system's k and c, so its force needs the
      system. q stays the absolute coordinate. (A phase with sin(phase) != 0 makes the
      support start away from 0; no impulse is added for that jump.)
    - 'unbalance': unbalance_mass eccentricity w^2 sin(theta), the rotating-unbalance force;
      amplitude is not used.
    - 'sweep': amplitude sin(theta_j) at the dwell j = 0 .. sweep_steps - 1, which lasts from
      t_j = start_time + j sweep_dwell to t_j+1; theta_j = 2 pi f_j (t - t_j) + phase, the
      f_j being numpy.geomspace(sweep_start, sweep_stop, sweep_steps) Hz (down if start >
      stop). Each dwell is thus a clean sine starting at the same phase; the phase is not
      continuous across a switch. After the last dwell the sine ends (the offset stays), so
      a free decay follows. frequency is not used.

    Parameters
    ----------
    kind : str
        One of EXCITATION_TYPES.
    amplitude : float
        N (N*m); the peak of a harmonic, periodic or sweep sine, the factor on a table, or for
        'base' the support's amplitude Y in m (rad).
    frequency : float
        Fundamental in Hz; > 0 for 'harmonic', 'periodic', 'base' and 'unbalance'.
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
    table : ForceTable or None
        The samples of a 'table' excitation.
    repeat : bool
        Repeat the table with its own length t_N - t_0 as period.
    unbalance_mass : float
        m_u in kg, >= 0, for 'unbalance'.
    eccentricity : float
        e in m, >= 0, for 'unbalance'.
    sweep_start, sweep_stop : float
        First and last frequency of a sweep in Hz, > 0.
    sweep_steps : int
        How many frequencies a sweep dwells at, >= 1.
    sweep_dwell : float
        s spent at each frequency of a sweep, > 0.

    Raises
    ------
    ValueError
        If kind or waveform is unknown, a number is not finite, or the combination cannot
        run: a 'harmonic', 'periodic', 'base' or 'unbalance' excitation without a positive
        frequency, a 'table' without a table, a negative unbalance mass or eccentricity, a
        sweep with a frequency <= 0, fewer than 1 or more than a million steps or a dwell <= 0,
        or a force, slope or instant that overflows.

    Examples
    --------
    >>> square = Excitation('periodic', amplitude=1.0, frequency=2.0, harmonics=2)
    >>> [(n, round(b, 4)) for n, _, b in square.fourier_terms()]
    [(1, 1.2732), (3, 0.4244)]
    >>> round(square.force(0.125), 4)
    0.8488
    >>> sweep = Excitation('sweep', amplitude=1.0, sweep_start=1.0, sweep_stop=100.0,
    ...                    sweep_steps=3, sweep_dwell=2.0)
    >>> sweep.sweep_frequencies(), sweep.next_event_after(2.5)
    ((1.0, 10.0, 100.0), 4.0)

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
    table: Optional[ForceTable] = None
    repeat: bool = False
    unbalance_mass: float = 0.0
    eccentricity: float = 0.0
    sweep_start: float = 1.0
    sweep_stop: float = 10.0
    sweep_steps: int = 10
    sweep_dwell: float = 10.0

    def __post_init__(self):
        if self.kind not in EXCITATION_TYPES:
            raise ValueError(f'excitation type must be one of {", ".join(EXCITATION_TYPES)}, '
                             f'got {self.kind!r}')
        if self.waveform not in WAVEFORMS:
            raise ValueError(f'waveform must be one of {", ".join(WAVEFORMS)}, '
                             f'got {self.waveform!r}')
        for name in ('amplitude', 'frequency', 'phase', 'offset', 'start_time', 'impulse',
                     'period', 'unbalance_mass', 'eccentricity', 'sweep_start', 'sweep_stop',
                     'sweep_dwell'):
            value = getattr(self, name)
            if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
                raise ValueError(f'{name} must be a number, got {value!r}')
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value!r}')
        if self.kind in _HARMONIC_KINDS and not self.frequency > 0.0:
            raise ValueError(f'a {self.kind} excitation needs a frequency > 0 Hz, '
                             f'got {self.frequency!r}')
        if not math.isfinite(self.angular_frequency):
            raise ValueError(f'frequency {self.frequency!r} Hz overflows 2 pi frequency')
        check = {'table': self._check_table, 'base': self._check_base,
                 'unbalance': self._check_unbalance, 'sweep': self._check_sweep}
        if self.kind in check:
            check[self.kind]()
        frequencies = ()
        if self.kind == 'sweep':
            frequencies = tuple(float(f) for f in np.geomspace(
                self.sweep_start, self.sweep_stop, self.sweep_steps))
        object.__setattr__(self, '_frequencies', frequencies)
        if self.kind == 'table':
            # The lookups run at every event: plain floats, and the segment found last, which
            # the next lookup (a step or an event later) usually hits or just passes.
            object.__setattr__(self, '_period', self.table.duration)
            object.__setattr__(self, '_times', self.table.times)
            object.__setattr__(self, '_last', len(self.table) - 1)
            object.__setattr__(self, '_segment_cache', [None])

    def _check_table(self):
        if self.table is None:
            raise ValueError('a table excitation needs a table (excitation.table), got none')
        if not isinstance(self.table, ForceTable):
            raise ValueError(f'table must be a ForceTable, got {type(self.table).__name__}')
        with np.errstate(over='ignore', invalid='ignore'):
            peak = abs(self.amplitude) * float(np.max(np.abs(self.table.forces)))
            steepest = abs(self.amplitude) * float(np.max(np.abs(self.table.slopes)))
        if not math.isfinite(peak + abs(self.offset)):
            raise ValueError(f'amplitude {self.amplitude!r} times the table overflows')
        if not math.isfinite(steepest):
            raise ValueError(f'amplitude {self.amplitude!r} times the steepest slope of the '
                             f'table overflows')
        if not math.isfinite(self.start_time + self.table.times.item(-1)):
            raise ValueError('start_time plus the last t of the table overflows')

    def _check_base(self):
        if not math.isfinite(self.amplitude * self.angular_frequency):
            raise ValueError(f'the support velocity amplitude {self.amplitude!r} * 2 pi '
                             f'{self.frequency!r} overflows')

    def _check_unbalance(self):
        for name in ('unbalance_mass', 'eccentricity'):
            if getattr(self, name) < 0.0:
                raise ValueError(f'{name} must be >= 0, got {getattr(self, name)!r}')
        if not math.isfinite(self.unbalance_force):
            raise ValueError(f'the unbalance force unbalance_mass * eccentricity * (2 pi '
                             f'frequency)^2 overflows at {self.frequency!r} Hz')

    def _check_sweep(self):
        for name in ('sweep_start', 'sweep_stop', 'sweep_dwell'):
            if not getattr(self, name) > 0.0:
                raise ValueError(f'a sweep needs {name} > 0, got {getattr(self, name)!r}')
        steps = self.sweep_steps
        if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 1:
            raise ValueError(f'a sweep needs sweep_steps, an integer >= 1, got {steps!r}')
        if steps > _MAX_SWEEP_STEPS:
            raise ValueError(f'a sweep of more than {_MAX_SWEEP_STEPS} steps, got {steps!r}')
        for name in ('sweep_start', 'sweep_stop'):
            if not math.isfinite(2.0 * math.pi * getattr(self, name)):
                raise ValueError(f'{name} {getattr(self, name)!r} Hz overflows 2 pi f')
        if not math.isfinite(self.start_time + float(steps) * self.sweep_dwell):
            raise ValueError(f'the sweep end start_time + sweep_steps * sweep_dwell '
                             f'overflows ({steps!r} * {self.sweep_dwell!r} s)')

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

    @property
    def unbalance_force(self):
        """Return the unbalance force's amplitude m_u e (2 pi frequency)^2, in N."""
        return self.unbalance_mass * self.eccentricity * self.angular_frequency ** 2

    def fourier_terms(self, system=None):
        """
        Return the Fourier series in theta of the continuous part of the force.

        Parameters
        ----------
        system : SdofSystem or None
            The system driven; needed by 'base' only, whose force c dy/dt + k y depends on
            its damping and stiffness.

        Returns
        -------
        list of (int, float, float)
            (n, a_n, b_n): the cosine and sine coefficients in N (N*m) of cos(n theta) and
            sin(n theta); one term (n = 1) for 'harmonic', 'base', 'unbalance' and 'sweep'
            (the term of every dwell, in that dwell's theta_j), the terms with a non-zero
            coefficient for 'periodic'. Empty for the kinds without a series ('none',
            'constant', 'impulse', 'table').

        Raises
        ------
        ValueError
            If a 'base' excitation is given no system, or its force overflows.

        """
        if self.kind in ('harmonic', 'sweep'):
            return [(1, 0.0, self.amplitude)]
        if self.kind == 'unbalance':
            return [(1, 0.0, self.unbalance_force)]
        if self.kind == 'base':
            if system is None:
                raise ValueError('the force of a base excitation needs the system '
                                 '(c dy/dt + k y)')
            cosine = system.damping * self.amplitude * self.angular_frequency
            sine = system.stiffness * self.amplitude
            if not (math.isfinite(cosine) and math.isfinite(sine)):
                raise ValueError(f'the base excitation force c Y w cos + k Y sin overflows '
                                 f'(Y = {self.amplitude!r}, k = {system.stiffness!r}, '
                                 f'c = {system.damping!r})')
            return [(1, cosine, sine)]
        if self.kind != 'periodic':
            return []
        if any(self.fourier_cosine) or any(self.fourier_sine):
            count = max(len(self.fourier_cosine), len(self.fourier_sine))
            cosine = list(self.fourier_cosine) + [0.0] * (count - len(self.fourier_cosine))
            sine = list(self.fourier_sine) + [0.0] * (count - len(self.fourier_sine))
            return [(n + 1, a, b) for n, (a, b) in enumerate(zip(cosine, sine)) if a or b]
        return _waveform_terms(self.waveform, self.amplitude, self.harmonics)

    def sweep_frequencies(self):
        """
        Return the frequencies a sweep dwells at, in order.

        Returns
        -------
        tuple of float
            f_0 .. f_(sweep_steps - 1) in Hz, numpy.geomspace(sweep_start, sweep_stop,
            sweep_steps); empty for the other kinds.

        """
        return self._frequencies

    def sweep_dwells(self):
        """
        Return the dwells of a sweep on the excitation's clock.

        Returns
        -------
        tuple of (float, float, float)
            (t_j, t_j+1, f_j) per dwell j: from start_time + j sweep_dwell to the next
            switch, in s, at f_j Hz. Empty for the other kinds.

        """
        return tuple((self._switch(j), self._switch(j + 1), f)
                     for j, f in enumerate(self._frequencies))

    def sweep_dwell_at(self, t):
        """
        Return which dwell of a sweep is in effect at a time.

        Parameters
        ----------
        t : float
            Time in s, on the excitation's clock.

        Returns
        -------
        int
            -1 before start_time; j if t_j <= t < t_j+1 (see sweep_dwells); sweep_steps
            from the end of the last dwell on. For the other kinds -1 before start_time,
            else sweep_steps (no dwell).

        """
        if t < self.start_time:
            return -1
        steps = len(self._frequencies)
        if not steps:
            return self.sweep_steps
        j = min(max(math.floor((t - self.start_time) / self.sweep_dwell), 0), steps)
        # Correct the floor's rounding against the switch instants themselves.
        for _ in range(_MAX_CORRECTIONS):
            if j > 0 and self._switch(j) > t:
                j -= 1
            elif j < steps and self._switch(j + 1) <= t:
                j += 1
            else:
                break
        return j

    def table_hold(self, t):
        """
        Return the tabulated force's value and slope acting from a time on.

        These are the table's first-order-hold state: on the segment in effect just after t,
        the force is value + slope (t' - t).

        Parameters
        ----------
        t : float
            Time in s, on the excitation's clock.

        Returns
        -------
        value : float
            amplitude times the table's value at t, N (N*m); the offset is not included.
        slope : float
            amplitude times the segment's slope, N/s (N*m/s).
            Both are zero for the other kinds, before start_time, before the first sample and
            from the last on (unless repeat).

        """
        if self.kind != 'table' or t < self.start_time:
            return 0.0, 0.0
        j, i = self._table_segment(t)
        if i < 0 or i >= len(self.table) - 1:
            return 0.0, 0.0
        slope = self.table.slopes.item(i)
        value = self.table.forces.item(i) + slope * (t - self._table_instant(j, i))
        return self.amplitude * value, self.amplitude * slope

    def force(self, t, system=None):
        """
        Return the continuous force at a time, by its closed form (impulses excluded).

        Parameters
        ----------
        t : float
            Time in s, on the excitation's clock.
        system : SdofSystem or None
            The system driven; needed by 'base' only (see fourier_terms).

        Returns
        -------
        float
            The force in N (N*m); zero before start_time. For 'table', amplitude times
            numpy.interp(t - start_time, times, forces, left=0, right=0) plus offset (the
            periodic extension with repeat).

        Raises
        ------
        ValueError
            If a 'base' excitation is given no system.

        """
        if self.kind == 'none' or t < self.start_time:
            if self.kind == 'base' and system is None:
                raise ValueError('the force of a base excitation needs the system '
                                 '(c dy/dt + k y)')
            return 0.0
        if self.kind == 'table':
            value, _ = self.table_hold(t)
            last = len(self.table) - 1
            if not self.repeat and t == self._table_instant(0, last):
                value = self.amplitude * float(self.table.forces[last])
            return value + self.offset
        if self.kind == 'sweep':
            j = self.sweep_dwell_at(t)
            if j >= len(self._frequencies):
                return self.offset
            theta = 2.0 * math.pi * self._frequencies[j] * (t - self._switch(j)) + self.phase
            return self.offset + self.amplitude * math.sin(theta)
        theta = self.angular_frequency * (t - self.start_time) + self.phase
        return self.constant + sum(a * math.cos(n * theta) + b * math.sin(n * theta)
                                   for n, a, b in self.fourier_terms(system))

    def next_event_after(self, t):
        """
        Return the first instant after a time where the excitation switches or kicks.

        The events are start_time, the impulses, the samples of a table and the switches of
        a sweep (the end of its last dwell included).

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
        instant = math.inf
        if self.kind == 'impulse' and self.impulse != 0.0 and self.period > 0.0:
            j = math.floor((t - self.start_time) / self.period) + 1
            instant = self.start_time + j * self.period
            while instant <= t:  # rounding in the division
                j += 1
                instant = self.start_time + j * self.period
        elif self.kind == 'table':
            instant = self._table_event_after(t)
        elif self.kind == 'sweep':
            j = self.sweep_dwell_at(t)
            if j < len(self._frequencies):
                instant = self._switch(j + 1)
        return instant if instant > t else math.inf

    def event_times(self, after, up_to):
        """
        Return every event instant in a half-open interval of time.

        Parameters
        ----------
        after, up_to : float
            The interval (after, up_to], in s.

        Returns
        -------
        list of float
            The instants t of next_event_after's events with after < t <= up_to, in
            increasing order.

        """
        events = []
        t = self.next_event_after(after)
        while t <= up_to:
            events.append(t)
            t = self.next_event_after(t)
        return events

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

    def _switch(self, j):
        """Return the instant of the j-th switch of a sweep (0: start_time)."""
        return self.start_time + j * self.sweep_dwell

    def _table_instant(self, j, i):
        """Return the instant of sample i in the j-th repetition of the table."""
        return self.start_time + (self._times.item(i) + j * self._period)

    def _table_segment(self, t):
        """
        Return (j, i): the segment from sample i of repetition j is in effect at t >= start.

        i is -1 before the first sample and, without repeat, the last row's index from the
        last sample on; with repeat 0 <= i < N. The instants decide, as _table_instant
        computes them, so the segment and the events never disagree by a rounding.
        """
        cache = self._segment_cache
        segment = cache[0]
        for _ in range(2):   # the segment found last, or the one after it
            if segment is None:
                break
            begin, end = self._table_span(*segment)
            if begin <= t < end:
                cache[0] = segment
                return segment
            segment = self._table_next(*segment) if t >= end else None
        cache[0] = segment = self._table_search(t)
        return segment

    def _table_search(self, t):
        """Return _table_segment(t), found by bisection and corrected against the instants."""
        times = self.table.times
        last = times.size - 1
        tau = t - self.start_time
        if self._table_instant(0, 0) > t:
            return 0, -1
        j = 0
        if self.repeat:
            j = max(math.floor((tau - times.item(0)) / self._period), 0)
            for _ in range(_MAX_CORRECTIONS):
                if j > 0 and self._table_instant(j, 0) > t:
                    j -= 1
                elif self._table_instant(j + 1, 0) <= t:
                    j += 1
                else:
                    break
            last -= 1   # the seam belongs to the next repetition
        i = min(max(int(np.searchsorted(times, tau - j * self._period, 'right')) - 1, 0),
                last)
        for _ in range(_MAX_CORRECTIONS):
            if i > 0 and self._table_instant(j, i) > t:
                i -= 1
            elif i < last and self._table_instant(j, i + 1) <= t:
                i += 1
            else:
                break
        return j, i

    def _table_span(self, j, i):
        """Return the instants [begin, end) of the segment (j, i)."""
        last = self._last
        if i < 0:
            return -math.inf, self._table_instant(0, 0)
        if not self.repeat:
            return (self._table_instant(0, i),
                    math.inf if i >= last else self._table_instant(0, i + 1))
        end = self._table_instant(j, i + 1) if i + 1 < last else self._table_instant(j + 1, 0)
        return self._table_instant(j, i), end

    def _table_next(self, j, i):
        """Return the segment after (j, i), or None after the last."""
        last = self._last
        if i < 0:
            return 0, 0
        if not self.repeat:
            return None if i >= last else (0, i + 1)
        return (j, i + 1) if i + 1 < last else (j + 1, 0)

    def _table_event_after(self, t):
        """Return the next table sample strictly after t >= start_time, or inf."""
        return self._table_span(*self._table_segment(t))[1]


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
