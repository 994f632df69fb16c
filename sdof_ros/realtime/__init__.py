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
Real-time stepping without rclpy.

- :mod:`sdof_ros.realtime.clock`: the simulation clock (uniform stamps).
- :mod:`sdof_ros.realtime.stepper`: the paced stepping loop: drift-free deadlines, the backlog
  policy and the timing statistics (TimingReport).
- :mod:`sdof_ros.realtime.stepping_thread`: the thread that steps one or several such loops
  (several oscillators of one process share one).
- :mod:`sdof_ros.realtime.force_hold`: message screening, the held external force and the
  pending impulses.

Every piece takes its clock as an argument, so falling behind is a deterministic unit test.
"""
