"""Engine deck (``ROOT_0001.rad``, free format, work units) -> :class:`radsph.model.Engine`."""

from __future__ import annotations

import math
import os
import re

from radsph.deck.context import Context, Line
from radsph.deck.fields import parse_int, parse_real
from radsph.deck.lines import Block, read_lines, split_blocks
from radsph.errors import Where
from radsph.model import Engine

_SEP = re.compile(r"[\s,]+")
ANIM_ELEM = {"EPSP", "DENS", "ENER", "TEMP", "P", "VONM", "SIGX", "SIGY", "SIGZ", "SIGXY",
             "SIGYZ", "SIGZX", "HOUR", "DAM1", "DAM2", "DAM3"}
ANIM_VECT = {"VEL", "DISP", "ACC", "CONT", "FINT", "FEXT", "VROT", "FOPT"}


def _values(block: Block, ctx: Context, names: list[str], required: int) -> list[float]:
    """The list-directed values of the first data line: at least ``required`` of ``names``."""
    line = block.lines[0] if block.lines else Line("", block.header.file, block.header.lineno)
    tokens = [t for t in _SEP.split(line.text.strip()) if t]
    out: list[float] = []
    col = 1
    for k, tok in enumerate(tokens[: len(names)]):
        col = line.text.find(tok, col - 1) + 1
        v = parse_real(tok)
        if v is not None and not math.isfinite(v):
            ctx.error(line.where(col, col + len(tok) - 1), block.keyword, "number out of range",
                      names[k], tok, "a finite number")
            v = 0.0
        elif v is None:
            ctx.error(line.where(col, col + len(tok) - 1), block.keyword, "not a number",
                      names[k], tok, "a number")
            v = 0.0
        out.append(v)
        col += len(tok)
    if len(out) < required:
        ctx.error(line.where(), block.keyword, "missing value", names[len(out)], "",
                  f"{required} value(s): {' '.join(names[:required])}")
    return out + [0.0] * (len(names) - len(out))


def _int_part(block: Block, ctx: Context, k: int, name: str, default: int) -> int:
    if k >= len(block.parts) or not block.parts[k]:
        return default
    v = parse_int(block.parts[k])
    if v is None:
        ctx.error(block.where(), block.keyword, "not an integer", name, block.parts[k],
                  "an integer")
        return default
    return v


def read_engine(path: str, ctx: Context, unsupported: list) -> Engine:
    """Read the engine keywords; unknown ones are appended to ``unsupported`` (Block list)."""
    eng = Engine(file=path)
    seen_run = False
    for blk in split_blocks(read_lines(path, ctx, free=True), ctx, free=True):
        p = blk.parts
        key = p[0]
        try:
            if key == "RUN":
                seen_run = True
                eng.runname = blk.raw_parts[1] if len(p) > 1 else ""
                eng.run_number = _int_part(blk, ctx, 2, "run_number", 1)
                eng.Tstop = _values(blk, ctx, ["Tstop"], 1)[0]
                if eng.Tstop <= 0:
                    ctx.error(blk.lines[0].where() if blk.lines else blk.where(), blk.keyword,
                              "end time must be positive", "Tstop", str(eng.Tstop), "Tstop > 0")
            elif key == "TFILE":
                eng.tfile_type = _int_part(blk, ctx, 1, "ittyp", 4)
                eng.dt_TH = _values(blk, ctx, ["dt_TH"], 1)[0]
            elif key == "ANIM" and len(p) == 2 and p[1] == "DT":
                v = _values(blk, ctx, ["Tstart", "Tfreq", "Tstop", "nb_frame", "fct_ID"], 2)
                eng.anim_Tstart, eng.anim_Tfreq, eng.anim_Tstop = v[:3]
                eng.anim_nb_frame, eng.anim_fct_ID = int(v[3]), int(v[4])
                if eng.anim_Tfreq <= 0 and not eng.anim_nb_frame and not eng.anim_fct_ID:
                    ctx.error(blk.lines[0].where() if blk.lines else blk.where(), blk.keyword,
                              "animation period must be positive", "Tfreq", f"{v[1]:g}",
                              "Tfreq > 0")
            elif key == "ANIM" and len(p) == 3 and p[1] in ("ELEM", "VECT"):
                known = ANIM_ELEM if p[1] == "ELEM" else ANIM_VECT
                if p[2] not in known:
                    ctx.error(blk.where(), blk.keyword, "unknown animation variable", p[1],
                              p[2], ", ".join(sorted(known)))
                (eng.anim_elem if p[1] == "ELEM" else eng.anim_vect).append(p[2])
            elif key == "DT" and len(p) == 1:
                eng.DTFAC, eng.DTMIN = _values(blk, ctx, ["DTFAC", "DTMIN"], 1)
                eng.DTFAC = eng.DTFAC or 0.9
            elif key == "DT" and p[1] == "SPHCEL":
                act = p[2] if len(p) > 2 else "STOP"
                if act not in ("STOP", "DEL", "KILL"):
                    ctx.error(blk.where(), blk.keyword, "unknown action", "action", act,
                              "STOP, DEL or KILL")
                eng.sph_dt_action = act
                eng.sph_DTFAC, eng.sph_DTMIN = _values(blk, ctx, ["DTFAC", "DTMIN"], 1)
            elif key == "DT" and p[1] == "NODA":
                eng.noda_action = p[2] if len(p) > 2 else ""
                v = _values(blk, ctx, ["DTFAC", "DTMIN", "%addmass"], 1)
                eng.noda_DTFAC, eng.noda_DTMIN, eng.noda_addmass = v
            elif key == "PRINT":
                eng.print_n = _int_part(blk, ctx, 1, "n", -100)
                eng.print_line = _int_part(blk, ctx, 2, "line", 55)
            elif key == "VERS":
                eng.vers = _int_part(blk, ctx, 1, "version", 0)
            elif key == "RFILE":
                n = _int_part(blk, ctx, 1, "n", 0)
                if n == 0 and blk.lines:
                    n = int(_values(blk, ctx, ["n"], 1)[0])
                eng.rfile_n = n
            else:
                unsupported.append(blk)
        except Exception as exc:  # never a traceback for bad input
            ctx.error(blk.where(), blk.keyword, f"could not read ({type(exc).__name__}: {exc})")
    if not seen_run and os.path.isfile(path):
        ctx.error(Where(path, 1), "/RUN", "the engine deck has no /RUN", "Tstop", "",
                  "/RUN/runname/1 followed by the end time")
    return eng
