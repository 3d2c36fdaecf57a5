"""Clean stops: NaN in a state array, a time step below DTMIN, an empty inlet reserve, and a
broken accounting identity each stop the run with exit status 3, a message giving the
reason, the cycle, the time and the particles involved, and leave every output file
(ROOT_0000.out, ROOT_0001.out, ROOTT01, ROOTT01.csv, .vtu, .pvd) readable."""

from __future__ import annotations

import re

import numpy as np
import pytest

from radsph.cycle import Simulation

from .runtools import channel_deck, cli, read_outputs

STOP = re.compile(r"RUN STOPPED at cycle (?P<cycle>\d+), time (?P<time>\S+): (?P<reason>.+)")


def _stopped(err: str) -> re.Match:
    m = STOP.search(err)
    assert m, err
    return m


def _check_outputs(out, root="chan", reason_words=()):
    got = read_outputs(out, root)
    listing = got[f"{root}_0001.out"]
    for word in reason_words:
        assert word in listing, f"'{word}' not in the engine listing"
    return got


def _inject_at(monkeypatch, cycle: int, corrupt):
    """Call ``corrupt(sim)`` just before the balance of ``cycle`` (the checks of the cycle)."""
    original = Simulation._balance

    def balance(self, dt1):
        if self.cycle == cycle:
            corrupt(self)
        return original(self, dt1)

    monkeypatch.setattr(Simulation, "_balance", balance)


@pytest.mark.parametrize("name", ["rho", "v", "sig", "eint"])
def test_nan_in_a_state_array_stops_cleanly(tmp_path, monkeypatch, name):
    deck = channel_deck(tmp_path, tstop=0.003)
    victim = {}

    def corrupt(sim):
        s = sim.state
        row = int(np.flatnonzero(s.active == 1)[5])
        victim["id"] = int(s.node_id[row])
        arr = getattr(s, name)
        arr[row] = np.nan if name != "eint" else np.inf
        victim["time"] = sim.time

    _inject_at(monkeypatch, 12, corrupt)
    rc, _, err = cli(["run", str(deck), "--out", str(tmp_path / "out"), "--quiet"])
    assert rc == 3, err
    m = _stopped(err)
    assert int(m["cycle"]) == 12 and float(m["time"]) == pytest.approx(victim["time"], rel=1e-5)
    assert "NaN or infinity" in m["reason"] and f"'{name}'" in m["reason"]
    assert f"particle IDs: {victim['id']}" in err
    got = _check_outputs(tmp_path / "out", reason_words=["NaN or infinity", str(victim["id"])])
    assert len(got["csv"]) >= 3  # t = 0 record and the records up to the stop


def test_time_step_below_dtmin_stops_cleanly(tmp_path):
    deck = channel_deck(tmp_path, tstop=0.003, dtmin=1.0)  # DTMIN larger than any step
    rc, _, err = cli(["run", str(deck), "--out", str(tmp_path / "out"), "--quiet"])
    assert rc == 3, err
    m = _stopped(err)
    assert int(m["cycle"]) == 0 and float(m["time"]) == 0.0
    assert "LESS OR EQUAL DTMIN" in m["reason"]
    pid = re.search(r"SPH PARTICLE ID=(\d+)", m["reason"])
    assert pid and 1 <= int(pid[1]) <= 96
    _check_outputs(tmp_path / "out", reason_words=["DTMIN"])


def test_empty_inlet_reserve_stops_cleanly(tmp_path):
    deck = channel_deck(tmp_path, tstop=0.01, reserve=5)  # 16 inlet segments inject at once
    rc, _, err = cli(["run", str(deck), "--out", str(tmp_path / "out"), "--quiet"])
    assert rc == 3, err
    m = _stopped(err)
    assert int(m["cycle"]) > 0 and 0.0 < float(m["time"]) < 0.01
    assert "not enough reserve particles for /SPH/INOUT/1" in m["reason"]
    assert "reserve particles are left" in err and "/SPH/RESERVE/1" in err
    got = _check_outputs(tmp_path / "out", reason_words=["not enough reserve"])
    # the stop cycle is the last cycle of the listing
    assert len(got["csv"]) >= 2


def test_accounting_violation_stops_as_a_bug(tmp_path, monkeypatch):
    """An active flag switched off without a push on the reserve breaks
    N_active + N_reserve = N_total: the run stops as an internal accounting error."""
    deck = channel_deck(tmp_path, tstop=0.003)
    victim = {}

    def corrupt(sim):
        s = sim.state
        row = int(np.flatnonzero(s.active == 1)[0])
        victim["id"] = int(s.node_id[row])
        s.active[row] = 0

    _inject_at(monkeypatch, 10, corrupt)
    rc, _, err = cli(["run", str(deck), "--out", str(tmp_path / "out"), "--quiet"])
    assert rc == 3, err
    m = _stopped(err)
    assert int(m["cycle"]) == 10
    assert "INTERNAL ACCOUNTING ERROR" in m["reason"] and "total" in m["reason"]
    _check_outputs(tmp_path / "out", reason_words=["INTERNAL ACCOUNTING ERROR"])


def test_mass_accounting_violation_stops(tmp_path, monkeypatch):
    deck = channel_deck(tmp_path, tstop=0.003)

    def corrupt(sim):
        s = sim.state
        s.mass[np.flatnonzero(s.active == 1)[0]] *= 1.01

    _inject_at(monkeypatch, 7, corrupt)
    rc, _, err = cli(["run", str(deck), "--out", str(tmp_path / "out"), "--quiet"])
    assert rc == 3, err
    assert "mass accounting" in _stopped(err)["reason"]
    _check_outputs(tmp_path / "out")
