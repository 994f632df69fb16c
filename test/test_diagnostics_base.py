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

"""sdof_diagnostics on an oscillator whose support moves: the transmissibility, in closed form."""

import math

import pytest
from ros_harness import Statuses

# m = 2 kg, k = 50 N/m, c = 1.2 N s/m: omega_n = 5 rad/s, zeta = 1.2 / (2 sqrt(100)) = 0.06.
M, K, C = 2.0, 50.0, 1.2
NATURAL = math.sqrt(K / M)
ZETA = C / (2.0 * math.sqrt(K * M))


def closed_form(frequency_hz, support_amplitude):
    """Return (r, T, T Y, M) of a support moving as Y sin(2 pi f t), written out."""
    r = 2.0 * math.pi * frequency_hz / NATURAL
    denominator = math.sqrt((1.0 - r * r) ** 2 + (2.0 * ZETA * r) ** 2)
    transmissibility = math.sqrt(1.0 + (2.0 * ZETA * r) ** 2) / denominator
    return r, transmissibility, transmissibility * support_amplitude, 1.0 / denominator


def assert_reported(values, frequency_hz, support_amplitude):
    r, transmissibility, amplitude, magnification = closed_form(frequency_hz,
                                                                support_amplitude)
    assert float(values['frequency_ratio']) == pytest.approx(r, rel=1e-9)
    assert float(values['transmissibility']) == pytest.approx(transmissibility, rel=1e-9)
    # For a moving support the amplitude is that of the absolute motion, T Y: not M Y, nor
    # M F0 / k of the equivalent force's amplitude.
    assert float(values['steady_state_amplitude']) == pytest.approx(amplitude, rel=1e-9)
    assert float(values['magnification_factor']) == pytest.approx(magnification, rel=1e-9)
    # The lag behind the equivalent force c y' + k y, as for a force.
    assert float(values['phase_lag']) == pytest.approx(
        math.atan2(2.0 * ZETA * r, 1.0 - r * r), rel=1e-9)


def test_a_moving_support_is_reported_with_its_transmissibility(launch, probe):
    support, frequency_hz = 0.015, 1.0  # Y = 15 mm at 1 Hz: r = 2 pi / 5 = 1.257
    oscillator = launch('oscillator', ros_arguments=[
        '-p', f'mass:={M!r}', '-p', f'stiffness:={K!r}', '-p', f'damping:={C!r}',
        '-p', 'excitation.type:=base', '-p', f'excitation.amplitude:={support!r}',
        '-p', f'excitation.frequency:={frequency_hz!r}'])
    diagnostics = launch('diagnostics')
    statuses = Statuses(probe)

    def reported(frequency):
        # The coefficients may be known (from the oscillator's parameter events) a moment
        # before its excitation is: wait for the frequency ratio of this drive.
        def predicate():
            ratio = statuses.values('/sdof_oscillator').get('frequency_ratio', 'undefined')
            return ratio != 'undefined' and float(ratio) == pytest.approx(
                closed_form(frequency, 0.0)[0], rel=1e-9)
        return predicate

    assert probe.spin_until(reported(frequency_hz), 30.0), (
        statuses.values('/sdof_oscillator'), oscillator.stderr, diagnostics.stderr)
    values = statuses.values('/sdof_oscillator')
    assert_reported(values, frequency_hz, support)
    # Below r = sqrt(2) the support's motion is amplified (T > 1).
    assert float(values['transmissibility']) > 1.0

    # A new drive moves the values: past r = sqrt(2) the mass moves less than its support.
    [result] = probe.set_parameters('/sdof_oscillator', {
        'excitation.amplitude': 0.004, 'excitation.frequency': 2.5}, atomically=True)
    assert result.successful, result.reason
    assert probe.spin_until(reported(2.5), 10.0), statuses.values('/sdof_oscillator')
    values = statuses.values('/sdof_oscillator')
    assert_reported(values, 2.5, 0.004)
    assert float(values['transmissibility']) < 1.0
    for process in (diagnostics, oscillator):
        assert process.interrupt() == 0, process.stderr
        assert 'Traceback' not in process.stderr, process.stderr
