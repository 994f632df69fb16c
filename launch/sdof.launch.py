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
Start sdof_oscillator and sdof_diagnostics, and optionally record them.

    ros2 launch sdof_ros sdof.launch.py [namespace:=robot] [params_file:=my.yaml]
        [use_sim_time:=true] [record:=true] [bag:=my_bag]
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from sdof_ros.interface.bag_record import recorder
from sdof_ros.interface.bag_record import recording_arguments
from sdof_ros.interface.names import DIAGNOSTICS_NODE
from sdof_ros.interface.names import OSCILLATOR_NODE


def generate_launch_description():
    """Return both nodes in one namespace, with their parameters file and the recorder."""
    default_params = os.path.join(get_package_share_directory('sdof_ros'), 'config',
                                  'default.yaml')
    namespace = LaunchConfiguration('namespace')
    parameters = [LaunchConfiguration('params_file'),
                  {'use_sim_time': LaunchConfiguration('use_sim_time')}]
    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of both nodes and their sdof/ topics'),
        DeclareLaunchArgument('params_file', default_value=default_params,
                              description='parameters file of both nodes (node keys /**/name '
                                          'match in any namespace)'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              choices=['true', 'false'],
                              description='follow /clock (publish_clock:=true, Gazebo, or '
                                          'ros2 bag play --clock)'),
        *recording_arguments(),
        Node(package='sdof_ros', executable='oscillator', name=OSCILLATOR_NODE,
             namespace=namespace, parameters=parameters, output='screen', emulate_tty=True),
        Node(package='sdof_ros', executable='diagnostics', name=DIAGNOSTICS_NODE,
             namespace=namespace, parameters=parameters, output='screen', emulate_tty=True),
        recorder(),
    ])
