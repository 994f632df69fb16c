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
The bringup executable: oscillator and diagnostics in one process and one executor.

It runs the main job without `ros2 launch`, and prints a one-line readout once a second.
"""

import argparse
import sys

from diagnostic_msgs.msg import DiagnosticArray
import rclpy
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

from sdof_ros.interface.names import DIAGNOSTICS_TOPIC
from sdof_ros.interface.names import READOUT_NODE
from sdof_ros.interface.names import REGIME_TOPIC
from sdof_ros.interface.names import STATE_TOPIC
from sdof_ros.nodes.diagnostics import Diagnostics
from sdof_ros.nodes.diagnostics import REGIME_QOS
from sdof_ros.nodes.oscillator import Oscillator
from sdof_ros.nodes.runner import run_nodes
from sensor_msgs.msg import JointState
from std_msgs.msg import String


def _seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


class Readout(Node):
    """
    Node sdof_readout: prints t, x, dx/dt, regime and damping ratio once a second.

    t counts from the first state message; regime and damping ratio stay '?' until
    sdof/regime and /diagnostics have told them. Nothing is printed before the first state.

    Parameters
    ----------
    out : file-like, optional
        Where the lines go; standard output by default.
    **kwargs
        Passed on to rclpy.node.Node.

    """

    def __init__(self, out=sys.stdout, **kwargs):
        super().__init__(READOUT_NODE, **kwargs)
        self._out = out
        self._state = None
        self._first_stamp = None
        self._regime = '?'
        self._damping_ratio = '?'
        self.create_subscription(JointState, STATE_TOPIC, self._on_state, 10)
        self.create_subscription(String, REGIME_TOPIC, self._on_regime, REGIME_QOS)
        self.create_subscription(DiagnosticArray, DIAGNOSTICS_TOPIC, self._on_diagnostics, 10)
        self.create_timer(1.0, self._print)

    def _on_state(self, message):
        self._state = message
        if self._first_stamp is None:
            self._first_stamp = _seconds(message.header.stamp)

    def _on_regime(self, message):
        self._regime = message.data

    def _on_diagnostics(self, message):
        for status in message.status:
            for pair in status.values:
                if pair.key == 'damping_ratio':
                    self._damping_ratio = pair.value

    def _print(self):
        state = self._state
        if state is None:
            return
        elapsed = _seconds(state.header.stamp) - self._first_stamp
        self._out.write(
            f't={elapsed:.3f} s  x={state.position[0]:+.6f}  dx/dt={state.velocity[0]:+.6f}  '
            f'regime={self._regime}  zeta={self._damping_ratio}\n')
        self._out.flush()


def main(args=None):
    """
    Run oscillator, diagnostics and readout until Ctrl-C (or --duration seconds).

    Parameters
    ----------
    args : list of str, optional
        Command-line arguments, the program name first; sys.argv by default.

    Returns
    -------
    int
        The process exit status.

    """
    args = sys.argv if args is None else args
    parser = argparse.ArgumentParser(
        description='Run sdof_oscillator and sdof_diagnostics in one process.')
    parser.add_argument('--duration', type=float, default=None,
                        help='stop after this many seconds (default: run until Ctrl-C)')
    options = parser.parse_args(remove_ros_args(args)[1:])

    def make_nodes():
        nodes = [Oscillator(), Diagnostics(), Readout()]
        if options.duration is not None:
            nodes[2].create_timer(options.duration, rclpy.try_shutdown)
        return nodes

    return run_nodes(make_nodes, args=args, on_start=lambda nodes: nodes[0].start())
