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

"""sdof_diagnostics on forced oscillators, at coarse rates, and following several at once."""

import math

from diagnostic_msgs.msg import DiagnosticStatus
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import Statuses
from ros_harness import values_of
from std_msgs.msg import String
from std_srvs.srv import Trigger

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def watched(launch, probe, oscillator_arguments, diagnostics_arguments=()):
    oscillator = launch('oscillator', ros_arguments=list(oscillator_arguments))
    diagnostics = launch('diagnostics', ros_arguments=list(diagnostics_arguments))
    statuses = Statuses(probe)

    def ready():
        # The coefficients may be known (from the parameter events of the oscillator's start)
        # a moment before its rate and excitation are.
        status = statuses.latest('/sdof_oscillator')
        return (statuses.known('/sdof_oscillator')
                and values_of(status)['samples_per_period'] != 'undefined')

    assert probe.spin_until(ready, 30.0), (oscillator.stderr, diagnostics.stderr)
    return oscillator, diagnostics, statuses


def test_a_harmonic_drive_near_resonance_is_reported_with_its_closed_form(launch, probe):
    # m = 1, k = 100, c = 0.4: omega_n = 10 rad/s, zeta = 0.02; driven at 9.8 rad/s, 2 N.
    frequency_hz = 9.8 / (2 * math.pi)
    _, _, statuses = watched(launch, probe, [
        '-p', 'damping:=0.4', '-p', 'excitation.type:=harmonic',
        '-p', 'excitation.amplitude:=2.0', '-p', f'excitation.frequency:={frequency_hz!r}'])
    assert probe.spin_until(lambda: values_of(statuses.latest('/sdof_oscillator'))[
        'steady_state_amplitude'] != 'undefined', 10.0)
    status = statuses.latest('/sdof_oscillator')
    values = values_of(status)
    r, zeta = 0.98, 0.02
    magnification = 1 / math.hypot(1 - r * r, 2 * zeta * r)
    assert float(values['frequency_ratio']) == pytest.approx(r, rel=1e-12)
    assert float(values['magnification_factor']) == pytest.approx(magnification, rel=1e-12)
    assert float(values['phase_lag']) == pytest.approx(math.atan2(2 * zeta * r, 1 - r * r),
                                                       rel=1e-12)
    assert float(values['steady_state_amplitude']) == pytest.approx(
        magnification * 2.0 / 100.0, rel=1e-12)
    assert float(values['transmissibility']) == pytest.approx(
        math.hypot(1, 2 * zeta * r) * magnification, rel=1e-12)
    assert status.level == DiagnosticStatus.WARN
    assert 'near resonance' in status.message


def test_driving_an_undamped_system_at_its_natural_frequency_is_an_error(launch, probe):
    oscillator, _, statuses = watched(launch, probe, ['-p', 'damping:=0.0'])
    assert statuses.latest('/sdof_oscillator').level == DiagnosticStatus.WARN  # marginal
    [result] = probe.set_parameters('/sdof_oscillator', {
        'excitation.type': 'harmonic', 'excitation.amplitude': 1.0,
        'excitation.frequency': 10.0 / (2 * math.pi)}, atomically=True)
    assert result.successful, result.reason

    def unbounded():
        status = statuses.latest('/sdof_oscillator')
        return status.level == DiagnosticStatus.ERROR and 'unbounded growth' in status.message

    assert probe.spin_until(unbounded, 10.0), statuses.latest('/sdof_oscillator')
    assert values_of(statuses.latest('/sdof_oscillator'))['magnification_factor'] == \
        'undefined'


@pytest.mark.parametrize('rate_hz, level, words', [
    (25.0, DiagnosticStatus.OK, None),
    (15.0, DiagnosticStatus.WARN, 'fewer than 20'),
    (1.5, DiagnosticStatus.ERROR, 'aliases'),
])
def test_the_sampling_levels_on_each_side_of_the_thresholds(launch, probe, rate_hz, level,
                                                            words):
    # omega_d = 2 pi rad/s (1 Hz): k = (2 pi)^2 / (1 - zeta^2) with zeta = 0.05.
    zeta = 0.05
    stiffness = (2 * math.pi) ** 2 / (1 - zeta ** 2)
    damping = 2 * zeta * math.sqrt(stiffness)
    _, _, statuses = watched(launch, probe, [
        '-p', f'stiffness:={stiffness!r}', '-p', f'damping:={damping!r}',
        '-p', f'rate:={rate_hz}'])
    status = statuses.latest('/sdof_oscillator')
    values = values_of(status)
    assert float(values['samples_per_period']) == pytest.approx(rate_hz, rel=1e-9)
    assert float(values['nyquist_ratio']) == pytest.approx(2.0 / rate_hz, rel=1e-9)
    assert status.level == level, status.message
    if words:
        assert words in status.message


def test_one_node_follows_two_oscillators_in_their_namespaces(launch, probe):
    # zeta = 0.025 on the right, 1.05 on the left (m = 1, k = 100). The left oscillator starts
    # only once the diagnostics run: until its parameters are known its status is STALE.
    # Its poles are -7.3/s and -13.7/s: the fast mode falls to rounding of the slow one about
    # 3.7 s after a start, and a window started later (afresh when the model became known)
    # shows one mode only, no regime. So it is reset once the node knows it, whatever the
    # discovery took, and runs at a quarter of real time: 15 s of wall time of both modes.
    right = launch('oscillator', ros_arguments=['-r', '__ns:=/right', '-p', 'damping:=0.5'])
    diagnostics = launch('diagnostics', ros_arguments=[
        '-p', "target_nodes:=['/right/sdof_oscillator', '/left/sdof_oscillator']"])
    statuses = Statuses(probe)
    regimes = {'left': [], 'right': []}
    for side in regimes:
        probe.node.create_subscription(String, f'/{side}/sdof/regime', regimes[side].append,
                                       LATCHED)
    assert probe.spin_until(lambda: statuses.known('/right/sdof_oscillator'), 30.0), (
        right.stderr, diagnostics.stderr)
    waiting = statuses.latest('/left/sdof_oscillator')
    assert waiting.level == DiagnosticStatus.STALE
    assert waiting.hardware_id == '/left/sdof_oscillator'
    assert 'waiting for the parameters of /left/sdof_oscillator' in waiting.message
    assert not waiting.values and not regimes['left']
    left = launch('oscillator', ros_arguments=['-r', '__ns:=/left', '-p', 'damping:=21.0',
                                               '-p', 'real_time_factor:=0.25'])

    def both_known():
        return all(statuses.known(f'/{side}/sdof_oscillator') for side in regimes)

    assert probe.spin_until(both_known, 30.0), (left.stderr, right.stderr, diagnostics.stderr)
    last = statuses.arrays[-1]
    # One status per target, in the order given, each as a single target gets it.
    assert [s.name for s in last.status] == ['sdof: /right/sdof_oscillator',
                                             'sdof: /left/sdof_oscillator']
    assert [s.hardware_id for s in last.status] == ['/right/sdof_oscillator',
                                                    '/left/sdof_oscillator']
    assert values_of(statuses.latest('/left/sdof_oscillator'))['regime'] == 'overdamped'
    assert values_of(statuses.latest('/right/sdof_oscillator'))['regime'] == 'underdamped'
    assert probe.spin_until(lambda: regimes['left'] and regimes['right'], 10.0)
    assert regimes['left'][-1].data == 'overdamped'
    assert regimes['right'][-1].data == 'underdamped'
    assert probe.call(Trigger, '/left/sdof/reset', Trigger.Request()).success
    # Each target's own motion, on its own sdof/state, is identified as its regime.
    for side, regime in (('left', 'overdamped'), ('right', 'underdamped')):
        assert probe.spin_until(
            lambda: statuses.observed(f'/{side}/sdof_oscillator', regime), 30.0), (
            side, statuses.values(f'/{side}/sdof_oscillator'))
        assert statuses.values(f'/{side}/sdof_oscillator')['model_mismatch'] == 'false'
    # A change of one target moves only its own status and regime.
    [result] = probe.set_parameters('/left/sdof_oscillator', {'damping': 0.0})
    assert result.successful
    assert probe.spin_until(lambda: regimes['left'][-1].data == 'undamped', 10.0)
    assert values_of(statuses.latest('/right/sdof_oscillator'))['regime'] == 'underdamped'
    assert [m.data for m in regimes['right']] == ['underdamped']
    for process in (diagnostics, left, right):
        assert process.interrupt() == 0, process.stderr
        assert 'Traceback' not in process.stderr, process.stderr
