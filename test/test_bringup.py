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

"""The bringup executable, as `make run` starts it."""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest

ROOT = Path(__file__).resolve().parents[1]
DEFAULTS = str(ROOT / 'config' / 'default.yaml')


def test_bringup_prints_a_readout_and_stops_after_its_duration(launch):
    process = launch('bringup', '--duration', '3.5', ros_arguments=['--params-file', DEFAULTS])
    assert process.wait(timeout=30.0) == 0, process.stderr
    lines = [line for line in process.stdout.splitlines() if line.startswith('t=')]
    assert len(lines) >= 2, process.stdout
    # config/default.yaml: m = 1, k = 100, c = 1, so zeta = 1 / (2 sqrt(100)) = 0.05.
    assert 'regime=underdamped' in lines[-1] and 'zeta=0.05' in lines[-1]
    assert 'Traceback' not in process.stderr


def test_bringup_stops_cleanly_on_ctrl_c(launch, probe):
    process = launch('bringup', ros_arguments=['--params-file', DEFAULTS])
    assert probe.spin_until(lambda: 't=' in process.stdout, 30.0), process.stderr
    assert process.interrupt() == 0
    assert 'Traceback' not in process.stderr, process.stderr


@pytest.mark.parametrize('executable', ['oscillator', 'diagnostics', 'bringup'])
@pytest.mark.parametrize('gap', [0.001, 0.05])
def test_a_second_ctrl_c_during_shutdown_is_still_clean(launch, probe, executable, gap):
    # A terminal's Ctrl-C reaches the node directly and `ros2 launch` forwards another one
    # right after: the second lands while the node tears down.
    process = launch(executable, ros_arguments=['--params-file', DEFAULTS])
    assert probe.spin_until(lambda: any(
        name in ('sdof_oscillator', 'sdof_diagnostics') for name in probe.node.get_node_names()),
        30.0), process.stderr
    process.process.send_signal(signal.SIGINT)
    time.sleep(gap)
    if process.process.poll() is None:
        process.process.send_signal(signal.SIGINT)
    assert process.wait(timeout=20.0) == 0, process.stderr
    assert 'Traceback' not in process.stderr, process.stderr


@pytest.mark.parametrize('quieted', [False, True])
def test_a_task_half_built_by_a_ctrl_c_is_collected_without_a_traceback(quieted):
    # What a Ctrl-C landing inside rclpy's Task.__init__ leaves behind: a Task without the
    # attributes its constructor sets, whose __del__ then fails as it is collected. The
    # runner quiets that one complaint once interrupted (runner._quiet_half_built); without
    # it the traceback shows, and another object's failure is still reported.
    install = ('from sdof_ros.nodes import runner; sys.unraisablehook = runner._quiet_half_built'
               if quieted else 'pass')
    code = '\n'.join([
        'import sys', install, 'from rclpy.task import Task',
        'task = Task.__new__(Task)', 'del task',
        'class Other:', '    def __del__(self):', '        raise AttributeError("other")',
        'other = Other()', 'del other'])
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            timeout=120, env={**os.environ, 'PYTHONPATH': str(ROOT)})
    assert result.returncode == 0, result.stderr
    assert ('Future.__del__' in result.stderr) is not quieted, result.stderr
    assert 'other' in result.stderr, result.stderr
