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
The PNG of analyze --plot, drawn with matplotlib's Agg backend (no display).

Four panels; with analyze --frf, a Bode diagram of the measured frequency response below them.
"""

import math

import numpy as np

from sdof_ros.analysis.frf import lag
from sdof_ros.analysis.frf import receptance
from sdof_ros.analysis.frf import resonance

__all__ = ['amplitude_spectrum', 'bode_model', 'fitted_free_response', 'plot']


def fitted_free_response(analysis):
    """
    Return the identified model's free motion, from the recorded state where it becomes free.

    Parameters
    ----------
    analysis : Analysis
        What analyze() found.

    Returns
    -------
    (ndarray, ndarray, ndarray or None)
        The times (s) from analysis.free_start on, the displacement from the equilibrium, and
        the envelope +-A exp(sigma t), which exists only where the poles are complex.

    """
    t, x, v = analysis.times, analysis.recording.position, analysis.velocity
    start = analysis.free_start
    tau = t[start:] - t[start]
    y0, v0 = x[start] - analysis.equilibrium, v[start]
    s1, s2 = analysis.arx.s_poles
    if s1.imag != 0.0:
        sigma, omega = s1.real, abs(s1.imag)
        sine = (v0 - sigma * y0) / omega
        decay = np.exp(sigma * tau)
        displacement = decay * (y0 * np.cos(omega * tau) + sine * np.sin(omega * tau))
        return t[start:], displacement, math.hypot(y0, sine) * decay
    a, b = s1.real, s2.real
    if math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12):
        displacement = np.exp(a * tau) * (y0 + (v0 - a * y0) * tau)
    else:
        displacement = ((v0 - b * y0) * np.exp(a * tau) - (v0 - a * y0) * np.exp(b * tau)) / (
            a - b)
    return t[start:], displacement, None


def amplitude_spectrum(times, displacement):
    """
    Return the single-sided amplitude spectrum of a Hann-windowed record.

    Parameters
    ----------
    times : array_like
        Sample times on a uniform grid, in s.
    displacement : array_like
        The samples; their mean is taken out.

    Returns
    -------
    (ndarray, ndarray)
        The frequencies in Hz, and the amplitude at each, in the units of displacement.

    """
    y = np.asarray(displacement, dtype=float) - np.mean(displacement)
    dt = float(np.median(np.diff(times)))
    window = np.hanning(y.size)
    # Zero-padding to 8x only interpolates the spectrum, so a short record draws a smooth peak.
    padded = 8 * y.size
    amplitude = 2.0 * np.abs(np.fft.rfft(y * window, padded)) / np.sum(window)
    return np.fft.rfftfreq(padded, dt), amplitude


def bode_model(report):
    """
    Return the model the Bode diagram draws: the recorded one, or else the identified one.

    Parameters
    ----------
    report : AnalysisReport
        What analyze() found.

    Returns
    -------
    (str, (float, float, float)) or None
        A label and (m, k, c): the recorded model's, or without one the equivalent
        coefficients identified from the force; None when there are neither.

    """
    model = report.diagnostics.model
    if model is not None and None not in (model.mass, model.stiffness, model.damping):
        return 'recorded model', (model.mass, model.stiffness, model.damping)
    identified = (report.equivalent_mass, report.equivalent_stiffness,
                  report.equivalent_damping)
    if None not in identified:
        return 'identified model', identified
    return None


def plot(analysis, path):
    """
    Write the PNG: x(t) with the fitted envelope, phase portrait, energy, spectrum.

    With a frequency response (analyze --frf), a Bode diagram below them: the magnitude on
    log axes and the phase lag, the measured points over the model's curve, the resonance
    marked.

    Parameters
    ----------
    analysis : Analysis
        What analyze() found.
    path : str or path-like
        Where to write the PNG (1200 x 800 pixels; 1200 x 1200 with the Bode diagram).

    """
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot

    report = analysis.report
    ch = report.characteristics
    t, x, v = analysis.times, analysis.recording.position, analysis.velocity
    bode = analysis.frequency_response is not None
    figure, axes = pyplot.subplots(3 if bode else 2, 2, figsize=(12, 12 if bode else 8),
                                   constrained_layout=True)
    figure.suptitle(
        f'{report.topic} [{report.joint}]: {ch.regime.replace("_", " ")}, '
        f'omega_n = {_text(ch.natural_frequency)} rad/s, '
        f'zeta = {_text(ch.damping_ratio)}')

    motion = axes[0, 0]
    motion.plot(t, x, color='tab:blue', linewidth=1.0, label='recorded')
    fit_times, displacement, envelope = fitted_free_response(analysis)
    if envelope is not None:
        for sign in (1.0, -1.0):
            motion.plot(fit_times, analysis.equilibrium + sign * envelope, color='tab:red',
                        linestyle='--', linewidth=1.0,
                        label='fitted envelope' if sign > 0 else None)
    else:
        motion.plot(fit_times, analysis.equilibrium + displacement, color='tab:red',
                    linestyle='--', linewidth=1.0, label='fitted model')
    if analysis.decrement is not None:
        motion.plot(analysis.decrement.peak_times,
                    analysis.equilibrium + analysis.decrement.peak_values, 'o',
                    color='tab:orange', markersize=3, label='extrema (log decrement)')
    motion.set(title='motion', xlabel='time t (s)', ylabel='position q (m or rad)')
    motion.legend(loc='upper right', fontsize='small')

    phase = axes[0, 1]
    phase.plot(x, v, color='tab:purple', linewidth=0.8)
    phase.plot(x[:1], v[:1], 'o', color='tab:green', label='start')
    phase.set(title='phase portrait', xlabel='position q (m or rad)',
              ylabel='velocity dq/dt (m/s or rad/s)')
    phase.legend(loc='upper right', fontsize='small')

    energy = axes[1, 0]
    unit = report.energy.unit
    energy.plot(t, analysis.energy, color='tab:green', linewidth=1.0, label='recorded')
    rate = report.energy.decay_rate
    if rate is not None:
        free = t >= report.energy.free_from
        energy.plot(t[free], report.energy.fitted_at_free_from * np.exp(
            -rate * (t[free] - t[free][0])), color='tab:red', linestyle='--', linewidth=1.0,
            label=f'fit exp(-{rate:.4g} t)')
        if np.all(analysis.energy > 0.0) and rate > 0.0:
            energy.set_yscale('log')
    energy.set(title='stored energy', xlabel='time t (s)', ylabel=f'energy ({unit})')
    energy.legend(loc='upper right', fontsize='small')

    spectrum = axes[1, 1]
    frequencies, amplitude = amplitude_spectrum(t, x)
    spectrum.plot(frequencies, amplitude, color='tab:blue', linewidth=1.0)
    damped = ch.damped_frequency
    if damped is not None:
        spectrum.axvline(damped / (2.0 * math.pi), color='tab:red', linestyle='--',
                         label=f'estimated damped frequency {damped / (2.0 * math.pi):.4g} Hz')
        spectrum.legend(loc='upper right', fontsize='small')
        spectrum.set_xlim(0.0, min(frequencies[-1], 5.0 * damped / (2.0 * math.pi)))
    spectrum.set(title='amplitude spectrum (Hann window)', xlabel='frequency (Hz)',
                 ylabel='amplitude (m or rad)')

    if bode:
        _bode(axes[2, 0], axes[2, 1], report)
    for axis in axes.flat:
        axis.grid(True, alpha=0.3)
    figure.savefig(path, dpi=100)
    pyplot.close(figure)


def _bode(magnitude, phase, report):
    """Draw the measured points over the model's curve, the resonance marked."""
    points = report.frf
    frequencies = np.array([point.frequency_hz for point in points])
    measured = np.array([point.magnitude for point in points])
    lags = np.array([point.phase for point in points])
    model = bode_model(report)
    if model is not None:
        label, coefficients = model
        low, high = frequencies.min() / 1.5, frequencies.max() * 1.5
        grid = np.geomspace(low, high, 800)
        peak = resonance(*coefficients)
        if peak is not None and low < peak[0] < high:
            grid = np.sort(np.append(grid, peak[0]))  # the curve passes through its peak
        h = receptance(*coefficients, grid)
        finite = np.isfinite(h)
        magnitude.plot(grid[finite], np.abs(h[finite]), color='tab:red', linewidth=1.0,
                       label=label)
        phase.plot(grid[finite], lag(h[finite]), color='tab:red', linewidth=1.0, label=label)
        if peak is not None and low < peak[0] < high:
            for axis in (magnitude, phase):
                axis.axvline(peak[0], color='tab:gray', linestyle='--', linewidth=1.0,
                             label=f'model resonance {peak[0]:.4g} Hz')
    top = int(np.argmax(measured))
    magnitude.plot(frequencies, measured, 'o', color='tab:blue', markersize=4,
                   label='measured')
    magnitude.plot(frequencies[top], measured[top], 'D', color='tab:orange', markersize=8,
                   label=f'largest measured, {frequencies[top]:.4g} Hz')
    phase.plot(frequencies, lags, 'o', color='tab:blue', markersize=4, label='measured')
    magnitude.set_xscale('log')
    magnitude.set_yscale('log')
    phase.set_xscale('log')
    magnitude.set(title='frequency response: magnitude', xlabel='frequency (Hz)',
                  ylabel='|q / f| (m/N or rad/(N m))')
    phase.set(title='frequency response: phase lag of q behind f', xlabel='frequency (Hz)',
              ylabel='phase lag (rad)')
    for axis in (magnitude, phase):
        axis.legend(loc='best', fontsize='small')


def _text(value):
    return 'undefined' if value is None else f'{value:.5g}'
