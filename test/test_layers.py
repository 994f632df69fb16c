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
The layers: only sdof_ros.nodes loads ROS, and the library layers have a public API.

The import checks run in fresh interpreters, since this one may have loaded rclpy for other
tests. Modules are discovered with pkgutil, so a new module is covered without editing here.
"""

import importlib
import inspect
import json
import os
from pathlib import Path
import pkgutil
import re
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]

ROS_FREE_PACKAGES = ('sdof_ros.physics', 'sdof_ros.analysis', 'sdof_ros.interface',
                     'sdof_ros.realtime', 'sdof_ros.tools', 'sdof_ros.display',
                     'sdof_ros.web')
LIBRARY_PACKAGES = ('sdof_ros.physics', 'sdof_ros.analysis')

# What a ROS graph needs and a library user may not have: the client library, its helpers,
# launch, and the generated message packages the nodes use.
ROS_PACKAGES = ('rclpy', 'rpyutils', 'rosidl_parser', 'rosidl_runtime_py', 'launch',
                'launch_ros', 'builtin_interfaces', 'diagnostic_msgs', 'geometry_msgs',
                'rcl_interfaces', 'rosgraph_msgs', 'sensor_msgs', 'std_msgs', 'std_srvs',
                'visualization_msgs')

# Imports the modules, then every module of the packages, and, given a directory, runs the
# tools' cores there; prints as JSON what it imported, the tools' exit statuses and the ROS
# modules loaded by then.
PROBE = """
import contextlib
import importlib
import io
import json
import pkgutil
import sys

request = json.loads(sys.argv[1])
imported = []
for module_name in request['modules']:
    importlib.import_module(module_name)
    imported.append(module_name)
for package_name in request['packages']:
    package = importlib.import_module(package_name)
    imported.append(package_name)
    for info in pkgutil.walk_packages(package.__path__, package_name + '.'):
        importlib.import_module(info.name)
        imported.append(info.name)
exits = {}
if request['tools_directory']:
    from sdof_ros.tools import analyze, describe, simulate
    bag = request['tools_directory'] + '/bag'
    figure = request['tools_directory'] + '/analysis.png'
    output = io.StringIO()
    with contextlib.redirect_stdout(output), contextlib.redirect_stderr(output):
        exits['describe'] = describe.main(['config/models/lever.yaml', '--json'])
        exits['simulate'] = simulate.main([
            'config/models/lever.yaml', '--initial-position', '0.1', '--duration', '2',
            '--rate', '200', '--output', bag])
        exits['analyze'] = analyze.main([bag, '--quiet', '--json', '--plot', figure])
loaded = sorted(name for name in sys.modules
                if name.split('.')[0] in request['ros_packages'])
print(json.dumps({'imported': imported, 'loaded': loaded, 'exits': exits}))
"""


def probe(packages, modules=(), tools_directory=''):
    """Run PROBE in a fresh interpreter with this one's environment (PYTHONPATH included)."""
    request = {'modules': list(modules), 'packages': list(packages),
               'tools_directory': str(tools_directory), 'ros_packages': list(ROS_PACKAGES)}
    result = subprocess.run([sys.executable, '-c', PROBE, json.dumps(request)], cwd=ROOT,
                            env=os.environ, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout.splitlines()[-1])


def test_library_layers_and_tools_never_load_ros(tmp_path):
    report = probe(ROS_FREE_PACKAGES, modules=('sdof_ros', 'sdof_ros.entry_points'),
                   tools_directory=tmp_path)
    assert report['loaded'] == []
    for package in ROS_FREE_PACKAGES:
        modules = [name for name in report['imported'] if name.startswith(package + '.')]
        assert modules, f'{package} has no modules: the walk found nothing to check'
    assert {'sdof_ros.physics.integrator', 'sdof_ros.analysis.bag', 'sdof_ros.analysis.plot',
            'sdof_ros.interface.parameters', 'sdof_ros.tools.analyze'} <= set(report['imported'])
    # Reading and writing bags (rosbags) and the figure (matplotlib) happen only when run.
    assert report['exits'] == {'describe': 0, 'simulate': 0, 'analyze': 0}
    assert (tmp_path / 'analysis.png').stat().st_size > 0


def test_nodes_do_load_rclpy():
    # The same probe on the ROS shell: proves the check above can see rclpy.
    report = probe(('sdof_ros.nodes',))
    assert 'sdof_ros.nodes.oscillator' in report['imported']
    assert 'rclpy' in report['loaded']
    assert 'sensor_msgs.msg' in report['loaded']


def _modules(package_name):
    package = importlib.import_module(package_name)
    return [importlib.import_module(info.name)
            for info in pkgutil.walk_packages(package.__path__, package_name + '.')]


LIBRARY_MODULES = [module for package in LIBRARY_PACKAGES for module in _modules(package)]
# Every module of the package, the ROS shell included, for the docstring check.
ALL_MODULES = [module for package in ROS_FREE_PACKAGES + ('sdof_ros.nodes',)
               for module in _modules(package)]


def _defined_here(module):
    """Return the public classes and functions a module defines (not those it imports)."""
    return {name: value for name, value in vars(module).items()
            if not name.startswith('_') and (inspect.isclass(value) or inspect.isfunction(value))
            and value.__module__ == module.__name__}


@pytest.mark.parametrize('module', LIBRARY_MODULES, ids=lambda module: module.__name__)
def test_all_lists_the_public_names(module):
    names = getattr(module, '__all__', None)
    assert names is not None, f'{module.__name__} has no __all__'
    assert len(set(names)) == len(names), f'{module.__name__}.__all__ repeats a name'
    missing = [name for name in names if not hasattr(module, name)]
    assert not missing, f'{module.__name__}.__all__ names what it does not have: {missing}'
    private = [name for name in names if name.startswith('_')]
    assert not private, f'{module.__name__}.__all__ lists private names: {private}'
    unlisted = sorted(set(_defined_here(module)) - set(names))
    assert not unlisted, f'{module.__name__} defines public {unlisted}, not in __all__'


@pytest.mark.parametrize('package_name', LIBRARY_PACKAGES)
def test_subpackage_reexports_are_the_modules_objects(package_name):
    package = importlib.import_module(package_name)
    assert package.__all__, f'{package_name} re-exports nothing'
    for name in package.__all__:
        value = getattr(package, name)
        home = inspect.getmodule(value)
        if home is not None and home is not package:
            assert getattr(home, name) is value
            assert name in home.__all__, f'{package_name}.{name} is not public in {home}'


def _section(docstring, title):
    """Return the body of a numpy-style section ('' if the docstring has none)."""
    match = re.search(rf'^\s*{title}\n\s*-{{{len(title)}}}\n(.*?)(?=^\s*\w[\w ]*\n\s*-+\n|\Z)',
                      docstring, re.S | re.M)
    return match.group(1) if match else ''


def _undocumented_parameters(function, docstring, skip_first=False):
    parameters = list(inspect.signature(function).parameters.values())
    if skip_first:
        parameters = parameters[1:]
    names = [p.name for p in parameters if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    section = _section(docstring, 'Parameters')
    return [name for name in names if not re.search(rf'\b{name}\b', section)]


def _public_api(module):
    """Yield (qualified name, docstring, parameters missing from its Parameters section)."""
    public = getattr(module, '__all__', None) or sorted(_defined_here(module))
    for name in public:
        value = getattr(module, name)
        if inspect.getmodule(value) is not module:
            continue
        if inspect.isfunction(value):
            doc = inspect.getdoc(value) or ''
            yield name, doc, _undocumented_parameters(value, doc)
        elif inspect.isclass(value):
            doc = inspect.getdoc(value) or ''
            missing = []
            if not issubclass(value, BaseException):
                missing = _undocumented_parameters(value, doc)
            yield name, doc, missing
            for attribute, member in vars(value).items():
                if attribute.startswith('_'):
                    continue
                if isinstance(member, property):
                    yield f'{name}.{attribute}', inspect.getdoc(member) or '', []
                elif isinstance(member, (classmethod, staticmethod)):
                    doc = inspect.getdoc(member.__func__) or ''
                    yield (f'{name}.{attribute}', doc, _undocumented_parameters(
                        member.__func__, doc, skip_first=isinstance(member, classmethod)))
                elif inspect.isfunction(member):
                    doc = inspect.getdoc(member) or ''
                    yield (f'{name}.{attribute}', doc,
                           _undocumented_parameters(member, doc, skip_first=True))


@pytest.mark.parametrize('module', ALL_MODULES, ids=lambda module: module.__name__)
def test_public_functions_and_classes_have_numpy_docstrings(module):
    undocumented, unlisted = [], {}
    for name, doc, missing in _public_api(module):
        if not doc:
            undocumented.append(name)
        if missing:
            unlisted[name] = missing
    assert not undocumented, f'{module.__name__}: no docstring on {undocumented}'
    assert not unlisted, f'{module.__name__}: not in the Parameters section: {unlisted}'
