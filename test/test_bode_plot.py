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
The Bode diagram of analyze --plot --frf, read back from the figure plot() draws.

The figure is kept open (pyplot.close is held off) so that its artists can be compared with
the report and with H(i w) = 1 / (k - m w^2 + i c w) written out here: the axes' scales, the
model's curve and its label, the measured points and the resonance line.
"""

import math

import matplotlib
import numpy as np
import pytest
from sdof_ros.analysis.bag import Recording
from sdof_ros.analysis.bag import Status
from sdof_ros.analysis.plot import plot
from sdof_ros.analysis.report import analyze
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import key_values
from sdof_ros.physics.system import SdofSystem
from sweep_records import stepped_sine

matplotlib.use('Agg')

# m = 1 kg, k = 100 N/m, c = 1 N s/m: omega_n = 10 rad/s, zeta = 0.05.
M, K, C = 1.0, 100.0, 1.0
ZETA = C / (2.0 * math.sqrt(K * M))
SWEEP = np.geomspace(1.0, 2.5, 5)


def status(m, k, c):
    values = dict(key_values(characterize(SdofSystem(m, k, c))))
    return Status(1, 'sdof: /sdof_oscillator', '/sdof_oscillator', 0, values)


def sweep_recording(statuses=()):
    t, x, f = stepped_sine(M, K, C, SWEEP, dwell=6.0)
    return Recording(path='memory', topic='/sdof/state', joint='sdof',
                     stamps_ns=np.round(t * 1e9).astype(np.int64), position=x, velocity=None,
                     effort=f, statuses=list(statuses))


def magnitude_of(m, k, c, frequency_hz):
    """Return 1 / |k - m w^2 + i c w|, written out."""
    w = 2.0 * np.pi * np.asarray(frequency_hz)
    return 1.0 / np.hypot(k - m * w * w, c * w)


def lag_of(m, k, c, frequency_hz):
    """Return the lag of q behind the force, atan2(c w, k - m w^2), 0 to pi."""
    w = 2.0 * np.pi * np.asarray(frequency_hz)
    return np.arctan2(c * w, k - m * w * w)


@pytest.fixture
def drawn(monkeypatch, tmp_path):
    """Return draw(analysis): the Bode axes (magnitude, phase) of the figure plot() wrote."""
    from matplotlib import pyplot
    close = pyplot.close
    kept = []
    monkeypatch.setattr(pyplot, 'close', kept.append)

    def draw(analysis):
        png = tmp_path / 'bode.png'
        plot(analysis, png)
        assert png.stat().st_size > 0
        [figure] = kept
        titles = {axis.get_title(): axis for axis in figure.axes}
        return (titles['frequency response: magnitude'],
                titles['frequency response: phase lag of q behind f'])

    yield draw
    for figure in kept:
        close(figure)


def lines(axis, label):
    return [line for line in axis.get_lines() if line.get_label() == label]


def labels(axis):
    return [line.get_label() for line in axis.get_lines()]


def assert_model_curve(magnitude, phase, label, coefficients):
    """Assert the model's curve in both panels: H(i w) of the coefficients, over the sweep."""
    [curve] = lines(magnitude, label)
    [phase_curve] = lines(phase, label)
    frequencies = np.asarray(curve.get_xdata())
    assert np.all(np.diff(frequencies) > 0.0)
    assert frequencies[0] < SWEEP[0] and frequencies[-1] > SWEEP[-1]
    assert frequencies.size >= 100  # a curve, not a few points
    np.testing.assert_allclose(curve.get_ydata(), magnitude_of(*coefficients, frequencies),
                               rtol=1e-12)
    # At a few frequencies: below, near and above the resonance.
    for frequency in (frequencies[0], 10.0 / (2.0 * math.pi), frequencies[-1]):
        at = int(np.argmin(np.abs(frequencies - frequency)))
        assert curve.get_ydata()[at] == pytest.approx(
            1.0 / abs(coefficients[1] - coefficients[0] * (2 * math.pi * frequencies[at]) ** 2
                      + 1j * coefficients[2] * 2 * math.pi * frequencies[at]), rel=1e-12)
    np.testing.assert_array_equal(phase_curve.get_xdata(), frequencies)
    np.testing.assert_allclose(phase_curve.get_ydata(), lag_of(*coefficients, frequencies),
                               rtol=1e-12, atol=1e-15)
    return curve


def assert_measured_points(magnitude, phase, report):
    frequencies = [p.frequency_hz for p in report.frf]
    [points] = lines(magnitude, 'measured')
    assert points.get_marker() == 'o' and points.get_linestyle() == 'None'
    np.testing.assert_array_equal(points.get_xdata(), frequencies)
    np.testing.assert_array_equal(points.get_ydata(), [p.magnitude for p in report.frf])
    [lags] = lines(phase, 'measured')
    assert lags.get_marker() == 'o' and lags.get_linestyle() == 'None'
    np.testing.assert_array_equal(lags.get_xdata(), frequencies)
    np.testing.assert_array_equal(lags.get_ydata(), [p.phase for p in report.frf])
    # The points are the sweep's, measured within 1e-3 of the closed form.
    np.testing.assert_allclose(frequencies, SWEEP, rtol=1e-9)
    np.testing.assert_allclose(points.get_ydata(), magnitude_of(M, K, C, SWEEP), rtol=1e-3)
    np.testing.assert_allclose(lags.get_ydata(), lag_of(M, K, C, SWEEP), atol=1e-3)
    # The largest measured one is marked apart, at its frequency.
    top = max(report.frf, key=lambda p: p.magnitude)
    [largest] = lines(magnitude, f'largest measured, {top.frequency_hz:.4g} Hz')
    assert (list(largest.get_xdata()), list(largest.get_ydata())) == (
        [top.frequency_hz], [top.magnitude])


def assert_resonance(magnitude, phase, curve, coefficients):
    """Assert the resonance line at omega_n sqrt(1 - 2 zeta^2) in Hz, where the curve peaks."""
    m, k, c = coefficients
    zeta = c / (2.0 * math.sqrt(k * m))
    peak = math.sqrt(k / m) * math.sqrt(1.0 - 2.0 * zeta * zeta) / (2.0 * math.pi)
    for axis in (magnitude, phase):
        [line] = lines(axis, f'model resonance {peak:.4g} Hz')
        assert list(line.get_xdata()) == pytest.approx([peak, peak], rel=1e-12)
        assert line.get_linestyle() == '--'
    # The curve passes through its peak, of height 1 / (2 zeta sqrt(1 - zeta^2)) / k.
    top = int(np.argmax(curve.get_ydata()))
    assert curve.get_xdata()[top] == pytest.approx(peak, rel=1e-12)
    assert curve.get_ydata()[top] == pytest.approx(
        1.0 / (2.0 * zeta * math.sqrt(1.0 - zeta * zeta)) / k, rel=1e-12)


def test_the_bode_diagram_draws_the_recorded_model_the_points_and_the_resonance(drawn):
    analysis = analyze(sweep_recording([status(M, K, C)]), frequency_response=True)
    magnitude, phase = drawn(analysis)
    assert (magnitude.get_xscale(), magnitude.get_yscale()) == ('log', 'log')
    assert (phase.get_xscale(), phase.get_yscale()) == ('log', 'linear')
    assert 'identified model' not in labels(magnitude) + labels(phase)
    curve = assert_model_curve(magnitude, phase, 'recorded model', (M, K, C))
    assert_measured_points(magnitude, phase, analysis.report)
    assert_resonance(magnitude, phase, curve, (M, K, C))
    # Everything drawn is named in the legend of its panel.
    for axis in (magnitude, phase):
        legend = [text.get_text() for text in axis.get_legend().get_texts()]
        assert legend == labels(axis)


def test_without_diagnostics_the_model_is_the_one_identified_from_the_force(drawn):
    analysis = analyze(sweep_recording(), frequency_response=True)
    report = analysis.report
    identified = (report.equivalent_mass, report.equivalent_stiffness,
                  report.equivalent_damping)
    # The ARX fit on the 10 ms grid finds the system to about 1e-3, not to the last digit, so
    # the curve below is of the identified coefficients, not of the simulated ones.
    assert identified == pytest.approx((M, K, C), rel=1e-2)
    assert identified != (M, K, C)
    magnitude, phase = drawn(analysis)
    assert (magnitude.get_xscale(), magnitude.get_yscale()) == ('log', 'log')
    assert 'recorded model' not in labels(magnitude) + labels(phase)
    curve = assert_model_curve(magnitude, phase, 'identified model', identified)
    assert_measured_points(magnitude, phase, report)
    assert_resonance(magnitude, phase, curve, identified)
