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

"""Start sdof_oscillator and sdof_diagnostics with config/default.yaml."""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch_ros.actions import Node


def generate_launch_description():
    """Return both nodes with the package's default parameters."""
    params = os.path.join(get_package_share_directory('sdof_ros'), 'config', 'default.yaml')
    return LaunchDescription([
        Node(package='sdof_ros', executable='oscillator', name='sdof_oscillator',
             parameters=[params], output='screen', emulate_tty=True),
        Node(package='sdof_ros', executable='diagnostics', name='sdof_diagnostics',
             parameters=[params], output='screen', emulate_tty=True),
    ])
