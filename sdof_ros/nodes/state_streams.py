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
JointState streams taken in batches by a timer, never by an executor.

One executor callback per message costs a wait-set rebuild each: at 1 kHz most of a core,
and at 10 kHz most messages lost. A subscription on a helper node that no executor spins is
never in a wait set; a timer of the owning node takes whatever arrived, as raw bytes parsed by
interface.joint_state_cdr, with no message object built.
"""

import struct

from rclpy.node import Node
from sdof_ros.interface.joint_state_cdr import joint_sample
from sensor_msgs.msg import JointState

__all__ = ['StateStreams']


def _ignore(message):
    """Never called: the subscriptions are drained by their owner's timer."""


class StateStreams:
    """
    Raw JointState subscriptions of a node, taken when it asks.

    Parameters
    ----------
    node : rclpy.node.Node
        The owner: topic names are resolved (and remapped) by its rules, and the helper node
        lives in its context and namespace.
    qos : rclpy.qos.QoSProfile
        The subscriptions' QoS; its depth bounds what one drain can find.

    """

    def __init__(self, node, qos):
        self._node = node
        self._qos = qos
        self._helper = None

    def subscribe(self, topic):
        """
        Subscribe a JointState topic without any executor; return the subscription.

        Parameters
        ----------
        topic : str
            The topic, relative names in the owner's namespace.

        Returns
        -------
        rclpy.subscription.Subscription
            Its topic_name is the resolved name; samples() takes its messages.

        """
        if self._helper is None:
            node = self._node
            # No global arguments of its own, so that a global __node:= does not rename it
            # onto the owner: the owner resolves the names.
            self._helper = Node(
                f'_{node.get_name()}_state', namespace=node.get_namespace(),
                context=node.context, use_global_arguments=False,
                start_parameter_services=False, enable_rosout=False)
        return self._helper.create_subscription(
            JointState, self._node.resolve_topic_name(topic), _ignore, self._qos, raw=True)

    @staticmethod
    def samples(subscription, joint=b''):
        """
        Yield (stamp in ns, position, velocity, effort) of each message waiting, in order.

        Parameters
        ----------
        subscription : rclpy.subscription.Subscription
            One that subscribe() made.
        joint : bytes, optional
            The joint's name, UTF-8; empty (the default) for the first one. Messages without
            it, and bytes that are not a JointState, are skipped.

        Yields
        ------
        tuple
            As interface.joint_state_cdr.joint_sample returns it.

        """
        handle = subscription.handle
        with handle:
            while True:
                taken = handle.take_message(JointState, True)
                if taken is None:
                    return
                try:
                    sample = joint_sample(taken[0], joint)
                except (struct.error, IndexError):
                    continue   # not a JointState this parser understands
                if sample is not None:
                    yield sample

    def destroy(self):
        """Destroy the helper node and its subscriptions (again: no-op)."""
        if self._helper is not None:
            self._helper.destroy_node()
            self._helper = None
