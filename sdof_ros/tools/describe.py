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
The describe executable: reduce a model file and explain the reduction.

    ros2 run sdof_ros describe MODEL.yaml [--json]
"""

import argparse
import sys

from sdof_ros.analysis.json_record import json_text
from sdof_ros.interface.model_files import resolve_model_path
from sdof_ros.physics.characteristics import characterize
from sdof_ros.physics.equivalent import load_model
from sdof_ros.physics.equivalent import ModelError


def summary(model, characteristics):
    """
    Return the describe --json object of a reduced model: plain numbers, None for null.

    Parameters
    ----------
    model : EquivalentModel
        The reduced model.
    characteristics : Characteristics
        characterize() of the model's system.

    Returns
    -------
    dict
        name, coordinate, units, the equivalent coefficients, the characteristics as
        :meth:`Characteristics.as_dict` gives them, and the elements' contributions.

    """
    return {
        'name': model.name,
        'coordinate': model.coordinate,
        'units': model.units,
        'equivalent_mass': model.mass,
        'equivalent_stiffness': model.stiffness,
        'equivalent_damping': model.damping,
        **characteristics.as_dict(),
        'elements': [
            {'index': c.index, 'type': c.element_type, 'value': c.value, 'unit': c.unit,
             'ratio': c.ratio, 'formula': c.formula, 'mass': c.mass,
             'stiffness': c.stiffness, 'damping': c.damping}
            for c in model.contributions],
    }


def _number(value, unit=''):
    return 'undefined' if value is None else f'{value:.6g}{" " + unit if unit else ""}'


def table(model, characteristics):
    """
    Return the human-readable explanation of the reduction.

    Parameters
    ----------
    model : sdof_ros.physics.equivalent.EquivalentModel
        The reduced model file.
    characteristics : sdof_ros.physics.characteristics.Characteristics
        Its regime, stability and modal quantities.

    Returns
    -------
    str
        Each element's contribution, the equivalent m, k, c and the diagnostics.

    """
    units = model.units
    ch = characteristics
    header = ('#', 'type', 'value', 'unit', 'ratio', 'formula',
              f'm_eq [{units["mass"]}]', f'k_eq [{units["stiffness"]}]',
              f'c_eq [{units["damping"]}]')
    rows = [header] + [
        (c.index, c.element_type, f'{c.value:.6g}', c.unit, f'{c.ratio:g}', c.formula,
         f'{c.mass:.6g}', f'{c.stiffness:.6g}', f'{c.damping:.6g}')
        for c in model.contributions]
    widths = [max(len(row[i]) for row in rows) for i in range(len(header))]
    lines = [f'{model.name or "model"} (coordinate: {model.coordinate}, q in {units["q"]})', '']
    lines += ['  '.join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip()
              for row in rows]
    damping_note = (f' (from damping_ratio {model.damping_ratio:g})'
                    if model.damping_ratio is not None else '')
    lines += [
        '',
        f'equivalent mass       m_eq = {model.mass:.6g} {units["mass"]}',
        f'equivalent stiffness  k_eq = {model.stiffness:.6g} {units["stiffness"]}',
        f'equivalent damping    c_eq = {model.damping:.6g} {units["damping"]}{damping_note}',
        '',
        f'regime                {ch.regime}',
        f'stability             {ch.stability}',
        f'natural frequency     {_number(ch.natural_frequency, "rad/s")} '
        f'({_number(ch.natural_frequency_hz, "Hz")})',
        f'period                {_number(ch.period, "s")}',
        f'damping ratio         {_number(ch.damping_ratio)}',
        f'critical damping      {_number(ch.critical_damping, units["damping"])}',
        f'damped frequency      {_number(ch.damped_frequency, "rad/s")}',
        f'log decrement         {_number(ch.log_decrement)}',
        f'quality factor        {_number(ch.quality_factor)}',
        'poles                 ' + ', '.join(f'{p.real:.6g}{p.imag:+.6g}j' for p in ch.poles),
    ]
    return '\n'.join(lines)


def main(argv=None):
    """
    Print the reduction of a model file.

    Parameters
    ----------
    argv : list of str, optional
        The command line after the program name; sys.argv[1:] by default.

    Returns
    -------
    int
        The exit status: 0, or 1 with a one-line reason on standard error for a bad file.

    """
    parser = argparse.ArgumentParser(
        prog='describe', description='Reduce a model file to its equivalent SDOF model.')
    parser.add_argument('model', help='model file (YAML), or the name of an installed example')
    parser.add_argument('--json', action='store_true', help='print one JSON object')
    options = parser.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        model = load_model(resolve_model_path(options.model))
    except ModelError as error:
        print(f'error: {error}', file=sys.stderr)
        return 1
    characteristics = characterize(model.system())
    if options.json:
        print(json_text(summary(model, characteristics)))
    else:
        print(table(model, characteristics))
    return 0
