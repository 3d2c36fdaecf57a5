"""Helpers of the error tests: edit a deck line, run ``radsph check``, read the message."""

from __future__ import annotations

import os

from radsph.cli import main

DECKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "decks")


def deck_text(name: str) -> str:
    with open(os.path.join(DECKS, f"{name}_0000.rad")) as fh:
        return fh.read()


def engine_text(name: str) -> str:
    with open(os.path.join(DECKS, f"{name}_0001.rad")) as fh:
        return fh.read()


def edit(text: str, lineno: int, new: str | None = None, insert: list[str] | None = None):
    """Replace line ``lineno`` (1-based) by ``new`` and/or insert lines before it."""
    lines = text.split("\n")
    if new is not None:
        lines[lineno - 1] = new
    if insert:
        lines[lineno - 1:lineno - 1] = insert
    return "\n".join(lines)


def write_pair(tmp_path, text: str, name: str = "case", engine: str | None = None):
    p = tmp_path / f"{name}_0000.rad"
    p.write_text(text)
    (tmp_path / f"{name}_0001.rad").write_text(engine if engine is not None
                                               else engine_text("channel"))
    return p


def check(path, capsys, *extra) -> tuple[int, str, str]:
    """Run ``radsph check`` in-process; returns (exit status, stdout, stderr)."""
    rc = main(["check", str(path), *extra])
    out = capsys.readouterr()
    return rc, out.out, out.err
