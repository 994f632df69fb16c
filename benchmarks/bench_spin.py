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
Publish lateness against CPU as the oscillator's spin_margin grows, at 1 kHz.

    .venv/bin/python benchmarks/bench_spin.py [--duration 20] [--margins 0 0.0002 0.0005 0.002]

Lateness comes from the oscillator's own timing status (per-second p50 and p99, against the
deadline of each step); CPU is the process's CPU time over wall time. A margin of at least the
period (1 ms) means the stepping thread never sleeps.
"""

import argparse
import statistics
import time

from _harness import BIN
from _harness import cpu_seconds
from _harness import isolate
from _harness import Listener
from _harness import start
from _harness import stop
from _harness import table

RATE = 1000.0


def measure(margin, duration):
    from diagnostic_msgs.msg import DiagnosticArray
    windows = []
    recording = [False]

    def on_diagnostics(array):
        for status in array.status:
            values = {kv.key: kv.value for kv in status.values}
            if recording[0] and 'lateness_p99_us' in values:
                windows.append((float(values['lateness_p50_us']),
                                float(values['lateness_p99_us'])))

    listener = Listener(lambda node: node.create_subscription(
        DiagnosticArray, '/diagnostics', on_diagnostics, 10))
    process = start([BIN / 'oscillator', '--ros-args', '-p', f'rate:={RATE}',
                     '-p', f'spin_margin:={margin}'])
    try:
        listener.wait_for(lambda: listener.node.count_publishers('/sdof/state') > 0, 30.0)
        time.sleep(2.0)
        cpu_before, wall_before = cpu_seconds(process.pid), time.monotonic()
        recording[0] = True
        time.sleep(duration)
        recording[0] = False
        cpu = (cpu_seconds(process.pid) - cpu_before) / (time.monotonic() - wall_before)
    finally:
        stop(process)
        listener.close()
    p50s, p99s = [w[0] for w in windows], [w[1] for w in windows]
    good = sum(p99 <= 150.0 for p99 in p99s)
    return [f'{margin * 1e6:g}', f'{100.0 * cpu:.1f} %', f'{statistics.median(p50s):.0f}',
            f'{statistics.median(p99s):.0f}', f'{max(p99s):.0f}', f'{good} of {len(p99s)}']


def main():
    """Measure each margin in turn and print one table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=20.0, help='s per margin')
    parser.add_argument('--margins', type=float, nargs='+',
                        default=[0.0, 0.0002, 0.0005, 0.002], help='spin_margin values, s')
    options = parser.parse_args()
    isolate()
    rows = [measure(margin, options.duration) for margin in options.margins]
    print(f'1 kHz, {options.duration:g} s per margin; lateness per one-second window.\n')
    print(table(('spin_margin (us)', 'CPU (one core)', 'lateness p50 (us), median',
                 'lateness p99 (us), median', 'worst second p99 (us)',
                 'seconds with p99 <= 150 us'), rows))


if __name__ == '__main__':
    main()
