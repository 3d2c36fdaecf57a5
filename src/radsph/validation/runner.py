"""``radsph validate [--long] [CASE...] [--out DIR]``: generate, run, compare, report.

For every selected case (all by default), variant and resolution (``RESOLUTIONS["default"]``,
or ``["long"]`` with ``--long``) the runner writes the deck into
``DIR/work/<case>/<variant>_<resolution>/``, runs it with ``radsph.run(deck, out=folder)``,
measures, compares with the reference and writes ``DIR/report.md`` and one
``DIR/<case>.png`` per case.  ``DIR`` defaults to ``validation`` in the current folder.
A run that stops (exception or solver stop) becomes a failing row with the reason; the
other runs go on.  The exit status is 0 when every row passes, 1 otherwise.
"""

from __future__ import annotations

import math
import time
import traceback
from pathlib import Path

from radsph.validation import cases as case_registry
from radsph.validation import records as records_io
from radsph.validation.cases._common import load_setup, setup_line
from radsph.validation.report import RunRecord, convergence, plot_case, write_markdown


def selected_cases(names):
    if not names:
        return case_registry.all_cases()
    return [case_registry.find(n) for n in names]


def plan(mod, long: bool) -> list[tuple]:
    """(variant, resolution) pairs of a case for the default or the long set."""
    key = "long" if long else "default"
    return [(v, r) for v in mod.VARIANTS[key] for r in mod.RESOLUTIONS[key]]


def case_folder(work: Path, mod, resolution: int, variant) -> Path:
    return Path(work) / mod.NAME / f"{variant or 'base'}_{resolution}"


def run_case(mod, resolution: int, variant, work: Path, threads=None, runner=None) -> RunRecord:
    """Write, run, measure and compare one case; never raises for a failed run."""
    folder = case_folder(work, mod, resolution, variant)
    deck = mod.write_deck(folder, resolution, variant)
    setup = load_setup(folder)
    ref = mod.reference(setup)
    rec = RunRecord(mod.NAME, mod.TITLE, variant, resolution, [], setup_line(setup),
                    reference=ref)
    if runner is None:
        import radsph

        runner = radsph.run
    t0 = time.perf_counter()
    try:
        result = runner(str(deck), out=str(folder), threads=threads)
    except Exception as exc:  # a run that stops is a failed row, not a crash of the report
        rec.status = f"run stopped: {type(exc).__name__}: {exc}".replace("|", "/")[:300]
        rec.rows = []
        (folder / "validation_error.txt").write_text(traceback.format_exc())
        return rec
    rec.wall_time = float(getattr(result, "wall_time", time.perf_counter() - t0))
    rec.cycles = int(getattr(result, "cycles", 0) or 0)
    n = getattr(result, "n_particles", None)
    if n is None:
        n = int(result.state.active.sum())
    rec.n_particles = int(n)
    status = int(getattr(result, "status", 0) or 0)
    if status != 0:  # a solver stop (exit status 3): what was measured is kept for the record
        reason = str(getattr(result, "reason", "")).replace("|", "/")[:200]
        rec.status = f"solver stopped with status {status}: {reason}"
    try:
        measured = mod.measure(result, setup)
        rec.measured = measured
        rec.rows = mod.compare(measured, ref)
    except Exception as exc:
        if rec.status == "ok":
            rec.status = ""
        rec.status += f" measure failed: {type(exc).__name__}: {exc}".replace("|", "/")[:300]
        rec.rows = []
        (folder / "validation_error.txt").write_text(traceback.format_exc())
    return rec


def convergence_quantity(records_modules: dict):
    def quantity_of(case, variant):
        mod = records_modules[case]
        if not getattr(mod, "EXACT", False):
            return None
        q = getattr(mod, "CONVERGENCE", None)
        if isinstance(q, dict):
            return q.get(variant)
        return q
    return quantity_of


def validate(names=(), long: bool = False, out: str | Path = "validation", threads=None,
             runner=None, progress=print, reuse: bool = False,
             resolutions=None) -> tuple[Path, list[RunRecord]]:
    """Run the planned cases and write ``out/report.md`` (rewritten after every case, so
    that a long set interrupted keeps the report of what ran).  Every run is saved in
    ``out/records`` (records.py); with ``reuse`` a saved run that is still valid for its
    deck and the present code is taken instead of running it again.  ``resolutions``
    (a set, or None for all) limits the runs made now to those resolutions; the other
    planned runs come from the saved ones (with ``reuse``) or are listed as not run, so an
    empty set writes the report of the saved runs only."""
    out = Path(out)
    work = out / "work"
    mods = selected_cases(names)
    records: list[RunRecord] = []
    by_name = {m.NAME: m for m in mods}
    missing: list[str] = []
    notes = ["Set: " + ("long (--long)" if long else "default (reduced)") + "; cases: "
             + ", ".join(m.NAME for m in mods) + ".",
             "Errors: rel = |m - r| / |r|, abs = |m - r|, norm = an error norm; "
             "'info' rows carry no tolerance."]
    path = out / "report.md"
    for k, mod in enumerate(mods):
        recs = []
        for variant, res in plan(mod, long):
            rec = _reused(mod, res, variant, work, out) if reuse else None
            if rec is not None:
                progress(f"validate {mod.NAME} {variant or ''} N={res}: saved run of "
                         f"{rec.saved} reused")
            elif resolutions is not None and res not in resolutions:
                missing.append(f"{mod.NAME} {variant or '-'} {res}")
                continue
            else:
                progress(f"validate {mod.NAME} {variant or ''} N={res} ...")
                rec = run_case(mod, res, variant, work, threads=threads, runner=runner)
                progress(f"  {'pass' if rec.passed else 'FAIL'} ({_fmt_time(rec.wall_time)})")
                folder = case_folder(work, mod, res, variant)
                records_io.save(rec, records_io.record_path(out / "records", mod.NAME,
                                                            variant, res),
                                records_io.deck_digest(folder), records_io.case_module_of(mod))
            recs.append(rec)
        records.extend(recs)
        if recs:
            try:
                plot_case(out / f"{mod.NAME}.png", f"{mod.NAME} {mod.TITLE}", recs)
            except Exception as exc:  # a plot must not lose the report
                progress(f"  plot failed: {exc}")
        conv = convergence(records, convergence_quantity(by_name))
        later = [f"{m.NAME} {v or '-'} {r}" for m in mods[k + 1:] for v, r in plan(m, long)]
        todo = missing + later
        extra = [f"Not run yet ({len(todo)}): " + ", ".join(todo) + "."] if todo else []
        reused = [r for r in records if r.saved]
        if reused:
            extra.append(f"{len(reused)} of {len(records)} runs are saved runs reused "
                         "(--reuse; out/records), valid for the present decks and code.")
        path = write_markdown(path, records, conv, "radsph validation report", notes + extra)
    return path, records


def _reused(mod, res: int, variant, work: Path, out: Path) -> RunRecord | None:
    """The saved run of a case if its deck (written again now) and the code are unchanged."""
    folder = case_folder(work, mod, res, variant)
    mod.write_deck(folder, res, variant)
    return records_io.load(records_io.record_path(out / "records", mod.NAME, variant, res),
                           records_io.deck_digest(folder), records_io.case_module_of(mod))


def _resolutions(text: str | None):
    """``--res 20,30`` -> {20, 30}; ``--res none`` -> set() (run nothing); None: all."""
    if text is None:
        return None
    text = text.strip().lower()
    if text in ("", "none"):
        return set()
    return {int(v) for v in text.split(",") if v.strip()}


def _fmt_time(t: float) -> str:
    return "-" if not (t > 0) or math.isnan(t) else f"{t:.1f} s"


def validate_command(args) -> int:
    path, records = validate(getattr(args, "cases", ()) or (), long=bool(args.long),
                             out=args.out or "validation", threads=getattr(args, "threads", None),
                             reuse=bool(getattr(args, "reuse", False)),
                             resolutions=_resolutions(getattr(args, "res", None)))
    print(f"report: {path}")
    return 0 if all(r.passed for r in records) else 1
