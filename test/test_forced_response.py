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

"""Forced response, time-domain measures, sampling and the diagnostics levels, by the book."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from sdof_ros.physics.assessment import assess
from sdof_ros.physics.assessment import ERROR
from sdof_ros.physics.assessment import OK
from sdof_ros.physics.assessment import WARN
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.forced_response import forced_response
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.sampling import sampling
from sdof_ros.physics.system import SdofSystem
from sdof_ros.physics.time_response import time_response

# omega_n = 10 rad/s, zeta = 0.05.
LIGHT = SdofSystem(1.0, 100.0, 1.0)


def harmonic(omega, amplitude=1.0):
    return Excitation('harmonic', amplitude=amplitude, frequency=omega / (2.0 * math.pi))


def test_at_resonance_the_magnification_is_one_over_two_zeta_and_the_lag_a_quarter_cycle():
    driven = forced_response(LIGHT, harmonic(10.0))
    assert driven.frequency_ratio == pytest.approx(1.0, rel=1e-15)
    assert driven.magnification_factor == pytest.approx(1.0 / (2 * 0.05), rel=1e-12)
    assert driven.phase_lag == pytest.approx(math.pi / 2, abs=1e-12)


def test_the_peak_sits_at_omega_n_sqrt_one_minus_two_zeta_squared():
    zeta = 0.05
    ratios = np.linspace(0.9, 1.1, 20001)
    magnification = [forced_response(LIGHT, harmonic(10.0 * r)).magnification_factor
                     for r in ratios]
    peak = int(np.argmax(magnification))
    assert ratios[peak] == pytest.approx(math.sqrt(1 - 2 * zeta ** 2), abs=1e-5)
    assert magnification[peak] == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta ** 2)),
                                                rel=1e-8)


@pytest.mark.parametrize('damping', [0.0, 0.4, 2.0, 10.0])
def test_transmissibility_is_one_at_root_two_whatever_the_damping(damping):
    system = SdofSystem(1.0, 100.0, damping)
    assert forced_response(system, harmonic(10.0 * math.sqrt(2))).transmissibility == \
        pytest.approx(1.0, rel=1e-12)
    assert forced_response(system, harmonic(10.0 * 2.0)).transmissibility < 1.0


def test_far_below_and_far_above_resonance():
    slow = forced_response(LIGHT, harmonic(1e-3))
    fast = forced_response(LIGHT, harmonic(1e4))
    assert slow.magnification_factor == pytest.approx(1.0, rel=1e-6)
    assert slow.phase_lag == pytest.approx(2 * 0.05 * 1e-4, rel=1e-6)
    assert fast.magnification_factor == pytest.approx(1.0 / (1e3) ** 2, rel=1e-5)
    assert fast.phase_lag == pytest.approx(math.pi - math.atan(2 * 0.05 * 1e3 / (1e6 - 1)),
                                           rel=1e-12)


def test_the_steady_amplitude_is_what_the_exact_integration_settles_to():
    # F0 = 3 N at r = 1.3; after 60 s (30 time constants) only the steady state is left.
    excitation = harmonic(13.0, amplitude=3.0)
    driven = forced_response(LIGHT, excitation)
    integrator = ExactIntegrator(LIGHT, 1e-3, excitation=excitation)
    for _ in range(60000):
        integrator.step()
    peak = max(abs(integrator.step()[0]) for _ in range(2000))
    assert peak == pytest.approx(driven.steady_state_amplitude, rel=1e-5)
    assert driven.steady_state_amplitude == pytest.approx(
        3.0 / 100.0 / math.hypot(1 - 1.69, 2 * 0.05 * 1.3), rel=1e-12)


def test_unbalance_force_grows_with_the_square_of_the_speed():
    def amplitude(omega):
        rotor = Excitation('unbalance', frequency=omega / (2 * math.pi), unbalance_mass=0.1,
                           eccentricity=0.01)
        return forced_response(LIGHT, rotor).steady_state_amplitude
    # Far above resonance the amplitude tends to m_u e / m, the textbook limit.
    assert amplitude(1e4) == pytest.approx(0.1 * 0.01 / 1.0, rel=1e-5)
    r = 2.0
    assert amplitude(20.0) == pytest.approx(
        0.1 * 0.01 * 400.0 / 100.0 / math.hypot(1 - r * r, 2 * 0.05 * r), rel=1e-12)


def test_base_motion_moves_the_mass_by_the_transmissibility():
    support = Excitation('base', amplitude=0.002, frequency=20.0 / (2 * math.pi))
    driven = forced_response(LIGHT, support)
    r = 2.0
    expected = math.hypot(1, 2 * 0.05 * r) / math.hypot(1 - r * r, 2 * 0.05 * r)
    assert driven.transmissibility == pytest.approx(expected, rel=1e-12)
    assert driven.steady_state_amplitude == pytest.approx(0.002 * expected, rel=1e-12)


@pytest.mark.parametrize('excitation, fundamental', [
    # Explicit terms: a_1 = 0.6, b_1 = 0.8 (F_1 = 1 N), a_2 = 0.2, b_3 = 0.5.
    (Excitation('periodic', frequency=2.0, fourier_cosine=(0.6, 0.2),
                fourier_sine=(0.8, 0.0, 0.5)), 1.0),
    # A square wave of 2 N, three terms: the fundamental of the series is 4 F / pi.
    (Excitation('periodic', amplitude=2.0, frequency=2.0, harmonics=3), 8.0 / math.pi),
])
def test_a_periodic_drive_is_assessed_at_its_fundamental(excitation, fundamental):
    [(n, a1, b1)] = [term for term in excitation.fourier_terms() if term[0] == 1]
    assert math.hypot(a1, b1) == pytest.approx(fundamental, rel=1e-12)
    # 2 Hz on omega_n = 10 rad/s: r = 0.4 pi; the harmonics at 2 r and 3 r do not count.
    r, zeta = 4.0 * math.pi / 10.0, 0.05
    magnification = 1.0 / math.hypot(1.0 - r * r, 2.0 * zeta * r)
    lag = math.atan2(2.0 * zeta * r, 1.0 - r * r)
    driven = forced_response(LIGHT, excitation)
    assert driven.driving_frequency == pytest.approx(4.0 * math.pi, rel=1e-15)
    assert driven.frequency_ratio == pytest.approx(r, rel=1e-15)
    assert driven.magnification_factor == pytest.approx(magnification, rel=1e-12)
    assert driven.phase_lag == pytest.approx(lag, rel=1e-12)
    assert driven.steady_state_amplitude == pytest.approx(
        magnification * math.hypot(a1, b1) / 100.0, rel=1e-12)
    values = dict(assess(LIGHT, excitation, rate_hz=1000.0).key_values)
    assert float(values['magnification_factor']) == pytest.approx(magnification, rel=1e-12)
    assert float(values['steady_state_amplitude']) == pytest.approx(
        driven.steady_state_amplitude, rel=1e-15)
    # The exact integration agrees: after 60 s (30 time constants, e^-30 of the transient
    # left) the first harmonic of the motion over 10 periods of 500 steps is X_1 = M F_1 / k,
    # lagging the force's first harmonic a_1 cos + b_1 sin = F_1 sin(theta + psi) by phi. Over
    # whole periods the other harmonics are orthogonal to it in the sum: rounding is left.
    rows = exact_response(LIGHT, dt=1e-3, steps=65000, excitation=excitation)[-5000:]
    theta = 4.0 * math.pi * rows[:, 0]
    cosine = 2.0 * float(np.mean(rows[:, 1] * np.cos(theta)))
    sine = 2.0 * float(np.mean(rows[:, 1] * np.sin(theta)))
    assert math.hypot(cosine, sine) == pytest.approx(driven.steady_state_amplitude, rel=1e-9)
    seen_lag = (math.atan2(a1, b1) - math.atan2(cosine, sine)) % (2.0 * math.pi)
    assert seen_lag == pytest.approx(driven.phase_lag, rel=1e-9)


def test_undamped_and_driven_at_resonance_is_unbounded():
    driven = forced_response(SdofSystem(1.0, 100.0, 0.0), harmonic(10.0))
    assert driven.unbounded
    assert driven.magnification_factor is None and driven.steady_state_amplitude is None
    found = assess(SdofSystem(1.0, 100.0, 0.0), harmonic(10.0), rate_hz=1000.0)
    assert found.level == ERROR
    assert 'unbounded growth' in found.message


@pytest.mark.parametrize('system, excitation', [
    (LIGHT, Excitation()),                                  # nothing drives it
    (SdofSystem(1.0, 0.0, 1.0), harmonic(1.0)),             # no natural frequency
    (SdofSystem(1.0, -4.0, 1.0), harmonic(1.0)),
    (SdofSystem(1.0, 100.0, -1.0), harmonic(1.0)),          # no steady state
])
def test_forced_quantities_that_do_not_exist_are_undefined(system, excitation):
    values = dict(assess(system, excitation, rate_hz=100.0).key_values)
    for key in ('frequency_ratio', 'magnification_factor', 'phase_lag', 'transmissibility',
                'steady_state_amplitude'):
        assert values[key] == 'undefined', key


def test_near_resonance_is_a_warning_above_the_threshold():
    near = assess(LIGHT, harmonic(10.0), rate_hz=1000.0, resonance_warning=5.0)
    assert near.level == WARN and 'near resonance' in near.message
    assert assess(LIGHT, harmonic(10.0), rate_hz=1000.0, resonance_warning=20.0).level == OK
    assert assess(LIGHT, harmonic(30.0), rate_hz=1000.0).level == OK


def test_time_constants_of_an_underdamped_and_an_overdamped_system():
    light = time_response(characterize(LIGHT))
    assert light.time_constant == pytest.approx(1 / (0.05 * 10.0), rel=1e-12)
    assert light.settling_time == pytest.approx(math.log(50) * 2.0, rel=1e-12)
    assert light.time_constant_fast is None
    # m = 1, c = 2.5, k = 1: poles -2 and -0.5 1/s.
    heavy = time_response(characterize(SdofSystem(1.0, 1.0, 2.5)))
    assert heavy.time_constant == pytest.approx(2.0, rel=1e-12)
    assert heavy.time_constant_fast == pytest.approx(0.5, rel=1e-12)
    assert heavy.half_power_bandwidth is None
    assert heavy.growth_rate is None


def test_half_power_bandwidth_against_the_half_power_points_found_numerically():
    zeta, natural = 0.05, 10.0

    def excess(omega):
        r = omega / natural
        peak = 1 / (2 * zeta * math.sqrt(1 - zeta ** 2))
        return 1 / ((1 - r * r) ** 2 + (2 * zeta * r) ** 2) - peak ** 2 / 2
    peak_at = natural * math.sqrt(1 - 2 * zeta ** 2)
    low, high = brentq(excess, 5.0, peak_at), brentq(excess, peak_at, 15.0)
    bandwidth = time_response(characterize(LIGHT)).half_power_bandwidth
    assert bandwidth == pytest.approx(high - low, rel=1e-9)
    assert bandwidth == pytest.approx(2 * zeta * natural, rel=0.01)


def test_an_unstable_system_reports_its_growth():
    measures = time_response(characterize(SdofSystem(1.0, 100.0, -0.2)))
    assert measures.growth_rate == pytest.approx(0.1, rel=1e-12)
    assert measures.doubling_time == pytest.approx(math.log(2) / 0.1, rel=1e-12)
    assert measures.time_constant is None and measures.settling_time is None


def test_samples_per_period_of_the_system_and_of_a_faster_excitation():
    one_hertz = SdofSystem(1.0, (2 * math.pi) ** 2, 0.0)
    assert sampling(characterize(one_hertz), 100.0).samples_per_period == \
        pytest.approx(100.0, rel=1e-12)
    # A 2 Hz square wave of 5 terms reaches its 9th harmonic, 18 Hz.
    square = Excitation('periodic', amplitude=1.0, frequency=2.0, harmonics=5)
    adequacy = sampling(characterize(one_hertz), 100.0, square)
    assert adequacy.samples_per_period == pytest.approx(100.0 / 18.0, rel=1e-12)
    assert adequacy.nyquist_ratio == pytest.approx(18.0 / 50.0, rel=1e-12)
    # Real poles: the fastest |s| counts.
    heavy = sampling(characterize(SdofSystem(1.0, 1.0, 2.5)), 10.0)
    assert heavy.fastest_frequency == pytest.approx(2.0, rel=1e-12)


@pytest.mark.parametrize('rate_hz, level', [(21.0, OK), (19.0, WARN), (2.1, WARN),
                                            (1.9, ERROR)])
def test_sampling_levels_on_each_side_of_the_thresholds(rate_hz, level):
    one_hertz_light = SdofSystem(1.0, (2 * math.pi) ** 2 / (1 - 0.01 ** 2), 0.02 * 2 * math.pi
                                 / math.sqrt(1 - 0.01 ** 2))
    found = assess(one_hertz_light, Excitation(), rate_hz)
    values = dict(found.key_values)
    assert float(values['samples_per_period']) == pytest.approx(rate_hz, rel=1e-9)
    assert found.level == level
    if level != OK:
        assert 'samples per period' in found.message
