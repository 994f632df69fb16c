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

"""One joint read from a JointState's CDR bytes, against what rclpy serializes."""

import pytest
import rclpy
from rclpy.serialization import serialize_message
from sdof_ros.interface.joint_state_cdr import joint_sample
from sensor_msgs.msg import JointState


@pytest.fixture(scope='module', autouse=True)
def rclpy_context():
    rclpy.init()
    yield
    rclpy.try_shutdown()


@pytest.mark.parametrize('frame_id', ['', 'a', 'base_link', 'xyz'])
@pytest.mark.parametrize('names', [['sdof'], ['j'], ['first joint', 'second']])
@pytest.mark.parametrize('with_velocity', [True, False])
def test_the_first_joint_is_what_rclpy_serialized(frame_id, names, with_velocity):
    message = JointState(name=names, position=[0.25] * len(names),
                         velocity=[-1.5] * len(names) if with_velocity else [],
                         effort=[3.0] * len(names))
    message.header.frame_id = frame_id
    message.header.stamp.sec, message.header.stamp.nanosec = 1_700_000_000, 123_456_789
    stamp, position, velocity, effort = joint_sample(serialize_message(message))
    assert stamp == 1_700_000_000_123_456_789
    assert (position, velocity, effort) == (0.25, -1.5 if with_velocity else 0.0, 3.0)


def test_a_message_without_position_is_none():
    assert joint_sample(serialize_message(JointState(name=['sdof']))) is None


def test_a_joint_is_found_by_name_and_a_missing_one_is_none():
    message = JointState(name=['shoulder', 'elbow_joint'], position=[0.5, -0.25],
                         velocity=[1.0, 2.0], effort=[3.0, 4.0])
    data = serialize_message(message)
    assert joint_sample(data, b'elbow_joint')[1:] == (-0.25, 2.0, 4.0)
    assert joint_sample(data, b'shoulder')[1:] == (0.5, 1.0, 3.0)
    assert joint_sample(data, b'wrist') is None
