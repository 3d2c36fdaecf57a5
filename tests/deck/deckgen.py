"""Helpers to write fixed-column test decks: 10-character integers, 20-character reals."""

from __future__ import annotations


def i10(v) -> str:
    """Right-aligned 10-column integer field ('' or None -> blank)."""
    return " " * 10 if v is None or v == "" else f"{v:>10}"


def r20(v) -> str:
    """Right-aligned 20-column real field ('' or None -> blank)."""
    if v is None or v == "":
        return " " * 20
    return f"{v:>20}" if isinstance(v, str) else f"{v:>20.10g}"


def s10(v) -> str:
    return f"{v:>10}"


def card(*fields: str) -> str:
    """Join already formatted fields into one line (trailing blanks removed)."""
    return "".join(fields).rstrip()


def node_lines(nodes) -> list[str]:
    """``/NODE`` data lines from (id, x, y, z)."""
    return [card(i10(n), r20(x), r20(y), r20(z)) for n, x, y, z in nodes]


def begin_lines(runname: str, units, work=None, invers: int = 2026) -> list[str]:
    """``#RADIOSS STARTER`` and ``/BEGIN`` with input units and work units (3x20 each)."""
    return ["#RADIOSS STARTER", "/BEGIN", runname, i10(invers),
            card(*(f"{u:>20}" for u in units)), card(*(f"{u:>20}" for u in work or units))]


def channel(length_scale: float = 1.0, time_scale: float = 1.0, units=("kg", "m", "s"),
            work=None) -> str:
    """The channel starter deck: water box 6x4x4 (spacing 0.01 m), inlet, outlet, section.

    ``length_scale``/``time_scale``: value of 1 m and 1 s in the deck's input units.
    """
    L, T = length_scale, time_scale
    rho = 1000.0 / L**3
    c = 20.0 * L / T
    out = begin_lines("channel", units, work) + [
        "/TITLE", "Small water channel with inlet, outlet and control section"]
    nodes = []
    nid = 1
    for i in range(6):
        for j in range(4):
            for k in range(4):
                nodes.append((nid, (0.005 + 0.01 * i) * L, (0.005 + 0.01 * j) * L,
                              (0.005 + 0.01 * k) * L))
                nid += 1
    inlet_nodes = {}
    for j in range(3):
        for k in range(3):
            uid = 1001 + 3 * j + k
            inlet_nodes[(j, k)] = uid
            nodes.append((uid, 0.0, 0.02 * j * L, 0.02 * k * L))
    out += ["/NODE", "#  node_ID                   X                   Y                   Z"]
    out += node_lines(nodes)
    out += ["/PART/1", "water", card(i10(1), i10(1)),
            "/PROP/TYPE34/1", "water particles",
            card(r20(1000.0 * 1e-6), r20(0.0), r20(0.0), r20(0.0), i10(0), i10(0)),
            card(i10(-1), r20(0.0), r20(0.0)), "",
            "/MAT/HYDRO/1", "water", card(r20(rho), r20("")), card(r20(0.0), r20(0.0)),
            "/EOS/POLYNOMIAL/1", "water EOS",
            card(r20(0.0), r20(rho * c * c), r20(0.0), r20(0.0)),
            card(r20(0.0), r20(0.0), r20(0.0), r20(0.0), r20(0.0)),
            "/FUNCT/1", "inlet normal velocity (m/s; not converted)",
            card(r20(0.0), r20(1.0)), card(r20(1.0), r20(1.0)),
            "/SPHCEL/1", "#  node_ID      Flag                MASS"]
    out += [card(i10(n), i10(0)) for n, *_ in nodes[:96]]
    out += ["/SPH/RESERVE/1", i10(200), "/SURF/SEG/1", "inlet x=0"]
    seg = 1
    for j in range(2):
        for k in range(2):
            q = (inlet_nodes[(j, k)], inlet_nodes[(j + 1, k)], inlet_nodes[(j + 1, k + 1)],
                 inlet_nodes[(j, k + 1)])
            out.append(card(i10(seg), *(i10(n) for n in q)))
            seg += 1
    out += ["/SPH/INOUT/1", "inlet",
            card(i10(1), i10(1), i10(1), r20(0.025 * L)),
            card(i10(0), r20(rho), r20(""), i10(""), i10(""), i10(0), r20(0.0)),
            card(i10(1)),
            "/SPH/INOUT/2", "outlet",
            card(i10(2), i10(1), i10(0), r20(0.025 * L), i10(0), i10(0), i10(0), r20(0.0)),
            card(r20(0.06 * L), r20(0.0), r20(0.0)),
            card(r20(0.06 * L), r20(0.0), r20(0.04 * L)),
            card(r20(0.06 * L), r20(0.04 * L), r20(0.0)),
            card(i10(""), i10(""), i10(""), i10(0), r20(0.0)), "",
            "/SPH/INOUT/3", "section x=0.03",
            card(i10(4), i10(1), i10(0), r20(0.0), i10(0), i10(0), i10(0), r20(0.0)),
            card(r20(0.03 * L), r20(0.0), r20(0.0)),
            card(r20(0.03 * L), r20(0.0), r20(0.04 * L)),
            card(r20(0.03 * L), r20(0.04 * L), r20(0.0)),
            "/TH/SPH_FLOW/1", "flows", f"{'FLOW':<10}", card(i10(2), i10(3)),
            "/FRAME/FIX/1", "global, at the origin",
            card(r20(0.0), r20(0.0), r20(0.0)), card(r20(0.0), r20(1.0), r20(0.0)),
            card(r20(0.0), r20(0.0), r20(1.0)),
            "/FRAME/FIX/2", "wall y=0.04, y' = -y",
            card(r20(0.0), r20(0.04 * L), r20(0.0)), card(r20(0.0), r20(-1.0), r20(0.0)),
            card(r20(0.0), r20(0.0), r20(1.0)),
            "/FRAME/FIX/3", "wall z=0.04, z' = -z",
            card(r20(0.0), r20(0.0), r20(0.04 * L)), card(r20(0.0), r20(1.0), r20(0.0)),
            card(r20(0.0), r20(0.0), r20(-1.0))]
    for k, (d, f) in enumerate((("Y", 1), ("Y", 2), ("Z", 1), ("Z", 3))):
        out += [f"/SPHBCS/SLIDE/{k + 1}", f"wall {k + 1}",
                card(s10(d), i10(f), i10(0), i10(""), i10(0))]
    out += ["/END"]
    return "\n".join(out) + "\n"


def channel_engine(tstop: float = 0.01) -> str:
    return "\n".join([
        "#RADIOSS ENGINE", "/RUN/channel/1", f"{tstop}", "/TFILE/4", "1.0E-4",
        "/ANIM/DT", "0.0 1.0E-3", "/ANIM/ELEM/DENS", "/ANIM/ELEM/P", "/ANIM/VECT/VEL",
        "/DT/SPHCEL/STOP", "0.3 0.0", "/PRINT/-100", "/VERS/2026", "/END", ""])
