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

from sdof_ros.interface.parameter_spec import validate
from sdof_ros.interface.parameters import check_oscillator
from sdof_ros.interface.parameters import DIAGNOSTICS_PARAMETERS
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS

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
