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

"""An oscillator that diverges stops inside state_limit; one whose stepping fails exits."""

import math
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
import pytest
from ros_harness import Recorder
from ros_harness import stamp_ns
from sdof_ros.physics.integrator import discretize
from sdof_ros.physics.system import SdofSystem
from std_srvs.srv import Trigger


def timing_statuses(probe):
    statuses = []

    def on_array(array):
        statuses.extend(s for s in array.status if s.name == 'sdof_oscillator: timing')

    probe.node.create_subscription(DiagnosticArray, '/diagnostics', on_array, 10)
    return statuses


def test_an_unstable_system_stops_at_state_limit_and_a_reset_resumes(launch, probe):
    process = launch('oscillator', ros_arguments=[
        '-p', 'state_limit:=100.0', '-p', 'rate:=200.0', '-p', 'real_time_factor:=2.0',
        '-p', 'initial_velocity:=1.0'])
    states = Recorder(probe)
    timing = timing_statuses(probe)
    assert probe.spin_until(lambda: states.messages and timing, 30.0), process.stderr
    # c = -20: the motion grows as exp(10 t), past 100 within a couple of seconds.
    [result] = probe.set_parameters('/sdof_oscillator', {'damping': -20.0})
    assert result.successful, result.reason

    def diverged():
        return any(s.level == DiagnosticStatus.ERROR and s.message.startswith('diverged')
                   for s in timing)

    assert probe.spin_until(diverged, 30.0), (timing[-3:], process.stderr)
    assert 'diverged at t = ' in process.stderr
    # Nothing beyond the bound and nothing non-finite was published, and no more comes.
    count = len(states.messages)
    probe.spin_for(1.0)
    assert len(states.messages) == count
    positions = [m.position[0] for m in states.messages]
    assert all(math.isfinite(q) and abs(q) <= 100.0 for q in positions)
    assert all(math.isfinite(m.velocity[0]) for m in states.messages)
    # The last state published is the last inside: the exact step after it leaves the bound.
    phi, _ = discretize(SdofSystem(1.0, 100.0, -20.0), 1 / 200.0)
    last = states.messages[-1]
    following = phi @ [last.position[0], last.velocity[0]]
    assert abs(following[0]) > 100.0
    status = next(s for s in reversed(timing) if s.message.startswith('diverged'))
    values = {kv.key: kv.value for kv in status.values}
    # It left at the step after the last one published: a step of the 200 Hz grid that
    # comes after everything the probe saw (which joined after the start).
    diverged_at = float(values['diverged_at'])
    assert diverged_at * 200.0 == pytest.approx(round(diverged_at * 200.0), abs=1e-6)
    assert diverged_at >= (stamp_ns(last) - stamp_ns(states.messages[0])) * 1e-9 + 1 / 200.0
    # Stable again and reset, it goes on from the initial condition, on the same grid.
    [result] = probe.set_parameters('/sdof_oscillator', {'damping': 1.0})
    assert result.successful, result.reason
    assert len(states.messages) == count   # a parameter change alone does not resume
    response = probe.call(Trigger, '/sdof/reset', Trigger.Request())
    assert response.success
    assert probe.spin_until(lambda: len(states.messages) > count + 5, 30.0)
    assert states.messages[count].position[0] == 0.1
    assert states.messages[count].velocity[0] == 1.0
    assert (stamp_ns(states.messages[count]) - stamp_ns(states.messages[count - 1])) \
        == 5_000_000
    assert probe.spin_until(lambda: timing[-1].level != DiagnosticStatus.ERROR, 30.0)
    assert process.interrupt() == 0, process.stderr


# Runs the real node with its integrator made to fail, as a bug would, once the test's probe
# listens to it (so the test hears what it says as it fails).
FAILING_NODE = """
import sys
from sdof_ros.nodes import oscillator
from sdof_ros.physics.integrator import ExactIntegrator

nodes = []
real_init, real_step = oscillator.Oscillator.__init__, ExactIntegrator.step


def remembering_init(self, **kwargs):
    real_init(self, **kwargs)
    nodes.append(self)


def failing_step(self, force=0.0):
    if nodes and nodes[0].count_subscribers('/diagnostics') and nodes[0].count_subscribers(
            '/sdof/state'):
        raise ArithmeticError('injected fault')
    return real_step(self, force)


oscillator.Oscillator.__init__ = remembering_init
ExactIntegrator.step = failing_step
sys.exit(oscillator.main(['oscillator', '--ros-args', '-p', 'rate:=200.0']))
"""


def test_a_failing_stepping_thread_is_reported_and_ends_the_process(probe):
    timing = timing_statuses(probe)
    Recorder(probe)
    process = subprocess.run([sys.executable, '-c', FAILING_NODE], capture_output=True,
                             text=True, timeout=60)
    assert process.returncode == 1, process.stderr
    assert 'the stepping thread failed and the node stops: ArithmeticError: injected fault' \
        in process.stderr
    assert 'Traceback' in process.stderr   # the log carries it, for the bug report
    assert probe.spin_until(lambda: any(
        s.level == DiagnosticStatus.ERROR and 'stepping failed' in s.message
        for s in timing), 10.0), timing


@pytest.mark.parametrize('executable', ['oscillator', 'diagnostics'])
def test_a_node_the_middleware_refuses_exits_with_its_reason(launch, tmp_path, monkeypatch,
                                                             executable):
    # Security enforced with an enclave of empty files: the PyPI Fast DDS has no security
    # plugins, a build with them refuses the certificates; either way the node cannot be made.
    enclave = tmp_path / 'keystore' / 'enclaves' / 'sdof'
    enclave.mkdir(parents=True)
    for name in ('identity_ca.cert.pem', 'cert.pem', 'key.pem', 'permissions_ca.cert.pem',
                 'governance.p7s', 'permissions.p7s'):
        (enclave / name).write_text('')
    monkeypatch.setenv('ROS_SECURITY_ENABLE', 'true')
    monkeypatch.setenv('ROS_SECURITY_STRATEGY', 'Enforce')
    monkeypatch.setenv('ROS_SECURITY_KEYSTORE', str(tmp_path / 'keystore'))
    process = launch(executable, ros_arguments=['--enclave', '/sdof'])
    assert process.wait(timeout=30.0) == 1, process.stderr
    errors = [line for line in process.stderr.splitlines() if line.startswith('error: ')]
    assert len(errors) == 1 and 'creating node' in errors[0], process.stderr
    assert 'Traceback' not in process.stderr, process.stderr
