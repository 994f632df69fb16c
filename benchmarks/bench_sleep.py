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

    .venv/bin/python benchmarks/bench_sleep.py [--samples 2000]

A timed wait asked for a 0.5 ms sleep, and how much later than asked it returned.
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


def main():
    """Print p50 and p99 of the overshoot of time.sleep and threading.Event.wait."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--samples', type=int, default=2000)
    options = parser.parse_args()
    event = threading.Event()
    rows = []
    for name, wait in (('time.sleep', time.sleep), ('threading.Event.wait', event.wait)):
        late = overshoot_us(wait, options.samples)
        rows.append([name, f'{percentile(late, 50):.0f}', f'{percentile(late, 99):.0f}'])
    print(table(['0.5 ms timed wait', 'overshoot p50 (us)', 'overshoot p99 (us)'], rows))


if __name__ == '__main__':
    main()
