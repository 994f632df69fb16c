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
The oscillator's CPU against the floor's, both running at once, in rounds.

    .venv/bin/python benchmarks/bench_floor_ratio.py [--rates 1000 10000] [--rounds 5]
        [--duration 10] [--subscribe]

The floor is the least any sleeping Python publisher costs (timer_publisher.py --executor
thread: sleep to the deadline, one exact step, publish the pre-serialized state). Measured one
after the other, the two see different hosts: on these VMs the floor alone moved from 11.7 %
to 20.0 % of a core at 1 kHz between runs minutes apart. Here they run side by side, each in a
DDS domain of its own, over the same wall-clock window, so the host's speed is the same for
both; the order they start in alternates between rounds.

CPU is each process's run time over the window (the sum over its threads of
/proc/<pid>/task/<tid>/schedstat, in ns) per wall second. The oscillator's achieved rate is
read from its own /diagnostics, the floor's from its summary line. With --subscribe, a
subscriber process in each domain (state_subscriber.py, the same for both) takes every
sdof/state message, so each publish is delivered.
"""

import argparse
import os
from pathlib import Path
import statistics
import time

from _harness import BIN
from _harness import HERE
from _harness import isolate
from _harness import last_json_line
from _harness import Listener
from _harness import start
from _harness import stop
from _harness import table
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import STATE_TOPIC

SETTLE = 3.0  # s after both publish, before the window


def run_time_seconds(pid):
    """Return the CPU time a process has run so far, all its threads, from schedstat."""
    total = 0
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            total += int((task / 'schedstat').read_text().split()[0])
        except (OSError, ValueError, IndexError):
            pass   # a thread that ended meanwhile
    return total * 1e-9


def measure_round(rate, duration, domains, oscillator_first, subscribe):
    """Run both at once for one window; return their CPU shares and achieved rates."""
    from diagnostic_msgs.msg import DiagnosticArray
    achieved = []
    recording = [False]

    def on_diagnostics(array):
        for status in array.status:
            values = {kv.key: kv.value for kv in status.values}
            if recording[0] and 'achieved_rate' in values:
                achieved.append(float(values['achieved_rate']))

    def listen(name, domain_id):
        def setup(node):
            if name == 'oscillator':
                node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, on_diagnostics,
                                         10)
        return Listener(setup, name=f'bench_{name}', domain_id=domain_id)

    commands = {
        'oscillator': [BIN / 'oscillator', '--ros-args', '-p', f'rate:={rate}'],
        'floor': [BIN / 'python', HERE / 'timer_publisher.py', '--rate', str(rate),
                  '--executor', 'thread', '--duration', str(duration + SETTLE + 20.0)],
    }
    order = ['oscillator', 'floor'] if oscillator_first else ['floor', 'oscillator']
    listeners = {name: listen(name, domains[name]) for name in order}
    processes, subscribers = {}, {}
    try:
        for name in order:
            if subscribe:
                subscribers[name] = start([BIN / 'python', HERE / 'state_subscriber.py'],
                                          domain_id=domains[name])
            processes[name] = start(commands[name], domain_id=domains[name])
        for name in order:
            listener = listeners[name]
            if not listener.wait_for(
                    lambda: listener.node.count_publishers(absolute(STATE_TOPIC)) > 0, 30.0):
                raise RuntimeError(f'{name} never published {STATE_TOPIC}')
        time.sleep(SETTLE)
        before = {name: run_time_seconds(p.pid) for name, p in processes.items()}
        wall_before = time.monotonic()
        recording[0] = True
        time.sleep(duration)
        recording[0] = False
        wall = time.monotonic() - wall_before
        after = {name: run_time_seconds(p.pid) for name, p in processes.items()}
    finally:
        outputs = {name: stop(process) for name, process in processes.items()}
        counts = {name: stop(process) for name, process in subscribers.items()}
        for listener in listeners.values():
            listener.close()
    summary = last_json_line(outputs['floor'][0])
    row = {name: 100.0 * (after[name] - before[name]) / wall for name in processes}
    row['oscillator_rate'] = statistics.median(achieved) if achieved else float('nan')
    row['floor_rate'] = summary['published'] / summary['seconds']
    # Messages received per message published over the subscriber's whole life.
    received = {name: last_json_line(out) for name, (out, err) in counts.items()}
    row['received'] = {name: r['received'] / (r['seconds'] * rate) if r['seconds'] else 0.0
                       for name, r in received.items()}
    return row


def main():
    """Run the rounds at every rate and print one table per rate."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--rates', type=float, nargs='+', default=[1000.0, 10000.0])
    parser.add_argument('--rounds', type=int, default=5)
    parser.add_argument('--duration', type=float, default=10.0, help='s per window')
    parser.add_argument('--subscribe', action='store_true',
                        help='a subscriber takes every state message of both')
    options = parser.parse_args()
    isolate()
    base = int(os.environ['ROS_DOMAIN_ID'])
    # Two more domains beside the one isolate() chose, within 1-101.
    domains = {'oscillator': base % 101 + 1, 'floor': (base + 1) % 101 + 1}
    for rate in options.rates:
        rows, ratios = [], []
        for index in range(options.rounds):
            r = measure_round(rate, options.duration, domains, index % 2 == 0,
                              options.subscribe)
            ratio = r['oscillator'] / r['floor']
            ratios.append(ratio)
            cells = [index + 1, f'{r["oscillator"]:.2f} %', f'{r["floor"]:.2f} %',
                     f'{ratio:.3f}', f'{r["oscillator_rate"]:.1f}', f'{r["floor_rate"]:.1f}']
            if options.subscribe:
                cells.append(' / '.join(f'{100 * r["received"][name]:.1f} %'
                                        for name in ('oscillator', 'floor')))
            rows.append(cells)
            print(f'  {rate:g} Hz, round {index + 1}: ratio {ratio:.3f}', flush=True)
        header = ['round', 'oscillator CPU', 'floor CPU', 'ratio', 'oscillator steps/s',
                  'floor steps/s']
        if options.subscribe:
            header.append('received (oscillator / floor)')
        print(f'\n{rate:g} Hz, {options.rounds} rounds of {options.duration:g} s, both at once'
              f'{", each with a subscriber" if options.subscribe else ", no subscriber"}:\n')
        print(table(header, rows))
        print(f'\nratio: median {statistics.median(ratios):.3f}, '
              f'min {min(ratios):.3f}, max {max(ratios):.3f}\n', flush=True)


if __name__ == '__main__':
    main()
