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

"""The analyze report on recordings built in memory: which model it compares with, and how."""

from dataclasses import replace
import json
import math
import re

from closed_forms import free_response
import numpy as np
import pytest
from sdof_ros.analysis.bag import Recording
from sdof_ros.analysis.bag import Status
from sdof_ros.analysis.frf import FrfError
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.report import analyze
from sdof_ros.analysis.report import model_status
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import FIELDS
from sdof_ros.physics.characteristics import format_number
from sdof_ros.physics.characteristics import key_values
from sdof_ros.physics.characteristics import MASS_DEPENDENT_FIELDS
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.system import SdofSystem
from sdof_ros.tools.analyze import table
from sdof_ros.tools.describe import summary
from sweep_records import closed_form
from sweep_records import stepped_sine


def status(stamp_ns, target, m, k, c):
    values = dict(key_values(characterize(SdofSystem(m, k, c))))
    return Status(stamp_ns, f'sdof: {target}', target, 0, values)


def recording(topic='/sdof/state', statuses=(), m=1.0, k=100.0, c=1.0):
    stamps = np.arange(1001, dtype=np.int64) * 10_000_000
    t, h = stamps * 1e-9, 1e-6
    x = free_response(m, k, c, 0.1, 0.0)
    velocity = (x(t + h) - x(t - h)) / (2.0 * h)  # central difference, error ~1e-10
    return Recording(path='memory', topic=topic, joint='sdof', stamps_ns=stamps, position=x(t),
                     velocity=velocity, effort=np.zeros(t.size), statuses=list(statuses))


def test_the_status_of_the_oscillator_in_the_topics_namespace_is_chosen():
    statuses = [status(5, '/left/sdof_oscillator', 1.0, 100.0, 1.0),
                status(6, '/right/sdof_oscillator', 2.0, 50.0, 0.5)]
    chosen, sets = model_status(recording('/right/sdof/state', statuses))
    assert chosen.hardware_id == '/right/sdof_oscillator' and sets == 1
    chosen, _ = model_status(recording('/left/sdof/state', statuses))
    assert chosen.hardware_id == '/left/sdof_oscillator'
    # A topic in no oscillator's namespace, with two oscillators about: no comparison.
    assert model_status(recording('/elsewhere/state', statuses)) == (None, 0)


def test_the_only_oscillator_is_taken_for_a_remapped_topic_and_changes_are_counted():
    statuses = [status(1, '/sdof_oscillator', 1.0, 100.0, 2.0),
                status(2, '/sdof_oscillator', 1.0, 100.0, 1.0),
                Status(3, 'sdof_oscillator: timing', '/sdof_oscillator', 0, {'rate': '100.0'})]
    chosen, sets = model_status(recording('/robot/joint_states', statuses))
    assert chosen.stamp_ns == 2 and sets == 2


def test_report_against_the_model_and_its_mismatch():
    agreeing = analyze(recording(statuses=[status(1, '/sdof_oscillator', 1.0, 100.0, 1.0)]))
    report = agreeing.report
    assert report.diagnostics.mismatch is False
    assert report.characteristics.natural_frequency == pytest.approx(10.0, rel=1e-9)
    # Energy in J from the recorded m and k, decaying at 2 zeta omega_n = 1 1/s.
    assert report.energy.unit == 'J'
    assert report.energy.initial == pytest.approx(0.5 * 100.0 * 0.1 ** 2, rel=1e-3)
    assert report.energy.decay_rate == pytest.approx(1.0, rel=0.01)
    assert report.energy.loss_per_cycle == pytest.approx(
        1.0 - math.exp(-2.0 * math.pi / math.sqrt(100.0 - 0.25)), rel=0.01)
    stiffer = analyze(recording(statuses=[status(1, '/sdof_oscillator', 1.0, 100.5, 1.0)]))
    assert stiffer.report.diagnostics.mismatches == ()  # 0.25 % on omega_n
    other = analyze(recording(statuses=[status(1, '/sdof_oscillator', 1.0, 100.0, 25.0)]))
    assert other.report.diagnostics.mismatches == ('damping_ratio', 'regime')
    assert analyze(recording()).report.energy.unit == 'J/kg'


class Either(tuple):
    """A JSON shape that may be any one of several."""


MAYBE = (float, type(None))
POLE_PAIRS = [[float, float], [float, float]]
SPREAD = {'natural_frequency': MAYBE, 'damping_ratio': MAYBE}
ESTIMATE = {'natural_frequency': MAYBE, 'damping_ratio': MAYBE, 'damped_frequency': MAYBE,
            'log_decrement': MAYBE, 'spread': SPREAD}
# The analyze --json object, key by key in order, as README's "Recording and analysis" gives it
# (the report before it was typed); only period and quality_factor are new.
LAYOUT = {
    'bag': str, 'topic': str, 'joint': str, 'samples': int, 'sample_time': float,
    'duration': float, 'gaps': int,
    'natural_frequency': MAYBE, 'natural_frequency_hz': MAYBE, 'period': MAYBE,
    'damping_ratio': MAYBE, 'damped_frequency': MAYBE, 'log_decrement': MAYBE,
    'quality_factor': MAYBE, 'regime': str, 'stability': str, 'poles': POLE_PAIRS,
    'equivalent_mass': MAYBE, 'equivalent_stiffness': MAYBE, 'equivalent_damping': MAYBE,
    'methods': {
        'arx': dict(ESTIMATE, coefficients={'a1': float, 'a2': float, 'b1': float, 'b2': float},
                    z_poles=POLE_PAIRS, rows=int, rms_residual=float),
        'log_decrement': Either((dict(ESTIMATE, peaks=int), {'error': str})),
    },
    'method_spread': SPREAD,
    'energy': {'unit': str, 'initial': float, 'final': float, 'decay_rate': MAYBE,
               'loss_per_cycle': MAYBE, 'free_from': float, 'fitted_at_free_from': MAYBE},
    'diagnostics': Either(({'found': bool}, {
        'found': bool, 'name': str, 'hardware_id': str,
        'model': {'mass': MAYBE, 'stiffness': MAYBE, 'damping': MAYBE,
                  'natural_frequency': MAYBE, 'damping_ratio': MAYBE,
                  'damped_frequency': MAYBE, 'log_decrement': MAYBE, 'regime': str,
                  'stability': str},
        'mismatch': bool, 'mismatches': list, 'tolerance': float, 'model_changes': int})),
}


def conforms(value, shape):
    """Return whether a JSON value has a shape: the same keys in the same order, leaf types."""
    if isinstance(shape, Either):
        return any(conforms(value, alternative) for alternative in shape)
    if isinstance(shape, dict):
        return (isinstance(value, dict) and list(value) == list(shape)
                and all(conforms(value[key], shape[key]) for key in shape))
    if isinstance(shape, list):
        return (isinstance(value, list) and len(value) == len(shape)
                and all(conforms(v, s) for v, s in zip(value, shape)))
    return type(value) in (shape if isinstance(shape, tuple) else (shape,))


def pairs(complex_numbers):
    return [[z.real, z.imag] for z in complex_numbers]


def poles(pole_pairs):
    """Return [real, imag] pairs as complex numbers in one order, whatever order they came in."""
    return sorted((complex(*pair) for pair in pole_pairs), key=lambda z: (z.real, z.imag))


def estimate_json(estimate):
    return {'natural_frequency': estimate.natural_frequency,
            'damping_ratio': estimate.damping_ratio,
            'damped_frequency': estimate.damped_frequency,
            'log_decrement': estimate.log_decrement,
            'spread': {'natural_frequency': estimate.natural_frequency_spread,
                       'damping_ratio': estimate.damping_ratio_spread}}


def test_json_writes_a_quantity_that_left_double_precision_as_undefined():
    analysis = analyze(recording(statuses=[], m=1.0, k=100.0, c=1.0))
    report = replace(analysis.report, sample_time=math.nan, duration=math.inf)
    text = report.to_json()
    printed = json.loads(text, parse_constant=lambda name: pytest.fail(f'{name} in the JSON'))
    assert printed['sample_time'] == 'undefined' and printed['duration'] == 'undefined'
    assert printed['samples'] == analysis.report.samples


@pytest.mark.parametrize('case', ['agreeing', 'disagreeing', 'overdamped, no model'])
def test_json_is_the_report_key_by_key(case):
    recorded = {'agreeing': [status(1, '/sdof_oscillator', 1.0, 100.0, 1.0)],
                'disagreeing': [status(1, '/sdof_oscillator', 1.0, 150.0, 1.0)],
                'overdamped, no model': []}[case]
    m, k, c = (1.0, 1.0, 2.5) if case.startswith('overdamped') else (1.0, 100.0, 1.0)
    analysis = analyze(recording(statuses=recorded, m=m, k=k, c=c))
    printed = json.loads(analysis.report.to_json())
    assert conforms(printed, LAYOUT), printed

    # Every value, from the fits and the recorded status the report was made of.
    arx, ch = analysis.arx, analysis.arx.characteristics
    for name in ('natural_frequency', 'natural_frequency_hz', 'period', 'damping_ratio',
                 'damped_frequency', 'log_decrement', 'quality_factor', 'regime', 'stability'):
        assert printed[name] == getattr(ch, name), name
    assert printed['poles'] == pairs(arx.s_poles)  # as fitted, not recomputed
    assert printed['samples'] == 1001 and printed['gaps'] == 0
    assert printed['methods']['arx'] == dict(
        estimate_json(arx.estimate), coefficients=dict(zip(('a1', 'a2', 'b1', 'b2'),
                                                           arx.coefficients)),
        z_poles=pairs(arx.z_poles), rows=arx.rows, rms_residual=arx.rms_residual)
    decrement = printed['methods']['log_decrement']
    if analysis.decrement is None:
        assert decrement == {'error': analysis.report.methods.log_decrement_error}
        assert printed['method_spread'] == {'natural_frequency': None, 'damping_ratio': None}
    else:
        assert decrement == dict(estimate_json(analysis.decrement.estimate),
                                 peaks=analysis.decrement.peak_times.size)
        assert printed['method_spread'] == {
            name: abs(getattr(arx.estimate, name) - getattr(analysis.decrement.estimate, name))
            for name in ('natural_frequency', 'damping_ratio')}
    assert printed['energy']['initial'] == analysis.energy[0]
    assert printed['energy']['final'] == analysis.energy[-1]
    assert printed['energy']['free_from'] == analysis.times[analysis.free_start]
    diagnostics = printed['diagnostics']
    if not recorded:
        assert diagnostics == {'found': False}
        return
    [model] = recorded
    assert diagnostics['model'] == {
        name: (float(model.values[name]) if name not in ('regime', 'stability')
               else model.values[name])
        for name in diagnostics['model']}
    assert diagnostics['mismatch'] == (case == 'disagreeing') == bool(diagnostics['mismatches'])
    assert (diagnostics['hardware_id'], diagnostics['tolerance']) == ('/sdof_oscillator', 0.01)


def test_describe_analyze_and_diagnostics_serialise_the_characteristics_alike(tmp_path):
    model_file = tmp_path / 'model.yaml'
    model_file.write_text('elements:\n  - {type: mass, value: 1.0}\n'
                          '  - {type: spring, value: 100.0}\n  - {type: damper, value: 1.0}\n')
    model = load_model(model_file)
    ch = characterize(model.system())
    described = summary(model, ch)
    diagnosed = dict(key_values(ch))
    reported = analyze(recording(m=1.0, k=100.0, c=1.0)).report.as_dict()

    # describe and /diagnostics: every characteristic, in one order, the very same numbers.
    assert [name for name in described if name in FIELDS] == list(FIELDS)
    assert [name for name in diagnosed if name in FIELDS] == list(FIELDS)
    for name in FIELDS:
        if name == 'poles':
            assert described[name] == [
                [float(diagnosed[f'pole_{i}_real']), float(diagnosed[f'pole_{i}_imag'])]
                for i in (1, 2)]
        elif isinstance(described[name], str):
            assert described[name] == diagnosed[name], name
        else:
            assert format_number(described[name]) == diagnosed[name], name

    # analyze: the same keys in the same order but those a motion cannot give (the mass), and
    # the same values within what identification recovers.
    per_unit_mass = [name for name in FIELDS if name not in MASS_DEPENDENT_FIELDS]
    assert [name for name in reported if name in FIELDS] == per_unit_mass
    for name in per_unit_mass:
        if name == 'poles':
            assert poles(reported[name]) == pytest.approx(poles(described[name]), rel=1e-6)
        elif isinstance(described[name], str):
            assert reported[name] == described[name], name
        else:
            assert reported[name] == pytest.approx(described[name], rel=1e-6), name


FRF_POINT = {'frequency_hz': float, 'magnitude': float, 'phase': float,
             'model_magnitude': MAYBE, 'model_phase': MAYBE, 'force_amplitude': float,
             'cycles': int, 'fitted_from': float, 'fitted_to': float}


def sweep_recording(statuses=(), effort=True):
    # m = 1, k = 100, c = 1 (zeta = 0.05), five frequencies around omega_n = 10 rad/s.
    t, x, f = stepped_sine(1.0, 100.0, 1.0, np.geomspace(1.0, 2.5, 5), dwell=6.0)
    stamps = np.round(t * 1e9).astype(np.int64)
    return Recording(path='memory', topic='/sdof/state', joint='sdof', stamps_ns=stamps,
                     position=x, velocity=None, effort=f if effort else None,
                     statuses=list(statuses))


def test_the_frequency_response_joins_the_report_only_when_asked():
    recorded = [status(1, '/sdof_oscillator', 1.0, 100.0, 1.0)]
    with_frf = analyze(sweep_recording(recorded), frequency_response=True)
    printed = json.loads(with_frf.report.to_json())
    assert list(printed)[-1] == 'frf'
    assert conforms(printed, dict(LAYOUT, frf=[FRF_POINT] * 5)), printed
    for point in printed['frf']:
        # The model's values: H(i w) of the recorded m, k and c, in closed form.
        magnitude, phase = closed_form(1.0, 100.0, 1.0, point['frequency_hz'])
        assert point['model_magnitude'] == pytest.approx(magnitude, rel=1e-12)
        assert point['model_phase'] == pytest.approx(phase, rel=1e-12)
        assert point['magnitude'] == pytest.approx(magnitude, rel=1e-3)
        assert point['phase'] == pytest.approx(phase, abs=1e-3)
    assert [p.as_dict() for p in with_frf.frequency_response.points] == printed['frf']

    # Without it, the very text of before: the same object less frf, and no frf key at all.
    without = analyze(sweep_recording(recorded))
    assert without.frequency_response is None and without.report.frf is None
    del printed['frf']
    assert without.report.to_json() == json.dumps(printed, indent=2)
    assert conforms(json.loads(without.report.to_json()), LAYOUT)

    # No recorded model: measured values only.
    alone = analyze(sweep_recording(), frequency_response=True).report.as_dict()['frf']
    assert {(p['model_magnitude'], p['model_phase']) for p in alone} == {(None, None)}


def test_a_frequency_response_needs_an_effort_and_a_sine_in_it():
    with pytest.raises(FrfError, match='/sdof/state records no effort'):
        analyze(sweep_recording(effort=False), frequency_response=True)
    # Free motion, its effort all zeros.
    with pytest.raises(FrfError, match='the recorded effort has no sinusoidal dwell'):
        analyze(recording(), frequency_response=True)
    # Both are identification errors: analyze prints them as such.
    assert issubclass(FrfError, IdentificationError)


def test_the_table_gives_a_row_per_frequency_and_the_models_resonance():
    recorded = [status(1, '/sdof_oscillator', 1.0, 100.0, 1.0)]
    report = analyze(sweep_recording(recorded), frequency_response=True).report
    lines = table(report).splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith('frequency (Hz)'))
    assert re.split(r'\s{2,}', lines[header]) == [
        'frequency (Hz)', 'magnitude', 'phase (rad)', 'model magnitude', 'model phase (rad)']
    rows = [line.split() for line in lines[header + 1:header + 6]]
    assert rows == [[f'{value:.6g}' for value in (p.frequency_hz, p.magnitude, p.phase,
                                                  p.model_magnitude, p.model_phase)]
                    for p in report.frf]
    # zeta = 0.05: the peak at omega_n sqrt(1 - 2 zeta^2), 1 / (2 zeta sqrt(1 - zeta^2)) / k.
    top = max(report.frf, key=lambda p: p.magnitude)
    peak = 10.0 * math.sqrt(1.0 - 2.0 * 0.05 ** 2) / (2.0 * math.pi)
    height = 1.0 / (2.0 * 0.05 * math.sqrt(1.0 - 0.05 ** 2)) / 100.0
    assert lines[header + 6] == (f'largest measured magnitude {top.magnitude:.6g} at '
                                 f'{top.frequency_hz:.6g} Hz; the model peaks at {peak:.6g} Hz '
                                 f'with {height:.6g}')
