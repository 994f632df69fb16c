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
The live page: one Bokeh document per browser session, fed by a backend.

The backend is what the viewer node offers (see sdof_ros.nodes.viewer.Viewer); any object
with these members serves:

- ``trace``: a :class:`sdof_ros.web.live.Trace` of the motion;
- ``view()``: a dict with 'parameters' ({name: value} of the oscillator as last known),
  'summary' (:func:`sdof_ros.web.live.model_summary` of its diagnostics), 'timing' (the
  message of its timing status, such as 'paused', or None) and 'target' (its name);
- ``set_parameters(changes, done)``, ``reset(done)``, ``pause(paused, done)`` and
  ``kick(impulse, done)``: requests to the node, each answered later, on any thread, by
  ``done(accepted, text)``.
"""

import html
import math

from bokeh.layouts import column
from bokeh.layouts import row
from bokeh.models import Button
from bokeh.models import ColumnDataSource
from bokeh.models import CustomJS
from bokeh.models import Div
from bokeh.models import NumericInput
from bokeh.models import Range1d
from bokeh.models import Select
from bokeh.models import Span
from bokeh.models import Toggle
from bokeh.plotting import figure

from sdof_ros.physics.excitation import EXCITATION_TYPES
from sdof_ros.web.live import axis_limits
from sdof_ros.web.live import colour_of
from sdof_ros.web.live import COLUMNS
from sdof_ros.web.live import damping_for_ratio
from sdof_ros.web.live import pole_points
from sdof_ros.web.live import time_limits

__all__ = ['CONTROLLED', 'FRAME_PERIOD', 'LivePage']

# 25 frames/s: above the 20 asked for, with room for a frame that comes late.
FRAME_PERIOD = 0.04  # s
# The browser asks for each frame in an animation frame, one period after the last ask, once
# that one is answered; the server answers (done) ahead of the frame's changes, so that the
# next frame is computed while this one is drawn. A busy browser reads the answer only after
# drawing, so at most one frame waits for it instead of a queue it can never catch up with
# (a page that stops answering); a hidden one has no animation frames and asks for none. The
# asks keep to a grid of periods, which the browser's animation frames round to the nearest
# (half a frame early at most), so that the frames come at 1 / period on average; a browser
# that fell more than a period behind starts the grid again from now. A request lost on the
# way is asked again after STALL_TIMEOUT, by a page that is visible. window.sdof_frames
# counts the animation frames that showed new motion: the frames the page drew.
_PACING = """
if (window.sdof_pacing === undefined) {
  window.sdof_pacing = true;
  window.sdof_frames = 0;
  let answered = true;
  let due = 0;
  let last_tick = null;
  let shown = null;
  const ask = () => {
    answered = false;
    window.sdof_asked_at = performance.now();
    request.tags = [(request.tags[0] || 0) + 1];
  };
  window.sdof_next_frame = () => { answered = true; };
  const tick = (now) => {
    const slack = last_tick === null ? 0 : (now - last_tick) / 2;
    last_tick = now;
    if (answered && now >= due - slack) {
      due = (now - due > period ? now : due) + period;
      ask();
    }
    const times = source.get_column('t');
    const latest = times && times.length ? times[times.length - 1] : null;
    if (latest !== shown) {
      shown = latest;
      window.sdof_frames += 1;
    }
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
  setInterval(() => {
    const lost = performance.now() - window.sdof_asked_at > stall;
    if (lost && document.visibilityState === 'visible') { ask(); }
  }, stall);
}
"""
STALL_TIMEOUT = 2.0  # s
# Two costs of BokehJS 3.9 at every paint, which this page does not need (docs/benchmarks.md:
# without this, 19-20 frames/s against 24 on the same host). Every visual property (a line's
# colour, a tick label's font...) is read through getComputedStyle first, in case a --bk-* CSS
# variable overrides it (bokeh/bokeh#15286); and every renderer writes its position into a
# style sheet even when it did not move, which makes the browser work out the styles again before
# the next of those reads. The page defines no --bk-* variable, nor does Bokeh's own CSS,
# so those reads give '' (unset) here: they are answered so without asking the browser, and a
# style sheet is written only when its text changes. Only for BokehJS 3.9, whose code this
# was checked against (requirements.txt pins it): with another the page runs without the
# shortcut, window.sdof_bokeh_shim says so, and the browser test fails until it is checked.
_BOKEH_SHIM = """
try {
  const visual = Bokeh.require('core/visuals/visual').VisualProperties.prototype;
  const sheet = Bokeh.require('core/dom').InlineStyleSheet.prototype;
  if (Bokeh.version.startsWith('3.9.') && typeof visual._get_css_value === 'function'
      && typeof sheet._update === 'function') {
    visual._get_css_value = function(name) { return ''; };
    const update = sheet._update;
    sheet._update = function(css) {
      if (this.el.textContent !== css) { update.call(this, css); }
    };
    window.sdof_bokeh_shim = true;
  } else {
    window.sdof_bokeh_shim = false;
  }
} catch (error) {
  window.sdof_bokeh_shim = false;
}
"""
# The oscillator's parameters the page sets, with their input's label.
CONTROLLED = {
    'mass': 'mass m (kg)', 'stiffness': 'stiffness k (N/m)', 'damping': 'damping c (N s/m)',
    'excitation.type': 'excitation', 'excitation.amplitude': 'amplitude (N)',
    'excitation.frequency': 'frequency (Hz)',
}
DEFAULT_KICK = 0.5  # N s
# A fixed border for the y axis, so that tick labels of another width do not lay the page out
# again at every frame. The ranges of the motion's plots are the server's (see _show_ranges),
# so they have no pan or zoom.
_PLOT = {'height': 180, 'sizing_mode': 'stretch_width', 'tools': 'save',
         'output_backend': 'canvas', 'min_border_left': 70}
# The quantities plotted against t, with their axis label and colour.
_TRACES = (('position', 'q (m)', '#1565c0'), ('velocity', 'dq/dt (m/s)', '#2e7d32'),
           ('force', 'force (N)', '#6a1b9a'))


def _named(name):
    # The CSS class is on the widget's element in the page, for a browser test to find.
    return {'name': name, 'css_classes': [f'sdof-{name}']}


def _same(first, second):
    if first is None or second is None:
        return first is second
    if isinstance(first, str) or isinstance(second, str):
        return first == second
    return math.isclose(first, second, rel_tol=1e-12, abs_tol=1e-300)


def _number(value):
    return '–' if value is None else f'{value:.6g}'


def _badge(label, value):
    return (f'<span style="font-weight:bold">{label}</span> '
            f'<span class="sdof-{label}" style="background:{colour_of(value)};color:white;'
            f'padding:2px 8px;border-radius:4px">{html.escape(str(value or "unknown"))}'
            '</span>')


class LivePage:
    """
    The plots and controls of one browser session, refreshed up to every FRAME_PERIOD.

    Parameters
    ----------
    document : bokeh.document.Document
        The session's document; the page adds its layout and its frame callbacks.
    backend : object
        The viewer node's side (see the module's docstring).
    frame_period : float
        Seconds between frames at most (the browser asks for each).

    """

    def __init__(self, document, backend, frame_period=FRAME_PERIOD):
        self._document = document
        self._backend = backend
        self._token = None
        self._shown = {}          # what was last put on the page, so unchanged text is not sent
        self._pending = set()     # parameters asked for and not answered: not synced meanwhile
        self._parameters = {}
        self.source = ColumnDataSource({name: [] for name in COLUMNS}, name='trace')
        self.poles = ColumnDataSource({'real': [], 'imag': []}, name='poles')
        self._inputs = {}
        plots = self._plots()
        controls = self._controls()
        # Fixed sizes: a text that changes then never lays the page out again.
        self.regime = Div(name='regime', text=_badge('regime', None), width=280, height=30)
        self.stability = Div(name='stability', text=_badge('stability', None), width=320,
                             height=30)
        self.identification = Div(name='identification', width=260, height=160)
        self.clock = Div(name='time', text='t = –', width=120, height=30)
        self.message = Div(name='message', text='', width=320)
        # Plain models, outside the layout: a change of a layout's property lays the page out.
        self._request = ColumnDataSource(name='frame_request', tags=[0])
        self._done = ColumnDataSource(name='frame_done', tags=[0])
        header = row(Div(text='<h2 style="margin:0">sdof live</h2>'), self.clock, self.regime,
                     self.stability, sizing_mode='stretch_width')
        document.add_root(column(
            header, row(column(*controls, self.message, width=340),
                        column(*plots[:3], sizing_mode='stretch_width'),
                        sizing_mode='stretch_width'),
            row(*plots[3:], self.identification, sizing_mode='stretch_width'),
            sizing_mode='stretch_width'))
        document.add_root(self._request)
        document.add_root(self._done)
        document.title = f'sdof live: {backend.view()["target"]}'
        self._frame()
        # Each frame is asked for by the browser (see _PACING): a request is answered by a
        # frame, whose end the browser sees as a change of done.tags.
        self._request.on_change('tags', lambda attr, old, new: self._answer_frame())
        self._done.js_on_change('tags', CustomJS(code='window.sdof_next_frame()'))
        document.js_on_event('document_ready', CustomJS(
            args={'request': self._request, 'source': self.source,
                  'period': frame_period * 1000.0,
                  'stall': STALL_TIMEOUT * 1000.0}, code=_BOKEH_SHIM + _PACING))

    def _plots(self):
        # Ranges set by the server with each frame's data, rather than DataRange1d's: those
        # the browser works out at each paint, which paints some plots again and sends the new
        # ranges back to the server, a message each way per frame.
        self.ranges = {
            name: Range1d(*(time_limits(None, self._backend.trace.window) if name == 't'
                            else axis_limits(math.nan, math.nan)), name=f'range_{name}')
            for name in COLUMNS}
        plots = []
        for name, label, colour in _TRACES:
            plot = figure(x_range=self.ranges['t'], y_range=self.ranges[name],
                          y_axis_label=label, name=f'plot_{name}', **_PLOT)
            # One pixel wide, as every line of the page: a browser drawing without a GPU
            # strokes a wider line as a path to fill, which cost a frame 15 ms against 6.
            plot.line('t', name, source=self.source, color=colour, line_width=1)
            plots.append(plot)
        # One time axis under the three, as on a scope.
        for plot in plots[:-1]:
            plot.xaxis.visible = False
        plots[-1].xaxis.axis_label = 't (s)'
        phase = figure(title='phase portrait', x_axis_label='q (m)', y_axis_label='dq/dt (m/s)',
                       x_range=self.ranges['position'], y_range=self.ranges['velocity'],
                       name='plot_phase', **{**_PLOT, 'height': 280})
        phase.line('position', 'velocity', source=self.source, color='#1565c0')
        energy = figure(title='stored energy', x_range=self.ranges['t'],
                        y_range=self.ranges['energy'], x_axis_label='t (s)',
                        y_axis_label='E = m v²/2 + k q²/2 (J)', name='plot_energy',
                        **{**_PLOT, 'height': 280})
        energy.line('t', 'energy', source=self.source, color='#ef6c00', line_width=1)
        poles = figure(title='poles (s-plane)', x_axis_label='Re s (1/s)',
                       y_axis_label='Im s (rad/s)', name='plot_poles',
                       **{**_PLOT, 'height': 280, 'tools': 'pan,wheel_zoom,reset,save'})
        poles.add_layout(Span(location=0, dimension='height', line_color='#9e9e9e'))
        poles.add_layout(Span(location=0, dimension='width', line_color='#9e9e9e'))
        poles.scatter('real', 'imag', source=self.poles, marker='x', size=14, line_width=3,
                      color='#c62828')
        return plots + [phase, energy, poles]

    def _controls(self):
        for name in ('mass', 'stiffness', 'damping'):
            self._inputs[name] = NumericInput(title=CONTROLLED[name], mode='float',
                                              **_named(f'input_{name}'))
        self.ratio = NumericInput(title='damping ratio ζ (sets c = 2ζ√(km))', mode='float',
                                  **_named('input_damping_ratio'))
        self._inputs['excitation.type'] = Select(
            title=CONTROLLED['excitation.type'], options=list(EXCITATION_TYPES),
            **_named('input_excitation_type'))
        for name in ('excitation.amplitude', 'excitation.frequency'):
            self._inputs[name] = NumericInput(title=CONTROLLED[name], mode='float',
                                              **_named('input_' + name.replace('.', '_')))
        for name, widget in self._inputs.items():
            widget.on_change('value', lambda attr, old, new, name=name:
                             self._on_input(name, new))
        self.ratio.on_change('value', lambda attr, old, new: self._on_ratio(new))
        self.reset = Button(label='reset', **_named('reset'))
        self.reset.on_click(lambda: self._backend.reset(self._answer('reset')))
        self.pause = Toggle(label='pause', **_named('pause'))
        self.pause.on_change('active', lambda attr, old, new: self._on_pause(new))
        self.kick_size = NumericInput(title='kick impulse (N s)', value=DEFAULT_KICK,
                                      mode='float', **_named('input_kick'))
        self.kick = Button(label='kick', **_named('kick'))
        self.kick.on_click(self._on_kick)
        return [*(self._inputs[name] for name in ('mass', 'stiffness', 'damping')), self.ratio,
                *(self._inputs[name] for name in ('excitation.type', 'excitation.amplitude',
                                                  'excitation.frequency')),
                row(self.reset, self.pause), row(self.kick_size, self.kick)]

    # The answers come on the node's thread; a document is changed only on its own.
    def _answer(self, what, name=None):
        def done(accepted, text):
            self._document.add_next_tick_callback(
                lambda: self._show_answer(what, name, accepted, text))
        return done

    def _show_answer(self, what, name, accepted, text):
        self._pending.discard(name)
        colour = '#2e7d32' if accepted else '#c62828'
        verdict = 'done' if accepted else 'rejected'
        self.message.text = (f'<div class="sdof-answer" style="color:{colour}"><b>{what}: '
                             f'{verdict}</b> {html.escape(text)}</div>')
        if not accepted and name is not None:
            self._sync_inputs(force=True)

    def _on_input(self, name, value):
        if value is None or _same(value, self._parameters.get(name)):
            return   # the page showing the node's value, not a request
        self._pending.add(name)
        self._backend.set_parameters({name: value}, self._answer(f'{name} = {value!r}', name))

    def _on_ratio(self, value):
        if value is None or _same(value, self._ratio()):
            return
        try:
            damping = damping_for_ratio(value, self._parameters.get('mass'),
                                        self._parameters.get('stiffness'))
        except (TypeError, ValueError) as error:
            self._show_answer(f'damping ratio = {value!r}', 'damping', False, str(error))
            return
        self._pending.add('damping')
        self._backend.set_parameters(
            {'damping': damping},
            self._answer(f'damping ratio = {value!r} (damping = {damping!r})', 'damping'))

    def _on_pause(self, paused):
        if paused == self._shown.get('paused'):
            return
        self._backend.pause(paused, self._answer('pause' if paused else 'resume'))

    def _on_kick(self):
        size = self.kick_size.value
        if size is None:
            self._show_answer('kick', None, False, 'no impulse given')
            return
        self._backend.kick(size, self._answer(f'kick of {size!r} N s'))

    def _ratio(self):
        values = self._parameters
        try:
            return values['damping'] / (2.0 * math.sqrt(values['stiffness'] * values['mass']))
        except (KeyError, TypeError, ValueError, ZeroDivisionError):
            return None

    def _sync_inputs(self, force=False):
        for name, widget in self._inputs.items():
            value = self._parameters.get(name)
            if (force or name not in self._pending) and not _same(widget.value, value):
                widget.value = value
        ratio = self._ratio()
        if (force or 'damping' not in self._pending) and not _same(self.ratio.value, ratio):
            self.ratio.value = ratio

    def _set_text(self, widget, key, text):
        if self._shown.get(key) != text:
            self._shown[key] = text
            widget.text = text

    def _show_ranges(self):
        # From the trace, which holds what the page shows once this frame's data are on it,
        # and perhaps a few samples more: the axes then hold those too.
        trace = self._backend.trace
        extents = trace.extents()
        latest = extents['t'][1]
        limits = {'t': time_limits(latest if math.isfinite(latest) else None, trace.window)}
        for name in COLUMNS[1:]:
            limits[name] = axis_limits(*extents[name],
                                       (self.ranges[name].start, self.ranges[name].end))
        for name, (start, end) in limits.items():
            if (self.ranges[name].start, self.ranges[name].end) != (start, end):
                self.ranges[name].update(start=start, end=end)

    def _answer_frame(self):
        # Each change is a message of its own: the answer goes first (see _PACING).
        self._done.tags = list(self._request.tags)
        self._frame()

    def _frame(self):
        data, self._token, complete = self._backend.trace.since(self._token)
        if complete or data['t']:
            # Each change is a message of its own: the axes go ahead of the data they are set
            # for, so that the newest points are not drawn beyond them.
            self._show_ranges()
        if complete:
            self.source.data = data
        elif data['t']:
            self.source.stream(data, rollover=self._backend.trace.capacity)
        if data['t']:
            # Whole half seconds: each new text costs the browser a layout of the page.
            latest = math.floor(data['t'][-1] * 2.0) / 2.0
            self._set_text(self.clock, 'time', f'<b>t = {latest:.1f} s</b>')
        view = self._backend.view()
        parameters = view['parameters']
        coefficients = tuple(parameters.get(name) for name in ('mass', 'stiffness', 'damping'))
        if parameters != self._parameters:
            self._parameters = dict(parameters)
            self._sync_inputs()
        if coefficients != self._shown.get('coefficients'):
            self._shown['coefficients'] = coefficients
            try:
                self.poles.data = pole_points(*coefficients)
            except (TypeError, ValueError):
                self.poles.data = {'real': [], 'imag': []}
        summary = view['summary']
        self._set_text(self.regime, 'regime', _badge('regime', summary.get('regime')))
        self._set_text(self.stability, 'stability', _badge('stability', summary.get('stability')))
        self._set_text(self.identification, 'identification', _identification(summary))
        paused = view['timing'] == 'paused'
        if self._shown.get('paused') != paused:
            self._shown['paused'] = paused
            self.pause.active = paused
            self.pause.label = 'resume' if paused else 'pause'


def _identification(summary):
    rows = [('ω<sub>n</sub> (rad/s)', 'natural_frequency'), ('ζ', 'damping_ratio')]
    cells = ''.join(
        f'<tr><td>{label}</td><td class="sdof-model-{key}">{_number(summary.get(key))}</td>'
        f'<td class="sdof-observed-{key}">{_number(summary.get("observed_" + key))}</td></tr>'
        for label, key in rows)
    observed = summary.get('observed_regime')
    note = '' if observed is None else f'<p>observed motion: {html.escape(observed)}</p>'
    return ('<table style="border-collapse:collapse" cellpadding="4"><tr><th></th><th>model'
            '</th><th>observed</th></tr>' + cells + '</table>' + note)
