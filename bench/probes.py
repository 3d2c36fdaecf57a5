"""``python -m bench.probes [--case channel|dam] [--size 100000] [--lattice fcc|cubic] [--resort]
[--cycles 3]``

The memory bound of the pair loops. On a bench deck after three cycles (``--cycles``),
times (best and median of 7): a pass that only gathers the density record ``x, v, h, V``
of every true neighbour into the SIMD buffer of pairs.py and sums ``V`` (no kernel, no
arithmetic), the density kernel and the force kernel. The gather pass is the least that
any sum over the true neighbours costs with these records; a step makes three such passes
(classification, density, forces). ``--resort`` times instead the parts of five re-sorts
and of the classification that follows each.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np
from numba import njit, prange

from radsph.physics.pairs import BLOCK, gather_neighbours


@njit(parallel=True, cache=True)
def gather_only(nbr_start, nbr_end, nbr, rec, active, nmax, out):
    """``out[i] = sum_j V_j`` over the true neighbours, through ``gather_neighbours``."""
    n = out.shape[0]
    for blk in prange((n + BLOCK - 1) // BLOCK):
        buf = np.empty((8, max(nmax, 1)))
        jbuf = np.empty(max(nmax, 1), np.int64)
        for i in range(blk * BLOCK, min(n, (blk + 1) * BLOCK)):
            if active[i] != 1:
                continue
            m = gather_neighbours(nbr_start, nbr_end, nbr, rec, i, buf, jbuf, 0)
            s = 0.0
            for k in range(m):
                s += buf[7, k]
            out[i] = s


def _best_median(f, reps: int = 7) -> tuple[float, float]:
    f()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return min(ts), float(np.median(ts))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m bench.probes", description=__doc__.splitlines()[2])
    p.add_argument("--case", choices=["channel", "dam"], default="channel")
    p.add_argument("--size", type=int, default=100000)
    p.add_argument("--lattice", choices=["fcc", "cubic"], default="fcc")
    p.add_argument("--resort", action="store_true", help="time the parts of a re-sort")
    p.add_argument("--cycles", type=int, default=3, help="cycles run before the probe")
    args = p.parse_args(argv)

    from bench import decks
    from radsph.cycle import Simulation
    from radsph.deck import read_deck
    from radsph.physics.backend import BLOCK_CHUNK
    from radsph.physics.density import DENSITY_RECORD, pack_density_records

    folder = Path(tempfile.mkdtemp(prefix="radsph_probe_"))
    path = (decks.channel(args.size, folder, steps_hint=10, lattice=args.lattice)
            if args.case == "channel" else decks.dam_break(args.size, folder, args.lattice))
    sim = Simulation(read_deck(path), write_outputs=False)
    for _ in range(args.cycles):
        sim.step()
    st, be = sim.state, sim.backend
    if args.resort:
        return resort_parts(sim, path.name)
    nb, g = st.neighbours, st.ghosts
    rows = np.flatnonzero(st.active == 1)
    counts = nb.nbr_end - nb.nbr_start[:-1]
    pairs = int(counts[rows].sum())
    nmax = int(counts.max())
    rec = np.zeros((st.n + g.x.shape[0], DENSITY_RECORD))
    vol = np.where(st.active == 1, st.mass / st.rho_old, 0.0)
    pack_density_records(st.x, st.v, g.x, g.v, np.asarray(g.owner, np.int64), st.h, vol, rec)
    out = np.zeros(st.n)

    def gather():
        with numba.parallel_chunksize(BLOCK_CHUNK):
            gather_only(nb.nbr_start, nb.nbr_end, nb.nbr, rec, st.active, nmax, out)

    print(f"{path.name}: {rows.size} active particles, {pairs} true pairs "
          f"({pairs / max(rows.size, 1):.1f} per particle), Numba threads "
          f"{numba.get_num_threads()}")
    for name, f in (("gather only", gather), ("density", lambda: be.density(st, sim.dt1)),
                    ("forces", lambda: be.forces(st))):
        best, med = _best_median(f)
        print(f"    {name:<12} best {best * 1e3:7.2f} ms  median {med * 1e3:7.2f} ms  "
              f"({best / max(pairs, 1) * 1e9:.2f} ns per pair)")
    return 0


def resort_parts(sim, name: str, reps: int = 5) -> int:
    """Mean time of the parts of ``reps`` re-sorts (the module functions the backend calls,
    wrapped by timers for this probe only) and of the classification after each."""
    import radsph.physics.backend as backend_mod
    from radsph.physics import ghosts, neighbours

    times: dict[str, float] = {}

    def timed(label, f):
        def wrapper(*a, **k):
            t0 = time.perf_counter()
            out = f(*a, **k)
            times[label] = times.get(label, 0.0) + time.perf_counter() - t0
            return out
        return wrapper

    targets = [(backend_mod, "cell_grid", "cell grid"), (backend_mod, "cell_permutation",
               "cell sort"), (backend_mod, "build_candidates", "candidate lists"),
               (neighbours, "_count_real", "  count real"), (neighbours, "_fill_real",
               "  fill real"), (neighbours, "_count_ghosts", "  count ghosts"),
               (neighbours, "_fill_ghosts", "  fill ghosts"), (ghosts, "select_ghost_owners",
               "ghost owners"), (backend_mod, "image_bits", "image bits")]
    saved = [(mod, attr, getattr(mod, attr)) for mod, attr, _ in targets]
    st, be = sim.state, sim.backend
    try:
        for mod, attr, label in targets:
            setattr(mod, attr, timed(label, getattr(mod, attr)))
        st.permute = timed("permutation", st.permute)
        total = classify = 0.0
        for _ in range(reps):
            t0 = time.perf_counter()
            be.resort(st)
            t1 = time.perf_counter()
            be.classify(st)
            total += t1 - t0
            classify += time.perf_counter() - t1
    finally:
        for mod, attr, f in saved:
            setattr(mod, attr, f)
        del st.permute
    print(f"{name}: re-sort {total / reps * 1e3:.1f} ms, the classification after it "
          f"{classify / reps * 1e3:.1f} ms (means of {reps})")
    for label, t in times.items():
        print(f"    {label:<16} {t / reps * 1e3:7.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
