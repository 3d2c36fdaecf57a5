"""Writes decks/all_keywords_0000.rad and _0001.rad (run: python make_all_keywords.py)."""

from __future__ import annotations

import os

try:
    from .deckgen import begin_lines, card, i10, r20, s10
except ImportError:  # run as a script
    from deckgen import begin_lines, card, i10, r20, s10

HERE = os.path.dirname(os.path.abspath(__file__))


def reals(*v):
    return card(*(r20(x) for x in v))


def ints(*v):
    return card(*(i10(x) for x in v))


def starter(units_in=("kg", "m", "s"), units_work=("kg", "m", "s")) -> str:
    L = begin_lines("allkw", units_in, units_work) + ["/TITLE", "Every supported keyword"]
    nodes = []
    nid = 1
    for i in range(6):
        for j in range(2):
            for k in range(2):
                nodes.append((nid, 0.05 + 0.1 * i, 0.05 + 0.1 * j, 0.05 + 0.1 * k))
                nid += 1
    nodes += [(101, 0.0, 0.0, 0.0), (102, 0.0, 0.2, 0.0), (103, 0.0, 0.2, 0.2),
              (104, 0.0, 0.0, 0.2), (111, 0.3, 0.0, 0.0), (112, 0.3, 0.2, 0.0),
              (113, 0.3, 0.0, 0.2), (201, 2.3, 0.0, 0.0), (202, 2.3, 0.0, 0.2),
              (203, 2.3, 0.2, 0.0), (301, 0.0, 0.0, 0.0), (302, 0.3, 0.0, 0.0),
              (303, 0.6, 0.0, 0.0), (304, 0.0, 0.0, 0.2), (305, 0.3, 0.0, 0.2),
              (306, 0.6, 0.0, 0.2), (401, 0.15, 0.1, 0.0), (500, 0.3, -0.1, 0.1),
              (601, 2.05, 0.05, 0.05), (602, 2.15, 0.05, 0.05), (603, 2.15, 0.15, 0.05)]
    L += ["/NODE"] + [card(i10(n), r20(x), r20(y), r20(z)) for n, x, y, z in nodes]
    L += ["/PART/1", "fluid", ints(1, 1),
          "/PART/2", "second fluid", ints(2, 2),
          "/PART/3", "wall shells", card(i10(3), i10(3), i10(0), r20(0.002)),
          "/PART/4", "wall triangles", ints(4, 3, 7),
          "/PROP/TYPE34/1", "sph 1",
          card(r20(1.0), r20(0.0), r20(0.0), r20(0.1), i10(0), i10(3)),
          card(i10(1), r20(0.0), r20(0.5), i10(""), r20(0.0), r20(0.0)),
          reals(1.5),
          "/PROP/SPH/2", "sph 2",
          card(r20(2.0), r20(1.5), r20(0.5), r20(0.0), i10(1), i10(0)),
          card(i10(-1), r20(0.11), r20(0.0)),
          "",
          "/PROP/SHELL/3", "shell prop",
          card(i10(24), i10(2), i10(1), i10(0), i10(1), i10(""), r20(0.3)),
          reals(0.01, 0.02, 0.03, 0.04, 0.05),
          card(i10(5), i10(""), r20(0.003), r20(0.8), i10(""), i10(1), i10(2), i10(3)),
          "/PROP/TYPE1/4", "shell prop 2", ints(0), reals(), card(i10(1), i10(""), r20(0.004)),
          "/MAT/HYDRO/1", "water", reals(1000.0), reals(1e-6, 0.0),
          "/EOS/POLYNOMIAL/1", "water eos", reals(1e5, 2.2e6, 3.0, 4.0),
          reals(0.1, 0.2, 5e4, 1e5, 0.3),
          "/MAT/HYD_VISC/2", "oil", reals(1000.0, 999.0), reals(1e-3, -1e4),
          "/EOS/POLYNOMIAL/2", "oil eos", reals(0.0, 2e6), reals(),
          "/MAT/HYDPLA/5", "metal", reals(7800.0), reals(2e11, 0.3),
          reals(3e8, 1e8, 0.5, 0.2, 5e8), reals(0.0),
          "/MAT/ELAST/3", "steel", reals(7800.0, 7900.0), reals(2.1e11, 0.5),
          "/FUNCT/1", "inlet velocity", reals(0.0, 2.0), reals(10.0, 2.0),
          "/FUNCT/2", "unit", reals(0.0, 1.0), reals(1.0, 1.0),
          "/FUNCT/3", "density ratio", reals(0.0, 1.0), reals(1.0, 1.1),
          "/FRAME/FIX/1", "global", reals(0, 0, 0), reals(0, 1, 0), reals(0, 0, 1),
          "/FRAME/FIX/2", "face x=0.6", reals(0.6, 0, 0), reals(0, -1, 0), reals(0, 0, 1),
          "/FRAME/FIX/3", "skewed", reals(1, 1, 1), reals(0, 2, 0), reals(0.1, 0, 1),
          "/SKEW/FIX/1", "skew blank y", reals(1, 2, 3), reals(), reals(0, 0, 2),
          "/SKEW/FIX/2", "skew 45", reals(0, 0, 0), reals(1, 1, 0), reals(0, 0, 1),
          "/SPHGLO", card(r20(0.3), i10(0), i10(100), i10(200), i10(0)),
          "/SPHCEL/1", "#  node_ID      Flag                MASS"]
    L += [ints(n) for n in range(1, 25)]
    L += ["/SPHCEL/2", card(i10(601), i10(1), r20(1.0)), card(i10(602), i10(2), r20(0.001)),
          card(i10(603), i10(0), r20(1.2)),
          "/SPH/RESERVE/1", ints(10),
          "/SHELL/3", card(ints(1, 301, 302, 305, 304), i10(""), r20(30.0), r20(0.005)),
          ints(2, 302, 303, 306, 305),
          "/SH3N/4", card(ints(1, 301, 302, 401), i10(""), i10(""), i10(""), r20(10.0),
                          r20(0.006)),
          "/GRNOD/NODE/1", "nodes 1 3", ints(1, 2, 3, -2),
          "/GRNOD/PART/2", "fluid with reserve", ints(1),
          "/GRNOD/PART/3", "wall", ints(3, 4),
          "/GRNOD/NODE/4", "rbody main", ints(500),
          "/GRNOD/GENE/5", "ranges", ints(1, 6, 101, 104),
          "/SURF/SEG/1", "inlet x=0", ints(1, 101, 102, 103, 104),
          "/SURF/SEG/2", "section triangle", ints(1, 111, 112, 113),
          "/SURF/PART/3", "wall", ints(3, -4),
          "/SPH/INOUT/1", "inlet", card(ints(1, 1, 1), r20(0.25)),
          card(i10(3), r20(0.0), r20(""), i10(""), i10(0), r20(2e5)), ints(1),
          "/SPH/INOUT/2", "outlet",
          card(ints(2, 1, 0), r20(0.25), ints(0, 0, 0), r20(50.0)),
          reals(0.6, 0, 0), reals(0.6, 0, 0.2), reals(0.6, 0.2, 0),
          card(i10(""), i10(""), i10(""), i10(2), r20(0.0)), "",
          "/SPH/INOUT/3", "section", card(ints(4, 1, 2), r20(0.0), ints(0, 0, 0), r20(10.0)),
          "/SPH/INOUT/4", "frontier", card(ints(3, 2, 0), r20(0.15), ints(201, 202, 203), r20(0.0)),
          card(i10(""), i10(""), i10(""), i10(0), r20(1e5), r20(0.5)), "",
          "/SPHBCS/SLIDE/1", "floor z=0", card(s10("Z"), ints(1, 1), i10(""), i10(1)),
          "/SPHBCS/TIED/2", "end x=0.6", card(f"{'X':<10}", ints(2, 0), i10(""), i10(0)),
          "/BCS/1", "fix main", card("   111 111", ints(1, 4)),
          "/GRAV/1", "gravity",
          card(ints(2), s10("Y"), ints(0, 0, 2), i10(""), r20(""), r20(-9.81)),
          "/GRAV/2", "unit gravity", card(ints(0), s10("Z"), ints(0, 0, 0)),
          "/INIVEL/TRA/1", "initial v", card(reals(1.5, 0, 0), ints(2, 2)), card(r20(0.0), i10(0)),
          "/IMPVEL/1", "move main", card(ints(2), s10("X"), ints(0, 0, 4, 3, 0)),
          reals(0.0, 2.0, 0.001, 0.0),
          "/RWALL/PLANE/1", "floor wall", ints(0, 2, 2, 1, 0),
          card(r20(0.06), r20(0.1), r20(0.0), r20(0.5), i10(1)), reals(0, 0, 0), reals(0, 0, 1),
          "/RWALL/PLANE/2", "moving wall", ints(500, 0, 0, 0, 0), reals(0.0),
          reals(2.0, 1.0, 0.0, 0.0),
          reals(0.3, -0.1, 1.1),
          "/RBODY/1", "wall body", card(ints(500, 0, 0, 0), r20(5.0), ints(3, 1, 1, 3)),
          reals(1, 2, 3), reals(0.1, 0.2, 0.3), ints(0, 0),
          "/INTER/TYPE7/1", "fluid-wall", ints(2, 3, 0, 0, 0, "", 0, 0, 0, 0),
          card(reals(0, 0, 0), r20(""), ints(0, 0)), card(reals(0, 0, 0, 0), ints(0, 0)),
          reals(0.0, 0.2, 0.01, 0.0, 0.0), card("       011", r20(""), i10(0), reals(0, 0, 0)),
          card(ints(0, 0), r20(0.0), ints(1, 0, 0), r20(0.0), i10(0)),
          "/TH/SPH_FLOW/1", "flows", f"{'FLOW':<10}", ints(2, 3),
          "/TH/NODE/2", "nodes", f"{'DEF':<10}{'V':<10}", card(ints(1, 1), " probe one"),
          card(ints(500, 0), " main"),
          "/TH/SPHCEL/3", "cells", f"{'DENS':<10}{'OFF':<10}", card(ints(1, 0), " p1"),
          card(ints(2, 0), " p2"),
          "/END"]
    return "\n".join(L) + "\n"


ENGINE = """#RADIOSS ENGINE
/RUN/allkw/1
0.5
/TFILE/4
1e-3
/ANIM/DT
0 0.01 0.4 0 0
/ANIM/ELEM/DENS
/ANIM/VECT/VEL
/DT
0.8 1e-9
/DT/SPHCEL/DEL
0.5 1e-8
/DT/NODA/CST
0.7 1e-7 5
/PRINT/-10/50
/VERS/2026
/RFILE/500
/END
"""

if __name__ == "__main__":
    with open(os.path.join(HERE, "decks", "all_keywords_0000.rad"), "w") as fh:
        fh.write(starter())
    with open(os.path.join(HERE, "decks", "all_keywords_0001.rad"), "w") as fh:
        fh.write(ENGINE)
