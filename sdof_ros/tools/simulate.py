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
The simulate executable: run a model offline and write CSV or a rosbag2 (mcap).

    ros2 run sdof_ros simulate lever.yaml --duration 10 --rate 1000 --output lever_bag
    ros2 run sdof_ros simulate --mass 1 --stiffness 100 --excitation harmonic --amplitude 2
        --frequency 1.5 --duration 20 --output response.csv

A bag is written as a rosbag2 directory with mcap storage.
"""

import argparse
import csv
from pathlib import Path
import sys
import time

from sdof_ros.interface.model_files import resolve_model_path
from sdof_ros.interface.parameters import MAX_RATE_HZ
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.excitation import EXCITATION_TYPES
from sdof_ros.physics.excitation import WAVEFORMS
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.offline import RESPONSE_COLUMNS
from sdof_ros.physics.system import SdofSystem
from sdof_ros.realtime.clock import SimulationClock


def _numbers(text):
    return tuple(float(part) for part in text.split(',') if part.strip())


def parser():
    """Return the argument parser of simulate."""
    p = argparse.ArgumentParser(prog='simulate', description=(
        'Simulate the SDOF oscillator offline, exactly, and write CSV or a rosbag2 (mcap) of '
        'the sdof/state JointState messages the node would publish.'))
    p.add_argument('model', nargs='?', help='model file, or the name of an installed example')
    p.add_argument('--mass', type=float, help='kg (kg*m^2); instead of a model file')
    p.add_argument('--stiffness', type=float, help='N/m (N*m/rad)')
    p.add_argument('--damping', type=float, default=0.0, help='N*s/m (N*m*s/rad)')
    p.add_argument('--duration', type=float, required=True, help='simulated seconds')
    p.add_argument('--rate', type=float, default=100.0, help='steps per second (Hz)')
    p.add_argument('--initial-position', type=float, default=0.0)
    p.add_argument('--initial-velocity', type=float, default=0.0)
    p.add_argument('--excitation', choices=EXCITATION_TYPES, default='none')
    p.add_argument('--amplitude', type=float, default=0.0)
    p.add_argument('--frequency', type=float, default=1.0, help='Hz')
    p.add_argument('--phase', type=float, default=0.0, help='rad')
    p.add_argument('--offset', type=float, default=0.0)
    p.add_argument('--start-time', type=float, default=0.0, help='s')
    p.add_argument('--waveform', choices=WAVEFORMS, default='square')
    p.add_argument('--harmonics', type=int, default=5)
    p.add_argument('--fourier-cosine', type=_numbers, default=(), help='a_1,a_2,...')
    p.add_argument('--fourier-sine', type=_numbers, default=(), help='b_1,b_2,...')
    p.add_argument('--impulse', type=float, default=0.0, help='N*s')
    p.add_argument('--period', type=float, default=0.0, help='impulse repeat period, s')
    p.add_argument('--joint-name', default='sdof')
    p.add_argument('--topic', default='/sdof/state')
    p.add_argument('--output', required=True,
                   help='a .csv file, - for CSV on standard output, or a rosbag2 directory '
                        '(mcap storage) to create')
    return p


def _system(options):
    if options.model:
        return load_model(resolve_model_path(options.model)).system()
    if options.mass is None or options.stiffness is None:
        raise ValueError('give a model file, or --mass and --stiffness')
    return SdofSystem(options.mass, options.stiffness, options.damping)


def write_csv(rows, stream):
    """Write the rows with a header line, at full double precision."""
    writer = csv.writer(stream, lineterminator='\n')
    writer.writerow(RESPONSE_COLUMNS)
    for row in rows:
        writer.writerow([repr(float(value)) for value in row])


def write_bag(rows, path, rate, joint_name, topic):
    """Write sdof/state JointState messages, stamped on the simulation grid, to an mcap bag."""
    import numpy as np
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer
    from rosbags.typesys import get_typestore
    from rosbags.typesys import Stores
    typestore = get_typestore(Stores.ROS2_JAZZY)
    joint_state = typestore.types['sensor_msgs/msg/JointState']
    header = typestore.types['std_msgs/msg/Header']
    stamp = typestore.types['builtin_interfaces/msg/Time']
    clock = SimulationClock(0, rate)
    with Writer(path, version=8, storage_plugin=StoragePlugin.MCAP) as writer:
        connection = writer.add_connection(topic, joint_state.__msgtype__, typestore=typestore)
        for index, row in enumerate(rows):
            ns = clock.stamp_ns(index)
            message = joint_state(
                header=header(stamp=stamp(sec=ns // 10 ** 9, nanosec=ns % 10 ** 9),
                              frame_id=''),
                name=[joint_name], position=np.array([row[1]]), velocity=np.array([row[2]]),
                effort=np.array([row[4]]))
            writer.write(connection, ns, typestore.serialize_cdr(message,
                                                                 joint_state.__msgtype__))


def main(argv=None):
    """Run the simulation; exit 1 with a one-line reason on bad input."""
    options = parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        if not 0.0 < options.rate <= MAX_RATE_HZ:
            raise ValueError(f'--rate must be > 0 and <= {MAX_RATE_HZ:g} Hz')
        if not options.duration > 0.0:
            raise ValueError('--duration must be > 0 s')
        system = _system(options)
        excitation = Excitation(
            kind=options.excitation, amplitude=options.amplitude,
            frequency=options.frequency, phase=options.phase, offset=options.offset,
            start_time=options.start_time, waveform=options.waveform,
            harmonics=options.harmonics, fourier_cosine=options.fourier_cosine,
            fourier_sine=options.fourier_sine, impulse=options.impulse, period=options.period)
    except (ModelError, ValueError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 1
    steps = round(options.duration * options.rate)
    began = time.perf_counter()
    rows = exact_response(system, 1.0 / options.rate, steps, options.initial_position,
                          options.initial_velocity, excitation)
    elapsed = time.perf_counter() - began
    if options.output == '-':
        write_csv(rows, sys.stdout)
    elif options.output.endswith('.csv'):
        with open(options.output, 'w', encoding='utf-8') as stream:
            write_csv(rows, stream)
    else:
        if Path(options.output).exists():
            print(f'error: {options.output} exists; rosbag2 will not overwrite a bag',
                  file=sys.stderr)
            return 1
        write_bag(rows, options.output, options.rate, options.joint_name, options.topic)
    print(f'{steps} steps in {elapsed:.3f} s ({steps / elapsed:.0f} steps/s)', file=sys.stderr)
    return 0
