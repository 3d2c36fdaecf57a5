"""Unit conversion: every real field by its dimension; one model in two unit systems."""

import numpy as np
import pytest

from radsph.deck import read_deck
from radsph.deck.units import unit_factor

from .deckgen import channel, channel_engine
from .make_all_keywords import ENGINE, starter


def write(tmp_path, name, starter_text, engine_text):
    p = tmp_path / f"{name}_0000.rad"
    p.write_text(starter_text)
    (tmp_path / f"{name}_0001.rad").write_text(engine_text)
    return p


@pytest.mark.parametrize("code,base,value", [
    ("kg", "g", 1.0), ("g", "g", 1e-3), ("Mg", "g", 1e3), ("mm", "m", 1e-3), ("m", "m", 1.0),
    ("ms", "s", 1e-3), ("s", "s", 1.0), ("mus", "s", 1e-6), ("cm", "m", 1e-2),
    ("0.0254", "m", 0.0254), ("", "m", 0.0), ("kx", "m", None), ("mq", "g", None)])
def test_unit_codes(code, base, value):
    got = unit_factor(code, base)
    assert got == value if value is None else got == pytest.approx(value)


# (description, getter, (M, L, T) exponents)
FIELDS = [
    ("node X", lambda m: m.node_xyz[:45], (0, 1, 0)),
    ("reserve point", lambda m: m.reserve_point, (0, 1, 0)),
    ("Part Thick", lambda m: m.parts[3].Thick, (0, 1, 0)),
    ("mp", lambda m: m.props_sph[2].mp, (1, 0, 0)),
    ("prop h", lambda m: m.props_sph[2].h, (0, 1, 0)),
    ("shell Thick", lambda m: m.props_shell[3].Thick, (0, 1, 0)),
    ("RHO_I", lambda m: m.materials[1].RHO_I, (1, -3, 0)),
    ("RHO_0", lambda m: m.materials[2].RHO_0, (1, -3, 0)),
    ("Nu", lambda m: m.materials[2].Nu, (0, 2, -1)),
    ("Pmin", lambda m: m.materials[2].Pmin, (1, -1, -2)),
    ("E", lambda m: m.materials[3].E, (1, -1, -2)),
    ("HYDPLA a b sigma_max", lambda m: [m.materials[5].a, m.materials[5].b,
                                        m.materials[5].sigma_max], (1, -1, -2)),
    ("EOS C0..C6 E0 Psh", lambda m: [getattr(m.materials[1].eos, k) for k in
                                     ("C0", "C1", "C2", "C3", "C4", "C5", "C6", "E0", "Psh")],
     (1, -1, -2)),
    ("functions", lambda m: [m.functions[1].x, m.functions[1].y], (0, 0, 0)),
    ("frame origin", lambda m: m.frames[3].origin, (0, 1, 0)),
    ("frame axes", lambda m: m.frames[3].axes, (0, 0, 0)),
    ("SPHCEL mass", lambda m: [m.sph.MASS[24], m.sph.MASS[26]], (1, 0, 0)),
    ("SPHCEL volume", lambda m: m.sph.MASS[25], (0, 3, 0)),
    ("shell element Thick", lambda m: m.shells[0].Thick, (0, 1, 0)),
    ("inlet Dist", lambda m: m.inouts[1].Dist, (0, 1, 0)),
    ("inlet Fscaler (1 input unit)", lambda m: m.inouts[1].Fscaler, (1, -3, 0)),
    ("inlet FscaleE", lambda m: m.inouts[1].FscaleE, (1, -1, -2)),
    ("outlet points", lambda m: [m.inouts[2].M, m.inouts[2].M1, m.inouts[2].M2], (0, 1, 0)),
    ("outlet FscaleP (1 input unit)", lambda m: m.inouts[2].FscaleP, (1, -1, -2)),
    ("Fcut (not converted)", lambda m: m.inouts[2].Fcut, (0, 0, 0)),
    ("NRF FscaleP", lambda m: m.inouts[4].FscaleP, (1, -1, -2)),
    ("NRF lc", lambda m: m.inouts[4].lc, (0, 1, 0)),
    ("SPHBCS origin", lambda m: m.sphbcs[1].origin, (0, 1, 0)),
    ("GRAV Fscale_Y", lambda m: [g.Fscale_Y for g in m.gravs], (0, 1, -2)),
    ("GRAV Ascale_x", lambda m: [g.Ascale_x for g in m.gravs], (0, 0, 1)),
    ("INIVEL V", lambda m: [m.inivels[0].Vx, *m.inivels[0].V_global], (0, 1, -1)),
    ("IMPVEL Fscale_Y", lambda m: m.impvels[0].Fscale_Y, (0, 1, -1)),
    ("IMPVEL Ascale_x Tstart", lambda m: [m.impvels[0].Ascale_x, m.impvels[0].Tstart], (0, 0, 1)),
    ("RWALL d", lambda m: m.rwalls[0].d, (0, 1, 0)),
    ("RWALL M M1", lambda m: [m.rwalls[0].M, m.rwalls[0].M1, m.rwalls[1].M1], (0, 1, 0)),
    ("RWALL Mass", lambda m: m.rwalls[1].Mass, (1, 0, 0)),
    ("RWALL V0", lambda m: m.rwalls[1].V0, (0, 1, -1)),
    ("RBODY Mass", lambda m: m.rbodies[0].Mass, (1, 0, 0)),
    ("RBODY J", lambda m: [m.rbodies[0].Jxx, m.rbodies[0].Jxz], (1, 2, 0)),
    ("TYPE7 Gapmin", lambda m: m.inter7[0].Gapmin, (0, 1, 0)),
    ("TYPE7 Fric Stfac VIS_S", lambda m: [m.inter7[0].Fric, m.inter7[0].Stfac,
                                           m.inter7[0].VIS_S], (0, 0, 0)),
    ("engine (work units, not converted)", lambda m: [m.engine.Tstop, m.engine.DTMIN], (0, 0, 0)),
]


@pytest.fixture(scope="module")
def two_systems(tmp_path_factory):
    d = tmp_path_factory.mktemp("units")
    ref = read_deck(write(d, "a", starter(), ENGINE))
    other = read_deck(write(d, "b", starter(("g", "cm", "ms"), ("kg", "m", "s")), ENGINE))
    return ref, other


@pytest.mark.parametrize("name,getter,dim", FIELDS, ids=[f[0] for f in FIELDS])
def test_every_real_field_converted_by_its_dimension(two_systems, name, getter, dim):
    ref, other = two_systems
    fac = 1e-3 ** dim[0] * 1e-2 ** dim[1] * 1e-3 ** dim[2]
    a = np.asarray(getter(ref), float) * fac
    b = np.asarray(getter(other), float)
    np.testing.assert_allclose(b, a, rtol=1e-12, err_msg=name)


def test_factors_of_begin(two_systems):
    u = two_systems[1].units
    assert (u.fac_m, u.fac_l, u.fac_t) == pytest.approx((1e-3, 1e-2, 1e-3))
    assert (u.input_mass, u.input_length, u.input_time) == ("g", "cm", "ms")


def _compare(a, b):
    np.testing.assert_allclose(a.node_xyz, b.node_xyz, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(a.reserve_point, b.reserve_point, rtol=1e-12, atol=1e-15)
    ma, mb = a.materials[1], b.materials[1]
    for k in ("RHO_I", "RHO_0", "Nu"):
        assert getattr(ma, k) == pytest.approx(getattr(mb, k), rel=1e-12)
    assert ma.eos.C1 == pytest.approx(mb.eos.C1, rel=1e-12)
    assert a.props_sph[1].mp == pytest.approx(b.props_sph[1].mp, rel=1e-12)
    for k in a.inouts:
        ia, ib = a.inouts[k], b.inouts[k]
        for f in ("Dist", "Fscaler", "FscaleE", "FscaleP", "lc"):
            assert getattr(ia, f) == pytest.approx(getattr(ib, f), rel=1e-12, abs=1e-300)
        np.testing.assert_allclose([ia.M, ia.M1, ia.M2], [ib.M, ib.M1, ib.M2], rtol=1e-12,
                                   atol=1e-15)
    for sa, sb in zip(a.sphbcs, b.sphbcs, strict=True):
        np.testing.assert_allclose(sa.origin, sb.origin, rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(sa.normal, sb.normal)
    np.testing.assert_array_equal(a.sph.node, b.sph.node)
    np.testing.assert_allclose(a.sph.MASS, b.sph.MASS)


@pytest.mark.parametrize("work", [("kg", "m", "s"), ("kg", "mm", "ms")])
def test_same_channel_in_kg_m_s_and_kg_mm_ms(tmp_path, work):
    """The channel written in kg-m-s and in kg-mm-ms gives the same model in work units."""
    si = read_deck(write(tmp_path, "si", channel(work=work), channel_engine()))
    mm = read_deck(write(tmp_path, "mm", channel(1000.0, 1000.0, ("kg", "mm", "ms"), work),
                         channel_engine()))
    _compare(si, mm)
    if work[1] == "mm":
        assert si.materials[1].RHO_I == pytest.approx(1e-6)
        assert si.inouts[1].Dist == pytest.approx(25.0)
