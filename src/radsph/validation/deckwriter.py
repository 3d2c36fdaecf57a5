"""Writer of Radioss block-format starter cards and of the free-format engine deck.

Layout rules (shared/spec/radioss_sph_inout.md sec. 1.0):

* integers take 10 columns, right-aligned (``%10d``);
* reals take 20 columns, right-aligned, written with the shortest text that reads back to
  the same double (``repr``), or with 14 to 16 significant digits when that does not fit;
* titles take up to 100 columns, left-aligned;
* keyword strings in a 10-column field (``/SPHBCS`` ``Dir``, ``/GRAV`` ``DIR``, ``/TH``
  variable names) are left-aligned;
* trailing blank fields are left out (the reader pads short lines).

Every card function returns a list of lines (no newlines).  :class:`Deck` collects them and
writes ``ROOT_0000.rad``; :func:`engine_deck` gives the lines of ``ROOT_0001.rad``.
:func:`split_columns` reads a line back by column slicing (used by the tests).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

INT_WIDTH = 10
REAL_WIDTH = 20
TITLE_WIDTH = 100


# ------------------------------------------------------------------ fields


def fmt_int(value: int | None) -> str:
    """Integer field of 10 columns; ``None`` gives a blank field."""
    if value is None:
        return " " * INT_WIDTH
    text = "%d" % int(value)
    if len(text) > INT_WIDTH:
        raise ValueError(f"integer {value} does not fit in {INT_WIDTH} columns")
    return text.rjust(INT_WIDTH)


def fmt_real(value: float | None) -> str:
    """Real field of 20 columns that reads back to the same double whenever possible."""
    if value is None:
        return " " * REAL_WIDTH
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"real field must be finite, got {value!r}")
    if x == 0.0:
        x = 0.0  # no '-0.0'
    text = _compact(repr(x))
    if len(text) > REAL_WIDTH:
        for digits in range(17, 5, -1):
            text = _compact("%.*e" % (digits - 1, x))
            if len(text) > REAL_WIDTH:
                text = _leading_dot("%.*e" % (digits - 1, x))
            if len(text) <= REAL_WIDTH:
                break
    if "e" not in text and "." not in text and "inf" not in text:
        text += "."  # keep it a real for readers that look at the text
    return text.rjust(REAL_WIDTH)


def _compact(text: str) -> str:
    """Shorten an exponent form: ``1.5e-05`` -> ``1.5e-5``, ``1.25e+20`` -> ``1.25e20``."""
    if "e" not in text:
        return text
    mant, exp = text.split("e")
    if "." in mant:
        mant = mant.rstrip("0").rstrip(".") if len(mant) > 2 else mant
    return f"{mant}e{int(exp)}"


def _leading_dot(text: str) -> str:
    """``-1.2345e-10`` -> ``-.12345e-9``: one column less for the same digits."""
    mant, exp = text.split("e")
    sign = "-" if mant.startswith("-") else ""
    digits = mant.lstrip("-").replace(".", "").rstrip("0") or "0"
    return f"{sign}.{digits}e{int(exp) + 1}"


def fmt_key(value: str, width: int = INT_WIDTH) -> str:
    """Keyword string, left-aligned in ``width`` columns."""
    if len(value) > width:
        raise ValueError(f"{value!r} does not fit in {width} columns")
    return value.ljust(width)


def blank(width: int) -> str:
    return " " * width


def line(*fields: str) -> str:
    """Join fields into one card, trailing blanks removed."""
    return "".join(fields).rstrip()


def title_line(title: str) -> str:
    return title[:TITLE_WIDTH].rstrip()


def split_columns(text: str, widths: Sequence[int]) -> list[str]:
    """Cut ``text`` into fields of the given widths (padded with blanks), stripped."""
    text = text.ljust(sum(widths))
    out, pos = [], 0
    for w in widths:
        out.append(text[pos:pos + w].strip())
        pos += w
    return out


def _id_list(ids: Iterable[int], per_line: int = 10) -> list[str]:
    ids = [int(i) for i in ids]
    return [line(*(fmt_int(i) for i in ids[k:k + per_line])) for k in range(0, len(ids), per_line)]


# ------------------------------------------------------------------ control cards


def begin(runname: str, invers: int = 2026, units: tuple[str, str, str] = ("kg", "m", "s"),
          work_units: tuple[str, str, str] | None = None) -> list[str]:
    """``/BEGIN``: run name, input version, input and work units (3 x 20 columns each)."""
    work = work_units or units
    return ["/BEGIN", title_line(runname), fmt_int(invers),
            line(*(u.rjust(REAL_WIDTH) for u in units)),
            line(*(u.rjust(REAL_WIDTH) for u in work))]


def comment(text: str) -> list[str]:
    return ["# " + s if s else "#" for s in text.splitlines()]


def end() -> list[str]:
    return ["/END"]


# ------------------------------------------------------------------ nodes and SPH cells


def node_cards(ids: Sequence[int], xyz: np.ndarray) -> list[str]:
    """``/NODE``: ``node_ID (1-10) | X (11-30) | Y (31-50) | Z (51-70)``."""
    xyz = np.asarray(xyz, dtype=float).reshape(-1, 3)
    if len(ids) != xyz.shape[0]:
        raise ValueError("node ids and coordinates differ in length")
    out = ["/NODE", "#  node_ID                   X                   Y                   Z"]
    for i, (x, y, z) in zip(ids, xyz, strict=False):
        out.append(line(fmt_int(i), fmt_real(x), fmt_real(y), fmt_real(z)))
    return out


def sphcel_cards(part_id: int, node_ids: Sequence[int], flag: int = 0,
                 mass: Sequence[float] | float | None = None) -> list[str]:
    """``/SPHCEL/part_ID``: ``node_ID (1-10) | Flag (11-20) | MASS (21-40)``.

    ``mass`` None leaves MASS blank (Flag 0: the property mass is used).
    """
    out = [f"/SPHCEL/{part_id}", "#  node_ID      Flag                MASS"]
    if mass is None:
        masses = [None] * len(node_ids)
    elif np.isscalar(mass):
        masses = [float(mass)] * len(node_ids)
    else:
        masses = [float(m) for m in mass]
    for n, m in zip(node_ids, masses, strict=False):
        out.append(line(fmt_int(n), fmt_int(flag), fmt_real(m)))
    return out


def sph_reserve(part_id: int, np_reserve: int) -> list[str]:
    """``/SPH/RESERVE/part_ID``: ``Np (1-10)``."""
    return [f"/SPH/RESERVE/{part_id}", fmt_int(np_reserve)]


def sph_shift(a: float) -> list[str]:
    """``/SPH/SHIFT`` (radsph extension): ``A (1-20)``."""
    return ["/SPH/SHIFT", "#" + "A".rjust(REAL_WIDTH - 1), fmt_real(a)]


# ------------------------------------------------------------------ parts, properties, materials


def part(part_id: int, title: str, prop_id: int, mat_id: int, subset_id: int = 0) -> list[str]:
    """``/PART``: title; ``prop_ID | mat_ID | subset_ID`` (3 x 10)."""
    return [f"/PART/{part_id}", title_line(title),
            line(fmt_int(prop_id), fmt_int(mat_id), fmt_int(subset_id))]


def prop_sph(prop_id: int, title: str, mp: float, qa: float = 0.0, qb: float = 0.0,
             alpha_cs: float = 0.0, skew_id: int = 0, h_1D: int = 0, order: int = -1,
             h: float = 0.0, xi_stab: float = 0.0, hmin: float = 0.0, hmax: float = 0.0,
             hcst: float = 0.0) -> list[str]:
    """``/PROP/SPH`` in the TYPE34 2026 format (three data cards).

    Card 2: mp qa qb alpha_cs (4 x 20) skew_ID h_1D (2 x 10).
    Card 3: Order (10) h Xi_Stab (2 x 20) blank (10) hmin hmax (2 x 20).
    Card 4: hcst (20).  Note qa = 0 means 2 and qb = 0 means 1 for the starter.
    """
    return [f"/PROP/SPH/{prop_id}", title_line(title),
            "#                 mp                  qa                  qb"
            "            alpha_cs   skew_ID      h_1D",
            line(fmt_real(mp), fmt_real(qa), fmt_real(qb), fmt_real(alpha_cs),
                 fmt_int(skew_id), fmt_int(h_1D)),
            "#    Order                   h             Xi_Stab"
            "                        hmin                hmax",
            line(fmt_int(order), fmt_real(h), fmt_real(xi_stab), blank(10),
                 fmt_real(hmin), fmt_real(hmax)),
            line(fmt_real(hcst))]


def mat_hydro(mat_id: int, title: str, rho_i: float, rho_0: float = 0.0, nu: float = 0.0,
              pmin: float = 0.0) -> list[str]:
    """``/MAT/HYDRO`` (LAW6): ``RHO_I RHO_0`` then ``Nu Pmin`` (2 x 20 each)."""
    return [f"/MAT/HYDRO/{mat_id}", title_line(title),
            line(fmt_real(rho_i), fmt_real(rho_0)),
            line(fmt_real(nu), fmt_real(pmin))]


def eos_polynomial(mat_id: int, title: str, C0: float = 0.0, C1: float = 0.0, C2: float = 0.0,
                   C3: float = 0.0, C4: float = 0.0, C5: float = 0.0, E0: float = 0.0,
                   Psh: float = 0.0, C6: float = 0.0) -> list[str]:
    """``/EOS/POLYNOMIAL``: ``C0 C1 C2 C3`` (4 x 20) then ``C4 C5 E0 Psh C6`` (5 x 20)."""
    return [f"/EOS/POLYNOMIAL/{mat_id}", title_line(title),
            line(fmt_real(C0), fmt_real(C1), fmt_real(C2), fmt_real(C3)),
            line(fmt_real(C4), fmt_real(C5), fmt_real(E0), fmt_real(Psh), fmt_real(C6))]


def funct(fct_id: int, title: str, x: Sequence[float], y: Sequence[float]) -> list[str]:
    """``/FUNCT``: one ``X (1-20) | Y (21-40)`` pair per line; x increasing, >= 2 points."""
    x = [float(v) for v in x]
    y = [float(v) for v in y]
    if len(x) != len(y) or len(x) < 2:
        raise ValueError("a /FUNCT needs at least two (x, y) points")
    if any(b <= a for a, b in zip(x, x[1:], strict=False)):
        raise ValueError("/FUNCT abscissas must increase strictly")
    return [f"/FUNCT/{fct_id}", title_line(title)] + [
        line(fmt_real(a), fmt_real(b)) for a, b in zip(x, y, strict=False)]


# ------------------------------------------------------------------ surfaces and /SPH/INOUT


def surf_seg(surf_id: int, title: str, segments: Sequence[Sequence[int]],
             first_seg_id: int = 1) -> list[str]:
    """``/SURF/SEG``: one ``seg_ID | N1 | N2 | N3 | N4`` (5 x 10) line per segment."""
    out = [f"/SURF/SEG/{surf_id}", title_line(title)]
    for k, seg in enumerate(segments):
        nodes = list(seg) + [0] * (4 - len(seg))
        out.append(line(fmt_int(first_seg_id + k), *(fmt_int(n) for n in nodes)))
    return out


def _inout_card1(ityp: int, part_id: int, surf_id: int, dist: float, fcut: float = 0.0) -> str:
    return line(fmt_int(ityp), fmt_int(part_id), fmt_int(surf_id), fmt_real(dist),
                fmt_int(0), fmt_int(0), fmt_int(0), fmt_real(fcut))


def sph_inout_inlet(inout_id: int, title: str, part_id: int, surf_id: int, dist: float,
                    fct_IDVn: int, Fscaler: float, fct_IDr: int = 0, fct_IDE: int = 0,
                    FscaleE: float = 0.0) -> list[str]:
    """``/SPH/INOUT`` Ityp 1 (general inlet), segment surface.

    Card 3a: fct_IDr (10) Fscaler (20) blank (30) fct_IDE (10) FscaleE (20); card 3b: fct_IDVn.
    E is the energy per unit volume; Vn has no scale factor.
    """
    return [f"/SPH/INOUT/{inout_id}", title_line(title),
            _inout_card1(1, part_id, surf_id, dist),
            line(fmt_int(fct_IDr), fmt_real(Fscaler), blank(30), fmt_int(fct_IDE),
                 fmt_real(FscaleE)),
            fmt_int(fct_IDVn)]


def sph_inout_outlet(inout_id: int, title: str, part_id: int, surf_id: int, dist: float,
                     fct_IDP: int = 0, FscaleP: float = 0.0, fcut: float = 0.0) -> list[str]:
    """``/SPH/INOUT`` Ityp 2 (general outlet): blank (30) fct_IDP (10) FscaleP (20), blank card.

    ``fct_IDP = 0`` takes the pressure of the closest interior particle.
    """
    return [f"/SPH/INOUT/{inout_id}", title_line(title),
            _inout_card1(2, part_id, surf_id, dist, fcut),
            line(blank(30), fmt_int(fct_IDP), fmt_real(FscaleP)),
            ""]


def sph_inout_nrf(inout_id: int, title: str, part_id: int, surf_id: int, dist: float,
                  lc: float, fct_IDP: int = 0, FscaleP: float = 0.0,
                  fcut: float = 0.0) -> list[str]:
    """``/SPH/INOUT`` Ityp 3 (NRF): blank (30) fct_IDP FscaleP lc, then a blank card."""
    return [f"/SPH/INOUT/{inout_id}", title_line(title),
            _inout_card1(3, part_id, surf_id, dist, fcut),
            line(blank(30), fmt_int(fct_IDP), fmt_real(FscaleP), fmt_real(lc)),
            ""]


def sph_inout_section(inout_id: int, title: str, part_id: int, surf_id: int,
                      fcut: float = 0.0) -> list[str]:
    """``/SPH/INOUT`` Ityp 4 (control section, mass flux only; Dist is recomputed)."""
    return [f"/SPH/INOUT/{inout_id}", title_line(title),
            _inout_card1(4, part_id, surf_id, 0.0, fcut)]


# ------------------------------------------------------------------ walls, frames, loads, groups


def frame_fix(frame_id: int, title: str, origin: Sequence[float], y_axis: Sequence[float],
              z_axis: Sequence[float]) -> list[str]:
    """``/FRAME/FIX``: origin, Y' and Z' directions (3 x 20 each); x' = Y' x Z'."""
    return [f"/FRAME/FIX/{frame_id}", title_line(title),
            line(*(fmt_real(v) for v in origin)),
            line(*(fmt_real(v) for v in y_axis)),
            line(*(fmt_real(v) for v in z_axis))]


def frame_axes_for_normal(normal: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Y', Z' of a frame whose x' axis is ``normal`` (so ``/SPHBCS`` uses ``Dir = X``).

    Z' is any unit vector orthogonal to n and Y' = Z' x n, so that Y' x Z' = n.
    """
    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    trial = np.eye(3)[int(np.argmin(np.abs(n)))]
    z = trial - np.dot(trial, n) * n
    z /= np.linalg.norm(z)
    y = np.cross(z, n)
    return _clean(y), _clean(z)


def _clean(v: np.ndarray) -> np.ndarray:
    v = np.where(np.abs(v) < 1e-15, 0.0, v)
    return v + 0.0


def sphbcs(kind: str, sphbcs_id: int, title: str, dir_: str, frame_id: int, grnod_id: int = 0,
           ilev: int = 0) -> list[str]:
    """``/SPHBCS/SLIDE|TIED``: Dir (10, left-aligned) frame_ID grnod_ID blank Ilev (10 each)."""
    kind = kind.upper()
    if kind not in ("SLIDE", "TIED"):
        raise ValueError("SPHBCS kind is SLIDE or TIED")
    if dir_ not in ("X", "Y", "Z"):
        raise ValueError("SPHBCS Dir is X, Y or Z")
    return [f"/SPHBCS/{kind}/{sphbcs_id}", title_line(title),
            line(fmt_key(dir_), fmt_int(frame_id), fmt_int(grnod_id), blank(10), fmt_int(ilev))]


def grav(grav_id: int, title: str, dir_: str, fscale_y: float, grnod_id: int = 0,
         funct_idt: int = 0, skew_id: int = 0, sensor_id: int = 0,
         ascale_x: float = 0.0) -> list[str]:
    """``/GRAV``: funct_IDT DIR skew sensor grnod (5 x 10) blank (10) Ascale_x Fscale_Y (2 x 20)."""
    return [f"/GRAV/{grav_id}", title_line(title),
            line(fmt_int(funct_idt), fmt_key(dir_), fmt_int(skew_id), fmt_int(sensor_id),
                 fmt_int(grnod_id), blank(10), fmt_real(ascale_x), fmt_real(fscale_y))]


def inivel_tra(inivel_id: int, title: str, velocity: Sequence[float], grnod_id: int,
               skew_id: int = 0, tstart: float = 0.0) -> list[str]:
    """``/INIVEL/TRA``: Vx Vy Vz (3 x 20) grnod_ID skew_ID (2 x 10); Tstart (20) sens_ID (10)."""
    if grnod_id <= 0:
        raise ValueError("/INIVEL needs a node group")
    return [f"/INIVEL/TRA/{inivel_id}", title_line(title),
            line(*(fmt_real(v) for v in velocity), fmt_int(grnod_id), fmt_int(skew_id)),
            line(fmt_real(tstart), fmt_int(0))]


def grnod_node(grnod_id: int, title: str, node_ids: Iterable[int]) -> list[str]:
    """``/GRNOD/NODE``: node IDs, 10 per line."""
    return [f"/GRNOD/NODE/{grnod_id}", title_line(title)] + _id_list(node_ids)


def grnod_gene(grnod_id: int, title: str, ranges: Iterable[tuple[int, int]]) -> list[str]:
    """``/GRNOD/GENE``: one ``first last`` pair (2 x 10) per line."""
    return [f"/GRNOD/GENE/{grnod_id}", title_line(title)] + [
        line(fmt_int(a), fmt_int(b)) for a, b in ranges]


def grnod_part(grnod_id: int, title: str, part_ids: Iterable[int]) -> list[str]:
    """``/GRNOD/PART``: part IDs, 10 per line (reserve particle nodes included)."""
    return [f"/GRNOD/PART/{grnod_id}", title_line(title)] + _id_list(part_ids)


# ------------------------------------------------------------------ shells, rigid bodies, contact


def _bit(flag) -> str:
    """One-column 0/1 code of /BCS and of the /INTER/TYPE7 IBC flags."""
    v = int(flag)
    if v not in (0, 1):
        raise ValueError(f"a kinematic code is 0 or 1, not {flag!r}")
    return str(v)


def mat_elast(mat_id: int, title: str, rho_i: float, E: float, nu: float = 0.0,
              rho_0: float = 0.0) -> list[str]:
    """``/MAT/ELAST`` (LAW1): ``RHO_I (1-20) | RHO_0 (21-40)``; ``E (1-20) | nu (21-40)``."""
    return [f"/MAT/ELAST/{mat_id}", title_line(title),
            line(fmt_real(rho_i), fmt_real(rho_0 or None)),
            line(fmt_real(E), fmt_real(nu))]


def prop_shell(prop_id: int, title: str, thick: float, Ishell: int = 0, Ismstr: int = 0,
               Ish3n: int = 0, Idrill: int = 0, Ipinch: int = 0, P_Thick_Fail: float = 0.0,
               Hm: float = 0.0, Hf: float = 0.0, Hr: float = 0.0, Dm: float = 0.0,
               Dn: float = 0.0, N: int = 0, Ashear: float = 0.0, Ithick: int = 0,
               Iplas: int = 0, Ipos: int = 0) -> list[str]:
    """``/PROP/SHELL`` (TYPE1, 2025 format).

    Card 2: Ishell Ismstr Ish3n Idrill Ipinch (5 x 10) blank (51-60) P_Thick_Fail (61-80).
    Card 3: Hm Hf Hr Dm Dn (5 x 20).
    Card 4: N (1-10) blank (11-20) Thick (21-40) Ashear (41-60) blank (61-70) Ithick (71-80)
    Iplas (81-90) Ipos (91-100).
    """
    return [f"/PROP/SHELL/{prop_id}", title_line(title),
            line(fmt_int(Ishell), fmt_int(Ismstr), fmt_int(Ish3n), fmt_int(Idrill),
                 fmt_int(Ipinch), blank(10), fmt_real(P_Thick_Fail)),
            line(fmt_real(Hm), fmt_real(Hf), fmt_real(Hr), fmt_real(Dm), fmt_real(Dn)),
            line(fmt_int(N), blank(10), fmt_real(thick), fmt_real(Ashear), blank(10),
                 fmt_int(Ithick), fmt_int(Iplas), fmt_int(Ipos))]


def shell_cards(part_id: int, elements: Sequence[Sequence[int]], first_id: int = 1,
                phi: Sequence[float] | None = None,
                thick: Sequence[float] | None = None) -> list[str]:
    """``/SHELL/part_ID``: ``shell_ID N1 N2 N3 N4`` (5 x 10) blank (51-60) ``PHI`` (61-80)
    ``Thick`` (81-100) per element; ``elements`` are 4 node IDs each (blank PHI/Thick when
    not given: the property's thickness)."""
    out = [f"/SHELL/{part_id}",
           "# shell_ID        N1        N2        N3        N4"
           "                         PHI               Thick"]
    for k, el in enumerate(elements):
        if len(el) != 4:
            raise ValueError("a /SHELL element has 4 nodes")
        ph = None if phi is None else phi[k]
        th = None if thick is None else thick[k]
        out.append(line(fmt_int(first_id + k), *(fmt_int(n) for n in el), blank(10),
                        fmt_real(ph), fmt_real(th)))
    return out


def sh3n_cards(part_id: int, elements: Sequence[Sequence[int]], first_id: int = 1,
               phi: Sequence[float] | None = None,
               thick: Sequence[float] | None = None) -> list[str]:
    """``/SH3N/part_ID``: ``tria_ID N1 N2 N3`` (4 x 10) blank (41-70) ``PhiS`` (71-90)
    ``Thick`` (91-110, beyond column 100 as the cfg has it) per element."""
    out = [f"/SH3N/{part_id}",
           "#  tria_ID        N1        N2        N3"
           "                                        PhiS               Thick"]
    for k, el in enumerate(elements):
        if len(el) != 3:
            raise ValueError("a /SH3N element has 3 nodes")
        ph = None if phi is None else phi[k]
        th = None if thick is None else thick[k]
        out.append(line(fmt_int(first_id + k), *(fmt_int(n) for n in el), blank(30),
                        fmt_real(ph), fmt_real(th)))
    return out


def surf_part(surf_id: int, title: str, part_ids: Iterable[int]) -> list[str]:
    """``/SURF/PART``: part IDs, 10 per line (a negative ID reverses its segments)."""
    return [f"/SURF/PART/{surf_id}", title_line(title)] + _id_list(part_ids)


def bcs(bcs_id: int, title: str, grnod_id: int, trans: Sequence[int] = (1, 1, 1),
        rot: Sequence[int] = (1, 1, 1), skew_id: int = 0) -> list[str]:
    """``/BCS``: columns 4-6 ``Tx Ty Tz``, 7 blank, 8-10 ``Rx Ry Rz`` (one digit each),
    ``skew_ID`` (11-20), ``grnod_ID`` (21-30); e.g. ``   111 111         0         5``."""
    codes = "   " + "".join(_bit(v) for v in trans) + " " + "".join(_bit(v) for v in rot)
    return [f"/BCS/{bcs_id}", title_line(title),
            line(codes, fmt_int(skew_id), fmt_int(grnod_id))]


def impvel(impvel_id: int, title: str, funct_idt: int, dir_: str, grnod_id: int,
           fscale_y: float = 0.0, ascale_x: float = 0.0, tstart: float = 0.0,
           tstop: float = 0.0, skew_id: int = 0, sensor_id: int = 0, frame_id: int = 0,
           icoor: int = 0) -> list[str]:
    """``/IMPVEL`` (2012 format): ``funct_IDT | Dir | skew_ID | sensor_ID | grnod_ID |
    frame_ID | Icoor`` (7 x 10; Dir left-aligned); ``Ascale_x | Fscale_Y | Tstart | Tstop``
    (4 x 20).  Blank scales mean 1, Tstop 0 means never."""
    if dir_ not in ("X", "Y", "Z", "XX", "YY", "ZZ"):
        raise ValueError("IMPVEL Dir is X, Y, Z, XX, YY or ZZ")
    return [f"/IMPVEL/{impvel_id}", title_line(title),
            line(fmt_int(funct_idt), fmt_key(dir_), fmt_int(skew_id), fmt_int(sensor_id),
                 fmt_int(grnod_id), fmt_int(frame_id), fmt_int(icoor)),
            line(fmt_real(ascale_x), fmt_real(fscale_y), fmt_real(tstart), fmt_real(tstop))]


def rbody(rbody_id: int, title: str, node_id: int, grnd_id: int, mass: float = 0.0,
          sens_id: int = 0, skew_id: int = 0, ispher: int = 0, ikrem: int = 0, icog: int = 0,
          surf_id: int = 0, J: Sequence[float] = (0.0, 0.0, 0.0),
          J_off: Sequence[float] = (0.0, 0.0, 0.0), ioptoff: int = 0,
          ifail: int = 0) -> list[str]:
    """``/RBODY`` (2021 format).

    Card 2: node_ID sens_ID Skew_ID Ispher (4 x 10) Mass (41-60) grnd_ID (61-70) Ikrem
    (71-80) ICoG (81-90) surf_ID (91-100).  Card 3: Jxx Jyy Jzz; card 4: Jxy Jyz Jxz
    (3 x 20 each).  Card 5: Ioptoff Ifail (2 x 10); no failure card (Ifail = 0 only).
    """
    if ifail:
        raise ValueError("the failure card of /RBODY (Ifail != 0) is not written")
    return [f"/RBODY/{rbody_id}", title_line(title),
            line(fmt_int(node_id), fmt_int(sens_id), fmt_int(skew_id), fmt_int(ispher),
                 fmt_real(mass), fmt_int(grnd_id), fmt_int(ikrem), fmt_int(icog),
                 fmt_int(surf_id)),
            line(*(fmt_real(v) for v in J)),
            line(*(fmt_real(v) for v in J_off)),
            line(fmt_int(ioptoff), fmt_int(ifail))]


def inter_type7(inter_id: int, title: str, grnd_ids: int, surf_idm: int, Istf: int = 0,
                Ithe: int = 0, Igap: int = 0, Ibag: int = 0, Idel: int = 0, Icurv: int = 0,
                Iadm: int = 0, Fscalegap: float = 0.0, Gap_max: float = 0.0,
                Fpenmax: float = 0.0, Itied: int = 0, Ists: int = 0, Stmin: float = 0.0,
                Stmax: float = 0.0, mesh_size: float = 0.0, dtmin: float = 0.0,
                Irem_gap: int = 0, Irem_i2: int = 0,
                curv_nodes: tuple[int, int] = (0, 0), Stfac: float = 0.0, Fric: float = 0.0,
                Gapmin: float = 0.0, Tstart: float = 0.0, Tstop: float = 0.0,
                IBC: Sequence[int] = (0, 0, 0), Inacti: int = 0, VIS_S: float = 0.0,
                VIS_F: float = 0.0, Bumult: float = 0.0, Ifric: int = 0, Ifiltr: int = 0,
                Xfreq: float = 0.0, Iform: int = 0, sens_ID: int = 0, fct_IDF: int = 0,
                AscaleF: float = 0.0, fric_ID: int = 0) -> list[str]:
    """``/INTER/TYPE7`` (2026 format, walls spec 3.1), cards 2 to 7 (+ 4b when Icurv is 1
    or 2).  Friction-law (Ifric > 0), Iadm = 2 and thermal cards are not written.

    2: grnd_IDs surf_IDm Istf Ithe Igap (5 x 10) blank Ibag Idel Icurv Iadm (10 each).
    3: Fscalegap Gap_max Fpenmax (3 x 20) blank (20) Itied Ists (2 x 10).
    4: Stmin Stmax %mesh_size dtmin (4 x 20) Irem_gap Irem_i2 (2 x 10).
    5: Stfac Fric Gapmin Tstart Tstop (5 x 20).
    6: blank (1-7) IBC x y z (8, 9, 10) blank (11-30) Inacti (31-40) VIS_S VIS_F Bumult
       (3 x 20).
    7: Ifric Ifiltr (2 x 10) Xfreq (20) Iform sens_ID fct_IDF (3 x 10) AscaleF (20)
       fric_ID (10).
    """
    if Ifric > 0 or Iadm == 2 or Ithe == 1:
        raise ValueError("friction-law, Iadm = 2 and thermal cards are not written")
    out = [f"/INTER/TYPE7/{inter_id}", title_line(title),
           line(fmt_int(grnd_ids), fmt_int(surf_idm), fmt_int(Istf), fmt_int(Ithe),
                fmt_int(Igap), blank(10), fmt_int(Ibag), fmt_int(Idel), fmt_int(Icurv),
                fmt_int(Iadm)),
           line(fmt_real(Fscalegap), fmt_real(Gap_max), fmt_real(Fpenmax), blank(20),
                fmt_int(Itied), fmt_int(Ists)),
           line(fmt_real(Stmin), fmt_real(Stmax), fmt_real(mesh_size), fmt_real(dtmin),
                fmt_int(Irem_gap), fmt_int(Irem_i2))]
    if Icurv in (1, 2):
        out.append(line(fmt_int(curv_nodes[0]), fmt_int(curv_nodes[1])))
    out += [line(fmt_real(Stfac), fmt_real(Fric), fmt_real(Gapmin), fmt_real(Tstart),
                 fmt_real(Tstop)),
            line(blank(7), *(_bit(v) for v in IBC), blank(20), fmt_int(Inacti),
                 fmt_real(VIS_S), fmt_real(VIS_F), fmt_real(Bumult)),
            line(fmt_int(Ifric), fmt_int(Ifiltr), fmt_real(Xfreq), fmt_int(Iform),
                 fmt_int(sens_ID), fmt_int(fct_IDF), fmt_real(AscaleF), fmt_int(fric_ID))]
    return out


# ------------------------------------------------------------------ time histories


def _var_list(names: Iterable[str]) -> list[str]:
    names = list(names)
    return [line(*(fmt_key(v) for v in names[k:k + 10])) for k in range(0, len(names), 10)]


def th_sph_flow(th_id: int, title: str, inout_ids: Iterable[int]) -> list[str]:
    """``/TH/SPH_FLOW``: variable ``FLOW``, then the /SPH/INOUT IDs (no inlets)."""
    return [f"/TH/SPH_FLOW/{th_id}", title_line(title)] + _var_list(["FLOW"]) + _id_list(inout_ids)


def th_sphcel(th_id: int, title: str, variables: Iterable[str],
              cells: Iterable[tuple[int, str]]) -> list[str]:
    """``/TH/SPHCEL``: variables, then ``elem_ID (1-10) | blank (11-20) | name (21-100)``."""
    out = [f"/TH/SPHCEL/{th_id}", title_line(title)] + _var_list(variables)
    for cid, name in cells:
        out.append(line(fmt_int(cid), blank(10), name[:80]))
    return out


def th_node(th_id: int, title: str, variables: Iterable[str],
            nodes: Iterable[tuple[int, str]]) -> list[str]:
    """``/TH/NODE``: variables, then ``node_ID (1-10) | skew_ID (11-20) | name (21-100)``."""
    out = [f"/TH/NODE/{th_id}", title_line(title)] + _var_list(variables)
    for nid, name in nodes:
        out.append(line(fmt_int(nid), fmt_int(0), name[:80]))
    return out


# ------------------------------------------------------------------ engine deck


def engine_deck(runname: str, tstop: float, dt_th: float, anim_dt: float | None = None,
                print_every: int = -100, dt_sphcel: tuple[float, float] | None = None,
                anim_fields: Sequence[str] = ("DENS", "P"),
                anim_vectors: Sequence[str] = ("VEL",), tfile: int = 4,
                anim_start: float = 0.0) -> list[str]:
    """Engine deck ``ROOT_0001.rad``: /RUN, /TFILE, /ANIM/DT (frames from ``anim_start``
    every ``anim_dt``), /PRINT, /DT/SPHCEL, /END."""
    out = ["#RADIOSS ENGINE", "/VERS/2026", f"/RUN/{runname}/1", f"{float(tstop)!r}",
           f"/TFILE/{tfile}", f"{float(dt_th)!r}", f"/PRINT/{int(print_every)}/1"]
    if anim_dt:
        start = f"{float(anim_start)!r}" if anim_start else "0."
        out += ["/ANIM/DT", f"{start} {float(anim_dt)!r}"]
        out += [f"/ANIM/ELEM/{f}" for f in anim_fields]
        out += [f"/ANIM/VECT/{f}" for f in anim_vectors]
    if dt_sphcel is not None:
        out += ["/DT/SPHCEL", f"{float(dt_sphcel[0])!r} {float(dt_sphcel[1])!r}"]
    out.append("/END")
    return out


# ------------------------------------------------------------------ deck


class Deck:
    """An ordered list of card blocks, written as a starter deck."""

    def __init__(self, runname: str, header: str = ""):
        self.runname = runname
        self.blocks: list[list[str]] = [["#RADIOSS STARTER"] + comment(header), begin(runname)]

    def add(self, lines: list[str]) -> None:
        self.blocks.append(lines)

    def text(self) -> str:
        body = [ln for block in self.blocks for ln in block] + end()
        return "\n".join(body) + "\n"

    def write(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.text())
        return path


def reserve_point(xyz: np.ndarray) -> np.ndarray:
    """Where the starter parks reserve particles: min corner minus a quarter of the node box."""
    xyz = np.asarray(xyz, dtype=float).reshape(-1, 3)
    lo, hi = xyz.min(axis=0), xyz.max(axis=0)
    return lo - 0.25 * (hi - lo)
