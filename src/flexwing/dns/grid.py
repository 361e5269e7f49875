"""Stretched Cartesian grid, symmetric about the plate's plane (paper: "Simulation Setup").

The local spacing grows linearly with the distance s to a set of focus points,
h(s) = dx_min + g s (a geometric stretching of ratio 1 + g per cell), so one parameter g per
direction fixes the grid once the extent, the node count and dx_min are given.  In x the foci are
the leading and trailing edges (x = 0 and x = c), in y the plate's plane (y = 0).  The paper's
grid (60c x 60c, 409 x 460 cells, dx_min = 1e-3) is this family with g solved for.

Edge-aligned grids (`align_edges`): the nodes of the family above fall at an arbitrary sub-cell
position relative to the plate's leading and trailing edges, different on every grid.  The
steady camber lift of the higher modes depends on that phase by several percent (half a cell
moves mode 3's by 5 %), which shows up in a grid-convergence study as scatter between grids.
`edge_aligned_coordinates` puts a node exactly on each edge: the chord holds an integer number C
of cells (the nearest to the unaligned count with the parity that keeps the grid symmetric) and
each outer part (n - 1 - C)/2; each part has its own stretching g, solved from the analytic cell
count N(u) = ln(1 + g u / dx_min) / g of the spacing h(u) = dx_min + g u at distance u from the
nearest edge, and the nodes are u(N) = dx_min (exp(g N) - 1) / g.
The surfaces' sub-cell position in y matters as much (half a cell moves modes 2 and 3 by
7-8 %); `dx_min_placing_surface` solves the dx_min that puts them at a whole number of cells
from the plane, so that a fixed-thickness family is geometrically consistent.

Metrics: the solver differentiates in the uniform index coordinate xi and multiplies by
1/x_xi, where x_xi is computed from the node coordinates with the same 4th-order stencil as the
solution (consistent metrics), so a uniform flow is preserved exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .stencils import d1_index, d2_index


def _cells_between(a: float, b: float, foci: np.ndarray, dx_min: float, g: float) -> np.ndarray:
    """Cumulative cell count (integral of dx / h) on a fine sample of [a, b]."""
    xs = np.linspace(a, b, 200001)
    s = np.min(np.abs(xs[:, None] - foci[None, :]), axis=1)
    inv_h = 1.0 / (dx_min + g * s)
    # trapezoid cumulative integral
    cum = np.concatenate(([0.0], np.cumsum(0.5 * (inv_h[1:] + inv_h[:-1]) * np.diff(xs))))
    return xs, cum


def stretched_coordinates(a: float, b: float, n: int, foci, dx_min: float) -> np.ndarray:
    """n nodes on [a, b] whose spacing is dx_min at the foci and grows linearly away from them.

    The node positions are the points where the cell count integral of 1/h(x) takes the values
    0, 1, ..., n-1 (after g is solved so that the total is exactly n - 1).  Symmetric foci and
    interval give mirror-symmetric nodes (enforced exactly by symmetrisation).
    """
    foci = np.asarray(foci, dtype=float)
    if n < 8:
        raise ValueError("a grid direction needs at least 8 nodes")
    uniform_cells = (b - a) / dx_min
    if uniform_cells <= n - 1:
        # no stretching needed: uniform grid at dx <= dx_min
        return np.linspace(a, b, n)

    def excess(g: float) -> float:
        _, cum = _cells_between(a, b, foci, dx_min, g)
        return cum[-1] - (n - 1)

    g = brentq(excess, 1e-9, 10.0, xtol=1e-14)
    xs, cum = _cells_between(a, b, foci, dx_min, g)
    cum *= (n - 1) / cum[-1]
    x = np.interp(np.arange(n, dtype=float), cum, xs)
    x[0], x[-1] = a, b
    return x


def _ramp_g(length: float, cells: float, dx_min: float) -> float:
    """Stretching g with which `cells` cells of spacing dx_min + g u span `length` (0: uniform)."""
    if cells * dx_min >= length * (1.0 - 1e-12):
        return 0.0

    def excess(g: float) -> float:
        return math.log1p(g * length / dx_min) / g - cells

    return brentq(excess, 1e-12, 1e3, xtol=1e-15, rtol=1e-14)


def _ramp_distance(cells, dx_min: float, g: float, uniform_step: float) -> np.ndarray:
    """Distance from the focus after `cells` cells of the ramp h(u) = dx_min + g u
    (`uniform_step` per cell when g = 0)."""
    if g == 0.0:
        return cells * uniform_step
    return dx_min * np.expm1(g * cells) / g


def edge_aligned_coordinates(a: float, b: float, n: int, chord: float, dx_min: float) -> np.ndarray:
    """n nodes on [a, b] (symmetric about chord/2) with nodes exactly at x = 0 and x = chord.

    The chord's cell count C is the one of `stretched_coordinates`, rounded to the nearest integer
    of the parity of n - 1 that fits (C dx_min <= chord); the spacing is dx_min at both edges.
    """
    if abs((a + b) - chord) > 1e-9 * (b - a):
        raise ValueError("an edge-aligned grid must be symmetric about the mid-chord")
    if not (a < 0.0 and b > chord):
        raise ValueError("the grid must contain the chord")
    x0 = stretched_coordinates(a, b, n, [0.0, chord], dx_min)
    c0 = float(np.interp(chord, x0, np.arange(n)) - np.interp(0.0, x0, np.arange(n)))
    parity = (n - 1) % 2
    cells = int(2 * round((c0 - parity) / 2) + parity)
    while cells * dx_min > chord * (1.0 + 1e-12):
        cells -= 2
    outer = (n - 1 - cells) // 2
    if cells < 2 or outer < 2:
        raise ValueError("too few nodes to align the grid with the plate's edges")
    half = 0.5 * chord
    g_in = _ramp_g(half, 0.5 * cells, dx_min)
    g_out = _ramp_g(-a, outer, dx_min)
    left = -_ramp_distance(np.arange(outer + 1.0), dx_min, g_out, -a / outer)[::-1]  # a ... 0
    i = np.arange(cells + 1, dtype=float)
    u = _ramp_distance(np.minimum(i, cells - i), dx_min, g_in, chord / cells)
    inner = np.where(i <= 0.5 * cells, u, chord - u)  # 0 ... chord
    x = np.concatenate((left, inner[1:], chord - left[::-1][1:]))
    x[0], x[outer], x[outer + cells], x[-1] = a, 0.0, chord, b
    return x


def _symmetrise(x: np.ndarray, centre: float) -> np.ndarray:
    """Make nodes exactly mirror-symmetric about `centre` (removes interpolation round-off)."""
    y = x - centre
    y = 0.5 * (y - y[::-1])
    return y + centre


@dataclass(frozen=True)
class Grid:
    """Node coordinates and metrics of a stretched Cartesian grid.

    Attributes: x (nx,), y (ny,) node coordinates; ix = 1/x_xi, iy = 1/y_eta (inverse metrics);
    jx2 = x_xixi / x_xi**3 style second-derivative correction factors (see `second_x`).
    """

    x: np.ndarray
    y: np.ndarray
    ix: np.ndarray  # 1 / x_xi
    iy: np.ndarray  # 1 / y_eta
    sx: np.ndarray  # - x_xixi / x_xi**3  (f_xx = f_xixi * ix**2 + f_xi * sx)
    sy: np.ndarray

    @property
    def nx(self) -> int:
        return self.x.size

    @property
    def ny(self) -> int:
        return self.y.size

    @property
    def shape(self) -> tuple[int, int]:
        return (self.nx, self.ny)

    @property
    def dx(self) -> np.ndarray:
        """Local spacing x_xi (used for CFL and cell areas)."""
        return 1.0 / self.ix

    @property
    def dy(self) -> np.ndarray:
        return 1.0 / self.iy

    @property
    def dx_min(self) -> float:
        return float(min(np.min(np.diff(self.x)), np.min(np.diff(self.y))))

    @property
    def max_stretch(self) -> float:
        """Largest ratio of neighbouring spacings minus one (percent per cell / 100)."""
        r = []
        for c in (self.x, self.y):
            h = np.diff(c)
            r.append(np.max(np.maximum(h[1:] / h[:-1], h[:-1] / h[1:])) - 1.0)
        return float(max(r))

    def attrs(self) -> dict:
        return {
            "grid_nx": self.nx,
            "grid_ny": self.ny,
            "grid_dx_min": self.dx_min,
            "grid_extent_x": float(self.x[-1] - self.x[0]),
            "grid_extent_y": float(self.y[-1] - self.y[0]),
            "grid_max_stretch": self.max_stretch,
        }


def grid_from_coordinates(x: np.ndarray, y: np.ndarray) -> Grid:
    x = np.ascontiguousarray(x, dtype=float)
    y = np.ascontiguousarray(y, dtype=float)
    x_xi, y_eta = d1_index(x), d1_index(y)
    x_xixi, y_etaeta = d2_index(x), d2_index(y)
    if np.any(x_xi <= 0) or np.any(y_eta <= 0):
        raise ValueError("grid coordinates must increase monotonically")
    return Grid(
        x=x,
        y=y,
        ix=1.0 / x_xi,
        iy=1.0 / y_eta,
        sx=-x_xixi / x_xi**3,
        sy=-y_etaeta / y_eta**3,
    )


def plate_grid(
    *,
    extent: float,
    nx: int,
    ny: int,
    dx_min: float,
    chord: float = 1.0,
    extent_y=None,
    align_edges: bool = False,
) -> Grid:
    """The paper's grid family: plate from x=0 to x=chord at y=0, centred in an extent^2 box.

    align_edges: nodes exactly on the leading and trailing edges (`edge_aligned_coordinates`).
    """
    ey = extent if extent_y is None else extent_y
    xc = 0.5 * chord
    a, b = xc - extent / 2, xc + extent / 2
    if align_edges:
        x = edge_aligned_coordinates(a, b, nx, chord, dx_min)
    else:
        x = _symmetrise(stretched_coordinates(a, b, nx, [0.0, chord], dx_min), xc)
    return grid_from_coordinates(x, _plate_y(ey, ny, dx_min))


def _plate_y(extent_y: float, ny: int, dx_min: float) -> np.ndarray:
    """The y nodes of `plate_grid`: refined toward the plate's plane, mirror-symmetric."""
    return _symmetrise(stretched_coordinates(-extent_y / 2, extent_y / 2, ny, [0.0], dx_min), 0.0)


def uniform_grid(*, x0: float, x1: float, nx: int, y0: float, y1: float, ny: int) -> Grid:
    """A uniform grid: the verification grid of the kernels (manufactured solutions, the
    convected vortex, acoustics), where the stretching must not enter the error."""
    return grid_from_coordinates(np.linspace(x0, x1, nx), np.linspace(y0, y1, ny))


def cells_from_plane(grid: Grid, y: float) -> float:
    """Distance of the height y from the plate's plane in cells: the fractional node index of y
    counted from the mid-point index (ny - 1)/2, which is the plane y = 0."""
    return _cells_from_plane(grid.y, y)


def _cells_from_plane(ys: np.ndarray, y: float) -> float:
    j = np.interp(y, ys, np.arange(ys.size, dtype=float))
    return float(j - 0.5 * (ys.size - 1))


def dx_min_placing_surface(
    *, extent: float, ny: int, half_thickness: float, cells: float, extent_y=None
) -> float:
    """The dx_min with which the plate's surface y = half_thickness lies exactly `cells` cells
    from the plane (`cells_from_plane`); with even ny and integer `cells` it lies half-way
    between two nodes.  A grid family of fixed thickness built this way sees the surfaces at
    the same sub-cell position on every grid (config/studies/consistent.yaml)."""

    ey = extent if extent_y is None else extent_y

    def miss(dx_min: float) -> float:  # only the y nodes depend on it here
        return _cells_from_plane(_plate_y(ey, ny, dx_min), half_thickness) - cells

    guess = half_thickness / cells
    return float(brentq(miss, 0.5 * guess, 1.5 * guess, xtol=1e-12))
