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

"""Model files that once crashed, hung or printed NaN: each one refused in one line."""

import json
import math
from pathlib import Path
import subprocess
import sys

import pytest

from sdof_ros.analysis.json_record import json_text
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import MAX_ELEMENTS
from sdof_ros.physics.equivalent import MAX_FILE_BYTES
from sdof_ros.physics.equivalent import MAX_GROUP_DEPTH
from sdof_ros.physics.equivalent import MAX_YAML_DEPTH
from sdof_ros.physics.equivalent import MAX_YAML_NODES
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.equivalent import reduce_model
from sdof_ros.tools import describe

BIN = Path(sys.executable).parent
MASS = '  - {type: mass, value: 1.0}\n'
SPRING = '{type: spring, value: 1.0}'


def nested(depth, inner=SPRING):
    return '{type: parallel, elements: [' * depth + inner + ']}' * depth


def alias_bomb(levels=9, width=9):
    # Each level a list of `width` aliases of the one below: width^levels springs in all.
    text = f'elements:\n{MASS}  - {{type: parallel, elements: &a0 [{SPRING}]}}\n'
    for level in range(1, levels + 1):
        members = ', '.join([f'{{type: parallel, elements: *a{level - 1}}}'] * width)
        text += f'  - {{type: parallel, elements: &a{level} [{members}]}}\n'
    return text


def merge_bomb(levels=9, width=9):
    # The same through merge keys, which PyYAML copies pair by pair.
    text = f'a0: &a0 {SPRING}\n'
    for level in range(1, levels + 1):
        text += f'a{level}: &a{level} {{<<: [' + ', '.join([f'*a{level - 1}'] * width) + ']}\n'
    return text + f'elements:\n{MASS}'


# name: (file content, words the reason must contain)
HOSTILE = {
    'not_utf8': (b'elements:\n  - {type: mass, value: 1.0}  # \xff\n',
                 'not UTF-8 text: byte 0xff at line 2'),
    'coordinate_list': ('coordinate: []\nelements:\n' + MASS,
                        "coordinate must be 'linear' or 'angular', got []"),
    'int_400_digits': ('elements:\n  - {type: mass, value: 1' + '0' * 400 + '}\n',
                       'an integer of 401 characters at line 2, beyond double precision'),
    'int_5000_digits': ('elements:\n  - {type: mass, value: 1' + '0' * 5000 + '}\n',
                        'beyond double precision'),
    'sexagesimal_int': ('elements:\n  - {type: mass, value: 1' + ':1' * 1000 + '}\n',
                        'beyond double precision'),
    'cantilever_long': ('elements:\n' + MASS + '  - {type: cantilever, E: 2e11, I: 1e-8, '
                        'L: 1e120}\n',
                        'element 1 (cantilever): 3EI/L^3 gives 0.0, outside double precision'),
    'cantilever_short': ('elements:\n' + MASS + '  - {type: cantilever, E: 2e11, I: 1e-8, '
                         'L: 1e-120}\n', '3EI/L^3 gives inf'),
    'shaft_thick': ('elements:\n' + MASS + '  - {type: shaft, G: 8e10, d: 1e100, L: 1}\n',
                    'element 1 (shaft): pi d^4/32 gives inf'),
    'coil_underflow': ('elements:\n' + MASS + '  - {type: coil, G: 8e10, d: 1e-100, D: 1e100, '
                       'n: 10}\n', 'Gd^4/(8D^3n) gives 0.0'),
    'tiny_mass_and_spring': ('elements:\n  - {type: mass, value: 1e-200}\n'
                             '  - {type: spring, value: 1e-200}\n',
                             'k*m = 0.0: the critical damping is outside double precision'),
    'tiny_mass_huge_spring': ('elements:\n  - {type: mass, value: 1e-300}\n'
                              '  - {type: spring, value: 1e300}\n',
                              'k/m = inf: the natural frequency is outside double precision'),
    'huge_damper': ('elements:\n' + MASS + '  - {type: spring, value: 1}\n'
                    '  - {type: damper, value: 1e200}\n', 'give poles outside double precision'),
    'huge_ratio': ('elements:\n  - {type: mass, value: 1.0, ratio: 1e200}\n',
                   'element 0 (mass): its mass r^2 x'),
    'mass_sum': ('elements:\n  - {type: mass, value: 1e308}\n  - {type: mass, value: 1e308}\n',
                 'the equivalent mass (the sum of the contributions) overflows'),
    'parallel_sum': ('elements:\n' + MASS + '  - {type: parallel, elements: [{type: spring, '
                     'value: 1e308}, {type: spring, value: 1e308}]}\n',
                     'element 1 (parallel): the sum overflows'),
    'series_subnormal': ('elements:\n' + MASS + '  - {type: series, elements: [{type: spring, '
                         'value: 5e-324}, {type: spring, value: 1.0}]}\n',
                         'element 1 (series): sum(1/x) of its members overflows'),
    'gravity_overflow': ('coordinate: angular\nelements:\n' + MASS
                         + '  - {type: gravity, mass: 1e300, arm: 1e10}\n',
                         'element 1 (gravity): +r^2 m g arm, g = 9.80665 overflows'),
    'damping_ratio_overflow': ('damping_ratio: 1e300\nelements:\n' + MASS
                               + '  - {type: spring, value: 1e10}\n', 'outside double precision'),
    'self_reference': ('elements:\n' + MASS + '  - &g {type: parallel, elements: [*g]}\n',
                       'alias *g at line 3 is inside the node it names (a self-reference)'),
    'nested_1200': ('elements:\n' + MASS + '  - ' + nested(1200) + '\n',
                    f'nested more than {MAX_YAML_DEPTH} levels deep (line 3)'),
    'groups_too_deep': ('elements:\n' + MASS + '  - ' + nested(MAX_GROUP_DEPTH + 1) + '\n',
                        f'groups nested more than {MAX_GROUP_DEPTH} deep'),
    'alias_bomb': (alias_bomb(), f'more than {MAX_YAML_NODES} YAML nodes once its aliases are '
                                 'expanded'),
    'merge_bomb': (merge_bomb(), f'more than {MAX_YAML_NODES} YAML nodes'),
    'nul_character': ('elements:\n' + MASS + '  - {type: spring, value: 1.0}\x00\n',
                      'not valid YAML at line 3: character #x0000 is not allowed'),
    'bad_date': ('elements:\n  - {type: mass, value: 2026-13-01}\n',
                 'not valid YAML: month must be in 1..12'),
    'python_tag': ('elements:\n' + MASS + '  - !!python/object/apply:os.system [echo hi]\n',
                   'not valid YAML at line 3: could not determine a constructor'),
    'two_documents': ('elements:\n' + MASS + '---\nelements: []\n',
                      'not valid YAML at line 3'),
    'name_list': ('name: [1, 2]\nelements:\n' + MASS, 'name must be text, got [1, 2]'),
    'type_huge_list': ('elements:\n  - {type: [' + ', '.join(['x'] * 1000) + ']}\n',
                       "element 0: unknown type ['x', 'x', 'x', 'x', 'x', 'x', ...]"),
    'empty': ('', 'expected a mapping with elements, got NoneType'),
}


def write(tmp_path, name):
    content = HOSTILE[name][0]
    path = tmp_path / f'{name}.yaml'
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding='utf-8')
    return path


@pytest.mark.timeout(60)  # a bound that does not hold would hang: fail long before the 300 s
@pytest.mark.parametrize('name', sorted(HOSTILE))
def test_each_hostile_file_is_refused_with_a_one_line_reason(tmp_path, name):
    path = write(tmp_path, name)
    with pytest.raises(ModelError) as raised:
        load_model(path)
    message = str(raised.value)
    assert message.startswith(f'{path}: '), message
    assert HOSTILE[name][1] in message, message
    assert '\n' not in message and len(message) < 400, message


@pytest.mark.parametrize('name', sorted(HOSTILE))
def test_describe_main_prints_one_error_line_and_returns_1(tmp_path, capsys, name):
    path = write(tmp_path, name)
    assert describe.main([str(path), '--json']) == 1
    out, err = capsys.readouterr()
    assert out == ''
    assert err.startswith(f'error: {path}: ') and err.count('\n') == 1, err
    assert HOSTILE[name][1] in err


@pytest.mark.parametrize('name', ['not_utf8', 'tiny_mass_huge_spring', 'alias_bomb'])
def test_the_describe_executable_prints_no_traceback(tmp_path, name):
    path = write(tmp_path, name)
    result = subprocess.run([str(BIN / 'describe'), str(path), '--json'], capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 1, result.stderr
    assert result.stdout == ''
    assert result.stderr.startswith(f'error: {path}: ') and result.stderr.count('\n') == 1
    assert HOSTILE[name][1] in result.stderr
    assert 'Traceback' not in result.stderr


def test_simulate_refuses_a_hostile_model_as_describe_does(tmp_path):
    path = write(tmp_path, 'tiny_mass_huge_spring')
    output = tmp_path / 'run.csv'
    result = subprocess.run([str(BIN / 'simulate'), str(path), '--duration', '1', '--output',
                             str(output)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 1
    assert result.stderr.startswith(f'error: {path}: ') and result.stderr.count('\n') == 1
    assert 'natural frequency is outside double precision' in result.stderr
    assert not output.exists()


def test_a_file_larger_than_the_bound_is_refused_unparsed(tmp_path):
    model = 'elements:\n' + MASS + '  - {type: spring, value: 4.0}\n'
    path = tmp_path / 'padded.yaml'
    # Exactly at the bound it is read; a comment is what a parser skips fastest.
    path.write_text(model + '#' * (MAX_FILE_BYTES - len(model) - 1) + '\n')
    assert path.stat().st_size == MAX_FILE_BYTES
    assert load_model(path).stiffness == 4.0
    # One byte more, and even invalid YAML is refused for its size alone.
    path.write_text(model + '#' * (MAX_FILE_BYTES - len(model)) + '\n: [')
    with pytest.raises(ModelError, match=f'larger than {MAX_FILE_BYTES} bytes'):
        load_model(path)


def test_aliases_within_the_bound_still_share_elements(tmp_path):
    path = tmp_path / 'shared.yaml'
    path.write_text('elements:\n' + MASS + '  - &pair {type: series, elements: '
                    '[{type: spring, value: 300.0}, {type: spring, value: 600.0}]}\n'
                    '  - *pair\n  - {type: parallel, elements: [*pair, *pair]}\n')
    assert load_model(path).stiffness == pytest.approx(4 * 200.0)
    # A bomb of width 3 and 5 levels (243 springs) is within the bound, and reduces.
    path.write_text(alias_bomb(levels=5, width=3))
    assert load_model(path).stiffness == pytest.approx(1.0 + 3 + 9 + 27 + 81 + 243)


def test_groups_nested_to_the_bound_are_reduced(tmp_path):
    path = tmp_path / 'deep.yaml'
    path.write_text('elements:\n' + MASS + '  - ' + nested(MAX_GROUP_DEPTH) + '\n')
    assert load_model(path).stiffness == 1.0


def test_a_python_document_that_holds_itself_is_refused():
    group = {'type': 'parallel', 'elements': []}
    group['elements'].append(group)
    with pytest.raises(ModelError, match=r'^<model>: element 1\.0 \(parallel\): the group '
                                         'contains itself$'):
        reduce_model({'elements': [{'type': 'mass', 'value': 1.0}, group]})


def test_a_python_document_sharing_lists_is_bounded_by_elements():
    # Nine levels of one list shared nine times: 9^9 springs if it were walked in full.
    members = [{'type': 'spring', 'value': 1.0}]
    for _ in range(9):
        members = [{'type': 'parallel', 'elements': members}] * 9
    with pytest.raises(ModelError, match=f'more than {MAX_ELEMENTS} elements'):
        reduce_model({'elements': [{'type': 'mass', 'value': 1.0}] + members})


def test_an_integer_too_large_to_print_is_described_not_printed():
    with pytest.raises(ModelError, match='value must be a finite number, got an integer of '
                                         '5001 digits'):
        reduce_model({'elements': [{'type': 'mass', 'value': 10 ** 5000}]})


def strict(text):
    """Parse JSON refusing NaN and Infinity, as most parsers other than Python's do."""
    def refuse(constant):
        raise ValueError(f'{constant} in the JSON')
    return json.loads(text, parse_constant=refuse)


def test_json_text_writes_what_is_not_finite_as_undefined():
    text = json_text({'a': math.nan, 'b': [math.inf, -math.inf, 1.5], 'c': None,
                      'd': {'e': (2.0, math.nan)}, 'f': 'x', 'g': 3})
    assert strict(text) == {'a': 'undefined', 'b': ['undefined', 'undefined', 1.5], 'c': None,
                            'd': {'e': [2.0, 'undefined']}, 'f': 'x', 'g': 3}


def test_the_node_rejects_a_hostile_model_file_and_keeps_its_model(tmp_path):
    # In this process: set_parameters runs the node's checks synchronously, no DDS needed.
    import rclpy
    from rclpy.context import Context
    from rclpy.parameter import Parameter
    from sdof_ros.nodes.oscillator import Oscillator
    context = Context()
    rclpy.init(context=context)
    try:
        node = Oscillator(context=context)
        try:
            for name in ('not_utf8', 'tiny_mass_huge_spring', 'alias_bomb'):
                path = write(tmp_path, name)
                [result] = node.set_parameters([Parameter('model_file', value=str(path))])
                assert not result.successful
                # The node may name the parameter first: `model_file: <file>: <reason>`.
                assert f'{path}: ' in result.reason and '\n' not in result.reason
                assert HOSTILE[name][1] in result.reason
            assert node.get_parameter('model_file').value == ''
            assert node.get_parameter('mass').value == 1.0
        finally:
            node.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)


@pytest.mark.parametrize('text', [
    'elements:\n  - secret_token_123\n',
    'elements:\n  - {type: mass, value: 1.0}\n  - {type: spring, value: secret_token_123}\n',
    'coordinate: secret_token_123\nelements:\n  - {type: mass, value: 1.0}\n',
    'elements:\n  - {type: mass, value: 1.0}\n  - {type: spring, value: [secret_token_123]}\n',
])
def test_a_rejected_file_is_never_echoed_beyond_the_offending_key(tmp_path, text):
    path = tmp_path / 'leaky.yaml'
    path.write_text(text)
    with pytest.raises(ModelError) as raised:
        load_model(str(path))
    assert 'secret_token' not in str(raised.value)
    assert 'text of 16 characters' in str(raised.value)
