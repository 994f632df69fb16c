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
"""

from dataclasses import dataclass
import math
import os
import stat
from typing import Optional, Tuple

from sdof_ros.physics.system import SdofSystem

__all__ = [
    'Contribution', 'COORDINATES', 'DAMPING_TYPES', 'ELEMENT_TYPES', 'EquivalentModel',
    'GROUP_TYPES', 'load_model', 'MASS_TYPES', 'ModelError', 'reduce_model', 'STANDARD_GRAVITY',
    'STIFFNESS_TYPES', 'TOP_LEVEL_KEYS',
]

STANDARD_GRAVITY = 9.80665  # m/s^2
COORDINATES = {
    'linear': {'mass': 'kg', 'stiffness': 'N/m', 'damping': 'N*s/m', 'q': 'm'},
    'angular': {'mass': 'kg*m^2', 'stiffness': 'N*m/rad', 'damping': 'N*m*s/rad', 'q': 'rad'},
}
TOP_LEVEL_KEYS = {'name', 'coordinate', 'elements', 'damping_ratio', 'g'}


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
            raise ModelError(f'element {index}: expected a mapping with a type, got {raw!r}')
        self.raw = raw
        self.index = index
        self.type = raw.get('type')
        self._used = {'type'}

    def where(self):
        return f'element {self.index} ({self.type})'

    def number(self, key, default=None, positive=False, allow_negative=True):
        self._used.add(key)
        if key not in self.raw:
            if default is None:
                raise ModelError(f'{self.where()}: missing {key!r}')
            return default
        value = _to_number(self.raw[key])
        if value is None:
            raise ModelError(f'{self.where()}: {key} must be a finite number, '
                             f'got {self.raw[key]!r}')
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
            raise ModelError(f'{self.where()}: unknown key {unknown[0]!r}')


def _to_number(value):
    # PyYAML reads 2.1e11 (no sign in the exponent) as a string; accept what float() reads.
    if isinstance(value, bool):
        return None
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            return None
    if not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return float(value)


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
        return e * a / length, f'EA/L = {e:g}*{a:g}/{length:g}'
    if kind == 'shaft':
        g, length = element.number('G', positive=True), element.number('L', positive=True)
        if element.has('J') == element.has('d'):
            raise ModelError(f'{element.where()}: give exactly one of J and d')
        if element.has('J'):
            j = element.number('J', positive=True)
            return g * j / length, f'GJ/L = {g:g}*{j:g}/{length:g}'
        d = element.number('d', positive=True)
        j = math.pi * d ** 4 / 32
        return g * j / length, f'GJ/L, J = pi d^4/32 = {j:g}'
    if kind in ('cantilever', 'simply_supported', 'fixed_fixed'):
        e, i, length = (element.number(key, positive=True) for key in ('E', 'I', 'L'))
        factor = {'cantilever': 3, 'simply_supported': 48, 'fixed_fixed': 192}[kind]
        return factor * e * i / length ** 3, f'{factor}EI/L^3 = {factor}*{e:g}*{i:g}/{length:g}^3'
    if kind == 'coil':
        g, d, big_d, n = (element.number(key, positive=True) for key in ('G', 'd', 'D', 'n'))
        return (g * d ** 4 / (8 * big_d ** 3 * n),
                f'Gd^4/(8D^3n) = {g:g}*{d:g}^4/(8*{big_d:g}^3*{n:g})')
    raise AssertionError(kind)


STIFFNESS_TYPES = ('spring', 'torsional_spring', 'rod', 'shaft', 'cantilever',
                   'simply_supported', 'fixed_fixed', 'coil')
DAMPING_TYPES = ('damper', 'torsional_damper')
MASS_TYPES = ('mass', 'inertia')
GROUP_TYPES = ('series', 'parallel')
ELEMENT_TYPES = MASS_TYPES + STIFFNESS_TYPES + DAMPING_TYPES + ('gravity',) + GROUP_TYPES


def _group(element, depth_index):
    """Return ('stiffness' or 'damping', combined value, formula) of a series/parallel group."""
    children = element.raw.get('elements')
    element._used.add('elements')
    if not isinstance(children, list) or not children:
        raise ModelError(f'{element.where()}: elements must be a non-empty list')
    kinds, values = set(), []
    for position, raw in enumerate(children):
        child = _Element(raw, f'{depth_index}.{position}')
        if child.type in STIFFNESS_TYPES:
            value, _ = _stiffness(child)
            kinds.add('stiffness')
        elif child.type in DAMPING_TYPES:
            value = child.number('value')
            kinds.add('damping')
        elif child.type in GROUP_TYPES:
            kind, value, _ = _group(child, child.index)
            kinds.add(kind)
        else:
            raise ModelError(f'{child.where()}: a {element.type} group holds springs or '
                             'dampers only')
        child.finish()
        values.append(value)
    if len(kinds) > 1:
        raise ModelError(f'{element.where()}: mixes springs and dampers')
    if element.type == 'parallel':
        return kinds.pop(), sum(values), 'sum'
    if any(value == 0.0 for value in values):
        return kinds.pop(), 0.0, '1/sum(1/x)'
    reciprocal = sum(1.0 / value for value in values)
    if reciprocal == 0.0:
        raise ModelError(f'{element.where()}: the series combination is infinite')
    return kinds.pop(), 1.0 / reciprocal, '1/sum(1/x)'


def _contributions(element, units, gravity):
    """Yield the Contribution rows of one top-level element."""
    kind = element.type
    ratio = element.number('ratio', default=1.0)
    r2 = ratio * ratio
    index = element.index

    def row(value, unit, formula, **amounts):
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
            axis = _Element(element.raw['parallel_axis'], f'{index}.parallel_axis')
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
            yield Contribution(index=index, element_type=f'{kind} mass', value=own, unit='kg',
                               ratio=ratio, formula=f'r^2 {text} (Rayleigh)',
                               mass=r2 * factor * own)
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
                             f'got {inverted!r}')
        k = (-1.0 if inverted else 1.0) * m * gravity * arm
        sign = '-' if inverted else '+'
        yield row(k, 'N*m/rad', f'{sign}r^2 m g arm, g = {gravity:g}', stiffness=r2 * k)
    elif kind in GROUP_TYPES:
        what, value, formula = _group(element, index)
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
        With the source, the element's index (0-based) and the reason.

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


def _reduce(document):
    if not isinstance(document, dict):
        raise ModelError(f'expected a mapping with elements, got {type(document).__name__}')
    unknown = sorted(set(document) - TOP_LEVEL_KEYS, key=str)
    if unknown:
        allowed = ', '.join(sorted(TOP_LEVEL_KEYS))
        raise ModelError(f'unknown key {unknown[0]!r} (allowed: {allowed})')
    coordinate = document.get('coordinate', 'linear')
    if coordinate not in COORDINATES:
        raise ModelError(f"coordinate must be 'linear' or 'angular', got {coordinate!r}")
    units = COORDINATES[coordinate]
    gravity = _to_number(document.get('g', STANDARD_GRAVITY))
    if gravity is None:
        raise ModelError(f'g must be a finite number, got {document.get("g")!r}')
    elements = document.get('elements')
    if not isinstance(elements, list) or not elements:
        raise ModelError('elements must be a non-empty list')
    contributions = []
    for index, raw in enumerate(elements):
        element = _Element(raw, str(index))
        if element.type not in ELEMENT_TYPES:
            raise ModelError(f'element {index}: unknown type {element.type!r} '
                             f'(known: {", ".join(ELEMENT_TYPES)})')
        contributions.extend(_contributions(element, units, gravity))
    mass = sum(c.mass for c in contributions)
    stiffness = sum(c.stiffness for c in contributions)
    damping = sum(c.damping for c in contributions)
    if not mass > 0.0:
        raise ModelError(f'the equivalent mass must be > 0, got {mass!r}')
    damping_ratio = None
    if 'damping_ratio' in document:
        damping_ratio = _to_number(document['damping_ratio'])
        if damping_ratio is None:
            raise ModelError(f'damping_ratio must be a finite number, '
                             f'got {document["damping_ratio"]!r}')
        if any(c.damping for c in contributions):
            raise ModelError('give either damping_ratio or dampers, not both')
        if not stiffness > 0.0:
            raise ModelError(f'damping_ratio needs a positive equivalent stiffness, '
                             f'got {stiffness!r}')
        damping = 2.0 * damping_ratio * math.sqrt(stiffness * mass)
    for name, value in (('mass', mass), ('stiffness', stiffness), ('damping', damping)):
        if not math.isfinite(value):
            raise ModelError(f'the equivalent {name} is not finite')
    return EquivalentModel(name=str(document.get('name', '')), coordinate=coordinate,
                           contributions=tuple(contributions), mass=mass,
                           stiffness=stiffness, damping=damping, damping_ratio=damping_ratio)


def load_model(path):
    """
    Read a model file (YAML) and reduce it to its equivalent SDOF model.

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
        Naming the file, when it cannot be read, is not valid YAML (with the line) or does
        not reduce (see reduce_model).

    """
    import yaml
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            # A FIFO or a device would block the open, or never end.
            raise ModelError(f'{path}: not a regular file')
        with open(path, encoding='utf-8') as stream:
            document = yaml.safe_load(stream)
    except OSError as error:
        raise ModelError(f'{path}: cannot read: {error.strerror}') from None
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f' at line {mark.line + 1}' if mark is not None else ''
        raise ModelError(f'{path}: not valid YAML{where}: '
                         f'{getattr(error, "problem", None) or error}') from None
    return reduce_model(document, source=str(path))
