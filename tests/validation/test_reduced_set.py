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


@pytest.mark.parametrize("mod,variant,res", PLAN,
                         ids=[f"{m.NAME}-{v or 'base'}-{r}" for m, v, r in PLAN])
def test_reduced_case_passes(mod, variant, res, tmp_path):
    rec = runner.run_case(mod, res, variant, tmp_path, threads=None)
    failed = [f"{r.quantity}: measured {r.measured:.5g}, reference {r.reference:.5g}, "
              f"error {r.error:.3g} > {r.tolerance:.3g} {r.note}"
              for r in rec.rows if not r.passed]
    assert rec.status == "ok", rec.status
    assert not failed, "\n".join(failed)


@pytest.mark.long
@pytest.mark.parametrize("mod", cases.all_cases(), ids=lambda m: m.NAME)
def test_long_case_passes(mod, tmp_path):
    for variant, res in runner.plan(mod, long=True):
        rec = runner.run_case(mod, res, variant, tmp_path, threads=None)
        assert rec.passed, (variant, res, rec.status,
                            [r for r in rec.rows if not r.passed])
