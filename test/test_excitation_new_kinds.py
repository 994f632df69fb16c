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
Tabulated, base-motion, unbalance and sweep excitations, against independent references.

A piecewise-linear force is what scipy.signal.lsim integrates exactly (interp=True), so the
table is checked against lsim run interval by interval between every sample and output time;
the harmonic kinds against their textbook steady states plus the free motion that matches
the initial conditions.
"""

import math

from closed_forms import base_motion_steady_state
from closed_forms import free_state
from closed_forms import sine_steady_state
from closed_forms import with_transient
import numpy as np
import pytest
from scipy.signal import lsim

from sdof_ros.physics import force_table
from sdof_ros.physics import integrator as integrator_module
from sdof_ros.physics.excitation import Excitation
from sdof_ros.physics.excitation import EXCITATION_TYPES
from sdof_ros.physics.force_table import ForceTable
from sdof_ros.physics.force_table import ForceTableError
from sdof_ros.physics.force_table import load_force_table
from sdof_ros.physics.integrator import ExactIntegrator
from sdof_ros.physics.offline import exact_response
from sdof_ros.physics.system import SdofSystem

TOLERANCE = 1e-10  # max |x - x_reference|, relative to max |x_reference|
X0, V0 = 0.01, -0.2
DT = 1e-3
REGIMES = {'underdamped': (1.0, 100.0, 1.0), 'overdamped': (1.0, 100.0, 50.0)}


def run(system, excitation, steps, dt=DT, x0=X0, v0=V0, force=0.0, track_energy=False):
    """Return t, x, v, the excitation force and the energy balance error at every step."""
    integrator = ExactIntegrator(system, dt, x0, v0, excitation, track_energy=track_energy)
    m, k = system.mass, system.stiffness
    initial = 0.5 * m * v0 * v0 + 0.5 * k * x0 * x0
    rows = np.empty((steps + 1, 4))
    for i in range(steps + 1):
        if i:
            integrator.step(force)
        q, v = integrator.position, integrator.velocity
        balance = (0.5 * m * v * v + 0.5 * k * q * q + integrator.dissipated_energy
                   - integrator.input_work)
        rows[i] = q, v, integrator.excitation_force(), balance - initial
    return np.arange(steps + 1) * dt, rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3]


def relative_error(x, exact):
    return np.max(np.abs(x - exact)) / np.max(np.abs(exact))


# --- tables --------------------------------------------------------------------------------------

def random_table(rng, spacings, first=0.05):
    """Return a table whose successive samples are spacings[i] s apart, values in [-2, 2]."""
    times = first + np.concatenate(([0.0], np.cumsum(spacings)))
    return ForceTable(times, rng.uniform(-2.0, 2.0, times.size))


def table_value(excitation, t):
    """Return the tabulated force written out: numpy.interp, wrapped by the period."""
    if t < excitation.start_time:
        return 0.0
    times, forces = np.asarray(excitation.table.times), np.asarray(excitation.table.forces)
    s = t - excitation.start_time
    if excitation.repeat and s >= times[0]:
        s = times[0] + math.fmod(s - times[0], times[-1] - times[0])
    value = np.interp(s, times, forces, left=0.0, right=0.0)
    return excitation.amplitude * value + excitation.offset


def table_line(excitation, a, b):
    """Return f(a+), f(b-) and the slope inside (a, b), where the force is one straight line."""
    mid = 0.5 * (a + b)
    times, forces = np.asarray(excitation.table.times), np.asarray(excitation.table.forces)
    if mid < excitation.start_time:
        return 0.0, 0.0, 0.0
    s = mid - excitation.start_time
    if excitation.repeat and s >= times[0]:
        s = times[0] + math.fmod(s - times[0], times[-1] - times[0])
    if not times[0] <= s <= times[-1]:
        return excitation.offset, excitation.offset, 0.0
    i = min(int(np.searchsorted(times, s, 'right')) - 1, times.size - 2)
    slope = (forces[i + 1] - forces[i]) / (times[i + 1] - times[i])

    def line(x):
        return excitation.amplitude * (forces[i] + slope * (x - times[i])) + excitation.offset
    return line(s - (mid - a)), line(s + (b - mid)), excitation.amplitude * slope


def table_knots(excitation, grid):
    """Return the grid and every instant in it where the tabulated force may kink or jump."""
    times = np.asarray(excitation.table.times)
    start = excitation.start_time
    knots = [start + times, [start]]
    if excitation.repeat:
        period = times[-1] - times[0]
        for j in range(1, int((grid[-1] - start) / period) + 2):
            knots.append(start + times + j * period)
    knots = np.concatenate(knots)
    return np.union1d(grid, knots[(knots > grid[0]) & (knots < grid[-1])])


def lsim_reference(system, excitation, grid, x0=X0, v0=V0):
    """
    Return x on the grid from lsim (interp=True), run from knot to knot.

    Runs of knot intervals of one length (to 1e-15 s) go to lsim together; between knots the
    force is one straight line, which is what lsim's linear interpolation integrates exactly.
    """
    knots = table_knots(excitation, grid)
    plant = (system.state_matrix(), system.input_matrix(), np.eye(2), np.zeros((2, 1)))
    state = np.array([x0, v0])
    positions = [x0]
    lengths = np.diff(knots)
    first = 0
    while first < lengths.size:
        last = first + 1
        while last < lengths.size and abs(lengths[last] - lengths[first]) <= 1e-15:
            last += 1
        inputs = [table_line(excitation, a, b)[:2] for a, b in
                  zip(knots[first:last], knots[first + 1:last + 1])]
        for n in range(len(inputs) - 1):
            if abs(inputs[n][1] - inputs[n + 1][0]) > 1e-12:   # a jump: the run ends there
                inputs = inputs[:n + 1]
                break
        last = first + len(inputs)
        # One value per knot: each line's start, and the last line's end.
        values = [value for value, _ in inputs] + [inputs[-1][1]]
        count = last - first
        _, _, states = lsim(plant, values, np.arange(count + 1) * lengths[first], X0=state,
                            interp=True)
        states = np.atleast_2d(states)
        positions.extend(states[1:, 0])
        state = states[-1]
        first = last
    return np.asarray(positions)[np.searchsorted(knots, grid)]


def ramp_reference(system, excitation, grid, x0=X0, v0=V0):
    """
    Return x on the grid from the closed form, knot to knot: f = f_a + s t on each interval.

    x = (f_a + s t) / k - c s / k^2 + the free motion that matches the state at the knot.
    """
    m, k, c = system.mass, system.stiffness, system.damping
    knots = table_knots(excitation, grid)
    x, v = x0, v0
    positions = [x0]
    for a, b in zip(knots[:-1], knots[1:]):
        value, _, slope = table_line(excitation, a, b)
        particular = value / k - c * slope / k ** 2
        free_x, free_v = free_state(m, k, c, x - particular, v - slope / k)
        x = particular + slope * (b - a) / k + float(free_x(b - a))
        v = slope / k + float(free_v(b - a))
        positions.append(x)
    return np.asarray(positions)[np.searchsorted(knots, grid)]


def dense_then_sparse(rng):
    # ~50 samples in a step, then several per step, then one every ~30 steps: all off the
    # step grid, with jumps at the first sample (from 0) and after the last (back to 0).
    spacings = np.concatenate((rng.uniform(0.01, 0.03, 150), rng.uniform(0.2, 0.6, 100),
                               rng.uniform(20.0, 40.0, 15))) * DT
    return random_table(rng, spacings)


TABLE_CASES = {
    'off_grid_once': lambda rng: Excitation(
        'table', amplitude=1.5, offset=0.25, start_time=0.0123456,
        table=dense_then_sparse(rng)),
    'off_grid_repeat': lambda rng: Excitation(
        'table', amplitude=-0.7, offset=0.1, start_time=0.0071, repeat=True,
        table=random_table(rng, rng.uniform(0.3, 9.0, 40) * DT, first=0.013)),
}


@pytest.mark.parametrize('regime', sorted(REGIMES))
@pytest.mark.parametrize('case', sorted(TABLE_CASES))
def test_table_force_matches_lsim(case, regime):
    excitation = TABLE_CASES[case](np.random.default_rng(15))
    system = SdofSystem(*REGIMES[regime])
    steps = 650
    t, x, _, forces, _ = run(system, excitation, steps)
    assert relative_error(x, lsim_reference(system, excitation, t)) <= TOLERANCE
    expected = [table_value(excitation, time) for time in t]
    # The closed forms may round t differently by an ulp, which the steepest segments turn
    # into (slope * ulp) of force.
    steepest = abs(excitation.amplitude) * np.max(np.abs(excitation.table.slopes))
    np.testing.assert_allclose(forces, expected, rtol=0.0, atol=1e-12 + steepest * 4e-16)
    # Zero before start_time, the offset alone before the first sample and after the last.
    first = excitation.start_time + excitation.table.times[0]
    assert np.all(forces[t < excitation.start_time] == 0.0)
    assert np.all(forces[(t >= excitation.start_time) & (t < first)] == excitation.offset)
    if not excitation.repeat:
        last = excitation.start_time + excitation.table.times[-1]
        assert t[-1] > last + 0.05
        assert np.all(forces[t > last] == excitation.offset)


def test_table_on_the_step_grid_is_exact_without_an_exponential(monkeypatch):
    # Samples at the step instants (start_time 5 dt, so only equal to the clock up to
    # rounding): every step ends at an event, and each piece is the cached one-step
    # transition or a rounding sliver, never a new matrix exponential.
    rng = np.random.default_rng(7)
    forces = np.concatenate(([0.0], rng.uniform(-1.0, 1.0, 398), [0.0]))
    table = ForceTable(np.arange(400) * DT, forces)
    excitation = Excitation('table', amplitude=2.0, start_time=5 * DT, table=table)
    system = SdofSystem(*REGIMES['underdamped'])
    integrator = ExactIntegrator(system, DT, X0, V0, excitation, track_energy=True)
    calls = []
    real_expm = integrator_module.expm
    monkeypatch.setattr(integrator_module, 'expm',
                        lambda matrix: calls.append(1) or real_expm(matrix))
    positions = [X0]
    for _ in range(600):
        positions.append(integrator.step()[0])
    assert calls == []
    t = np.arange(601) * DT
    reference = lsim_reference(system, excitation, t)
    assert relative_error(np.asarray(positions), reference) <= TOLERANCE
    # The closed-form chain the other table tests use agrees with lsim (where its
    # particular solution, f / k - c slope / k^2, does not cancel against x).
    assert relative_error(ramp_reference(system, excitation, t), reference) <= TOLERANCE


def test_table_at_a_fixed_spacing_off_the_grid_reuses_its_pieces(monkeypatch):
    # Ten samples a step, from an instant off the step grid: the pieces of the steps have
    # three lengths, up to rounding, so a handful of exponentials serve 3000 pieces.
    rng = np.random.default_rng(3)
    table = ForceTable(np.arange(3001) * (DT / 10), rng.uniform(-1.0, 1.0, 3001))
    excitation = Excitation('table', amplitude=1.0, start_time=0.01234567, table=table)
    system = SdofSystem(*REGIMES['underdamped'])
    integrator = ExactIntegrator(system, DT, X0, V0, excitation)
    calls = []
    real_expm = integrator_module.expm
    monkeypatch.setattr(integrator_module, 'expm',
                        lambda matrix: calls.append(1) or real_expm(matrix))
    positions = [X0]
    for _ in range(350):
        positions.append(integrator.step()[0])
    assert len(calls) <= 12
    t = np.arange(351) * DT
    assert relative_error(np.asarray(positions), ramp_reference(system, excitation, t)) \
        <= TOLERANCE


def test_table_amplitude_scales_and_start_time_shifts():
    table = ForceTable((0.1, 0.4, 0.45, 1.0), (1.0, -2.0, 3.0, 0.5))
    unit = Excitation('table', amplitude=1.0, table=table)
    moved = Excitation('table', amplitude=-2.5, start_time=0.75, table=table)
    for t in np.linspace(0.0, 1.5, 301):
        assert moved.force(t + 0.75) == pytest.approx(-2.5 * unit.force(t), abs=1e-12)
    assert moved.force(0.74) == 0.0 and moved.force(0.76) == 0.0  # before the first sample
    # At the samples themselves, the samples' values; after the last, nothing.
    assert [unit.force(t) for t in (0.1, 0.4, 1.0, 1.0 + 1e-12)] == [1.0, -2.0, 0.5, 0.0]
    repeated = Excitation('table', amplitude=1.0, table=table, repeat=True)
    period = 0.9
    for t in np.linspace(0.1, 1.0, 37)[:-1]:
        for j in (1, 2, 7):
            assert repeated.force(t + j * period) == pytest.approx(unit.force(t), abs=1e-12)
    # The seam takes the first sample's value: the repetition starts there.
    assert repeated.force(0.1 + period) == 1.0
    assert repeated.force(0.05) == 0.0  # before the first sample, even when repeating


def test_table_events_are_its_samples():
    table = ForceTable((0.0, 0.25, 0.5), (0.0, 1.0, 0.0))
    once = Excitation('table', amplitude=1.0, start_time=1.0, table=table)
    assert once.event_times(0.0, 3.0) == [1.0, 1.25, 1.5]
    assert once.next_event_after(1.5) == math.inf
    repeated = Excitation('table', amplitude=1.0, start_time=1.0, table=table, repeat=True)
    assert repeated.event_times(0.0, 2.0) == [1.0, 1.25, 1.5, 1.75, 2.0]


def test_set_excitation_mid_segment_takes_the_table_where_it_is():
    table = ForceTable((0.0, 0.1234, 0.5), (0.0, 3.0, -1.0))
    excitation = Excitation('table', amplitude=1.0, table=table, repeat=True)
    system = SdofSystem(*REGIMES['underdamped'])
    integrator = ExactIntegrator(system, DT, X0, V0)
    for _ in range(1100):   # t = 1.1: mid-segment of the third repetition
        integrator.step()
    state = integrator.position, integrator.velocity
    integrator.set_excitation(excitation)
    assert integrator.excitation_force() == pytest.approx(table_value(excitation, 1.1),
                                                          abs=1e-12)
    positions = [state[0]]
    for _ in range(800):
        positions.append(integrator.step()[0])
    # lsim from t = 0 with the state at 1.1 s, under the table moved back by 1.1 s.
    shifted = Excitation('table', amplitude=1.0, table=table, repeat=True, start_time=-1.1)
    t = 1.1 + np.arange(801) * DT
    reference = ramp_reference(system, shifted, t - t[0], *state)
    assert relative_error(np.asarray(positions), reference) <= TOLERANCE


# --- base motion and unbalance -------------------------------------------------------------------

@pytest.mark.parametrize('ratio', [0.9, 3.0], ids=['below', 'above'])
@pytest.mark.parametrize('regime', sorted(REGIMES))
@pytest.mark.parametrize('start', [0.0, 0.0123456], ids=['at_zero', 'inside_a_step'])
def test_base_motion_matches_the_transmissibility_closed_form(regime, ratio, start):
    m, k, c = REGIMES[regime]
    w = ratio * math.sqrt(k / m)
    amplitude, phase = 0.02, 0.3
    excitation = Excitation('base', amplitude=amplitude, frequency=w / (2 * math.pi),
                            phase=phase, start_time=start)
    steps = 3000
    t, x, _, forces, _ = run(SdofSystem(m, k, c), excitation, steps)
    free_x, free_v = free_state(m, k, c, X0, V0)
    forced_x, _ = with_transient(base_motion_steady_state(m, k, c, amplitude, w, phase),
                                 m, k, c, float(free_x(start)), float(free_v(start)))
    tau = np.maximum(t - start, 0.0)
    exact = np.where(t >= start, forced_x(tau), free_x(t))
    assert relative_error(x, exact) <= TOLERANCE
    theta = w * tau + phase   # the effort is c dy/dt + k y of y = Y sin(theta)
    expected = np.where(t >= start, c * amplitude * w * np.cos(theta)
                        + k * amplitude * np.sin(theta), 0.0)
    np.testing.assert_allclose(forces, expected, rtol=0.0, atol=1e-12 * np.max(np.abs(expected)))


def test_base_force_follows_a_change_of_system():
    excitation = Excitation('base', amplitude=0.01, frequency=2.0)
    integrator = ExactIntegrator(SdofSystem(1.0, 100.0, 1.0), DT, 0.0, 0.0, excitation)
    for _ in range(123):
        integrator.step()
    stiffer = SdofSystem(1.0, 400.0, 3.0)
    integrator.set_system(stiffer)
    theta = 2 * math.pi * 2.0 * integrator.time
    expected = 3.0 * 0.01 * 4 * math.pi * math.cos(theta) + 400.0 * 0.01 * math.sin(theta)
    assert integrator.excitation_force() == pytest.approx(expected, abs=1e-12)
    assert excitation.force(integrator.time, stiffer) == pytest.approx(expected, abs=1e-12)
    with pytest.raises(ValueError, match='needs the system'):
        excitation.force(0.5)


@pytest.mark.parametrize('ratio', [0.8, 2.5], ids=['below', 'above'])
@pytest.mark.parametrize('regime', sorted(REGIMES))
def test_unbalance_matches_its_closed_form(regime, ratio):
    m, k, c = REGIMES[regime]
    wn = math.sqrt(k / m)
    w = ratio * wn
    mu, e, phase = 0.05, 0.02, -0.4
    excitation = Excitation('unbalance', frequency=w / (2 * math.pi), phase=phase,
                            unbalance_mass=mu, eccentricity=e, amplitude=123.0)  # unused
    t, x, _, forces, _ = run(SdofSystem(m, k, c), excitation, 3000)
    # The rotating-unbalance steady state: X = (m_u e / m) r^2 / sqrt((1 - r^2)^2 + (2 zeta
    # r)^2), lagging the force by atan2(2 zeta r, 1 - r^2).
    zeta = c / (2 * math.sqrt(k * m))
    magnitude = (mu * e / m) * ratio ** 2 / math.hypot(1 - ratio ** 2, 2 * zeta * ratio)
    lag = math.atan2(2 * zeta * ratio, 1 - ratio ** 2)
    steady = (lambda s: magnitude * np.sin(w * s + phase - lag),
              lambda s: magnitude * w * np.cos(w * s + phase - lag))
    exact, _ = with_transient(steady, m, k, c, X0, V0)
    assert relative_error(x, exact(t)) <= TOLERANCE
    np.testing.assert_allclose(forces, mu * e * w * w * np.sin(w * t + phase), rtol=0.0,
                               atol=1e-12)


# --- sweep ---------------------------------------------------------------------------------------

@pytest.mark.parametrize('dwell, start', [(0.4567, 0.0123), (0.25, 0.0)],
                         ids=['off_grid', 'on_grid'])
def test_sweep_force_and_response_dwell_by_dwell(dwell, start):
    m, k, c = REGIMES['underdamped']
    amplitude, phase, steps_in_sweep = 1.5, 0.4, 4
    excitation = Excitation('sweep', amplitude=amplitude, phase=phase, start_time=start,
                            sweep_start=1.0, sweep_stop=4.0, sweep_steps=steps_in_sweep,
                            sweep_dwell=dwell)
    frequencies = [1.0 * 4.0 ** (j / 3) for j in range(steps_in_sweep)]   # log-spaced
    np.testing.assert_allclose(excitation.sweep_frequencies(), frequencies, rtol=1e-15)
    switches = [start + j * dwell for j in range(steps_in_sweep + 1)]
    assert excitation.event_times(-1.0, 100.0) == switches
    end = switches[-1]
    steps = int((end + 0.4) / DT)
    t, x, _, forces, _ = run(SdofSystem(m, k, c), excitation, steps)

    # Each dwell: a clean sine from its own switch at the same phase, then nothing.
    expected = np.zeros_like(t)
    exact = np.empty_like(t)
    state = X0, V0
    free_x, free_v = free_state(m, k, c, *state)
    before = t < start
    exact[before] = free_x(t[before])
    state = float(free_x(start)), float(free_v(start))
    for j, f in enumerate(frequencies):
        w = 2 * math.pi * f
        inside = (t >= switches[j]) & (t < switches[j + 1])
        local = t[inside] - switches[j]
        expected[inside] = amplitude * np.sin(w * local + phase)
        dwell_x, dwell_v = with_transient(sine_steady_state(m, k, c, amplitude, w, phase),
                                          m, k, c, *state)
        exact[inside] = dwell_x(local)
        state = float(dwell_x(dwell)), float(dwell_v(dwell))
    after = t >= end
    exact[after] = free_state(m, k, c, *state)[0](t[after] - end)
    np.testing.assert_allclose(forces, expected, rtol=0.0, atol=1e-12)
    assert relative_error(x, exact) <= TOLERANCE
    assert np.all(forces[after] == 0.0)  # a free decay follows the last dwell


def test_sweep_builds_each_dwell_once(monkeypatch):
    # Within a dwell every step is the cached one-step transition: the exponentials are
    # those of each switch (the new dwell's step, and the two pieces of the split step).
    excitation = Excitation('sweep', amplitude=1.0, start_time=0.0005, sweep_start=1.0,
                            sweep_stop=2.0, sweep_steps=3, sweep_dwell=0.5003)
    integrator = ExactIntegrator(SdofSystem(*REGIMES['underdamped']), DT, X0, V0, excitation)
    calls = []
    real_expm = integrator_module.expm
    monkeypatch.setattr(integrator_module, 'expm',
                        lambda matrix: calls.append(integrator.time) or real_expm(matrix))
    for _ in range(1700):
        integrator.step()
    assert len(calls) <= 3 * 4
    switches = [0.0005 + j * 0.5003 for j in range(4)]
    assert all(min(abs(t - s) for s in switches) < DT for t in calls)


def test_sweep_schedule():
    sweep = Excitation('sweep', amplitude=1.0, start_time=2.0, sweep_start=10.0,
                       sweep_stop=1.0, sweep_steps=3, sweep_dwell=0.5)
    assert sweep.sweep_frequencies() == pytest.approx((10.0, math.sqrt(10.0), 1.0))
    assert [d[:2] for d in sweep.sweep_dwells()] == [(2.0, 2.5), (2.5, 3.0), (3.0, 3.5)]
    assert [sweep.sweep_dwell_at(t) for t in (1.9, 2.0, 2.49, 2.5, 3.4, 3.5, 9.0)] == \
        [-1, 0, 0, 1, 2, 3, 3]
    assert Excitation('sweep', sweep_steps=1).sweep_frequencies() == (1.0,)
    assert Excitation('harmonic', frequency=1.0).sweep_frequencies() == ()


# --- every new kind: the energy ledger and the offline response ----------------------------------

LEDGER_CASES = {
    'table': Excitation('table', amplitude=2.0, offset=-0.3, start_time=0.0105, repeat=True,
                        table=ForceTable((0.0, 0.0333, 0.1, 0.1005, 0.31),
                                         (0.5, 2.0, -1.0, 1.5, 0.0))),
    'base': Excitation('base', amplitude=0.02, frequency=1.1, phase=0.2, start_time=0.0123),
    'unbalance': Excitation('unbalance', frequency=1.7, unbalance_mass=0.1,
                            eccentricity=0.05, offset=0.2),
    'sweep': Excitation('sweep', amplitude=1.0, start_time=0.0107, sweep_start=0.5,
                        sweep_stop=3.0, sweep_steps=5, sweep_dwell=0.8123),
}


@pytest.mark.parametrize('kind', sorted(LEDGER_CASES))
def test_energy_balances(kind):
    # Kinetic + potential + dissipated - input work = the initial energy, at every step,
    # with a held external force on top of the excitation.
    m, k, c = 2.0, 80.0, 0.6
    *_, balance = run(SdofSystem(m, k, c), LEDGER_CASES[kind], 5000, force=0.1,
                      track_energy=True)
    initial = 0.5 * m * V0 ** 2 + 0.5 * k * X0 ** 2
    assert np.max(np.abs(balance)) <= 1e-12 * max(initial, 1.0)


def test_offline_response_carries_the_new_kinds():
    system = SdofSystem(2.0, 80.0, 0.6)
    for kind, excitation in LEDGER_CASES.items():
        rows = exact_response(system, DT, 2000, X0, V0, excitation)
        expected = [excitation.force(t, system) for t in rows[:, 0]]
        np.testing.assert_allclose(rows[:, 4], expected, rtol=0.0, atol=1e-12, err_msg=kind)
        energy = rows[:, 5] + rows[:, 6] + rows[:, 7] - rows[:, 8]
        assert np.max(np.abs(energy - energy[0])) <= 1e-12, kind


def test_new_kinds_are_listed_last_in_order():
    assert EXCITATION_TYPES[-4:] == ('table', 'base', 'unbalance', 'sweep')


# --- refusals ------------------------------------------------------------------------------------

@pytest.mark.parametrize('arguments, message', [
    ({'kind': 'table'}, 'needs a table'),
    ({'kind': 'table', 'table': ((0.0, 1.0), (0.0, 1.0))}, 'must be a ForceTable'),
    ({'kind': 'table', 'amplitude': 1e300, 'table': ForceTable((0.0, 1e-10), (0.0, 1e10))},
     'overflows'),
    ({'kind': 'base', 'frequency': 0.0}, 'needs a frequency > 0'),
    ({'kind': 'unbalance', 'frequency': -1.0}, 'needs a frequency > 0'),
    ({'kind': 'unbalance', 'frequency': 1.0, 'unbalance_mass': -0.1}, 'unbalance_mass must'),
    ({'kind': 'unbalance', 'frequency': 1e150, 'unbalance_mass': 1e10, 'eccentricity': 1.0},
     'overflows'),
    ({'kind': 'sweep', 'sweep_start': 0.0}, 'sweep_start > 0'),
    ({'kind': 'sweep', 'sweep_stop': -2.0}, 'sweep_stop > 0'),
    ({'kind': 'sweep', 'sweep_steps': 0}, 'sweep_steps, an integer >= 1'),
    ({'kind': 'sweep', 'sweep_steps': 2.5}, 'sweep_steps, an integer >= 1'),
    ({'kind': 'sweep', 'sweep_dwell': 0.0}, 'sweep_dwell > 0'),
    ({'kind': 'sweep', 'sweep_dwell': 1e305, 'sweep_steps': 10 ** 5}, 'overflows'),
    ({'kind': 'sweep', 'sweep_steps': 10 ** 7}, 'more than 1000000 steps'),
    ({'kind': 'harmonic', 'frequency': 1.0, 'amplitude': math.nan}, 'amplitude must be finite'),
])
def test_bad_excitations_are_refused(arguments, message):
    with pytest.raises(ValueError, match=message):
        Excitation(**arguments)


@pytest.mark.parametrize('times, forces, message', [
    ((), (), 'at least 2 rows'),
    ((0.0,), (1.0,), 'at least 2 rows'),
    ((0.0, 1.0), (1.0,), '2 times but 1 forces'),
    ((0.0, 1.0, 1.0), (0.0, 1.0, 2.0), 'row 3: t = 1.0 is not after the previous t = 1.0'),
    ((0.0, 2.0, 1.0), (0.0, 1.0, 2.0), 'row 3: t = 1.0 is not after'),
    ((0.0, math.nan), (0.0, 1.0), 'row 2: t = nan is not finite'),
    ((0.0, 1.0), (math.inf, 1.0), 'row 1: force = inf is not finite'),
    ((0.0, 5e-324), (-1e308, 1e308), 'slope between them overflows'),
    (((0.0, 1.0), (2.0, 3.0)), (0.0, 1.0), 'one-dimensional'),
    (('x', 'y'), (0.0, 1.0), 'must hold numbers'),
])
def test_bad_tables_are_refused(times, forces, message):
    with pytest.raises(ForceTableError, match=message):
        ForceTable(times, forces)


def test_too_many_rows_are_refused(monkeypatch):
    monkeypatch.setattr(force_table, 'MAX_TABLE_ROWS', 5)
    with pytest.raises(ForceTableError, match='more than 5 rows'):
        ForceTable(range(6), range(6))
    assert len(ForceTable(range(5), range(5))) == 5


def test_a_table_is_immutable_and_compares_by_its_samples():
    table = ForceTable([0.0, 1.0], [2.0, 3.0])
    with pytest.raises(ValueError):
        table.times[0] = 5.0
    with pytest.raises(AttributeError):
        table._times = None
    same = ForceTable((0.0, 1.0), (2.0, 3.0))
    assert table == same and hash(table) == hash(same) and table != ForceTable((0, 1), (2, 4))
    # So excitations holding them compare and hash too (the node compares parameter sets).
    first = Excitation('table', amplitude=1.0, table=table)
    assert first == Excitation('table', amplitude=1.0, table=same)
    assert len({first, Excitation('table', amplitude=1.0, table=same)}) == 1


def test_loading_a_table(tmp_path):
    path = tmp_path / 'push.csv'
    # A byte-order mark, spaces, an extra column and blank lines are all fine.
    path.write_bytes('\ufeffnote, t ,force\n\nfirst,0.0,1.5\n,0.5,-2e0\n\n x ,1.25,0\n'
                     .encode('utf-8'))
    table = load_force_table(path)
    assert table.times.tolist() == [0.0, 0.5, 1.25]
    assert table.forces.tolist() == [1.5, -2.0, 0.0]


@pytest.mark.parametrize('content, message', [
    (b'', 'empty: no header line with t and force'),
    (b'\n\n', 'empty: no header line'),
    (b't,force\n', 'no rows under the header'),
    (b't,force\n0,1\n', 'at least 2 rows'),
    (b'time,force\n0,1\n1,2\n', "line 1: no column 't' in the header"),
    (b't,f\n0,1\n1,2\n', "line 1: no column 'force'"),
    (b't,force\n0,1\n\n1,abc\n', "line 4: force 'abc' is not a number"),
    (b't,force\n0,1\n1\n', 'line 3: no force value'),
    (b't,force\n0,1\n2,1\n1,2\n', 'line 4: t = 1.0 is not after the previous t = 2.0'),
    (b't,force\n0,1\n1,nan\n', 'line 3: force = nan is not finite'),
    (b't,force\n0,1\ninf,1\n', 'line 3: t = inf is not finite'),
    (b't,force\n0,1\n1,\xe9\n', 'line 3: not UTF-8'),
])
def test_bad_table_files_are_refused_with_the_line(tmp_path, content, message):
    path = tmp_path / 'bad.csv'
    path.write_bytes(content)
    with pytest.raises(ForceTableError) as error:
        load_force_table(path)
    text = str(error.value)
    assert text.startswith(f'{path}: ') and message in text and '\n' not in text


def test_oversized_and_unreadable_files_are_refused(tmp_path, monkeypatch):
    path = tmp_path / 'big.csv'
    path.write_text('t,force\n' + ''.join(f'{i},{i}\n' for i in range(100)))
    monkeypatch.setattr(force_table, 'MAX_TABLE_BYTES', 100)
    with pytest.raises(ForceTableError, match='bytes, more than the limit of 100 bytes'):
        load_force_table(path)
    monkeypatch.setattr(force_table, 'MAX_TABLE_BYTES', 10 ** 6)
    monkeypatch.setattr(force_table, 'MAX_TABLE_ROWS', 50)
    with pytest.raises(ForceTableError, match='line 52: more than 50 rows'):
        load_force_table(path)
    with pytest.raises(ForceTableError, match='missing.csv: cannot read'):
        load_force_table(tmp_path / 'missing.csv')
