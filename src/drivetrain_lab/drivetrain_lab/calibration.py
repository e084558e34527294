"""Fit the fault classifier on simulator signatures over a grid of operating points and noise levels.

Writes the packaged model, src/fault_detector_node/fault_detector_node/model/detector_model.json (the source
file, so run it in the workspace built with --symlink-install). The held-out evaluation (``evaluation``) uses
other operating points and seeds.

Grid: supply 40, 50, 60 Hz x load 25, 50, 75, 100 % of rated x noise none, 20 dB, 10 dB SNR; all 11 classes.
The operating points run on Dask (``fleet.dask_client``: a LocalCluster of one worker per core, or
``--scheduler tcp://HOST:8786``); their windows are gathered in grid order, so the fit is the same however many
workers ran them.

Usage: python -m drivetrain_lab.calibration [--workers N | --scheduler tcp://HOST:8786]
"""
import argparse
import json
import time

import numpy as np

from fault_detector_node.classifier import DEFAULT_MODEL, feature_vector, fit

from .fleet import add_cluster_arguments, dask_client
from .progress import progress
from .signatures import ANALYSIS, featurize, operating_grid, record

FREQUENCIES = (40.0, 50.0, 60.0)
LOADS = (0.25, 0.5, 0.75, 1.0)
NOISE_DB = (float("inf"), 20.0, 10.0)


def point_windows(i: int, point) -> list[tuple[str, np.ndarray, float]]:
    """(class, feature vector, shaft frequency) of every window of operating point ``i`` (on a worker)."""
    recordings = record(point)
    return [(name, feature_vector(features), features.shaft_frequency)
            for j, snr in enumerate(NOISE_DB)
            for name, features, _ in featurize(recordings, snr, seed=1000 + 10 * i + j)]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_cluster_arguments(parser)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    vectors, labels, shaft = [], [], []
    grid = operating_grid(FREQUENCIES, LOADS)
    with dask_client(args.workers, args.scheduler) as client:
        futures = client.map(point_windows, range(len(grid)), grid, pure=False)
        for point, future in progress(zip(grid, futures), "calibration, operating point by point", len(grid)):
            for name, vector, frequency in future.result():
                vectors.append(vector)
                labels.append(name)
                shaft.append(frequency)
            print(f"[calibrate] {point}: {len(labels)} windows so far ({time.perf_counter() - started:.0f} s)",
                  flush=True)
    model = fit(np.array(vectors), labels)
    model["shaft_frequency_range_hz"] = [0.9 * min(shaft), 1.1 * max(shaft)]
    model["calibrated_teeth"] = [ANALYSIS.pinion_teeth, ANALYSIS.wheel_teeth]
    model["calibration"] = {"frequencies_hz": FREQUENCIES, "load_fractions": LOADS,
                            "noise_snr_db": [str(n) for n in NOISE_DB], "windows": len(labels)}
    DEFAULT_MODEL.resolve().write_text(json.dumps(model, indent=1))
    print(f"[calibrate] wrote {DEFAULT_MODEL} from {len(labels)} windows in {time.perf_counter() - started:.0f} s")


if __name__ == "__main__":
    main()
