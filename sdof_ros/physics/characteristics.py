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
Damping regime, stability and modal characteristics of an SDOF system.

:func:`characterize` works them out from m, k and c; :meth:`Characteristics.fields` is their one
serialisation, which describe --json and analyze --json (:meth:`Characteristics.as_dict`) and
the /diagnostics key-values (:func:`key_values`) all print.
"""

from dataclasses import dataclass
import math
from typing import Optional, Tuple

__all__ = [
    'ASYMPTOTICALLY_STABLE', 'Characteristics', 'characterize', 'CRITICALLY_DAMPED',
    'DEFAULT_CRITICAL_TOLERANCE', 'FIELDS', 'format_number', 'key_values', 'MARGINALLY_STABLE',
    'MASS_DEPENDENT_FIELDS', 'NEGATIVE_STIFFNESS', 'NEGATIVELY_DAMPED', 'NO_RESTORING_FORCE',
    'OVERDAMPED', 'UNDAMPED', 'UNDERDAMPED', 'UNSTABLE_DIVERGENCE', 'UNSTABLE_FLUTTER',
]

# Regimes, as published on sdof/regime and in /diagnostics.
UNDAMPED = 'undamped'
UNDERDAMPED = 'underdamped'
CRITICALLY_DAMPED = 'critically_damped'
OVERDAMPED = 'overdamped'
NEGATIVELY_DAMPED = 'negatively_damped'
NO_RESTORING_FORCE = 'no_restoring_force'
NEGATIVE_STIFFNESS = 'negative_stiffness'

# Stability classes, decided from the poles.
ASYMPTOTICALLY_STABLE = 'asymptotically_stable'
MARGINALLY_STABLE = 'marginally_stable'
UNSTABLE_FLUTTER = 'unstable_flutter'
UNSTABLE_DIVERGENCE = 'unstable_divergence'

DEFAULT_CRITICAL_TOLERANCE = 1e-9

# The serialised characteristics, in the order describe --json, analyze --json and /diagnostics
# list them.
FIELDS = ('natural_frequency', 'natural_frequency_hz', 'period', 'damping_ratio',
          'critical_damping', 'damped_frequency', 'log_decrement', 'quality_factor', 'regime',
          'stability', 'poles')
# Fields that need the mass itself, not only k/m and c/m: a motion identifies a system only per
# unit mass, so what is identified from one leaves them out.
MASS_DEPENDENT_FIELDS = ('critical_damping',)

_REGIME_WORDS = {
    UNDAMPED: 'undamped: oscillates forever at the natural frequency',
    UNDERDAMPED: 'underdamped: decaying oscillation',
    CRITICALLY_DAMPED: 'critically damped: fastest return without oscillation',
    OVERDAMPED: 'overdamped: slow return without oscillation',
    NEGATIVELY_DAMPED: 'negatively damped: self-excited, the motion grows',
    NO_RESTORING_FORCE: 'no restoring force: zero stiffness, no natural frequency',
    NEGATIVE_STIFFNESS: 'negative stiffness: the spring pushes away from equilibrium',
}


@dataclass(frozen=True)
class Characteristics:
    """
    What the coefficients say about the free motion.

    Quantities that do not exist for the system (the natural frequency of a system with no
    positive stiffness, the damped frequency of an overdamped one) are None, never NaN.
    Frequencies are in rad/s unless the name ends in _hz; times in s.

    Parameters
    ----------
    mass, stiffness, damping : float
        The coefficients m, k, c characterised, in the units of the coordinate.
    regime : str
        One of the regime constants of this module (UNDERDAMPED, ...).
    stability : str
        One of the stability constants of this module (ASYMPTOTICALLY_STABLE, ...).
    poles : tuple of complex
        The two roots of m s^2 + c s + k, in 1/s.
    natural_frequency : float or None
        omega_n = sqrt(k/m), rad/s; None unless k > 0.
    natural_frequency_hz : float or None
        omega_n / (2 pi), Hz.
    period : float or None
        The undamped period 2 pi / omega_n, s.
    damping_ratio : float or None
        zeta = c / (2 sqrt(k m)); None unless k > 0.
    critical_damping : float or None
        c_c = 2 sqrt(k m), in the units of the damping.
    damped_frequency : float or None
        omega_d = omega_n sqrt(1 - zeta^2), rad/s; None unless |zeta| < 1.
    log_decrement : float or None
        delta = 2 pi zeta omega_n / omega_d, the log of the ratio of successive peaks.
    quality_factor : float or None
        Q = 1 / (2 zeta); None unless zeta > 0.

    """

    mass: float
    stiffness: float
    damping: float
    regime: str
    stability: str
    poles: Tuple[complex, complex]
    natural_frequency: Optional[float]
    natural_frequency_hz: Optional[float]
    period: Optional[float]
    damping_ratio: Optional[float]
    critical_damping: Optional[float]
    damped_frequency: Optional[float]
    log_decrement: Optional[float]
    quality_factor: Optional[float]

    @property
    def description(self):
        """Return the regime and stability in words, for people."""
        return f'{_REGIME_WORDS[self.regime]}; {self.stability.replace("_", " ")}'

    def fields(self, per_unit_mass=False):
        """
        Return the serialised characteristics as ordered (name, value) pairs.

        Parameters
        ----------
        per_unit_mass : bool
            True for a system known only per unit mass (identified from its motion): the
            MASS_DEPENDENT_FIELDS, which would be those of a unit mass, are left out.

        Returns
        -------
        list of (str, object)
            FIELDS in order; values are float or None, str for regime and stability, and a
            tuple of complex for the poles.

        """
        left_out = MASS_DEPENDENT_FIELDS if per_unit_mass else ()
        return [(name, getattr(self, name)) for name in FIELDS if name not in left_out]

    def as_dict(self, per_unit_mass=False):
        """
        Return the serialised characteristics as a JSON-ready dict.

        Parameters
        ----------
        per_unit_mass : bool
            As for :meth:`fields`.

        Returns
        -------
        dict
            The :meth:`fields` in order, None for null, each pole as [real, imag] in 1/s.

        """
        return {name: [[pole.real, pole.imag] for pole in value] if name == 'poles' else value
                for name, value in self.fields(per_unit_mass)}


def _real_roots(mass, damping, stiffness):
    """Return the real roots of m s^2 + c s + k (discriminant >= 0), free of cancellation."""
    root = math.sqrt(max(damping * damping - 4.0 * mass * stiffness, 0.0))
    half_sum = -0.5 * (damping + math.copysign(root, damping))
    if half_sum == 0.0:
        return 0.0, 0.0
    first, second = half_sum / mass, stiffness / half_sum
    return (first, second) if first <= second else (second, first)


def characterize(system, critical_tolerance=DEFAULT_CRITICAL_TOLERANCE):
    """
    Return the regime, stability, poles and modal quantities of a system.

    Parameters
    ----------
    system : SdofSystem
        The system to characterise.
    critical_tolerance : float
        Relative tolerance on |damping ratio| = 1 below which the system counts as critically
        damped: 2*sqrt(k*m) computed in floating point rarely lands on exactly 1.

    Returns
    -------
    Characteristics

    """
    m, k, c = system.mass, system.stiffness, system.damping
    natural_frequency = natural_frequency_hz = period = None
    damping_ratio = critical_damping = damped_frequency = None
    log_decrement = quality_factor = None

    if k > 0.0:
        natural_frequency = math.sqrt(k / m)
        natural_frequency_hz = natural_frequency / (2.0 * math.pi)
        period = 2.0 * math.pi / natural_frequency
        critical_damping = 2.0 * math.sqrt(k * m)
        damping_ratio = c / critical_damping
        repeated = math.isclose(abs(damping_ratio), 1.0, rel_tol=critical_tolerance)
        if abs(damping_ratio) < 1.0 and not repeated:
            damped_frequency = natural_frequency * math.sqrt(1.0 - damping_ratio ** 2)
            decay_rate = damping_ratio * natural_frequency
            poles = (complex(-decay_rate, damped_frequency),
                     complex(-decay_rate, -damped_frequency))
            log_decrement = 2.0 * math.pi * decay_rate / damped_frequency
        elif repeated:
            pole = -c / (2.0 * m)
            poles = (complex(pole), complex(pole))
        else:
            poles = tuple(complex(s) for s in _real_roots(m, c, k))
        if damping_ratio > 0.0:
            quality_factor = 1.0 / (2.0 * damping_ratio)

        if c < 0.0:
            regime = NEGATIVELY_DAMPED
        elif c == 0.0:
            regime = UNDAMPED
        elif repeated:
            regime = CRITICALLY_DAMPED
        elif damping_ratio < 1.0:
            regime = UNDERDAMPED
        else:
            regime = OVERDAMPED

        if c > 0.0:
            stability = ASYMPTOTICALLY_STABLE
        elif c == 0.0:
            stability = MARGINALLY_STABLE
        elif damped_frequency is not None:
            stability = UNSTABLE_FLUTTER
        else:
            stability = UNSTABLE_DIVERGENCE
    else:
        poles = tuple(complex(s) for s in _real_roots(m, c, k))
        regime = NO_RESTORING_FORCE if k == 0.0 else NEGATIVE_STIFFNESS
        # A zero pole is simple only when damping supplies the other, stable one; the double
        # zero pole of a free mass lets position drift linearly with any initial velocity.
        if k == 0.0 and c > 0.0:
            stability = MARGINALLY_STABLE
        else:
            stability = UNSTABLE_DIVERGENCE

    return Characteristics(
        mass=m, stiffness=k, damping=c, regime=regime, stability=stability, poles=poles,
        natural_frequency=natural_frequency, natural_frequency_hz=natural_frequency_hz,
        period=period, damping_ratio=damping_ratio, critical_damping=critical_damping,
        damped_frequency=damped_frequency, log_decrement=log_decrement,
        quality_factor=quality_factor)


def format_number(value):
    """
    Return a quantity as a plain numeric string, or 'undefined' when it does not exist.

    Parameters
    ----------
    value : float or None
        The quantity.

    Returns
    -------
    str
        repr of the float (it reads back exactly), or 'undefined' for None.

    """
    # A quantity that over- or underflowed double precision is as good as not there.
    if value is None or not math.isfinite(value):
        return 'undefined'
    return repr(float(value))


def _key_value(name, value):
    if name == 'poles':
        return ' '.join(f'{p.real!r}{p.imag:+}j' for p in value)
    return value if isinstance(value, str) else format_number(value)


def key_values(characteristics):
    """
    Return (key, value) string pairs for a diagnostic_msgs/DiagnosticStatus.

    Numbers are plain numeric strings, so that plotting tools can parse them; the poles also
    get one numeric key per real and imaginary part.

    Parameters
    ----------
    characteristics : Characteristics
        What characterize() said about the system.

    Returns
    -------
    list of (str, str)
        mass, stiffness and damping, then the :meth:`Characteristics.fields` in order (the
        poles as 're+imj re+imj'), then pole_1_real, pole_1_imag, pole_2_real, pole_2_imag.

    """
    ch = characteristics
    pairs = [(name, format_number(getattr(ch, name)))
             for name in ('mass', 'stiffness', 'damping')]
    pairs += [(name, _key_value(name, value)) for name, value in ch.fields()]
    for index, pole in enumerate(ch.poles, start=1):
        pairs.append((f'pole_{index}_real', format_number(pole.real)))
        pairs.append((f'pole_{index}_imag', format_number(pole.imag)))
    return pairs
