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
The live page and the oscillator at 1 kHz: the oscillator's rate and CPU with and without it.

The oscillator and the diagnostics node run as separate processes, so that the oscillator's
CPU is its own. Each case runs WARM_UP s, then measures for WINDOW s: the oscillator's
achieved rate and step lateness (its timing status on /diagnostics) and CPU, the viewer's
CPU, the browser's CPU (every process under its chromedriver) and the frames per second each
page drew (its window.sdof_frames).

    python benchmarks/bench_viewer.py [--window 15] [--json]
"""

import argparse
import json
import os
from pathlib import Path
import re
import shutil
import sys
import tempfile
import time

from _harness import BIN
from _harness import cpu_seconds
from _harness import isolate
from _harness import Listener
from _harness import start
from _harness import stop
from _harness import table
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC

RATE = 1000.0
WARM_UP = 5.0  # s


def _descendants(pid):
    children = {}
    for entry in Path('/proc').iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / 'stat').read_text().rsplit(')', 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry.name))
    found, todo = [], [pid]
    while todo:
        current = todo.pop()
        found.append(current)
        todo.extend(children.get(current, []))
    return found


def _cpu(pids):
    total = 0.0
    for pid in pids:
        try:
            total += cpu_seconds(pid)
        except (OSError, IndexError, ValueError):
            pass   # a process that ended in the window
    return total


class Timing:
    """The oscillator's timing statuses on /diagnostics, each with its arrival time."""

    def __init__(self):
        self.reports = []

    def between(self, start, end, key):
        """Return the values of a key reported in [start, end] (monotonic s)."""
        return [float(values[key]) for at, values in list(self.reports)
                if start <= at <= end and key in values]

    def setup(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_message, 10)

    def _on_message(self, message):
        for status in message.status:
            if status.name.endswith(': timing'):
                self.reports.append((time.monotonic(),
                                     {pair.key: pair.value for pair in status.values}))


def _browser(url, directory):
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    options = Options()
    options.binary_location = shutil.which('chromium')
    for argument in ('--headless=new', '--no-sandbox', '--disable-dev-shm-usage',
                     '--window-size=1400,1000', f'--user-data-dir={directory}'):
        options.add_argument(argument)
    driver = webdriver.Chrome(service=Service(shutil.which('chromedriver')), options=options)
    driver.get(url)
    return driver


def _frames(driver):
    return driver.execute_script('return window.sdof_frames || 0;')


def measure(case, pages, window, timing):
    """Run one case; return its row of figures."""
    oscillator = start([BIN / 'oscillator', '--ros-args', '-p', f'rate:={RATE}'])
    diagnostics = start([BIN / 'diagnostics'])
    viewer = None
    drivers = []
    directory = tempfile.mkdtemp(prefix='bench_viewer_')
    try:
        if case != 'oscillator alone':
            viewer = start([BIN / 'viewer', '--port', '0'])
            url = None
            deadline = time.monotonic() + 60.0
            lines = []
            while url is None and time.monotonic() < deadline:
                line = viewer.stdout.readline()
                lines.append(line)
                match = re.search(r'http://\S+', line)
                url = match.group(0) if match else None
            if url is None:
                raise RuntimeError('the viewer printed no address: ' + ''.join(lines))
            drivers = [_browser(url, f'{directory}/{k}') for k in range(pages)]
        time.sleep(WARM_UP)
        browsers = [pid for driver in drivers
                    for pid in _descendants(driver.service.process.pid)]
        before = (cpu_seconds(oscillator.pid), viewer and cpu_seconds(viewer.pid),
                  _cpu(browsers), [_frames(driver) for driver in drivers], time.monotonic())
        time.sleep(window)
        browsers = [pid for driver in drivers
                    for pid in _descendants(driver.service.process.pid)]
        after = (cpu_seconds(oscillator.pid), viewer and cpu_seconds(viewer.pid),
                 _cpu(browsers), [_frames(driver) for driver in drivers], time.monotonic())
        elapsed = after[-1] - before[-1]
        # Each timing report covers the second before it: those inside the window.
        rates = timing.between(before[-1] + 1.0, after[-1], 'achieved_rate')
        lateness = timing.between(before[-1] + 1.0, after[-1], 'lateness_p99_us')
        fps = [(b - a) / elapsed for a, b in zip(before[3], after[3])]
        return {
            'case': case,
            'mean_rate': sum(rates) / len(rates) if rates else float('nan'),
            'achieved_rate': min(rates) if rates else float('nan'),
            'lateness_p99_us': max(lateness) if lateness else float('nan'),
            'oscillator_cpu': 100.0 * (after[0] - before[0]) / elapsed,
            'viewer_cpu': (100.0 * (after[1] - before[1]) / elapsed if viewer else None),
            'browser_cpu': 100.0 * (after[2] - before[2]) / elapsed if drivers else None,
            'fps': fps,
        }
    finally:
        for driver in drivers:
            driver.quit()
        for process in (viewer, diagnostics, oscillator):
            if process is not None:
                stop(process)
        shutil.rmtree(directory, ignore_errors=True)


def main():
    """Run the cases and print the table (or JSON)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--window', type=float, default=15.0, help='seconds measured per case')
    parser.add_argument('--json', action='store_true', help='print JSON rather than a table')
    options = parser.parse_args()
    isolate()
    if not (shutil.which('chromium') and shutil.which('chromedriver')):
        print('no chromium and chromedriver: apt-get install chromium chromium-driver',
              file=sys.stderr)
        return 1
    timing = Timing()
    listener = Listener(timing.setup)
    try:
        rows = [measure(case, pages, options.window, timing) for case, pages in (
            ('oscillator alone', 0), ('viewer, no page', 0), ('viewer, 1 page', 1),
            ('viewer, 2 pages', 2))]
    finally:
        listener.close()
    if options.json:
        print(json.dumps(rows))
        return 0

    def cell(value, digits=1):
        return '–' if value is None else f'{value:.{digits}f}'

    print(f'{RATE:g} Hz, {options.window:g} s per case, {os.cpu_count()} cores '
          '(CPU in % of one core)')
    print(table(
        ['case', 'steps/s (mean)', 'steps/s (worst s)', 'lateness p99 (us, worst s)',
         'oscillator CPU', 'viewer CPU', 'browser CPU', 'page frames/s'],
        [[row['case'], cell(row['mean_rate']), cell(row['achieved_rate']),
          cell(row['lateness_p99_us'], 0), cell(row['oscillator_cpu']),
          cell(row['viewer_cpu']), cell(row['browser_cpu']),
          ', '.join(f'{fps:.1f}' for fps in row['fps']) or '–'] for row in rows]))
    return 0


if __name__ == '__main__':
    sys.exit(main())
