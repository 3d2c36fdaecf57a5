"""Progress on standard output.

On a terminal: one live line redrawn in place (``\\r``), at most 5 times a second::

    [##########..........]  48.2%  t = 4.820E-01 / 1.000E+00  cycle 1234  850 cyc/s  left 0:00:12

When standard output is not a terminal (CI logs, pipes, files): no bar and no ``\\r``; the plain
Radioss standard-output line ``NC= ... T= ... DT= ... ERR= ...% DM/M= ...`` every ``/PRINT``
cycles, and the closing line.
"""

from __future__ import annotations

import sys
import time


def _hms(seconds: float) -> str:
    if seconds != seconds or seconds == float("inf") or seconds < 0:
        return "--:--:--"
    s = int(round(seconds))
    return f"{s // 3600}:{(s // 60) % 60:02d}:{s % 60:02d}"


class Progress:
    """Live bar (terminal) or plain lines (anything else); ``quiet`` prints nothing."""

    width = 20
    min_interval = 0.2

    def __init__(self, tstop: float, print_n: int = 100, stream=None, quiet: bool = False,
                 tty: bool | None = None):
        self.stream = stream if stream is not None else sys.stdout
        self.tstop = float(tstop)
        self.print_n = abs(int(print_n)) or 100
        self.quiet = quiet
        if tty is None:
            try:
                tty = bool(self.stream.isatty())
            except (AttributeError, ValueError):
                tty = False
        self.tty = tty
        self.t_wall0 = time.perf_counter()
        self._last_draw = 0.0
        self._cycle0 = None
        self._bar_shown = False

    def _out(self, text: str) -> None:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (ValueError, OSError):
            pass

    def bar_text(self, t: float, cycle: int) -> str:
        frac = min(max(t / self.tstop, 0.0), 1.0) if self.tstop > 0 else 1.0
        elapsed = time.perf_counter() - self.t_wall0
        c0 = self._cycle0 or 0
        rate = (cycle - c0) / elapsed if elapsed > 0 else 0.0
        left = elapsed * (1.0 - frac) / frac if frac > 0 else float("inf")
        filled = int(round(frac * self.width))
        return (f"[{'#' * filled}{'.' * (self.width - filled)}] {100 * frac:5.1f}%  "
                f"t = {t:.3E} / {self.tstop:.3E}  cycle {cycle}  {rate:.0f} cyc/s  "
                f"left {_hms(left)}")

    def update(self, sim, force: bool = False) -> None:
        if self.quiet:
            return
        cycle = int(sim.cycle)
        if self._cycle0 is None:
            self._cycle0 = cycle
        if self.tty:
            now = time.perf_counter()
            if force or now - self._last_draw >= self.min_interval:
                self._last_draw = now
                self._out("\r" + self.bar_text(float(sim.time), cycle) + "\x1b[K")
                self._bar_shown = True
        elif cycle % self.print_n == 0 or force:
            e = sim.energy
            self._out(f" NC= {cycle:8d} T= {float(sim.time):.4E} DT= {float(sim.dt):.4E} "
                      f"ERR= {100 * float(e.error):5.1f}% DM/M= {float(e.mass_error):.4E}\n")

    def message(self, text: str) -> None:
        """A line that must not be overwritten by the bar (animation written, warning)."""
        if self.quiet:
            return
        if self.tty and self._bar_shown:
            self._out("\r\x1b[K")
            self._bar_shown = False
        self._out(text + "\n")

    def close(self, sim, closing: str) -> None:
        if self.quiet:
            return
        if self.tty and sim is not None:
            try:
                self.update(sim, force=True)
            except Exception:
                pass
            self._out("\n")
            self._bar_shown = False
        self._out(closing.strip() + "\n")
