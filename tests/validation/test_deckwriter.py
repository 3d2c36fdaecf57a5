"""The deck writer puts every field in its Radioss column and writes reals that read back."""

import numpy as np
import pytest

from radsph.validation import deckwriter as dw

INT, REAL = 10, 20


def test_integer_field_right_aligned():
    assert dw.fmt_int(42) == "        42"
    assert dw.fmt_int(-1) == "        -1"
    assert dw.fmt_int(None) == " " * 10
    with pytest.raises(ValueError):
        dw.fmt_int(12345678901)


@pytest.mark.parametrize("x", [0.0, 1.0, -1.0, 0.1, 1e-5, 1.0 / 3.0, -2.0 / 3.0 * 1e-7,
                               6.02214076e23, np.pi * 1e-300, 1000.0, 1e20,
                               -1.2345678901234567e-05])
def test_real_field_round_trips_in_20_columns(x):
    s = dw.fmt_real(x)
    assert len(s) == REAL
    assert s[0] == " " or len(s.strip()) == REAL
    assert abs(float(s) - x) <= 5e-14 * abs(x)
    if len(repr(x).replace("e-0", "e-").replace("e+", "e")) <= REAL:
        assert float(s) == x


def test_random_reals_round_trip():
    rng = np.random.default_rng(1)
    values = rng.normal(size=300) * 10.0 ** rng.integers(-12, 12, size=300)
    for v in values:
        assert abs(float(dw.fmt_real(v)) - v) <= 5e-14 * abs(v)
        short = float("%.14g" % v)  # any value with 14 significant digits is exact
        assert float(dw.fmt_real(short)) == short


def test_real_rejects_non_finite():
    with pytest.raises(ValueError):
        dw.fmt_real(float("nan"))


def test_node_cards_columns():
    lines = dw.node_cards([7, 123456], np.array([[0.5, -1.25, 3e-3], [1e-12, 2.0, -0.1]]))
    assert lines[0] == "/NODE"
    data = [ln for ln in lines[1:] if not ln.startswith("#")]
    f = dw.split_columns(data[1], [INT, REAL, REAL, REAL])
    assert int(f[0]) == 123456
    assert [float(v) for v in f[1:]] == [1e-12, 2.0, -0.1]
    assert data[0][:10] == "         7"


def test_prop_sph_2026_layout():
    lines = dw.prop_sph(3, "water", mp=1e-3, qa=0.5, qb=0.1, alpha_cs=0.0, skew_id=0, h_1D=1,
                        order=-1, h=0.0112, xi_stab=0.2, hmin=0.5, hmax=2.0, hcst=1.2)
    assert lines[0] == "/PROP/SPH/3" and lines[1] == "water"
    cards = [ln for ln in lines[2:] if not ln.startswith("#")]
    mp, qa, qb, acs, skew, h1d = dw.split_columns(cards[0], [REAL] * 4 + [INT, INT])
    assert (float(mp), float(qa), float(qb), float(acs), int(skew), int(h1d)) == (
        1e-3, 0.5, 0.1, 0.0, 0, 1)
    order, h, xi, blank, hmin, hmax = dw.split_columns(cards[1], [INT, REAL, REAL, INT, REAL,
                                                                  REAL])
    assert (int(order), float(h), float(xi), blank, float(hmin), float(hmax)) == (
        -1, 0.0112, 0.2, "", 0.5, 2.0)
    assert float(dw.split_columns(cards[2], [REAL])[0]) == 1.2


def test_material_and_eos_cards():
    m = dw.mat_hydro(1, "w", 1000.0, nu=1e-3)
    assert [float(v) for v in dw.split_columns(m[2], [REAL, REAL])] == [1000.0, 0.0]
    assert [float(v) for v in dw.split_columns(m[3], [REAL, REAL])] == [1e-3, 0.0]
    e = dw.eos_polynomial(1, "w", C1=1e5, C2=3e5, C3=5e5, C4=0.4, C5=0.4, E0=2.5)
    assert e[0] == "/EOS/POLYNOMIAL/1"
    assert [float(v) for v in dw.split_columns(e[2], [REAL] * 4)] == [0.0, 1e5, 3e5, 5e5]
    assert [float(v) for v in dw.split_columns(e[3], [REAL] * 5)] == [0.4, 0.4, 2.5, 0.0, 0.0]


def test_funct_checks_abscissas():
    lines = dw.funct(4, "ramp", [0.0, 1.0], [0.0, 2.5])
    assert [float(v) for v in dw.split_columns(lines[3], [REAL, REAL])] == [1.0, 2.5]
    with pytest.raises(ValueError):
        dw.funct(4, "bad", [0.0, 0.0], [1.0, 1.0])
    with pytest.raises(ValueError):
        dw.funct(4, "short", [0.0], [1.0])


def test_sph_inout_inlet_layout():
    lines = dw.sph_inout_inlet(1, "in", part_id=2, surf_id=10, dist=0.002, fct_IDVn=4,
                               Fscaler=1000.0, fct_IDr=3, fct_IDE=5, FscaleE=2.5)
    assert lines[:2] == ["/SPH/INOUT/1", "in"]
    ityp, part, surf, dist, n1, n2, n3, fcut = dw.split_columns(
        lines[2], [INT, INT, INT, REAL, INT, INT, INT, REAL])
    assert (int(ityp), int(part), int(surf), float(dist)) == (1, 2, 10, 0.002)
    fr, sr, blank, fe, se = dw.split_columns(lines[3], [INT, REAL, 30, INT, REAL])
    assert (int(fr), float(sr), blank, int(fe), float(se)) == (3, 1000.0, "", 5, 2.5)
    assert int(lines[4]) == 4
    assert len(lines) == 5


def test_sph_inout_outlet_and_nrf_have_trailing_blank_card():
    out = dw.sph_inout_outlet(2, "out", 1, 11, 0.003, fct_IDP=7, FscaleP=1.0, fcut=50.0)
    assert float(dw.split_columns(out[2], [INT, INT, INT, REAL, INT, INT, INT, REAL])[7]) == 50.0
    blank, fp, sp = dw.split_columns(out[3], [30, INT, REAL])
    assert (blank, int(fp), float(sp)) == ("", 7, 1.0)
    assert out[-1] == "" and len(out) == 5
    nrf = dw.sph_inout_nrf(3, "nrf", 1, 12, 0.003, lc=1.0, FscaleP=0.0)
    assert int(dw.split_columns(nrf[2], [INT])[0]) == 3
    blank, fp, sp, lc = dw.split_columns(nrf[3], [30, INT, REAL, REAL])
    assert (int(fp), float(sp), float(lc)) == (0, 0.0, 1.0)
    assert nrf[-1] == "" and len(nrf) == 5
    cs = dw.sph_inout_section(4, "cs", 1, 13)
    assert int(dw.split_columns(cs[2], [INT])[0]) == 4 and len(cs) == 3


def test_surf_seg_and_reserve_and_sphcel():
    s = dw.surf_seg(5, "inlet", [[1, 2, 3, 4], [5, 6, 7]])
    assert [int(v) for v in dw.split_columns(s[2], [INT] * 5)] == [1, 1, 2, 3, 4]
    assert [int(v) for v in dw.split_columns(s[3], [INT] * 5)] == [2, 5, 6, 7, 0]
    assert dw.sph_reserve(1, 5000) == ["/SPH/RESERVE/1", "      5000"]
    c = dw.sphcel_cards(1, [11, 12], flag=1, mass=[0.5, 0.25])
    node, flag, mass = dw.split_columns(c[3], [INT, INT, REAL])
    assert (int(node), int(flag), float(mass)) == (12, 1, 0.25)
    assert dw.sphcel_cards(1, [3])[-1] == "         3         0"


@pytest.mark.parametrize("normal", [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1),
                                    (0, 0, -1), (1, 1, 0)])
def test_frame_axes_give_x_prime_along_the_normal(normal):
    y, z = dw.frame_axes_for_normal(normal)
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    assert np.allclose(np.cross(y, z), n)
    assert abs(np.dot(y, z)) < 1e-14


def test_sphbcs_frame_grav_inivel_layout():
    b = dw.sphbcs("tied", 3, "floor", "X", 7, grnod_id=2, ilev=1)
    assert b[0] == "/SPHBCS/TIED/3"
    d, frame, grn, blank, ilev = dw.split_columns(b[2], [INT] * 5)
    assert (d, int(frame), int(grn), blank, int(ilev)) == ("X", 7, 2, "", 1)
    assert b[2][0] == "X"
    f = dw.frame_fix(7, "f", (0.0, 0.0, 1.5), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    assert [float(v) for v in dw.split_columns(f[2], [REAL] * 3)] == [0.0, 0.0, 1.5]
    g = dw.grav(1, "g", "Z", -9.81, grnod_id=4, funct_idt=2)
    fct, dr, skew, sens, grn, blank, ax, fy = dw.split_columns(g[2], [INT] * 6 + [REAL] * 2)
    assert (int(fct), dr, int(grn), ax, float(fy)) == (2, "Z", 4, "0.0", -9.81)
    v = dw.inivel_tra(1, "v", (1.0, 0.0, -2.0), 9)
    vx, vy, vz, grn, skew = dw.split_columns(v[2], [REAL] * 3 + [INT] * 2)
    assert (float(vx), float(vz), int(grn), int(skew)) == (1.0, -2.0, 9, 0)
    with pytest.raises(ValueError):
        dw.inivel_tra(1, "v", (0, 0, 0), 0)


def test_groups_and_time_histories():
    g = dw.grnod_node(1, "n", range(1, 13))
    assert len(g) == 4 and [int(v) for v in dw.split_columns(g[3], [INT, INT])] == [11, 12]
    gg = dw.grnod_gene(2, "g", [(1, 400), (1001, 1010)])
    assert [int(v) for v in dw.split_columns(gg[3], [INT, INT])] == [1001, 1010]
    t = dw.th_sph_flow(1, "flow", [2, 3])
    assert t[2] == "FLOW" and [int(v) for v in dw.split_columns(t[3], [INT, INT])] == [2, 3]
    c = dw.th_sphcel(2, "p", ["SX", "SY", "SZ", "DENS"], [(17, "probe")])
    assert dw.split_columns(c[2], [INT] * 4) == ["SX", "SY", "SZ", "DENS"]
    cid, blank, name = dw.split_columns(c[3], [INT, INT, 80])
    assert (int(cid), blank, name) == (17, "", "probe")


def test_begin_and_engine_deck():
    b = dw.begin("case", units=("kg", "m", "s"))
    assert b[0] == "/BEGIN" and b[2] == "      2026"
    assert dw.split_columns(b[3], [REAL] * 3) == ["kg", "m", "s"]
    e = dw.engine_deck("ROOT", 1.5, 1e-3, anim_dt=0.1, dt_sphcel=(0.5, 0.0))
    assert e[e.index("/RUN/ROOT/1") + 1] == "1.5"
    assert float(e[e.index("/TFILE/4") + 1]) == 1e-3
    assert e[e.index("/ANIM/DT") + 1].split() == ["0.", "0.1"]
    assert [float(v) for v in e[e.index("/DT/SPHCEL") + 1].split()] == [0.5, 0.0]
    assert e[-1] == "/END"


def test_reserve_point():
    p = dw.reserve_point(np.array([[0.0, 0.0, 0.0], [4.0, 2.0, 1.0]]))
    assert np.allclose(p, [-1.0, -0.5, -0.25])
