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

"""The live identification core: the window, the robust fit, and what it adds to a status."""

import math

import numpy as np
import pytest

from sdof_ros.analysis.identification import fit_arx
from sdof_ros.analysis.identification import IdentificationError
from sdof_ros.analysis.live import INSUFFICIENT_MOTION
from sdof_ros.analysis.live import observe
from sdof_ros.analysis.live import observed_assessment
from sdof_ros.analysis.live import StateWindow
from sdof_ros.physics.assessment import assess
from sdof_ros.physics.assessment import OK
from sdof_ros.physics.assessment import WARN
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.system import SdofSystem

RATE = 1000.0


def free_motion(system, seconds=10.0, rate=RATE, position=0.1):
    rows = exact_response(system, dt=1.0 / rate, steps=int(seconds * rate), position=position)
    return rows[:, 0], rows[:, 1], np.zeros(len(rows))


def _system(omega, zeta, mass=1.0):
    return SdofSystem(mass, mass * omega ** 2, 2.0 * zeta * omega * mass)


@pytest.mark.parametrize('zeta, regime', [
    (0.0, 'undamped'), (0.02, 'underdamped'), (0.3, 'underdamped'),
    (1.0, 'critically_damped'), (2.5, 'overdamped')])
def test_a_clean_free_motion_is_identified_to_rounding(zeta, regime):
    seen = observe(*free_motion(_system(10.0, zeta)))
    assert seen.regime == regime
    assert seen.samples == 10001
    assert seen.natural_frequency == pytest.approx(10.0, rel=1e-9)
    assert seen.damping_ratio == pytest.approx(zeta, rel=1e-9, abs=1e-12)
    assert seen.natural_frequency_spread < 1e-9 and seen.damping_ratio_spread < 1e-9
    assert seen.mass is None and seen.stiffness is None and seen.damping is None


@pytest.mark.parametrize('rate', [1000.0, 10000.0])
@pytest.mark.parametrize('zeta', [0.0, 0.02, 0.1, 0.5])
def test_a_noisy_oversampled_motion_is_identified_to_a_permille(rate, zeta):
    # Sensor noise of 0.1 % of the amplitude, at 100 and 1000 samples per period: omega_n to
    # 0.1 %, zeta to 1 % (or 0.001). A fit at the stream's own step would turn this noise
    # into a large bias (see below).
    t, x, f = free_motion(_system(10.0, zeta), rate=rate)
    x = x + 1e-4 * np.random.default_rng(7).standard_normal(x.size)
    seen = observe(t, x, f)
    assert seen.regime == ('undamped' if zeta == 0.0 else 'underdamped')
    assert seen.natural_frequency == pytest.approx(10.0, rel=1e-3)
    assert seen.damping_ratio == pytest.approx(zeta, rel=0.01, abs=1e-3)
    assert 0.0 < seen.natural_frequency_spread < 0.01
    # The plain step-by-step fit of the same samples is far off, or finds no oscillator.
    try:
        plain = fit_arx(t, x, f).estimate.damping_ratio
    except IdentificationError:
        plain = None
    assert plain is None or not plain == pytest.approx(zeta, rel=0.5, abs=0.01)


@pytest.mark.parametrize('seed', range(6))
def test_a_noisy_heavily_damped_motion_is_close_or_insufficient_never_a_guess(seed):
    # Critical damping over the 1 s it moves: omega_n and zeta to 1 % (a noisy zeta of 1 is
    # named overdamped or critically damped). zeta = 2: its fast pole is lost in the noise.
    noise = np.random.default_rng(seed)
    t, x, f = free_motion(_system(10.0, 1.0), seconds=1.0)
    seen = observe(t, x + 1e-4 * noise.standard_normal(x.size), f)
    assert seen.regime in ('critically_damped', 'overdamped')
    assert seen.natural_frequency == pytest.approx(10.0, rel=0.01)
    assert seen.damping_ratio == pytest.approx(1.0, rel=0.01)
    t, x, f = free_motion(_system(10.0, 2.0), seconds=1.0)
    seen = observe(t, x + 1e-4 * noise.standard_normal(x.size), f)
    if seen.regime != INSUFFICIENT_MOTION:   # then within 3 spreads, and the spreads small
        assert abs(seen.natural_frequency - 10.0) <= 3.0 * seen.natural_frequency_spread
        assert abs(seen.damping_ratio - 2.0) <= 3.0 * seen.damping_ratio_spread
        assert seen.natural_frequency_spread <= 0.05 * seen.natural_frequency


def test_a_piecewise_constant_force_gives_mass_stiffness_and_damping():
    system = SdofSystem(2.0, 300.0, 3.0)
    integrator = ExactIntegrator(system, 1.0 / RATE, position=0.05)
    rng = np.random.default_rng(3)
    levels = np.repeat(rng.uniform(-5.0, 5.0, 50), 200)   # held 0.2 s each
    x = np.empty(levels.size)
    for k, force in enumerate(levels):
        x[k] = integrator.position
        integrator.step(force)
    seen = observe(np.arange(levels.size) / RATE, x, levels)
    assert seen.mass == pytest.approx(2.0, rel=1e-6)
    assert seen.stiffness == pytest.approx(300.0, rel=1e-6)
    assert seen.damping == pytest.approx(3.0, rel=1e-6)
    assert seen.natural_frequency == pytest.approx(math.sqrt(150.0), rel=1e-9)


def kicked_motion(system):
    """Return a free motion kicked three times and restarted once from a new state, unseen."""
    integrator = ExactIntegrator(system, 1.0 / RATE, position=0.1)
    x = np.empty(10000)
    for k in range(x.size):
        if k in (2000, 4500, 8000):
            integrator.apply_impulse((-1.0) ** k * 0.8)
        if k == 6000:
            integrator.reset(-0.2, 1.5)
        x[k] = integrator.position
        integrator.step(0.0)
    return np.arange(x.size) / RATE, x, np.zeros(x.size)


def test_kicks_the_stream_does_not_show_are_left_out_where_plain_least_squares_fails():
    zeta = 0.05
    times, position, force = kicked_motion(_system(10.0, zeta))
    plain = fit_arx(times, position, force).estimate
    assert abs(plain.damping_ratio - zeta) > 0.2 * zeta   # a plain fit across the kicks
    seen = observe(times, position, force)
    assert seen.regime == 'underdamped'
    assert seen.natural_frequency == pytest.approx(10.0, rel=1e-9)
    assert seen.damping_ratio == pytest.approx(zeta, rel=1e-8)
    robust = fit_arx(times, position, force, robust=True)
    assert 1 <= robust.rejected_rows <= 8
    assert robust.estimate.damping_ratio == pytest.approx(zeta, rel=1e-8)


def test_gaps_in_the_stamps_are_left_out():
    times, position, force = free_motion(_system(10.0, 0.05))
    keep = np.random.default_rng(5).uniform(size=times.size) > 0.05   # 5 % dropped
    seen = observe(times[keep], position[keep], force[keep])
    assert seen.natural_frequency == pytest.approx(10.0, rel=1e-9)
    assert seen.damping_ratio == pytest.approx(0.05, rel=1e-9)


def test_a_motion_that_decayed_into_rounding_or_noise_is_insufficient():
    # Under a constant force the motion about the static deflection decays to its rounding.
    integrator = ExactIntegrator(_system(10.0, 0.5), 1.0 / RATE, position=0.0)
    for _ in range(40000):
        integrator.step(1.0)
    x = np.empty(5000)
    for k in range(x.size):
        x[k] = integrator.position
        integrator.step(1.0)
    t = np.arange(x.size) / RATE
    rounding = observe(t, x, np.ones(x.size))
    assert rounding.regime == INSUFFICIENT_MOTION
    assert rounding.natural_frequency is None and rounding.damping_ratio is None
    assert rounding.reason
    noise = observe(t, 1e-4 * np.random.default_rng(1).standard_normal(t.size), np.zeros(t.size))
    assert noise.regime == INSUFFICIENT_MOTION
    resting = observe(t, np.zeros(t.size), np.zeros(t.size))
    assert resting.regime == INSUFFICIENT_MOTION
    few = observe(*(a[:20] for a in free_motion(_system(10.0, 0.05))))
    assert few.regime == INSUFFICIENT_MOTION and few.samples == 20


def test_the_window_keeps_the_latest_samples_in_order():
    window = StateWindow(capacity=5)
    assert [a.size for a in window.latest(1.0)] == [0, 0, 0]
    for k in range(8):
        window.append(1_000_000_000 + k * 100_000_000, float(k), -float(k))
    window.append(1_000_000_000 + 7 * 100_000_000, 99.0, 0.0)   # a repeated stamp: dropped
    times, position, effort = window.latest(10.0)
    assert len(window) == 5
    assert position.tolist() == [3.0, 4.0, 5.0, 6.0, 7.0]
    assert effort.tolist() == [-3.0, -4.0, -5.0, -6.0, -7.0]
    assert times == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4])
    assert window.latest(0.2)[1].tolist() == [5.0, 6.0, 7.0]
    window.append(0, 1.0, 0.0)   # stamps went back: a restarted simulation
    assert window.latest(10.0)[1].tolist() == [1.0]


def test_observed_and_model_are_compared_by_the_rule_of_analyze_tolerance():
    model = _system(10.0, 0.05)
    found = assess(model)
    assert found.level == OK
    same = observe(*free_motion(model))
    agreed = dict(observed_assessment(found, same).key_values)
    assert agreed['model_mismatch'] == 'false'
    assert agreed['observed_regime'] == 'underdamped'
    assert float(agreed['observed_natural_frequency']) == pytest.approx(10.0, rel=1e-9)
    stiffer = observe(*free_motion(_system(10.5, 0.05)))   # 5 % off in omega_n
    differing = observed_assessment(found, stiffer, tolerance=0.01)
    assert dict(differing.key_values)['model_mismatch'] == 'true'
    assert differing.level == WARN and 'model mismatch' in differing.message
    assert 'omega_n' in differing.message and 'zeta' not in differing.message
    assert dict(observed_assessment(found, stiffer, tolerance=0.1).key_values)[
        'model_mismatch'] == 'false'
    # Without a model of what moves there is nothing to compare with.
    assert dict(observed_assessment(found, stiffer, with_model=False).key_values)[
        'model_mismatch'] == 'undefined'
    # Without motion there is a model but no evidence against it: no mismatch.
    still = observe(np.arange(100) / RATE, np.zeros(100), np.zeros(100))
    quiet = observed_assessment(found, still)
    assert quiet.level == OK
    values = dict(quiet.key_values)
    assert values['model_mismatch'] == 'false'
    assert dict(observed_assessment(found, still, with_model=False).key_values)[
        'model_mismatch'] == 'undefined'
    assert values['observed_natural_frequency'] == 'undefined'
    assert values['observed_samples'] == '100'
    assert characterize(model).regime == 'underdamped'


def restarted_overdamped(omega, zeta, rate, before, after, start=0.0, initial=(0.1, 0.0),
                         restart=(0.1, 0.0)):
    """
    Return a closed-form overdamped free motion restarted, unseen, at sample `before`.

    x(t) = A exp(s1 t) + B exp(s2 t), s1,2 = -zeta omega +- omega sqrt(zeta^2 - 1), with A and
    B from the state (q, v) at the start of each piece; the first piece has run `start` s.
    """
    root = omega * math.sqrt(zeta ** 2 - 1.0)
    s1, s2 = -zeta * omega + root, -zeta * omega - root

    def piece(t, state):
        q, v = state
        b = (v - s1 * q) / (s2 - s1)
        return (q - b) * np.exp(s1 * t) + b * np.exp(s2 * t)

    dt = 1.0 / rate
    x = np.concatenate((piece(start + np.arange(before) * dt, initial),
                        piece(np.arange(after) * dt, restart)))
    return np.arange(x.size) * dt, x, np.zeros(x.size)


def restarted_motion(system, rate, before, after, start, initial, restart):
    """Return a free motion (exact_response) that has run `start` s, restarted unseen."""
    dt = 1.0 / rate
    lead = int(round(start * rate))
    first = exact_response(system, dt=dt, steps=lead + before - 1, position=initial[0],
                           velocity=initial[1])[lead:, 1]
    second = exact_response(system, dt=dt, steps=after - 1, position=restart[0],
                            velocity=restart[1])[:, 1]
    x = np.concatenate((first, second))
    return np.arange(x.size) * dt, x, np.zeros(x.size)


def assert_close_or_insufficient(seen, omega, zeta):
    """Assert an answer is within 1e-3 and within 4 of its own spreads, or none is given."""
    if not seen.sufficient:
        assert seen.natural_frequency is None and seen.reason
        return
    assert seen.natural_frequency == pytest.approx(omega, rel=1e-3)
    assert seen.damping_ratio == pytest.approx(zeta, rel=1e-3, abs=1e-6)
    # The spreads are those of the coefficients; the round-off of computing the poles from
    # them (below 1e-9 relative) is not in them.
    assert abs(seen.natural_frequency - omega) <= (4.0 * seen.natural_frequency_spread
                                                   + 1e-9 * omega)
    assert abs(seen.damping_ratio - zeta) <= (4.0 * seen.damping_ratio_spread
                                              + 1e-9 * max(zeta, 0.1))


def test_an_overdamped_restart_is_left_out_not_fitted_confidently_wrong():
    # 37 samples of free motion, then a restart at 0.1 m at rest and 184 more: the rows that
    # span it are few and, against a decaying motion, small. A fit across them is biased, and
    # a limit on the median error then left out the informative rows instead (omega_n 38 and
    # zeta 3.9, with a spread of 1e-6).
    times, position, force = restarted_overdamped(10.0, 1.25, 100.0, 37, 184)
    seen = observe(times, position, force)
    assert seen.regime == 'overdamped'
    assert seen.natural_frequency == pytest.approx(10.0, rel=1e-9)
    assert seen.damping_ratio == pytest.approx(1.25, rel=1e-9)
    robust = fit_arx(times, position, force, robust=True)
    assert robust.rejected_rows == 2
    assert robust.estimate.natural_frequency == pytest.approx(10.0, rel=1e-9)


def test_overdamped_restarts_anywhere_in_the_window_are_close_or_insufficient():
    rng = np.random.default_rng(2026)
    identified = 0
    for _ in range(200):
        zeta = float(rng.choice([1.1, 1.25, 2.0, 3.0]))
        rate = float(rng.choice([100.0, 1000.0]))
        samples = int(rng.integers(60, 400 if rate == 100.0 else 2000))
        before = int(rng.integers(1, samples - 1))
        states = rng.uniform(-1.0, 1.0, 4) * (0.2, 2.0, 0.2, 2.0)
        seen = observe(*restarted_overdamped(
            10.0, zeta, rate, before, samples - before, start=rng.uniform(0.0, 2.0),
            initial=states[:2], restart=states[2:]))
        assert_close_or_insufficient(seen, 10.0, zeta)
        identified += seen.sufficient
    # Only windows whose second piece is a few samples long, after a first that has decayed
    # into its slow mode, show too little.
    assert identified >= 190


def test_a_window_of_one_decayed_mode_is_honest_about_the_second_pole():
    # Started 0.3 s before the window, the fast mode of zeta = 3 is 1e-9 of the motion: the
    # samples determine the second pole to about 1e-5, and the spread says so.
    times, position, force = restarted_overdamped(10.0, 3.0, 1000.0, 398, 2, start=0.3)
    seen = observe(times, position, force)
    assert_close_or_insufficient(seen, 10.0, 3.0)
    assert seen.sufficient and seen.natural_frequency_spread > 1e-6
    # Restarted two samples before its end, a window of 0.87 s of decay: the one row that
    # spans the restart and alone shows a second mode would fit it exactly, at omega_n 100.
    times, position, force = restarted_overdamped(
        10.0, 3.0, 1000.0, 149, 2, start=0.87, initial=(0.1, -1.0), restart=(0.127, 0.0))
    assert_close_or_insufficient(observe(times, position, force), 10.0, 3.0)


@pytest.mark.parametrize('zeta', [0.0, 0.05, 0.3])
def test_underdamped_and_undamped_restarts_anywhere_in_the_window_are_left_out(zeta):
    rng = np.random.default_rng(11)
    system = _system(10.0, zeta)
    for _ in range(40):
        rate = float(rng.choice([100.0, 1000.0]))
        samples = int(rng.integers(100, 600 if rate == 100.0 else 3000))
        before = int(rng.integers(1, samples - 1))
        states = rng.uniform(-1.0, 1.0, 4) * (0.2, 2.0, 0.2, 2.0)
        seen = observe(*restarted_motion(system, rate, before, samples - before,
                                         rng.uniform(0.0, 2.0), states[:2], states[2:]))
        assert seen.sufficient
        assert_close_or_insufficient(seen, 10.0, zeta)
