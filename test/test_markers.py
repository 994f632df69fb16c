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

"""sdof/markers: the scene's geometry against q and the force, and the live topic."""

import doctest
import math

import pytest
from ros_harness import stamp_ns
from sdof_ros.display import scene as scene_module
from sdof_ros.display.robot import display_settings
from sdof_ros.display.scene import angular_scene
from sdof_ros.display.scene import ARM_LENGTH
from sdof_ros.display.scene import decimation
from sdof_ros.display.scene import linear_scene
from sdof_ros.display.scene import MASS_REST_X
from sdof_ros.display.scene import MASS_SIZE
from sdof_ros.display.scene import regime_colour
from sdof_ros.display.scene import REGIME_COLOURS
from sdof_ros.display.scene import scene
from sdof_ros.display.scene import SPRING_REST_LENGTH
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.physics.characteristics import OVERDAMPED
from sdof_ros.physics.characteristics import UNDERDAMPED
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker
from visualization_msgs.msg import MarkerArray

ROUNDING = 1e-12  # m: a sum or a product of a few doubles of order 1
RATE, DISPLAY_RATE = 200.0, 20.0  # Hz: every 10th state
SCALE = 0.05  # m/N


def shapes_by_key(shapes):
    return {(shape.namespace, shape.identifier): shape for shape in shapes}


def rotate(quaternion, vector):
    """Return a vector turned by a unit quaternion (x, y, z, w)."""
    x, y, z, w = quaternion
    u = (x, y, z)
    dot_uv = sum(a * b for a, b in zip(u, vector))
    dot_uu = sum(a * a for a in u)
    cross = (y * vector[2] - z * vector[1], z * vector[0] - x * vector[2],
             x * vector[1] - y * vector[0])
    return tuple(2.0 * dot_uv * a + (w * w - dot_uu) * b + 2.0 * w * c
                 for a, b, c in zip(u, vector, cross))


@pytest.mark.parametrize('q', [-0.3, -0.05, 0.0, 0.02, 0.25, 1.5])
def test_the_spring_mass_and_damper_follow_q(q):
    shapes = shapes_by_key(linear_scene(q, 0.0, SCALE, UNDERDAMPED))
    coil = shapes['spring', 0].points
    assert coil[0][0] == 0.0  # hooked on the wall's face
    assert abs((coil[-1][0] - coil[0][0]) - (SPRING_REST_LENGTH + q)) <= ROUNDING
    mass = shapes['mass', 0]
    assert abs(mass.position[0] - (MASS_REST_X + q)) <= ROUNDING
    assert mass.position[1:] == (0.0, 0.0) and mass.scale == (MASS_SIZE,) * 3
    # The spring ends on the mass's face, and so does the damper's rod.
    assert abs(coil[-1][0] - (mass.position[0] - MASS_SIZE / 2)) <= ROUNDING
    rod = shapes['damper', 1]
    assert abs(rod.position[0] + rod.scale[2] / 2 - coil[-1][0]) <= ROUNDING
    # The wall and the damper's housing stay where they are.
    still = shapes_by_key(linear_scene(0.0, 0.0, SCALE, UNDERDAMPED))
    assert shapes['wall', 0] == still['wall', 0]
    assert shapes['damper', 0] == still['damper', 0]


@pytest.mark.parametrize('force, scale', [(0.0, 0.01), (2.0, 0.05), (-7.5, 0.01), (1e3, 1e-4)])
def test_the_arrow_is_the_force_times_the_scale(force, scale):
    q = 0.1
    start, end = shapes_by_key(linear_scene(q, force, scale, UNDERDAMPED))['force', 0].points
    assert abs(start[0] - (MASS_REST_X + q)) <= ROUNDING
    assert abs((end[0] - start[0]) - force * scale) <= ROUNDING
    assert end[1:] == start[1:] and start[2] > MASS_SIZE / 2  # above the cube


@pytest.mark.parametrize('q', [-2.0, -0.4, 0.0, 0.3, math.pi / 2, 3.0])
def test_an_angular_model_is_an_arm_turned_by_q(q):
    torque, scale = 3.0, 0.02
    shapes = shapes_by_key(angular_scene(q, torque, scale, UNDERDAMPED))
    assert ('mass', 0) not in shapes and ('spring', 0) not in shapes
    end = (ARM_LENGTH * math.sin(q), 0.0, -ARM_LENGTH * math.cos(q))
    bob = shapes['arm', 1]
    assert all(abs(a - b) <= ROUNDING for a, b in zip(bob.position, end))
    arm = shapes['arm', 0]
    assert all(abs(2.0 * a - b) <= ROUNDING for a, b in zip(arm.position, end))
    # The cylinder's own axis z lies along the arm.
    axis = rotate(arm.orientation, (0.0, 0.0, 1.0))
    cross = (axis[1] * end[2] - axis[2] * end[1], axis[2] * end[0] - axis[0] * end[2],
             axis[0] * end[1] - axis[1] * end[0])
    assert max(map(abs, cross)) <= 1e-12 and arm.scale[2] == ARM_LENGTH
    start, tip = shapes['force', 0].points
    assert start == bob.position
    arrow = tuple(b - a for a, b in zip(start, tip))
    tangent = (math.cos(q), 0.0, math.sin(q))
    assert all(abs(a - torque * scale * t) <= ROUNDING for a, t in zip(arrow, tangent))


def test_the_namespaces_and_ids_do_not_change_with_the_state():
    for coordinate in ('linear', 'angular'):
        keys = {tuple(shapes_by_key(scene(coordinate, q, f, SCALE, regime)))
                for q, f, regime in ((0.0, 0.0, UNDERDAMPED), (0.3, -2.0, OVERDAMPED))}
        assert len(keys) == 1, keys
    with pytest.raises(ValueError, match='coordinate'):
        scene('spherical', 0.0, 0.0, SCALE, UNDERDAMPED)


def test_the_colour_follows_the_regime():
    assert len(set(REGIME_COLOURS.values())) == len(REGIME_COLOURS)
    for coordinate, key in (('linear', ('mass', 0)), ('angular', ('arm', 1))):
        for regime in (UNDERDAMPED, OVERDAMPED):
            shape = shapes_by_key(scene(coordinate, 0.1, 0.0, SCALE, regime))[key]
            assert shape.colour == regime_colour(regime)
    assert regime_colour(UNDERDAMPED) != regime_colour(OVERDAMPED)


def test_the_markers_are_never_faster_than_the_steps():
    assert decimation(1000.0, 30.0) == 33
    assert decimation(100.0, 30.0) == 3
    assert decimation(200.0, 20.0) == 10
    assert decimation(20.0, 30.0) == 1  # every state, not more
    assert decimation(1000.0, 0.0) == 0  # off
    specs = {spec.name: spec for spec in OSCILLATOR_PARAMETERS}
    assert specs['display_rate'].check(-1.0) is not None
    assert specs['frame_id'].check('/world') is not None
    assert specs['frame_id'].check('') is not None
    assert specs['force_arrow_scale'].check(-0.1) is not None


def test_the_scene_docstring_examples():
    # test_readme_examples runs the other ROS-free packages' examples; display's run here.
    results = doctest.testmod(scene_module)
    assert results.attempted >= 1 and results.failed == 0


def test_the_builder_reuses_its_markers_and_deletes_what_a_new_model_drops():
    from sdof_ros.nodes.markers import MarkerBuilder
    builder = MarkerBuilder('sdof_base')
    first = list(builder.build(1, 2, 'linear', 0.0, 1.0, SCALE, UNDERDAMPED).markers)
    second = builder.build(1, 3, 'linear', 0.2, 1.0, SCALE, UNDERDAMPED).markers
    assert [id(marker) for marker in second] == [id(marker) for marker in first]
    assert all(marker.action == Marker.ADD and marker.header.stamp.nanosec == 3
               and marker.header.frame_id == 'sdof_base' for marker in second)
    mass = next(marker for marker in second if marker.ns == 'mass')
    assert abs(mass.pose.position.x - (MASS_REST_X + 0.2)) <= ROUNDING
    angular = builder.build(2, 0, 'angular', 0.1, 1.0, SCALE, UNDERDAMPED).markers
    deleted = {(m.ns, m.id) for m in angular if m.action == Marker.DELETE}
    assert deleted == {(m.ns, m.id) for m in first} - {(m.ns, m.id) for m in angular
                                                       if m.action == Marker.ADD}
    assert ('mass', 0) in deleted and ('force', 0) not in deleted
    again = builder.build(2, 1, 'angular', 0.1, 1.0, SCALE, UNDERDAMPED).markers
    assert all(marker.action == Marker.ADD for marker in again)
    cleared = builder.clear(3, 0).markers
    assert {(m.ns, m.id) for m in cleared} == {(m.ns, m.id) for m in again}
    assert all(m.action == Marker.DELETE for m in cleared)


def test_the_launch_file_reads_joint_frame_and_coordinate_from_the_parameters(tmp_path):
    assert display_settings(None) == {'joint_name': 'sdof', 'coordinate': 'linear',
                                      'base_link': 'sdof_base'}
    assert display_settings('config/default.yaml')['coordinate'] == 'linear'
    params = tmp_path / 'pendulum.yaml'
    params.write_text('/**/sdof_oscillator:\n  ros__parameters:\n    joint_name: swing\n'
                      '    model_file: compound_pendulum.yaml\n    frame_id: world\n'
                      'other_node:\n  ros__parameters:\n    joint_name: not_this\n')
    assert display_settings(params) == {'joint_name': 'swing', 'coordinate': 'angular',
                                        'base_link': 'world'}


class Messages:
    """Every message of one of the oscillator's topics, as it arrives."""

    def __init__(self, probe, message_type, topic):
        self.messages = []
        probe.node.create_subscription(message_type, f'/sdof/{topic}', self.messages.append,
                                       1000)


def marker_stamp(array):
    stamps = {stamp_ns(marker) for marker in array.markers}
    assert len(stamps) == 1, stamps
    return stamps.pop()


def by_key(array):
    return {(marker.ns, marker.id): marker for marker in array.markers
            if marker.action == Marker.ADD}


def wait_for_arrays(probe, process, markers, since, predicate, count):
    """Spin until `count` arrays from index `since` on satisfy predicate; return them."""
    def matching():
        return [array for array in markers.messages[since:] if predicate(array)]

    assert probe.spin_until(lambda: len(matching()) >= count, 20.0), process.stderr
    return matching()


def test_live_markers_follow_the_states_at_display_rate(launch, probe):
    force = 2.0
    process = launch('oscillator', ros_arguments=[
        arg for parameter in (
            f'rate:={RATE}', f'display_rate:={DISPLAY_RATE}', f'force_arrow_scale:={SCALE}',
            'mass:=1.0', 'stiffness:=100.0', 'damping:=1.0', 'initial_position:=0.1',
            'excitation.type:=constant', f'excitation.amplitude:={force}')
        for arg in ('-p', parameter)])
    # Deep queues: on a busy machine the probe may not spin for a while.
    states, markers = Messages(probe, JointState, 'state'), Messages(probe, MarkerArray, 'markers')
    assert probe.spin_until(lambda: len(markers.messages) >= 12, 30.0), process.stderr
    # A few more states, so that the states of the arrays so far have surely arrived too.
    seen = len(states.messages)
    assert probe.spin_until(lambda: len(states.messages) >= seen + 5, 10.0), process.stderr
    by_stamp = {stamp_ns(state): state for state in states.messages}
    linear = list(markers.messages)
    # The arrays of states published before this probe's state subscription matched are left.
    shown = [array for array in linear if marker_stamp(array) in by_stamp]
    assert len(shown) >= len(linear) // 2, (len(shown), len(linear))
    keys = {tuple(by_key(array)) for array in linear}
    assert keys == {(('wall', 0), ('spring', 0), ('damper', 0), ('damper', 1), ('mass', 0),
                     ('force', 0))}, keys
    for array in shown:
        state = by_stamp[marker_stamp(array)]  # the state it shows, by its stamp
        q = state.position[0]
        shapes = by_key(array)
        assert shapes['mass', 0].header.frame_id == 'sdof_base'
        assert abs(shapes['mass', 0].pose.position.x - (MASS_REST_X + q)) <= ROUNDING
        coil = shapes['spring', 0].points
        assert abs(coil[-1].x - coil[0].x - (SPRING_REST_LENGTH + q)) <= ROUNDING
        start, end = shapes['force', 0].points
        assert abs(state.effort[0] - force) <= 1e-9 * force
        assert abs(end.x - start.x - state.effort[0] * SCALE) <= ROUNDING
    # Every Nth state (N = rate / display_rate), counted in simulation time: the stamps.
    stamps = [marker_stamp(array) for array in linear]
    period_ns = round(1e9 / RATE) * decimation(RATE, DISPLAY_RATE)
    gaps = [b - a for a, b in zip(stamps, stamps[1:])]
    assert gaps and all(gap > 0 and gap % period_ns == 0 for gap in gaps), gaps
    rate = (len(stamps) - 1) / ((stamps[-1] - stamps[0]) * 1e-9)
    assert 0.5 * DISPLAY_RATE <= rate <= 1.2 * DISPLAY_RATE, rate

    # An angular model: the first of its arrays deletes the linear parts, the rest is the arm.
    since = len(markers.messages)
    results = probe.set_parameters('/sdof_oscillator', {'model_file': 'compound_pendulum.yaml'})
    assert results[0].successful, results[0].reason
    angular = wait_for_arrays(probe, process, markers, since,
                              lambda a: ('arm', 1) in by_key(a), 3)
    first = angular[0].markers
    assert {(m.ns, m.id) for m in first if m.action == Marker.DELETE} == {
        ('wall', 0), ('spring', 0), ('damper', 0), ('damper', 1), ('mass', 0)}
    assert set(by_key(angular[-1])) == {('pivot', 0), ('arm', 0), ('arm', 1), ('force', 0)}
    seen = len(states.messages)
    assert probe.spin_until(lambda: len(states.messages) >= seen + 5, 10.0), process.stderr
    by_stamp = {stamp_ns(state): state for state in states.messages}
    shown = [array for array in angular if marker_stamp(array) in by_stamp]
    assert len(shown) >= len(angular) // 2, (len(shown), len(angular))
    for array in shown:
        q = by_stamp[marker_stamp(array)].position[0]
        bob = by_key(array)['arm', 1].pose.position
        assert abs(bob.x - ARM_LENGTH * math.sin(q)) <= ROUNDING
        assert abs(bob.z + ARM_LENGTH * math.cos(q)) <= ROUNDING

    # Off: one array deletes what is shown, then none comes while the states go on.
    assert probe.set_parameters('/sdof_oscillator', {'display_rate': -1.0})[0].successful is False
    since = len(markers.messages)
    assert probe.set_parameters('/sdof_oscillator', {'display_rate': 0.0})[0].successful
    cleared = wait_for_arrays(probe, process, markers, since,
                              lambda a: all(m.action == Marker.DELETE for m in a.markers), 1)
    assert {(m.ns, m.id) for m in cleared[0].markers} == set(by_key(angular[-1]))
    off = len(markers.messages)
    seen = len(states.messages)
    assert probe.spin_until(lambda: len(states.messages) >= seen + 2 * period_ns * RATE / 1e9,
                            10.0), process.stderr
    assert markers.messages[off:] == []
    assert process.interrupt() == 0, process.stderr
    assert 'Traceback' not in process.stderr, process.stderr
