"""numpy's and scipy's BLAS held to one thread in every executable of the graph.

The graph's nodes share the machine's cores with each other (two cores here: the motor, the gear simulation, the
detector and the recorder). OpenBLAS splits a product of more than a few thousand elements over every core and
waits for all its threads; where another process holds a core, the product waits until that core is scheduled
again. The detector's products are small (a window's 20 000 samples, turns of about a thousand points): one
thread computes them in microseconds. With one core kept busy, ``bench/detector.py`` measured 16.3-16.9 ms a
window on OpenBLAS's threads and 7.1-8.0 ms on one (a dot product of 20 000 samples took 9.9 ms against 3 us),
and the same on an idle machine. Dask's workers, which run the fleets, hold it to one thread already.
"""
from __future__ import annotations

from threadpoolctl import threadpool_limits


def one_blas_thread() -> None:
    """Hold the BLAS libraries loaded in this process to one thread, for the rest of its life."""
    threadpool_limits(limits=1, user_api="blas")
