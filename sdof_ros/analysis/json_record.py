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


"""The one way the analysis results become JSON objects."""

from dataclasses import asdict
import json
import math

from sdof_ros.physics.characteristics import format_number

__all__ = ['json_text', 'JsonRecord']


class JsonRecord:
    """
    A dataclass whose JSON object is its fields, in order, nested records included.

    Quantities that do not exist are None, which json.dumps writes as null.
    """

    def as_dict(self):
        """
        Return the JSON object.

        Returns
        -------
        dict
            The fields in order, None for null.

        """
        return asdict(self)


def json_text(document, indent=2):
    """
    Return the text of a --json object, with no NaN or Infinity in it.

    Parameters
    ----------
    document : dict
        Plain numbers, strings, None, and lists, tuples and dicts of them.
    indent : int or None
        As for json.dumps.

    Returns
    -------
    str
        The document as strict JSON: a float that is not finite is written as
        the string 'undefined' (as format_number, and /diagnostics, write it), None as null.

    """
    return json.dumps(_finite(document), indent=indent, allow_nan=False)


def _finite(value):
    # NaN and Infinity are not JSON; most parsers other than Python's refuse them.
    if isinstance(value, float) and not math.isfinite(value):
        return format_number(value)
    if isinstance(value, dict):
        return {key: _finite(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(item) for item in value]
    return value
