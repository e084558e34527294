"""Time to analyse and classify one 1 s window of 20 kHz, two channels (pinion y and gear y).

Prints window_ms: the median over 30 windows of a TRF stage 3 signal, after a warm-up, with a baseline.
"""
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))

import numpy as np  # noqa: E402

from fault_detector_node.analysis import analyse_window, learn_baseline  # noqa: E402
from fault_detector_node.classifier import FaultClassifier  # noqa: E402
from gear_sim_node.accelerometer import Accelerometer  # noqa: E402
from gear_sim_node.drivetrain import Cosimulation, DrivetrainConfig  # noqa: E402
from gear_sim_node.faults import Fault  # noqa: E402

RATE = 20000


def main():
    config = DrivetrainConfig()
    sim = Cosimulation(config, Fault("root_fracture", 3))
    sensor = Accelerometer(config.integration_rate, RATE, 4)
    sensor.process(sim.advance(700).accelerations)  # 3.5 s: steady
    out = sim.advance(400)
    accel = sensor.process(out.accelerations)[:, [1, 3]]
    fr = float(out.pinion_speed.mean() / (2 * np.pi))
    classifier = FaultClassifier.load()
    baselines = [learn_baseline([accel[:RATE, c]], RATE, [fr]) for c in range(2)]
    times = []
    for i in range(33):
        start = (i % 3) * RATE // 2
        t0 = time.perf_counter()
        for c in range(2):
            features, _ = analyse_window(accel[start:start + RATE, c], RATE, fr, baseline=baselines[c])
            classifier.classify(features)
        if i >= 3:
            times.append(time.perf_counter() - t0)
    print(f"window_ms: {statistics.median(times) * 1e3:.1f}")


if __name__ == "__main__":
    main()
