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
sdof/markers: the shapes of sdof_ros.display.scene as a visualization_msgs/MarkerArray.

The builder keeps one Marker per (namespace, id) and one MarkerArray, and writes into them only
what changed since the last state, so that the stepping thread spends little on each array.
"""

from geometry_msgs.msg import Point
from sdof_ros.display.scene import scene
from visualization_msgs.msg import Marker
from visualization_msgs.msg import MarkerArray

__all__ = ['MarkerBuilder']

_TYPES = {'cube': Marker.CUBE, 'cylinder': Marker.CYLINDER, 'sphere': Marker.SPHERE,
          'line_strip': Marker.LINE_STRIP, 'arrow': Marker.ARROW}


class MarkerBuilder:
    """
    The MarkerArray of one oscillator's states, its Marker objects reused from one to the next.

    Parameters
    ----------
    frame_id : str
        The header frame of every marker.

    """

    def __init__(self, frame_id):
        self.frame_id = frame_id
        self._array = MarkerArray()
        self._markers = {}  # (namespace, id) -> Marker
        self._shapes = {}  # (namespace, id) -> the Shape it shows now
        self._layout = ()

    def build(self, seconds, nanoseconds, coordinate, position, force, force_arrow_scale,
              regime):
        """
        Return the markers of one state, stamped as its sdof/state message.

        When the shapes are not those of the last array (the model's coordinate changed), this
        array first deletes the markers no longer shown.

        Parameters
        ----------
        seconds, nanoseconds : int
            The state's stamp.
        coordinate : str
            ``linear`` or ``angular``, the model's coordinate.
        position : float
            q, m or rad.
        force : float
            The external force (N) or torque (N*m) applied at that stamp.
        force_arrow_scale : float
            Length of its arrow per unit, m/N or m/(N*m).
        regime : str
            The damping regime, for the colour of the mass or the arm's end.

        Returns
        -------
        visualization_msgs.msg.MarkerArray
            The same object each call, refilled: publish it before the next call.

        """
        shapes = scene(coordinate, position, force, force_arrow_scale, regime)
        layout = tuple((shape.namespace, shape.identifier) for shape in shapes)
        deleted = []
        if layout != self._layout:
            deleted = [self._deleted(key) for key in self._layout if key not in layout]
            for key in self._layout:
                if key not in layout:
                    del self._markers[key], self._shapes[key]
            self._layout = layout
        markers = []
        for key, shape in zip(layout, shapes):
            marker = self._markers.get(key)
            if marker is None:
                marker = self._markers[key] = Marker(ns=key[0], id=key[1],
                                                     type=_TYPES[shape.kind], action=Marker.ADD)
                marker.pose.orientation.w = 1.0
            if self._shapes.get(key) != shape:
                _fill(marker, shape, self._shapes.get(key))
                self._shapes[key] = shape
            markers.append(marker)
        for marker in deleted + markers:
            header = marker.header
            header.frame_id = self.frame_id
            header.stamp.sec, header.stamp.nanosec = seconds, nanoseconds
        self._array.markers = deleted + markers
        return self._array

    def clear(self, seconds, nanoseconds):
        """
        Return an array that deletes every marker shown (for display_rate set to 0).

        Parameters
        ----------
        seconds, nanoseconds : int
            The stamp of the state at which they go.

        Returns
        -------
        visualization_msgs.msg.MarkerArray
            The DELETE markers; the next build starts afresh.

        """
        deleted = [self._deleted(key) for key in self._layout]
        for marker in deleted:
            marker.header.frame_id = self.frame_id
            marker.header.stamp.sec, marker.header.stamp.nanosec = seconds, nanoseconds
        self._markers.clear()
        self._shapes.clear()
        self._layout = ()
        return MarkerArray(markers=deleted)

    @staticmethod
    def _deleted(key):
        return Marker(ns=key[0], id=key[1], action=Marker.DELETE)


def _fill(marker, shape, previous):
    # Only the fields that differ from what the marker already shows: a coil's points are
    # most of the array, and the wall or the pivot never move.
    if previous is None or previous.position != shape.position:
        position = marker.pose.position
        position.x, position.y, position.z = shape.position
    if previous is None or previous.orientation != shape.orientation:
        orientation = marker.pose.orientation
        orientation.x, orientation.y, orientation.z, orientation.w = shape.orientation
    if previous is None or previous.scale != shape.scale:
        scale = marker.scale
        scale.x, scale.y, scale.z = shape.scale
    if previous is None or previous.colour != shape.colour:
        colour = marker.color
        colour.r, colour.g, colour.b, colour.a = shape.colour
    if previous is None or previous.points != shape.points:
        points = marker.points
        if len(points) != len(shape.points):
            marker.points = [Point(x=x, y=y, z=z) for x, y, z in shape.points]
        elif previous is not None and all(
                old[1:] == new[1:] for old, new in zip(previous.points, shape.points)):
            for point, (x, _, _) in zip(points, shape.points):
                point.x = x  # a coil stretches along x only
        else:
            for point, (x, y, z) in zip(points, shape.points):
                point.x, point.y, point.z = x, y, z
