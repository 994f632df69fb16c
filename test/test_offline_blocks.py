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

"""The offline response in blocks of matrix products equals the integrator's steps."""

import math

import numpy as np
import pytest

from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.force_table import ForceTable
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.offline import response_chunks
from sdof_ros.physics.offline import stepped_response
from sdof_ros.physics.system import SdofSystem

SYSTEM = SdofSystem(2.0, 80.0, 0.6)
DT, STEPS, X0, V0 = 2e-3, 1200, 0.01, -0.1
TABLE = ForceTable((0.0, 0.0333, 0.1, 0.1005, 0.31), (0.5, 2.0, -1.0, 1.5, 0.0))

# Every kind of event that splits a block, each off the step grid.
CASES = {
    'free': Excitation(),
    'start_time': Excitation('harmonic', amplitude=1.5, frequency=1.3, phase=0.2,
                             start_time=0.2371),
    'impulse': Excitation('impulse', impulse=0.3, period=0.5707, start_time=0.1003),
    'impulse at t = 0': Excitation('impulse', impulse=0.2),
    'sweep': Excitation('sweep', amplitude=1.0, offset=0.1, start_time=0.0107, sweep_start=0.5,
                        sweep_stop=3.0, sweep_steps=5, sweep_dwell=0.4123),
    'table': Excitation('table', amplitude=2.0, offset=-0.3, start_time=0.0105, table=TABLE),
    'repeated table': Excitation('table', amplitude=2.0, offset=-0.3, start_time=0.0105,
                                 repeat=True, table=TABLE),
    'periodic': Excitation('periodic', amplitude=1.0, frequency=2.0, harmonics=5),
    'base': Excitation('base', amplitude=0.02, frequency=1.1, phase=0.2, start_time=0.0123),
    'constant': Excitation('constant', amplitude=0.7, start_time=1.0001),
}


@pytest.mark.parametrize('name', sorted(CASES))
def test_blocks_equal_the_steps(name):
    excitation = CASES[name]
    blocks = exact_response(SYSTEM, DT, STEPS, X0, V0, excitation)
    steps = stepped_response(SYSTEM, DT, STEPS, X0, V0, excitation)
    assert blocks.shape == steps.shape == (STEPS + 1, 9)
    scale = np.maximum(np.max(np.abs(steps), axis=0), 1e-300)
    assert np.max(np.abs(blocks - steps) / scale) <= 1e-12
    assert np.array_equal(blocks[:, 0], steps[:, 0])
    # The force is the excitation's closed form, and the energy ledger balances.
    expected = [excitation.force(t, SYSTEM) for t in blocks[:, 0]]
    np.testing.assert_allclose(blocks[:, 4], expected, rtol=0.0, atol=1e-12)
    energy = blocks[:, 5] + blocks[:, 6] + blocks[:, 7] - blocks[:, 8]
    assert np.max(np.abs(energy - energy[0])) <= 1e-12


def test_chunks_of_any_size_give_the_same_rows():
    excitation = CASES['impulse']
    whole = exact_response(SYSTEM, DT, STEPS, X0, V0, excitation)
    scale = np.maximum(np.max(np.abs(whole), axis=0), 1e-300)
    for size in (1, 7, 1000, 10 ** 6):
        chunks = list(response_chunks(SYSTEM, DT, STEPS, X0, V0, excitation, chunk_rows=size))
        assert all(1 <= len(chunk) <= size for chunk in chunks)
        assert np.max(np.abs(np.concatenate(chunks) - whole) / scale) <= 1e-13


def test_an_unstable_response_ends_where_the_steps_end():
    system = SdofSystem(1.0, 100.0, -5.0)
    blocks = exact_response(system, 0.01, 5000, 0.1, state_limit=1e6)
    steps = stepped_response(system, 0.01, 5000, 0.1, state_limit=1e6)
    assert 100 < len(blocks) == len(steps) < 5001
    np.testing.assert_allclose(blocks, steps, rtol=1e-11, atol=1e-300)
    # Far past double precision: every row kept is finite.
    rows = exact_response(system, 0.01, 200_000, 0.1, state_limit=1e300)
    assert len(rows) < 200_001 and np.all(np.isfinite(rows))


def test_a_long_undamped_run_stays_on_the_closed_form():
    # 1e6 steps without an event: one block whose states carry at most 20 products each.
    m, k = 1.0, 100.0
    rows = exact_response(SdofSystem(m, k, 0.0), 1e-3, 10 ** 6, 0.01)
    t = rows[:, 0]
    assert np.max(np.abs(rows[:, 1] - 0.01 * np.cos(10.0 * t))) <= 1e-12
    energy = rows[:, 5] + rows[:, 6]
    assert np.max(np.abs(energy - 0.5 * k * 0.01 ** 2)) <= 1e-12 * 0.5 * k * 0.01 ** 2 * 100
    assert math.isclose(rows[-1, 0], 1000.0)
