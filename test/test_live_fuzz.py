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

"""Random parameter sets through a live oscillator's services: each answered, none harmful."""

import math

from hypothesis import given
from hypothesis import HealthCheck
from hypothesis import Phase
from hypothesis import settings
from hypothesis import strategies as st
from rclpy.parameter import parameter_value_to_python
from ros_harness import Recorder
from sdof_ros.interface.names import RESET_SERVICE
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from std_srvs.srv import Trigger

NODE = '/sdof_oscillator'
# model_file would bring the mass, stiffness and damping of a file: only '' (none) is drawn,
# so every accepted value stays what was set.
SPECS = {spec.name: spec for spec in OSCILLATOR_PARAMETERS}
EXTREMES = st.sampled_from([0.0, -0.0, 1e-308, -1e-308, 5e-324, 1e308, -1e308, math.inf,
                            -math.inf, math.nan, 1e-4, 1e6, -1.0])


def values_for(spec):
    """Values of the spec's type across many decades, and now and then of another type."""
    default = spec.default
    if spec.name == 'model_file':
        typed = st.just('')
    elif isinstance(default, bool):
        typed = st.booleans()
    elif isinstance(default, int):
        typed = st.one_of(st.integers(-2**63, 2**63 - 1), st.integers(-3, 300))
    elif isinstance(default, float):
        typed = st.one_of(EXTREMES, st.floats(allow_nan=True, allow_infinity=True),
                          st.floats(-1e3, 1e3))
    elif isinstance(default, list):
        typed = st.lists(st.one_of(EXTREMES, st.floats(-10.0, 10.0)), max_size=120)
    else:
        typed = st.one_of(st.text(max_size=20), st.sampled_from(
            ['none', 'constant', 'harmonic', 'periodic', 'impulse', 'table', 'base',
             'unbalance', 'sweep', 'square', 'triangle', 'sawtooth', 'fourier', '/tmp']))
    wrong = st.one_of(st.booleans(), st.text(max_size=5), st.integers(-5, 5))
    return st.one_of(typed, typed, typed, wrong)


PARAMETER_SETS = st.dictionaries(
    st.sampled_from(sorted(SPECS)), st.none(), min_size=1, max_size=4).flatmap(
    lambda names: st.fixed_dictionaries({name: values_for(SPECS[name]) for name in names}))


def current(probe, names):
    messages = probe.get_parameters(NODE, names)
    return {name: parameter_value_to_python(message) for name, message in messages.items()}


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return type(a) is type(b) and a == b


def test_random_parameter_sets_are_answered_and_a_rejected_one_changes_nothing(launch, probe):
    process = launch('oscillator', ros_arguments=['-p', 'rate:=200.0'])
    states = Recorder(probe)
    assert probe.spin_until(lambda: states.messages, 30.0), process.stderr

    # No shrinking: each example is a few service calls, and the first failing set is
    # readable as it is.
    @settings(max_examples=60, deadline=None, database=None, derandomize=True,
              phases=[Phase.explicit, Phase.generate],
              suppress_health_check=[HealthCheck.function_scoped_fixture,
                                     HealthCheck.too_slow])
    @given(changes=PARAMETER_SETS, atomically=st.booleans())
    def one_set(changes, atomically):
        before = current(probe, list(SPECS))
        results = probe.set_parameters(NODE, changes, atomically=atomically)
        after = current(probe, list(SPECS))
        accepted = {}
        for (name, value), result in zip(changes.items(),
                                         results * len(changes) if atomically else results):
            if result.successful:
                accepted[name] = value
            else:
                # The reason names the parameter to blame (of an atomic set, one of them).
                blamed = changes if atomically else [name]
                assert any(n in result.reason for n in blamed), (name, value, result.reason)
        for name in SPECS:
            expected = accepted.get(name, before[name])
            if isinstance(expected, int) and isinstance(after[name], float):
                expected = float(expected)   # an integer given for a double is a double
            assert same(after[name], expected), (name, before[name], after[name], changes)
        assert process.process.poll() is None, process.stderr

    one_set()
    # Whatever was set, a sane set and a reset bring a finite motion again.
    results = probe.set_parameters(NODE, {
        'mass': 1.0, 'stiffness': 100.0, 'damping': 1.0, 'excitation.type': 'none',
        'real_time_factor': 1.0, 'state_limit': 1e9, 'force_limit': 1e9, 'rate': 200.0})
    assert all(result.successful for result in results), [r.reason for r in results]
    assert probe.call(Trigger, '/' + RESET_SERVICE, Trigger.Request()).success
    count = len(states.messages)
    assert probe.spin_until(lambda: len(states.messages) > count + 20, 30.0), process.stderr
    for message in states.messages:
        assert all(math.isfinite(x) for x in (*message.position, *message.velocity,
                                              *message.effort)), message
    assert 'Traceback' not in process.stderr, process.stderr
