"""``/GRNOD/NODE|PART|GENE`` node groups and ``/SURF/SEG|PART`` surfaces."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.context import Card
from radsph.deck.lines import Block
from radsph.model import NodeGroup, Surface


def id_list(block: Block, b: Builder, name: str, start: int = 1) -> list[tuple[int, Card, int]]:
    """Free list of 10-column integers (10 per line) from data line ``start`` on.

    Returns (value, card, column) for each non-blank field.
    """
    out = []
    for i in range(start, len(block.lines)):
        c = block.card(i, b.ctx)
        for k in range(10):
            c1 = 1 + 10 * k
            if c.raw(c1, c1 + 9).strip():
                out.append((c.int(c1, c1 + 9, name), c, c1))
    return out


def _cat(arrays: list[np.ndarray]) -> np.ndarray:
    return np.concatenate(arrays).astype(np.int64) if arrays else np.zeros(0, np.int64)


def read_grnod(block: Block, b: Builder) -> None:
    """Resolve a node group to sorted unique internal node indices (negative IDs remove)."""
    ctx = b.ctx
    kind = block.parts[1]
    uid = b.header_id(block, 2, "grnod_ID")
    add: list[np.ndarray] = []
    remove: list[np.ndarray] = []
    if kind == "NODE":
        for v, c, c1 in id_list(block, b, "node_ID"):
            idx = b.node(abs(v), c.where(c1, c1 + 9), block.keyword, "node_ID")
            if idx >= 0:
                (remove if v < 0 else add).append(np.array([idx]))
    elif kind == "PART":
        for v, c, c1 in id_list(block, b, "part_ID"):
            if b.ref("part", abs(v), c.where(c1, c1 + 9), block.keyword, "part_ID", False):
                (remove if v < 0 else add).append(b.part_node_set(abs(v)))
    else:  # GENE: pairs first last
        ids = np.asarray(b.model.node_ids)
        for i in range(1, len(block.lines)):
            c = block.card(i, ctx)
            for k in range(5):
                c1 = 1 + 20 * k
                if not c.raw(c1, c1 + 19).strip():
                    continue
                first = c.int(c1, c1 + 9, "first")
                last = c.int(c1 + 10, c1 + 19, "last") or first
                if last < first:
                    ctx.error(c.where(c1, c1 + 19), block.keyword, "last ID below first ID",
                              "last", str(last), f"an ID >= first ({first})")
                    continue
                sel = np.nonzero((ids >= first) & (ids <= last))[0]
                add.append(sel)
    nodes = np.setdiff1d(np.unique(_cat(add)), _cat(remove))
    if b.register("node group", uid, block.where(), block.keyword, "grnod_ID"):
        b.model.groups[uid] = NodeGroup(uid, kind, block.title(), nodes, block.where())


def reversed_segment(seg: list[int]) -> list[int]:
    """Same segment, opposite normal (a triangle keeps n4 = n3)."""
    n1, n2, n3, n4 = seg
    if n4 == n3:
        return [n1, n3, n2, n2]
    return [n1, n4, n3, n2]


def read_surf(block: Block, b: Builder) -> None:
    """``/SURF/SEG``: ``seg_ID N1..N4`` (N4 = 0 triangle); ``/SURF/PART``: shells of parts."""
    ctx = b.ctx
    kind = block.parts[1]
    uid = b.header_id(block, 2, "surf_ID")
    segs: list[list[int]] = []
    if kind == "SEG":
        for i in range(1, len(block.lines)):
            c = block.card(i, ctx)
            if c.is_blank():
                continue
            c.int(1, 10, "seg_ID")
            seg = []
            for k in range(4):
                v = c.int(11 + 10 * k, 20 + 10 * k, f"N{k + 1}")
                if k == 3 and v == 0:
                    seg.append(seg[2])
                    continue
                seg.append(b.node(v, c.where(11 + 10 * k, 20 + 10 * k), block.keyword,
                                  f"N{k + 1}"))
            if min(seg) >= 0:
                segs.append(seg)
    else:
        for v, c, c1 in id_list(block, b, "part_ID"):
            pid = abs(v)
            if not b.ref("part", pid, c.where(c1, c1 + 9), block.keyword, "part_ID", False):
                continue
            shells = [s for s in b.model.shells if s.part_id == pid]
            if not shells:
                ctx.error(c.where(c1, c1 + 9), block.keyword, "part has no /SHELL or /SH3N",
                          "part_ID", str(v), "a part meshed with shells or triangles")
            for s in shells:
                for row in s.nodes.tolist():
                    segs.append(reversed_segment(row) if v < 0 else row)
    surf = Surface(uid, kind, block.title(), np.array(segs, np.int64).reshape(-1, 4),
                   block.where())
    b.keep("surface", uid, block, "surf_ID", b.model.surfaces, surf)
