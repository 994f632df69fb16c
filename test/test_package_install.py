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

"""colcon builds the package where `ros2 run` and `ros2 launch` look, and it runs from there."""

import os
from pathlib import Path
import shutil
import subprocess
import sys

from ament_index_python.packages import get_package_prefix
from ament_index_python.packages import get_package_share_directory
from ament_index_python.packages import get_resource
import pytest
from sensor_msgs.msg import JointState

ROOT = Path(__file__).resolve().parents[1]
EXECUTABLES = ('oscillator', 'diagnostics', 'bringup')
LOCAL = ('.venv', '.git', 'build', 'install', 'log', '__pycache__', '*.egg-info',
         '.pytest_cache')


@pytest.fixture(scope='module')
def workspace(tmp_path_factory):
    workspace = tmp_path_factory.mktemp('ws')
    shutil.copytree(ROOT, workspace / 'src' / 'sdof_ros',
                    ignore=shutil.ignore_patterns(*LOCAL))
    colcon = Path(sys.executable).parent / 'colcon'
    result = subprocess.run(
        [str(colcon), 'build', '--packages-select', 'sdof_ros'], cwd=workspace,
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    return workspace / 'install' / 'sdof_ros'


@pytest.fixture
def workspace_environment(workspace, monkeypatch):
    """Set what `source install/setup.bash` sets, for this one package."""
    version = f'python{sys.version_info.major}.{sys.version_info.minor}'
    monkeypatch.setenv('AMENT_PREFIX_PATH', os.pathsep.join(
        [str(workspace), os.environ['AMENT_PREFIX_PATH']]))
    monkeypatch.setenv('PYTHONPATH', os.pathsep.join(
        [str(workspace / 'lib' / version / 'site-packages'), os.environ.get('PYTHONPATH', '')]))
    return workspace


def test_installed_where_the_ament_index_points(workspace_environment):
    prefix = Path(get_package_prefix('sdof_ros'))
    assert prefix == workspace_environment
    assert get_resource('packages', 'sdof_ros') is not None  # the marker ros2 pkg list reads
    share = Path(get_package_share_directory('sdof_ros'))
    for name in ('package.xml', 'launch/sdof.launch.py', 'config/default.yaml'):
        assert (share / name).is_file(), name
    for name in EXECUTABLES:  # ros2 run looks in <prefix>/lib/<package>
        path = prefix / 'lib' / 'sdof_ros' / name
        assert path.is_file() and os.access(path, os.X_OK), name


def test_installed_executable_starts_and_publishes(workspace_environment, probe, launch):
    import ros_harness
    oscillator_path = ros_harness.executable_path('oscillator')
    assert oscillator_path == workspace_environment / 'lib' / 'sdof_ros' / 'oscillator'
    process = launch('oscillator', ros_arguments=['-p', 'joint_name:=from_workspace'])
    received = []
    probe.node.create_subscription(JointState, '/sdof/state', received.append, 10)
    assert probe.spin_until(lambda: received, 30.0), process.stderr
    assert received[0].name == ['from_workspace']
    assert process.interrupt() == 0
    assert 'Traceback' not in process.stderr
    imported_from = subprocess.run(
        [sys.executable, '-c', 'import sdof_ros; print(sdof_ros.__file__)'],
        capture_output=True, text=True, check=True, cwd=workspace_environment).stdout
    assert imported_from.startswith(str(workspace_environment))
