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
The physics of the equivalent SDOF model, in numpy and scipy (no rclpy).

An :class:`SdofSystem` (m q'' + c q' + k q = f) comes from coefficients or from a model file
reduced by energy matching (:func:`load_model`); :class:`ExactIntegrator` steps it exactly
under an :class:`Excitation` (a tabulated force comes from :func:`load_force_table` as a
:class:`ForceTable`); :func:`characterize` gives its regime, stability and modal
quantities; :func:`exact_response` runs it offline.

The names below are the public API; each module's ``__all__`` lists the rest of what it
offers, such as the regime and stability names of :mod:`sdof_ros.physics.characteristics`.

Examples
--------
>>> from sdof_ros.physics import characterize, SdofSystem
>>> characterize(SdofSystem(mass=1.0, stiffness=100.0, damping=1.0)).regime
'underdamped'

"""

from sdof_ros.physics.characteristics import Characteristics
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.equivalent import Contribution
from sdof_ros.physics.equivalent import EquivalentModel
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError
from sdof_ros.physics.equivalent import reduce_model
from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.excitation import EXCITATION_TYPES
from sdof_ros.physics.excitation import WAVEFORMS
from sdof_ros.physics.force_table import ForceTable
from sdof_ros.physics.force_table import ForceTableError
from sdof_ros.physics.force_table import load_force_table
from sdof_ros.physics.integrator import discretize
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.offline import RESPONSE_COLUMNS
from sdof_ros.physics.system import SdofSystem

__all__ = [
    'Characteristics', 'characterize', 'Contribution', 'discretize', 'EquivalentModel',
    'exact_response', 'ExactIntegrator', 'Excitation', 'EXCITATION_TYPES', 'ForceTable',
    'ForceTableError', 'load_force_table', 'load_model', 'ModelError', 'reduce_model',
    'RESPONSE_COLUMNS', 'SdofSystem', 'WAVEFORMS',
]
