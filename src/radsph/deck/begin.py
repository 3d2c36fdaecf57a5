"""``/BEGIN`` (run name, Invers, input and work units) and ``/TITLE``."""

from __future__ import annotations

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.deck.units import unit_factor
from radsph.model import Units

_BASES = (("mass", "g"), ("length", "m"), ("time", "s"))
# a numeric unit beyond this range overflows the unit conversions (SI prefixes span 1e-27-1e24)
UNIT_FACTOR_RANGE = (1e-30, 1e30)


def read_begin(block: Block, b: Builder) -> None:
    """Run name; Invers; input units (3x20); work units (3x20)."""
    ctx = b.ctx
    b.model.runname = block.title()
    c3 = block.card(1, ctx)
    invers = c3.int(1, 10, "Invers")
    if invers <= 0:
        ctx.error(c3.where(1, 10), block.keyword, "missing input version", "Invers",
                  c3.text(1, 10), "a version such as 2026")
        invers = 2026
    ctx.Invers = b.model.Invers = invers
    names: list[list[str]] = [[], []]
    facs: list[list[float]] = [[], []]
    lo, hi = UNIT_FACTOR_RANGE
    for side, i in ((0, 2), (1, 3)):
        c = block.card(i, ctx)
        where = "input" if side == 0 else "work"
        for k, (qty, base) in enumerate(_BASES):
            cols = (1 + 20 * k, 20 + 20 * k)
            code = c.text(*cols)
            f = unit_factor(code, base)
            if f is None:
                problem, expected = (f"unknown {where} {qty} unit", f"an SI prefix and "
                                     f"'{base}' (e.g. k{base}, m{base}) or a number")
            elif f != 0 and not lo <= f <= hi:
                problem, expected = (f"{where} {qty} unit out of range",
                                     f"a positive factor to SI between {lo:g} and {hi:g}")
            else:
                problem = None
            if problem:
                ctx.error(c.where(*cols), block.keyword, problem, f"{where}_{qty}", code,
                          expected)
                f = 1.0
            names[side].append(code)
            facs[side].append(f)
    for k, (_qty, base) in enumerate(_BASES):
        fi, fw = facs[0][k], facs[1][k]
        if fi == 0 and fw == 0:
            fi = fw = 1.0
            names[0][k] = names[1][k] = {"g": "kg", "m": "m", "s": "s"}[base]
        elif fi == 0:
            fi, names[0][k] = fw, names[1][k]
        elif fw == 0:
            fw, names[1][k] = fi, names[0][k]
        facs[0][k], facs[1][k] = fi, fw
    u = Units(*names[0], *names[1], tuple(facs[0]), tuple(facs[1]))
    ctx.units = b.model.units = u


def read_title(block: Block, b: Builder) -> None:
    b.model.title = block.title()
