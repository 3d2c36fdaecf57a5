"""``/FUNCT/fct_ID``: title, then ``X | Y`` pairs (2x20); not unit-converted."""

from __future__ import annotations

import numpy as np

from radsph.deck.builder import Builder
from radsph.deck.lines import Block
from radsph.model import Function


def read_funct(block: Block, b: Builder) -> None:
    ctx = b.ctx
    uid = b.header_id(block, 1, "fct_ID")
    xs: list[float] = []
    ys: list[float] = []
    rows: list[int] = []
    for i in range(1, len(block.lines)):
        c = block.card(i, ctx)
        if c.is_blank():
            continue
        xs.append(c.real(1, 20, "X"))
        ys.append(c.real(21, 40, "Y"))
        rows.append(i)
    for k in range(1, len(xs)):
        if not xs[k] > xs[k - 1]:
            c = block.card(rows[k], ctx)
            ctx.error(c.where(1, 20), block.keyword, "abscissas must increase strictly", "X",
                      c.text(1, 20), f"a value > {xs[k - 1]:g} (previous point)")
            break
    fn = Function(uid, block.title(), np.array(xs, float), np.array(ys, float), block.where())
    b.keep("function", uid, block, "fct_ID", b.model.functions, fn)
