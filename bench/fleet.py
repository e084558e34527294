"""Throughput of a sweep on Dask (drivetrain_lab.fleet): the same 8 runs on a LocalCluster of 1 and of 2
workers, each cluster warmed up first (one run per worker: the numba kernels loaded from the cache, the modules
imported), into fresh output directories.

Prints fleet_runs_per_second_1_worker, fleet_runs_per_second_2_workers, fleet_scaling (their ratio; 2 cores
here) and fleet_peak_rss_mb_per_worker (the largest peak resident memory a worker reported). Then
machine_scaling: what two processes of pure computation get done beside each other against one alone (the
median of three tries, before and after the sweeps, the mean of the two), about the most any pool of two workers
could scale on this machine at the time: a shared VM's two cores do not always give two cores' work.
"""
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from drivetrain_lab.fleet import dask_client, read_sweep, run_sweep

SWEEP = """
drivetrains: [paper]
faults: [healthy, root_fracture_4, flank_fracture_2, interior_fatigue_2]
seeds: [{seeds}]
settle: 2.0
duration: 2.0
"""


def specs(directory: Path, seeds: str):
    path = directory / f"sweep_{seeds.replace(', ', '_')}.yaml"
    path.write_text(SWEEP.format(seeds=seeds))
    return read_sweep(path)


BUSY = "import time\nt = time.perf_counter()\nx = 0\nfor i in range(10_000_000): x += i\nprint(time.perf_counter() - t)"


def busy_seconds(processes: int) -> float:
    """The slowest wall time of ``processes`` copies of the same pure-Python loop started together [s]."""
    started = [subprocess.Popen([sys.executable, "-c", BUSY], stdout=subprocess.PIPE, text=True)
               for _ in range(processes)]
    return max(float(p.communicate()[0]) for p in started)


def machine_scaling() -> float:
    """Work per second of two busy processes side by side over that of one: 2.0 on two free cores."""
    return statistics.median(2 * busy_seconds(1) / busy_seconds(2) for _ in range(3))


def main():
    before = machine_scaling()
    with tempfile.TemporaryDirectory() as scratch:
        scratch = Path(scratch)
        timed = specs(scratch, "1, 2")  # 8 runs
        rates, rss = {}, 0.0
        for workers in (1, 2):
            with dask_client(workers) as client:
                run_sweep(specs(scratch, "0")[:workers], scratch / f"warm_{workers}", client)
                start = time.perf_counter()
                rows = run_sweep(timed, scratch / f"timed_{workers}", client)
                rates[workers] = len(rows) / (time.perf_counter() - start)
                rss = max([rss] + [row["peak_rss_mb"] for row in rows])
    print(f"fleet_runs_per_second_1_worker: {rates[1]:.3f}")
    print(f"fleet_runs_per_second_2_workers: {rates[2]:.3f}")
    print(f"fleet_scaling: {rates[2] / rates[1]:.2f}")
    print(f"fleet_peak_rss_mb_per_worker: {rss:.0f}")
    print(f"machine_scaling: {(before + machine_scaling()) / 2:.2f}")


if __name__ == "__main__":
    main()
