"""Validation of the reduced-order models against DNS they were not fitted to.

One concept a module, each importing only those above it in this list:

- :mod:`~flexwing.validation.checks`: how a check is judged, :func:`within` (a value equal
  to its maximum passes) and the :class:`Check` row of a check table;
- :mod:`~flexwing.validation.convergence`: observed order, Richardson extrapolation and GCI
  (:func:`grid_convergence`), the fitted laws (:func:`least_squares_law`,
  :func:`mixed_order_extrapolation`);
- :mod:`~flexwing.validation.frequency`: harmonic fits of sine DNS and the Bode points against
  the model (:func:`sine_response`, :func:`bode_dataset`, :func:`multisine_comparison`);
- :mod:`~flexwing.validation.lift`: the model driven by a DNS run's inputs against its lift,
  with Brunton's error e = ||C_L,DNS - C_L,ROM||_2 / ||C_L,DNS||_2 (:func:`lift_comparison`);
- :mod:`~flexwing.validation.sweeps`: features of the pulse lift and their tables over modes,
  Mach numbers and grids (:func:`mode_sweep_table`, :func:`mach_sweep_table`,
  :func:`grid_convergence_table`);
- :mod:`~flexwing.validation.physics`: the Mach sweep's and the rigid inputs' checks against
  theory (:func:`mach_checks`, :func:`rigid_checks`);
- :mod:`~flexwing.validation.gust`: a gust's lift against the plunge model
  (:func:`gust_plunge_equivalence`);
- :mod:`~flexwing.validation.summary`: rom_summary.csv (:func:`summary_table`).

Every function takes and returns plain numpy arrays or xarray datasets in the DNS output
contract (dims ``time``, ``input``; ``cl``, ``W``, ``W_dot``, ``W_ddot``). Every name is also
importable from ``flexwing.validation`` itself.
"""

from __future__ import annotations

from .checks import CHECK_COLUMNS, Check, check_table, within
from .convergence import grid_convergence, least_squares_law, mixed_order_extrapolation
from .frequency import (
    bode_dataset,
    fit_window,
    harmonic_fit,
    multi_harmonic_fit,
    multisine_comparison,
    multisine_response,
    sine_response,
)
from .gust import GUST_PLUNGE_NRMSE, gust_plunge_equivalence, sears_equivalent_rate
from .gust import _filtered as _filtered  # re-exported: tests import it from here
from .lift import check_inputs, lift_comparison
from .physics import MACH_TOLERANCES, RIGID_OMEGAS, RIGID_TOLERANCES, mach_checks, rigid_checks
from .summary import _rhp as _rhp  # re-exported: tests import it from here
from .summary import summary_table
from .sweeps import grid_convergence_table, mach_sweep_table, mode_sweep_table, pulse_features

__all__ = [
    "fit_window",
    "harmonic_fit",
    "multi_harmonic_fit",
    "sine_response",
    "multisine_response",
    "bode_dataset",
    "multisine_comparison",
    "check_inputs",
    "lift_comparison",
    "pulse_features",
    "mode_sweep_table",
    "summary_table",
    "grid_convergence",
    "grid_convergence_table",
    "least_squares_law",
    "mixed_order_extrapolation",
    "mach_sweep_table",
    "mach_checks",
    "GUST_PLUNGE_NRMSE",
    "gust_plunge_equivalence",
    "sears_equivalent_rate",
    "rigid_checks",
    "MACH_TOLERANCES",
    "RIGID_OMEGAS",
    "RIGID_TOLERANCES",
    "CHECK_COLUMNS",
    "Check",
    "check_table",
    "within",
]
