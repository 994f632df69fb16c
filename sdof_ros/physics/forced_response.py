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
Steady-state response to a harmonic excitation: frequency ratio, magnification, phase lag.

For m q'' + c q' + k q = F0 sin(omega t), with omega_n = sqrt(k/m), zeta = c / (2 sqrt(k m)) and
the frequency ratio r = omega / omega_n, the steady state is X sin(omega t - phi) with

    X / (F0 / k) = M = 1 / sqrt((1 - r^2)^2 + (2 zeta r)^2),   phi = atan2(2 zeta r, 1 - r^2).

A moving support y = Y sin(omega t) drives the mass through c y' + k y; its absolute motion
then has X / Y = T = sqrt(1 + (2 zeta r)^2) M, the transmissibility, which is also the ratio of
the force passed to the foundation to the force applied.
"""

from dataclasses import dataclass
import math
from typing import Optional

__all__ = ['ForcedResponse', 'forced_response', 'DRIVEN_TYPES', 'RESONANCE_TOLERANCE']

# Excitation types with one driving frequency (periodic: its fundamental).
DRIVEN_TYPES = ('harmonic', 'periodic', 'unbalance', 'base')
# Relative tolerance on r = 1 that counts as driving an undamped system at resonance.
RESONANCE_TOLERANCE = 1e-9


@dataclass(frozen=True)
class ForcedResponse:
    """
    The steady state a harmonic excitation drives; None where it does not exist.

    Parameters
    ----------
    driving_frequency : float or None
        omega, the excitation's (fundamental) angular frequency in rad/s.
    frequency_ratio : float or None
        r = omega / omega_n; None without a positive stiffness.
    magnification_factor : float or None
        M, the steady-state amplitude over the static deflection F0 / k of the same force
        amplitude; None at resonance of an undamped system (unbounded) or with no steady state.
    phase_lag : float or None
        phi in rad, 0 to pi: how far q lags the force (for a moving support: the equivalent
        force c y' + k y).
    transmissibility : float or None
        T = sqrt(1 + (2 zeta r)^2) M: absolute motion over support motion, or force on the
        foundation over applied force.
    steady_state_amplitude : float or None
        X in m or rad: M F0 / k for a force, T Y for a moving support.
    unbounded : bool
        True when an undamped system is driven at its natural frequency: the amplitude grows
        without bound (linearly in time).

    """

    driving_frequency: Optional[float]
    frequency_ratio: Optional[float]
    magnification_factor: Optional[float]
    phase_lag: Optional[float]
    transmissibility: Optional[float]
    steady_state_amplitude: Optional[float]
    unbounded: bool = False


NO_FORCED_RESPONSE = ForcedResponse(None, None, None, None, None, None)


def _drive(excitation):
    """Return (omega in rad/s, force amplitude F0 or None, support amplitude Y or None)."""
    omega = 2.0 * math.pi * excitation.frequency
    kind = excitation.kind
    if kind == 'harmonic':
        return omega, abs(excitation.amplitude), None
    if kind == 'periodic':
        fundamental = [math.hypot(a, b) for n, a, b in excitation.fourier_terms() if n == 1]
        return omega, fundamental[0] if fundamental else 0.0, None
    if kind == 'unbalance':
        return omega, excitation.unbalance_mass * excitation.eccentricity * omega * omega, None
    return omega, None, abs(excitation.amplitude)   # base


def forced_response(system, excitation, critical_tolerance=RESONANCE_TOLERANCE):
    """
    Return the steady-state response of a system to its excitation.

    Parameters
    ----------
    system : SdofSystem
        The system driven.
    excitation : Excitation
        The excitation; only the types in DRIVEN_TYPES drive one frequency.
    critical_tolerance : float
        Relative tolerance on r = 1 below which an undamped system counts as driven at
        resonance.

    Returns
    -------
    ForcedResponse
        All None for another excitation type, a frequency of 0, no positive stiffness, or an
        unstable system (negative damping: no steady state exists).

    Examples
    --------
    >>> from sdof_ros.physics.excitation import Excitation
    >>> from sdof_ros.physics.system import SdofSystem
    >>> driven = forced_response(SdofSystem(1.0, 100.0, 2.0),
    ...                          Excitation('harmonic', amplitude=3.0, frequency=10 / math.pi))
    >>> round(driven.frequency_ratio, 12), round(driven.magnification_factor, 12)
    (2.0, 0.330409300228)

    """
    if excitation.kind not in DRIVEN_TYPES or not excitation.frequency > 0.0:
        return NO_FORCED_RESPONSE
    omega, force_amplitude, support_amplitude = _drive(excitation)
    m, k, c = system.mass, system.stiffness, system.damping
    if not (k > 0.0 and c >= 0.0):
        return ForcedResponse(omega, None, None, None, None, None)
    natural_frequency = math.sqrt(k / m)
    zeta = c / (2.0 * math.sqrt(k * m))
    r = omega / natural_frequency
    if zeta == 0.0 and math.isclose(r, 1.0, rel_tol=critical_tolerance):
        return ForcedResponse(omega, r, None, None, None, None, unbounded=True)
    two_zeta_r = 2.0 * zeta * r
    magnification = 1.0 / math.hypot(1.0 - r * r, two_zeta_r)
    transmissibility = math.hypot(1.0, two_zeta_r) * magnification
    phase = math.atan2(two_zeta_r, 1.0 - r * r)
    if support_amplitude is not None:
        amplitude = transmissibility * support_amplitude
    else:
        amplitude = magnification * force_amplitude / k
    return ForcedResponse(omega, r, magnification, phase, transmissibility, amplitude)
