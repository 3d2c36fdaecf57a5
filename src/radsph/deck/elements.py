"""``/SPHCEL``, ``/SPH/RESERVE`` (reserve particles and their nodes), ``/SHELL``, ``/SH3N``."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import LENGTH, MASS, VOLUME
from radsph.model import Reserve, ShellElements
from radsph.resources import human, memory_shortfall

RESERVE_ID0 = 1_000_000_000
MAX_RESERVE = 10_000_000  # per /SPH/RESERVE


def read_sphcel(block: Block, b: Builder) -> None:
    """``/SPHCEL/part_ID``: ``node_ID | Flag | MASS`` (mass [M] for Flag 1, volume [L^3] Flag 2)."""
    ctx = b.ctx
    part_id = b.header_id(block, 1, "part_ID")
    b.later("part", part_id, block.where(), block.keyword, "part_ID", False)
    for i, line in enumerate(block.lines):
        if not line.text.strip():
            continue
        c = block.card(i, ctx)
        uid = c.int(1, 10, "node_ID")
        flag = c.int(11, 20, "Flag")
        raw = c.real(21, 40, "MASS")
        if flag == 0 and raw > 0:
            flag = 1
        if flag not in (0, 1, 2):
            ctx.error(c.where(11, 20), block.keyword, "invalid Flag", "Flag", str(flag),
                      "0 (mass of the property), 1 (MASS is a mass) or 2 (MASS is a volume)")
            flag = 0
        if flag and raw <= 0:
            ctx.error(c.where(21, 40), block.keyword, "MASS must be positive with Flag 1 or 2",
                      "MASS", c.text(21, 40), "a mass or volume > 0")
        mass = raw * ctx.conv(MASS if flag == 1 else VOLUME)
        node = b.node(uid, c.where(1, 10), block.keyword, "node_ID")
        if node < 0:
            continue
        if b.register("SPH particle", uid, c.where(1, 10), block.keyword, "node_ID"):
            b.add_sph(node, part_id, flag, mass, False, c.where(1, 10))


def read_reserve(block: Block, b: Builder) -> None:
    """``/SPH/RESERVE/part_ID``: ``Np`` inactive particles of that part (created later)."""
    ctx = b.ctx
    part_id = b.header_id(block, 2, "part_ID")
    c = block.card(0, ctx)
    np_ = c.int(1, 10, "Np")
    # the memory estimate comes first: a count that cannot fit is refused before any row
    # exists (create_reserve allocates them), whatever the MAX_RESERVE cap below
    rows = len(b.sph_node) + sum(r.Np for r in b.model.reserves.values()) + max(np_, 0)
    short = memory_shortfall(rows, b.model.sphglo.Nneigh) if np_ > 0 else None
    if short is not None:
        ctx.error(c.where(1, 10), block.keyword, f"not enough memory for {rows} particle rows "
                  f"(estimated {human(short[0])}, available {human(short[1])})", "Np",
                  str(np_), "a reserve that fits in the available memory")
        return
    if not 0 <= np_ <= MAX_RESERVE:
        ctx.error(c.where(1, 10), block.keyword, "invalid number of particles", "Np",
                  str(np_), f"an integer from 0 to {MAX_RESERVE}")
        np_ = 0
    b.later("part", part_id, block.where(), block.keyword, "part_ID", False)
    if b.register("reserve", part_id, block.where(), block.keyword, "part_ID"):
        b.model.reserves[part_id] = Reserve(part_id, np_, c.where(1, 10))


def create_reserve(b: Builder) -> None:
    """Add the reserve nodes (at the reserve point, IDs >= 1e9) and their inactive particles.

    The reserve point is min corner - 0.25 * extent of the node box of the deck.
    """
    m = b.model
    xyz = np.asarray(b.node_xyz, float).reshape(-1, 3)
    if len(xyz):
        lo, hi = xyz.min(axis=0), xyz.max(axis=0)
        m.reserve_point = lo - 0.25 * (hi - lo)
    first = max(RESERVE_ID0, max(b.node_ids, default=0) + 1)
    total = sum(r.Np for r in m.reserves.values())
    short = memory_shortfall(len(b.sph_node) + total, m.sphglo.Nneigh) if total else None
    if short is not None:  # checked before the reserve rows are created
        big = max(m.reserves.values(), key=lambda r: r.Np)
        b.ctx.error(big.where, f"/SPH/RESERVE/{big.part_id}", "not enough memory for "
                    f"{len(b.sph_node) + total} particle rows (estimated {human(short[0])}, "
                    f"available {human(short[1])})", "Np", str(big.Np),
                    "reserves that fit in the available memory")
        for r in m.reserves.values():
            r.Np = 0
        total = 0
    b.reserve_ids = np.arange(first, first + total, dtype=np.int64)
    b.reserve_parts = [(pid, r.Np) for pid, r in m.reserves.items()]
    start = len(b.node_ids)
    for pid, count in b.reserve_parts:
        b.part_nodes.setdefault(pid, []).append(np.arange(start, start + count))
        start += count


def read_shell(block: Block, b: Builder) -> None:
    """``/SHELL/part_ID`` (quads) or ``/SH3N/part_ID`` (triangles, stored with n4 = n3)."""
    ctx = b.ctx
    kind = block.parts[0]
    part_id = b.header_id(block, 1, "part_ID")
    b.later("part", part_id, block.where(), block.keyword, "part_ID", False)
    nn = 4 if kind == "SHELL" else 3
    ids, conn, phi, thick = [], [], [], []
    for i, line in enumerate(block.lines):
        if not line.text.strip():
            continue
        c = block.card(i, ctx)
        eid = c.int(1, 10, "shell_ID" if nn == 4 else "tria_ID")
        nodes = []
        for k in range(nn):
            uid = c.int(11 + 10 * k, 20 + 10 * k, f"N{k + 1}")
            if k == 3 and uid == 0:  # N4 = 0: a degenerate quad, stored as a triangle
                nodes.append(nodes[2])
                continue
            nodes.append(b.node(uid, c.where(11 + 10 * k, 20 + 10 * k), block.keyword,
                                f"N{k + 1}"))
        if nn == 3:
            nodes.append(nodes[2])
            ph, th = c.real(71, 90, "PhiS"), c.real(91, 110, "Thick", LENGTH)
        else:
            ph, th = c.real(61, 80, "PHI"), c.real(81, 100, "Thick", LENGTH)
        if min(nodes) < 0:
            continue
        if not b.register(f"{kind} element", eid, c.where(1, 10), block.keyword, "elem_ID"):
            continue
        ids.append(eid)
        conn.append(nodes)
        phi.append(ph)
        thick.append(th)
        b.part_nodes.setdefault(part_id, []).append(np.array(nodes))
    b.model.shells.append(ShellElements(
        part_id, kind, np.array(ids, np.int64), np.array(conn, np.int64).reshape(-1, 4),
        np.array(phi, float), np.array(thick, float), block.where()))
