"""The report links every case with failing rows to its sections of the findings page."""

from pathlib import Path

from radsph.validation import report
from radsph.validation.metrics import Row
from radsph.validation.report import RunRecord, heading_anchor, names_case, write_markdown


def _rec(case, variant, res, ok):
    return RunRecord(case, "title", variant, res, [Row("q", 1.0, 1.0 if ok else 2.0,
                                                       0.0 if ok else 1.0, 0.1, ok, "rel", "")],
                     "set-up")


def test_failing_cases_link_to_their_findings_sections(tmp_path):
    findings = tmp_path / "FINDINGS.md"
    findings.write_text("# Findings\n\n## OB-3a/3b: inlet and outlet waves\n\ntext\n\n"
                        "## C-3 Sod shock tube and OB-3c: energy gained\n\n"
                        "## OB-30 another case\n\n## C-1 tank: passes\n")
    out = write_markdown(tmp_path / "long" / "report.md",
                         [_rec("OB-3", "3c", 200, False), _rec("OB-3", "3a", 200, True),
                          _rec("C-1", None, 20, True), _rec("OB-8", "OUT-c", 20, False)],
                         [], "t", findings=findings)
    text = out.read_text()
    section = text.split("## Failing rows and where the evidence is")[1].split("## ")[0]
    row = next(line for line in section.splitlines() if line.startswith("| OB-3 |"))
    assert "| 1 | 3c 200 |" in row
    assert "(../FINDINGS.md#ob-3a3b-inlet-and-outlet-waves)" in row
    assert "(../FINDINGS.md#c-3-sod-shock-tube-and-ob-3c-energy-gained)" in row
    assert "OB-30" not in row
    assert "| OB-8 | 1 | OUT-c 20 | not discussed yet |" in section
    assert "| C-1 |" not in section                 # every row of C-1 passes
    # every row passing: no section at all
    quiet = write_markdown(tmp_path / "r2.md", [_rec("C-1", None, 20, True)], [], "t",
                           findings=findings).read_text()
    assert "Failing rows" not in quiet


def test_heading_anchor_follows_the_viewers_rule():
    assert heading_anchor("C-2 dam break: converged, 0.31 ahead in T") == \
        "c-2-dam-break-converged-031-ahead-in-t"
    assert heading_anchor("OB-5 Poiseuille: /SPH/SHIFT (order 1.5), dp/dx off") == \
        "ob-5-poiseuille-sphshift-order-15-dpdx-off"
    assert names_case("C-3 Sod shock tube and OB-3c supersonic inflow", "OB-3")
    assert not names_case("OB-30 something", "OB-3")
    assert not names_case("OB-3a/3b", "C-3")


def test_the_repository_findings_page_covers_every_failing_case_of_the_long_report():
    """Each case with a failing row in validation/long/report.md has a section."""
    root = Path(report.FINDINGS).parent
    text = (root / "long" / "report.md").read_text()
    section = text.split("## Failing rows and where the evidence is")[1].split("\n## ")[0]
    rows = [line for line in section.splitlines() if line.startswith("| ") and "---" not in line
            and not line.startswith("| case ")]
    assert rows
    assert all("not discussed yet" not in line for line in rows), rows
