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

"""sdof_diagnostics when an oscillator or the diagnostics node itself is killed and restarted."""

import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import Recorder
from ros_harness import Statuses
from std_msgs.msg import String

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
TARGET = '/sdof_oscillator'
# m = 1, k = 100 (the defaults): c = 20 is critical damping.
CRITICAL = ['-p', 'damping:=20.0']
# The node promises 2 s for each of these; the bound here is loose, for a loaded machine, and
# benchmarks/bench_liveness.py measures the figures.
BOUND = 8.0  # s


def level(statuses):
    status = statuses.latest(TARGET)
    return None if status is None else status.level


def test_a_killed_oscillator_goes_stale_and_its_restart_is_followed(launch, probe):
    oscillator = launch('oscillator')
    diagnostics = launch('diagnostics')
    statuses = Statuses(probe)
    assert probe.spin_until(lambda: statuses.values(TARGET).get('regime') == 'underdamped',
                            30.0), diagnostics.stderr
    # The diagnostics node knows it alive from its timing reports, the first a second after
    # its start: wait for one to reach the probe, and one more period for the node.
    timing = Recorder(probe, DiagnosticArray, '/diagnostics')
    assert probe.spin_until(lambda: any(
        s.hardware_id == TARGET and s.name.endswith(': timing')
        for array in timing.messages for s in array.status), 30.0)
    probe.spin_for(1.0)

    oscillator.process.kill()
    oscillator.process.wait()
    killed_at = time.monotonic()
    assert probe.spin_until(lambda: level(statuses) == DiagnosticStatus.STALE, BOUND), \
        (statuses.latest(TARGET), diagnostics.stderr)
    assert time.monotonic() - killed_at > 0.5   # not STALE for another reason before
    assert 'not running?' in statuses.latest(TARGET).message
    # STALE it stays while nothing answers for the target.
    probe.spin_for(2.0)
    assert level(statuses) == DiagnosticStatus.STALE

    states = Recorder(probe)
    restarted = launch('oscillator', ros_arguments=CRITICAL)
    assert probe.spin_until(lambda: states.messages, 30.0), restarted.stderr

    def followed():
        values = statuses.values(TARGET)
        return (level(statuses) == DiagnosticStatus.OK
                and values.get('regime') == 'critically_damped'
                and float(values['damping']) == 20.0)

    assert probe.spin_until(followed, BOUND), (statuses.latest(TARGET), diagnostics.stderr)
    assert 'Traceback' not in diagnostics.stderr, diagnostics.stderr


def test_a_restarted_diagnostics_node_has_the_current_parameters_and_latches_the_regime(
        launch, probe):
    oscillator = launch('oscillator')
    diagnostics = launch('diagnostics')
    regimes = Recorder(probe, String, '/sdof/regime', LATCHED)
    assert probe.spin_until(lambda: [m.data for m in regimes.messages] == ['underdamped'],
                            30.0), diagnostics.stderr
    diagnostics.process.kill()
    diagnostics.process.wait()
    # Changed while nobody watches: the new diagnostics node must read it, not remember.
    [result] = probe.set_parameters(TARGET, {'damping': 20.0})
    assert result.successful, result.reason
    late_subscriber = Recorder(probe, String, '/sdof/regime', LATCHED)
    restarted = launch('diagnostics')
    assert probe.spin_until(lambda: [m.data for m in late_subscriber.messages][-1:] == [
        'critically_damped'], 30.0), restarted.stderr
    assert oscillator.process.poll() is None
