"""``python -m radsph.validation.fingerprint save|compare [FILE]``: is a solver change bit
for bit neutral?

Runs a fixed set of validation decks for a fixed number of cycles each (walls of both
kinds, an inlet and outlets, Order 1, Morris viscosity, gravity) and takes the SHA-256 of
every particle's final x, v, rho, eint and force.  ``save`` writes the digests to FILE
(default ``validation/fingerprint.json``); ``compare`` runs again and says, deck by deck,
whether the state is identical.  A change that leaves every deck identical leaves the
saved validation runs valid; that is the evidence a restamp of their solver digest needs
(records.py).  Results are bit-identical for any thread count (tests/core), so the digests
do not depend on it either.  About 45 s on the 2-core machine.
"""

from __future__ import annotations

import hashlib
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

# (case, variant, resolution, cycles)
DECKS = (
    ("C-1", None, 10, 100),        # SLIDE planes, gravity
    ("C-2", None, 20, 100),        # dam break: planes, free surface
    ("C-3", None, 200, 60),        # Order 1, ideal gas (the general force kernel)
    ("OB-5", None, 10, 150),       # TIED walls, Morris viscosity, inlet and outlet
    ("OB-8", "OUT-p", 10, 400),    # jet: inlet, pressure outlets, SLIDE plate
)
DEFAULT_FILE = Path("validation/fingerprint.json")


def state_digest(state) -> str:
    """SHA-256 of the active rows' x, v, rho, eint and a, in row order."""
    act = np.asarray(state.active) == 1
    h = hashlib.sha256()
    for name in ("x", "v", "rho", "eint", "a"):
        h.update(np.ascontiguousarray(getattr(state, name)[act]).tobytes())
    return h.hexdigest()


def fingerprints() -> dict[str, str]:
    """``{"CASE variant res cycles": digest}`` for ``DECKS``."""
    from radsph.cycle import Simulation
    from radsph.deck import read_deck
    from radsph.validation import cases

    mods = {m.NAME: m for m in cases.all_cases()}
    out = {}
    for name, variant, res, cycles in DECKS:
        with tempfile.TemporaryDirectory() as folder:
            deck = mods[name].write_deck(Path(folder), res, variant)
            sim = Simulation(read_deck(deck), write_outputs=False)
            for _ in range(cycles):
                sim.step()
        out[f"{name} {variant or 'base'} {res} {cycles}"] = state_digest(sim.state)
    return out


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] not in ("save", "compare"):
        print(__doc__.splitlines()[0])
        return 2
    path = Path(args[1]) if len(args) > 1 else DEFAULT_FILE
    now = fingerprints()
    if args[0] == "save":
        path.write_text(json.dumps(now, indent=1) + "\n")
        print(f"{len(now)} fingerprints written to {path}")
        return 0
    saved = json.loads(path.read_text())
    same = 0
    for key, digest in now.items():
        ok = saved.get(key) == digest
        same += ok
        print(f"{key:24s} {'identical' if ok else 'DIFFERENT'}")
    print(f"{same} of {len(now)} decks identical to {path}")
    return 0 if same == len(now) else 1


if __name__ == "__main__":
    sys.exit(main())
