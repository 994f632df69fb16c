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
Oscillator against a minimal rclpy timer publisher, side by side, at 100 Hz, 1 kHz, 10 kHz.

    .venv/bin/python benchmarks/bench_rates.py [--duration 30] [--rates 100 1000 10000]

For each publisher and rate: CPU share of one core (process CPU time / wall time), RSS,
achieved rate, publish lateness against the schedule (inside the publisher), inter-arrival
jitter seen by a subscriber in another process, and, for the oscillator, whether the stamps
are exactly uniform and how far simulation time drifted from the wall clock.
"""

import argparse
import time

from _harness import BIN
from _harness import cpu_seconds
from _harness import HERE
from _harness import isolate
from _harness import last_json_line
from _harness import Listener
from _harness import percentile
from _harness import rss_megabytes
from _harness import start
from _harness import stop
from _harness import table
import numpy as np
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import STATE_TOPIC

PUBLISHERS = ('oscillator', 'timer (SingleThreadedExecutor)', 'timer (EventsExecutor)',
              'sleeping thread (the floor)')


def command(publisher, rate, duration):
    if publisher == 'oscillator':
        return [BIN / 'oscillator', '--ros-args', '-p', f'rate:={rate}']
    executor = ('events' if 'Events' in publisher
                else 'thread' if 'thread' in publisher else 'single')
    return [BIN / 'python', HERE / 'timer_publisher.py', '--rate', str(rate),
            '--executor', executor, '--duration', str(duration + 6.0)]


def measure(publisher, rate, duration):
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState
    arrivals, stamps, lateness_p99 = [], [], []
    recording = [False]

    def on_state(message):
        if recording[0]:
            arrivals.append(time.monotonic())
            stamps.append(message.header.stamp.sec * 10 ** 9 + message.header.stamp.nanosec)

    def on_diagnostics(array):
        for status in array.status:
            values = {kv.key: kv.value for kv in status.values}
            if recording[0] and 'lateness_p99_us' in values:
                lateness_p99.append(float(values['lateness_p99_us']))

    def setup(node):
        node.create_subscription(JointState, absolute(STATE_TOPIC), on_state, 100)
        node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, on_diagnostics, 10)

    listener = Listener(setup)
    process = start(command(publisher, rate, duration))
    try:
        listener.wait_for(lambda: listener.node.count_publishers(absolute(STATE_TOPIC)) > 0, 30.0)
        time.sleep(2.0)  # let it settle after start-up
        cpu_before, wall_before = cpu_seconds(process.pid), time.monotonic()
        recording[0] = True
        time.sleep(duration)
        recording[0] = False
        cpu_after, wall_after = cpu_seconds(process.pid), time.monotonic()
        rss = rss_megabytes(process.pid)
    finally:
        if publisher == 'oscillator':
            out, err = stop(process)
        else:
            out, err = process.communicate(timeout=duration + 60.0)
        listener.close()
    wall = wall_after - wall_before
    arrivals, stamps = np.array(arrivals), np.array(stamps, dtype=np.int64)
    period = 1.0 / rate
    jitter = np.abs(np.diff(arrivals) - period) * 1e6 if arrivals.size > 1 else []
    row = {
        'cpu': 100.0 * (cpu_after - cpu_before) / wall,
        'rss': rss,
        'received': arrivals.size / (wall * rate),
        'jitter_p99': percentile(jitter, 99),
    }
    if publisher == 'oscillator':
        steps = (stamps[-1] - stamps[0]) / (period * 1e9)
        row['achieved'] = steps / (arrivals[-1] - arrivals[0])
        row['lateness_p99'] = float(np.median(lateness_p99)) if lateness_p99 else float('nan')
        row['uniform'] = bool(np.all(np.diff(stamps) % round(period * 1e9) == 0))
        row['drift_ms'] = ((stamps[-1] - stamps[0]) * 1e-9 - (arrivals[-1] - arrivals[0])) * 1e3
    else:
        summary = last_json_line(out)
        row['achieved'] = summary['published'] / summary['seconds']
        row['lateness_p99'] = summary['lateness_p99_us']
        row['uniform'] = 'n/a'
        row['drift_ms'] = float('nan')
    return row


def main():
    """Run every publisher at every rate and print one table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=30.0, help='s per measurement')
    parser.add_argument('--rates', type=float, nargs='+', default=[100.0, 1000.0, 10000.0])
    parser.add_argument('--drift-seconds', type=float, default=60.0,
                        help='length of the separate 1 kHz drift run (0 skips it)')
    options = parser.parse_args()
    isolate()
    rows = []
    for rate in options.rates:
        for publisher in PUBLISHERS:
            r = measure(publisher, rate, options.duration)
            rows.append([publisher, f'{rate:g}', f'{r["achieved"]:.1f}',
                         f'{100 * r["achieved"] / rate:.2f} %', f'{r["cpu"]:.1f} %',
                         f'{r["rss"]:.0f}', f'{r["lateness_p99"]:.0f}',
                         f'{r["jitter_p99"]:.0f}', f'{100 * r["received"]:.1f} %',
                         r['uniform'], f'{r["drift_ms"]:.3f}'])
            print(f'  measured {publisher} at {rate:g} Hz', flush=True)
    print(f'\nEach measurement {options.duration:g} s, after 2 s of settling.\n')
    if options.drift_seconds > 0:
        r = measure('oscillator', 1000.0, options.drift_seconds)
        drift = (f'Oscillator at 1 kHz for {options.drift_seconds:g} s: simulation minus wall '
                 f'time between the first and last message seen = {r["drift_ms"]:.3f} ms '
                 '(includes the difference of their delivery latencies).\n')
    else:
        drift = ''
    print(drift)
    print(table(['publisher', 'set rate (Hz)', 'achieved (Hz)', 'of set', 'CPU (one core)',
                 'RSS (MiB)', 'lateness p99 (us)', 'jitter p99 (us)', 'received',
                 'stamps uniform', 'sim - wall drift (ms)'], rows))


if __name__ == '__main__':
    main()
