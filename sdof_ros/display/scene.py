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
The picture of the oscillator at one state, as plain shapes (no rclpy).

The frame is the robot description's base link (urdf/sdof.urdf): x along the coordinate of a
linear model, z up. A linear model is a wall at x = 0, a spring (a coil) and a damper (a
housing on the wall and a rod on the mass) from the wall to the mass's face, and a cube whose
centre is at MASS_REST_X + q, the origin of the prismatic joint; the external force is an arrow
above the mass, force x force_arrow_scale long along x. An angular model is a pivot at the
origin and an arm ARM_LENGTH long hanging down at q = 0, turned by q about -y, so its end is at
ARM_LENGTH (sin q, 0, -cos q), as the revolute joint of urdf/sdof_angular.urdf turns; the
torque is an arrow at the end of the arm, along the direction of increasing q.

Each shape keeps its (namespace, id) from one state to the next, so a viewer updates it in
place; the mass (or the arm's end) has the colour of the damping regime.
"""

from dataclasses import dataclass
import math
from typing import Tuple

from sdof_ros.physics.characteristics import CRITICALLY_DAMPED
from sdof_ros.physics.characteristics import NEGATIVE_STIFFNESS
from sdof_ros.physics.characteristics import NEGATIVELY_DAMPED
from sdof_ros.physics.characteristics import NO_RESTORING_FORCE
from sdof_ros.physics.characteristics import OVERDAMPED
from sdof_ros.physics.characteristics import UNDAMPED
from sdof_ros.physics.characteristics import UNDERDAMPED

__all__ = [
    'ANGULAR', 'angular_scene', 'ARM_LENGTH', 'COIL_TURNS', 'decimation', 'LINEAR',
    'linear_scene', 'MASS_REST_X', 'MASS_SIZE', 'REGIME_COLOURS', 'regime_colour', 'scene',
    'Shape', 'SHAPE_KINDS', 'SPRING_REST_LENGTH',
]

LINEAR, ANGULAR = 'linear', 'angular'
SHAPE_KINDS = ('cube', 'cylinder', 'sphere', 'line_strip', 'arrow')

SPRING_REST_LENGTH = 0.4  # m, from the wall to the mass's face at q = 0
MASS_SIZE = 0.1  # m, the cube's edge
MASS_REST_X = SPRING_REST_LENGTH + MASS_SIZE / 2  # m, the prismatic joint's origin
ARM_LENGTH = 0.5  # m, from the pivot to the arm's end (the revolute joint's child)
COIL_TURNS = 8

_WALL = (0.02, 0.3, 0.3)  # m: thickness along x, width, height
_SPRING_Y = 0.025  # m, beside the axis, so spring and damper do not overlap
_COIL_RADIUS = 0.015
_COIL_POINTS_PER_TURN = 8
_LEAD = 0.1  # of the spring's length straight at each end, where it is hooked on
_DAMPER_Y = -0.025
_HOUSING = (0.6 * SPRING_REST_LENGTH, 0.03)  # m: length, diameter
_ROD = (0.6 * SPRING_REST_LENGTH, 0.008)
# Arrows: shaft diameter, head diameter, head length (m), as visualization_msgs reads them.
_ARROW = (0.012, 0.025, 0.03)
_ARROW_HEIGHT = MASS_SIZE  # m above the axis, clear of the cube
_PIVOT = (0.04, 0.06)  # m: diameter, length along the axis y
_ARM_DIAMETER = 0.015
_BOB_DIAMETER = 0.06

_IDENTITY = (0.0, 0.0, 0.0, 1.0)
# A cylinder's axis is its z; these turn it onto x and onto y.
_ALONG_X = (0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5))
_ALONG_Y = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))

_WALL_COLOUR = (0.35, 0.35, 0.38, 1.0)
_SPRING_COLOUR = (0.75, 0.75, 0.8, 1.0)
_DAMPER_COLOUR = (0.25, 0.25, 0.25, 1.0)
_ROD_COLOUR = (0.85, 0.85, 0.85, 1.0)
_ARROW_COLOUR = (0.9, 0.2, 0.8, 1.0)
REGIME_COLOURS = {
    UNDERDAMPED: (0.2, 0.75, 0.3, 1.0),
    CRITICALLY_DAMPED: (0.2, 0.45, 0.95, 1.0),
    OVERDAMPED: (0.15, 0.75, 0.8, 1.0),
    UNDAMPED: (0.95, 0.85, 0.2, 1.0),
    NEGATIVELY_DAMPED: (1.0, 0.5, 0.1, 1.0),
    NO_RESTORING_FORCE: (0.6, 0.6, 0.6, 1.0),
    NEGATIVE_STIFFNESS: (0.9, 0.1, 0.1, 1.0),
}
_UNKNOWN_REGIME_COLOUR = (1.0, 1.0, 1.0, 1.0)


@dataclass(frozen=True)
class Shape:
    """
    One part of the picture, in the frame of the base link, in SI units.

    Parameters
    ----------
    namespace, identifier : str, int
        Which part, the same at every state (the marker's ns and id).
    kind : str
        One of SHAPE_KINDS.
    position : tuple of float
        Centre (x, y, z) of a cube, cylinder or sphere, in m; (0, 0, 0) for points.
    orientation : tuple of float
        Quaternion (x, y, z, w); a cylinder's axis is its own z.
    scale : tuple of float
        Size along its own x, y, z (m); for a line strip x is the line's width; for an arrow
        the shaft diameter, head diameter and head length.
    colour : tuple of float
        Red, green, blue, alpha in [0, 1].
    points : tuple of tuple of float
        The (x, y, z) vertices of a line strip, or an arrow's start and end; empty otherwise.

    """

    namespace: str
    identifier: int
    kind: str
    position: Tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation: Tuple[float, float, float, float] = _IDENTITY
    scale: Tuple[float, float, float] = (1.0, 1.0, 1.0)
    colour: Tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    points: Tuple[Tuple[float, float, float], ...] = ()


def regime_colour(regime):
    """
    Return the colour of a damping regime.

    Parameters
    ----------
    regime : str
        A regime of sdof_ros.physics.characteristics (the value of sdof/regime).

    Returns
    -------
    tuple of float
        Red, green, blue, alpha; white for a name that is not a regime.

    """
    return REGIME_COLOURS.get(regime, _UNKNOWN_REGIME_COLOUR)


def decimation(rate, display_rate):
    """
    Return N: the markers show every Nth state.

    Parameters
    ----------
    rate : float
        The step (and state) rate, Hz.
    display_rate : float
        The marker rate asked for, Hz; 0 for none.

    Returns
    -------
    int
        round(rate / display_rate), at least 1, so the markers are never faster than the
        states (a display_rate above rate shows every state); 0 when display_rate is 0.

    Examples
    --------
    >>> decimation(1000.0, 30.0), decimation(100.0, 30.0), decimation(20.0, 30.0)
    (33, 3, 1)

    """
    if display_rate <= 0.0:
        return 0
    return max(1, round(rate / display_rate))


# The coil's shape along its axis: the fraction of the length each vertex is at, and its
# offsets across; only the length changes with q.
_COIL_TURN_POINTS = COIL_TURNS * _COIL_POINTS_PER_TURN
_COIL_PROFILE = tuple(
    [(0.0, 0.0, 0.0)]
    + [(_LEAD + (1.0 - 2.0 * _LEAD) * i / _COIL_TURN_POINTS,
        _COIL_RADIUS * math.sin(2.0 * math.pi * i / _COIL_POINTS_PER_TURN),
        _COIL_RADIUS * math.cos(2.0 * math.pi * i / _COIL_POINTS_PER_TURN))
       for i in range(_COIL_TURN_POINTS + 1)]
    + [(1.0, 0.0, 0.0)])


def _coil(start_x, length):
    return tuple((start_x + s * length, _SPRING_Y + dy, dz) for s, dy, dz in _COIL_PROFILE)


def linear_scene(position, force, force_arrow_scale, regime):
    """
    Return the shapes of a linear model at one state.

    Parameters
    ----------
    position : float
        q, m (positive to +x, away from the wall).
    force : float
        The external force now applied, N.
    force_arrow_scale : float
        Length of the force's arrow per newton, m/N.
    regime : str
        The damping regime, for the mass's colour.

    Returns
    -------
    tuple of Shape
        The wall, the spring (a coil from the wall to the mass's face, SPRING_REST_LENGTH + q
        long), the damper's housing and rod, the mass (a cube centred at MASS_REST_X + q) and
        the force (an arrow from above the mass's centre, force x force_arrow_scale along x).

    """
    face = SPRING_REST_LENGTH + position
    centre = MASS_REST_X + position
    housing_length, housing_diameter = _HOUSING
    rod_length, rod_diameter = _ROD
    arrow_start = (centre, 0.0, _ARROW_HEIGHT)
    return (
        Shape('wall', 0, 'cube', position=(-_WALL[0] / 2, 0.0, 0.0), scale=_WALL,
              colour=_WALL_COLOUR),
        Shape('spring', 0, 'line_strip', scale=(0.004, 0.0, 0.0), colour=_SPRING_COLOUR,
              points=_coil(0.0, face)),
        Shape('damper', 0, 'cylinder', position=(housing_length / 2, _DAMPER_Y, 0.0),
              orientation=_ALONG_X, scale=(housing_diameter, housing_diameter, housing_length),
              colour=_DAMPER_COLOUR),
        Shape('damper', 1, 'cylinder', position=(face - rod_length / 2, _DAMPER_Y, 0.0),
              orientation=_ALONG_X, scale=(rod_diameter, rod_diameter, rod_length),
              colour=_ROD_COLOUR),
        Shape('mass', 0, 'cube', position=(centre, 0.0, 0.0), scale=(MASS_SIZE,) * 3,
              colour=regime_colour(regime)),
        Shape('force', 0, 'arrow', scale=_ARROW, colour=_ARROW_COLOUR,
              points=(arrow_start, (centre + force * force_arrow_scale, 0.0, _ARROW_HEIGHT))),
    )


def angular_scene(position, torque, force_arrow_scale, regime):
    """
    Return the shapes of an angular model at one state.

    Parameters
    ----------
    position : float
        q, rad from hanging straight down, positive towards +x (about -y).
    torque : float
        The external torque now applied, N*m.
    force_arrow_scale : float
        Length of the torque's arrow per N*m, m/(N*m).
    regime : str
        The damping regime, for the colour of the arm's end.

    Returns
    -------
    tuple of Shape
        The pivot (a cylinder along y at the origin), the arm (a cylinder from the pivot to
        ARM_LENGTH (sin q, 0, -cos q)), a ball at its end and the torque (an arrow from the
        end, torque x force_arrow_scale along (cos q, 0, sin q), the direction of increasing
        q).

    """
    sine, cosine = math.sin(position), math.cos(position)
    end = (ARM_LENGTH * sine, 0.0, -ARM_LENGTH * cosine)
    # The arm's axis (its own z) turned by -q about y lies along -(sin q, 0, -cos q).
    half = 0.5 * position
    arm_orientation = (0.0, -math.sin(half), 0.0, math.cos(half))
    length = torque * force_arrow_scale
    pivot_diameter, pivot_length = _PIVOT
    return (
        Shape('pivot', 0, 'cylinder', orientation=_ALONG_Y,
              scale=(pivot_diameter, pivot_diameter, pivot_length), colour=_WALL_COLOUR),
        Shape('arm', 0, 'cylinder', position=(end[0] / 2, 0.0, end[2] / 2),
              orientation=arm_orientation, scale=(_ARM_DIAMETER, _ARM_DIAMETER, ARM_LENGTH),
              colour=_ROD_COLOUR),
        Shape('arm', 1, 'sphere', position=end, scale=(_BOB_DIAMETER,) * 3,
              colour=regime_colour(regime)),
        Shape('force', 0, 'arrow', scale=_ARROW, colour=_ARROW_COLOUR,
              points=(end, (end[0] + length * cosine, 0.0, end[2] + length * sine))),
    )


def scene(coordinate, position, force, force_arrow_scale, regime):
    """
    Return the shapes of a model at one state.

    Parameters
    ----------
    coordinate : str
        LINEAR or ANGULAR, as the model file's ``coordinate``.
    position : float
        q, m or rad.
    force : float
        The external force (N) or torque (N*m) now applied.
    force_arrow_scale : float
        Length of its arrow per unit, m/N or m/(N*m).
    regime : str
        The damping regime.

    Returns
    -------
    tuple of Shape
        As linear_scene or angular_scene.

    Raises
    ------
    ValueError
        For another coordinate.

    """
    if coordinate == LINEAR:
        return linear_scene(position, force, force_arrow_scale, regime)
    if coordinate == ANGULAR:
        return angular_scene(position, force, force_arrow_scale, regime)
    raise ValueError(f'coordinate must be {LINEAR!r} or {ANGULAR!r}, got {coordinate!r}')
