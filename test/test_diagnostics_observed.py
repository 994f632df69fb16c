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

"""sdof_diagnostics identifying the motion it sees: live, from a foreign stream, mismatched."""

import math
import os
import signal

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
import pytest
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import Statuses
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.system import SdofSystem
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from std_srvs.srv import Trigger


def test_a_live_oscillator_is_identified_and_kicks_do_not_move_the_estimate(launch, probe):
    # m = 1, k = 100, c = 1: omega_n = 10 rad/s, zeta = 0.05; 4 s of stamps in the window.
    oscillator = launch('oscillator', ros_arguments=[
        '-p', 'rate:=1000.0', '-p', 'real_time_factor:=2.0'])
    diagnostics = launch('diagnostics', ros_arguments=['-p', 'identification_window:=4.0'])
    statuses = Statuses(probe)
    assert probe.spin_until(lambda: statuses.observed('/sdof_oscillator'), 30.0), (
        oscillator.stderr, diagnostics.stderr, statuses.values('/sdof_oscillator'))
    values = statuses.values('/sdof_oscillator')
    assert values['observed_regime'] == 'underdamped'
    assert float(values['observed_natural_frequency']) == pytest.approx(10.0, rel=1e-6)
    assert float(values['observed_damping_ratio']) == pytest.approx(0.05, rel=1e-6)
    assert float(values['observed_natural_frequency_spread']) < 1e-6
    assert int(values['observed_samples']) > 100
    assert values['observed_mass'] == 'undefined'   # no force in the window
    assert values['model_mismatch'] == 'false'
    assert statuses.latest('/sdof_oscillator').level == DiagnosticStatus.OK
    # Kicks the diagnostics never see: impulses and a reset to the initial state.
    impulses = probe.node.create_publisher(Float64, '/sdof/impulse', 10)
    assert probe.spin_until(lambda: impulses.get_subscription_count() > 0, 10.0)
    for impulse in (0.5, -0.8):
        impulses.publish(Float64(data=impulse))
        probe.spin_for(0.3)
    assert probe.call(Trigger, '/sdof/reset', Trigger.Request()).success
    seen = len(statuses.arrays)
    # Each fit in the next 3 s has a kick within its window of 2 s of wall time.
    probe.spin_for(3.0)
    fits = []
    for array in statuses.arrays[seen:]:
        for status in array.status:
            values = {kv.key: kv.value for kv in status.values}
            if values.get('observed_regime', 'insufficient_motion') != 'insufficient_motion':
                fits.append(values)
    assert len(fits) >= 2
    for values in fits:
        assert float(values['observed_natural_frequency']) == pytest.approx(10.0, rel=1e-6)
        assert float(values['observed_damping_ratio']) == pytest.approx(0.05, rel=1e-6)
        assert values['model_mismatch'] == 'false'
    for process in (diagnostics, oscillator):
        assert process.interrupt() == 0, process.stderr
        assert 'Traceback' not in process.stderr, process.stderr


def test_a_harmonically_driven_oscillator_shows_its_mass_stiffness_and_damping(launch, probe):
    # m = 1, k = 100, c = 1 driven by 2 N at 0.5 Hz (r = 0.31, well away from resonance), at
    # 1 kHz. The fit reads the force as held over each step while the oscillator integrates
    # the sine exactly: the static compliance, so m, k and c alike, is off by a gain error of
    # order (omega dt)^2 (offline (omega dt)^2 / 12 = 8.2e-7, to 0.1 %, in any window, with or
    # without gaps), while omega_n and zeta, ratios of them, are exact. Bound: (omega dt)^2.
    rate, frequency = 1000.0, 0.5
    gain_error = (2.0 * math.pi * frequency / rate) ** 2
    oscillator = launch('oscillator', ros_arguments=[
        '-p', f'rate:={rate}', '-p', 'real_time_factor:=2.0',
        '-p', 'excitation.type:=harmonic', '-p', 'excitation.amplitude:=2.0',
        '-p', f'excitation.frequency:={frequency}'])
    diagnostics = launch('diagnostics', ros_arguments=['-p', 'identification_window:=4.0'])
    statuses = Statuses(probe)
    name = '/sdof_oscillator'

    def weighed():
        return statuses.observed(name) and statuses.values(name)['observed_mass'] != 'undefined'

    assert probe.spin_until(weighed, 30.0), (
        oscillator.stderr, diagnostics.stderr, statuses.values(name))
    values = statuses.values(name)
    assert values['observed_regime'] == 'underdamped'
    assert float(values['observed_natural_frequency']) == pytest.approx(10.0, rel=1e-6)
    assert float(values['observed_damping_ratio']) == pytest.approx(0.05, rel=1e-6)
    for key, parameter in (('observed_mass', 1.0), ('observed_stiffness', 100.0),
                           ('observed_damping', 1.0)):
        assert abs(float(values[key]) / parameter - 1.0) <= gain_error, (key, values[key])
    assert values['model_mismatch'] == 'false'
    assert float(values['frequency_ratio']) == pytest.approx(math.pi / 10.0, rel=1e-12)
    assert statuses.latest(name).level == DiagnosticStatus.OK
    for process in (diagnostics, oscillator):
        assert process.interrupt() == 0, process.stderr
        assert 'Traceback' not in process.stderr, process.stderr


def test_one_oscillators_motion_against_anothers_model_is_a_mismatch(launch, probe):
    # The model says omega_n = 10 rad/s; what moves has k = 121: 11 rad/s, 10 % off.
    launch('oscillator', ros_arguments=['-r', '__ns:=/model', '-p', 'real_time_factor:=5.0'])
    moving = launch('oscillator', ros_arguments=[
        '-r', '__ns:=/real', '-p', 'stiffness:=121.0', '-p', 'real_time_factor:=5.0'])
    diagnostics = launch('diagnostics', ros_arguments=[
        '-p', 'target_node:=/model/sdof_oscillator', '-p', 'state_topic:=/real/sdof/state',
        '-p', 'identification_window:=5.0'])
    statuses = Statuses(probe)
    name = '/model/sdof_oscillator'
    assert probe.spin_until(lambda: statuses.observed(name), 30.0), (
        moving.stderr, diagnostics.stderr, statuses.values(name))
    values = statuses.values(name)
    assert float(values['natural_frequency']) == pytest.approx(10.0)
    assert float(values['observed_natural_frequency']) == pytest.approx(11.0, rel=1e-6)
    assert float(values['observed_damping_ratio']) == pytest.approx(1.0 / 22.0, rel=1e-6)
    assert values['model_mismatch'] == 'true'
    status = statuses.latest(name)
    assert status.level == DiagnosticStatus.WARN
    assert 'model mismatch' in status.message and 'omega_n 11' in status.message
    # A tolerance wider than the difference accepts it.
    [result] = probe.set_parameters('/sdof_diagnostics', {'mismatch_tolerance': 0.2})
    assert result.successful, result.reason
    assert probe.spin_until(lambda: statuses.values(name)['model_mismatch'] == 'false', 10.0)
    assert statuses.latest(name).level == DiagnosticStatus.OK


def test_an_oscillator_at_rest_shows_insufficient_motion(launch, probe):
    launch('oscillator', ros_arguments=['-p', 'initial_position:=0.0',
                                        '-p', 'real_time_factor:=5.0'])
    launch('diagnostics', ros_arguments=['-p', 'identification_window:=2.0'])
    statuses = Statuses(probe)

    def samples():
        return int(statuses.values('/sdof_oscillator').get('observed_samples', 0))

    assert probe.spin_until(lambda: samples() >= 100, 30.0), statuses.values('/sdof_oscillator')
    values = statuses.values('/sdof_oscillator')
    assert values['observed_regime'] == 'insufficient_motion'
    for key in ('observed_natural_frequency', 'observed_damping_ratio',
                'observed_natural_frequency_spread', 'observed_damping_ratio_spread',
                'observed_mass', 'observed_stiffness', 'observed_damping'):
        assert values[key] == 'undefined', key
    # A model but no motion to hold against it: no mismatch shown.
    assert values['model_mismatch'] == 'false'
    assert statuses.latest('/sdof_oscillator').level == DiagnosticStatus.OK


# Sensor noise of 1e-4 of the 0.2 rad release (seeded, on the elbow's position only). The
# fit reports one standard deviation of each estimate from its residuals; the truth must lie
# within 4 of them (a Gaussian estimate misses that 6e-5 of the time; the seed is fixed, so
# the test is deterministic). Offline, over 200 seeds of these very windows, the errors
# stayed within 1.4 (underdamped) and 3.1 (overdamped) spreads, the spreads 0.07 % and 0.26 %
# of omega_n, 0.8 % and 0.2 % of zeta.
NOISE = 2e-5
WITHIN_SPREADS = 4.0


@pytest.mark.parametrize('zeta, velocity, steps, noise, regime', [
    # Released at rest: the last 10 s of 15 s are in the window.
    (0.1, 0.0, 1500, 0.0, 'underdamped'),
    (0.1, 0.0, 1500, NOISE, 'underdamped'),
    # Released at -2 zeta omega_n x 0.1 rad/s: both real modes start at 0.1 rad (x = A e^s1t
    # + B e^s2t, s1 + s2 = -2 zeta omega_n), so the fast one (-15.7/s) is seen as well as
    # the slow one (-2.3/s). 10 s only: within 4 s the motion is below the noise.
    (1.5, -1.8, 1000, NOISE, 'overdamped'),
], ids=['clean-underdamped', 'noisy-underdamped', 'noisy-overdamped'])
def test_a_joint_of_a_foreign_joint_state_stream_is_identified_without_an_oscillator(
        launch, probe, zeta, velocity, steps, noise, regime):
    # A robot's joint_states of three joints, no oscillator: the elbow is a damped motion of
    # omega_n = 6 rad/s, sampled at 100 Hz; the others move otherwise.
    omega, rate = 6.0, 100.0
    rows = exact_response(SdofSystem(1.0, omega ** 2, 2.0 * zeta * omega), dt=1.0 / rate,
                          steps=steps, position=0.2, velocity=velocity)
    elbow = rows[:, 1] + noise * np.random.default_rng(7).standard_normal(len(rows))
    diagnostics = launch('diagnostics', ros_arguments=[
        '-p', "target_node:=''", '-p', 'state_topic:=/robot/joint_states',
        '-p', 'joint:=elbow'])
    statuses = Statuses(probe)
    publisher = probe.node.create_publisher(
        JointState, '/robot/joint_states',
        QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE))
    assert probe.spin_until(lambda: publisher.get_subscription_count() > 0, 30.0), (
        diagnostics.stderr)
    own = '/sdof_diagnostics'
    assert probe.spin_until(lambda: 'observed_regime' in statuses.values(own), 10.0)
    assert statuses.values(own)['observed_samples'] == '0'
    start_ns = 1_700_000_000 * 1_000_000_000
    for k, row in enumerate(rows):
        message = JointState(name=['shoulder', 'elbow', 'wrist'])
        stamp_ns = start_ns + k * 10_000_000
        message.header.stamp.sec, message.header.stamp.nanosec = divmod(stamp_ns,
                                                                        1_000_000_000)
        message.position = [math.sin(k / 7.0), float(elbow[k]), 0.3]
        message.velocity = [0.0, float(row[2]), 0.0]
        message.effort = [1.0, 0.0, 0.0]
        publisher.publish(message)
        if k % 100 == 99:
            probe.spin_for(0.02)

    def identified():
        values = statuses.values(own)
        return statuses.observed(own) and values['observed_samples'] == '1001'

    assert probe.spin_until(identified, 15.0), (statuses.values(own), diagnostics.stderr)
    values = statuses.values(own)
    assert values['observed_regime'] == regime
    observed = float(values['observed_natural_frequency'])
    damping_ratio = float(values['observed_damping_ratio'])
    spreads = (float(values['observed_natural_frequency_spread']),
               float(values['observed_damping_ratio_spread']))
    if noise:
        assert spreads[0] > 0.0 and spreads[1] > 0.0   # the noise was seen, and fitted
        assert abs(observed - omega) <= WITHIN_SPREADS * spreads[0], (values, omega)
        assert abs(damping_ratio - zeta) <= WITHIN_SPREADS * spreads[1], (values, zeta)
    else:
        assert observed == pytest.approx(omega, rel=1e-6)
        assert damping_ratio == pytest.approx(zeta, rel=1e-6)
    # The node's own coefficients are not a model of the elbow: no comparison.
    assert values['model_mismatch'] == 'undefined'
    assert all(np.isfinite(spreads))


def test_a_frozen_oscillator_is_no_longer_identified(launch, probe):
    # kill -9 or SIGSTOP: the last fit must not stand for a motion that no longer comes.
    oscillator = launch('oscillator', ros_arguments=['-p', 'rate:=500.0',
                                                     '-p', 'real_time_factor:=2.0'])
    diagnostics = launch('diagnostics', ros_arguments=['-p', 'identification_window:=3.0'])
    statuses = Statuses(probe)
    assert probe.spin_until(lambda: statuses.observed('/sdof_oscillator'), 60.0), (
        oscillator.stderr, diagnostics.stderr)
    os.kill(oscillator.process.pid, signal.SIGSTOP)

    def not_identified():
        # Whichever is told first: its stream stopped (no fit), or it stopped reporting
        # its timing (STALE: nothing of it stands, the fit least of all).
        status = statuses.latest('/sdof_oscillator')
        return status.level == DiagnosticStatus.STALE or statuses.values(
            '/sdof_oscillator').get('observed_regime') == 'insufficient_motion'

    try:
        assert probe.spin_until(not_identified, 30.0), statuses.latest('/sdof_oscillator')
    finally:
        os.kill(oscillator.process.pid, signal.SIGCONT)
    status = statuses.latest('/sdof_oscillator')
    if status.level == DiagnosticStatus.STALE:
        assert 'not running?' in status.message and not status.values
    else:
        assert 'no sample on /sdof/state' in status.message or statuses.values(
            '/sdof_oscillator')['observed_natural_frequency'] == 'undefined'
    # Going on again, it is identified again.
    assert probe.spin_until(lambda: statuses.observed('/sdof_oscillator'), 60.0)
    for process in (diagnostics, oscillator):
        assert process.interrupt() == 0, process.stderr
