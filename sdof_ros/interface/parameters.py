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

"""The parameter tables of the oscillator and diagnostics nodes, and their joint rules."""

from dataclasses import replace

import numpy as np

from sdof_ros.interface.parameter_spec import node_name_or_empty
from sdof_ros.interface.parameter_spec import non_empty
from sdof_ros.interface.parameter_spec import ParameterSpec
from sdof_ros.physics.characteristics import DEFAULT_CRITICAL_TOLERANCE
from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.excitation import EXCITATION_TYPES
from sdof_ros.physics.excitation import WAVEFORMS
from sdof_ros.physics.integrator import discretize
from sdof_ros.physics.system import SdofSystem

__all__ = [
    'check_oscillator', 'command_line_options', 'DIAGNOSTICS_PARAMETERS', 'excitation_from',
    'MAX_HARMONICS', 'MAX_RATE_HZ', 'OFFLINE_PARAMETERS', 'OSCILLATOR_PARAMETERS',
    'system_from',
]

MAX_RATE_HZ = 100000.0
MAX_HARMONICS = 100


def _at_most_max_harmonics(values):
    return None if len(values) <= MAX_HARMONICS else f'more than {MAX_HARMONICS} terms'


def _one_of(choices):
    return lambda value: None if value in choices else f'not one of {", ".join(choices)}'


_COEFFICIENTS = (
    ParameterSpec('mass', 1.0, 'Equivalent mass, or moment of inertia for an angular coordinate',
                  unit='kg or kg*m^2', minimum=0.0, exclusive_minimum=True, offline=True),
    ParameterSpec('stiffness', 100.0,
                  'Equivalent stiffness; negative is allowed and diagnosed as divergent',
                  unit='N/m or N*m/rad', offline=True),
    ParameterSpec('damping', 1.0,
                  'Equivalent viscous damping; negative means self-excited',
                  unit='N*s/m or N*m*s/rad', offline=True),
)

OSCILLATOR_PARAMETERS = _COEFFICIENTS + (
    ParameterSpec('initial_position', 0.1,
                  'Position q at the start (and after a reset); a change does not move the '
                  'running state', unit='m or rad', offline=True),
    ParameterSpec('initial_velocity', 0.0,
                  'Velocity dq/dt at the start (and after a reset); a change does not move the '
                  'running state', unit='m/s or rad/s', offline=True),
    ParameterSpec('rate', 100.0,
                  'Integration and publish rate: one exact step and one sdof/state message '
                  'per period', unit='Hz', minimum=0.0, exclusive_minimum=True,
                  maximum=MAX_RATE_HZ, offline=True),
    ParameterSpec('joint_name', 'sdof', 'Name of the joint in sdof/state (JointState.name)',
                  rule=non_empty, rule_text='not empty', offline=True),
    ParameterSpec('real_time_factor', 1.0,
                  'Simulated seconds per wall-clock second: 1 paces to the wall clock, N runs N '
                  'times faster, 0 runs as fast as the machine allows', minimum=0.0,
                  maximum=1000.0),
    ParameterSpec('publish_clock', False,
                  'Publish rosgraph_msgs/Clock on /clock every step (simulation time then '
                  'starts at 0), for nodes started with use_sim_time, as Gazebo does'),
    ParameterSpec('force_timeout', 0.5,
                  'A force on sdof/force is held until this long after its last message, then '
                  'returns to zero; 0 holds it for ever', unit='s', minimum=0.0),
    ParameterSpec('force_limit', 1e9,
                  'Force or impulse messages larger than this in magnitude are dropped',
                  unit='N or N*m (N*s for impulses)', minimum=0.0, exclusive_minimum=True),
    ParameterSpec('excitation.type', 'none',
                  'Built-in excitation, zero before start_time: constant (amplitude + offset), '
                  'harmonic (offset + amplitude sin(theta)), periodic (offset + a waveform or '
                  'an explicit Fourier series), impulse (offset, plus impulse at start_time, '
                  'repeated every period)',
                  rule=_one_of(EXCITATION_TYPES),
                  rule_text='one of ' + ', '.join(EXCITATION_TYPES), offline=True),
    ParameterSpec('excitation.amplitude', 0.0,
                  'Constant: added to the offset; harmonic: the amplitude of the sine; '
                  "periodic: the waveform's peak", unit='N or N*m', offline=True),
    ParameterSpec('excitation.frequency', 1.0,
                  'Fundamental frequency of harmonic and periodic forces, which need it > 0',
                  unit='Hz', minimum=0.0, maximum=MAX_RATE_HZ, offline=True),
    ParameterSpec('excitation.phase', 0.0,
                  'Phase of the fundamental at start_time: '
                  'theta = 2 pi frequency (t - start_time) + phase', unit='rad', offline=True),
    ParameterSpec('excitation.offset', 0.0, 'Constant force added from start_time',
                  unit='N or N*m', offline=True),
    ParameterSpec('excitation.start_time', 0.0,
                  'Simulation time (since start or sdof/reset) at which the excitation begins; '
                  'the force is zero before', unit='s', minimum=0.0, offline=True),
    ParameterSpec('excitation.waveform', 'square', 'Waveform of a periodic excitation',
                  rule=_one_of(WAVEFORMS), rule_text='one of ' + ', '.join(WAVEFORMS),
                  offline=True),
    ParameterSpec('excitation.harmonics', 5, 'Non-zero Fourier terms of the periodic waveform',
                  minimum=1, maximum=MAX_HARMONICS, offline=True),
    ParameterSpec('excitation.fourier_cosine', [0.0],
                  'Explicit cosine coefficients a_1, a_2, ... of a periodic force; used instead '
                  'of the waveform when any a_n or b_n is non-zero', unit='N or N*m',
                  rule=_at_most_max_harmonics, rule_text=f'at most {MAX_HARMONICS} terms',
                  offline=True),
    ParameterSpec('excitation.fourier_sine', [0.0],
                  'Explicit sine coefficients b_1, b_2, ... of a periodic force; used instead '
                  'of the waveform when any a_n or b_n is non-zero', unit='N or N*m',
                  rule=_at_most_max_harmonics, rule_text=f'at most {MAX_HARMONICS} terms',
                  offline=True),
    ParameterSpec('excitation.impulse', 0.0,
                  'Impulse of an impulse excitation, applied at start_time as a velocity jump '
                  'impulse/mass', unit='N*s or N*m*s', offline=True),
    ParameterSpec('excitation.period', 0.0,
                  'Repeat period of the impulse; 0 applies it once', unit='s', minimum=0.0,
                  offline=True),
    ParameterSpec('model_file', '',
                  'Model file (YAML) reduced to mass, stiffness and damping at start-up and '
                  'each time this is set, winning over those given with it; a bare name such '
                  'as lever.yaml finds an installed example; empty: none'),
)

# The parameters simulate takes as options, in the table's order.
OFFLINE_PARAMETERS = tuple(spec for spec in OSCILLATOR_PARAMETERS if spec.offline)

DIAGNOSTICS_PARAMETERS = (
    ParameterSpec('target_node', 'sdof_oscillator',
                  'Oscillator node whose mass, stiffness and damping are followed (relative '
                  "names resolve in this node's namespace); empty: use this node's own",
                  rule=node_name_or_empty, rule_text='a node name or empty', read_only=True),
    ParameterSpec('critical_damping_tolerance', DEFAULT_CRITICAL_TOLERANCE,
                  'Relative tolerance on a damping ratio of 1 that still counts as critical',
                  minimum=0.0, maximum=0.1),
) + tuple(
    replace(spec, description=spec.description + ' (used when target_node is empty)',
            offline=False)
    for spec in _COEFFICIENTS)


def command_line_options(spec):
    """
    Return the command-line options of an offline parameter, the full one first.

    The full option is the name with dashes: initial_position is ``--initial-position``,
    excitation.start_time ``--excitation-start-time``. The excitation parameters also keep
    the short spellings simulate has always taken: ``--start-time``, and ``--excitation`` for
    excitation.type.

    Parameters
    ----------
    spec : ParameterSpec
        One of OFFLINE_PARAMETERS.

    Returns
    -------
    tuple of str
        The options, such as ``('--excitation-amplitude', '--amplitude')``.

    """
    full = '--' + spec.name.replace('.', '-').replace('_', '-')
    group, _, member = spec.name.rpartition('.')
    if group != 'excitation':
        return (full,)
    return (full, '--excitation' if member == 'type' else '--' + member.replace('_', '-'))


def system_from(values):
    """
    Return the SdofSystem named by a parameter set.

    Parameters
    ----------
    values : dict
        Parameter name to value, holding mass, stiffness and damping.

    Returns
    -------
    SdofSystem
        The system of those coefficients.

    """
    return SdofSystem(values['mass'], values['stiffness'], values['damping'])


def excitation_from(values):
    """
    Return the Excitation named by the excitation.* parameters.

    Parameters
    ----------
    values : dict
        Parameter name to value, holding every excitation.* parameter.

    Returns
    -------
    Excitation
        The excitation they describe.

    Raises
    ------
    ValueError
        If they do not make one, such as a harmonic excitation of frequency 0.

    """
    return Excitation(
        kind=values['excitation.type'], amplitude=values['excitation.amplitude'],
        frequency=values['excitation.frequency'], phase=values['excitation.phase'],
        offset=values['excitation.offset'], start_time=values['excitation.start_time'],
        waveform=values['excitation.waveform'], harmonics=values['excitation.harmonics'],
        fourier_cosine=tuple(values['excitation.fourier_cosine']),
        fourier_sine=tuple(values['excitation.fourier_sine']),
        impulse=values['excitation.impulse'], period=values['excitation.period'])


def check_oscillator(values):
    """
    Return why a full oscillator parameter set cannot run, or None.

    Each value may be legal alone while the set is not: a huge stiffness over a tiny mass at a
    low rate overflows the transition matrix, which would turn the state into NaN.

    Parameters
    ----------
    values : dict
        Parameter name to value, holding at least OFFLINE_PARAMETERS' names, each value
        already passed by its spec.

    Returns
    -------
    str or None
        Why the excitation cannot be built, or why one step overflows.

    """
    try:
        excitation_from(values)
    except ValueError as error:
        return f'excitation: {error}'
    system = system_from(values)
    phi, gamma = discretize(system, 1.0 / values['rate'])
    if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(gamma))):
        return (f'mass {system.mass!r}, stiffness {system.stiffness!r}, damping '
                f'{system.damping!r} at rate {values["rate"]!r} Hz overflow one step '
                f'(|k/m|*dt^2 or |c/m|*dt too large for double precision)')
    return None
