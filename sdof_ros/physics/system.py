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

"""The equivalent single-degree-of-freedom system m q'' + c q' + k q = f."""

from dataclasses import dataclass
import math

import numpy as np

__all__ = ['SdofSystem']


@dataclass(frozen=True)
class SdofSystem:
    """
    One equivalent mass, spring and damper: m q'' + c q' + k q = f.

    The coordinate q is either linear (m) or angular (rad); the units of the coefficients follow
    from it: mass in kg or kg*m^2, stiffness in N/m or N*m/rad, damping in N*s/m or N*m*s/rad.
    Stiffness and damping may be zero or negative (no restoring force, negative stiffness,
    self-excitation); only the mass must be positive.

    Parameters
    ----------
    mass : float
        m, in kg (kg*m^2 for an angular coordinate), > 0.
    stiffness : float
        k, in N/m (N*m/rad).
    damping : float
        c, in N*s/m (N*m*s/rad).

    Raises
    ------
    ValueError
        If a coefficient is not a finite number (a bool is not one), or the mass is not
        positive.

    Examples
    --------
    >>> system = SdofSystem(mass=2.0, stiffness=50.0, damping=1.0)
    >>> system.state_matrix().tolist()
    [[0.0, 1.0], [-25.0, -0.5]]

    """

    mass: float
    stiffness: float
    damping: float

    def __post_init__(self):
        for name in ('mass', 'stiffness', 'damping'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f'{name} must be a number, got {value!r}')
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value!r}')
        if self.mass <= 0.0:
            raise ValueError(f'mass must be > 0, got {self.mass!r}')

    def state_matrix(self):
        """
        Return A of dx/dt = A x + B f for the state x = (q, dq/dt).

        Returns
        -------
        ndarray, shape (2, 2)
            [[0, 1], [-k/m, -c/m]], in 1/s^2 and 1/s.

        """
        return np.array([[0.0, 1.0],
                         [-self.stiffness / self.mass, -self.damping / self.mass]])

    def input_matrix(self):
        """
        Return B of dx/dt = A x + B f, a column for the external force f.

        Returns
        -------
        ndarray, shape (2, 1)
            [[0], [1/m]], in 1/kg (1/(kg*m^2)).

        """
        return np.array([[0.0], [1.0 / self.mass]])
