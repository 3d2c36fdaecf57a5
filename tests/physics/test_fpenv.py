"""Subnormal numbers flushed to zero on every compute thread (radsph/physics/fpenv.py)."""

import tempfile
from pathlib import Path

import numba
import numpy as np
import pytest
from numba import njit, prange
from sph_cases import lattice, make_state

from radsph.physics import fpenv
from radsph.physics.backend import CpuBackend

pytestmark = pytest.mark.skipif(not fpenv.supported(), reason="MXCSR: x86-64 only")

TINY = 2.2250738585072014e-308   # smallest normal double


@njit(parallel=True, cache=True)
def _products(a, b, out, tid):
    for k in prange(out.shape[0]):
        out[k] = a[k] * b[k]
        tid[k] = numba.get_thread_id()


def _subnormal(a):
    a = np.asarray(a)
    return (a != 0) & (np.abs(a) < TINY)


def _products_on_all_threads():
    """Products 1e-200 x 1e-110 (= 1e-310, subnormal), one per chunk of a parallel loop,
    and the threads that ran them."""
    n = 4096
    out = np.ones(n)
    tid = np.full(n, -1, np.int64)
    with numba.parallel_chunksize(1):
        _products(np.full(n, 1e-200), np.full(n, 1e-110), out, tid)
    return out, set(tid.tolist())


def test_backend_flushes_subnormals_on_every_thread():
    st = make_state(lattice(3, 3, 3, 0.1), 0.12, dx=0.1)
    try:
        fpenv.flush_subnormals(False)
        out, _ = _products_on_all_threads()
        assert np.all(_subnormal(out))                 # IEEE: gradual underflow
        be = CpuBackend(st, None)
        assert be.subnormals_flushed
        settings = fpenv.thread_settings()
        assert len(settings) == numba.config.NUMBA_NUM_THREADS and all(settings.values())
        out, _ = _products_on_all_threads()
        assert np.all(out == 0.0)   # whichever thread ran each product
    finally:
        fpenv.flush_subnormals(True)


def test_keep_subnormals_leaves_ieee_default(monkeypatch):
    st = make_state(lattice(3, 3, 3, 0.1), 0.12, dx=0.1)
    monkeypatch.setenv("RADSPH_KEEP_SUBNORMALS", "1")
    try:
        fpenv.flush_subnormals(False)
        be = CpuBackend(st, None)
        assert not be.subnormals_flushed
        assert not any(fpenv.thread_settings().values())
        out, _ = _products_on_all_threads()
        assert np.all(_subnormal(out))
    finally:
        monkeypatch.delenv("RADSPH_KEEP_SUBNORMALS")
        fpenv.flush_subnormals(True)


def _run_ob3(keep: bool, monkeypatch):
    from radsph.cycle import Simulation
    from radsph.deck import read_deck
    from radsph.validation.cases import ob3_waves

    if keep:
        monkeypatch.setenv("RADSPH_KEEP_SUBNORMALS", "1")
        fpenv.flush_subnormals(False)
    else:
        monkeypatch.delenv("RADSPH_KEEP_SUBNORMALS", raising=False)
    # the deck of sessions 4-10, Order -1 (the record force kernel): with Order 1 the flushed
    # values also reach v and a, where they are below 1.2e-154 (x and rho stay identical)
    monkeypatch.setattr(ob3_waves, "ORDER_3A", -1)
    with tempfile.TemporaryDirectory() as folder:
        sim = Simulation(read_deck(ob3_waves.write_deck(Path(folder), 200, "3a")),
                         write_outputs=False)
        seen = 0   # subnormal values met in the state over the run
        for _ in range(100):
            sim.step()
            seen += sum(int(_subnormal(getattr(sim.state, k)).sum())
                        for k in ("v", "a", "eint", "sig", "grad_v", "divv"))
    return sim.state, seen


def test_flush_changes_only_values_below_the_normal_range(monkeypatch):
    """OB-3a (a pressure wave entering gas at rest), 100 cycles, with and without the
    flush: the run without it has subnormal internal energies ahead of the wave, the run
    with it none; x, v, rho and a are bit-identical, and eint wherever it is above 1e-280."""
    try:
        keep, seen_keep = _run_ob3(True, monkeypatch)
    finally:
        fpenv.flush_subnormals(True)
    flush, seen_flush = _run_ob3(False, monkeypatch)
    assert seen_keep > 0 and seen_flush == 0
    act = keep.active == 1
    assert np.array_equal(act, flush.active == 1)
    for name in ("x", "v", "rho", "a"):
        assert np.array_equal(getattr(keep, name)[act], getattr(flush, name)[act]), name
    e0, e1 = keep.eint[act], flush.eint[act]
    differ = e0 != e1
    assert differ.any()
    assert np.all(np.maximum(np.abs(e0[differ]), np.abs(e1[differ])) < 1e-280)
