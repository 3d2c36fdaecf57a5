"""``read_deck``: starter deck (+ engine deck) -> checked :class:`radsph.model.Model`."""

from __future__ import annotations

import os
import re
from collections.abc import Callable

import numpy as np

from radsph.deck import (
    begin,
    checks,
    elements,
    functions,
    geometry,
    inout,
    loads,
    materials,
    parts,
    sets,
    th,
    walls,
)
from radsph.deck.builder import Builder
from radsph.deck.context import Context
from radsph.deck.engine import read_engine
from radsph.deck.lines import Block, read_lines, split_blocks
from radsph.errors import DeckError, DeckIssue, Where
from radsph.model import Engine, Model, SPHCells

Handler = Callable[[Block, Builder], None]

# (header prefix, phase, reader). Phases: 0 nodes; 1 definitions; 2 elements;
# 3 groups and surfaces (after the reserve nodes exist); 4 conditions and outputs.
KEYWORDS: list[tuple[tuple[str, ...], int, Handler]] = [
    (("TITLE",), 0, begin.read_title),
    (("NODE",), 0, geometry.read_node),
    (("PART",), 1, parts.read_part),
    (("PROP", "TYPE34"), 1, parts.read_prop_sph),
    (("PROP", "SPH"), 1, parts.read_prop_sph),
    (("PROP", "SHELL"), 1, parts.read_prop_shell),
    (("PROP", "TYPE1"), 1, parts.read_prop_shell),
    *[(("MAT", name), 1, materials.read_material) for name in materials.LAWS],
    (("EOS", "POLYNOMIAL"), 1, materials.read_eos_polynomial),
    (("FUNCT",), 1, functions.read_funct),
    (("FRAME", "FIX"), 1, geometry.read_frame),
    (("SKEW", "FIX"), 1, geometry.read_frame),
    (("SPHGLO",), 1, inout.read_sphglo),
    (("SPH", "SHIFT"), 1, inout.read_sph_shift),
    (("SPHCEL",), 2, elements.read_sphcel),
    (("SHELL",), 2, elements.read_shell),
    (("SH3N",), 2, elements.read_shell),
    (("SPH", "RESERVE"), 2, elements.read_reserve),
    (("GRNOD", "NODE"), 3, sets.read_grnod),
    (("GRNOD", "PART"), 3, sets.read_grnod),
    (("GRNOD", "GENE"), 3, sets.read_grnod),
    (("SURF", "SEG"), 3, sets.read_surf),
    (("SURF", "PART"), 3, sets.read_surf),
    (("SPH", "INOUT"), 4, inout.read_inout),
    (("SPHBCS", "SLIDE"), 4, walls.read_sphbcs),
    (("SPHBCS", "TIED"), 4, walls.read_sphbcs),
    (("BCS",), 4, walls.read_bcs),
    (("RWALL", "PLANE"), 4, walls.read_rwall),
    (("RBODY",), 4, walls.read_rbody),
    (("INTER", "TYPE7"), 4, walls.read_inter7),
    (("GRAV",), 4, loads.read_grav),
    (("INIVEL", "TRA"), 4, loads.read_inivel),
    (("IMPVEL",), 4, loads.read_impvel),
]
# number of header parts after the prefix: an ID (or nothing for /NODE, /TITLE, /SPHGLO,
# /SPH/SHIFT)
_ID_PARTS = {("TITLE",): 0, ("NODE",): 0, ("SPHGLO",): 0, ("SPH", "SHIFT"): 0}


def _lookup(block: Block) -> tuple[int, Handler] | None:
    p = block.parts
    if p and p[0] in th.TH_PREFIXES and len(p) >= 2 and p[1] in th.VARIABLES:
        return (4, th.read_th) if len(p) == 3 else None
    for prefix, phase, fn in KEYWORDS:
        if tuple(p[: len(prefix)]) == prefix:
            extra = _ID_PARTS.get(prefix, 1)
            n = len(p) - len(prefix)
            if prefix == ("NODE",) and n <= 1:
                return phase, fn
            return (phase, fn) if n == extra else None
    return None


def engine_path_for(starter: str) -> str:
    """``ROOT_0000.rad`` -> ``ROOT_0001.rad`` beside it ('' when the name has no _0000)."""
    d, name = os.path.split(starter)
    m = re.match(r"^(.*)_0000(\.rad)?$", name, re.IGNORECASE)
    if not m:
        return ""
    return os.path.join(d, f"{m.group(1)}_0001{m.group(2) or '.rad'}")


def _run(block: Block, fn: Handler, b: Builder) -> None:
    """Call one keyword reader; any exception becomes an error at the keyword's place."""
    try:
        fn(block, b)
    except Exception as exc:  # bad input must never give a traceback
        b.ctx.error(block.where(), block.keyword,
                    f"could not read this keyword ({type(exc).__name__}: {exc})", "",
                    "", "the card layout of this keyword")


def _finish_sph(b: Builder) -> None:
    """Particle rows: the /SPHCEL cells in deck order, then the reserve particles."""
    n_user, n_res = len(b.node_ids), len(b.reserve_ids)
    res_part = np.concatenate([np.full(c, p, np.int64) for p, c in b.reserve_parts]) \
        if b.reserve_parts else np.zeros(0, np.int64)
    b.model.sph = SPHCells(
        np.concatenate([np.array(b.sph_node, np.int64), np.arange(n_user, n_user + n_res)]),
        np.concatenate([np.array(b.sph_part, np.int64), res_part]),
        np.concatenate([np.array(b.sph_flag, np.int64), np.zeros(n_res, np.int64)]),
        np.concatenate([np.array(b.sph_mass, float), np.zeros(n_res)]),
        np.concatenate([np.zeros(len(b.sph_node), bool), np.ones(n_res, bool)]))


def _unsupported(blocks: list[Block], b: Builder, ignore: bool) -> None:
    if not blocks:
        return
    entries = [f"{blk.header.file}:{blk.header.lineno}: {blk.keyword}" for blk in blocks]
    if ignore:
        b.model.unsupported.extend(entries)
        b.ctx.warn(blocks[0].where(), "(deck)", f"{len(blocks)} unsupported keyword(s) "
                   "ignored: " + "; ".join(entries))
        return
    for blk in blocks:
        b.ctx.error(blk.where(), blk.keyword, "keyword not supported by radsph", "keyword",
                    blk.header.text.strip()[:60], "a supported keyword (or use "
                    "--ignore-unsupported to skip it)")


def read_deck(path, engine=None, ignore_unsupported: bool = False) -> Model:
    """Read, convert and check a starter deck and its engine deck.

    ``engine``: engine deck path; default ``ROOT_0001.rad`` beside ``ROOT_0000.rad``.
    Raises :class:`radsph.errors.DeckError` listing every problem found.
    """
    path = os.fspath(path)
    ctx = Context()
    b = Builder(Model(path=path), ctx)
    try:
        blocks = split_blocks(read_lines(path, ctx), ctx)
    except Exception as exc:  # e.g. an unreadable or pathological file
        ctx.error(Where(path), "(deck)", f"cannot read the deck ({type(exc).__name__}: {exc})")
        raise DeckError(ctx.errors) from None
    if not blocks or blocks[0].parts != ["BEGIN"]:
        first = blocks[0].where() if blocks else Where(path, 1)
        if not any(blk.parts == ["BEGIN"] for blk in blocks):
            ctx.error(first, "/BEGIN", "the deck has no /BEGIN", "", "",
                      "/BEGIN with run name, version and units first")
    unsupported: list[Block] = []
    staged: list[tuple[int, int, Block, Handler]] = []
    for k, blk in enumerate(blocks):
        if blk.parts == ["BEGIN"]:
            _run(blk, begin.read_begin, b)
            continue
        hit = _lookup(blk)
        if hit is None:
            unsupported.append(blk)
            if blk.parts[:1] == ["MAT"] and len(blk.parts) == 3 and blk.parts[2].isdigit():
                b.other_materials[int(blk.parts[2])] = blk.parts[1]
                b.register("material", int(blk.parts[2]), blk.where(), blk.keyword, "mat_ID")
            continue
        staged.append((hit[0], k, blk, hit[1]))
    staged.sort(key=lambda s: (s[0], s[1]))
    frozen = -1
    for phase, _, blk, fn in staged:
        if phase >= 1 and frozen < 1:
            b.freeze_nodes()
            frozen = 1
        if phase >= 3 and frozen < 3:
            elements.create_reserve(b)
            b.freeze_nodes()
            frozen = 3
        _run(blk, fn, b)
    if frozen < 1:
        b.freeze_nodes()
    if frozen < 3:
        elements.create_reserve(b)
        b.freeze_nodes()
    steps = (lambda: materials.attach_eos(b), lambda: _finish_sph(b),
             lambda: inout.resolve_inout(b), lambda: walls.resolve_sphbcs(b),
             lambda: walls.resolve_rwall(b), lambda: loads.global_inivel(b),
             lambda: th.check_th(b), b.run_deferred, lambda: checks.run_all(b))
    for step in steps:
        try:
            step()
        except Exception as exc:
            ctx.error(Where(path), "(deck)", f"checks failed ({type(exc).__name__}: {exc})")
    eng_path = os.fspath(engine) if engine else engine_path_for(path)
    if engine or (eng_path and os.path.isfile(eng_path)):
        eng_unsupported: list[Block] = []
        try:
            b.model.engine = read_engine(eng_path, ctx, eng_unsupported)
        except Exception as exc:
            ctx.error(Where(eng_path), "(engine deck)",
                      f"cannot read the engine deck ({type(exc).__name__}: {exc})")
        unsupported.extend(eng_unsupported)
        if b.model.engine.runname and b.model.runname and \
                b.model.engine.runname != b.model.runname:
            ctx.warn(Where(eng_path), "/RUN", "run name differs from the /BEGIN run name",
                     "runname", b.model.engine.runname, b.model.runname)
    else:
        b.model.engine = Engine()
        ctx.warn(Where(path), "(engine deck)", "no engine deck found: defaults used", "file",
                 eng_path or "(none)", "ROOT_0001.rad beside ROOT_0000.rad, or --engine")
    _unsupported(unsupported, b, ignore_unsupported)
    b.model.warnings.extend(w.format("WARNING") for w in ctx.warnings)
    if ctx.errors:
        raise DeckError(ctx.errors)
    return b.model


__all__ = ["read_deck", "DeckIssue"]
