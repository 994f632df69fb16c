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
What the nodes expose, as plain data (no rclpy).

The parameter tables with their defaults, units and rules (one source for the nodes'
declarations, simulate's options and the README), topic and service names, where model files
are found, and the `ros2 bag record` command of the package's topics.

- :mod:`sdof_ros.interface.parameter_spec`: the ParameterSpec machinery.
- :mod:`sdof_ros.interface.parameters`: the nodes' parameter tables.
- :mod:`sdof_ros.interface.names`: every node, topic and service name.
- :mod:`sdof_ros.interface.model_files`: where a model_file value is found.
- :mod:`sdof_ros.interface.bag_record`: the topics to record and the launch actions.

Nothing is re-exported here: each module is imported on its own, so that a name pulls in
neither the physics (which the parameter tables check against) nor ament_index_python.
"""
