"""Fuzz corpus of damaged decks: seed decks, byte-level mutations, hypothesis strategies.

A *case* is a seed deck pair (starter ``fz_0000.rad`` + engine ``fz_0001.rad``) and a short
program of mutations; each mutation is ``(name, seed, payload)`` where ``seed`` drives a
``random.Random`` and ``payload`` is bytes drawn by hypothesis (junk, text, a number).
``apply_case`` writes the damaged files into a folder and returns the starter path.

Mutations: truncated lines, letters in numeric fields, fields shifted by a column, deleted
cards and keyword blocks, duplicated keywords, missing ``/END``, wrong IDs, huge counts and
reals, binary junk, non-UTF-8 bytes, CRLF or lone CR line ends, tabs, swapped and repeated
lines, very long lines, damaged headers, ``#include`` of special files (``/dev/zero``, a
folder, a FIFO, a missing file, the deck itself), free text and emptied files.
"""

from __future__ import annotations

import os
import random
import re
from dataclasses import dataclass
from pathlib import Path

from hypothesis import strategies as st

HERE = Path(__file__).resolve().parent
DECKS = HERE.parent / "deck" / "decks"
STARTER, ENGINE = "fz_0000.rad", "fz_0001.rad"

_HEADER = re.compile(rb"^/[A-Za-z]")


@dataclass(frozen=True)
class Seed:
    name: str
    starter: bytes
    engine: bytes


def load_seeds(generated: Path) -> list[Seed]:
    """The example decks of tests/deck/decks and two generated bench decks."""
    from bench import decks as bench_decks

    seeds = []
    for root in ("channel", "all_keywords"):
        seeds.append(Seed(root, (DECKS / f"{root}_0000.rad").read_bytes(),
                          (DECKS / f"{root}_0001.rad").read_bytes()))
    generated.mkdir(parents=True, exist_ok=True)
    for name, make in (("bench_channel", lambda: bench_decks.channel(150, generated, 40)),
                       ("bench_dam", lambda: bench_decks.dam_break(120, generated))):
        starter = Path(make())
        engine = starter.with_name(starter.name.replace("_0000", "_0001"))
        seeds.append(Seed(name, starter.read_bytes(), engine.read_bytes()))
    return seeds


# ------------------------------------------------------------------ line helpers


def _lines(data: bytes) -> list[bytes]:
    return data.split(b"\n")


def _join(rows: list[bytes]) -> bytes:
    return b"\n".join(rows)


def _data_rows(rows: list[bytes]) -> list[int]:
    return [k for k, r in enumerate(rows) if r.strip() and r[:1] not in (b"/", b"#", b"$")]


def _header_rows(rows: list[bytes]) -> list[int]:
    return [k for k, r in enumerate(rows) if _HEADER.match(r)]


def _blocks(rows: list[bytes]) -> list[tuple[int, int]]:
    heads = _header_rows(rows)
    return [(h, heads[i + 1] if i + 1 < len(heads) else len(rows)) for i, h in enumerate(heads)]


def _pick(rng: random.Random, items):
    return items[rng.randrange(len(items))] if items else None


# ------------------------------------------------------------------ mutations
# each: (data, rng, payload, ctx) -> data ; ctx holds the folder paths for #include


def _on_row(data_only: bool):
    """Mutation of one line: ``fn(row, rng, payload) -> row`` (None: no change)."""
    def wrap(fn):
        def mutate(data, rng, payload, ctx):
            rows = _lines(data)
            k = _pick(rng, _data_rows(rows) if data_only else range(len(rows)))
            new = None if k is None else fn(rows[k], rng, payload)
            if new is None:
                return data
            rows[k] = new
            return _join(rows)
        mutate.__name__ = fn.__name__
        return mutate
    return wrap


@_on_row(False)
def truncate_line(row, rng, payload):
    return row[:rng.randrange(len(row) + 1)]


@_on_row(True)
def letter_in_number(row, rng, payload):
    digits = [i for i, ch in enumerate(row) if 48 <= ch <= 57]
    if not digits:
        return None
    i = _pick(rng, digits)
    return row[:i] + bytes([_pick(rng, b"aAxOlIeEdD.-+,;*")]) + row[i + 1:]


@_on_row(True)
def shift_field(row, rng, payload):
    i = rng.randrange(len(row) + 1)
    return row[:i] + b" " + row[i:] if rng.random() < 0.5 else row[:i] + row[i + 1:]


def delete_card(data, rng, payload, ctx):
    rows = _lines(data)
    del rows[rng.randrange(len(rows))]
    return _join(rows)


def delete_block(data, rng, payload, ctx):
    rows = _lines(data)
    blk = _pick(rng, _blocks(rows))
    if blk is None:
        return data
    return _join(rows[:blk[0]] + rows[blk[1]:])


def duplicate_block(data, rng, payload, ctx):
    rows = _lines(data)
    blk = _pick(rng, _blocks(rows))
    if blk is None:
        return data
    at = _pick(rng, _header_rows(rows)) or 0
    return _join(rows[:at] + rows[blk[0]:blk[1]] + rows[at:])


def remove_end(data, rng, payload, ctx):
    return _join([r for r in _lines(data) if r.strip().upper() != b"/END"])


def wrong_id(data, rng, payload, ctx):
    rows = _lines(data)
    new = str(_pick(rng, [0, -1, 1, 2, 3, 7, 99, 123456789, 2147483648, 10**9 + 1]))
    if rng.random() < 0.5:
        k = _pick(rng, _header_rows(rows))
        if k is None:
            return data
        parts = rows[k].split(b"/")
        j = rng.randrange(1, len(parts))
        parts[j] = new.encode()
        rows[k] = b"/".join(parts)
    else:
        k = _pick(rng, _data_rows(rows))
        if k is None:
            return data
        col = 10 * rng.randrange(5)
        rows[k] = rows[k][:col].ljust(col) + new.rjust(10).encode()[:10] + rows[k][col + 10:]
    return _join(rows)


_HUGE = ["9999999999", "-999999999", "2147483648", "999999999", "0", "-1", "1e308",
         "-1e308", "1e-320", "1.0E+999", "NaN", "inf", "-inf", "9" * 20, "1D+300"]


@_on_row(True)
def huge_value(row, rng, payload):
    width = _pick(rng, [10, 20])
    col = width * rng.randrange(100 // width)
    text = _pick(rng, _HUGE).rjust(width)[-width:].encode()
    return row[:col].ljust(col) + text + row[col + width:]


def binary_junk(data, rng, payload, ctx):
    junk = payload or bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64)))
    i = rng.randrange(len(data) + 1)
    return data[:i] + junk + data[i:]


def non_utf8(data, rng, payload, ctx):
    bad = _pick(rng, [b"\xff", b"\xfe\xff", b"\xc3\x28", b"\xe2\x82", b"\x80", b"\xed\xa0\x80",
                      b"\xf8\x88\x80\x80\x80", b"\x00", b"\x1b[31m", b"\x7f"])
    i = rng.randrange(len(data) + 1)
    return data[:i] + bad + data[i:]


def line_ends(data, rng, payload, ctx):
    choice = rng.randrange(3)
    if choice == 0:
        return data.replace(b"\n", b"\r\n")
    if choice == 1:
        return data.replace(b"\n", b"\r")
    rows = _lines(data)
    k = rng.randrange(len(rows))
    rows[k] += b"\r"
    return _join(rows)


@_on_row(False)
def tabs(row, rng, payload):
    spaces = [m.start() for m in re.finditer(rb" +", row)]
    if not spaces:
        return b"\t" + row
    i = _pick(rng, spaces)
    return row[:i] + b"\t" + row[i:].lstrip(b" ")


def swap_lines(data, rng, payload, ctx):
    rows = _lines(data)
    if len(rows) < 2:
        return data
    k = rng.randrange(len(rows) - 1)
    rows[k], rows[k + 1] = rows[k + 1], rows[k]
    return _join(rows)


def repeat_line(data, rng, payload, ctx):
    rows = _lines(data)
    k = rng.randrange(len(rows))
    return _join(rows[:k] + [rows[k]] * rng.randrange(2, 6) + rows[k:])


def long_line(data, rng, payload, ctx):
    rows = _lines(data)
    k = rng.randrange(len(rows))
    rows[k] = rows[k] + (payload or b"1") * rng.randrange(1000, 20000)
    return _join(rows)


def bad_header(data, rng, payload, ctx):
    rows = _lines(data)
    k = _pick(rng, _header_rows(rows))
    if k is None:
        return data
    rows[k] = _pick(rng, [b"/", b"//", b"/ /", b"/SPH//", b"/SPH/INOUT/x/y/z", b"/PART/",
                          b"/NODE/1/2", b"/END/1", b"/BEGIN/x", rows[k].lower(),
                          rows[k] + b"/", rows[k].replace(b"/", b"//"), b"/" + payload[:30]])
    return _join(rows)


def include(data, rng, payload, ctx):
    target = _pick(rng, ["/dev/zero", "/dev/null", ctx["folder"], ctx["fifo"], "missing.inc",
                         STARTER, "junk.inc", "", "/proc/self/mem", ctx["link"]])
    rows = _lines(data)
    k = rng.randrange(len(rows) + 1)
    line = b"#include " + target.encode()
    if rng.random() < 0.3:
        line = b"#INCLUDE '" + target.encode() + b"'"
    return _join(rows[:k] + [line] + rows[k:])


def free_text(data, rng, payload, ctx):
    rows = _lines(data)
    k = rng.randrange(len(rows) + 1)
    return _join(rows[:k] + payload.split(b"\n") + rows[k:])


def empty(data, rng, payload, ctx):
    return _pick(rng, [b"", b"\n", b"/BEGIN\n", b"/END\n", b"#RADIOSS STARTER\n", payload])


MUTATIONS = {f.__name__: f for f in (
    truncate_line, letter_in_number, shift_field, delete_card, delete_block, duplicate_block,
    remove_end, wrong_id, huge_value, binary_junk, non_utf8, line_ends, tabs, swap_lines,
    repeat_line, long_line, bad_header, include, free_text, empty)}
# weights: the structural mutations most often, whole-file ones rarely
_COMMON = [n for n in MUTATIONS if n not in ("empty", "long_line")]


# ------------------------------------------------------------------ cases


@dataclass(frozen=True)
class Case:
    seed: int                      # index into the seed list
    engine: bool                   # mutate the engine deck instead of the starter
    ops: tuple[tuple[str, int, bytes], ...]

    def describe(self, seeds) -> str:
        where = "engine" if self.engine else "starter"
        ops = ", ".join(f"{n}({s}, {p[:20]!r})" for n, s, p in self.ops)
        return f"{seeds[self.seed].name} {where}: {ops}"


def special_files(folder: Path) -> dict:
    """The FIFO, sub-folder, symlink and junk file that ``#include`` mutations point at."""
    folder.mkdir(parents=True, exist_ok=True)
    fifo = folder / "pipe.fifo"
    if not fifo.exists():
        os.mkfifo(fifo)
    sub = folder / "subdir"
    sub.mkdir(exist_ok=True)
    link = folder / "link.inc"
    if not link.is_symlink():
        link.symlink_to("/dev/zero")
    (folder / "junk.inc").write_bytes(b"\x00\xff junk \n/NODE\n1 2 3\n")
    return {"folder": str(sub), "fifo": str(fifo), "link": str(link)}


def apply_case(case: Case, seeds: list[Seed], folder: Path, ctx: dict) -> Path:
    """Write the damaged deck pair of ``case`` into ``folder``; return the starter path."""
    seed = seeds[case.seed]
    data = seed.engine if case.engine else seed.starter
    for name, s, payload in case.ops:
        data = MUTATIONS[name](data, random.Random(s), payload, ctx)
    starter, engine = folder / STARTER, folder / ENGINE
    starter.write_bytes(seed.starter if case.engine else data)
    engine.write_bytes(data if case.engine else seed.engine)
    return starter


_printable = st.text(st.characters(min_codepoint=9, max_codepoint=0x2FF,
                                   exclude_categories=("Cs",)), max_size=200)
payloads = st.one_of(st.binary(max_size=80),
                     _printable.map(lambda s: s.encode("utf-8", "surrogatepass")),
                     st.sampled_from([b"/NODE", b"/BEGIN", b"/END", b"/SPH/RESERVE/1\n99999999",
                                      b"/SPHCEL/1\n         1", b"/RUN/x/1\n-1", b"/RFILE/-3"]))
ops = st.tuples(st.sampled_from(_COMMON + ["empty", "long_line"]),
                st.integers(0, 2**32 - 1), payloads)


def cases(n_seeds: int):
    """Hypothesis strategy of fuzz cases (1 to 3 mutations of one seed deck pair)."""
    return st.builds(Case, st.integers(0, n_seeds - 1),
                     st.sampled_from([False, False, False, True]),
                     st.lists(ops, min_size=1, max_size=3).map(tuple))
