"""Analytic limits the DNS is checked against (one definition each).

Piston theory (Lighthill; Lomax's indicial lift at t -> 0+, ../shared/reference/anchors.md): in
the first instant of a motion the pressure on each face is the 1-D acoustic one, p' = -+ rho a
v_n, so the lift of a normal velocity v_n(x) is C_L = -(4 / M) mean(v_n / U) over the chord.
"""

from __future__ import annotations

import math

from .labels import mode_number

__all__ = ["piston_theory_D_wdot"]


def piston_theory_D_wdot(label: str, mach: float) -> float:
    """D of piston theory's C_L = D dW/dt (time in c/U) for an input, or NaN where the theory
    does not give the lift from W_dot alone (pitch, whose normal velocity also holds alpha U).

    Mode k, w = W sin(k pi x): mean of sin(k pi x) over the chord is 2 / (k pi) for odd k and 0
    for even k, so D = -8 / (k pi M) or 0. Plunge (h upward): D = -4 / M.
    """
    if not mach > 0:
        raise ValueError(f"piston theory needs a Mach number > 0, got {mach}")
    k = mode_number(label)
    if k is not None:
        return -8.0 / (k * math.pi * mach) if k % 2 else 0.0
    if label == "plunge":
        return -4.0 / mach
    return math.nan
