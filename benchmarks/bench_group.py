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
Many oscillators at 1 kHz: one oscillator_group process against one process each.

    .venv/bin/python benchmarks/bench_group.py [--counts 1 4 16] [--rate 1000] [--duration 10]

For each count N: N oscillators in one oscillator_group process (one stepping thread, one
executor), then N separate oscillator processes. Once every oscillator reports its timing,
the CPU of all the processes over the measuring time (share of one core, from
/proc/<pid>/stat), per oscillator, and the lowest achieved step rate any of them reported
(timing status on /diagnostics) while measured.
"""

import argparse
import time

from _harness import BIN
from _harness import cpu_seconds
from _harness import isolate
from _harness import Listener
from _harness import start
from _harness import stop
from _harness import table
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import TIMING_STATUS_SUFFIX


class Rates:
    """The achieved_rate each oscillator reported, by its full name, with arrival times."""

    def __init__(self):
        self.reports = []

    def setup(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_array, 100)

    def _on_array(self, array):
        for status in array.status:
            if status.name.endswith(TIMING_STATUS_SUFFIX):
                values = {kv.key: kv.value for kv in status.values}
                self.reports.append((time.monotonic(), status.hardware_id,
                                     float(values['achieved_rate'])))

    def names_since(self, mark):
        return {name for t, name, _ in self.reports if t >= mark}

    def lowest_between(self, begin, end):
        rates = [rate for t, _, rate in self.reports if begin <= t <= end]
        return min(rates) if rates else float('nan')


def measure(rates, processes, expected_names, duration):
    """Return (CPU % of one core of all the processes, lowest achieved rate)."""
    mark = time.monotonic()
    deadline = mark + 60.0
    while rates.names_since(mark) != expected_names and time.monotonic() < deadline:
        time.sleep(0.1)
    if rates.names_since(mark) != expected_names:
        raise RuntimeError(f'only {len(rates.names_since(mark))} of {len(expected_names)} '
                           'oscillators report')
    time.sleep(2.0)   # past the first, partial timing window
    before = sum(cpu_seconds(p.pid) for p in processes)
    begin = time.monotonic()
    time.sleep(duration)
    end = time.monotonic()
    cpu = 100.0 * (sum(cpu_seconds(p.pid) for p in processes) - before) / (end - begin)
    # A report covers the second before it: those that arrived from 1 s in on.
    return cpu, rates.lowest_between(begin + 1.0, end)


def main():
    """Measure each count both ways and print one table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--counts', type=int, nargs='+', default=[1, 4, 16])
    parser.add_argument('--rate', type=float, default=1000.0)
    parser.add_argument('--duration', type=float, default=10.0, help='s per measurement')
    options = parser.parse_args()
    isolate()
    rates = Rates()
    listener = Listener(rates.setup)
    rows = []
    try:
        for count in options.counts:
            names = {f'/oscillator_{i}/sdof_oscillator' for i in range(1, count + 1)}
            rate = ['-p', f'rate:={options.rate}']
            group = [start([BIN / 'oscillator_group', '--count', count, '--ros-args', *rate])]
            try:
                group_cpu, group_low = measure(rates, group, names, options.duration)
            finally:
                stop(group[0])
            separate = [start([BIN / 'oscillator', '--ros-args', '-r',
                               f'__ns:=/oscillator_{i}', *rate]) for i in range(1, count + 1)]
            try:
                separate_cpu, separate_low = measure(rates, separate, names, options.duration)
            finally:
                for process in separate:
                    stop(process)
            rows.append([count, f'{group_cpu:.1f} %', f'{group_cpu / count:.1f} %',
                         f'{group_low:.0f}', f'{separate_cpu:.1f} %',
                         f'{separate_cpu / count:.1f} %', f'{separate_low:.0f}'])
            print(f'  measured {count}', flush=True)
    finally:
        listener.close()
    print(f'\n{options.rate:g} Hz each; {options.duration:g} s per measurement; CPU as a '
          'share of one core (the machine has its cores: 100 % is one of them).\n')
    print(table(['oscillators', 'one process: CPU', 'per oscillator', 'lowest steps/s',
                 'a process each: CPU', 'per oscillator', 'lowest steps/s'], rows))


if __name__ == '__main__':
    main()
