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

"""Regime, stability and modal quantities against textbook formulas worked out by hand."""

import math

import pytest

from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import FIELDS
from sdof_ros.physics.characteristics import key_values
from sdof_ros.physics.characteristics import MASS_DEPENDENT_FIELDS
from sdof_ros.physics.system import SdofSystem


def test_lightly_damped_textbook_values():
    # m = 1 kg, k = 100 N/m, c = 1 N*s/m.
    ch = characterize(SdofSystem(1.0, 100.0, 1.0))
    assert ch.natural_frequency == pytest.approx(10.0, rel=1e-15)        # sqrt(k/m)
    assert ch.natural_frequency_hz == pytest.approx(1.5915494309189535)  # 10 / (2 pi)
    assert ch.period == pytest.approx(0.6283185307179586)                # 2 pi / 10
    assert ch.critical_damping == pytest.approx(20.0)                    # 2 sqrt(k m)
    assert ch.damping_ratio == pytest.approx(0.05)                       # c / c_c
    assert ch.damped_frequency == pytest.approx(9.987492177719089)       # 10 sqrt(1 - 0.05^2)
    assert ch.log_decrement == pytest.approx(0.31455270228880017)        # 2 pi z / sqrt(1-z^2)
    assert ch.quality_factor == pytest.approx(10.0)                      # 1 / (2 zeta)
    assert ch.regime == 'underdamped'
    assert ch.stability == 'asymptotically_stable'
    # Poles -zeta wn +- j wd.
    assert ch.poles[0] == pytest.approx(complex(-0.5, 9.987492177719089))
    assert ch.poles[1] == pytest.approx(complex(-0.5, -9.987492177719089))


@pytest.mark.parametrize('m, k, c, regime, stability, poles', [
    # undamped: +-j sqrt(k/m) = +-2j
    (4.0, 16.0, 0.0, 'undamped', 'marginally_stable', (2j, -2j)),
    # critically damped: double pole -c/(2m) = -2
    (1.0, 4.0, 4.0, 'critically_damped', 'asymptotically_stable', (-2.0, -2.0)),
    # overdamped: (-10 +- sqrt(100 - 64))/2 = -2, -8
    (1.0, 16.0, 10.0, 'overdamped', 'asymptotically_stable', (-8.0, -2.0)),
    # negative damping, |zeta| < 1: 0.5 +- j sqrt(16 - 0.25)
    (1.0, 16.0, -1.0, 'negatively_damped', 'unstable_flutter',
     (complex(0.5, math.sqrt(15.75)), complex(0.5, -math.sqrt(15.75)))),
    # negative damping, |zeta| > 1: (10 +- 6)/2 = 2, 8, real poles in the right half-plane
    (1.0, 16.0, -10.0, 'negatively_damped', 'unstable_divergence', (2.0, 8.0)),
    # negative stiffness: +-sqrt(9) = +-3
    (1.0, -9.0, 0.0, 'negative_stiffness', 'unstable_divergence', (-3.0, 3.0)),
    # zero stiffness, damped: 0 and -c/m = -4
    (0.5, 0.0, 2.0, 'no_restoring_force', 'marginally_stable', (-4.0, 0.0)),
    # a free mass: double pole at 0, drifts
    (3.0, 0.0, 0.0, 'no_restoring_force', 'unstable_divergence', (0.0, 0.0)),
    # zero stiffness, negative damping: 0 and +c/m
    (1.0, 0.0, -1.0, 'no_restoring_force', 'unstable_divergence', (0.0, 1.0)),
])
def test_regime_stability_and_poles(m, k, c, regime, stability, poles):
    ch = characterize(SdofSystem(m, k, c))
    assert ch.regime == regime
    assert ch.stability == stability
    assert sorted(ch.poles, key=lambda p: (p.real, p.imag)) == pytest.approx(
        sorted((complex(p) for p in poles), key=lambda p: (p.real, p.imag)), abs=1e-12)


def test_quantities_that_do_not_exist_are_none():
    for system in (SdofSystem(1.0, -9.0, 1.0), SdofSystem(1.0, 0.0, 1.0)):
        ch = characterize(system)
        assert ch.natural_frequency is None
        assert ch.damping_ratio is None
        assert ch.critical_damping is None
        assert ch.damped_frequency is None
    overdamped = characterize(SdofSystem(1.0, 16.0, 10.0))
    assert overdamped.damped_frequency is None
    assert overdamped.log_decrement is None
    assert characterize(SdofSystem(1.0, 16.0, 0.0)).quality_factor is None


def test_critical_damping_within_tolerance():
    # c = 2 m sqrt(k/m) with m = 0.7, k = 11 is 2 sqrt(k m) in exact arithmetic, but in double
    # precision c / (2 sqrt(k m)) = 1.0000000000000002.
    m, k = 0.7, 11.0
    c = 2 * m * math.sqrt(k / m)
    assert c / (2 * math.sqrt(k * m)) != 1.0
    assert characterize(SdofSystem(m, k, c)).regime == 'critically_damped'
    assert characterize(SdofSystem(m, k, c * (1 + 1e-6))).regime == 'overdamped'
    assert characterize(SdofSystem(m, k, c * (1 - 1e-6))).regime == 'underdamped'
    # A wider tolerance takes those in; a zero one takes only an exact 1.
    assert characterize(SdofSystem(m, k, c * (1 + 1e-6)), 1e-5).regime == 'critically_damped'
    assert characterize(SdofSystem(m, k, c), 0.0).regime == 'overdamped'


def test_key_values_are_numeric_strings_or_say_undefined():
    values = dict(key_values(characterize(SdofSystem(1.0, 100.0, 1.0))))
    for key in ('natural_frequency', 'natural_frequency_hz', 'damping_ratio',
                'critical_damping', 'damped_frequency', 'pole_1_real', 'pole_1_imag'):
        float(values[key])  # parses as a number, as plotting tools need
    assert float(values['damping_ratio']) == 0.05
    assert values['regime'] == 'underdamped'
    assert values['stability'] == 'asymptotically_stable'
    assert values['poles'] == '-0.5+9.987492177719089j -0.5-9.987492177719089j'
    diverging = dict(key_values(characterize(SdofSystem(1.0, -4.0, 0.0))))
    assert diverging['natural_frequency'] == 'undefined'
    assert diverging['damping_ratio'] == 'undefined'
    assert 'nan' not in ' '.join(diverging.values()).lower()


def test_fields_are_the_one_serialisation_in_one_order():
    ch = characterize(SdofSystem(2.0, 50.0, 1.0))
    assert [name for name, _ in ch.fields()] == list(FIELDS)
    assert dict(ch.fields()) == {name: getattr(ch, name) for name in FIELDS}
    assert ch.as_dict() == dict(ch.fields(), poles=[[p.real, p.imag] for p in ch.poles])
    assert list(ch.as_dict(per_unit_mass=True)) == [
        name for name in FIELDS if name not in MASS_DEPENDENT_FIELDS]
    # The /diagnostics keys: the coefficients, the fields, then the poles' parts.
    assert [key for key, _ in key_values(ch)] == [
        'mass', 'stiffness', 'damping', *FIELDS,
        'pole_1_real', 'pole_1_imag', 'pole_2_real', 'pole_2_imag']


@pytest.mark.parametrize('m, k, c', [(2.0, 50.0, 1.0), (0.5, 8.0, 10.0), (3.0, 12.0, 12.0),
                                     (4.0, 1.0, -0.5), (2.0, -8.0, 1.0)])
def test_what_is_left_out_per_unit_mass_is_what_needs_the_mass(m, k, c):
    # A motion fixes only k/m and c/m: the system and its unit-mass twin move alike.
    system, twin = characterize(SdofSystem(m, k, c)), characterize(SdofSystem(1.0, k / m, c / m))
    for name, value in system.fields(per_unit_mass=True):
        if isinstance(value, str):
            assert getattr(twin, name) == value, name
        elif name == 'poles':
            assert twin.poles == pytest.approx(value, rel=1e-12, abs=1e-12)
        elif value is None:
            assert getattr(twin, name) is None, name
        else:
            assert getattr(twin, name) == pytest.approx(value, rel=1e-12), name
    if k > 0.0:  # c_c = 2 sqrt(k m) scales with the mass
        assert twin.critical_damping == pytest.approx(system.critical_damping / m)
