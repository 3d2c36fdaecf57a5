"""Deck text -> lines -> keyword blocks: decoding, comments, ``#include``, ``/END``."""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from radsph.deck.context import Card, Context, Line
from radsph.errors import Where

_INCLUDE_KEYWORD = "#INCLUDE"


@dataclass
class Block:
    """A keyword: its header line, the header split at ``/``, and its data lines."""

    header: Line
    parts: list[str]  # e.g. ['SPH', 'INOUT', '3']; keyword parts upper-case
    raw_parts: list[str] = field(default_factory=list)  # as written (names keep their case)
    lines: list[Line] = field(default_factory=list)

    @property
    def keyword(self) -> str:
        return "/" + "/".join(self.parts)

    def where(self) -> Where:
        return self.header.where()

    def card(self, i: int, ctx: Context) -> Card:
        """Card ``i`` (0-based data line); an absent card reads as blank."""
        if i < len(self.lines):
            return Card(self.lines[i], self.keyword, ctx)
        last = self.lines[-1] if self.lines else self.header
        return Card(Line("", last.file, last.lineno), self.keyword, ctx, missing=True)

    def title(self) -> str:
        return self.lines[0].text[:100].strip() if self.lines else ""


def _decode(raw: bytes, file: str, lineno: int, ctx: Context, free: bool) -> str:
    """One line as text; bad bytes and control characters become errors (blank line)."""
    if raw.endswith(b"\r"):
        raw = raw[:-1]
    comment = raw[:1] in (b"#", b"$")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        if comment:
            return raw.decode("utf-8", errors="replace")
        ctx.error(Where(file, lineno, exc.start + 1, exc.end), "(deck text)",
                  "bytes that are not UTF-8 text", "", repr(raw[exc.start:exc.end])[2:-1],
                  "UTF-8 or ASCII text")
        return ""
    if comment:
        return text
    if "\t" in text and not free:
        col = text.index("\t") + 1
        ctx.error(Where(file, lineno, col, col), "(deck text)",
                  "tab character in a fixed-column line", "", "TAB",
                  "spaces (fields are counted in columns)")
        text = text.replace("\t", " ")
    bad = [i for i, ch in enumerate(text) if (ord(ch) < 32 and ch != "\t") or ord(ch) == 127]
    if bad:
        ctx.error(Where(file, lineno, bad[0] + 1, bad[0] + 1), "(deck text)",
                  "control character in the deck", "", repr(text[bad[0]])[1:-1],
                  "printable text")
        return ""
    return text


def read_lines(path: str, ctx: Context, free: bool = False,
               _stack: tuple[str, ...] = (), _where: Where | None = None) -> list[Line]:
    """All non-comment lines of ``path`` with its ``#include`` files expanded in place."""
    real = os.path.realpath(path)
    kw = "#include"
    if real in _stack:
        chain = " -> ".join(os.path.basename(p) for p in (*_stack, real))
        ctx.error(_where or Where(path), kw, "circular #include", "file", path,
                  f"a file that does not include itself ({chain})")
        return []
    if not os.path.exists(path):
        ctx.error(_where or Where(path), kw if _where else "(deck)", "file not found",
                  "file", path, "an existing deck file")
        return []
    if not os.path.isfile(path):
        ctx.error(_where or Where(path), kw if _where else "(deck)", "not a regular file",
                  "file", path, "a regular file")
        return []
    try:
        with open(path, "rb") as fh:
            data = fh.read()
    except OSError as exc:
        ctx.error(_where or Where(path), kw if _where else "(deck)", f"cannot read: {exc}",
                  "file", path, "a readable file")
        return []
    out: list[Line] = []
    rows = data.split(b"\n")
    if rows and rows[-1] == b"":
        rows.pop()
    for k, raw in enumerate(rows):
        lineno = k + 1
        text = _decode(raw, path, lineno, ctx, free)
        if text[:8].upper() == _INCLUDE_KEYWORD and (len(text) == 8 or text[8] in " \t"):
            name = text[8:].strip().strip('"').strip("'")
            here = Where(path, lineno, 10, max(10, len(text)))
            if not name:
                ctx.error(here, kw, "no file name after #include", "file", "", "a file name")
                continue
            inc = name if os.path.isabs(name) else os.path.join(os.path.dirname(path), name)
            out.extend(read_lines(inc, ctx, free, (*_stack, real), here))
            continue
        if text[:1] in ("#", "$"):
            continue
        out.append(Line(text, path, lineno))
    return out


def split_blocks(lines: list[Line], ctx: Context, free: bool = False) -> list[Block]:
    """Group lines under their ``/KEYWORD`` header; stop at ``/END``."""
    blocks: list[Block] = []
    for line in lines:
        text = line.text.rstrip()
        if text.startswith("/"):
            raw_parts = [p.strip() for p in text[1:].split("/")]
            if free:
                raw_parts = [p.split()[0] if p.split() else "" for p in raw_parts]
            parts = [p.upper() for p in raw_parts]
            if parts and parts[0] == "END" and len(parts) == 1:
                return blocks
            blocks.append(Block(line, parts, raw_parts))
            continue
        if not blocks:
            if text.strip():
                ctx.error(line.where(1, len(text)), "(deck)", "data line before any keyword",
                          "", text.strip()[:40], "a /KEYWORD header first")
            continue
        blocks[-1].lines.append(line)
    return blocks
