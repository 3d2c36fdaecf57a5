"""Every field of every keyword of decks/all_keywords_0000.rad (input = work = kg m s)."""

import numpy as np
import pytest

from radsph.deck.elements import RESERVE_ID0


def idx(m, *ids):
    return [m.node_index[i] for i in ids]


def test_begin_title(allkw):
    m = allkw
    assert m.runname == "allkw" and m.Invers == 2026 and m.title == "Every supported keyword"
    u = m.units
    assert (u.input_mass, u.input_length, u.input_time) == ("kg", "m", "s")
    assert (u.work_mass, u.work_length, u.work_time) == ("kg", "m", "s")
    assert u.fac_m == u.fac_l == u.fac_t == 1.0


def test_nodes_and_reserve(allkw):
    m = allkw
    assert m.n_nodes == 45 + 10
    assert m.node_ids[0] == 1 and m.node_ids[44] == 603
    np.testing.assert_allclose(m.node_xyz[m.node_index[500]], [0.3, -0.1, 0.1])
    np.testing.assert_allclose(m.node_xyz[m.node_index[24]], [0.55, 0.15, 0.15])
    np.testing.assert_allclose(m.reserve_point, [-0.575, -0.175, -0.05])
    res_ids = m.node_ids[45:]
    assert list(res_ids) == list(range(RESERVE_ID0, RESERVE_ID0 + 10))
    np.testing.assert_allclose(m.node_xyz[45:], np.tile(m.reserve_point, (10, 1)))


def test_parts(allkw):
    p = allkw.parts
    assert (p[1].title, p[1].prop_id, p[1].mat_id, p[1].subset_id, p[1].Thick) == \
        ("fluid", 1, 1, 0, 0.0)
    assert (p[2].prop_id, p[2].mat_id) == (2, 2)
    assert (p[3].prop_id, p[3].mat_id, p[3].Thick) == (3, 3, 0.002)
    assert (p[4].prop_id, p[4].mat_id, p[4].subset_id) == (4, 3, 7)


def test_prop_sph_2026(allkw):
    p = allkw.props_sph[1]
    assert (p.mp, p.qa, p.qb, p.alpha_cs, p.skew_ID, p.h_1D) == (1.0, 2.0, 1.0, 0.1, 0, 3)
    assert (p.Order, p.h, p.Xi_Stab) == (1, 0.0, 0.5)
    assert (p.hmin, p.hmax, p.hcst) == (0.2, 2.0, 1.5)  # h_1D = 3 defaults, hcst given
    q = allkw.props_sph[2]
    assert (q.title, q.mp, q.qa, q.qb, q.alpha_cs, q.skew_ID, q.h_1D) == \
        ("sph 2", 2.0, 1.5, 0.5, 0.0, 1, 0)
    assert (q.Order, q.h, q.Xi_Stab, q.hmin, q.hmax, q.hcst) == (-1, 0.11, 0.0, 0, 0, 0)


def test_prop_shell(allkw):
    s = allkw.props_shell[3]
    assert (s.Ishell, s.Ismstr, s.Ish3n, s.Idrill, s.Ipinch, s.P_Thick_Fail) == \
        (24, 2, 1, 0, 1, 0.3)
    assert (s.Hm, s.Hf, s.Hr, s.Dm, s.Dn) == (0.01, 0.02, 0.03, 0.04, 0.05)
    assert (s.N, s.Thick, s.Ashear, s.Ithick, s.Iplas, s.Ipos) == (5, 0.003, 0.8, 1, 2, 3)
    t = allkw.props_shell[4]
    assert (t.N, t.Thick, t.title) == (1, 0.004, "shell prop 2")


def test_materials(allkw):
    w = allkw.materials[1]
    assert (w.keyword, w.law, w.RHO_I, w.RHO_0, w.Nu, w.Pmin) == \
        ("HYDRO", 6, 1000.0, 1000.0, 1e-6, -np.inf)
    e = w.eos
    assert (e.C0, e.C1, e.C2, e.C3, e.C4, e.C5, e.E0, e.Psh, e.C6) == \
        (1e5, 2.2e6, 3.0, 4.0, 0.1, 0.2, 5e4, 1e5, 0.3)
    o = allkw.materials[2]
    assert (o.keyword, o.law, o.RHO_I, o.RHO_0, o.Nu, o.Pmin) == \
        ("HYD_VISC", 6, 1000.0, 999.0, 1e-3, -1e4)
    assert o.eos.C1 == 2e6 and o.eos.C0 == 0.0 and o.bulk_modulus == 2e6
    h = allkw.materials[5]
    assert (h.keyword, h.law, h.RHO_I, h.RHO_0, h.E, h.nu) == \
        ("HYDPLA", 3, 7800.0, 7800.0, 2e11, 0.3)
    assert (h.a, h.b, h.n, h.eps_max, h.sigma_max, h.Pmin) == (3e8, 1e8, 0.5, 0.2, 5e8, -1e20)
    assert h.bulk_modulus == pytest.approx(2e11 / (3 * (1 - 0.6)))
    s = allkw.materials[3]
    assert (s.keyword, s.law, s.RHO_I, s.RHO_0, s.E, s.nu) == \
        ("ELAST", 1, 7800.0, 7900.0, 2.1e11, 0.499)


def test_functions(allkw):
    f = allkw.functions
    np.testing.assert_array_equal(f[1].x, [0, 10])
    np.testing.assert_array_equal(f[1].y, [2, 2])
    np.testing.assert_array_equal(f[3].y, [1.0, 1.1])
    assert f[2].title == "unit"


def test_frames_skews(allkw):
    fr = allkw.frames
    np.testing.assert_allclose(fr[1].axes, np.eye(3))
    np.testing.assert_allclose(fr[2].origin, [0.6, 0, 0])
    np.testing.assert_allclose(fr[2].axes, [[-1, 0, 0], [0, -1, 0], [0, 0, 1]])
    a = fr[3].axes
    np.testing.assert_allclose(a @ a.T, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(a[2], np.array([0.1, 0, 1]) / np.hypot(0.1, 1))
    np.testing.assert_allclose(fr[3].origin, [1, 1, 1])
    sk = allkw.skews
    np.testing.assert_allclose(sk[1].origin, [1, 2, 3])
    np.testing.assert_allclose(sk[1].axes, np.eye(3))  # blank Y' -> (0, 1, 0)
    r = 1 / np.sqrt(2)
    np.testing.assert_allclose(sk[2].axes, [[r, -r, 0], [r, r, 0], [0, 0, 1]])
    assert sk[2].kind == "SKEW" and fr[3].kind == "FRAME"


def test_sphglo(allkw):
    g = allkw.sphglo
    assert (g.Alpha_sort, g.Maxsph, g.Lneigh, g.Nneigh, g.Isol2sph) == (0.3, 0, 100, 200, 0)


def test_sphcel_and_reserve(allkw):
    m = allkw
    s = m.sph
    assert len(s.node) == 24 + 3 + 10
    assert list(s.part_id[:24]) == [1] * 24 and list(s.Flag[:24]) == [0] * 24
    assert list(m.node_ids[s.node[24:27]]) == [601, 602, 603]
    assert list(s.Flag[24:27]) == [1, 2, 1]  # Flag 0 with MASS > 0 becomes 1
    np.testing.assert_allclose(s.MASS[24:27], [1.0, 0.001, 1.2])
    assert not s.reserve[:27].any() and s.reserve[27:].all()
    assert list(s.part_id[27:]) == [1] * 10 and list(s.Flag[27:]) == [0] * 10
    assert m.reserves[1].Np == 10


def test_shells(allkw):
    m = allkw
    q, t = m.shells
    assert (q.part_id, q.keyword, list(q.elem_id)) == (3, "SHELL", [1, 2])
    assert q.nodes.tolist() == [idx(m, 301, 302, 305, 304), idx(m, 302, 303, 306, 305)]
    np.testing.assert_allclose(q.phi, [30.0, 0.0])
    np.testing.assert_allclose(q.Thick, [0.005, 0.0])
    assert (t.part_id, t.keyword, list(t.elem_id)) == (4, "SH3N", [1])
    assert t.nodes.tolist() == [idx(m, 301, 302, 401, 401)]
    assert (t.phi[0], t.Thick[0]) == (10.0, 0.006)


def test_groups(allkw):
    m = allkw
    g = m.groups
    assert g[1].kind == "NODE" and sorted(g[1].nodes) == sorted(idx(m, 1, 3))
    sph_nodes = set(m.sph.node[m.sph.part_id == 1].tolist())
    assert set(g[2].nodes.tolist()) == sph_nodes and len(g[2].nodes) == 34  # with reserve
    assert set(g[3].nodes.tolist()) == set(idx(m, 301, 302, 303, 304, 305, 306, 401))
    assert g[4].nodes.tolist() == idx(m, 500)
    assert set(g[5].nodes.tolist()) == set(idx(m, 1, 2, 3, 4, 5, 6, 101, 102, 103, 104))
    assert g[5].kind == "GENE" and g[2].title == "fluid with reserve"


def test_surfaces(allkw):
    m = allkw
    s = m.surfaces
    assert s[1].kind == "SEG" and s[1].segments.tolist() == [idx(m, 101, 102, 103, 104)]
    assert s[2].segments.tolist() == [idx(m, 111, 112, 113, 113)]  # triangle N4 = N3
    assert s[3].kind == "PART"
    assert s[3].segments.tolist() == [idx(m, 301, 302, 305, 304), idx(m, 302, 303, 306, 305),
                                      idx(m, 301, 401, 302, 302)]  # -4 reverses


def test_inout_inlet(allkw):
    io = allkw.inouts[1]
    assert (io.title, io.Ityp, io.part_id, io.surf_ID, io.Dist, io.surface_mode) == \
        ("inlet", 1, 1, 1, 0.25, 0)
    assert (io.fct_IDr, io.Fscaler, io.fct_IDE, io.FscaleE, io.fct_IDVn) == \
        (3, 1.0, 0, 2e5, 1)
    assert io.segments.tolist() == [idx(allkw, 101, 102, 103, 104)]


def test_inout_outlet_points(allkw):
    io = allkw.inouts[2]
    assert (io.Ityp, io.part_id, io.surf_ID, io.Dist, io.Fcut, io.surface_mode) == \
        (2, 1, 0, 0.25, 50.0, 1)
    np.testing.assert_allclose([io.M, io.M1, io.M2], [[0.6, 0, 0], [0.6, 0, 0.2], [0.6, 0.2, 0]])
    assert (io.fct_IDP, io.FscaleP) == (2, 1.0)  # function given, scale 0 -> 1
    assert (io.node_ID1, io.node_ID2, io.node_ID3) == (0, 0, 0)


def test_inout_section_and_frontier(allkw):
    s = allkw.inouts[3]
    assert (s.Ityp, s.part_id, s.surf_ID, s.Fcut, s.surface_mode, len(s.segments)) == \
        (4, 1, 2, 10.0, 0, 1)
    f = allkw.inouts[4]
    assert (f.Ityp, f.part_id, f.Dist, f.Fcut, f.surface_mode) == (3, 2, 0.15, 0.0, 2)
    assert (f.node_ID1, f.node_ID2, f.node_ID3) == (201, 202, 203)
    assert f.nodes3.tolist() == idx(allkw, 201, 202, 203)
    assert (f.fct_IDP, f.FscaleP, f.lc) == (0, 1e5, 0.5)
    np.testing.assert_allclose(f.M1, [2.3, 0, 0.2])
    assert f.type_name == "SILENT BOUNDARY"


def test_sphbcs(allkw):
    a, b = allkw.sphbcs
    assert (a.sphbcs_id, a.kind, a.Dir, a.frame_ID, a.grnod_ID, a.Ilev) == \
        (1, "SLIDE", "Z", 1, 1, 1)
    np.testing.assert_allclose(a.normal, [0, 0, 1])
    np.testing.assert_allclose(a.origin, [0, 0, 0])
    assert (b.kind, b.Dir, b.frame_ID, b.grnod_ID, b.Ilev) == ("TIED", "X", 2, 0, 0)
    np.testing.assert_allclose(b.normal, [-1, 0, 0])
    np.testing.assert_allclose(b.origin, [0.6, 0, 0])


def test_bcs(allkw):
    (c,) = allkw.bcs
    assert (c.Tx, c.Ty, c.Tz, c.Rx, c.Ry, c.Rz, c.skew_ID, c.grnod_ID) == (1, 1, 1, 1, 1, 1, 1, 4)
    assert c.title == "fix main"


def test_grav(allkw):
    g1, g2 = allkw.gravs
    assert (g1.funct_IDT, g1.DIR, g1.skew_ID, g1.sensor_ID, g1.grnod_ID) == (2, "Y", 0, 0, 2)
    assert (g1.Ascale_x, g1.Fscale_Y) == (1.0, -9.81)
    assert (g2.funct_IDT, g2.DIR, g2.grnod_ID, g2.Ascale_x, g2.Fscale_Y) == (0, "Z", 0, 1.0, 1.0)


def test_inivel(allkw):
    (v,) = allkw.inivels
    assert (v.Vx, v.Vy, v.Vz, v.grnod_ID, v.skew_ID, v.Tstart, v.sens_ID) == \
        (1.5, 0, 0, 2, 2, 0.0, 0)
    r = 1.5 / np.sqrt(2)
    np.testing.assert_allclose(v.V_global, [r, -r, 0])  # along x' of skew 2


def test_impvel(allkw):
    (v,) = allkw.impvels
    assert (v.funct_IDT, v.Dir, v.skew_ID, v.sensor_ID, v.grnod_ID, v.frame_ID, v.Icoor) == \
        (2, "X", 0, 0, 4, 3, 0)
    assert (v.Ascale_x, v.Fscale_Y, v.Tstart, v.Tstop) == (1.0, 2.0, 0.001, np.inf)


def test_rwall(allkw):
    m = allkw
    w1, w2 = m.rwalls
    assert (w1.node_ID, w1.Slide, w1.grnd_ID1, w1.grnd_ID2, w1.Iform) == (0, 2, 2, 1, 0)
    assert (w1.d, w1.fric, w1.Diameter, w1.ffac, w1.ifq) == (0.06, 0.1, 0.0, 0.5, 1)
    np.testing.assert_allclose(w1.normal, [0, 0, 1])
    sec = set(w1.secondary_nodes.tolist())
    z = m.node_xyz[:, 2]
    by_d = set(np.nonzero((z >= 0) & (z <= 0.06))[0].tolist())
    expected = (by_d | set(m.groups[2].nodes.tolist())) - set(idx(m, 1, 3))
    assert sec == expected
    assert m.node_index[RESERVE_ID0] in sec and m.node_index[301] in sec
    assert (w2.node_ID, w2.Slide, w2.Mass) == (500, 0, 2.0)
    np.testing.assert_allclose(w2.V0, [1, 0, 0])
    np.testing.assert_allclose(w2.M, [0.3, -0.1, 0.1])  # the wall node position
    np.testing.assert_allclose(w2.normal, [0, 0, 1])
    assert len(w2.secondary_nodes) == 0


def test_rbody(allkw):
    (r,) = allkw.rbodies
    assert (r.node_ID, r.sens_ID, r.Skew_ID, r.Ispher, r.Mass, r.grnd_ID, r.Ikrem, r.ICoG,
            r.surf_ID) == (500, 0, 0, 0, 5.0, 3, 1, 1, 3)
    assert (r.Jxx, r.Jyy, r.Jzz, r.Jxy, r.Jyz, r.Jxz) == (1, 2, 3, 0.1, 0.2, 0.3)
    assert (r.Ioptoff, r.Ifail) == (0, 0)


def test_inter7(allkw):
    (it,) = allkw.inter7
    assert (it.grnd_IDs, it.surf_IDm, it.Istf, it.Ithe, it.Igap, it.Ibag, it.Idel, it.Icurv,
            it.Iadm) == (2, 3, 0, 0, 0, 0, 0, 0, 0)
    assert (it.Fscalegap, it.Gap_max, it.Fpenmax, it.Itied, it.Ists) == (0, 0, 0, 0, 0)
    assert (it.Stmin, it.Stmax, it.mesh_size, it.dtmin, it.Irem_gap, it.Irem_i2) == \
        (0, 0, 0, 0, 0, 0)
    assert (it.Stfac, it.Fric, it.Gapmin, it.Tstart, it.Tstop) == (1.0, 0.2, 0.01, 0.0, 1e30)
    assert it.IBC == (0, 1, 1)
    assert (it.Inacti, it.VIS_S, it.VIS_F, it.Bumult) == (0, 0.05, 1.0, 0.2)
    assert (it.Ifric, it.Ifiltr, it.Xfreq, it.Iform, it.sens_ID, it.fct_IDF, it.AscaleF,
            it.fric_ID) == (0, 0, 0.0, 1, 0, 0, 0.0, 0)


def test_th(allkw):
    flow, node, cel = allkw.th_groups
    assert (flow.keyword, flow.thgroup_id, flow.title, flow.variables, flow.objects) == \
        ("SPH_FLOW", 1, "flows", ["FLOW"], [2, 3])
    assert (node.keyword, node.variables, node.objects, node.skews, node.names) == \
        ("NODE", ["DEF", "V"], [1, 500], [1, 0], ["probe one", "main"])
    assert (cel.keyword, cel.variables, cel.objects, cel.names) == \
        ("SPHCEL", ["DENS", "OFF"], [1, 2], ["p1", "p2"])
    assert flow.prefix == "TH"


def test_engine(allkw):
    e = allkw.engine
    assert (e.runname, e.run_number, e.Tstop, e.tfile_type, e.dt_TH) == ("allkw", 1, 0.5, 4, 1e-3)
    assert (e.anim_Tstart, e.anim_Tfreq, e.anim_Tstop) == (0.0, 0.01, 0.4)
    assert (e.anim_elem, e.anim_vect) == (["DENS"], ["VEL"])
    assert (e.DTFAC, e.DTMIN) == (0.8, 1e-9)
    assert (e.sph_DTFAC, e.sph_DTMIN, e.sph_dt_action) == (0.5, 1e-8, "DEL")
    assert (e.noda_DTFAC, e.noda_DTMIN, e.noda_addmass, e.noda_action) == (0.7, 1e-7, 5.0, "CST")
    assert (e.print_n, e.print_line, e.vers, e.rfile_n) == (-10, 50, 2026, 500)


def test_warnings(allkw):
    assert any("/SPH/INOUT/4" in w and "'Dist'" in w for w in allkw.warnings)
    assert allkw.unsupported == []
