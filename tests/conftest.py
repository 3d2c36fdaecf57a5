"""Shared pytest configuration.

* ``--long`` enables the tests marked ``long`` (validation-size runs).
* On a cold Numba cache (a fresh clone: CI), compiling the kernels takes several minutes
  of one core.  The session therefore starts ``python -m radsph.validation.warmup`` in a
  second process, which compiles them into the cache while this process runs the tests
  that need no kernel (the deck reader's) first; a test that calls a kernel the warm-up
  has already stored loads it instead of compiling it.  ``RADSPH_WARMUP=0`` turns it off.
"""
import os
import subprocess
import sys
import tempfile

import pytest

# tests that need no compiled kernel, run first while the warm-up compiles
KERNEL_FREE = ("tests/deck/", "tests/reliability/test_fuzz_reader.py", "tests/output/")
_warmup = {}


def pytest_addoption(parser):
    parser.addoption("--long", action="store_true", default=False,
                     help="also run tests marked 'long' (validation-size runs)")


def pytest_sessionstart(session):
    if os.environ.get("RADSPH_WARMUP", "1") == "0" or hasattr(session.config, "workerinput"):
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
    from pathlib import Path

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
    try:
        proc.wait(timeout=120)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
    log = _warmup.pop("log")
    log.close()
    os.unlink(log.name)
    _warmup.pop("decks").cleanup()


def pytest_collection_modifyitems(config, items):
    def kernel_free(item):
        path = item.nodeid.replace("\\", "/")
        return any(path.startswith(p) or path.startswith(p.removeprefix("tests/"))
                   for p in KERNEL_FREE)

    items.sort(key=lambda item: not kernel_free(item))   # stable: the order within each
    if config.getoption("--long"):
        return
    skip_long = pytest.mark.skip(reason="long run: use --long")
    for item in items:
        if "long" in item.keywords:
            item.add_marker(skip_long)
