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
Find the files parameters name: a path as given, or an example installed in the package's share.

Model files (model_file, simulate's model) are looked up in config/models, force tables
(excitation.table) in config/tables, both by the one rule of resolve_share_path.
"""

import os
import sys

from ament_index_python.packages import get_package_share_directory
from ament_index_python.packages import PackageNotFoundError

__all__ = ['MODELS_SUBDIRECTORY', 'resolve_model_path', 'resolve_share_path',
           'resolve_table_path', 'TABLES_SUBDIRECTORY']

MODELS_SUBDIRECTORY = os.path.join('config', 'models')
TABLES_SUBDIRECTORY = os.path.join('config', 'tables')


def resolve_share_path(path, subdirectory):
    """
    Return the file a path parameter names, trying the installed examples second.

    A path that exists (absolute, or relative to the working directory) is taken as it is;
    otherwise a relative one such as `lever.yaml` is looked up in share/sdof_ros/<subdirectory>,
    found through the ament index (AMENT_PREFIX_PATH) or, when that is unset, under the
    interpreter's prefix.

    Parameters
    ----------
    path : str
        The parameter's value; ``~`` is expanded.
    subdirectory : str
        Where the examples are installed under share/sdof_ros, such as MODELS_SUBDIRECTORY.

    Returns
    -------
    str
        The file to load; a name found nowhere is returned unchanged (after ``~``
        expansion), for the loader to report.

    """
    expanded = os.path.expanduser(path)
    if os.path.exists(expanded) or os.path.isabs(expanded):
        return expanded
    share = _share_directory()
    if share is None:
        return expanded
    candidate = os.path.join(share, subdirectory, expanded)
    return candidate if os.path.exists(candidate) else expanded


def resolve_model_path(path):
    """
    Return the file a model_file value names: as given, else an example in config/models.

    Parameters
    ----------
    path : str
        The model_file value, such as ``lever.yaml``; ``~`` is expanded.

    Returns
    -------
    str
        The file to load, as resolve_share_path finds it.

    """
    return resolve_share_path(path, MODELS_SUBDIRECTORY)


def resolve_table_path(path):
    """
    Return the file an excitation.table value names: as given, else an example in config/tables.

    Parameters
    ----------
    path : str
        The excitation.table value, such as ``hammer_blow.csv``; ``~`` is expanded.

    Returns
    -------
    str
        The file to load, as resolve_share_path finds it.

    """
    return resolve_share_path(path, TABLES_SUBDIRECTORY)


def _share_directory():
    """Return share/sdof_ros from the ament index, or beside this interpreter if none is set."""
    if os.environ.get('AMENT_PREFIX_PATH'):
        try:
            return get_package_share_directory('sdof_ros')
        except (PackageNotFoundError, ValueError):
            return None
    # A pip install into a virtual environment puts the share files under its prefix, and the
    # ROS PyPI wheels set no AMENT_PREFIX_PATH.
    candidate = os.path.join(sys.prefix, 'share', 'sdof_ros')
    return candidate if os.path.isdir(candidate) else None
