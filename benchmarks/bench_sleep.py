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
How precisely this machine wakes a sleeping thread: the floor under any paced loop's lateness.

    .venv/bin/python benchmarks/bench_sleep.py [--samples 2000] [--seconds 3]

A timed wait asked for a 0.5 ms sleep, and how much later than asked it returned. Then what
each kind of wait costs a loop that keeps 10 kHz deadlines (as the stepping thread does): its
CPU, the waits it made a second, and the CPU per wait.
"""

import argparse
import threading
import time

from _harness import percentile
from _harness import table


def overshoot_us(wait, samples):
    late = []
    for _ in range(samples):
        began = time.perf_counter()
        wait(0.0005)
        late.append((time.perf_counter() - began - 0.0005) * 1e6)
    return late


def paced_cost(wait, seconds, period=1e-4):
    """Return (CPU share of one core, waits per second) of a loop keeping period deadlines."""
    start = time.monotonic()
    cpu_start = time.thread_time()
    k = waits = 0
    while time.monotonic() - start < seconds:
        k += 1
        delay = start + k * period - time.monotonic()
        if delay > 0.0:
            waits += 1
            wait(delay)
    return (time.thread_time() - cpu_start) / seconds, waits / seconds


def main():
    """Print the overshoot of timed waits, then their CPU in a 10 kHz loop."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--samples', type=int, default=2000)
    parser.add_argument('--seconds', type=float, default=3.0, help='s per paced loop')
    options = parser.parse_args()
    event = threading.Event()
    lock = threading.Lock()
    lock.acquire()
    waits = (('time.sleep', time.sleep), ('threading.Event.wait', event.wait),
             ('threading.Lock.acquire(timeout=...)', lambda delay: lock.acquire(timeout=delay)))
    rows = []
    for name, wait in waits:
        late = overshoot_us(wait, options.samples)
        rows.append([name, f'{percentile(late, 50):.0f}', f'{percentile(late, 99):.0f}'])
    print(table(['0.5 ms timed wait', 'overshoot p50 (us)', 'overshoot p99 (us)'], rows))
    rows = []
    for name, wait in waits:
        share, per_second = paced_cost(wait, options.seconds)
        rows.append([name, f'{100.0 * share:.1f} %', f'{per_second:.0f}',
                     f'{1e6 * share / per_second:.1f}' if per_second else '–'])
    print()
    print(table(['wait in a 10 kHz loop', 'CPU (one core)', 'waits/s', 'CPU per wait (us)'],
                rows))


if __name__ == '__main__':
    main()
