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

"""The live page in a real browser: headless Chromium driven by selenium, against real nodes."""

import os
from pathlib import Path
import re
import shutil
import time

import pytest

ROOT = Path(__file__).resolve().parents[1]
DEFAULTS = str(ROOT / 'config' / 'default.yaml')
CHROMIUM = next(filter(None, map(shutil.which, ('chromium', 'chromium-browser'))), None)
CHROMEDRIVER = shutil.which('chromedriver')
try:
    import selenium  # noqa: F401
except ImportError:
    selenium = None
if CHROMIUM is None or CHROMEDRIVER is None or selenium is None:
    pytest.skip('no Chromium: browser tests skipped (apt-get install chromium chromium-driver; '
                'pip install selenium)', allow_module_level=True)

from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.keys import Keys  # noqa: E402

# The screenshot is copied here too when set (CI keeps it with the test output).
SCREENSHOT_DIRECTORY = os.environ.get('SDOF_SCREENSHOT_DIR')
# A page on a busy 2-core machine takes a while; every wait is for a condition, not a time.
TIMEOUT = 60.0


# Bokeh 3 draws every widget and layout in a shadow root of its own: the input (or button) of
# a widget is found by walking them.
FIND_INPUT = """
const find = (root) => {
  const host = root.querySelector(arguments[0]);
  if (host) { return host.shadowRoot.querySelector(arguments[1]); }
  for (const element of root.querySelectorAll('*')) {
    if (element.shadowRoot) {
      const found = find(element.shadowRoot);
      if (found) { return found; }
    }
  }
  return null;
};
return find(document);
"""


def _model(name, attribute):
    return (f'const m = Bokeh.documents.length ? Bokeh.documents[0].get_model_by_name('
            f'"{name}") : null; return m ? m.{attribute} : null;')


class Page:
    """Headless Chromium on the viewer's page."""

    def __init__(self, url, directory):
        options = Options()
        options.binary_location = CHROMIUM
        for argument in ('--headless=new', '--no-sandbox', '--disable-dev-shm-usage',
                         '--window-size=1400,1000', f'--user-data-dir={directory}/chromium'):
            options.add_argument(argument)
        # The driver found on PATH, never one selenium would download.
        self.driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
        self.driver.get(url)

    def run(self, script):
        return self.driver.execute_script(script)

    def wait_for(self, predicate, timeout=TIMEOUT):
        deadline = time.monotonic() + timeout
        while True:
            value = predicate()
            if value or time.monotonic() > deadline:
                return value
            time.sleep(0.1)

    def latest_time(self):
        return self.run('const s = Bokeh.documents.length ? Bokeh.documents[0]'
                        '.get_model_by_name("trace") : null; return s && s.data.t.length ? '
                        's.data.t[s.data.t.length - 1] : null;')

    def text(self, name):
        return self.run(_model(name, 'text')) or ''

    def type_into(self, name, value):
        """Type a value into an input of the page and press Enter, as a person would."""
        field = self.driver.execute_script(FIND_INPUT, f'.sdof-{name}', 'input')
        assert field is not None, f'no input sdof-{name} on the page'
        # Emptied first, as a person selecting the old text would (send_keys puts the caret at
        # the end of it).
        self.driver.execute_script("arguments[0].value = '';", field)
        field.send_keys(str(value), Keys.ENTER)

    def click(self, name):
        button = self.driver.execute_script(FIND_INPUT, f'.sdof-{name}', 'button')
        assert button is not None, f'no button sdof-{name} on the page'
        button.click()

    def close(self):
        self.driver.quit()


@pytest.fixture
def page(launch, probe, tmp_path):
    bringup = launch('bringup', ros_arguments=['--params-file', DEFAULTS])
    viewer = launch('viewer', '--port', '0')
    assert probe.spin_until(lambda: 'http://' in viewer.stdout, TIMEOUT), viewer.stderr
    url = re.search(r'http://\S+', viewer.stdout).group(0)
    opened = Page(url, tmp_path)
    opened.url = url
    try:
        yield opened
    finally:
        opened.close()
        assert 'Traceback' not in viewer.stderr, viewer.stderr
        assert 'Traceback' not in bringup.stderr, bringup.stderr


def _regime_on_diagnostics(probe, wanted):
    from diagnostic_msgs.msg import DiagnosticArray
    seen = []

    def on_diagnostics(message):
        for status in message.status:
            if status.name == 'sdof: /sdof_oscillator':
                seen.extend(pair.value for pair in status.values if pair.key == 'regime')

    subscription = probe.node.create_subscription(DiagnosticArray, '/diagnostics',
                                                  on_diagnostics, 10)
    try:
        return probe.spin_until(lambda: seen and seen[-1] == wanted, TIMEOUT), seen[-1:]
    finally:
        probe.node.destroy_subscription(subscription)


def test_the_page_follows_and_controls_the_oscillator(page, probe, tmp_path, record_property):
    # The plot advances: the newest time on the page grows.
    first = page.wait_for(page.latest_time)
    assert first is not None, 'no data on the page'
    assert page.wait_for(lambda: (page.latest_time() or 0.0) > first + 0.5)
    # The shortcut past BokehJS's per-paint style reads is in place (see page._BOKEH_SHIM): a
    # Bokeh without the members it replaces fails here rather than quietly drawing slower.
    assert page.run('return window.sdof_bokeh_shim;') is True
    # Frames drawn are counted, and the axes the server sets show the newest motion: the
    # time axis ends at or after the newest time, the position axis holds every q shown.
    frames = page.run('return window.sdof_frames;')
    assert page.wait_for(lambda: page.run('return window.sdof_frames;') > frames + 5)
    # A range's start and end are two messages, and the data a third: a snapshot taken
    # between them is asked for again.
    snapshot = ('const d = Bokeh.documents[0]; const s = d.get_model_by_name("trace"); '
                'const t = d.get_model_by_name("range_t"); '
                'const q = d.get_model_by_name("range_position"); '
                'return [s.data.t[s.data.t.length - 1], Math.min(...s.data.position), '
                'Math.max(...s.data.position), t.start, t.end, q.start, q.end];')

    def consistent():
        latest, low, high, t_start, t_end, q_start, q_end = page.run(snapshot)
        return (t_end - t_start == pytest.approx(10.0) and t_start <= latest <= t_end
                and q_start <= low <= high <= q_end)

    assert page.wait_for(consistent), page.run(snapshot)
    assert page.wait_for(lambda: 'underdamped' in page.text('regime')), page.text('regime')

    # Critical damping for m = 1, k = 100: c = 2 sqrt(k m) = 20, typed into the page.
    page.type_into('input_damping', '20')
    assert page.wait_for(lambda: 'critically_damped' in page.text('regime')), (
        page.text('regime'), page.text('message'))
    found, last = _regime_on_diagnostics(probe, 'critically_damped')
    assert found, last
    # The inputs follow the node's parameter events, which may come after the regime.
    ratio = _model('input_damping_ratio', 'value')
    assert page.wait_for(lambda: page.run(ratio) == pytest.approx(1.0)), page.run(ratio)

    # A negative mass: the node's reason on the page, and nothing changed.
    page.type_into('input_mass', '-1')
    assert page.wait_for(lambda: 'rejected' in page.text('message')), page.text('message')
    message = page.text('message')
    assert 'mass' in message and '0' in message, message
    assert page.wait_for(lambda: page.run(_model('input_mass', 'value')) == 1.0)
    values = probe.get_parameters('/sdof_oscillator', ['mass', 'damping'])
    assert (values['mass'].double_value, values['damping'].double_value) == (1.0, 20.0)

    # A second viewer at the same time sees the same oscillator; a kick from it moves the
    # motion both pages show.
    second = Page(page.url, tmp_path / 'second')
    try:
        assert second.wait_for(lambda: 'critically_damped' in second.text('regime'))
        assert second.wait_for(lambda: second.run(_model('input_damping', 'value')) == 20.0)
        second.click('kick')
        assert second.wait_for(lambda: 'kick' in second.text('message')), second.text('message')
        fastest = ('const v = Bokeh.documents[0].get_model_by_name("trace").data.velocity; '
                   'return Math.max(...v.slice(-200));')
        # A kick of 0.5 N s on 1 kg: dq/dt jumps by 0.5 m/s, from a motion nearly at rest.
        assert page.wait_for(lambda: page.run(fastest) > 0.4), page.run(fastest)
        assert second.wait_for(lambda: second.run(fastest) > 0.4)
    finally:
        second.close()

    screenshot = tmp_path / 'live_page.png'
    assert page.driver.save_screenshot(str(screenshot)), 'no screenshot'
    if SCREENSHOT_DIRECTORY:
        Path(SCREENSHOT_DIRECTORY).mkdir(parents=True, exist_ok=True)
        shutil.copy(screenshot, Path(SCREENSHOT_DIRECTORY) / screenshot.name)
    record_property('screenshot', str(screenshot))
    print(f'screenshot of the live page: {screenshot}')
