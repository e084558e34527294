"""Time to analyse and classify one 1 s window of 20 kHz, two channels (pinion y and gear y).

Prints window_ms: the median over 30 windows of a TRF stage 3 signal, after a warm-up, with a baseline, each
window order-tracked first from the 1 kHz speed stream (as the detector takes every window the stream covers),
the tooth trend against a machine baseline (the pinion average with the wheel's part taken out, aligned and
compared over both horizons; the baseline's template here is a window's own average, which costs the same as a
healthy one, and with thresholds every window departs over, so that every window's departure is matched against
the packaged tooth signatures), and the motor current's sidebands over the same span (phase a, 20 kHz).
"""
import statistics
import time

import numpy as np

from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.faults import Fault
from fault_detector_node.analysis import AnalysisSettings, analyse_window, learn_baseline
from fault_detector_node.classifier import FaultClassifier
from fault_detector_node.current_signature import current_signature
from fault_detector_node.monitor import tooth_verdict
from fault_detector_node.order_tracking import order_tracked
from fault_detector_node.tooth_trend import HORIZONS, ToothBaseline, ToothTrend, pinion_average


def main():
    sim = Cosimulation(fault=Fault("root_fracture", 3))
    rate = int(sim.gears.sensor.output_rate)
    sim.advance(sim.blocks_of(3.5))  # steady
    out = sim.advance(sim.blocks_of(2.0))
    accel = out.samples[:, [1, 3]]  # pinion y, gear y
    current = out.currents[:, 0]
    current_rate = sim.motor.probes.parameters.output_rate
    fr = float(out.fine.pinion_speed.mean() / (2 * np.pi))
    every = int(round(sim.config.integration_rate / 1000.0))
    speed = out.fine.pinion_speed[::every]  # the motor/speed stream's 1 kHz
    speed_t = np.arange(speed.shape[0]) / 1000.0
    classifier = FaultClassifier.load()
    baselines = [learn_baseline([accel[:rate, c]], rate, [fr]) for c in range(2)]
    settings = AnalysisSettings()
    trends = []
    for c in range(2):
        _, signals = analyse_window(accel[:rate, c], rate, fr)
        template = pinion_average(signals["angle"], settings.tsa_points, settings.pinion_teeth, settings.wheel_teeth)
        trend = ToothTrend(ToothBaseline(tuple(template), tuple((h, 1.0) for h in HORIZONS), 1), settings.pinion_teeth)
        for _ in range(HORIZONS[-1]):  # every horizon read
            trend.add(template, fr)
        trends.append(trend)
    times = []
    for i in range(33):
        start = (i % 3) * rate // 2
        t0 = time.perf_counter()
        for c in range(2):
            window, mean = order_tracked(accel[start:start + rate, c], rate, start / rate, speed_t, speed)
            features, signals = analyse_window(window, rate, mean, baseline=baselines[c])
            verdict = classifier.classify(features)
            found = trends[c].add(pinion_average(signals["angle"], settings.tsa_points, settings.pinion_teeth,
                                                 settings.wheel_teeth), mean)
            tooth_verdict(verdict, found, classifier.tooth_signatures, settings.pinion_teeth)
        first = int(start / rate * current_rate)
        current_signature(current[first:first + int(current_rate)], current_rate, mean)
        if i >= 3:
            times.append(time.perf_counter() - t0)
    print(f"window_ms: {statistics.median(times) * 1e3:.1f}")


if __name__ == "__main__":
    main()
