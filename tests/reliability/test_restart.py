"""Restart: a run interrupted at half time and restarted from its checkpoint ends in the
same state, bit for bit, as the uninterrupted run; ``radsph run --restart`` continues;
``/RFILE/n`` and ``--checkpoint-every`` write checkpoints; checkpoints hold no pickle."""

from __future__ import annotations

import pickle
import zipfile

import numpy as np
import pytest

from radsph.checkpoint import read_checkpoint, restore, write_checkpoint
from radsph.cycle import Simulation, run
from radsph.deck import read_deck
from radsph.errors import DeckError

from .runtools import assert_same_state, channel_deck, cli, read_csv, read_outputs

TSTOP = 0.004  # about 60 cycles of the example channel


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The uninterrupted run (outputs written) and its deck."""
    folder = tmp_path_factory.mktemp("ref")
    deck = channel_deck(folder, tstop=TSTOP)
    result = run(deck, out=folder / "out", quiet=True)
    assert result.status == 0, result.reason
    return deck, result


def test_restart_at_half_time_is_bit_identical(reference, tmp_path):
    deck, ref = reference
    half = ref.cycles // 2
    first = run(deck, out=tmp_path / "a", quiet=True, tstop=TSTOP / 2,
                checkpoint_every=half, checkpoint_path=tmp_path / "half.rst")
    assert first.status == 0 and first.cycles >= half
    payload = read_checkpoint(tmp_path / "half.rst")
    assert payload["cycle"] == half and 0 < payload["time"] < TSTOP
    second = run(None, out=tmp_path / "b", quiet=True, restart=tmp_path / "half.rst")
    assert second.status == 0, second.reason
    assert second.cycles == ref.cycles and second.time == ref.time
    assert_same_state(second.state, ref.state)
    # the time histories of the restarted run are the reference rows from the restart on
    ref_rows = {r[0]: r for r in read_csv(ref.out_dir / "chanT01.csv")[1:]}
    rows = read_csv(second.out_dir / "chanT01.csv")[1:]
    common = [r for r in rows if r[0] in ref_rows]
    assert len(common) >= 3
    assert all(r == ref_rows[r[0]] for r in common)
    read_outputs(second.out_dir, "chan")


def test_restart_without_the_inout_state_differs(reference, tmp_path):
    """The comparison above is sharp: leaving out the /SPH/INOUT counters changes the end."""
    deck, ref = reference
    sim = Simulation(read_deck(deck), write_outputs=False)
    sim.run(TSTOP / 2)
    write_checkpoint(sim, tmp_path / "c.rst")
    payload = read_checkpoint(tmp_path / "c.rst")
    del payload["header"]["graph"]["inout"]
    other = Simulation(read_deck(deck), write_outputs=False)
    restore(other, payload)
    other.run(TSTOP)
    assert not all(np.array_equal(getattr(other.state, n), getattr(ref.state, n))
                   for n in ("x", "v", "rho", "active"))


def test_cli_restart_continues(reference, tmp_path):
    deck, ref = reference
    rc, _, err = cli(["run", str(deck), "--out", str(tmp_path / "a"), "--quiet",
                      "--checkpoint-every", "20"])
    assert rc == 0, err
    ckpt = tmp_path / "a" / "checkpoint.rst"
    assert read_checkpoint(ckpt)["cycle"] == 20 * (ref.cycles // 20)
    rc, out, err = cli(["run", "--restart", str(ckpt), "--out", str(tmp_path / "b"), "--quiet"])
    assert rc == 0, err
    assert "NORMAL TERMINATION" in out
    got = read_outputs(tmp_path / "b", "chan")
    assert float(got["csv"][-1][0]) == pytest.approx(float(read_csv(
        ref.out_dir / "chanT01.csv")[-1][0]))


def test_rfile_engine_option_writes_checkpoints(tmp_path):
    deck = channel_deck(tmp_path, tstop=0.001, rfile=5)
    sim = Simulation(read_deck(deck), tmp_path / "out")
    status, reason = sim.run()
    assert status == 0, reason
    payload = read_checkpoint(tmp_path / "out" / "checkpoint.rst")
    assert payload["cycle"] == 5 * (sim.cycle // 5)


def test_checkpoint_holds_no_pickle(reference, tmp_path):
    deck, _ = reference
    sim = Simulation(read_deck(deck), write_outputs=False)
    sim.run(TSTOP / 4)
    path = write_checkpoint(sim, tmp_path / "c.rst")
    with zipfile.ZipFile(path) as zf:
        names = zf.namelist()
    assert "__header__.npy" in names
    with np.load(path, allow_pickle=False) as npz:  # raises on any pickled member
        for name in npz.files:
            assert not npz[name].dtype.hasobject
    import radsph.checkpoint as ck

    source = open(ck.__file__, encoding="utf-8").read()
    assert "import pickle" not in source and "allow_pickle=False" in source


class _Evil:
    def __reduce__(self):
        import os

        return (os.system, ("touch EVIL_RAN",))


@pytest.mark.parametrize("kind", ["pickle", "object_npz", "junk", "truncated", "folder"])
def test_bad_checkpoints_are_input_errors(reference, tmp_path, monkeypatch, kind):
    deck, _ = reference
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "bad.rst"
    if kind == "pickle":
        path.write_bytes(pickle.dumps({"version": 1, "deck": str(deck), "x": _Evil()}))
    elif kind == "object_npz":
        with open(path, "wb") as fh:
            np.savez(fh, __header__=np.frombuffer(b"{}", np.uint8),
                     a0=np.array([_Evil()], dtype=object))
    elif kind == "junk":
        path.write_bytes(b"\x00\xff" * 100)
    elif kind == "truncated":
        sim = Simulation(read_deck(deck), write_outputs=False)
        write_checkpoint(sim, tmp_path / "good.rst")
        path.write_bytes((tmp_path / "good.rst").read_bytes()[:3000])
    else:
        path.mkdir()
    with pytest.raises(DeckError) as info:
        payload = read_checkpoint(path)
        restore(Simulation(read_deck(deck), write_outputs=False), payload)
    assert "--restart" in str(info.value) and "bad.rst" in str(info.value)
    rc, _, err = cli(["run", str(deck), "--restart", str(path), "--out", str(tmp_path / "o")])
    assert rc == 2 and "bad.rst" in err
    assert not (tmp_path / "EVIL_RAN").exists()


def test_checkpoint_of_another_deck_is_refused(reference, tmp_path):
    deck, _ = reference
    sim = Simulation(read_deck(deck), write_outputs=False)
    write_checkpoint(sim, tmp_path / "c.rst")
    other = channel_deck(tmp_path / "other", reserve=50)
    with pytest.raises(DeckError, match="another deck"):
        restore(Simulation(read_deck(other), write_outputs=False),
                read_checkpoint(tmp_path / "c.rst"))


def test_restart_with_walls_bodies_contacts_and_every_inout_kind():
    """The all-keywords deck: inlet, outlet, frontier, section, /RWALL, /RBODY,
    /INTER/TYPE7, /IMPVEL, /GRAV, /SPHBCS; interrupted at half time."""
    from .corpus import DECKS

    deck = DECKS / "all_keywords_0000.rad"
    tstop = 0.02

    def build():
        return Simulation(read_deck(deck), write_outputs=False)

    ref = build()
    assert ref.run(tstop)[0] == 0
    first = build()
    first.run(tstop / 2)
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = write_checkpoint(first, f"{tmp}/c.rst")
        second = build()
        restore(second, read_checkpoint(path))
    assert second.cycle == first.cycle and 0 < second.cycle < ref.cycle
    assert second.run(tstop)[0] == 0
    assert second.cycle == ref.cycle
    assert_same_state(second.state, ref.state)
    assert np.array_equal(second.nodes.x, ref.nodes.x)
    assert np.array_equal(second.nodes.v, ref.nodes.v)
    for wall, wref in zip(second.rwalls, ref.rwalls, strict=True):
        assert np.array_equal(wall.reaction, wref.reaction)
    assert second.energy.__dict__ == ref.energy.__dict__


def test_a_crafted_checkpoint_cannot_change_classes(reference, tmp_path):
    deck, _ = reference
    sim = Simulation(read_deck(deck), write_outputs=False)
    write_checkpoint(sim, tmp_path / "c.rst")
    payload = read_checkpoint(tmp_path / "c.rst")
    payload["header"]["graph"]["energy"]["f"]["__class__"] = {"ref": "<sim>"}
    with pytest.raises(DeckError, match="does not fit"):
        restore(Simulation(read_deck(deck), write_outputs=False), payload)
    payload = read_checkpoint(tmp_path / "c.rst")
    payload["header"]["graph"]["energy"]["o"] = "Simulation"
    with pytest.raises(DeckError, match="does not fit"):
        restore(Simulation(read_deck(deck), write_outputs=False), payload)


def test_restart_with_particle_shifting_is_bit_identical(tmp_path):
    """/SPH/SHIFT keeps the last step's shift per row for the crossing counts: a restart
    carries it, so 30 + 30 cycles end where 60 do (OB-5 'shift' at H/dx = 10)."""
    from radsph.validation.cases import ob5_poiseuille

    deck = str(ob5_poiseuille.write_deck(tmp_path / "deck", 10, "shift"))
    whole = Simulation(read_deck(deck), write_outputs=False)
    for _ in range(60):
        whole.step()
    assert np.count_nonzero(np.any(whole.state.shift != 0.0, axis=1)) > 1000
    half = Simulation(read_deck(deck), write_outputs=False)
    for _ in range(30):
        half.step()
    path = write_checkpoint(half, tmp_path / "c.rst")
    again = Simulation(read_deck(deck), write_outputs=False)
    restore(again, read_checkpoint(path))
    for _ in range(30):
        again.step()
    assert_same_state(again.state, whole.state)
    assert np.array_equal(again.state.shift, whole.state.shift)
    assert again.inout.conditions[-1].flow_raw == whole.inout.conditions[-1].flow_raw
