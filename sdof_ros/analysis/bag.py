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

"""A recorded oscillator read back from a rosbag2 (mcap or sqlite3), through rosbags."""

from dataclasses import dataclass
from dataclasses import field
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import STATE_TOPIC

__all__ = ['DIAGNOSTIC_ARRAY', 'JOINT_STATE', 'read_recording', 'Recording', 'RecordingError',
           'Status']

JOINT_STATE = 'sensor_msgs/msg/JointState'
DIAGNOSTIC_ARRAY = 'diagnostic_msgs/msg/DiagnosticArray'


class RecordingError(ValueError):
    """The bag cannot give the samples asked for; the message says why, in one line."""


@dataclass(frozen=True)
class Status:
    """
    One recorded diagnostic_msgs/DiagnosticStatus.

    Parameters
    ----------
    stamp_ns : int
        The array's header stamp in ns, or the bag's receive time if it is unstamped.
    name : str
        The status name; the diagnostics node's is 'sdof: <oscillator node>'.
    hardware_id : str
        The hardware id; the diagnostics node's is the oscillator node it follows.
    level : int
        OK 0, WARN 1, ERROR 2, STALE 3.
    values : dict of str to str
        The key-value pairs.

    """

    stamp_ns: int
    name: str
    hardware_id: str
    level: int
    values: Dict[str, str]


@dataclass
class Recording:
    """
    One joint of a JointState topic, and what the diagnostics said during the recording.

    Times are header stamps (the simulation clock) in integer ns; velocity and effort are None
    when the messages do not carry them. The samples are in stamp order.

    Parameters
    ----------
    path : str
        The bag.
    topic : str
        The sensor_msgs/JointState topic.
    joint : str
        The joint's name.
    stamps_ns : ndarray of int64
        Header stamps in ns; the recorder's receive times if the messages are unstamped.
    position : ndarray
        q at each stamp, in m (rad).
    velocity : ndarray or None
        dq/dt, in m/s (rad/s).
    effort : ndarray or None
        The force in N (N*m).
    statuses : list of Status
        Every DiagnosticStatus recorded on a diagnostic_msgs/DiagnosticArray topic.

    """

    path: str
    topic: str
    joint: str
    stamps_ns: np.ndarray
    position: np.ndarray
    velocity: Optional[np.ndarray]
    effort: Optional[np.ndarray]
    statuses: List[Status] = field(default_factory=list)

    @property
    def times(self):
        """Return the sample times in s from the first sample, as an ndarray."""
        return (self.stamps_ns - self.stamps_ns[0]) * 1e-9


def _typestore():
    from rosbags.typesys import get_typestore
    from rosbags.typesys import Stores
    return get_typestore(Stores.ROS2_JAZZY)


def _open(path):
    from rosbags.highlevel import AnyReader
    from rosbags.highlevel import AnyReaderError
    bag = Path(path)
    if not bag.exists():
        raise RecordingError(
            f'{path}: no such bag (give a rosbag2 directory, or its .mcap or .db3 file)')
    try:
        reader = AnyReader([bag], default_typestore=_typestore())
        reader.open()
    except (AnyReaderError, OSError, ValueError, KeyError) as error:
        raise RecordingError(f'{path}: not a readable rosbag2: {error}') from None
    return reader


def read_recording(path, topic=absolute(STATE_TOPIC), joint=None, progress=None):
    """
    Read one joint's samples, and the recorded diagnostics, from a bag.

    Parameters
    ----------
    path : str
        A rosbag2 directory, or one .mcap or .db3 file.
    topic : str
        The sensor_msgs/JointState topic.
    joint : str or None
        The joint name; None takes the first joint of the first message.
    progress : callable or None
        Called as progress(messages_read, messages_total) while reading.

    Returns
    -------
    Recording
        The joint's samples in stamp order, and the recorded statuses.

    Raises
    ------
    RecordingError
        Missing or unreadable bag, unknown topic, wrong message type, unknown joint, or no
        messages.

    """
    reader = _open(path)
    try:
        topics = {name: info.msgtype for name, info in reader.topics.items()}
        if topic not in topics:
            listing = ', '.join(f'{name} ({kind})' for name, kind in sorted(topics.items()))
            raise RecordingError(f'{path}: no topic {topic}; the bag has: {listing or "none"}')
        if topics[topic] != JOINT_STATE:
            raise RecordingError(
                f'{path}: {topic} carries {topics[topic]}, not {JOINT_STATE}')
        wanted = [c for c in reader.connections
                  if c.topic == topic or c.msgtype == DIAGNOSTIC_ARRAY]
        total = sum(c.msgcount for c in wanted)
        state = _StateColumns(path, topic, joint)
        statuses = []
        for count, (connection, log_time, raw) in enumerate(
                reader.messages(connections=wanted), start=1):
            message = reader.deserialize(raw, connection.msgtype)
            if connection.topic == topic:
                state.add(message, log_time)
            else:
                stamp = _stamp_ns(message.header) or log_time
                statuses += [
                    Status(stamp, s.name, s.hardware_id, int(s.level),
                           {kv.key: kv.value for kv in s.values})
                    for s in message.status]
            if progress is not None:
                progress(count, total)
    finally:
        reader.close()
    return state.recording(statuses)


def _stamp_ns(header):
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


class _StateColumns:
    """The chosen joint's columns, filled message by message."""

    def __init__(self, path, topic, joint):
        self._path, self._topic, self._joint = path, topic, joint
        self._stamps, self._log_times = [], []
        self._position, self._velocity, self._effort = [], [], []
        self._has_velocity = self._has_effort = True

    def add(self, message, log_time):
        if self._joint is None:
            if not message.name:
                raise RecordingError(f'{self._path}: {self._topic} has a message with no joints')
            self._joint = message.name[0]
        try:
            index = list(message.name).index(self._joint)
        except ValueError:
            raise RecordingError(
                f'{self._path}: no joint {self._joint!r} in {self._topic}; its joints: '
                f'{", ".join(message.name) or "none"}') from None
        self._stamps.append(_stamp_ns(message.header))
        self._log_times.append(log_time)
        self._position.append(message.position[index])
        self._has_velocity &= len(message.velocity) > index
        self._has_effort &= len(message.effort) > index
        if self._has_velocity:
            self._velocity.append(message.velocity[index])
        if self._has_effort:
            self._effort.append(message.effort[index])

    def recording(self, statuses):
        if not self._stamps:
            raise RecordingError(f'{self._path}: {self._topic} has no messages')
        stamps = np.array(self._stamps, dtype=np.int64)
        if not np.any(stamps):
            # Unstamped messages: the recorder's receive times are all there is.
            stamps = np.array(self._log_times, dtype=np.int64)
        order = np.argsort(stamps, kind='stable')
        return Recording(
            path=str(self._path), topic=self._topic, joint=self._joint,
            stamps_ns=stamps[order], position=np.array(self._position)[order],
            velocity=np.array(self._velocity)[order] if self._has_velocity else None,
            effort=np.array(self._effort)[order] if self._has_effort else None,
            statuses=statuses)
