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

"""The analyze report on recordings built in memory: which model it compares with, and how."""

import math

from closed_forms import free_response
import numpy as np
import pytest
from sdof_ros.analysis.bag import Recording
from sdof_ros.analysis.bag import Status
from sdof_ros.analysis.report import analyze
from sdof_ros.analysis.report import model_status
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import key_values
from sdof_ros.physics.system import SdofSystem


def status(stamp_ns, target, m, k, c):
    values = dict(key_values(characterize(SdofSystem(m, k, c))))
    return Status(stamp_ns, f'sdof: {target}', target, 0, values)


def recording(topic='/sdof/state', statuses=(), m=1.0, k=100.0, c=1.0):
    stamps = np.arange(1001, dtype=np.int64) * 10_000_000
    t, h = stamps * 1e-9, 1e-6
    x = free_response(m, k, c, 0.1, 0.0)
    velocity = (x(t + h) - x(t - h)) / (2.0 * h)  # central difference, error ~1e-10
    return Recording(path='memory', topic=topic, joint='sdof', stamps_ns=stamps, position=x(t),
                     velocity=velocity, effort=np.zeros(t.size), statuses=list(statuses))


def test_the_status_of_the_oscillator_in_the_topics_namespace_is_chosen():
    statuses = [status(5, '/left/sdof_oscillator', 1.0, 100.0, 1.0),
                status(6, '/right/sdof_oscillator', 2.0, 50.0, 0.5)]
    chosen, sets = model_status(recording('/right/sdof/state', statuses))
    assert chosen.hardware_id == '/right/sdof_oscillator' and sets == 1
    chosen, _ = model_status(recording('/left/sdof/state', statuses))
    assert chosen.hardware_id == '/left/sdof_oscillator'
    # A topic in no oscillator's namespace, with two oscillators about: no comparison.
    assert model_status(recording('/elsewhere/state', statuses)) == (None, 0)


def test_the_only_oscillator_is_taken_for_a_remapped_topic_and_changes_are_counted():
    statuses = [status(1, '/sdof_oscillator', 1.0, 100.0, 2.0),
                status(2, '/sdof_oscillator', 1.0, 100.0, 1.0),
                Status(3, 'sdof_oscillator: timing', '/sdof_oscillator', 0, {'rate': '100.0'})]
    chosen, sets = model_status(recording('/robot/joint_states', statuses))
    assert chosen.stamp_ns == 2 and sets == 2


def test_report_against_the_model_and_its_mismatch():
    agreeing = analyze(recording(statuses=[status(1, '/sdof_oscillator', 1.0, 100.0, 1.0)]))
    report = agreeing.report
    assert report['diagnostics']['mismatch'] is False
    assert report['natural_frequency'] == pytest.approx(10.0, rel=1e-9)
    # Energy in J from the recorded m and k, decaying at 2 zeta omega_n = 1 1/s.
    assert report['energy']['unit'] == 'J'
    assert report['energy']['initial'] == pytest.approx(0.5 * 100.0 * 0.1 ** 2, rel=1e-3)
    assert report['energy']['decay_rate'] == pytest.approx(1.0, rel=0.01)
    assert report['energy']['loss_per_cycle'] == pytest.approx(
        1.0 - math.exp(-2.0 * math.pi / math.sqrt(100.0 - 0.25)), rel=0.01)
    stiffer = analyze(recording(statuses=[status(1, '/sdof_oscillator', 1.0, 100.5, 1.0)]))
    assert stiffer.report['diagnostics']['mismatches'] == []  # 0.25 % on omega_n
    other = analyze(recording(statuses=[status(1, '/sdof_oscillator', 1.0, 100.0, 25.0)]))
    assert other.report['diagnostics']['mismatches'] == ['damping_ratio', 'regime']
    assert analyze(recording()).report['energy']['unit'] == 'J/kg'
