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
Identification of an SDOF system from a sampled response, two ways.

- The logarithmic decrement over successive extrema of the free motion.
- A least-squares fit of the discrete second-order model
  x[k+1] = a1 x[k] + a2 x[k-1] + b1 f[k] + b2 f[k-1], whose poles z give s = ln(z)/dt. The
  f[k-1] term is the one the zero-order hold of the force puts in the exact discretisation;
  without it a forced record would bias a1 and a2. A free record has no force terms at all.
  The model is exact for a force held between samples (sdof/force); for the built-in continuous
  excitations its force terms are an approximation of order dt.

Both take samples on a uniform grid and tolerate gaps (dropped messages): only runs of
consecutive samples enter a peak spacing or a regression row.
"""

from dataclasses import dataclass
import math
from typing import Optional, Tuple

import numpy as np

from sdof_ros.physics.characteristics import Characteristics
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.system import SdofSystem

__all__ = [
    'ArxFit', 'consecutive', 'DecrementFit', 'DEFAULT_DAMPING_TOLERANCE', 'energy_decay',
    'Estimate', 'find_extrema', 'fit_arx', 'fit_decrement', 'free_segment',
    'IdentificationError', 'regression_rows', 'ROBUST_THRESHOLD', 'sample_time',
]

# Relative tolerance on zeta = 0 and |zeta| = 1 when naming the regime the data show: an
# estimate from data never lands exactly on 0 or 1.
DEFAULT_DAMPING_TOLERANCE = 1e-3

# A robust fit leaves out rows whose standardised one-step error exceeds this many robust
# standard deviations, by rounds of refits (at most _ROBUST_ROUNDS), each leaving out only
# the rows whose error predicted from the other rows is at least _ROBUST_FRACTION of the
# largest.
ROBUST_THRESHOLD = 6.0
_ROBUST_ROUNDS = 30
_ROBUST_FRACTION = 0.25
# A row whose own value is more than this share of its fitted value is unverifiable.
_MAX_LEVERAGE = 0.99

# Extrema smaller than this fraction of the largest are rounding noise, not motion.
_PEAK_FLOOR = 1e-9


class IdentificationError(ValueError):
    """The samples cannot identify a second-order system; the message says why."""


@dataclass(frozen=True)
class Estimate:
    """
    Modal quantities estimated by one method, with their spread (one standard deviation).

    Frequencies in rad/s; a quantity the estimate does not have is None.

    Parameters
    ----------
    method : str
        'arx' or 'log_decrement'.
    natural_frequency : float or None
        omega_n, rad/s.
    damping_ratio : float or None
        zeta.
    damped_frequency : float or None
        omega_d, rad/s.
    log_decrement : float or None
        delta, the logarithmic decrement per period.
    natural_frequency_spread, damping_ratio_spread : float or None
        One standard deviation of omega_n (rad/s) and of zeta.

    """

    method: str
    natural_frequency: Optional[float]
    damping_ratio: Optional[float]
    damped_frequency: Optional[float]
    log_decrement: Optional[float]
    natural_frequency_spread: Optional[float]
    damping_ratio_spread: Optional[float]


@dataclass(frozen=True)
class DecrementFit:
    """
    The logarithmic-decrement estimate and the extrema it came from.

    Parameters
    ----------
    estimate : Estimate
        omega_n, zeta, omega_d and delta, with their spreads.
    peak_times : ndarray
        Times of the extrema, s, refined between the samples.
    peak_values : ndarray
        The displacement at the extrema.
    half_cycles : ndarray of int
        Each extremum's index in half cycles from the first (a missed one leaves a gap).

    """

    estimate: Estimate
    peak_times: np.ndarray
    peak_values: np.ndarray
    half_cycles: np.ndarray


@dataclass(frozen=True)
class ArxFit:
    """
    The least-squares discrete model, its poles and the continuous system they imply.

    Parameters
    ----------
    estimate : Estimate
        omega_n, zeta, omega_d and delta, with the spreads of omega_n and zeta.
    characteristics : Characteristics
        characterize() of the unit-mass system k/m, c/m, with zeta = 0 and |zeta| = 1 snapped
        within the tolerance.
    coefficients : tuple of float
        (a1, a2, b1, b2); b1 and b2 are 0 when the record has no (varying) force.
    z_poles : tuple of complex
        The roots of z^2 - a1 z - a2.
    s_poles : tuple of complex
        s = ln(z) / dt, in 1/s.
    stiffness_per_mass : float
        k/m = s1 s2, in 1/s^2.
    damping_per_mass : float
        c/m = -(s1 + s2), in 1/s.
    static_compliance : float or None
        Static deflection per unit force, (b1 + b2) / (1 - a1 - a2): 1/k when forced; None
        for a free record.
    rms_residual : float
        Root mean square of the one-step prediction error, in the unit of the position.
    rows : int
        The regression rows used: runs of three consecutive samples (lag apart), less those
        left out as outliers.
    lag : int
        The step of the regression in samples; the poles are those of the step lag * dt.
    rejected_rows : int
        The rows a robust fit left out as outliers.

    """

    estimate: Estimate
    characteristics: Characteristics
    coefficients: Tuple[float, float, float, float]
    z_poles: Tuple[complex, complex]
    s_poles: Tuple[complex, complex]
    stiffness_per_mass: float
    damping_per_mass: float
    static_compliance: Optional[float]
    rms_residual: float
    rows: int
    lag: int = 1
    rejected_rows: int = 0


def sample_time(times):
    """
    Return the grid step: the median spacing of the stamps.

    Parameters
    ----------
    times : ndarray
        Stamps in s, increasing.

    Returns
    -------
    float
        The step in s.

    Raises
    ------
    IdentificationError
        With a single sample, or stamps that do not increase.

    """
    steps = np.diff(times)
    if steps.size == 0:
        raise IdentificationError('too little motion to identify anything: one sample')
    dt = float(np.median(steps))
    if not dt > 0.0:
        raise IdentificationError('the stamps do not increase: not a sampled response')
    return dt


def consecutive(times, dt):
    """
    Return, per spacing, whether the two samples are neighbours on the grid.

    Parameters
    ----------
    times : ndarray
        Stamps in s.
    dt : float
        The grid step in s (sample_time).

    Returns
    -------
    ndarray of bool, shape (len(times) - 1,)
        True where times[i + 1] - times[i] is dt, to within a nanosecond or 0.1 % of dt.

    """
    # Integer-ns stamps of k/rate differ from dt by at most a nanosecond.
    return np.abs(np.diff(times) - dt) <= max(2e-9, 1e-3 * dt)


def _modal(stiffness_per_mass, damping_per_mass, tolerance):
    """Return characterize() of the unit-mass system, with zeta = 0 snapped within tolerance."""
    c = damping_per_mass
    if stiffness_per_mass > 0.0 and abs(c) <= tolerance * 2.0 * math.sqrt(stiffness_per_mass):
        c = 0.0
    return characterize(SdofSystem(1.0, stiffness_per_mass, c), critical_tolerance=tolerance)


def regression_rows(times, lag=1):
    """
    Return the samples k whose x[k - lag], x[k] and x[k + lag] are on the grid, lag apart.

    Parameters
    ----------
    times : ndarray
        Stamps in s.
    lag : int
        The step of the regression, in samples.

    Returns
    -------
    dt : float
        The grid step in s (sample_time).
    rows : ndarray of int
        The indices k; a gap (dropped messages) leaves out every row that spans it.

    """
    t = np.asarray(times, dtype=float)
    dt = sample_time(t)
    if lag == 1:
        neighbours = consecutive(t, dt)
        return dt, np.flatnonzero(neighbours[:-1] & neighbours[1:]) + 1
    if t.size <= 2 * lag:
        return dt, np.empty(0, dtype=int)
    span = lag * dt
    tolerance = max(2e-9, 1e-3 * dt)
    before = np.abs(t[lag:-lag] - t[:-2 * lag] - span) <= tolerance
    after = np.abs(t[2 * lag:] - t[lag:-lag] - span) <= tolerance
    return dt, np.flatnonzero(before & after) + lag


def fit_arx(times, position, force, tolerance=DEFAULT_DAMPING_TOLERANCE, lag=1, robust=False):
    """
    Fit x[k+1] = a1 x[k] + a2 x[k-1] + b1 f[k] + b2 f[k-1] by least squares.

    Parameters
    ----------
    times, position, force : array_like
        Stamps (s), coordinate (m or rad) and applied force (N or N*m) at each sample.
    tolerance : float
        Relative tolerance for naming zeta = 0 and zeta = 1.
    lag : int
        Regress x[k + lag] on x[k], x[k - lag] (and f[k], f[k - lag]): the same exact model
        with the step lag * dt, better conditioned when the grid oversamples the motion. Exact
        for a free motion or a constant force; for a varying force only with lag 1.
    robust : bool
        Leave out, by rounds of refits, the rows whose one-step error is an outlier (more than
        ROBUST_THRESHOLD robust standard deviations, or rounding): rows that span a jump the
        record does not show, such as an impulse, a bump or a restart from a new state. Each
        round leaves out only the rows whose error, predicted from the other rows, is among
        the largest, and any row that alone determines a direction of the fit (leverage near
        1), which no other row can check.

    Returns
    -------
    ArxFit
        The coefficients, the poles and the continuous system they imply.

    Raises
    ------
    IdentificationError
        With too few rows, no motion, or poles no sampled second-order system has.

    Examples
    --------
    >>> import numpy as np
    >>> from sdof_ros.physics.offline import exact_response
    >>> from sdof_ros.physics.system import SdofSystem
    >>> rows = exact_response(SdofSystem(1.0, 100.0, 1.0), dt=0.01, steps=500, position=0.1)
    >>> fit = fit_arx(rows[:, 0], rows[:, 1], np.zeros(len(rows)))
    >>> round(fit.estimate.natural_frequency, 6), round(fit.estimate.damping_ratio, 6)
    (10.0, 0.05)

    """
    t, x, f = (np.asarray(a, dtype=float) for a in (times, position, force))
    dt, rows = regression_rows(t, lag)
    if rows.size < 8:
        raise IdentificationError(
            f'too little motion to identify anything: {rows.size} runs of three consecutive '
            'samples (at least 8 are needed)')
    scale = float(np.max(np.abs(x[rows])))
    if not np.ptp(x) > _PEAK_FLOOR * scale or scale == 0.0:
        raise IdentificationError(
            f'too little motion to identify anything: the position stays at {x[0]:.6g} '
            f'over {x.size} samples')
    columns = [x[rows], x[rows - lag]]
    forced = bool(np.any(f[rows] != 0.0) or np.any(f[rows - lag] != 0.0))
    varying = forced and bool(np.ptp(np.concatenate((f[rows], f[rows - lag]))) > 0.0)
    if forced:
        columns.append(f[rows])
    if varying:
        columns.append(f[rows - lag])
    design = np.column_stack(columns)
    target = x[rows + lag]
    # Column scaling keeps the conditioning test meaningful when force and motion differ by
    # orders of magnitude.
    norms = np.linalg.norm(design, axis=0)
    norms[norms == 0.0] = 1.0
    scaled = design / norms
    keep = np.ones(rows.size, dtype=bool)
    solution, leverage, triangle = _solve(scaled, target)
    theta = solution / norms
    floor = 64.0 * np.finfo(float).eps * scale
    for _ in range(_ROBUST_ROUNDS if robust else 0):
        error = np.abs(target - design @ theta)[keep]
        # 1 - h is the share of a row's own error a fit leaves in its residual: residuals are
        # standardised by its square root (a calibrated test for every row), and ranked by
        # the error of the row predicted by the fit of the others, error / (1 - h). A row
        # that spans a jump and alone shows a direction of the regressors (the fast mode of
        # an overdamped motion, just after a restart) pulls the fit onto itself: its residual
        # is small, its prediction from the others is not.
        complement = np.maximum(1.0 - leverage, np.finfo(float).eps)
        standardised = error / np.sqrt(complement)
        predicted = error / complement
        # The median absolute error over 0.6745 is the standard deviation of normal noise;
        # errors at the rounding of the position are never outliers.
        limit = max(ROBUST_THRESHOLD * float(np.median(standardised)) / 0.6745, floor)
        # A row that alone determines a direction of the regressors (leverage near 1) cannot
        # be checked by the others: the last row that spans a restart at the end of a
        # window of one decayed mode fits the second pole exactly, however wrong. It goes
        # too; what the others leave undetermined is then refused or has an honest spread.
        beyond = (standardised > limit) | (leverage > _MAX_LEVERAGE)
        if not np.any(beyond):
            break
        # Left out per round: the rows beyond the limit whose predicted error is also
        # comparable with the largest. A fit across a jump is biased, its errors on the good
        # rows grow with the motion, and in a decaying record (most of it small) the limit
        # alone would leave out the informative rows and keep a set that shows one mode. So
        # only the rows spanning the largest jumps go, and the refit shows the next.
        outliers = beyond & (predicted >= _ROBUST_FRACTION * float(np.max(predicted[beyond])))
        if np.count_nonzero(keep) - np.count_nonzero(outliers) < 8:
            break
        indices = np.flatnonzero(keep)
        keep[indices[outliers]] = False
        solution, leverage, triangle = _solve(scaled[keep], target[keep])
        theta = solution / norms
    residual = (target - design @ theta)[keep]
    a1, a2 = float(theta[0]), float(theta[1])
    b1 = float(theta[2]) if forced else 0.0
    b2 = float(theta[3]) if varying else 0.0

    step = lag * dt
    z_poles = _z_poles(a1, a2)
    s_poles, stiffness_per_mass, damping_per_mass = _continuous(z_poles, step)
    ch = _modal(stiffness_per_mass, damping_per_mass, tolerance)

    used = int(np.count_nonzero(keep))
    dof = max(used - design.shape[1], 1)
    # The solve is backward stable: its coefficients are exact for a design perturbed by
    # about eps of its norm, and float samples carry rounding of that order. For an exact
    # record that perturbation, not the residuals (at rounding), bounds the error, and it is
    # what a near-singular design (the second pole barely shown, one mode decayed) turns
    # into a large error: the residual variance is floored by it, conservatively.
    rounding = np.finfo(float).eps * float(np.linalg.norm(triangle, 2) * np.linalg.norm(solution))
    variance = max(float(residual @ residual) / dof, rounding ** 2)
    # (R^T R)^-1 from the triangle of design = QR, not the inverse of the normal matrix: that
    # squares the condition number, and its pseudo-inverse would drop the direction a record
    # barely determines (the second pole when one mode has decayed), reporting a spread
    # orders of magnitude below the error.
    inverse = np.linalg.pinv(triangle)
    covariance = variance * (inverse @ inverse.T) / np.outer(norms, norms)
    spreads = _spreads(a1, a2, step, covariance[:2, :2])

    gain_denominator = 1.0 - a1 - a2
    static_compliance = ((b1 + b2) / gain_denominator
                         if forced and gain_denominator != 0.0 else None)
    estimate = Estimate(
        method='arx', natural_frequency=ch.natural_frequency, damping_ratio=ch.damping_ratio,
        damped_frequency=ch.damped_frequency, log_decrement=ch.log_decrement,
        natural_frequency_spread=spreads[0], damping_ratio_spread=spreads[1])
    return ArxFit(
        estimate=estimate, characteristics=ch, coefficients=(a1, a2, b1, b2),
        z_poles=z_poles, s_poles=s_poles,
        stiffness_per_mass=stiffness_per_mass, damping_per_mass=damping_per_mass,
        static_compliance=static_compliance,
        rms_residual=float(np.sqrt(np.mean(residual ** 2))), rows=used, lag=lag,
        rejected_rows=int(rows.size - used))


def _solve(design, target):
    """
    Return the least-squares solution, the leverage of each row and R of design = QR.

    The leverage h (the diagonal of the hat matrix, the squared row norms of Q) is the share
    of a row's own value in its fitted value. A record that shows at most one mode is refused.
    """
    q, r = np.linalg.qr(design)
    # The singular values of the position columns are those of their block of R.
    singular = np.linalg.svd(r[:2, :2], compute_uv=False)
    if singular[-1] <= 1e-12 * singular[0]:
        raise IdentificationError(
            'too little motion to identify anything: x[k] and x[k-1] are proportional, so the '
            'record shows at most one mode')
    # Directions of the regressors the rows do not determine (a force column all zeros, or
    # two force columns equal once the one row of a step is left out) leave a column of Q
    # set by rounding, which would give some valid row a leverage near 1: the hat matrix is
    # built on the directions R's singular values show, with lstsq's usual cut-off.
    cutoff = max(design.shape) * np.finfo(float).eps
    rotation, strengths, _ = np.linalg.svd(r)
    basis = q @ rotation[:, strengths > cutoff * strengths[0]]
    solution, _, _, _ = np.linalg.lstsq(r, q.T @ target, rcond=cutoff)
    return solution, np.einsum('ij,ij->i', basis, basis), r


def _z_poles(a1, a2):
    """Return the roots of z^2 - a1 z - a2, refusing those no sampled oscillator has."""
    roots = np.roots([1.0, -a1, -a2])
    for z in roots:
        if abs(z) == 0.0:
            raise IdentificationError(
                'a pole at z = 0: the data are not a sampled second-order response')
        if abs(z.imag) <= 1e-12 * abs(z) and z.real < 0.0:
            raise IdentificationError(
                f'a pole on the negative real axis (z = {z.real:.6g}): the motion is sampled '
                'below twice its frequency, or is not a second-order response')
    if abs(roots[0].imag) <= 1e-12 * abs(roots[0]):
        roots = roots.real.astype(complex)
    first, second = sorted(roots, key=lambda z: (z.real, z.imag))
    return complex(first), complex(second)


def _continuous(z_poles, dt):
    """Return the poles s = ln(z)/dt, and k/m = s1 s2 and c/m = -(s1 + s2) they imply."""
    s1, s2 = (complex(np.log(complex(z))) / dt for z in z_poles)
    return (s1, s2), float((s1 * s2).real), float(-(s1 + s2).real)


def _natural_and_ratio(a1, a2, dt):
    """Return (omega_n, zeta) of the continuous system behind a1, a2; NaN where undefined."""
    _, stiffness_per_mass, damping_per_mass = _continuous(np.roots([1.0, -a1, -a2]), dt)
    if not stiffness_per_mass > 0.0:
        return math.nan, math.nan
    omega = math.sqrt(stiffness_per_mass)
    return omega, damping_per_mass / (2.0 * omega)


def _spreads(a1, a2, dt, covariance):
    """Return the standard deviations of omega_n and zeta, by first-order propagation."""
    centre = np.array(_natural_and_ratio(a1, a2, dt))
    if not np.all(np.isfinite(centre)):
        return None, None
    jacobian = np.empty((2, 2))
    for column, (da1, da2) in enumerate(((1.0, 0.0), (0.0, 1.0))):
        h = 1e-7 * max(abs(a1 if da1 else a2), 1e-3)
        shifted = np.array(_natural_and_ratio(a1 + h * da1, a2 + h * da2, dt))
        jacobian[:, column] = (shifted - centre) / h
    variance = np.einsum('ij,jk,ik->i', jacobian, covariance, jacobian)
    return tuple(float(math.sqrt(max(v, 0.0))) for v in variance)


def free_segment(force):
    """
    Return the index where the force last changed: the motion after it is free.

    Parameters
    ----------
    force : array_like
        The applied force at each sample.

    Returns
    -------
    int
        The first sample of the last run of equal forces; 0 if the force never changes.

    """
    f = np.asarray(force, dtype=float)
    changes = np.flatnonzero(f[1:] != f[:-1])
    return int(changes[-1] + 1) if changes.size else 0


def find_extrema(times, displacement, dt):
    """
    Return (times, values) of the extrema of a sampled displacement, refined by a parabola.

    Maxima above zero and minima below it, each from three consecutive samples; the parabola
    through them puts the extremum between the samples. Extrema smaller than a billionth of
    the largest are left out as rounding noise.

    Parameters
    ----------
    times : array_like
        Stamps in s.
    displacement : array_like
        The displacement from the equilibrium.
    dt : float
        The grid step in s (sample_time).

    Returns
    -------
    times : ndarray
        The refined times of the extrema, in s.
    values : ndarray
        The refined displacement at each.

    """
    t, y = np.asarray(times, dtype=float), np.asarray(displacement, dtype=float)
    if y.size < 3:
        return np.empty(0), np.empty(0)
    neighbours = consecutive(t, dt)
    left, middle, right = y[:-2], y[1:-1], y[2:]
    peak = ((middle > left) & (middle >= right) & (middle > 0.0)) | (
        (middle < left) & (middle <= right) & (middle < 0.0))
    peak &= neighbours[:-1] & neighbours[1:]
    index = np.flatnonzero(peak) + 1
    y0, y1, y2 = y[index - 1], y[index], y[index + 1]
    curvature = y0 - 2.0 * y1 + y2
    flat = curvature == 0.0
    offset = np.where(flat, 0.0, 0.5 * (y0 - y2) / np.where(flat, 1.0, curvature))
    values = y1 - 0.25 * (y0 - y2) * offset
    keep = np.abs(values) > _PEAK_FLOOR * np.max(np.abs(values), initial=0.0)
    return (t[index] + offset * dt)[keep], values[keep]


def fit_decrement(times, displacement):
    """
    Estimate zeta and omega_n from the logarithmic decrement of successive extrema.

    Successive extrema of a free damped oscillation are half a damped period apart and their
    magnitudes fall by exp(delta / 2) each. ln|peak| and peak time are fitted against the
    half-cycle index by least squares: the slopes give -delta/2 and T_d/2. The spread is the
    standard deviation of the decrement between neighbouring extrema.

    Parameters
    ----------
    times, displacement : array_like
        Stamps (s) and the displacement from the equilibrium.

    Returns
    -------
    DecrementFit
        The estimate and the extrema it came from.

    Raises
    ------
    IdentificationError
        With fewer than three extrema: the motion does not oscillate, or the record is shorter
        than a period.

    """
    t = np.asarray(times, dtype=float)
    dt = sample_time(t)
    peak_times, peak_values = find_extrema(t, displacement, dt)
    if peak_times.size < 3:
        raise IdentificationError(
            f'{peak_times.size} extrema: no oscillation to take a logarithmic decrement of')
    gaps = np.diff(peak_times)
    half_period = float(np.median(gaps))
    steps = np.rint(gaps / half_period).astype(int)
    if np.any(steps < 1):
        raise IdentificationError('extrema closer than half a period: not a free oscillation')
    half_cycles = np.concatenate(([0], np.cumsum(steps)))
    logs = np.log(np.abs(peak_values))
    slope, _ = np.polyfit(half_cycles, logs, 1)
    half_period, _ = np.polyfit(half_cycles, peak_times, 1)
    delta = -2.0 * float(slope)
    per_pair = -2.0 * np.diff(logs) / steps
    zeta = delta / math.sqrt(4.0 * math.pi ** 2 + delta ** 2)
    damped = math.pi / float(half_period)
    natural = damped / math.sqrt(1.0 - zeta ** 2)
    # Three or more extrema give two or more neighbour pairs, so both spreads exist.
    delta_spread = float(np.std(per_pair, ddof=1))
    four_pi_squared = 4.0 * math.pi ** 2
    zeta_spread = delta_spread * four_pi_squared / (four_pi_squared + delta ** 2) ** 1.5
    period_spread = 2.0 * float(np.std(gaps / steps, ddof=1))
    natural_spread = natural * math.hypot(period_spread / (2.0 * half_period),
                                          zeta * zeta_spread / (1.0 - zeta ** 2))
    estimate = Estimate(
        method='log_decrement', natural_frequency=natural, damping_ratio=zeta,
        damped_frequency=damped, log_decrement=delta,
        natural_frequency_spread=natural_spread, damping_ratio_spread=zeta_spread)
    return DecrementFit(estimate=estimate, peak_times=peak_times, peak_values=peak_values,
                        half_cycles=half_cycles)


def energy_decay(times, energy, period=None):
    """
    Fit ln E(t) by least squares: the rate at which the stored energy decays.

    For a lightly damped oscillator E falls as exp(-2 zeta omega_n t) on average. Samples with
    no stored energy are left out; with fewer than two samples that store energy, all three
    results are None.

    Parameters
    ----------
    times : array_like
        Stamps in s.
    energy : array_like
        The stored (kinetic + potential) energy at each sample, in J.
    period : float or None
        A period in s, for the fraction lost per period.

    Returns
    -------
    rate : float or None
        The decay rate in 1/s.
    loss : float or None
        The fraction of the energy lost per period; None without a period.
    initial : float or None
        E(t_0) in J: the fitted line's value at the first sample, for drawing it.

    """
    t, e = np.asarray(times, dtype=float), np.asarray(energy, dtype=float)
    keep = e > 0.0
    if np.count_nonzero(keep) < 2:
        return None, None, None
    slope, intercept = np.polyfit(t[keep] - t[0], np.log(e[keep]), 1)
    rate = -float(slope)
    loss = None if period is None else 1.0 - math.exp(-rate * period)
    return rate, loss, math.exp(float(intercept))
