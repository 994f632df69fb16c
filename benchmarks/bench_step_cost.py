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
Where a step's time goes: each piece of the oscillator's per-step work, timed in-process.

    .venv/bin/python benchmarks/bench_step_cost.py [--steps 200000]

A real Oscillator node (rclpy, its publishers; nobody subscribed) built in this process,
not started: each piece of what its stepping thread does per step is called --steps times in
a tight loop, and its mean cost printed, warm (the caches hot, as at 10 kHz; a step run cold
after a sleep costs more). Beside them, what the floor (benchmarks/timer_publisher.py
--executor thread) does per step: one integrator step, one serialization, one publish. The
last piece is a whole wake-up with one step due: Stepper.run_due on the node's step and lock,
against a clock that always reads just past the next deadline. The sleep and wake-up that pace
both are not in these figures: bench_sleep.py has them.
"""

import argparse
import timeit

import rclpy


def cost(function, steps, repeats=5):
    """Return the mean seconds of one call of function(), the least of several runs."""
    for _ in range(min(steps, 1000)):
        function()
    # The least, as timeit advises: what is above it is the host's doing (a VM's vCPU is
    # taken away for whole milliseconds), not the code's.
    return min(timeit.timeit(function, number=steps) for _ in range(repeats)) / steps


def main():
    """Time each piece and print one table."""
    from _harness import isolate
    from _harness import table
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--steps', type=int, default=200_000)
    options = parser.parse_args()
    isolate()
    from sdof_ros.nodes.oscillator import Oscillator
    from sdof_ros.realtime.stepper import Stepper
    rclpy.init()
    node = Oscillator(parameter_overrides=[
        rclpy.parameter.Parameter('rate', value=10000.0),
        rclpy.parameter.Parameter('display_rate', value=0.0)])
    try:
        integrator = node._integrator
        serializer = node._state_serializer
        publisher = node._state_publisher
        data = serializer.serialize(1, 2, 0.1, 0.2, 0.3)
        lock = node._lock
        node._stepper.restart()

        stepping = []  # the stepper, once made: its clock reads 0 until then

        def just_past_the_deadline():
            return stepping[0].next_deadline() + 1e-7 if stepping else 0.0

        wake_up = Stepper(node._advance, 10000.0, 1.0, now=just_past_the_deadline, lock=lock)
        stepping.append(wake_up)

        pieces = [
            ('integrator.step (exact, 2 states)', lambda: integrator.step(0.0)),
            ('serialize the state (patch stamp and 3 doubles)',
             lambda: serializer.serialize(1, 2, 0.1, 0.2, 0.3)),
            ('publish the serialized state', lambda: publisher.publish(data)),
            ('external force: impulse check and held value',
             lambda: (node._external_force.pending_impulse, node._external_force.force_now())),
            ('simulation clock advance', node._sim_clock.advance),
            ('the whole _advance (step, checks, publish)', node._advance),
            ('a wake-up with one step due (run_due: lock, deadline, lateness, _advance)',
             wake_up.run_due),
        ]
        rows = []
        figures = {}
        for name, function in pieces:
            figures[name] = cost(function, options.steps)
            rows.append([name, f'{figures[name] * 1e6:.2f}'])
        floor = (figures['integrator.step (exact, 2 states)']
                 + figures['serialize the state (patch stamp and 3 doubles)']
                 + figures['publish the serialized state'])
        rows.append(['the floor per step (step + serialize + publish)', f'{floor * 1e6:.2f}'])
        # The wake-up reads its stand-in clock twice, a Python function where the node reads
        # time.monotonic, as the floor also does twice a step.
        fake_clock = cost(just_past_the_deadline, options.steps)
        rows.append(["the wake-up's stand-in clock, read twice", f'{2 * fake_clock * 1e6:.2f}'])
        wake = figures['a wake-up with one step due (run_due: lock, deadline, lateness, _advance)']
        rows.append(['the oscillator beyond the floor (stand-in clock not counted)',
                     f'{(wake - 2 * fake_clock - floor) * 1e6:.2f}'])
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    print(f'\n{options.steps} calls each, warm:\n')
    print(table(['piece of a step', 'us per step'], rows))


if __name__ == '__main__':
    main()
