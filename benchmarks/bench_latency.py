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
Latencies through DDS: a force in to the state out, and a parameter set to new diagnostics.

    .venv/bin/python benchmarks/bench_latency.py [--samples 500]

Force: at 1 kHz, a value published on sdof/force until it shows in the effort of a
sdof/state message (target p99 <= one step + 0.5 ms). Parameters: damping set through the
SetParameters service until /diagnostics carries the new damping ratio (target p99 <= 50 ms).
"""

import argparse
import time

from _harness import BIN
from _harness import isolate
from _harness import Listener
from _harness import percentile
from _harness import start
from _harness import stop
from _harness import table
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import FORCE_TOPIC
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.names import STATE_TOPIC

RATE = 1000.0


def force_latency(samples):
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64
    seen = {}
    handles = {}

    def on_state(message):
        seen.setdefault(message.effort[0], time.monotonic())

    def setup(node):
        node.create_subscription(JointState, absolute(STATE_TOPIC), on_state, 100)
        handles['force'] = node.create_publisher(Float64, absolute(FORCE_TOPIC), 10)

    process = start([BIN / 'oscillator', '--ros-args', '-p', f'rate:={RATE}',
                     '-p', 'force_timeout:=0.0'])
    listener = Listener(setup)
    latencies = []
    try:
        listener.wait_for(lambda: handles['force'].get_subscription_count() > 0 and seen, 30.0)
        time.sleep(1.0)
        for i in range(1, samples + 1):
            value = i * 1e-3
            sent = time.monotonic()
            handles['force'].publish(Float64(data=value))
            if listener.wait_for(lambda: value in seen, 1.0):
                latencies.append((seen[value] - sent) * 1e3)
            time.sleep(0.01)
    finally:
        listener.close()
        stop(process)
    return latencies


def parameter_latency(samples):
    from diagnostic_msgs.msg import DiagnosticArray
    from rcl_interfaces.msg import Parameter as ParameterMessage
    from rcl_interfaces.msg import ParameterType
    from rcl_interfaces.msg import ParameterValue
    from rcl_interfaces.srv import SetParameters
    ratios = []
    handles = {}

    def on_diagnostics(array):
        for status in array.status:
            values = {kv.key: kv.value for kv in status.values}
            if status.name.startswith('sdof: ') and 'damping_ratio' in values:
                ratios.append((time.monotonic(), values['damping_ratio']))

    def setup(node):
        node.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, on_diagnostics, 10)
        handles['client'] = node.create_client(SetParameters,
                                               absolute(OSCILLATOR_NODE) + '/set_parameters')

    oscillator = start([BIN / 'oscillator', '--ros-args', '-p', 'mass:=1.0',
                        '-p', 'stiffness:=100.0'])
    diagnostics = start([BIN / 'diagnostics'])
    listener = Listener(setup)
    latencies = []
    try:
        client = handles['client']
        listener.wait_for(lambda: client.service_is_ready() and ratios, 30.0)
        for i in range(samples):
            damping = 1.0 + (i % 2)  # zeta 0.05 and 0.1 by turns
            expected = repr(damping / 20.0)
            request = SetParameters.Request(parameters=[ParameterMessage(
                name='damping', value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE,
                                                     double_value=damping))])
            sent = time.monotonic()
            future = client.call_async(request)
            listener.wait_for(future.done, 5.0)
            if listener.wait_for(lambda: any(t > sent and r == expected for t, r in ratios),
                                 5.0):
                arrived = next(t for t, r in ratios if t > sent and r == expected)
                latencies.append((arrived - sent) * 1e3)
            time.sleep(0.05)
    finally:
        listener.close()
        stop(diagnostics)
        stop(oscillator)
    return latencies


def main():
    """Print p50, p99 and max of both latencies."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--samples', type=int, default=500)
    options = parser.parse_args()
    isolate()
    force = force_latency(options.samples)
    parameters = parameter_latency(max(20, options.samples // 5))
    rows = [
        ['force in -> state out (1 kHz)', len(force), f'{percentile(force, 50):.3f}',
         f'{percentile(force, 99):.3f}', f'{max(force):.3f}', '<= 1.5 ms (one step + 0.5 ms)'],
        ['parameter set -> new /diagnostics', len(parameters),
         f'{percentile(parameters, 50):.2f}', f'{percentile(parameters, 99):.2f}',
         f'{max(parameters):.2f}', '<= 50 ms'],
    ]
    print(table(['path', 'samples', 'p50 (ms)', 'p99 (ms)', 'max (ms)', 'target p99'], rows))


if __name__ == '__main__':
    main()
