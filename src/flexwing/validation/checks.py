"""How a check is judged: one test of a value against its bound, one row type, one table.

Every bound of a check is a maximum, the config's (``pulse_error_max``,
``bode_magnitude_rel_max``, ``bode_phase_deg_max``, ``maneuver_error_max``) and the physical
checks' tolerances alike: a value equal to its bound passes, a NaN never does (:func:`within`).
Checks reported one row each (the Mach sweep's, the rigid inputs') are :class:`Check` rows,
tabulated by :func:`check_table`.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import NamedTuple

__all__ = ["CHECK_COLUMNS", "Check", "check_table", "within"]

#: the columns of a check table, in order (``pass`` is :attr:`Check.passed`)
CHECK_COLUMNS = ["check", "input", "value", "reference", "tolerance", "pass"]


def within(value, bound):
    """Whether ``value`` is within the maximum ``bound``: ``value <= bound``.

    Parameters
    ----------
    value : float or array-like or pandas.Series
        The measured value (an error, a ratio, a spread), or several.
    bound : float
        The largest value that passes.

    Returns
    -------
    bool or array of bool or pandas.Series of bool
        True where the value does not exceed the bound (equal passes, NaN fails), elementwise
        for arrays and Series.
    """
    return value <= bound


class Check(NamedTuple):
    """One row of a check table: what was checked, for which input, the value found, the
    reference it is compared with, the tolerance and whether it passed."""

    check: str
    input: str
    value: float
    reference: float
    tolerance: float
    passed: bool

    @classmethod
    def judged(cls, check, input, value, reference, tolerance, measure=None) -> Check:
        """The row of a value judged against its tolerance.

        Parameters
        ----------
        check, input : str
            What was checked, and for which input.
        value, reference : float
            The value found and the reference it is compared with.
        tolerance : float
            The largest ``measure`` that passes.
        measure : float, optional
            What is judged, where it is not ``value`` itself (|value - reference| for a
            two-sided check).

        Returns
        -------
        Check
            The row, ``passed`` = :func:`within` (``measure`` or ``value``, ``tolerance``).
        """
        judged = value if measure is None else measure
        return cls(check, input, value, reference, tolerance, within(judged, tolerance))


def check_table(rows: Iterable[Check]):
    """The check rows as a table.

    Parameters
    ----------
    rows : iterable of Check
        The rows, in the order they are to appear.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`CHECK_COLUMNS`, one row per check, ``pass`` of dtype bool.
    """
    import pandas as pd

    out = pd.DataFrame.from_records(list(rows), columns=CHECK_COLUMNS)
    out["pass"] = out["pass"].astype(bool)
    return out
