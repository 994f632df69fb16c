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
import math

import numpy as np

from sdof_ros.analysis.live import DEFAULT_IDENTIFICATION_WINDOW
from sdof_ros.analysis.report import DEFAULT_MISMATCH_TOLERANCE
from sdof_ros.interface.model_files import resolve_table_path
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.parameter_spec import node_name_or_empty
from sdof_ros.interface.parameter_spec import non_empty
from sdof_ros.interface.parameter_spec import ParameterSpec
from sdof_ros.physics.assessment import DEFAULT_RESONANCE_WARNING
from sdof_ros.physics.characteristics import DEFAULT_CRITICAL_TOLERANCE
from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.excitation import EXCITATION_TYPES
from sdof_ros.physics.excitation import WAVEFORMS
from sdof_ros.physics.force_table import load_force_table
from sdof_ros.physics.integrator import discretize
from sdof_ros.physics.system import SdofSystem

__all__ = [
    'check_oscillator', 'command_line_options', 'DIAGNOSTICS_PARAMETERS', 'excitation_from',
    'load_excitation_table', 'MAX_EVENTS_PER_STEP', 'MAX_HARMONICS', 'MAX_PHASE', 'MAX_RATE_HZ',
    'MAX_STEP_ANGLE', 'MAX_SWEEP_STEPS', 'MIN_IMPULSE_PERIOD', 'MIN_REAL_TIME_FACTOR',
    'OFFLINE_PARAMETERS', 'OSCILLATOR_PARAMETERS', 'peak_force', 'system_from',
]

MAX_RATE_HZ = 100000.0
MAX_HARMONICS = 100
MIN_REAL_TIME_FACTOR = 1e-3
# Impulses repeat at most this often: each one splits a step, and a step must stay short.
MIN_IMPULSE_PERIOD = 1e-4  # s
# Beyond this n theta of the highest harmonic would lose every digit of the angle.
MAX_PHASE = 1e6  # rad
# Each event (an impulse, a table sample, a sweep's switch) splits a step; this many at most.
MAX_EVENTS_PER_STEP = 100
MAX_SWEEP_STEPS = 1000
# Rounding a step's transition changes an oscillation's amplitude by about 1e-16 of the angle
# it turns through in the step, every step: at this angle about 1e-11 a step (measured); far
# beyond it a passive system visibly gains or loses energy (and the samples only alias).
MAX_STEP_ANGLE = 1e4  # rad


def _at_most_max_harmonics(values):
    return None if len(values) <= MAX_HARMONICS else f'more than {MAX_HARMONICS} terms'


def _zero_or_at_least(smallest):
    # Slower than this, a step's wall period (1 / (rate x factor)) is days long or infinite.
    return lambda value: None if value == 0.0 or value >= smallest else 'too small (not 0)'


def _one_of(choices):
    return lambda value: None if value in choices else f'not one of {", ".join(choices)}'


def _frame_id(value):
    # tf2 refuses frame ids with a leading slash, which ROS 1 allowed.
    if not value:
        return 'empty'
    return 'starts with /' if value.startswith('/') else None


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
                  maximum=1000.0, rule=_zero_or_at_least(MIN_REAL_TIME_FACTOR),
                  rule_text=f'0 or >= {MIN_REAL_TIME_FACTOR:g}'),
    ParameterSpec('publish_clock', False,
                  'Publish rosgraph_msgs/Clock on /clock every step (simulation time then '
                  'starts at 0), for nodes started with use_sim_time, as Gazebo does'),
    ParameterSpec('force_timeout', 0.5,
                  'A force on sdof/force is held until this long after its last message, then '
                  'returns to zero; 0 holds it for ever', unit='s', minimum=0.0),
    ParameterSpec('force_limit', 1e9,
                  'Force or impulse messages larger than this in magnitude are dropped, and a '
                  'built-in excitation whose force (or impulse) could pass it is refused',
                  unit='N or N*m (N*s for impulses)', minimum=0.0, exclusive_minimum=True),
    ParameterSpec('state_limit', 1e9,
                  'A motion whose position would pass +-this (an unstable system) stops at '
                  'the last state inside it, reported as ERROR diverged, until sdof/reset '
                  '(simulate: its output ends there, with exit status 1)',
                  unit='m or rad', minimum=0.0, exclusive_minimum=True, offline=True),
    ParameterSpec('excitation.type', 'none',
                  'Built-in excitation, zero before start_time: constant (amplitude + offset), '
                  'harmonic (offset + amplitude sin(theta)), periodic (offset + a waveform or '
                  'an explicit Fourier series), impulse (offset, plus impulse at start_time, '
                  'repeated every period), table (offset + amplitude times the force of '
                  'excitation.table, linear between its samples), base (offset + c dy/dt + '
                  'k y of a support moving as y = amplitude sin(theta)), unbalance (offset + '
                  'unbalance_mass eccentricity (2 pi frequency)^2 sin(theta)), sweep (offset + '
                  'a sine of amplitude stepping through sweep_steps frequencies from '
                  'sweep_start to sweep_stop, sweep_dwell each)',
                  rule=_one_of(EXCITATION_TYPES),
                  rule_text='one of ' + ', '.join(EXCITATION_TYPES), offline=True),
    ParameterSpec('excitation.amplitude', 0.0,
                  'Constant: added to the offset; harmonic and sweep: the amplitude of the '
                  "sine; periodic: the waveform's peak; table: the factor on the tabulated "
                  'force (1: as tabulated); base: the amplitude Y of the support motion, in m '
                  'or rad; not used by unbalance',
                  unit='N or N*m (base: m or rad)', offline=True),
    ParameterSpec('excitation.frequency', 1.0,
                  'Fundamental frequency of harmonic, periodic, base and unbalance '
                  'excitations, which need it > 0',
                  unit='Hz', minimum=0.0, maximum=MAX_RATE_HZ, offline=True),
    ParameterSpec('excitation.phase', 0.0,
                  'Phase of the fundamental at start_time: '
                  'theta = 2 pi frequency (t - start_time) + phase; a sweep starts every '
                  'dwell at it', unit='rad', minimum=-MAX_PHASE, maximum=MAX_PHASE,
                  offline=True),
    ParameterSpec('excitation.offset', 0.0, 'Constant force added from start_time',
                  unit='N or N*m', offline=True),
    ParameterSpec('excitation.start_time', 0.0,
                  'Simulation time (since start or sdof/reset) at which the excitation begins; '
                  'the force is zero before (a table starts its time axis here)', unit='s',
                  minimum=0.0, offline=True),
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
                  rule=_zero_or_at_least(MIN_IMPULSE_PERIOD),
                  rule_text=f'0 or >= {MIN_IMPULSE_PERIOD:g}', offline=True),
    ParameterSpec('excitation.table', '',
                  'CSV file of a table excitation, columns t (s, increasing) and force (N or '
                  'N*m), read each time this (or excitation.type table) is set; a relative '
                  'path not found from the working directory finds an installed example such '
                  'as triangle_pulse.csv; empty: none', offline=True),
    ParameterSpec('excitation.repeat', False,
                  'Repeat the table with its own length (last t - first t) as period; false: '
                  'the force is zero before the first sample and after the last',
                  offline=True),
    ParameterSpec('excitation.unbalance_mass', 0.0,
                  'Rotating unbalanced mass m_u of an unbalance excitation', unit='kg',
                  minimum=0.0, offline=True),
    ParameterSpec('excitation.eccentricity', 0.0,
                  'Distance e of the unbalanced mass from the axis of rotation', unit='m',
                  minimum=0.0, offline=True),
    ParameterSpec('excitation.sweep_start', 0.5,
                  'First frequency of a sweep', unit='Hz', minimum=0.0, exclusive_minimum=True,
                  maximum=MAX_RATE_HZ, offline=True),
    ParameterSpec('excitation.sweep_stop', 5.0,
                  'Last frequency of a sweep', unit='Hz', minimum=0.0, exclusive_minimum=True,
                  maximum=MAX_RATE_HZ, offline=True),
    ParameterSpec('excitation.sweep_steps', 20,
                  'Frequencies of a sweep, spaced logarithmically from sweep_start to '
                  'sweep_stop', minimum=1, maximum=MAX_SWEEP_STEPS, offline=True),
    ParameterSpec('excitation.sweep_dwell', 10.0,
                  'Time a sweep stays at each frequency; the first part of each dwell is the '
                  'transient', unit='s', minimum=0.0, exclusive_minimum=True, offline=True),
    ParameterSpec('model_file', '',
                  'Model file (YAML) reduced to mass, stiffness and damping at start-up and '
                  'each time this is set, winning over those given with it; a bare name such '
                  'as lever.yaml finds an installed example; empty: none'),
    # Above a viewer's frame rate markers only cost time. The arrow's scale is bounded so that
    # its length stays finite (RViz refuses a marker with an infinity) for any force within
    # force_limit's default.
    ParameterSpec('display_rate', 30.0,
                  'Rate of sdof/markers, each showing one sdof/state message (every '
                  'round(rate / display_rate)-th, so never more often than rate, and every '
                  'one when display_rate >= rate); 0: no markers', unit='Hz', minimum=0.0,
                  maximum=1000.0),
    ParameterSpec('frame_id', 'sdof_base',
                  'Frame of the markers: the base link of urdf/sdof.urdf, whose joint '
                  'robot_state_publisher moves from sdof/state',
                  rule=_frame_id, rule_text='not empty, no leading /'),
    ParameterSpec('force_arrow_scale', 0.01,
                  "Length of the force's arrow in sdof/markers per unit of the external force",
                  unit='m/N or m/(N*m)', minimum=0.0, maximum=1e6),
)

_FORCE_LIMIT = next(spec for spec in OSCILLATOR_PARAMETERS if spec.name == 'force_limit')
# The parameters simulate takes as options, in the table's order.
OFFLINE_PARAMETERS = tuple(spec for spec in OSCILLATOR_PARAMETERS if spec.offline)


def _node_names(values):
    for value in values:
        reason = node_name_or_empty(value) if value else 'an empty name'
        if reason is not None:
            return f'{value!r}: {reason}'
    return None


DIAGNOSTICS_PARAMETERS = (
    ParameterSpec('target_node', OSCILLATOR_NODE,
                  'Oscillator node whose mass, stiffness, damping, rate and excitation are '
                  "followed (relative names resolve in this node's namespace); empty: use this "
                  "node's own mass, stiffness and damping",
                  rule=node_name_or_empty, rule_text='a node name or empty', read_only=True),
    ParameterSpec('target_nodes', [],
                  'Several oscillators to follow, one status each in this order and each '
                  "one's regime on sdof/regime in its own namespace; when set, target_node is "
                  'not used', rule=_node_names, rule_text='node names', read_only=True,
                  element_kind=str),
    ParameterSpec('critical_damping_tolerance', DEFAULT_CRITICAL_TOLERANCE,
                  'Relative tolerance on a damping ratio of 1 that still counts as critical',
                  minimum=0.0, maximum=0.1),
    ParameterSpec('resonance_warning', DEFAULT_RESONANCE_WARNING,
                  'A magnification factor above this is reported as WARN, near resonance',
                  minimum=1.0),
    ParameterSpec('state_topic', '',
                  'JointState topic whose motion is identified; empty: sdof/state in the '
                  "target's namespace (with target_nodes each target's own, and this is not "
                  'used); with target_node empty it must be given to identify anything',
                  read_only=True),
    ParameterSpec('joint', '',
                  'Joint of state_topic to identify (JointState.name); empty: the first name '
                  'of each message', read_only=True),
    ParameterSpec('identification_window', DEFAULT_IDENTIFICATION_WINDOW,
                  'The latest stretch of stamps fitted, about once a second', unit='s',
                  minimum=0.0, exclusive_minimum=True, maximum=3600.0),
    ParameterSpec('mismatch_tolerance', DEFAULT_MISMATCH_TOLERANCE,
                  'Relative difference in omega_n or zeta between observed and model beyond '
                  'which model_mismatch is true (for a model zeta below 0.01 absolute, beyond '
                  'this x 0.01), as analyze --tolerance', minimum=0.0, exclusive_minimum=True),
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


def load_excitation_table(path):
    """
    Return the force table an excitation.table value names, read and checked.

    Parameters
    ----------
    path : str
        The excitation.table value: a CSV file, or the name of an installed example
        (sdof_ros.interface.model_files.resolve_table_path); empty for none.

    Returns
    -------
    ForceTable or None
        The table; None for an empty path.

    Raises
    ------
    sdof_ros.physics.force_table.ForceTableError
        With the one-line reason ``<file>: <reason>`` if it cannot be read or is not a
        usable table (not increasing, non-finite, empty, too large).

    """
    return load_force_table(resolve_table_path(path)) if path else None


def excitation_from(values, table=None):
    """
    Return the Excitation named by the excitation.* parameters.

    Parameters
    ----------
    values : dict
        Parameter name to value, holding every excitation.* parameter.
    table : ForceTable or None
        The table excitation.table names, already loaded (load_excitation_table), so that
        building an excitation never reads a file; used by a table excitation only.

    Returns
    -------
    Excitation
        The excitation they describe.

    Raises
    ------
    ValueError
        If they do not make one, such as a harmonic excitation of frequency 0.

    """
    # With the types: True == 1 == 1.0, and a target node read by the diagnostics may give a
    # value of the wrong type, which Excitation refuses.
    key = tuple((type(value), tuple(value) if isinstance(value, list) else value)
                for value in (values[name] for name in _EXCITATION_NAMES))
    cached_key, cached_table, cached = _last_excitation
    if key == cached_key and table is cached_table:
        # A set is checked, then applied; a change of damping alone rebuilds none of it.
        return cached
    excitation = _excitation_of(values, table)
    _last_excitation[:] = key, table, excitation
    return excitation


# The excitation.* names an Excitation is built from (the table's path is read elsewhere).
_EXCITATION_NAMES = tuple(spec.name for spec in OSCILLATOR_PARAMETERS if spec.name.startswith(
    'excitation.') and spec.name != 'excitation.table')
_last_excitation = [None, None, None]


def _excitation_of(values, table):
    return Excitation(
        kind=values['excitation.type'], amplitude=values['excitation.amplitude'],
        frequency=values['excitation.frequency'], phase=values['excitation.phase'],
        offset=values['excitation.offset'], start_time=values['excitation.start_time'],
        waveform=values['excitation.waveform'], harmonics=values['excitation.harmonics'],
        fourier_cosine=tuple(values['excitation.fourier_cosine']),
        fourier_sine=tuple(values['excitation.fourier_sine']),
        impulse=values['excitation.impulse'], period=values['excitation.period'],
        table=table if values['excitation.type'] == 'table' else None,
        repeat=values['excitation.repeat'],
        unbalance_mass=values['excitation.unbalance_mass'],
        eccentricity=values['excitation.eccentricity'],
        sweep_start=values['excitation.sweep_start'],
        sweep_stop=values['excitation.sweep_stop'],
        sweep_steps=values['excitation.sweep_steps'],
        sweep_dwell=values['excitation.sweep_dwell'])


def _too_many_events(excitation, dt):
    # Events come closer than this, and one step has to split at too many instants.
    shortest = dt / MAX_EVENTS_PER_STEP
    if excitation.kind == 'impulse' and 0.0 < excitation.period < shortest:
        return (f'impulses every {excitation.period!r} s are more than {MAX_EVENTS_PER_STEP} '
                f'per step of {dt!r} s')
    if excitation.kind == 'sweep' and excitation.sweep_dwell < dt:
        return f'a sweep dwell of {excitation.sweep_dwell!r} s is shorter than a step ({dt!r} s)'
    if excitation.table is not None:
        segment = excitation.table.shortest_interval
        if segment < shortest:
            return (f'table samples {segment!r} s apart are more than {MAX_EVENTS_PER_STEP} per '
                    f'step of {dt!r} s')
    return None


def peak_force(excitation, system):
    """
    Return a bound on the magnitude of an excitation's force (its impulse, for impulses).

    Parameters
    ----------
    excitation : Excitation
        The built-in excitation.
    system : SdofSystem
        The system it drives (a moving support's force depends on k and c).

    Returns
    -------
    float
        |offset| plus the peak of the rest: the sum of the harmonics' amplitudes, the largest
        tabulated force times |amplitude|, or the impulse; inf if that overflows.

    Raises
    ------
    ValueError
        If a base excitation's force overflows.

    """
    peak = abs(excitation.constant)
    peak += sum(math.hypot(a, b) for _, a, b in excitation.fourier_terms(system))
    if excitation.table is not None:
        peak += abs(excitation.amplitude) * excitation.table.peak
    if excitation.kind == 'impulse':
        peak = max(peak, abs(excitation.impulse))
    return peak


def check_oscillator(values, table=None):
    """
    Return why a full oscillator parameter set cannot run, or None.

    Each value may be legal alone while the set is not: a huge stiffness over a tiny mass at a
    low rate overflows the transition matrix, which would turn the state into NaN.

    Parameters
    ----------
    values : dict
        Parameter name to value, holding at least OFFLINE_PARAMETERS' names, each value
        already passed by its spec.
    table : ForceTable or None
        The loaded table of excitation.table (load_excitation_table), for a table excitation.

    Returns
    -------
    str or None
        Why the excitation cannot be built (or its force overflows on this system), or
        why one step overflows or turns the damped oscillation or the excitation through
        more than MAX_STEP_ANGLE.

    """
    system = system_from(values)
    try:
        excitation = excitation_from(values, table)
        # With the system, as a base excitation's force c dy/dt + k y depends on it.
        peak = peak_force(excitation, system)
    except ValueError as error:
        return f'excitation: {error}'
    # As for the force messages: beyond force_limit it is refused (offline, where there is no
    # such parameter, beyond its default).
    limit = values.get('force_limit', _FORCE_LIMIT.default)
    if not peak <= limit:
        return (f'excitation: its force reaches {peak!r} N or N*m (or the impulse N*s), '
                f'beyond force_limit {limit!r}')
    reason = _too_many_events(excitation, 1.0 / values['rate'])
    if reason is not None:
        return f'excitation: {reason}'
    limit = values.get('state_limit')
    if limit is not None and not abs(values['initial_position']) <= limit:
        return (f'initial_position {values["initial_position"]!r} is beyond state_limit '
                f'{limit!r} (m or rad)')
    # Overflow is the answer looked for here, not a warning to print.
    with np.errstate(over='ignore', invalid='ignore'):
        phi, gamma = discretize(system, 1.0 / values['rate'])
    if not (np.all(np.isfinite(phi)) and np.all(np.isfinite(gamma))):
        return (f'mass {system.mass!r}, stiffness {system.stiffness!r}, damping '
                f'{system.damping!r} at rate {values["rate"]!r} Hz overflow one step '
                f'(|k/m|*dt^2 or |c/m|*dt too large for double precision)')
    dt = 1.0 / values['rate']
    # The poles' imaginary part, sqrt(k/m - (c/2m)^2): no product of the coefficients here can
    # overflow where their ratios do not.
    half_rate = system.damping / (2.0 * system.mass)
    squared = system.stiffness / system.mass - half_rate * half_rate
    damped = math.sqrt(squared) if squared > 0.0 else 0.0
    fastest = max((n for n, _, _ in excitation.fourier_terms(system)), default=0) * (
        max(excitation.sweep_start, excitation.sweep_stop) if excitation.kind == 'sweep'
        else excitation.frequency)
    for what, omega in (('the damped oscillation', damped),
                        ('the excitation', 2.0 * math.pi * fastest)):
        if not omega * dt <= MAX_STEP_ANGLE:
            return (f'at rate {values["rate"]!r} Hz {what} turns {omega * dt!r} rad per step, '
                    f'more than {MAX_STEP_ANGLE:g} (rounding would change its amplitude)')
    return None
