"""Control of the flexible wing on its reduced-order models (paper "Validation and Model
Performance"; python-control models).

One concept a module, imported one way (facts <- servo <- synthesis, loops <- comparison):

- :mod:`~flexwing.control.facts`: poles, zeros, RHP zeros, DC and high-frequency gain and
  delay estimates of a model (:func:`control_facts`, :func:`transmission_zeros`), the
  non-minimum-phase zeros of a sampled plant (:func:`transmission_zeros_of`);
- :mod:`~flexwing.control.servo`: the :class:`Servo` (a discrete controller and the sampled
  plant it was designed on), :func:`sampled_plant`, :func:`loop_delay`, and the controller
  file's arrays (:func:`to_discrete`, :func:`servo_from`);
- :mod:`~flexwing.control.synthesis`: the LQG servo (:func:`design_servo`) and the
  mixed-sensitivity H-infinity one (:func:`design_hinf`);
- :mod:`~flexwing.control.loops`: the closed loop (:func:`closed_loop`,
  :func:`simulate_loop`), the loop transfers (:func:`output_loop`), the sensitivity and the
  design checks (:func:`sensitivity`, :func:`design_checks`);
- :mod:`~flexwing.control.comparison`: the designed loop against the DNS and the gust
  models (:func:`loop_comparison`, :func:`loop_metrics`, :func:`off_design_metrics`,
  :func:`task_passes`,
  :func:`gust_prediction`).

Inside this package ``import control`` is python-control (imports are absolute).
"""

from __future__ import annotations

from ..rom import combine  # noqa: F401 - callers reach it as flexwing.control.combine
from .comparison import (
    gust_prediction,
    loop_comparison,
    loop_metrics,
    off_design_metrics,
    task_passes,
)
from .facts import control_facts, transmission_zeros, transmission_zeros_of
from .loops import closed_loop, design_checks, output_loop, sensitivity, simulate_loop
from .servo import Servo, loop_delay, sampled_plant, servo_from, to_discrete
from .synthesis import design_hinf, design_servo

__all__ = [
    "Servo",
    "closed_loop",
    "control_facts",
    "design_checks",
    "design_hinf",
    "design_servo",
    "gust_prediction",
    "loop_comparison",
    "loop_delay",
    "loop_metrics",
    "off_design_metrics",
    "output_loop",
    "sampled_plant",
    "servo_from",
    "sensitivity",
    "simulate_loop",
    "to_discrete",
    "task_passes",
    "transmission_zeros",
    "transmission_zeros_of",
]
