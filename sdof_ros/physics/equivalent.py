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
Reduce a machine's elements to one equivalent mass, spring and damper.

Every element is tied rigidly to the single coordinate q: its own coordinate moves `ratio`
times as much as q. Matching kinetic energy, potential energy and dissipation then gives
m_eq = sum r^2 m, k_eq = sum r^2 k and c_eq = sum r^2 c (Rayleigh's energy method).

A model file comes from anyone, so reading one is bounded: at most MAX_FILE_BYTES of UTF-8
text, at most MAX_YAML_NODES YAML nodes once its aliases are expanded (an alias bomb is refused
long before it expands), collections nested at most MAX_YAML_DEPTH deep and no alias inside the
node it names. Reducing one visits at most MAX_ELEMENTS elements, with groups nested at most
MAX_GROUP_DEPTH deep. Numbers beyond double precision, and a model whose coefficients or
characteristics (natural frequency, damping ratio, poles) leave it, are refused. Every failure
is a ModelError with a one-line reason.
"""

from dataclasses import dataclass
import functools
import math
import os
import reprlib
import stat
from typing import Optional, Tuple

from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.system import SdofSystem

__all__ = [
    'Contribution', 'COORDINATES', 'DAMPING_TYPES', 'ELEMENT_TYPES', 'EquivalentModel',
    'GROUP_TYPES', 'load_model', 'MASS_TYPES', 'MAX_ELEMENTS', 'MAX_FILE_BYTES',
    'MAX_GROUP_DEPTH', 'MAX_YAML_DEPTH', 'MAX_YAML_NODES', 'ModelError', 'reduce_model',
    'STANDARD_GRAVITY', 'STIFFNESS_TYPES', 'TOP_LEVEL_KEYS',
]

STANDARD_GRAVITY = 9.80665  # m/s^2
COORDINATES = {
    'linear': {'mass': 'kg', 'stiffness': 'N/m', 'damping': 'N*s/m', 'q': 'm'},
    'angular': {'mass': 'kg*m^2', 'stiffness': 'N*m/rad', 'damping': 'N*m*s/rad', 'q': 'rad'},
}
TOP_LEVEL_KEYS = {'name', 'coordinate', 'elements', 'damping_ratio', 'g'}

# The shipped models are a few hundred bytes, a few dozen nodes and two groups deep. These
# bounds leave room for any real machine while PyYAML, pure Python, reads the worst file
# within them in a second or two.
MAX_FILE_BYTES = 1 << 20  # a model file larger than 1 MiB is refused before it is parsed
MAX_YAML_NODES = 10000  # YAML nodes of a file, each alias counting the nodes it names
MAX_YAML_DEPTH = 100  # collections within collections in a file
MAX_ELEMENTS = 2000  # elements of a model, those in groups included
MAX_GROUP_DEPTH = 32  # groups within groups


class ModelError(ValueError):
    """
    A model description that cannot be reduced; the message says where and why.

    The message starts with the file (or the source given to reduce_model), then the element's
    index where one is to blame, such as ``lever.yaml: element 3 (spring): missing 'value'``.
    """


@dataclass(frozen=True)
class Contribution:
    """
    What one element adds to m_eq, k_eq and c_eq, and how.

    Parameters
    ----------
    index : str
        The element's 0-based position in the model, such as '3'.
    element_type : str
        Its type, such as 'spring'; 'spring mass' for a spring's own (Rayleigh) mass.
    value : float
        Its own coefficient, in `unit`, before the ratio.
    unit : str
        The unit of value, such as 'N/m'.
    ratio : float
        How far its coordinate moves per unit of q.
    formula : str
        How value and the contribution were obtained, for people.
    mass, stiffness, damping : float
        What it adds to m_eq, k_eq and c_eq, in the units of the model's coordinate.

    """

    index: str
    element_type: str
    value: float
    unit: str
    ratio: float
    formula: str
    mass: float = 0.0
    stiffness: float = 0.0
    damping: float = 0.0


@dataclass(frozen=True)
class EquivalentModel:
    """
    The reduced model: its elements' contributions and the equivalent coefficients.

    Parameters
    ----------
    name : str
        The model's name ('' if it has none).
    coordinate : str
        'linear' (q in m) or 'angular' (q in rad); a key of COORDINATES.
    contributions : tuple of Contribution
        One row per element (two for an element with its own distributed mass).
    mass, stiffness, damping : float
        m_eq, k_eq and c_eq, in the units of the coordinate (see units).
    damping_ratio : float or None
        The model's damping_ratio when it gave one instead of dampers; damping is then
        2 zeta sqrt(k_eq m_eq).

    """

    name: str
    coordinate: str
    contributions: Tuple[Contribution, ...]
    mass: float
    stiffness: float
    damping: float
    damping_ratio: Optional[float] = None

    @property
    def units(self):
        """Return the units of the coordinate: a dict with keys mass, stiffness, damping and q."""
        return COORDINATES[self.coordinate]

    def system(self):
        """
        Return the equivalent system.

        Returns
        -------
        SdofSystem
            m_eq q'' + c_eq q' + k_eq q = f.

        """
        return SdofSystem(self.mass, self.stiffness, self.damping)


class _Element:
    """Reads one element mapping, remembering which keys were used."""

    def __init__(self, raw, index):
        if not isinstance(raw, dict):
            raise ModelError(f'element {index}: expected a mapping with a type, '
                             f'got {_shown_value(raw)}')
        self.raw = raw
        self.index = index
        self.type = raw.get('type')
        self._used = {'type'}

    def where(self):
        kind = self.type
        shown = kind if isinstance(kind, str) and len(kind) <= 40 else _shown(kind)
        return f'element {self.index} ({shown})'

    def number(self, key, default=None, positive=False, allow_negative=True):
        self._used.add(key)
        if key not in self.raw:
            if default is None:
                raise ModelError(f'{self.where()}: missing {key!r}')
            return default
        value = _to_number(self.raw[key])
        if value is None:
            raise ModelError(f'{self.where()}: {key} must be a finite number, '
                             f'got {_shown_value(self.raw[key])}')
        if positive and not value > 0.0:
            raise ModelError(f'{self.where()}: {key} must be > 0, got {value!r}')
        if not allow_negative and value < 0.0:
            raise ModelError(f'{self.where()}: {key} must be >= 0, got {value!r}')
        return value

    def has(self, key):
        return key in self.raw

    def finish(self):
        unknown = sorted(set(self.raw) - self._used, key=str)
        if unknown:
            raise ModelError(f'{self.where()}: unknown key {_shown(unknown[0])}')


class _Shown(reprlib.Repr):
    """repr for messages: a few levels and items of anything, however large or cyclic."""

    def __init__(self):
        super().__init__()
        self.maxlevel = 3
        self.maxstring = self.maxother = self.maxlong = 60

    def repr_int(self, x, level):
        # repr of an integer beyond 4300 digits raises; its length is what matters anyway.
        if x.bit_length() > 200:
            return f'an integer of {int(x.bit_length() * math.log10(2)) + 1} digits'
        return super().repr_int(x, level)


class _Withheld(_Shown):
    """As _Shown, but text is described, not quoted: a file's values are never echoed."""

    def repr_str(self, x, level):
        return f'text of {len(x)} characters'


_shown = _Shown().repr
# For values read from a file: keys and element types are shown (they are the offending
# names), values by their kind and size only, so a rejected file leaks nothing of itself.
_shown_value = _Withheld().repr


def _to_number(value):
    # PyYAML reads 2.1e11 (no sign in the exponent) as a string; accept what float() reads.
    if isinstance(value, bool):
        return None
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            return None
    if not isinstance(value, (int, float)):
        return None
    try:
        value = float(value)
    except OverflowError:  # an integer beyond double precision
        return None
    return value if math.isfinite(value) else None


def _in_range(element, value, formula):
    """Return a coefficient computed from positive inputs, if it is a positive double."""
    # Products and quotients of huge or tiny inputs overflow to inf or underflow to 0.
    if not 0.0 < value < math.inf:
        raise ModelError(f'{element.where()}: {formula} gives {value!r}, outside double '
                         'precision')
    return value


# Rayleigh effective mass of an element's own distributed mass, at the point where its
# stiffness is taken: a uniform coil or rod 1/3, cantilever tip 33/140, simply supported
# midspan 17/35, fixed-fixed midspan 13/35.
_RAYLEIGH = {'spring': (1 / 3, 'm/3'), 'coil': (1 / 3, 'm/3'), 'rod': (1 / 3, 'm/3'),
             'cantilever': (33 / 140, '33m/140'), 'simply_supported': (17 / 35, '17m/35'),
             'fixed_fixed': (13 / 35, '13m/35')}


def _stiffness(element):
    """Return (k, formula) of a stiffness element, from its value or its geometry."""
    kind = element.type
    if kind in ('spring', 'torsional_spring'):
        return element.number('value'), 'k'
    if kind == 'rod':
        e, a, length = (element.number(key, positive=True) for key in ('E', 'A', 'L'))
        return _in_range(element, e * a / length, 'EA/L'), f'EA/L = {e:g}*{a:g}/{length:g}'
    if kind == 'shaft':
        g, length = element.number('G', positive=True), element.number('L', positive=True)
        if element.has('J') == element.has('d'):
            raise ModelError(f'{element.where()}: give exactly one of J and d')
        if element.has('J'):
            j = element.number('J', positive=True)
            return _in_range(element, g * j / length, 'GJ/L'), f'GJ/L = {g:g}*{j:g}/{length:g}'
        d = element.number('d', positive=True)
        j = _in_range(element, math.pi * d * d * d * d / 32, 'pi d^4/32')
        return _in_range(element, g * j / length, 'GJ/L'), f'GJ/L, J = pi d^4/32 = {j:g}'
    if kind in ('cantilever', 'simply_supported', 'fixed_fixed'):
        e, i, length = (element.number(key, positive=True) for key in ('E', 'I', 'L'))
        factor = {'cantilever': 3, 'simply_supported': 48, 'fixed_fixed': 192}[kind]
        k = _in_range(element, factor * e * i / length / length / length, f'{factor}EI/L^3')
        return k, f'{factor}EI/L^3 = {factor}*{e:g}*{i:g}/{length:g}^3'
    if kind == 'coil':
        g, d, big_d, n = (element.number(key, positive=True) for key in ('G', 'd', 'D', 'n'))
        k = g * d * d * d * d / 8.0 / big_d / big_d / big_d / n
        return (_in_range(element, k, 'Gd^4/(8D^3n)'),
                f'Gd^4/(8D^3n) = {g:g}*{d:g}^4/(8*{big_d:g}^3*{n:g})')
    raise AssertionError(kind)


STIFFNESS_TYPES = ('spring', 'torsional_spring', 'rod', 'shaft', 'cantilever',
                   'simply_supported', 'fixed_fixed', 'coil')
DAMPING_TYPES = ('damper', 'torsional_damper')
MASS_TYPES = ('mass', 'inertia')
GROUP_TYPES = ('series', 'parallel')
ELEMENT_TYPES = MASS_TYPES + STIFFNESS_TYPES + DAMPING_TYPES + ('gravity',) + GROUP_TYPES


class _Walk:
    """What one reduction has used of its bounds: elements seen, groups open around one."""

    def __init__(self):
        self.elements = 0
        self.open_groups = []  # id() of the mapping of each group being reduced, outermost first

    def element(self, raw, index):
        self.elements += 1
        if self.elements > MAX_ELEMENTS:
            raise ModelError(f'more than {MAX_ELEMENTS} elements (those in groups included)')
        return _Element(raw, index)


def _group(element, walk):
    """Return ('stiffness' or 'damping', combined value, formula) of a series/parallel group."""
    if id(element.raw) in walk.open_groups:
        # A Python document can hold itself, as a YAML anchor holding its own alias would.
        raise ModelError(f'{element.where()}: the group contains itself')
    if len(walk.open_groups) >= MAX_GROUP_DEPTH:
        raise ModelError(f'{element.where()}: groups nested more than {MAX_GROUP_DEPTH} deep')
    children = element.raw.get('elements')
    element._used.add('elements')
    if not isinstance(children, list) or not children:
        raise ModelError(f'{element.where()}: elements must be a non-empty list')
    kinds, values = set(), []
    walk.open_groups.append(id(element.raw))
    try:
        for position, raw in enumerate(children):
            child = walk.element(raw, f'{element.index}.{position}')
            if child.type in STIFFNESS_TYPES:
                value, _ = _stiffness(child)
                kinds.add('stiffness')
            elif child.type in DAMPING_TYPES:
                value = child.number('value')
                kinds.add('damping')
            elif child.type in GROUP_TYPES:
                kind, value, _ = _group(child, walk)
                kinds.add(kind)
            else:
                raise ModelError(f'{child.where()}: a {element.type} group holds springs or '
                                 'dampers only')
            child.finish()
            values.append(value)
    finally:
        walk.open_groups.pop()
    if len(kinds) > 1:
        raise ModelError(f'{element.where()}: mixes springs and dampers')
    if element.type == 'parallel':
        total = sum(values)
        if not math.isfinite(total):
            raise ModelError(f'{element.where()}: the sum overflows double precision')
        return kinds.pop(), total, 'sum'
    if any(value == 0.0 for value in values):
        return kinds.pop(), 0.0, '1/sum(1/x)'
    reciprocal = sum(1.0 / value for value in values)
    if not math.isfinite(reciprocal):
        raise ModelError(f'{element.where()}: sum(1/x) of its members overflows double '
                         'precision')
    if reciprocal == 0.0:
        raise ModelError(f'{element.where()}: the series combination is infinite')
    combined = 1.0 / reciprocal
    if not math.isfinite(combined):
        raise ModelError(f'{element.where()}: 1/sum(1/x) overflows double precision')
    return kinds.pop(), combined, '1/sum(1/x)'


def _contributions(element, units, gravity, walk):
    """Yield the Contribution rows of one top-level element."""
    kind = element.type
    ratio = element.number('ratio', default=1.0)
    r2 = ratio * ratio
    index = element.index

    def row(value, unit, formula, **amounts):
        if not math.isfinite(value):
            raise ModelError(f'{element.where()}: {formula} overflows double precision')
        for what, amount in amounts.items():
            if not math.isfinite(amount):
                raise ModelError(f'{element.where()}: its {what} r^2 x = {ratio!r}^2 * '
                                 f'{value!r} is outside double precision')
        return Contribution(index=index, element_type=kind, value=value, unit=unit, ratio=ratio,
                            formula=formula, **amounts)

    if kind == 'mass':
        m = element.number('value', allow_negative=False)
        yield row(m, 'kg', 'r^2 m', mass=r2 * m)
    elif kind == 'inertia':
        j = element.number('value', allow_negative=False)
        formula = 'r^2 J'
        if element.has('parallel_axis'):
            element._used.add('parallel_axis')
            axis = walk.element(element.raw['parallel_axis'], f'{index}.parallel_axis')
            axis.type = 'parallel_axis'
            m = axis.number('mass', allow_negative=False)
            d = axis.number('offset')
            axis.finish()
            j += m * d * d
            formula = f'r^2 (J_c + m d^2), m d^2 = {m * d * d:g}'
        yield row(j, 'kg*m^2', formula, mass=r2 * j)
    elif kind in STIFFNESS_TYPES:
        k, formula = _stiffness(element)
        unit = 'N*m/rad' if kind in ('torsional_spring', 'shaft') else 'N/m'
        yield row(k, unit, formula, stiffness=r2 * k)
        if element.has('mass'):
            if kind not in _RAYLEIGH:
                raise ModelError(f"{element.where()}: unknown key 'mass'")
            own = element.number('mass', allow_negative=False)
            factor, text = _RAYLEIGH[kind]
            amount = r2 * factor * own
            if not math.isfinite(amount):
                raise ModelError(f'{element.where()}: its mass r^2 {text} = {ratio!r}^2 * '
                                 f'{own!r} * {factor!r} is outside double precision')
            yield Contribution(index=index, element_type=f'{kind} mass', value=own, unit='kg',
                               ratio=ratio, formula=f'r^2 {text} (Rayleigh)', mass=amount)
    elif kind in DAMPING_TYPES:
        c = element.number('value')
        unit = 'N*m*s/rad' if kind == 'torsional_damper' else 'N*s/m'
        yield row(c, unit, 'r^2 c', damping=r2 * c)
    elif kind == 'gravity':
        m = element.number('mass', allow_negative=False)
        arm = element.number('arm', allow_negative=False)
        element._used.add('inverted')
        inverted = element.raw.get('inverted', False)
        if not isinstance(inverted, bool):
            raise ModelError(f'{element.where()}: inverted must be true or false, '
                             f'got {_shown_value(inverted)}')
        k = (-1.0 if inverted else 1.0) * m * gravity * arm
        sign = '-' if inverted else '+'
        yield row(k, 'N*m/rad', f'{sign}r^2 m g arm, g = {gravity:g}', stiffness=r2 * k)
    elif kind in GROUP_TYPES:
        what, value, formula = _group(element, walk)
        unit = units[what]
        yield row(value, unit, f'{kind}: {formula}', **{what: r2 * value})
    element.finish()


def reduce_model(document, source='<model>'):
    """
    Reduce a model description (the parsed YAML mapping) to its equivalent SDOF model.

    Parameters
    ----------
    document : dict
        The model: name, coordinate, elements, and optionally damping_ratio and g.
    source : str
        Where the model came from, for the error messages.

    Returns
    -------
    EquivalentModel
        The contributions and the equivalent coefficients.

    Raises
    ------
    ModelError
        With the source, the element's index (0-based) and the reason; also for more than
        MAX_ELEMENTS elements, groups nested deeper than MAX_GROUP_DEPTH or holding
        themselves, and numbers, coefficients or characteristics beyond double precision.

    Examples
    --------
    >>> model = reduce_model({'elements': [
    ...     {'type': 'mass', 'value': 2.0},
    ...     {'type': 'spring', 'value': 300.0},
    ...     {'type': 'spring', 'value': 100.0, 'ratio': 0.5}]})
    >>> model.mass, model.stiffness, model.units['stiffness']
    (2.0, 325.0, 'N/m')

    """
    try:
        return _reduce(document)
    except ModelError as error:
        raise ModelError(f'{source}: {error}') from None


def _name(value):
    if value is None:
        return ''
    if isinstance(value, str):
        return value
    # YAML reads `name: 2024` as a number; its text is meant.
    if isinstance(value, float) or (isinstance(value, int) and value.bit_length() <= 200):
        return str(value)
    raise ModelError(f'name must be text, got {_shown_value(value)}')


def _check_characteristics(mass, stiffness, damping):
    """Refuse coefficients whose natural frequency, damping ratio or poles leave double."""
    coefficients = f'm_eq {mass!r}, k_eq {stiffness!r} and c_eq {damping!r}'
    if stiffness > 0.0:
        # characterize() would divide by these: omega_n = sqrt(k/m), c_c = 2 sqrt(k m).
        if not 0.0 < stiffness / mass < math.inf:
            raise ModelError(f'{coefficients} give k/m = {stiffness / mass!r}: the natural '
                             'frequency is outside double precision')
        if not 0.0 < stiffness * mass < math.inf:
            raise ModelError(f'{coefficients} give k*m = {stiffness * mass!r}: the critical '
                             'damping is outside double precision')
    try:
        fields = characterize(SdofSystem(mass, stiffness, damping)).fields()
    except (ArithmeticError, ValueError) as error:
        raise ModelError(f'{coefficients} leave double precision in their characteristics '
                         f'({error})') from None
    for name, value in fields:
        numbers = [] if value is None or isinstance(value, str) else (
            [part for pole in value for part in (pole.real, pole.imag)]
            if name == 'poles' else [value])
        if not all(math.isfinite(number) for number in numbers):
            what = 'poles' if name == 'poles' else f'a {name.replace("_", " ")}'
            raise ModelError(f'{coefficients} give {what} outside double precision')


def _reduce(document):
    if not isinstance(document, dict):
        raise ModelError(f'expected a mapping with elements, got {type(document).__name__}')
    unknown = sorted(set(document) - TOP_LEVEL_KEYS, key=_shown)
    if unknown:
        allowed = ', '.join(sorted(TOP_LEVEL_KEYS))
        raise ModelError(f'unknown key {_shown(unknown[0])} (allowed: {allowed})')
    coordinate = document.get('coordinate', 'linear')
    if not isinstance(coordinate, str) or coordinate not in COORDINATES:
        raise ModelError("coordinate must be 'linear' or 'angular', "
                         f'got {_shown_value(coordinate)}')
    units = COORDINATES[coordinate]
    gravity = _to_number(document.get('g', STANDARD_GRAVITY))
    if gravity is None:
        raise ModelError(f'g must be a finite number, got {_shown_value(document.get("g"))}')
    name = _name(document.get('name'))
    elements = document.get('elements')
    if not isinstance(elements, list) or not elements:
        raise ModelError('elements must be a non-empty list')
    walk = _Walk()
    contributions = []
    for index, raw in enumerate(elements):
        element = walk.element(raw, str(index))
        if element.type not in ELEMENT_TYPES:
            raise ModelError(f'element {index}: unknown type {_shown(element.type)} '
                             f'(known: {", ".join(ELEMENT_TYPES)})')
        contributions.extend(_contributions(element, units, gravity, walk))
    # Each contribution is finite, so a sum can overflow to inf but never become NaN.
    mass = sum(c.mass for c in contributions)
    stiffness = sum(c.stiffness for c in contributions)
    damping = sum(c.damping for c in contributions)
    for what, value in (('mass', mass), ('stiffness', stiffness), ('damping', damping)):
        if not math.isfinite(value):
            raise ModelError(f'the equivalent {what} (the sum of the contributions) overflows '
                             'double precision')
    if not mass > 0.0:
        raise ModelError(f'the equivalent mass must be > 0, got {mass!r}')
    damping_ratio = None
    if 'damping_ratio' in document:
        damping_ratio = _to_number(document['damping_ratio'])
        if damping_ratio is None:
            raise ModelError(f'damping_ratio must be a finite number, '
                             f'got {_shown_value(document["damping_ratio"])}')
        if any(c.damping for c in contributions):
            raise ModelError('give either damping_ratio or dampers, not both')
        if not stiffness > 0.0:
            raise ModelError(f'damping_ratio needs a positive equivalent stiffness, '
                             f'got {stiffness!r}')
        damping = 2.0 * damping_ratio * math.sqrt(stiffness * mass)
        if not math.isfinite(damping):
            raise ModelError(f'the damping 2 zeta sqrt(k m) of damping_ratio {damping_ratio!r} '
                             'overflows double precision')
    _check_characteristics(mass, stiffness, damping)
    return EquivalentModel(name=name, coordinate=coordinate,
                           contributions=tuple(contributions), mass=mass,
                           stiffness=stiffness, damping=damping, damping_ratio=damping_ratio)


def load_model(path):
    """
    Read a model file (YAML) and reduce it to its equivalent SDOF model.

    The file is refused, with the reason, when it is larger than MAX_FILE_BYTES, not UTF-8,
    nested deeper than MAX_YAML_DEPTH, more than MAX_YAML_NODES nodes once its aliases are
    expanded, or holds an alias inside the node it names.

    Parameters
    ----------
    path : str or os.PathLike
        The file, as it is (resolve_model_path finds the installed examples).

    Returns
    -------
    EquivalentModel
        The contributions and the equivalent coefficients.

    Raises
    ------
    ModelError
        Naming the file, when it cannot be read, is not valid YAML (with the line), breaks
        one of the bounds above or does not reduce (see reduce_model).

    """
    try:
        document = _read_document(path)
    except ModelError as error:
        raise ModelError(f'{path}: {error}') from None
    return reduce_model(document, source=str(path))


def _read_document(path):
    import yaml
    try:
        status = os.stat(path)
        # A FIFO or a device would block the open, or never end; a huge file takes long.
        if stat.S_ISREG(status.st_mode) and status.st_size <= MAX_FILE_BYTES:
            with open(path, 'rb') as stream:
                data = stream.read(MAX_FILE_BYTES + 1)
    except OSError as error:
        raise ModelError(f'cannot read: {error.strerror or error}') from None
    except ValueError as error:  # a NUL in the path
        raise ModelError(f'cannot read: {error}') from None
    if not stat.S_ISREG(status.st_mode):
        raise ModelError('not a regular file')
    if status.st_size > MAX_FILE_BYTES or len(data) > MAX_FILE_BYTES:  # or it grew since
        raise ModelError(f'larger than {MAX_FILE_BYTES} bytes, the most a model file may '
                         'have')
    try:
        text = data.decode('utf-8')
    except UnicodeDecodeError as error:
        line = data.count(b'\n', 0, error.start) + 1
        raise ModelError(f'not UTF-8 text: byte 0x{data[error.start]:02x} at line {line}'
                         ) from None
    try:
        return yaml.load(text, Loader=_bounded_loader())
    except ModelError:  # a bound, already worded
        raise
    except yaml.reader.ReaderError as error:
        line = text.count('\n', 0, error.position) + 1
        raise ModelError(f'not valid YAML at line {line}: character #x{error.character:04x} '
                         'is not allowed') from None
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f' at line {mark.line + 1}' if mark is not None else ''
        reason = getattr(error, 'problem', None) or ' '.join(str(error).split())
        raise ModelError(f'not valid YAML{where}: {reason}') from None
    except ValueError as error:  # a value PyYAML cannot construct, such as 2026-13-01
        raise ModelError(f'not valid YAML: {" ".join(str(error).split())}') from None


@functools.lru_cache(maxsize=None)
def _bounded_loader():
    """Return the SafeLoader subclass that enforces the file bounds while composing."""
    import yaml

    class BoundedLoader(yaml.SafeLoader):

        def __init__(self, stream):
            super().__init__(stream)
            self._depth = 0
            self._nodes = 0  # composed so far, each alias counting the nodes it names
            self._sizes = {}  # anchor: the nodes it names, aliases in it expanded
            self._open = set()  # anchors whose node is being composed

        def _count(self, nodes, mark):
            self._nodes += nodes
            if self._nodes > MAX_YAML_NODES:
                raise ModelError(f'more than {MAX_YAML_NODES} YAML nodes once its aliases are '
                                 f'expanded (line {mark.line + 1})')

        def compose_node(self, parent, index):
            event = self.peek_event()
            if isinstance(event, yaml.AliasEvent):
                if event.anchor in self._open:
                    raise ModelError(f'alias *{event.anchor} at line {event.start_mark.line + 1} '
                                     'is inside the node it names (a self-reference)')
                self._count(self._sizes.get(event.anchor, 0), event.start_mark)
                return super().compose_node(parent, index)
            if self._depth >= MAX_YAML_DEPTH:
                raise ModelError(f'nested more than {MAX_YAML_DEPTH} levels deep '
                                 f'(line {event.start_mark.line + 1})')
            before = self._nodes
            self._count(1, event.start_mark)
            anchor = event.anchor
            if anchor is not None:
                self._open.add(anchor)
            self._depth += 1
            node = super().compose_node(parent, index)
            self._depth -= 1
            if anchor is not None:
                self._open.discard(anchor)
                self._sizes[anchor] = self._nodes - before
            return node

        def construct_bounded_int(self, node):
            # Beyond 309 digits no integer is a double; sexagesimal ones (1:2:3) would take
            # quadratic time to build, and decimal ones beyond 4300 digits raise.
            if len(node.value) > 400:
                raise ModelError(f'an integer of {len(node.value)} characters at line '
                                 f'{node.start_mark.line + 1}, beyond double precision')
            return self.construct_yaml_int(node)

    BoundedLoader.add_constructor('tag:yaml.org,2002:int', BoundedLoader.construct_bounded_int)
    return BoundedLoader
