"""The bundled channel example and the ``radsph check`` summary."""

import os

import numpy as np
import pytest

from radsph.cli import main
from radsph.deck.derived import first_time_step

from .conftest import DECKS
from .deckgen import channel as channel_text
from .deckgen import channel_engine


def test_channel_file_is_generated_text():
    with open(os.path.join(DECKS, "channel_0000.rad")) as fh:
        assert fh.read() == channel_text()
    with open(os.path.join(DECKS, "channel_0001.rad")) as fh:
        assert fh.read() == channel_engine()


def test_channel_model(channel):
    m = channel
    assert m.n_nodes == 96 + 9 + 200
    s = m.sph
    assert int((~s.reserve).sum()) == 96 and int(s.reserve.sum()) == 200
    mat = m.materials[1]
    assert mat.RHO_0 == 1000.0 and mat.eos.C1 == pytest.approx(1000.0 * 20.0**2)
    x = m.node_xyz[s.node[~s.reserve]]
    np.testing.assert_allclose(x.min(axis=0), [0.005] * 3)
    np.testing.assert_allclose(x.max(axis=0), [0.055, 0.035, 0.035])
    inlet, outlet, section = m.inouts[1], m.inouts[2], m.inouts[3]
    assert (inlet.Ityp, inlet.surface_mode, len(inlet.segments)) == (1, 0, 4)
    assert (outlet.Ityp, outlet.surface_mode) == (2, 1)
    n = np.cross(outlet.M1 - outlet.M, outlet.M2 - outlet.M)
    assert n[0] < 0  # points upstream, into the fluid
    assert section.Ityp == 4 and m.th_groups[0].objects == [2, 3]
    assert [p.Dir for p in m.sphbcs] == ["Y", "Y", "Z", "Z"]
    np.testing.assert_allclose([p.normal for p in m.sphbcs],
                               [[0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
    assert m.engine.Tstop == 0.01 and m.warnings == []


def test_first_time_step(channel):
    dt, who = first_time_step(channel)
    h = (np.sqrt(2.0) * 1e-6) ** (1 / 3)
    c = 20.0
    q = 1.0 * c  # qb = 1 (0 in the deck), nu = 0
    assert dt == pytest.approx(0.3 * h / (q + np.hypot(q, c)))  # /DT/SPHCEL factor 0.3
    assert who == 1


def test_check_summary(capsys):
    rc = main(["check", os.path.join(DECKS, "channel_0000.rad")])
    out = capsys.readouterr().out
    assert rc == 0
    for text in ("nodes: 305 (105 in the deck, 200 reserve)",
                 "part 1 'water': prop 1, mat 1, SPH particles active 96, reserve 200",
                 "mat 1 'water': /MAT/HYDRO (law 6) + /EOS/POLYNOMIAL",
                 "1 'inlet': INLET (Ityp 1), part 1, surface: segments of surf_ID, segments 4, "
                 "area 0.0016, Dist 0.025",
                 "2 'outlet': GENERAL OUTLET (Ityp 2), part 1, surface: three points",
                 "SPH CONTROL SECTION", "fct 1", "end time (/RUN Tstop): 0.01",
                 "first SPH time step estimate:"):
        assert text in out, out


def test_check_engine_option(tmp_path, capsys):
    eng = tmp_path / "other.rad"
    eng.write_text("/RUN/channel/1\n0.5\n/END\n")
    rc = main(["check", os.path.join(DECKS, "channel_0000.rad"), "--engine", str(eng)])
    assert rc == 0 and "end time (/RUN Tstop): 0.5" in capsys.readouterr().out
