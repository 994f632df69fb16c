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
Integration error and cost: the exact step against scipy solve_ivp and semi-implicit Euler.

    .venv/bin/python benchmarks/bench_integrator.py [--steps 100000]

Every case is compared with its closed form (test/closed_forms.py). Error is max |x - x_exact|
over the run relative to max |x_exact|. Also: the energy drift of the undamped oscillator over
1e6 exact steps.
"""

import argparse
import math
from pathlib import Path
import sys
import time

from _harness import table
import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'test'))
from closed_forms import forced_closed_form  # noqa: E402, I100
from sdof_ros.physics.excitation import Excitation  # noqa: E402, I100
from sdof_ros.physics.integrator import ExactIntegrator  # noqa: E402
from sdof_ros.physics.system import SdofSystem  # noqa: E402

X0, V0 = 0.01, -0.2
W = 12.0
CASES = [  # (name, m, k, c, excitation terms [(n, a, b)], constant)
    ('underdamped, free', 1.0, 100.0, 1.0, [], 0.0),
    ('overdamped, free', 1.0, 100.0, 50.0, [], 0.0),
    ('critically damped, free', 2.0, 8.0, 8.0, [], 0.0),
    ('undamped, free', 1.0, 100.0, 0.0, [], 0.0),
    ('negatively damped, free', 0.5, 200.0, -0.02, [], 0.0),
    ('underdamped, constant force', 1.0, 100.0, 1.0, [], 3.0),
    ('underdamped, harmonic 12 rad/s', 1.0, 100.0, 1.0, [(1, 0.0, 2.0)], 0.0),
    ('overdamped, harmonic 12 rad/s', 1.0, 100.0, 50.0, [(1, 0.0, 2.0)], 0.0),
    ('undamped, square wave (5 terms)', 1.0, 100.0, 0.0,
     [(n, 0.0, 4 / (math.pi * n)) for n in (1, 3, 5, 7, 9)], 0.0),
]


def excitation_of(terms, constant):
    if terms:
        sine = {n: b for n, _, b in terms}
        return Excitation('periodic', frequency=W / (2 * math.pi),
                          fourier_sine=tuple(sine.get(n, 0.0) for n in range(1, max(sine) + 1)))
    if constant:
        return Excitation('constant', amplitude=constant)
    return Excitation()


def force_of(terms, constant):
    return lambda t: constant + sum(a * math.cos(n * W * t) + b * math.sin(n * W * t)
                                    for n, a, b in terms)


def exact_steps(m, k, c, excitation, dt, steps):
    integrator = ExactIntegrator(SdofSystem(m, k, c), dt, X0, V0, excitation)
    x = np.empty(steps + 1)
    x[0] = X0
    for i in range(1, steps + 1):
        x[i] = integrator.step()[0]
    return x


def semi_implicit_euler(m, k, c, force, dt, steps):
    """Symplectic Euler, as ODE/Gazebo-style simulators step: v first, then x with new v."""
    x, v = X0, V0
    out = np.empty(steps + 1)
    out[0] = x
    for i in range(1, steps + 1):
        t = (i - 1) * dt
        v += dt * (force(t) - c * v - k * x) / m
        x += dt * v
        out[i] = x
    return out


def ivp(m, k, c, force, t, **options):
    def rhs(time_, y):
        return [y[1], (force(time_) - c * y[1] - k * y[0]) / m]
    return solve_ivp(rhs, (0.0, t[-1]), [X0, V0], t_eval=t, **options).y[0]


def main():
    """Print the error and time of each method on each case, then the energy drift."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--steps', type=int, default=100_000)
    options = parser.parse_args()
    rows = []
    for name, m, k, c, terms, constant in CASES:
        wn = math.sqrt(k / m)
        duration = 20 * 2 * math.pi / min(wn, W)
        dt = duration / options.steps
        t = np.arange(options.steps + 1) * dt
        exact = forced_closed_form(m, k, c, terms, constant, W, 0.0, X0, V0)(t)
        force = force_of(terms, constant)
        methods = [
            ('exact (expm)', lambda: exact_steps(m, k, c, excitation_of(terms, constant), dt,
                                                 options.steps)),
            ('semi-implicit Euler', lambda: semi_implicit_euler(m, k, c, force, dt,
                                                                options.steps)),
            ('solve_ivp RK45', lambda: ivp(m, k, c, force, t)),
            ('solve_ivp DOP853 rtol 1e-10', lambda: ivp(m, k, c, force, t, method='DOP853',
                                                        rtol=1e-10, atol=1e-13)),
        ]
        for method, run in methods:
            began = time.perf_counter()
            x = run()
            elapsed = time.perf_counter() - began
            error = np.max(np.abs(x - exact)) / np.max(np.abs(exact))
            rows.append([name, method, f'{error:.2e}', f'{elapsed:.3f}'])
    print(f'{options.steps} steps of 20 periods per case.\n')
    print(table(['case', 'method', 'max error / max |x|', 'time (s)'], rows))

    m, k = 1.0, 100.0
    integrator = ExactIntegrator(SdofSystem(m, k, 0.0), 1e-3, X0, V0)
    initial = 0.5 * m * V0 ** 2 + 0.5 * k * X0 ** 2
    worst = 0.0
    for _ in range(1_000_000):
        q, v = integrator.step()
        worst = max(worst, abs(0.5 * m * v * v + 0.5 * k * q * q - initial))
    print(f'\nUndamped energy drift over 1e6 exact steps (dt = 1 ms, 1592 periods): '
          f'max |E - E0| / E0 = {worst / initial:.2e}')


if __name__ == '__main__':
    main()
