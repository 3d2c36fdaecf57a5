"""Shared pytest configuration.

* ``--long`` enables the tests marked ``long`` (validation-size runs).
* On a cold Numba cache (a fresh clone: CI), compiling the kernels takes several minutes
  of one core.  The session therefore starts ``python -m radsph.validation.warmup`` in a
  second process, which compiles them into the cache while this process runs the tests
  that need no kernel (the deck reader's) first; a test that calls a kernel the warm-up
  has already stored loads it instead of compiling it.  ``RADSPH_WARMUP=0`` turns it off.
  (Waiting for the warm-up before the first kernel test was slower: 935 s against 876 s
  for a fresh clone's ``.ci/run``; the compile of one process uses one core.)
"""
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

# tests that need no compiled kernel, run first while the warm-up compiles
KERNEL_FREE = ("tests/deck/", "tests/reliability/test_fuzz_reader.py", "tests/output/")
_warmup = {}


def pytest_addoption(parser):
    parser.addoption("--long", action="store_true", default=False,
                     help="also run tests marked 'long' (validation-size runs)")


def _cache_is_warm() -> bool:
    """The main kernels have Numba cache indexes newer than their source (a warm cache:
    nothing for the warm-up to do)."""
    import radsph

    physics = Path(radsph.__file__).resolve().parent / "physics"
    for name in ("forces", "density", "neighbours"):
        src = physics / f"{name}.py"
        index = list((physics / "__pycache__").glob(f"{name}.*.nbi"))
        if not index or min(f.stat().st_mtime for f in index) < src.stat().st_mtime:
            return False
    return True


def pytest_sessionstart(session):
    if os.environ.get("RADSPH_WARMUP", "1") == "0" or _cache_is_warm():
        return
    log = tempfile.NamedTemporaryFile("w", prefix="radsph-warmup-", suffix=".log",
                                      delete=False)
    _warmup["log"] = log
    _warmup["decks"] = tempfile.TemporaryDirectory(prefix="radsph-warmup-decks-")
    _warmup["proc"] = subprocess.Popen(
        [sys.executable, "-m", "radsph.validation.warmup", *_wall_decks(_warmup["decks"].name)],
        stdout=log, stderr=subprocess.STDOUT)


def _wall_decks(folder):
    """The walls tests' decks (shells, contact, rigid bodies), for the warm-up to compile."""
    sys.path.insert(0, str(Path(__file__).parent / "walls_system"))
    try:
        import decks
    except ImportError:
        return []
    finally:
        sys.path.pop(0)
    return [str(make(Path(folder) / make.__name__)) for make in
            (decks.column_on_floor, decks.square_duct, decks.jet_on_plate)]


def pytest_sessionfinish(session, exitstatus):
    proc = _warmup.pop("proc", None)
    if proc is None:
        return
    if proc.poll() is None:   # a short run (a few test files): do not wait for it; the
        proc.terminate()      # kernels it had stored stay in the cache
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    log = _warmup.pop("log")
    log.close()
    os.unlink(log.name)
    _warmup.pop("decks").cleanup()


def _kernel_free(item) -> bool:
    path = item.nodeid.replace("\\", "/")
    return any(path.startswith(p) or path.startswith(p.removeprefix("tests/"))
               for p in KERNEL_FREE)


def pytest_collection_modifyitems(config, items):
    items.sort(key=lambda item: not _kernel_free(item))   # stable: the order within each
    if config.getoption("--long"):
        return
    skip_long = pytest.mark.skip(reason="long run: use --long")
    for item in items:
        if "long" in item.keywords:
            item.add_marker(skip_long)
