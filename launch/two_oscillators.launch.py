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
Two oscillators in two namespaces, each followed by its own diagnostics node.

    ros2 launch sdof_ros two_oscillators.launch.py [record:=true] [bag:=my_bag]

/left runs config/default.yaml (omega_n = 10 rad/s, zeta = 0.05); /right the compound
pendulum model file. Each diagnostics node's target_node, sdof_oscillator, resolves in its own
namespace; both report on /diagnostics as 'sdof: /left/sdof_oscillator' and
'sdof: /right/sdof_oscillator'. `analyze BAG --topic /right/sdof/state` picks the right one.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch_ros.actions import Node
from sdof_ros.interface.bag_record import recorder
from sdof_ros.interface.bag_record import recording_arguments
from sdof_ros.interface.names import DIAGNOSTICS_NODE
from sdof_ros.interface.names import OSCILLATOR_NODE

NAMESPACES = ('left', 'right')


def generate_launch_description():
    """Return two oscillator-diagnostics pairs and one recorder for both."""
    params = os.path.join(get_package_share_directory('sdof_ros'), 'config', 'default.yaml')
    extra = {'left': {}, 'right': {'model_file': 'compound_pendulum.yaml'}}
    nodes = []
    for namespace in NAMESPACES:
        nodes += [
            Node(package='sdof_ros', executable='oscillator', name=OSCILLATOR_NODE,
                 namespace=namespace, parameters=[params, extra[namespace]],
                 output='screen', emulate_tty=True),
            Node(package='sdof_ros', executable='diagnostics', name=DIAGNOSTICS_NODE,
                 namespace=namespace, parameters=[params], output='screen', emulate_tty=True),
        ]
    return LaunchDescription([*recording_arguments(), *nodes, recorder(NAMESPACES)])
