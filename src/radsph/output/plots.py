"""PNG plots of a ``ROOTTnn.csv`` time history (matplotlib, Agg backend).

``radsph plot ROOTT01.csv [COLUMNS] [--out DIR]``: with no column, the run plots (energies,
and one figure per ``/TH/SPH_FLOW`` group); otherwise one PNG per column, where a column may
be an exact header name or a shell-style pattern (``NODE/5/*/VX``, ``SPHCEL/3/17/*``).
"""

from __future__ import annotations

import csv
import fnmatch
import os
import re
import sys

import numpy as np

ENERGY_COLUMNS = ("INTERNAL ENERGY", "KINETIC ENERGY", "EXTERNAL WORK")


def read_csv(path) -> tuple[list[str], np.ndarray]:
    """Header and data (rows x columns) of a ``ROOTTnn.csv``; a torn last line is dropped."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = [h.strip() for h in next(reader)]
        rows = []
        for r in reader:
            if len(r) != len(header):
                continue
            try:
                rows.append([float(v) for v in r])
            except ValueError:
                continue
    data = np.array(rows, dtype=float) if rows else np.zeros((0, len(header)))
    return header, data


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _save(plt, fig, out_dir, name: str) -> str:
    path = os.path.join(str(out_dir), name)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "column"


def _root_of(csv_path) -> str:
    base = os.path.basename(str(csv_path))
    if base.endswith(".csv"):
        base = base[:-4]
    return re.sub(r"T\d\d$", "", base) or base


def plot_columns(csv_path, columns: list[str], out_dir) -> list[str]:
    """One PNG per matching column against time; returns the files written."""
    header, data = read_csv(csv_path)
    os.makedirs(out_dir, exist_ok=True)
    root = _root_of(csv_path)
    selected: list[str] = []
    missing: list[str] = []
    for pattern in columns:
        hits = [h for h in header[1:] if h == pattern] or \
               [h for h in header[1:] if fnmatch.fnmatchcase(h, pattern)]
        if not hits:
            missing.append(pattern)
        selected += [h for h in hits if h not in selected]
    if missing:
        raise KeyError(", ".join(missing))
    plt = _plt()
    written = []
    t = data[:, 0]
    for name in selected:
        k = header.index(name)
        fig, ax = plt.subplots(figsize=(8, 4.5))
        ax.plot(t, data[:, k], lw=1.2)
        ax.set_xlabel("time")
        ax.set_ylabel(name)
        ax.set_title(name)
        ax.grid(True, alpha=0.3)
        written.append(_save(plt, fig, out_dir, f"{root}_{_safe(name)}.png"))
    return written


def flow_groups(header: list[str]) -> dict[int, list[tuple[int, str]]]:
    """``/TH/SPH_FLOW`` groups of a CSV header: group id -> [(inout id, column)]."""
    groups: dict[int, list[tuple[int, str]]] = {}
    for h in header:
        m = re.fullmatch(r"SPH_FLOW/(\d+)/(\d+)/FLOW", h)
        if m:
            groups.setdefault(int(m.group(1)), []).append((int(m.group(2)), h))
    return groups


def flow_rate(t: np.ndarray, m: np.ndarray, window: float | None = None) -> np.ndarray:
    """Time derivative of the cumulated mass, averaged over a sliding window [M/T].

    rate(t) = (m(t + W/2) - m(t - W/2)) / W, with m linearly interpolated and the window
    shrunk at the ends; W defaults to 1/50 of the recorded span, so that the rate of a
    cumulated mass that grows particle by particle reads as a flow, not as spikes.
    """
    if t.size < 2:
        return np.zeros_like(m)
    tt, idx = np.unique(t, return_index=True)
    if tt.size < 2:
        return np.zeros_like(m)
    mm = m[idx]
    w = (tt[-1] - tt[0]) / 50.0 if window is None else float(window)
    w = max(w, float(np.min(np.diff(tt))))
    lo = np.clip(t - 0.5 * w, tt[0], tt[-1])
    hi = np.clip(t + 0.5 * w, tt[0], tt[-1])
    span = np.maximum(hi - lo, 1e-300)
    return (np.interp(hi, tt, mm) - np.interp(lo, tt, mm)) / span


def plot_run(csv_path, out_dir) -> list[str]:
    """After a run: ``ROOT_energies.png`` and ``ROOT_sph_flow_<group>.png`` per group."""
    header, data = read_csv(csv_path)
    os.makedirs(out_dir, exist_ok=True)
    root = _root_of(csv_path)
    plt = _plt()
    written = []
    t = data[:, 0]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    present = [c for c in ENERGY_COLUMNS if c in header]
    for c in present:
        ax.plot(t, data[:, header.index(c)], lw=1.2, label=c.lower())
    if {"INTERNAL ENERGY", "KINETIC ENERGY"} <= set(header):
        total = data[:, header.index("INTERNAL ENERGY")] + data[:, header.index("KINETIC ENERGY")]
        ax.plot(t, total, lw=1.2, ls="--", label="internal + kinetic")
    ax.set_xlabel("time")
    ax.set_ylabel("energy")
    ax.set_title(f"{root}: energies")
    ax.grid(True, alpha=0.3)
    if present:
        ax.legend()
    written.append(_save(plt, fig, out_dir, f"{root}_energies.png"))
    for gid, members in flow_groups(header).items():
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
        for iid, col in members:
            m = data[:, header.index(col)]
            a1.plot(t, m, lw=1.2, label=f"/SPH/INOUT {iid}")
            a2.plot(t, flow_rate(t, m), lw=1.2, label=f"/SPH/INOUT {iid}")
        a1.set_ylabel("cumulated mass (FLOW)")
        a2.set_ylabel("flow rate d(FLOW)/dt")
        a2.set_xlabel("time")
        a1.set_title(f"{root}: /TH/SPH_FLOW/{gid}")
        for a in (a1, a2):
            a.grid(True, alpha=0.3)
            a.legend()
        written.append(_save(plt, fig, out_dir, f"{root}_sph_flow_{gid}.png"))
    return written


def plot_command(args) -> int:
    """``radsph plot CSV [COLUMNS] [--out DIR]``; prints the files written."""
    csv_path = args.csv
    if not os.path.isfile(csv_path):
        print(f"radsph plot: no such file: {csv_path}", file=sys.stderr)
        return 2
    out_dir = getattr(args, "out", None) or os.path.dirname(os.path.abspath(csv_path))
    columns = list(getattr(args, "columns", None) or [])
    try:
        files = plot_columns(csv_path, columns, out_dir) if columns else plot_run(csv_path,
                                                                                  out_dir)
    except KeyError as exc:
        header, _ = read_csv(csv_path)
        print(f"radsph plot: no column matches {exc.args[0]}; columns are:\n  "
              + "\n  ".join(header[1:]), file=sys.stderr)
        return 2
    except (StopIteration, ValueError) as exc:
        print(f"radsph plot: {csv_path} is not a radsph time-history CSV ({exc})",
              file=sys.stderr)
        return 2
    for f in files:
        print(f)
    return 0
