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

"""Exact discrete-time stepping of the SDOF system under its excitation."""

import math
import threading

import numpy as np
from scipy.linalg import expm

from sdof_ros.physics.excitation import NO_EXCITATION

__all__ = ['discretize', 'ExactIntegrator']

_EPSILON = float(np.finfo(float).eps)


def discretize(system, dt):
    """
    Return the exact one-step transition of a system over dt seconds.

    The force is held constant over the step (zero-order hold), so
    x[k+1] = Phi x[k] + Gamma f[k] holds exactly for the linear model: both come from one matrix
    exponential of the augmented matrix [[A, B], [0, 0]] * dt (Van Loan), as in
    scipy.signal.cont2discrete with method 'zoh'.

    Parameters
    ----------
    system : SdofSystem
        The continuous-time system.
    dt : float
        The step in seconds, > 0.

    Returns
    -------
    phi : ndarray, shape (2, 2)
        State transition matrix expm(A dt).
    gamma : ndarray, shape (2,)
        Response of the state to a unit force held over the step.

    Raises
    ------
    ValueError
        If dt is not > 0.

    Examples
    --------
    >>> from sdof_ros.physics.system import SdofSystem
    >>> phi, gamma = discretize(SdofSystem(1.0, 0.0, 0.0), dt=0.5)
    >>> phi.tolist(), gamma.tolist()
    ([[1.0, 0.5], [0.0, 1.0]], [0.125, 0.5])

    """
    if not dt > 0.0:
        raise ValueError(f'dt must be > 0 s, got {dt!r}')
    return _zoh(system.state_matrix(), system.input_matrix()[:, 0], dt)


def _quadratic_integral(matrix, weight, tau):
    """Return the integral over [0, tau] of expm(M^T s) W expm(M s) ds (Van Loan, 1978)."""
    n = matrix.shape[0]
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -matrix.T
    block[:n, n:] = weight
    block[n:, n:] = matrix
    exponential = expm(block * tau)
    return exponential[n:, n:].T @ exponential[:n, n:]


# The last few transitions, by their augmented matrix: a parameter set is checked, then applied,
# and both need the same exponential; sweeps and resets come back to earlier ones. A node
# checks on its executor while its stepping thread may build a piece of a step.
_TRANSITIONS = {}
_MAX_TRANSITIONS = 16
_TRANSITIONS_LOCK = threading.Lock()


def _zoh(state_matrix, input_vector, tau):
    n = state_matrix.shape[0]
    augmented = np.zeros((n + 1, n + 1))
    augmented[:n, :n] = state_matrix * tau
    augmented[:n, n] = input_vector * tau
    key = augmented.tobytes()
    found = _TRANSITIONS.get(key)
    if found is None:
        transition = expm(augmented)
        transition.flags.writeable = False   # shared by every caller of this key
        found = transition[:n, :n], transition[:n, n]
        with _TRANSITIONS_LOCK:
            if len(_TRANSITIONS) >= _MAX_TRANSITIONS:
                _TRANSITIONS.pop(next(iter(_TRANSITIONS)))
            _TRANSITIONS[key] = found
    return found


class _Exosystem:
    """
    One configuration of the augmented plant + exosystem, with its transitions.

    The state is z = (q, v, w): w holds a cosine and a sine per harmonic (rate n * rate) and,
    for a table, the force value and slope of the segment in effect (value' = slope,
    slope' = 0). The force on the mass is output . w + the constant + the held force u.
    """

    # Pieces of a split step, by length: a table sampled at a fixed spacing off the step grid
    # splits steps into the same lengths over and over, so each costs its exponentials once.
    MAX_PIECES = 256

    def __init__(self, system, terms, rate, ramp, constant, dt, track_energy):
        size = 2 + 2 * len(terms) + (2 if ramp else 0)
        matrix = np.zeros((size, size))
        matrix[:2, :2] = system.state_matrix()
        output = np.zeros(size)
        for index, (harmonic, cosine, sine) in enumerate(terms):
            c, s = 2 + 2 * index, 3 + 2 * index
            omega = harmonic * rate
            matrix[c, s], matrix[s, c] = -omega, omega   # d cos/dt = -w sin, d sin/dt = w cos
            output[c], output[s] = cosine, sine
        if ramp:
            matrix[size - 2, size - 1] = 1.0   # the value grows at the slope
            output[size - 2] = 1.0
        matrix[1, :] += output / system.mass          # the force drives the acceleration
        input_vector = np.zeros(size)
        input_vector[1] = 1.0 / system.mass
        self.system = system
        self.matrix, self.input_vector, self.output = matrix, input_vector, output[2:]
        self.harmonics = [harmonic for harmonic, _, _ in terms]
        self.rate, self.ramp, self.constant = rate, ramp, constant
        self.track_energy = track_energy
        self.full = self._transition(dt)
        self.pieces = {}

    @property
    def size(self):
        """Return the number of exosystem states."""
        return self.matrix.shape[0] - 2

    def piece(self, tau):
        """Return (phi, gamma, energy forms or None) over tau seconds, cached by tau."""
        found = self.pieces.get(tau)
        if found is None:
            if len(self.pieces) >= self.MAX_PIECES:
                self.pieces.clear()
            found = self.pieces[tau] = self._transition(tau)
        return found

    def _transition(self, tau):
        phi, gamma = _zoh(self.matrix, self.input_vector, tau)
        return phi, gamma, self._energy_matrices(tau) if self.track_energy else None

    def _energy_matrices(self, tau):
        """Return the quadratic forms of (state, u) giving dissipation and work over tau."""
        size = self.matrix.shape[0]
        with_input = np.zeros((size + 1, size + 1))   # u is a constant state over the step
        with_input[:size, :size] = self.matrix
        with_input[:size, size] = self.input_vector
        velocity = np.zeros(size + 1)
        velocity[1] = 1.0
        force = np.concatenate(([0.0, 0.0], self.output, [1.0]))   # f = H w + u
        dissipation = self.system.damping * np.outer(velocity, velocity)
        power = 0.5 * (np.outer(force, velocity) + np.outer(velocity, force))
        return (_quadratic_integral(with_input, dissipation, tau),
                _quadratic_integral(with_input, power, tau))


class ExactIntegrator:
    """
    Advance (q, dq/dt) exactly, driven by a built-in excitation and a held external force.

    The excitation's continuous part is the output of a linear exosystem augmented to the
    plant: a cosine and a sine per harmonic, or for a table the value and slope of the
    segment in effect (a first-order hold). One matrix exponential per step advances both
    with no discretisation error at any frequency. The external force passed to step() is
    held over the step (zero-order hold).

    Events split the step at their instants: the excitation switching on at its start_time,
    an impulse, a sample of a table (where the slope changes) and a switch of a sweep (where
    the rate changes; each dwell's transition is built once). At every event the exosystem is
    set again from the excitation's closed form, so no rounding accumulates from one event to
    the next, and any number of events in one step is exact. A step without events is a few
    multiplications with the cached one-step transition; a piece of a split step costs one
    matrix exponential (three with track_energy; tens of microseconds each, more on a loaded
    machine) the first time its length occurs. Piece lengths are rounded to a power of two of
    4 to 8 ulps of the clock, below the rounding of the event instants themselves, so a table
    sampled on the step grid costs no exponential at all, one sampled at a fixed spacing off it
    a few per doubling of the time, and only irregular samples one per piece.

    Time is the excitation's clock, k * dt from the last reset (rebased when dt changes), never
    a running sum.

    With track_energy, the energy dissipated by the damper and the work done by the forces
    are integrated exactly too: over a step both are quadratic forms of the state and the
    held force, whose matrices come from one more matrix exponential (Van Loan).

    Parameters
    ----------
    system : SdofSystem
        The system to integrate.
    dt : float
        The step in s, > 0.
    position : float
        Initial q, in m (rad).
    velocity : float
        Initial dq/dt, in m/s (rad/s).
    excitation : Excitation
        The built-in excitation (default: none).
    track_energy : bool
        Also integrate dissipated_energy and input_work.

    Attributes
    ----------
    dissipated_energy : float
        Energy dissipated by the damper since the last reset, the integral of c (dq/dt)^2, in
        J; kept at 0 without track_energy.
    input_work : float
        Work done by the excitation, the held forces and the impulses since the last reset,
        the integral of f dq/dt, in J; without track_energy only the impulses' work is
        counted. For a base excitation f is the equivalent force c dy/dt + k y on the
        absolute q, so kinetic + potential (1/2 k q^2) + dissipated - input_work still stays
        the initial energy, with the damper's c (dq/dt)^2 rather than c (dq/dt - dy/dt)^2.

    Raises
    ------
    ValueError
        If dt is not > 0, or a base excitation's force overflows for the system.

    Examples
    --------
    Undamped, released from q = 0.1 m: the exact step lands on 0.1 cos(omega_n t).

    >>> import math
    >>> from sdof_ros.physics.system import SdofSystem
    >>> integrator = ExactIntegrator(SdofSystem(1.0, 100.0, 0.0), dt=0.01, position=0.1)
    >>> for _ in range(50):
    ...     q, v = integrator.step()
    >>> abs(q - 0.1 * math.cos(10.0 * integrator.time)) < 1e-12
    True

    """

    # Sweep dwells kept built; a reset replays them, a long sweep visits each once.
    MAX_CONFIGURATIONS = 64

    def __init__(self, system, dt, position=0.0, velocity=0.0, excitation=NO_EXCITATION,
                 track_energy=False):
        self._track_energy = track_energy
        self.dissipated_energy = 0.0
        self.input_work = 0.0
        self._dt = None
        self._system = system
        self._excitation = excitation
        self._time_origin = 0.0
        self._steps = 0
        # The plant state as floats (scalar arithmetic beats numpy for two numbers); the
        # exosystem state, which evolves on its own, as an array.
        self._q = self._v = 0.0
        self._w = np.zeros(0)
        self.set_system(system, dt)
        self.reset(position, velocity)

    @property
    def system(self):
        """Return the system being integrated."""
        return self._system

    @property
    def dt(self):
        """Return the step in seconds."""
        return self._dt

    @property
    def excitation(self):
        """Return the built-in excitation."""
        return self._excitation

    @property
    def time(self):
        """Return the excitation clock, in seconds since the last reset."""
        return self._time_origin + self._steps * self._dt

    @property
    def position(self):
        """Return q (m or rad)."""
        return self._q

    @property
    def velocity(self):
        """Return dq/dt (m/s or rad/s)."""
        return self._v

    def set_system(self, system, dt=None):
        """
        Change the system or the step; position, velocity and time are kept.

        A base excitation's force, c dy/dt + k y, follows the new system from now on.

        Parameters
        ----------
        system : SdofSystem
            The new system.
        dt : float or None
            The new step in s, > 0; None keeps the current one.

        Raises
        ------
        ValueError
            If dt is not > 0, or a base excitation's force overflows for the system.

        """
        if dt is not None and dt != self._dt:
            if not dt > 0.0:
                raise ValueError(f'dt must be > 0 s, got {dt!r}')
            if self._dt is not None:
                self._time_origin, self._steps = self.time, 0
            self._dt = dt
        self._system = system
        self._build()

    def set_excitation(self, excitation):
        """
        Change the excitation; position, velocity and time are kept.

        Parameters
        ----------
        excitation : Excitation
            The new built-in excitation, on the current clock: one already past its
            start_time takes effect at once, at the phase (table segment, sweep dwell) it
            has now.

        Raises
        ------
        ValueError
            If a base excitation's force overflows for the system.

        """
        self._excitation = excitation
        self._build()

    def reset(self, position, velocity):
        """
        Set the state and put the excitation time back to zero.

        The energy counters restart at zero; an impulse due at t = 0 is applied at once.

        Parameters
        ----------
        position : float
            q, in m (rad).
        velocity : float
            dq/dt, in m/s (rad/s).

        """
        self._time_origin, self._steps = 0.0, 0
        self.dissipated_energy = self.input_work = 0.0
        self._q, self._v = float(position), float(velocity)
        self._switch_exosystem(0.0)
        if self._started and self._excitation.start_time == 0.0:
            for _ in self._excitation.impulse_times(-1.0, 0.0):
                self.apply_impulse(self._excitation.impulse)
        self._next_event = self._excitation.next_event_after(0.0)

    def apply_impulse(self, impulse):
        """
        Jump the velocity by impulse / mass: an impulse applied now.

        Parameters
        ----------
        impulse : float
            N*s (N*m*s); its work goes into input_work.

        """
        before = self._v
        self._v += impulse / self._system.mass
        # Work of an impulse: impulse times the mean of the velocities before and after.
        self.input_work += impulse * 0.5 * (before + self._v)

    def excitation_force(self):
        """
        Return the built-in excitation's force in effect now.

        Returns
        -------
        float
            N (N*m), impulses excluded; zero before the excitation's start_time. For a base
            excitation the equivalent force c dy/dt + k y; for a table its closed form
            (Excitation.force), which at the last sample of a table that does not repeat is
            still that sample's value.

        """
        if not self._started:
            return 0.0
        if self._excitation.kind == 'table':
            return self._excitation.force(self.time)
        if self._w.size:
            return float(self._exo.output @ self._w) + self._exo.constant
        return self._exo.constant

    def step(self, force=0.0):
        """
        Advance one step with an external force held over it.

        Parameters
        ----------
        force : float
            N (N*m), added to the built-in excitation for this step.

        Returns
        -------
        q : float
            Position at the end of the step, in m (rad).
        v : float
            Velocity at the end of the step, in m/s (rad/s).

        """
        end = self._time_origin + (self._steps + 1) * self._dt
        if end < self._next_event:
            self._full_step(force)
        else:
            self._split_step(self.time, end, force)
        self._steps += 1
        return self._q, self._v

    def _full_step(self, force):
        # No event can fall inside this step: the common case, kept short.
        if self._track_energy:
            self._account(self._exo.full[2], force)
        q, v = self._q, self._v
        u = force + self._exo.constant if self._started else force
        q_next = self._p00 * q + self._p01 * v + self._g0 * u
        v_next = self._p10 * q + self._p11 * v + self._g1 * u
        w = self._w
        if w.size:
            dq, dv = (self._phi_xw @ w).tolist()
            q_next += dq
            v_next += dv
            self._w = self._phi_ww @ w
        self._q, self._v = q_next, v_next

    def _split_step(self, start, end, force):
        excitation = self._excitation
        impulses = set(excitation.impulse_times(start, end))
        # Piece lengths are rounded to a power of two of 4 to 8 ulps of the clock, no more than
        # the rounding of the event instants themselves: then the pieces between samples at a
        # fixed spacing share a few lengths, whose transitions are cached.
        quantum = 2.0 ** math.frexp(4.0 * _EPSILON * max(
            abs(start), abs(end), abs(excitation.start_time), self._dt))[1]
        cursor = start
        for instant in excitation.event_times(start, end):
            self._advance(instant - cursor, force, quantum)
            cursor = instant
            self._switch_exosystem(instant)
            if instant in impulses:
                self.apply_impulse(excitation.impulse)
        self._advance(end - cursor, force, quantum)
        self._next_event = excitation.next_event_after(end)

    def _advance(self, tau, force, quantum):
        """Advance part of a step, tau seconds (rounded to the quantum), exactly."""
        tau = round(tau / quantum) * quantum
        if tau <= 0.0:
            return   # two events at one instant, up to rounding
        exo = self._exo
        phi, gamma, forms = exo.full if abs(tau - self._dt) <= quantum else exo.piece(tau)
        if self._track_energy:
            self._account(forms, force)
        u = force + exo.constant if self._started else force
        z = phi @ self._augmented_state() + gamma * u
        self._q, self._v, self._w = float(z[0]), float(z[1]), z[2:]

    def _augmented_state(self):
        return np.concatenate(([self._q, self._v], self._w))

    def _build(self):
        """Forget the built transitions and set the exosystem at the current time."""
        self._configurations = {}
        self._configuration = self._exo = None
        self._switch_exosystem(self.time)
        self._next_event = self._excitation.next_event_after(self.time)

    def _configure(self, key):
        """Use the exosystem of a configuration (a sweep's dwell), building it once."""
        exo = self._configurations.get(key)
        if exo is None:
            excitation = self._excitation
            rate = excitation.angular_frequency
            if excitation.kind == 'sweep':
                frequencies = excitation.sweep_frequencies()
                terms = excitation.fourier_terms() if key < len(frequencies) else []
                rate = 2.0 * math.pi * frequencies[key] if terms else 0.0
            else:
                terms = excitation.fourier_terms(self._system)
            exo = _Exosystem(self._system, terms, rate, excitation.kind == 'table',
                             excitation.constant, self._dt, self._track_energy)
            if len(self._configurations) >= self.MAX_CONFIGURATIONS:
                self._configurations.clear()
            self._configurations[key] = exo
        self._configuration, self._exo = key, exo
        phi, gamma = exo.full[0], exo.full[1]
        (self._p00, self._p01), (self._p10, self._p11) = phi[:2, :2].tolist()
        self._g0, self._g1 = gamma[:2].tolist()
        self._phi_xw, self._phi_ww = phi[:2, 2:], phi[2:, 2:]

    def _account(self, forms, force):
        u = force + self._exo.constant if self._started else force
        z = np.append(self._augmented_state(), u)
        dissipation, work = forms
        self.dissipated_energy += float(z @ dissipation @ z)
        self.input_work += float(z @ work @ z)

    def _switch_exosystem(self, t):
        """Set the exosystem to its closed form at time t (zero before the start)."""
        excitation = self._excitation
        self._started = excitation.kind != 'none' and t >= excitation.start_time
        key = None
        reference = excitation.start_time
        if excitation.kind == 'sweep':
            key = min(max(excitation.sweep_dwell_at(t), 0), excitation.sweep_steps)
            reference = excitation.start_time + key * excitation.sweep_dwell   # its switch
        if self._exo is None or key != self._configuration:
            self._configure(key)
        exo = self._exo
        w = np.zeros(exo.size)
        if self._started:
            theta = exo.rate * (t - reference) + excitation.phase
            for index, harmonic in enumerate(exo.harmonics):
                w[2 * index] = math.cos(harmonic * theta)
                w[2 * index + 1] = math.sin(harmonic * theta)
            if exo.ramp:
                w[-2:] = excitation.table_hold(t)
        self._w = w
