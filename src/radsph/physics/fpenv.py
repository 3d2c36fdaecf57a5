"""Floating-point environment of the compute threads: subnormal numbers flushed to zero.

A wave running into fluid at rest leaves, ahead of its front, values that fall by the
kernel's outer-shell weight (about 1e-7) per neighbour layer; some forty layers out they
reach the subnormal range (below 2.2e-308), where every operation on x86 CPUs takes a
micro-code assist of some hundred cycles.  On the 100k dam-break bench the step slowed
from 75 to 95-110 ms between cycles 15 and 60 that way, with a few thousand subnormal
velocities, stresses and gradients in the state.

``flush_subnormals()`` sets the two MXCSR bits FTZ (results below the normal range are
zero) and DAZ (subnormal inputs read as zero) on the calling thread and on every thread of
the Numba pool.  A normal result ``y`` is only changed where ``|y|`` is itself below some
1e-290: a subnormal added to a larger value leaves it as it was.  So the change is invisible
in any physical quantity; the results stay bit-identical for any thread count, because
every thread of the pool has the same setting.  Threads that the pool starts later inherit
it from the thread that starts them (``pthread_create`` copies the floating-point
environment), which is why the package sets it when ``radsph.physics`` is imported.

``RADSPH_KEEP_SUBNORMALS=1`` in the environment leaves the IEEE default (gradual
underflow) in place.  Other CPUs than x86-64: nothing is changed (``supported()`` False).
"""

from __future__ import annotations

import os
import platform

import numba
import numpy as np
from llvmlite import ir
from numba import njit, prange, types
from numba.core import cgutils
from numba.extending import intrinsic

FTZ = 0x8000   # MXCSR bit 15: flush to zero
DAZ = 0x0040   # MXCSR bit 6: denormals are zero
FLUSH = FTZ | DAZ


def supported() -> bool:
    """True on x86-64, where the MXCSR register holds the two bits."""
    return platform.machine().lower() in ("x86_64", "amd64")


def _pointer():
    try:
        return ir.PointerType()            # LLVM with opaque pointers
    except TypeError:                      # older llvmlite
        return ir.IntType(8).as_pointer()


def _mxcsr_call(builder, name, slot):
    fn = cgutils.get_or_insert_function(
        builder.module, ir.FunctionType(ir.VoidType(), [_pointer()]), name)
    builder.call(fn, [builder.bitcast(slot, _pointer())])


@intrinsic
def _read_mxcsr(typingctx):
    def codegen(context, builder, signature, args):
        slot = cgutils.alloca_once(builder, ir.IntType(32))
        _mxcsr_call(builder, "llvm.x86.sse.stmxcsr", slot)
        return builder.load(slot)
    return types.uint32(), codegen


@intrinsic
def _write_mxcsr(typingctx, value):
    def codegen(context, builder, signature, args):
        slot = cgutils.alloca_once(builder, ir.IntType(32))
        builder.store(args[0], slot)
        _mxcsr_call(builder, "llvm.x86.sse.ldmxcsr", slot)
        return context.get_dummy_value()
    return types.void(types.uint32), codegen


@njit(cache=True)
def _set_bits(bits, on):
    """Set (``on``) or clear ``bits`` of this thread's MXCSR; returns the new value."""
    old = _read_mxcsr()
    new = (old | bits) if on else (old & ~bits)
    _write_mxcsr(np.uint32(new))
    return _read_mxcsr()


@njit(parallel=True, cache=True)
def _set_bits_parallel(bits, on, tid, value):
    """Each iteration sets the bits on the thread that runs it and notes that thread's
    id and MXCSR (``tid[k]``, ``value[k]``)."""
    for k in prange(tid.shape[0]):
        value[k] = _set_bits(bits, on)
        tid[k] = numba.get_thread_id()


def _all_threads(bits: int, on: bool) -> dict[int, int]:
    """Run ``_set_bits_parallel`` on the whole pool (all ``NUMBA_NUM_THREADS`` threads,
    one iteration per chunk) until every thread has run an iteration; returns
    ``{thread id: MXCSR}``."""
    nmax = numba.config.NUMBA_NUM_THREADS
    now = numba.get_num_threads()
    seen: dict[int, int] = {}
    try:
        numba.set_num_threads(nmax)
        for _ in range(20):
            tid = np.full(64 * nmax, -1, np.int64)
            value = np.zeros(64 * nmax, np.uint32)
            with numba.parallel_chunksize(1):
                _set_bits_parallel(np.uint32(bits), on, tid, value)
            seen.update(zip(tid.tolist(), value.tolist(), strict=True))
            if len(seen) >= nmax:
                break
    finally:
        numba.set_num_threads(now)
    return seen


def keep_subnormals() -> bool:
    """``RADSPH_KEEP_SUBNORMALS`` is set to something else than ``""`` or ``0``."""
    return os.environ.get("RADSPH_KEEP_SUBNORMALS", "") not in ("", "0")


def flush_this_thread() -> None:
    """FTZ and DAZ on the calling thread only (unless unsupported or
    ``RADSPH_KEEP_SUBNORMALS``): threads it starts later inherit them."""
    if supported() and not keep_subnormals():
        _set_bits(np.uint32(FLUSH), True)


def flush_subnormals(on: bool = True) -> bool:
    """FTZ and DAZ on (``on``) or off on this thread and every thread of the Numba pool.
    Returns True when every thread now has the asked setting; False where the CPU has no
    MXCSR or ``RADSPH_KEEP_SUBNORMALS`` asks for IEEE gradual underflow (nothing set)."""
    if not supported() or (on and keep_subnormals()):
        return False
    _set_bits(np.uint32(FLUSH), on)
    seen = _all_threads(FLUSH, on)
    want = FLUSH if on else 0
    return all((v & FLUSH) == want for v in seen.values())


def thread_settings() -> dict[int, bool]:
    """``{Numba thread id: subnormals flushed}`` over the pool (this thread is id 0 when
    it runs a parallel region); empty where unsupported.  Reading goes through the same
    parallel kernel, asked to set no bit."""
    if not supported():
        return {}
    return {t: (v & FLUSH) == FLUSH for t, v in _all_threads(0, True).items()}
