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
What the live page shows, worked out without rclpy or Bokeh.

:class:`Trace` keeps the last seconds of the state stream, thinned to what a page can draw;
:func:`pole_points`, :func:`stored_energy` and :func:`damping_for_ratio` are the
model's quantities; :func:`model_summary` reads the diagnostics node's key-values.
"""

import math
import threading

import numpy as np

from sdof_ros.physics.characteristics import ASYMPTOTICALLY_STABLE
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import CRITICALLY_DAMPED
from sdof_ros.physics.characteristics import MARGINALLY_STABLE
from sdof_ros.physics.characteristics import NEGATIVE_STIFFNESS
from sdof_ros.physics.characteristics import NEGATIVELY_DAMPED
from sdof_ros.physics.characteristics import NO_RESTORING_FORCE
from sdof_ros.physics.characteristics import OVERDAMPED
from sdof_ros.physics.characteristics import UNDAMPED
from sdof_ros.physics.characteristics import UNDERDAMPED
from sdof_ros.physics.characteristics import UNSTABLE_DIVERGENCE
from sdof_ros.physics.characteristics import UNSTABLE_FLUTTER
from sdof_ros.physics.system import SdofSystem

__all__ = [
    'axis_limits', 'colour_of', 'COLUMNS', 'damping_for_ratio', 'finite_extent', 'KEEP_FRACTION',
    'MAX_POINTS_PER_SECOND', 'model_summary', 'pole_points', 'stored_energy', 'SUMMARY_KEYS',
    'time_limits', 'Trace', 'UNKNOWN_COLOUR', 'WINDOW',
]

WINDOW = 10.0  # s of motion on the page
# A browser draws a few thousand points per line at 20+ frames/s without effort; 200 points/s
# still puts 20 or more on each period of anything below 10 Hz, so the curves stay faithful.
MAX_POINTS_PER_SECOND = 200.0
COLUMNS = ('t', 'position', 'velocity', 'force', 'energy')

# Green for a motion that settles, amber at the edge (critical damping, no decay), red for one
# that grows; the same colours for the stability class.
_COLOURS = {
    UNDERDAMPED: '#2e7d32', OVERDAMPED: '#1565c0', CRITICALLY_DAMPED: '#f9a825',
    UNDAMPED: '#ef6c00', NO_RESTORING_FORCE: '#ef6c00', NEGATIVELY_DAMPED: '#c62828',
    NEGATIVE_STIFFNESS: '#c62828', ASYMPTOTICALLY_STABLE: '#2e7d32',
    MARGINALLY_STABLE: '#ef6c00', UNSTABLE_FLUTTER: '#c62828', UNSTABLE_DIVERGENCE: '#c62828',
}
UNKNOWN_COLOUR = '#757575'

# The key-values of the diagnostics node the page shows, model and observed side by side.
SUMMARY_KEYS = ('regime', 'stability', 'natural_frequency', 'damping_ratio',
                'observed_natural_frequency', 'observed_damping_ratio', 'observed_regime',
                'model_mismatch')
_TEXT_KEYS = ('regime', 'stability', 'observed_regime', 'model_mismatch')

# An axis keeps its limits while the data fill at least this fraction of them: its tick labels,
# and so the page's layout, then change only now and then, not at every frame.
KEEP_FRACTION = 0.4
_PADDING = 0.05       # of the data's span, on each side
_TICKS_PER_SPAN = 5   # about as many steps of 1, 2 or 5 times a power of ten
_FLAT_FRACTION = 0.1  # of its value, on each side of a flat signal, where that is more than 1


def colour_of(name):
    """
    Return the page's colour for a regime or a stability class.

    Parameters
    ----------
    name : str or None
        A regime or stability constant of sdof_ros.physics.characteristics.

    Returns
    -------
    str
        A CSS colour; UNKNOWN_COLOUR for anything else (not known yet).

    """
    return _COLOURS.get(name, UNKNOWN_COLOUR)


def stored_energy(mass, stiffness, position, velocity):
    """
    Return the energy stored in the mass and the spring, 1/2 m v^2 + 1/2 k q^2.

    Parameters
    ----------
    mass, stiffness : float
        m and k of the model.
    position, velocity : float or ndarray
        q and dq/dt.

    Returns
    -------
    float or ndarray
        In J (the units of k q^2); negative stiffness stores negative energy.

    """
    return 0.5 * mass * np.square(velocity) + 0.5 * stiffness * np.square(position)


def pole_points(mass, stiffness, damping):
    """
    Return the poles of the model in the s-plane, as the page plots them.

    Parameters
    ----------
    mass, stiffness, damping : float
        m, k and c.

    Returns
    -------
    dict
        'real' and 'imag': lists of the two roots of m s^2 + c s + k, in 1/s.

    Raises
    ------
    ValueError
        If the coefficients are not a system (mass not positive, not finite).

    """
    poles = characterize(SdofSystem(mass, stiffness, damping)).poles
    return {'real': [pole.real for pole in poles], 'imag': [pole.imag for pole in poles]}


def damping_for_ratio(ratio, mass, stiffness):
    """
    Return the damping c that gives a damping ratio, c = 2 zeta sqrt(k m).

    Parameters
    ----------
    ratio : float
        zeta.
    mass, stiffness : float
        m and k of the model, both > 0.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If the ratio is not finite or the model has no damping ratio (k <= 0): the message is
        the reason the page shows.

    """
    if not math.isfinite(ratio):
        raise ValueError(f'damping ratio must be finite, got {ratio!r}')
    if not (mass > 0.0 and stiffness > 0.0):
        raise ValueError('a damping ratio needs mass > 0 and stiffness > 0 '
                         f'(mass {mass!r}, stiffness {stiffness!r})')
    return 2.0 * ratio * math.sqrt(stiffness * mass)


def time_limits(latest, window):
    """
    Return the limits of the time axis: the last window seconds, or the first window.

    Parameters
    ----------
    latest : float or None
        The newest time shown, s; None before the first sample.
    window : float
        Seconds shown, > 0.

    Returns
    -------
    tuple of float
        (start, end) in s: (latest - window, latest) once latest > window, else (0, window).

    """
    end = window if latest is None or not latest > window else float(latest)
    return (end - window, end)


def finite_extent(values):
    """
    Return the least and the greatest finite value of a sequence.

    Parameters
    ----------
    values : sequence of float
        The values shown on an axis, NaN or infinite ones among them.

    Returns
    -------
    tuple of float
        (low, high); (nan, nan) when no value is finite.

    """
    array = np.asarray(values, dtype=float)
    finite = array[np.isfinite(array)]
    if not finite.size:
        return (math.nan, math.nan)
    return (float(finite.min()), float(finite.max()))


def axis_limits(low, high, previous=None):
    """
    Return the limits of an axis that shows data from low to high.

    The limits are padded by 5 % of the span on each side and snapped outward to a step of
    1, 2 or 5 times a power of ten, about a fifth of the span. The previous limits are kept
    while they hold the data and the data fill at least KEEP_FRACTION of them. A flat signal
    (a span below 1e-12 of its value) gets a span of 2 about its value, as Bokeh's
    DataRange1d gives it, or of 20 % of its value where that is wider; previous limits that
    hold it and are at most 1 / KEEP_FRACTION times that wide are kept.

    Parameters
    ----------
    low, high : float
        The least and the greatest value shown, low <= high; NaN where there is none.
    previous : tuple of float, optional
        The limits shown now.

    Returns
    -------
    tuple of float
        (start, end), start < end, both finite: previous, unchanged, or (-1, 1) without data.
        Values so near the largest float that the padding overflows get no padding.

    """
    if not (math.isfinite(low) and math.isfinite(high)):
        return previous if previous is not None else (-1.0, 1.0)
    span = high - low
    if not math.isfinite(span):   # wider than the largest float: no room to pad
        return (low, high)
    flat = not span > 1e-12 * max(abs(low), abs(high))
    half = max(1.0, _FLAT_FRACTION * max(abs(low), abs(high)))
    if previous is not None and previous[0] <= low and high <= previous[1]:
        shown = previous[1] - previous[0]
        if (shown <= 2.0 * half / KEEP_FRACTION) if flat else (span >= KEEP_FRACTION * shown):
            return previous
    if flat:
        limits = (low - half, high + half)
    else:
        unit = span / _TICKS_PER_SPAN
        step = 10.0 ** math.floor(math.log10(unit)) if unit > 0.0 else 0.0
        # None of the factors reaches a subnormal unit (1e-321: a motion decayed for minutes)
        # whose power of ten lost its precision.
        step *= next((factor for factor in (1.0, 2.0, 5.0, 10.0) if step * factor >= unit),
                     0.0)
        if not step > 0.0:            # a span so small that its step underflows
            return (low - 1.0, high + 1.0)
        below, above = (low - _PADDING * span) / step, (high + _PADDING * span) / step
        limits = ((math.floor(below) * step, math.ceil(above) * step)
                  if math.isfinite(below) and math.isfinite(above) else (math.inf, math.inf))
    if math.isfinite(limits[0]) and math.isfinite(limits[1]) and limits[0] < limits[1]:
        return limits
    # So near the largest float that the padding overflows: the data's own extent, or the
    # side of a flat value away from the overflow.
    if low < high:
        return (low, high)
    return (low - half, low) if low > 0.0 else (low, low + half)


def model_summary(pairs):
    """
    Return what the page shows of a diagnostics status's key-values.

    Parameters
    ----------
    pairs : iterable of (str, str)
        The key-values of the model status 'sdof: <oscillator>'.

    Returns
    -------
    dict
        SUMMARY_KEYS present: regime, stability, observed_regime and model_mismatch as text,
        the others as float or None (where the status says 'undefined').

    """
    summary = {}
    for key, value in pairs:
        if key not in SUMMARY_KEYS:
            continue
        if key in _TEXT_KEYS:
            summary[key] = value
            continue
        try:
            number = float(value)
        except ValueError:
            number = None
        summary[key] = number if number is not None and math.isfinite(number) else None
    return summary


class Trace:
    """
    The last seconds of the motion, at most MAX_POINTS_PER_SECOND of them a second.

    Filled by one thread (the node's) and read by others (each page's): every method takes
    the trace's lock. Each kept sample gets a sequence number, so that a page asks only for
    what it has not drawn yet.

    Parameters
    ----------
    window : float
        Seconds kept, > 0.
    points_per_second : float
        Samples kept per second of stamps at most, > 0: a sample closer than
        1 / points_per_second to the last one kept is skipped.

    """

    def __init__(self, window=WINDOW, points_per_second=MAX_POINTS_PER_SECOND):
        if not (window > 0.0 and points_per_second > 0.0):
            raise ValueError('window and points_per_second must be > 0')
        self.window = float(window)
        self.capacity = int(math.ceil(window * points_per_second)) + 1
        self._spacing_ns = int(1e9 / points_per_second)
        self._data = np.zeros((len(COLUMNS), self.capacity))
        self._lock = threading.Lock()
        self._count = 0           # samples kept since the trace (re)started
        self._generation = 0      # how many times it started again
        self._origin_ns = None    # the stamp of t = 0
        self._last_ns = None

    @property
    def count(self):
        """Return how many samples were kept since the trace (re)started."""
        with self._lock:
            return self._count

    def clear(self):
        """Forget the samples; the next one is t = 0 again."""
        with self._lock:
            self._restart()

    def _restart(self):
        self._count = 0
        self._generation += 1
        self._origin_ns = self._last_ns = None

    def append(self, stamp_ns, position, velocity, force, energy):
        """
        Add a sample, unless it comes too soon after the last one kept.

        Parameters
        ----------
        stamp_ns : int
            Its stamp, ns; a stamp earlier than the last one kept (a clock that jumped back)
            starts the trace again.
        position, velocity, force, energy : float
            q, dq/dt, the external force and the stored energy then.

        Returns
        -------
        bool
            Whether it was kept.

        """
        with self._lock:
            if self._last_ns is not None and stamp_ns < self._last_ns:
                self._restart()
            if self._last_ns is not None and stamp_ns - self._last_ns < self._spacing_ns:
                return False
            if self._origin_ns is None:
                self._origin_ns = stamp_ns
            self._last_ns = stamp_ns
            column = self._count % self.capacity
            self._data[:, column] = ((stamp_ns - self._origin_ns) * 1e-9, position, velocity,
                                     force, energy)
            self._count += 1
            return True

    def extents(self):
        """
        Return the least and the greatest finite value of each column of the samples kept.

        Returns
        -------
        dict
            COLUMNS to (low, high); (nan, nan) for a column with no finite value.

        """
        with self._lock:
            kept = self._data[:, :min(self._count, self.capacity)]
            return {name: finite_extent(kept[i]) for i, name in enumerate(COLUMNS)}

    def since(self, token):
        """
        Return the samples kept since a reader last asked, oldest first.

        Parameters
        ----------
        token : object or None
            What the last call returned to this reader; None for everything.

        Returns
        -------
        tuple
            (data, token, complete): data is a dict of COLUMNS to lists, token the value to
            pass next time, and complete True when data is the whole trace (the reader had
            nothing, fell further behind than the trace holds, or the trace started again)
            rather than the points to add.

        """
        with self._lock:
            count = self._count
            first = max(0, count - self.capacity)
            complete = token is None or token[0] != self._generation or token[1] < first
            start = first if complete else token[1]
            columns = np.arange(start, count) % self.capacity
            block = self._data[:, columns]
            token = (self._generation, count)
        return ({name: block[i].tolist() for i, name in enumerate(COLUMNS)}, token, complete)
