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

import numpy as np
from scipy.linalg import expm

from sdof_ros.physics.excitation import NO_EXCITATION

__all__ = ['discretize', 'ExactIntegrator']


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


def _zoh(state_matrix, input_vector, tau):
    n = state_matrix.shape[0]
    augmented = np.zeros((n + 1, n + 1))
    augmented[:n, :n] = state_matrix * tau
    augmented[:n, n] = input_vector * tau
    transition = expm(augmented)
    return transition[:n, :n], transition[:n, n]


class ExactIntegrator:
    """
    Advance (q, dq/dt) exactly, driven by a built-in excitation and a held external force.

    The excitation's harmonics are states w of a linear exosystem (a cosine and a sine per
    harmonic), augmented to the plant, so one matrix exponential per step advances both with
    no discretisation error at any frequency. The external force passed to step() is held over
    the step (zero-order hold). An event inside a step (the excitation switching on at its
    start_time, or an impulse) splits the step at the event's instant.

    Time is the excitation's clock, k * dt from the last reset (rebased when dt changes), never
    a running sum.

    With track_energy, the energy dissipated by the damper and the work done by the external
    forces are integrated exactly too: over a step both are quadratic forms of the state and the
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
        Energy dissipated by the damper since the last reset, in J; kept at 0 without
        track_energy.
    input_work : float
        Work done by the excitation, the held forces and the impulses since the last reset, in
        J; without track_energy only the impulses' work is counted.

    Raises
    ------
    ValueError
        If dt is not > 0.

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

        Parameters
        ----------
        system : SdofSystem
            The new system.
        dt : float or None
            The new step in s, > 0; None keeps the current one.

        Raises
        ------
        ValueError
            If dt is not > 0.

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
            start_time takes effect at once, at the phase it has now.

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
            N (N*m), impulses excluded; zero before the excitation's start_time.

        """
        if not self._started:
            return 0.0
        if self._w.size:
            return float(self._output_w @ self._w) + self._excitation.constant
        return self._excitation.constant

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
            self._account(self._energy_forms, force)
        q, v = self._q, self._v
        u = force + self._constant if self._started else force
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
        events = set(impulses)
        if not self._started and excitation.kind != 'none' and (
                start < excitation.start_time <= end):
            events.add(excitation.start_time)
        cursor = start
        for instant in sorted(events):
            self._advance(instant - cursor, force)
            cursor = instant
            if not self._started and instant == excitation.start_time:
                self._switch_exosystem(instant)
            if instant in impulses:
                self.apply_impulse(excitation.impulse)
        self._advance(end - cursor, force)
        self._next_event = excitation.next_event_after(end)

    def _advance(self, tau, force):
        """Advance part of a step, tau seconds, through the full augmented transition."""
        if tau <= 0.0:
            return
        if self._track_energy:
            self._account(self._energy_matrices(tau), force)
        phi, gamma = _zoh(self._matrix, self._input_vector, tau)
        u = force + self._constant if self._started else force
        z = phi @ self._augmented_state() + gamma * u
        self._q, self._v, self._w = float(z[0]), float(z[1]), z[2:]

    def _augmented_state(self):
        return np.concatenate(([self._q, self._v], self._w))

    def _build(self):
        """Build the augmented exosystem matrices and their one-step transition."""
        system, excitation = self._system, self._excitation
        terms = excitation.fourier_terms()
        size = 2 + 2 * len(terms)
        matrix = np.zeros((size, size))
        matrix[:2, :2] = system.state_matrix()
        output = np.zeros(size)
        for index, (harmonic, cosine, sine) in enumerate(terms):
            c, s = 2 + 2 * index, 3 + 2 * index
            rate = harmonic * excitation.angular_frequency
            matrix[c, s], matrix[s, c] = -rate, rate   # d cos/dt = -w sin, d sin/dt = w cos
            output[c], output[s] = cosine, sine
        matrix[1, :] += output / system.mass           # the force drives the acceleration
        input_vector = np.zeros(size)
        input_vector[1] = 1.0 / system.mass
        self._matrix, self._input_vector = matrix, input_vector
        self._output_w = output[2:]
        self._terms = terms
        self._constant = excitation.constant
        phi, gamma = _zoh(matrix, input_vector, self._dt)
        (self._p00, self._p01), (self._p10, self._p11) = phi[:2, :2].tolist()
        self._g0, self._g1 = gamma[:2].tolist()
        self._phi_xw, self._phi_ww = phi[:2, 2:], phi[2:, 2:]
        if self._track_energy:
            self._energy_forms = self._energy_matrices(self._dt)
        self._switch_exosystem(self.time)
        self._next_event = excitation.next_event_after(self.time)

    def _energy_matrices(self, tau):
        """Return the quadratic forms of (state, u) giving dissipation and work over tau."""
        size = self._matrix.shape[0]
        with_input = np.zeros((size + 1, size + 1))   # u is a constant state over the step
        with_input[:size, :size] = self._matrix
        with_input[:size, size] = self._input_vector
        velocity = np.zeros(size + 1)
        velocity[1] = 1.0
        force = np.concatenate(([0.0, 0.0], self._output_w, [1.0]))   # f = H w + u
        dissipation = self._system.damping * np.outer(velocity, velocity)
        power = 0.5 * (np.outer(force, velocity) + np.outer(velocity, force))
        return (_quadratic_integral(with_input, dissipation, tau),
                _quadratic_integral(with_input, power, tau))

    def _account(self, forms, force):
        u = force + self._constant if self._started else force
        z = np.append(self._augmented_state(), u)
        dissipation, work = forms
        self.dissipated_energy += float(z @ dissipation @ z)
        self.input_work += float(z @ work @ z)

    def _switch_exosystem(self, t):
        """Set the exosystem states to their closed form at time t (zero before the start)."""
        excitation = self._excitation
        self._started = excitation.kind != 'none' and t >= excitation.start_time
        theta = excitation.angular_frequency * (t - excitation.start_time) + excitation.phase
        w = np.zeros(2 * len(self._terms))
        if self._started:
            for index, (harmonic, _, _) in enumerate(self._terms):
                w[2 * index] = math.cos(harmonic * theta)
                w[2 * index + 1] = math.sin(harmonic * theta)
        self._w = w
