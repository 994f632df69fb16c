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

"""Closed-form responses of m x'' + c x' + k x = f, written out for the tests."""

import math

import numpy as np


def free_response(m, k, c, x0, v0):
    """Return x(t) of the free motion from (x0, v0) at t = 0, for any regime."""
    if k > 0.0:
        wn = math.sqrt(k / m)
        zeta = c / (2.0 * math.sqrt(k * m))
        if zeta == 1.0:  # x = (x0 + (v0 + wn x0) t) exp(-wn t)
            return lambda t: (x0 + (v0 + wn * x0) * t) * np.exp(-wn * t)
        if abs(zeta) < 1.0:  # x = exp(-sigma t)(x0 cos wd t + (v0 + sigma x0)/wd sin wd t)
            sigma = c / (2.0 * m)
            wd = math.sqrt(wn ** 2 - sigma ** 2)
            return lambda t: np.exp(-sigma * t) * (x0 * np.cos(wd * t)
                                                   + (v0 + sigma * x0) / wd * np.sin(wd * t))
    if k == 0.0:
        if c == 0.0:  # x = x0 + v0 t
            return lambda t: x0 + v0 * t
        # x = x0 + v0 m/c (1 - exp(-c t / m))
        return lambda t: x0 + v0 * m / c * (1.0 - np.exp(-c * t / m))
    # Distinct real poles s1, s2: x = A exp(s1 t) + B exp(s2 t).
    disc = math.sqrt(c * c - 4.0 * m * k)
    s1, s2 = (-c + disc) / (2.0 * m), (-c - disc) / (2.0 * m)
    a = (v0 - s2 * x0) / (s1 - s2)
    return lambda t: a * np.exp(s1 * t) + (x0 - a) * np.exp(s2 * t)


def sine_steady_state(m, k, c, amplitude, w, phase):
    """
    Return (x_p, dx_p/dt) functions for f = amplitude sin(w t + phase), away from resonance.

    x_p = X sin(w t + phase - psi), X = F / sqrt((k - m w^2)^2 + (c w)^2),
    psi = atan2(c w, k - m w^2).
    """
    magnitude = amplitude / math.hypot(k - m * w * w, c * w)
    psi = math.atan2(c * w, k - m * w * w)
    return (lambda t: magnitude * np.sin(w * t + phase - psi),
            lambda t: magnitude * w * np.cos(w * t + phase - psi))


def forced_closed_form(m, k, c, terms, constant, w, phase, x0, v0):
    """Return x(t) for f = constant + sum(a cos(n theta) + b sin(n theta)), theta = w t + phase."""
    parts = []
    for n, a, b in terms:
        if b:
            parts.append(sine_steady_state(m, k, c, b, n * w, n * phase))
        if a:  # a cos(x) = a sin(x + pi/2)
            parts.append(sine_steady_state(m, k, c, a, n * w, n * phase + math.pi / 2))
    static = constant / k
    xp0 = static + sum(p[0](0.0) for p in parts)
    vp0 = sum(p[1](0.0) for p in parts)
    homogeneous = free_response(m, k, c, x0 - xp0, v0 - vp0)
    return lambda t: static + sum(p[0](t) for p in parts) + homogeneous(t)


def free_state(m, k, c, x0, v0):
    """
    Return (x(t), dx/dt(t)) functions of the free motion from (x0, v0) at t = 0.

    Distinct poles s1, s2 = (-c +- sqrt(c^2 - 4 m k)) / (2 m), complex when underdamped:
    x = A exp(s1 t) + B exp(s2 t), A + B = x0, A s1 + B s2 = v0. Repeated poles (critical
    damping): x = (x0 + (v0 + wn x0) t) exp(-wn t).
    """
    disc = complex(c * c - 4.0 * m * k) ** 0.5
    if disc == 0.0:
        wn = c / (2.0 * m)
        return (lambda t: (x0 + (v0 + wn * x0) * t) * np.exp(-wn * t),
                lambda t: (v0 - wn * (v0 + wn * x0) * t) * np.exp(-wn * t))
    s1, s2 = (-c + disc) / (2.0 * m), (-c - disc) / (2.0 * m)
    a = (v0 - s2 * x0) / (s1 - s2)
    b = x0 - a
    return (lambda t: (a * np.exp(s1 * t) + b * np.exp(s2 * t)).real,
            lambda t: (a * s1 * np.exp(s1 * t) + b * s2 * np.exp(s2 * t)).real)


def base_motion_steady_state(m, k, c, amplitude, w, phase):
    """
    Return (x_p, dx_p/dt) of the absolute motion under support motion y = Y sin(w t + phase).

    The textbook transmissibility form: x_p = X sin(w t + phase - alpha) with
    X / Y = sqrt(k^2 + (c w)^2) / sqrt((k - m w^2)^2 + (c w)^2) and
    alpha = atan2(m c w^3, k (k - m w^2) + (c w)^2).
    """
    magnitude = amplitude * math.hypot(k, c * w) / math.hypot(k - m * w * w, c * w)
    alpha = math.atan2(m * c * w ** 3, k * (k - m * w * w) + (c * w) ** 2)
    return (lambda t: magnitude * np.sin(w * t + phase - alpha),
            lambda t: magnitude * w * np.cos(w * t + phase - alpha))


def with_transient(particular, m, k, c, x0, v0):
    """Return (x, dx/dt) = particular + the free motion matching (x0, v0) at t = 0."""
    xp, vp = particular
    xh, vh = free_state(m, k, c, x0 - float(xp(0.0)), v0 - float(vp(0.0)))
    return (lambda t: xp(t) + xh(t)), (lambda t: vp(t) + vh(t))
