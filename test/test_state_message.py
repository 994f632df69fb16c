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
import struct

import pytest
import rclpy
from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from sdof_ros.nodes.state_message import StateSerializer
from sensor_msgs.msg import JointState


def without_padding(data):
    """
    Return CDR bytes of a one-joint JointState with the alignment padding zeroed.

    The middleware leaves padding bytes as it finds them in memory, so two serializations of
    one message may differ there; no reader looks at them.
    """
    data = bytearray(data)
    order = '<' if data[1] & 1 else '>'

    def pad_to(offset, alignment):
        # CDR aligns relative to the end of the 4-byte encapsulation header.
        aligned = 4 + (offset - 4 + alignment - 1) // alignment * alignment
        data[offset:aligned] = bytes(aligned - offset)
        return aligned

    def count_at(offset):
        return struct.unpack_from(order + 'I', data, offset)[0]

    offset = 12 + 4 + count_at(12)          # stamp, then frame_id (length, text, NUL)
    offset = pad_to(offset, 4)
    names = count_at(offset)
    offset += 4
    for _ in range(names):
        offset = pad_to(offset, 4)
        offset += 4 + count_at(offset)
    for _ in range(3):                      # position, velocity, effort
        offset = pad_to(offset, 4)
        count = count_at(offset)
        offset += 4
        if count:
            offset = pad_to(offset, 8) + 8 * count
    assert offset == len(data), (offset, len(data))
    return bytes(data)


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
    assert without_padding(serializer.serialize(*stamp, *state)) == without_padding(
        serialize_message(message))
    back = deserialize_message(serializer.serialize(*stamp, *state), JointState)
    assert back.name == [joint_name] and list(back.position) == [state[0]]


def test_each_call_patches_only_its_own_values():
    serializer = StateSerializer('sdof')
    first = serializer.serialize(1, 2, 0.1, 0.2, 0.3)
    serializer.serialize(5, 6, 0.5, 0.6, 0.7)
    back = deserialize_message(first, JointState)
    assert (back.header.stamp.sec, list(back.velocity)) == (1, [0.2])
