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
Stepped-sine records written out from closed forms, and the frequency response they should give.

Each dwell's motion is the closed-form steady state of m x'' + c x' + k x = F sin(w t + phi)
plus the free motion that makes position and velocity continuous at the switch, so the
records are exact between any two samples and the switches need not fall on a sample.
"""

import cmath
import math

import numpy as np


def poles(m, k, c):
    """Return the roots of m s^2 + c s + k, as complex numbers."""
    root = cmath.sqrt(c * c - 4.0 * m * k)
    return (-c + root) / (2.0 * m), (-c - root) / (2.0 * m)


def free_state(m, k, c, x0, v0, tau):
    """Return (x, v) of the free motion from (x0, v0), tau after it starts (distinct poles)."""
    s1, s2 = poles(m, k, c)
    a = (v0 - s2 * x0) / (s1 - s2)
    b = x0 - a
    e1, e2 = np.exp(s1 * tau), np.exp(s2 * tau)
    return (a * e1 + b * e2).real, (a * s1 * e1 + b * s2 * e2).real


def steady_state(m, k, c, amplitude, w, phase, tau):
    """Return (x, v) of the steady response to amplitude sin(w tau + phase)."""
    magnitude = amplitude / math.hypot(k - m * w * w, c * w)
    psi = math.atan2(c * w, k - m * w * w)
    return (magnitude * np.sin(w * tau + phase - psi),
            magnitude * w * np.cos(w * tau + phase - psi))


def stepped_sine(m, k, c, frequencies, dwell, dt=0.01, start=0.5, tail=1.0, amplitude=2.0,
                 phase=0.3, offset=0.0, continuous_phase=False, x0=0.0, v0=0.0):
    """
    Return (t, x, f) sampled at k dt: at rest or free before start, then a dwell per frequency.

    The force of dwell j is offset + amplitude sin(2 pi f_j (t - t_j) + phase_j), from
    t_j = start + j dwell; phase_j is phase, or with continuous_phase what makes the sine
    continuous. After the last dwell the force is zero and the motion free.
    """
    t = np.arange(int(math.floor((start + len(frequencies) * dwell + tail) / dt)) + 1) * dt
    x, f = np.empty(t.size), np.zeros(t.size)
    before = t < start
    x[before] = free_state(m, k, c, x0, v0, t[before])[0]
    q, v = free_state(m, k, c, x0, v0, start)
    theta = phase
    for j, frequency in enumerate(frequencies):
        w = 2.0 * math.pi * frequency
        now = theta if continuous_phase else phase
        # The particular solution of the constant and the sine, and the free motion that
        # carries the state over from the end of the dwell before.
        xp0, vp0 = steady_state(m, k, c, amplitude, w, now, 0.0)
        y0, u0 = q - xp0 - offset / k, v - vp0
        inside = (t >= start + j * dwell) & (t < start + (j + 1) * dwell)
        tau = t[inside] - (start + j * dwell)
        x[inside] = (steady_state(m, k, c, amplitude, w, now, tau)[0] + offset / k
                     + free_state(m, k, c, y0, u0, tau)[0])
        f[inside] = offset + amplitude * np.sin(w * tau + now)
        xp, vp = steady_state(m, k, c, amplitude, w, now, dwell)
        xh, vh = free_state(m, k, c, y0, u0, dwell)
        q, v = xp + offset / k + xh, vp + vh
        theta = now + w * dwell
    after = t >= start + len(frequencies) * dwell
    x[after] = free_state(m, k, c, q, v, t[after] - (start + len(frequencies) * dwell))[0]
    return t, x, f


def closed_form(m, k, c, frequency):
    """Return (|H|, lag) of H(i w) = 1 / (k - m w^2 + i c w), written out."""
    w = 2.0 * math.pi * frequency
    return 1.0 / math.hypot(k - m * w * w, c * w), math.atan2(c * w, k - m * w * w)
