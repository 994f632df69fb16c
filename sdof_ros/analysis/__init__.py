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
Identification of a recorded or live motion (no rclpy).

:func:`read_recording` reads one joint and the recorded diagnostics from a rosbag2;
:func:`fit_arx` and :func:`fit_decrement` identify omega_n and zeta from samples;
:func:`measure_frequency_response` measures the steady state at each dwell of a sweep;
:func:`analyze` puts them together with the energy and the recorded model into an
:class:`AnalysisReport` of typed results, whose :meth:`AnalysisReport.as_dict` is the
analyze --json object.
"""

from sdof_ros.analysis.bag import read_recording
from sdof_ros.analysis.bag import Recording
from sdof_ros.analysis.bag import RecordingError
from sdof_ros.analysis.frf import Dwell
from sdof_ros.analysis.frf import find_dwells
from sdof_ros.analysis.frf import FrequencyResponse
from sdof_ros.analysis.frf import FrfError
from sdof_ros.analysis.frf import FrfPoint
from sdof_ros.analysis.frf import measure_frequency_response
from sdof_ros.analysis.frf import receptance
from sdof_ros.analysis.identification import fit_arx
from sdof_ros.analysis.identification import fit_decrement
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.live import Observation
from sdof_ros.analysis.live import observe
from sdof_ros.analysis.live import StateWindow
from sdof_ros.analysis.report import Analysis
from sdof_ros.analysis.report import AnalysisReport
from sdof_ros.analysis.report import analyze
from sdof_ros.analysis.report import ArxCoefficients
from sdof_ros.analysis.report import ArxMethod
from sdof_ros.analysis.report import DecrementMethod
from sdof_ros.analysis.report import EnergyReport
from sdof_ros.analysis.report import MethodEstimate
from sdof_ros.analysis.report import MethodEstimates
from sdof_ros.analysis.report import ModalPair
from sdof_ros.analysis.report import ModelComparison
from sdof_ros.analysis.report import RecordedModel

__all__ = [
    'Analysis', 'AnalysisReport', 'analyze', 'ArxCoefficients', 'ArxMethod', 'DecrementMethod',
    'Dwell', 'EnergyReport', 'find_dwells', 'fit_arx', 'fit_decrement', 'FrequencyResponse',
    'FrfError', 'FrfPoint', 'IdentificationError', 'measure_frequency_response',
    'MethodEstimate', 'MethodEstimates', 'ModalPair', 'ModelComparison', 'Observation',
    'observe', 'read_recording', 'receptance', 'Recording', 'RecordedModel', 'RecordingError',
    'StateWindow',
]
