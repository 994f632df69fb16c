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
The live page, without rclpy: what it shows, its Bokeh document and its server.

- :mod:`sdof_ros.web.live`: the thinned trace of the motion, the serialized JointState
  reader, the stored energy, the poles, the regime colours and the diagnostics summary.
- :mod:`sdof_ros.web.page`: one browser session's plots and controls (Bokeh).
- :mod:`sdof_ros.web.server`: the Bokeh server on a thread of its own.

The viewer node (sdof_ros.nodes.viewer) connects them to a running oscillator.
"""
