"""A run killed with SIGKILL while it writes checkpoints leaves a loadable checkpoint and
readable outputs; runs are deterministic (twice, 1 and 2 threads, restarted or not)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import numba
import pytest

from radsph.checkpoint import read_checkpoint, restore
from radsph.cycle import Simulation, run
from radsph.deck import read_deck

from .runtools import assert_same_state, channel_deck, read_csv, read_outputs


@pytest.mark.parametrize("delay", [0.0, 0.37, 1.1])
def test_sigkill_while_writing_checkpoints(tmp_path, delay):
    deck = channel_deck(tmp_path, tstop=1.0)  # far longer than the test waits
    out = tmp_path / "out"
    ckpt = out / "checkpoint.rst"
    proc = subprocess.Popen(
        [sys.executable, "-m", "radsph.cli", "run", str(deck), "--out", str(out), "--quiet",
         "--checkpoint-every", "1"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONUNBUFFERED": "1"})
    try:
        t0 = time.monotonic()
        while not ckpt.exists() and time.monotonic() - t0 < 120 and proc.poll() is None:
            time.sleep(0.02)
        assert ckpt.exists(), proc.stderr.read().decode() if proc.poll() is not None else ""
        time.sleep(delay)
        assert proc.poll() is None, "the run ended before the kill"
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == -signal.SIGKILL
    payload = read_checkpoint(ckpt)
    assert payload["cycle"] >= 1
    sim = Simulation(read_deck(deck), write_outputs=False)
    restore(sim, payload)  # and it continues
    sim.run(sim.time + 3 * sim.dt1)
    got = read_outputs(out, "chan")
    assert len(got["csv"]) >= 2
    assert "RUN STARTED" in got["chan_0001.out"]


@pytest.fixture(scope="module")
def twice(tmp_path_factory):
    folder = tmp_path_factory.mktemp("det")
    deck = channel_deck(folder, tstop=0.003)
    a = run(deck, out=folder / "a", quiet=True, threads=1)
    b = run(deck, out=folder / "b", quiet=True, threads=1)
    return deck, a, b


def test_same_deck_twice_gives_identical_time_histories(twice):
    _, a, b = twice
    ta = (a.out_dir / "chanT01.csv").read_text()
    assert ta == (b.out_dir / "chanT01.csv").read_text()
    assert len(read_csv(a.out_dir / "chanT01.csv")) > 5
    assert_same_state(a.state, b.state)


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="one numba thread only")
def test_one_and_two_threads_give_identical_results(twice, tmp_path):
    deck, a, _ = twice
    two = run(deck, out=tmp_path / "two", quiet=True, threads=2)
    try:
        assert numba.get_num_threads() == 2
    finally:
        numba.set_num_threads(1)
    assert_same_state(a.state, two.state)
    assert (a.out_dir / "chanT01.csv").read_text() == (tmp_path / "two" / "chanT01.csv").read_text()


def test_restarted_and_uninterrupted_runs_are_identical(twice, tmp_path):
    deck, a, _ = twice
    first = run(deck, out=tmp_path / "r1", quiet=True, threads=1,
                checkpoint_every=a.cycles // 3, checkpoint_path=tmp_path / "c.rst",
                tstop=a.time * 0.4)
    assert first.status == 0
    again = run(None, out=tmp_path / "r2", quiet=True, threads=2, restart=tmp_path / "c.rst")
    numba.set_num_threads(1)
    assert again.cycles == a.cycles
    assert_same_state(a.state, again.state)


def test_ctrl_c_writes_a_checkpoint_then_stops(tmp_path):
    deck = channel_deck(tmp_path, tstop=1.0)
    out = tmp_path / "out"
    th = out / "chanT01.csv"
    proc = subprocess.Popen(
        [sys.executable, "-m", "radsph.cli", "run", str(deck), "--out", str(out), "--quiet"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        t0 = time.monotonic()
        while time.monotonic() - t0 < 120 and proc.poll() is None and not (
                th.exists() and th.read_text().count("\n") > 5):
            time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read().decode()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err.decode()
    assert "checkpoint written" in err.decode()
    assert "inside cycle" not in err.decode()
    payload = read_checkpoint(out / "checkpoint.rst")
    assert payload["cycle"] > 0
    read_outputs(out, "chan")
    # the checkpoint is a cycle boundary: continuing from it matches an uninterrupted run
    target = payload["cycle"] + 5
    ref = Simulation(read_deck(deck), write_outputs=False)
    while ref.cycle < target:
        ref.step()
    sim = Simulation(read_deck(deck), write_outputs=False)
    restore(sim, payload)
    while sim.cycle < target:
        sim.step()
    assert_same_state(sim.state, ref.state)
