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
The sdof/state message, serialized once and patched in place each step.

rclpy's publish() of a message object converts it field by field to C and lets the middleware
serialize it: about 15 us for a one-joint JointState here. A one-joint JointState has a fixed
layout once its joint name is fixed, so the node serializes it once with the middleware's own
serializer, finds where the stamp and the three numbers sit, and publishes the bytes with only
those patched (about 5 us). Subscribers receive the same message either way.
"""

import struct

from rclpy.serialization import deserialize_message
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

# Sentinels to find in the serialized message. Each holds bytes (0xC0, 0xC1, 0xF5-0xFF) that
# UTF-8 never uses, so no joint name can contain them; the lengths and padding are small.
_SECONDS, _NANOSECONDS = 0x01C0_C1F5, 0x02C0_C1F6
_NUMBERS = tuple(struct.unpack('<d', bytes((0xC0, 0xC1, marker, 0xF8, 0xF9, 0xFA, 0xFB, 0x01)))[0]
                 for marker in (0xFC, 0xFD, 0xFE))


def _offset(data, pattern):
    first = data.find(pattern)
    if first < 0 or data.find(pattern, first + 1) >= 0:
        raise ValueError('the serialized JointState does not have the expected layout')
    return first


class StateSerializer:
    """
    Serialized sensor_msgs/JointState of one joint, with stamp, position, velocity, effort.

    Parameters
    ----------
    joint_name : str
        JointState.name[0]; any UTF-8 text.

    Raises
    ------
    ValueError
        If the middleware's serialization does not place the fields where patching can find
        them (then publish the message object instead).

    """

    def __init__(self, joint_name):
        message = JointState(name=[joint_name], position=[_NUMBERS[0]],
                             velocity=[_NUMBERS[1]], effort=[_NUMBERS[2]])
        message.header.stamp.sec, message.header.stamp.nanosec = _SECONDS, _NANOSECONDS
        data = serialize_message(message)
        # CDR's encapsulation header says the byte order of everything after it.
        order = '<' if data[1] == 1 else '>'
        self._stamp = struct.Struct(order + 'iI')
        self._number = struct.Struct(order + 'd')
        self._stamp_offset = _offset(data, self._stamp.pack(_SECONDS, _NANOSECONDS))
        self._number_offsets = [_offset(data, self._number.pack(value)) for value in _NUMBERS]
        self._buffer = bytearray(data)
        self.joint_name = joint_name
        check = deserialize_message(self.serialize(12, 3, 1.5, -2.5, 0.25), JointState)
        if (check.name != [joint_name] or (check.header.stamp.sec, check.header.stamp.nanosec)
                != (12, 3) or [check.position[0], check.velocity[0], check.effort[0]]
                != [1.5, -2.5, 0.25]):
            raise ValueError('patching the serialized JointState does not round-trip')

    def serialize(self, seconds, nanoseconds, position, velocity, effort):
        """
        Return the serialized message with this stamp and state.

        Parameters
        ----------
        seconds, nanoseconds : int
            The header stamp.
        position, velocity, effort : float
            q (m or rad), dq/dt (m/s or rad/s) and the applied force (N or N*m).

        Returns
        -------
        bytes
            The CDR serialization, as Publisher.publish() takes it.

        """
        buffer = self._buffer
        self._stamp.pack_into(buffer, self._stamp_offset, seconds, nanoseconds)
        pack, (p, v, e) = self._number.pack_into, self._number_offsets
        pack(buffer, p, position)
        pack(buffer, v, velocity)
        pack(buffer, e, effort)
        return bytes(buffer)
