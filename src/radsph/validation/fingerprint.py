"""``python -m radsph.validation.fingerprint save|compare [FILE]``: is a solver change bit
for bit neutral?

Runs a fixed set of validation decks for a fixed number of cycles each (walls of both
kinds, an inlet and outlets, Order 1, Morris viscosity, gravity) and takes the SHA-256 of
every particle's final x, v, rho, eint and force.  ``save`` writes the digests to FILE
(default ``validation/fingerprint.json``); ``compare`` runs again and says, deck by deck,
whether the state is identical.  A change that leaves every deck identical leaves the
saved validation runs valid; that is the evidence a restamp of their solver digest needs
(records.py).  Results are bit-identical for any thread count (tests/core), so the digests
do not depend on it either.  They do depend on the processor: Numba compiles for the host
CPU, and the SIMD width it picks sets the order of the reassociated neighbour sums
(physics/kernel.py FASTMATH), so two CPU models agree only to the last bits (session 11:
an AMD Zen 3 machine reproduced three of the five digests an Intel Xeon had saved).  The
file therefore keeps one set of digests per LLVM CPU name, and ``compare`` uses the set of
the host; a host without its own set must first ``save`` one from the baseline commit.
About 60 s on the 2-core machine.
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
    ("OB-5", "shift", 10, 150),    # /SPH/SHIFT (radsph extension; since session 14)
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


def host_cpu() -> str:
    """LLVM's name of this processor (the target Numba compiles for), e.g. ``znver3``."""
    import llvmlite.binding as llvm

    return str(llvm.get_host_cpu_name())


# the flat file of sessions 8-10 held the digests of one Intel Xeon machine
LEGACY_CPU = "intel-xeon (sessions 8-10)"


def load(path: Path) -> dict[str, dict[str, str]]:
    """``{cpu: {deck: digest}}`` from ``path`` (a flat legacy file: one CPU)."""
    if not path.is_file():
        return {}
    data = json.loads(path.read_text())
    if data and all(isinstance(v, str) for v in data.values()):
        return {LEGACY_CPU: data}
    return data


def main(argv: list[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] not in ("save", "compare"):
        print(__doc__.splitlines()[0])
        return 2
    path = Path(args[1]) if len(args) > 1 else DEFAULT_FILE
    cpu = host_cpu()
    saved = load(path)
    if args[0] == "compare" and cpu not in saved:
        print(f"{path} holds no digests for this CPU ({cpu}; it has: "
              f"{', '.join(saved) or 'none'}): digests are compared on one CPU model only. "
              f"Run 'save' from the baseline commit on this machine first.")
        return 1
    now = fingerprints()
    if args[0] == "save":
        saved[cpu] = now
        path.write_text(json.dumps(saved, indent=1, sort_keys=True) + "\n")
        print(f"{len(now)} fingerprints for CPU {cpu} written to {path}")
        return 0
    same = 0
    absent = [key for key in now if key not in saved[cpu]]
    for key, digest in now.items():
        ok = saved[cpu].get(key) == digest
        same += ok
        word = "identical" if ok else "not in the saved set" if key in absent else "DIFFERENT"
        print(f"{key:24s} {word}")
    print(f"{same} of {len(now)} decks identical to {path} (CPU {cpu})"
          + (f"; {len(absent)} not saved for this CPU (save them from the baseline commit)"
             if absent else ""))
    return 0 if same == len(now) else 1


if __name__ == "__main__":
    sys.exit(main())
