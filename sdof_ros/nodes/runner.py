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

"""The run-a-node main loop shared by the executables."""

import re
import signal
import sys
import threading

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation
from rclpy.signals import get_current_signal_handlers_options
from rclpy.signals import SignalHandlerOptions
from rclpy.signals import uninstall_signal_handlers

from sdof_ros.nodes.parameter_gate import ParameterStartupError


def run_nodes(make_nodes, args=None, executor=None, on_start=None):
    """
    Create nodes, spin them until Ctrl-C or shutdown, and tear down without a traceback.

    Parameters
    ----------
    make_nodes : callable
        Returns the list of nodes to spin; called after rclpy.init.
    args : list of str, optional
        Command-line arguments for rclpy.init.
    executor : rclpy.executors.Executor, optional
        Executor to spin; the SingleThreadedExecutor by default. It is shut down on the way
        out.
    on_start : callable, optional
        Called with the nodes before spinning (to start their threads). Nodes with a stop()
        method are stopped on the way out, before they are destroyed.

    Returns
    -------
    int
        The process exit status: 0; 1 when a node failed on a thread of its own (its
        `failure` attribute says why); 2 when a parameter given at start-up breaks its rule.

    """
    if threading.current_thread() is threading.main_thread():
        # Installed before rclpy.init, so rclpy's own SIGINT handler chains to it.
        signal.signal(signal.SIGINT, _on_first_interrupt)
    nodes = []
    try:
        rclpy.init(args=args)
        # Made before the nodes, so that an early Ctrl-C rarely lands inside its constructor:
        # an executor interrupted half way complains again when it is collected.
        executor = executor or rclpy.executors.SingleThreadedExecutor()
        try:
            nodes = make_nodes()
        except rclpy_implementation.RCLError as error:
            # The middleware refused the node (security asked of a build without it, a
            # malformed enclave or name): its reason, not a traceback.
            print(f'error: {_one_line(error)}', file=sys.stderr)
            return 1
        for node in nodes:
            executor.add_node(node)
        if on_start is not None:
            on_start(nodes)
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ParameterStartupError as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    except Exception:  # noqa: B902
        # Ctrl-C shuts the context down under whatever rclpy call runs then, and a
        # KeyboardInterrupt raised while pybind11 converts a call's arguments comes out as a
        # RuntimeError: after a Ctrl-C, that error is the interruption, not a fault.
        if rclpy.ok() and not _interrupted.is_set():
            raise
    finally:
        _ignore_further_interrupts()
        # After a Ctrl-C, rclpy's own signal thread triggers the executor's SIGINT guard
        # condition whenever it gets the CPU: destroying that guard condition first
        # (executor.shutdown) would make it a use-after-free, SIGSEGV. Uninstalling rclpy's
        # handlers joins that thread, so nothing below races it.
        if get_current_signal_handlers_options() != SignalHandlerOptions.NO:
            uninstall_signal_handlers()
        if executor is not None:
            # Its guard conditions go now, not when it is collected after the context.
            executor.shutdown()
        for node in reversed(nodes):
            stop = getattr(node, 'stop', None)
            if stop is not None:
                stop()
            node.destroy_node()
        rclpy.try_shutdown()
    # A node that failed on a thread of its own (the oscillator's stepping) shut the context
    # down to stop the process; that is an error, whatever ended the spin.
    failures = [node.failure for node in nodes if getattr(node, 'failure', None)]
    return 1 if failures else 0


_interrupted = threading.Event()


def _one_line(error):
    """Return an rcl error's text on one line, without its C source locations."""
    text = re.sub(r', at \S+:\d+', '', str(error))
    return '; '.join(line.strip() for line in text.splitlines() if line.strip())


def _on_first_interrupt(signum, frame):
    _interrupted.set()
    _ignore_further_interrupts()
    sys.unraisablehook = _quiet_half_built
    raise KeyboardInterrupt


def _quiet_half_built(unraisable):
    """
    Leave unsaid the complaint of an rclpy future whose constructor a Ctrl-C interrupted.

    The KeyboardInterrupt of a Ctrl-C lands wherever the main thread is, also inside the
    __init__ of a Task the executor makes for a callback. The half-built Task is collected at
    once, and its __del__ fails for want of the attributes __init__ never set: "Exception
    ignored in: <function Future.__del__>" and a traceback, on a clean exit. Installed only
    after the interruption; anything else is reported as before.
    """
    function = unraisable.object
    if (isinstance(unraisable.exc_value, AttributeError)
            and getattr(function, '__module__', None) == 'rclpy.task'
            and getattr(function, '__qualname__', None) == 'Future.__del__'):
        return
    sys.__unraisablehook__(unraisable)


def _ignore_further_interrupts():
    """
    Let the tear-down finish even if Ctrl-C comes again.

    A terminal's Ctrl-C reaches every process of the foreground group, and `ros2 launch` then
    forwards its own SIGINT to its children: a node gets two, often within a millisecond, the
    second while the first unwinds. The process is on its way out, so Ctrl-C stays ignored
    until it exits: restoring the handler would let a late one kill the interpreter as it
    finalizes (status -2).
    """
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
