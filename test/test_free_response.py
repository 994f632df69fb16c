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

"""The exact integrator against the closed-form free and step responses of every regime."""

import math

import numpy as np
import pytest

from sdof_ros.physics.integrator import discretize
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.system import SdofSystem

TOLERANCE = 1e-9  # max |x - x_exact| over the run, relative to max |x_exact|


def underdamped(m, k, c, x0, v0):
    """Return x(t) for zeta < 1 (negative zeta too): decaying or growing oscillation."""
    wn = math.sqrt(k / m)
    sigma = c / (2.0 * m)
    wd = math.sqrt(wn ** 2 - sigma ** 2)
    return lambda t: np.exp(-sigma * t) * (x0 * np.cos(wd * t)
                                           + (v0 + sigma * x0) / wd * np.sin(wd * t))


def critically_damped(m, k, c, x0, v0):
    """Return x(t) for zeta = 1: x = (x0 + (v0 + wn x0) t) exp(-wn t)."""
    wn = math.sqrt(k / m)
    assert c == 2.0 * math.sqrt(k * m)
    return lambda t: (x0 + (v0 + wn * x0) * t) * np.exp(-wn * t)


def two_real_poles(m, k, c, x0, v0):
    """Return x(t) = A exp(s1 t) + B exp(s2 t) for distinct real poles s1, s2."""
    disc = math.sqrt(c * c - 4.0 * m * k)
    s1, s2 = (-c + disc) / (2.0 * m), (-c - disc) / (2.0 * m)
    a = (v0 - s2 * x0) / (s1 - s2)
    b = x0 - a
    return lambda t: a * np.exp(s1 * t) + b * np.exp(s2 * t)


def negative_stiffness(m, k, c, x0, v0):
    """Return x(t) = x0 cosh(lambda t) + v0/lambda sinh(lambda t) for c = 0, k < 0."""
    assert c == 0.0 and k < 0.0
    lam = math.sqrt(-k / m)
    return lambda t: x0 * np.cosh(lam * t) + v0 / lam * np.sinh(lam * t)


def damped_free_mass(m, k, c, x0, v0):
    """Return x(t) = x0 + v0 m/c (1 - exp(-c t / m)) for k = 0."""
    assert k == 0.0
    return lambda t: x0 + v0 * m / c * (1.0 - np.exp(-c * t / m))


def free_mass(m, k, c, x0, v0):
    """Return x(t) = x0 + v0 t for k = c = 0."""
    return lambda t: x0 + v0 * t


# (case, m, k, c, closed form, duration covering >= 10 periods or time constants)
CASES = [
    # omega_n = 10 rad/s, T = 0.628 s: ten periods.
    ('undamped', 1.0, 100.0, 0.0, underdamped, 10 * 2 * math.pi / 10.0),
    # zeta = 0.05; ten damped periods.
    ('underdamped', 1.0, 100.0, 1.0, underdamped, 10 * 2 * math.pi / 9.987492177719089),
    # m = 2, k = 8: omega_n = 2, c = 2 sqrt(k m) = 8 exactly; ten time constants 1/omega_n.
    ('critically_damped', 2.0, 8.0, 8.0, critically_damped, 10 * 0.5),
    # zeta = 2.5: slow pole s1 = -omega_n (zeta - sqrt(zeta^2 - 1)) = -2.0871 /s.
    ('overdamped', 1.0, 100.0, 50.0, two_real_poles, 10 / 2.0871215252208),
    # zeta = -0.02: growth; ten periods.
    ('negatively_damped', 0.5, 200.0, -0.4, underdamped, 10 * 2 * math.pi / 20.0),
    # lambda = sqrt(-k/m) = 3 /s: ten time constants, growth e^10.
    ('negative_stiffness', 1.0, -9.0, 0.0, negative_stiffness, 10 / 3.0),
    # k = 0, c/m = 4 /s: ten time constants.
    ('no_restoring_force', 0.5, 0.0, 2.0, damped_free_mass, 10 * 0.25),
    ('free_mass', 3.0, 0.0, 0.0, free_mass, 5.0),
]


def simulate(m, k, c, x0, v0, dt, steps):
    integrator = ExactIntegrator(SdofSystem(m, k, c), dt, x0, v0)
    positions = [x0]
    velocities = [v0]
    for _ in range(steps):
        q, v = integrator.step()
        positions.append(q)
        velocities.append(v)
    return np.array(positions), np.array(velocities)


@pytest.mark.parametrize('case, m, k, c, closed_form, duration', CASES,
                         ids=[case[0] for case in CASES])
def test_free_response_matches_closed_form(case, m, k, c, closed_form, duration):
    x0, v0 = 0.03, -0.4
    steps = 5000
    dt = duration / steps
    positions, velocities = simulate(m, k, c, x0, v0, dt, steps)
    t = np.arange(steps + 1) * dt
    exact = closed_form(m, k, c, x0, v0)(t)
    error = np.max(np.abs(positions - exact)) / np.max(np.abs(exact))
    assert error <= TOLERANCE, f'{case}: relative error {error:.3e}'
    # The velocity is the derivative of the same closed form: check it by central differences
    # of the exact solution at a finer step, away from the ends.
    h = dt * 1e-3
    exact_velocity = (closed_form(m, k, c, x0, v0)(t[1:-1] + h)
                      - closed_form(m, k, c, x0, v0)(t[1:-1] - h)) / (2 * h)
    velocity_error = (np.max(np.abs(velocities[1:-1] - exact_velocity))
                      / np.max(np.abs(exact_velocity)))
    assert velocity_error <= 1e-6, f'{case}: velocity error {velocity_error:.3e}'


def test_step_force_matches_closed_form():
    # Unit-step force F on an underdamped system from rest:
    # x = F/k [1 - exp(-sigma t)(cos wd t + sigma/wd sin wd t)].
    m, k, c, force = 2.0, 50.0, 2.0, 3.0
    sigma = c / (2 * m)
    wd = math.sqrt(k / m - sigma ** 2)
    dt, steps = 1e-3, 20000
    integrator = ExactIntegrator(SdofSystem(m, k, c), dt)
    positions = np.array([integrator.step(force)[0] for _ in range(steps)])
    t = np.arange(1, steps + 1) * dt
    exact = force / k * (1 - np.exp(-sigma * t) * (np.cos(wd * t) + sigma / wd * np.sin(wd * t)))
    assert np.max(np.abs(positions - exact)) / np.max(np.abs(exact)) <= TOLERANCE


def test_discretize_is_the_matrix_exponential():
    # For c = 0 the transition is a rotation: [[cos, sin/w], [-w sin, cos]] at w = sqrt(k/m).
    w, dt = 10.0, 0.01
    phi, gamma = discretize(SdofSystem(1.0, w * w, 0.0), dt)
    expected = np.array([[math.cos(w * dt), math.sin(w * dt) / w],
                         [-w * math.sin(w * dt), math.cos(w * dt)]])
    np.testing.assert_allclose(phi, expected, rtol=0, atol=1e-15)
    # A unit force held over the step from rest: x = (1 - cos w dt)/k, v = sin(w dt)/w.
    np.testing.assert_allclose(gamma, [(1 - math.cos(w * dt)) / (w * w), math.sin(w * dt) / w],
                               rtol=1e-12)


def test_change_of_system_keeps_the_state():
    integrator = ExactIntegrator(SdofSystem(1.0, 100.0, 1.0), 0.01, 0.2, -1.0)
    for _ in range(37):
        integrator.step()
    before = (integrator.position, integrator.velocity)
    integrator.set_system(SdofSystem(3.0, 10.0, 0.0), 0.002)
    assert (integrator.position, integrator.velocity) == before
    assert integrator.dt == 0.002
    q, v = integrator.step()
    # One step of the new undamped system from the kept state.
    w = math.sqrt(10.0 / 3.0)
    assert q == pytest.approx(before[0] * math.cos(w * 0.002)
                              + before[1] / w * math.sin(w * 0.002), rel=1e-12)


@pytest.mark.parametrize('dt', [0.0, -0.1, float('nan')])
def test_discretize_rejects_a_bad_step(dt):
    with pytest.raises(ValueError, match='dt must be > 0'):
        discretize(SdofSystem(1.0, 1.0, 0.0), dt)


@pytest.mark.parametrize('mass, stiffness, damping, message', [
    (0.0, 1.0, 0.0, 'mass must be > 0'),
    (-1.0, 1.0, 0.0, 'mass must be > 0'),
    (float('nan'), 1.0, 0.0, 'mass must be finite'),
    (1.0, float('inf'), 0.0, 'stiffness must be finite'),
    (1.0, 1.0, 'x', 'damping must be a number'),
])
def test_system_rejects_bad_coefficients(mass, stiffness, damping, message):
    with pytest.raises(ValueError, match=message):
        SdofSystem(mass, stiffness, damping)
