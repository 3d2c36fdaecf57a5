"""``/SPHBCS``, ``/BCS``, ``/RWALL/PLANE``, ``/RBODY``, ``/INTER/TYPE7``."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import DIMLESS, INERTIA, LENGTH, MASS, STIFFNESS, TIME, VELOCITY
from radsph.model import BCS, SPHBCS, InterType7, RBody, RWallPlane

AXES = {"X": 0, "Y": 1, "Z": 2}


def read_sphbcs(block: Block, b: Builder) -> None:
    """``/SPHBCS/SLIDE|TIED/ID``: ``Dir | frame_ID | grnod_ID | - | Ilev``."""
    ctx = b.ctx
    kw = block.keyword
    kind = block.parts[1]
    uid = b.header_id(block, 2, "sphbcs_ID")
    c = block.card(1, ctx)
    d = c.text(1, 10).upper()
    if d[:1] not in AXES:
        ctx.error(c.where(1, 10), kw, "blank or invalid direction", "Dir", d,
                  "X, Y or Z (the frame axis pointing into the fluid)")
        d = "X"
    obj = SPHBCS(uid, kind, block.title(), d[:1], c.int(11, 20, "frame_ID"),
                 c.int(21, 30, "grnod_ID"), c.int(41, 50, "Ilev"), where=block.where())
    if obj.Ilev not in (0, 1):
        ctx.error(c.where(41, 50), kw, "invalid Ilev", "Ilev", str(obj.Ilev), "0 or 1")
    b.refs(kw, c,
           ("frame", obj.frame_ID, 11, 20, "frame_ID"),
           ("node group", obj.grnod_ID, 21, 30, "grnod_ID"))
    b.keep("SPHBCS", uid, block, "sphbcs_ID", b.model.sphbcs, obj)


def resolve_sphbcs(b: Builder) -> None:
    """Plane origin = frame origin, normal = frame axis ``Dir`` (global frame when 0)."""
    for s in b.model.sphbcs:
        fr = b.model.frames.get(s.frame_ID)
        axes = fr.axes if fr is not None else np.eye(3)
        s.origin = fr.origin.copy() if fr is not None else np.zeros(3)
        s.normal = axes[AXES[s.Dir]].copy()


def read_bcs(block: Block, b: Builder) -> None:
    """``/BCS/ID``: columns 4-6 Tx Ty Tz, 8-10 Rx Ry Rz (0/1), skew_ID, grnod_ID."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 1, "bcs_ID")
    c = block.card(1, ctx)
    codes = []
    for col, name in ((4, "Tx"), (5, "Ty"), (6, "Tz"), (8, "Rx"), (9, "Ry"), (10, "Rz")):
        t = c.raw(col, col).strip() or "0"
        if t not in ("0", "1"):
            ctx.error(c.where(col, col), kw, "invalid code", name, t, "0 or 1")
            t = "0"
        codes.append(int(t))
    obj = BCS(uid, block.title(), *codes, c.int(11, 20, "skew_ID"), c.int(21, 30, "grnod_ID"),
              block.where())
    b.refs(kw, c,
           ("skew", obj.skew_ID, 11, 20, "skew_ID"),
           ("node group", obj.grnod_ID, 21, 30, "grnod_ID", False))
    b.keep("BCS", uid, block, "bcs_ID", b.model.bcs, obj)


def read_rwall(block: Block, b: Builder) -> None:
    """``/RWALL/PLANE/ID``: wall node, Slide, groups, Iform; d, fric...; M or Mass V0; M1."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 2, "rwall_ID")
    c2, c3, c4, c5 = (block.card(i, ctx) for i in (1, 2, 3, 4))
    node_ID, slide = c2.int(1, 10, "node_ID"), c2.int(11, 20, "Slide")
    g1, g2 = c2.int(21, 30, "grnd_ID1"), c2.int(31, 40, "grnd_ID2")
    iform = c2.int(41, 50, "Iform") if ctx.Invers >= 2026 else 0
    d = c3.real(1, 20, "d", LENGTH)
    fric = ffac = 0.0
    ifq = 0
    if slide == 2:
        fric = c3.real(21, 40, "fric")
        ifq = c3.int(81, 90, "ifq")
        ffac = c3.real(61, 80, "ffac") if ifq else 0.0
    diameter = c3.real(41, 60, "Diameter", LENGTH)
    if slide not in (0, 1, 2):
        ctx.error(c2.where(11, 20), kw, "invalid Slide", "Slide", str(slide), "0, 1 or 2")
    mass, v0, M = 0.0, np.zeros(3), np.zeros(3)
    if node_ID == 0:
        M = np.array(c4.reals(3, ["XM", "YM", "ZM"], LENGTH))
    else:
        mass = c4.real(1, 20, "Mass", MASS)
        v0 = np.array(c4.reals(3, ["VX0", "VY0", "VZ0"], VELOCITY, start=21))
    M1 = np.array(c5.reals(3, ["XM1", "YM1", "ZM1"], LENGTH))
    w = RWallPlane(uid, block.title(), node_ID, slide, g1, g2, iform, d, fric, diameter, ffac,
                   ifq, M, M1, mass, v0, where=block.where())
    b.refs(kw, c2,
           ("node group", g1, 21, 30, "grnd_ID1"),
           ("node group", g2, 31, 40, "grnd_ID2"))
    b.rwall_cards.setdefault(uid, (c2, c5))
    b.keep("RWALL", uid, block, "rwall_ID", b.model.rwalls, w)


def resolve_rwall(b: Builder) -> None:
    """Normal (M1 - M)/|M1 - M|; secondary nodes selected on starter positions."""
    m = b.model
    for w in m.rwalls:
        c2, c5 = b.rwall_cards[w.rwall_id]
        kw = f"/RWALL/PLANE/{w.rwall_id}"
        wall_node = -1
        if w.node_ID:
            wall_node = b.node(w.node_ID, c2.where(1, 10), kw, "node_ID")
            if wall_node >= 0:
                w.M = m.node_xyz[wall_node].copy()
        n = w.M1 - w.M
        ln = float(np.linalg.norm(n))
        if ln <= 1e-10:
            b.ctx.error(c5.where(1, 60), kw, "M1 equals M: no normal", "XM1 YM1 ZM1",
                        " ".join(f"{v:g}" for v in w.M1), "a point M1 distinct from M")
            continue
        w.normal = n / ln
        sel: set[int] = set()
        if w.d != 0 and m.n_nodes:
            s = (m.node_xyz - w.M) @ w.normal
            sel.update(int(i) for i in np.nonzero((s >= 0) & (s <= w.d))[0])
        if w.grnd_ID1 in m.groups:
            sel.update(int(i) for i in m.groups[w.grnd_ID1].nodes)
        if w.grnd_ID2 in m.groups:
            sel.difference_update(int(i) for i in m.groups[w.grnd_ID2].nodes)
        sel.discard(wall_node)
        w.secondary_nodes = np.array(sorted(sel), np.int64)


def read_rbody(block: Block, b: Builder) -> None:
    """``/RBODY/ID``: main node, sensor, skew, Ispher, Mass, group, Ikrem, ICoG, surf; J; flags."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 1, "rbody_ID")
    c2, c3, c4, c5 = (block.card(i, ctx) for i in (1, 2, 3, 4))
    r = RBody(uid, block.title(), c2.int(1, 10, "node_ID"), c2.int(11, 20, "sens_ID"),
              c2.int(21, 30, "Skew_ID"), c2.int(31, 40, "Ispher"),
              c2.real(41, 60, "Mass", MASS), c2.int(61, 70, "grnd_ID"),
              c2.int(71, 80, "Ikrem"), c2.int(81, 90, "ICoG"), c2.int(91, 100, "surf_ID"),
              where=block.where())
    r.Jxx, r.Jyy, r.Jzz = c3.reals(3, ["Jxx", "Jyy", "Jzz"], INERTIA)
    r.Jxy, r.Jyz, r.Jxz = c4.reals(3, ["Jxy", "Jyz", "Jxz"], INERTIA)
    r.Ioptoff, r.Ifail = c5.int(1, 10, "Ioptoff"), c5.int(11, 20, "Ifail")
    b.refs(kw, c2,
           ("node", r.node_ID, 1, 10, "node_ID", False),
           ("skew", r.Skew_ID, 21, 30, "Skew_ID"),
           ("node group", r.grnd_ID, 61, 70, "grnd_ID", False),
           ("surface", r.surf_ID, 91, 100, "surf_ID"),
           ("sensor", r.sens_ID, 11, 20, "sens_ID"))
    b.keep("RBODY", uid, block, "rbody_ID", b.model.rbodies, r)


def read_inter7(block: Block, b: Builder) -> None:
    """``/INTER/TYPE7/ID``: every field of the 2026 format, then the starter defaults."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 2, "inter_ID")
    c = [block.card(i, ctx) for i in range(1, 8)]
    it = InterType7(uid, block.title(), c[0].int(1, 10, "grnd_IDs"),
                    c[0].int(11, 20, "surf_IDm"), where=block.where())
    for name, c1, c2 in (("Istf", 21, 30), ("Ithe", 31, 40), ("Igap", 41, 50),
                         ("Ibag", 61, 70), ("Idel", 71, 80), ("Icurv", 81, 90),
                         ("Iadm", 91, 100)):
        setattr(it, name, c[0].int(c1, c2, name))
    it.Fscalegap = c[1].real(1, 20, "Fscalegap")
    it.Gap_max = c[1].real(21, 40, "Gap_max", LENGTH)
    it.Fpenmax = c[1].real(41, 60, "Fpenmax")
    it.Itied = c[1].int(81, 90, "Itied")
    it.Ists = c[1].int(91, 100, "Ists")
    it.Stmin = c[2].real(1, 20, "Stmin", STIFFNESS)
    it.Stmax = c[2].real(21, 40, "Stmax", STIFFNESS)
    it.mesh_size = c[2].real(41, 60, "mesh_size")
    it.dtmin = c[2].real(61, 80, "dtmin", TIME)
    it.Irem_gap = c[2].int(81, 90, "Irem_gap")
    it.Irem_i2 = c[2].int(91, 100, "Irem_i2")
    k = 3
    if it.Icurv in (1, 2):
        k += 1  # node_ID1 node_ID2 of the curvature card
    c5, c6, c7 = (block.card(k + 1 + j, ctx) for j in range(3))
    it.Stfac = c5.real(1, 20, "Stfac", STIFFNESS if it.Istf == 1 else DIMLESS)
    it.Fric = c5.real(21, 40, "Fric")
    it.Gapmin = c5.real(41, 60, "Gapmin", LENGTH)
    it.Tstart = c5.real(61, 80, "Tstart", TIME)
    it.Tstop = c5.real(81, 100, "Tstop", TIME)
    ibc = []
    for col, name in ((8, "IBCx"), (9, "IBCy"), (10, "IBCz")):
        t = c6.raw(col, col).strip() or "0"
        if t not in ("0", "1"):
            ctx.error(c6.where(col, col), kw, "invalid flag", name, t, "0 or 1")
            t = "0"
        ibc.append(int(t))
    it.IBC = tuple(ibc)
    it.Inacti = c6.int(31, 40, "Inacti")
    it.VIS_S = c6.real(41, 60, "VIS_S")
    it.VIS_F = c6.real(61, 80, "VIS_F")
    it.Bumult = c6.real(81, 100, "Bumult")
    it.Ifric = c7.int(1, 10, "Ifric")
    it.Ifiltr = c7.int(11, 20, "Ifiltr")
    it.Xfreq = c7.real(21, 40, "Xfreq")
    it.Iform = c7.int(41, 50, "Iform")
    it.sens_ID = c7.int(51, 60, "sens_ID")
    it.fct_IDF = c7.int(61, 70, "fct_IDF")
    it.AscaleF = c7.real(71, 90, "AscaleF", TIME)
    it.fric_ID = c7.int(91, 100, "fric_ID")
    # starter defaults
    it.Stfac = it.Stfac or 1.0
    it.Tstop = it.Tstop or 1e30
    it.VIS_S = it.VIS_S or 0.05
    if it.VIS_F == 0 and it.Fric != 0:
        it.VIS_F = 1.0
    it.Bumult = it.Bumult or 0.2
    b.later("node group", it.grnd_IDs, c[0].where(1, 10), kw, "grnd_IDs", False)
    b.later("surface", it.surf_IDm, c[0].where(11, 20), kw, "surf_IDm", False)
    b.refs(kw, c7,
           ("function", it.fct_IDF, 61, 70, "fct_IDF"),
           ("sensor", it.sens_ID, 51, 60, "sens_ID"))
    b.keep("interface", uid, block, "inter_ID", b.model.inter7, it)
