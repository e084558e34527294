"""Time to analyse and classify one 1 s window of 20 kHz, two channels (pinion y and gear y).

Prints window_ms: the median over 30 windows of a TRF stage 3 signal, after a warm-up, of the detector's own
path (``monitor.WindowMonitor``, one per channel, as the live node and the replay run it), fed 0.5 s blocks of
the accelerometer, the 1 kHz speed and the 20 kHz stator current streams: each window order-tracked from the
speed stream, analysed and classified, its pinion turns searched for a tooth change, the tooth trend against a
machine baseline (the baseline's template is a window's own average, which costs the same as a healthy one, with
thresholds every window departs over, so that every window's departure is matched against the packaged tooth
signatures, and order weights and healthy directions in all orders and in the mesh band, which cost the same
whatever they are), and the motor current's sidebands over the same span (on the first channel's monitor). BLAS
runs on one thread, as in the graph's executables (``drivetrain_ros.blas``).

Prints window_ms_another_core_busy too: the same median while another process keeps one of the machine's cores
busy, as the live graph's other nodes do.
"""
import statistics
import subprocess
import sys
import time

import numpy as np

from drivetrain_model.cosimulation import Cosimulation
from drivetrain_model.faults import Fault
from drivetrain_ros import topics
from drivetrain_ros.blas import one_blas_thread
from drivetrain_ros.waveform import Waveform
from fault_detector_node.analysis import AnalysisSettings, analyse_window, learn_baseline
from fault_detector_node.baseline import MachineBaseline
from fault_detector_node.classifier import FaultClassifier
from fault_detector_node.monitor import SpeedHistory, WindowMonitor, current_history
from fault_detector_node.tooth_trend import (DIRECTIONS_PER, DIRECTIONS_WINDOWS, HORIZONS, ToothBaseline,
                                             pinion_average)

BLOCK = 0.5  # [s] of each stream per block fed
WINDOWS = 33  # the first 3 warm up


def block(samples: np.ndarray, rate: float, first: int, names: tuple[str, ...]) -> Waveform:
    return Waveform(samples, rate, first, names, ("",) * len(names), 0, run_id=1)


def monitors_of(accel: np.ndarray, rate: float, n: int, fr: float, classifier: FaultClassifier,
                settings: AnalysisSettings) -> list[WindowMonitor]:
    """One monitor per channel, its baseline and tooth trend set up as the module docstring says."""
    monitors = []
    for channel in (1, 3):  # pinion y, gear y
        monitor = WindowMonitor(1.0, 0.5, topics.ACCELERATION_CHANNELS[channel], settings, classifier)
        _, signals = analyse_window(accel[:n, channel], rate, fr)
        template = pinion_average(signals["angle"], settings.tsa_points, settings.pinion_teeth, settings.wheel_teeth)
        orders = template.shape[0] // 2 + 1
        count = DIRECTIONS_WINDOWS // DIRECTIONS_PER
        directions = tuple(map(tuple, np.linalg.qr(np.random.default_rng(channel).standard_normal(
            (template.shape[0], count)))[0].T))
        tooth = ToothBaseline(tuple(template), tuple((h, 1.0) for h in HORIZONS), DIRECTIONS_WINDOWS,
                              order_weights=(1.0,) * orders, band_weights=(1.0,) * orders,
                              band_thresholds=tuple((h, 1.0) for h in HORIZONS), order_directions=directions,
                              band_directions=directions)
        monitor.use_baseline(MachineBaseline(learn_baseline([accel[:n, channel]], rate, [fr]), tooth=tooth))
        for _ in range(HORIZONS[-1]):  # every horizon read
            monitor.tooth_trend.add(template, fr)
        monitors.append(monitor)
    return monitors


def window_seconds(monitors: list[WindowMonitor], accel: np.ndarray, currents: np.ndarray, speed: np.ndarray,
                   rate: float, current_rate: float) -> list[float]:
    """The time each window after the warm-up took, both channels' monitors together."""
    speed_history, current = SpeedHistory(), current_history(1.0)
    step, speed_step, current_step = int(BLOCK * rate), int(BLOCK * 1000), int(BLOCK * current_rate)
    times = []
    for i in range(WINDOWS + 1):
        speed_history.add(block(speed[i * speed_step:(i + 1) * speed_step, None], 1000.0, i * speed_step,
                                topics.SPEED_CHANNELS))
        current.add(block(currents[i * current_step:(i + 1) * current_step], current_rate, i * current_step,
                          topics.CURRENT_CHANNELS))
        accel_block = block(accel[i * step:(i + 1) * step], rate, i * step, topics.ACCELERATION_CHANNELS)
        t0 = time.perf_counter()
        events = [e for k, m in enumerate(monitors) for e in m.add(accel_block, speed_history, current if k == 0
                                                                    else None)]
        elapsed = time.perf_counter() - t0
        reports = [e for e in events if e.report is not None]
        if reports and any(e.unjudged for e in reports):
            raise SystemExit(f"bench window not judged: {[e.unjudged for e in reports]}")
        if i >= 3 and reports:
            times.append(elapsed)
    if len(times) < WINDOWS - 3:
        raise SystemExit(f"only {len(times)} windows analysed")
    return times


def main():
    one_blas_thread()  # as every executable of the graph runs (drivetrain_ros.blas)
    sim = Cosimulation(fault=Fault("root_fracture", 3))
    rate = sim.gears.sensor.output_rate
    current_rate = sim.motor.probes.parameters.output_rate
    every = int(round(sim.config.integration_rate / 1000.0))
    sim.advance(sim.blocks_of(3.5))  # steady
    out = sim.advance(sim.blocks_of(BLOCK * (WINDOWS + 1)))
    accel, currents, speed = out.samples, out.currents, out.fine.pinion_speed[::every]
    n, fr = int(rate), float(out.fine.pinion_speed.mean() / (2 * np.pi))
    classifier, settings = FaultClassifier.load(), AnalysisSettings()
    streams = (accel, currents, speed, rate, current_rate)
    idle = window_seconds(monitors_of(accel, rate, n, fr, classifier, settings), *streams)
    print(f"window_ms: {statistics.median(idle) * 1e3:.1f}")
    # the live graph's other nodes keep a core busy while the detector works
    busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        contended = window_seconds(monitors_of(accel, rate, n, fr, classifier, settings), *streams)
    finally:
        busy.kill()
        busy.wait()
    print(f"window_ms_another_core_busy: {statistics.median(contended) * 1e3:.1f}")


if __name__ == "__main__":
    main()
