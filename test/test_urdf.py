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

"""The robot description: parsed by a URDF parser, its TF where the markers draw the parts."""

import ast
import importlib.util
import math
from pathlib import Path
from xml.etree import ElementTree

from ament_index_python.packages import get_package_share_directory
import numpy as np
import pytest
from sdof_ros.display.robot import display_settings
from sdof_ros.display.robot import main
from sdof_ros.display.robot import robot_description
from sdof_ros.display.robot import URDF_FILES
from sdof_ros.display.scene import angular_scene
from sdof_ros.display.scene import linear_scene
from sdof_ros.physics.characteristics import UNDERDAMPED
import yaml
import yourdfpy

ROOT = Path(__file__).resolve().parents[1]


def parse(text, tmp_path):
    path = tmp_path / 'robot.urdf'
    path.write_text(text, encoding='utf-8')
    # Well-formed XML first: yourdfpy would only warn and parse again leniently.
    ElementTree.fromstring(text)
    robot = yourdfpy.URDF.load(str(path), load_meshes=False, build_collision_scene_graph=False)
    assert robot.validate(), robot.errors
    return robot


def translation(robot, q, link, joint='sdof', base='sdof_base'):
    robot.update_cfg({joint: q})
    return robot.get_transform(link, base)[:3, 3]


def test_the_shipped_files_are_the_generated_ones():
    assert main(['--check', str(ROOT / 'urdf')]) == 0


@pytest.mark.parametrize('coordinate', sorted(URDF_FILES))
def test_the_shipped_files_are_installed_in_the_share_directory(coordinate):
    share = Path(get_package_share_directory('sdof_ros'))
    name = URDF_FILES[coordinate]
    assert (share / 'urdf' / name).read_text() == (ROOT / 'urdf' / name).read_text(), (
        'installed copy is stale: make setup')
    assert (share / 'rviz' / 'sdof.rviz').is_file()


def test_a_linear_model_is_a_prismatic_joint_along_x(tmp_path):
    robot = parse((ROOT / 'urdf' / 'sdof.urdf').read_text(), tmp_path)
    assert robot.robot.name == 'sdof' and robot.base_link == 'sdof_base'
    assert list(robot.joint_map) == ['sdof']
    joint = robot.joint_map['sdof']
    assert joint.type == 'prismatic'
    assert (joint.parent, joint.child) == ('sdof_base', 'sdof_mass')
    assert np.array_equal(joint.axis, [1.0, 0.0, 0.0])
    # TF puts the mass's frame at the centre of the mass's marker, for any q.
    for q in (-0.2, 0.0, 0.35):
        mass = {shape.namespace: shape for shape in linear_scene(q, 0.0, 0.01, UNDERDAMPED)}
        assert np.allclose(translation(robot, q, 'sdof_mass'), mass['mass'].position,
                           rtol=0.0, atol=1e-12)


def test_an_angular_model_is_a_revolute_joint_whose_arm_ends_at_the_ball(tmp_path):
    robot = parse((ROOT / 'urdf' / 'sdof_angular.urdf').read_text(), tmp_path)
    joint = robot.joint_map['sdof']
    assert joint.type == 'revolute'
    assert (joint.parent, joint.child) == ('sdof_base', 'sdof_arm')
    assert np.array_equal(joint.axis, [0.0, -1.0, 0.0])
    assert robot.joint_map['sdof_arm_end_fixed'].type == 'fixed'
    for q in (-1.0, 0.0, 0.4, math.pi / 2):
        shapes = angular_scene(q, 0.0, 0.01, UNDERDAMPED)
        ball = next(shape for shape in shapes if (shape.namespace, shape.identifier) == ('arm', 1))
        assert np.allclose(translation(robot, q, 'sdof_arm_end'), ball.position,
                           rtol=0.0, atol=1e-12)


def test_joint_and_base_link_follow_the_parameters(tmp_path):
    # XML-special characters in a name are escaped, not broken.
    robot = parse(robot_description('a"b&c<d>', 'angular', 'world'), tmp_path)
    assert robot.base_link == 'world'
    joint = robot.joint_map['a"b&c<d>']
    assert (joint.type, joint.parent, joint.child) == ('revolute', 'world', 'a"b&c<d>_arm')
    with pytest.raises(ValueError, match='coordinate'):
        robot_description(coordinate='planar')


def test_the_launch_file_parses_and_builds_where_launch_is_installed(tmp_path):
    path = ROOT / 'launch' / 'sdof.launch.py'
    tree = ast.parse(path.read_text(), str(path))
    arguments = {node.args[0].value for node in ast.walk(tree)
                 if isinstance(node, ast.Call) and getattr(node.func, 'id', '')
                 == 'DeclareLaunchArgument'}
    assert 'rviz' in arguments
    # The shipped RViz config is YAML, showing the markers in the default frame.
    config = yaml.safe_load((ROOT / 'rviz' / 'sdof.rviz').read_text())
    manager = config['Visualization Manager']
    assert manager['Global Options']['Fixed Frame'] == display_settings()['base_link']
    topics = {display['Class']: display.get('Topic', {}).get('Value')
              for display in manager['Displays']}
    assert topics['rviz_default_plugins/MarkerArray'] == '/sdof/markers'
    assert 'rviz_default_plugins/TF' in topics
    if importlib.util.find_spec('launch') is None or importlib.util.find_spec(
            'launch_ros') is None:
        pytest.skip('launch and launch_ros are not installed (they are in a Jazzy workspace)')
    spec = importlib.util.spec_from_file_location('sdof_launch', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.generate_launch_description().entities
