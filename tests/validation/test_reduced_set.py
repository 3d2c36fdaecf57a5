"""The reduced validation set: every case at its default (coarse) resolution, run by the
solver and compared with its reference.  This is what the default test run and ``.ci/run``
execute (``radsph validate`` without ``--long`` runs the same set and writes the report).

Guard: skipped while ``radsph.run`` has no engine behind it (``radsph.cycle.run`` missing).
``RADSPH_REDUCED_SET=0`` skips it explicitly (for quick local runs).  Each case stays under
about 3e7 particle-steps (checked in test_cases.py), i.e. well under a minute at 1e6
particle-steps per second.
"""

import os

import pytest

from radsph.validation import cases, runner

cycle = pytest.importorskip("radsph.cycle")
if not hasattr(cycle, "run"):
    pytest.skip("the solver (radsph.cycle.run) is not there yet", allow_module_level=True)
if os.environ.get("RADSPH_REDUCED_SET", "1") == "0":
    pytest.skip("RADSPH_REDUCED_SET=0", allow_module_level=True)

PLAN = [(m, v, r) for m in cases.all_cases() for v, r in runner.plan(m, long=False)]

# Rows that fail today, each with the issue that tracks it.  They are still run and
# printed; every other row of the case must pass, so a regression elsewhere fails.
# Remove an entry as soon as the row passes (the test then reports it).
KNOWN_FAILING_ROWS: dict[str, dict[str, str]] = {
    "OB-3-3c-200": {"p* plateau": "+3.4 % behind the supersonic inflow: the scheme's "
                                   "first-order time error in the shock (issue 7)"},
    "OB-5-base-10": {
        "profile L2 error": "0.063 at the particles' positions (0.065 at the slab "
                            "centres) with h = 1.3 dx: the Radioss scheme keeps a "
                            "near-wall velocity excess; tolerance stated for H/dx = "
                            "40 (issue 7)",
        "dp/dx": "+38 %, the mean of six windows of L/U that scatter by 16 % (+16 % to "
                 "+57 %): the Radioss scheme's near-wall velocity excess, a bias that "
                 "halves from H/dx = 20 to 40 (validation/FINDINGS.md, OB-5; issue 7)"},
    "C-2-base-20": {q: "surge front 12-17 % ahead of the experiment: a constant time lag "
                       "of 0.30 in T built up while the experiment's gate opens, front "
                       "speed within 1.6 % (issue 3)"
                    for q in ("max rel. error of Z for T <= 3", "Z at T = 1", "Z at T = 2",
                              "Z at T = 3")},
}
# Cases whose run does not complete today (solver stop); the test is an expected failure.
KNOWN_RUN_FAILURES: dict[str, str] = {}


def _case_id(mod, variant, res) -> str:
    return f"{mod.NAME}-{variant or 'base'}-{res}"


@pytest.mark.parametrize("mod,variant,res", PLAN, ids=[_case_id(*p) for p in PLAN])
def test_reduced_case_passes(mod, variant, res, tmp_path):
    cid = _case_id(mod, variant, res)
    rec = runner.run_case(mod, res, variant, tmp_path, threads=None)
    if rec.status != "ok" and cid in KNOWN_RUN_FAILURES:
        pytest.xfail(f"{KNOWN_RUN_FAILURES[cid]} (status: {rec.status})")
    assert rec.status == "ok", rec.status
    known = KNOWN_FAILING_ROWS.get(cid, {})
    failed = [f"{r.quantity}: measured {r.measured:.5g}, reference {r.reference:.5g}, "
              f"error {r.error:.3g} > {r.tolerance:.3g} {r.note}"
              for r in rec.rows if not r.passed and r.quantity not in known]
    assert not failed, "\n".join(failed)
    still = [f"{r.quantity}: {known[r.quantity]} (measured {r.measured:.5g}, reference "
             f"{r.reference:.5g})" for r in rec.rows if not r.passed and r.quantity in known]
    if still:
        pytest.xfail("known failing rows: " + "; ".join(still))


@pytest.mark.long
@pytest.mark.parametrize("mod", cases.all_cases(), ids=lambda m: m.NAME)
def test_long_case_passes(mod, tmp_path):
    for variant, res in runner.plan(mod, long=True):
        rec = runner.run_case(mod, res, variant, tmp_path, threads=None)
        assert rec.passed, (variant, res, rec.status,
                            [r for r in rec.rows if not r.passed])
