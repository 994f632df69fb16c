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

"""The live page without a browser: its rclpy-free parts, the viewer node and its server."""

import math
from pathlib import Path
import re
import urllib.request

from hypothesis import given
from hypothesis import settings
from hypothesis import strategies as st
import pytest

from sdof_ros.physics.characteristics import CRITICALLY_DAMPED
from sdof_ros.physics.characteristics import UNDERDAMPED
from sdof_ros.web.live import axis_limits
from sdof_ros.web.live import colour_of
from sdof_ros.web.live import damping_for_ratio
from sdof_ros.web.live import finite_extent
from sdof_ros.web.live import KEEP_FRACTION
from sdof_ros.web.live import model_summary
from sdof_ros.web.live import pole_points
from sdof_ros.web.live import stored_energy
from sdof_ros.web.live import time_limits
from sdof_ros.web.live import Trace
from sdof_ros.web.live import UNKNOWN_COLOUR

ROOT = Path(__file__).resolve().parents[1]
DEFAULTS = str(ROOT / 'config' / 'default.yaml')
TIMEOUT = 30.0


def test_the_trace_keeps_at_most_its_points_per_second_of_a_fast_stream():
    trace = Trace(window=2.0, points_per_second=100.0)
    kept = [trace.append(k * 1_000_000, 0.0, 0.0, 0.0, 0.0) for k in range(3001)]  # 1 kHz, 3 s
    assert sum(kept) == 301      # one in ten of 3 s of samples
    data, token, complete = trace.since(None)
    assert complete and len(data['t']) == trace.capacity == 201
    assert data['t'][0] == pytest.approx(1.0) and data['t'][-1] == pytest.approx(3.0)
    assert all(b - a == pytest.approx(0.01) for a, b in zip(data['t'], data['t'][1:]))


def test_the_trace_gives_each_reader_only_what_it_has_not_seen():
    trace = Trace(window=1.0, points_per_second=10.0)
    for k in range(5):
        trace.append(k * 100_000_000, float(k), 2.0 * k, 0.5, 1.0)
    data, token, complete = trace.since(None)
    assert complete and data['position'] == [0.0, 1.0, 2.0, 3.0, 4.0]
    trace.append(500_000_000, 5.0, 10.0, 0.5, 1.0)
    data, token, complete = trace.since(token)
    assert not complete and data == {'t': [0.5], 'position': [5.0], 'velocity': [10.0],
                                     'force': [0.5], 'energy': [1.0]}
    data, token, complete = trace.since(token)
    assert not complete and data['t'] == []
    # A reader that fell further behind than the trace holds gets all of it again.
    stale = token
    for k in range(6, 30):
        trace.append(k * 100_000_000, float(k), 0.0, 0.0, 0.0)
    data, token, complete = trace.since(stale)
    assert complete and len(data['t']) == trace.capacity
    # A clock that jumps back (a restarted simulation) starts the trace again.
    trace.append(0, 7.0, 0.0, 0.0, 0.0)
    data, token, complete = trace.since(token)
    assert complete and data['position'] == [7.0] and data['t'] == [0.0]


def test_the_time_axis_shows_the_first_window_then_the_last():
    assert time_limits(None, 10.0) == (0.0, 10.0)
    assert time_limits(4.0, 10.0) == (0.0, 10.0)
    assert time_limits(12.5, 10.0) == (2.5, 12.5)


@pytest.mark.parametrize('low, high', [(0.0, 5e-321), (1e-320, 2e-320), (-5e-324, 5e-324),
                                       (0.0, 5e-323), (1e-300, 1e-300 + 5e-321)])
def test_axis_limits_hold_a_motion_decayed_to_subnormal_numbers(low, high):
    # Found in the browser test: a critically damped motion decays to some 1e-320 in about
    # 75 s, and a fifth of its span had no power-of-ten step that reached it (StopIteration).
    start, end = axis_limits(low, high)
    assert math.isfinite(start) and math.isfinite(end)
    assert start <= low <= high <= end and start < end


def test_axis_limits_are_padded_and_snapped_to_a_step_of_one_two_or_five():
    assert axis_limits(-0.93, 1.02) == pytest.approx((-1.5, 1.5))   # steps of 0.5
    assert axis_limits(0.0, 37.0) == pytest.approx((-10.0, 40.0))    # steps of 10
    assert axis_limits(3.0, 3.0) == (2.0, 4.0)        # flat: a span of 2, as DataRange1d
    assert axis_limits(50.0, 50.0) == (45.0, 55.0)    # or of 20 % where that is wider
    assert axis_limits(0.0, 0.0) == (-1.0, 1.0)
    assert axis_limits(math.nan, math.nan) == (-1.0, 1.0)
    assert axis_limits(math.nan, math.nan, (0.0, 5.0)) == (0.0, 5.0)
    assert axis_limits(-math.inf, 1.0, (0.0, 5.0)) == (0.0, 5.0)


def test_axis_limits_are_kept_while_the_data_fill_them():
    shown = axis_limits(-1.0, 1.0)
    assert axis_limits(-0.6, 0.7, shown) == shown           # inside, and more than 40 % full
    assert axis_limits(-0.3, 0.3, shown) != shown           # a motion that decayed: zoom in
    assert axis_limits(-0.3, 0.3, shown)[1] < shown[1]
    assert axis_limits(-1.0, 3.0, shown)[1] >= 3.0          # data beyond: zoom out at once


@settings(max_examples=500, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False),
       st.floats(allow_nan=False, allow_infinity=False))
def test_axis_limits_hold_the_data_and_stay_put_for_the_same_data(first, second):
    low, high = min(first, second), max(first, second)
    start, end = axis_limits(low, high)
    assert math.isfinite(start) and math.isfinite(end)
    assert start < end and start <= low and high <= end
    if high - low > max(1e-9 * max(abs(low), abs(high)), 1e-300) and end - start < 1e308:
        # Padded to at most about twice the span, so the same data keep the limits (spans
        # that round to nothing, or whose step underflows, get a span of 2 instead).
        assert (high - low) >= KEEP_FRACTION * (end - start)
    assert axis_limits(low, high, (start, end)) == (start, end)


def test_a_flat_signal_with_rounding_noise_keeps_its_limits():
    # The energy of an undamped motion: constant to the last bits of its value.
    shown = axis_limits(50.0, 50.0)
    for noise in (1e-13, 3e-12, 7e-13):
        assert axis_limits(50.0 - noise, 50.0 + noise, shown) == shown


def test_the_trace_gives_the_extent_of_what_it_keeps():
    trace = Trace(window=1.0, points_per_second=10.0)   # 11 samples kept
    assert all(map(math.isnan, trace.extents()['position']))
    for k in range(30):   # wraps around twice: only the last 11 count
        trace.append(k * 100_000_000, float(k), -float(k), 0.0, math.nan if k == 29 else k)
    extents = trace.extents()
    assert extents['t'] == pytest.approx((1.9, 2.9))
    assert extents['position'] == (19.0, 29.0) and extents['velocity'] == (-29.0, -19.0)
    assert extents['energy'] == (19.0, 28.0)            # the NaN left out
    trace.clear()
    assert all(map(math.isnan, trace.extents()['t']))


def test_finite_extent_ignores_what_is_not_finite():
    assert finite_extent([3.0, math.nan, -2.0, math.inf]) == (-2.0, 3.0)
    assert all(map(math.isnan, finite_extent([math.nan, math.inf])))
    assert all(map(math.isnan, finite_extent([])))


class _Backend:
    """The viewer's side of a page (see sdof_ros.web.page), with no node behind it."""

    def __init__(self):
        self.trace = Trace()

    def view(self):
        return {'parameters': {'mass': 1.0, 'stiffness': 100.0, 'damping': 1.0},
                'summary': {}, 'timing': None, 'target': '/sdof_oscillator'}


def _motion(backend, page, seconds, amplitude, start=0.0):
    # A decaying swing at 200 samples a second, a frame asked for every 8 samples (25/s).
    for k in range(int(seconds * 200)):
        t = start + k / 200.0
        q = amplitude * math.exp(-0.1 * t) * math.cos(10.0 * t)
        backend.trace.append(int(round(t * 1e9)), q, -10.0 * q, 0.5 * q, 50.0 * q * q)
        if k % 8 == 0:
            page._request.tags = [page._request.tags[0] + 1]   # as the browser asks


def _limits(page, name):
    return page.ranges[name].start, page.ranges[name].end


def test_the_page_sets_its_axes_from_the_motion_it_shows():
    from bokeh.document import Document
    from sdof_ros.web.page import LivePage
    backend = _Backend()
    page = LivePage(Document(), backend)
    _motion(backend, page, 4.0, 1.0)
    assert _limits(page, 't') == (0.0, 10.0)       # the first window, until it is full
    _motion(backend, page, 11.0, 1.0, start=4.0)
    shown = page.source.data
    latest = shown['t'][-1]
    assert latest == pytest.approx(15.0, abs=0.05)    # up to the last frame asked for
    assert _limits(page, 't') == pytest.approx((latest - 10.0, latest))
    for name in ('position', 'velocity', 'force', 'energy'):
        start, end = _limits(page, name)
        low, high = min(shown[name]), max(shown[name])
        assert start <= low <= high <= end, name
        assert high - low >= KEEP_FRACTION * (end - start), name
    # A reset to a motion a hundred times smaller: the trace starts again, and the axes
    # close in on it rather than keep the old swing's limits.
    backend.trace.clear()
    _motion(backend, page, 1.0, 0.01)
    start, end = _limits(page, 'position')
    assert start <= min(page.source.data['position']) and max(page.source.data['position']) <= end
    assert end - start < 0.05
    assert _limits(page, 't') == (0.0, 10.0)


def test_model_quantities():
    assert stored_energy(2.0, 100.0, 0.1, 3.0) == pytest.approx(0.5 * 2 * 9 + 0.5 * 100 * 0.01)
    assert damping_for_ratio(1.0, 1.0, 100.0) == 20.0
    assert damping_for_ratio(0.05, 4.0, 25.0) == pytest.approx(1.0)
    with pytest.raises(ValueError, match='stiffness > 0'):
        damping_for_ratio(1.0, 1.0, 0.0)
    with pytest.raises(ValueError, match='finite'):
        damping_for_ratio(math.nan, 1.0, 1.0)
    assert pole_points(1.0, 100.0, 20.0) == {'real': [-10.0, -10.0], 'imag': [0.0, 0.0]}
    poles = pole_points(1.0, 100.0, 0.0)
    assert poles['real'] == [0.0, 0.0] and sorted(poles['imag']) == [-10.0, 10.0]
    with pytest.raises(ValueError):
        pole_points(-1.0, 100.0, 1.0)


def test_colours_and_the_diagnostics_summary():
    assert colour_of(CRITICALLY_DAMPED) != colour_of(UNDERDAMPED)
    assert colour_of(None) == colour_of('nonsense') == UNKNOWN_COLOUR
    summary = model_summary([('regime', 'underdamped'), ('natural_frequency', '10.0'),
                             ('damping_ratio', '0.05'), ('observed_damping_ratio', 'undefined'),
                             ('observed_natural_frequency', 'nan'), ('period', '0.6')])
    assert summary == {'regime': 'underdamped', 'natural_frequency': 10.0,
                       'damping_ratio': 0.05, 'observed_damping_ratio': None,
                       'observed_natural_frequency': None}


def _wait(probe, predicate, timeout=TIMEOUT):
    return probe.spin_until(predicate, timeout)


def _answer(probe, request):
    answers = []
    request(lambda accepted, text: answers.append((accepted, text)))
    assert _wait(probe, lambda: answers), 'no answer'
    return answers[0]


def test_the_viewer_forwards_controls_to_the_oscillator_and_reports_its_answers(launch, probe):
    from sdof_ros.nodes.viewer import Viewer
    launch('bringup', ros_arguments=['--params-file', DEFAULTS])
    viewer = Viewer(port=0, context=probe.context)
    probe.executor.add_node(viewer)
    try:
        assert _wait(probe, lambda: viewer.view()['parameters'].get('mass') == 1.0)
        assert _wait(probe, lambda: viewer.trace.count > 20), 'no state on the trace'
        assert _wait(probe, lambda: viewer.view()['summary'].get('regime') == UNDERDAMPED)

        accepted, text = _answer(probe, lambda done: viewer.set_parameters(
            {'damping': 20}, done))   # an int, as a page may send a whole number
        assert accepted, text
        assert _wait(probe, lambda: viewer.view()['parameters']['damping'] == 20.0)
        assert _wait(probe, lambda: viewer.view()['summary'].get('regime') == CRITICALLY_DAMPED)

        accepted, text = _answer(probe, lambda done: viewer.set_parameters({'mass': -1.0}, done))
        assert not accepted and text.startswith('mass: ') and 'minimum' in text, text
        assert probe.get_parameters('/sdof_oscillator', ['mass'])['mass'].double_value == 1.0

        accepted, text = _answer(probe, lambda done: viewer.set_parameters(
            {'excitation.type': 'chirp'}, done))
        assert not accepted and 'excitation.type' in text, text

        assert _answer(probe, lambda done: viewer.pause(True, done)) == (True, 'paused')
        assert _wait(probe, lambda: viewer.view()['timing'] == 'paused')
        assert _answer(probe, lambda done: viewer.pause(False, done)) == (True, 'running')
        accepted, text = _answer(probe, viewer.reset)
        assert accepted and text.startswith('reset to position'), text
        accepted, text = _answer(probe, lambda done: viewer.kick(0.5, done))
        assert accepted and '/sdof/impulse' in text, text
    finally:
        probe.executor.remove_node(viewer)
        viewer.destroy_node()


def test_the_viewer_serves_the_page_from_this_machine_only_and_stops_cleanly(launch, probe):
    first = launch('viewer', '--port', '0')
    assert _wait(probe, lambda: 'http://' in first.stdout), first.stderr
    url = re.search(r'http://\S+', first.stdout).group(0)
    assert url.startswith('http://127.0.0.1:')
    with urllib.request.urlopen(url, timeout=TIMEOUT) as response:
        page = response.read().decode()
    # Nothing from a CDN: every script comes from the viewer itself.
    sources = re.findall(r'<script[^>]*\bsrc="([^"]*)"', page)
    assert sources and all(source.startswith('/static/') for source in sources), sources
    assert not re.findall(r'https?://(?!127\.0\.0\.1)', page)
    with urllib.request.urlopen(url + sources[0].lstrip('/'), timeout=TIMEOUT) as response:
        assert response.status == 200 and len(response.read()) > 100_000

    port = url.rsplit(':', 1)[1].strip('/')
    second = launch('viewer', '--port', port)
    assert second.wait(timeout=TIMEOUT) == 2
    assert f'cannot serve the page on 127.0.0.1:{port}' in second.stderr, second.stderr
    assert first.interrupt() == 0
    assert 'Traceback' not in first.stderr + second.stderr, first.stderr + second.stderr
