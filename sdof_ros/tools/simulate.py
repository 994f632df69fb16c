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
The simulate executable: run a model offline and write CSV, NumPy, MATLAB or a rosbag2 (mcap).

    ros2 run sdof_ros simulate lever.yaml --duration 10 --rate 1000 --output lever_bag
    ros2 run sdof_ros simulate --mass 1 --stiffness 100 --excitation harmonic --amplitude 2
        --frequency 1.5 --duration 20 --output response.csv
    ros2 run sdof_ros simulate --excitation table --table triangle_pulse.csv --amplitude 50
        --duration 5 --output pulse.csv

Every oscillator parameter that means something offline is an option, with the node's default
and rule (they come from the same table); a model file wins over --mass, --stiffness and
--damping, as the node's model_file does, and a force table (--table) is found as the node's
excitation.table is. A bag is written as a rosbag2 directory with mcap storage.

CSV and bags are written while the response is computed, a chunk at a time, in bounded memory;
.npz and .mat hold the whole response in memory and are written at the end, to a temporary file
renamed into place. Each kind has a largest number of steps (MAX_STEPS), refused before any
work. Ctrl-C (SIGINT) or SIGTERM stops the run between two chunks: the output keeps the whole
rows computed so far and simulate exits with 130 (143 for SIGTERM).
"""

import argparse
import math
import os
from pathlib import Path
import signal
import sys
import threading
import time

import numpy as np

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
from sdof_ros.physics.offline import CHUNK_ROWS
from sdof_ros.physics.offline import RESPONSE_COLUMNS
from sdof_ros.physics.recurrence import BlockResponse
from sdof_ros.realtime.clock import SimulationClock

_METAVARS = {float: 'X', int: 'N', str: 'TEXT', bool: 'BOOL', list: 'X1,X2,...'}
# The most steps (--duration x --rate) an output may hold. CSV (about 200 bytes a row) and bags
# are streamed: the limit keeps a mistyped duration from filling the disk (some 20 GB of CSV).
# .npz and .mat are built in memory, 72 bytes a row: 1.4 GB at the limit.
MAX_STEPS = {'csv': 100_000_000, 'bag': 100_000_000, 'npz': 20_000_000, 'mat': 20_000_000}
EXIT_INTERRUPTED = {signal.SIGINT: 130, signal.SIGTERM: 143}
# A terminal shows a progress bar for runs longer than this, in s.
_PROGRESS_AFTER = 1.0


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
        'Simulate the SDOF oscillator offline, exactly, and write CSV, NumPy (.npz), MATLAB '
        '(.mat) or a rosbag2 (mcap) of the sdof/state JointState messages the node would '
        'publish.'), epilog=(
        f'Limits: at most {MAX_STEPS["csv"]:,} steps (--duration x --rate) to CSV or a bag, '
        f'which are written as they are computed, and {MAX_STEPS["npz"]:,} to .npz or .mat, '
        'which are built in memory (72 bytes a step); a longer run is refused with exit '
        'status 1. Ctrl-C or SIGTERM stops a run and leaves a readable output with the rows '
        'computed so far (exit status 130, or 143 for SIGTERM).'))
    p.add_argument('model', nargs='?', help=(
        'model file, or the name of an installed example; wins over --mass, --stiffness and '
        '--damping'))
    for spec in OFFLINE_PARAMETERS:
        _add_parameter_option(p, spec)
    p.add_argument('--duration', type=float, required=True, help='simulated seconds')
    p.add_argument('--topic', default=absolute(STATE_TOPIC),
                   help='topic of the JointState messages in a bag (default %(default)s)')
    p.add_argument('--output', default='-',
                   help='a .csv file, - (the default) for CSV on standard output, a .npz '
                        '(NumPy: one array per CSV column) or .mat (MATLAB and Octave: one '
                        'column vector per CSV column) file, or a rosbag2 directory (mcap '
                        'storage) to create')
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


def output_kind(output):
    """
    Return the kind of output an --output value names.

    Parameters
    ----------
    output : str
        The --output value.

    Returns
    -------
    str
        'csv' (a .csv file or -), 'npz', 'mat', or 'bag' (a rosbag2 directory) for the rest.

    """
    if output == '-':
        return 'csv'
    suffix = Path(output).suffix.lower()
    return {'.csv': 'csv', '.npz': 'npz', '.mat': 'mat'}.get(suffix, 'bag')


def csv_lines(rows):
    """
    Return rows as CSV lines at full double precision (the shortest text that reads back).

    Parameters
    ----------
    rows : numpy.ndarray
        From exact_response, in the order of RESPONSE_COLUMNS.

    Returns
    -------
    str
        One line per row, each ended by a newline.

    """
    line = ','.join(['%r'] * len(RESPONSE_COLUMNS)) + '\n'
    return ''.join([line % tuple(row) for row in rows.tolist()])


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
    stream.write(','.join(RESPONSE_COLUMNS) + '\n')
    stream.write(csv_lines(rows))


class _Interruption:
    """SIGINT and SIGTERM noted rather than raised, so that a chunk is never cut in half."""

    def __init__(self):
        self.signum = None
        self._previous = {}

    def __enter__(self):
        # Only the main thread may set handlers; main() run from another thread keeps Python's.
        if threading.current_thread() is threading.main_thread():
            for signum in EXIT_INTERRUPTED:
                self._previous[signum] = signal.signal(signum, self._note)
        return self

    def __exit__(self, *exc_info):
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)

    def _note(self, signum, frame):
        self.signum = signum
        # A second signal is not waited for: it stops at once, as without this handler.
        for other, handler in self._previous.items():
            signal.signal(other, handler)


class _Progress:
    """A progress bar on a terminal's standard error, for runs that last."""

    def __init__(self, total, stream=sys.stderr):
        self._total, self._stream = total, stream
        self._shown = False
        self._enabled = stream.isatty()
        self._began = self._last = time.monotonic()

    def update(self, done):
        now = time.monotonic()
        if not self._enabled or now - self._began < _PROGRESS_AFTER or now - self._last < 0.2:
            return
        self._last, self._shown = now, True
        share = done / self._total
        bar = '#' * round(30 * share)
        self._stream.write(f'\rsimulate: [{bar:<30}] {100 * share:5.1f} % '
                           f'({done:,} of {self._total:,} rows)')
        self._stream.flush()

    def close(self):
        if self._shown:
            self._stream.write('\r\033[K')
            self._stream.flush()


class _CsvOutput:
    """CSV to a file or standard output, written chunk by chunk."""

    def __init__(self, output):
        self.name = 'standard output' if output == '-' else output
        self._stream = sys.stdout if output == '-' else open(output, 'w', encoding='utf-8')
        self._owned = output != '-'
        self._stream.write(','.join(RESPONSE_COLUMNS) + '\n')

    def write(self, rows, first):
        self._stream.write(csv_lines(rows))

    def close(self):
        self._stream.flush()
        if self._owned:
            self._stream.close()

    abort = close


class _BagOutput:
    """sdof/state JointState messages, stamped on the simulation grid, in an mcap bag."""

    def __init__(self, path, rate, joint_name, topic):
        from rosbags.rosbag2 import StoragePlugin
        from rosbags.rosbag2 import Writer
        from rosbags.typesys import get_typestore
        from rosbags.typesys import Stores
        self.name = path
        typestore = get_typestore(Stores.ROS2_JAZZY)
        self._typestore, self._joint_name = typestore, joint_name
        self._type = typestore.types['sensor_msgs/msg/JointState']
        self._clock = SimulationClock(0, rate)
        self._writer = Writer(path, version=8, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connection = self._writer.add_connection(topic, self._type.__msgtype__,
                                                       typestore=typestore)
        self._template = _MessageTemplate(typestore, joint_name)

    def write(self, rows, first):
        write, connection, clock = self._writer.write, self._connection, self._clock
        for index, data in enumerate(self._template.messages(rows, first, clock), first):
            write(connection, clock.stamp_ns(index), data)

    def close(self):
        self._writer.close()

    abort = close


class _MessageTemplate:
    """
    The serialized JointState of one joint, with the stamp and the numbers patched per row.

    A one-joint JointState has a fixed layout once its name is fixed, so it is serialized once
    with sentinel values, and the messages of a chunk are copies with their fields set by
    numpy: the bytes rosbags would serialize, without a message object per row.
    """

    _SECONDS, _NANOSECONDS = 0x01C0_C1F5, 0x02C0_C1F6
    _NUMBERS = (-1.2345678901234567e-300, -2.3456789012345678e-300, -3.4567890123456789e-300)

    def __init__(self, typestore, joint_name):
        joint_state = typestore.types['sensor_msgs/msg/JointState']
        header = typestore.types['std_msgs/msg/Header']
        stamp = typestore.types['builtin_interfaces/msg/Time']

        def serialize(sec, nanosec, numbers):
            message = joint_state(
                header=header(stamp=stamp(sec=sec, nanosec=nanosec), frame_id=''),
                name=[joint_name], position=np.array(numbers[:1]),
                velocity=np.array(numbers[1:2]), effort=np.array(numbers[2:]))
            return bytes(typestore.serialize_cdr(message, joint_state.__msgtype__))

        self._serialize = serialize
        data = serialize(self._SECONDS, self._NANOSECONDS, self._NUMBERS)
        order = '<' if data[1] == 1 else '>'
        raw = np.frombuffer(data, np.uint8)
        fields = [('sec', order + 'i4', np.array(self._SECONDS, order + 'i4')),
                  ('nanosec', order + 'u4', np.array(self._NANOSECONDS, order + 'u4'))]
        fields += [(name, order + 'f8', np.array(value, order + 'f8'))
                   for name, value in zip(('position', 'velocity', 'effort'), self._NUMBERS)]
        offsets = [data.find(sentinel.tobytes()) for _, _, sentinel in fields]
        self._template = raw
        self._dtype = None
        if all(offset >= 0 and data.count(sentinel.tobytes()) == 1
               for offset, (_, _, sentinel) in zip(offsets, fields)):
            self._dtype = np.dtype({'names': [name for name, _, _ in fields],
                                    'formats': [kind for _, kind, _ in fields],
                                    'offsets': offsets, 'itemsize': len(data)})

    def messages(self, rows, first, clock):
        """Return the serialized messages of rows, the first being step `first`."""
        stamps = [clock.stamp_ns(index) for index in range(first, first + len(rows))]
        if self._dtype is None:   # an unexpected layout: serialize each message
            return [self._serialize(ns // 10 ** 9, ns % 10 ** 9, row[[1, 2, 4]].tolist())
                    for ns, row in zip(stamps, rows)]
        block = np.tile(self._template, len(rows))
        fields = block.view(self._dtype)
        fields['sec'] = [ns // 10 ** 9 for ns in stamps]
        fields['nanosec'] = [ns % 10 ** 9 for ns in stamps]
        fields['position'], fields['velocity'] = rows[:, 1], rows[:, 2]
        fields['effort'] = rows[:, 4]
        size = self._template.size
        data = block.tobytes()
        return [data[start:start + size] for start in range(0, len(data), size)]


class _ArrayOutput:
    """A .npz or .mat file: the rows in memory, written at the end through a renamed file."""

    def __init__(self, path, kind, steps):
        self.name, self._kind = path, kind
        self.rows = np.empty((len(RESPONSE_COLUMNS), steps + 1)).T   # columns contiguous
        self.done = 0
        target = Path(path)
        self._partial = target.with_name(f'.{target.name}.{os.getpid()}.partial')

    def write(self, rows, first):
        self.done = first + len(rows)

    def close(self):
        columns = {name: self.rows[:self.done, index]
                   for index, name in enumerate(RESPONSE_COLUMNS)}
        try:
            with open(self._partial, 'wb') as stream:
                if self._kind == 'npz':
                    _write_npz(stream, columns)
                else:
                    from scipy.io import savemat
                    savemat(stream, columns, oned_as='column')
            os.replace(self._partial, self.name)
        finally:
            self._partial.unlink(missing_ok=True)

    def abort(self):
        self._partial.unlink(missing_ok=True)


def _write_npz(stream, columns):
    """Write what numpy.savez writes, from the columns' memory rather than copies of it."""
    import zipfile
    with zipfile.ZipFile(stream, 'w', zipfile.ZIP_STORED, allowZip64=True) as archive:
        for name, column in columns.items():
            with archive.open(f'{name}.npy', 'w', force_zip64=True) as member:
                np.lib.format.write_array_header_1_0(
                    member, np.lib.format.header_data_from_array_1_0(column))
                member.write(memoryview(np.ascontiguousarray(column)).cast('B'))


def _open_output(options, kind, values, steps):
    if kind == 'csv':
        return _CsvOutput(options.output)
    if kind == 'bag':
        return _BagOutput(options.output, values['rate'], values['joint_name'], options.topic)
    return _ArrayOutput(options.output, kind, steps)


def _run(response, output, steps, interruption):
    """Compute and write chunk by chunk; return (seconds computing, seconds writing)."""
    progress = _Progress(steps + 1)
    buffer = None if isinstance(output, _ArrayOutput) else np.empty(
        (len(RESPONSE_COLUMNS), min(CHUNK_ROWS, steps + 1))).T
    computing = writing = 0.0
    try:
        while not response.finished and interruption.signum is None:
            first = response.rows_done
            began = time.perf_counter()
            if buffer is None:
                chunk = output.rows[first:first + CHUNK_ROWS]
            else:
                chunk = buffer[:min(CHUNK_ROWS, steps + 1 - first)]
            count = response.fill(chunk)
            computed = time.perf_counter()
            output.write(chunk[:count], first)
            writing += time.perf_counter() - computed
            computing += computed - began
            progress.update(response.rows_done)
        began = time.perf_counter()
        output.close()
        writing += time.perf_counter() - began
    finally:
        progress.close()
    return computing, writing


def _rate(count, seconds):
    return f'{count / seconds:,.0f}' if seconds > 0.0 else 'inf'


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
        The exit status: 0; 1 with a one-line reason on standard error for bad input, an
        output beyond its size limit or a diverged motion; 130 after SIGINT, 143 after
        SIGTERM, with the output holding the rows computed until then.

    """
    options = parser().parse_args(sys.argv[1:] if argv is None else argv)
    kind = output_kind(options.output)
    try:
        model = load_model(resolve_model_path(options.model)) if options.model else None
        # ForceTableError is a ValueError: `error: <file>: <reason>`.
        table = load_excitation_table(vars(options)['excitation.table'])
        values = parameter_values(options, model, table)
        if not (options.duration > 0.0 and math.isfinite(options.duration)):
            raise ValueError('--duration must be finite and > 0 s')
        steps = round(options.duration * values['rate'])
        if steps > MAX_STEPS[kind]:
            raise ValueError(
                f'--duration x --rate is {steps:,} steps, more than the {MAX_STEPS[kind]:,} '
                f'that simulate writes to {"a bag" if kind == "bag" else "." + kind}; '
                'shorten the run or lower the rate')
        if kind == 'bag' and Path(options.output).exists():
            raise ValueError(f'{options.output} exists; rosbag2 will not overwrite a bag')
    except (ModelError, ValueError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 1
    rate = values['rate']
    response = BlockResponse(system_from(values), 1.0 / rate, steps, values['initial_position'],
                             values['initial_velocity'], excitation_from(values, table),
                             values['state_limit'])
    output = None
    try:
        with _Interruption() as interruption:
            output = _open_output(options, kind, values, steps)
            computing, writing = _run(response, output, steps, interruption)
    except MemoryError:
        print(f'error: {steps + 1:,} rows (--duration x --rate) do not fit in memory',
              file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        # A second Ctrl-C while the output was being finished: stopped at once.
        if output is not None:
            output.abort()
        print('simulate: interrupted', file=sys.stderr)
        return EXIT_INTERRUPTED[signal.SIGINT]
    except BrokenPipeError:
        # The reader of standard output went away (simulate ... --output - | head).
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as error:
        # A full disk or a directory that cannot be written: the reason, not a traceback.
        if output is not None:
            output.abort()
        print(f'error: {options.output}: {error.strerror or error}', file=sys.stderr)
        return 1
    done = response.rows_done - 1
    print(f'{done} steps in {computing:.3f} s ({_rate(done, computing)} steps/s); '
          f'{done + 1} rows written to {output.name} in {writing:.3f} s '
          f'({_rate(done + 1, writing)} rows/s)', file=sys.stderr)
    if interruption.signum is not None:
        name = signal.Signals(interruption.signum).name
        print(f'simulate: interrupted by {name} at t = {done / rate:.6g} s; {output.name} '
              f'holds the {done + 1} rows up to it', file=sys.stderr)
        return EXIT_INTERRUPTED[interruption.signum]
    if response.diverged:
        # Written up to the last state inside the bound, as the node stops there too.
        print(f'error: the motion diverged: |q| passed state_limit {values["state_limit"]:g} '
              f'at t = {(done + 1) / rate:.6g} s; the output ends at the last state inside it',
              file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
