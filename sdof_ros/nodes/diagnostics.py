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
The diagnostics node: follows oscillators' parameters and reports regime, stability, forced
response and sampling.
"""

from functools import partial

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from diagnostic_msgs.msg import KeyValue
from rclpy.node import Node
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.parameter_event_handler import ParameterEventHandler
from rclpy.qos import DurabilityPolicy
from rclpy.qos import qos_profile_parameter_events
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy

from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_NODE
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import REGIME_TOPIC
from sdof_ros.interface.parameters import DIAGNOSTICS_PARAMETERS
from sdof_ros.interface.parameters import excitation_from
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.interface.parameters import system_from
from sdof_ros.nodes.parameter_gate import ParameterGate
from sdof_ros.nodes.runner import run_nodes
from sdof_ros.physics.assessment import assess
from std_msgs.msg import String

COEFFICIENTS = ('mass', 'stiffness', 'damping')
# What is followed of a target: the coefficients, and for the forced response and the
# sampling its rate and excitation (the specs say how to read each value).
FOLLOWED = {spec.name: spec for spec in OSCILLATOR_PARAMETERS
            if spec.name in COEFFICIENTS + ('rate',) or spec.name.startswith('excitation.')}
PUBLISH_PERIOD = 1.0  # s, as diagnostic_updater publishes
# Latched, so a subscriber that comes late still gets the current regime.
REGIME_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)


def _value_from(name, message):
    """Return a ParameterValue message's value for a followed parameter, or None if unusable."""
    spec = FOLLOWED[name]
    value = spec.coerce(parameter_value_to_python(message))
    return value if spec.check(value) is None else None


def _namespace_of(node_name):
    return node_name.rsplit('/', 1)[0] or '/'


class Target:
    """
    One oscillator followed: its parameters as known, and what was last published of it.

    Parameters
    ----------
    name : str
        The node name (fully qualified once the handler has resolved it).
    regime_publisher : rclpy.publisher.Publisher, optional
        Where its latched regime goes.
    values : dict, optional
        Parameter values known from the start (a standalone node's own coefficients).

    """

    def __init__(self, name, regime_publisher=None, values=None):
        self.name = name
        self.regime_publisher = regime_publisher
        self.values = dict(values or {})
        self.assessment = None
        self.last_regime = None
        self.client = None
        self.poll_timer = None
        self.request_in_flight = False
        self.updated_since_request = set()
        self.changed_by_event = False

    def known(self):
        """Return whether mass, stiffness and damping are all known."""
        return all(name in self.values for name in COEFFICIENTS)

    def excitation(self):
        """Return the target's Excitation, or None while it is not known or not usable."""
        values = {spec.name: self.values.get(spec.name, spec.default)
                  for spec in FOLLOWED.values()}
        if values['excitation.type'] == 'table':
            return None   # a tabulated force has no driving frequency
        try:
            return excitation_from(values)
        except (ValueError, KeyError, TypeError):
            return None


class Diagnostics(Node):
    """
    Node sdof_diagnostics: publishes /diagnostics once a second and at once after a change.

    Each target's mass, stiffness, damping, rate and excitation are read from its
    GetParameters service at start-up and then followed on /parameter_events through rclpy's
    ParameterEventHandler. One DiagnosticStatus per target, in the order given: target_nodes
    if set, else target_node; with both empty the node reports on its own mass, stiffness and
    damping. Each target's regime goes, latched, to sdof/regime: with target_nodes in the
    target's namespace, else in this node's.

    Parameters
    ----------
    **kwargs
        Passed on to rclpy.node.Node (context, parameter_overrides, ...).

    Raises
    ------
    sdof_ros.nodes.parameter_gate.ParameterStartupError
        When a parameter given at start-up breaks its rule.

    """

    # So that destroy_node works whatever point the constructor reached.
    _parameter_events = None

    def __init__(self, **kwargs):
        super().__init__(DIAGNOSTICS_NODE, **kwargs)
        self._gate = ParameterGate(self, DIAGNOSTICS_PARAMETERS, on_change=self._on_parameters)
        values = self._gate.values
        self._diagnostics_publisher = self.create_publisher(
            DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        names = list(values['target_nodes']) or ([values['target_node']]
                                                  if values['target_node'] else [])
        self._standalone = not names
        self.targets = []
        if self._standalone:
            self.targets.append(Target(
                self.get_fully_qualified_name(),
                self.create_publisher(String, REGIME_TOPIC, REGIME_QOS),
                {name: values[name] for name in COEFFICIENTS}))
        else:
            self._parameter_events = ParameterEventHandler(
                self, qos_profile=qos_profile_parameter_events)
            for name in names:
                self.targets.append(self._follow(name, per_namespace=bool(
                    values['target_nodes'])))
            # The handler calls the parameter callbacks of an event first and then the event
            # callbacks: updating once per event keeps an atomic change of several
            # parameters from being reported half applied.
            self._parameter_events.add_parameter_event_callback(self._on_event_handled)
        self.create_timer(PUBLISH_PERIOD, self.publish)
        self._update()

    @property
    def target(self):
        """Return the fully qualified name of the first (or only) target."""
        return self.targets[0].name

    def _follow(self, name, per_namespace):
        target = Target(name)
        handles = [self._parameter_events.add_parameter_callback(
            parameter, name, partial(self._on_target_event, target)) for parameter in FOLLOWED]
        # The handler resolves a relative name in this node's namespace, as the GetParameters
        # client and every ROS name do.
        target.name = handles[0].node_name
        topic = (absolute(REGIME_TOPIC, _namespace_of(target.name)) if per_namespace
                 else REGIME_TOPIC)
        target.regime_publisher = self.create_publisher(String, topic, REGIME_QOS)
        target.client = AsyncParameterClient(self, target.name)
        target.poll_timer = self.create_timer(0.1, partial(self._request_parameters, target))
        return target

    def destroy_node(self):
        """Destroy the parameter event handler's subscription, then the node."""
        if self._parameter_events is not None:
            self._parameter_events.destroy()
            self._parameter_events = None
        super().destroy_node()

    def _on_parameters(self, changed):
        if self._standalone:
            self.targets[0].values.update(
                {name: changed[name] for name in COEFFICIENTS if name in changed})
        self._update()

    def _request_parameters(self, target):
        # Polled rather than blocking in wait_for_services, so the executor stays free.
        if target.request_in_flight or not target.client.services_are_ready():
            return
        target.request_in_flight = True
        target.updated_since_request = set()
        future = target.client.get_parameters(list(FOLLOWED))
        future.add_done_callback(partial(self._on_parameters_read, target))

    def _on_parameters_read(self, target, future):
        target.request_in_flight = False
        response = future.result()
        if response is None or len(response.values) != len(FOLLOWED):
            return
        for name, message in zip(FOLLOWED, response.values):
            value = _value_from(name, message)
            # A change seen on /parameter_events while the request was out is newer.
            if value is not None and name not in target.updated_since_request:
                target.values[name] = value
        if target.known():
            target.poll_timer.cancel()
        self._update()

    def _on_target_event(self, target, parameter):
        value = _value_from(parameter.name, parameter.value)
        if value is not None:
            target.values[parameter.name] = value
            target.updated_since_request.add(parameter.name)
            target.changed_by_event = True

    def _on_event_handled(self, event):
        changed = False
        for target in self.targets:
            changed |= target.changed_by_event
            target.changed_by_event = False
        if changed:
            self._update()

    def _update(self):
        values = self._gate.values
        for target in self.targets:
            if not target.known():
                continue
            try:
                system = system_from(target.values)
            except ValueError as error:
                self.get_logger().warning(f'{target.name} has unusable coefficients: {error}')
                continue
            target.assessment = assess(
                system, target.excitation(), target.values.get('rate'),
                values['critical_damping_tolerance'], values['resonance_warning'])
        self.publish()

    def status(self, target=None):
        """
        Return the DiagnosticStatus of a target as it stands.

        Parameters
        ----------
        target : Target, optional
            One of self.targets; the first by default.

        Returns
        -------
        diagnostic_msgs.msg.DiagnosticStatus
            Named 'sdof: <target>' with the target as hardware_id: STALE until mass,
            stiffness and damping are all known, then the level, message and key-values of
            sdof_ros.physics.assessment.assess.

        """
        target = target or self.targets[0]
        status = DiagnosticStatus(name=f'sdof: {target.name}', hardware_id=target.name)
        found = target.assessment
        if found is None:
            status.level = DiagnosticStatus.STALE
            status.message = f'waiting for the parameters of {target.name}'
            return status
        status.level = bytes([found.level])
        status.message = found.message
        status.values = [KeyValue(key=key, value=value) for key, value in found.key_values]
        return status

    def publish(self):
        """Publish /diagnostics now, and each target's sdof/regime if its regime changed."""
        array = DiagnosticArray(status=[self.status(target) for target in self.targets])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics_publisher.publish(array)
        for target in self.targets:
            found = target.assessment
            if found is not None and found.regime != target.last_regime:
                target.last_regime = found.regime
                target.regime_publisher.publish(String(data=found.regime))


def main(args=None):
    """
    Run the sdof_diagnostics node until Ctrl-C.

    Parameters
    ----------
    args : list of str, optional
        Command-line arguments (with --ros-args); sys.argv by default.

    Returns
    -------
    int
        The process exit status.

    """
    return run_nodes(lambda: [Diagnostics()], args=args)
