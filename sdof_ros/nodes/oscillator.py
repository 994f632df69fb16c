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

import math
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from diagnostic_msgs.msg import DiagnosticStatus
from diagnostic_msgs.msg import KeyValue
import numpy as np
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile
from rclpy.qos_overriding_options import QoSOverridingOptions
from rosgraph_msgs.msg import Clock

from sdof_ros.interface.model_files import resolve_model_path
from sdof_ros.interface.names import CLOCK_TOPIC
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import FORCE_TOPIC
from sdof_ros.interface.names import IMPULSE_TOPIC
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.names import PAUSE_SERVICE
from sdof_ros.interface.names import RESET_SERVICE
from sdof_ros.interface.names import STATE_TOPIC
from sdof_ros.interface.parameters import check_oscillator
from sdof_ros.interface.parameters import excitation_from
from sdof_ros.interface.parameters import OSCILLATOR_PARAMETERS
from sdof_ros.interface.parameters import system_from
from sdof_ros.nodes.parameter_gate import ParameterGate
from sdof_ros.nodes.runner import run_nodes
from sdof_ros.nodes.state_message import StateSerializer
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.realtime.clock import Pacer
from sdof_ros.realtime.clock import SimulationClock
from sdof_ros.realtime.force_hold import force_rejection
from sdof_ros.realtime.force_hold import HeldForce
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger

# Catching up more steps than this in one burst gets a throttled warning.
LATE_STEPS_WARNING = 10
PAUSED_POLL_PERIOD = 0.02  # s
# The lock is released between batches, so parameters and services are served even when the
# loop runs flat out (real_time_factor 0) or is catching up.
MAX_STEPS_PER_BATCH = 1000
# A backlog deeper than this much wall time is dropped: the simulation then runs slower than
# the wall clock (stamps stay uniform), which is logged and reported as WARN on /diagnostics.
MAX_LAG = 1.0  # s
TIMING_PERIOD = 1.0  # s between timing reports on /diagnostics
BEHIND_RATIO = 0.98  # an achieved step rate below this share of the target is reported


class Oscillator(Node):
    """
    Node sdof_oscillator: one exact step and one sdof/state message per period.

    A dedicated thread paces the steps against the monotonic clock (deadline k is start +
    k/rate, so lateness never accumulates) and publishes; the executor serves parameters,
    services and the force subscriptions on its own thread. A parameter change swaps the
    discretised model between two steps, under a lock, keeping position and velocity.

    Message k carries the state at t_k and the force f_k in effect then; the step to t_k+1
    holds f_k (zero-order hold), so the force a controller sends shows in the next message.
    """

    def __init__(self, **kwargs):
        super().__init__(OSCILLATOR_NODE, **kwargs)
        self._lock = threading.Lock()
        self._pending_model = None
        self._gate = ParameterGate(self, OSCILLATOR_PARAMETERS, check_all=self._check,
                                   on_change=self._on_parameters)
        values = self._gate.values
        self._topic_force = 0.0  # the held sdof/force value in effect at the current stamp
        self._held_force = HeldForce(values['force_timeout'])
        self._pending_impulse = 0.0
        self._paused = False
        self._reset_pending = False
        self._integrator = ExactIntegrator(system_from(values), 1.0 / values['rate'],
                                           values['initial_position'],
                                           values['initial_velocity'], excitation_from(values))
        # With /clock published the simulation owns time and starts it at 0, as Gazebo does.
        start_ns = 0 if values['publish_clock'] else self.get_clock().now().nanoseconds
        self._sim_clock = SimulationClock(start_ns, values['rate'])
        self._real_time_factor = values['real_time_factor']
        self._pacer = Pacer(self._sim_clock.period)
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
        self._steps_done = 0
        self._slipped_steps = 0
        self._lateness = []  # s, publish time minus deadline, since the last timing report
        self._timing_window = (time.monotonic(), 0, 0)
        self.create_timer(TIMING_PERIOD, self._publish_timing)
        self.create_service(Trigger, RESET_SERVICE, self._on_reset)
        self.create_service(SetBool, PAUSE_SERVICE, self._on_pause)
        self._stop_event = threading.Event()
        # Set whenever the pacing changes, so a thread asleep until an old deadline wakes.
        self._wake = threading.Event()
        self._thread = threading.Thread(target=self._run, name='sdof_stepper', daemon=True)
        self._overflow_reported = False
        if self._pending_model is not None:
            self._apply_model()

    def start(self):
        """Start stepping: the first message carries the initial condition at t_0."""
        self._thread.start()

    def stop(self):
        """Stop stepping and wait for the stepping thread."""
        self._stop_event.set()
        self._wake.set()
        if self._thread.is_alive():
            self._thread.join()

    def _check(self, values, names):
        # A model file being set is read and reduced here, so that a bad one is rejected
        # before anything changes, and its coefficients are checked like any other.
        if 'model_file' in names and values['model_file']:
            try:
                model = load_model(resolve_model_path(values['model_file']))
            except ModelError as error:
                return str(error)
            reason = check_oscillator({**values, 'mass': model.mass,
                                       'stiffness': model.stiffness, 'damping': model.damping})
            if reason is None:
                self._pending_model = model
            return reason
        return check_oscillator(values)

    def _apply_model(self):
        # Through set_parameters, so /parameter_events tells the diagnostics node as well.
        model, self._pending_model = self._pending_model, None
        self.get_logger().info(
            f'model {model.name!r}: m_eq = {model.mass:g} {model.units["mass"]}, k_eq = '
            f'{model.stiffness:g} {model.units["stiffness"]}, c_eq = {model.damping:g} '
            f'{model.units["damping"]}')
        result = self.set_parameters_atomically([
            Parameter('mass', value=model.mass), Parameter('stiffness', value=model.stiffness),
            Parameter('damping', value=model.damping)])
        if not result.successful:
            self.get_logger().error(f'model coefficients rejected: {result.reason}')

    def _screened(self, message, topic):
        reason = force_rejection(message.data, self._gate.values['force_limit'])
        if reason is not None:
            self.get_logger().warning(f'dropped a message on {topic}: {reason}',
                                      throttle_duration_sec=1.0)
        return reason is None

    def _on_force(self, message):
        if self._screened(message, FORCE_TOPIC):
            with self._lock:
                self._held_force.receive(message.data, time.monotonic())

    def _on_impulse(self, message):
        if self._screened(message, IMPULSE_TOPIC):
            with self._lock:
                self._pending_impulse += message.data

    def _on_reset(self, request, response):
        values = self._gate.values
        with self._lock:
            self._integrator.reset(values['initial_position'], values['initial_velocity'])
            self._reset_pending = True
            self._pending_impulse = 0.0
            self._overflow_reported = False
        response.success = True
        response.message = (f'reset to position {values["initial_position"]!r}, velocity '
                            f'{values["initial_velocity"]!r}')
        return response

    def _on_pause(self, request, response):
        with self._lock:
            if self._paused and not request.data:
                # Resume on a fresh deadline grid: the paused time is not caught up.
                self._restart_pacing()
            self._paused = bool(request.data)
        response.success = True
        response.message = 'paused' if request.data else 'running'
        return response

    def _on_parameters(self, changed):
        if self._pending_model is not None and 'model_file' in changed:
            self._apply_model()
        values = self._gate.values
        with self._lock:
            if 'joint_name' in changed:
                self._state_serializer = StateSerializer(values['joint_name'])
            if changed.keys() & {'mass', 'stiffness', 'damping', 'rate'}:
                self._integrator.set_system(system_from(values), 1.0 / values['rate'])
                self._overflow_reported = False
            if any(name.startswith('excitation.') for name in changed):
                self._integrator.set_excitation(excitation_from(values))
            if 'rate' in changed:
                self._sim_clock.set_rate(values['rate'])
            if changed.keys() & {'rate', 'real_time_factor'}:
                self._restart_pacing()
            if values['publish_clock'] and self._clock_publisher is None:
                self._clock_publisher = self.create_publisher(Clock, CLOCK_TOPIC, 10)
            self._held_force.timeout = values['force_timeout']

    def _restart_pacing(self):
        # Called with the lock held; the stepping thread reads the factor only under it.
        self._real_time_factor = self._gate.values['real_time_factor']
        if self._real_time_factor > 0.0:
            self._pacer.restart(self._sim_clock.period / self._real_time_factor)
        self._timing_window = (time.monotonic(), self._steps_done, self._slipped_steps)
        self._lateness = []
        self._wake.set()

    def _due_steps(self):
        """Return how many steps to run now, dropping a backlog deeper than MAX_LAG."""
        if self._paused:
            return 0
        if self._real_time_factor == 0.0:
            return MAX_STEPS_PER_BATCH
        due = self._pacer.due()
        backlog_limit = max(MAX_STEPS_PER_BATCH, int(MAX_LAG / self._pacer.period))
        if due > backlog_limit:
            dropped = due - MAX_STEPS_PER_BATCH
            self._pacer.mark_done(dropped)
            self._slipped_steps += dropped
            self.get_logger().warning(
                f'cannot keep {self._sim_clock.rate_hz:g} Hz at real_time_factor '
                f'{self._real_time_factor:g}: the simulation fell '
                f'{dropped * self._pacer.period:.3f} s behind the wall clock',
                throttle_duration_sec=5.0)
            due = MAX_STEPS_PER_BATCH
        return min(due, MAX_STEPS_PER_BATCH)

    def _wait_time(self):
        if self._paused:
            return PAUSED_POLL_PERIOD
        if self._real_time_factor == 0.0:
            return 0.0
        return self._pacer.next_deadline() - time.monotonic()

    def _publish_timing(self):
        """Report on /diagnostics the step rate achieved over the last window."""
        values = self._gate.values
        now = time.monotonic()
        with self._lock:
            steps, slipped, paused = self._steps_done, self._slipped_steps, self._paused
            lateness, self._lateness = self._lateness, []
        since, steps_before, slipped_before = self._timing_window
        self._timing_window = (now, steps, slipped)
        achieved = (steps - steps_before) / (now - since) if now > since else 0.0
        target = values['rate'] * values['real_time_factor']
        status = DiagnosticStatus(name=f'{self.get_name()}: timing',
                                  hardware_id=self.get_fully_qualified_name())
        behind = target > 0.0 and not paused and (
            slipped > slipped_before or achieved < BEHIND_RATIO * target)
        if paused:
            status.message = 'paused'
        elif behind:
            status.level = DiagnosticStatus.WARN
            status.message = (f'falling behind: {achieved:.1f} steps/s of {target:g} '
                              f'({values["rate"]:g} Hz x real_time_factor '
                              f'{values["real_time_factor"]:g})')
        else:
            status.message = f'{achieved:.1f} steps/s'
        status.values = [
            KeyValue(key='rate', value=repr(float(values['rate']))),
            KeyValue(key='real_time_factor', value=repr(float(values['real_time_factor']))),
            KeyValue(key='achieved_rate', value=repr(achieved)),
            KeyValue(key='achieved_real_time_factor',
                     value=repr(achieved / values['rate'])),
            KeyValue(key='slipped_steps', value=str(slipped)),
        ]
        if lateness:
            # How late each step was published against its deadline, over the window.
            p50, p99 = np.percentile(lateness, [50, 99]) * 1e6
            status.values += [
                KeyValue(key='lateness_p50_us', value=repr(float(p50))),
                KeyValue(key='lateness_p99_us', value=repr(float(p99))),
                KeyValue(key='lateness_max_us', value=repr(max(lateness) * 1e6)),
            ]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics_publisher.publish(array)

    def _advance(self):
        """Step from t_k to t_k+1 holding f_k, then publish the state and force at t_k+1."""
        if self._reset_pending:
            # The first stamp after a reset carries the initial condition itself.
            self._reset_pending = False
        else:
            self._integrator.step(self._topic_force)
        if self._pending_impulse:
            # An impulse is a velocity jump I/m at the step boundary.
            self._integrator.apply_impulse(self._pending_impulse)
            self._pending_impulse = 0.0
        stamp_ns = self._sim_clock.advance()
        self._steps_done += 1
        self._topic_force = self._held_force.value(time.monotonic())
        self._publish(stamp_ns)

    def _run(self):
        try:
            with self._lock:
                self._restart_pacing()
                self._publish(self._sim_clock.stamp_ns())
            while not self._stop_event.is_set():
                with self._lock:
                    due = self._due_steps()
                    paced = self._real_time_factor > 0.0
                    for ahead in range(1, due + 1):
                        self._advance()
                        if paced:
                            self._lateness.append(
                                time.monotonic() - self._pacer.deadline(ahead))
                    self._pacer.mark_done(due)
                    wait = self._wait_time()
                    flat_out = self._real_time_factor == 0.0
                if due > LATE_STEPS_WARNING and not flat_out:
                    self.get_logger().warning(
                        f'caught up {due} late steps at {self._sim_clock.rate_hz:g} Hz',
                        throttle_duration_sec=5.0)
                if wait > 0.0:
                    self._wake.wait(wait)
                    self._wake.clear()
                else:
                    time.sleep(0)  # running flat out: let the executor thread have the GIL
        except Exception:  # noqa: B902 - the context may be shut down under us on Ctrl-C
            if not self._stop_event.is_set() and self.context.ok():
                raise

    def _publish(self, stamp_ns):
        seconds, nanoseconds = divmod(stamp_ns, 1_000_000_000)
        position, velocity = self._integrator.position, self._integrator.velocity
        # The total external force at this stamp: excitation plus the held topic force.
        effort = self._integrator.excitation_force() + self._topic_force
        self._state_publisher.publish(self._state_serializer.serialize(
            seconds, nanoseconds, position, velocity, effort))
        if self._clock_publisher is not None and self._gate.values['publish_clock']:
            clock = self._clock_message.clock
            clock.sec, clock.nanosec = seconds, nanoseconds
            self._clock_publisher.publish(self._clock_message)
        if not self._overflow_reported and not (math.isfinite(position)
                                                and math.isfinite(velocity)):
            self._overflow_reported = True
            self.get_logger().error(
                'the state left double precision (unstable system); change the parameters')


def main(args=None):
    """Run the sdof_oscillator node until Ctrl-C."""
    return run_nodes(lambda: [Oscillator()], args=args,
                     on_start=lambda nodes: nodes[0].start())
