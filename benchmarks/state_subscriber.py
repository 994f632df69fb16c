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
A subscriber process that takes every sdof/state message and counts it, for a benchmark.

    python state_subscriber.py

On Ctrl-C it prints one JSON line: messages received, and the seconds from the first to the
last. The messages are taken serialized (raw), on the EventsExecutor: rclpy's default executor
takes fewer than 10,000 messages a second here.
"""

import json
import signal
import time

import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.signals import SignalHandlerOptions
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import STATE_TOPIC
from sensor_msgs.msg import JointState


def main():
    """Count until Ctrl-C, then print the summary."""
    # Python's own SIGINT handling: in rclpy 7.1.6 the EventsExecutor does not return from
    # spinning on rclpy's.
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    # Even when started with SIGINT ignored, as a shell's background job is.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    node = rclpy.create_node('state_subscriber')
    arrivals = []

    def on_state(data):
        arrivals.append(time.monotonic())

    node.create_subscription(JointState, absolute(STATE_TOPIC), on_state, 100, raw=True)
    executor = EventsExecutor()
    executor.add_node(node)
    try:
        while True:
            executor.spin_once(timeout_sec=0.1)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    span = arrivals[-1] - arrivals[0] if len(arrivals) > 1 else 0.0
    print(json.dumps({'received': len(arrivals), 'seconds': span}), flush=True)


if __name__ == '__main__':
    main()
