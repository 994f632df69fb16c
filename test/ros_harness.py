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

"""Real processes and a real test node, talking over DDS; no rclpy mocks."""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

from ament_index_python.packages import get_package_prefix
from ament_index_python.packages import PackageNotFoundError
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

PACKAGE = 'sdof_ros'


def executable_path(name):
    """
    Return where an executable of the package is installed.

    A colcon workspace puts it in <prefix>/lib/sdof_ros, where `ros2 run` looks; a pip install
    beside the interpreter.
    """
    try:
        candidate = Path(get_package_prefix(PACKAGE)) / 'lib' / PACKAGE / name
        if candidate.exists():
            return candidate
    except PackageNotFoundError:
        pass
    return Path(sys.executable).parent / name


def stamp_ns(message):
    """Return a stamped message's header stamp in integer ns (floats lose ns at 1e9 s)."""
    return message.header.stamp.sec * 1_000_000_000 + message.header.stamp.nanosec


class Recorder:
    """Messages received on a topic by a probe, each with its monotonic arrival time."""

    def __init__(self, probe, message_type=None, topic='/sdof/state', qos=100):
        if message_type is None:
            from sensor_msgs.msg import JointState as message_type
        self.messages = []
        self.arrivals = []
        probe.node.create_subscription(message_type, topic, self._on_message, qos)

    def _on_message(self, message):
        self.messages.append(message)
        self.arrivals.append(time.monotonic())


class BagRecorder:
    """
    Topics of the live graph written to a rosbag2 through rosbags' Writer.

    What `ros2 bag record` does: subscribe with the publishers' QoS, take each message still
    serialized (raw=True, no Python message built), and write it with its receive time.
    """

    def __init__(self, probe, path, topics, storage='mcap'):
        from rosbags.rosbag2 import StoragePlugin
        from rosbags.rosbag2 import Writer
        from rosbags.typesys import get_typestore
        from rosbags.typesys import Stores
        typestore = get_typestore(Stores.ROS2_JAZZY)
        plugin = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}[storage]
        self.counts = dict.fromkeys(topics, 0)
        self._writer = Writer(path, version=8, storage_plugin=plugin)
        self._writer.open()
        for topic, (message_type, qos) in topics.items():
            package = message_type.__module__.split('.')[0]
            connection = self._writer.add_connection(
                topic, f'{package}/msg/{message_type.__name__}', typestore=typestore)
            probe.node.create_subscription(
                message_type, topic,
                lambda data, c=connection, t=topic: self._write(c, t, data), qos, raw=True)

    def _write(self, connection, topic, data):
        if self._writer is not None:
            self._writer.write(connection, time.time_ns(), data)
            self.counts[topic] += 1

    def close(self):
        """Finish the bag (metadata.yaml); later messages are not written."""
        writer, self._writer = self._writer, None
        if writer is not None:
            writer.close()


class NodeProcess:
    """One package executable running in its own process, its output kept in files."""

    def __init__(self, executable, arguments, ros_arguments, directory):
        self.name = executable
        stem = f'{executable}-{time.monotonic_ns()}'
        self._stdout_path = Path(directory) / f'{stem}.out'
        self._stderr_path = Path(directory) / f'{stem}.err'
        command = [str(executable_path(executable)), *arguments]
        if ros_arguments:
            command += ['--ros-args', *ros_arguments]
        with open(self._stdout_path, 'wb') as out, open(self._stderr_path, 'wb') as err:
            self.process = subprocess.Popen(command, stdout=out, stderr=err, env=os.environ)

    @property
    def stdout(self):
        """Everything the process printed on standard output so far."""
        return self._stdout_path.read_text(errors='replace')

    @property
    def stderr(self):
        """Everything the process printed on standard error so far."""
        return self._stderr_path.read_text(errors='replace')

    def wait(self, timeout=20.0):
        """Wait for the process to end by itself; return its exit status."""
        return self.process.wait(timeout=timeout)

    def interrupt(self, timeout=20.0):
        """Send Ctrl-C (SIGINT) and return the exit status."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
        return self.process.wait(timeout=timeout)

    def stop(self):
        """End the process if it still runs: Ctrl-C first, then kill."""
        if self.process.poll() is None:
            try:
                self.interrupt(timeout=10.0)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


def values_of(status):
    """Return a DiagnosticStatus's key-values as a dict."""
    return {kv.key: kv.value for kv in status.values}


class Statuses:
    """The sdof model statuses of /diagnostics, newest last, looked up by target."""

    def __init__(self, probe):
        from diagnostic_msgs.msg import DiagnosticArray
        self.arrays = []
        probe.node.create_subscription(DiagnosticArray, '/diagnostics', self.arrays.append, 10)

    def latest(self, hardware_id):
        """Return the newest status of a target (its fully qualified name), or None."""
        for array in reversed(self.arrays):
            for status in array.status:
                if status.name == f'sdof: {hardware_id}':
                    return status
        return None

    def known(self, hardware_id):
        """Return whether the newest status of a target is not STALE."""
        from diagnostic_msgs.msg import DiagnosticStatus
        status = self.latest(hardware_id)
        return status is not None and status.level != DiagnosticStatus.STALE

    def values(self, hardware_id):
        """Return the key-values of a target's newest status ({} before the first)."""
        status = self.latest(hardware_id)
        return {} if status is None else values_of(status)

    def observed(self, hardware_id, regime=None):
        """Return whether the newest status shows an identified motion (of that regime)."""
        seen = self.values(hardware_id).get('observed_regime')
        return seen not in (None, 'insufficient_motion') and regime in (None, seen)


class Probe:
    """A test-side node in its own context, spun on demand by the test itself."""

    def __init__(self, name='sdof_test_probe'):
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout):
        """Spin until predicate() is true; return whether it became true in time."""
        deadline = time.monotonic() + timeout
        while not predicate():
            remaining = deadline - time.monotonic()
            if remaining <= 0.0:
                return False
            self.executor.spin_once(timeout_sec=min(0.02, remaining))
        return True

    def spin_for(self, duration):
        """Spin for a measuring window of duration seconds (callbacks keep arriving)."""
        end = time.monotonic() + duration
        self.spin_until(lambda: time.monotonic() >= end, duration + 1.0)

    def call(self, service_type, name, request, timeout=10.0):
        """Call a service once it is discovered; return the response."""
        client = self.node.create_client(service_type, name)
        try:
            assert self.spin_until(client.service_is_ready, timeout), f'no service {name}'
            future = client.call_async(request)
            assert self.spin_until(future.done, timeout), f'{name} did not answer'
            return future.result()
        finally:
            self.node.destroy_client(client)

    def set_parameters(self, node_name, parameters, atomically=False):
        """Set {name: value} on a remote node; return the SetParametersResult list."""
        from rcl_interfaces.srv import SetParameters
        from rcl_interfaces.srv import SetParametersAtomically
        messages = [Parameter(name, value=value).to_parameter_msg()
                    for name, value in parameters.items()]
        if atomically:
            response = self.call(SetParametersAtomically,
                                 f'{node_name}/set_parameters_atomically',
                                 SetParametersAtomically.Request(parameters=messages))
            return [response.result]
        response = self.call(SetParameters, f'{node_name}/set_parameters',
                             SetParameters.Request(parameters=messages))
        return list(response.results)

    def get_parameters(self, node_name, names):
        """Return {name: ParameterValue message} from a remote node."""
        from rcl_interfaces.srv import GetParameters
        response = self.call(GetParameters, f'{node_name}/get_parameters',
                             GetParameters.Request(names=list(names)))
        return dict(zip(names, response.values))

    def close(self):
        """Destroy the node and shut the context down."""
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
