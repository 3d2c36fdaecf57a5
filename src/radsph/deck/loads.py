"""``/GRAV``, ``/INIVEL/TRA``, ``/IMPVEL``."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import ACCEL, FREQ, TIME, VELOCITY
from radsph.model import Grav, ImpVel, IniVel


def _scale(card, c1: int, c2: int, name: str, dim, ctx) -> float:
    """A scale factor: blank or 0 means 1 input unit, converted."""
    return card.real(c1, c2, name, dim) or ctx.conv(dim)


def read_grav(block: Block, b: Builder) -> None:
    """``/GRAV/ID``: funct_IDT | DIR | skew_ID | sensor_ID | grnod_ID | - | Ascale_x | Fscale_Y."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 1, "grav_ID")
    c = block.card(1, ctx)
    d = c.text(11, 20).upper()[:1]
    if d not in ("X", "Y", "Z"):
        ctx.warn(c.where(11, 20), kw, "direction is not X, Y or Z: Z is used", "DIR",
                 c.text(11, 20), "X, Y or Z")
        d = "Z"
    g = Grav(uid, block.title(), c.int(1, 10, "funct_IDT"), d, c.int(21, 30, "skew_ID"),
             c.int(31, 40, "sensor_ID"), c.int(41, 50, "grnod_ID"),
             _scale(c, 61, 80, "Ascale_x", TIME, ctx), _scale(c, 81, 100, "Fscale_Y", ACCEL, ctx),
             block.where())
    b.refs(kw, c,
           ("function", g.funct_IDT, 1, 10, "funct_IDT"),
           ("skew", g.skew_ID, 21, 30, "skew_ID"),
           ("node group", g.grnod_ID, 41, 50, "grnod_ID"),
           ("sensor", g.sensor_ID, 31, 40, "sensor_ID"))
    b.keep("GRAV", uid, block, "grav_ID", b.model.gravs, g)


def read_inivel(block: Block, b: Builder) -> None:
    """``/INIVEL/TRA/ID``: Vx Vy Vz | grnod_ID | skew_ID; Tstart | sens_ID."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 2, "inivel_ID")
    c, c3 = block.card(1, ctx), block.card(2, ctx)
    vx, vy, vz = c.reals(3, ["Vx", "Vy", "Vz"], VELOCITY)
    v = IniVel(uid, block.title(), vx, vy, vz, c.int(61, 70, "grnod_ID"),
               c.int(71, 80, "skew_ID"), c3.real(1, 20, "Tstart", TIME),
               c3.int(21, 30, "sens_ID"), block.where())
    if v.grnod_ID == 0:
        ctx.error(c.where(61, 70), kw, "no node group defined", "grnod_ID", "0",
                  "the ID of a /GRNOD")
    b.refs(kw, c,
           ("node group", v.grnod_ID, 61, 70, "grnod_ID"),
           ("skew", v.skew_ID, 71, 80, "skew_ID"))
    b.later("sensor", v.sens_ID, c3.where(21, 30), kw, "sens_ID")
    b.keep("INIVEL", uid, block, "inivel_ID", b.model.inivels, v)


def global_inivel(b: Builder) -> None:
    """``V_global``: the /INIVEL vector rotated from its skew (or frame) to global axes."""
    for v in b.model.inivels:
        loc = np.array([v.Vx, v.Vy, v.Vz])
        fr = b.model.skews.get(v.skew_ID) or b.model.frames.get(v.skew_ID)
        v.V_global = loc @ fr.axes if (v.skew_ID and fr is not None) else loc


def read_impvel(block: Block, b: Builder) -> None:
    """``/IMPVEL/ID``: funct_IDT Dir skew sensor grnod frame Icoor; Ascale_x Fscale_Y Tstart
    Tstop (0 -> inf)."""
    ctx = b.ctx
    kw = block.keyword
    uid = b.header_id(block, 1, "impvel_ID")
    c, c3 = block.card(1, ctx), block.card(2, ctx)
    d = c.text(11, 20).upper()
    if d not in ("X", "Y", "Z", "XX", "YY", "ZZ"):
        ctx.error(c.where(11, 20), kw, "invalid direction", "Dir", d, "X, Y, Z, XX, YY or ZZ")
        d = "X"
    vdim = FREQ if len(d) == 2 else VELOCITY
    tstop = c3.real(61, 80, "Tstop", TIME)
    v = ImpVel(uid, block.title(), c.int(1, 10, "funct_IDT"), d, c.int(21, 30, "skew_ID"),
               c.int(31, 40, "sensor_ID"), c.int(41, 50, "grnod_ID"), c.int(51, 60, "frame_ID"),
               c.int(61, 70, "Icoor"), _scale(c3, 1, 20, "Ascale_x", TIME, ctx),
               _scale(c3, 21, 40, "Fscale_Y", vdim, ctx), c3.real(41, 60, "Tstart", TIME),
               tstop if tstop != 0 else np.inf, block.where())
    if v.skew_ID and v.frame_ID:
        ctx.error(c.where(21, 60), kw, "give a skew or a frame, not both", "skew_ID/frame_ID",
                  f"{v.skew_ID}/{v.frame_ID}", "one of them 0")
    b.refs(kw, c,
           ("function", v.funct_IDT, 1, 10, "funct_IDT", False),
           ("skew", v.skew_ID, 21, 30, "skew_ID"),
           ("frame", v.frame_ID, 51, 60, "frame_ID"),
           ("node group", v.grnod_ID, 41, 50, "grnod_ID", False),
           ("sensor", v.sensor_ID, 31, 40, "sensor_ID"))
    b.keep("IMPVEL", uid, block, "impvel_ID", b.model.impvels, v)
