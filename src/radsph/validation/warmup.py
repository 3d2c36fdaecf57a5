"""Compile the solver's kernels into the Numba cache before they are needed.

On a new machine (or after a change of the code) Numba compiles every kernel the first
time it is called: a few minutes in all, paid by the first run.
``python -m radsph.validation.warmup`` pays it up front: it writes the coarse deck of
every validation case into a temporary folder and advances each by a few cycles without
outputs, which compiles (or loads) the kernels of walls, inlets, outlets, frontiers,
sections, gases and Order 0/1 and stores them in the cache (``cache=True``), where every
later process finds them.

The test run starts it in a second process at the beginning of the session
(tests/conftest.py), so that on a 2-core machine the compilation runs beside the tests
that need no kernel.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

# case modules in the order their kernels are warmed: those the test run needs last first
ORDER = ("ob8_jet", "c3_sod", "c2_dam_break", "ob4_nrf", "ob3_waves", "ob2_filling",
         "ob1_plug_flow", "ob5_poiseuille", "c1_hydrostatic")


def _advance(deck, cycles: int, label: str, log) -> None:
    from radsph.cycle import Simulation
    from radsph.deck import read_deck

    t1 = time.perf_counter()
    sim = Simulation(read_deck(str(deck)), write_outputs=False)
    for _ in range(cycles):
        sim.step()
    if log is not None:
        print(f"{label}: {time.perf_counter() - t1:.1f} s", file=log, flush=True)


def warm(cycles: int = 3, modules=ORDER, decks=(), log=None) -> float:
    """Advance the coarse deck of each case in ``modules``, then each deck file of
    ``decks``, by ``cycles`` cycles (no outputs); returns the wall time [s]."""
    from importlib import import_module

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="radsph-warmup-") as tmp:
        for name in modules:
            mod = import_module(f"radsph.validation.cases.{name}")
            for variant in mod.VARIANTS["default"]:
                folder = Path(tmp) / f"{name}_{variant}"
                deck = mod.write_deck(folder, mod.RESOLUTIONS["default"][0], variant)
                _advance(deck, cycles, f"{mod.NAME} {variant or ''}", log)
    for deck in decks:
        _advance(deck, cycles, str(deck), log)
    return time.perf_counter() - t0


def main(argv=None) -> int:
    """``python -m radsph.validation.warmup [DECK ...]``: the validation decks, then the
    starter decks given (their kernels too: shells, contacts, rigid bodies)."""
    t = warm(decks=sys.argv[1:] if argv is None else argv, log=sys.stdout)
    print(f"kernels compiled or loaded in {t:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
