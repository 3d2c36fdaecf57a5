"""``python -m radsph.validation.window_scatter VARIANT RES``: how far does OB-5's dp/dx row
move from one averaging window to the next?

The report's dp/dx is the slope, over the developed window of the channel, of the pressure
averaged over the frames of one flow-through time L/U (``ob5_poiseuille.measure``).  This
tool runs the same OB-5 deck for ``--windows`` windows after the warm-up (the run's end
moved by whole windows of ``n_frames`` animation intervals, so that every window sees each
phase of the injection once, as the report's do; since session 24 the case itself averages
``ob5_poiseuille.WINDOWS``), and prints the report's estimator on
each of the last ``--windows`` windows, their mean and their standard deviation.  The
spread of the window values is the uncertainty of the report's single-window value; the
mean over the windows is the steady gradient measured with ``sqrt(windows)`` less noise.

``VARIANT`` is ``-`` (the Radioss scheme) or ``shift``; ``--analyze`` re-reads a finished
run folder instead of running.  A diagnostic of validation/FINDINGS.md (OB-5, session 23).
"""

from __future__ import annotations

import argparse
import json
import sys
import types
from pathlib import Path

import numpy as np

from radsph.validation.cases import ob5_poiseuille as ob5


def read_run(folder: Path, windows: int) -> tuple[dict, list[tuple[dict, np.ndarray]]]:
    """``case.json`` of a run folder, as for a case of ``windows`` averaging windows, and
    the ``(frame, rows)`` pairs of those windows (``ob5_poiseuille.window_frames``)."""
    setup = dict(json.loads((folder / "case.json").read_text()), n_windows=windows)
    return setup, ob5.window_frames(types.SimpleNamespace(out_dir=str(folder)), setup)


def slope(setup: dict, window) -> float:
    """The report's dp/dx estimator [Pa/m] on ``(frame, rows)`` pairs
    (``ob5_poiseuille.pressure_slope``)."""
    return ob5.pressure_slope(window, setup["dx"], *setup["window"])


def window_slopes(setup: dict, window) -> list[dict]:
    """``slope`` on each of the ``n_windows`` windows (``ob5_poiseuille.window_groups``):
    per window its end time, frame count and dp/dx."""
    span = setup["n_frames"] * setup["anim_dt"]
    n_win = setup["n_windows"]
    return [dict(t_end=setup["tstop"] - (n_win - 1 - k) * span, frames=len(g),
                 dpdx=slope(setup, g))
            for k, g in enumerate(ob5.window_groups(window, setup))]


def series_lines(setup: dict, frames, exact: float) -> list[str]:
    """The range of the one-window mean ending at each frame (those whose n frames are
    all in ``frames``, the ``(frame, rows)`` pairs of ``read_run``) and the strongest lines
    of the single frames' slopes."""
    n = setup["n_frames"]
    t = np.array([fr["t"] for fr, _ in frames])
    s = np.array([slope(setup, [pair]) for pair in frames])
    ok = np.isfinite(s)
    t, s = t[ok], s[ok]
    err = np.convolve(s, np.ones(n) / n, mode="valid") / exact - 1.0
    return [f"one-window mean ending at each frame of the windows: {err.min():+.1%} to "
            f"{err.max():+.1%}",
            "strongest lines of one frame's slope: " + ", ".join(
                f"{f:.3f} Hz {a:.0f} Pa/m" for f, a in strongest_lines(t, s))]


def strongest_lines(t: np.ndarray, s: np.ndarray, count: int = 4,
                    f_max: float = 24.0) -> list[tuple[float, float]]:
    """``(frequency [Hz], amplitude)`` of the ``count`` largest peaks of the amplitude
    spectrum ``|2/N sum (s - <s>) exp(-2 pi i f t)|`` of an unevenly sampled series, at
    least ``1.5 / (t_max - t_min)`` apart (beyond the main lobe of the series' length)."""
    f = np.linspace(0.05, f_max, 4000)
    ds = s - s.mean()
    amp = np.abs(np.exp(-2j * np.pi * np.outer(f, t)) @ ds) * 2.0 / len(t)
    apart = 1.5 / max(float(t.max() - t.min()), 1e-30)
    lines: list[tuple[float, float]] = []
    for i in np.argsort(amp)[::-1]:
        if all(abs(f[i] - g) > apart for g, _ in lines):
            lines.append((float(f[i]), float(amp[i])))
        if len(lines) == count:
            break
    return lines


def summary(values: list[float], exact: float) -> str:
    """Mean, standard deviation of one window and standard error of the mean, also as
    fractions of ``|exact|``."""
    v = np.asarray(values, float)
    mean, std = float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else float("nan")
    se = std / np.sqrt(v.size)
    return (f"mean {mean:.0f} Pa/m ({mean / exact - 1:+.1%}), one window's std {std:.0f} "
            f"({std / abs(exact):.1%}), std error of the mean {se:.0f} ({se / abs(exact):.1%})")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m radsph.validation.window_scatter",
                                 description="OB-5 dp/dx over successive averaging windows")
    ap.add_argument("variant", help="'-' (Radioss scheme) or 'shift'")
    ap.add_argument("resolution", type=int, help="H/dx")
    ap.add_argument("--windows", type=int, default=6, help="averaging windows (default 6)")
    ap.add_argument("--work", type=Path, default=Path("validation/work/window_scatter"))
    ap.add_argument("--analyze", action="store_true", help="read the finished run folder")
    ap.add_argument("--series", action="store_true",
                    help="also the one-window mean at every frame of the windows and the "
                         "strongest lines of the single frames' slopes")
    args = ap.parse_args(argv)
    variant = None if args.variant == "-" else args.variant
    if args.windows < 2:
        print("--windows: expected at least 2", file=sys.stderr)
        return 2
    folder = args.work / f"OB-5_{args.variant if variant else 'base'}_{args.resolution}"
    if not args.analyze:
        import radsph

        deck = ob5.build(args.resolution, variant, windows=args.windows).write(folder)
        result = radsph.run(str(deck), out=str(folder))
        if int(getattr(result, "status", 0) or 0) != 0:
            print(f"{folder}: the run stopped: {getattr(result, 'reason', '')}", file=sys.stderr)
            return 1
    if not (folder / "case.json").is_file():
        print(f"{folder}: no case.json (run without --analyze first)", file=sys.stderr)
        return 2
    exact = ob5.reference()["dpdx"]
    setup, frames = read_run(folder, args.windows)
    rows = window_slopes(setup, frames)
    for k, w in enumerate(rows):
        print(f"window {k + 1} (t <= {w['t_end']:.3f} s, {w['frames']} frames): "
              f"dp/dx {w['dpdx']:.0f} Pa/m ({w['dpdx'] / exact - 1:+.1%})")
    print(f"OB-5 {args.variant} H/dx = {args.resolution}, {args.windows} windows of L/U: "
          + summary([w["dpdx"] for w in rows], exact))
    if args.series:
        print("\n".join(series_lines(setup, frames, exact)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
