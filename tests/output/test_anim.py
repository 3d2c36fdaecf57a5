"""Every .vtu and .pvd read back (meshio, xml.etree) and checked against the state."""

import os
import xml.etree.ElementTree as ET

import fakesim
import meshio
import numpy as np
import pytest

from radsph.output import Outputs
from radsph.output.anim import pressure, von_mises


def read_pvd(path):
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    return [(float(ds.get("timestep")), ds.get("file")) for ds in root.iter("DataSet")]


def snapshot(sim):
    st = sim.state
    act = st.active.astype(bool)
    return dict(t=sim.time, id=st.node_id[act].copy(), x=st.x[act].copy(), v=st.v[act].copy(),
                a=st.a[act].copy(), rho=st.rho[act].copy(), sig=st.sig[act].copy(),
                eint=st.eint[act].copy(), h=st.h[act].copy(), zone=st.zone[act].copy(),
                walls=sim.nodes.x[:4].copy())


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    d = tmp_path_factory.mktemp("anim")
    model = fakesim.make_model()
    sim = fakesim.make_sim(model)
    out = Outputs(model, d, "CASE", quiet=True)
    snaps = []
    out.start(sim)
    snaps.append(snapshot(sim))
    for _ in range(30):
        fakesim.step(sim)
        n = len(out.anim.frames)
        out.after_cycle(sim)
        if len(out.anim.frames) > n:
            snaps.append(snapshot(sim))
    n = len(out.anim.frames)
    out.finish(sim, 0, "")
    if len(out.anim.frames) > n:
        snaps.append(snapshot(sim))
    return d, sim, snaps


def test_pvd_and_every_vtu(frames):
    d, sim, snaps = frames
    entries = read_pvd(d / "CASE.pvd")
    assert len(entries) == len(snaps) == 6  # t = 0, 0.28, 0.52, 0.76, 1.0, final 1.2
    assert [e[1] for e in entries] == [f"CASE_{k:04d}.vtu" for k in range(1, 7)]
    times = [e[0] for e in entries]
    assert times == pytest.approx([s["t"] for s in snaps])
    for k in range(1, 5):  # first cycle with t >= k Tfreq
        assert times[k] >= 0.25 * k and times[k] - 0.04 < 0.25 * k
    for (_t, fname), s in zip(entries, snaps, strict=True):
        m = meshio.read(d / fname)
        n = s["id"].size
        assert m.points.shape == (n, 3)
        assert sum(len(c.data) for c in m.cells) == n
        assert m.cells[0].type == "vertex"
        pd = m.point_data
        np.testing.assert_array_equal(pd["ID"], s["id"])
        np.testing.assert_array_equal(m.points, s["x"])
        np.testing.assert_array_equal(pd["DENS"], s["rho"])
        np.testing.assert_allclose(pd["P"], -(s["sig"][:, :3].sum(1)) / 3.0)
        np.testing.assert_allclose(pd["VONM"], von_mises(s["sig"]))
        np.testing.assert_allclose(pd["ENER"], s["eint"] / s["rho"])
        np.testing.assert_array_equal(pd["VEL"], s["v"])
        np.testing.assert_array_equal(pd["ACC"], s["a"])
        np.testing.assert_array_equal(pd["DIAMETER"], s["h"])
        np.testing.assert_array_equal(pd["PART"], np.ones(n))
        np.testing.assert_array_equal(pd["ZONE"], s["zone"])
        np.testing.assert_array_equal(pd["ZONE_ID"], np.array([0, 1, 2])[s["zone"]])
    # the last frame is the final state
    assert snaps[-1]["t"] == sim.time
    assert snaps[-1]["id"].size == int(sim.state.active.sum())


def test_walls_series(frames):
    d, sim, snaps = frames
    entries = read_pvd(d / "CASE_walls.pvd")
    assert len(entries) == len(snaps)
    for (_t, fname), s in zip(entries, snaps, strict=True):
        assert os.path.exists(d / fname)
        m = meshio.read(d / fname)
        assert m.cells[0].type == "quad" and len(m.cells[0].data) == 1
        np.testing.assert_array_equal(m.points, s["walls"])
        assert list(m.cell_data["PART"][0]) == [2]
        assert list(m.cell_data["ELEM_ID"][0]) == [77]


def test_pressure_helper():
    sig = np.array([[1.0, 2.0, 3.0, 0, 0, 0]])
    assert pressure(sig)[0] == -2.0
    assert von_mises(np.array([[1.0, 0, 0, 0, 0, 0]]))[0] == pytest.approx(1.0)


def test_no_shells_no_anim_dt(tmp_path):
    model = fakesim.make_model(shells=False, anim_Tfreq=0.0)
    sim, _ = fakesim.run(model, tmp_path, n_cycles=5, quiet=True)
    entries = read_pvd(tmp_path / "CASE.pvd")
    assert [e[0] for e in entries] == [0.0, pytest.approx(sim.time)]  # first and last state
    assert not (tmp_path / "CASE_walls.pvd").exists()


def test_no_active_particle(tmp_path):
    model = fakesim.make_model(shells=False)
    sim = fakesim.make_sim(model)
    sim.state.active[:] = 0
    fakesim.refresh(sim)
    out = Outputs(model, tmp_path, "CASE", quiet=True)
    out.start(sim)
    out.finish(sim, 0, "")
    assert out.errors == []
    text = (tmp_path / "CASE_0001.vtu").read_text()
    assert 'NumberOfPoints="0"' in text


def test_a_frame_cut_off_before_its_rename_leaves_no_vtu(tmp_path, monkeypatch):
    """A run killed while a frame is written leaves only the temporary file, and its name
    does not end in .vtu, so no ``*.vtu`` series picks up a partial frame."""
    from radsph.output import anim

    def killed(src, dst):
        raise KeyboardInterrupt("killed between the write and the rename")

    monkeypatch.setattr(anim.os, "replace", killed)
    mesh = meshio.Mesh(np.zeros((2, 3)), [("vertex", np.arange(2).reshape(-1, 1))])
    with pytest.raises(KeyboardInterrupt):
        anim._write_vtu(str(tmp_path / "ROOT_0001.vtu"), mesh)
    assert not list(tmp_path.glob("*.vtu"))
    assert [p.name for p in tmp_path.iterdir()] == ["ROOT_0001.vtu.tmp"]
