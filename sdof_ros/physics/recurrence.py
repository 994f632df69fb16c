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
The exact offline response in blocks: the recurrence between events as matrix products.

Between two events of the excitation the oscillator and its exosystem form one linear
time-invariant system. With the held force u as one more (constant) state, the augmented state
z = (q, v, w, u) obeys z[k+1] = M z[k], M = expm(G dt), and n steps are M^n. The powers
M^(2^j) = expm(G 2^j dt) are matrix exponentials of their own, not products of rounded steps.
A block of steps without events is cut into stretches of L = 2^b steps; the state at the start
of stretch j is an earlier stretch's start times one power (that of j with its lowest set bit
cleared, times M^(lowest bit of j * L)), and within a stretch the states 2^i .. 2^(i+1) - 1
are the states 0 .. 2^i - 1 times M^(2^i). So a state carries the rounding of at most
log2(steps) matrix products, where stepping carries one per step, and each stretch is worked
on while it is in the processor's cache. The dissipated energy and the input work are the
integrator's quadratic forms of each step's state, summed in order.

Steps in which an event falls (start_time, an impulse, a table sample, a sweep switch) are left
to :class:`~sdof_ros.physics.integrator.ExactIntegrator` itself, which splits them at their
instants; the next block starts from its state. So the rows are the integrator's, up to
rounding, at the speed of compiled loops.
"""

import math

import numpy as np
from scipy.linalg import expm

from sdof_ros.physics.excitation import NO_EXCITATION
from sdof_ros.physics.integrator import ExactIntegrator

__all__ = ['BlockResponse', 'ROW_COLUMNS']

ROW_COLUMNS = 9
# Blocks shorter than this are stepped: a block costs tens of microseconds of numpy calls, as
# much as a few steps of the integrator.
_SHORTEST_BLOCK = 8
# Augmented states per stretch: small enough for a stretch and its columns to stay in cache.
_STRETCH_ELEMENTS = 2 ** 15
# The 1-norm up to which scipy's expm uses its Pade approximant unscaled (theta_13 of Al-Mohy
# and Higham, 2009); beyond it expm squares, and so do the powers here.
_PADE_NORM = 5.37
# Configurations (a sweep's dwells) whose powers are kept; the integrator keeps as many.
_KEPT_CONFIGURATIONS = 64
# OpenBLAS runs a product of m x n by n x n on all its threads once m n n passes 2^18; for
# the thin products here that costs 20 to 50 times more than one thread on a loaded machine,
# so they are cut into slices of fewer rows.
_SINGLE_THREAD_PRODUCT = 2 ** 18


def _product(left, right, out):
    """Write left @ right into out, in slices of rows small enough for one BLAS thread."""
    rows = max(_SINGLE_THREAD_PRODUCT // right.size, 64)
    for first in range(0, len(left), rows):
        np.matmul(left[first:first + rows], right, out=out[first:first + rows])
    return out


class _HandingIntegrator(ExactIntegrator):
    """ExactIntegrator that hands its augmented state to a block and takes the result back."""

    def augmented_state(self):
        """Return (z, exosystem): z = (q, v, w, u) now, and the configuration in effect."""
        u = self._exo.constant if self._started else 0.0
        return np.concatenate(([self._q, self._v], self._w, [u])), self._exo

    def steps_before_event(self, most):
        """Return how many of the next steps (at most `most`) end before the next event."""
        origin, dt, done, event = self._time_origin, self._dt, self._steps, self._next_event
        if math.isinf(event):
            return most
        # A first guess from the division, corrected against the integrator's own test.
        count = min(max(math.ceil((event - origin) / dt) - 1 - done, 0), most)
        while count > 0 and not origin + (done + count) * dt < event:
            count -= 1
        while count < most and origin + (done + count + 1) * dt < event:
            count += 1
        return count

    def take_block(self, z, steps, dissipated, work):
        """Set the state to z, `steps` steps later, with the energy counters given."""
        self._q, self._v = float(z[0]), float(z[1])
        self._w = np.array(z[2:-1])
        self._steps += steps
        self.dissipated_energy, self.input_work = dissipated, work


class _Powers:
    """expm(G 2^j dt) of one configuration, for the doubling; built as far as used."""

    def __init__(self, exosystem, dt):
        size = exosystem.matrix.shape[0]
        generator = np.zeros((size + 1, size + 1))
        generator[:size, :size] = exosystem.matrix
        generator[:size, size] = exosystem.input_vector
        self.generator, self.dt = generator, dt
        # Transposed, as the rows are states: z[k + n] (a row) = z[k] @ M^n.T.
        self.transposed = []
        self.finite = True
        forms = exosystem.full[2]
        self.dissipation, self.work = forms
        self.force = np.concatenate((exosystem.output, [1.0]))[:, None]

    def up_to(self, level):
        """Return the powers 2^0 .. 2^level (transposed), or fewer if a later one overflows."""
        while len(self.transposed) <= level and self.finite:
            tau = 2.0 ** len(self.transposed) * self.dt
            step = self.generator * tau
            with np.errstate(over='ignore', invalid='ignore'):
                if np.abs(step).sum(axis=0).max() <= _PADE_NORM or not self.transposed:
                    matrix = np.ascontiguousarray(expm(step).T)
                else:
                    # expm would scale G tau down and square back up: squaring the last
                    # power is that same last squaring, at a fraction of the cost.
                    matrix = self.transposed[-1] @ self.transposed[-1]
            if not np.all(np.isfinite(matrix)):
                # An unstable system grows past double precision over this many steps.
                self.finite = False
                break
            self.transposed.append(matrix)
        return self.transposed[:level + 1]


class BlockResponse:
    """
    The rows of the exact offline response, k = 0..steps, written block by block.

    The rows are exact_response's (:mod:`sdof_ros.physics.offline`): those of ExactIntegrator
    with track_energy under the built-in excitation, with no external force, in the columns
    RESPONSE_COLUMNS. Runs of steps without events are matrix products (see the module); the
    others are the integrator's steps.

    Parameters
    ----------
    system : SdofSystem
        The system to simulate.
    dt : float
        The step in s, > 0.
    steps : int
        How many steps; at most steps + 1 rows come out.
    position, velocity : float
        q (m or rad) and dq/dt (m/s or rad/s) at t = 0.
    excitation : Excitation
        The built-in excitation (default: none).
    state_limit : float
        The rows end before the first instant where |q| passes this or a column leaves
        double precision.

    Attributes
    ----------
    rows_done : int
        How many rows fill() has written so far.
    finished : bool
        Whether the rows have ended: all steps done, or the state left the limit.

    Raises
    ------
    ValueError
        If dt is not > 0.

    Examples
    --------
    >>> from sdof_ros.physics.system import SdofSystem
    >>> response = BlockResponse(SdofSystem(1.0, 100.0, 2.0), dt=0.01, steps=300,
    ...                          position=0.1)
    >>> rows = np.empty((400, ROW_COLUMNS))
    >>> response.fill(rows), response.fill(rows), response.finished
    (301, 0, True)

    """

    def __init__(self, system, dt, steps, position=0.0, velocity=0.0,
                 excitation=NO_EXCITATION, state_limit=math.inf):
        self._integrator = _HandingIntegrator(system, dt, position, velocity, excitation,
                                              track_energy=True)
        self._system, self._dt, self._steps, self._limit = system, dt, steps, state_limit
        self._powers = {}
        self.rows_done = 0
        self.finished = False

    @property
    def diverged(self):
        """Return whether the rows ended before steps + 1 at the state limit."""
        return self.finished and self.rows_done < self._steps + 1

    def fill(self, out):
        """
        Write the next rows into an array and return how many.

        Parameters
        ----------
        out : ndarray, shape (rows, ROW_COLUMNS)
            Where the rows go, from its first row on.

        Returns
        -------
        int
            How many rows were written: len(out) unless the response has ended (all steps
            done, or the state left the limit); 0 once it has.

        """
        written = 0
        with np.errstate(over='ignore', invalid='ignore'):
            while not self.finished and written < len(out):
                written += self._next_rows(out[written:])
                self.finished = self.finished or self.rows_done > self._steps
        return written

    def _next_rows(self, out):
        """Write a block, or one stepped row, at the head of out; return how many rows."""
        integrator = self._integrator
        if self.rows_done:
            most = min(len(out), self._steps + 1 - self.rows_done)
            count = integrator.steps_before_event(most)
            if count >= _SHORTEST_BLOCK:
                return self._block(out, count)
            integrator.step()
        return self._row(out)

    def _stepped_row(self):
        integrator, system = self._integrator, self._system
        m, k, c = system.mass, system.stiffness, system.damping
        q, v, f = integrator.position, integrator.velocity, integrator.excitation_force()
        return (self.rows_done * self._dt, q, v, (f - c * v - k * q) / m, f, 0.5 * m * v * v,
                0.5 * k * q * q, integrator.dissipated_energy, integrator.input_work)

    def _powers_of(self, exosystem):
        entry = self._powers.get(id(exosystem))
        if entry is None or entry[0] is not exosystem:
            if len(self._powers) >= _KEPT_CONFIGURATIONS:
                self._powers.clear()
            entry = self._powers[id(exosystem)] = (exosystem, _Powers(exosystem, self._dt))
        return entry[1]

    def _block(self, out, count):
        """Write the rows of the next `count` steps, which have no event; return how many."""
        integrator = self._integrator
        z0, exosystem = integrator.augmented_state()
        powers = self._powers_of(exosystem)
        transposed = powers.up_to(max(count.bit_length() - 1, 0))
        # Fewer powers than asked for: the state overflows within 2^len(transposed) steps.
        count = min(count, 2 ** len(transposed) - 1)
        bits = min(max((_STRETCH_ELEMENTS // z0.size).bit_length() - 1, 3), len(transposed))
        if count < _SHORTEST_BLOCK:
            return self._stepped(out)
        length = 2 ** bits
        states = np.empty((min(length, count) + 1, z0.size))
        starts = [z0]
        ledger = [integrator.dissipated_energy, integrator.input_work]
        line = None
        if exosystem.ramp:
            # A table's force is a straight line up to the next sample: written from its
            # closed form, as the integrator's excitation_force is, not from the ramp state.
            t0 = integrator.time
            line = (t0, *integrator.excitation.table_hold(t0), z0[-1])
        done = 0
        while done < count:
            take = min(length, count - done)
            kept = self._stretch(out[done:done + take], self.rows_done + done, starts[-1],
                                 states[:take + 1], powers, transposed, ledger, line)
            done += kept
            if kept < take:
                self.finished = True   # the state left the limit
                break
            # The next start from an earlier one and a single power, as the module says.
            j = len(starts)
            lowest = j & -j
            level = lowest.bit_length() - 1 + bits
            starts.append(starts[j - lowest] @ transposed[level] if level < len(transposed)
                          else states[take].copy())
        if done:
            last = states[kept] if kept else starts[-2]
            integrator.take_block(last, done, *ledger)
        self.rows_done += done
        return done

    def _stepped(self, out):
        self._integrator.step()
        return self._row(out)

    def _row(self, out):
        """Write the integrator's state as one row at the head of out, unless it left the limit."""
        row = self._stepped_row()
        if not (abs(row[1]) <= self._limit and all(math.isfinite(x) for x in row)):
            self.finished = True
            return 0
        out[0] = row
        self.rows_done += 1
        return 1

    def _stretch(self, rows, first, start, states, powers, transposed, ledger, line):
        """
        Write the rows first.. of one stretch from its start state; return how many are kept.

        states has one row more than rows: the start, then the states the rows hold. ledger
        holds the energy counters at the start and is left at those of the last row kept.
        line is None, or a table's (t0, value at t0, slope, constant force).
        """
        count = len(rows)
        states[0] = start
        filled = 1
        for matrix in transposed:
            if filled > count:
                break
            take = min(filled, count + 1 - filled)
            _product(states[:take], matrix, states[filled:filled + take])
            filled += take
        system = self._system
        m, k, c = system.mass, system.stiffness, system.damping
        t, q, v, a, f = (rows[:, column] for column in range(5))
        np.multiply(np.arange(first, first + count), self._dt, out=t)
        q[...], v[...] = states[1:, 0], states[1:, 1]
        if line is None:
            f[...] = _product(states[1:, 2:], powers.force, np.empty((count, 1)))[:, 0]
        else:
            t0, value, slope, constant = line
            np.subtract(t, t0, out=f)
            f *= slope
            f += value
            f += constant
        np.multiply(v, c, out=a)
        np.subtract(f, a, out=a)
        a -= k * q
        a /= m
        np.multiply(v, 0.5 * m, out=rows[:, 5])
        rows[:, 5] *= v
        np.multiply(q, 0.5 * k, out=rows[:, 6])
        rows[:, 6] *= q
        before = states[:-1]
        rows[:, 7] = self._ledger(before, powers.dissipation, ledger[0])
        rows[:, 8] = self._ledger(before, powers.work, ledger[1])
        kept = count
        # One sum and one maximum for the whole stretch; row by row only if they fail.
        if not (math.isfinite(float(rows.sum())) and float(np.abs(q).max()) <= self._limit):
            good = (np.abs(q) <= self._limit) & np.isfinite(rows.sum(axis=1))
            kept = count if good.all() else int(np.argmin(good))
        if kept:
            ledger[:] = float(rows[kept - 1, 7]), float(rows[kept - 1, 8])
        return kept

    @staticmethod
    def _ledger(states, form, start):
        """Return the running total from start of the quadratic form of each state."""
        increments = np.einsum('ij,ij->i', _product(states, form, np.empty_like(states)),
                               states)
        increments[0] += start   # the same sums, in the same order, as step by step
        return np.cumsum(increments, out=increments)
