"""Saved validation runs: one JSON file per case x variant x resolution, reusable later.

A long validation set takes hours; ``radsph validate --reuse`` assembles the report from
the runs saved by earlier invocations and only runs what is missing or out of date.  A
saved run is reused only when nothing that could change its numbers has changed:

* ``deck``: the SHA-256 of the deck files the case generator writes now;
* ``solver``: the SHA-256 of the code of the solver (every module of ``radsph`` outside
  ``radsph.validation``, but the command line ``radsph.cli``, which the runner does not
  go through: it calls ``radsph.run``), with the NumPy and Numba versions;
* ``measure``: the same for the modules that measure and compare: the run's own case
  module, the shared ones (``cases/_*.py``), ``metrics`` and ``references``; editing one
  case keeps the saved runs of the others valid.

The code digests are taken from the syntax tree with the docstrings removed (comments are
not in it), so editing documentation keeps the saved runs valid, and changing any
statement invalidates them.  The curves kept for the plots are thinned to at most
``CURVE_POINTS`` points each.
"""

from __future__ import annotations

import ast
import hashlib
import json
import math
import time
from functools import lru_cache
from pathlib import Path

import numpy as np

from radsph.validation.metrics import Row
from radsph.validation.report import RunRecord

CURVE_POINTS = 2000
FORMAT = 1


def _code_of(path: Path) -> str:
    """The syntax tree of a Python file without its docstrings, as text."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
                and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree, include_attributes=False)


def _digest_of(files: list[Path], root: Path, extra: str = "") -> str:
    h = hashlib.sha256(extra.encode())
    for f in sorted(files):
        h.update(str(f.relative_to(root)).encode())
        h.update(_code_of(f).encode())
    return h.hexdigest()


@lru_cache(maxsize=1)
def _solver_digest() -> str:
    """Digest of the solver's code (every module of radsph outside radsph.validation but
    radsph.cli) with the NumPy and Numba versions; the same for every case."""
    import numba

    import radsph

    root = Path(radsph.__file__).resolve().parent
    val = root / "validation"
    solver = [p for p in root.rglob("*.py") if val not in p.parents and p.name != "cli.py"]
    versions = f"numpy {np.__version__}; numba {numba.__version__}"
    return _digest_of(solver, root, versions)


def _cases_imported_by(path: Path) -> set[str]:
    """File names of the case modules that the case module ``path`` imports
    (``from radsph.validation.cases import c3_sod`` -> ``c3_sod.py``), and theirs."""
    package = "radsph.validation.cases"
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module == package:
            found.update(f"{a.name}.py" for a in node.names)
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith(package + "."):
            found.add(node.module.rsplit(".", 1)[-1] + ".py")
        elif isinstance(node, ast.Import):
            found.update(a.name.rsplit(".", 1)[-1] + ".py" for a in node.names
                         if a.name.startswith(package + "."))
    found.discard(path.name)
    for name in sorted(found):
        if (path.parent / name).is_file():
            found |= _cases_imported_by(path.parent / name) - {path.name}
    return found


def measure_files(case_module: str) -> list[Path]:
    """The files whose code decides what a case measures: the shared case modules
    (``_*.py``), the case module ``case_module`` and every case module it imports
    (OB-3 measures with C-3's Riemann functions), ``metrics.py`` and ``references.py``."""
    import radsph

    val = Path(radsph.__file__).resolve().parent / "validation"
    cases = val / "cases"
    own = {case_module} | _cases_imported_by(cases / case_module)
    return (sorted(cases.glob("_*.py"))
            + [cases / n for n in sorted(own) if not n.startswith("_")]
            + [val / "metrics.py", val / "references.py"])


@lru_cache(maxsize=None)
def code_digests(case_module: str) -> dict:
    """``{"solver": ..., "measure": ...}`` of the installed radsph package for the case
    module ``case_module`` (its file name in ``radsph/validation/cases``)."""
    import radsph

    root = Path(radsph.__file__).resolve().parent
    return dict(solver=_solver_digest(), measure=_digest_of(measure_files(case_module), root))


def case_module_of(mod) -> str:
    """File name of a case module (``radsph.validation.cases.c1_hydrostatic`` ->
    ``c1_hydrostatic.py``)."""
    return mod.__name__.rsplit(".", 1)[-1] + ".py"


def deck_digest(folder: Path) -> str:
    """SHA-256 of the ``*.rad`` files of a case folder (starter and engine decks)."""
    h = hashlib.sha256()
    for f in sorted(Path(folder).glob("*.rad")):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def record_path(folder: Path, case: str, variant, resolution: int) -> Path:
    return Path(folder) / f"{case}_{variant or 'base'}_{resolution}.json"


def _thin(values):
    """At most ``CURVE_POINTS`` evenly spaced entries of an array (x and y of a curve have
    the same length, so they keep the same entries)."""
    a = np.asarray(values)
    if a.ndim == 0 or a.shape[0] <= CURVE_POINTS:
        return a
    return a[np.linspace(0, a.shape[0] - 1, CURVE_POINTS).round().astype(int)]


def _curves_out(curves: dict) -> dict:
    out = {}
    for name, c in (curves or {}).items():
        out[name] = {k: (_thin(v).tolist() if isinstance(v, (list, np.ndarray)) else v)
                     for k, v in c.items()}
    return out


def _num(v):
    v = float(v)
    return None if math.isnan(v) else v


def save(rec: RunRecord, path: Path, deck: str, case_module: str) -> Path:
    """Write one run (rows, set-up, performance, curves) with the digests it depends on
    (``case_module``: ``case_module_of`` the case)."""
    data = dict(format=FORMAT, saved=time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
                digests=dict(deck=deck, **code_digests(case_module)),
                case=rec.case, title=rec.title, variant=rec.variant, resolution=rec.resolution,
                setup=rec.setup, wall_time=_num(rec.wall_time), cycles=rec.cycles,
                n_particles=rec.n_particles, status=rec.status,
                rows=[{k: (_num(v) if k in ("reference", "measured", "error", "tolerance")
                           else v) for k, v in r.as_dict().items()} for r in rec.rows],
                curves=_curves_out(rec.measured.get("curves", {})),
                reference_curves=_curves_out(rec.reference.get("curves", {})))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1) + "\n")
    return path


def _nan(v):
    return math.nan if v is None else float(v)


def load(path: Path, deck: str, case_module: str) -> RunRecord | None:
    """The saved run at ``path`` if it is still valid for the deck digest ``deck`` and the
    present code of the solver and of its case (None: no file, an unreadable one, or out
    of date)."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    if data.get("format") != FORMAT or data.get("digests") != dict(deck=deck,
                                                                   **code_digests(case_module)):
        return None
    rows = [Row(r["quantity"], _nan(r["reference"]), _nan(r["measured"]), _nan(r["error"]),
                _nan(r["tolerance"]), bool(r["passed"]), r.get("error_kind", "rel"),
                r.get("note", "")) for r in data["rows"]]
    rec = RunRecord(data["case"], data["title"], data["variant"], int(data["resolution"]), rows,
                    data["setup"], wall_time=_nan(data["wall_time"]), cycles=int(data["cycles"]),
                    n_particles=int(data["n_particles"]), status=data["status"],
                    measured=dict(curves=data.get("curves", {})),
                    reference=dict(curves=data.get("reference_curves", {})),
                    saved=data.get("saved", ""))
    return rec
