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

"""The patched serialized state is byte for byte what rclpy serializes from a message."""

import math

import pytest
import rclpy
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from sdof_ros.nodes.state_message import StateSerializer
from sensor_msgs.msg import JointState


@pytest.fixture(scope='module', autouse=True)
def rclpy_context():
    rclpy.init()
    yield
    rclpy.try_shutdown()


@pytest.mark.parametrize('joint_name', ['sdof', 'a', 'shaft_2_angle', 'Gelenk ü', '関節'])
@pytest.mark.parametrize('stamp, state', [
    ((0, 0), (0.0, 0.0, 0.0)),
    ((1_797_213_496, 278_521_819), (-0.0005898161661851399, 0.012442853185083924, 2.0)),
    ((2 ** 31 - 1, 999_999_999), (1e308, -5e-324, math.inf)),
])
def test_same_bytes_as_the_message(joint_name, stamp, state):
    serializer = StateSerializer(joint_name)
    message = JointState(name=[joint_name], position=[state[0]], velocity=[state[1]],
                         effort=[state[2]])
    message.header.stamp.sec, message.header.stamp.nanosec = stamp
    assert serializer.serialize(*stamp, *state) == serialize_message(message)
    back = deserialize_message(serializer.serialize(*stamp, *state), JointState)
    assert back.name == [joint_name] and list(back.position) == [state[0]]


def test_each_call_patches_only_its_own_values():
    serializer = StateSerializer('sdof')
    first = serializer.serialize(1, 2, 0.1, 0.2, 0.3)
    serializer.serialize(5, 6, 0.5, 0.6, 0.7)
    back = deserialize_message(first, JointState)
    assert (back.header.stamp.sec, list(back.velocity)) == (1, [0.2])
