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
What the diagnostics say about a system: a level, a message and the key-values.

The rules of every level live here, apart from ROS: the diagnostics node only copies an
Assessment into a diagnostic_msgs/DiagnosticStatus, whose level numbers these are.
"""

from dataclasses import dataclass
from typing import Tuple

from sdof_ros.physics.characteristics import ASYMPTOTICALLY_STABLE
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import DEFAULT_CRITICAL_TOLERANCE
from sdof_ros.physics.characteristics import format_number
from sdof_ros.physics.characteristics import key_values
from sdof_ros.physics.characteristics import MARGINALLY_STABLE
from sdof_ros.physics.forced_response import forced_response
from sdof_ros.physics.sampling import sampling
from sdof_ros.physics.time_response import time_response

__all__ = ['Assessment', 'assess', 'DEFAULT_RESONANCE_WARNING', 'ERROR', 'LEVEL_RULES', 'OK',
           'STALE', 'WARN']

# The levels of diagnostic_msgs/DiagnosticStatus.
OK, WARN, ERROR, STALE = 0, 1, 2, 3
DEFAULT_RESONANCE_WARNING = 5.0

# Each level with the rule that sets it, for people (the README's table is checked against it).
LEVEL_RULES = (
    ('OK', 'asymptotically stable, not near resonance, at least 20 samples per period'),
    ('WARN', 'marginally stable; or the magnification factor above resonance_warning '
             '(near resonance); or fewer than 20 samples per period (coarse); or the observed '
             "omega_n or zeta differ from the model's beyond mismatch_tolerance (model "
             'mismatch)'),
    ('ERROR', 'unstable; or undamped and driven at its natural frequency (unbounded growth); '
              'or fewer than 2 samples per period (the published signal aliases)'),
    ('STALE', "the target's mass, stiffness and damping are not known yet; or an oscillator "
              'target sent no timing report for 1.7 s (killed or frozen), until it answers '
              'again'),
)

_STABILITY_LEVELS = {ASYMPTOTICALLY_STABLE: OK, MARGINALLY_STABLE: WARN}


@dataclass(frozen=True)
class Assessment:
    """
    The diagnostics of one system.

    Parameters
    ----------
    level : int
        OK, WARN, ERROR (the numbers of diagnostic_msgs/DiagnosticStatus).
    message : str
        The regime and stability in words, then each warning.
    key_values : tuple of (str, str)
        Keys and plain numeric strings, 'undefined' where a quantity does not exist.
    regime : str
        The damping regime, as published on sdof/regime.

    """

    level: int
    message: str
    key_values: Tuple[Tuple[str, str], ...]
    regime: str


def assess(system, excitation=None, rate_hz=None,
           critical_tolerance=DEFAULT_CRITICAL_TOLERANCE,
           resonance_warning=DEFAULT_RESONANCE_WARNING):
    """
    Return the level, message and key-values the diagnostics publish for a system.

    Parameters
    ----------
    system : SdofSystem
        The oscillator's equivalent system.
    excitation : Excitation, optional
        Its built-in excitation, for the forced response and the sampling; None: unknown.
    rate_hz : float, optional
        Its step rate (Hz), for the sampling; None: unknown.
    critical_tolerance : float
        Relative tolerance on a damping ratio of 1 that counts as critical.
    resonance_warning : float
        A magnification factor above this is WARN, near resonance.

    Returns
    -------
    Assessment

    Examples
    --------
    >>> from sdof_ros.physics.excitation import Excitation
    >>> from sdof_ros.physics.system import SdofSystem
    >>> found = assess(SdofSystem(1.0, 100.0, 0.2),
    ...                Excitation('harmonic', amplitude=1.0, frequency=10.0 / (2 * 3.14159265)),
    ...                rate_hz=1000.0)
    >>> found.level == WARN, found.message.endswith('near resonance (magnification 50)')
    (True, True)

    """
    ch = characterize(system, critical_tolerance)
    forced = forced_response(system, excitation) if excitation is not None else None
    timing = time_response(ch)
    sampled = sampling(ch, rate_hz, excitation) if rate_hz else None
    level = _STABILITY_LEVELS.get(ch.stability, ERROR)
    notes = []
    if forced is not None and forced.unbounded:
        level = ERROR
        notes.append('undamped and driven at its natural frequency: unbounded growth')
    elif (forced is not None and forced.magnification_factor is not None
          and forced.magnification_factor > resonance_warning):
        level = max(level, WARN)
        notes.append(f'near resonance (magnification {forced.magnification_factor:.3g})')
    if sampled is not None and sampled.aliasing:
        level = ERROR
        notes.append(f'{sampled.samples_per_period:.3g} samples per period: the published '
                     'signal aliases (fewer than 2)')
    elif sampled is not None and sampled.coarse:
        level = max(level, WARN)
        notes.append(f'only {sampled.samples_per_period:.3g} samples per period (fewer than 20)')
    pairs = list(key_values(ch))
    pairs += [(name, format_number(getattr(forced, name, None))) for name in (
        'frequency_ratio', 'magnification_factor', 'phase_lag', 'transmissibility',
        'steady_state_amplitude')]
    pairs += [(name, format_number(getattr(timing, name))) for name in (
        'time_constant', 'time_constant_fast', 'settling_time', 'half_power_bandwidth',
        'growth_rate', 'doubling_time')]
    pairs += [(name, format_number(getattr(sampled, name, None))) for name in (
        'samples_per_period', 'nyquist_ratio')]
    message = '; '.join([ch.description] + notes)
    return Assessment(level=level, message=message, key_values=tuple(pairs), regime=ch.regime)
