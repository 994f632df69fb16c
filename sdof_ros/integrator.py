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

"""Exact discrete-time stepping of the SDOF system under a zero-order-hold force."""

import numpy as np
from scipy.linalg import expm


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

    """
    if not dt > 0.0:
        raise ValueError(f'dt must be > 0 s, got {dt!r}')
    augmented = np.zeros((3, 3))
    augmented[:2, :2] = system.state_matrix() * dt
    augmented[:2, 2:] = system.input_matrix() * dt
    transition = expm(augmented)
    return transition[:2, :2], transition[:2, 2]


class ExactIntegrator:
    """
    Advance (q, dq/dt) one step at a time with the exact transition.

    The coefficients are kept as plain floats: for a 2x2 system, scalar arithmetic costs less
    than a numpy matrix product per step, and the step runs once per published message.
    """

    def __init__(self, system, dt, position=0.0, velocity=0.0):
        self.position = float(position)
        self.velocity = float(velocity)
        self.set_system(system, dt)

    @property
    def system(self):
        """Return the system being integrated."""
        return self._system

    @property
    def dt(self):
        """Return the step in seconds."""
        return self._dt

    def set_system(self, system, dt=None):
        """Change the system or the step; the current state is kept."""
        if dt is None:
            dt = self._dt
        phi, gamma = discretize(system, dt)
        (self._p00, self._p01), (self._p10, self._p11) = phi.tolist()
        self._g0, self._g1 = gamma.tolist()
        self._system = system
        self._dt = dt

    def reset(self, position, velocity):
        """Set the state."""
        self.position = float(position)
        self.velocity = float(velocity)

    def step(self, force=0.0):
        """Advance one step with the force (N or N*m) held over it; return (q, dq/dt)."""
        q, v = self.position, self.velocity
        self.position = self._p00 * q + self._p01 * v + self._g0 * force
        self.velocity = self._p10 * q + self._p11 * v + self._g1 * force
        return self.position, self.velocity
