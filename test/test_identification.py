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

"""Identification from sampled closed-form responses: no ROS, no integrator of ours."""

import math

from closed_forms import free_response
import numpy as np
import pytest
from sdof_ros.analysis.identification import energy_decay
from sdof_ros.analysis.identification import fit_arx
from sdof_ros.analysis.identification import fit_decrement
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.system import SdofSystem

RATE = 200.0


def sampled(m, k, c, x0=0.1, v0=0.0, duration=8.0, rate=RATE):
    t = np.arange(round(duration * rate) + 1) / rate
    return t, free_response(m, k, c, x0, v0)(t)


@pytest.mark.parametrize('m, k, c, regime', [
    (1.0, 100.0, 1.0, 'underdamped'),
    (2.5, 40.0, 0.0, 'undamped'),
    (1.0, 4.0, 10.0, 'overdamped'),
    (1.0, 4.0, 4.0, 'critically_damped'),
    (1.0, 100.0, -0.4, 'negatively_damped'),
])
def test_arx_recovers_natural_frequency_and_damping_of_each_regime(m, k, c, regime):
    t, x = sampled(m, k, c, duration=4.0)
    fit = fit_arx(t, x, np.zeros_like(x))
    wn, zeta = math.sqrt(k / m), c / (2.0 * math.sqrt(k * m))
    assert fit.characteristics.regime == regime
    assert fit.estimate.natural_frequency == pytest.approx(wn, rel=1e-7)
    assert fit.estimate.damping_ratio == pytest.approx(zeta, rel=1e-7, abs=1e-9)
    assert fit.stiffness_per_mass == pytest.approx(k / m, rel=1e-7)
    assert fit.static_compliance is None


def test_decrement_of_a_textbook_amplitude_ratio():
    # Successive maxima in the ratio 2: delta = ln 2 = 0.6931, zeta = 0.1097 (Rao, Mechanical
    # Vibrations: "ratio of successive amplitudes 2" gives zeta = 0.110).
    omega = 2.0 * math.pi
    t = np.arange(4001) / 1000.0
    x = np.exp(-math.log(2.0) * t) * np.cos(omega * t)  # a period of 1 s
    fit = fit_decrement(t, x)
    assert fit.estimate.log_decrement == pytest.approx(math.log(2.0), rel=1e-4)
    assert fit.estimate.damping_ratio == pytest.approx(0.1097, abs=5e-5)
    assert fit.estimate.damped_frequency == pytest.approx(omega, rel=1e-4)


@pytest.mark.parametrize('c', [1.0, 0.2, 0.0, -0.3])
def test_decrement_matches_the_model(c):
    m, k = 1.0, 100.0
    t, x = sampled(m, k, c)
    fit = fit_decrement(t, x)
    zeta = c / (2.0 * math.sqrt(k * m))
    assert fit.estimate.damping_ratio == pytest.approx(zeta, rel=1e-4, abs=1e-7)
    assert fit.estimate.natural_frequency == pytest.approx(10.0, rel=1e-5)
    assert fit.peak_times.size == 25  # 8 s of a 0.628 s period, the extremum at t = 0 aside
    assert fit.estimate.damping_ratio_spread is not None


def test_decrement_needs_an_oscillation():
    t, x = sampled(1.0, 4.0, 10.0)
    with pytest.raises(IdentificationError, match='no oscillation'):
        fit_decrement(t, x)


def test_gaps_from_dropped_messages_do_not_bias_the_fit():
    t, x = sampled(1.0, 100.0, 1.0)
    keep = np.ones(t.size, dtype=bool)
    keep[np.random.default_rng(3).choice(t.size, 200, replace=False)] = False
    fit = fit_arx(t[keep], x[keep], np.zeros(np.count_nonzero(keep)))
    assert fit.estimate.natural_frequency == pytest.approx(10.0, rel=1e-8)
    assert fit.estimate.damping_ratio == pytest.approx(0.05, rel=1e-7)
    assert fit.rows < t.size - 200
    decrement = fit_decrement(t[keep], x[keep])
    assert decrement.estimate.damping_ratio == pytest.approx(0.05, rel=1e-3)


def test_held_force_identifies_mass_stiffness_and_damping():
    # A step of F held from t = 0 on a system at rest: x = F/k (1 - free response).
    m, k, c, force = 2.0, 300.0, 3.0, 5.0
    t = np.arange(2001) / 1000.0
    x = force / k * (1.0 - free_response(m, k, c, 1.0, 0.0)(t))
    f = np.full(t.size, force)
    fit = fit_arx(t, x, f)
    assert 1.0 / fit.static_compliance == pytest.approx(k, rel=1e-7)
    assert fit.stiffness_per_mass == pytest.approx(k / m, rel=1e-7)
    assert fit.damping_per_mass == pytest.approx(c / m, rel=1e-6)


def test_energy_of_light_damping_decays_at_twice_zeta_omega():
    m, k, c = 1.0, 100.0, 1.0
    t = np.arange(8001) / 1000.0
    x = free_response(m, k, c, 0.1, 0.0)(t)
    v = np.gradient(x, t)
    rate, loss, _ = energy_decay(t, 0.5 * m * v * v + 0.5 * k * x * x, 2 * math.pi / 9.9875)
    assert rate == pytest.approx(2 * 0.05 * 10.0, rel=1e-2)
    assert loss == pytest.approx(1.0 - math.exp(-2 * 0.3146), rel=1e-2)


@pytest.mark.parametrize('x, reason', [
    (np.full(100, 0.25), 'stays at 0.25'),
    (np.zeros(100), 'stays at 0'),
    (0.1 * 0.5 ** np.arange(100.0), 'proportional'),
    ((-0.9) ** np.arange(100.0) + 0.5 ** np.arange(100.0), 'negative real axis'),
])
def test_what_cannot_be_identified_says_why(x, reason):
    t = np.arange(x.size) / 100.0
    with pytest.raises(IdentificationError, match=reason):
        fit_arx(t, x, np.zeros_like(x))


def test_too_few_samples():
    with pytest.raises(IdentificationError, match='too little motion'):
        fit_arx([0.0, 0.01, 0.02], [0.1, 0.05, 0.0], [0.0, 0.0, 0.0])


def test_a_force_that_begins_in_the_last_row_costs_the_robust_fit_no_good_rows():
    # The force column then has one non-zero entry: that row alone sets b1 and goes, and the
    # columns left all zeros must not make some valid row look as if it alone set a direction.
    m, k, c, force, dt = 1.0, 100.0, 1.0, 5.0, 0.001
    integrator = ExactIntegrator(SdofSystem(m, k, c), dt, position=0.1)
    forces = np.zeros(2001)
    forces[-2] = force   # held over the last step: it moves only the newest sample
    x = [integrator.position]
    for f in forces[:-1]:
        x.append(integrator.step(f)[0])
    fit = fit_arx(np.arange(forces.size) * dt, np.array(x), forces, robust=True)
    assert fit.estimate.natural_frequency == pytest.approx(math.sqrt(k / m), rel=1e-9)
    assert fit.estimate.damping_ratio == pytest.approx(c / (2.0 * math.sqrt(k * m)), rel=1e-7)
    assert fit.rejected_rows <= 1
