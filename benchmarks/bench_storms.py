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
Long runs and storms: memory and CPU over a long run, parameter sets and forces in floods.

    .venv/bin/python benchmarks/bench_storms.py [--long-seconds 600] [--long-rate 10000]
        [--sets-per-second 1000] [--set-seconds 10] [--force-rate 10000] [--force-seconds 60]

1. Long run: one oscillator at --long-rate for --long-seconds; each minute its RSS and its CPU
   over that minute (share of one core), and the RSS growth from the end of the first minute.
2. Parameter storm: SetParameters calls (damping, 1 to 2 N*s/m by 0.001) sent at
   --sets-per-second for --set-seconds to an oscillator at 1 kHz: how many were answered,
   the response time p50/p99, the node's CPU and the lowest achieved steps/s it reported;
   then the same to the floor, a bare rclpy node with one parameter (parameter_floor_node.py).
3. Force storm: Float64 on sdof/force at --force-rate for --force-seconds (in bursts of
   ten each --force-rate / 10 s, as Python cannot sleep 100 us) into an oscillator at 1 kHz:
   the messages sent, and the lowest achieved steps/s it reported meanwhile.
"""

import argparse
from pathlib import Path
import sys
import threading
import time

from _harness import BIN
from _harness import cpu_seconds
from _harness import isolate
from _harness import Listener
from _harness import percentile
from _harness import rss_megabytes
from _harness import start
from _harness import stop
from _harness import table
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import FORCE_TOPIC
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.names import TIMING_STATUS_SUFFIX

FLOOR_NODE = Path(__file__).with_name('parameter_floor_node.py')


class Graph:
    """The listener's side: timing reports, a SetParameters client and a force publisher."""

    def __init__(self):
        self.rates = []       # (arrival, achieved_rate)
        self.lock = threading.Lock()

    def setup(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        from rcl_interfaces.srv import SetParameters
        from rclpy.qos import qos_profile_parameters
        from std_msgs.msg import Float64
        node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_array, 10)
        # The parameter services' own QoS (keep last 1000), as AsyncParameterClient uses: a
        # client keeping the default 10 would itself drop the answers of a flood.
        self.client = node.create_client(SetParameters,
                                         absolute(OSCILLATOR_NODE) + '/set_parameters',
                                         qos_profile=qos_profile_parameters)
        self.force = node.create_publisher(Float64, absolute(FORCE_TOPIC), 100)

    def _on_array(self, array):
        for status in array.status:
            if status.name.endswith(TIMING_STATUS_SUFFIX):
                values = {kv.key: kv.value for kv in status.values}
                self.rates.append((time.monotonic(), float(values['achieved_rate'])))

    def lowest_rate(self, begin, end):
        # A report covers the second before it.
        rates = [rate for t, rate in self.rates if begin + 1.0 <= t <= end + 1.0]
        return min(rates) if rates else float('nan')


def long_run(seconds, rate):
    process = start([BIN / 'oscillator', '--ros-args', '-p', f'rate:={rate}'])
    rows = []
    try:
        time.sleep(3.0)   # started and stepping
        minute = min(60.0, seconds)
        previous_cpu, previous_wall = cpu_seconds(process.pid), time.monotonic()
        first_rss = None
        for index in range(max(1, round(seconds / minute))):
            time.sleep(minute)
            cpu, wall = cpu_seconds(process.pid), time.monotonic()
            rss = rss_megabytes(process.pid)
            first_rss = rss if first_rss is None else first_rss
            share = 100.0 * (cpu - previous_cpu) / (wall - previous_wall)
            rows.append([index + 1, f'{share:.1f} %', f'{rss:.1f}', f'{rss - first_rss:+.2f}'])
            previous_cpu, previous_wall = cpu, wall
            print(f'  minute {index + 1}: {rows[-1]}', flush=True)
    finally:
        stop(process)
    return rows


def parameter_storm(graph, listener, per_second, seconds, command):
    from rcl_interfaces.msg import Parameter as ParameterMessage
    from rcl_interfaces.msg import ParameterType
    from rcl_interfaces.msg import ParameterValue
    from rcl_interfaces.srv import SetParameters
    process = start(command)
    latencies = []
    sent = 0
    try:
        # Answered once, by this process: the service of the node stormed before may still
        # look ready for a while after it stopped.
        probe = SetParameters.Request(parameters=[ParameterMessage(
            name='damping', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                 double_value=1.0))])
        deadline = time.monotonic() + 30.0
        answered = False
        while not answered and time.monotonic() < deadline:
            if graph.client.service_is_ready():
                future = graph.client.call_async(probe)
                answered = listener.wait_for(future.done, 2.0)
            else:
                time.sleep(0.1)
        if not answered:
            raise RuntimeError('no answer from set_parameters')
        time.sleep(2.0)   # started and stepping
        # A thousand different values, so that no set finds the node's last transitions
        # already built.
        requests = [
            SetParameters.Request(parameters=[ParameterMessage(
                name='damping', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                     double_value=1.0 + 1e-3 * index))])
            for index in range(1000)]
        begin = time.monotonic()
        cpu_before = cpu_seconds(process.pid)
        period = 1.0 / per_second
        while time.monotonic() - begin < seconds:
            # Paced in bursts of what is due: a sleep here is 0.1-0.5 ms late.
            due = int((time.monotonic() - begin) / period) + 1 - sent
            for _ in range(due):
                at = time.monotonic()
                future = graph.client.call_async(requests[sent % len(requests)])
                future.add_done_callback(
                    lambda f, at=at: latencies.append(time.monotonic() - at))
                sent += 1
            time.sleep(0.001)
        end = time.monotonic()
        cpu = 100.0 * (cpu_seconds(process.pid) - cpu_before) / (end - begin)
        listener.wait_for(lambda: len(latencies) >= sent, 10.0)
        time.sleep(1.5)
    finally:
        stop(process)
    return sent, latencies, graph.lowest_rate(begin, end), end - begin, cpu


def force_storm(graph, listener, rate, seconds):
    from std_msgs.msg import Float64
    process = start([BIN / 'oscillator', '--ros-args', '-p', 'rate:=1000.0'])
    sent = 0
    try:
        if not listener.wait_for(lambda: graph.force.get_subscription_count() > 0, 30.0):
            raise RuntimeError('the oscillator never subscribed')
        time.sleep(2.0)
        message = Float64()
        begin = time.monotonic()
        cpu_before = cpu_seconds(process.pid)
        while time.monotonic() - begin < seconds:
            due = int((time.monotonic() - begin) * rate) + 1 - sent
            for _ in range(due):
                message.data = 0.1 * (sent % 2)
                graph.force.publish(message)
                sent += 1
            time.sleep(0.001)
        end = time.monotonic()
        cpu = 100.0 * (cpu_seconds(process.pid) - cpu_before) / (end - begin)
        time.sleep(1.5)
    finally:
        stop(process)
    return sent, end - begin, graph.lowest_rate(begin, end), cpu


def main():
    """Run the three and print their tables."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--long-seconds', type=float, default=600.0)
    parser.add_argument('--long-rate', type=float, default=10000.0)
    parser.add_argument('--sets-per-second', type=float, default=1000.0)
    parser.add_argument('--set-seconds', type=float, default=10.0)
    parser.add_argument('--force-rate', type=float, default=10000.0)
    parser.add_argument('--force-seconds', type=float, default=60.0)
    parser.add_argument('--only', choices=('storms', 'long'), default=None,
                        help='run only the two storms, or only the long run')
    options = parser.parse_args()
    isolate()
    if options.only != 'long':
        storms(options)
    if options.only != 'storms':
        rows = long_run(options.long_seconds, options.long_rate)
        print(f'\nLong run at {options.long_rate:g} Hz, {options.long_seconds:g} s:\n')
        print(table(['minute', 'CPU', 'RSS (MiB)', 'RSS since minute 1 (MiB)'], rows))


def storms(options):
    """Run the parameter storm and the force storm, each printing a line."""
    graph = Graph()
    listener = Listener(graph.setup)
    try:
        for name, command in (
                ('the oscillator at 1 kHz', [BIN / 'oscillator', '--ros-args', '-p',
                                             'rate:=1000.0']),
                ('the floor (a bare rclpy node)', [sys.executable, FLOOR_NODE])):
            sent, latencies, lowest, spent, cpu = parameter_storm(
                graph, listener, options.sets_per_second, options.set_seconds, command)
            kept = '' if lowest != lowest else f', kept at least {lowest:.0f} steps/s'
            print(f'\nParameter storm on {name}: {sent} sets in {spent:.1f} s '
                  f'({sent / spent:.0f}/s), {len(latencies)} answered; response p50 '
                  f'{percentile(latencies, 50) * 1e3:.1f} ms, p99 '
                  f'{percentile(latencies, 99) * 1e3:.1f} ms; {cpu:.1f} % of a core{kept}.',
                  flush=True)
        sent, spent, lowest, cpu = force_storm(graph, listener, options.force_rate,
                                               options.force_seconds)
        print(f'\nForce storm: {sent} messages in {spent:.1f} s ({sent / spent:.0f}/s); the '
              f'oscillator at 1 kHz kept at least {lowest:.0f} steps/s, at {cpu:.1f} % of a '
              'core.', flush=True)
    finally:
        listener.close()


if __name__ == '__main__':
    main()
