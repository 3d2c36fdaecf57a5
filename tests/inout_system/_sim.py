"""Helpers: write a validation case's deck and run it with the whole solver."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from radsph.cycle import Simulation, set_threads
from radsph.deck import read_deck
from radsph.validation.cases._common import load_setup


def deck_of(folder: Path) -> Path:
    return next(Path(folder).glob("*_0000.rad"))


def simulate(mod, folder, resolution, variant, sample=None):
    """Run case ``mod`` to its Tstop with ``Simulation.step``; call ``sample(sim)`` after
    every cycle.  Returns (sim, setup)."""
    mod.write_deck(folder, resolution, variant)
    setup = load_setup(folder)
    model = read_deck(deck_of(folder))
    set_threads(None, model)
    sim = Simulation(model, folder, write_outputs=False)
    tstop = model.engine.Tstop
    while sim.time < tstop * (1.0 - 1e-12):
        sim.step()
        if sample is not None:
            sample(sim)
    return sim, setup


def slope(t, y, t0, t1) -> float:
    """Least-squares slope of y(t) over t0 <= t <= t1."""
    t, y = np.asarray(t), np.asarray(y)
    k = (t >= t0) & (t <= t1)
    return float(np.polyfit(t[k], y[k], 1)[0])


def run_validation(mod, folder, resolution, variant):
    """write_deck -> radsph.run -> measure -> compare; returns (result, rows by quantity)."""
    import radsph

    deck = mod.write_deck(folder, resolution, variant)
    setup = load_setup(folder)
    result = radsph.run(str(deck), out=str(folder), quiet=True)
    measured = mod.measure(result, setup)
    rows = {r.quantity: r for r in mod.compare(measured, mod.reference(setup))}
    return result, measured, rows


