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

    .venv/bin/python benchmarks/bench_offline.py [--steps 200000] [--command-steps 10000000]

All run the same underdamped system (m = 1, k = 100, c = 1) at dt = 1 ms, free and under a
harmonic force, in this one run: steps per second of wall time, best of three or more, of
the computations alone; then the whole simulate command (start-up, computation and writing) for
--command-steps steps to .npz against lsim computing as many; then the writing speed of CSV
and bags beside the computation's, as simulate reports them. The sdof_ros measured is this
source tree's.
"""

import argparse
import math
import os
from pathlib import Path
import re
import subprocess
import sys
import tempfile
import time

# As the entry points (simulate among them) do, before numpy loads OpenBLAS; lsim, measured
# in this process, gains from it too.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
from _harness import BIN  # noqa: E402, I100
from _harness import table  # noqa: E402
import numpy as np  # noqa: E402
from scipy import signal  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'test'))
from closed_forms import forced_closed_form  # noqa: E402, I100
from sdof_ros.physics.excitation import Excitation  # noqa: E402
from sdof_ros.physics.integrator import discretize  # noqa: E402
from sdof_ros.physics.integrator import ExactIntegrator  # noqa: E402
from sdof_ros.physics.offline import exact_response  # noqa: E402
from sdof_ros.physics.offline import stepped_response  # noqa: E402
from sdof_ros.physics.system import SdofSystem  # noqa: E402

SYSTEM = SdofSystem(1.0, 100.0, 1.0)
DT = 1e-3
W = 12.0
X0 = 0.01
LSIM_SYSTEM = signal.lti([[0.0, 1.0], [-100.0, -1.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])


def plain_loop(steps, force):
    """Run the same exact recurrence written inline: floats, no objects."""
    (p00, p01), (p10, p11) = discretize(SYSTEM, DT)[0].tolist()
    g0, g1 = discretize(SYSTEM, DT)[1].tolist()
    x, v = X0, 0.0
    out = [x]
    for i in range(steps):
        f = force(i * DT)
        x, v = p00 * x + p01 * v + g0 * f, p10 * x + p11 * v + g1 * f
        out.append(x)
    return out


def integrator_loop(steps, excitation):
    integrator = ExactIntegrator(SYSTEM, DT, X0, 0.0, excitation)
    return [integrator.step()[0] for _ in range(steps)]


def lsim(steps, forced):
    """Run lsim on the time grid, the force given as an array (its own computation only)."""
    t = np.arange(steps + 1) * DT
    u = np.sin(W * t) if forced else np.zeros_like(t)
    return signal.lsim(LSIM_SYSTEM, u, t, X0=[X0, 0.0])[1]


def best_time(run, repeat=3):
    times = []
    for _ in range(repeat):
        began = time.perf_counter()
        run()
        times.append(time.perf_counter() - began)
    return min(times)


def simulate(arguments):
    """Run the simulate command of this tree; return (wall seconds, its report line)."""
    environment = {**os.environ, 'PYTHONPATH': str(ROOT)}
    began = time.perf_counter()
    result = subprocess.run([str(BIN / 'simulate'), *arguments], capture_output=True,
                            text=True, env=environment, timeout=3600)
    elapsed = time.perf_counter() - began
    if result.returncode:
        raise RuntimeError(result.stderr)
    return elapsed, result.stderr.strip().splitlines()[-1]


def main():
    """Print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--steps', type=int, default=200_000)
    parser.add_argument('--command-steps', type=int, default=10_000_000)
    parser.add_argument('--stream-steps', type=int, default=200_000,
                        help='steps written to CSV and to a bag')
    options = parser.parse_args()
    n = options.steps
    harmonic = Excitation('harmonic', amplitude=1.0, frequency=W / (2 * math.pi))
    cases = [('free', Excitation(), lambda t: 0.0, [], False, []),
             ('harmonic force', harmonic, lambda t: math.sin(W * t), [(1, 0.0, 1.0)], True,
              ['--excitation', 'harmonic', '--amplitude', '1',
               '--frequency', repr(W / (2 * math.pi))])]
    rows, command_rows = [], []
    for name, excitation, force, terms, forced, arguments in cases:
        # The machine's other work makes single runs noisy: the fast ways get more tries.
        lsim_rate = n / best_time(lambda: lsim(n, forced), repeat=5)
        ways = [
            ('sdof_ros ExactIntegrator.step loop (no ledger)', 'exact',
             lambda: integrator_loop(n, excitation), 3),
            ('sdof_ros physics.offline.stepped_response (the former simulate core)', 'exact',
             lambda: stepped_response(SYSTEM, DT, n, X0, 0.0, excitation), 3),
            ('sdof_ros physics.offline.exact_response (simulate core: blocks)', 'exact',
             lambda: exact_response(SYSTEM, DT, n, X0, 0.0, excitation), 9),
            ('plain Python loop, same recurrence', 'force held over each step (ZOH)',
             lambda: plain_loop(n, force), 3),
        ]
        for way, note, run, repeat in ways:
            rate = n / best_time(run, repeat)
            rows.append([name, way, f'{rate:,.0f}', f'{rate / lsim_rate:.2f}', note])
        rows.append([name, 'scipy.signal.lsim', f'{lsim_rate:,.0f}', '1.00',
                     'force linearly interpolated'])
        response = exact_response(SYSTEM, DT, n, X0, 0.0, excitation)
        exact = forced_closed_form(1.0, 100.0, 1.0, terms, 0.0, W, 0.0, X0, 0.0)(
            response[:, 0])
        error = np.max(np.abs(response[:, 1] - exact)) / np.max(np.abs(exact))
        rows[-3][-1] += f'; error vs closed form {error:.1e}'

        big = options.command_steps
        with tempfile.TemporaryDirectory() as directory:
            output = str(Path(directory) / 'response.npz')
            wall, report = simulate(['--mass', '1', '--stiffness', '100', '--damping', '1',
                                     '--initial-position', repr(X0), '--rate', '1000',
                                     '--duration', repr(big * DT), *arguments,
                                     '--output', output])
        lsim_seconds = best_time(lambda: lsim(big, forced), repeat=1)
        command_rows.append([name, f'{big:,}', f'{wall:.2f}', f'{lsim_seconds:.2f}',
                             f'{lsim_seconds / wall:.1f}', report])
    print(f'Computation, {n} steps at dt = 1 ms, best of 3 (lsim 5, exact_response 9).\n')
    print(table(['case', 'method', 'steps/s', 'x lsim', 'note'], rows))
    print('\nThe whole command to .npz against lsim computing as many steps, one run each.\n')
    print(table(['case', 'steps', 'simulate to .npz, wall (s)', 'lsim compute (s)',
                 'lsim / simulate', 'simulate reports'], command_rows))
    stream_rows = []
    steps = options.stream_steps
    with tempfile.TemporaryDirectory() as directory:
        for kind, output in [('CSV', 'response.csv'), ('bag (mcap)', 'response_bag'),
                             ('.npz', 'response.npz'), ('.mat', 'response.mat')]:
            wall, report = simulate(['--rate', '1000', '--duration', repr(steps * DT),
                                     *cases[1][5], '--output', str(Path(directory) / output)])
            figures = re.findall(r'\(([\d,]+|inf) (?:steps|rows)/s\)', report)
            stream_rows.append([kind, f'{steps:,}', *figures, f'{wall:.2f}'])
    print(f'\nWriting, harmonic force, {steps:,} steps, as simulate reports it.\n')
    print(table(['output', 'steps', 'computed (steps/s)', 'written (rows/s)',
                 'whole command (s)'], stream_rows))


if __name__ == '__main__':
    main()
