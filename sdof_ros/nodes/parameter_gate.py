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

"""Declare ParameterSpecs on an rclpy node and guard every change to them."""

import sys

from rcl_interfaces.msg import FloatingPointRange
from rcl_interfaces.msg import IntegerRange
from rcl_interfaces.msg import ParameterDescriptor
from rcl_interfaces.msg import SetParametersResult
from rclpy.parameter import Parameter

from sdof_ros.interface.parameter_spec import validate

_DOUBLE_MAX = sys.float_info.max
_INT64_MIN, _INT64_MAX = -2 ** 63, 2 ** 63 - 1


class ParameterStartupError(RuntimeError):
    """A parameter given at start-up (YAML file or -p) breaks its rule."""


def descriptor_for(spec):
    """
    Return the ParameterDescriptor that documents a spec: description, unit, range.

    Parameters
    ----------
    spec : sdof_ros.interface.parameter_spec.ParameterSpec
        The parameter's row of its table.

    Returns
    -------
    rcl_interfaces.msg.ParameterDescriptor
        What `ros2 param describe` shows: the description with its unit, the rule in words
        as additional_constraints, the range of a number, and read_only.

    """
    descriptor = ParameterDescriptor(
        name=spec.name,
        description=spec.description + (f' [{spec.unit}]' if spec.unit else ''),
        additional_constraints=f'must be {spec.describe_rule()}',
        read_only=spec.read_only)
    if spec.kind is float:
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=-_DOUBLE_MAX if spec.minimum is None else float(spec.minimum),
            to_value=_DOUBLE_MAX if spec.maximum is None else float(spec.maximum),
            step=0.0)]
    elif spec.kind is int:
        descriptor.integer_range = [IntegerRange(
            from_value=_INT64_MIN if spec.minimum is None else int(spec.minimum),
            to_value=_INT64_MAX if spec.maximum is None else int(spec.maximum),
            step=0)]
    return descriptor


class ParameterGate:
    """
    The parameters of one node, declared from specs and validated as a whole on every change.

    rclpy checks a descriptor's type and range before any on-set callback runs, and its
    messages ("Wrong parameter type, expected 'Type.DOUBLE' got 'Type.STRING'") name neither
    the parameter nor its unit. So the gate judges each request in the pre-set callback, where
    it can also turn an integer into a double as users type them: a rejected request has its
    values replaced by the current ones, which pass rclpy's checks, and the on-set callback
    then returns the gate's reason. Parameters without a spec (use_sim_time, QoS overrides)
    pass through untouched.

    Parameters
    ----------
    node : rclpy.node.Node
    specs : sequence of ParameterSpec
    check_all : callable, optional
        Called with the full proposed {name: value} and the set of names being set (all of
        them at start-up); returns a reason to reject, or None. For rules that tie several
        parameters together.
    on_change : callable, optional
        Called with {name: value} of the specified parameters that changed, after they are set.

    """

    def __init__(self, node, specs, check_all=None, on_change=None):
        self._node = node
        self._specs = {spec.name: spec for spec in specs}
        self._check_all = check_all
        self._on_change = on_change
        self._pending_rejection = None
        self.values = self._declare_all()
        node.add_pre_set_parameters_callback(self._pre_set)
        node.add_on_set_parameters_callback(self._on_set)
        node.add_post_set_parameters_callback(self._post_set)

    def _declare_all(self):
        # rclpy offers no public view of the start-up overrides, and declaring a double
        # parameter with an integer override raises; so read it here and coerce it first.
        overrides = getattr(self._node, '_parameter_overrides', {})
        values = {}
        for name, spec in self._specs.items():
            override = overrides.get(name)
            value = spec.default if override is None else spec.coerce(override.value)
            reason = spec.check(value)
            if reason is not None:
                raise ParameterStartupError(reason)
            values[name] = value
        reason = self._check_all(values, set(values)) if self._check_all else None
        if reason is not None:
            raise ParameterStartupError(reason)
        self._types = {}
        for name, spec in self._specs.items():
            descriptor = descriptor_for(spec)
            self._node.declare_parameter(name, values[name], descriptor, ignore_override=True)
            # An empty list alone would be taken for a byte array, which the declared type
            # then refuses without naming the parameter.
            self._types[name] = Parameter.Type(descriptor.type)
        return values

    def _judge(self, proposed):
        reason = validate(self._specs.values(), proposed)
        if reason is None and self._check_all is not None:
            reason = self._check_all({**self.values, **proposed}, set(proposed))
        return reason

    def _pre_set(self, parameters):
        self._pending_rejection = None
        proposed = {}
        for parameter in parameters:
            spec = self._specs.get(parameter.name)
            if spec is not None:
                proposed[parameter.name] = spec.coerce(parameter.value)
        reason = self._judge(proposed)
        if reason is not None:
            self._pending_rejection = reason
            return [self._typed(p.name, self.values[p.name]) if p.name in proposed else p
                    for p in parameters]
        return [self._typed(p.name, proposed[p.name]) if p.name in proposed else p
                for p in parameters]

    def _typed(self, name, value):
        return Parameter(name, self._types[name], value)

    def _on_set(self, parameters):
        reason, self._pending_rejection = self._pending_rejection, None
        if reason is not None:
            self._node.get_logger().warning(f'rejected parameter change: {reason}')
            return SetParametersResult(successful=False, reason=reason)
        return SetParametersResult(successful=True)

    def _post_set(self, parameters):
        changed = {p.name: p.value for p in parameters if p.name in self._specs}
        if not changed:
            return
        self.values = {**self.values, **changed}
        if self._on_change is not None:
            self._on_change(changed)
