"""radsph.physics: the compute kernels.

Importing the package sets flush-to-zero for subnormal numbers on the importing thread
(fpenv.py), before any kernel runs, so that the Numba thread pool, started later from this
thread, inherits it; ``CpuBackend`` sets it again on every thread of the pool.
"""

from radsph.physics import fpenv as _fpenv

_fpenv.flush_this_thread()
