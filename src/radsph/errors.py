"""Errors that radsph reports to the user, and the exit status of each.

Exit statuses (shared/spec/decisions.md): 0 normal termination, 1 internal error,
2 input error, 3 run stopped by a solver condition.
"""

from __future__ import annotations

from dataclasses import dataclass, field

EXIT_OK = 0
EXIT_INTERNAL = 1
EXIT_INPUT = 2
EXIT_SOLVER_STOP = 3


@dataclass
class Where:
    """A place in a deck: file, 1-based line, optional 1-based column range."""

    file: str = "?"
    line: int = 0
    col_start: int = 0
    col_end: int = 0

    def __str__(self) -> str:
        s = f"{self.file}:{self.line}"
        if self.col_start:
            s += f", columns {self.col_start}-{self.col_end}"
        return s


class RadsphError(Exception):
    """Base class of every error radsph reports without a traceback."""

    exit_status = EXIT_INTERNAL


@dataclass
class DeckIssue:
    """One problem found in a deck (an error or a warning)."""

    where: Where
    keyword: str
    message: str
    field: str = ""
    found: str = ""
    expected: str = ""

    def format(self, kind: str = "ERROR") -> str:
        parts = [f"{kind}: {self.where}: {self.keyword}"]
        if self.field:
            parts.append(f"field '{self.field}'")
        text = ", ".join(parts) + f": {self.message}"
        if self.found or self.expected:
            text += f" (found '{self.found}'"
            if self.expected:
                text += f", expected {self.expected}"
            text += ")"
        return text


class DeckError(RadsphError):
    """One or more input errors; each names file, line, keyword and field."""

    exit_status = EXIT_INPUT

    def __init__(self, issues: list[DeckIssue] | DeckIssue):
        if isinstance(issues, DeckIssue):
            issues = [issues]
        self.issues = list(issues)
        super().__init__("\n".join(i.format() for i in self.issues))


def deck_error(where: Where, keyword: str, message: str, field: str = "",
               found: str = "", expected: str = "") -> DeckError:
    """Shorthand to build a single-issue :class:`DeckError`."""
    return DeckError(DeckIssue(where, keyword, message, field, found, expected))


@dataclass
class SolverStop(RadsphError):
    """The run stopped on a solver condition (empty reserve, dt < DTMIN, NaN, ...)."""

    reason: str
    time: float = 0.0
    cycle: int = 0
    details: list[str] = field(default_factory=list)
    exit_status: int = EXIT_SOLVER_STOP

    def __post_init__(self):
        super().__init__(self.reason)

    def __str__(self) -> str:
        text = f"RUN STOPPED at cycle {self.cycle}, time {self.time:.6g}: {self.reason}"
        for d in self.details:
            text += f"\n  {d}"
        return text
