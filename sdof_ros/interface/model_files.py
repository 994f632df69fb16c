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

"""Find model files: a path as given, or an example installed in the package's share."""

import os
import sys

from ament_index_python.packages import get_package_share_directory
from ament_index_python.packages import PackageNotFoundError

__all__ = ['MODELS_SUBDIRECTORY', 'resolve_model_path']

MODELS_SUBDIRECTORY = os.path.join('config', 'models')


def resolve_model_path(path):
    """
    Return the file a model_file value names.

    A path that exists (absolute, or relative to the working directory) is taken as it is;
    otherwise a bare name such as `lever.yaml` is looked up in share/sdof_ros/config/models,
    found through the ament index (AMENT_PREFIX_PATH) or, when that is unset, under the
    interpreter's prefix.

    Parameters
    ----------
    path : str
        The model_file value; ``~`` is expanded.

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
    candidate = os.path.join(share, MODELS_SUBDIRECTORY, expanded)
    return candidate if os.path.exists(candidate) else expanded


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
