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

"""Test set-up shared by every test module: one DDS domain per run, kept on this machine."""

import os
import random
import sys

import pytest


# pytest-xdist's workers (make test runs two): each takes a domain after the run's own.
_MAX_WORKERS = 4


def pytest_configure(config):
    # Each run gets its own domain (1-101: higher ids put DDS ports in the ephemeral range),
    # so two runs on one machine never see each other's nodes, nor two workers of one run.
    # Chosen once by the run, which its workers inherit; set before any rclpy.init.
    worker = getattr(config, 'workerinput', {}).get('workerid')   # 'gw0', 'gw1'...
    if worker is None:
        os.environ['SDOF_TEST_DOMAIN_BASE'] = os.environ.get(
            'SDOF_TEST_DOMAIN_ID', str(random.SystemRandom().randint(1, 101 - _MAX_WORKERS)))
        os.environ['ROS_DOMAIN_ID'] = os.environ['SDOF_TEST_DOMAIN_BASE']
    else:
        index = int(worker.removeprefix('gw')) % _MAX_WORKERS
        os.environ['ROS_DOMAIN_ID'] = str(
            (int(os.environ['SDOF_TEST_DOMAIN_BASE']) + index) % 101 + 1)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.pop('ROS_STATIC_PEERS', None)
    # The PyPI wheels set no AMENT_PREFIX_PATH; the ament index of this environment is here.
    prefixes = os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep)
    if sys.prefix not in prefixes:
        os.environ['AMENT_PREFIX_PATH'] = os.pathsep.join([p for p in prefixes if p]
                                                          + [sys.prefix])
    # A node that crashes prints every thread's Python stack, which the failing test shows.
    os.environ['PYTHONFAULTHANDLER'] = '1'
    # Subprocess nodes print their logs at once, so a failing test shows them.
    os.environ['PYTHONUNBUFFERED'] = '1'
    os.environ['RCUTILS_LOGGING_BUFFERED_STREAM'] = '0'


def pytest_report_header(config):
    return f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']} (discovery on localhost)"


@pytest.fixture
def probe():
    from ros_harness import Probe
    node = Probe()
    try:
        yield node
    finally:
        node.close()


@pytest.fixture
def launch(tmp_path):
    """Start package executables as real processes; stop what is still running at the end."""
    from ros_harness import NodeProcess
    started = []

    def start(executable, *arguments, ros_arguments=()):
        process = NodeProcess(executable, arguments, ros_arguments, tmp_path)
        started.append(process)
        return process

    yield start
    for process in started:
        process.stop()
