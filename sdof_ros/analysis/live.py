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
Identification from a live state stream: a sliding window of samples and a robust fit of it.

The diagnostics node appends each JointState sample to a StateWindow (preallocated ring
buffers, nothing allocated per message) and about once a second calls observe() on the latest
window: the exact discrete model of `analyze` (identification.fit_arx), fitted robustly so
that the rows spanning a kick the node never saw (an impulse, a bump, a restart from a new
state) are left out rather than averaged in. observed_assessment() adds what was observed,
and whether it matches the model by the rule of ``analyze --tolerance``, to an Assessment.
"""

from dataclasses import dataclass
from dataclasses import replace
import math
from typing import Optional

import numpy as np

from sdof_ros.analysis.bag import Status
from sdof_ros.analysis.identification import DEFAULT_DAMPING_TOLERANCE
from sdof_ros.analysis.identification import fit_arx
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.report import compare
from sdof_ros.analysis.report import DEFAULT_MISMATCH_TOLERANCE
from sdof_ros.physics.assessment import WARN
from sdof_ros.physics.characteristics import format_number

__all__ = [
    'DEFAULT_IDENTIFICATION_WINDOW', 'INSUFFICIENT_MOTION', 'MIN_SAMPLES', 'MODEL_KEYS',
    'Observation', 'OBSERVED_KEYS', 'observe', 'observed_assessment', 'observed_key_values',
    'StateWindow', 'WINDOW_CAPACITY',
]

DEFAULT_IDENTIFICATION_WINDOW = 10.0  # s
# Samples a window holds at most: 20 s at 10 kHz, 4.8 MB of buffers.
WINDOW_CAPACITY = 200_000
# Fewer samples than this in the window identify nothing.
MIN_SAMPLES = 30
INSUFFICIENT_MOTION = 'insufficient_motion'
OBSERVED_KEYS = (
    'observed_natural_frequency', 'observed_damping_ratio', 'observed_regime',
    'observed_natural_frequency_spread', 'observed_damping_ratio_spread', 'observed_samples',
    'observed_mass', 'observed_stiffness', 'observed_damping')
MODEL_KEYS = ('model_mismatch',)

# The regression step is chosen so that one step advances the motion by about this phase
# (rad): about 10 steps per period, well inside the Nyquist limit. Oversampled regressors
# x[k], x[k-1] are nearly equal, and noise on them would bias the fit.
_PHASE_PER_STEP = 2.0 * math.pi / 10.0
# A one-step error below this fraction of the motion is rounding, not noise: the fit at the
# stream's own step is then exact and kept.
_CLEAN_RESIDUAL = 1e-9
# The motion (standard deviation of the position) must exceed the one-step prediction error
# this many times, or it has decayed into rounding or noise.
_MOTION_TO_RESIDUAL = 20.0
# Spreads (one standard deviation) above these are no estimate: relative to omega_n, and to
# max(|zeta|, 0.1) for zeta.
_MAX_RELATIVE_SPREAD = 0.05


class StateWindow:
    """
    The latest samples of one joint: stamps, positions and efforts in ring buffers.

    A stamp not after the previous one is not a new sample: an equal one is dropped, an
    earlier one (a simulation restarted at 0) starts the window afresh.

    Parameters
    ----------
    capacity : int
        Samples kept at most; older ones are overwritten.

    """

    def __init__(self, capacity=WINDOW_CAPACITY):
        self._stamps = np.zeros(capacity, dtype=np.int64)
        self._position = np.zeros(capacity)
        self._effort = np.zeros(capacity)
        self._capacity = capacity
        self._next = 0
        self._count = 0
        self._last = None

    def __len__(self):
        """Return the number of samples held."""
        return self._count

    def clear(self):
        """Forget every sample."""
        self._next = 0
        self._count = 0
        self._last = None

    def append(self, stamp_ns, position, effort):
        """
        Add one sample.

        Parameters
        ----------
        stamp_ns : int
            Its stamp in ns.
        position : float
            The joint's position.
        effort : float
            The applied force (0 where the stream has none).

        """
        if self._last is not None and stamp_ns <= self._last:
            if stamp_ns == self._last:
                return
            self.clear()
        index = self._next
        self._stamps[index] = stamp_ns
        self._position[index] = position
        self._effort[index] = effort
        self._next = index + 1 if index + 1 < self._capacity else 0
        if self._count < self._capacity:
            self._count += 1
        self._last = stamp_ns

    def latest(self, duration):
        """
        Return the samples of the last duration seconds of stamps, oldest first.

        Parameters
        ----------
        duration : float
            The window in s, back from the latest stamp.

        Returns
        -------
        times : ndarray
            Stamps in s from the first returned one.
        position, effort : ndarray
            The samples at those stamps (copies).

        """
        if self._count < self._capacity:
            order = slice(0, self._count)
            stamps, position, effort = (a[order] for a in (
                self._stamps, self._position, self._effort))
        else:
            stamps, position, effort = (np.concatenate((a[self._next:], a[:self._next]))
                                        for a in (self._stamps, self._position, self._effort))
        if stamps.size == 0:
            return np.empty(0), np.empty(0), np.empty(0)
        start = int(np.searchsorted(stamps, stamps[-1] - int(duration * 1e9), side='left'))
        stamps = stamps[start:]
        return ((stamps - stamps[0]) * 1e-9, np.array(position[start:]),
                np.array(effort[start:]))


@dataclass(frozen=True)
class Observation:
    """
    What a window of the motion shows; every number None when it shows too little.

    Parameters
    ----------
    regime : str
        The identified damping regime (the vocabulary of the model's ``regime``), or
        INSUFFICIENT_MOTION.
    samples : int
        Samples in the window.
    natural_frequency, damping_ratio : float or None
        omega_n (rad/s) and zeta identified.
    natural_frequency_spread, damping_ratio_spread : float or None
        Their standard deviations.
    mass, stiffness, damping : float or None
        m, k and c, with a force in the window (from the static compliance); else None.
    reason : str
        Why the motion is insufficient; empty otherwise.
    characteristics : Characteristics or None
        The identified unit-mass system, for the comparison with the model.

    """

    regime: str
    samples: int
    natural_frequency: Optional[float] = None
    damping_ratio: Optional[float] = None
    natural_frequency_spread: Optional[float] = None
    damping_ratio_spread: Optional[float] = None
    mass: Optional[float] = None
    stiffness: Optional[float] = None
    damping: Optional[float] = None
    reason: str = ''
    characteristics: Optional[object] = None

    @property
    def sufficient(self):
        """Return whether the motion identified the system."""
        return self.regime != INSUFFICIENT_MOTION


def _resolving_lag(position, limit):
    """
    Return the smallest lag over which the motion moves by about a tenth of a period.

    Model-free, so that noise cannot mislead it: the root mean square of x[k + lag] - x[k]
    over the standard deviation of x is 2 sin(omega lag dt / 2) for a sinusoid.
    """
    spread = float(np.std(position))
    if not spread > 0.0:
        return 1
    wanted = 2.0 * math.sin(_PHASE_PER_STEP / 2.0)
    lag = 1
    while lag < limit:
        moved = position[lag:] - position[:-lag]
        if math.sqrt(float(np.mean(moved * moved))) >= wanted * spread:
            return lag
        lag = max(lag + 1, int(lag * 1.25))
    return limit


def _robust_fit(times, position, force, tolerance, varying):
    """Return the robust fit, at a lag that resolves the motion unless the force varies."""
    if varying:
        # A varying force is modelled exactly only step by step.
        return fit_arx(times, position, force, tolerance, robust=True)
    try:
        fit = fit_arx(times, position, force, tolerance, robust=True)
        # No noise to speak of (a simulation): the step of the stream is exact.
        if fit.rms_residual <= _CLEAN_RESIDUAL * float(np.std(position)):
            return fit
    except IdentificationError:
        pass
    lag = _resolving_lag(position, max(1, times.size // 10))
    return fit_arx(times, position, force, tolerance, lag=lag, robust=True)


def _insufficient(samples, reason):
    return Observation(regime=INSUFFICIENT_MOTION, samples=samples, reason=reason)


def observe(times, position, force, tolerance=DEFAULT_DAMPING_TOLERANCE):
    """
    Identify omega_n and zeta (and m, k, c with a force) from a window of samples.

    The exact discrete model of fit_arx, fitted robustly (rows spanning a jump left out); for
    a free motion or a constant force at a regression step over which the motion moves by
    about a tenth of a period (chosen from the samples, not from a fit), so that an
    oversampled stream does not turn sensor noise into bias.

    Parameters
    ----------
    times, position, force : array_like
        Stamps (s), position and applied force of the window, oldest first; gaps (dropped
        messages) are left out as analyze leaves them out.
    tolerance : float
        Relative tolerance for naming zeta = 0 and zeta = 1.

    Returns
    -------
    Observation
        INSUFFICIENT_MOTION, with the reason, when the window holds fewer than MIN_SAMPLES,
        when no second-order model fits, when the motion is not 20 times the one-step
        prediction error (decayed into rounding or noise), or when a spread exceeds 5 % of
        omega_n or of max(|zeta|, 0.1).

    Examples
    --------
    >>> import numpy as np
    >>> from sdof_ros.physics.offline import exact_response
    >>> from sdof_ros.physics.system import SdofSystem
    >>> rows = exact_response(SdofSystem(2.0, 200.0, 4.0), dt=0.001, steps=5000, position=0.1)
    >>> seen = observe(rows[:, 0], rows[:, 1], np.zeros(len(rows)))
    >>> seen.regime, round(seen.natural_frequency, 6), round(seen.damping_ratio, 6)
    ('underdamped', 10.0, 0.1)

    """
    t, x, f = (np.asarray(a, dtype=float) for a in (times, position, force))
    samples = int(t.size)
    if samples < MIN_SAMPLES:
        return _insufficient(samples, f'{samples} samples in the window (at least '
                                      f'{MIN_SAMPLES} are needed)')
    varying = bool(np.ptp(f) > 0.0)
    try:
        fit = _robust_fit(t, x, f, tolerance, varying)
    except IdentificationError as error:
        return _insufficient(samples, str(error))
    motion = float(np.std(x))
    if not motion > _MOTION_TO_RESIDUAL * fit.rms_residual:
        return _insufficient(samples, 'the motion has decayed into rounding or noise')
    estimate = fit.estimate
    omega, zeta = estimate.natural_frequency, estimate.damping_ratio
    omega_spread, zeta_spread = estimate.natural_frequency_spread, estimate.damping_ratio_spread
    if omega is not None and (omega_spread is None
                              or omega_spread > _MAX_RELATIVE_SPREAD * omega
                              or zeta_spread > _MAX_RELATIVE_SPREAD * max(abs(zeta), 0.1)):
        return _insufficient(samples, 'the window shows too little of the motion')
    mass = stiffness = damping = None
    compliance = fit.static_compliance
    if compliance and fit.stiffness_per_mass != 0.0:
        stiffness = 1.0 / compliance
        mass = stiffness / fit.stiffness_per_mass
        damping = mass * fit.damping_per_mass
        if not mass > 0.0:
            mass = stiffness = damping = None
    return Observation(
        regime=fit.characteristics.regime, samples=samples, natural_frequency=omega,
        damping_ratio=zeta, natural_frequency_spread=omega_spread,
        damping_ratio_spread=zeta_spread, mass=mass, stiffness=stiffness, damping=damping,
        characteristics=fit.characteristics)


def observed_key_values(observation):
    """
    Return the observed_* key-values of an observation.

    Parameters
    ----------
    observation : Observation
        What the window showed.

    Returns
    -------
    tuple of (str, str)
        OBSERVED_KEYS with plain numeric strings, 'undefined' where a number does not exist.

    """
    o = observation
    numbers = (o.natural_frequency, o.damping_ratio)
    spreads = (o.natural_frequency_spread, o.damping_ratio_spread)
    values = ([format_number(v) for v in numbers] + [o.regime]
              + [format_number(v) for v in spreads] + [str(o.samples)]
              + [format_number(v) for v in (o.mass, o.stiffness, o.damping)])
    return tuple(zip(OBSERVED_KEYS, values))


def _mismatches(observation, assessment, tolerance):
    """Return the quantities (omega_n, zeta) that differ by the rule of analyze --tolerance."""
    status = Status(stamp_ns=0, name='', hardware_id='', level=assessment.level,
                    values=dict(assessment.key_values))
    found = compare(observation.characteristics, status, 1, tolerance)
    return tuple(name for name in found.mismatches
                 if name in ('natural_frequency', 'damping_ratio'))


def _short(value):
    """Return a number with six significant digits for a message, or 'undefined'."""
    try:
        return f'{float(value):.6g}'
    except (TypeError, ValueError):
        return 'undefined'


def observed_assessment(assessment, observation, tolerance=DEFAULT_MISMATCH_TOLERANCE,
                        with_model=True):
    """
    Return an Assessment with what was observed added, and the model mismatch rule applied.

    Parameters
    ----------
    assessment : Assessment
        The model's, from sdof_ros.physics.assessment.assess.
    observation : Observation
        What the window showed.
    tolerance : float
        Relative difference in omega_n or zeta beyond which observed and model mismatch (for
        a model zeta below 0.01, the absolute difference beyond tolerance x 0.01): the rule of
        ``analyze --tolerance``.
    with_model : bool
        Whether the assessment is of the model of what moves (a target); without it
        model_mismatch is 'undefined': there is no model to compare with.

    Returns
    -------
    Assessment
        The observed_* keys and model_mismatch appended: 'undefined' without a model, 'true'
        when the observation differs from the model, else 'false' (an insufficient motion
        included: it shows no mismatch); on a mismatch the level at least WARN and the
        message saying so.

    """
    pairs = list(assessment.key_values) + list(observed_key_values(observation))
    if not with_model:
        pairs.append(('model_mismatch', 'undefined'))
        return replace(assessment, key_values=tuple(pairs))
    if not observation.sufficient:
        # No evidence of a mismatch: the motion shows nothing that differs from the model.
        pairs.append(('model_mismatch', 'false'))
        return replace(assessment, key_values=tuple(pairs))
    differing = _mismatches(observation, assessment, tolerance)
    pairs.append(('model_mismatch', 'true' if differing else 'false'))
    if not differing:
        return replace(assessment, key_values=tuple(pairs))
    model = dict(assessment.key_values)
    observed = {'natural_frequency': observation.natural_frequency,
                'damping_ratio': observation.damping_ratio}
    words = {'natural_frequency': 'omega_n', 'damping_ratio': 'zeta'}
    details = ', '.join(f'{words[name]} {_short(observed[name])} observed, '
                        f'{_short(model.get(name))} modelled' for name in differing)
    return replace(assessment, level=max(assessment.level, WARN),
                   message=f'{assessment.message}; model mismatch ({details})',
                   key_values=tuple(pairs))
