"""Reading context: the issues found so far, and card access with unit conversion."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from radsph.deck.fields import parse_int, parse_real
from radsph.errors import DeckIssue, Where
from radsph.model import Units


@dataclass
class Line:
    """One deck line (comments removed upstream): text without the line end, place."""

    text: str
    file: str
    lineno: int

    def where(self, c1: int = 0, c2: int = 0) -> Where:
        return Where(self.file, self.lineno, c1, c2)


@dataclass
class Context:
    """Collects errors and warnings; knows the units and the input version."""

    units: Units = field(default_factory=Units)
    Invers: int = 2026
    errors: list[DeckIssue] = field(default_factory=list)
    warnings: list[DeckIssue] = field(default_factory=list)

    def error(self, where: Where, keyword: str, message: str, field: str = "",
              found: str = "", expected: str = "") -> None:
        self.errors.append(DeckIssue(where, keyword, message, field, found, expected))

    def warn(self, where: Where, keyword: str, message: str, field: str = "",
             found: str = "", expected: str = "") -> None:
        self.warnings.append(DeckIssue(where, keyword, message, field, found, expected))

    def conv(self, dim: tuple[int, int, int]) -> float:
        """Input -> work factor of a quantity of dimension ``dim`` (M, L, T exponents)."""
        return self.units.factor(*dim)


class Card:
    """One fixed-column card of a keyword; columns are 1-based and inclusive."""

    def __init__(self, line: Line, keyword: str, ctx: Context, missing: bool = False):
        self.line = line
        self.keyword = keyword
        self.ctx = ctx
        self.missing = missing  # the card is absent (read as blank)

    def raw(self, c1: int, c2: int) -> str:
        return self.line.text[c1 - 1:c2]

    def where(self, c1: int = 0, c2: int = 0) -> Where:
        return self.line.where(c1, c2)

    def is_blank(self) -> bool:
        return not self.line.text.strip()

    def int(self, c1: int, c2: int, name: str) -> int:
        """Integer field in columns c1..c2 (blank -> 0)."""
        text = self.raw(c1, c2)
        value = parse_int(text)
        if value is None:
            self.ctx.error(self.where(c1, c2), self.keyword, "not an integer", name,
                           text.strip(), "an integer")
            return 0
        return value

    def real(self, c1: int, c2: int, name: str, dim: tuple[int, int, int] = (0, 0, 0)) -> float:
        """Real field in columns c1..c2 (blank -> 0), converted to work units by ``dim``."""
        text = self.raw(c1, c2)
        value = parse_real(text)
        if value is None:
            self.ctx.error(self.where(c1, c2), self.keyword, "not a real number", name,
                           text.strip(), "a real number such as 1.5, -.03815 or 1.5D+03")
            return 0.0
        value = value * self.ctx.conv(dim) if value != 0.0 else 0.0
        if not math.isfinite(value):
            self.ctx.error(self.where(c1, c2), self.keyword, "number out of range", name,
                           text.strip(), "a finite real number (magnitude below 1e308)")
            return 0.0
        return value

    def text(self, c1: int, c2: int) -> str:
        """String field, stripped."""
        return self.raw(c1, c2).strip()

    def reals(self, n: int, name: str, dim=(0, 0, 0), start: int = 1, width: int = 20):
        """``n`` consecutive real fields of ``width`` columns (names name[0], name[1], ...)."""
        names = name if isinstance(name, (list, tuple)) else [f"{name}{k + 1}" for k in range(n)]
        return [self.real(start + k * width, start + (k + 1) * width - 1, names[k], dim)
                for k in range(n)]
