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
The measured frequency response, on stepped-sine records written out from closed forms.

The records (sweep_records) are exact between any two samples, the switches between samples;
the expected response is H(i w) = 1 / (k - m w^2 + i c w), written out there too.
"""

import cmath
import math

import numpy as np
import pytest
from sdof_ros.analysis.frf import find_dwells
from sdof_ros.analysis.frf import FrfError
from sdof_ros.analysis.frf import lag
from sdof_ros.analysis.frf import measure_frequency_response
from sdof_ros.analysis.frf import receptance
from sdof_ros.analysis.frf import resonance
from sdof_ros.analysis.identification import fit_arx
from sweep_records import closed_form
from sweep_records import poles
from sweep_records import stepped_sine


def measured(m, k, c, t, x, f, model=True):
    return measure_frequency_response(t, x, f, fit_arx(t, x, f).s_poles,
                                      (m, k, c) if model else None)


def assert_closed_form(m, k, c, response, frequencies, tolerance=1e-3):
    """Every point at its swept frequency, within tolerance of the closed form."""
    assert [p.frequency_hz for p in response.points] == pytest.approx(frequencies, rel=1e-9)
    for point in response.points:
        magnitude, phase = closed_form(m, k, c, point.frequency_hz)
        assert point.magnitude == pytest.approx(magnitude, rel=tolerance), point
        assert point.phase == pytest.approx(phase, abs=tolerance), point


# m = 1 kg, k = 100 N/m, c = 0.2 N s/m: omega_n = 10 rad/s (1.59 Hz), zeta = 0.01, so the
# transient lives 1/(zeta omega_n) = 10 s: the 6 s dwells never settle near resonance.
LIGHT = (1.0, 100.0, 0.2)
SWEEP = np.geomspace(0.8, 2.5, 15)


def test_a_sweep_that_never_settles_gives_the_closed_form_at_every_frequency():
    # The dwells (6.0123 s) do not fall on the 10 ms grid: the switches lie between samples.
    t, x, f = stepped_sine(*LIGHT, SWEEP, dwell=6.0123, start=0.537)
    response = measured(*LIGHT, t, x, f)
    assert len(response.points) == SWEEP.size
    assert_closed_form(*LIGHT, response, SWEEP)
    # The model's values are H(i w) of the coefficients given.
    for point in response.points:
        assert (point.model_magnitude, point.model_phase) == pytest.approx(
            closed_form(*LIGHT, point.frequency_hz), rel=1e-12)
        assert point.force_amplitude == pytest.approx(2.0, rel=1e-9)
        assert point.cycles >= 2
        # Whole cycles of the dwell's frequency, ending at its last sample.
        assert point.fitted_to - point.fitted_from == pytest.approx(
            point.cycles / point.frequency_hz, rel=1e-12)
    # The transient was fitted too: its poles are the system's.
    assert sorted(response.poles, key=lambda s: s.imag) == pytest.approx(
        sorted(poles(*LIGHT), key=lambda s: s.imag), rel=1e-6)
    assert response.rms_residual < 1e-9
    # The transient terms are what it takes: a sinusoid alone, fitted over the same whole
    # cycles, misses the closed form by far more than 1e-3, the transient being still there.
    misses = []
    for point in response.points:
        inside = (t >= point.fitted_from - 1e-9) & (t <= point.fitted_to + 1e-9)
        w = 2.0 * math.pi * point.frequency_hz
        design = np.column_stack((np.cos(w * t[inside]), np.sin(w * t[inside]),
                                  np.ones(np.count_nonzero(inside))))
        (xc, xs, _), (fc, fs, _) = (np.linalg.lstsq(design, values[inside], rcond=None)[0]
                                    for values in (x, f))
        h = complex(xc, -xs) / complex(fc, -fs)
        magnitude, phase = closed_form(*LIGHT, point.frequency_hz)
        misses.append(max(abs(abs(h) / magnitude - 1.0), abs(lag(h) - phase)))
    assert max(misses) > 0.1


def test_a_lightly_damped_sweep_peaks_at_the_resonance_with_its_height():
    m, k, c = LIGHT
    zeta = c / (2.0 * math.sqrt(k * m))
    peak = math.sqrt(k / m) * math.sqrt(1.0 - 2.0 * zeta ** 2) / (2.0 * math.pi)
    # Nine frequencies in ratio 1.02 around the resonance, the middle one on it.
    sweep = peak * 1.02 ** np.arange(-4, 5)
    t, x, f = stepped_sine(m, k, c, sweep, dwell=8.0)
    response = measured(m, k, c, t, x, f)
    assert_closed_form(m, k, c, response, sweep)
    top = max(response.points, key=lambda point: point.magnitude)
    assert top.frequency_hz == pytest.approx(peak, rel=1e-9)
    assert top.magnitude == pytest.approx(1.0 / (2.0 * zeta * math.sqrt(1.0 - zeta ** 2)) / k,
                                          rel=1e-3)
    assert top.phase == pytest.approx(math.atan2(2.0 * zeta * math.sqrt(1.0 - 2.0 * zeta ** 2),
                                                 2.0 * zeta ** 2), abs=1e-3)
    assert resonance(m, k, c) == pytest.approx(
        (peak, 1.0 / (2.0 * zeta * math.sqrt(1.0 - zeta ** 2)) / k), rel=1e-12)


@pytest.mark.parametrize('case, system, sweep, options', [
    # zeta = 1.25: real poles, the transient two exponentials.
    ('overdamped', (1.0, 1.0, 2.5), np.geomspace(0.05, 1.0, 6), {'dwell': 40.0}),
    # No damping: the transient never decays; lag 0 below omega_n, pi above.
    ('undamped', (1.0, 100.0, 0.0), np.geomspace(0.6, 3.0, 8), {'dwell': 9.0}),
    # A constant beside the sine: a static deflection F0/k in the response.
    ('offset', (2.0, 50.0, 0.4), np.geomspace(0.3, 3.0, 8), {'dwell': 8.0, 'offset': 0.7}),
    # The sine goes on without a jump at each switch, only its frequency changes.
    ('continuous phase', LIGHT, SWEEP, {'dwell': 6.0123, 'continuous_phase': True}),
    # Released from 0.1 m, then one frequency for ever: a harmonic excitation is one point.
    ('harmonic', (1.0, 100.0, 1.0), [1.3], {'dwell': 30.0, 'x0': 0.1}),
    # 1 kHz, 3 Hz to 0.3 Hz: a sweep downwards.
    ('fast, downwards', (1.0, 100.0, 1.0), np.geomspace(3.0, 0.3, 6),
     {'dwell': 10.0, 'dt': 0.001}),
])
def test_every_regime_and_force_gives_the_closed_form(case, system, sweep, options):
    t, x, f = stepped_sine(*system, sweep, **options)
    response = measured(*system, t, x, f)
    assert_closed_form(*system, response, sweep)
    if case == 'undamped':
        assert [round(p.phase, 6) for p in response.points] == [
            0.0 if frequency < 10.0 / (2.0 * math.pi) else round(math.pi, 6)
            for frequency in sweep]


def test_dropped_messages_are_gaps_the_fit_goes_around():
    t, x, f = stepped_sine(*LIGHT, SWEEP, dwell=6.0123)
    # One sample in ten lost at random, and every sample of a whole second around the third
    # switch, so that the record jumps from one dwell to the next inside a gap.
    keep = np.random.default_rng(15).random(t.size) > 0.1
    switch = 0.5 + 3 * 6.0123
    keep &= np.abs(t - switch) > 0.5
    response = measured(*LIGHT, t[keep], x[keep], f[keep])
    assert_closed_form(*LIGHT, response, SWEEP)


def test_a_phase_jump_inside_a_gap_splits_the_dwell():
    # Two dwells at one frequency, the phase restarting at the switch, which a gap hides: the
    # three-point recurrence cannot see the jump, the sinusoid fitted across it can.
    t, x, f = stepped_sine(*LIGHT, [1.2, 1.2], dwell=7.05, phase=0.0)
    keep = np.abs(t - 7.55) > 0.205  # 7.35 s to 7.75 s lost
    dwells = find_dwells(t[keep], f[keep])
    assert [time for d in dwells for time in (d.start, d.stop)] == pytest.approx(
        [0.5, 7.34, 7.76, 14.59])
    assert all(d.frequency_hz == pytest.approx(1.2, rel=1e-9) for d in dwells)
    response = measured(*LIGHT, t[keep], x[keep], f[keep])
    assert_closed_form(*LIGHT, response, [1.2, 1.2])


def test_dwells_are_found_from_the_force_alone():
    t, _, f = stepped_sine(*LIGHT, SWEEP, dwell=6.0123, start=0.537, offset=-0.25)
    dwells = find_dwells(t, f)
    assert [d.frequency_hz for d in dwells] == pytest.approx(SWEEP, rel=1e-9)
    assert [d.amplitude for d in dwells] == pytest.approx([2.0] * SWEEP.size, rel=1e-9)
    assert [d.offset for d in dwells] == pytest.approx([-0.25] * SWEEP.size, abs=1e-9)
    # Each dwell runs from the first sample at or after its switch to the last before the
    # next (a shared sample is allowed where both sinusoids pass through it).
    switches = 0.537 + 6.0123 * np.arange(SWEEP.size + 1)
    for d, switch, following in zip(dwells, switches[:-1], switches[1:]):
        assert switch <= d.start < switch + 0.01
        assert following - 0.01 - 1e-9 < d.stop <= following


@pytest.mark.parametrize('name, force', [
    ('no force', lambda t: 0.0 * t),
    ('a step', lambda t: np.where(t > 3.0, 2.0, 0.0)),
    ('a piecewise-linear table', lambda t: np.interp(t, [0.0, 5.0, 12.0, 20.0],
                                                     [0.0, 2.0, -1.0, 0.5])),
    ('a square wave of three harmonics', lambda t: sum(
        np.sin(2.0 * math.pi * n * 0.7 * t) / n for n in (1, 3, 5))),
    ('half a cycle of a sine', lambda t: np.sin(2.0 * math.pi * 0.02 * t)),
])
def test_a_force_that_is_no_sweep_has_no_dwell(name, force):
    t = np.arange(2001) * 0.01
    f = force(t)
    assert find_dwells(t, f) == []
    x = 0.01 * np.cos(10.0 * t) * np.exp(-0.1 * t)
    with pytest.raises(FrfError, match='the recorded effort has no sinusoidal dwell'):
        measure_frequency_response(t, x, f, poles(*LIGHT))


def test_receptance_and_lag_are_the_closed_form():
    for frequency in (0.0, 0.5, 10.0 / (2.0 * math.pi), 3.0):
        h = receptance(*LIGHT, frequency)
        assert (abs(h), lag(h)) == pytest.approx(closed_form(*LIGHT, frequency), rel=1e-12)
    # An undamped model at omega_n has no steady state.
    assert cmath.isinf(receptance(1.0, 100.0, 0.0, 10.0 / (2.0 * math.pi)))
    # The lag is continuous through 0 and pi: a hair either side stays near 0 or pi.
    assert lag(complex(1.0, 1e-9)) == pytest.approx(-1e-9)
    assert lag(complex(-1.0, 1e-9)) == pytest.approx(math.pi - 1e-9)
    assert lag(complex(-1.0, -1e-9)) == pytest.approx(math.pi + 1e-9)
    # Beyond 1/sqrt(2) of critical damping |H| only falls: no resonance.
    assert resonance(1.0, 100.0, 2.0 * 10.0 * 0.71) is None
