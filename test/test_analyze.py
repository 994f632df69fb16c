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
Real nodes recorded into rosbag2 files (mcap and sqlite3), then analyze run on them.

The recorder is what `ros2 bag record` is: serialized messages off the live topics, written
with their receive times. The expected values come from the model's closed form.
"""

import csv
import json
import math
from pathlib import Path
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import pytest
from rclpy.qos import DurabilityPolicy
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from ros_harness import BagRecorder
from ros_harness import NodeProcess
from ros_harness import Probe
from sdof_ros.analysis.bag import read_recording
from sdof_ros.physics.characteristics import FIELDS
from sdof_ros.physics.characteristics import MASS_DEPENDENT_FIELDS
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from std_msgs.msg import String
from std_srvs.srv import Trigger

BIN = Path(sys.executable).parent
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
TOPICS = {'/sdof/state': (JointState, QoSProfile(depth=1000)),
          '/diagnostics': (DiagnosticArray, QoSProfile(depth=100)),
          '/sdof/regime': (String, LATCHED)}
# omega_n = 10 rad/s, zeta = 0.05.
UNDERDAMPED = ['-p', 'mass:=1.0', '-p', 'stiffness:=100.0', '-p', 'damping:=1.0']


def analyze(*arguments):
    return subprocess.run([str(BIN / 'analyze'), *map(str, arguments)], capture_output=True,
                          text=True, timeout=120)


def report_of(*arguments):
    result = analyze(*arguments, '--json')
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


class ModelWatch:
    """Counts /diagnostics arrays, and notes when the diagnostics node knows the model."""

    def __init__(self, probe):
        self.arrays = 0
        self.known = False
        probe.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_array, 100)

    def _on_array(self, array):
        self.arrays += 1
        self.known |= any(status.name.startswith('sdof: ') and status.values
                          for status in array.status)


def record(directory, storage, oscillator_arguments, diagnostics_arguments=(),
           messages=800, real_time_factor=4.0, during=None):
    """Run diagnostics and oscillator; record TOPICS until the model and `messages` are in."""
    probe = Probe('sdof_test_recorder')
    bag = Path(directory) / f'bag_{storage}'
    processes = []
    try:
        processes.append(NodeProcess('diagnostics', (), list(diagnostics_arguments), directory))
        recorder = BagRecorder(probe, str(bag), TOPICS, storage)
        watch = ModelWatch(probe)
        processes.append(NodeProcess('oscillator', (), [
            '-p', 'rate:=100.0', '-p', f'real_time_factor:={real_time_factor}',
            *oscillator_arguments], directory))
        assert probe.spin_until(lambda: recorder.counts['/sdof/state'] > 0, 30.0), \
            processes[-1].stderr
        if during is not None:
            during(probe)
        # The recorder's own subscription has written every array the watch has seen.
        assert probe.spin_until(
            lambda: recorder.counts['/sdof/state'] >= messages and watch.known
            and recorder.counts['/diagnostics'] >= watch.arrays
            and recorder.counts['/sdof/regime'] > 0,
            60.0), (recorder.counts, processes[0].stderr)
        recorder.close()
        for process in reversed(processes):
            assert process.interrupt() == 0, process.stderr
    finally:
        for process in processes:
            process.stop()
        probe.close()
    return bag


@pytest.fixture(scope='module')
def underdamped_bag(tmp_path_factory):
    return record(tmp_path_factory.mktemp('underdamped'), 'mcap',
                  UNDERDAMPED + ['-p', 'initial_position:=0.1'])


def test_underdamped_recording_gives_back_the_model_within_one_percent(underdamped_bag):
    report = report_of(underdamped_bag)
    assert report['regime'] == 'underdamped'
    for method in ('arx', 'log_decrement'):
        estimate = report['methods'][method]
        assert estimate['natural_frequency'] == pytest.approx(10.0, rel=0.01), method
        assert estimate['damping_ratio'] == pytest.approx(0.05, rel=0.01), method
        assert estimate['spread']['damping_ratio'] is not None
    assert report['natural_frequency'] == pytest.approx(10.0, rel=0.01)
    assert report['damping_ratio'] == pytest.approx(0.05, rel=0.01)
    assert report['damped_frequency'] == pytest.approx(10.0 * math.sqrt(1 - 0.05 ** 2),
                                                       rel=0.01)
    assert report['log_decrement'] == pytest.approx(2 * math.pi * 0.05 / math.sqrt(1 - 0.0025),
                                                    rel=0.01)
    assert report['samples'] >= 800
    assert report['sample_time'] == pytest.approx(0.01, rel=1e-9)
    # Stored energy falls as exp(-2 zeta omega_n t) = exp(-t); in J, from the recorded m, k.
    assert report['energy']['unit'] == 'J'
    assert report['energy']['decay_rate'] == pytest.approx(1.0, rel=0.02)
    diagnostics = report['diagnostics']
    assert diagnostics['found'] and diagnostics['hardware_id'] == '/sdof_oscillator'
    assert diagnostics['model']['damping_ratio'] == pytest.approx(0.05, rel=1e-12)
    assert not diagnostics['mismatch'], diagnostics


def test_the_table_says_the_same(underdamped_bag):
    result = analyze(underdamped_bag)
    assert result.returncode == 0, result.stderr
    assert 'underdamped' in result.stdout
    assert 'recorded model /sdof_oscillator' not in result.stdout  # the status name is used
    assert 'agrees within 0.01' in result.stdout
    assert 'MISMATCH' not in result.stdout


def test_json_uses_the_key_names_of_describe(underdamped_bag, tmp_path):
    model = tmp_path / 'model.yaml'
    model.write_text('elements:\n  - {type: mass, value: 1.0}\n'
                     '  - {type: spring, value: 100.0}\n  - {type: damper, value: 1.0}\n')
    described = subprocess.run([str(BIN / 'describe'), str(model), '--json'],
                               capture_output=True, text=True, timeout=60)
    assert described.returncode == 0, described.stderr
    described = json.loads(described.stdout)
    report = report_of(underdamped_bag)
    for key in ('natural_frequency', 'damping_ratio', 'damped_frequency', 'log_decrement'):
        assert report[key] == pytest.approx(described[key], rel=0.01), key
    assert report['regime'] == described['regime']
    # One serialisation: analyze has describe's characteristics in describe's order, less
    # those that need the mass, which a motion does not give.
    assert [key for key in report if key in FIELDS] == [
        key for key in FIELDS if key not in MASS_DEPENDENT_FIELDS]
    assert [key for key in described if key in FIELDS] == list(FIELDS)
    for key in ('period', 'quality_factor'):
        assert report[key] == pytest.approx(described[key], rel=0.01), key
    # The /diagnostics recorded beside the motion say what describe says of the same system.
    # (The observed_* keys of the live identification change as the window fills; the model's
    # keys do not.)
    recorded = [s.values for s in read_recording(str(underdamped_bag)).statuses
                if s.name == 'sdof: /sdof_oscillator' and s.values][-1]
    assert [key for key in recorded if key in FIELDS] == list(FIELDS)
    for key in FIELDS:
        if key == 'poles':
            assert described[key] == [[float(recorded[f'pole_{i}_real']),
                                       float(recorded[f'pole_{i}_imag'])] for i in (1, 2)]
        elif isinstance(described[key], str):
            assert recorded[key] == described[key], key
        else:
            assert float(recorded[key]) == described[key], key


def test_plot_is_a_png_with_four_panels(underdamped_bag, tmp_path):
    from matplotlib import image
    png = tmp_path / 'analysis.png'
    result = analyze(underdamped_bag, '--plot', png)
    assert result.returncode == 0, result.stderr
    assert png.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    pixels = image.imread(str(png))[:, :, :3]
    height, width = pixels.shape[:2]
    assert (height, width) == (800, 1200)
    # Each quadrant holds a panel: drawn (non-white) pixels, and in more than one colour.
    for rows in (slice(40, height // 2), slice(height // 2, height)):
        for columns in (slice(0, width // 2), slice(width // 2, width)):
            quadrant = pixels[rows, columns].reshape(-1, 3)
            ink = quadrant[np.any(quadrant < 0.9, axis=1)]
            assert len(ink) > 0.02 * len(quadrant)
            assert len(np.unique(np.round(ink, 1), axis=0)) > 5


def test_csv_exports_the_samples(underdamped_bag, tmp_path):
    out = tmp_path / 'samples.csv'
    report = report_of(underdamped_bag, '--csv', out)
    with open(out, newline='') as stream:
        rows = list(csv.reader(stream))
    assert rows[0] == ['stamp_ns', 't', 'x', 'v', 'f', 'energy']
    assert len(rows) == report['samples'] + 1
    stamps = np.array([int(row[0]) for row in rows[1:]])
    assert set(np.diff(stamps)) == {10_000_000}  # the simulation grid, 100 Hz
    assert float(rows[1][1]) == 0.0


def test_the_regime_topic_is_recorded(underdamped_bag):
    from rosbags.highlevel import AnyReader
    with AnyReader([underdamped_bag]) as reader:
        connections = [c for c in reader.connections if c.topic == '/sdof/regime']
        regimes = [reader.deserialize(raw, c.msgtype).data
                   for c, _, raw in reader.messages(connections=connections)]
    assert regimes == ['underdamped']


def test_wrong_message_type_is_refused(underdamped_bag):
    result = analyze(underdamped_bag, '--topic', '/sdof/regime')
    assert result.returncode == 1
    assert 'carries std_msgs/msg/String, not sensor_msgs/msg/JointState' in result.stderr
    assert 'Traceback' not in result.stderr


def test_overdamped_recording_sqlite3(tmp_path):
    # m = 1, k = 1, c = 2.5: zeta = 1.25, poles -0.5 and -2 1/s.
    bag = record(tmp_path, 'sqlite3', ['-p', 'mass:=1.0', '-p', 'stiffness:=1.0',
                                       '-p', 'damping:=2.5', '-p', 'initial_position:=0.1'],
                 messages=600, real_time_factor=2.0)
    assert (bag / 'bag_sqlite3.db3').exists()
    report = report_of(bag)
    assert report['regime'] == 'overdamped'
    assert report['damping_ratio'] == pytest.approx(1.25, rel=0.01)
    assert sorted(pole[0] for pole in report['poles']) == pytest.approx([-2.0, -0.5], rel=0.01)
    assert 'error' in report['methods']['log_decrement']
    assert not report['diagnostics']['mismatch']


def test_undamped_recording(tmp_path):
    bag = record(tmp_path, 'mcap', ['-p', 'mass:=1.0', '-p', 'stiffness:=100.0',
                                    '-p', 'damping:=0.0', '-p', 'initial_position:=0.1'])
    report = report_of(bag)
    assert report['regime'] == 'undamped'
    assert report['stability'] == 'marginally_stable'
    assert report['natural_frequency'] == pytest.approx(10.0, rel=1e-6)
    assert abs(report['methods']['log_decrement']['damping_ratio']) < 1e-6
    assert not report['diagnostics']['mismatch']


def test_a_force_step_identifies_mass_stiffness_and_damping(tmp_path):
    # At rest, then a force of 2 N held for ever: x settles at F/k = 0.02 m.
    def push(probe):
        publisher = probe.node.create_publisher(Float64, '/sdof/force', 10)
        assert probe.spin_until(lambda: publisher.get_subscription_count() > 0, 30.0)
        probe.spin_for(0.2)
        publisher.publish(Float64(data=2.0))

    bag = record(tmp_path, 'sqlite3', UNDERDAMPED + ['-p', 'force_timeout:=0.0'],
                 messages=1000, during=push)
    report = report_of(bag)
    assert report['equivalent_mass'] == pytest.approx(1.0, rel=0.01)
    assert report['equivalent_stiffness'] == pytest.approx(100.0, rel=0.01)
    assert report['equivalent_damping'] == pytest.approx(1.0, rel=0.01)
    # The motion after the step is free about the static deflection.
    assert report['methods']['log_decrement']['damping_ratio'] == pytest.approx(0.05, rel=0.01)


def test_a_model_that_disagrees_with_the_motion_is_flagged(tmp_path):
    # The diagnostics node reports its own k = 150 while the oscillator runs k = 100.
    bag = record(tmp_path, 'mcap', UNDERDAMPED + ['-p', 'initial_position:=0.1'],
                 diagnostics_arguments=['-p', "target_node:=''", '-p', 'mass:=1.0',
                                        '-p', 'stiffness:=150.0', '-p', 'damping:=1.0'])
    report = report_of(bag)
    assert report['diagnostics']['mismatch']
    assert set(report['diagnostics']['mismatches']) == {'natural_frequency', 'damping_ratio'}
    result = analyze(bag, '--fail-on-mismatch')
    assert result.returncode == 3
    assert 'MISMATCH with sdof: /sdof_diagnostics' in result.stdout
    # omega_n differs by 22 %, zeta by 18 %: within a tolerance of 0.25 they agree.
    loose = report_of(bag, '--tolerance', '0.25')['diagnostics']
    assert (loose['mismatch'], loose['tolerance']) == (False, 0.25)


@pytest.fixture(scope='module')
def simulated_bag(tmp_path_factory):
    bag = tmp_path_factory.mktemp('simulated') / 'long'
    result = subprocess.run(
        [str(BIN / 'simulate'), '--mass', '2', '--stiffness', '50', '--damping', '0.4',
         '--initial-position', '0.05', '--duration', '300', '--rate', '100',
         '--output', str(bag)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return bag


def test_long_bag_shows_progress_and_matches_the_model_closely(simulated_bag):
    # 30001 messages: read with progress on standard error; exact samples, tight figures.
    result = analyze(simulated_bag, '--json')
    assert result.returncode == 0, result.stderr
    assert 'analyze: read 30001 of 30001 messages (100 %)' in result.stderr
    assert result.stderr.count('analyze: read') == 10
    report = json.loads(result.stdout)
    assert report['natural_frequency'] == pytest.approx(5.0, rel=1e-9)
    assert report['damping_ratio'] == pytest.approx(0.4 / (2 * 10.0), rel=1e-9)
    assert not report['diagnostics']['found']
    assert 'analyze: read' not in analyze(simulated_bag, '--quiet').stderr


def test_damping_tolerance_decides_what_counts_as_undamped(simulated_bag):
    # zeta = 0.02: underdamped by default (tolerance 1e-3), undamped within 0.05.
    assert report_of(simulated_bag, '--quiet')['regime'] == 'underdamped'
    loose = report_of(simulated_bag, '--quiet', '--damping-tolerance', '0.05')
    assert (loose['regime'], loose['damping_ratio']) == ('undamped', 0.0)


def test_mcap_file_itself_can_be_given(simulated_bag):
    [mcap] = simulated_bag.glob('*.mcap')
    assert report_of(mcap)['natural_frequency'] == pytest.approx(5.0, rel=1e-9)


@pytest.mark.parametrize('arguments, message', [
    (['{tmp}/nothing'], 'no such bag'),
    (['{bag}', '--topic', '/nope'],
     'no topic /nope; the bag has: /sdof/state (sensor_msgs/msg/JointState)'),
    (['{bag}', '--joint', 'elbow'], "no joint 'elbow' in /sdof/state; its joints: sdof"),
    (['{tmp}/junk.mcap'], 'not a readable rosbag2'),
    (['{rest}'], 'too little motion to identify anything'),
])
def test_errors_say_what_is_wrong(simulated_bag, tmp_path, arguments, message):
    (tmp_path / 'junk.mcap').write_text('not a bag')
    rest = tmp_path / 'rest'
    if '{rest}' in arguments:  # at rest at the equilibrium, no force: nothing moves
        made = subprocess.run([str(BIN / 'simulate'), '--mass', '1', '--stiffness', '1',
                               '--initial-position', '0', '--duration', '1',
                               '--output', str(rest)],
                              capture_output=True, text=True, timeout=60)
        assert made.returncode == 0, made.stderr
    arguments = [a.format(tmp=tmp_path, bag=simulated_bag, rest=rest) for a in arguments]
    result = analyze(*arguments)
    assert result.returncode == 1
    assert message in result.stderr
    assert result.stderr.count('\n') == 1 and result.stderr.startswith('error: ')


def test_joint_chooses_one_of_several(tmp_path):
    # A robot-style joint_states bag: 'base' stands still, 'spring' swings at 10 rad/s.
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import get_typestore
    from rosbags.typesys import Stores
    store = get_typestore(Stores.ROS2_JAZZY)
    joint_state = store.types['sensor_msgs/msg/JointState']
    header = store.types['std_msgs/msg/Header']
    time_type = store.types['builtin_interfaces/msg/Time']
    bag = tmp_path / 'joints'
    with Writer(bag, version=8) as writer:
        connection = writer.add_connection('/joint_states', joint_state.__msgtype__,
                                           typestore=store)
        for k in range(1001):
            ns = k * 10_000_000
            swing = 0.1 * math.exp(-0.5 * k / 100) * math.cos(9.987492177719888 * k / 100)
            message = joint_state(
                header=header(stamp=time_type(sec=ns // 10 ** 9, nanosec=ns % 10 ** 9),
                              frame_id=''),
                name=['base', 'spring'], position=np.array([0.0, swing]),
                velocity=np.array([]), effort=np.array([]))
            writer.write(connection, ns, store.serialize_cdr(message, joint_state.__msgtype__))
    report = report_of(bag, '--topic', '/joint_states', '--joint', 'spring')
    assert report['joint'] == 'spring'
    assert report['natural_frequency'] == pytest.approx(10.0, rel=1e-6)
    assert report['damping_ratio'] == pytest.approx(0.05, rel=1e-6)
    assert report['energy']['unit'] == 'J/kg'  # no velocity recorded: differentiated
    first_joint = analyze(bag, '--topic', '/joint_states')
    assert first_joint.returncode == 1
    assert 'too little motion' in first_joint.stderr


# A stepped-sine sweep of the lightly damped UNDERDAMPED system (zeta = 0.05), 0.9 to 2.4 Hz
# across omega_n / 2 pi = 1.59 Hz, 9 frequencies of 5 s each (not settled near resonance:
# the transient lives 1 / (zeta omega_n) = 2 s), switched on at 0.25 s.
SWEEP = {'mass': 1.0, 'stiffness': 100.0, 'damping': 1.0, 'start': 0.9, 'stop': 2.4,
         'steps': 9, 'dwell': 5.0, 'amplitude': 2.0, 'start_time': 0.25}


def receptance(m, k, c, frequency):
    """Return (|H|, lag) of H(i w) = 1 / (k - m w^2 + i c w), in closed form."""
    w = 2.0 * math.pi * frequency
    return 1.0 / math.hypot(k - m * w * w, c * w), math.atan2(c * w, k - m * w * w)


@pytest.fixture(scope='module')
def sweep_bag(tmp_path_factory):
    bag = tmp_path_factory.mktemp('sweep') / 'sweep'
    s = SWEEP
    result = subprocess.run(
        [str(BIN / 'simulate'), '--mass', str(s['mass']), '--stiffness', str(s['stiffness']),
         '--damping', str(s['damping']), '--initial-position', '0.0', '--excitation', 'sweep',
         '--amplitude', str(s['amplitude']), '--start-time', str(s['start_time']),
         '--sweep-start', str(s['start']), '--sweep-stop', str(s['stop']),
         '--sweep-steps', str(s['steps']), '--sweep-dwell', str(s['dwell']),
         '--duration', str(s['start_time'] + s['steps'] * s['dwell'] + 1.0), '--rate', '100',
         '--output', str(bag)], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return bag


@pytest.fixture(scope='module')
def sweep_report(sweep_bag):
    return report_of(sweep_bag, '--frf')


def test_a_simulated_sweep_gives_the_closed_form_frequency_response(sweep_bag, sweep_report):
    points = sweep_report['frf']
    # The frequencies come from the recorded effort, and are the sweep's.
    assert [p['frequency_hz'] for p in points] == pytest.approx(
        np.geomspace(SWEEP['start'], SWEEP['stop'], SWEEP['steps']), rel=1e-9)
    m, k, c = SWEEP['mass'], SWEEP['stiffness'], SWEEP['damping']
    for point in points:
        magnitude, phase = receptance(m, k, c, point['frequency_hz'])
        assert point['magnitude'] == pytest.approx(magnitude, rel=1e-3), point
        assert point['phase'] == pytest.approx(phase, abs=1e-3), point
        assert point['force_amplitude'] == pytest.approx(SWEEP['amplitude'], rel=1e-9)
        # simulate records no /diagnostics: no model to put beside them.
        assert (point['model_magnitude'], point['model_phase']) == (None, None)
    # Without --frf the report has no frf at all, and the rest is the same.
    without = report_of(sweep_bag)
    assert without == {key: value for key, value in sweep_report.items() if key != 'frf'}


def test_the_frf_table_and_the_bode_diagram(sweep_bag, sweep_report, tmp_path):
    from matplotlib import image
    png = tmp_path / 'bode.png'
    result = analyze(sweep_bag, '--frf', '--plot', png)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    header = lines.index(next(line for line in lines if line.startswith('frequency (Hz)')))
    assert lines[header].split('  ')[0] == 'frequency (Hz)'
    assert 'model phase (rad)' in lines[header]
    # A row per frequency: the JSON's numbers to six digits, and no model to compare with.
    rows = [line.split() for line in lines[header + 1:header + 1 + SWEEP['steps']]]
    points = sweep_report['frf']
    assert rows == [[f'{p[name]:.6g}' for name in ('frequency_hz', 'magnitude', 'phase')]
                    + ['-', '-'] for p in points]
    assert lines[header + 1 + SWEEP['steps']].startswith('largest measured magnitude')
    # The figure grows a third row, the Bode diagram: magnitude and phase, each drawn.
    pixels = image.imread(str(png))[:, :, :3]
    assert pixels.shape[:2] == (1200, 1200)
    for columns in (slice(0, 600), slice(600, 1200)):
        panel = pixels[820:1200, columns].reshape(-1, 3)
        ink = panel[np.any(panel < 0.9, axis=1)]
        assert len(ink) > 0.02 * len(panel)
        assert len(np.unique(np.round(ink, 1), axis=0)) > 5


def test_frf_of_a_record_without_a_sweep_is_an_error(simulated_bag):
    result = analyze(simulated_bag, '--frf', '--quiet')
    assert result.returncode == 1
    assert result.stderr.startswith('error: no frequency response: the recorded effort has no '
                                    'sinusoidal dwell')
    assert result.stderr.count('\n') == 1


def test_a_recorded_sweep_of_the_node_beside_its_model(tmp_path):
    # The live node, its /diagnostics giving the model: three dwells of 3 s around resonance,
    # from 2 s after a reset made once the recorder hears the node, so that the recording
    # holds them all however late the recorder joined.
    def reset(probe):
        assert probe.call(Trigger, '/sdof/reset', Trigger.Request()).success

    bag = record(tmp_path, 'mcap', UNDERDAMPED + [
        '-p', 'excitation.type:=sweep', '-p', 'excitation.amplitude:=1.0',
        '-p', 'excitation.start_time:=2.0', '-p', 'excitation.sweep_start:=1.3',
        '-p', 'excitation.sweep_stop:=1.9', '-p', 'excitation.sweep_steps:=3',
        '-p', 'excitation.sweep_dwell:=3.0'], messages=1500, real_time_factor=6.0,
        during=reset)
    points = report_of(bag, '--frf')['frf']
    assert [p['frequency_hz'] for p in points] == pytest.approx(
        np.geomspace(1.3, 1.9, 3), rel=1e-9)
    for point in points:
        magnitude, phase = receptance(1.0, 100.0, 1.0, point['frequency_hz'])
        assert point['magnitude'] == pytest.approx(magnitude, rel=1e-3), point
        assert point['phase'] == pytest.approx(phase, abs=1e-3), point
        assert point['model_magnitude'] == pytest.approx(magnitude, rel=1e-12)
        assert point['model_phase'] == pytest.approx(phase, rel=1e-12)
