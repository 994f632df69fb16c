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
The viewer executable: the live page of an oscillator, served by Bokeh.

Node sdof_viewer follows the oscillator (its state, parameters and diagnostics) and serves
the page from a process of its own, so that drawing never takes the oscillator's CPU or GIL.
Every control is a request to the oscillator node, by its parameter services, sdof/reset,
sdof/pause and sdof/impulse: the node decides, and the page shows its answer.
"""

import argparse
from functools import partial
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter import parameter_value_to_python
from rclpy.parameter_client import AsyncParameterClient
from rclpy.parameter_event_handler import ParameterEventHandler
from rclpy.qos import qos_profile_parameter_events
from rclpy.qos import QoSProfile
from rclpy.qos import ReliabilityPolicy
from rclpy.utilities import remove_ros_args

from sdof_ros.interface.names import absolute
from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import IMPULSE_TOPIC
from sdof_ros.interface.names import MODEL_STATUS_PREFIX
from sdof_ros.interface.names import namespace_of
from sdof_ros.interface.names import OSCILLATOR_NODE
from sdof_ros.interface.names import PAUSE_SERVICE
from sdof_ros.interface.names import RESET_SERVICE
from sdof_ros.interface.names import STATE_TOPIC
from sdof_ros.interface.names import TIMING_STATUS_SUFFIX
from sdof_ros.nodes.diagnostics import REQUEST_TIMEOUT
from sdof_ros.nodes.runner import run_nodes
from sdof_ros.nodes.state_streams import StateStreams
from sdof_ros.web.live import model_summary
from sdof_ros.web.live import stored_energy
from sdof_ros.web.live import Trace
from sdof_ros.web.page import CONTROLLED
from sdof_ros.web.page import LivePage
from sdof_ros.web.server import PageServer
from std_msgs.msg import Float64
from std_srvs.srv import SetBool
from std_srvs.srv import Trigger

VIEWER_NODE = 'sdof_viewer'
DEFAULT_PORT = 8080
DEFAULT_ADDRESS = '127.0.0.1'
# Best effort matches the reliable publisher too, and a sample lost now and then is a gap in a
# plot; the queue holds a 10 kHz stream between two drains.
STATE_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)
# The state is taken in batches this often rather than one executor wake-up per message, which
# would cost a good part of a core at 1 kHz; still faster than the page's frames.
DRAIN_PERIOD = 0.02  # s
PARAMETER_POLL_PERIOD = 0.2  # s between tries to read the oscillator's parameters
# Sent as typed; the other controlled parameters are doubles, and a whole number typed on the
# page arrives as an int, which the node would refuse for its type.
_TEXT_PARAMETERS = ('excitation.type',)


class Viewer(Node):
    """
    Node sdof_viewer: the backend of the live page (see sdof_ros.web.page).

    Parameters
    ----------
    address : str
        Where the page listens (127.0.0.1: this machine only).
    port : int
        Its TCP port; 0 picks a free one.
    **kwargs
        Passed on to rclpy.node.Node.

    """

    # So that destroy_node works whatever point the constructor reached.
    _parameter_events = None
    _state_streams = None

    def __init__(self, address=DEFAULT_ADDRESS, port=DEFAULT_PORT, **kwargs):
        super().__init__(VIEWER_NODE, **kwargs)
        target = self.declare_parameter(
            'target_node', OSCILLATOR_NODE, ParameterDescriptor(
                description='The oscillator node the page shows and controls (relative names '
                            "resolve in this node's namespace)", read_only=True)).value
        self._lock = threading.Lock()
        self._parameters = {}
        self._announced = {}   # values of the event being handled, not yet in _parameters
        self._parameter_events = ParameterEventHandler(
            self, qos_profile=qos_profile_parameter_events)
        handles = [self._parameter_events.add_parameter_callback(
            name, target, self._on_target_parameter) for name in CONTROLLED]
        # The handler calls the parameter callbacks of an event first and then the event
        # callbacks: the page sees an atomic change of several parameters whole.
        self._parameter_events.add_parameter_event_callback(self._on_event_handled)
        # The handler resolves a relative name in this node's namespace, as the parameter
        # client and every ROS name do.
        self.target = handles[0].node_name
        namespace = namespace_of(self.target)
        self._summary = {}
        self._timing = None
        self.trace = Trace()
        self._state_streams = StateStreams(self, STATE_QOS)
        self._state = self._state_streams.subscribe(absolute(STATE_TOPIC, namespace))
        self.create_timer(DRAIN_PERIOD, self._drain)
        self.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_diagnostics, 10)
        self._impulse = self.create_publisher(Float64, absolute(IMPULSE_TOPIC, namespace), 10)
        self._reset = self.create_client(Trigger, absolute(RESET_SERVICE, namespace))
        self._pause = self.create_client(SetBool, absolute(PAUSE_SERVICE, namespace))
        self._client = AsyncParameterClient(self, self.target)
        self._request_sent_at = None   # monotonic s of the read awaiting its answer
        self._poll = self.create_timer(PARAMETER_POLL_PERIOD, self._read_parameters)
        self.server = PageServer(partial(LivePage, backend=self), address, port)

    def start(self):
        """
        Start serving the page; print its address.

        Raises
        ------
        OSError
            If the port cannot be had.

        """
        url = self.server.start()
        print(f'live page of {self.target}: {url}', flush=True)
        self.get_logger().info(f'serving the live page on {url}')

    def stop(self):
        """Stop serving the page (its sessions end)."""
        self.server.stop()

    def destroy_node(self):
        """Destroy the parameter event handler's subscription, the state helper node, then this."""
        if self._parameter_events is not None:
            self._parameter_events.destroy()
            self._parameter_events = None
        if self._state_streams is not None:
            self._state_streams.destroy()
        super().destroy_node()

    # What the page reads, from the server's thread.
    def view(self):
        """
        Return what is known of the oscillator now.

        Returns
        -------
        dict
            'target' (its name), 'parameters' ({name: value} of CONTROLLED, as last read or
            announced), 'summary' (sdof_ros.web.live.model_summary of its diagnostics) and
            'timing' (the message of its timing status, or None).

        """
        with self._lock:
            return {'target': self.target, 'parameters': dict(self._parameters),
                    'summary': dict(self._summary), 'timing': self._timing}

    def set_parameters(self, changes, done):
        """
        Ask the oscillator to set parameters; done(accepted, text) tells its answer.

        Parameters
        ----------
        changes : dict
            {name: value}; numbers are sent as doubles except for text parameters.
        done : callable
            Called once with (bool, str): whether each was accepted, and the node's reasons.

        """
        if not self._client.services_are_ready():
            done(False, f'{self.target} does not answer (is it running?)')
            return
        parameters = [Parameter(name, value=value if name in _TEXT_PARAMETERS
                                else float(value)) for name, value in changes.items()]
        future = self._client.set_parameters(parameters)
        future.add_done_callback(partial(self._on_set, list(changes), done))

    def _on_set(self, names, done, future):
        response = future.result()
        if response is None:
            done(False, f'{self.target} gave no answer')
            return
        reasons = [f'{name}: {result.reason}' for name, result in zip(names, response.results)
                   if not result.successful]
        done(not reasons, '; '.join(reasons) or f'set on {self.target}')

    def reset(self, done):
        """
        Call the oscillator's sdof/reset; done(accepted, text) tells its answer.

        Parameters
        ----------
        done : callable
            Called once with (success, message) of the std_srvs/Trigger response.

        """
        self._call(self._reset, Trigger.Request(), done)

    def pause(self, paused, done):
        """
        Call the oscillator's sdof/pause; done(accepted, text) tells its answer.

        Parameters
        ----------
        paused : bool
            True to pause, False to resume.
        done : callable
            Called once with (success, message) of the std_srvs/SetBool response.

        """
        self._call(self._pause, SetBool.Request(data=bool(paused)), done)

    def kick(self, impulse, done):
        """
        Give the oscillator an impulse on sdof/impulse (a velocity jump I/m at its next step).

        Parameters
        ----------
        impulse : float
            I, in N s.
        done : callable
            Called once with (True, what was published): a topic has no answer; the node
            drops an impulse above its force_limit, with a warning in its log.

        """
        self._impulse.publish(Float64(data=float(impulse)))
        done(True, f'{float(impulse)!r} N s on {self._impulse.topic_name}')

    def _call(self, client, request, done):
        if not client.service_is_ready():
            done(False, f'{client.srv_name} does not answer (is {self.target} running?)')
            return
        future = client.call_async(request)

        def answered(future):
            response = future.result()
            if response is None:
                done(False, f'{client.srv_name} gave no answer')
            else:
                done(bool(response.success), response.message)

        future.add_done_callback(answered)

    # The node's side, on the executor's thread.
    def _read_parameters(self):
        # A request sent as the service is being discovered may never be answered: another
        # goes after REQUEST_TIMEOUT, as the diagnostics node does.
        now = time.monotonic()
        if self._request_sent_at is not None and now - self._request_sent_at < REQUEST_TIMEOUT:
            return
        if not self._client.services_are_ready():
            return
        self._request_sent_at = now
        names = list(CONTROLLED)
        future = self._client.get_parameters(names)
        future.add_done_callback(partial(self._on_parameters_read, names))

    def _on_parameters_read(self, names, future):
        self._request_sent_at = None
        response = future.result()
        if response is None or len(response.values) != len(names):
            return
        with self._lock:
            for name, message in zip(names, response.values):
                # An event seen while the request was out is newer.
                self._parameters.setdefault(name, parameter_value_to_python(message))
        self._poll.cancel()

    def _on_target_parameter(self, parameter):
        self._announced[parameter.name] = parameter_value_to_python(parameter.value)

    def _on_event_handled(self, event):
        if not self._announced:
            return
        with self._lock:
            self._parameters.update(self._announced)
        self._announced.clear()

    def _on_diagnostics(self, message):
        for status in message.status:
            if status.name == MODEL_STATUS_PREFIX + self.target:
                summary = model_summary((pair.key, pair.value) for pair in status.values)
                with self._lock:
                    self._summary = summary
            elif status.hardware_id == self.target and status.name.endswith(
                    TIMING_STATUS_SUFFIX):
                with self._lock:
                    self._timing = status.message

    def _drain(self):
        """Add every state sample that arrived to the trace, with its stored energy."""
        with self._lock:
            mass = self._parameters.get('mass')
            stiffness = self._parameters.get('stiffness')
        known = isinstance(mass, float) and isinstance(stiffness, float)
        for stamp, position, velocity, effort in StateStreams.samples(self._state):
            energy = (stored_energy(mass, stiffness, position, velocity) if known
                      else float('nan'))
            self.trace.append(stamp, position, velocity, effort, float(energy))


def main(args=None):
    """
    Serve the live page until Ctrl-C.

    Parameters
    ----------
    args : list of str, optional
        Command-line arguments, the program name first; sys.argv by default.

    Returns
    -------
    int
        The process exit status: 0, or 2 when the page cannot be served.

    """
    args = sys.argv if args is None else args
    parser = argparse.ArgumentParser(
        description='Serve the live page of an oscillator (plots and controls) with Bokeh.')
    parser.add_argument('--port', type=int, default=DEFAULT_PORT,
                        help=f'TCP port of the page (default {DEFAULT_PORT}; 0: a free one)')
    parser.add_argument('--address', default=DEFAULT_ADDRESS,
                        help=f'address to listen on (default {DEFAULT_ADDRESS}: this machine '
                             'only; 0.0.0.0 offers the page to the network)')
    options = parser.parse_args(remove_ros_args(args)[1:])
    try:
        return run_nodes(lambda: [Viewer(options.address, options.port)], args=args,
                         on_start=lambda nodes: nodes[0].start())
    except OSError as error:
        print(f'error: cannot serve the page on {options.address}:{options.port}: {error}',
              file=sys.stderr)
        return 2
