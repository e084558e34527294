"""ROS 2 adapter of the gear fault diagnostics: windows of the accelerometer stream in, verdicts out."""
from __future__ import annotations

import os
import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_srvs.srv import Trigger

from drivetrain_interfaces.msg import FaultReport, WaveformBlock, WindowView
from drivetrain_ros import topics
from drivetrain_ros.diagnostics import ERROR, OK, STALE, WARN, DiagnosticsPublisher, ProblemLog
from drivetrain_ros.node_main import StartupRefused, run_node
from drivetrain_ros.parameters import declare
from drivetrain_ros.waveform import MalformedWaveform, from_msg

from .baseline import MachineBaseline
from .classifier import DEFAULT_MODEL, FaultClassifier, ModelError
from .labels import VerdictKind
from .machine import read_nameplate
from .monitor import SpeedHistory, StreamHistory, WindowMonitor, current_history, report_fields, view_fields
from .tooth_trend import DECLARED_WINDOWS, HORIZONS, windows_to_learn

DESCRIPTION = """fault_detector_node: sideband, time-synchronous-average and phase-portrait diagnostics of
the gear accelerometer stream (gear/acceleration), with the shaft speed from motor/speed (estimated from the
signal when there is none), and the stator current's f_1 +- k f_r sidebands (motor/current, phase a) over the
same windows as a second evidence stream.

Publishes drivetrain_interfaces/FaultReport on detector/report, what each window showed (spectrum around f_m,
TSA, phase portrait) as drivetrain_interfaces/WindowView on detector/window, and diagnostic_msgs/DiagnosticArray on
/diagnostics (OK healthy, WARN no verdict, fault of undetermined type or stream trouble, ERROR fault, STALE
no accelerometer data).

Parameters: window_duration [s], window_overlap [-], channel, drivetrain (the monitored machine's preset or
description file: its pinion teeth, the motor's pole pairs and the inverter's carrier), baseline_windows
(healthy-looking windows that set the phase-portrait and NA4 baseline at the start), healthy_windows (windows a
declared-healthy period lasts), baseline_file (JSON: the machine's baseline, loaded at start if it exists, and
where a learned one is saved), model_file (classifier JSON; default: the packaged calibration).

Services (std_srvs/Trigger): ~/declare_healthy starts (or restarts) learning the machine's own baseline from the
next healthy_windows steady windows; from then on "healthy" means "like this machine then". ~/save_baseline
writes the baseline in use to baseline_file."""

DIAGNOSTIC_LEVEL = {VerdictKind.HEALTHY: OK, VerdictKind.FAULT: ERROR, VerdictKind.UNDETERMINED: WARN,
                    VerdictKind.NO_DATA: WARN}
STALE_AFTER = 2.0  # [s] wall time without accelerometer data, beyond two windows, before the diagnostics go STALE


def startup_baseline(path: str) -> MachineBaseline | None:
    """The baseline at ``path`` if there is one; None for a file still to be written; ValueError for a file that
    cannot be read or used, or a place no baseline can be saved in."""
    if not path or (not os.path.exists(path) and os.path.isdir(os.path.dirname(os.path.abspath(path)))):
        return None
    return MachineBaseline.load(path)


class FaultDetectorNode(Node):
    def __init__(self):
        super().__init__("fault_detector_node")
        window = declare(self, "window_duration", 1.0, "Analysis window [s]; about 1 s resolves sidebands "
                         "29 Hz apart", low=0.2, high=10.0, read_only=True)
        overlap = declare(self, "window_overlap", 0.5, "Overlap of consecutive windows [-]", low=0.0, high=0.9,
                          read_only=True)
        channel = declare(self, "channel", topics.ACCELERATION_CHANNELS[1], "Accelerometer channel to analyse",
                          read_only=True)
        drivetrain = declare(self, "drivetrain", "paper", "The monitored drivetrain: a packaged preset "
                             "(paper, ...) or a description file; its tooth counts, pole pairs and carrier tell "
                             "the detector where to look", read_only=True)
        baseline_windows = declare(self, "baseline_windows", 3, "Healthy windows that set the baseline at the "
                                   "start (0: no baseline)", low=0, high=100, read_only=True)
        healthy_windows = declare(self, "healthy_windows", DECLARED_WINDOWS, "Steady windows a declared-healthy "
                                  "period lasts: the machine's own baseline is learned from them (the tooth trend's "
                                  f"horizons of {', '.join(map(str, HORIZONS))} windows need "
                                  f"{', '.join(str(windows_to_learn(h)) for h in HORIZONS)})", low=2, high=10000,
                                  read_only=True)
        self._baseline_file = declare(self, "baseline_file", "", "JSON baseline of this machine: loaded at start "
                                      "if it exists, and where a learned baseline is saved", read_only=True)
        model_file = declare(self, "model_file", str(DEFAULT_MODEL), "Classifier model JSON", read_only=True)
        if channel not in topics.ACCELERATION_CHANNELS:
            raise StartupRefused(f"channel {channel!r}: {topics.GEAR_ACCELERATION} has "
                                 f"{', '.join(topics.ACCELERATION_CHANNELS)}")
        try:
            settings = read_nameplate(drivetrain).settings()
            baseline = startup_baseline(self._baseline_file)
            classifier = FaultClassifier.load(model_file)
        except (ValueError, ModelError) as error:
            raise StartupRefused(error) from None
        self._healthy_windows = healthy_windows
        self._monitor = WindowMonitor(window, overlap, channel, settings, classifier,
                                      baseline_windows=baseline_windows)
        if baseline is not None:
            try:
                self._monitor.use_baseline(baseline)
            except ValueError as error:
                raise StartupRefused(f"{self._baseline_file}: {error}") from None
        self.create_service(Trigger, "~/declare_healthy", self._declare_healthy)
        self.create_service(Trigger, "~/save_baseline", self._save_baseline)
        self._speed = SpeedHistory()
        self._current = current_history(window)
        self._report_pub = self.create_publisher(FaultReport, topics.DETECTOR_REPORT,
                                                 topics.GRAPH_TOPICS[topics.DETECTOR_REPORT].qos)
        self._view_pub = self.create_publisher(WindowView, topics.DETECTOR_WINDOW,
                                               topics.GRAPH_TOPICS[topics.DETECTOR_WINDOW].qos)
        self._diagnostics = DiagnosticsPublisher(self, "gear_fault_detector")
        self.create_subscription(WaveformBlock, topics.GEAR_ACCELERATION, self._on_accel,
                                 topics.GRAPH_TOPICS[topics.GEAR_ACCELERATION].qos)
        self.create_subscription(WaveformBlock, topics.MOTOR_SPEED, self._feed(self._speed, topics.SPEED_CHANNELS),
                                 topics.GRAPH_TOPICS[topics.MOTOR_SPEED].qos)
        self.create_subscription(WaveformBlock, topics.MOTOR_CURRENT,
                                 self._feed(self._current, topics.CURRENT_CHANNELS),
                                 topics.GRAPH_TOPICS[topics.MOTOR_CURRENT].qos)
        self._stale_after = max(STALE_AFTER, 2 * window)
        self._last_accel = time.monotonic()
        self._log_once = ProblemLog(self.get_logger().warning)
        self.create_timer(1.0, self._watch_stream, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"analysing {channel} in {window:g} s windows ({overlap:.0%} overlap); "
                               + (f"this machine's baseline from {self._baseline_file}" if baseline and
                                  baseline.features else "healthy as calibrated until the machine is declared "
                                  "healthy (~/declare_healthy)"))

    def _declare_healthy(self, request, response):
        self._monitor.declare_healthy(self._healthy_windows)
        response.success = True
        response.message = (f"learning this machine's healthy baseline from the next {self._healthy_windows} "
                            "steady windows")
        self.get_logger().info(response.message)
        return response

    def _save_baseline(self, request, response):
        response.success, response.message = self._write_baseline(self._monitor.machine_baseline)
        return response

    def _write_baseline(self, baseline: MachineBaseline | None) -> tuple[bool, str]:
        if baseline is None:
            return False, "no baseline yet: declare the machine healthy (~/declare_healthy) first"
        if not self._baseline_file:
            return False, "baseline_file is empty: nowhere to save the baseline"
        try:
            baseline.save(self._baseline_file)
        except OSError as error:
            return False, f"cannot write the baseline {self._baseline_file}: {error.strerror}"
        return True, f"baseline saved to {self._baseline_file}"

    def _feed(self, history: StreamHistory, channels: tuple[str, ...]):
        """A subscription callback that adds every valid block to ``history`` and reports what was wrong."""
        def feed(msg: WaveformBlock) -> None:
            try:
                problem = history.add(from_msg(msg, expected_names=channels))
            except MalformedWaveform as error:
                problem = f"malformed {history.name} block ignored: {error}"
            if problem:
                self._trouble(problem)
        return feed

    def _on_accel(self, msg: WaveformBlock) -> None:
        try:
            block = from_msg(msg)
        except MalformedWaveform as error:
            self._trouble(f"malformed accelerometer block ignored: {error}")
            return
        self._last_accel = time.monotonic()
        for event in self._monitor.add(block, self._speed, self._current):
            if event.problem:
                self._trouble(event.problem)
            if event.report is not None:
                self._publish(event, block.sample_rate)
            if event.learned is not None:
                self._on_learned(event.learned)

    def _on_learned(self, baseline: MachineBaseline) -> None:
        low, high = baseline.features.shaft_frequency_range if baseline.features else (float("nan"),) * 2
        text = (f"learned this machine's healthy baseline ({baseline.phase.windows} windows, {low:.1f}-{high:.1f} Hz, "
                f"its vibration {1e3 * baseline.speed_lag:.2f} ms behind the speed stream)")
        if self._baseline_file:
            saved, said = self._write_baseline(baseline)
            text += f"; {said}"
            if not saved:
                self._trouble(text)
                return
        self.get_logger().info(text)

    def _watch_stream(self) -> None:
        silent = time.monotonic() - self._last_accel
        if silent > self._stale_after:
            self._diagnostics.publish(STALE, f"no accelerometer data on "
                                      f"{topics.GEAR_ACCELERATION} for {silent:.0f} s", {})

    def _publish(self, event, rate: float) -> None:
        features, verdict = event.report
        if event.unjudged:
            self._log_once(f"no verdict: {event.unjudged}", kind=event.unjudged.split(":")[0])
        else:
            self._log_once.clear()
        fields = report_fields(event)
        msg = FaultReport(**fields)
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(round(event.window_start / rate * 1e9),
                                                                1_000_000_000)
        msg.header.frame_id = "gearbox"
        self._report_pub.publish(msg)
        if event.signals is not None:
            view = WindowView(**view_fields(event, self._monitor.settings))
            view.header = msg.header
            self._view_pub.publish(view)
        self._diagnostics.publish(DIAGNOSTIC_LEVEL[verdict.verdict], verdict.summary, {
            "verdict": verdict.verdict.value, "fault_type": verdict.fault_type, "stage": verdict.stage,
            "confidence": verdict.confidence, "shaft_frequency_hz": features.shaft_frequency,
            "shaft_frequency_source": features.shaft_frequency_source, "max_sideband_db": features.max_sideband_db,
            "sideband_extent": features.sideband_extent, "fm4": features.fm4, "na4": features.na4,
            "phase_area_ratio": features.phase_area_ratio,
            "entry_transient_deficit": features.entry_transient_deficit,
            **({key: fields[key] for key in ("healthy_distance", "healthy_distance_threshold")}
               if not event.unjudged else {}),
            **({"tooth_departure": event.tooth.departure, "tooth_departure_threshold": event.tooth.threshold,
                "tooth_departure_horizon_windows": event.tooth.horizon,
                "tooth_departure_reading": event.tooth.weighting} if event.tooth else {}),
            **({key: fields[key] for key in ("change_score", "change_fraction", "consistent_fraction")}
               if event.change else {}),
            "window_first_sample_index": event.window_start, **current_diagnostics(event.current)},
            stamp=msg.header.stamp)

    def _trouble(self, text: str) -> None:
        self._log_once(text)
        self._diagnostics.publish(WARN, text, {})


def current_diagnostics(signature) -> dict:
    """The current's evidence among the diagnostic values (none without a current stream)."""
    if signature is None:
        return {}
    first = {f"current_sideband_{'lower' if k < 0 else 'upper'}_db": level
             for k, level in signature.sideband_levels_db.items() if abs(k) == 1}
    return {"supply_frequency_hz": signature.supply_frequency, **first, "current_floor_db": signature.floor_db}


def main(argv=None):
    return run_node(FaultDetectorNode, DESCRIPTION, argv)
