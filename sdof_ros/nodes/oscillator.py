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

"""The oscillator node: integrates the equivalent SDOF model and publishes its state."""

import collections
import math
import threading
import time
import traceback

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from diagnostic_msgs.msg import KeyValue
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos_overriding_options import QoSOverridingOptions
from rosgraph_msgs.msg import Clock

from sdof_ros.display.scene import decimation
from sdof_ros.display.scene import LINEAR
from sdof_ros.interface.model_files import resolve_model_path
from sdof_ros.interface.names import CLOCK_TOPIC
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import FORCE_TOPIC
from sdof_ros.interface.names import IMPULSE_TOPIC
from sdof_ros.interface.names import MARKERS_TOPIC
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.names import PAUSE_SERVICE
from sdof_ros.interface.names import RESET_SERVICE
from sdof_ros.interface.names import STATE_TOPIC
from sdof_ros.interface.names import TIMING_STATUS_SUFFIX
from sdof_ros.interface.parameters import check_oscillator
from sdof_ros.interface.parameters import excitation_from
from sdof_ros.interface.parameters import load_excitation_table
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.interface.parameters import system_from
from sdof_ros.nodes.markers import MarkerBuilder
from sdof_ros.nodes.parameter_gate import ParameterGate
from sdof_ros.nodes.runner import run_nodes
from sdof_ros.nodes.state_message import StateSerializer
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.characteristics import format_number
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.force_table import ForceTableError
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.realtime.clock import SimulationClock
from sdof_ros.realtime.force_hold import ExternalForce
from sdof_ros.realtime.stepper import Stepper
from sdof_ros.realtime.stepping_thread import SteppingThread
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

# Catching up more than stepper.CATCH_UP_STEPS in one burst is said at most once a period.
CATCH_UP_WARNING_PERIOD = 5.0  # s
TIMING_PERIOD = 1.0  # s between timing reports on /diagnostics
# What _check leaves for the change it accepted when that change reads no table.
_KEEP_TABLE = object()
# sdof/markers states waiting for the executor; beyond this the oldest are dropped.
MAX_QUEUED_MARKERS = 100


class Oscillator(Node):
    """
    Node sdof_oscillator: one exact step and one sdof/state message per period.

    A dedicated thread runs the Stepper (pacing against the monotonic clock, the backlog
    policy and the timing statistics), which calls back for each step to integrate and
    publish; the executor serves parameters, services and the force subscriptions on its own
    thread. A parameter change swaps the discretised model between two steps, under a lock,
    keeping position and velocity.

    Message k carries the state at t_k and the force f_k in effect then; the step to t_k+1
    holds f_k (zero-order hold), so the force a controller sends shows in the next message.

    Parameters
    ----------
    **kwargs
        Passed to rclpy.node.Node (parameter_overrides, context, namespace...).

    Raises
    ------
    sdof_ros.nodes.parameter_gate.ParameterStartupError
        If a parameter given at start-up breaks its rule.

    """

    def __init__(self, **kwargs):
        super().__init__(OSCILLATOR_NODE, **kwargs)
        self._lock = threading.Lock()
        self._pending_model = None
        # The force table of excitation.table, read once per set of that parameter, so that
        # rebuilding the excitation (a change of amplitude, say) never reads the file again.
        self._table = None
        self._pending_table = _KEEP_TABLE
        self._gate = ParameterGate(self, OSCILLATOR_PARAMETERS, check_all=self._check,
                                   on_change=self._on_parameters)
        self._take_pending_table()
        values = self._gate.values
        self._topic_force = 0.0  # the held sdof/force value in effect at the current stamp
        self._external_force = ExternalForce(values['force_limit'], values['force_timeout'])
        self._reset_pending = False
        self._next_catch_up_warning = 0.0  # monotonic s
        self._integrator = ExactIntegrator(system_from(values), 1.0 / values['rate'],
                                           values['initial_position'],
                                           values['initial_velocity'],
                                           excitation_from(values, self._table))
        # With /clock published the simulation owns time and starts it at 0, as Gazebo does.
        start_ns = 0 if values['publish_clock'] else self.get_clock().now().nanoseconds
        self._sim_clock = SimulationClock(start_ns, values['rate'])
        self._stepper = Stepper(self._advance, values['rate'], values['real_time_factor'],
                                on_drop=self._on_backlog_dropped, lock=self._lock,
                                on_catch_up=self._warn_caught_up)
        # Run the steps that are due, under the lock: what the stepping thread calls at each
        # wake-up, the stepper's own method (one Python call less at 1 kHz and above, where
        # every call is a few us on a cold cache).
        self.step_due = self._stepper.run_due
        # The state is published as bytes serialized once and patched per step, a third of
        # the cost of publishing a message object.
        self._state_serializer = StateSerializer(values['joint_name'])
        self._clock_message = Clock()
        self._state_publisher = self.create_publisher(
            JointState, STATE_TOPIC, 10,
            qos_overriding_options=QoSOverridingOptions.with_default_policies())
        for topic, callback in ((FORCE_TOPIC, self._on_force),
                                (IMPULSE_TOPIC, self._on_impulse)):
            self.create_subscription(
                Float64, topic, callback, QoSProfile(depth=10),
                qos_overriding_options=QoSOverridingOptions.with_default_policies())
        self._clock_publisher = None
        if values['publish_clock']:
            self._clock_publisher = self.create_publisher(Clock, CLOCK_TOPIC, 10)
        self._diagnostics_publisher = self.create_publisher(
            DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        self.create_timer(TIMING_PERIOD, self._publish_timing)
        self.create_service(Trigger, RESET_SERVICE, self._on_reset)
        self.create_service(SetBool, PAUSE_SERVICE, self._on_pause)
        # Its own stepping thread, unless share_stepping gives it one with other oscillators.
        self._stepping = SteppingThread([self])
        self._paused_by_request = False
        self._state_limit = values['state_limit']
        # Simulation time (s since start or reset) at which the motion passed state_limit.
        self._diverged_at = None
        # Why the stepping thread failed, if it ever does: the process then exits non-zero.
        self.failure = None
        # sdof/markers: the stepping thread queues every Nth state's stamp, q and force and
        # wakes the executor, which builds and publishes the arrays (some 0.5 ms of Python each
        # that would otherwise delay a step). Queued, not only the latest, so that a burst of
        # steps caught up after a stall still shows every Nth state.
        self._coordinate = LINEAR
        self._regime = characterize(system_from(values)).regime
        self._display_every = decimation(values['rate'], values['display_rate'])
        self._display_countdown = 0
        self._marker_states = collections.deque(maxlen=MAX_QUEUED_MARKERS)
        self._markers = MarkerBuilder(values['frame_id'])
        self._markers_publisher = self.create_publisher(
            MarkerArray, MARKERS_TOPIC, 10,
            qos_overriding_options=QoSOverridingOptions.with_default_policies())
        self._markers_due = self.create_guard_condition(self._publish_markers)
        if self._pending_model is not None:
            self._apply_model()

    def start(self):
        """
        Start stepping: the first message carries the initial condition at t_0.

        The process's GIL switch interval is realtime.stepping_thread.SWITCH_INTERVAL while
        the stepping runs. With a shared stepping thread, the first start starts it for all.
        """
        self._stepping.start()

    def stop(self):
        """Stop stepping (with a shared thread, all of its oscillators) and wait for it."""
        self._stepping.stop()

    @property
    def _wake(self):
        return self._stepping.wake

    def begin_stepping(self):
        """Publish the initial condition at t_0 and start the pacing; on the stepping thread."""
        with self._lock:
            self._stepper.restart()
            self._publish(self._sim_clock.stamp_ns(), self._integrator.position,
                          self._integrator.velocity)

    def _warn_caught_up(self, due):
        # Called by the stepper, on the stepping thread, with the lock held. rclpy's logger
        # looks up its caller's source file at every call, throttled or not: some 100 us,
        # asked for here at every late wake-up.
        if time.monotonic() >= self._next_catch_up_warning:
            self._next_catch_up_warning = time.monotonic() + CATCH_UP_WARNING_PERIOD
            self.get_logger().warning(
                f'caught up {due} late steps at {self._sim_clock.rate_hz:g} Hz (said at most '
                f'once in {CATCH_UP_WARNING_PERIOD:g} s)')

    def stepping_failed(self, error):
        """
        Report the exception that ended the stepping, and end the process; on that thread.

        Parameters
        ----------
        error : Exception
            What step_due or begin_stepping raised.

        """
        if self._stepping.stopping or not self.context.ok():
            return   # the context shut down under us on Ctrl-C
        self._fail(error)

    def _check(self, values, names):
        # A model file or force table being set is read here, so that a bad one is rejected
        # before anything changes, and what it gives is checked like any other value. Only an
        # accepted change leaves them pending, for _on_parameters to apply.
        self._pending_model = None
        self._pending_table = _KEEP_TABLE
        model = None
        if 'model_file' in names and values['model_file']:
            try:
                model = load_model(resolve_model_path(values['model_file']))
            except ModelError as error:
                return f'model_file: {error}'
            values = {**values, 'mass': model.mass, 'stiffness': model.stiffness,
                      'damping': model.damping}
        table = self._table
        # Read again when the path is set, and when the type becomes table, so that switching
        # to a table excitation picks up an edited file.
        read_table = 'excitation.table' in names or (
            'excitation.type' in names and values['excitation.type'] == 'table')
        if read_table:
            try:
                table = load_excitation_table(values['excitation.table'])
            except ForceTableError as error:
                return f'excitation.table: {error}'
        reason = check_oscillator(values, table)
        if reason is None:
            self._pending_model = model
            if read_table:
                self._pending_table = table
        return reason

    def _take_pending_table(self):
        table, self._pending_table = self._pending_table, _KEEP_TABLE
        if table is not _KEEP_TABLE:
            self._table = table

    def _apply_model(self):
        # Through set_parameters, so /parameter_events tells the diagnostics node as well.
        model, self._pending_model = self._pending_model, None
        self._coordinate = model.coordinate
        self.get_logger().info(
            f'model {model.name!r}: m_eq = {model.mass:g} {model.units["mass"]}, k_eq = '
            f'{model.stiffness:g} {model.units["stiffness"]}, c_eq = {model.damping:g} '
            f'{model.units["damping"]}')
        result = self.set_parameters_atomically([
            Parameter('mass', value=model.mass), Parameter('stiffness', value=model.stiffness),
            Parameter('damping', value=model.damping)])
        if not result.successful:
            self.get_logger().error(f'model coefficients rejected: {result.reason}')

    def _warn_dropped(self, topic, reason):
        self.get_logger().warning(f'dropped a message on {topic}: {reason}',
                                  throttle_duration_sec=1.0)

    def _on_force(self, message):
        with self._lock:
            reason = self._external_force.receive_force(message.data)
        if reason is not None:
            self._warn_dropped(FORCE_TOPIC, reason)

    def _on_impulse(self, message):
        with self._lock:
            reason = self._external_force.receive_impulse(message.data)
        if reason is not None:
            self._warn_dropped(IMPULSE_TOPIC, reason)

    def _on_reset(self, request, response):
        values = self._gate.values
        with self._lock:
            self._integrator.reset(values['initial_position'], values['initial_velocity'])
            self._reset_pending = True
            self._external_force.take_impulse()  # dropped: they were meant for the old motion
            if self._diverged_at is not None:
                self._diverged_at = None
                self._stepper.set_paused(self._paused_by_request)
        self._wake.set()
        response.success = True
        response.message = (f'reset to position {values["initial_position"]!r}, velocity '
                            f'{values["initial_velocity"]!r}')
        return response

    def _on_pause(self, request, response):
        with self._lock:
            self._paused_by_request = bool(request.data)
            # Resumed on a fresh deadline grid: the paused time is not caught up. A diverged
            # motion stays stopped until a reset.
            self._stepper.set_paused(self._paused_by_request or self._diverged_at is not None)
        self._wake.set()
        response.success = True
        response.message = 'paused' if request.data else 'running'
        return response

    def _on_parameters(self, changed):
        # The table first: applying a model checks the parameters again, against it.
        self._take_pending_table()
        if self._pending_model is not None and 'model_file' in changed:
            self._apply_model()
        values = self._gate.values
        if 'model_file' in changed and not values['model_file']:
            self._coordinate = LINEAR
        if changed.keys() & {'mass', 'stiffness', 'damping'}:
            self._regime = characterize(system_from(values)).regime
        self._markers.frame_id = values['frame_id']
        with self._lock:
            if changed.keys() & {'rate', 'display_rate'}:
                display_every = decimation(values['rate'], values['display_rate'])
                if not display_every and self._display_every:
                    # Off: a viewer would otherwise keep showing the last state.
                    self._marker_states.clear()
                    self._markers_publisher.publish(self._markers.clear(
                        *divmod(self._sim_clock.stamp_ns(), 1_000_000_000)))
                self._display_every, self._display_countdown = display_every, 0
            if 'joint_name' in changed:
                self._state_serializer = StateSerializer(values['joint_name'])
            if changed.keys() & {'mass', 'stiffness', 'damping', 'rate'}:
                # Also the force of a base excitation, c dy/dt + k y, follows k and c here.
                self._integrator.set_system(system_from(values), 1.0 / values['rate'])
            if any(name.startswith('excitation.') for name in changed):
                self._integrator.set_excitation(excitation_from(values, self._table))
            if 'rate' in changed:
                self._sim_clock.set_rate(values['rate'])
            if changed.keys() & {'rate', 'real_time_factor'}:
                self._stepper.set_pacing(values['rate'], values['real_time_factor'])
                # The stepping thread may be asleep until a deadline of the old pacing.
                self._wake.set()
            if values['publish_clock'] and self._clock_publisher is None:
                self._clock_publisher = self.create_publisher(Clock, CLOCK_TOPIC, 10)
            self._state_limit = values['state_limit']
            self._external_force.force_limit = values['force_limit']
            self._external_force.timeout = values['force_timeout']

    def _on_backlog_dropped(self, dropped_steps, backlog_s):
        # Called by the stepper, on the stepping thread, with the lock held.
        self.get_logger().warning(
            f'cannot keep {self._sim_clock.rate_hz:g} Hz at real_time_factor '
            f'{self._stepper.real_time_factor:g}: the simulation fell {backlog_s:.3f} s '
            f'behind the wall clock', throttle_duration_sec=5.0)

    def _publish_markers(self):
        # On the executor thread, as are parameter changes: coordinate, regime, frame and
        # scale cannot change under it.
        states, scale = self._marker_states, self._gate.values['force_arrow_scale']
        while states and self._display_every:
            seconds, nanoseconds, position, force = states.popleft()
            self._markers_publisher.publish(self._markers.build(
                seconds, nanoseconds, self._coordinate, position, force, scale, self._regime))

    def _publish_timing(self):
        """Report on /diagnostics the step rate achieved over the last window."""
        with self._lock:
            report = self._stepper.end_window()
        status = DiagnosticStatus(name=self.get_name() + TIMING_STATUS_SUFFIX,
                                  hardware_id=self.get_fully_qualified_name())
        diverged_at = self._diverged_at
        if diverged_at is not None:
            status.level = DiagnosticStatus.ERROR
            status.message = (f'diverged at t = {diverged_at:.6g} s: |q| passed state_limit '
                              f'{self._gate.values["state_limit"]:g}; stopped at the last state '
                              'inside it until sdof/reset')
        elif self.failure is not None:
            status.level = DiagnosticStatus.ERROR
            status.message = f'stepping failed: {self.failure}'
        elif report.paused:
            status.message = 'paused'
        elif report.behind:
            status.level = DiagnosticStatus.WARN
            status.message = (f'falling behind: {report.achieved_rate:.1f} steps/s of '
                              f'{report.target_rate:g} ({report.rate_hz:g} Hz x '
                              f'real_time_factor {report.real_time_factor:g})')
        else:
            status.message = f'{report.achieved_rate:.1f} steps/s'
        status.values = [
            KeyValue(key='rate', value=repr(report.rate_hz)),
            KeyValue(key='real_time_factor', value=repr(report.real_time_factor)),
            KeyValue(key='achieved_rate', value=repr(report.achieved_rate)),
            KeyValue(key='achieved_real_time_factor',
                     value=repr(report.achieved_real_time_factor)),
            KeyValue(key='slipped_steps', value=str(report.slipped_steps)),
            KeyValue(key='diverged_at', value=format_number(diverged_at)),
        ]
        lateness = report.lateness_percentiles_us()
        if lateness is not None:
            # How late each step was published against its deadline, over the window.
            status.values += [
                KeyValue(key=f'lateness_{name}_us', value=repr(value))
                for name, value in zip(('p50', 'p99', 'max'), lateness)]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics_publisher.publish(array)

    def _advance(self):
        """Step from t_k to t_k+1 holding f_k, then publish the state and force at t_k+1."""
        # The steps of one wake-up run on a cold cache, where each Python call costs a few
        # us: the state is passed on rather than read again through properties. No step
        # follows the one that left state_limit: it pauses the stepper, which ends the batch.
        integrator = self._integrator
        if self._reset_pending:
            # The first stamp after a reset carries the initial condition itself.
            self._reset_pending = False
            position, velocity = integrator.position, integrator.velocity
        else:
            position, velocity = integrator.step(self._topic_force)
        external_force = self._external_force
        if external_force.pending_impulse:
            # An impulse is a velocity jump I/m at the step boundary.
            integrator.apply_impulse(external_force.take_impulse())
            position, velocity = integrator.position, integrator.velocity
        # Written so that NaN fails too: nothing non-finite or beyond the bound is published.
        if not (abs(position) <= self._state_limit and abs(velocity) < math.inf):
            self._diverge()
            return
        stamp_ns = self._sim_clock.advance()
        self._topic_force = external_force.force_now()
        self._publish(stamp_ns, position, velocity)

    def _diverge(self):
        # Called on the stepping thread with the lock held.
        self._diverged_at = self._integrator.time
        self._stepper.set_paused(True)
        self.get_logger().error(
            f'diverged at t = {self._diverged_at:.6g} s: |q| passed state_limit '
            f'{self._state_limit:g} (m or rad); the last state published is the last inside '
            'it; call sdof/reset (after changing the parameters) to go on')

    def _fail(self, error):
        # A node whose stepping died must not go on answering as if it ran: say so, then end
        # the process with a non-zero status (see runner.run_nodes).
        self.failure = f'{type(error).__name__}: {error}'
        self.get_logger().error(
            f'the stepping thread failed and the node stops: {self.failure}\n'
            + ''.join(traceback.format_exception(error)))
        try:
            self._publish_timing()
        finally:
            self.context.try_shutdown()

    def _publish(self, stamp_ns, position, velocity):
        seconds, nanoseconds = divmod(stamp_ns, 1_000_000_000)
        # The total external force at this stamp: excitation plus the held topic force.
        effort = self._integrator.excitation_force() + self._topic_force
        self._state_publisher.publish(self._state_serializer.serialize(
            seconds, nanoseconds, position, velocity, effort))
        if self._display_every:
            if self._display_countdown > 1:
                self._display_countdown -= 1
            else:
                # Once a display period whether anyone looks or not: the question costs
                # several us, a good part of a step at 10 kHz.
                self._display_countdown = self._display_every
                # Unless nobody looks: an array, even waking the executor, costs more than a
                # step.
                if self._markers_publisher.get_subscription_count():
                    self._marker_states.append((seconds, nanoseconds, position, effort))
                    self._markers_due.trigger()
        if self._clock_publisher is not None and self._gate.values['publish_clock']:
            clock = self._clock_message.clock
            clock.sec, clock.nanosec = seconds, nanoseconds
            self._clock_publisher.publish(self._clock_message)


def share_stepping(oscillators):
    """
    Step several oscillators of one process on one thread, each at its own rate.

    Parameters
    ----------
    oscillators : sequence of Oscillator
        Not started yet; start() of any of them then starts the shared thread.

    """
    shared = SteppingThread(oscillators)
    for oscillator in oscillators:
        oscillator._stepping = shared


def main(args=None):
    """
    Run the sdof_oscillator node until Ctrl-C.

    Parameters
    ----------
    args : list of str, optional
        Command-line arguments for rclpy.init; sys.argv by default.

    Returns
    -------
    int
        The process exit status (see sdof_ros.nodes.runner.run_nodes).

    """
    return run_nodes(lambda: [Oscillator()], args=args,
                     on_start=lambda nodes: nodes[0].start())
