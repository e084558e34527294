"""Time to build one fault's full-revolution mesh stiffness table at 0.1 deg (what a node does on a fault change).

Prints `tvms_table_seconds: <s>`: the median of 7 builds for the slowest fault stage (all are timed).
"""
import math
import statistics
import time

from drivetrain_model.faults import STAGES, Fault
from drivetrain_model.geometry import GearPairParameters
from drivetrain_model.mesh_stiffness import mesh_stiffness


def median_build_seconds(fault: Fault, runs: int = 7) -> float:
    pair = GearPairParameters()
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        mesh_stiffness(pair, fault, resolution=math.radians(0.1))
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    medians = {(t.value, s): median_build_seconds(Fault(t, s)) for t, stages in STAGES.items() for s in stages}
    (slowest_type, slowest_stage), worst = max(medians.items(), key=lambda item: item[1])
    print(f"tvms_table_slowest_fault: {slowest_type} {slowest_stage}")
    print(f"tvms_table_seconds: {worst:.4f}")


if __name__ == "__main__":
    main()
