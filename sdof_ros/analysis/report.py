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
The analysis of a recorded motion: identification, energy, and the model it is compared with.

Plain numpy on a Recording; the analyze executable prints, exports and plots what this returns.
"""

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np

from sdof_ros.analysis.identification import consecutive
from sdof_ros.analysis.identification import DEFAULT_DAMPING_TOLERANCE
from sdof_ros.analysis.identification import energy_decay
from sdof_ros.analysis.identification import fit_arx
from sdof_ros.analysis.identification import fit_decrement
from sdof_ros.analysis.identification import free_segment
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.identification import sample_time

# Relative difference between data and model above which analyze flags a mismatch.
DEFAULT_MISMATCH_TOLERANCE = 0.01
# Below this |zeta| the damping ratios are compared absolutely (tolerance x this floor).
_ZETA_FLOOR = 0.01
STATUS_PREFIX = 'sdof: '


@dataclass
class Analysis:
    """Everything analyze reports and plots; report is the --json object."""

    recording: object
    times: np.ndarray
    velocity: np.ndarray
    force: np.ndarray
    # The index from which the force stays constant: the motion after it is free.
    free_start: int
    equilibrium: float
    energy: np.ndarray
    arx: object
    decrement: Optional[object]
    report: dict


def _number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def _namespace(name):
    head = name.rsplit('/', 1)[0]
    return head or '/'


def model_status(recording):
    """
    Return the last recorded diagnostics status of the oscillator behind the state topic.

    A status belongs to the oscillator whose namespace is the topic's (/ns/sdof/state and
    /ns/sdof_oscillator); failing that, the only oscillator in the bag. Statuses still waiting
    for parameters carry no values and are passed over. Returns (status or None, number of
    distinct coefficient sets seen).
    """
    statuses = [s for s in recording.statuses
                if s.name.startswith(STATUS_PREFIX) and 'damping_ratio' in s.values]
    topic_namespace = _namespace(_namespace(recording.topic))
    matching = [s for s in statuses if _namespace(s.hardware_id) == topic_namespace]
    if not matching and len({s.hardware_id for s in statuses}) == 1:
        matching = statuses
    if not matching:
        return None, 0
    latest = max(matching, key=lambda s: s.stamp_ns)
    coefficient_sets = {tuple(s.values.get(key) for key in ('mass', 'stiffness', 'damping'))
                        for s in matching if s.hardware_id == latest.hardware_id}
    return latest, len(coefficient_sets)


def _estimate_dict(estimate):
    return {
        'natural_frequency': estimate.natural_frequency,
        'damping_ratio': estimate.damping_ratio,
        'damped_frequency': estimate.damped_frequency,
        'log_decrement': estimate.log_decrement,
        'spread': {'natural_frequency': estimate.natural_frequency_spread,
                   'damping_ratio': estimate.damping_ratio_spread},
    }


def _differs(estimated, modelled, tolerance, floor=0.0):
    if estimated is None or modelled is None:
        return estimated is not modelled
    return abs(estimated - modelled) > tolerance * max(abs(modelled), floor)


def compare(report, status, coefficient_sets, tolerance):
    """Return the comparison of the identified quantities with a recorded status."""
    if status is None:
        return {'found': False}
    model = {key: _number(status.values.get(key))
             for key in ('mass', 'stiffness', 'damping', 'natural_frequency', 'damping_ratio',
                         'damped_frequency', 'log_decrement')}
    model['regime'] = status.values.get('regime')
    model['stability'] = status.values.get('stability')
    mismatches = []
    if _differs(report['natural_frequency'], model['natural_frequency'], tolerance):
        mismatches.append('natural_frequency')
    if _differs(report['damping_ratio'], model['damping_ratio'], tolerance, _ZETA_FLOOR):
        mismatches.append('damping_ratio')
    if report['regime'] != model['regime']:
        mismatches.append('regime')
    return {'found': True, 'name': status.name, 'hardware_id': status.hardware_id,
            'model': model, 'mismatch': bool(mismatches), 'mismatches': mismatches,
            'tolerance': tolerance, 'model_changes': max(coefficient_sets - 1, 0)}


def analyze(recording, mismatch_tolerance=DEFAULT_MISMATCH_TOLERANCE,
            damping_tolerance=DEFAULT_DAMPING_TOLERANCE):
    """
    Identify the recorded motion and compare it with the recorded model.

    Raises
    ------
    IdentificationError
        When the motion cannot identify a second-order system.

    """
    t = recording.times
    x = recording.position
    f = recording.effort if recording.effort is not None else np.zeros_like(x)
    dt = sample_time(t)
    v = (recording.velocity if recording.velocity is not None
         else np.gradient(x, t, edge_order=2))
    arx = fit_arx(t, x, f, damping_tolerance)
    ch = arx.characteristics

    # The free motion after the last change of force swings about the static deflection.
    start = free_segment(f)
    held = float(f[start])
    equilibrium = (arx.static_compliance * held
                   if held != 0.0 and arx.static_compliance is not None else 0.0)
    decrement, decrement_error = None, None
    try:
        decrement = fit_decrement(t[start:], x[start:] - equilibrium)
    except IdentificationError as error:
        decrement_error = str(error) + (f' (free motion from t = {t[start]:.6g} s)'
                                        if start else '')

    status, coefficient_sets = model_status(recording)
    identified = identified_coefficients(arx)
    mass, stiffness = identified[:2]
    if status is not None:
        mass, stiffness = _number(status.values.get('mass')), _number(
            status.values.get('stiffness'))
    y = x - equilibrium
    if mass is not None and stiffness is not None:
        energy = 0.5 * mass * v * v + 0.5 * stiffness * y * y
        energy_unit = 'J'
    else:
        energy = 0.5 * v * v + 0.5 * arx.stiffness_per_mass * y * y
        energy_unit = 'J/kg'
    period = 2.0 * math.pi / ch.damped_frequency if ch.damped_frequency else None
    # Only the free motion decays; before the last change of force the input feeds it.
    rate, loss, fitted_start = energy_decay(t[start:], energy[start:], period)

    report = {
        'bag': recording.path,
        'topic': recording.topic,
        'joint': recording.joint,
        'samples': int(x.size),
        'sample_time': dt,
        'duration': float(t[-1] - t[0]),
        'gaps': int(np.count_nonzero(~consecutive(t, dt))),
        'natural_frequency': ch.natural_frequency,
        'natural_frequency_hz': ch.natural_frequency_hz,
        'damping_ratio': ch.damping_ratio,
        'damped_frequency': ch.damped_frequency,
        'log_decrement': ch.log_decrement,
        'regime': ch.regime,
        'stability': ch.stability,
        'poles': [[pole.real, pole.imag] for pole in arx.s_poles],
        'equivalent_mass': identified[0],
        'equivalent_stiffness': identified[1],
        'equivalent_damping': identified[2],
        'methods': {
            'arx': dict(_estimate_dict(arx.estimate), **{
                'coefficients': dict(zip(('a1', 'a2', 'b1', 'b2'), arx.coefficients)),
                'z_poles': [[z.real, z.imag] for z in arx.z_poles],
                'rows': arx.rows, 'rms_residual': arx.rms_residual}),
            'log_decrement': (dict(_estimate_dict(decrement.estimate),
                                   peaks=int(decrement.peak_times.size))
                              if decrement else {'error': decrement_error}),
        },
        'method_spread': _method_spread(arx.estimate, decrement),
        'energy': {'unit': energy_unit, 'initial': float(energy[0]),
                   'final': float(energy[-1]), 'decay_rate': rate, 'loss_per_cycle': loss,
                   'free_from': float(t[start]), 'fitted_at_free_from': fitted_start},
    }
    report['diagnostics'] = compare(report, status, coefficient_sets, mismatch_tolerance)
    return Analysis(recording=recording, times=t, velocity=v, force=f, free_start=start,
                    equilibrium=equilibrium, energy=energy, arx=arx, decrement=decrement,
                    report=report)


def identified_coefficients(arx):
    """
    Return (m, k, c) identified from a forced record, or (None, None, None) from a free one.

    Free motion fixes only k/m and c/m; a force fixes the scale: k from the static deflection
    per unit force, then m and c from the poles.
    """
    if not arx.static_compliance or not arx.stiffness_per_mass:
        return None, None, None
    stiffness = 1.0 / arx.static_compliance
    mass = stiffness / arx.stiffness_per_mass
    return mass, stiffness, arx.damping_per_mass * mass


def _method_spread(first, second):
    """Return |difference| of the two methods' omega_n and zeta (None without both)."""
    spread = {'natural_frequency': None, 'damping_ratio': None}
    if second is None:
        return spread
    for key in spread:
        a, b = getattr(first, key), getattr(second.estimate, key)
        if a is not None and b is not None:
            spread[key] = abs(a - b)
    return spread
