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
The oscillator_group executable: several sdof_oscillator nodes in one process.

Each is a full node in its own namespace, with its own parameters, topics and services; one
thread steps them all (each at its own rate) and one executor serves them, so N oscillators
cost well below N processes.
"""

import argparse
import sys

from rclpy.utilities import remove_ros_args

from sdof_ros.nodes.oscillator import Oscillator
from sdof_ros.nodes.oscillator import share_stepping
from sdof_ros.nodes.runner import run_nodes


def namespaces_from(options):
    """
    Return the namespaces to run oscillators in, as the options give them.

    Parameters
    ----------
    options : argparse.Namespace
        With `namespaces` (a list, possibly empty) and `count` (int or None).

    Returns
    -------
    list of str
        Absolute namespaces, such as ``['/left', '/right']`` or ``['/oscillator_1', ...]``.

    """
    names = list(options.namespaces) or [
        f'oscillator_{index}' for index in range(1, (options.count or 0) + 1)]
    return ['/' + name.strip('/') for name in names]


def main(args=None):
    """
    Run oscillators in the namespaces given until Ctrl-C.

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
        description='Run several sdof_oscillator nodes in one process, stepped by one thread. '
                    'Parameters per oscillator: a --params-file with a section per node '
                    '(/left/sdof_oscillator: ...); -p applies to all.')
    parser.add_argument('--namespaces', nargs='+', default=[], metavar='NS',
                        help='one oscillator in each namespace, e.g. left right')
    parser.add_argument('--count', type=int, default=None,
                        help='or this many, in /oscillator_1 ... /oscillator_N')
    options = parser.parse_args(remove_ros_args(args)[1:])
    namespaces = namespaces_from(options)
    if not namespaces:
        parser.error('give --namespaces or --count')
    if len(set(namespaces)) != len(namespaces):
        parser.error(f'a namespace is given twice: {" ".join(namespaces)}')

    def make_nodes():
        oscillators = [Oscillator(namespace=namespace) for namespace in namespaces]
        share_stepping(oscillators)
        return oscillators

    return run_nodes(make_nodes, args=args, on_start=lambda nodes: nodes[0].start())
