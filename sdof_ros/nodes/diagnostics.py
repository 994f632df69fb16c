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
The diagnostics node: what the model and the motion of each oscillator followed say.

It follows oscillators' parameters and reports regime, stability, forced response and
sampling, and identifies the system from the motion it sees on a JointState stream.
"""

from functools import partial
import time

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

from sdof_ros.analysis.live import INSUFFICIENT_MOTION
from sdof_ros.analysis.live import Observation
from sdof_ros.analysis.live import observe
from sdof_ros.analysis.live import observed_assessment
from sdof_ros.analysis.live import StateWindow
from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_NODE
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import MODEL_STATUS_PREFIX
from sdof_ros.interface.names import namespace_of
from sdof_ros.interface.names import REGIME_TOPIC
from sdof_ros.interface.names import STATE_TOPIC
from sdof_ros.interface.names import TIMING_STATUS_SUFFIX
from sdof_ros.interface.parameters import DIAGNOSTICS_PARAMETERS
from sdof_ros.interface.parameters import excitation_from
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.interface.parameters import system_from
from sdof_ros.nodes.parameter_gate import ParameterGate
from sdof_ros.nodes.runner import run_nodes
from sdof_ros.nodes.state_streams import StateStreams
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
# The oscillator's state is reliable; the deep queue holds a 10 kHz stream between drains
# and through a fit.
# Best effort matches reliable and best-effort publishers alike (sensor drivers publish best
# effort); a sample lost now and then is a gap the identification handles.
STATE_QOS = QoSProfile(depth=5000, reliability=ReliabilityPolicy.BEST_EFFORT)
# The state streams are taken in batches this often, serialized, never one callback each: an
# executor wake-up per message would cost most of a core at 1 kHz.
DRAIN_PERIOD = 0.05  # s
# With no sample for this long the stream has stopped: nothing is identified from it.
STREAM_TIMEOUT = 2.0  # s
# An oscillator reports its timing on /diagnostics once a second, paused or not: after this
# long without one it is gone (killed, frozen) and reported STALE, so within 2 s of its end.
# (assessment.LEVEL_RULES says it in words for the README.)
HEARTBEAT_TIMEOUT = 1.7  # s
# A parameter request to a node that died is never answered: another may go after this long.
REQUEST_TIMEOUT = 0.5  # s


def _value_from(name, message):
    """Return a ParameterValue message's value for a followed parameter, or None if unusable."""
    spec = FOLLOWED[name]
    value = spec.coerce(parameter_value_to_python(message))
    return value if spec.check(value) is None else None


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
        # Parameter events alone may bring some of the followed values and not yet others
        # (the excitation's frequency after its type): nothing is assessed before one whole
        # GetParameters answer, which standalone values need not wait for.
        self.read_whole = values is not None
        self.assessment = None
        self.last_regime = None
        self.last_sample_at = None   # monotonic s of the last sample of its state stream
        self.client = None
        self.poll_timer = None
        self.request_sent_at = None  # monotonic s of the request awaiting its answer
        self.heartbeat_timer = None  # runs from its first timing report on
        self.lost_for = None        # s of silence that made it lost, until it answers again
        self.updated_since_request = set()
        self.changed_by_event = False
        self.window = None          # StateWindow of the identified motion, if one is followed
        self.state_topic = None
        self.observation = None
        self.model_key = None       # the coefficients and rate the window's motion is of

    def known(self):
        """Return whether the target was read whole and its coefficients are known."""
        return self.read_whole and all(name in self.values for name in COEFFICIENTS)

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
    target's namespace, else in this node's. Each target's JointState stream (state_topic, else
    the sdof/state of its namespace; standalone only state_topic) is kept over the last
    identification_window seconds and identified once a second.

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
    _state_streams = None

    def __init__(self, **kwargs):
        super().__init__(DIAGNOSTICS_NODE, **kwargs)
        self._gate = ParameterGate(self, DIAGNOSTICS_PARAMETERS, on_change=self._on_parameters)
        values = self._gate.values
        self._diagnostics_publisher = self.create_publisher(
            DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        names = list(values['target_nodes']) or (
            [values['target_node']] if values['target_node'] else [])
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
            self.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_diagnostics, 10)
        self._state_streams = StateStreams(self, STATE_QOS)
        self._follow_states(values)
        self.create_timer(PUBLISH_PERIOD, self._tick)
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
        topic = (absolute(REGIME_TOPIC, namespace_of(target.name)) if per_namespace
                 else REGIME_TOPIC)
        target.regime_publisher = self.create_publisher(String, topic, REGIME_QOS)
        target.client = AsyncParameterClient(self, target.name)
        target.poll_timer = self.create_timer(0.1, partial(self._request_parameters, target))
        return target

    def _on_diagnostics(self, array):
        """Take a target's timing report as a sign of life."""
        for status in array.status:
            if not status.name.endswith(TIMING_STATUS_SUFFIX):
                continue
            for target in self.targets:
                if status.hardware_id != target.name:
                    continue
                if target.heartbeat_timer is None:
                    target.heartbeat_timer = self.create_timer(
                        HEARTBEAT_TIMEOUT, partial(self._on_silence, target))
                else:
                    target.heartbeat_timer.reset()

    def _on_silence(self, target):
        """Report a target that stopped reporting as STALE, and read it again when back."""
        target.heartbeat_timer.cancel()
        target.lost_for = HEARTBEAT_TIMEOUT
        # What it had is not what a restarted node has: read everything again.
        target.values.clear()
        target.read_whole = False
        target.assessment = None
        target.request_sent_at = None
        target.poll_timer.reset()
        self.get_logger().warning(
            f'{target.name}: no timing report for {HEARTBEAT_TIMEOUT:g} s: reported STALE '
            'until it answers again')
        self.publish()

    def _follow_states(self, values):
        """Subscribe each target's JointState stream: state_topic, else its sdof/state."""
        self._joint = values['joint'].encode()
        self._streams = []
        for target in self.targets:
            if values['target_nodes']:
                topic = absolute(STATE_TOPIC, namespace_of(target.name))
            elif values['state_topic']:
                topic = values['state_topic']
            elif not self._standalone:
                topic = absolute(STATE_TOPIC, namespace_of(target.name))
            else:
                continue    # standalone: no motion to identify unless state_topic is given
            target.window = StateWindow()
            target.observation = Observation(regime=INSUFFICIENT_MOTION, samples=0,
                                             reason='no sample yet')
            subscription = self._state_streams.subscribe(topic)
            target.state_topic = subscription.topic_name
            self._streams.append((subscription, target))
        if self._streams:
            self.create_timer(DRAIN_PERIOD, self._drain)

    def _drain(self):
        """Append every JointState sample that arrived to its window."""
        joint = self._joint
        for subscription, target in self._streams:
            window = target.window
            for stamp_ns, position, _, effort in StateStreams.samples(subscription, joint):
                window.append(stamp_ns, position, effort)
                target.last_sample_at = time.monotonic()

    def _tick(self):
        """Identify each followed motion over its window, then publish."""
        values = self._gate.values
        if self._streams:
            self._drain()
        now = time.monotonic()
        for target in self.targets:
            if target.window is None:
                continue
            silent = now - target.last_sample_at if target.last_sample_at is not None else None
            if silent is not None and silent > STREAM_TIMEOUT:
                # A killed, paused or diverged oscillator: its last fit is not the motion now.
                target.observation = Observation(
                    regime=INSUFFICIENT_MOTION, samples=0,
                    reason=f'no sample on {target.state_topic} for {silent:.1f} s')
            else:
                target.observation = observe(*target.window.latest(
                    values['identification_window']))
        self.publish()

    def destroy_node(self):
        """Destroy the parameter event handler's subscription, then the node."""
        if self._parameter_events is not None:
            self._parameter_events.destroy()
            self._parameter_events = None
        if self._state_streams is not None:
            self._state_streams.destroy()
        super().destroy_node()

    def _on_parameters(self, changed):
        if self._standalone:
            self.targets[0].values.update(
                {name: changed[name] for name in COEFFICIENTS if name in changed})
        self._update()

    def _request_parameters(self, target):
        # Polled rather than blocking in wait_for_services, so the executor stays free.
        now = time.monotonic()
        if target.request_sent_at is not None and now - target.request_sent_at < REQUEST_TIMEOUT:
            return
        if not target.client.services_are_ready():
            return
        target.request_sent_at = now
        target.updated_since_request = set()
        future = target.client.get_parameters(list(FOLLOWED))
        future.add_done_callback(partial(self._on_parameters_read, target))

    def _on_parameters_read(self, target, future):
        target.request_sent_at = None
        response = future.result()
        if response is None or len(response.values) != len(FOLLOWED):
            return
        # An answer is a sign of life: a lost target is back, with what it answered.
        target.lost_for = None
        if target.heartbeat_timer is not None:
            target.heartbeat_timer.reset()
        for name, message in zip(FOLLOWED, response.values):
            value = _value_from(name, message)
            # A change seen on /parameter_events while the request was out is newer.
            if value is not None and name not in target.updated_since_request:
                target.values[name] = value
        target.read_whole = True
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
            self._restart_window_on_change(target)
            try:
                target.assessment = assess(
                    system, target.excitation(), target.values.get('rate'),
                    values['critical_damping_tolerance'], values['resonance_warning'])
            except (ArithmeticError, ValueError) as error:
                # Coefficients at the edge of double precision: say so, keep running.
                self.get_logger().error(f'{target.name}: cannot assess {system}: {error}',
                                        throttle_duration_sec=5.0)
        self.publish()

    def _restart_window_on_change(self, target):
        # The motion before a change of the target's coefficients or rate is another system's:
        # compared with the new model it would be a mismatch that is not there.
        key = tuple(target.values.get(name) for name in COEFFICIENTS + ('rate',))
        if (target.window is not None and not self._standalone
                and target.model_key not in (None, key)):
            target.window.clear()
            target.observation = Observation(regime=INSUFFICIENT_MOTION, samples=0,
                                             reason='the model changed')
        target.model_key = key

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
            sdof_ros.physics.assessment.assess, with those of the motion observed on its state
            topic (sdof_ros.analysis.live.observed_assessment).

        """
        target = target or self.targets[0]
        status = DiagnosticStatus(name=MODEL_STATUS_PREFIX + target.name,
                                  hardware_id=target.name)
        found = target.assessment
        if target.lost_for is not None:
            status.level = DiagnosticStatus.STALE
            status.message = (f'no timing report from {target.name} for {target.lost_for:g} s: '
                              'not running?')
            return status
        if found is None:
            status.level = DiagnosticStatus.STALE
            status.message = f'waiting for the parameters of {target.name}'
            return status
        if target.observation is not None:
            found = observed_assessment(found, target.observation,
                                        self._gate.values['mismatch_tolerance'],
                                        with_model=not self._standalone)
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
