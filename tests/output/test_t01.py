"""ROOTT01 read back by an independent reader written from the spec (walls spec sec. 6.2)."""

import csv
import struct

import fakesim
import numpy as np
import pytest


class Records:
    """Fortran sequential records, big-endian: int32 n, n bytes, int32 n."""

    def __init__(self, raw: bytes):
        self.raw = raw
        self.pos = 0

    def at_end(self) -> bool:
        return self.pos >= len(self.raw)

    def next(self) -> bytes:
        (n,) = struct.unpack_from(">i", self.raw, self.pos)
        payload = self.raw[self.pos + 4:self.pos + 4 + n]
        (n2,) = struct.unpack_from(">i", self.raw, self.pos + 4 + n)
        assert n == n2 == len(payload), "record markers differ"
        self.pos += 8 + n
        return payload


def ints(b: bytes) -> list[int]:
    return list(struct.unpack(f">{len(b) // 4}i", b))


def floats(b: bytes) -> np.ndarray:
    return np.array(struct.unpack(f">{len(b) // 4}f", b), dtype=np.float32)


def read_t01(path):
    rec = Records(open(path, "rb").read())
    r1 = rec.next()
    icode = struct.unpack(">i", r1[:4])[0]
    title = r1[4:84].decode().rstrip()
    assert len(r1) == 84
    ltitl = 40 if icode == 3040 else (80 if icode < 3050 else 100)
    assert len(rec.next()) == 80
    if icode >= 3050:
        rec.next()
    npart, nummat, numgeo, nsubs, nthgrp, nglob = ints(rec.next())
    assert ints(rec.next()) == list(range(1, nglob + 1))
    parts = []
    for _ in range(npart):
        b = rec.next()
        pid = ints(b[:4])[0]
        ptitle = b[4:4 + ltitl].decode().rstrip()
        sub, mat, prop, nvar = ints(b[4 + ltitl:])
        assert nvar == 0
        parts.append((pid, ptitle, mat, prop))
    mats = [(ints(b[:4])[0], b[4:].decode().rstrip()) for b in (rec.next() for _ in
                                                               range(nummat))]
    props = [(ints(b[:4])[0], b[4:].decode().rstrip()) for b in (rec.next() for _ in
                                                                range(numgeo))]
    for _ in range(nsubs):
        b = rec.next()
        sid, parent, nchild, nsp, nvar = ints(b[:20])
        assert b[20:].decode().rstrip() == "GLOBAL MODEL"
        if nchild:
            rec.next()
        if nsp:
            assert ints(rec.next()) == list(range(1, nsp + 1))
        if nvar:
            rec.next()
    groups = []
    for _ in range(nthgrp):
        b = rec.next()
        gid, gtype, zero, nobj, nvar = ints(b[:20])
        gtitle = b[20:].decode().rstrip()
        objs = []
        for _ in range(nobj):
            o = rec.next()
            objs.append((ints(o[:4])[0], o[4:].decode().rstrip()))
        codes = ints(rec.next()) if nvar else []
        groups.append(dict(id=gid, type=gtype, title=gtitle, objects=objs, codes=codes))
    data = []
    while not rec.at_end():
        t = floats(rec.next())
        assert t.size == 1
        g = floats(rec.next())
        assert g.size == nglob
        row = [t, g]
        for grp in groups:
            v = floats(rec.next())
            assert v.size == len(grp["objects"]) * len(grp["codes"])
            row.append(v)
        data.append(np.concatenate(row))
    return dict(icode=icode, title=title, parts=parts, mats=mats, props=props,
                nglob=nglob, groups=groups, data=np.array(data))


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("t01")
    sim, out = fakesim.run(fakesim.make_model(), d, n_cycles=30, quiet=True)
    return d, sim, out


def test_header(run_dir):
    d, _, _ = run_dir
    t = read_t01(d / "CASET01")
    assert t["icode"] == 3040
    assert t["title"] == "output test"
    assert t["nglob"] == 22
    assert [p[0] for p in t["parts"]] == [1, 2]
    assert [m[0] for m in t["mats"]] == [1, 2]
    assert t["parts"][0][2:] == (1, 1)
    assert [(g["type"], g["id"]) for g in t["groups"]] == [(0, 5), (51, 3), (115, 1)]
    node, cel, flow = t["groups"]
    # objects sorted by internal number, duplicates removed
    assert [o[0] for o in node["objects"]] == [2, 1003]
    assert [o[1] for o in node["objects"]] == ["corner", "p1003"]
    assert node["codes"] == list(range(1, 10)) + [16, 17, 18]
    assert [o[0] for o in cel["objects"]] == [1002, 1007]
    assert cel["codes"] == list(range(1, 14)) + [41]
    assert [o[0] for o in flow["objects"]] == [1, 2]
    assert flow["codes"] == [1]


def test_t01_equals_csv(run_dir):
    d, sim, _ = run_dir
    t = read_t01(d / "CASET01")
    header, csvdata = read_csv(d / "CASET01.csv")
    assert header[:3] == ["time", "INTERNAL ENERGY", "KINETIC ENERGY"]
    assert header[-2:] == ["SPH_FLOW/1/1/FLOW", "SPH_FLOW/1/2/FLOW"]
    assert len(header) == 1 + 22 + 2 * 12 + 2 * 14 + 2
    assert t["data"].shape == csvdata.shape
    np.testing.assert_array_equal(t["data"], csvdata.astype(np.float32))
    # t = 0, every dt_TH = 0.1 with dt = 0.04 (t >= k dt_TH), plus the final time
    times = csvdata[:, 0]
    assert times[0] == 0.0 and times[-1] == pytest.approx(sim.time)
    assert np.all(np.diff(times) > 0)
    assert len(times) == 13  # 0, 0.12, 0.2, 0.32, 0.4, ... 1.12, 1.2


def test_values_against_state(run_dir):
    d, sim, _ = run_dir
    header, data = read_csv(d / "CASET01.csv")
    last = dict(zip(header, data[-1], strict=True))
    st = sim.state
    r = int(np.nonzero(st.node_id == 1007)[0][0])
    assert last["SPHCEL/3/1007/DENS"] == st.rho[r]
    assert last["SPHCEL/3/1007/SXY"] == st.sig[r, 3]
    assert last["SPHCEL/3/1007/OFF"] == st.active[r]
    assert last["SPHCEL/3/1007/VOL"] == st.vol0[r]
    assert last["SPHCEL/3/1007/WFVIS"] == st.wfvis[r]
    assert last["SPHCEL/3/1007/DIAMETER"] == st.h[r]
    r3 = int(np.nonzero(st.node_id == 1003)[0][0])
    k = sim.model.node_index[1003]
    assert last["NODE/5/1003/VY"] == st.v[r3, 1]
    assert last["NODE/5/1003/X"] == st.x[r3, 0]
    assert last["NODE/5/1003/DX"] == pytest.approx(st.x[r3, 0] - sim.nodes.x0[k, 0])
    assert last["NODE/5/2/VZ"] == sim.nodes.v[1, 2]
    assert last["SPH_FLOW/1/2/FLOW"] == sim.inout.conditions[1].flow
    assert last["MASS"] == sim.energy.total_mass
    assert last["INLET MASS"] == sim.accounting.m_injected
    assert last["EXTERNAL WORK"] == sim.energy.external_work


def test_readable_after_exception(tmp_path):
    from radsph.output import Outputs

    model = fakesim.make_model()
    sim = fakesim.make_sim(model)
    out = Outputs(model, tmp_path, "CASE", quiet=True)
    out.start(sim)
    try:
        for _ in range(8):
            fakesim.step(sim)
            out.after_cycle(sim)
        raise RuntimeError("solver blew up")
    except RuntimeError as exc:
        out.finish(sim, 1, f"internal error: {exc}")
    t = read_t01(tmp_path / "CASET01")
    _, csvdata = read_csv(tmp_path / "CASET01.csv")
    np.testing.assert_array_equal(t["data"], csvdata.astype(np.float32))
    out.finish(sim, 1, "again")  # idempotent


def test_no_dt_th(tmp_path):
    model = fakesim.make_model(dt_TH=0.0)
    sim, _ = fakesim.run(model, tmp_path, n_cycles=6, quiet=True)
    _, data = read_csv(tmp_path / "CASET01.csv")
    assert list(data[:, 0]) == [0.0, pytest.approx(sim.time)]


def test_sphbcs_force_columns_are_interval_means_of_the_impulse():
    """``SPHBCS/<id>/FX|FY|FZ`` (CSV only): the first record gives the force of its cycle,
    each later one the impulse since the previous record over the time it covers."""
    from types import SimpleNamespace

    from radsph.output.th import WallForces

    model = SimpleNamespace(sphbcs=[SimpleNamespace(sphbcs_id=7), SimpleNamespace(sphbcs_id=9)])
    walls = WallForces(model)
    assert walls.columns == ["SPHBCS/7/FX", "SPHBCS/7/FY", "SPHBCS/7/FZ",
                             "SPHBCS/9/FX", "SPHBCS/9/FY", "SPHBCS/9/FZ"]
    now = np.array([[1.0, 2.0, 3.0], [-4.0, 0.0, 5.0]])
    sim = SimpleNamespace(wall_impulse=np.zeros((2, 3)), wall_impulse_time=0.0,
                          backend=SimpleNamespace(wall_force=now))
    np.testing.assert_array_equal(walls.values(sim), now.ravel())
    sim.wall_impulse = np.array([[2.0, 0.0, -1.0], [0.5, 0.5, 0.5]])
    sim.wall_impulse_time = 0.5
    np.testing.assert_allclose(walls.values(sim), (sim.wall_impulse / 0.5).ravel())
    sim.wall_impulse = sim.wall_impulse + np.array([[1.0, 1.0, 1.0], [0.0, 0.0, 3.0]])
    sim.wall_impulse_time = 1.5
    np.testing.assert_allclose(walls.values(sim), [1.0, 1.0, 1.0, 0.0, 0.0, 3.0])
    assert WallForces(SimpleNamespace(sphbcs=[])).values(sim).shape == (0,)
