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

"""Offline simulation: the oscillator's exact steps without a ROS graph, as fast as possible."""

import numpy as np

from sdof_ros.physics.integrator import ExactIntegrator

RESPONSE_COLUMNS = ('t', 'x', 'v', 'a', 'f', 'kinetic', 'potential', 'dissipated', 'input_work')


def exact_response(system, dt, steps, position=0.0, velocity=0.0, excitation=None):
    """
    Return the response at t_k = k dt, k = 0..steps, one row per instant.

    Columns (RESPONSE_COLUMNS): time (s), position, velocity, acceleration, the excitation
    force at t_k, kinetic and potential energy, energy dissipated by the damper and work done
    by the force since t = 0 (J). Kinetic + potential + dissipated - input_work stays equal to
    the initial energy.
    """
    kwargs = {} if excitation is None else {'excitation': excitation}
    integrator = ExactIntegrator(system, dt, position, velocity, track_energy=True, **kwargs)
    m, k, c = system.mass, system.stiffness, system.damping
    rows = np.empty((steps + 1, len(RESPONSE_COLUMNS)))
    for index in range(steps + 1):
        if index:
            integrator.step()
        q, v, f = integrator.position, integrator.velocity, integrator.excitation_force()
        rows[index] = (index * dt, q, v, (f - c * v - k * q) / m, f, 0.5 * m * v * v,
                       0.5 * k * q * q, integrator.dissipated_energy, integrator.input_work)
    return rows
