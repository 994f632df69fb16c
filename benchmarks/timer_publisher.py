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
The baselines: minimal publishers that step the same exact model and publish JointState.

    python timer_publisher.py --rate 1000 --executor single|events|thread --duration 30

single and events: an rclpy timer on that executor. thread: the floor under any sleeping
publisher, a thread that sleeps to each deadline and publishes the pre-serialized state (as the
oscillator does) while the main thread spins the executor, with nothing else.

After --duration seconds it prints one JSON line: messages published, seconds, and how late
each timer callback ran against its ideal schedule (first callback + k / rate), in us.
"""

import argparse
import json
import threading
import time

import numpy as np
import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from sdof_ros.interface.names import STATE_TOPIC
from sdof_ros.nodes.state_message import StateSerializer
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.system import SdofSystem
from sensor_msgs.msg import JointState


def main():
    """Publish until Ctrl-C, then print the summary."""
    parser = argparse.ArgumentParser()
    parser.add_argument('--rate', type=float, default=1000.0)
    parser.add_argument('--executor', choices=('single', 'events', 'thread'), default='single')
    parser.add_argument('--duration', type=float, default=30.0)
    options = parser.parse_args()
    rclpy.init()
    node = rclpy.create_node('timer_publisher')
    publisher = node.create_publisher(JointState, STATE_TOPIC, 10)
    period = 1.0 / options.rate
    integrator = ExactIntegrator(SdofSystem(1.0, 100.0, 1.0), period, 0.1, 0.0)
    message = JointState(name=['sdof'])
    lateness = []
    first = []

    def on_timer():
        now = time.monotonic()
        if not first:
            first.append(now)
        lateness.append(now - (first[0] + len(lateness) * period))
        q, v = integrator.step()
        message.header.stamp = node.get_clock().now().to_msg()
        message.position, message.velocity, message.effort = [q], [v], [0.0]
        publisher.publish(message)

    serializer = StateSerializer('sdof')
    stop = threading.Event()

    def paced():
        start = time.monotonic()
        k = 0
        while not stop.is_set():
            delay = start + k * period - time.monotonic()
            if delay > 0.0:
                time.sleep(delay)
            lateness.append(time.monotonic() - (start + k * period))
            q, v = integrator.step()
            stamp_ns = time.time_ns()
            publisher.publish(serializer.serialize(stamp_ns // 10 ** 9, stamp_ns % 10 ** 9,
                                                   q, v, 0.0))
            k += 1

    if options.executor == 'thread':
        first.append(time.monotonic())
        thread = threading.Thread(target=paced, daemon=True)
        thread.start()
    else:
        node.create_timer(period, on_timer)
    executor = (EventsExecutor() if options.executor == 'events'
                else SingleThreadedExecutor())
    executor.add_node(node)
    # Runs for a set time rather than until Ctrl-C: in rclpy 7.1.6 the EventsExecutor does
    # not return from spin() on SIGINT.
    end = time.monotonic() + options.duration
    try:
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        stop.set()
        node.destroy_node()
        rclpy.try_shutdown()
    # Lateness against first + k / rate: a timer that drops calls falls further behind.
    late_us = np.array(lateness[1:]) * 1e6
    print(json.dumps({
        'published': len(lateness),
        'seconds': (time.monotonic() - first[0]) if first else 0.0,
        'lateness_p50_us': float(np.percentile(late_us, 50)) if late_us.size else None,
        'lateness_p99_us': float(np.percentile(late_us, 99)) if late_us.size else None,
    }), flush=True)


if __name__ == '__main__':
    main()
