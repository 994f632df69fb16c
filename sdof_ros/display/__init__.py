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
What a viewer shows of the oscillator, without rclpy.

- :mod:`sdof_ros.display.scene`: the shapes of the markers at one state (wall, spring, damper
  and mass, or pivot and arm; the force's arrow), coloured by the damping regime.
- :mod:`sdof_ros.display.robot`: the robot description (URDF) that robot_state_publisher
  turns sdof/state into TF with.
"""

# Nothing re-exported: the function scene would hide the module of that name.
__all__ = []
