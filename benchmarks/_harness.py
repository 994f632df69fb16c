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

"""Shared pieces of the benchmark scripts: processes, CPU and memory, a subscriber, tables."""

import json
import os
from pathlib import Path
import random
import signal
import subprocess
import sys
import threading
import time

import numpy as np

BIN = Path(sys.executable).parent
HERE = Path(__file__).resolve().parent
CLOCK_TICKS = os.sysconf('SC_CLK_TCK')


def isolate():
    """Put this benchmark in its own DDS domain, on localhost, before rclpy starts."""
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(1, 101)))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)


def start(command, domain_id=None):
    """Start a process with its output in pipes, in another DDS domain if given; return it."""
    env = dict(os.environ) if domain_id is None else {**os.environ,
                                                      'ROS_DOMAIN_ID': str(domain_id)}
    return subprocess.Popen([str(part) for part in command], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def stop(process, timeout=20.0):
    """Ctrl-C a process and return (stdout, stderr)."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
    try:
        return process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        return process.communicate()


def cpu_seconds(pid):
    """Return user + system CPU seconds used by a process so far (all its threads)."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLOCK_TICKS


def rss_megabytes(pid):
    """Return a process's resident set size in MiB."""
    for line in Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024.0
    return float('nan')


def last_json_line(text):
    """Return the last line of a process's output that is a JSON object."""
    for line in reversed(text.splitlines()):
        if line.startswith('{'):
            return json.loads(line)
    raise RuntimeError(f'no JSON summary in output:\n{text}')


class Listener:
    """
    A node spun by rclpy's EventsExecutor on a background thread.

    Its subscriptions are made by `setup(node)` before spinning starts: the EventsExecutor
    does not take new entities from another thread while it spins. It joins the domain of
    ROS_DOMAIN_ID unless given another.
    """

    def __init__(self, setup, name='bench_listener', domain_id=None):
        import rclpy
        from rclpy.context import Context
        from rclpy.experimental import EventsExecutor
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        setup(self.node)
        self.executor = EventsExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._running = True
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        # spin_once with a timeout, and shutdown only after this thread ends: waking a
        # spinning EventsExecutor from another thread hangs in rclpy 7.1.6.
        while self._running:
            self.executor.spin_once(timeout_sec=0.05)

    def wait_for(self, predicate, timeout):
        """Poll predicate() until it is true or timeout s pass; return it."""
        deadline = time.monotonic() + timeout
        while not predicate() and time.monotonic() < deadline:
            time.sleep(0.01)
        return predicate()

    def close(self):
        """Shut the node and its context down."""
        import rclpy
        self._running = False
        self._thread.join(timeout=5.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def percentile(values, q):
    """Return a percentile of a sequence, or nan for an empty one."""
    return float(np.percentile(values, q)) if len(values) else float('nan')


def table(header, rows):
    """Return rows as an aligned Markdown table."""
    text = [[str(cell) for cell in header]] + [[str(cell) for cell in row] for row in rows]
    widths = [max(len(row[i]) for row in text) for i in range(len(header))]
    lines = ['| ' + ' | '.join(cell.ljust(w) for cell, w in zip(row, widths)) + ' |'
             for row in text]
    lines.insert(1, '|' + '|'.join('-' * (w + 2) for w in widths) + '|')
    return '\n'.join(lines)
