"""``/PART``, ``/PROP/TYPE34`` (= ``/PROP/SPH``), ``/PROP/SHELL`` (= ``/PROP/TYPE1``)."""

from __future__ import annotations

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import LENGTH, MASS
from radsph.model import Part, PropShell, PropSPH


def read_part(block: Block, b: Builder) -> None:
    """``/PART/ID``: title; ``prop_ID | mat_ID | subset_ID | Thick [L]``."""
    uid = b.header_id(block, 1, "part_ID")
    c = block.card(1, b.ctx)
    part = Part(uid, block.title(), c.int(1, 10, "prop_ID"), c.int(11, 20, "mat_ID"),
                c.int(21, 30, "subset_ID"), c.real(31, 50, "Thick", LENGTH), block.where())
    b.keep("part", uid, block, "part_ID", b.model.parts, part)
    b.part_cards.setdefault(uid, c)
    b.later("property", part.prop_id, c.where(1, 10), block.keyword, "prop_ID", False)
    b.later("material", part.mat_id, c.where(11, 20), block.keyword, "mat_ID", False)


def read_prop_sph(block: Block, b: Builder) -> None:
    """``/PROP/TYPE34/ID``: 2026 format (3 cards) or 2019 format (2 cards) by Invers."""
    ctx = b.ctx
    uid = b.header_id(block, 2, "prop_ID")
    c2, c3, c4 = block.card(1, ctx), block.card(2, ctx), block.card(3, ctx)
    mp = c2.real(1, 20, "mp", MASS)
    qa = c2.real(21, 40, "qa")
    qb = c2.real(41, 60, "qb")
    alpha_cs = c2.real(61, 80, "alpha_cs")
    skew_ID = c2.int(81, 90, "skew_ID")
    h_1D = c2.int(91, 100, "h_1D") if ctx.Invers >= 2019 else 0
    order = c3.int(1, 10, "Order")
    h = c3.real(11, 30, "h", LENGTH)
    xi = c3.real(31, 50, "Xi_Stab")
    hmin = hmax = hcst = 0.0
    if ctx.Invers >= 2026:
        hmin = c3.real(61, 80, "hmin")
        hmax = c3.real(81, 100, "hmax")
        hcst = c4.real(1, 20, "hcst")
    if h_1D not in (0, 1, 2, 3):
        ctx.error(c2.where(91, 100), block.keyword, "invalid h_1D", "h_1D", str(h_1D),
                  "0, 1, 2 or 3")
    if order not in (-1, 0, 1):
        ctx.error(c3.where(1, 10), block.keyword, "invalid Order", "Order", str(order),
                  "-1, 0 or 1")
    if h_1D == 3:
        hmin = hmin or 0.2
        hmax = hmax or 2.0
        hcst = hcst or 1.2
    if mp <= 0:
        ctx.warn(c2.where(1, 20), block.keyword, "particle mass not given: mp set to 1",
                 "mp", c2.text(1, 20), "mp > 0 unless every particle gives its MASS")
        mp = 1.0
    prop = PropSPH(uid, block.title(), mp, qa or 2.0, qb or 1.0, alpha_cs, skew_ID, h_1D,
                   order, h, xi, hmin, hmax, hcst, block.where())
    b.later("skew", skew_ID, c2.where(81, 90), block.keyword, "skew_ID")
    b.keep("property", uid, block, "prop_ID", b.model.props_sph, prop)


def read_prop_shell(block: Block, b: Builder) -> None:
    """``/PROP/SHELL/ID``: flags; Hm Hf Hr Dm Dn; N, Thick [L], Ashear, Ithick, Iplas, Ipos."""
    ctx = b.ctx
    uid = b.header_id(block, 2, "prop_ID")
    c2, c3, c4 = block.card(1, ctx), block.card(2, ctx), block.card(3, ctx)
    prop = PropShell(
        uid, block.title(),
        Ishell=c2.int(1, 10, "Ishell"), Ismstr=c2.int(11, 20, "Ismstr"),
        Ish3n=c2.int(21, 30, "Ish3n"), Idrill=c2.int(31, 40, "Idrill"),
        Ipinch=c2.int(41, 50, "Ipinch"), P_Thick_Fail=c2.real(61, 80, "P_Thick_Fail"),
        Hm=c3.real(1, 20, "Hm"), Hf=c3.real(21, 40, "Hf"), Hr=c3.real(41, 60, "Hr"),
        Dm=c3.real(61, 80, "Dm"), Dn=c3.real(81, 100, "Dn"),
        N=c4.int(1, 10, "N"), Thick=c4.real(21, 40, "Thick", LENGTH),
        Ashear=c4.real(41, 60, "Ashear"), Ithick=c4.int(71, 80, "Ithick"),
        Iplas=c4.int(81, 90, "Iplas"), Ipos=c4.int(91, 100, "Ipos"), where=block.where())
    b.keep("property", uid, block, "prop_ID", b.model.props_shell, prop)
