"""``/SPH/INOUT`` (inlets, outlets, frontiers, control sections) and ``/SPHGLO``."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import DENSITY, LENGTH, PRESSURE
from radsph.model import SPHGlo, SPHInOut, SPHShift


def read_inout(block: Block, b: Builder) -> None:
    """One ``/SPH/INOUT/inout_ID``, format 140 (or the older one-card format before 140)."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 2, "inout_ID")
    c1 = block.card(1, ctx)
    ityp = c1.int(1, 10, "Ityp")
    io = SPHInOut(uid, block.title(), ityp, c1.int(11, 20, "part_ID"),
                  surf_ID=c1.int(21, 30, "surf_ID"), Dist=c1.real(31, 50, "Dist", LENGTH),
                  where=block.where())
    b.later("part", io.part_id, c1.where(11, 20), kw, "part_ID", False)
    if ityp not in (1, 2, 3, 4):
        ctx.error(c1.where(1, 10), kw, "invalid condition type", "Ityp", str(ityp),
                  "1 inlet, 2 outlet, 3 non-reflective frontier or 4 control section")
    new = ctx.Invers >= 140
    if new:
        io.node_ID1 = c1.int(51, 60, "node_ID1")
        io.node_ID2 = c1.int(61, 70, "node_ID2")
        io.node_ID3 = c1.int(71, 80, "node_ID3")
        io.Fcut = c1.real(81, 100, "Fcut")  # 1/T, declared dimensionless: not converted
    k = 2
    nodes = (io.node_ID1, io.node_ID2, io.node_ID3)
    if io.surf_ID > 0:
        io.surface_mode = 0
    elif new and all(nodes):
        io.surface_mode = 2
    elif new:
        io.surface_mode = 1
        if any(nodes):
            ctx.error(c1.where(51, 80), kw, "give all three node IDs or none", "node_ID1..3",
                      " ".join(str(n) for n in nodes), "three node IDs, or 0 0 0 and points")
    if ityp == 1 and io.surf_ID <= 0:
        ctx.error(c1.where(21, 30), kw, "an inlet needs a segment surface", "surf_ID",
                  str(io.surf_ID), "the ID of a /SURF/SEG or /SURF/PART")
    if ityp != 1 and io.surface_mode == 1 and new:
        pts = []
        for name in ("M", "M1", "M2"):
            c = block.card(k, ctx)
            pts.append(np.array(c.reals(3, [f"X{name}", f"Y{name}", f"Z{name}"], LENGTH)))
            k += 1
        io.M, io.M1, io.M2 = pts
        if np.linalg.norm(np.cross(io.M1 - io.M, io.M2 - io.M)) <= 0:
            c = block.card(2, ctx)
            ctx.error(c.where(1, 60), kw, "the three points M, M1, M2 are aligned",
                      "XM..ZM2", "", "three points spanning a parallelogram")
    if ityp == 1:
        ca, cb = block.card(k, ctx), block.card(k + 1, ctx)
        io.fct_IDr = ca.int(1, 10, "fct_IDr")
        io.Fscaler = ca.real(11, 30, "Fscaler", DENSITY)
        io.fct_IDE = ca.int(61, 70, "fct_IDE")
        io.FscaleE = ca.real(71, 90, "FscaleE", PRESSURE)
        io.fct_IDVn = cb.int(1, 10, "fct_IDVn")
        if io.fct_IDr and io.Fscaler == 0:
            io.Fscaler = ctx.conv(DENSITY)
        if io.fct_IDE and io.FscaleE == 0:
            io.FscaleE = ctx.conv(PRESSURE)
        b.inout_functions.append((io, "fct_IDr", io.fct_IDr, ca.where(1, 10)))
        b.inout_functions.append((io, "fct_IDE", io.fct_IDE, ca.where(61, 70)))
        b.inout_functions.append((io, "fct_IDVn", io.fct_IDVn, cb.where(1, 10)))
        if io.fct_IDVn == 0:
            ctx.warn(cb.where(1, 10), kw, "no velocity function: nothing enters", "fct_IDVn",
                     "0", "a /FUNCT ID of the normal velocity")
        if io.fct_IDr == 0 and io.Fscaler <= 0:
            ctx.error(ca.where(11, 30), kw, "inlet density is zero", "Fscaler",
                      ca.text(11, 30), "a density > 0 (or a function fct_IDr)")
    elif ityp in (2, 3):
        c = block.card(k, ctx)
        io.fct_IDP = c.int(31, 40, "fct_IDP")
        io.FscaleP = c.real(41, 60, "FscaleP", PRESSURE)
        if io.fct_IDP and io.FscaleP == 0:
            io.FscaleP = ctx.conv(PRESSURE)
        b.inout_functions.append((io, "fct_IDP", io.fct_IDP, c.where(31, 40)))
        if ityp == 3:
            io.lc = c.real(61, 80, "lc", LENGTH)
            if io.lc <= 0:
                ctx.error(c.where(61, 80), kw, "characteristic length must be positive", "lc",
                          c.text(61, 80), "lc > 0 for a non-reflective frontier")
    if ityp in (1, 2, 3) and io.Dist <= 0:
        ctx.error(c1.where(31, 50), kw, "zone distance must be positive", "Dist",
                  c1.text(31, 50), "Dist > 0")
    b.keep("inlet/outlet", uid, block, "inout_ID", b.model.inouts, io)
    b.inout_card1.setdefault(uid, c1)


def resolve_inout(b: Builder) -> None:
    """Surface segments or the three nodes of each condition; function checks."""
    ctx = b.ctx
    m = b.model
    for io in m.inouts.values():
        c1 = b.inout_card1[io.inout_id]
        kw = f"/SPH/INOUT/{io.inout_id}"
        if io.surface_mode == 0 and io.surf_ID > 0:
            surf = m.surfaces.get(io.surf_ID)
            if surf is None:
                ctx.error(c1.where(21, 30), kw, "unknown surface ID", "surf_ID",
                          str(io.surf_ID), "an existing /SURF ID")
            else:
                io.segments = surf.segments.copy()
                if len(io.segments) == 0:
                    ctx.error(c1.where(21, 30), kw, "surface has no segments", "surf_ID",
                              str(io.surf_ID), "a surface with at least one segment")
        elif io.surface_mode == 2:
            idx = []
            for k, uid in enumerate((io.node_ID1, io.node_ID2, io.node_ID3)):
                idx.append(b.node(uid, c1.where(51 + 10 * k, 60 + 10 * k), kw,
                                  f"node_ID{k + 1}"))
            if min(idx) >= 0:
                io.nodes3 = np.array(idx, np.int64)
                io.M, io.M1, io.M2 = (m.node_xyz[i].copy() for i in idx)
    for io, name, fid, where in b.inout_functions:
        if fid == 0:
            continue
        fn = m.functions.get(fid)
        kw = f"/SPH/INOUT/{io.inout_id}"
        if fn is None:
            ctx.error(where, kw, "unknown function ID", name, str(fid), "an existing /FUNCT ID")
        elif len(fn.x) < 2:
            ctx.error(where, kw, f"function {fid} has {len(fn.x)} point(s)", name, str(fid),
                      "a /FUNCT with at least 2 points")


def read_sphglo(block: Block, b: Builder) -> None:
    """``/SPHGLO``: Alpha_sort | Maxsph | Lneigh | Nneigh | Isol2sph, with defaults."""
    c = block.card(0, b.ctx)
    alpha = c.real(1, 20, "Alpha_sort")
    maxsph = c.int(21, 30, "Maxsph")
    lneigh = c.int(31, 40, "Lneigh")
    nneigh = c.int(41, 50, "Nneigh")
    iso = c.int(51, 60, "Isol2sph")
    nneigh = nneigh or (240 if b.ctx.Invers >= 130 else 120)
    b.model.sphglo = SPHGlo(alpha or 0.25, maxsph, lneigh or 120, max(nneigh, 120), iso,
                            block.where())


SHIFT_A_DEFAULT = 0.01
SHIFT_A_MAX = 0.25


def read_sph_shift(block: Block, b: Builder) -> None:
    """``/SPH/SHIFT`` (radsph extension): ``A`` in columns 1-20, blank for 0.01, at most
    0.25 (physics/shifting.py: the shift of a displaced particle is about 3.4 A times its
    displacement, so a larger A overshoots)."""
    c = block.card(0, b.ctx)
    a = c.real(1, 20, "A")
    if a == 0.0:
        a = SHIFT_A_DEFAULT
    if not 0.0 < a <= SHIFT_A_MAX:
        b.ctx.error(c.where(1, 20), block.keyword, "shifting coefficient out of range", "A",
                    repr(a), f"0 < A <= {SHIFT_A_MAX} (blank: {SHIFT_A_DEFAULT})")
        return
    if b.model.sph_shift is not None:
        b.ctx.error(block.where(), block.keyword, "/SPH/SHIFT given twice", "", "",
                    "one /SPH/SHIFT per model")
        return
    b.model.sph_shift = SPHShift(float(a), block.where())
