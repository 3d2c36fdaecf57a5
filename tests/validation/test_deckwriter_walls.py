"""Card writers of the meshed walls (walls spec 3.1, 4.2, 4.6, 5.1): exact columns, and the
deck reader reads every field back."""

import numpy as np
import pytest

from radsph.deck import read_deck
from radsph.validation import deckwriter as dw

INT, REAL = 10, 20


def data(lines):
    return [ln for ln in lines if not ln.startswith("#")]


def test_shell_columns():
    lines = data(dw.shell_cards(3, [[1, 2, 5, 4], [2, 3, 6, 5]], first_id=11,
                                phi=[30.0, 0.0], thick=[0.005, 0.0]))
    assert lines[0] == "/SHELL/3"
    f = dw.split_columns(lines[1], [INT] * 6 + [REAL, REAL])
    assert f[:5] == ["11", "1", "2", "5", "4"] and f[5] == ""
    assert float(f[6]) == 30.0 and float(f[7]) == 0.005
    assert float(lines[1][60:80]) == 30.0 and float(lines[1][80:100]) == 0.005
    assert lines[1][50:60] == " " * 10


def test_sh3n_columns_thickness_beyond_column_100():
    lines = data(dw.sh3n_cards(4, [[1, 2, 7]], phi=[10.0], thick=[0.006]))
    assert lines[0] == "/SH3N/4"
    f = dw.split_columns(lines[1], [INT] * 4 + [30, REAL, REAL])
    assert f[:4] == ["1", "1", "2", "7"] and f[4] == ""
    assert float(f[5]) == 10.0 and float(f[6]) == 0.006
    assert lines[1][90:110].strip() == "0.006"
    with pytest.raises(ValueError):
        dw.sh3n_cards(4, [[1, 2, 3, 4]])


def test_prop_shell_columns():
    lines = dw.prop_shell(3, "shell prop", 0.003, Ishell=24, Ismstr=2, Ish3n=1, Idrill=0,
                          Ipinch=1, P_Thick_Fail=0.3, Hm=0.01, Hf=0.02, Hr=0.03, Dm=0.04,
                          Dn=0.05, N=5, Ashear=0.8, Ithick=1, Iplas=2, Ipos=3)
    assert lines[:2] == ["/PROP/SHELL/3", "shell prop"]
    c2, c3, c4 = lines[2:]
    assert dw.split_columns(c2, [INT] * 6 + [REAL]) == ["24", "2", "1", "0", "1", "", "0.3"]
    assert [float(v) for v in dw.split_columns(c3, [REAL] * 5)] == [0.01, 0.02, 0.03, 0.04,
                                                                      0.05]
    f = dw.split_columns(c4, [INT, INT, REAL, REAL, INT, INT, INT, INT])
    assert f == ["5", "", "0.003", "0.8", "", "1", "2", "3"]


def test_mat_elast_columns():
    lines = dw.mat_elast(3, "steel", 7800.0, 2.1e11, 0.3, rho_0=7900.0)
    assert lines[:2] == ["/MAT/ELAST/3", "steel"]
    assert [float(v) for v in dw.split_columns(lines[2], [REAL, REAL])] == [7800.0, 7900.0]
    assert [float(v) for v in dw.split_columns(lines[3], [REAL, REAL])] == [2.1e11, 0.3]
    assert len(dw.mat_elast(3, "s", 1.0, 2.0)[2]) == REAL  # RHO_0 blank


def test_bcs_columns():
    lines = dw.bcs(1, "fix", 5)
    assert lines == ["/BCS/1", "fix", "   111 111         0         5"]
    c = dw.bcs(2, "z free", 7, trans=(1, 1, 0), rot=(0, 1, 0), skew_id=3)[2]
    assert c[3:6] == "110" and c[6] == " " and c[7:10] == "010"
    assert dw.split_columns(c, [10, INT, INT])[1:] == ["3", "7"]
    with pytest.raises(ValueError):
        dw.bcs(3, "bad", 1, trans=(2, 0, 0))


def test_impvel_columns():
    lines = dw.impvel(1, "move", 2, "X", 4, fscale_y=2.0, ascale_x=1.5, tstart=0.001,
                      tstop=0.5, skew_id=0, sensor_id=0, frame_id=3, icoor=0)
    assert lines[:2] == ["/IMPVEL/1", "move"]
    f = dw.split_columns(lines[2], [INT] * 7)
    assert f == ["2", "X", "0", "0", "4", "3", "0"]
    assert lines[2][10:20] == "X         "
    assert [float(v) for v in dw.split_columns(lines[3], [REAL] * 4)] == [1.5, 2.0, 0.001, 0.5]


def test_rbody_columns():
    lines = dw.rbody(1, "wall body", 500, 3, mass=5.0, ikrem=1, icog=1, surf_id=3,
                     J=(1.0, 2.0, 3.0), J_off=(0.1, 0.2, 0.3), ioptoff=1)
    assert lines[:2] == ["/RBODY/1", "wall body"]
    f = dw.split_columns(lines[2], [INT] * 4 + [REAL] + [INT] * 4)
    assert f[:4] + f[5:] == ["500", "0", "0", "0", "3", "1", "1", "3"] and float(f[4]) == 5.0
    assert [float(v) for v in dw.split_columns(lines[3], [REAL] * 3)] == [1.0, 2.0, 3.0]
    assert [float(v) for v in dw.split_columns(lines[4], [REAL] * 3)] == [0.1, 0.2, 0.3]
    assert dw.split_columns(lines[5], [INT, INT]) == ["1", "0"]


def test_inter_type7_columns():
    lines = dw.inter_type7(1, "fluid-wall", 2, 3, Istf=1, Igap=1, Idel=0, Icurv=1,
                           Fscalegap=0.5, Gap_max=0.02, Itied=0, Stmin=1.0, Stmax=2.0,
                           dtmin=1e-9, curv_nodes=(7, 8), Stfac=1e4, Fric=0.2, Gapmin=0.01,
                           Tstart=0.1, Tstop=0.9, IBC=(0, 1, 1), Inacti=0, VIS_S=0.1,
                           VIS_F=0.5, Bumult=0.3, Ifiltr=1, Xfreq=0.5, Iform=2, AscaleF=1.0)
    assert lines[:2] == ["/INTER/TYPE7/1", "fluid-wall"]
    c2, c3, c4, c4b, c5, c6, c7 = lines[2:]
    assert dw.split_columns(c2, [INT] * 10) == ["2", "3", "1", "0", "1", "", "0", "0", "1",
                                                "0"]
    f = dw.split_columns(c3, [REAL] * 4 + [INT] * 2)
    assert [float(v) for v in f[:3]] == [0.5, 0.02, 0.0] and f[3] == "" and f[4:] == ["0", "0"]
    f = dw.split_columns(c4, [REAL] * 4 + [INT] * 2)
    assert [float(v) for v in f[:4]] == [1.0, 2.0, 0.0, 1e-9]
    assert dw.split_columns(c4b, [INT, INT]) == ["7", "8"]
    assert [float(v) for v in dw.split_columns(c5, [REAL] * 5)] == [1e4, 0.2, 0.01, 0.1, 0.9]
    assert c6[:7] == " " * 7 and c6[7:10] == "011" and c6[10:30] == " " * 20
    f = dw.split_columns(c6, [30, INT, REAL, REAL, REAL])
    assert f[1] == "0" and [float(v) for v in f[2:]] == [0.1, 0.5, 0.3]
    f = dw.split_columns(c7, [INT, INT, REAL, INT, INT, INT, REAL, INT])
    assert f[:2] == ["0", "1"] and float(f[2]) == 0.5 and f[3:6] == ["2", "0", "0"]
    assert float(f[6]) == 1.0 and f[7] == "0"
    assert len(dw.inter_type7(1, "t", 2, 3)) == 8  # no curvature card


def test_surf_part_and_grnod_part_lists():
    lines = dw.surf_part(4, "walls", [3, -4] + list(range(10, 20)))
    assert lines[:2] == ["/SURF/PART/4", "walls"]
    assert dw.split_columns(lines[2], [INT] * 10)[:3] == ["3", "-4", "10"]
    assert dw.split_columns(lines[3], [INT] * 2) == ["18", "19"]
    assert dw.grnod_part(2, "fluid", [1])[2] == "         1"


# ---------------------------------------------------------------- read back by the reader


def _deck(tmp_path):
    """A small deck with every wall card: fluid part 1, shell parts 3 (quads) and 4 (trias)."""
    d = dw.Deck("ROOT", "walls round trip")
    xs = np.array([0.0, 0.1, 0.2])
    wall = np.array([[x, y, 0.0] for y in xs for x in xs])  # nodes 1..9
    fluid = np.array([[0.05, 0.05, 0.02], [0.15, 0.05, 0.02]])  # nodes 11, 12
    d.add(dw.node_cards(list(range(1, 10)) + [11, 12, 500],
                        np.vstack([wall, fluid, [[0.1, 0.1, -0.1]]])))
    d.add(dw.part(1, "water", 1, 1))
    d.add(dw.prop_sph(1, "water", 1e-3))
    d.add(dw.mat_hydro(1, "water", 1000.0))
    d.add(dw.eos_polynomial(1, "water", C1=2.2e5))
    d.add(dw.sphcel_cards(1, [11, 12]))
    d.add(dw.sph_reserve(1, 3))
    d.add(dw.part(3, "plate", 3, 3))
    d.add(dw.part(4, "plate trias", 4, 3))
    d.add(dw.prop_shell(3, "shell prop", 0.003, Ishell=24, Ismstr=2, Ish3n=1, Ipinch=1,
                        P_Thick_Fail=0.3, Hm=0.01, Hf=0.02, Hr=0.03, Dm=0.04, Dn=0.05, N=5,
                        Ashear=0.8, Ithick=1, Iplas=2, Ipos=3))
    d.add(dw.prop_shell(4, "shell prop 2", 0.004))
    d.add(dw.mat_elast(3, "steel", 7800.0, 2.1e11, 0.3, rho_0=7900.0))
    d.add(dw.shell_cards(3, [[1, 2, 5, 4], [2, 3, 6, 5]], phi=[30.0, 0.0], thick=[0.005, 0.0]))
    d.add(dw.sh3n_cards(4, [[4, 5, 8], [4, 8, 7]], first_id=21, phi=[10.0, 0.0],
                        thick=[0.006, 0.0]))
    d.add(dw.grnod_part(1, "fluid with reserve", [1]))
    d.add(dw.grnod_part(2, "wall", [3, 4]))
    d.add(dw.grnod_node(3, "main", [500]))
    d.add(dw.surf_part(1, "wall", [3, -4]))
    d.add(dw.funct(1, "velocity", [0.0, 1.0], [0.0, 2.0]))
    d.add(dw.bcs(1, "fix main", 3, trans=(1, 1, 0), rot=(1, 0, 1)))
    d.add(dw.impvel(1, "move main", 1, "Z", 3, fscale_y=2.0, ascale_x=1.5, tstart=0.001,
                    tstop=0.5))
    d.add(dw.rbody(1, "wall body", 500, 2, mass=5.0, ikrem=1, icog=1, surf_id=1,
                   J=(1.0, 2.0, 3.0), J_off=(0.1, 0.2, 0.3), ioptoff=1))
    d.add(dw.inter_type7(1, "fluid-wall", 1, 1, Istf=1, Igap=1, Icurv=1, Fscalegap=0.5,
                         Gap_max=0.02, Stmin=1.0, Stmax=2.0, mesh_size=0.3, dtmin=1e-9,
                         Irem_gap=1, curv_nodes=(1, 2), Stfac=1e4, Fric=0.2, Gapmin=0.01,
                         Tstart=0.1, Tstop=0.9, IBC=(0, 1, 1), VIS_S=0.1, VIS_F=0.5,
                         Bumult=0.3, Ifiltr=1, Xfreq=0.5, Iform=2, AscaleF=1.5))
    d.write(tmp_path / "ROOT_0000.rad")
    (tmp_path / "ROOT_0001.rad").write_text("\n".join(dw.engine_deck("ROOT", 1e-3, 1e-4))
                                            + "\n")
    return read_deck(tmp_path / "ROOT_0000.rad")


def test_reader_reads_every_wall_field_back(tmp_path):
    m = _deck(tmp_path)
    idx = m.node_index
    quads = next(s for s in m.shells if s.keyword == "SHELL")
    trias = next(s for s in m.shells if s.keyword == "SH3N")
    assert quads.part_id == 3 and list(quads.elem_id) == [1, 2]
    assert quads.nodes.tolist() == [[idx[1], idx[2], idx[5], idx[4]],
                                    [idx[2], idx[3], idx[6], idx[5]]]
    assert list(quads.phi) == [30.0, 0.0] and list(quads.Thick) == [0.005, 0.0]
    assert trias.part_id == 4 and list(trias.elem_id) == [21, 22]
    assert trias.nodes.tolist() == [[idx[4], idx[5], idx[8], idx[8]],
                                    [idx[4], idx[8], idx[7], idx[7]]]
    assert list(trias.phi) == [10.0, 0.0] and list(trias.Thick) == [0.006, 0.0]

    p = m.props_shell[3]
    assert (p.Ishell, p.Ismstr, p.Ish3n, p.Idrill, p.Ipinch) == (24, 2, 1, 0, 1)
    assert p.P_Thick_Fail == 0.3
    assert (p.Hm, p.Hf, p.Hr, p.Dm, p.Dn) == (0.01, 0.02, 0.03, 0.04, 0.05)
    assert (p.N, p.Thick, p.Ashear, p.Ithick, p.Iplas, p.Ipos) == (5, 0.003, 0.8, 1, 2, 3)
    assert m.props_shell[4].Thick == 0.004

    mat = m.materials[3]
    assert mat.law == 1 and mat.keyword == "ELAST"
    assert (mat.RHO_I, mat.RHO_0, mat.E, mat.nu) == (7800.0, 7900.0, 2.1e11, 0.3)

    assert np.array_equal(m.groups[2].nodes, np.sort([idx[i] for i in range(1, 9)]))
    assert np.array_equal(m.groups[3].nodes, [idx[500]])
    fluid = m.groups[1].nodes
    assert idx[11] in fluid and idx[12] in fluid and fluid.size == 5  # 2 + 3 reserve
    surf = m.surfaces[1]
    assert surf.kind == "PART" and surf.segments.shape == (4, 4)
    assert surf.segments[0].tolist() == quads.nodes[0].tolist()
    assert surf.segments[2].tolist() == [idx[4], idx[8], idx[5], idx[5]]  # -4: reversed

    (b,) = m.bcs
    assert (b.Tx, b.Ty, b.Tz, b.Rx, b.Ry, b.Rz, b.skew_ID, b.grnod_ID) == (1, 1, 0, 1, 0, 1,
                                                                            0, 3)
    (iv,) = m.impvels
    assert (iv.funct_IDT, iv.Dir, iv.skew_ID, iv.sensor_ID, iv.grnod_ID, iv.frame_ID,
            iv.Icoor) == (1, "Z", 0, 0, 3, 0, 0)
    assert (iv.Ascale_x, iv.Fscale_Y, iv.Tstart, iv.Tstop) == (1.5, 2.0, 0.001, 0.5)

    (rb,) = m.rbodies
    assert (rb.node_ID, rb.sens_ID, rb.Skew_ID, rb.Ispher, rb.Mass, rb.grnd_ID, rb.Ikrem,
            rb.ICoG, rb.surf_ID) == (500, 0, 0, 0, 5.0, 2, 1, 1, 1)
    assert (rb.Jxx, rb.Jyy, rb.Jzz, rb.Jxy, rb.Jyz, rb.Jxz) == (1.0, 2.0, 3.0, 0.1, 0.2, 0.3)
    assert (rb.Ioptoff, rb.Ifail) == (1, 0)

    (it,) = m.inter7
    assert (it.grnd_IDs, it.surf_IDm, it.Istf, it.Ithe, it.Igap, it.Ibag, it.Idel, it.Icurv,
            it.Iadm) == (1, 1, 1, 0, 1, 0, 0, 1, 0)
    assert (it.Fscalegap, it.Gap_max, it.Fpenmax, it.Itied, it.Ists) == (0.5, 0.02, 0.0, 0, 0)
    assert (it.Stmin, it.Stmax, it.mesh_size, it.dtmin, it.Irem_gap, it.Irem_i2) == (
        1.0, 2.0, 0.3, 1e-9, 1, 0)
    assert (it.Stfac, it.Fric, it.Gapmin, it.Tstart, it.Tstop) == (1e4, 0.2, 0.01, 0.1, 0.9)
    assert tuple(it.IBC) == (0, 1, 1) and it.Inacti == 0
    assert (it.VIS_S, it.VIS_F, it.Bumult) == (0.1, 0.5, 0.3)
    assert (it.Ifric, it.Ifiltr, it.Xfreq, it.Iform, it.sens_ID, it.fct_IDF, it.AscaleF,
            it.fric_ID) == (0, 1, 0.5, 2, 0, 0, 1.5, 0)


def test_reader_applies_the_starter_defaults_to_blank_type7_fields(tmp_path):
    _deck(tmp_path)
    lines = dw.inter_type7(2, "defaults", 1, 1)
    deck = (tmp_path / "ROOT_0000.rad").read_text().replace("/END", "\n".join(lines) + "\n/END")
    (tmp_path / "ROOT_0000.rad").write_text(deck)
    m = read_deck(tmp_path / "ROOT_0000.rad")
    it = next(i for i in m.inter7 if i.inter_id == 2)
    assert (it.Istf, it.Igap, it.Gapmin, it.Fric, it.Tstart) == (0, 0, 0.0, 0.0, 0.0)
    assert (it.Stfac, it.Tstop, it.VIS_S, it.VIS_F, it.Bumult) == (1.0, 1e30, 0.05, 0.0, 0.2)
    assert tuple(it.IBC) == (0, 0, 0)
