"""The runner writes decks, runs them (here with a stand-in solver), compares and reports."""

import argparse
from types import SimpleNamespace

import numpy as np
from test_compare import sod_result

from radsph.validation import runner
from radsph.validation.cases import c3_sod
from radsph.validation.metrics import Row
from radsph.validation.report import RunRecord, convergence


def fake_solver(perturb=1.0):
    calls = []

    def run(deck, out=None, threads=None):
        calls.append(deck)
        meta = c3_sod.build(200).meta
        res = sod_result(meta, perturb)
        res.status, res.reason = 0, "NORMAL TERMINATION"
        return res

    return run, calls


def test_validate_writes_report_and_plot(tmp_path):
    run, calls = fake_solver()
    path, records = runner.validate(["C-3"], out=tmp_path, runner=run, progress=lambda s: None)
    assert len(calls) == 1 and calls[0].endswith("ROOT_0000.rad")
    text = path.read_text()
    assert "| C-3 | - | 200 | p* plateau |" in text
    assert "particle-steps/s" in text and "1 of 1 runs pass" in text
    assert (tmp_path / "C-3.png").stat().st_size > 1000
    assert (tmp_path / "work" / "C-3" / "base_200" / "case.json").is_file()
    assert records[0].particle_steps_per_s == records[0].n_particles * 10


def test_failed_run_is_a_failing_row(tmp_path):
    def boom(deck, out=None, threads=None):
        raise RuntimeError("reserve exhausted")

    path, records = runner.validate(["C-3"], out=tmp_path, runner=boom, progress=lambda s: None)
    assert not records[0].passed
    assert "run stopped: RuntimeError: reserve exhausted" in path.read_text()


def test_solver_stop_status_fails_the_run(tmp_path):
    def stopped(deck, out=None, threads=None):
        res = sod_result(c3_sod.build(200).meta)
        res.status, res.reason = 3, "TIME STEP LESS OR EQUAL DTMIN"
        return res

    _, records = runner.validate(["C-3"], out=tmp_path, runner=stopped, progress=lambda s: None)
    assert not records[0].passed and "status 3" in records[0].status


def test_observed_order_between_the_two_finest():
    recs = [RunRecord("OB-5", "t", None, n, [Row("profile L2 error", 0, e, e, 0.02, True)], "")
            for n, e in ((10, 0.08), (20, 0.04), (40, 0.01))]
    (case, variant, q, n1, e1, n2, e2, order), = convergence(recs, lambda c, v: "profile L2")
    assert (n1, n2) == (20, 40) and np.isclose(order, 2.0)


def test_plan_and_command(tmp_path, monkeypatch):
    assert runner.plan(c3_sod, long=False) == [(None, 200)]
    assert [r for _, r in runner.plan(c3_sod, long=True)] == [200, 400, 800]
    seen = {}

    def fake_validate(names, long, out, threads):
        seen.update(names=names, long=long, out=out)
        return tmp_path / "report.md", [SimpleNamespace(passed=True)]

    monkeypatch.setattr(runner, "validate", fake_validate)
    args = argparse.Namespace(cases=["OB-1"], long=True, out=None)
    assert runner.validate_command(args) == 0
    assert seen == dict(names=["OB-1"], long=True, out="validation")
