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
CPU of sdof_diagnostics while it identifies a live oscillator, beside the oscillator's own.

    .venv/bin/python benchmarks/bench_diagnostics.py [--duration 15] [--rates 1000 10000]
        [--window 10]

For each rate: one oscillator (m = 1, k = 100, c = 1, from q = 0.1) and one diagnostics node
following it, with identification_window as given. Once the diagnostics report an identified
motion and the window has filled, the CPU share of one core (process CPU time / wall time,
from /proc/<pid>/stat, all threads) of each process over the measuring time, the RSS, and what
the last status said: the samples in the window against rate x window (fewer: the node lost
messages), the observed omega_n and zeta.
"""

import argparse
import time

from _harness import BIN
from _harness import cpu_seconds
from _harness import isolate
from _harness import Listener
from _harness import rss_megabytes
from _harness import start
from _harness import stop
from _harness import table
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import MODEL_STATUS_PREFIX
from sdof_ros.interface.names import OSCILLATOR_NODE


def measure(rate, duration, window):
    from diagnostic_msgs.msg import DiagnosticArray
    latest = {}

    def on_diagnostics(array):
        for status in array.status:
            if status.name == MODEL_STATUS_PREFIX + absolute(OSCILLATOR_NODE):
                latest.update({kv.key: kv.value for kv in status.values})

    listener = Listener(lambda node: node.create_subscription(
        DiagnosticArray, DIAGNOSTICS_TOPIC, on_diagnostics, 10))
    oscillator = start([BIN / 'oscillator', '--ros-args', '-p', f'rate:={rate}'])
    diagnostics = start([BIN / 'diagnostics', '--ros-args',
                         '-p', f'identification_window:={window}'])
    try:
        identified = listener.wait_for(
            lambda: latest.get('observed_regime') not in (None, 'insufficient_motion'), 60.0)
        if not identified:
            raise RuntimeError(f'no identification at {rate:g} Hz: {latest}')
        time.sleep(window + 1.0)   # the window fills
        before = {name: cpu_seconds(p.pid) for name, p in (
            ('oscillator', oscillator), ('diagnostics', diagnostics))}
        wall_before = time.monotonic()
        time.sleep(duration)
        wall = time.monotonic() - wall_before
        cpu = {name: 100.0 * (cpu_seconds(p.pid) - before[name]) / wall for name, p in (
            ('oscillator', oscillator), ('diagnostics', diagnostics))}
        rss = {name: rss_megabytes(p.pid) for name, p in (
            ('oscillator', oscillator), ('diagnostics', diagnostics))}
        seen = dict(latest)
    finally:
        stop(diagnostics)
        stop(oscillator)
        listener.close()
    return cpu, rss, seen


def _short(text):
    try:
        return f'{float(text):.6g}'
    except (TypeError, ValueError):
        return str(text)


def main():
    """Measure at each rate and print one table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=15.0, help='s per measurement')
    parser.add_argument('--rates', type=float, nargs='+', default=[1000.0, 10000.0])
    parser.add_argument('--window', type=float, default=10.0,
                        help='identification_window of the diagnostics, s')
    options = parser.parse_args()
    isolate()
    rows = []
    for rate in options.rates:
        cpu, rss, seen = measure(rate, options.duration, options.window)
        expected = int(rate * options.window) + 1
        rows.append([f'{rate:g}', f'{cpu["diagnostics"]:.1f} %', f'{rss["diagnostics"]:.0f}',
                     f'{cpu["oscillator"]:.1f} %', f'{rss["oscillator"]:.0f}',
                     f'{seen.get("observed_samples")} / {expected}',
                     seen.get('observed_regime'),
                     _short(seen.get('observed_natural_frequency')),
                     _short(seen.get('observed_damping_ratio'))])
        print(f'  measured {rate:g} Hz', flush=True)
    print(f'\nEach measurement {options.duration:g} s, after the {options.window:g} s window '
          'filled. CPU: share of one core.\n')
    print(table(['rate (Hz)', 'diagnostics CPU', 'diagnostics RSS (MB)', 'oscillator CPU',
                 'oscillator RSS (MB)', 'samples in window', 'observed regime',
                 'omega_n (rad/s)', 'zeta'], rows))


if __name__ == '__main__':
    main()
