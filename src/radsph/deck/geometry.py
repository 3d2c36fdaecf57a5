"""``/NODE``, ``/FRAME/FIX``, ``/SKEW/FIX``: coordinates [L] and orthonormal axes."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import LENGTH
from radsph.model import Frame


def read_node(block: Block, b: Builder) -> None:
    """``/NODE``: ``node_ID | X | Y | Z`` per line (10 + 3x20 columns)."""
    ctx = b.ctx
    if len(block.parts) > 1:
        ctx.error(block.where(), block.keyword, "unit systems (/UNIT) are not supported",
                  "unit_ID", block.parts[1], "/NODE without a unit ID")
    for i, line in enumerate(block.lines):
        if not line.text.strip():
            continue
        c = block.card(i, ctx)
        uid = c.int(1, 10, "node_ID")
        xyz = c.reals(3, ["X", "Y", "Z"], LENGTH, start=11)
        if uid <= 0:
            ctx.error(c.where(1, 10), block.keyword, "node ID must be positive", "node_ID",
                      str(uid), "an integer > 0")
            continue
        if b.register("node", uid, c.where(1, 10), block.keyword, "node_ID"):
            b.add_node(uid, xyz)


def _scaled(v: np.ndarray) -> np.ndarray | None:
    """``v`` divided by its largest component magnitude (None when not finite)."""
    if not np.isfinite(v).all():
        return None
    big = float(np.max(np.abs(v))) if v.size else 0.0
    return v / big if big > 1e100 or 0.0 < big < 1e-100 else v  # usual sizes: unchanged


def orthonormal_axes(yp, zp) -> np.ndarray | None:
    """Rows x', y', z' from the given Y' and Z' directions: x' = Y' x Z', y' = Z' x x'."""
    yp = _scaled(np.asarray(yp, float))  # scaled first: huge components cannot overflow
    zp = _scaled(np.asarray(zp, float))
    if yp is None or zp is None:
        return None
    xp = np.cross(yp, zp)
    yq = np.cross(zp, xp)
    nx, ny, nz = (float(np.linalg.norm(v)) for v in (xp, yq, zp))
    if not np.isfinite([nx, ny, nz]).all() or min(nx, ny, nz) <= 1e-30:
        return None
    return np.array([xp / nx, yq / ny, zp / nz])


def read_frame(block: Block, b: Builder) -> None:
    """``/FRAME/FIX/ID`` or ``/SKEW/FIX/ID``: title; origin; Y' direction; Z' direction."""
    ctx = b.ctx
    kind = block.parts[0]
    uid = b.header_id(block, 2, f"{kind.lower()}_ID")
    c0 = block.card(1, ctx)
    has_origin = not (kind == "SKEW" and ctx.Invers < 120)
    origin = np.array(c0.reals(3, ["Ox", "Oy", "Oz"], LENGTH)) if has_origin else np.zeros(3)
    k = 2 if has_origin else 1
    cy, cz = block.card(k, ctx), block.card(k + 1, ctx)
    yp = np.array(cy.reals(3, ["X1", "Y1", "Z1"]))
    zp = np.array(cz.reals(3, ["X2", "Y2", "Z2"]))
    if kind == "SKEW":
        if not yp.any():
            yp = np.array([0.0, 1.0, 0.0])
        if not zp.any():
            zp = np.array([0.0, 0.0, 1.0])
    axes = orthonormal_axes(yp, zp)
    if axes is None:
        ctx.error(cy.where(1, 60), block.keyword, "Y' and Z' directions are zero or parallel",
                  "X1 Y1 Z1 / X2 Y2 Z2", f"{list(yp)} / {list(zp)}",
                  "two non-parallel non-zero vectors")
        axes = np.eye(3)
    family = "frame" if kind == "FRAME" else "skew"
    if not b.register(family, uid, block.where(), block.keyword, f"{family}_ID"):
        return
    obj = Frame(uid, kind, block.title(), origin, axes, block.where())
    (b.model.frames if kind == "FRAME" else b.model.skews)[uid] = obj
