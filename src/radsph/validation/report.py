"""The validation report: ``report.md`` with one table row per quantity, plus PNGs per case."""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from radsph.validation.metrics import Row, observed_order

# the hand-written page that says, case by case, why the failing rows fail (a source
# checkout's validation/FINDINGS.md; an installed package has none)
FINDINGS = Path(__file__).resolve().parents[3] / "validation" / "FINDINGS.md"


@dataclass
class RunRecord:
    """One case x variant x resolution: its rows, set-up line and performance."""

    case: str
    title: str
    variant: str | None
    resolution: int
    rows: list[Row]
    setup: str
    wall_time: float = math.nan
    cycles: int = 0
    n_particles: int = 0
    status: str = "ok"  # 'ok', or the reason the run gave no result
    measured: dict = field(default_factory=dict)
    reference: dict = field(default_factory=dict)
    saved: str = ""    # when the run was saved, for a run reused from records.py

    @property
    def particle_steps_per_s(self) -> float:
        if not (self.wall_time > 0):
            return math.nan
        return self.n_particles * self.cycles / self.wall_time

    @property
    def passed(self) -> bool:
        return self.status == "ok" and all(r.passed for r in self.rows)


def _num(v: float) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return f"{v:.5g}"


def _verdict(r: Row) -> str:
    if isinstance(r.tolerance, float) and math.isnan(r.tolerance):
        return "info" if r.passed else "FAIL"
    return "pass" if r.passed else "**FAIL**"


def convergence(records: list[RunRecord], quantity_of) -> list[tuple]:
    """Observed order between the two finest resolutions of each case/variant.

    ``quantity_of(case) -> name`` gives the row whose error is used.  Returns tuples
    (case, variant, quantity, N_coarse, e_coarse, N_fine, e_fine, order).
    """
    out = []
    groups: dict[tuple, list[RunRecord]] = {}
    for rec in records:
        groups.setdefault((rec.case, rec.variant), []).append(rec)
    for (case, variant), recs in groups.items():
        name = quantity_of(case, variant)
        if name is None:
            continue
        pts = []
        for rec in sorted(recs, key=lambda r: r.resolution):
            errs = [r.error for r in rec.rows if r.quantity.startswith(name)]
            if errs and rec.status == "ok":
                pts.append((rec.resolution, errs[0]))
        if len(pts) >= 2:
            (n1, e1), (n2, e2) = pts[-2], pts[-1]
            out.append((case, variant, name, n1, e1, n2, e2, observed_order(e1, e2, n1, n2)))
    return out


def heading_anchor(heading: str) -> str:
    """The anchor a Markdown viewer (GitHub's rule) gives a heading: lower case, only
    letters, digits, spaces, hyphens and underscores kept, spaces turned into hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def findings_sections(path: Path) -> list[str]:
    """The level-2 headings of the findings page, in page order."""
    return [line[3:].strip() for line in Path(path).read_text().splitlines()
            if line.startswith("## ")]


def names_case(heading: str, case: str) -> bool:
    """Whether a findings heading is about ``case`` (``OB-3`` in "OB-3a/3b: ..." and in
    "C-3 ... and OB-3c ...", not ``OB-3`` in "OB-30")."""
    return re.search(r"(?<![\w-])" + re.escape(case) + r"(?!\d)", heading) is not None


def failing_rows_section(records: list[RunRecord], report: Path, findings: Path) -> list[str]:
    """Markdown lines: per case with failing rows, how many fail, in which runs, and links
    to the sections of the findings page that give the evidence (empty when every row
    passes)."""
    cases: dict[str, list[RunRecord]] = {}
    for rec in records:
        if not rec.passed:
            cases.setdefault(rec.case, []).append(rec)
    if not cases:
        return []
    headings = findings_sections(findings)
    rel = os.path.relpath(findings, Path(report).resolve().parent).replace(os.sep, "/")
    lines = ["", "## Failing rows and where the evidence is", "",
             f"Each failing row is discussed in [{Path(findings).name}]({rel}), written by "
             "hand: what was measured about it, and whether the tolerance or the solver is "
             "in question.", "",
             "| case | failing rows | runs | evidence |", "| --- | --- | --- | --- |"]
    for case, recs in cases.items():
        n_rows = sum(1 for rec in recs for r in rec.rows if not r.passed)
        n_rows += sum(1 for rec in recs if rec.status != "ok")
        runs = ", ".join(f"{rec.variant or '-'} {rec.resolution}" for rec in recs)
        links = [f"[{h}]({rel}#{heading_anchor(h)})" for h in headings if names_case(h, case)]
        lines.append(f"| {case} | {n_rows} | {runs} | "
                     f"{'; '.join(links) or 'not discussed yet'} |")
    return lines


def write_markdown(path: Path, records: list[RunRecord], conv: list[tuple], title: str,
                   notes: list[str] | None = None, findings: Path | None = FINDINGS) -> Path:
    lines = [f"# {title}", ""]
    n_pass = sum(r.passed for r in records)
    lines.append(f"{n_pass} of {len(records)} runs pass every tolerance.")
    lines.append("")
    for note in notes or []:
        lines.append(note)
    lines += ["", "## Results", "",
              "| case | variant | res. | quantity | reference | measured | error | tolerance | "
              "result | note |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for rec in records:
        v = rec.variant or "-"
        if rec.status != "ok":
            lines.append(f"| {rec.case} | {v} | {rec.resolution} | (run) | - | - | - | - | "
                         f"**FAIL** | {rec.status} |")
        for r in rec.rows:
            lines.append(f"| {rec.case} | {v} | {rec.resolution} | {r.quantity} | "
                         f"{_num(r.reference)} | {_num(r.measured)} | {_num(r.error)} "
                         f"({r.error_kind}) | {_num(r.tolerance)} | {_verdict(r)} | {r.note} |")
    if findings is not None and Path(findings).is_file():
        lines += failing_rows_section(records, path, Path(findings))
    lines += ["", "## Set-up and performance", "",
              "| case | variant | res. | set-up | wall time [s] | cycles | particle-steps/s |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for rec in records:
        lines.append(f"| {rec.case} | {rec.variant or '-'} | {rec.resolution} | {rec.setup} | "
                     f"{_num(rec.wall_time)} | {rec.cycles} | "
                     f"{_num(rec.particle_steps_per_s)} |")
    if conv:
        lines += ["", "## Observed order of convergence (two finest resolutions)", "",
                  "| case | variant | error of | N1 | e1 | N2 | e2 | order |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for case, variant, q, n1, e1, n2, e2, p in conv:
            lines.append(f"| {case} | {variant or '-'} | {q} | {n1} | {_num(e1)} | {n2} | "
                         f"{_num(e2)} | {_num(p)} |")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path


def plot_case(path: Path, case: str, records: list[RunRecord]) -> Path | None:
    """One PNG per case: each curve panel, measured (every run) against the reference."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels: list[str] = []
    for rec in records:
        for k in rec.measured.get("curves", {}):
            if k not in panels:
                panels.append(k)
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.8), squeeze=False)
    for ax, panel in zip(axes[0], panels, strict=False):
        ref_done = set()
        for rec in records:
            cur = rec.measured.get("curves", {}).get(panel)
            if cur is None:
                continue
            label = f"{rec.variant + ' ' if rec.variant else ''}N={rec.resolution}"
            style = cur.get("style", "-")
            ax.plot(np.asarray(cur["x"]), np.asarray(cur["y"]), style, ms=2, lw=1, label=label)
            ax.set_xlabel(cur.get("xlabel", ""))
            ax.set_ylabel(cur.get("ylabel", ""))
            if cur.get("xlog"):
                ax.set_xscale("log")
            rc = rec.reference.get("curves", {}).get(panel)
            key = (panel, rec.variant)
            if rc is not None and key not in ref_done:
                ax.plot(np.asarray(rc["x"]), np.asarray(rc["y"]), rc.get("style", "k--"),
                        lw=1.2, ms=4, label="reference" + (f" {rec.variant}" if rec.variant
                                                           else ""))
                ref_done.add(key)
        ax.set_title(panel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(case)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
