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
Offline simulation: the oscillator's exact steps without a ROS graph, as fast as possible.

exact_response and response_chunks compute the rows in blocks of matrix products between the
excitation's events (:mod:`sdof_ros.physics.recurrence`); stepped_response steps
ExactIntegrator once per row, the reference the blocks are checked against.
"""

import math

import numpy as np

from sdof_ros.physics.excitation import NO_EXCITATION
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.recurrence import BlockResponse

__all__ = ['exact_response', 'response_chunks', 'RESPONSE_COLUMNS', 'stepped_response']

RESPONSE_COLUMNS = ('t', 'x', 'v', 'a', 'f', 'kinetic', 'potential', 'dissipated', 'input_work')
# Rows per chunk of response_chunks: 4.5 MiB of doubles.
CHUNK_ROWS = 2 ** 16


def exact_response(system, dt, steps, position=0.0, velocity=0.0, excitation=None,
                   state_limit=math.inf):
    """
    Return the response at t_k = k dt, k = 0..steps, one row per instant.

    The steps are the oscillator node's: ExactIntegrator under the built-in excitation, with no
    external force. Between the excitation's events they are computed as blocks of matrix
    products (sdof_ros.physics.recurrence), equal to stepped_response's rows up to rounding.

    Parameters
    ----------
    system : SdofSystem
        The system to simulate.
    dt : float
        The step in s, > 0.
    steps : int
        How many steps; the result has steps + 1 rows.
    position : float
        q at t = 0, in m (rad).
    velocity : float
        dq/dt at t = 0, in m/s (rad/s).
    excitation : Excitation or None
        The built-in excitation; None for none.
    state_limit : float
        The response ends before the first instant where |q| passes this (m or rad) or a
        column leaves double precision: an unstable system's rows stop at the last state
        inside it, and fewer than steps + 1 come back.

    Returns
    -------
    ndarray, shape (steps + 1, len(RESPONSE_COLUMNS))
        Columns (RESPONSE_COLUMNS): time (s), position (m or rad), velocity (m/s or rad/s),
        acceleration (m/s^2 or rad/s^2), the excitation force at t_k (N or N*m; for a base
        excitation the equivalent force c dy/dt + k y), kinetic and potential energy, energy
        dissipated by the damper and work done by the force since t = 0 (J). Kinetic +
        potential + dissipated - input_work stays equal to the initial energy (see
        ExactIntegrator for what they mean under base motion).

    Raises
    ------
    ValueError
        If dt is not > 0.
    MemoryError
        If steps + 1 rows do not fit in memory; response_chunks needs only a chunk.

    Examples
    --------
    >>> from sdof_ros.physics.system import SdofSystem
    >>> rows = exact_response(SdofSystem(1.0, 100.0, 2.0), dt=0.01, steps=300, position=0.1)
    >>> rows.shape
    (301, 9)
    >>> energy = rows[:, 5] + rows[:, 6] + rows[:, 7] - rows[:, 8]
    >>> bool(abs(energy - 0.5).max() < 1e-12)
    True

    """
    rows = np.empty((len(RESPONSE_COLUMNS), steps + 1)).T   # each column contiguous
    response = BlockResponse(system, dt, steps, position, velocity,
                             NO_EXCITATION if excitation is None else excitation, state_limit)
    done = 0
    while not response.finished:
        done += response.fill(rows[done:])
    return rows[:done]


def response_chunks(system, dt, steps, position=0.0, velocity=0.0, excitation=None,
                    state_limit=math.inf, chunk_rows=CHUNK_ROWS):
    """
    Yield exact_response's rows in consecutive arrays, in bounded memory.

    Parameters
    ----------
    system, dt, steps, position, velocity, excitation, state_limit
        As exact_response's.
    chunk_rows : int
        The most rows per array, >= 1.

    Yields
    ------
    ndarray, shape (rows, len(RESPONSE_COLUMNS))
        The next rows, 1 <= rows <= chunk_rows, a new array each time; together exactly
        exact_response's rows (fewer than steps + 1 if the state leaves state_limit).

    Raises
    ------
    ValueError
        If dt is not > 0 or chunk_rows < 1.

    Examples
    --------
    >>> from sdof_ros.physics.system import SdofSystem
    >>> chunks = response_chunks(SdofSystem(1.0, 100.0, 2.0), 0.01, 250, 0.1, chunk_rows=100)
    >>> [len(chunk) for chunk in chunks]
    [100, 100, 51]

    """
    if not chunk_rows >= 1:
        raise ValueError(f'chunk_rows must be >= 1, got {chunk_rows!r}')
    response = BlockResponse(system, dt, steps, position, velocity,
                             NO_EXCITATION if excitation is None else excitation, state_limit)
    while not response.finished:
        chunk = np.empty((min(chunk_rows, steps + 1 - response.rows_done),
                          len(RESPONSE_COLUMNS)))
        done = response.fill(chunk)
        if done:
            yield chunk[:done]


def stepped_response(system, dt, steps, position=0.0, velocity=0.0, excitation=None,
                     state_limit=math.inf):
    """
    Return exact_response's rows computed one ExactIntegrator step per row.

    The reference that the blocks of exact_response are checked against, at the integrator's
    speed (tens of microseconds a step).

    Parameters
    ----------
    system, dt, steps, position, velocity, excitation, state_limit
        As exact_response's.

    Returns
    -------
    ndarray, shape (steps + 1, len(RESPONSE_COLUMNS))
        As exact_response's (fewer rows if the state leaves state_limit).

    Examples
    --------
    >>> from sdof_ros.physics.system import SdofSystem
    >>> system = SdofSystem(1.0, 100.0, 2.0)
    >>> stepped = stepped_response(system, dt=0.01, steps=300, position=0.1)
    >>> bool(np.allclose(stepped, exact_response(system, 0.01, 300, 0.1), rtol=0, atol=1e-13))
    True

    """
    kwargs = {} if excitation is None else {'excitation': excitation}
    integrator = ExactIntegrator(system, dt, position, velocity, track_energy=True, **kwargs)
    m, k, c = system.mass, system.stiffness, system.damping
    rows = np.empty((steps + 1, len(RESPONSE_COLUMNS)))
    for index in range(steps + 1):
        if index:
            integrator.step()
        q, v, f = integrator.position, integrator.velocity, integrator.excitation_force()
        row = (index * dt, q, v, (f - c * v - k * q) / m, f, 0.5 * m * v * v, 0.5 * k * q * q,
               integrator.dissipated_energy, integrator.input_work)
        if not (abs(q) <= state_limit and math.isfinite(sum(row))):
            return rows[:index]
        rows[index] = row
    return rows
