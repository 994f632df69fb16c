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

"""Equivalent-model reduction against values worked out by hand."""

import json
import math
from pathlib import Path
import subprocess
import sys

import pytest

from sdof_ros.physics.characteristics import FIELDS
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.equivalent import reduce_model

MODELS = Path(__file__).resolve().parents[1] / 'config' / 'models'
G = 9.80665


def reduce(*elements, **top):
    return reduce_model({'elements': list(elements), **top})


def test_masses_inertias_and_ratios_square():
    model = reduce({'type': 'mass', 'value': 2.0, 'ratio': 0.4},
                   {'type': 'inertia', 'value': 0.05},
                   {'type': 'mass', 'value': 1.0, 'ratio': -0.5})
    assert model.mass == pytest.approx(2.0 * 0.16 + 0.05 + 1.0 * 0.25)


def test_parallel_axis_adds_m_d_squared():
    # Rod about its end: mL^2/12 + m (L/2)^2 = mL^2/3 with m = 3, L = 0.4: 0.16.
    model = reduce({'type': 'inertia', 'value': 3 * 0.4 ** 2 / 12,
                    'parallel_axis': {'mass': 3.0, 'offset': 0.2}})
    assert model.mass == pytest.approx(0.16)


@pytest.mark.parametrize('element, stiffness', [
    ({'type': 'spring', 'value': 800.0, 'ratio': 0.3}, 800.0 * 0.09),
    ({'type': 'torsional_spring', 'value': 12.0}, 12.0),
    # EA/L: 200e9 * 1e-4 / 2 = 1e7
    ({'type': 'rod', 'E': 200e9, 'A': 1e-4, 'L': 2.0}, 1e7),
    # GJ/L with J given: 80e9 * 2e-8 / 0.5 = 3200
    ({'type': 'shaft', 'G': 80e9, 'J': 2e-8, 'L': 0.5}, 3200.0),
    # GJ/L with J = pi d^4 / 32, d = 0.02: J = 1.5707963e-8, k = 2513.27
    ({'type': 'shaft', 'G': 80e9, 'd': 0.02, 'L': 0.5}, 80e9 * math.pi * 0.02 ** 4 / 32 / 0.5),
    # 3EI/L^3: 3 * 70e9 * 1e-9 / 0.5^3 = 1680
    ({'type': 'cantilever', 'E': 70e9, 'I': 1e-9, 'L': 0.5}, 1680.0),
    # 48EI/L^3 = 26880, 192EI/L^3 = 107520 for the same beam
    ({'type': 'simply_supported', 'E': 70e9, 'I': 1e-9, 'L': 0.5}, 26880.0),
    ({'type': 'fixed_fixed', 'E': 70e9, 'I': 1e-9, 'L': 0.5}, 107520.0),
    # G d^4 / (8 D^3 n): 79.3e9 * 0.002^4 / (8 * 0.02^3 * 10) = 1982.5
    ({'type': 'coil', 'G': 79.3e9, 'd': 0.002, 'D': 0.02, 'n': 10}, 1982.5),
    # '2.1e11' is how PyYAML reads 2.1e11: accepted as the number it spells.
    ({'type': 'rod', 'E': '2.1e11', 'A': 1e-4, 'L': 3.0}, 7e6),
])
def test_stiffness_elements(element, stiffness):
    model = reduce({'type': 'mass', 'value': 1.0}, element)
    assert model.stiffness == pytest.approx(stiffness, rel=1e-12)


@pytest.mark.parametrize('element, effective_mass', [
    ({'type': 'spring', 'value': 100.0, 'mass': 0.9}, 0.3),              # m/3
    ({'type': 'coil', 'G': 79.3e9, 'd': 0.002, 'D': 0.02, 'n': 10, 'mass': 0.3}, 0.1),
    ({'type': 'rod', 'E': 1e9, 'A': 1e-4, 'L': 1.0, 'mass': 0.6}, 0.2),  # m/3
    ({'type': 'cantilever', 'E': 1e9, 'I': 1e-8, 'L': 1.0, 'mass': 1.4}, 0.33),  # 33/140 m
    ({'type': 'simply_supported', 'E': 1e9, 'I': 1e-8, 'L': 1.0, 'mass': 3.5}, 1.7),  # 17/35
    ({'type': 'fixed_fixed', 'E': 1e9, 'I': 1e-8, 'L': 1.0, 'mass': 3.5}, 1.3),  # 13/35
    ({'type': 'spring', 'value': 100.0, 'mass': 0.9, 'ratio': 2.0}, 1.2),  # r^2 m/3
])
def test_rayleigh_mass_of_springs_and_beams(element, effective_mass):
    model = reduce({'type': 'mass', 'value': 1.0}, element)
    assert model.mass == pytest.approx(1.0 + effective_mass, rel=1e-12)


def test_dampers_gravity_and_groups():
    model = reduce(
        {'type': 'inertia', 'value': 0.1},
        {'type': 'damper', 'value': 5.0, 'ratio': 0.4},           # 5 * 0.16 = 0.8
        {'type': 'torsional_damper', 'value': 0.2},               # 0.2
        {'type': 'gravity', 'mass': 2.0, 'arm': 0.4},             # +2 g 0.4 = 7.84532
        {'type': 'gravity', 'mass': 1.0, 'arm': 0.1, 'inverted': True},  # -0.980665
        {'type': 'series', 'ratio': 0.5, 'elements': [             # 1/(1/300 + 1/600) = 200
            {'type': 'spring', 'value': 300.0}, {'type': 'spring', 'value': 600.0}]},
        {'type': 'parallel', 'elements': [                         # 1 + 2 = 3
            {'type': 'damper', 'value': 1.0}, {'type': 'damper', 'value': 2.0}]},
    )
    assert model.damping == pytest.approx(0.8 + 0.2 + 3.0)
    assert model.stiffness == pytest.approx(2 * G * 0.4 - 1 * G * 0.1 + 0.25 * 200.0)


def test_damping_ratio_sets_c_from_k_and_m():
    # c = 2 zeta sqrt(k m) = 2 * 0.1 * sqrt(400 * 4) = 8
    model = reduce({'type': 'mass', 'value': 4.0}, {'type': 'spring', 'value': 400.0},
                   damping_ratio=0.1)
    assert model.damping == pytest.approx(8.0)


def test_custom_gravity():
    model = reduce({'type': 'mass', 'value': 1.0}, {'type': 'gravity', 'mass': 1.0, 'arm': 2.0},
                   g=1.62)
    assert model.stiffness == pytest.approx(3.24)


# Every example model, with its value worked out by hand from the machine it describes.
EXAMPLES = {
    'lever.yaml': (0.02 + 2 * 0.3 ** 2 + 1 * 0.5 ** 2, 2000 * 0.2 ** 2, 5 * 0.5 ** 2),
    'geared_shafts.yaml': (
        0.002 + 0.25 * 0.05,
        79.3e9 * math.pi * 0.01 ** 4 / 32 / 0.4 + 0.25 * 79.3e9 * math.pi * 0.02 ** 4 / 32 / 0.6,
        0.01),
    # m = 4 + (4 * 0.1^2 / 2) / 0.1^2 = 6, c = 2 * 0.02 * sqrt(1000 * 6)
    'rolling_disk.yaml': (6.0, 1000.0, 2 * 0.02 * math.sqrt(6000.0)),
    # J_O = 1.5 * 0.6^2 / 3 = 0.18, k = 3 + 1.5 g 0.3
    'compound_pendulum.yaml': (0.18, 3.0 + 1.5 * G * 0.3, 0.02),
    'springs_series_parallel.yaml': (10.0, 2000.0, 20.0),
    # I = 0.02 * 0.005^3 / 12, k = 3 E I / L^3, m = 0.5 + 33/140 * 7850 * 0.02 * 0.005 * 0.3
    'cantilever_tip_mass.yaml': (
        0.5 + 33 / 140 * 0.2355, 3 * 200e9 * (0.02 * 0.005 ** 3 / 12) / 0.3 ** 3,
        2 * 0.005 * math.sqrt(3 * 200e9 * (0.02 * 0.005 ** 3 / 12) / 0.3 ** 3
                              * (0.5 + 33 / 140 * 0.2355))),
    'inverted_pendulum.yaml': (2 * 0.5 ** 2, 2 * 200 * 0.3 ** 2 - 2 * G * 0.5, 1 * 0.5 ** 2),
    'vertical_spring_mass.yaml': (3.0 + 0.6 / 3, 1200.0, 2.0),
}


def test_every_example_has_a_worked_value():
    assert sorted(p.name for p in MODELS.glob('*.yaml')) == sorted(EXAMPLES)


@pytest.mark.parametrize('name', sorted(EXAMPLES))
def test_example_models(name):
    model = load_model(MODELS / name)
    mass, stiffness, damping = EXAMPLES[name]
    assert model.mass == pytest.approx(mass, rel=1e-9)
    assert model.stiffness == pytest.approx(stiffness, rel=1e-9)
    assert model.damping == pytest.approx(damping, rel=1e-9)


@pytest.mark.parametrize('name', sorted(EXAMPLES))
def test_describe_json_on_each_example(name):
    describe = Path(sys.executable).parent / 'describe'
    result = subprocess.run([str(describe), str(MODELS / name), '--json'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    mass, stiffness, damping = EXAMPLES[name]
    assert summary['equivalent_mass'] == pytest.approx(mass, rel=1e-9)
    assert summary['equivalent_stiffness'] == pytest.approx(stiffness, rel=1e-9)
    assert summary['equivalent_damping'] == pytest.approx(damping, rel=1e-9)
    wn = math.sqrt(stiffness / mass)
    zeta = damping / (2 * math.sqrt(stiffness * mass))
    assert summary['natural_frequency'] == pytest.approx(wn, rel=1e-9)
    assert summary['damping_ratio'] == pytest.approx(zeta, rel=1e-9)
    assert summary['damped_frequency'] == pytest.approx(wn * math.sqrt(1 - zeta ** 2), rel=1e-9)
    assert summary['regime'] == 'underdamped'
    assert summary['stability'] == 'asymptotically_stable'
    assert len(summary['poles']) == 2 and len(summary['elements']) >= 3
    assert 'NaN' not in result.stdout
    # The model, then the characteristics in the order every serialisation of them keeps.
    assert list(summary) == ['name', 'coordinate', 'units', 'equivalent_mass',
                             'equivalent_stiffness', 'equivalent_damping', *FIELDS, 'elements']


def test_describe_json_gives_null_for_what_does_not_exist(tmp_path):
    path = tmp_path / 'falls.yaml'
    path.write_text('coordinate: angular\nelements:\n  - {type: mass, value: 2.0, ratio: 0.5}\n'
                    '  - {type: gravity, mass: 2.0, arm: 0.5, inverted: true}\n')
    describe = Path(sys.executable).parent / 'describe'
    result = subprocess.run([str(describe), str(path), '--json'], capture_output=True,
                            text=True, timeout=60)
    summary = json.loads(result.stdout)
    assert summary['regime'] == 'negative_stiffness'
    assert summary['stability'] == 'unstable_divergence'
    assert summary['natural_frequency'] is None and summary['damped_frequency'] is None
    table = subprocess.run([str(describe), str(path)], capture_output=True, text=True,
                           timeout=60).stdout
    assert 'gravity' in table and '-r^2 m g arm' in table


@pytest.mark.parametrize('text, message', [
    ('elements: [{type: spring, value: 1}, {type: flywheel, value: 2}]',
     "element 1: unknown type 'flywheel'"),
    ('elements: [{type: mass, value: 1, colour: red}]', "element 0 (mass): unknown key 'colour'"),
    ('elements: [{type: mass, value: 1}, {type: spring}]', "element 1 (spring): missing 'value'"),
    ('elements: [{type: mass, value: heavy}]', 'element 0 (mass): value must be a finite number'),
    ('elements: [{type: mass, value: -1.0}]', 'element 0 (mass): value must be >= 0'),
    ('elements: [{type: inertia, value: -0.1}]', 'element 0 (inertia): value must be >= 0'),
    ('elements: [{type: spring, value: 100}]', 'the equivalent mass must be > 0'),
    ('elements: [{type: mass, value: 1}, {type: series, elements: [{type: spring, value: 1},'
     ' {type: damper, value: 1}]}]', 'element 1 (series): mixes springs and dampers'),
    ('elements: [{type: mass, value: 1}, {type: parallel, elements: [{type: mass, value: 1}]}]',
     'element 1.0 (mass): a parallel group holds springs or dampers only'),
    ('elements: [{type: mass, value: 1}, {type: shaft, G: 1, L: 1}]',
     'element 1 (shaft): give exactly one of J and d'),
    ('elements: [{type: mass, value: 1}, {type: cantilever, E: 1, I: -1, L: 1}]',
     'element 1 (cantilever): I must be > 0'),
    ('damping_ratio: 0.1\nelements: [{type: mass, value: 1}, {type: damper, value: 1},'
     ' {type: spring, value: 1}]', 'give either damping_ratio or dampers'),
    ('coordinate: spiral\nelements: [{type: mass, value: 1}]', 'coordinate must be'),
    ('mass: 3', "unknown key 'mass'"),
    ('elements: [{type: mass, value: 1}\n', 'not valid YAML at line'),
])
def test_bad_model_files_say_file_element_and_reason(tmp_path, text, message):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ModelError) as raised:
        load_model(path)
    assert str(raised.value).startswith(f'{path}: ')
    assert message in str(raised.value)


def test_negative_springs_and_dampers_are_allowed():
    model = reduce({'type': 'mass', 'value': 1.0}, {'type': 'spring', 'value': -50.0},
                   {'type': 'damper', 'value': -0.5})
    assert (model.stiffness, model.damping) == (-50.0, -0.5)


def test_describe_reports_an_unreadable_file_in_one_line(tmp_path):
    describe = Path(sys.executable).parent / 'describe'
    result = subprocess.run([str(describe), str(tmp_path / 'missing.yaml')],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 1
    assert result.stderr.strip().count('\n') == 0
    assert 'missing.yaml: cannot read' in result.stderr
