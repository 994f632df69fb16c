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
References for the new excitations, independent of the package.

A tabulated force goes through scipy.signal.lsim, which interpolates its input linearly
between the instants it is given and integrates that exactly, so a piecewise-linear force whose
corners lie on lsim's grid is reproduced exactly. A jump (where the table starts, ends or
repeats) is not linear, so the grid is cut there into runs, each integrated by its own lsim
call from the state the previous one ended with.

A force that is a constant plus one sine per interval (a sweep's dwells, the free decay
around them) is written out in closed form, interval by interval, each from the state the
previous one ended with.
"""

import math

import numpy as np
from scipy import signal


def _on_grid(instant, h):
    index = round(instant / h)
    assert abs(index * h - instant) <= 1e-9 * h + 1e-15, f'{instant} is not on the {h} grid'
    return index


class TableForce:
    """
    The force offset + amplitude * table(t - start) from start on, zero before.

    Without repeat the table is zero outside [t_0, t_N]; with it the table repeats with
    period t_N - t_0 from t_0 on (and is still zero before t_0). Right-continuous at a jump,
    except at the last sample of a table that does not repeat, which keeps its value there.
    """

    def __init__(self, times, forces, amplitude=1.0, offset=0.0, start=0.0, repeat=False):
        self.times = np.asarray(times, dtype=float)
        self.forces = np.asarray(forces, dtype=float)
        self.amplitude, self.offset, self.start, self.repeat = amplitude, offset, start, repeat
        self.period = self.times[-1] - self.times[0]

    def jumps(self, t_end):
        """Return the instants in (0, t_end) where the force may jump, in increasing order."""
        instants = [self.start]
        if self.repeat:
            count = math.ceil((t_end - self.start) / self.period) + 1
            instants += [self.start + self.times[0] + j * self.period for j in range(count)]
        else:
            instants += [self.start + self.times[0], self.start + self.times[-1]]
        return sorted({t for t in instants if 0.0 < t < t_end})

    def on_run(self, t, middle):
        """Return the force at instants t of one run between jumps, whose middle is given."""
        if middle < self.start:
            return np.zeros_like(t)
        tau, tau_middle = t - self.start, middle - self.start
        if tau_middle < self.times[0]:  # before the first sample, even when it repeats
            return np.full_like(t, self.offset)
        if self.repeat:
            shift = math.floor((tau_middle - self.times[0]) / self.period) * self.period
            tau, tau_middle = tau - shift, tau_middle - shift
        if tau_middle > self.times[-1]:
            return np.full_like(t, self.offset)
        # Within the run tau stays in [t_0, t_N]; np.interp clamps the rounding at its ends.
        return self.offset + self.amplitude * np.interp(tau, self.times, self.forces)

    def __call__(self, t):
        """Return the force at instants away from the jumps (right-continuous elsewhere)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return np.array([self.on_run(np.array([instant]), instant)[0] for instant in t])


def lsim_response(m, k, c, x0, v0, force, t_end, h):
    """
    Return (t, x, v) on the grid t = 0, h, ..., t_end under a TableForce, by lsim per run.

    Every corner of the table (shifted by start, and repeated) and every jump must lie on the
    grid, so that lsim's linear interpolation is the force itself.
    """
    steps = round(t_end / h)
    t = h * np.arange(steps + 1)
    for corner in force.times:
        for j in range(math.ceil(t_end / force.period) + 1 if force.repeat else 1):
            instant = force.start + corner + j * force.period
            if instant <= t_end:
                _on_grid(instant, h)
    cuts = [0] + [_on_grid(instant, h) for instant in force.jumps(t_end)] + [steps]
    system = signal.StateSpace(np.array([[0.0, 1.0], [-k / m, -c / m]]),
                               np.array([[0.0], [1.0 / m]]), np.eye(2), np.zeros((2, 1)))
    x, v = np.empty(steps + 1), np.empty(steps + 1)
    state = np.array([x0, v0])
    for first, last in zip(cuts, cuts[1:]):
        run = t[first:last + 1]
        u = force.on_run(run, 0.5 * (run[0] + run[-1]))
        _, _, states = signal.lsim(system, u, run - run[0], X0=state)
        states = np.atleast_2d(states)
        x[first:last + 1], v[first:last + 1] = states[:, 0], states[:, 1]
        state = states[-1]
    return t, x, v


def at_stamps(t_grid, values, stamps):
    """Return the grid values at instants that lie on the grid."""
    h = t_grid[1] - t_grid[0]
    return values[[_on_grid(stamp, h) for stamp in stamps]]


def sine_piece(m, k, c, constant, amplitude, w, phase, x0, v0):
    """
    Return x(tau), v(tau) for f = constant + amplitude sin(w tau + phase) from (x0, v0).

    Underdamped systems only: x = constant / k + X sin(w tau + phase - psi) + the decaying
    homogeneous motion that matches the initial state, X = amplitude / |k - m w^2 + i c w|.
    """
    assert k > 0.0 and 0.0 < c < 2.0 * math.sqrt(k * m)
    sigma = c / (2.0 * m)
    wd = math.sqrt(k / m - sigma ** 2)
    magnitude = amplitude / math.hypot(k - m * w * w, c * w)
    psi = math.atan2(c * w, k - m * w * w)
    a = x0 - constant / k - magnitude * math.sin(phase - psi)
    b = (v0 - magnitude * w * math.cos(phase - psi) + sigma * a) / wd

    def position(tau):
        return (constant / k + magnitude * np.sin(w * tau + phase - psi)
                + np.exp(-sigma * tau) * (a * np.cos(wd * tau) + b * np.sin(wd * tau)))

    def velocity(tau):
        return (magnitude * w * np.cos(w * tau + phase - psi) + np.exp(-sigma * tau) * (
            (wd * b - sigma * a) * np.cos(wd * tau) - (wd * a + sigma * b) * np.sin(wd * tau)))

    return position, velocity


def sine_pieces_response(m, k, c, x0, v0, pieces):
    """
    Return x(t) under a force that is constant + amplitude sin(w (t - t_j) + phase) per piece.

    pieces: (t_j, constant, amplitude, w, phase), t_0 = 0, in increasing t_j; piece j acts from
    t_j until t_j+1 (the last for ever). The state is carried across the switches.
    """
    starts = [piece[0] for piece in pieces]
    motions = []
    x, v = x0, v0
    for (begin, constant, amplitude, w, phase), end in zip(pieces, starts[1:] + [None]):
        position, velocity = sine_piece(m, k, c, constant, amplitude, w, phase, x, v)
        motions.append(position)
        if end is not None:
            x, v = float(position(end - begin)), float(velocity(end - begin))

    def response(t):
        t = np.asarray(t, dtype=float)
        # Right-continuous: at a switch the new piece's motion, which starts from the same state.
        index = np.searchsorted(starts, t, side='right') - 1
        out = np.empty_like(t)
        for j, position in enumerate(motions):
            chosen = index == j
            out[chosen] = position(t[chosen] - starts[j])
        return out

    return response


def sweep_pieces(amplitude, offset, phase, start, frequencies, dwell):
    """Return the sine_pieces_response pieces of a stepped sweep from start, then free."""
    pieces = [(0.0, 0.0, 0.0, 0.0, 0.0)] if start > 0.0 else []
    pieces += [(start + j * dwell, offset, amplitude, 2 * math.pi * f, phase)
               for j, f in enumerate(frequencies)]
    pieces.append((start + len(frequencies) * dwell, offset, 0.0, 0.0, 0.0))
    return pieces


def sweep_force(amplitude, offset, phase, start, frequencies, dwell):
    """Return f(t) of a stepped sweep (right-continuous at its switches)."""
    pieces = sweep_pieces(amplitude, offset, phase, start, frequencies, dwell)
    starts = [piece[0] for piece in pieces]

    def force(t):
        t = np.asarray(t, dtype=float)
        out = np.empty_like(t)
        index = np.searchsorted(starts, t, side='right') - 1
        for j, (begin, constant, peak, w, theta) in enumerate(pieces):
            chosen = index == j
            out[chosen] = constant + peak * np.sin(w * (t[chosen] - begin) + theta)
        return out

    return force
