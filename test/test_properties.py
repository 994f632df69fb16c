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

"""
Property-based tests: model documents, parameter sets and force streams drawn by hypothesis.

Each draw must give a result or a reason (ModelError, a reason string), never another
exception and never a NaN. Runs are derandomized and keep no example database, so CI and a
developer draw the same cases every time.
"""

import copy
import json
import math
import operator
from pathlib import Path

from hypothesis import given
from hypothesis import HealthCheck
from hypothesis import settings
from hypothesis import strategies as st
import pytest

from sdof_ros.interface.parameter_spec import validate
from sdof_ros.interface.parameters import check_oscillator
from sdof_ros.interface.parameters import excitation_from
from sdof_ros.interface.parameters import MAX_STEP_ANGLE
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.interface.parameters import peak_force
from sdof_ros.interface.parameters import system_from
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.equivalent import ELEMENT_TYPES
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.equivalent import reduce_model
from sdof_ros.physics.excitation import EXCITATION_TYPES
from sdof_ros.physics.excitation import WAVEFORMS
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.system import SdofSystem
from sdof_ros.realtime.force_hold import ExternalForce
from sdof_ros.realtime.stepper import Stepper
from sdof_ros.tools.describe import json_text
from sdof_ros.tools.describe import summary
import yaml

MODELS = Path(__file__).resolve().parents[1] / 'config' / 'models'
SHIPPED = {path.name: path.read_text(encoding='utf-8') for path in sorted(MODELS.glob('*.yaml'))}
DOCUMENTS = {name: yaml.safe_load(text) for name, text in SHIPPED.items()}
NAMES = [spec.name for spec in OSCILLATOR_PARAMETERS]
DEFAULTS = {spec.name: spec.default for spec in OSCILLATOR_PARAMETERS}


def profile(examples):
    """Return the settings of one property: reproducible, no database, no time limit."""
    # No deadline: the machine's speed must not decide a test (other runs share its cores).
    return settings(max_examples=examples, deadline=None, database=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
                    print_blob=False)


def strict(text):
    def refuse(constant):
        raise ValueError(f'{constant} in the JSON')
    return json.loads(text, parse_constant=refuse)


# Finite doubles across every decade, subnormals and the largest included.
decades = st.builds(lambda sign, mantissa, exponent: sign * mantissa * 10.0 ** exponent,
                    st.sampled_from((1.0, -1.0)), st.floats(1.0, 9.99), st.integers(-323, 307))
specials = st.sampled_from((0.0, -0.0, math.nan, math.inf, -math.inf, 5e-324, 2.2e-308,
                            1.7976931348623157e308, -1.7976931348623157e308))
numbers = st.one_of(decades, specials, st.floats(), st.integers(-10 ** 3, 10 ** 3),
                    st.sampled_from((309, -400, 5000)).map(lambda digits: int(
                        math.copysign(1, digits)) * 10 ** abs(digits)),
                    decades.map(repr), st.sampled_from(('1e400', 'nan', '-inf', '2.1e11')))
junk = st.one_of(st.none(), st.booleans(), st.text(max_size=8),
                 st.lists(st.integers(), max_size=3),
                 st.dictionaries(st.text(max_size=3), st.integers(), max_size=2))
anything = st.one_of(numbers, junk)
positive = decades.map(abs)

ELEMENT_KEYS = ('value', 'ratio', 'E', 'A', 'L', 'G', 'J', 'd', 'D', 'n', 'I', 'mass', 'arm',
                'inverted', 'parallel_axis', 'offset')
# The keys each type needs, so that most drawn elements get past the first check.
REQUIRED = {'mass': ('value',), 'inertia': ('value',), 'spring': ('value',),
            'torsional_spring': ('value',), 'rod': ('E', 'A', 'L'), 'shaft': ('G', 'd', 'L'),
            'cantilever': ('E', 'I', 'L'), 'simply_supported': ('E', 'I', 'L'),
            'fixed_fixed': ('E', 'I', 'L'), 'coil': ('G', 'd', 'D', 'n'),
            'damper': ('value',), 'torsional_damper': ('value',), 'gravity': ('mass', 'arm')}
# What a group may hold besides groups: springs of each kind, or dampers.
MEMBERS = ('spring', 'rod', 'shaft', 'cantilever', 'coil', 'damper')


@st.composite
def typed_element(draw, values=st.one_of(positive, decades, numbers), ratios=None,
                  kinds=tuple(sorted(REQUIRED)), member=False):
    kind = draw(st.sampled_from(kinds))
    element = {'type': kind}
    for key in REQUIRED[kind]:
        element[key] = draw(values)
    if member:  # a group's members take no ratio and no mass of their own
        return element
    if draw(st.booleans()):
        element['ratio'] = draw(values if ratios is None else ratios)
    if kind == 'gravity' and draw(st.booleans()):
        element['inverted'] = draw(st.one_of(st.booleans(), junk))
    if kind == 'inertia' and draw(st.booleans()):
        element['parallel_axis'] = {'mass': draw(values), 'offset': draw(values)}
    if kind in ('spring', 'rod', 'cantilever', 'coil') and draw(st.booleans()):
        element['mass'] = draw(values)
    return element


loose_element = st.builds(
    lambda kind, rest: {'type': kind, **rest}, st.one_of(st.sampled_from(ELEMENT_TYPES), junk),
    st.dictionaries(st.sampled_from(ELEMENT_KEYS + ('elements', 'colour')), anything,
                    max_size=3))


def with_groups(leaves, members=None):
    def group(children):
        if members is not None:
            children = st.one_of(members, children)
        return st.fixed_dictionaries({'type': st.sampled_from(('series', 'parallel')),
                                      'elements': st.lists(children, min_size=1, max_size=3)})
    return st.recursive(leaves, group, max_leaves=6)


def mostly(valid, invalid):
    # one_of picks a branch uniformly: three of four draws are valid.
    return st.one_of(valid, valid, valid, invalid)


# Most documents start with a mass, so that many get as far as the equivalent coefficients.
masses = st.lists(st.fixed_dictionaries({'type': st.just('mass'), 'value': positive},
                                        optional={'ratio': decades}), min_size=1, max_size=1)
documents = st.fixed_dictionaries(
    {'elements': st.builds(operator.add, mostly(masses, st.just([])), st.lists(with_groups(
        mostly(typed_element(), st.one_of(loose_element, junk))), max_size=4))},
    optional={'name': mostly(st.text(max_size=10), junk),
              'coordinate': mostly(st.sampled_from(('linear', 'angular')), junk),
              'damping_ratio': mostly(decades, anything), 'g': mostly(decades, anything)})


def assert_reduces_or_refuses(document):
    try:
        model = reduce_model(document, source='drawn')
    except ModelError as error:
        assert str(error).startswith('drawn: ') and '\n' not in str(error)
        return None
    for value in (model.mass, model.stiffness, model.damping):
        assert math.isfinite(value)
    assert model.mass > 0.0
    # What describe prints for it: strict JSON, with nothing left undefined by overflow.
    described = strict(json_text(summary(model, characterize(model.system()))))
    for key in ('equivalent_mass', 'natural_frequency', 'damping_ratio', 'period'):
        assert described[key] is None or math.isfinite(described[key]), key
    return model


@profile(200)
@given(documents)
def test_drawn_documents_reduce_to_finite_coefficients_or_are_refused(document):
    assert_reduces_or_refuses(document)


# Well-formed models whose numbers span every decade: where overflow and underflow hide.
extreme_documents = st.fixed_dictionaries(
    {'elements': st.builds(operator.add, masses, st.lists(with_groups(
        typed_element(values=mostly(positive, decades),
                      ratios=mostly(st.floats(-10.0, 10.0), decades)),
        members=typed_element(values=mostly(positive, decades), kinds=MEMBERS,
                              member=True)),
        min_size=1, max_size=4))},
    optional={'coordinate': st.sampled_from(('linear', 'angular')),
              'damping_ratio': decades, 'g': decades})


@profile(250)
@given(extreme_documents)
def test_models_of_extreme_numbers_reduce_to_finite_coefficients_or_are_refused(document):
    assert_reduces_or_refuses(document)


@profile(100)
@given(st.lists(typed_element(values=st.floats(1e-3, 1e3)), min_size=1, max_size=6))
def test_moderate_models_of_positive_elements_always_reduce(elements):
    # Among positive values of a few decades nothing overflows: each such model reduces, to
    # the mass it was given.
    elements = [{'type': 'mass', 'value': 1.0}] + [
        element for element in elements if element['type'] != 'gravity']
    model = assert_reduces_or_refuses({'elements': elements})
    assert model is not None
    assert model.mass >= 1.0 and model.stiffness >= 0.0 and model.damping >= 0.0


def paths(node, prefix=()):
    """Yield the path (keys and indexes) of every value inside a document."""
    items = node.items() if isinstance(node, dict) else (
        enumerate(node) if isinstance(node, list) else ())
    for key, value in items:
        yield prefix + (key,)
        yield from paths(value, prefix + (key,))


MUTATIONS = ('delete', 'replace', 'huge', 'tiny', 'negate', 'wrap')


@st.composite
def mutated_document(draw):
    document = copy.deepcopy(DOCUMENTS[draw(st.sampled_from(sorted(DOCUMENTS)))])
    for _ in range(draw(st.integers(1, 3))):
        places = list(paths(document))
        if not places:
            break
        *parents, key = draw(st.sampled_from(places))
        parent = document
        for step in parents:
            parent = parent[step]
        mutation = draw(st.sampled_from(MUTATIONS))
        old = parent[key]
        if mutation == 'delete':
            del parent[key]
        elif mutation == 'replace':
            parent[key] = draw(anything)
        elif mutation == 'huge':
            parent[key] = draw(st.sampled_from((1e300, 1.7e308, 10 ** 400, -1e300)))
        elif mutation == 'tiny':
            parent[key] = draw(st.sampled_from((1e-300, 5e-324, -1e-300, 0.0)))
        elif mutation == 'negate' and isinstance(old, float):
            parent[key] = -old
        else:
            parent[key] = [old]
    return document


@profile(300)
@given(mutated_document())
def test_mutated_shipped_models_reduce_or_are_refused(document):
    assert_reduces_or_refuses(document)


# What a hand or a fuzzer might leave in a YAML file: structure, anchors, odd bytes, numbers.
SNIPPETS = ('[', ']', '{', '}', ':', ', ', '\n', '  ', '- ', '&a ', '*a', '<<: *a', '!!str ',
            '!!python/none ', '#', '"', "'", '\t', '\x00', '\ufeff', '\u2028', '1e400', '-',
            '0x1f', '1:30', '2026-13-01', '~', 'yes', '.nan', '1' * 400)


@st.composite
def mutated_text(draw):
    text = SHIPPED[draw(st.sampled_from(sorted(SHIPPED)))]
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(text)))
        if draw(st.booleans()):
            text = text[:at] + draw(st.sampled_from(SNIPPETS)) + text[at:]
        else:
            text = text[:at] + text[at + draw(st.integers(1, 20)):]
    return text.encode('utf-8') + draw(st.sampled_from((b'', b'\xff', b'\xc3')))


@profile(250)
@given(mutated_text())
def test_mutated_model_files_load_or_are_refused_in_one_line(tmp_path_factory, data):
    path = tmp_path_factory.mktemp('fuzz') / 'model.yaml'
    path.write_bytes(data)
    try:
        model = load_model(path)
    except ModelError as error:
        assert str(error).startswith(f'{path}: ') and '\n' not in str(error)
        return
    assert model.mass > 0.0 and math.isfinite(model.stiffness) and math.isfinite(model.damping)


def legal_values(spec):
    """Return values that pass the spec of one parameter, across its whole range."""
    if spec.name == 'excitation.type':
        # A table needs a file; test_excitation_table covers those.
        return st.sampled_from(tuple(kind for kind in EXCITATION_TYPES if kind != 'table'))
    if spec.name == 'excitation.waveform':
        return st.sampled_from(WAVEFORMS)
    if spec.kind is float:
        if spec.minimum is None and spec.maximum is None:
            return st.one_of(decades, st.floats(allow_nan=False, allow_infinity=False))
        return st.floats(spec.minimum, spec.maximum, allow_nan=False, allow_infinity=False,
                         exclude_min=spec.exclusive_minimum)
    if spec.kind is int:
        return st.integers(spec.minimum, spec.maximum)
    if spec.kind is bool:
        return st.booleans()
    if spec.kind is list and spec.element_kind is float:
        return st.lists(st.one_of(decades, st.floats(-10.0, 10.0)), max_size=4)
    # Names and the like: their default (files are read elsewhere).
    return st.just(spec.default)


def any_values(spec):
    """Return values of one parameter that mostly pass its spec, and sometimes do not."""
    wrong = {float: specials, int: st.integers(-3, 3000), bool: st.booleans(),
             list: st.lists(specials, max_size=3)}.get(spec.kind, st.sampled_from(('', ' ')))
    return mostly(legal_values(spec), st.one_of(wrong, st.just(spec.default)))


SPECS = {spec.name: spec for spec in OSCILLATOR_PARAMETERS}
# Drawn in every set: the system, the step and the excitation's kind and size.
ALWAYS = ('mass', 'stiffness', 'damping', 'rate', 'excitation.type', 'excitation.amplitude')


@st.composite
def parameter_sets(draw):
    values = dict(DEFAULTS)
    for name in ALWAYS:
        values[name] = draw(legal_values(SPECS[name]))
    others = [name for name in NAMES if name not in ALWAYS]
    for name in draw(st.lists(st.sampled_from(others), max_size=6, unique=True)):
        values[name] = draw(any_values(SPECS[name]))
    return values


def energy_bound(system, position, velocity):
    """Return the largest |q| a passive, unforced motion from this state can reach."""
    # k q^2 never exceeds 2 E = k q0^2 + m v0^2 when nothing feeds energy in.
    return math.sqrt(position * position + system.mass * velocity * velocity / system.stiffness)


@profile(150)
@given(parameter_sets())
def test_drawn_parameter_sets_are_refused_by_name_or_step_finitely(values):
    values = {**DEFAULTS, **values, 'model_file': '', 'excitation.table': ''}
    reason = validate(OSCILLATOR_PARAMETERS, values) or check_oscillator(values)
    if reason is not None:
        assert isinstance(reason, str) and '\n' not in reason
        assert any(name in reason for name in NAMES + ['excitation']), reason
        return
    # As the node builds and steps it (sdof_ros.nodes.oscillator).
    system = system_from(values)
    excitation = excitation_from(values)
    limit, peak = values['state_limit'], peak_force(excitation, system)
    integrator = ExactIntegrator(system, 1.0 / values['rate'], values['initial_position'],
                                 values['initial_velocity'], excitation)
    passive = excitation.kind == 'none' and system.damping >= 0.0 and system.stiffness > 0.0
    bound = energy_bound(system, values['initial_position'],
                         values['initial_velocity']) if passive else None
    for _ in range(200):
        force = integrator.excitation_force()
        # The exosystem's one-step rotation rounds by about eps x omega dt; a rate that
        # samples the excitation coarsely (omega dt of thousands of radians) drifts by 1e-12
        # of the amplitude per step: far inside 1e-6 over these steps.
        assert math.isfinite(force) and abs(force) <= peak * (1.0 + 1e-6), (force, peak)
        position, velocity = integrator.step(0.0)
        if passive:
            assert not math.isnan(position) and not math.isnan(velocity)
            assert abs(position) <= bound * (1.0 + 1e-6) + 1e-300, (position, bound)
        if not (-limit <= position <= limit and -math.inf < velocity < math.inf):
            break  # the node stops here, having published only the states before


def test_a_step_that_turns_the_oscillation_too_far_is_refused():
    # Found by the property above: k/m = 1 at 2.2e-16 Hz, 4.5e15 rad per step, whose exact
    # step rounded so far that the undamped motion grew from 0.1 to 1.8e22.
    coarse = {**DEFAULTS, 'stiffness': 1.0, 'damping': 0.0, 'rate': 2.220446049250313e-16}
    reason = check_oscillator(coarse)
    assert reason.startswith('at rate 2.220446049250313e-16 Hz the damped oscillation turns ')
    assert f'more than {MAX_STEP_ANGLE:g}' in reason
    # Just inside the bound the step is taken, and the amplitude holds.
    inside = {**coarse, 'rate': 1.01 / MAX_STEP_ANGLE}
    assert check_oscillator(inside) is None
    integrator = ExactIntegrator(system_from(inside), 1.0 / inside['rate'], 0.1, 0.0)
    for _ in range(1000):
        position, velocity = integrator.step()
        assert math.hypot(position, velocity) == pytest.approx(0.1, rel=1e-6)
    fast = {**DEFAULTS, 'excitation.type': 'harmonic', 'excitation.amplitude': 1.0,
            'excitation.frequency': 1e5, 'rate': 1.0}
    assert 'the excitation turns' in check_oscillator(fast)


class Clock:
    """A monotonic clock that moves only when told."""

    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


messages = st.lists(st.tuples(
    st.sampled_from(('force', 'impulse', 'wait')),
    st.one_of(decades, specials, st.floats(), st.floats(-1e10, 1e10))), max_size=30)


@profile(150)
@given(messages, st.sampled_from((1.0, 1e9, 1e300, 1.7976931348623157e308)),
       st.sampled_from((0.0, 0.05, 0.5)))
def test_force_streams_drop_what_is_not_finite_and_keep_states_finite(stream, limit, timeout):
    clock = Clock()
    external = ExternalForce(limit, timeout, now=clock)
    system = SdofSystem(2.0, 800.0, 4.0)
    integrator = ExactIntegrator(system, 0.01, 0.1, 0.0)
    applied = []

    def advance():
        # As Oscillator._advance: step holding the force, then the impulses at the boundary.
        force = external.force_now()
        applied.append(force)
        integrator.step(force)
        impulse = external.take_impulse()
        if impulse:
            applied.append(impulse)
            integrator.apply_impulse(impulse)

    stepper = Stepper(advance, 100.0, 1.0, now=clock)
    held, held_at = 0.0, None
    for kind, value in stream:
        if kind == 'wait':
            clock.now += abs(value) % 0.05 if math.isfinite(value) else 0.01
            stepper.run_due()
            continue
        receive = external.receive_force if kind == 'force' else external.receive_impulse
        reason = receive(value)
        accepted = math.isfinite(value) and abs(value) <= limit
        assert (reason is None) == accepted, (value, reason)
        if accepted and kind == 'force':
            held, held_at = value, clock.now
        expected = held if held_at is not None and (
            timeout == 0.0 or clock.now - held_at <= timeout) else 0.0
        assert external.force_now() == expected
    assert all(math.isfinite(value) and abs(value) <= limit for value in applied), applied
    assert math.isfinite(integrator.position) and math.isfinite(integrator.velocity)


def test_pending_impulses_never_sum_beyond_double_precision():
    # Found by the property above with force_limit at the largest double: each impulse is
    # within the limit, their sum within one step is inf, and so is the velocity after it.
    external = ExternalForce(1.7976931348623157e308, 0.0, now=Clock())
    assert external.receive_impulse(1.7976931348623157e308) is None
    reason = external.receive_impulse(1.7976931348623157e308)
    assert reason == 'the impulses of this step would sum to inf, beyond force_limit 1.79769e+308'
    assert external.take_impulse() == 1.7976931348623157e308
