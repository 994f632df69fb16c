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
Offline simulation speed: sdof_ros simulate against a plain Python loop and scipy.signal.lsim.

    .venv/bin/python benchmarks/bench_offline.py [--steps 200000]

All three run the same underdamped system (m = 1, k = 100, c = 1) at dt = 1 ms, free and under
a harmonic force; steps per second of wall time, best of three.
"""

import argparse
import math
import time

from _harness import table
import numpy as np
from scipy import signal

from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.integrator import discretize
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.system import SdofSystem

SYSTEM = SdofSystem(1.0, 100.0, 1.0)
DT = 1e-3
W = 12.0


def plain_loop(steps, force):
    """Run the same exact recurrence written inline: floats, no objects."""
    (p00, p01), (p10, p11) = discretize(SYSTEM, DT)[0].tolist()
    g0, g1 = discretize(SYSTEM, DT)[1].tolist()
    x, v = 0.01, 0.0
    out = [x]
    for i in range(steps):
        f = force(i * DT)
        x, v = p00 * x + p01 * v + g0 * f, p10 * x + p11 * v + g1 * f
        out.append(x)
    return out


def integrator_loop(steps, excitation):
    integrator = ExactIntegrator(SYSTEM, DT, 0.01, 0.0, excitation)
    return [integrator.step()[0] for _ in range(steps)]


def lsim(steps, force):
    t = np.arange(steps + 1) * DT
    u = np.array([force(time_) for time_ in t])
    system = signal.lti([[0.0, 1.0], [-100.0, -1.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])
    return signal.lsim(system, u, t, X0=[0.01, 0.0])[1]


def best_rate(run, steps):
    times = []
    for _ in range(3):
        began = time.perf_counter()
        run()
        times.append(time.perf_counter() - began)
    return steps / min(times)


def main():
    """Print steps per second of each way, free and forced."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--steps', type=int, default=200_000)
    options = parser.parse_args()
    n = options.steps
    harmonic = Excitation('harmonic', amplitude=1.0, frequency=W / (2 * math.pi))
    cases = [('free', Excitation(), lambda t: 0.0),
             ('harmonic force', harmonic, lambda t: math.sin(W * t))]
    rows = []
    for name, excitation, force in cases:
        ways = [
            ('sdof_ros ExactIntegrator.step loop', 'exact',
             lambda: integrator_loop(n, excitation)),
            ('sdof_ros physics.offline.exact_response (with energy ledger)', 'exact',
             lambda: exact_response(SYSTEM, DT, n, 0.01, 0.0, excitation)),
            ('plain Python loop, same recurrence', 'force held over each step (ZOH)',
             lambda: plain_loop(n, force)),
            ('scipy.signal.lsim', 'force linearly interpolated', lambda: lsim(n, force)),
        ]
        rows += [[name, way, f'{best_rate(run, n):,.0f}', note] for way, note, run in ways]
    print(f'{n} steps at dt = 1 ms, best of three.\n')
    print(table(['case', 'method', 'steps/s', 'note'], rows))


if __name__ == '__main__':
    main()
