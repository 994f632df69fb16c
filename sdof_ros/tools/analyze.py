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
The analyze executable: natural frequency, damping and regime back out of a recorded bag.

    ros2 run sdof_ros analyze BAG [--topic /sdof/state] [--joint NAME] [--plot out.png]
        [--json] [--csv out.csv] [--frf]
"""

import argparse
import csv
import sys

from sdof_ros.analysis.bag import read_recording
from sdof_ros.analysis.bag import RecordingError
from sdof_ros.analysis.frf import resonance
from sdof_ros.analysis.identification import DEFAULT_DAMPING_TOLERANCE
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.report import analyze
from sdof_ros.analysis.report import DEFAULT_MISMATCH_TOLERANCE
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import STATE_TOPIC

# Bags with more messages than this report their reading progress on standard error.
PROGRESS_THRESHOLD = 20000
EXIT_ERROR = 1
EXIT_MISMATCH = 3


def parser():
    """Return the argument parser of analyze."""
    p = argparse.ArgumentParser(prog='analyze', description=(
        'Identify the natural frequency, damping ratio and regime of an oscillator recorded in '
        'a rosbag2 (mcap or sqlite3), by logarithmic decrement and by a least-squares '
        'second-order fit, and compare them with the /diagnostics recorded beside it.'))
    p.add_argument('bag', help='rosbag2 directory, or its .mcap or .db3 file')
    p.add_argument('--topic', default=absolute(STATE_TOPIC),
                   help='sensor_msgs/JointState topic (default %(default)s)')
    p.add_argument('--joint', help='joint name (default: the first joint of the topic)')
    p.add_argument('--plot', metavar='PNG', help='write the four-panel figure here')
    p.add_argument('--json', action='store_true', help='print one JSON object, not a table')
    p.add_argument('--csv', metavar='CSV', help='export the samples (- for standard output)')
    p.add_argument('--frf', action='store_true',
                   help='also measure the frequency response at each dwell of a stepped-sine '
                        'sweep (or harmonic excitation) found in the recorded effort')
    p.add_argument('--tolerance', type=float, default=DEFAULT_MISMATCH_TOLERANCE,
                   help='relative difference from the recorded model that counts as a '
                        'mismatch (default %(default)g)')
    p.add_argument('--damping-tolerance', type=float, default=DEFAULT_DAMPING_TOLERANCE,
                   help='|zeta| (and |zeta - 1|) below which the data count as undamped '
                        '(critically damped) (default %(default)g)')
    p.add_argument('--fail-on-mismatch', action='store_true',
                   help=f'exit with status {EXIT_MISMATCH} when the data and the recorded '
                        'model disagree')
    p.add_argument('--quiet', action='store_true', help='no progress on standard error')
    return p


class Progress:
    """
    Reading progress on standard error, every 10 %, for bags worth waiting for.

    Called as progress(done, total) by sdof_ros.analysis.bag.read_recording.

    Parameters
    ----------
    stream : file
        Where the progress lines go; standard error by default.

    """

    def __init__(self, stream=sys.stderr):
        self._stream = stream
        self._next = 0.1

    def __call__(self, done, total):
        if total < PROGRESS_THRESHOLD or done < self._next * total:
            return
        while self._next * total <= done:
            self._next += 0.1
        print(f'analyze: read {done} of {total} messages ({100.0 * done / total:.0f} %)',
              file=self._stream, flush=True)


def _number(value, unit='', spread=None):
    if value is None:
        return 'undefined'
    text = f'{value:.6g}'
    if spread is not None:
        text += f' +- {spread:.2g}'
    return text + (f' {unit}' if unit else '')


def _estimate_cell(method, name, unit):
    if method is None:
        return '-'
    return _number(getattr(method, name), unit, getattr(method.spread, name, None))


def table(report):
    """
    Return the human-readable summary of a report.

    Parameters
    ----------
    report : AnalysisReport
        What analyze() found.

    Returns
    -------
    str
        The lines of the table, without a final newline.

    """
    ch = report.characteristics
    arx = report.methods.arx
    decrement = report.methods.log_decrement
    diagnostics = report.diagnostics
    model = diagnostics.model
    lines = [
        f'{report.bag}  {report.topic}  joint {report.joint}: '
        f'{report.samples} samples, dt {report.sample_time:.6g} s, '
        f'{report.duration:.6g} s' + (f', {report.gaps} gaps' if report.gaps else ''),
        '',
    ]
    rows = [('', 'ARX fit', 'log decrement', 'recorded model')]
    for name, label, unit in (('natural_frequency', 'natural frequency', 'rad/s'),
                              ('damping_ratio', 'damping ratio', ''),
                              ('damped_frequency', 'damped frequency', 'rad/s'),
                              ('log_decrement', 'log decrement', '')):
        rows.append((label, _estimate_cell(arx, name, unit),
                     _estimate_cell(decrement, name, unit),
                     _number(getattr(model, name), unit) if diagnostics.found else '-'))
    rows.append(('regime', ch.regime, '', model.regime if diagnostics.found else '-'))
    widths = [max(len(row[i]) for row in rows) for i in range(4)]
    lines += ['  '.join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip()
              for row in rows]
    lines.append('')
    if decrement is None:
        lines.append(f'log decrement: not available: {report.methods.log_decrement_error}')
    spread = report.method_spread
    if spread.natural_frequency is not None:
        lines.append(f'between the methods: natural frequency differs by '
                     f'{spread.natural_frequency:.3g} rad/s, damping ratio by '
                     f'{spread.damping_ratio:.3g}')
    lines.append(f'stability: {ch.stability.replace("_", " ")}; poles '
                 + ', '.join(f'{p.real:.6g}{p.imag:+.6g}j' for p in ch.poles) + ' 1/s')
    if report.equivalent_mass is not None:
        lines.append(f'from the force: m = {report.equivalent_mass:.6g}, '
                     f'k = {report.equivalent_stiffness:.6g}, '
                     f'c = {report.equivalent_damping:.6g} (SI)')
    energy = report.energy
    text = f'energy: {energy.initial:.6g} -> {energy.final:.6g} {energy.unit}'
    if energy.decay_rate is not None:
        text += f', decay rate {energy.decay_rate:.6g} 1/s'
    if energy.loss_per_cycle is not None:
        text += f', {100.0 * energy.loss_per_cycle:.3g} % lost per cycle'
    lines.append(text)
    if not diagnostics.found:
        lines.append('recorded model: no sdof diagnostics in the bag')
    elif diagnostics.mismatch:
        lines.append(f'MISMATCH with {diagnostics.name}: ' + ', '.join(diagnostics.mismatches)
                     + f' differ by more than {diagnostics.tolerance:g} (relative)')
    else:
        lines.append(f'recorded model {diagnostics.name}: agrees within '
                     f'{diagnostics.tolerance:g} (relative)')
    if diagnostics.model_changes:
        lines.append(f'note: the model changed {diagnostics.model_changes} times during '
                     'the recording; compared with the last')
    if report.frf is not None:
        lines += [''] + frf_table(report)
    return '\n'.join(lines)


def frf_table(report):
    """
    Return the lines of the measured frequency response, a row per dwell.

    Parameters
    ----------
    report : AnalysisReport
        What analyze() found, with its frf.

    Returns
    -------
    list of str
        A title, the rows (frequency, magnitude and phase, measured and modelled), and the
        largest measured magnitude beside the model's resonance.

    """
    model = report.diagnostics.model
    rows = [('frequency (Hz)', 'magnitude', 'phase (rad)', 'model magnitude',
             'model phase (rad)')]
    for point in report.frf:
        rows.append((f'{point.frequency_hz:.6g}', f'{point.magnitude:.6g}',
                     f'{point.phase:.6g}',
                     '-' if point.model_magnitude is None else f'{point.model_magnitude:.6g}',
                     '-' if point.model_phase is None else f'{point.model_phase:.6g}'))
    widths = [max(len(row[i]) for row in rows) for i in range(5)]
    lines = [f'frequency response at the {len(report.frf)} dwells of the effort: magnitude q '
             'per unit force (m/N or rad/(N*m)),', 'phase the lag of q behind the force']
    lines += ['  '.join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip()
              for row in rows]
    peak = max(report.frf, key=lambda point: point.magnitude)
    text = f'largest measured magnitude {peak.magnitude:.6g} at {peak.frequency_hz:.6g} Hz'
    peaked = (resonance(model.mass, model.stiffness, model.damping)
              if model is not None and None not in (model.mass, model.stiffness, model.damping)
              else None)
    if peaked is not None:
        text += f'; the model peaks at {peaked[0]:.6g} Hz with {peaked[1]:.6g}'
    lines.append(text)
    return lines


def write_csv(analysis, stream):
    """
    Export stamp (ns), time (s), position, velocity, force and energy per sample.

    Parameters
    ----------
    analysis : sdof_ros.analysis.report.Analysis
        What analyze() returned.
    stream : file
        A text stream to write the CSV to.

    """
    writer = csv.writer(stream, lineterminator='\n')
    writer.writerow(('stamp_ns', 't', 'x', 'v', 'f', 'energy'))
    recording = analysis.recording
    for row in zip(recording.stamps_ns, analysis.times, recording.position, analysis.velocity,
                   analysis.force, analysis.energy):
        writer.writerow([int(row[0])] + [repr(float(value)) for value in row[1:]])


def main(argv=None):
    """
    Analyse a bag and print, export and plot the result.

    Parameters
    ----------
    argv : list of str, optional
        The command line after the program name; sys.argv[1:] by default.

    Returns
    -------
    int
        The exit status: 0; 1 with a one-line reason when the bag cannot be analysed; 3 with
        --fail-on-mismatch when the data and the recorded model disagree.

    """
    arguments = parser()
    options = arguments.parse_args(sys.argv[1:] if argv is None else argv)
    if options.json and options.csv == '-':
        arguments.error('--json and --csv - would both write to standard output')
    try:
        recording = read_recording(options.bag, options.topic, options.joint,
                                   progress=None if options.quiet else Progress())
        analysis = analyze(recording, options.tolerance, options.damping_tolerance,
                           frequency_response=options.frf)
    except (RecordingError, IdentificationError) as error:
        print(f'error: {error}', file=sys.stderr)
        return EXIT_ERROR
    try:
        if options.csv == '-':
            write_csv(analysis, sys.stdout)
        elif options.csv:
            with open(options.csv, 'w', encoding='utf-8') as stream:
                write_csv(analysis, stream)
        if options.plot:
            from sdof_ros.analysis.plot import plot
            plot(analysis, options.plot)
    except OSError as error:
        print(f'error: cannot write {error.filename}: {error.strerror}', file=sys.stderr)
        return EXIT_ERROR
    if options.json:
        print(analysis.report.to_json())
    elif options.csv != '-':
        print(table(analysis.report))
    if options.fail_on_mismatch and analysis.report.diagnostics.mismatch:
        return EXIT_MISMATCH
    return 0
