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
The floor of a parameter storm: a bare rclpy node with the oscillator's name and `damping`.

    python parameter_floor_node.py

No rule, no callback, no stepping: what any rclpy node on the SingleThreadedExecutor costs to
answer a SetParameters call here, measured beside the oscillator by bench_storms.py.
"""

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.executors import SingleThreadedExecutor
from sdof_ros.interface.names import OSCILLATOR_NODE


def main():
    """Answer parameter calls until Ctrl-C."""
    rclpy.init()
    node = rclpy.create_node(OSCILLATOR_NODE)
    node.declare_parameter('damping', 1.0)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == '__main__':
    main()
