"""numpy's and scipy's BLAS held to one thread in every executable of the graph.

The graph's nodes share the machine's cores with each other (two cores here: the motor, the gear simulation, the
detector and the recorder). OpenBLAS splits a product of more than a few thousand elements over every core and
waits for all its threads; where another process holds a core, the product waits until that core is scheduled
again. The detector's products are small (a window's 20 000 samples, turns of about a thousand points): one
thread computes them in microseconds. With one core kept busy, ``bench/detector.py`` measured 18.5-22.4 ms a
window on OpenBLAS's two threads and 10.2-14.1 ms on one (three interleaved pairs; a dot product of 20 000
samples after a pause took 9.9 ms against 3 us); on an idle machine the two were alike (9.7-15.3 and 9.8-11.6
ms). Dask's workers, which run the fleets, hold it to one thread already; the replay (``replay_bag``) runs alone
and is left as it is.
"""
from __future__ import annotations

from threadpoolctl import threadpool_limits


def one_blas_thread() -> None:
    """Hold the BLAS libraries loaded in this process to one thread, for the rest of its life."""
    threadpool_limits(limits=1, user_api="blas")
