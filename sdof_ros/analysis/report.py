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
The analysis of a recorded motion: identification, energy, and the model it is compared with.

Plain numpy on a Recording. :func:`analyze` returns an :class:`Analysis`: the samples the plot
draws and an :class:`AnalysisReport`, the typed results the analyze executable prints as a
table and, through :meth:`AnalysisReport.as_dict`, as its --json object.
"""

from dataclasses import dataclass
from dataclasses import fields
from dataclasses import replace
import math
from typing import Optional, Tuple

import numpy as np

from sdof_ros.analysis.frf import FrequencyResponse
from sdof_ros.analysis.frf import FrfError
from sdof_ros.analysis.frf import FrfPoint
from sdof_ros.analysis.frf import measure_frequency_response
from sdof_ros.analysis.identification import ArxFit
from sdof_ros.analysis.identification import consecutive
from sdof_ros.analysis.identification import DecrementFit
from sdof_ros.analysis.identification import DEFAULT_DAMPING_TOLERANCE
from sdof_ros.analysis.identification import energy_decay
from sdof_ros.analysis.identification import fit_arx
from sdof_ros.analysis.identification import fit_decrement
from sdof_ros.analysis.identification import free_segment
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.identification import sample_time
from sdof_ros.analysis.json_record import json_text
from sdof_ros.analysis.json_record import JsonRecord
from sdof_ros.interface.names import MODEL_STATUS_PREFIX
from sdof_ros.physics.characteristics import Characteristics

__all__ = [
    'Analysis', 'AnalysisReport', 'analyze', 'ArxCoefficients', 'ArxMethod', 'compare',
    'DecrementMethod', 'DEFAULT_MISMATCH_TOLERANCE', 'EnergyReport', 'identified_coefficients',
    'MethodEstimate', 'MethodEstimates', 'ModalPair', 'model_status', 'ModelComparison',
    'RecordedModel',
]

# Relative difference between data and model above which analyze flags a mismatch.
DEFAULT_MISMATCH_TOLERANCE = 0.01
# Below this |zeta| the damping ratios are compared absolutely (tolerance x this floor).
_ZETA_FLOOR = 0.01


@dataclass(frozen=True)
class ModalPair(JsonRecord):
    """
    A natural frequency and a damping ratio side by side: a spread, or a difference.

    Parameters
    ----------
    natural_frequency : float or None
        In rad/s; None where it cannot be had.
    damping_ratio : float or None
        Dimensionless; None where it cannot be had.

    """

    natural_frequency: Optional[float]
    damping_ratio: Optional[float]


@dataclass(frozen=True)
class MethodEstimate:
    """
    The modal quantities one identification method estimated.

    Parameters
    ----------
    natural_frequency, damped_frequency : float or None
        In rad/s; None where the estimate has none.
    damping_ratio, log_decrement : float or None
        Dimensionless; None where the estimate has none.
    spread : ModalPair
        One standard deviation of the natural frequency and the damping ratio.

    """

    natural_frequency: Optional[float]
    damping_ratio: Optional[float]
    damped_frequency: Optional[float]
    log_decrement: Optional[float]
    spread: ModalPair

    @classmethod
    def from_estimate(cls, estimate, **details):
        """
        Return the method's results from an identification Estimate.

        Parameters
        ----------
        estimate : Estimate
            What fit_arx or fit_decrement estimated.
        **details
            The fields a subclass adds to the estimate.

        Returns
        -------
        MethodEstimate
            Of the class it is called on.

        """
        return cls(natural_frequency=estimate.natural_frequency,
                   damping_ratio=estimate.damping_ratio,
                   damped_frequency=estimate.damped_frequency,
                   log_decrement=estimate.log_decrement,
                   spread=ModalPair(estimate.natural_frequency_spread,
                                    estimate.damping_ratio_spread),
                   **details)

    def as_dict(self):
        """
        Return the JSON object.

        Returns
        -------
        dict
            The four quantities, then spread as an object.

        """
        return {'natural_frequency': self.natural_frequency,
                'damping_ratio': self.damping_ratio,
                'damped_frequency': self.damped_frequency,
                'log_decrement': self.log_decrement,
                'spread': self.spread.as_dict()}


@dataclass(frozen=True)
class ArxCoefficients(JsonRecord):
    """
    The fitted x[k+1] = a1 x[k] + a2 x[k-1] + b1 f[k] + b2 f[k-1].

    Parameters
    ----------
    a1, a2 : float
        The autoregressive coefficients, dimensionless.
    b1, b2 : float
        The force coefficients, in position per unit force; 0 for a free record.

    """

    a1: float
    a2: float
    b1: float
    b2: float


@dataclass(frozen=True)
class ArxMethod(MethodEstimate):
    """
    The least-squares second-order fit: its estimate and the discrete model behind it.

    Parameters
    ----------
    natural_frequency, damping_ratio, damped_frequency, log_decrement, spread
        As for :class:`MethodEstimate`.
    coefficients : ArxCoefficients
        The fitted discrete model.
    z_poles : tuple of complex
        The roots of z^2 - a1 z - a2, dimensionless.
    rows : int
        The regression rows (runs of three consecutive samples) fitted.
    rms_residual : float
        The root-mean-square one-step prediction error, in position units.

    """

    coefficients: ArxCoefficients
    z_poles: Tuple[complex, complex]
    rows: int
    rms_residual: float

    def as_dict(self):
        """
        Return the JSON object.

        Returns
        -------
        dict
            The estimate as :meth:`MethodEstimate.as_dict`, then coefficients, z_poles (each
            [real, imag]), rows and rms_residual.

        """
        return dict(super().as_dict(), coefficients=self.coefficients.as_dict(),
                    z_poles=[[z.real, z.imag] for z in self.z_poles], rows=self.rows,
                    rms_residual=self.rms_residual)


@dataclass(frozen=True)
class DecrementMethod(MethodEstimate):
    """
    The logarithmic decrement over the extrema of the free motion.

    Parameters
    ----------
    natural_frequency, damping_ratio, damped_frequency, log_decrement, spread
        As for :class:`MethodEstimate`.
    peaks : int
        The extrema the decrement was fitted to.

    """

    peaks: int

    def as_dict(self):
        """
        Return the JSON object.

        Returns
        -------
        dict
            The estimate as :meth:`MethodEstimate.as_dict`, then peaks.

        """
        return dict(super().as_dict(), peaks=self.peaks)


@dataclass(frozen=True)
class MethodEstimates:
    """
    What each identification method found.

    Parameters
    ----------
    arx : ArxMethod
        The least-squares fit, which always succeeds when there is an analysis at all.
    log_decrement : DecrementMethod or None
        The logarithmic decrement; None when the free motion has too few extrema.
    log_decrement_error : str or None
        Why there is no logarithmic decrement; None when there is one.

    """

    arx: ArxMethod
    log_decrement: Optional[DecrementMethod]
    log_decrement_error: Optional[str]

    def as_dict(self):
        """
        Return the JSON object.

        Returns
        -------
        dict
            arx, and log_decrement: the estimate, or {'error': reason} without one.

        """
        return {'arx': self.arx.as_dict(),
                'log_decrement': (self.log_decrement.as_dict() if self.log_decrement
                                  else {'error': self.log_decrement_error})}


@dataclass(frozen=True)
class EnergyReport(JsonRecord):
    """
    The stored energy 1/2 m v^2 + 1/2 k y^2, y measured from the static deflection.

    Parameters
    ----------
    unit : str
        'J' with a recorded or identified m and k, 'J/kg' per unit mass without them.
    initial, final : float
        The energy at the first and the last sample, in unit.
    decay_rate : float or None
        The fitted rate of ln E over the free motion, in 1/s (about 2 zeta omega_n); None
        with fewer than two samples that store energy.
    loss_per_cycle : float or None
        The fraction of the energy lost per damped period; None without a damped period.
    free_from : float
        The time from which the force is constant and the motion free, in s.
    fitted_at_free_from : float or None
        The fitted energy at free_from, in unit; None without a fit.

    """

    unit: str
    initial: float
    final: float
    decay_rate: Optional[float]
    loss_per_cycle: Optional[float]
    free_from: float
    fitted_at_free_from: Optional[float]


@dataclass(frozen=True)
class RecordedModel(JsonRecord):
    """
    The model a recorded /diagnostics status described, parsed from its key-values.

    Parameters
    ----------
    mass, stiffness, damping : float or None
        The coefficients, None where the status says undefined or lacks them.
    natural_frequency, damped_frequency : float or None
        In rad/s.
    damping_ratio, log_decrement : float or None
        Dimensionless.
    regime, stability : str or None
        As the status spelt them.

    """

    mass: Optional[float]
    stiffness: Optional[float]
    damping: Optional[float]
    natural_frequency: Optional[float]
    damping_ratio: Optional[float]
    damped_frequency: Optional[float]
    log_decrement: Optional[float]
    regime: Optional[str]
    stability: Optional[str]

    @classmethod
    def from_status(cls, status):
        """
        Return the model a diagnostics status describes.

        Parameters
        ----------
        status : Status
            A recorded sdof status with its key-values.

        Returns
        -------
        RecordedModel

        """
        words = ('regime', 'stability')
        return cls(**{field.name: (status.values.get(field.name) if field.name in words
                                   else _number(status.values.get(field.name)))
                      for field in fields(cls)})


@dataclass(frozen=True)
class ModelComparison:
    """
    The identified motion against the model recorded in /diagnostics.

    Parameters
    ----------
    found : bool
        Whether the bag holds a status of the oscillator behind the topic; the other fields
        keep their defaults when it does not.
    name, hardware_id : str or None
        The status compared with.
    model : RecordedModel or None
        What that status says.
    mismatch : bool
        Whether anything differs beyond the tolerance.
    mismatches : tuple of str
        What differs: natural_frequency, damping_ratio, regime, in that order.
    tolerance : float or None
        The relative tolerance compared with.
    model_changes : int
        How many times the recorded coefficients changed; the last ones are compared.

    """

    found: bool
    name: Optional[str] = None
    hardware_id: Optional[str] = None
    model: Optional[RecordedModel] = None
    mismatch: bool = False
    mismatches: Tuple[str, ...] = ()
    tolerance: Optional[float] = None
    model_changes: int = 0

    def as_dict(self):
        """
        Return the JSON object.

        Returns
        -------
        dict
            {'found': False} without a status; otherwise every field, model as an object.

        """
        if not self.found:
            return {'found': False}
        return {'found': True, 'name': self.name, 'hardware_id': self.hardware_id,
                'model': self.model.as_dict(), 'mismatch': self.mismatch,
                'mismatches': list(self.mismatches), 'tolerance': self.tolerance,
                'model_changes': self.model_changes}


@dataclass(frozen=True)
class AnalysisReport:
    """
    Everything analyze reports about a recorded motion.

    Parameters
    ----------
    bag, topic, joint : str
        What was read.
    samples : int
        The samples read.
    sample_time : float
        The grid step, in s.
    duration : float
        From the first to the last sample, in s.
    gaps : int
        Spacings that skip grid points (dropped messages).
    characteristics : Characteristics
        The identified system, per unit mass (mass 1, k/m, c/m: its critical_damping is not
        the system's, so the JSON leaves it out), with the poles as fitted, s = ln(z)/dt.
    equivalent_mass, equivalent_stiffness, equivalent_damping : float or None
        m, k, c identified with a force in the record (SI); None from free motion alone.
    methods : MethodEstimates
        Each method's estimate.
    method_spread : ModalPair
        |difference| between the two methods; None without the logarithmic decrement.
    energy : EnergyReport
        The stored energy and its decay.
    diagnostics : ModelComparison
        The comparison with the recorded model.
    frf : tuple of FrfPoint or None
        The measured frequency response, a point per dwell of a sweep; None when it was not
        asked for.

    """

    bag: str
    topic: str
    joint: str
    samples: int
    sample_time: float
    duration: float
    gaps: int
    characteristics: Characteristics
    equivalent_mass: Optional[float]
    equivalent_stiffness: Optional[float]
    equivalent_damping: Optional[float]
    methods: MethodEstimates
    method_spread: ModalPair
    energy: EnergyReport
    diagnostics: ModelComparison
    frf: Optional[Tuple[FrfPoint, ...]] = None

    def as_dict(self):
        """
        Return the analyze --json object.

        Returns
        -------
        dict
            bag ... gaps; the characteristics with the key names of describe --json, less
            those that need the mass; the equivalent coefficients; then methods,
            method_spread, energy and diagnostics as objects; then, when it was asked for,
            frf, a list of objects. None for null.

        """
        frf = {} if self.frf is None else {'frf': [point.as_dict() for point in self.frf]}
        return {
            'bag': self.bag,
            'topic': self.topic,
            'joint': self.joint,
            'samples': self.samples,
            'sample_time': self.sample_time,
            'duration': self.duration,
            'gaps': self.gaps,
            **self.characteristics.as_dict(per_unit_mass=True),
            'equivalent_mass': self.equivalent_mass,
            'equivalent_stiffness': self.equivalent_stiffness,
            'equivalent_damping': self.equivalent_damping,
            'methods': self.methods.as_dict(),
            'method_spread': self.method_spread.as_dict(),
            'energy': self.energy.as_dict(),
            'diagnostics': self.diagnostics.as_dict(),
            **frf,
        }

    def to_json(self, indent=2):
        """
        Return the analyze --json text.

        Parameters
        ----------
        indent : int or None
            As for json.dumps.

        Returns
        -------
        str
            :meth:`as_dict` as strict JSON (json_record.json_text): null for None, and
            'undefined' for a quantity that left double precision.

        """
        return json_text(self.as_dict(), indent=indent)


@dataclass
class Analysis:
    """
    The samples analyze plots and exports, the fits behind them, and the report.

    Parameters
    ----------
    recording : Recording
        What was read.
    times : ndarray
        The sample times, in s from the first stamp.
    velocity : ndarray
        Recorded, or differentiated from the position where the bag has none.
    force : ndarray
        The recorded effort, zero where the bag has none.
    free_start : int
        The index from which the force stays constant: the motion after it is free.
    equilibrium : float
        The static deflection under that force, in position units.
    energy : ndarray
        The stored energy per sample, in report.energy.unit.
    arx : ArxFit
        The least-squares fit.
    decrement : DecrementFit or None
        The logarithmic-decrement fit, None when it failed.
    report : AnalysisReport
        The typed results.
    frequency_response : FrequencyResponse or None
        The measured frequency response and its fit; None when it was not asked for.

    """

    recording: object
    times: np.ndarray
    velocity: np.ndarray
    force: np.ndarray
    free_start: int
    equilibrium: float
    energy: np.ndarray
    arx: ArxFit
    decrement: Optional[DecrementFit]
    report: AnalysisReport
    frequency_response: Optional[FrequencyResponse] = None


def _number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def _namespace(name):
    head = name.rsplit('/', 1)[0]
    return head or '/'


def model_status(recording):
    """
    Return the last recorded diagnostics status of the oscillator behind the state topic.

    A status belongs to the oscillator whose namespace is the topic's (/ns/sdof/state and
    /ns/sdof_oscillator); failing that, the only oscillator in the bag. Statuses still waiting
    for parameters carry no values and are passed over.

    Parameters
    ----------
    recording : Recording
        The recording with its statuses.

    Returns
    -------
    (Status or None, int)
        The status, and the number of distinct coefficient sets its oscillator published.

    """
    statuses = [s for s in recording.statuses
                if s.name.startswith(MODEL_STATUS_PREFIX) and 'damping_ratio' in s.values]
    topic_namespace = _namespace(_namespace(recording.topic))
    matching = [s for s in statuses if _namespace(s.hardware_id) == topic_namespace]
    if not matching and len({s.hardware_id for s in statuses}) == 1:
        matching = statuses
    if not matching:
        return None, 0
    latest = max(matching, key=lambda s: s.stamp_ns)
    coefficient_sets = {tuple(s.values.get(key) for key in ('mass', 'stiffness', 'damping'))
                        for s in matching if s.hardware_id == latest.hardware_id}
    return latest, len(coefficient_sets)


def _differs(estimated, modelled, tolerance, floor=0.0):
    if estimated is None or modelled is None:
        return estimated is not modelled
    return abs(estimated - modelled) > tolerance * max(abs(modelled), floor)


def compare(identified, status, coefficient_sets, tolerance):
    """
    Return the comparison of the identified quantities with a recorded status.

    Parameters
    ----------
    identified : Characteristics
        The identified system.
    status : Status or None
        The recorded status, as model_status() chose it.
    coefficient_sets : int
        The distinct coefficient sets its oscillator published.
    tolerance : float
        Relative difference in omega_n or zeta beyond which they mismatch; for a recorded zeta
        below 0.01, the absolute difference beyond tolerance x 0.01.

    Returns
    -------
    ModelComparison

    """
    if status is None:
        return ModelComparison(found=False)
    model = RecordedModel.from_status(status)
    mismatches = []
    if _differs(identified.natural_frequency, model.natural_frequency, tolerance):
        mismatches.append('natural_frequency')
    if _differs(identified.damping_ratio, model.damping_ratio, tolerance, _ZETA_FLOOR):
        mismatches.append('damping_ratio')
    if identified.regime != model.regime:
        mismatches.append('regime')
    return ModelComparison(found=True, name=status.name, hardware_id=status.hardware_id,
                           model=model, mismatch=bool(mismatches), mismatches=tuple(mismatches),
                           tolerance=tolerance, model_changes=max(coefficient_sets - 1, 0))


def analyze(recording, mismatch_tolerance=DEFAULT_MISMATCH_TOLERANCE,
            damping_tolerance=DEFAULT_DAMPING_TOLERANCE, frequency_response=False):
    """
    Identify the recorded motion and compare it with the recorded model.

    Parameters
    ----------
    recording : Recording
        One joint's samples and the recorded diagnostics.
    mismatch_tolerance : float
        As for :func:`compare`.
    damping_tolerance : float
        Relative tolerance for naming zeta = 0 and zeta = 1, as for fit_arx.
    frequency_response : bool
        Also measure the frequency response of the sweep in the record (analyze --frf).

    Returns
    -------
    Analysis

    Raises
    ------
    IdentificationError
        When the motion cannot identify a second-order system; FrfError, one, when a
        frequency response is asked for and the record has no effort or no sinusoidal dwell.

    """
    t = recording.times
    x = recording.position
    f = recording.effort if recording.effort is not None else np.zeros_like(x)
    dt = sample_time(t)
    v = (recording.velocity if recording.velocity is not None
         else np.gradient(x, t, edge_order=2))
    arx = fit_arx(t, x, f, damping_tolerance)
    # The characteristics recompute the poles from k/m and c/m after snapping zeta to 0 or 1;
    # the report gives the poles the data showed.
    ch = replace(arx.characteristics, poles=arx.s_poles)

    # The free motion after the last change of force swings about the static deflection.
    start = free_segment(f)
    held = float(f[start])
    equilibrium = (arx.static_compliance * held
                   if held != 0.0 and arx.static_compliance is not None else 0.0)
    decrement, decrement_error = None, None
    try:
        decrement = fit_decrement(t[start:], x[start:] - equilibrium)
    except IdentificationError as error:
        decrement_error = str(error) + (f' (free motion from t = {t[start]:.6g} s)'
                                        if start else '')

    status, coefficient_sets = model_status(recording)
    identified = identified_coefficients(arx)
    mass, stiffness = identified[:2]
    if status is not None:
        mass, stiffness = _number(status.values.get('mass')), _number(
            status.values.get('stiffness'))
    y = x - equilibrium
    if mass is not None and stiffness is not None:
        energy = 0.5 * mass * v * v + 0.5 * stiffness * y * y
        energy_unit = 'J'
    else:
        energy = 0.5 * v * v + 0.5 * arx.stiffness_per_mass * y * y
        energy_unit = 'J/kg'
    period = 2.0 * math.pi / ch.damped_frequency if ch.damped_frequency else None
    # Only the free motion decays; before the last change of force the input feeds it.
    rate, loss, fitted_start = energy_decay(t[start:], energy[start:], period)

    report = AnalysisReport(
        bag=recording.path,
        topic=recording.topic,
        joint=recording.joint,
        samples=int(x.size),
        sample_time=dt,
        duration=float(t[-1] - t[0]),
        gaps=int(np.count_nonzero(~consecutive(t, dt))),
        characteristics=ch,
        equivalent_mass=identified[0],
        equivalent_stiffness=identified[1],
        equivalent_damping=identified[2],
        methods=MethodEstimates(
            arx=ArxMethod.from_estimate(
                arx.estimate, coefficients=ArxCoefficients(*arx.coefficients),
                z_poles=arx.z_poles, rows=arx.rows, rms_residual=arx.rms_residual),
            log_decrement=(DecrementMethod.from_estimate(
                decrement.estimate, peaks=int(decrement.peak_times.size))
                if decrement else None),
            log_decrement_error=decrement_error),
        method_spread=_method_spread(arx.estimate, decrement),
        energy=EnergyReport(unit=energy_unit, initial=float(energy[0]),
                            final=float(energy[-1]), decay_rate=rate, loss_per_cycle=loss,
                            free_from=float(t[start]), fitted_at_free_from=fitted_start),
        diagnostics=compare(ch, status, coefficient_sets, mismatch_tolerance))
    measured = None
    if frequency_response:
        measured = _frequency_response(recording, arx, report.diagnostics)
        report = replace(report, frf=measured.points)
    return Analysis(recording=recording, times=t, velocity=v, force=f, free_start=start,
                    equilibrium=equilibrium, energy=energy, arx=arx, decrement=decrement,
                    report=report, frequency_response=measured)


def _frequency_response(recording, arx, diagnostics):
    """Return the measured frequency response, beside the recorded model's where it has one."""
    if recording.effort is None:
        raise FrfError(f'no frequency response: {recording.topic} records no effort, and the '
                       'force is what the response is measured against')
    model = None
    if diagnostics.found:
        recorded = diagnostics.model
        coefficients = (recorded.mass, recorded.stiffness, recorded.damping)
        if all(value is not None for value in coefficients):
            model = coefficients
    return measure_frequency_response(recording.times, recording.position, recording.effort,
                                      arx.s_poles, model)


def identified_coefficients(arx):
    """
    Return (m, k, c) identified from a forced record, or (None, None, None) from a free one.

    Free motion fixes only k/m and c/m; a force fixes the scale: k from the static deflection
    per unit force, then m and c from the poles.

    Parameters
    ----------
    arx : ArxFit
        The least-squares fit.

    Returns
    -------
    (float or None, float or None, float or None)
        Mass, stiffness and damping, in SI units of the coordinate.

    """
    if not arx.static_compliance or not arx.stiffness_per_mass:
        return None, None, None
    stiffness = 1.0 / arx.static_compliance
    mass = stiffness / arx.stiffness_per_mass
    return mass, stiffness, arx.damping_per_mass * mass


def _method_spread(first, second):
    """Return |difference| of the two methods' omega_n and zeta (None without both)."""
    spread = {'natural_frequency': None, 'damping_ratio': None}
    if second is None:
        return ModalPair(**spread)
    for key in spread:
        a, b = getattr(first, key), getattr(second.estimate, key)
        if a is not None and b is not None:
            spread[key] = abs(a - b)
    return ModalPair(**spread)
