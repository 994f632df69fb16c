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
Parameter specifications and their rules, independent of rclpy.

Each node lists its parameters as ParameterSpec rows; the ROS shell turns them into declared
parameters with ParameterDescriptors, simulate turns the offline ones into command-line
options, the README's tables are generated from them, and every value reaching a node or
simulate passes ParameterSpec.check first, so the rules and their messages live in one place.
"""

import array
from dataclasses import dataclass
import math
from typing import Callable, Optional

__all__ = ['node_name_or_empty', 'non_empty', 'ParameterSpec', 'validate']


@dataclass(frozen=True)
class ParameterSpec:
    """
    One parameter: name, default, unit, description and the rule its values obey.

    The type is the type of the default. A floating-point parameter accepts an integer (as
    people type `2` in `ros2 param set` or a YAML file) and stores it as a float.

    Parameters
    ----------
    name : str
        The ROS parameter name, such as ``excitation.amplitude``.
    default : float, int, bool, str or list
        The value before anyone sets one; its type is the parameter's type.
    description : str
        What the parameter means, in a sentence or two (the ParameterDescriptor's
        description and the README's).
    unit : str
        The unit of the values, empty for none.
    minimum, maximum : float, optional
        Bounds of a number; the minimum is excluded when exclusive_minimum.
    exclusive_minimum : bool
        The minimum itself is not allowed.
    read_only : bool
        Declared read-only: set at start-up only.
    rule : callable, optional
        Called with a value of the right type; returns why it is not allowed, or None.
    rule_text : str
        That rule in words, for messages and documentation.
    offline : bool
        The parameter means something without a running node, so simulate takes it as an
        option.
    element_kind : type
        For a list, the type of its elements: float (a double array) or str (a string array).

    """

    name: str
    default: object
    description: str
    unit: str = ''
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    exclusive_minimum: bool = False
    read_only: bool = False
    rule: Optional[Callable[[object], Optional[str]]] = None
    rule_text: str = ''
    offline: bool = False
    element_kind: type = float

    @property
    def kind(self):
        """Return the Python type of the values: float, int, bool or str."""
        return type(self.default)

    def describe_rule(self, with_unit=True):
        """
        Return the rule in words, e.g. 'a finite number > 0 (kg)'.

        Parameters
        ----------
        with_unit : bool
            Append the unit in parentheses, as the messages of check do.

        Returns
        -------
        str
            The rule.

        """
        if self.kind is float or self.kind is int:
            noun = 'a finite number' if self.kind is float else 'an integer'
            bounds = []
            if self.minimum is not None:
                bounds.append(('> ' if self.exclusive_minimum else '>= ') + f'{self.minimum:g}')
            if self.maximum is not None:
                bounds.append(f'<= {self.maximum:g}')
            text = noun + (' ' + ' and '.join(bounds) if bounds else '')
        else:
            text = {bool: 'true or false', str: 'a string',
                    list: ('a list of strings' if self.element_kind is str
                           else 'a list of finite numbers')}[self.kind]
        if self.rule_text:
            text += ', ' + self.rule_text
        return text + (f' ({self.unit})' if self.unit and with_unit else '')

    def from_text(self, text):
        """
        Return the value a command-line text spells, in the parameter's type.

        Parameters
        ----------
        text : str
            A number, an integer, ``true`` or ``false``, a string, or comma-separated numbers
            for a list (blank items are skipped, so ``''`` is the empty list).

        Returns
        -------
        object
            The value; the text itself when it spells no value of the type, so that check
            rejects it with the parameter's name and rule rather than a parser's message.

        """
        try:
            if self.kind is float:
                return float(text)
            if self.kind is int:
                return int(text)
            if self.kind is list:
                return [self.element_kind(part.strip()) for part in text.split(',')
                        if part.strip()]
        except ValueError:
            return text
        if self.kind is bool:
            return {'true': True, 'false': False}.get(text.strip().lower(), text)
        return text

    def as_text(self, value):
        """
        Return a value as from_text reads it back.

        Parameters
        ----------
        value : object
            A value of the parameter's type.

        Returns
        -------
        str
            Such as ``1.5``, ``true`` or ``0.0,2.0``.

        """
        if self.kind is list:
            if self.element_kind is str:
                return ','.join(value)
            return ','.join(repr(float(v)) for v in value)
        if self.kind is bool:
            return 'true' if value else 'false'
        return str(value)

    def coerce(self, value):
        """
        Return the value in the parameter's type where that loses nothing, else unchanged.

        Parameters
        ----------
        value : object
            As it arrived: an integer for a double, a tuple or array for a list.

        Returns
        -------
        object
            A float for an integer that converts exactly, a list of floats for a sequence of
            numbers; anything else unchanged, for check to judge.

        """
        if self.kind is float and isinstance(value, int) and not isinstance(value, bool):
            as_float = float(value)
            if as_float == value:
                return as_float
        if self.kind is list and isinstance(value, (list, tuple, array.array)):
            if self.element_kind is str:
                # rclpy declares an empty list as a byte array: empty is empty whatever type.
                return list(value) if all(isinstance(v, str) for v in value) else value
            if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                return [float(v) for v in value]
        return value

    def check(self, value):
        """
        Return None when the value obeys the rule, else the reason, naming the parameter.

        Parameters
        ----------
        value : object
            A candidate value (after coerce).

        Returns
        -------
        str or None
            Such as ``mass must be a finite number > 0 (kg or kg*m^2), got -1.0: below the
            minimum``.

        """
        reason = self._violation(value)
        if reason is None:
            return None
        return f'{self.name} must be {self.describe_rule()}, got {value!r}: {reason}'

    def _violation(self, value):
        if value is None:
            return 'a declared parameter cannot be unset'
        if isinstance(value, bool) != (self.kind is bool) or not isinstance(value, self.kind):
            return f'wrong type {type(value).__name__}, expected {self.kind.__name__}'
        if self.kind is float and not math.isfinite(value):
            return 'not finite'
        if self.kind is list and self.element_kind is str:
            if not all(isinstance(v, str) for v in value):
                return 'an element is not a string'
        elif self.kind is list and not all(
                isinstance(v, float) and math.isfinite(v) for v in value):
            return 'an element is not a finite number'
        if self.minimum is not None:
            if value < self.minimum or (self.exclusive_minimum and value == self.minimum):
                return 'below the minimum'
        if self.maximum is not None and value > self.maximum:
            return 'above the maximum'
        if self.rule is not None:
            return self.rule(value)
        return None


def validate(specs, values):
    """
    Check a full set of values against their specs; return the first reason or None.

    Parameters
    ----------
    specs : iterable of ParameterSpec
        The rules.
    values : dict
        Name to value; names without a spec are ignored.

    Returns
    -------
    str or None
        The reason of the first spec (in their order) whose value breaks its rule.

    """
    for spec in specs:
        if spec.name in values:
            reason = spec.check(values[spec.name])
            if reason is not None:
                return reason
    return None


def non_empty(value):
    """
    Rule: a string with something in it.

    Parameters
    ----------
    value : str
        The candidate.

    Returns
    -------
    str or None
        'empty' for a string of nothing but white space.

    """
    return None if value.strip() else 'empty'


def node_name_or_empty(value):
    """
    Rule: empty, or a ROS node name, relative or fully qualified.

    Parameters
    ----------
    value : str
        The candidate, such as ``sdof_oscillator`` or ``/robot/sdof_oscillator``.

    Returns
    -------
    str or None
        'not a valid node name' when a part is empty or not an identifier.

    """
    if value == '':
        return None
    body = value[1:] if value.startswith('/') else value
    parts = body.split('/')
    for part in parts:
        if not part or not (part[0].isalpha() or part[0] == '_') or not all(
                ch.isalnum() or ch == '_' for ch in part):
            return 'not a valid node name'
    return None
