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

"""The diagnostics node: follows an oscillator's parameters and reports regime and stability."""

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

from sdof_ros.interface.names import DIAGNOSTICS_NODE
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import REGIME_TOPIC
from sdof_ros.interface.parameters import DIAGNOSTICS_PARAMETERS
from sdof_ros.interface.parameters import system_from
from sdof_ros.nodes.parameter_gate import ParameterGate
from sdof_ros.nodes.runner import run_nodes
from sdof_ros.physics.characteristics import ASYMPTOTICALLY_STABLE
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import key_values
from sdof_ros.physics.characteristics import MARGINALLY_STABLE
from std_msgs.msg import String

COEFFICIENTS = ('mass', 'stiffness', 'damping')
PUBLISH_PERIOD = 1.0  # s, as diagnostic_updater publishes
# Latched, so a subscriber that comes late still gets the current regime.
REGIME_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)

_LEVELS = {ASYMPTOTICALLY_STABLE: DiagnosticStatus.OK, MARGINALLY_STABLE: DiagnosticStatus.WARN}


def _number_from(value):
    """Return a ParameterValue message's number as a float, or None if it holds no number."""
    number = parameter_value_to_python(value)
    if isinstance(number, (int, float)) and not isinstance(number, bool):
        return float(number)
    return None


class Diagnostics(Node):
    """
    Node sdof_diagnostics: publishes /diagnostics once a second and at once after a change.

    With a target it reads mass, stiffness and damping from the target's GetParameters service
    at start-up and then follows their changes on /parameter_events through rclpy's
    ParameterEventHandler; with target_node empty it uses its own parameters of those names.
    sdof/regime carries the regime, latched.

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
        target = self._gate.values['target_node']
        self._diagnostics_publisher = self.create_publisher(
            DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        self._regime_publisher = self.create_publisher(String, REGIME_TOPIC, REGIME_QOS)
        self._last_regime = None
        self._characteristics = None
        self._standalone = not target
        if target:
            self._coefficients = {}
            self._updated_since_request = set()
            self._changed_by_event = False
            self._request_in_flight = False
            self._parameter_events = ParameterEventHandler(
                self, qos_profile=qos_profile_parameter_events)
            handles = [self._parameter_events.add_parameter_callback(
                name, target, self._on_coefficient_event) for name in COEFFICIENTS]
            # The handler resolves a relative name in this node's namespace, as the
            # GetParameters client below and every ROS name do.
            self.target = handles[0].node_name
            # The handler calls the parameter callbacks of an event first and then the event
            # callbacks: updating once per event keeps an atomic change of several
            # coefficients from being reported half applied.
            self._parameter_events.add_parameter_event_callback(self._on_event_handled)
            self._parameter_client = AsyncParameterClient(self, self.target)
            self._poll_timer = self.create_timer(0.1, self._request_coefficients)
        else:
            self.target = self.get_fully_qualified_name()
            self._coefficients = {name: self._gate.values[name] for name in COEFFICIENTS}
        self.create_timer(PUBLISH_PERIOD, self.publish)
        self._update()

    def destroy_node(self):
        """Destroy the parameter event handler's subscription, then the node."""
        if self._parameter_events is not None:
            self._parameter_events.destroy()
            self._parameter_events = None
        super().destroy_node()

    def _on_parameters(self, changed):
        if self._standalone:
            self._coefficients.update(
                {name: changed[name] for name in COEFFICIENTS if name in changed})
        self._update()

    def _request_coefficients(self):
        # Polled rather than blocking in wait_for_services, so the executor stays free.
        if self._request_in_flight or not self._parameter_client.services_are_ready():
            return
        self._request_in_flight = True
        self._updated_since_request = set()
        future = self._parameter_client.get_parameters(list(COEFFICIENTS))
        future.add_done_callback(self._on_coefficients)

    def _on_coefficients(self, future):
        self._request_in_flight = False
        response = future.result()
        if response is None or len(response.values) != len(COEFFICIENTS):
            return
        for name, value in zip(COEFFICIENTS, response.values):
            number = _number_from(value)
            # A change seen on /parameter_events while the request was out is newer.
            if number is not None and name not in self._updated_since_request:
                self._coefficients[name] = number
        if all(name in self._coefficients for name in COEFFICIENTS):
            self._poll_timer.cancel()
        self._update()

    def _on_coefficient_event(self, parameter):
        number = _number_from(parameter.value)
        if number is not None:
            self._coefficients[parameter.name] = number
            self._updated_since_request.add(parameter.name)
            self._changed_by_event = True

    def _on_event_handled(self, event):
        if self._changed_by_event:
            self._changed_by_event = False
            self._update()

    def _update(self):
        if all(name in self._coefficients for name in COEFFICIENTS):
            try:
                system = system_from(self._coefficients)
            except ValueError as error:
                self.get_logger().warning(f'{self.target} has unusable coefficients: {error}')
                return
            self._characteristics = characterize(
                system, self._gate.values['critical_damping_tolerance'])
        self.publish()

    def status(self):
        """
        Return the DiagnosticStatus for the target as it stands.

        Returns
        -------
        diagnostic_msgs.msg.DiagnosticStatus
            Named 'sdof: <target>' with the target as hardware_id: STALE until mass,
            stiffness and damping are all known, then OK, WARN or ERROR by stability, with
            the characteristics as key-value pairs.

        """
        status = DiagnosticStatus(name=f'sdof: {self.target}', hardware_id=self.target)
        ch = self._characteristics
        if ch is None:
            status.level = DiagnosticStatus.STALE
            status.message = f'waiting for the parameters of {self.target}'
            return status
        status.level = _LEVELS.get(ch.stability, DiagnosticStatus.ERROR)
        status.message = ch.description
        status.values = [KeyValue(key=key, value=value) for key, value in key_values(ch)]
        return status

    def publish(self):
        """Publish /diagnostics now, and sdof/regime if the regime changed."""
        array = DiagnosticArray(status=[self.status()])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics_publisher.publish(array)
        ch = self._characteristics
        if ch is not None and ch.regime != self._last_regime:
            self._last_regime = ch.regime
            self._regime_publisher.publish(String(data=ch.regime))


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
