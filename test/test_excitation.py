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

"""Built-in excitations integrated exactly, against closed-form transient + steady state."""

import math

from closed_forms import forced_closed_form
from closed_forms import free_response
import numpy as np
import pytest

from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.system import SdofSystem

STEPS = 100_000
TOLERANCE = 1e-9  # max |x - x_exact| over 1e5 steps, relative to max |x_exact|
X0, V0 = 0.01, -0.2

REGIMES = {
    'underdamped': (1.0, 100.0, 1.0),
    'overdamped': (1.0, 100.0, 50.0),
    'critically_damped': (2.0, 8.0, 8.0),
    'undamped': (1.0, 100.0, 0.0),
    'negatively_damped': (0.5, 200.0, -0.02),
}


def run(m, k, c, excitation, dt, steps=STEPS, x0=X0, v0=V0):
    integrator = ExactIntegrator(SdofSystem(m, k, c), dt, x0, v0, excitation)
    positions = np.empty(steps + 1)
    forces = np.empty(steps + 1)
    positions[0], forces[0] = integrator.position, integrator.excitation_force()
    for i in range(1, steps + 1):
        positions[i] = integrator.step()[0]
        forces[i] = integrator.excitation_force()
    return np.arange(steps + 1) * dt, positions, forces


def relative_error(x, exact):
    return np.max(np.abs(x - exact)) / np.max(np.abs(exact))


@pytest.mark.parametrize('regime', sorted(REGIMES))
def test_constant_force(regime):
    m, k, c = REGIMES[regime]
    excitation = Excitation('constant', amplitude=3.0, offset=0.5)
    duration = 20 * 2 * math.pi / math.sqrt(k / m)
    t, x, forces = run(m, k, c, excitation, duration / STEPS)
    exact = forced_closed_form(m, k, c, [], 3.5, 0.0, 0.0, X0, V0)(t)
    assert relative_error(x, exact) <= TOLERANCE
    assert np.all(forces == 3.5)


@pytest.mark.parametrize('frequency_ratio', [0.95, 5.0], ids=['near', 'far'])
@pytest.mark.parametrize('regime', sorted(REGIMES))
def test_harmonic_force_near_and_far_from_resonance(regime, frequency_ratio):
    m, k, c = REGIMES[regime]
    wn = math.sqrt(k / m)
    w = frequency_ratio * wn
    excitation = Excitation('harmonic', amplitude=2.0, frequency=w / (2 * math.pi), phase=0.3)
    duration = 20 * 2 * math.pi / min(w, wn)
    t, x, forces = run(m, k, c, excitation, duration / STEPS)
    exact = forced_closed_form(m, k, c, [(1, 0.0, 2.0)], 0.0, w, 0.3, X0, V0)(t)
    assert relative_error(x, exact) <= TOLERANCE
    np.testing.assert_allclose(forces, 2.0 * np.sin(w * t + 0.3), rtol=0, atol=1e-9)


def test_undamped_resonance_grows_linearly():
    # f = F sin(wn t): x_p = -(F / (2 m wn)) t cos(wn t), plus the free response fitting
    # x(0) = x0, v(0) = v0 - x_p'(0) = v0 + F / (2 m wn).
    m, k, force = 1.0, 100.0, 2.0
    wn = 10.0
    excitation = Excitation('harmonic', amplitude=force, frequency=wn / (2 * math.pi))
    duration = 100 * 2 * math.pi / wn
    t, x, _ = run(m, k, 0.0, excitation, duration / STEPS)
    exact = (-(force / (2 * m * wn)) * t * np.cos(wn * t)
             + free_response(m, k, 0.0, X0, V0 + force / (2 * m * wn))(t))
    assert relative_error(x, exact) <= TOLERANCE
    assert np.max(np.abs(x[-1000:])) > 50 * np.max(np.abs(x[:1000]))  # grows with t


@pytest.mark.parametrize('waveform', ['square', 'triangle', 'sawtooth'])
def test_periodic_waveform_is_the_sum_of_its_harmonics(waveform):
    m, k, c = REGIMES['underdamped']
    w = 3.0
    excitation = Excitation('periodic', amplitude=1.5, frequency=w / (2 * math.pi),
                            waveform=waveform, harmonics=5, offset=0.2, phase=0.1)
    terms = excitation.fourier_terms()
    assert len(terms) == 5
    duration = 20 * 2 * math.pi / w
    t, x, _ = run(m, k, c, excitation, duration / STEPS)
    exact = forced_closed_form(m, k, c, terms, 0.2, w, 0.1, X0, V0)(t)
    assert relative_error(x, exact) <= TOLERANCE


def test_explicit_fourier_coefficients():
    m, k, c = REGIMES['overdamped']
    w = 7.0
    excitation = Excitation('periodic', frequency=w / (2 * math.pi),
                            fourier_cosine=(1.0, 0.0, -0.5), fourier_sine=(0.0, 2.0))
    assert excitation.fourier_terms() == [(1, 1.0, 0.0), (2, 0.0, 2.0), (3, -0.5, 0.0)]
    duration = 20 * 2 * math.pi / w
    t, x, _ = run(m, k, c, excitation, duration / STEPS)
    exact = forced_closed_form(m, k, c, excitation.fourier_terms(), 0.0, w, 0.0, X0, V0)(t)
    assert relative_error(x, exact) <= TOLERANCE


def test_waveform_coefficients_converge_to_the_waveform():
    # At theta = pi/2: a triangle of peak A is A; a sawtooth from -A to A is A/2.
    triangle = Excitation('periodic', amplitude=2.0, frequency=1.0, waveform='triangle',
                          harmonics=400)
    assert triangle.force(0.25) == pytest.approx(2.0, rel=1e-3)
    sawtooth = Excitation('periodic', amplitude=2.0, frequency=1.0, waveform='sawtooth',
                          harmonics=2000)
    assert sawtooth.force(0.25) == pytest.approx(1.0, rel=1e-3)
    square = Excitation('periodic', amplitude=2.0, frequency=1.0, waveform='square',
                        harmonics=2000)
    assert square.force(0.25) == pytest.approx(2.0, rel=1e-3)


def test_harmonic_switched_on_inside_a_step():
    m, k, c = REGIMES['underdamped']
    w = 12.0
    start = 0.0123456  # not on the 1 ms grid: the step that holds it is split
    excitation = Excitation('harmonic', amplitude=1.0, frequency=w / (2 * math.pi),
                            phase=0.7, start_time=start)
    dt = 1e-3
    t, x, forces = run(m, k, c, excitation, dt)
    forced = forced_closed_form(m, k, c, [(1, 0.0, 1.0)], 0.0, w, 0.7, 0.0, 0.0)
    exact = free_response(m, k, c, X0, V0)(t) + np.where(
        t >= start, forced(np.maximum(t - start, 0.0)), 0.0)
    assert relative_error(x, exact) <= TOLERANCE
    assert np.all(forces[t < start] == 0.0)


@pytest.mark.parametrize('regime', ['underdamped', 'overdamped', 'undamped'])
def test_repeated_impulses_at_instants_inside_steps(regime):
    m, k, c = REGIMES[regime]
    start, period, impulse = 0.0234567, 0.3141, 0.05
    excitation = Excitation('impulse', impulse=impulse, start_time=start, period=period)
    dt = 1e-3
    t, x, _ = run(m, k, c, excitation, dt)
    exact = free_response(m, k, c, X0, V0)(t)
    unit = free_response(m, k, c, 0.0, impulse / m)
    for j in range(int((t[-1] - start) / period) + 1):
        instant = start + j * period
        exact = exact + np.where(t >= instant, unit(np.maximum(t - instant, 0.0)), 0.0)
    assert relative_error(x, exact) <= TOLERANCE


def test_impulse_at_time_zero_and_reset():
    m, k, c = REGIMES['underdamped']
    integrator = ExactIntegrator(SdofSystem(m, k, c), 1e-3, 0.0, 0.0,
                                 Excitation('impulse', impulse=0.5))
    assert integrator.velocity == 0.5 / m  # at t = 0 itself
    for _ in range(100):
        integrator.step()
    integrator.reset(0.0, 0.0)
    assert integrator.time == 0.0 and integrator.velocity == 0.5 / m


def test_changing_the_excitation_keeps_state_and_time():
    integrator = ExactIntegrator(SdofSystem(1.0, 100.0, 1.0), 1e-3, X0, V0)
    for _ in range(500):
        integrator.step()
    state = (integrator.position, integrator.velocity)
    excitation = Excitation('harmonic', amplitude=1.0, frequency=2.0, phase=0.2)
    integrator.set_excitation(excitation)
    assert (integrator.position, integrator.velocity) == state
    assert integrator.time == pytest.approx(0.5)
    assert integrator.excitation_force() == pytest.approx(excitation.force(0.5), abs=1e-12)


@pytest.mark.parametrize('arguments, message', [
    ({'kind': 'chirp'}, 'excitation type must be one of'),
    ({'kind': 'harmonic', 'frequency': 0.0}, 'needs a frequency > 0'),
    ({'kind': 'periodic', 'frequency': 1.0, 'waveform': 'sine'}, 'waveform must be one of'),
])
def test_bad_excitations_are_refused(arguments, message):
    with pytest.raises(ValueError, match=message):
        Excitation(**arguments)


@pytest.mark.parametrize('excitation', [
    Excitation('harmonic', amplitude=2.0, frequency=1.3, phase=0.4, start_time=0.0123),
    Excitation('periodic', amplitude=1.0, frequency=0.7, waveform='square', harmonics=4,
               offset=0.3),
    Excitation('impulse', impulse=0.2, start_time=0.0105, period=0.77, offset=-0.5),
], ids=['harmonic', 'periodic', 'impulse'])
def test_energy_balances(excitation):
    # Kinetic + potential + dissipated - input work = the initial energy, at every step.
    m, k, c = 2.0, 80.0, 0.6
    integrator = ExactIntegrator(SdofSystem(m, k, c), 1e-3, X0, V0, excitation,
                                 track_energy=True)
    initial = 0.5 * m * V0 ** 2 + 0.5 * k * X0 ** 2
    worst = 0.0
    for _ in range(20000):
        q, v = integrator.step(force=0.1)
        stored = 0.5 * m * v * v + 0.5 * k * q * q
        balance = stored + integrator.dissipated_energy - integrator.input_work
        worst = max(worst, abs(balance - initial))
    scale = max(initial, integrator.dissipated_energy, abs(integrator.input_work))
    assert worst <= 1e-9 * scale
    assert integrator.dissipated_energy > 0.0 and integrator.input_work != 0.0
