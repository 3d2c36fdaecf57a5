"""radsph.output: listings, T01 + CSV time histories, VTU/PVD animations, plots, progress.

The cycle drives everything through :class:`Outputs`::

    out = Outputs(model, out_dir, root)
    out.start(sim)            # starter listing, open files, t = 0 TH record and frame 1
    ... each cycle: out.after_cycle(sim)
    out.finish(sim, status, reason)   # always (also after an exception): closes everything

Files (shared/spec/decisions.md): ``ROOT_0000.out``, ``ROOT_00nn.out`` (nn = run number),
``ROOTTnn`` (T01, ICODE 3040), ``ROOTTnn.csv``, ``ROOT_NNNN.vtu`` + ``ROOT.pvd``,
``ROOT_walls_NNNN.vtu`` + ``ROOT_walls.pvd`` when the model has shells, and the PNGs
``ROOT_energies.png``, ``ROOT_sph_flow_<group>.png``.

Time histories are recorded at t = 0, then at the first cycle with ``t >= k dt_TH``, and once
more at the end of the run when the last record is older than the final time.
"""

from __future__ import annotations

import math
import os
import traceback

from radsph.output.anim import AnimWriter
from radsph.output.listing import EngineListing, closing_line, starter_listing
from radsph.output.progress import Progress
from radsph.output.th import THRecorder

__all__ = ["Outputs"]


class Outputs:
    """Every output of a run.  All methods may be called after a failure of another one."""

    def __init__(self, model, out_dir, root: str | None = None, *, quiet: bool = False,
                 stream=None, plots: bool = True):
        self.model = model
        self.out_dir = str(out_dir)
        self.root = root or model.runname or "RUN"
        eng = model.engine
        self.run_number = int(eng.run_number or 1)
        self.print_n = abs(int(eng.print_n)) or 100
        self.dt_th = float(eng.dt_TH)
        self.quiet = quiet
        self.stream = stream
        self.make_plots = plots
        self.th: THRecorder | None = None
        self.anim: AnimWriter | None = None
        self.listing: EngineListing | None = None
        self.progress: Progress | None = None
        self._th_k = 1
        self._finished = False
        self.errors: list[str] = []  # output failures (never raised from finish)
        self.files: list[str] = []

    # ------------------------------------------------------------------ paths
    def path(self, name: str) -> str:
        return os.path.join(self.out_dir, name)

    @property
    def starter_listing_path(self) -> str:
        return self.path(f"{self.root}_0000.out")

    @property
    def engine_listing_path(self) -> str:
        return self.path(f"{self.root}_{self.run_number:04d}.out")

    @property
    def t01_path(self) -> str:
        return self.path(f"{self.root}T{self.run_number:02d}")

    @property
    def csv_path(self) -> str:
        return self.t01_path + ".csv"

    # ------------------------------------------------------------------ run
    def start(self, sim) -> None:
        """Starter listing, open the files, t = 0 time-history record and first frame."""
        os.makedirs(self.out_dir, exist_ok=True)
        self.progress = Progress(self.model.engine.Tstop, self.print_n, stream=self.stream,
                                 quiet=self.quiet)
        self.th = THRecorder(self.model, self.t01_path, self.csv_path)
        self.anim = AnimWriter(self.model, self.out_dir, self.root)
        warns = list(self.th.warnings)
        warns += [f"/ANIM: field '{k}' not available, ignored" for k in self.anim.unknown]
        with open(self.starter_listing_path, "w", encoding="ascii", errors="replace") as f:
            f.write(starter_listing(self.model, sim, warns))
        self.files += [self.starter_listing_path, self.t01_path, self.csv_path,
                       self.engine_listing_path]
        self.listing = EngineListing(self.engine_listing_path, self.model.engine)
        self.listing.print_cycle(sim)
        self.th.record(sim)
        self._advance_th(float(sim.time))
        self._frame(sim, force=self.anim.tfreq <= 0.0 or self.anim.due(float(sim.time)))
        self.progress.update(sim, force=True)

    def after_cycle(self, sim) -> None:
        """Cycle line every /PRINT, TH every dt_TH, frame every /ANIM/DT, progress."""
        cycle = int(sim.cycle)
        t = float(sim.time)
        if self.listing is not None and cycle % self.print_n == 0:
            self.listing.print_cycle(sim)
        if self.th is not None and self.dt_th > 0.0 and t >= self._next_th():
            self.th.record(sim)
            self._advance_th(t)
        if self.anim is not None:
            self._frame(sim)
        if self.progress is not None:
            self.progress.update(sim)

    def finish(self, sim, status: int = 0, reason: str = "") -> None:
        """Closing line, flush and close every file, plots.  Never raises; idempotent."""
        if self._finished:
            return
        self._finished = True
        status = int(status)
        self._guard("final time-history record", self._final_th, sim)
        self._guard("final animation frame", self._final_frame, sim)
        if self.th is not None:
            self._guard("closing the time history", self.th.close)
        if self.listing is not None:
            self._guard("closing the engine listing", self.listing.close, sim, status, reason)
        if self.make_plots and self.th is not None and self.th.rows:
            self._guard("plots", self._plots)
        if self.progress is not None:
            self._guard("progress", self.progress.close, sim, closing_line(status, reason))

    # ------------------------------------------------------------------ results
    def time_histories(self) -> dict:
        """Every CSV column as a NumPy array (empty dict before start)."""
        return self.th.arrays() if self.th is not None else {}

    # ------------------------------------------------------------------ helpers
    def _next_th(self) -> float:
        tn = self._th_k * self.dt_th
        return tn - 1e-12 * max(abs(tn), 1.0)

    def _advance_th(self, t: float) -> None:
        if self.dt_th <= 0.0:
            return
        while t >= self._next_th():
            self._th_k += 1

    def _frame(self, sim, force: bool = False) -> None:
        name = self.anim.maybe_write(sim, force=force)
        if name is not None:
            self.files.append(self.path(name))
            text = f"     ANIMATION FILE: {name} WRITTEN"
            if self.listing is not None:
                self.listing.line(text)

    def _final_th(self, sim) -> None:
        if sim is None or self.th is None or self.th.last_time is None:
            return
        t = float(sim.time)
        if math.isfinite(t) and t > self.th.last_time:
            self.th.record(sim)

    def _final_frame(self, sim) -> None:
        if sim is None or self.anim is None:
            return
        t = float(sim.time)
        if self.anim.last_time is None or t > self.anim.last_time:
            self._frame(sim, force=True)

    def _plots(self) -> None:
        self.files += self._plot_run(self.csv_path, self.out_dir)

    @staticmethod
    def _plot_run(csv_path, out_dir):
        from radsph.output.plots import plot_run

        return plot_run(csv_path, out_dir)

    def _guard(self, what: str, fn, *args) -> None:
        try:
            fn(*args)
        except Exception as exc:  # finish must leave what was written readable
            msg = f"output: {what} failed: {exc!r}"
            self.errors.append(msg + "\n" + traceback.format_exc())
            if self.listing is not None and self.listing._f is not None:
                try:
                    self.listing.line(" ** WARNING ** " + msg)
                except Exception:
                    pass
