"""Far field: a sponge layer that relaxes the state toward the free stream (or toward the free
stream carrying a gust, `Gust`).

sigma(x, y) = max(sigma_x(x), sigma_y(y)), sigma_d = strength * ((s - s0) / width)^3 for a point
that lies a distance s - s0 > 0 inside a layer of given `width` at the domain edge.  The cubic
ramp keeps the sponge's own gradient small (an abrupt sponge reflects), and the two outermost
node layers are held at the free stream.  Together with the grid stretching (waves are damped by
the filter once they are a few cells long) the outgoing pulse's echo is measured in the
acoustic test (tests/test_dns_physics.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def sponge_profile(coord: np.ndarray, width: float, strength: float) -> np.ndarray:
    """1-D sponge coefficient along one axis: zero in the interior, cubic ramp to the edges."""
    lo, hi = coord[0], coord[-1]
    s = np.maximum(lo + width - coord, coord - (hi - width))
    s = np.clip(s / width, 0.0, 1.0) if width > 0 else np.zeros_like(coord)
    return strength * s**3


def sponge_field(grid, width: float, strength: float) -> tuple[np.ndarray, np.ndarray]:
    """(sigma_x(nx), sigma_y(ny)); the kernels use max(sigma_x[i], sigma_y[j])."""
    return sponge_profile(grid.x, width, strength), sponge_profile(grid.y, width, strength)


def sponge_2d(sigx: np.ndarray, sigy: np.ndarray) -> np.ndarray:
    return np.maximum(sigx[:, None], sigy[None, :])


@dataclass(frozen=True)
class Gust:
    """A vertical 1 - cos gust frozen in the free stream, imposed through the sponge's target.

    v_g(x, t) = (amplitude / 2) (1 - cos(2 pi xi / length)) for 0 <= xi <= length, else 0, with
    xi = x_start + U t - x the distance behind the gust's front, which starts at x_start (inside
    the upstream sponge) and moves with the free stream U = 1. The sponge relaxes the state
    toward free stream plus gust (rho v_g in the y momentum, rho v_g^2 / 2 in the energy), so
    the gust enters the sponge-free interior as a transverse-velocity wave convected by the
    flow; a v that depends on x alone is divergence-free, an exact inviscid solution.
    """

    amplitude: float
    length: float
    x_start: float

    def __post_init__(self):
        if not (np.isfinite(self.amplitude) and self.length > 0 and np.isfinite(self.x_start)):
            raise ValueError("gust: amplitude finite, length > 0, x_start finite")

    def v(self, x, t) -> np.ndarray:
        """v_g at positions x and time(s) t (broadcast: a row of x at one t, or one x over
        many t)."""
        xi = self.x_start + np.asarray(t, dtype=float) - np.asarray(x, dtype=float)
        inside = (xi >= 0.0) & (xi <= self.length)
        return np.where(
            inside, 0.5 * self.amplitude * (1.0 - np.cos(2.0 * np.pi * xi / self.length)), 0.0
        )

    def at_leading_edge(self, t) -> np.ndarray:
        """v_g at the plate's leading edge (x = 0) at the time(s) t: the input of the gust's
        lift model (`flexwing.disturbance`)."""
        return self.v(0.0, t)
