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
One joint of a serialized sensor_msgs/JointState, read from its CDR bytes.

The diagnostics node and the viewer take state streams of up to 10 kHz through raw
subscriptions: building a Python message per sample would cost more than all they do with it.
"""

import struct

__all__ = ['joint_sample']

_STAMP_AND_LENGTH = {order: struct.Struct(order + 'iII') for order in '<>'}
_COUNT = {order: struct.Struct(order + 'I') for order in '<>'}
_DOUBLE = {order: struct.Struct(order + 'd') for order in '<>'}


def _aligned(offset, alignment):
    # CDR aligns relative to the end of the 4-byte encapsulation header.
    return 4 + (offset - 4 + alignment - 1) // alignment * alignment


def joint_sample(data, joint=b''):
    """
    Return (stamp in ns, position, velocity, effort) of one joint of a serialized JointState.

    Parameters
    ----------
    data : bytes
        The message as CDR (a raw subscription's).
    joint : bytes, optional
        The joint's name, UTF-8; empty (the default) for the first one.

    Returns
    -------
    tuple or None
        None when the message has no such joint or no position for it; a missing velocity
        or effort is 0.

    Raises
    ------
    struct.error, IndexError
        If the bytes are not a JointState this parser understands.

    """
    order = '<' if data[1] & 1 else '>'
    count_of = _COUNT[order].unpack_from
    seconds, nanoseconds, length = _STAMP_AND_LENGTH[order].unpack_from(data, 4)
    offset = _aligned(16 + length, 4)
    (names,) = count_of(data, offset)
    offset += 4
    index = None
    for i in range(names):
        offset = _aligned(offset, 4)
        (length,) = count_of(data, offset)
        if index is None and (not joint or data[offset + 4:offset + 3 + length] == joint):
            index = i
        offset += 4 + length
    if index is None:
        return None
    values = []
    for _ in range(3):   # position, velocity, effort
        offset = _aligned(offset, 4)
        (count,) = count_of(data, offset)
        offset += 4
        if count:   # an empty sequence has no padding to its elements
            offset = _aligned(offset, 8)
        values.append(_DOUBLE[order].unpack_from(data, offset + 8 * index)[0]
                      if index < count else None)
        offset += 8 * count
    position, velocity, effort = values
    if position is None:
        return None
    return (seconds * 1_000_000_000 + nanoseconds, position,
            0.0 if velocity is None else velocity, 0.0 if effort is None else effort)
