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

"""Inputs that once hung, crashed or returned NaN: refused with a reason, or bounded."""

import math
import os
import subprocess

import pytest
from ros_harness import executable_path
from sdof_ros.interface.parameter_spec import validate
from sdof_ros.interface.parameters import check_oscillator
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import format_number
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.force_table import ForceTable
from sdof_ros.physics.force_table import ForceTableError
from sdof_ros.physics.force_table import load_force_table
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.system import SdofSystem
from sdof_ros.physics.time_response import time_response

DEFAULTS = {spec.name: spec.default for spec in OSCILLATOR_PARAMETERS}


def reason_for(changes, table=None):
    values = {**DEFAULTS, **changes}
    return validate(OSCILLATOR_PARAMETERS, values) or check_oscillator(values, table)


@pytest.mark.parametrize('changes, words', [
    ({'excitation.type': 'periodic', 'excitation.phase': 1.7976931348623157e308},
     'excitation.phase must be'),
    ({'excitation.type': 'impulse', 'excitation.impulse': 1.0, 'excitation.period': 1e-3,
      'rate': 1.0}, 'more than 100 per step'),
    ({'excitation.type': 'sweep', 'excitation.amplitude': 1.0, 'excitation.sweep_dwell': 1e-12,
      'rate': 100.0}, 'shorter than a step'),
])
def test_event_storms_and_overflowing_angles_are_refused(changes, words):
    reason = reason_for(changes)
    assert reason is not None and words in reason, reason


def test_a_table_denser_than_the_steps_is_refused():
    table = ForceTable([i * 1e-6 for i in range(1000)], [1.0] * 1000)
    reason = reason_for({'excitation.type': 'table', 'excitation.amplitude': 1.0}, table)
    assert 'per step' in reason


@pytest.mark.parametrize('load, error', [(load_force_table, ForceTableError),
                                         (load_model, ModelError)])
def test_a_fifo_is_refused_without_blocking(tmp_path, load, error):
    fifo = tmp_path / 'pipe'
    os.mkfifo(fifo)
    with pytest.raises(error, match='not a regular file'):
        load(str(fifo))


def test_an_unstable_response_ends_at_the_state_limit():
    rows = exact_response(SdofSystem(1.0, 100.0, -50.0), 0.01, 6000, 0.1, state_limit=1e9)
    assert 1 < len(rows) < 6001
    assert all(math.isfinite(v) for v in rows.ravel())
    assert abs(rows[-1, 1]) <= 1e9


def test_simulate_stops_a_diverging_run_with_its_reason(tmp_path):
    output = tmp_path / 'run.csv'
    run = subprocess.run([str(executable_path('simulate')), '--damping', '-50',
                          '--duration', '60', '--output', str(output)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode != 0
    assert 'error: the motion diverged: |q| passed state_limit' in run.stderr
    lines = output.read_text().splitlines()
    assert 1 < len(lines) < 6002
    assert 'nan' not in output.read_text() and 'inf' not in output.read_text()


def test_quantities_that_leave_double_precision_are_undefined():
    assert format_number(math.inf) == format_number(math.nan) == 'undefined'
    # The slow pole of this set underflows to zero: no time constant, no division by zero.
    measures = time_response(characterize(SdofSystem(1e-8, 1e-300, 1e30)))
    assert measures.time_constant is None and measures.settling_time is None


def test_a_table_whose_scaled_peak_passes_force_limit_is_refused():
    table = ForceTable([0.0, 1.0, 2.0], [0.0, -3.0, 1.0])
    assert table.peak == 3.0 and table.shortest_interval == 1.0
    scaled = {'excitation.type': 'table', 'excitation.amplitude': 1e9 / 3.0}
    assert reason_for(scaled, table) is None
    assert 'beyond force_limit' in reason_for({**scaled, 'force_limit': 1e8}, table)
