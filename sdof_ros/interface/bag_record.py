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
`ros2 bag record` of the package's topics, for the launch files' record:=true.

The command line is plain Python; launch is imported only by the functions that build launch
actions, so the rest imports without a ROS installation.
"""

from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import GLOBAL_TOPICS
from sdof_ros.interface.names import NAMESPACED_TOPICS

__all__ = ['record_command', 'recorder', 'recording_arguments', 'topics']


def topics(namespaces=('',)):
    """
    Return the absolute topic names of oscillators in the given namespaces.

    Parameters
    ----------
    namespaces : sequence of str
        The oscillators' namespaces; '' is the root.

    Returns
    -------
    list of str
        Each namespace's sdof/ topics, then /diagnostics and /clock, once.

    Examples
    --------
    >>> topics(['a'])  # doctest: +NORMALIZE_WHITESPACE
    ['/a/sdof/state', '/a/sdof/force', '/a/sdof/impulse', '/a/sdof/regime',
     '/diagnostics', '/clock']

    """
    # The diagnostics aggregate on one absolute topic; /clock is there only with
    # publish_clock, and ros2 bag record picks it up when it appears.
    names = [absolute(topic, namespace) for namespace in namespaces
             for topic in NAMESPACED_TOPICS]
    return names + list(GLOBAL_TOPICS)


def record_command(namespaces=('',), output=''):
    """
    Return the argv of ros2 bag record for oscillators in the given namespaces.

    Parameters
    ----------
    namespaces : sequence of str
        The oscillators' namespaces; '' is the root.
    output : str
        The bag to write; '' lets ros2 bag record choose a name.

    Returns
    -------
    list of str
        ros2 bag record, the topics, then --output if one is given.

    """
    command = ['ros2', 'bag', 'record', *topics(namespaces)]
    return command + (['--output', output] if output else [])


def recording_arguments():
    """
    Return the record and bag launch arguments; imports launch.

    Returns
    -------
    list of launch.actions.DeclareLaunchArgument
        record (true or false, default false) and bag (the output, default: ros2 bag
        record's own name).

    """
    from launch.actions import DeclareLaunchArgument
    return [
        DeclareLaunchArgument('record', default_value='false', choices=['true', 'false'],
                              description='also run ros2 bag record of the package topics'),
        DeclareLaunchArgument('bag', default_value='',
                              description='output of ros2 bag record (default: its own name)'),
    ]


def recorder(namespaces=None):
    """
    Return the action that runs ros2 bag record when record:=true; imports launch.

    Parameters
    ----------
    namespaces : sequence of str or None
        The oscillators' namespaces; None takes the one namespace of the namespace launch
        argument.

    Returns
    -------
    launch.actions.OpaqueFunction
        Runs ros2 bag record of those namespaces' topics into the bag launch argument,
        conditioned on the record launch argument.

    """
    from launch.actions import ExecuteProcess
    from launch.actions import OpaqueFunction
    from launch.conditions import IfCondition
    from launch.substitutions import LaunchConfiguration

    def start(context):
        chosen = (namespaces if namespaces is not None
                  else [LaunchConfiguration('namespace').perform(context)])
        output = LaunchConfiguration('bag').perform(context)
        return [ExecuteProcess(cmd=record_command(chosen, output), output='screen')]

    return OpaqueFunction(function=start, condition=IfCondition(LaunchConfiguration('record')))
