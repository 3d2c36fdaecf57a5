"""Listings: cycle line format, accounting identity at every print, closing line."""

from types import SimpleNamespace

import fakesim
import pytest

from radsph.output import Outputs
from radsph.output.listing import accounting_lines, cycle_line, fortran_g

REFERENCE = ("       0   0.000      0.8008     NODE      659381   0.0%  0.4994E-02  0.4276  "
             "     0.000       0.000       0.000       597.9       0.000")


def test_cycle_line_matches_radioss():
    line = cycle_line(0, 0.0, 0.8008, "NODE", 659381, 0.0, 0.4994e-2, 0.4276, 0.0, 0.0, 0.0,
                      597.9, 0.0)
    assert line == REFERENCE


@pytest.mark.parametrize("x, s", [(0.0, "  0.000    "), (0.8008, " 0.8008    "),
                                  (-0.5, "-0.5000    "), (1234.4, "  1234.    "),
                                  (12345.6, " 0.1235E+05"), (0.0999996, " 0.1000    "),
                                  (-3.2e-7, "-0.3200E-06"), (1e-120, " 0.1000-119")])
def test_fortran_g(x, s):
    assert fortran_g(x) == s


def lines_of(path):
    return path.read_text().splitlines()


def test_identity_at_every_print_and_normal_termination(tmp_path):
    sim, _ = fakesim.run(fakesim.make_model(), tmp_path, n_cycles=30, quiet=True)
    lines = lines_of(tmp_path / "CASE_0001.out")
    cycles = [ln for ln in lines if ln[:8].strip().isdigit() and "%" in ln]
    assert [int(c[:8]) for c in cycles] == [0, 5, 10, 15, 20, 25, 30]
    ident_n = [ln for ln in lines if "active + reserve = total" in ln]
    ident_m = [ln for ln in lines if "M_active = M_initial + M_injected - M_exited" in ln]
    assert len(ident_n) == len(ident_m) == len(cycles)
    assert all(ln.rstrip().endswith("OK") for ln in ident_n + ident_m)
    # each print: cycle line, then the conditions, then the two identity lines
    for c in cycles:
        k = lines.index(c)
        assert "SPH INOUT" in lines[k + 1] and "SPH INOUT" in lines[k + 2]
        assert "active + reserve = total" in lines[k + 3]
        assert "M_active" in lines[k + 4]
    assert f"{sim.accounting.n_active} + {sim.accounting.n_reserve} = 10" in ident_n[-1]
    assert "ENERGY BALANCE" in "\n".join(lines)
    assert any("ELAPSED TIME" in ln for ln in lines)
    assert sum("ANIMATION FILE: CASE_" in ln for ln in lines) == 6
    assert lines[-1].strip() == "NORMAL TERMINATION"
    # header every print_line prints, at least once
    assert lines.count(lines[lines.index(cycles[0]) - 1]) >= 1


def test_stop_reason(tmp_path):
    reason = "reserve of /SPH/INOUT 1 exhausted at t = 0.32 (120 particles still needed)"
    fakesim.run(fakesim.make_model(), tmp_path, n_cycles=8, status=3, reason=reason,
                quiet=True)
    lines = lines_of(tmp_path / "CASE_0001.out")
    assert lines[-1] == f" RUN STOPPED (exit status 3): {reason}"
    assert not any("NORMAL TERMINATION" in ln for ln in lines)
    # the last cycle (8) is printed at the stop even off the /PRINT period
    cycles = [int(ln[:8]) for ln in lines if ln[:8].strip().isdigit() and "%" in ln]
    assert cycles == [0, 5, 8]
    assert sum("active + reserve = total" in ln for ln in lines) == 3


def test_mismatch_flagged():
    acc = SimpleNamespace(n_active=5, n_reserve=4, n_total=10, m_active=1.0, m_initial=1.0,
                          m_injected=0.5, m_exited=0.0)
    n_line, m_line = accounting_lines(acc)
    assert n_line.endswith("MISMATCH") and m_line.endswith("MISMATCH")
    assert "5 + 4 = 9" in n_line and "(N_total = 10)" in n_line


def test_finish_after_failed_start(tmp_path):
    model = fakesim.make_model()
    sim = fakesim.make_sim(model)
    out = Outputs(model, tmp_path, "CASE", quiet=True)
    sim.energy = None  # a broken sim: start fails after opening some files
    with pytest.raises(AttributeError):
        out.start(sim)
    out.finish(sim, 1, "internal error")  # does not raise
    assert lines_of(tmp_path / "CASE_0001.out")[-1].startswith(" RUN STOPPED (exit status 1)")


def test_starter_listing(tmp_path):
    model = fakesim.make_model()
    model.warnings.append("reserve of part 1 lasts until t = 0.5 < Tstop")
    model.th_groups.append(fakesim.THGroup("NODE", 9, "bad", ["VX"], [424242]))
    sim = fakesim.make_sim(model)
    out = Outputs(model, tmp_path, "CASE", quiet=True)
    out.start(sim)
    out.finish(sim, 0, "")
    text = (tmp_path / "CASE_0000.out").read_text()
    assert "WORK UNIT SYSTEM  ( kg, m, s )" in text
    assert "NUMSPH : NUMBER OF SMOOTH PARTICLES (SPH CELLS)           10" in text
    assert "SPH INLET/OUTLET CONDITION ID          1" in text
    assert "TYPE GENERAL OUTLET" in text
    assert "NORMAL VELOCITY FUNCTION" in text and "SURFACE DEFINED BY COORDINATES" in text
    assert "reserve of part 1 lasts" in text
    assert "node 424242 does not exist" in text
    assert "MATERIAL ID          2  LAW 1  /MAT/ELAST  steel" in text


def test_starter_listing_uses_inout_lines(tmp_path):
    model = fakesim.make_model()
    sim = fakesim.make_sim(model)
    sim.inout.listing_lines = lambda: ["     CONDITION FROM THE INOUT MODULE"]
    out = Outputs(model, tmp_path, "CASE", quiet=True)
    out.start(sim)
    out.finish(sim, 0, "")
    text = (tmp_path / "CASE_0000.out").read_text()
    assert "CONDITION FROM THE INOUT MODULE" in text
    assert "SPH INLET/OUTLET CONDITION ID" not in text


def test_starter_listing_names_particle_shifting(tmp_path):
    """/SPH/SHIFT is echoed, marked as a radsph extension; absent without the keyword."""
    from radsph.model import SPHShift

    for shift in (None, SPHShift(0.05)):
        model = fakesim.make_model()
        model.sph_shift = shift
        sim = fakesim.make_sim(model)
        folder = tmp_path / ("shift" if shift else "plain")
        out = Outputs(model, folder, "CASE", quiet=True)
        out.start(sim)
        out.finish(sim, 0, "")
        text = (folder / "CASE_0000.out").read_text()
        assert ("/SPH/SHIFT (RADSPH EXTENSION" in text) == (shift is not None)
        if shift is not None:
            assert "SHIFTING COEFFICIENT A                   5.0000000000000E-02" in text
