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

"""Parameter rules and the joint check of the oscillator's parameter set (no rclpy)."""

import math

import pytest

from sdof_ros.interface.parameter_spec import ParameterSpec
from sdof_ros.interface.parameter_spec import validate
from sdof_ros.interface.parameters import check_oscillator
from sdof_ros.interface.parameters import command_line_options
from sdof_ros.interface.parameters import DIAGNOSTICS_PARAMETERS
from sdof_ros.interface.parameters import excitation_from
from sdof_ros.interface.parameters import OFFLINE_PARAMETERS
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.interface.parameters import system_from
from sdof_ros.physics.force_table import ForceTable

SPECS = {spec.name: spec for spec in OSCILLATOR_PARAMETERS}
DEFAULTS = {spec.name: spec.default for spec in OSCILLATOR_PARAMETERS}


@pytest.mark.parametrize('value, words', [
    (-1.0, 'below the minimum'),
    (0.0, 'below the minimum'),
    (math.nan, 'not finite'),
    (math.inf, 'not finite'),
    ('abc', 'wrong type str'),
    (True, 'wrong type bool'),
    (None, 'cannot be unset'),
])
def test_mass_rule_names_parameter_value_and_rule(value, words):
    reason = SPECS['mass'].check(value)
    assert reason.startswith('mass must be a finite number > 0 (kg or kg*m^2), got ')
    assert repr(value) in reason
    assert words in reason


def test_integer_for_a_double_is_coerced_exactly():
    spec = SPECS['mass']
    assert spec.coerce(2) == 2.0 and isinstance(spec.coerce(2), float)
    assert spec.check(spec.coerce(2)) is None
    assert spec.coerce(True) is True            # a bool is not a number here
    assert spec.coerce(2 ** 60 + 1) == 2 ** 60 + 1  # not representable: left to be rejected
    assert SPECS['joint_name'].coerce(3) == 3


def test_any_finite_stiffness_and_damping_are_legal():
    for value in (-1e6, -1.0, 0.0, 1e9):
        assert SPECS['stiffness'].check(value) is None
        assert SPECS['damping'].check(value) is None
    assert 'not finite' in SPECS['stiffness'].check(-math.inf)


def test_rate_and_joint_name_rules():
    assert SPECS['rate'].check(100000.0) is None
    assert 'above the maximum' in SPECS['rate'].check(100001.0)
    assert 'below the minimum' in SPECS['rate'].check(0.0)
    assert SPECS['joint_name'].check('  ').startswith('joint_name must be a string, not empty')


def test_target_node_rule():
    spec = {s.name: s for s in DIAGNOSTICS_PARAMETERS}['target_node']
    for good in ('', 'sdof_oscillator', '/robot/sdof_oscillator', 'ns/node_1'):
        assert spec.check(good) is None, good
    for bad in ('1node', 'a//b', 'bad-name', '/'):
        assert 'not a valid node name' in spec.check(bad), bad
    assert spec.read_only


def test_validate_returns_the_first_broken_rule():
    assert validate(OSCILLATOR_PARAMETERS, DEFAULTS) is None
    assert validate(OSCILLATOR_PARAMETERS, {'damping': 3.0, 'mass': -1.0}).startswith('mass ')
    assert validate(OSCILLATOR_PARAMETERS, {'unknown_parameter': 'x'}) is None


def test_joint_check_rejects_a_set_that_overflows_one_step():
    assert check_oscillator(DEFAULTS) is None
    # k/m = 1e300 at 0.1 Hz: expm of A*dt overflows double precision.
    values = {**DEFAULTS, 'mass': 1e-10, 'stiffness': 1e290, 'rate': 0.1}
    reason = check_oscillator(values)
    assert 'overflow' in reason and '0.1 Hz' in reason


def test_the_offline_parameters_are_all_an_offline_run_reads():
    offline = {spec.name: spec.default for spec in OFFLINE_PARAMETERS}
    assert check_oscillator(offline) is None
    assert system_from(offline).mass == offline['mass']
    assert excitation_from(offline).kind == offline['excitation.type']
    # What only a running node has (pacing, the topics, a model file being set) is not offline.
    for name in ('real_time_factor', 'publish_clock', 'force_timeout', 'force_limit',
                 'model_file'):
        assert not SPECS[name].offline, name


def test_command_line_options_are_the_names_with_dashes_and_the_old_short_ones():
    assert command_line_options(SPECS['initial_position']) == ('--initial-position',)
    assert command_line_options(SPECS['excitation.type']) == (
        '--excitation-type', '--excitation')
    assert command_line_options(SPECS['excitation.fourier_cosine']) == (
        '--excitation-fourier-cosine', '--fourier-cosine')
    # Issue 15 spells it `simulate --excitation table --table FILE`.
    assert command_line_options(SPECS['excitation.table']) == ('--excitation-table', '--table')
    every = [option for spec in OFFLINE_PARAMETERS for option in command_line_options(spec)]
    assert len(every) == len(set(every))


@pytest.mark.parametrize('name, text, value', [
    ('mass', '2', 2.0),
    ('mass', ' 1e-3 ', 1e-3),
    ('excitation.harmonics', '7', 7),
    ('excitation.fourier_cosine', '1,0.5', [1.0, 0.5]),
    ('excitation.fourier_cosine', '1, ,2', [1.0, 2.0]),
    ('excitation.fourier_cosine', '', []),
    ('publish_clock', 'True', True),
    ('excitation.repeat', 'false', False),
    ('excitation.sweep_steps', '1000', 1000),
    ('joint_name', 'arm joint', 'arm joint'),
])
def test_from_text_reads_the_parameters_type(name, text, value):
    spec = SPECS[name]
    assert spec.from_text(text) == value
    assert type(spec.from_text(text)) is spec.kind
    assert spec.check(spec.from_text(text)) is None
    assert spec.from_text(spec.as_text(value)) == value


@pytest.mark.parametrize('name, text', [
    ('mass', 'abc'), ('excitation.harmonics', '2.5'), ('excitation.fourier_sine', '1,x'),
    ('publish_clock', 'yes'),
])
def test_text_that_spells_no_value_is_rejected_by_the_rule(name, text):
    spec = SPECS[name]
    assert spec.from_text(text) == text
    reason = spec.check(spec.from_text(text))
    assert reason.startswith(f'{name} must be ') and 'wrong type str' in reason


def test_a_rule_without_its_unit_for_tables():
    spec = ParameterSpec('length', 1.0, 'A length', unit='m', minimum=0.0)
    assert spec.describe_rule() == 'a finite number >= 0 (m)'
    assert spec.describe_rule(with_unit=False) == 'a finite number >= 0'


def test_diagnostics_coefficients_obey_the_oscillators_rules():
    diagnostics = {spec.name: spec for spec in DIAGNOSTICS_PARAMETERS}
    for name in ('mass', 'stiffness', 'damping'):
        for value in (-1.0, 0.0, 2.0, math.nan):
            assert (diagnostics[name].check(value) is None) == (SPECS[name].check(value) is None)
        assert diagnostics[name].default == SPECS[name].default
        assert diagnostics[name].unit == SPECS[name].unit


@pytest.mark.parametrize('name, good, bad, words', [
    ('excitation.sweep_start', 1e5, 0.0, 'below the minimum'),
    ('excitation.sweep_stop', 1e-3, 1e5 + 1, 'above the maximum'),
    ('excitation.sweep_steps', 1, 1001, 'above the maximum'),
    ('excitation.sweep_steps', 1000, 0, 'below the minimum'),
    ('excitation.sweep_dwell', 1e-3, 0.0, 'below the minimum'),
    ('excitation.unbalance_mass', 0.0, -1e-3, 'below the minimum'),
    ('excitation.eccentricity', 0.0, -1e-3, 'below the minimum'),
    ('excitation.repeat', True, 1, 'wrong type int'),
    ('excitation.table', 'a.csv', 1.0, 'wrong type float'),
])
def test_the_rules_of_the_new_excitation_parameters(name, good, bad, words):
    spec = SPECS[name]
    assert spec.offline
    assert spec.check(good) is None
    assert words in spec.check(bad) and spec.check(bad).startswith(f'{name} must be ')


def test_the_type_rule_lists_every_excitation():
    rule = SPECS['excitation.type'].describe_rule()
    assert rule.endswith('table, base, unbalance, sweep')
    for kind in ('table', 'base', 'unbalance', 'sweep'):
        assert SPECS['excitation.type'].check(kind) is None
        assert kind in SPECS['excitation.type'].description


def test_excitation_from_carries_the_new_fields_and_the_table_of_a_table_type():
    table = ForceTable([0.0, 1.0], [2.0, 4.0])
    values = {**DEFAULTS, 'excitation.type': 'table', 'excitation.repeat': True,
              'excitation.amplitude': 3.0}
    excitation = excitation_from(values, table)
    assert excitation.table is table and excitation.repeat
    assert excitation.force(0.5) == 3.0 * 3.0
    sweep = excitation_from({**DEFAULTS, 'excitation.type': 'sweep',
                             'excitation.sweep_start': 2.0, 'excitation.sweep_stop': 32.0,
                             'excitation.sweep_steps': 5, 'excitation.sweep_dwell': 0.5}, table)
    assert sweep.sweep_frequencies() == pytest.approx((2.0, 4.0, 8.0, 16.0, 32.0))
    assert sweep.sweep_dwells()[-1][:2] == (2.0, 2.5)
    # Only a table excitation holds the table (so the others compare as before).
    assert sweep.table is None
    unbalance = excitation_from({**DEFAULTS, 'excitation.type': 'unbalance',
                                 'excitation.unbalance_mass': 0.5,
                                 'excitation.eccentricity': 0.01,
                                 'excitation.frequency': 2.0})
    assert unbalance.unbalance_force == pytest.approx(0.5 * 0.01 * (4 * math.pi) ** 2)


def test_joint_check_of_the_new_excitations():
    assert check_oscillator({**DEFAULTS, 'excitation.type': 'table'}) == (
        'excitation: a table excitation needs a table (excitation.table), got none')
    table = ForceTable([0.0, 1.0], [0.0, 1.0])
    assert check_oscillator({**DEFAULTS, 'excitation.type': 'table'}, table) is None
    # The force of a support motion, c dy/dt + k y, is checked on the system it drives.
    base = {**DEFAULTS, 'excitation.type': 'base', 'excitation.amplitude': 1e6}
    assert check_oscillator(base) is None
    reason = check_oscillator({**base, 'stiffness': 1e300})
    assert reason.startswith('excitation: ') and 'beyond force_limit' in reason
    reason = check_oscillator({**base, 'stiffness': 1e303, 'mass': 1e300})
    assert reason.startswith('excitation: ') and 'overflows' in reason


@pytest.mark.parametrize('changes, words', [
    # Each of these once stopped a node's stepping or published NaN.
    ({'excitation.type': 'periodic', 'excitation.fourier_cosine': [1e308, 1e308, 1e308]},
     'beyond force_limit'),
    ({'excitation.type': 'harmonic', 'excitation.amplitude': 2e9}, 'beyond force_limit'),
    ({'excitation.type': 'base', 'excitation.amplitude': 1e8}, 'beyond force_limit'),
    ({'excitation.type': 'impulse', 'excitation.impulse': 1.0, 'excitation.period': 1e-308},
     'excitation.period must be'),
    ({'real_time_factor': 1e-308}, 'real_time_factor must be'),
    ({'initial_position': 2e9}, 'beyond state_limit'),
])
def test_inputs_that_would_stop_the_stepping_are_refused(changes, words):
    values = {**DEFAULTS, **changes}
    reason = validate(OSCILLATOR_PARAMETERS, values) or check_oscillator(values)
    assert reason is not None and words in reason, reason


def test_the_excitation_force_may_reach_force_limit_itself():
    at_limit = {**DEFAULTS, 'excitation.type': 'harmonic', 'excitation.amplitude': 1e9}
    assert check_oscillator(at_limit) is None
    assert 'beyond force_limit' in check_oscillator({**at_limit, 'force_limit': 1e8})


def test_an_excitation_is_built_again_for_equal_values_of_another_type():
    """True == 1.0 and 20 == 20.0: the last excitation kept is not handed back for them."""
    values = {**DEFAULTS, 'excitation.type': 'sweep', 'excitation.amplitude': 1.0,
              'excitation.sweep_steps': 20}
    assert excitation_from(values).sweep_steps == 20
    with pytest.raises(ValueError):
        excitation_from({**values, 'excitation.sweep_steps': 20.0})
    assert excitation_from(values).amplitude == 1.0
    with pytest.raises(ValueError):
        excitation_from({**values, 'excitation.amplitude': True})
