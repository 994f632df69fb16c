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
        [use_sim_time:=true] [record:=true] [bag:=my_bag] [rviz:=true]

rviz:=true also starts robot_state_publisher, with the robot description (urdf/sdof.urdf, or
urdf/sdof_angular.urdf for an angular model) of the joint_name, frame_id and model_file that
params_file gives the oscillator, turning sdof/state into TF, and RViz with rviz/sdof.rviz:
the sdof/markers and the TF frames.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.actions import OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue
from sdof_ros.display.robot import BASE_LINK
from sdof_ros.display.robot import display_settings
from sdof_ros.display.robot import robot_description
from sdof_ros.interface.bag_record import recorder
from sdof_ros.interface.bag_record import recording_arguments
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_NODE
from sdof_ros.interface.names import MARKERS_TOPIC
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.names import STATE_TOPIC


def viewer(context):
    """Return robot_state_publisher and RViz with rviz:=true, nothing otherwise."""
    if context.perform_substitution(LaunchConfiguration('rviz')) != 'true':
        return []
    namespace = context.perform_substitution(LaunchConfiguration('namespace')).strip('/')
    use_sim_time = context.perform_substitution(LaunchConfiguration('use_sim_time')) == 'true'
    # The description follows the oscillator's own parameters: its joint name, its frame and
    # the coordinate of its model file.
    settings = display_settings(
        context.perform_substitution(LaunchConfiguration('params_file')))
    config = os.path.join(get_package_share_directory('sdof_ros'), 'rviz', 'sdof.rviz')
    # The config names the topic at the root; in a namespace it is remapped there.
    markers = absolute(MARKERS_TOPIC)
    remappings = [(markers, absolute(MARKERS_TOPIC, namespace))] if namespace else []
    # The config's fixed frame is the default frame_id; rviz2 -f sets another.
    fixed_frame = ['-f', settings['base_link']] if settings['base_link'] != BASE_LINK else []
    return [
        Node(package='robot_state_publisher', executable='robot_state_publisher',
             namespace=namespace, remappings=[('joint_states', STATE_TOPIC)],
             parameters=[{'robot_description': ParameterValue(robot_description(**settings),
                                                              value_type=str),
                          'use_sim_time': use_sim_time}],
             output='screen', emulate_tty=True),
        Node(package='rviz2', executable='rviz2', namespace=namespace,
             arguments=['-d', config, *fixed_frame], remappings=remappings,
             parameters=[{'use_sim_time': use_sim_time}], output='screen'),
    ]


def generate_launch_description():
    """Return both nodes in one namespace, their parameters file, the recorder and the viewer."""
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
        DeclareLaunchArgument('rviz', default_value='false', choices=['true', 'false'],
                              description='also start robot_state_publisher (sdof/state to TF) '
                                          'and RViz showing sdof/markers and the TF frames'),
        *recording_arguments(),
        Node(package='sdof_ros', executable='oscillator', name=OSCILLATOR_NODE,
             namespace=namespace, parameters=parameters, output='screen', emulate_tty=True),
        Node(package='sdof_ros', executable='diagnostics', name=DIAGNOSTICS_NODE,
             namespace=namespace, parameters=parameters, output='screen', emulate_tty=True),
        recorder(),
        OpaqueFunction(function=viewer),
    ])
