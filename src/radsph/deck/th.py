"""``/TH/SPH_FLOW``, ``/TH/NODE``, ``/TH/SPHCEL`` (and the ``/ATH`` .. ``/ITH`` prefixes)."""

from __future__ import annotations

from radsph.deck.builder import Builder
from radsph.deck.fields import parse_int
from radsph.deck.lines import Block
from radsph.deck.sets import id_list
from radsph.model import THGroup

TH_PREFIXES = {"TH", "ATH", "BTH", "CTH", "DTH", "ETH", "FTH", "GTH", "HTH", "ITH"}
VARIABLES = {
    "SPH_FLOW": {"DEF", "FLOW"},
    "NODE": {"DEF", "D", "V", "A", "VR", "AR", "XYZ", "DX", "DY", "DZ", "VX", "VY", "VZ",
             "AX", "AY", "AZ", "VRX", "VRY", "VRZ", "ARX", "ARY", "ARZ", "X", "Y", "Z",
             "TEMP", "REACX", "REACY", "REACZ", "REACXX", "REACYY", "REACZZ", "DRX", "DRY",
             "DRZ", "PEXT"},
    "SPHCEL": {"DEF", "STRESS", "OFF", "SX", "SY", "SZ", "SXY", "SYZ", "SXZ", "IE", "DENS",
               "VOL", "WFVIS", "DIAMETER", "TEMP", "PLAS"},
}


def read_th(block: Block, b: Builder) -> None:
    """Title, variable keywords (10 characters, 10 per line), then the objects."""
    ctx = b.ctx
    kw = block.keyword
    kind = block.parts[1]
    uid = b.header_id(block, 2, "thgroup_ID")
    variables: list[str] = []
    i = 1
    while i < len(block.lines):
        c = block.card(i, ctx)
        first = c.text(1, 10)
        if first and parse_int(first) is not None:
            break
        for k in range(10):
            v = c.text(1 + 10 * k, 10 + 10 * k).upper()
            if not v:
                continue
            if v not in VARIABLES[kind]:
                ctx.error(c.where(1 + 10 * k, 10 + 10 * k), kw, "unknown variable", "var", v,
                          ", ".join(sorted(VARIABLES[kind])))
            variables.append(v)
        i += 1
    if not variables:
        ctx.error(block.card(1, ctx).where(), kw, "no variable requested", "var", "",
                  "variable keywords such as DEF")
    th = THGroup(kind, uid, block.title(), variables, [], where=block.where())
    th.prefix = block.parts[0]
    if kind == "SPH_FLOW":
        for v, c, c1 in id_list(block, b, "inout_ID", i):
            th.objects.append(v)
            b.th_refs.append((th, v, c.where(c1, c1 + 9)))
    else:
        for j in range(i, len(block.lines)):
            c = block.card(j, ctx)
            if c.is_blank():
                continue
            oid = c.int(1, 10, "node_ID" if kind == "NODE" else "elem_ID")
            th.objects.append(oid)
            th.skews.append(c.int(11, 20, "skew_ID") if kind == "NODE" else 0)
            th.names.append(c.text(21, 100))
            b.th_refs.append((th, oid, c.where(1, 10)))
    b.register("TH group", uid * 1000 + sorted(VARIABLES).index(kind), block.where(), kw,
               "thgroup_ID")
    b.model.th_groups.append(th)


def check_th(b: Builder) -> None:
    """Objects exist; /TH/SPH_FLOW names no inlet (Radioss refuses it)."""
    m = b.model
    for th, oid, where in b.th_refs:
        kw = f"/{th.prefix}/{th.keyword}/{th.thgroup_id}"
        if th.keyword == "SPH_FLOW":
            io = m.inouts.get(oid)
            if io is None:
                b.ctx.error(where, kw, "unknown /SPH/INOUT ID", "inout_ID", str(oid),
                            "an existing /SPH/INOUT ID")
            elif io.Ityp == 1:
                b.ctx.error(where, kw, "refers to an inlet, which has no flow output",
                            "inout_ID", str(oid), "an outlet, frontier or control section")
        elif th.keyword == "NODE":
            b.ref("node", oid, where, kw, "node_ID", False)
        else:
            b.ref("SPH particle", oid, where, kw, "elem_ID", False)
    for th in m.th_groups:
        for k, s in enumerate(th.skews):
            if s:
                b.later("skew", s, th.where, f"/{th.prefix}/{th.keyword}/{th.thgroup_id}",
                        f"skew_ID of object {th.objects[k]}")
