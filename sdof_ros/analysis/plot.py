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

"""The four-panel PNG of analyze --plot, drawn with matplotlib's Agg backend (no display)."""

import math

import numpy as np

__all__ = ['amplitude_spectrum', 'fitted_free_response', 'plot']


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


def plot(analysis, path):
    """
    Write the PNG: x(t) with the fitted envelope, phase portrait, energy, spectrum.

    Parameters
    ----------
    analysis : Analysis
        What analyze() found.
    path : str or path-like
        Where to write the PNG (1200 x 800 pixels).

    """
    import matplotlib
    matplotlib.use('Agg')
    from matplotlib import pyplot

    report = analysis.report
    ch = report.characteristics
    t, x, v = analysis.times, analysis.recording.position, analysis.velocity
    figure, axes = pyplot.subplots(2, 2, figsize=(12, 8), constrained_layout=True)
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

    for axis in axes.flat:
        axis.grid(True, alpha=0.3)
    figure.savefig(path, dpi=100)
    pyplot.close(figure)


def _text(value):
    return 'undefined' if value is None else f'{value:.5g}'
