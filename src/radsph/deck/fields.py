"""Fixed-column fields: integers (10 chars), reals (20 chars, Fortran forms), strings.

Every parse failure is reported to the :class:`~radsph.deck.context.Context` with the file,
line, columns, keyword and field name; the field then reads as 0 so that reading goes on
and all errors of a deck are collected.
"""

from __future__ import annotations

import re

_INT = re.compile(r"^[+-]?\d+$")
_REAL = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")
_REAL_NOLETTER = re.compile(r"^([+-]?(?:\d+\.?\d*|\.\d+))([+-]\d+)$")  # Fortran 1.5+03


def parse_int(text: str) -> int | None:
    """Integer of a field (blank -> 0); None when the text is not an integer."""
    s = text.strip()
    if not s:
        return 0
    if _INT.match(s):
        return int(s)
    return None


def parse_real(text: str) -> float | None:
    """Real of a field as Fortran writes it (blank -> 0); None when not a number."""
    s = text.strip()
    if not s:
        return 0.0
    if _REAL.match(s):
        return float(s.replace("d", "e").replace("D", "e"))
    m = _REAL_NOLETTER.match(s)
    if m:
        return float(f"{m.group(1)}e{m.group(2)}")
    return None
