"""The reduced validation set fails when the physics is broken (issue 7, point 2).

Each test breaks one piece of the solver in a way a coding slip could (a force 10 % weak,
an inlet segment area 10 % small, a frontier that ignores ``lc``), runs one coarse case of
the default set in this process and checks that at least one of its rows fails.  The
same cases pass unbroken in test_reduced_set.py, so the rows named here are the ones
that catch the slip.
"""

from __future__ import annotations

import numpy as np

from radsph.validation import cases, runner


def _run(name, tmp_path):
    mod = cases.find(name)
    variant, res = runner.plan(mod, long=False)[0]
    rec = runner.run_case(mod, res, variant, tmp_path, threads=None)
    return rec, {r.quantity: r for r in rec.rows}


def _failed(rec) -> list[str]:
    return [r.quantity for r in rec.rows if not r.passed]


def test_internal_forces_ten_percent_weak_fail_the_hydrostatic_tank(tmp_path, monkeypatch):
    """C-1: with the pressure forces at 0.9, the column settles to p = rho g (H - z) / 0.9."""
    from radsph.physics.backend import CpuBackend

    forces = CpuBackend.forces

    def weak(self, state):
        forces(self, state)
        state.a *= 0.9

    monkeypatch.setattr(CpuBackend, "forces", weak)
    rec, rows = _run("C-1", tmp_path)
    assert rec.status == "ok", rec.status
    assert "rms(p - p_ref) / (rho g H)" in _failed(rec), rows


def test_inlet_area_ten_percent_small_fails_the_filling(tmp_path, monkeypatch):
    """OB-2: segments of 0.9 A accumulate 0.9 of the mass flux rho A |Vn|."""
    from radsph.boundaries.inout.inlet import InletCondition

    set_areas = InletCondition.set_areas

    def small(self, verts):
        set_areas(self, verts)
        self.surface.area0 = 0.9 * np.asarray(self.surface.area0)

    monkeypatch.setattr(InletCondition, "set_areas", small)
    rec, rows = _run("OB-2", tmp_path)
    assert rec.status == "ok", rec.status
    failed = _failed(rec)
    assert "injected mass" in failed and "section mass rate" in failed, rows


def test_frontier_without_relaxation_fails_the_reflection_ratios(tmp_path, monkeypatch):
    """OB-4: alpha = 0 makes every frontier the lc -> infinity one (no pull to P_inf)."""
    from radsph.boundaries.inout import frontier

    def no_relaxation(p_old, vn_old, vn, rho, c, p_inf, dt, lc, pmin):
        return np.maximum(p_old + rho * c * (vn - vn_old), pmin)

    monkeypatch.setattr(frontier, "nrf_pressure", no_relaxation)
    rec, rows = _run("OB-4", tmp_path)
    assert rec.status == "ok", rec.status
    row = rows["reflection ratio lc/sigma=1"]
    assert not row.passed and row.measured < 0.2, row   # 0.40 with the relaxation

