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
    ros2 run sdof_ros simulate --excitation table --table triangle_pulse.csv --amplitude 50
        --duration 5 --output pulse.csv

Every oscillator parameter that means something offline is an option, with the node's default
and rule (they come from the same table); a model file wins over --mass, --stiffness and
--damping, as the node's model_file does, and a force table (--table) is found as the node's
excitation.table is. A bag is written as a rosbag2 directory with mcap storage.
"""

import argparse
import csv
import math
from pathlib import Path
import sys
import time

from sdof_ros.interface.model_files import resolve_model_path
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import STATE_TOPIC
from sdof_ros.interface.parameter_spec import validate
from sdof_ros.interface.parameters import check_oscillator
from sdof_ros.interface.parameters import command_line_options
from sdof_ros.interface.parameters import excitation_from
from sdof_ros.interface.parameters import load_excitation_table
from sdof_ros.interface.parameters import OFFLINE_PARAMETERS
from sdof_ros.interface.parameters import system_from
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.offline import RESPONSE_COLUMNS
from sdof_ros.realtime.clock import SimulationClock

_METAVARS = {float: 'X', int: 'N', str: 'TEXT', bool: 'BOOL', list: 'X1,X2,...'}


def _add_parameter_option(p, spec):
    # Values are read as text and checked after parsing, so that a bad one is reported with
    # the node's message and exit status 1 rather than argparse's usage text and 2.
    help_text = (f'{spec.description}; {spec.describe_rule()}; parameter {spec.name}, '
                 f'default {spec.as_text(spec.default) or "empty"}')
    p.add_argument(*command_line_options(spec), dest=spec.name, type=spec.from_text,
                   default=spec.default, metavar=_METAVARS[spec.kind],
                   help=help_text.replace('%', '%%'))


def parser():
    """
    Return the argument parser of simulate.

    Returns
    -------
    argparse.ArgumentParser
        An option per offline parameter (dest: the parameter name, default: its default),
        plus the model file, --duration, --topic and --output.

    """
    p = argparse.ArgumentParser(prog='simulate', description=(
        'Simulate the SDOF oscillator offline, exactly, and write CSV or a rosbag2 (mcap) of '
        'the sdof/state JointState messages the node would publish.'))
    p.add_argument('model', nargs='?', help=(
        'model file, or the name of an installed example; wins over --mass, --stiffness and '
        '--damping'))
    for spec in OFFLINE_PARAMETERS:
        _add_parameter_option(p, spec)
    p.add_argument('--duration', type=float, required=True, help='simulated seconds')
    p.add_argument('--topic', default=absolute(STATE_TOPIC),
                   help='topic of the JointState messages in a bag (default %(default)s)')
    p.add_argument('--output', required=True,
                   help='a .csv file, - for CSV on standard output, or a rosbag2 directory '
                        '(mcap storage) to create')
    return p


def parameter_values(options, model=None, table=None):
    """
    Return the oscillator parameter set the parsed options give, checked as the node does.

    Parameters
    ----------
    options : argparse.Namespace
        From parser().
    model : EquivalentModel, optional
        A reduced model file, whose mass, stiffness and damping replace the options'.
    table : ForceTable, optional
        The force table the excitation.table option names, already loaded.

    Returns
    -------
    dict
        Parameter name to value, for every one of OFFLINE_PARAMETERS.

    Raises
    ------
    ValueError
        With the reason of the first broken rule, naming the parameter.

    """
    values = {spec.name: spec.coerce(vars(options)[spec.name]) for spec in OFFLINE_PARAMETERS}
    reason = validate(OFFLINE_PARAMETERS, values)
    if reason is None and model is not None:
        # The node sets a model's coefficients through its parameters, which check them again.
        values.update(mass=model.mass, stiffness=model.stiffness, damping=model.damping)
        reason = validate(OFFLINE_PARAMETERS, values)
    if reason is None:
        reason = check_oscillator(values, table)
    if reason is not None:
        raise ValueError(reason)
    return values


def write_csv(rows, stream):
    """
    Write the rows with a header line, at full double precision.

    Parameters
    ----------
    rows : numpy.ndarray
        From exact_response, in the order of RESPONSE_COLUMNS.
    stream : file
        A text stream to write to.

    """
    writer = csv.writer(stream, lineterminator='\n')
    writer.writerow(RESPONSE_COLUMNS)
    for row in rows:
        writer.writerow([repr(float(value)) for value in row])


def write_bag(rows, path, rate, joint_name, topic):
    """
    Write sdof/state JointState messages, stamped on the simulation grid, to an mcap bag.

    Parameters
    ----------
    rows : numpy.ndarray
        From exact_response, in the order of RESPONSE_COLUMNS.
    path : str
        The rosbag2 directory to create.
    rate : float
        Steps per second (Hz): message k is stamped k/rate s after 0.
    joint_name : str
        JointState.name of every message.
    topic : str
        The topic the messages are recorded on.

    """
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
    """
    Run the simulation and write its output.

    Parameters
    ----------
    argv : list of str, optional
        The command line after the program name; by default sys.argv[1:].

    Returns
    -------
    int
        The exit status: 0, or 1 with a one-line reason on standard error for bad input.

    """
    options = parser().parse_args(sys.argv[1:] if argv is None else argv)
    try:
        model = load_model(resolve_model_path(options.model)) if options.model else None
        # ForceTableError is a ValueError: `error: <file>: <reason>`.
        table = load_excitation_table(vars(options)['excitation.table'])
        values = parameter_values(options, model, table)
        if not (options.duration > 0.0 and math.isfinite(options.duration)):
            raise ValueError('--duration must be finite and > 0 s')
    except (ModelError, ValueError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 1
    rate = values['rate']
    steps = round(options.duration * rate)
    began = time.perf_counter()
    try:
        rows = exact_response(system_from(values), 1.0 / rate, steps,
                              values['initial_position'], values['initial_velocity'],
                              excitation_from(values, table), values['state_limit'])
    except MemoryError:
        print(f'error: {steps + 1} rows (--duration x --rate) do not fit in memory',
              file=sys.stderr)
        return 1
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
        write_bag(rows, options.output, rate, values['joint_name'], options.topic)
    done = len(rows) - 1
    print(f'{done} steps in {elapsed:.3f} s ({done / elapsed:.0f} steps/s)', file=sys.stderr)
    if done < steps:
        # Written up to the last state inside the bound, as the node stops there too.
        print(f'error: the motion diverged: |q| passed state_limit {values["state_limit"]:g} '
              f'at t = {(done + 1) / rate:.6g} s; the output ends at the last state inside it',
              file=sys.stderr)
        return 1
    return 0
