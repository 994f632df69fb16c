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

"""sdof_diagnostics following a real sdof_oscillator through its parameters."""

import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import values_of
from std_msgs.msg import String


LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


class DiagnosticsWatch:

    def __init__(self, probe, hardware_id):
        self.hardware_id = hardware_id
        self.statuses = []
        self.regimes = []
        probe.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_array, 10)
        probe.node.create_subscription(String, '/sdof/regime', self._on_regime, LATCHED)

    def _on_array(self, array):
        for status in array.status:
            # The oscillator reports its timing under the same hardware_id, another name.
            if status.hardware_id == self.hardware_id and status.name.startswith('sdof: '):
                self.statuses.append((time.monotonic(), status))

    def _on_regime(self, message):
        self.regimes.append((time.monotonic(), message.data))

    def latest(self):
        return values_of(self.statuses[-1][1])

    def known(self):
        return bool(self.statuses) and self.statuses[-1][1].level != DiagnosticStatus.STALE


@pytest.fixture
def pair(launch, probe):
    oscillator = launch('oscillator', ros_arguments=[
        '-p', 'mass:=4.0', '-p', 'stiffness:=16.0', '-p', 'damping:=0.8'])
    assert probe.spin_until(
        lambda: probe.node.count_publishers('/sdof/state') > 0, 30.0), oscillator.stderr
    # Started after the oscillator: what it knows at first can only come from GetParameters.
    diagnostics = launch('diagnostics')
    watch = DiagnosticsWatch(probe, '/sdof_oscillator')
    assert probe.spin_until(watch.known, 30.0), diagnostics.stderr
    yield oscillator, diagnostics, watch
    for process in (diagnostics, oscillator):
        assert process.interrupt() == 0, process.stderr
        assert 'Traceback' not in process.stderr, process.stderr


def test_reads_target_parameters_at_start_up(pair):
    _, _, watch = pair
    values = watch.latest()
    # m = 4, k = 16, c = 0.8: wn = 2 rad/s, c_c = 2 sqrt(64) = 16, zeta = 0.05.
    assert float(values['natural_frequency']) == pytest.approx(2.0)
    assert float(values['critical_damping']) == pytest.approx(16.0)
    assert float(values['damping_ratio']) == pytest.approx(0.05)
    assert values['regime'] == 'underdamped'
    status = watch.statuses[-1][1]
    assert status.level == DiagnosticStatus.OK
    assert status.message.startswith('underdamped')
    assert status.name == 'sdof: /sdof_oscillator'


@pytest.mark.parametrize('damping, regime, stability, level', [
    (40.0, 'overdamped', 'asymptotically_stable', DiagnosticStatus.OK),
    (0.0, 'undamped', 'marginally_stable', DiagnosticStatus.WARN),
    (-0.8, 'negatively_damped', 'unstable_flutter', DiagnosticStatus.ERROR),
])
def test_follows_a_damping_change(pair, probe, damping, regime, stability, level):
    _, _, watch = pair
    [result] = probe.set_parameters('/sdof_oscillator', {'damping': damping})
    assert result.successful, result.reason
    # Reported at once, not at the next periodic report: benchmarks/bench_liveness.py
    # measures how soon; the bound here only has to hold on a loaded machine.
    assert probe.spin_until(
        lambda: watch.latest().get('regime') == regime
        and watch.regimes and watch.regimes[-1][1] == regime, 10.0)
    values = watch.latest()
    assert values['stability'] == stability
    assert float(values['damping_ratio']) == pytest.approx(damping / 16.0)
    assert watch.statuses[-1][1].level == level


def test_negative_stiffness_says_there_is_no_natural_frequency(pair, probe):
    _, _, watch = pair
    [result] = probe.set_parameters('/sdof_oscillator', {'stiffness': -4.0})
    assert result.successful
    assert probe.spin_until(lambda: watch.latest()['regime'] == 'negative_stiffness', 10.0)
    values = watch.latest()
    assert values['natural_frequency'] == 'undefined'
    assert values['damping_ratio'] == 'undefined'
    assert values['stability'] == 'unstable_divergence'
    assert watch.statuses[-1][1].level == DiagnosticStatus.ERROR


def test_an_atomic_change_is_reported_whole(pair, probe):
    _, _, watch = pair
    # The latched regime of the start-up comes in its own time; it must not count as after.
    assert probe.spin_until(lambda: watch.regimes, 10.0)
    sent = time.monotonic()
    # Each coefficient alone would give zeta 0.32 or 0.63; together 0.8 / (2 sqrt(0.01)) = 4.
    [result] = probe.set_parameters(
        '/sdof_oscillator', {'mass': 0.1, 'stiffness': 0.1}, atomically=True)
    assert result.successful, result.reason
    assert probe.spin_until(
        lambda: watch.latest()['regime'] == 'overdamped'
        and watch.regimes[-1][1] == 'overdamped', 10.0)
    assert float(watch.latest()['damping_ratio']) == pytest.approx(4.0)
    reported = {(float(values_of(s)['mass']), float(values_of(s)['stiffness']))
                for t, s in watch.statuses if t >= sent}
    assert reported <= {(4.0, 16.0), (0.1, 0.1)}, reported
    assert [r for t, r in watch.regimes if t >= sent] == ['overdamped']


def test_waits_stale_for_an_oscillator_that_starts_later(launch, probe):
    diagnostics = launch('diagnostics')
    watch = DiagnosticsWatch(probe, '/sdof_oscillator')
    assert probe.spin_until(lambda: watch.statuses, 30.0), diagnostics.stderr
    status = watch.statuses[-1][1]
    assert status.level == DiagnosticStatus.STALE
    assert status.message == 'waiting for the parameters of /sdof_oscillator'
    assert not watch.regimes
    oscillator = launch('oscillator', ros_arguments=[
        '-p', 'mass:=4.0', '-p', 'stiffness:=16.0', '-p', 'damping:=0.8'])
    assert probe.spin_until(watch.known, 30.0), (oscillator.stderr, diagnostics.stderr)
    assert float(watch.latest()['damping_ratio']) == pytest.approx(0.05)
    assert probe.spin_until(lambda: watch.regimes, 10.0)
    assert watch.regimes[-1][1] == 'underdamped'
    for process in (diagnostics, oscillator):
        assert process.interrupt() == 0, process.stderr
        assert 'Traceback' not in process.stderr, process.stderr


def test_standalone_regime_is_latched_for_late_subscribers(launch, probe):
    diagnostics = launch('diagnostics', ros_arguments=[
        '-p', "target_node:=''", '-p', 'mass:=1.0', '-p', 'stiffness:=4', '-p', 'damping:=4'])
    watch = DiagnosticsWatch(probe, '/sdof_diagnostics')
    assert probe.spin_until(watch.known, 30.0), diagnostics.stderr
    assert watch.latest()['regime'] == 'critically_damped'
    # A subscriber created now, after the regime was published, still gets it.
    late = []
    probe.node.create_subscription(String, '/sdof/regime', late.append, LATCHED)
    assert probe.spin_until(lambda: late, 10.0)
    assert late[0].data == 'critically_damped'
    # Its own parameters drive it when it has no target.
    [result] = probe.set_parameters('/sdof_diagnostics', {'damping': 1})
    assert result.successful, result.reason
    assert probe.spin_until(lambda: watch.latest()['regime'] == 'underdamped', 10.0)
    # zeta = 4.00004 / (2 sqrt(4)) = 1.00001: overdamped, until the tolerance takes it in.
    [result] = probe.set_parameters('/sdof_diagnostics', {'damping': 4.00004})
    assert probe.spin_until(lambda: watch.latest()['regime'] == 'overdamped', 10.0)
    [result] = probe.set_parameters('/sdof_diagnostics', {'critical_damping_tolerance': 1e-4})
    assert result.successful, result.reason
    assert probe.spin_until(lambda: watch.latest()['regime'] == 'critically_damped', 10.0)
    [result] = probe.set_parameters('/sdof_diagnostics', {'target_node': 'other'})
    assert not result.successful and 'read-only' in result.reason
    assert diagnostics.interrupt() == 0
    assert 'Traceback' not in diagnostics.stderr
