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
The measured frequency response of a stepped-sine sweep, from the recorded effort and motion.

The dwells are found in the effort alone: three consecutive samples of one sinusoid (with a
constant) satisfy f[k+1] + f[k-1] = 2 cos(omega dt) f[k] + d exactly, whatever its amplitude
and phase, so a dwell is a run of samples that keeps one (cos(omega dt), d) and a change of
frequency (or phase) breaks the run. Each dwell's frequency is refined by a nonlinear fit of
F0 + a cos(omega t) + b sin(omega t) to its effort.

In a dwell the motion of m q'' + c q' + k q = f is exactly the steady sinusoid, a constant
and a free transient exp(sigma t) (D C(t) + E S(t)), with C and S the free motion's
fundamental solutions (cos and sin(omega_d t)/omega_d when underdamped). The steady
amplitude and phase are fitted by linear least squares over the last whole cycles of each
dwell, with the transient in the model, so a dwell that has not settled (near resonance of a
lightly damped system) still gives its steady state; sigma and omega_d^2 are common to all
dwells and fitted by nonlinear least squares, from the poles the ARX fit identified.
"""

import cmath
from dataclasses import dataclass
import math
from typing import Optional, Tuple

import numpy as np

from sdof_ros.analysis.identification import consecutive
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.identification import sample_time
from sdof_ros.analysis.json_record import JsonRecord

__all__ = [
    'DEFAULT_SINE_TOLERANCE', 'Dwell', 'find_dwells', 'FrequencyResponse', 'FrfError',
    'FrfPoint', 'lag', 'measure_frequency_response', 'MIN_CYCLES', 'receptance', 'resonance',
    'SETTLING_TIME_CONSTANTS',
]

# Residual of the three-point recurrence, relative to the largest |effort|, beyond which two
# samples belong to different sinusoids. The efforts analyze reads are computed forces, exact
# to rounding (1e-12 and better), so a change of frequency or phase stands far above it.
DEFAULT_SINE_TOLERANCE = 1e-6
# The transient decays as exp(-zeta omega_n t): after three time constants it is 5 % of its
# start, and the fit skips that much of each dwell (at most half of the dwell).
SETTLING_TIME_CONSTANTS = 3.0
# A dwell is a sinusoid of at least this many whole cycles, which its point is fitted over.
MIN_CYCLES = 1
# Triples in the window that starts a dwell: enough to fix cos(omega dt) and d.
_START_TRIPLES = 8
# A sinusoid fitted to a dwell's samples misses none by more than this times the tolerance.
_FIT_MARGIN = 10.0


class FrfError(IdentificationError):
    """The record gives no frequency response; the message says why, in one line."""


@dataclass(frozen=True)
class Dwell:
    """
    One stretch of the effort that is a single sinusoid F0 + F sin(omega t + phi).

    Parameters
    ----------
    first, last : int
        The first and the last sample of the dwell (inclusive).
    frequency_hz : float
        omega / (2 pi), in Hz.
    amplitude : float
        F, in N (N*m).
    offset : float
        F0, in N (N*m).
    start, stop : float
        The times of the first and the last sample, in s.

    """

    first: int
    last: int
    frequency_hz: float
    amplitude: float
    offset: float
    start: float
    stop: float


@dataclass(frozen=True)
class FrfPoint(JsonRecord):
    """
    The steady-state response at one frequency of a sweep, measured and modelled.

    Parameters
    ----------
    frequency_hz : float
        The dwell's frequency, found from the effort, in Hz.
    magnitude : float
        The amplitude of q over the amplitude of the force, in m/N (rad/(N*m)).
    phase : float
        The lag of q behind the force, in rad: 0 to pi for a passive system.
    model_magnitude, model_phase : float or None
        |H(i omega)| and the lag of H(i omega) = 1 / (k - m omega^2 + i c omega) of the
        recorded model; None without one.
    force_amplitude : float
        The amplitude of the force in the dwell, in N (N*m).
    cycles : int
        The whole cycles the steady state was fitted over.
    fitted_from, fitted_to : float
        The fitted part of the dwell, in s from the first sample.

    """

    frequency_hz: float
    magnitude: float
    phase: float
    model_magnitude: Optional[float]
    model_phase: Optional[float]
    force_amplitude: float
    cycles: int
    fitted_from: float
    fitted_to: float


@dataclass(frozen=True)
class FrequencyResponse:
    """
    The measured frequency response and what it was fitted with.

    Parameters
    ----------
    points : tuple of FrfPoint
        One per dwell, in the order of the record.
    dwells : tuple of Dwell
        The dwells found in the effort, one per point.
    poles : tuple of complex
        The poles sigma +- sqrt(-omega_d^2) of the transient fitted with the steady states,
        in 1/s.
    rms_residual : float
        The root-mean-square misfit of the position over the fitted samples, in m (rad).

    """

    points: Tuple[FrfPoint, ...]
    dwells: Tuple[Dwell, ...]
    poles: Tuple[complex, complex]
    rms_residual: float


def receptance(mass, stiffness, damping, frequency_hz):
    """
    Return H(i omega) = 1 / (k - m omega^2 + i c omega), the model's frequency response.

    Parameters
    ----------
    mass, stiffness, damping : float
        m, k, c in SI units of the coordinate.
    frequency_hz : float or array_like
        omega / (2 pi), in Hz.

    Returns
    -------
    complex or ndarray of complex
        q over the force, in m/N (rad/(N*m)); inf where k - m omega^2 + i c omega is 0.

    Examples
    --------
    >>> h = receptance(1.0, 100.0, 1.0, 10.0 / (2.0 * math.pi))
    >>> round(abs(h), 6), round(lag(h), 6)
    (0.1, 1.570796)

    """
    omega = 2.0 * np.pi * np.asarray(frequency_hz, dtype=float)
    with np.errstate(divide='ignore', invalid='ignore'):
        h = 1.0 / (stiffness - mass * omega ** 2 + 1j * damping * omega)
    return complex(h) if h.ndim == 0 else h


def resonance(mass, stiffness, damping):
    """
    Return where |H(i omega)| of a model peaks, and its height.

    For zeta < 1/sqrt(2) the peak is at omega_n sqrt(1 - 2 zeta^2), of height
    1 / (2 zeta sqrt(1 - zeta^2)) / k; more damped, |H| falls from 1/k at omega = 0 on.

    Parameters
    ----------
    mass, stiffness, damping : float
        m, k, c in SI units of the coordinate.

    Returns
    -------
    (float, float) or None
        The frequency in Hz and |H| there in m/N (rad/(N*m)), inf when undamped; None when
        there is no peak above 0 Hz (zeta >= 1/sqrt(2), or m or k not > 0).

    Examples
    --------
    >>> frequency, height = resonance(1.0, 100.0, 1.0)
    >>> round(2.0 * math.pi * frequency, 6), round(height, 6)
    (9.974969, 0.100125)

    """
    if not (mass > 0.0 and stiffness > 0.0):
        return None
    natural = math.sqrt(stiffness / mass)
    # |H| depends on c only through c^2: a negative damping peaks where its opposite does.
    zeta = abs(damping) / (2.0 * math.sqrt(stiffness * mass))
    if not 2.0 * zeta * zeta < 1.0:
        return None
    peak = natural * math.sqrt(1.0 - 2.0 * zeta * zeta) / (2.0 * math.pi)
    if zeta == 0.0:
        return peak, math.inf
    return peak, 1.0 / (2.0 * zeta * math.sqrt(1.0 - zeta * zeta)) / stiffness


def lag(h):
    """
    Return the phase lag of a response behind its force, -arg(H).

    Parameters
    ----------
    h : complex or array_like
        The response over the force.

    Returns
    -------
    float or ndarray
        In rad, in [-pi/2, 3 pi/2): 0 to pi for a passive system, with no jump at 0 or pi.

    """
    value = np.mod(-np.angle(h) + 0.5 * np.pi, 2.0 * np.pi) - 0.5 * np.pi
    return float(value) if np.ndim(value) == 0 else value


def _sine_columns(omega, tau):
    return np.column_stack((np.cos(omega * tau), np.sin(omega * tau), np.ones_like(tau)))


def _fit_sine(times, values, omega):
    """Return (coefficients of cos, sin, 1; residual) of a least-squares sinusoid fit."""
    tau = times - times[0]
    design = _sine_columns(omega, tau)
    coefficients, *_ = np.linalg.lstsq(design, values, rcond=None)
    return coefficients, values - design @ coefficients


def _refine_frequency(times, values, omega, dt):
    """Return omega refined by Gauss-Newton on the misfit of the sinusoid to the samples."""
    if not 0.0 < omega < math.pi / dt:
        return omega
    residual = _fit_sine(times, values, omega)[1]
    cost = float(residual @ residual)
    for _ in range(8):
        # One parameter: the derivative of the projected residual by a forward difference.
        h = 1e-7 * omega
        slope = (_fit_sine(times, values, omega + h)[1] - residual) / h
        curvature = float(slope @ slope)
        if curvature == 0.0:
            break
        step = -float(slope @ residual) / curvature
        trial = omega + step
        trial_residual = _fit_sine(times, values, trial)[1]
        trial_cost = float(trial_residual @ trial_residual)
        if not trial_cost < cost:
            break
        omega, residual, cost = trial, trial_residual, trial_cost
        if abs(step) <= 1e-14 * omega:
            break
    return omega


def _runs(y, x, limit, start, stop, fit):
    """Return the first triple from start (or stop) off the recurrence y = slope x + d."""
    slope, intercept = fit
    chunk = 1024
    position = start
    while position < stop:
        end = min(position + chunk, stop)
        bad = np.flatnonzero(np.abs(y[position:end] - slope * x[position:end] - intercept)
                             > limit)
        if bad.size:
            return position + int(bad[0])
        position, chunk = end, 2 * chunk
    return stop


def _start_windows(y, x, limit):
    """Return the triples that start a window of _START_TRIPLES keeping one recurrence."""
    count = y.size - _START_TRIPLES + 1
    if count <= 0:
        return np.empty(0, dtype=int)
    shifted = [(y[m:m + count], x[m:m + count]) for m in range(_START_TRIPLES)]
    # The normal equations of y = slope x + d on every window at once, summed term by term.
    sxx = sum(xs * xs for _, xs in shifted)
    sx = sum(xs for _, xs in shifted)
    sxy = sum(xs * ys for ys, xs in shifted)
    sy = sum(ys for ys, _ in shifted)
    n = float(_START_TRIPLES)
    determinant = n * sxx - sx * sx
    spread = np.max([xs for _, xs in shifted], axis=0) - np.min([xs for _, xs in shifted],
                                                                axis=0)
    # A window whose force hardly moves fixes no frequency: constant force, or none.
    moving = spread > limit
    safe = np.where(moving & (determinant > 0.0), determinant, 1.0)
    slope = (n * sxy - sx * sy) / safe
    intercept = (sy - slope * sx) / n
    worst = np.max([np.abs(ys - slope * xs - intercept) for ys, xs in shifted], axis=0)
    return np.flatnonzero(moving & (determinant > 0.0) & (worst <= limit))


def _recurrence(y, x):
    """Return (slope, intercept) of y = slope x + intercept by least squares."""
    design = np.column_stack((x, np.ones_like(x)))
    solution, *_ = np.linalg.lstsq(design, y, rcond=None)
    return float(solution[0]), float(solution[1])


def find_dwells(times, force, tolerance=DEFAULT_SINE_TOLERANCE):
    """
    Return the stretches of a recorded force that are single sinusoids, of whole cycles.

    Three consecutive samples of F0 + F sin(omega t + phi) satisfy
    f[k+1] + f[k-1] = 2 cos(omega dt) f[k] + 2 (1 - cos(omega dt)) F0; a dwell is a run of
    such triples with one omega and F0 (a run across a gap in the stamps goes on if the
    samples after it keep them, and is split at the gap if they keep only the frequency). A
    stretch of constant force, or a ramp (omega = 0), is no dwell.

    Parameters
    ----------
    times : array_like
        Stamps in s, increasing, on a uniform grid with possible gaps.
    force : array_like
        The recorded effort, in N (N*m).
    tolerance : float
        The largest residual of the recurrence, relative to max |force|, within one sinusoid.

    Returns
    -------
    list of Dwell
        In the order of the record.

    """
    t, f = np.asarray(times, dtype=float), np.asarray(force, dtype=float)
    scale = float(np.max(np.abs(f))) if f.size else 0.0
    if f.size < _START_TRIPLES + 2 or scale == 0.0:
        return []
    dt = sample_time(t)
    neighbours = consecutive(t, dt)
    centres = np.flatnonzero(neighbours[:-1] & neighbours[1:]) + 1
    y = f[centres + 1] + f[centres - 1]
    x = f[centres]
    starts = _start_windows(y, x, tolerance * scale)
    dwells = []
    i = 0
    while True:
        # The next run starts at a window of triples that moves and keeps one recurrence.
        following = np.searchsorted(starts, i)
        if following == starts.size:
            break
        i = int(starts[following])
        fit = _recurrence(y[i:i + _START_TRIPLES], x[i:i + _START_TRIPLES])
        end = i + _START_TRIPLES
        while True:
            # Extend as far as the fit holds, refit on all of it, and extend again, so that a
            # start window on a flat stretch of the sinusoid cannot cut the run short.
            reach = _runs(y, x, tolerance * scale, end, centres.size, fit)
            if reach == end:
                break
            end = reach
            fit = _recurrence(y[i:end], x[i:end])
        dwells += _dwells_of_run(t, f, dt, centres[i] - 1, centres[end - 1] + 1, fit[0],
                                 tolerance * scale, neighbours)
        i = end
    return dwells


def _dwells_of_run(t, f, dt, first, last, slope, limit, neighbours):
    """Return the dwells of a run of one recurrence: itself, or its pieces between gaps."""
    omega = math.acos(min(max(0.5 * slope, -1.0), 1.0)) / dt
    if not omega > 0.0 or _whole_cycles(t[last] - t[first], omega) < MIN_CYCLES:
        return []  # a ramp, or too short to be a dwell (a smooth force is locally a sine)
    span = slice(first, last + 1)
    _, residual = _fit_sine(t[span], f[span], omega)
    if np.max(np.abs(residual)) <= _FIT_MARGIN * limit:
        groups = [(first, last + 1)]
    else:
        # The recurrence fixes the frequency and the offset, not the phase: a run across a gap
        # may join a stretch of no force, or a phase jump inside the gap, to the sinusoid.
        groups = _groups(t, f, omega, first, last, limit, neighbours)
    dwells = (_dwell(t, f, dt, low, high, omega, limit) for low, high in groups)
    return [dwell for dwell in dwells if dwell is not None]


def _groups(t, f, omega, first, last, limit, neighbours):
    """Return [low, high) of the stretches of a run between gaps that are one sinusoid."""
    gaps = np.flatnonzero(~neighbours[first:last]) + first
    bounds = [first] + [int(g) + 1 for g in gaps] + [last + 1]
    groups = []
    # The stretch being grown: [low, high, its sinusoid's coefficients, samples fitted].
    current = None
    for low, high in zip(bounds[:-1], bounds[1:]):
        if current is not None:
            # A piece joins the stretch before it if that stretch's sinusoid predicts it.
            origin, _, coefficients, fitted = current
            predicted = _sine_columns(omega, t[low:high] - t[origin]) @ coefficients
            if np.max(np.abs(f[low:high] - predicted)) <= _FIT_MARGIN * limit:
                current[1] = high
                if high - origin >= 2 * fitted:
                    current[2], _ = _fit_sine(t[origin:high], f[origin:high], omega)
                    current[3] = high - origin
                continue
            groups.append((origin, current[1]))
            current = None
        if high - low >= _START_TRIPLES + 2:
            coefficients, residual = _fit_sine(t[low:high], f[low:high], omega)
            if (np.max(np.abs(residual)) <= _FIT_MARGIN * limit
                    and math.hypot(coefficients[0], coefficients[1]) > limit):
                current = [low, high, coefficients, high - low]
    if current is not None:
        groups.append((current[0], current[1]))
    return groups


def _dwell(t, f, dt, low, high, omega, limit):
    """Return the Dwell of samples [low, high), or None if they are no whole sinusoid."""
    span = slice(low, high)
    omega = _refine_frequency(t[span], f[span], omega, dt)
    coefficients, residual = _fit_sine(t[span], f[span], omega)
    a, b, offset = (float(value) for value in coefficients)
    amplitude = math.hypot(a, b)
    duration = float(t[high - 1] - t[low])
    if (np.max(np.abs(residual)) > _FIT_MARGIN * limit or not amplitude > limit
            or _whole_cycles(duration, omega) < MIN_CYCLES):
        return None
    return Dwell(first=int(low), last=int(high - 1), frequency_hz=omega / (2.0 * math.pi),
                 amplitude=amplitude, offset=offset, start=float(t[low]),
                 stop=float(t[high - 1]))


def _whole_cycles(duration, omega):
    # The margin keeps a duration of exactly n periods, as rounding leaves it, at n.
    return math.floor(duration * omega / (2.0 * math.pi) + 1e-9)


def _fundamental(sigma, omega_squared, tau):
    """Return two free motions of poles sigma +- sqrt(-omega_squared), for any sign of it."""
    if omega_squared > 0.0:
        omega = math.sqrt(omega_squared)
        cosine, sine = np.cos(omega * tau), np.sin(omega * tau) / omega
    elif omega_squared < 0.0:
        rate = math.sqrt(-omega_squared)
        # cosh and sinh times exp(sigma tau), as exponentials of the two (real) poles, so
        # that neither overflows where their product does not.
        fast, slow = np.exp((sigma - rate) * tau), np.exp((sigma + rate) * tau)
        return 0.5 * (slow + fast), 0.5 * (slow - fast) / rate
    else:
        cosine, sine = np.ones_like(tau), tau
    decay = np.exp(sigma * tau)
    return decay * cosine, decay * sine


class _Window:
    """The samples of one dwell the steady state is fitted over."""

    def __init__(self, dwell, times, position, force, skip):
        period = 1.0 / dwell.frequency_hz
        duration = dwell.stop - dwell.start
        cycles = math.floor((duration - min(skip, 0.5 * duration)) / period + 1e-9)
        if cycles < MIN_CYCLES:
            cycles = math.floor(duration / period + 1e-9)
        self.dwell, self.cycles = dwell, cycles
        self.start = dwell.stop - cycles * period
        span = slice(dwell.first, dwell.last + 1)
        inside = times[span] >= self.start - 1e-9 * period
        self.times = times[span][inside]
        self.position, self.force = position[span][inside], force[span][inside]
        self.tau = self.times - self.start
        self.omega = 2.0 * math.pi * dwell.frequency_hz
        self.steady = _sine_columns(self.omega, self.tau)

    def design(self, sigma, omega_squared):
        return np.column_stack((self.steady, *_fundamental(sigma, omega_squared, self.tau)))

    def solve(self, sigma, omega_squared):
        design = self.design(sigma, omega_squared)
        # Columns scaled to unit norm: the transient's may be far smaller than the steady's.
        norms = np.linalg.norm(design, axis=0)
        norms[norms == 0.0] = 1.0
        solution, *_ = np.linalg.lstsq(design / norms, self.position, rcond=None)
        coefficients = solution / norms
        return coefficients, self.position - design @ coefficients


def _transient_start(poles):
    """Return (sigma, omega_d^2) of a pole pair: s = sigma +- sqrt(-omega_d^2)."""
    s1, s2 = (complex(s) for s in poles)
    half = 0.5 * (s1 - s2)
    return 0.5 * (s1 + s2).real, -(half * half).real


def measure_frequency_response(times, position, force, poles, model=None,
                               tolerance=DEFAULT_SINE_TOLERANCE):
    """
    Return the steady-state response of the position to the force at each dwell of a sweep.

    Parameters
    ----------
    times, position, force : array_like
        Stamps (s), coordinate (m or rad) and recorded effort (N or N*m) at each sample.
    poles : (complex, complex)
        A first guess of the system's poles, in 1/s (the ARX fit's): the transient's decay
        sets the skipped part of each dwell and starts the fit of the transient.
    model : (float, float, float) or None
        The recorded mass, stiffness and damping, for the model's values; None for none.
    tolerance : float
        As for :func:`find_dwells`.

    Returns
    -------
    FrequencyResponse
        A point per dwell that :func:`find_dwells` finds.

    Raises
    ------
    FrfError
        When the effort has no sinusoidal dwell.

    """
    from scipy.optimize import least_squares
    t, x, f = (np.asarray(a, dtype=float) for a in (times, position, force))
    dwells = find_dwells(t, f, tolerance)
    sigma, omega_squared = _transient_start(poles)
    skip = SETTLING_TIME_CONSTANTS / -sigma if sigma < 0.0 else math.inf
    if not dwells:
        raise FrfError('no frequency response: the recorded effort has no sinusoidal dwell of '
                       f'{MIN_CYCLES} whole cycle (a sweep, or a harmonic excitation, makes '
                       'them)')
    windows = [_Window(dwell, t, x, f, skip) for dwell in dwells]

    def misfit(parameters):
        return np.concatenate([w.solve(*parameters)[1] for w in windows])

    natural = max(abs(complex(s)) for s in poles) or 1.0
    start = np.array([sigma, omega_squared])
    result = least_squares(misfit, start, x_scale=[natural, natural ** 2], xtol=1e-15,
                           ftol=1e-15, gtol=1e-15)
    sigma, omega_squared = (float(value) for value in result.x)
    root = complex(np.sqrt(complex(-omega_squared)))
    points = []
    residuals = []
    for window in windows:
        coefficients, residual = window.solve(sigma, omega_squared)
        residuals.append(residual)
        force_fit, *_ = np.linalg.lstsq(window.steady, window.force, rcond=None)
        response = complex(coefficients[0], -coefficients[1])
        excitation = complex(force_fit[0], -force_fit[1])
        h = response / excitation
        frequency = window.dwell.frequency_hz
        modelled = receptance(*model, frequency) if model is not None else None
        if modelled is not None and not cmath.isfinite(modelled):
            modelled = None  # an undamped model at its natural frequency: no steady state
        points.append(FrfPoint(
            frequency_hz=frequency, magnitude=abs(h), phase=lag(h),
            model_magnitude=abs(modelled) if modelled is not None else None,
            model_phase=lag(modelled) if modelled is not None else None,
            force_amplitude=abs(excitation), cycles=int(window.cycles),
            fitted_from=float(window.start), fitted_to=float(window.dwell.stop)))
    residual = np.concatenate(residuals)
    return FrequencyResponse(points=tuple(points), dwells=tuple(dwells),
                             poles=(sigma + root, sigma - root),
                             rms_residual=float(np.sqrt(np.mean(residual ** 2))))
