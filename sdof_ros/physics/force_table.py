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
A tabulated force: samples (t_i, f_i), linear between them (first-order hold).

A table is read from a CSV file (:func:`load_force_table`) with a header naming the columns
``t`` (s, strictly increasing) and ``force`` (N or N*m); other columns are ignored, and so are
blank lines. For example::

    t,force
    0.0,0.0
    0.5,2.0
    1.0,0.0

The force between two samples is the straight line through them; before the first sample and
after the last it is zero, unless the excitation repeats the table (see
:class:`sdof_ros.physics.excitation.Excitation`).
"""

import array
import csv
import hashlib
import io
import math
import os
import stat

import numpy as np

__all__ = ['ForceTable', 'ForceTableError', 'load_force_table', 'MAX_TABLE_BYTES',
           'MAX_TABLE_ROWS']

MAX_TABLE_ROWS = 1_000_000
MAX_TABLE_BYTES = 64 * 1024 * 1024  # a million rows of 20-digit numbers fit well inside
TIME_COLUMN = 't'
FORCE_COLUMN = 'force'


class ForceTableError(ValueError):
    """
    A force table that cannot be used; the message is one line and says why.

    From :func:`load_force_table` the message starts with the file and, where a row is to
    blame, its line: ``push.csv: line 4: t = 0.2 is not after the previous t = 0.3``.
    """


class ForceTable:
    """
    Samples of a force against time, linear between them; immutable.

    Parameters
    ----------
    times : sequence of float
        t_0 < t_1 < ... < t_N in s, finite, strictly increasing; at least 2 and at most
        MAX_TABLE_ROWS of them.
    forces : sequence of float
        f_0 .. f_N in N (N*m), finite, one per time.

    Raises
    ------
    ForceTableError
        If the columns are not one-dimensional numbers of the same length, there are fewer
        than 2 or more than MAX_TABLE_ROWS rows, a value is not finite, the times do not
        increase strictly, or a segment is so short that its slope overflows.

    Examples
    --------
    >>> table = ForceTable((0.0, 1.0, 3.0), (0.0, 2.0, -2.0))
    >>> len(table), table.duration
    (3, 3.0)
    >>> [table.value(t) for t in (-1.0, 0.5, 2.0, 3.0, 3.5)]
    [0.0, 1.0, 0.0, -2.0, 0.0]

    """

    __slots__ = ('_times', '_forces', '_slopes', '_hash', '_shortest_interval', '_peak')

    def __init__(self, times, forces):
        times, forces = _column(times, 't'), _column(forces, 'force')
        if times.size != forces.size:
            raise ForceTableError(f'{times.size} times but {forces.size} forces')
        if times.size < 2:
            raise ForceTableError(f'a table needs at least 2 rows (one segment), '
                                  f'got {times.size}')
        if times.size > MAX_TABLE_ROWS:
            raise ForceTableError(f'more than {MAX_TABLE_ROWS} rows ({times.size})')
        for name, column in (('t', times), ('force', forces)):
            bad = np.flatnonzero(~np.isfinite(column))
            if bad.size:
                raise ForceTableError(f'row {bad[0] + 1}: {name} = {float(column[bad[0]])!r} '
                                      f'is not finite')
        steps = np.diff(times)
        bad = np.flatnonzero(~(steps > 0.0))
        if bad.size:
            row = bad[0] + 1
            raise ForceTableError(f'row {row + 1}: t = {float(times[row])!r} is not after the '
                                  f'previous t = {float(times[row - 1])!r}')
        with np.errstate(over='ignore', divide='ignore', invalid='ignore'):
            slopes = np.diff(forces) / steps
        bad = np.flatnonzero(~np.isfinite(slopes))
        if bad.size:
            raise ForceTableError(f'rows {bad[0] + 1} and {bad[0] + 2}: the slope between '
                                  f'them overflows')
        for column in (times, forces, slopes):
            column.flags.writeable = False
        self._times, self._forces, self._slopes = times, forces, slopes
        # Kept, so that the parameter checks of every later set need not scan the table again.
        self._shortest_interval = float(steps.min())
        self._peak = float(np.max(np.abs(forces)))
        digest = hashlib.blake2b(times.tobytes() + forces.tobytes(), digest_size=8)
        self._hash = int.from_bytes(digest.digest(), 'little')

    @property
    def times(self):
        """Return t_0 .. t_N in s, a read-only array."""
        return self._times

    @property
    def forces(self):
        """Return f_0 .. f_N in N (N*m), a read-only array."""
        return self._forces

    @property
    def slopes(self):
        """Return the N segments' slopes in N/s (N*m/s): (f_i+1 - f_i) / (t_i+1 - t_i)."""
        return self._slopes

    @property
    def shortest_interval(self):
        """Return the shortest time between two samples in s."""
        return self._shortest_interval

    @property
    def peak(self):
        """Return the largest |force| of the samples in N (N*m)."""
        return self._peak

    @property
    def duration(self):
        """Return t_N - t_0 in s, the period of a repeated table."""
        return float(self._times[-1] - self._times[0])

    def value(self, t):
        """
        Return the force at a time of the table's own clock, linear between samples.

        Parameters
        ----------
        t : float
            Time in s, as the table's t column counts it.

        Returns
        -------
        float
            N (N*m): numpy.interp through the samples on [t_0, t_N] (f_N at t_N itself),
            zero outside.

        """
        return float(np.interp(t, self._times, self._forces, left=0.0, right=0.0))

    def __len__(self):
        """Return the number of rows."""
        return int(self._times.size)

    def __eq__(self, other):
        """Return whether another table has the same samples."""
        if not isinstance(other, ForceTable):
            return NotImplemented
        return (self._hash == other._hash and np.array_equal(self._times, other._times)
                and np.array_equal(self._forces, other._forces))

    def __hash__(self):
        """Return a hash of the samples."""
        return self._hash

    def __repr__(self):
        """Return a short description: rows and time span."""
        return (f'ForceTable({len(self)} rows, t = {self._times[0]!r} .. '
                f'{self._times[-1]!r} s)')

    def __setattr__(self, name, value):
        """Refuse to change a table once built."""
        if hasattr(self, '_hash'):
            raise AttributeError('a ForceTable is immutable')
        object.__setattr__(self, name, value)


def _column(values, name):
    """Return a sequence of numbers as a fresh 1-D float64 array."""
    try:
        array = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise ForceTableError(f'the {name} column must hold numbers') from None
    if array.ndim != 1:
        raise ForceTableError(f'the {name} column must be one-dimensional, '
                              f'got shape {array.shape}')
    return array


def load_force_table(path):
    """
    Read a force table from a CSV file with columns t and force.

    The first non-blank line is the header; it must name the columns ``t`` and ``force``
    (spaces around names are ignored, other columns too). Every later non-blank line is a
    row. The file is refused unread if it is larger than MAX_TABLE_BYTES.

    Parameters
    ----------
    path : str or os.PathLike
        The file, as it is (resolve_table_path finds the installed examples).

    Returns
    -------
    ForceTable
        The samples.

    Raises
    ------
    ForceTableError
        With a one-line message ``<path>: <reason>`` (and the line, where one is to blame),
        if the file cannot be read, is too large, is not UTF-8, has no t or force column, a
        cell is missing or not a number, or the samples do not make a ForceTable.

    """
    try:
        status = os.stat(path)
        if not stat.S_ISREG(status.st_mode):
            # A FIFO or a device would block the open, or never end.
            raise ForceTableError(f'{path}: not a regular file')
        size = status.st_size
        if size > MAX_TABLE_BYTES:
            raise ForceTableError(f'{path}: {size} bytes, more than the limit of '
                                  f'{MAX_TABLE_BYTES} bytes')
        with open(path, 'rb') as stream:
            data = stream.read(MAX_TABLE_BYTES + 1)   # it may have grown since the stat
    except OSError as error:
        raise ForceTableError(f'{path}: cannot read: {error.strerror}') from None
    if len(data) > MAX_TABLE_BYTES:
        raise ForceTableError(f'{path}: more than the limit of {MAX_TABLE_BYTES} bytes')
    try:
        text = data.decode('utf-8-sig')   # a byte-order mark, as spreadsheets write, is fine
    except UnicodeDecodeError as error:
        line = data.count(b'\n', 0, error.start) + 1
        raise ForceTableError(f'{path}: line {line}: not UTF-8 (byte '
                              f'0x{data[error.start]:02x})') from None
    try:
        times, forces = _parse(text)
        return ForceTable(times, forces)
    except ForceTableError as error:
        raise ForceTableError(f'{path}: {error}') from None


def _parse(text):
    """Return the t and force columns of a CSV text, as float arrays."""
    columns = None
    times, forces = [], []
    lines = array.array('q')   # the line of each row, for the messages
    reader = csv.reader(io.StringIO(text, newline=''))
    try:
        for cells in reader:
            if columns is None:
                if any(cell.strip() for cell in cells):
                    columns = _header(cells, reader.line_num)
                    time_index, force_index = columns
                continue
            try:
                t, f = float(cells[time_index]), float(cells[force_index])
            except (IndexError, ValueError):
                if not any(cell.strip() for cell in cells):
                    continue   # a blank line
                t = _number(cells, time_index, TIME_COLUMN, reader.line_num)
                f = _number(cells, force_index, FORCE_COLUMN, reader.line_num)
            if len(times) == MAX_TABLE_ROWS:
                raise ForceTableError(f'line {reader.line_num}: more than {MAX_TABLE_ROWS} '
                                      f'rows')
            times.append(t)
            forces.append(f)
            lines.append(reader.line_num)
    except csv.Error as error:
        raise ForceTableError(f'line {reader.line_num}: not CSV: {error}') from None
    if columns is None:
        raise ForceTableError('empty: no header line with t and force')
    if not times:
        raise ForceTableError('no rows under the header')
    times, forces = np.array(times), np.array(forces)
    # Report the samples' own faults with the line they come from, the first row first.
    finite = np.isfinite(times) & np.isfinite(forces)
    increasing = np.concatenate(([True], np.diff(times) > 0.0))
    bad = np.flatnonzero(~(finite & increasing))
    if bad.size:
        row = bad[0]
        line = lines[row]
        if not finite[row]:
            name, value = ((TIME_COLUMN, times[row]) if not math.isfinite(times[row])
                           else (FORCE_COLUMN, forces[row]))
            raise ForceTableError(f'line {line}: {name} = {float(value)!r} is not finite')
        raise ForceTableError(f'line {line}: t = {float(times[row])!r} is not after the '
                              f'previous t = {float(times[row - 1])!r}')
    return times, forces


def _header(cells, line):
    """Return the indices of the t and force columns in a header row."""
    names = [cell.strip() for cell in cells]
    indices = []
    for wanted in (TIME_COLUMN, FORCE_COLUMN):
        if wanted not in names:
            shown = ', '.join(repr(name) for name in names)
            raise ForceTableError(f'line {line}: no column {wanted!r} in the header '
                                  f'(columns: {_short(shown)})')
        indices.append(names.index(wanted))
    return indices


def _number(cells, index, name, line):
    """Return one cell of a row as a float."""
    if index >= len(cells) or not cells[index].strip():
        raise ForceTableError(f'line {line}: no {name} value')
    cell = cells[index].strip()
    try:
        return float(cell)
    except ValueError:
        raise ForceTableError(f'line {line}: {name} {_short(repr(cell))} is not a '
                              f'number') from None


def _short(text, limit=60):
    """Return text cut to a length fit for a one-line message."""
    return text if len(text) <= limit else text[:limit - 3] + '...'
