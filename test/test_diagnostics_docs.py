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

"""The README's tables of the diagnostics keys and levels match what the code publishes."""

import math
from pathlib import Path
import re

from sdof_ros.analysis.live import INSUFFICIENT_MOTION
from sdof_ros.analysis.live import Observation
from sdof_ros.analysis.live import observed_assessment
from sdof_ros.physics.assessment import assess
from sdof_ros.physics.assessment import LEVEL_RULES
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.system import SdofSystem

README = (Path(__file__).resolve().parents[1] / 'README.md').read_text(encoding='utf-8')


def _table_after(marker):
    lines = README[README.index(marker):].splitlines()[1:]
    rows = []
    for line in lines:
        if not line.startswith('|'):
            if rows:
                break
            continue
        rows.append([cell.strip() for cell in line.strip('|').split('|')])
    return rows[2:]   # past the header and its rule


def test_every_published_key_is_in_the_readme_table_and_nothing_else():
    documented = set()
    for row in _table_after('<!-- keys:'):
        for key in re.findall(r'`([a-z_N0-9]+)`', row[0]):
            documented |= ({key.replace('N', str(n)) for n in (1, 2)} if '_N_' in key
                           else {key})
    published = set()
    for system, excitation in ((SdofSystem(1.0, 100.0, 1.0), Excitation(
            'harmonic', amplitude=1.0, frequency=2.0)), (SdofSystem(1.0, -1.0, -1.0), None)):
        found = assess(system, excitation, 100.0)
        published |= {key for key, _ in found.key_values}
        # What a node following a state stream adds, seen or not.
        for observation in (Observation(regime=INSUFFICIENT_MOTION, samples=0), Observation(
                regime='underdamped', samples=100, natural_frequency=10.0, damping_ratio=0.05,
                characteristics=characterize(system))):
            published |= {key for key, _ in observed_assessment(found, observation).key_values}
    assert documented == published


def test_every_level_rule_is_in_the_readme():
    rows = _table_after('<!-- levels:')
    assert [tuple(row) for row in rows] == [tuple(rule) for rule in LEVEL_RULES]


def test_the_readme_levels_are_the_ones_assess_gives():
    light = SdofSystem(1.0, (2 * math.pi) ** 2, 0.1)
    assert assess(light, Excitation(), 100.0).level == 0
    assert assess(SdofSystem(1.0, 1.0, 0.0), Excitation(), 100.0).level == 1
    assert assess(SdofSystem(1.0, 1.0, -0.1), Excitation(), 100.0).level == 2
