"""Quasi-2-D channel (x along the flow, z across, y the thin slab) and quasi-1-D columns.

Used by OB-1, OB-2, OB-4d, OB-5 (channel) and OB-3, OB-4 (column).
"""

from __future__ import annotations

import numpy as np

from radsph.validation.cases._common import NY, CaseBuilder, centres, grid


def cross_section(x: float, nz: int, dx: float, ny: int = NY) -> np.ndarray:
    """Centres of the dx-quads of the section x = const: y in the slab, z over nz rows."""
    return grid([x], centres(0.0, ny, dx), centres(0.0, nz, dx))


def channel_walls(b: CaseBuilder, H: float, dx: float, kind: str, ny: int = NY) -> None:
    """Slab planes in y and the two channel walls z = 0 and z = H."""
    b.add_slab_planes(ny * dx)
    b.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), kind, "wall z=0")
    b.add_plane((0.0, 0.0, H), (0.0, 0.0, -1.0), kind, "wall z=H")


def column_walls(b: CaseBuilder, width: float) -> None:
    """Four SLIDE planes around a quasi-1-D column of square section ``width``."""
    b.add_plane((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), "SLIDE", "column y=0")
    b.add_plane((0.0, width, 0.0), (0.0, -1.0, 0.0), "SLIDE", "column y=W")
    b.add_plane((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), "SLIDE", "column z=0")
    b.add_plane((0.0, 0.0, width), (0.0, 0.0, -1.0), "SLIDE", "column z=W")
    b.meta["walls"] = [w for w in b.meta["walls"] if "column" not in w]
    b.meta["walls"].append("4 SLIDE planes around the column (quasi-1-D)")


def column_section(x: float, n: int, dx: float) -> np.ndarray:
    """Centres of the dx-quads of a column section (n x n)."""
    return grid([x], centres(0.0, n, dx), centres(0.0, n, dx))


def fluid_block(x_lo: float, x_hi: float, nz: int, dx: float, ny: int = NY,
                first_at_lo: bool = True) -> np.ndarray:
    """Lattice points with x in [x_lo, x_hi) (first row at x_lo, or at x_lo + dx/2)."""
    start = x_lo if first_at_lo else x_lo + 0.5 * dx
    nx = int(np.floor((x_hi - start) / dx + 1e-9)) + 1
    xs = start + dx * np.arange(nx)
    xs = xs[xs < x_hi - 1e-12]
    return grid(xs, centres(0.0, ny, dx), centres(0.0, nz, dx))
