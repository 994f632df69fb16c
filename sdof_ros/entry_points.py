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
Console entry points that keep Ctrl-C clean from the very first instant.

The node modules import rclpy, numpy and scipy, which takes a noticeable fraction of a second;
a Ctrl-C in that time would print a KeyboardInterrupt traceback from inside some import. These
functions import the node module only once they can catch it. The nodes end a Ctrl-C with
status 0 themselves; a tool interrupted mid-work (analyze on a long bag) ends with 130, as a
shell does.
"""

import importlib
import os
import signal

# Before numpy loads OpenBLAS: its threads only cost here. The products are small (a few
# states), and on a loaded machine with few cores waking a second BLAS thread made scipy's
# expm of a 6 x 6 matrix 10 ms instead of 0.02 ms (docs/benchmarks.md): every parameter change
# of a node, and simulate's blocks, pay for those. A setting of the user's own is kept.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')


def _run(module_name):
    interrupted = []

    def on_interrupt(signum, frame):
        interrupted.append(signum)
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, on_interrupt)
    try:
        module = importlib.import_module(module_name)
    except (KeyboardInterrupt, ImportError):
        # rclpy's C extension reports a Ctrl-C during its initialisation as an ImportError.
        if not interrupted:
            raise
        # A second Ctrl-C (ros2 launch forwards one) must not kill the exit itself.
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        return 0
    signal.signal(signal.SIGINT, previous)
    try:
        return module.main()
    except KeyboardInterrupt:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        return 130


def oscillator():
    """Run sdof_oscillator."""
    return _run('sdof_ros.nodes.oscillator')


def diagnostics():
    """Run sdof_diagnostics."""
    return _run('sdof_ros.nodes.diagnostics')


def bringup():
    """Run oscillator and diagnostics in one process."""
    return _run('sdof_ros.nodes.bringup')


def oscillator_group():
    """Run several sdof_oscillator nodes in one process."""
    return _run('sdof_ros.nodes.oscillator_group')


def viewer():
    """Serve the live page of an oscillator."""
    return _run('sdof_ros.nodes.viewer')


def describe():
    """Reduce a model file and explain the reduction."""
    return _run('sdof_ros.tools.describe')


def simulate():
    """Simulate offline and write CSV or a rosbag2."""
    return _run('sdof_ros.tools.simulate')


def analyze():
    """Identify the oscillator recorded in a bag."""
    return _run('sdof_ros.tools.analyze')
