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
Virtual single-degree-of-freedom oscillator for ROS 2.

The subpackages are the layers; data flows one way, parameters -> model -> integrator ->
messages. Only :mod:`sdof_ros.nodes` imports rclpy.

- :mod:`sdof_ros.physics`: the equivalent model, the exact integrator, regime and stability
  (numpy, scipy).
- :mod:`sdof_ros.analysis`: identification from a sampled motion, bag reading, the analysis
  report and its plot (numpy, scipy, rosbags, matplotlib).
- :mod:`sdof_ros.interface`: what the nodes expose, as plain data: the parameter tables and
  their rules, topic and service names, model-file lookup, the `ros2 bag record` command.
- :mod:`sdof_ros.realtime`: the stepping loop (simulation clock, pacing, backlog policy,
  timing statistics) and the held external force, driven by an injectable clock.
- :mod:`sdof_ros.nodes`: the rclpy shell: the oscillator and diagnostics nodes, bringup, the
  parameter gate and the serialized state message.
- :mod:`sdof_ros.tools`: the command lines describe, simulate and analyze.

The public API of the physics and the analysis is what :mod:`sdof_ros.physics` and
:mod:`sdof_ros.analysis` re-export (the README's "Using it from code" shows it); every module
of the two lists its public names in ``__all__``.
"""
