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
Start-up and liveness: how soon the nodes are up, and how soon a dead one is noticed.

    .venv/bin/python benchmarks/bench_liveness.py [--repeats 5]

Each repeat, with wall-clock times from this process (monotonic, arrival of the message):

- oscillator start-up: from starting the process to its first sdof/state;
- diagnostics start-up: from starting sdof_diagnostics (the oscillator running) to its
  latched sdof/regime, with the oscillator's current parameters;
- parameter change to status, and to latched regime: from setting the oscillator's damping
  to 0 (the call sent) to the first status, and the first sdof/regime, saying `undamped`
  (reported at once, not at the next periodic report);
- kill -9 to STALE: from SIGKILL of the oscillator to the first STALE status of it;
- restart to OK: from the restarted oscillator's first sdof/state (other damping) to the
  first OK status with its damping (negative: the status came first).

Issue 10 asks 2 s for the last three.
"""

import argparse
import statistics
import time

from _harness import BIN
from _harness import isolate
from _harness import Listener
from _harness import start
from _harness import stop
from _harness import table
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import MODEL_STATUS_PREFIX
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.names import REGIME_TOPIC
from sdof_ros.interface.names import STATE_TOPIC

TARGET = absolute(OSCILLATOR_NODE)
STALE = b'\x03'
OK = b'\x00'


class Seen:
    """Arrival times of the first state, regime and statuses after a mark."""

    def __init__(self):
        self.states = []
        self.regimes = []
        self.statuses = []

    def setup(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.parameter_client import AsyncParameterClient
        from rclpy.qos import DurabilityPolicy
        from rclpy.qos import QoSProfile
        from rclpy.qos import ReliabilityPolicy
        from sensor_msgs.msg import JointState
        from std_msgs.msg import String
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        node.create_subscription(
            JointState, absolute(STATE_TOPIC), lambda m: self.states.append(time.monotonic()), 10)
        node.create_subscription(String, '/' + REGIME_TOPIC, lambda m: self.regimes.append(
            (time.monotonic(), m.data)), latched)
        node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_diagnostics, 10)
        self.parameters = AsyncParameterClient(node, TARGET)

    def _on_diagnostics(self, array):
        for status in array.status:
            if status.name == MODEL_STATUS_PREFIX + TARGET:
                values = {kv.key: kv.value for kv in status.values}
                self.statuses.append((time.monotonic(), status.level, values.get('damping'),
                                      values.get('regime')))

    def first_state_after(self, mark):
        return next((t for t in self.states if t >= mark), None)

    def first_status_after(self, mark, level=None, damping=None, regime=None):
        return next((t for t, seen, d, r in self.statuses if t >= mark
                     and level in (None, seen) and damping in (None, d)
                     and regime in (None, r)), None)

    def first_regime_after(self, mark, regime):
        return next((t for t, data in self.regimes if t >= mark and data == regime), None)


def repeat_once(listener, seen):
    """Return the four latencies of one repeat, in s."""
    figures = {}
    started = time.monotonic()
    oscillator = start([BIN / 'oscillator'])
    diagnostics = None
    restarted = None
    try:
        if not listener.wait_for(lambda: seen.first_state_after(started), 60.0):
            raise RuntimeError('the oscillator never published')
        figures['oscillator start-up'] = seen.first_state_after(started) - started
        time.sleep(1.5)   # a timing report or two on /diagnostics
        started = time.monotonic()
        diagnostics = start([BIN / 'diagnostics'])
        if not listener.wait_for(lambda: seen.first_regime_after(started, 'underdamped'), 60.0):
            raise RuntimeError('no regime from the diagnostics')
        figures['diagnostics start-up'] = seen.first_regime_after(started, 'underdamped') - started
        time.sleep(2.5)   # it has heard the oscillator's timing reports
        from rclpy.parameter import Parameter
        sent = time.monotonic()
        seen.parameters.set_parameters([Parameter('damping', value=0.0)])
        if not listener.wait_for(lambda: seen.first_status_after(sent, regime='undamped')
                                 and seen.first_regime_after(sent, 'undamped'), 30.0):
            raise RuntimeError('the damping change was never reported')
        figures['change to status'] = seen.first_status_after(sent, regime='undamped') - sent
        figures['change to regime'] = seen.first_regime_after(sent, 'undamped') - sent
        oscillator.kill()
        oscillator.wait()
        killed = time.monotonic()
        if not listener.wait_for(lambda: seen.first_status_after(killed, STALE), 30.0):
            raise RuntimeError('never STALE')
        figures['kill -9 to STALE'] = seen.first_status_after(killed, STALE) - killed
        mark = time.monotonic()
        restarted = start([BIN / 'oscillator', '--ros-args', '-p', 'damping:=20.0'])
        if not listener.wait_for(lambda: seen.first_status_after(mark, OK, '20.0')
                                 and seen.first_state_after(mark), 60.0):
            raise RuntimeError('never OK after the restart')
        # Negative when the status came before this listener had the first state.
        first_state = seen.first_state_after(mark)
        figures['restart to OK'] = seen.first_status_after(mark, OK, '20.0') - first_state
    finally:
        for process in (restarted, diagnostics, oscillator):
            if process is not None:
                stop(process)
    return figures


def main():
    """Repeat the measurement and print one table."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--repeats', type=int, default=5)
    options = parser.parse_args()
    isolate()
    seen = Seen()
    listener = Listener(seen.setup)
    results = []
    try:
        for index in range(options.repeats):
            results.append(repeat_once(listener, seen))
            print(f'  repeat {index + 1}: ' + ', '.join(
                f'{name} {value:.2f} s' for name, value in results[-1].items()), flush=True)
    finally:
        listener.close()
    rows = [[name, f'{statistics.median(r[name] for r in results):.2f}',
             f'{max(r[name] for r in results):.2f}'] for name in results[0]]
    print(f'\n{options.repeats} repeats.\n')
    print(table(['from -> to', 'median (s)', 'max (s)'], rows))


if __name__ == '__main__':
    main()
