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
Node, topic and service names: the one place each is spelt.

Relative names resolve in the node's namespace (and follow remapping); the absolute ones are
shared by every namespace, as ROS tools expect them.
"""

__all__ = [
    'absolute', 'CLOCK_TOPIC', 'DIAGNOSTICS_NODE', 'DIAGNOSTICS_TOPIC', 'FORCE_TOPIC',
    'GLOBAL_TOPICS', 'IMPULSE_TOPIC', 'MARKERS_TOPIC', 'MODEL_STATUS_PREFIX', 'namespace_of',
    'NAMESPACED_TOPICS', 'OSCILLATOR_NODE', 'PAUSE_SERVICE', 'READOUT_NODE', 'REGIME_TOPIC',
    'RESET_SERVICE', 'STATE_TOPIC', 'TIMING_STATUS_SUFFIX',
]

OSCILLATOR_NODE = 'sdof_oscillator'
DIAGNOSTICS_NODE = 'sdof_diagnostics'
READOUT_NODE = 'sdof_readout'

STATE_TOPIC = 'sdof/state'          # sensor_msgs/JointState, out
FORCE_TOPIC = 'sdof/force'          # std_msgs/Float64, in
IMPULSE_TOPIC = 'sdof/impulse'      # std_msgs/Float64, in
REGIME_TOPIC = 'sdof/regime'        # std_msgs/String, out, transient local
MARKERS_TOPIC = 'sdof/markers'      # visualization_msgs/MarkerArray, out, at display_rate
DIAGNOSTICS_TOPIC = '/diagnostics'  # diagnostic_msgs/DiagnosticArray, out
CLOCK_TOPIC = '/clock'              # rosgraph_msgs/Clock, out with publish_clock

# diagnostic_msgs/DiagnosticStatus names: 'sdof: <oscillator>' for the model, from the
# diagnostics node, and '<oscillator>: timing' from the oscillator itself.
MODEL_STATUS_PREFIX = 'sdof: '
TIMING_STATUS_SUFFIX = ': timing'

RESET_SERVICE = 'sdof/reset'        # std_srvs/Trigger
PAUSE_SERVICE = 'sdof/pause'        # std_srvs/SetBool

# The topics a bag of one oscillator holds, relative to its namespace and absolute.
NAMESPACED_TOPICS = (STATE_TOPIC, FORCE_TOPIC, IMPULSE_TOPIC, REGIME_TOPIC)
GLOBAL_TOPICS = (DIAGNOSTICS_TOPIC, CLOCK_TOPIC)


def absolute(name, namespace='/'):
    """
    Return a relative name resolved in a namespace (absolute names are returned unchanged).

    Parameters
    ----------
    name : str
        A topic, service or node name, such as ``sdof/state``.
    namespace : str
        The namespace, such as ``/robot`` (default: the root).

    Returns
    -------
    str
        The fully qualified name, such as ``/robot/sdof/state``.

    Examples
    --------
    >>> absolute(STATE_TOPIC)
    '/sdof/state'
    >>> absolute(STATE_TOPIC, 'robot')
    '/robot/sdof/state'

    """
    if name.startswith('/'):
        return name
    prefix = namespace.strip('/')
    return f'/{prefix}/{name}' if prefix else f'/{name}'


def namespace_of(node_name):
    """
    Return the namespace of a fully qualified node name.

    Parameters
    ----------
    node_name : str
        Such as ``/robot/sdof_oscillator``.

    Returns
    -------
    str
        Such as ``/robot``; ``/`` for a node in the root.

    Examples
    --------
    >>> namespace_of('/robot/sdof_oscillator'), namespace_of('/sdof_oscillator')
    ('/robot', '/')

    """
    return node_name.rsplit('/', 1)[0] or '/'
