"""``python -m bench [--sizes 25000,100000] [--steps 50] [--case channel|dam] [--threads N]
[--subnormals flush|keep|both]``

Prints, per benchmark deck: particle-steps per second, seconds per step split by phase
(neighbours, correction, density, material, forces, inout, kinematics, integration,
output), the JIT warm-up time, peak memory per particle, the Numba thread count and the
CPU model.  ``--subnormals keep`` runs with IEEE gradual underflow instead of the solver's
flush-to-zero (radsph/physics/fpenv.py); ``both`` runs each size with keep first, then
flush, in the same process, and prints the ratio.  Figures, not timed tests: see
bench/RESULTS.md for the recorded ones.
"""

from __future__ import annotations

import argparse
import platform
import resource
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _status_kb(field: str) -> int | None:
    """A ``/proc/self/status`` size field [kB] (``VmRSS``, ``VmHWM``), None if unreadable."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def _rss_now_kb() -> int:
    """Current resident set size [kB] (the baseline: interpreter, Numba, the deck)."""
    return _status_kb("VmRSS") or 0


def _reset_peak_rss() -> bool:
    """Reset the kernel's high-water mark of the resident set (VmHWM) to the current RSS
    (Linux >= 4.0, ``/proc/self/clear_refs``), so that the peak read after a run is that
    run's own: the process' lifetime peak also holds the transients of the deck reader and
    of the JIT warm-up.  False where it cannot be reset."""
    try:
        Path("/proc/self/clear_refs").write_text("5")
    except OSError:
        return False
    return True


def _peak_rss_kb() -> int:
    """Peak resident set size [kB] since the last reset (VmHWM), or the lifetime peak."""
    peak = _status_kb("VmHWM")
    return peak if peak is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def warm_jit(path: Path, steps: int = 3) -> float:
    """Run a small deck of the same case so that every kernel is loaded (from the Numba
    cache, or compiled) before the measured run; returns its wall time [s]."""
    from radsph.cycle import Simulation
    from radsph.deck import read_deck

    t0 = time.perf_counter()
    sim = Simulation(read_deck(path), write_outputs=False)
    for _ in range(steps):
        sim.step()
    return time.perf_counter() - t0


def bench_one(path: Path, steps: int, warmup: int) -> dict:
    """Time ``steps`` cycles after ``warmup`` cycles.  Memory: growth of the peak resident
    set, reset when the deck has been read (``_reset_peak_rss``), over the resident set
    before the model's simulation is built (the compiled kernels are already loaded by
    ``warm_jit``, so the figure is the model's own)."""
    from radsph.cycle import Simulation
    from radsph.deck import read_deck

    model = read_deck(path)
    peak_reset = _reset_peak_rss()
    rss0 = _rss_now_kb()
    t0 = time.perf_counter()
    sim = Simulation(model, write_outputs=False)
    for _ in range(warmup):
        sim.step()
    t_warm = time.perf_counter() - t0
    sim.timers.clear()
    resorts = [0]
    resort = sim.backend.resort

    def counted_resort(state):
        resorts[0] += 1
        return resort(state)

    sim.backend.resort = counted_resort
    n0 = sim.accounting.n_active
    t1 = time.perf_counter()
    for _ in range(steps):
        sim.step()
    wall = time.perf_counter() - t1
    n = 0.5 * (n0 + sim.accounting.n_active)
    peak_kb = max(_peak_rss_kb() - rss0, 0)  # kB, Linux
    nb = sim.state.neighbours
    rows = np.flatnonzero(sim.state.active == 1)
    true_nbrs = (nb.nbr_end[rows] - nb.nbr_start[rows]).mean() if rows.size else 0.0
    return dict(deck=path.name, particles=int(n), steps=steps, wall=wall, neighbours=true_nbrs,
                resorts=resorts[0],
                psps=n * steps / wall, warmup=t_warm, warmup_steps=warmup,
                timers=dict(sim.timers),
                rows=sim.state.n, bytes_per_particle=peak_kb * 1024 / max(sim.state.n, 1),
                peak_reset=peak_reset)


def report(r: dict, out=sys.stdout) -> None:
    print(f"{r['deck']}: {r['particles']} particles, {r['steps']} steps, "
          f"{r['wall']:.2f} s -> {r['psps']:.3e} particle-steps/s "
          f"(first {r['warmup_steps']} cycles {r['warmup']:.1f} s); "
          f"{r['neighbours']:.1f} true neighbours per particle, {r['resorts']} re-sorts",
          file=out)
    total = sum(r["timers"].values())
    for name, sec in sorted(r["timers"].items(), key=lambda kv: -kv[1]):
        print(f"    {name:<12} {sec / r['steps'] * 1e3:9.2f} ms/step  {100 * sec / total:5.1f} %",
              file=out)
    how = ("peak since the simulation was built" if r.get("peak_reset")
           else "process peak: deck reading and warm-up included")
    print(f"    peak memory of the simulation (RSS growth, {how}) "
          f"{r['bytes_per_particle']:.0f} B per particle ({r['rows']} particles, reserve "
          f"included)", file=out)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m bench", description=__doc__.splitlines()[0])
    p.add_argument("--case", choices=["channel", "dam"], default="channel")
    p.add_argument("--sizes", default="25000,100000")
    p.add_argument("--steps", type=int, default=30)
    p.add_argument("--warmup", type=int, default=3)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--folder", default=None)
    p.add_argument("--subnormals", choices=["flush", "keep", "both"], default="flush",
                   help="flush to zero (the solver's default), keep (IEEE), or both")
    p.add_argument("--lattice", choices=["fcc", "cubic"], default="fcc",
                   help="initial packing (bench/decks.py): fcc, 42 neighbours at the "
                        "Radioss default h; cubic, 56")
    args = p.parse_args(argv)

    import numba

    from bench import decks

    if args.threads:
        numba.set_num_threads(args.threads)
    print(f"CPU: {cpu_model()}; Numba threads: {numba.get_num_threads()}; "
          f"Python {platform.python_version()}, Numba {numba.__version__}")
    folder = Path(args.folder or tempfile.mkdtemp(prefix="radsph_bench_"))
    small = (decks.channel(2000, folder, steps_hint=3, lattice=args.lattice)
             if args.case == "channel" else decks.dam_break(2000, folder, lattice=args.lattice))
    print(f"JIT warm-up on a 2,000-particle deck (cached kernels loaded, or compiled): "
          f"{warm_jit(small):.1f} s")
    for size in (int(s) for s in args.sizes.split(",")):
        if args.case == "channel":
            path = decks.channel(size, folder, steps_hint=args.steps + args.warmup,
                                 lattice=args.lattice)
        else:
            path = decks.dam_break(size, folder, lattice=args.lattice)
        runs = {}
        for mode in (("keep", "flush") if args.subnormals == "both" else (args.subnormals,)):
            set_subnormals(mode)
            if args.subnormals == "both":
                print(f"  subnormals: {mode}")
            runs[mode] = bench_one(path, args.steps, args.warmup)
            report(runs[mode])
        if len(runs) == 2:
            print(f"  flush / keep: {runs['flush']['psps'] / runs['keep']['psps']:.3f} x the "
                  f"particle-steps per second")
        set_subnormals("flush")
    return 0


def set_subnormals(mode: str) -> None:
    """``keep``: IEEE gradual underflow on every thread (and ``RADSPH_KEEP_SUBNORMALS``, so
    that the simulation's backend leaves it); ``flush``: the solver's default."""
    import os

    from radsph.physics import fpenv

    if mode == "keep":
        os.environ["RADSPH_KEEP_SUBNORMALS"] = "1"
        fpenv.flush_subnormals(False)
    else:
        os.environ.pop("RADSPH_KEEP_SUBNORMALS", None)
        fpenv.flush_subnormals(True)


if __name__ == "__main__":
    sys.exit(main())
