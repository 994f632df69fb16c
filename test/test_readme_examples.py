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
The README's examples, and those in the library's docstrings, run as doctests.

In the README every ```pycon block is an example; the blocks run in order in one namespace,
from the repository root (they load config/models from the source tree).
"""

import doctest
import importlib
from pathlib import Path
import pkgutil
import re

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / 'README.md'
# The ROS-free layers; the nodes' docstrings would need a ROS graph to run.
DOCUMENTED_PACKAGES = ('sdof_ros.physics', 'sdof_ros.analysis', 'sdof_ros.interface',
                       'sdof_ros.realtime', 'sdof_ros.display', 'sdof_ros.web', 'sdof_ros.tools')

_FENCE = re.compile(r'^```pycon\n(.*?)^```$', re.S | re.M)


def _run(test):
    """Run one DocTest; return (examples attempted, the report of the failures)."""
    report = []
    runner = doctest.DocTestRunner()
    runner.run(test, out=report.append)
    return runner.summarize(verbose=False), ''.join(report)


def _readme_doctest():
    text = README.read_text(encoding='utf-8')
    # Padding each block to its own line keeps the failure reports' line numbers the README's.
    source = [''] * text.count('\n')
    for match in _FENCE.finditer(text):
        first = text.count('\n', 0, match.start(1))
        for offset, line in enumerate(match.group(1).splitlines()):
            source[first + offset] = line
    return doctest.DocTestParser().get_doctest(
        '\n'.join(source), {'__name__': 'README'}, 'README.md', str(README), 0)


def test_using_it_from_code_has_examples():
    text = README.read_text(encoding='utf-8')
    section = text.split('## Using it from code\n', 1)[1].split('\n## ', 1)[0]
    assert len(_FENCE.findall(section)) >= 3
    imported = ' '.join(re.findall(r'^>>> from sdof_ros\.\w+ import (.*)$', section, re.M))
    for name in ('SdofSystem', 'characterize', 'ExactIntegrator', 'exact_response',
                 'load_model', 'fit_arx'):
        assert re.search(rf'\b{name}\b', imported), f'the examples do not show {name}'


def test_readme_examples(monkeypatch):
    monkeypatch.chdir(ROOT)
    test = _readme_doctest()
    assert len(test.examples) >= 20
    results, failures = _run(test)
    assert results.failed == 0, failures
    assert results.attempted == len(test.examples)


def _docstring_doctests():
    finder = doctest.DocTestFinder(exclude_empty=True)
    for package_name in DOCUMENTED_PACKAGES:
        package = importlib.import_module(package_name)
        modules = [package] + [importlib.import_module(info.name) for info in
                               pkgutil.walk_packages(package.__path__, package_name + '.')]
        for module in modules:
            for test in finder.find(module):
                if test.examples:
                    yield test


DOCSTRING_DOCTESTS = sorted(_docstring_doctests(), key=lambda test: test.name)


def test_the_library_has_docstring_examples():
    names = {test.name for test in DOCSTRING_DOCTESTS}
    assert {'sdof_ros.physics.integrator.ExactIntegrator',
            'sdof_ros.analysis.identification.fit_arx',
            'sdof_ros.interface.names.absolute'} <= names


@pytest.mark.parametrize('test', DOCSTRING_DOCTESTS, ids=lambda test: test.name)
def test_docstring_examples(test, monkeypatch):
    monkeypatch.chdir(ROOT)
    results, failures = _run(test)
    assert results.failed == 0, failures
    assert results.attempted == len(test.examples)
